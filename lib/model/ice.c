/* Internal combustion engine: the default normalised fuel maps, the
 * full-load and drag curves, user maps, and the uniform-grid look-ups.
 * Equations and choices: docs/model/ice.md (section numbers below).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "model/ice.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/hull.h"
#include "data/grid.h"

#define PI 3.14159265358979323846
#define RPM (PI / 30.0) /* rad/s per rpm */

/* Grid sizes (section 5): about 100 intervals on each axis. */
#define GRID_INTERVALS 100
#define N_TORQUE (GRID_INTERVALS + 1)
/* Torque look-ups above the grid extend the last cell linearly up to this
 * many grid spans, then stay constant, so that every result is finite. */
#define EXTRAPOLATION_SPANS HEV__ICE_EXTRAPOLATION_SPANS

/* A point is inside the full-load region if T <= T_max * (1 + FL_TOL). */
#define FL_TOL 1e-9
/* Guard on the least-squares Willans slope of a source row, in normalised
 * fuel torque per normalised torque (the shipped data give 0.78..1.60). */
#define WILLANS_MIN_SLOPE 0.3
/* Drag torque bounds in units of the rated torque P/omega_r (section 4). */
#define DRAG_MIN_REL (-1.0)
#define DRAG_MAX_REL (-0.01)
/* A user full-load curve must reach ice.rated_power_kW within this. */
#define USER_POWER_TOL 0.05
/* Largest user axis (the spec allows 256). */
#define USER_AXIS_MAX 4096
/* Upper bounds of the scalar parameters (the spec's ranges are tighter). */
#define POWER_MAX_W 1e7
#define SPEED_MAX_RPM 30000.0
#define LHV_MIN 1000.0
#define LHV_MAX 200000.0
#define PEAK_MIN 0.05
#define PEAK_MAX 0.6

/* ---------------------------------------------------------- source maps */

/* The public maps behind the default families (lib/data/engines/README.md).
 * lhv: the source file's own heating value, which converts its g/s into
 * the fuel power it measured. skip_zero: the file's zero-torque column is
 * not a measurement (SI63 holds the idle fuel rate 0.1935 g/s at every
 * speed) and is left out. */
typedef struct src_desc {
  const char *base;
  double lhv_J_per_g;
  int skip_zero;
  int32_t family;
} src_desc;

static const src_desc k_sources[] = {
    {"engines/advisor_FC_SI41_emis", 42600.0, 0, HEV__ICE_SI},
    {"engines/advisor_FC_SI63_emis", 42600.0, 1, HEV__ICE_SI},
    {"engines/advisor_FC_SI95", 42600.0, 0, HEV__ICE_SI},
    {"engines/advisor_FC_SI102_emis", 42600.0, 0, HEV__ICE_SI},
    {"engines/advisor_FC_PRIUS_JPN", 42600.0, 0, HEV__ICE_ATKINSON},
    {"engines/advisor_FC_INSIGHT", 42600.0, 0, HEV__ICE_ATKINSON},
    {"engines/advisor_FC_CI60_emis", 42937.0, 0, HEV__ICE_DIESEL},
    {"engines/advisor_FC_CI67_emis", 42937.0, 0, HEV__ICE_DIESEL},
    {"engines/advisor_FC_CI88", 43000.0, 0, HEV__ICE_DIESEL},
};
#define N_SOURCES ((int32_t)(sizeof k_sources / sizeof k_sources[0]))
#define MAX_FAMILY 4 /* most sources in one family */

/* A source map read in place from its embedded long-format table, which
 * is speed-major on a complete grid (checked by src_open). */
typedef struct src_view {
  hev__grid_view map;   /* speed_rpm x torque_Nm -> fuel_g_per_s */
  hev__curve_view lim;  /* speed_rpm -> max_torque_Nm */
  int32_t ns, nt, nl;   /* grid and curve sizes */
  double lhv, w_r, T_r, eta_pk; /* rated speed and torque, own peak efficiency */
  int skip_zero;
} src_view;

/* One row's valid range [j0, j1] (under the full-load curve) and the
 * least-squares slope of its Willans line. */
typedef struct src_row {
  int32_t j0, j1;
  double b;
} src_row;

static double sv_rpm(const src_view *s, int32_t i) { return hev__grid_x(&s->map, i); }
static double sv_T(const src_view *s, int32_t j) { return hev__grid_y(&s->map, j); }
static double sv_F(const src_view *s, int32_t i, int32_t j) { return hev__grid_v(&s->map, i, j); }
static double sv_lim_rpm(const src_view *s, int32_t k) { return hev__curve_x(&s->lim, k); }
static double sv_lim_T(const src_view *s, int32_t k) { return hev__curve_y(&s->lim, k); }

/* Full-load torque of the source at rpm, clamped to the curve's ends. */
static double sv_tmax(const src_view *s, double rpm) {
  if (rpm <= sv_lim_rpm(s, 0)) return sv_lim_T(s, 0);
  for (int32_t k = 1; k < s->nl; k++) {
    double r1 = sv_lim_rpm(s, k);
    if (rpm <= r1) {
      double r0 = sv_lim_rpm(s, k - 1), a = (rpm - r0) / (r1 - r0);
      return sv_lim_T(s, k - 1) + a * (sv_lim_T(s, k) - sv_lim_T(s, k - 1));
    }
  }
  return sv_lim_T(s, s->nl - 1);
}

/* Normalised fuel torque (section 1): psi = eta_pk_src * (Pfuel / omega) / T_r,
 * so that brake efficiency / eta_pk_src = t / psi with t = T / T_r. */
static double sv_psi(const src_view *s, int32_t i, int32_t j) {
  return sv_F(s, i, j) * s->lhv * s->eta_pk / (sv_rpm(s, i) * RPM * s->T_r);
}

static void sv_row(const src_view *s, int32_t i, src_row *r) {
  double tmax = sv_tmax(s, sv_rpm(s, i)) * (1.0 + FL_TOL);
  int32_t j0 = 0, j1 = s->nt - 1;
  while (j0 < s->nt && s->skip_zero && sv_T(s, j0) <= 0.0) j0++;
  while (j1 >= 0 && sv_T(s, j1) > tmax) j1--;
  r->j0 = j0;
  r->j1 = j1;
  r->b = 0.0;
  if (j1 - j0 < 1) return;
  double sx = 0, sy = 0, n = (double)(j1 - j0 + 1);
  for (int32_t j = j0; j <= j1; j++) {
    sx += sv_T(s, j) / s->T_r;
    sy += sv_psi(s, i, j);
  }
  double mx = sx / n, my = sy / n, sxx = 0, sxy = 0;
  for (int32_t j = j0; j <= j1; j++) {
    double dx = sv_T(s, j) / s->T_r - mx;
    sxx += dx * dx;
    sxy += dx * (sv_psi(s, i, j) - my);
  }
  double b = sxx > 0 ? sxy / sxx : 0.0;
  r->b = b > WILLANS_MIN_SLOPE ? b : WILLANS_MIN_SLOPE;
}

/* psi of row i at normalised torque x: the data between j0 and j1, the
 * row's Willans line (slope b) beyond them (section 2). */
static double sv_row_psi(const src_view *s, int32_t i, const src_row *r, double x) {
  double x0 = sv_T(s, r->j0) / s->T_r, x1 = sv_T(s, r->j1) / s->T_r;
  if (x <= x0) return sv_psi(s, i, r->j0) + r->b * (x - x0);
  if (x >= x1) return sv_psi(s, i, r->j1) + r->b * (x - x1);
  for (int32_t j = r->j0; j < r->j1; j++) {
    double xa = sv_T(s, j) / s->T_r, xb = sv_T(s, j + 1) / s->T_r;
    if (x <= xb) {
      double pa = sv_psi(s, i, j);
      return pa + (x - xa) / (xb - xa) * (sv_psi(s, i, j + 1) - pa);
    }
  }
  return sv_psi(s, i, r->j1);
}

static int src_fail(hev__err *err, const char *name, const char *what) {
  return hev__fail(err, HEV_ERR_UNSUPPORTED, "ice: embedded table %s: %s", name, what);
}

static int src_open(src_view *s, const src_desc *desc, hev__err *err) {
  char name[128];
  memset(s, 0, sizeof *s);
  const char *why;
  snprintf(name, sizeof name, "%s_fuel_map", desc->base);
  if (hev__grid_view_open(&s->map, name, "speed_rpm", "torque_Nm", "fuel_g_per_s", 0.0, INFINITY, &why))
    return src_fail(err, name, why);
  s->ns = s->map.nx;
  s->nt = s->map.ny;
  snprintf(name, sizeof name, "%s_torque_limits", desc->base);
  if (hev__curve_view_open(&s->lim, name, "speed_rpm", "max_torque_Nm", &why)) return src_fail(err, name, why);
  s->nl = s->lim.n;
  /* Rated point: the limit node of highest power (as ADVISOR's fc_max_pwr). */
  double p_max = 0.0;
  for (int32_t k = 0; k < s->nl; k++) {
    if (k > 0 && !(sv_lim_rpm(s, k) > sv_lim_rpm(s, k - 1))) return src_fail(err, name, "speeds not increasing");
    double p = sv_lim_rpm(s, k) * RPM * sv_lim_T(s, k);
    if (p > p_max) {
      p_max = p;
      s->w_r = sv_lim_rpm(s, k) * RPM;
    }
  }
  if (!(p_max > 0.0)) return src_fail(err, name, "no positive power");
  s->T_r = p_max / s->w_r;
  s->lhv = desc->lhv_J_per_g;
  s->skip_zero = desc->skip_zero;
  /* The source's own peak inside its full-load region; divided out so that
   * its map contributes only its shape (section 1). */
  s->eta_pk = 1.0; /* so that sv_psi is Pfuel / omega / T_r while searching */
  double eta = 0.0;
  for (int32_t i = 0; i < s->ns; i++) {
    src_row r;
    sv_row(s, i, &r);
    if (r.j1 - r.j0 < 1) return src_fail(err, name, "a speed row has fewer than 2 points under full load");
    for (int32_t j = r.j0; j <= r.j1; j++) {
      double e = sv_T(s, j) > 0.0 ? (sv_T(s, j) / s->T_r) / sv_psi(s, i, j) : 0.0;
      if (e > eta) eta = e;
    }
  }
  if (!(eta > 0.0 && eta < 1.0)) return src_fail(err, name, "efficiency out of range");
  s->eta_pk = eta;
  return HEV_OK;
}

/* The family's sources evaluated at one normalised speed nn (section 3):
 * each source's rows k, k+1 either side of nn (clamped to its range, which
 * holds psi, i.e. the fuel per revolution, constant beyond it). */
typedef struct fam_at {
  int32_t m;
  const src_view *s[MAX_FAMILY];
  int32_t k[MAX_FAMILY];
  double a[MAX_FAMILY];
  src_row r0[MAX_FAMILY], r1[MAX_FAMILY];
} fam_at;

static void fam_prepare(fam_at *f, const src_view *src, int32_t m, double nn) {
  f->m = m;
  for (int32_t q = 0; q < m; q++) {
    const src_view *s = &src[q];
    double n_lo = sv_rpm(s, 0) * RPM / s->w_r, n_hi = sv_rpm(s, s->ns - 1) * RPM / s->w_r;
    double x = hev__fmin(hev__fmax(nn, n_lo), n_hi);
    int32_t k = 0;
    while (k < s->ns - 2 && sv_rpm(s, k + 1) * RPM / s->w_r <= x) k++;
    double x0 = sv_rpm(s, k) * RPM / s->w_r, x1 = sv_rpm(s, k + 1) * RPM / s->w_r;
    f->s[q] = s;
    f->k[q] = k;
    f->a[q] = hev__fmin(hev__fmax((x - x0) / (x1 - x0), 0.0), 1.0);
    sv_row(s, k, &f->r0[q]);
    sv_row(s, k + 1, &f->r1[q]);
  }
}

/* Family mean of psi at normalised torque x. */
static double fam_psi(const fam_at *f, double x) {
  double sum = 0.0;
  for (int32_t q = 0; q < f->m; q++) {
    double p0 = sv_row_psi(f->s[q], f->k[q], &f->r0[q], x);
    double p1 = sv_row_psi(f->s[q], f->k[q] + 1, &f->r1[q], x);
    sum += p0 + f->a[q] * (p1 - p0);
  }
  return sum / f->m;
}

/* Family mean of the Willans slopes. */
static double fam_slope(const fam_at *f) {
  double sum = 0.0;
  for (int32_t q = 0; q < f->m; q++) sum += f->r0[q].b + f->a[q] * (f->r1[q].b - f->r0[q].b);
  return sum / f->m;
}

/* --------------------------------------------------------- validation */

static int bad_scalar(hev__err *err, const char *key, const char *rule, double v) {
  return hev__fail(err, HEV_ERR_RANGE, "%s: must be %s, got %.10g", key, rule, v);
}

static int check_params(const hev__ice_params *p, hev__err *err) {
  if (p->family < HEV__ICE_SI || p->family > HEV__ICE_DIESEL)
    return hev__fail(err, HEV_ERR_RANGE, "%s: must be 0 (si), 1 (atkinson) or 2 (diesel), got %d",
                     HEV__ICE_KEY_FAMILY, (int)p->family);
  if (!(isfinite(p->rated_power_W) && p->rated_power_W > 0.0 && p->rated_power_W <= POWER_MAX_W))
    return bad_scalar(err, HEV__ICE_KEY_POWER, "finite, > 0 and at most 10000 kW", p->rated_power_W / 1000.0);
  if (!(isfinite(p->rated_speed_rpm) && p->rated_speed_rpm > 0.0 && p->rated_speed_rpm <= SPEED_MAX_RPM))
    return bad_scalar(err, HEV__ICE_KEY_RATED, "finite, > 0 and at most 30000 rpm", p->rated_speed_rpm);
  if (!(isfinite(p->idle_speed_rpm) && p->idle_speed_rpm > 0.0))
    return bad_scalar(err, HEV__ICE_KEY_IDLE, "finite and > 0 rpm", p->idle_speed_rpm);
  if (!(isfinite(p->max_speed_rpm) && p->max_speed_rpm > 0.0 && p->max_speed_rpm <= SPEED_MAX_RPM))
    return bad_scalar(err, HEV__ICE_KEY_MAX, "finite, > 0 and at most 30000 rpm", p->max_speed_rpm);
  if (!(p->peak_efficiency >= PEAK_MIN && p->peak_efficiency <= PEAK_MAX))
    return bad_scalar(err, HEV__ICE_KEY_PEAK, "within [0.05, 0.6]", p->peak_efficiency);
  if (!(p->lhv_J_per_g >= LHV_MIN && p->lhv_J_per_g <= LHV_MAX))
    return bad_scalar(err, HEV__ICE_KEY_LHV, "within [1000, 200000] J/g", p->lhv_J_per_g);
  if (!(p->idle_speed_rpm < p->rated_speed_rpm))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must be below %s (%.10g), got %.10g", HEV__ICE_KEY_IDLE,
                     HEV__ICE_KEY_RATED, p->rated_speed_rpm, p->idle_speed_rpm);
  if (!(p->max_speed_rpm >= p->rated_speed_rpm))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must be at least %s (%.10g), got %.10g", HEV__ICE_KEY_MAX,
                     HEV__ICE_KEY_RATED, p->rated_speed_rpm, p->max_speed_rpm);
  return HEV_OK;
}

/* A user axis: n values, finite, strictly increasing, >= 0 if nonneg. */
static int check_axis(const char *key, const double *v, int32_t n, int nonneg, hev__err *err) {
  if (n < 2 || n > USER_AXIS_MAX)
    return hev__fail(err, HEV_ERR_RANGE, "%s: needs 2 to %d values, got %d", key, USER_AXIS_MAX, (int)n);
  for (int32_t i = 0; i < n; i++) {
    if (!isfinite(v[i]) || (nonneg && v[i] < 0.0))
      return hev__fail(err, HEV_ERR_RANGE, "%s: value %d must be finite%s, got %.10g", key, (int)i,
                       nonneg ? " and >= 0" : "", v[i]);
    if (i > 0 && !(v[i] > v[i - 1]))
      return hev__fail(err, HEV_ERR_RANGE, "%s: must be strictly increasing, got %.10g after %.10g (value %d)",
                       key, v[i], v[i - 1], (int)i);
  }
  return HEV_OK;
}

static int check_user_arrays(const hev__ice_params *p, hev__err *err) {
  int st;
  int any = p->map_speed_rpm || p->map_torque_Nm || p->map_fuel_g_per_s;
  if (any) {
    if (!(p->map_speed_rpm && p->map_torque_Nm && p->map_fuel_g_per_s))
      return hev__fail(err, HEV_ERR_INCONSISTENT, "ice.fuel_map: give %s, %s and %s together", HEV__ICE_KEY_MAP_SPEED,
                       HEV__ICE_KEY_MAP_TORQUE, HEV__ICE_KEY_MAP_FUEL);
    if ((st = check_axis(HEV__ICE_KEY_MAP_SPEED, p->map_speed_rpm, p->n_speed, 1, err))) return st;
    if ((st = check_axis(HEV__ICE_KEY_MAP_TORQUE, p->map_torque_Nm, p->n_torque, 0, err))) return st;
    for (int32_t i = 0; i < p->n_speed; i++)
      for (int32_t j = 0; j < p->n_torque; j++) {
        double f = p->map_fuel_g_per_s[(size_t)i * (size_t)p->n_torque + (size_t)j];
        if (!(isfinite(f) && f >= 0.0))
          return hev__fail(err, HEV_ERR_RANGE,
                           "%s: value %d (%.10g rpm, %.10g N*m) must be finite and >= 0, got %.10g",
                           HEV__ICE_KEY_MAP_FUEL, (int)(i * p->n_torque + j), p->map_speed_rpm[i],
                           p->map_torque_Nm[j], f);
        /* More torque never needs less fuel: a falling row would extrapolate
         * to zero fuel at positive power. */
        double prev = j > 0 ? p->map_fuel_g_per_s[(size_t)i * (size_t)p->n_torque + (size_t)j - 1] : f;
        if (f < prev)
          return hev__fail(err, HEV_ERR_INCONSISTENT,
                           "%s: value %d must not be below the value at the next lower torque at %.10g rpm "
                           "(fuel may not fall as torque rises), got %.10g after %.10g",
                           HEV__ICE_KEY_MAP_FUEL, (int)(i * p->n_torque + j), p->map_speed_rpm[i], f, prev);
      }
  }
  if (p->full_load_speed_rpm || p->full_load_torque_Nm) {
    if (!(p->full_load_speed_rpm && p->full_load_torque_Nm))
      return hev__fail(err, HEV_ERR_INCONSISTENT, "ice.full_load: give %s and %s together", HEV__ICE_KEY_FL_SPEED,
                       HEV__ICE_KEY_FL_TORQUE);
    if ((st = check_axis(HEV__ICE_KEY_FL_SPEED, p->full_load_speed_rpm, p->n_full_load, 1, err))) return st;
    for (int32_t i = 0; i < p->n_full_load; i++)
      if (!(isfinite(p->full_load_torque_Nm[i]) && p->full_load_torque_Nm[i] >= 0.0))
        return hev__fail(err, HEV_ERR_RANGE, "%s: value %d must be finite and >= 0, got %.10g", HEV__ICE_KEY_FL_TORQUE,
                         (int)i, p->full_load_torque_Nm[i]);
  }
  return HEV_OK;
}

/* ------------------------------------------------------------ building */

/* Linear interpolation in a table x[] (strictly increasing), clamped. */
static double interp_clamped(const double *x, const double *y, int32_t n, double v) {
  if (v <= x[0]) return y[0];
  for (int32_t k = 1; k < n; k++)
    if (v <= x[k]) return y[k - 1] + (v - x[k - 1]) / (x[k] - x[k - 1]) * (y[k] - y[k - 1]);
  return y[n - 1];
}

/* Default full-load curve (section 4): the CO2MPAS normalised curve, power
 * fraction vs n_norm = (n - n_idle) / (n_rated - n_idle), divided by its
 * maximum (0.995868 at n_norm = 1 for positive ignition, 1 for compression
 * ignition), so that P(n_rated) = P_rated exactly; n_norm clamped to the
 * table's range. */
static int default_full_load(hev__ice *ice, const hev__ice_params *p, hev__err *err) {
  static const char name[] = "engines/co2mpas_normalized_full_load_curve";
  const hev__table *t = hev__table_find(name);
  if (!t) return src_fail(err, name, "missing");
  int32_t cx = hev__table_col(t, "n_norm");
  int32_t cy = hev__table_col(t, p->family == HEV__ICE_DIESEL ? "power_frac_compression_ignition"
                                                              : "power_frac_positive_ignition");
  if (cx < 0 || cy < 0 || t->nrows < 2) return src_fail(err, name, "bad columns");
  double y_max = 0.0;
  for (int32_t k = 0; k < t->nrows; k++) y_max = hev__fmax(y_max, t->data[(size_t)k * (size_t)t->ncols + (size_t)cy]);
  if (!(y_max > 0.0)) return src_fail(err, name, "no positive power");
  for (int32_t i = 0; i < ice->n_speed; i++) {
    double w = ice->speed0_radps + i * ice->dspeed_radps;
    double nn = (w - ice->idle_speed_radps) / (ice->rated_speed_radps - ice->idle_speed_radps);
    double x0 = t->data[cx], x1 = t->data[(size_t)(t->nrows - 1) * (size_t)t->ncols + (size_t)cx];
    nn = hev__fmin(hev__fmax(nn, x0), x1);
    double y = t->data[cy];
    for (int32_t k = 1; k < t->nrows; k++) {
      const double *r0 = t->data + (size_t)(k - 1) * (size_t)t->ncols, *r1 = r0 + t->ncols;
      if (nn <= r1[cx]) {
        y = r0[cy] + (nn - r0[cx]) / (r1[cx] - r0[cx]) * (r1[cy] - r0[cy]);
        break;
      }
    }
    ice->full_load_Nm[i] = y / y_max * ice->rated_power_W / w;
  }
  return HEV_OK;
}

/* User fuel map at (rpm, T): bilinear inside, the last cells extended
 * linearly in torque (Willans), fuel per revolution held constant outside
 * the speed range (section 7). */
static double user_fuel(const hev__ice_params *p, double rpm, double T) {
  const double *s = p->map_speed_rpm, *t = p->map_torque_Nm, *f = p->map_fuel_g_per_s;
  int32_t ns = p->n_speed, nt = p->n_torque;
  double scale = 1.0;
  if (rpm < s[0]) {
    scale = rpm / s[0];
    rpm = s[0];
  } else if (rpm > s[ns - 1]) {
    scale = rpm / s[ns - 1];
    rpm = s[ns - 1];
  }
  int32_t i = 0, j = 0;
  while (i < ns - 2 && s[i + 1] <= rpm) i++;
  while (j < nt - 2 && t[j + 1] <= T) j++;
  double a = (rpm - s[i]) / (s[i + 1] - s[i]), b = (T - t[j]) / (t[j + 1] - t[j]);
  const double *r0 = f + (size_t)i * (size_t)nt, *r1 = r0 + nt;
  double v0 = r0[j] + b * (r0[j + 1] - r0[j]), v1 = r1[j] + b * (r1[j + 1] - r1[j]);
  double v = (v0 + a * (v1 - v0)) * scale;
  return v > 0.0 ? v : 0.0;
}

/* Highest brake efficiency over the grid nodes inside the full-load region
 * (T > 0, T <= T_max (1 + FL_TOL), omega <= max speed), and where. */
static double grid_peak(hev__ice *ice, int set_location) {
  double best = 0.0;
  for (int32_t i = 0; i < ice->n_speed; i++) {
    double w = ice->speed0_radps + i * ice->dspeed_radps;
    if (w > ice->max_speed_radps * (1.0 + FL_TOL)) break;
    for (int32_t j = 0; j < ice->n_torque; j++) {
      double T = ice->torque0_Nm + j * ice->dtorque_Nm, F = ice->fuel_g_per_s[(size_t)i * (size_t)ice->n_torque + (size_t)j];
      if (!(T > 0.0 && T <= ice->full_load_Nm[i] * (1.0 + FL_TOL) && F > 0.0)) continue;
      double e = T * w / (F * ice->lhv_J_per_g);
      if (e > best) {
        best = e;
        if (set_location) {
          ice->peak_speed_radps = w;
          ice->peak_torque_Nm = T;
        }
      }
    }
  }
  return best;
}

/* Drag torque at node i of a user map: the zero of the Willans line through
 * the grid's first two torque columns, bounded (section 7). */
static double user_drag(const hev__ice *ice, int32_t i, double T_rated) {
  const double *row = ice->fuel_g_per_s + (size_t)i * (size_t)ice->n_torque;
  double hi = hev__fmin(ice->torque0_Nm, 0.0), lo = hi + DRAG_MIN_REL * T_rated;
  double slope = (row[1] - row[0]) * ice->inv_dtorque;
  if (!(row[0] > 0.0)) return hi;
  if (!(slope > 0.0)) return lo;
  return hev__fmin(hev__fmax(ice->torque0_Nm - row[0] / slope, lo), hi);
}

static int build_default_map(hev__ice *ice, const hev__ice_params *p, hev__err *err) {
  src_view src[MAX_FAMILY];
  int32_t m = 0, st;
  for (int32_t q = 0; q < N_SOURCES; q++) {
    if (k_sources[q].family != p->family || m == MAX_FAMILY) continue;
    if ((st = src_open(&src[m], &k_sources[q], err))) return st;
    m++;
  }
  if (m == 0) return hev__fail(err, HEV_ERR_UNSUPPORTED, "%s: no default map for family %d", HEV__ICE_KEY_FAMILY,
                               (int)p->family);
  /* Scaling (section 1): T_fuel = psi(n / n_r, T / T_r) * T_r / eta_pk with
   * T_r = P / omega_r; Pfuel = T_fuel * omega; fuel = Pfuel / LHV. */
  double T_r = ice->rated_power_W / ice->rated_speed_radps;
  for (int32_t i = 0; i < ice->n_speed; i++) {
    double w = ice->speed0_radps + i * ice->dspeed_radps;
    fam_at f;
    fam_prepare(&f, src, m, w / ice->rated_speed_radps);
    double k = T_r * w / (p->peak_efficiency * ice->lhv_J_per_g);
    double *row = ice->fuel_g_per_s + (size_t)i * (size_t)ice->n_torque;
    for (int32_t j = 0; j < ice->n_torque; j++) {
      double psi = fam_psi(&f, (ice->torque0_Nm + j * ice->dtorque_Nm) / T_r);
      row[j] = psi > 0.0 ? psi * k : 0.0;
    }
    /* Drag (section 4): zero of the family's Willans line at T = 0. */
    double psi0 = fam_psi(&f, 0.0), d = psi0 > 0.0 ? -psi0 / fam_slope(&f) : DRAG_MAX_REL;
    ice->drag_Nm[i] = hev__fmin(hev__fmax(d, DRAG_MIN_REL), DRAG_MAX_REL) * T_r;
  }
  /* Renormalise on the built engine's own full-load region so that the
   * peak is exactly the parameter (section 1). */
  double peak = grid_peak(ice, 0);
  if (!(peak > 0.0)) return hev__fail(err, HEV_ERR_INCONSISTENT, "ice: default map has no point under full load");
  double c = peak / p->peak_efficiency;
  size_t n = (size_t)ice->n_speed * (size_t)ice->n_torque;
  for (size_t q = 0; q < n; q++) ice->fuel_g_per_s[q] *= c;
  return HEV_OK;
}

static int build_user_map(hev__ice *ice, const hev__ice_params *p, hev__err *err) {
  double T_r = ice->rated_power_W / ice->rated_speed_radps;
  /* Brake efficiency at every user point under full load must be < 1:
   * catches g/h or kg/s given as g/s, or a wrong heating value. */
  for (int32_t i = 0; i < p->n_speed; i++) {
    double rpm = p->map_speed_rpm[i];
    if (!(rpm > 0.0)) continue;
    double tmax = hev__ice_max_torque(ice, rpm * RPM);
    for (int32_t j = 0; j < p->n_torque; j++) {
      double T = p->map_torque_Nm[j], F = p->map_fuel_g_per_s[(size_t)i * (size_t)p->n_torque + (size_t)j];
      if (!(T > 0.0 && T <= tmax * (1.0 + FL_TOL))) continue;
      if (!(T * rpm * RPM < F * ice->lhv_J_per_g))
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "%s: %.10g g/s at %.10g rpm, %.10g N*m gives a brake efficiency of %.4g (>= 1) with "
                         "%s %.10g J/g; check the units",
                         HEV__ICE_KEY_MAP_FUEL, F, rpm, T, F > 0.0 ? T * rpm * RPM / (F * ice->lhv_J_per_g) : INFINITY,
                         HEV__ICE_KEY_LHV, ice->lhv_J_per_g);
    }
  }
  for (int32_t i = 0; i < ice->n_speed; i++) {
    double rpm = (ice->speed0_radps + i * ice->dspeed_radps) / RPM;
    double *row = ice->fuel_g_per_s + (size_t)i * (size_t)ice->n_torque;
    for (int32_t j = 0; j < ice->n_torque; j++) row[j] = user_fuel(p, rpm, ice->torque0_Nm + j * ice->dtorque_Nm);
    ice->drag_Nm[i] = user_drag(ice, i, T_r);
  }
  /* The same rule on the resampled grid, where the map is interpolated and
   * extrapolated: every node under full load must burn more than it gives. */
  for (int32_t i = 0; i < ice->n_speed; i++) {
    double w = ice->speed0_radps + i * ice->dspeed_radps;
    double tmax = hev__ice_max_torque(ice, w);
    const double *row = ice->fuel_g_per_s + (size_t)i * (size_t)ice->n_torque;
    for (int32_t j = 0; j < ice->n_torque; j++) {
      double T = ice->torque0_Nm + j * ice->dtorque_Nm;
      if (!(T > 0.0 && T <= tmax * (1.0 + FL_TOL))) continue;
      if (!(T * w < row[j] * ice->lhv_J_per_g))
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "%s: interpolated or extended to %.10g rpm, %.10g N*m the map gives %.10g g/s, a brake "
                         "efficiency of %.4g (>= 1); give points up to the full-load curve",
                         HEV__ICE_KEY_MAP_FUEL, w / RPM, T, row[j],
                         row[j] > 0.0 ? T * w / (row[j] * ice->lhv_J_per_g) : INFINITY);
    }
  }
  return HEV_OK;
}

/* Each row's lower convex hull over the torque nodes (ice->torque_nodes). */
static void build_hulls(hev__ice *ice) {
  int32_t nt = ice->n_torque;
  for (int32_t j = 0; j < nt; j++) ice->torque_nodes[j] = ice->torque0_Nm + j * ice->dtorque_Nm;
  for (int32_t i = 0; i < ice->n_speed; i++) {
    int32_t *h = ice->hull + (size_t)i * (size_t)(nt + 1);
    h[0] = hev__lower_hull(ice->torque_nodes, ice->fuel_g_per_s + (size_t)i * (size_t)nt, nt, h + 1);
  }
}

double hev__ice_row_floor(const hev__ice *ice, int32_t i, double m) {
  const int32_t *h = ice->hull + (size_t)i * (size_t)(ice->n_torque + 1);
  return hev__hull_least(ice->torque_nodes, ice->fuel_g_per_s + (size_t)i * (size_t)ice->n_torque, h + 1, h[0], m);
}

int hev__ice_build(hev__ice *ice, const hev__ice_params *p, const hev__alloc *a, hev__err *err) {
  if (!ice) return hev__fail(err, HEV_ERR_ARG, "ice: NULL engine");
  memset(ice, 0, sizeof *ice);
  if (!p || !a) return hev__fail(err, HEV_ERR_ARG, "ice: NULL parameters or allocator");
  int st;
  if ((st = check_params(p, err)) || (st = check_user_arrays(p, err))) return st;

  ice->family = p->family;
  ice->user_map = p->map_fuel_g_per_s != NULL;
  ice->user_full_load = p->full_load_torque_Nm != NULL;
  ice->idle_speed_radps = p->idle_speed_rpm * RPM;
  ice->rated_speed_radps = p->rated_speed_rpm * RPM;
  ice->max_speed_radps = p->max_speed_rpm * RPM;
  ice->rated_power_W = p->rated_power_W;
  ice->lhv_J_per_g = p->lhv_J_per_g;
  ice->rated_speed_rpm = p->rated_speed_rpm;
  ice->idle_speed_rpm = p->idle_speed_rpm;
  ice->max_speed_rpm = p->max_speed_rpm;
  ice->scaled_to = p->peak_efficiency;

  /* Speed axis (section 5): uniform from idle, with the rated speed on a
   * node, to the first node at or above the maximum speed. A rated speed
   * closer to idle than one grid step is not put on a node: that would
   * shrink the step, and the grid would grow without bound. */
  double span = ice->max_speed_radps - ice->idle_speed_radps;
  double k_raw = GRID_INTERVALS * (ice->rated_speed_radps - ice->idle_speed_radps) / span;
  double k_r = k_raw < 1.0 ? 1.0 : floor(k_raw + 0.5);
  ice->speed0_radps = ice->idle_speed_radps;
  ice->dspeed_radps = k_raw < 1.0 ? span / GRID_INTERVALS : (ice->rated_speed_radps - ice->idle_speed_radps) / k_r;
  ice->inv_dspeed = 1.0 / ice->dspeed_radps;
  ice->n_speed = (int32_t)ceil(span / ice->dspeed_radps - 1e-9) + 1;
  if (ice->n_speed < (int32_t)k_r + 1) ice->n_speed = (int32_t)k_r + 1;
  ice->n_torque = N_TORQUE;

  size_t ns = (size_t)ice->n_speed, nt = (size_t)ice->n_torque;
  /* the doubles (the torque nodes last), then the hulls' int32 (two to a double) */
  double *block = hev__calloc(a, ns * (nt + 2) + nt + (ns * (nt + 1) + 1) / 2, sizeof *block);
  if (!block) return hev__fail(err, HEV_ERR_NOMEM, "ice: out of memory for the engine maps");
  ice->full_load_Nm = block; /* one allocation: full_load_Nm owns the block */
  ice->drag_Nm = block + ns;
  ice->fuel_g_per_s = block + 2 * ns;
  ice->torque_nodes = block + ns * (nt + 2);
  ice->hull = (int32_t *)(void *)(block + ns * (nt + 2) + nt);

  /* Full-load curve. */
  if (ice->user_full_load) {
    double p_max = 0.0;
    for (int32_t i = 0; i < ice->n_speed; i++) {
      double w = ice->speed0_radps + i * ice->dspeed_radps;
      ice->full_load_Nm[i] = interp_clamped(p->full_load_speed_rpm, p->full_load_torque_Nm, p->n_full_load, w / RPM);
      if (w <= ice->max_speed_radps * (1.0 + FL_TOL)) p_max = hev__fmax(p_max, ice->full_load_Nm[i] * w);
    }
    if (!(fabs(p_max / ice->rated_power_W - 1.0) <= USER_POWER_TOL)) {
      st = hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%s: gives a maximum power of %.10g kW between idle and maximum speed, more than 5 %% from "
                     "%s (%.10g)",
                     HEV__ICE_KEY_FL_TORQUE, p_max / 1000.0, HEV__ICE_KEY_POWER, ice->rated_power_W / 1000.0);
      goto fail;
    }
  } else if ((st = default_full_load(ice, p, err))) {
    goto fail;
  }

  /* Torque axis (section 5): from the map's lowest torque (0 for the
   * default maps; below it the Willans segment is analytic) to the highest
   * full-load (or user map) torque. */
  double t_top = 0.0;
  for (int32_t i = 0; i < ice->n_speed; i++) t_top = hev__fmax(t_top, ice->full_load_Nm[i]);
  if (ice->user_map) {
    ice->torque0_Nm = p->map_torque_Nm[0];
    t_top = hev__fmax(t_top, p->map_torque_Nm[p->n_torque - 1]);
  }
  if (!(t_top > ice->torque0_Nm)) {
    st = hev__fail(err, HEV_ERR_INCONSISTENT, "ice: full-load torque (%.10g N*m) is not above the map's lowest torque",
                   t_top);
    goto fail;
  }
  ice->dtorque_Nm = (t_top - ice->torque0_Nm) / (double)(ice->n_torque - 1);
  ice->inv_dtorque = 1.0 / ice->dtorque_Nm;

  if ((st = ice->user_map ? build_user_map(ice, p, err) : build_default_map(ice, p, err))) goto fail;
  ice->peak_efficiency = grid_peak(ice, 1);
  build_hulls(ice);
  return HEV_OK;

fail:
  hev__ice_free(ice, a);
  return st;
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

int hev__ice_built_from(const hev__ice *ice, const hev__ice_params *p) {
  /* every parameter hev__ice_build reads */
  return ice->full_load_Nm && !ice->user_map && !ice->user_full_load && !p->map_fuel_g_per_s && !p->map_speed_rpm &&
         !p->map_torque_Nm && !p->full_load_speed_rpm && !p->full_load_torque_Nm && ice->family == p->family &&
         same_bits(ice->rated_power_W, p->rated_power_W) && same_bits(ice->rated_speed_rpm, p->rated_speed_rpm) &&
         same_bits(ice->idle_speed_rpm, p->idle_speed_rpm) && same_bits(ice->max_speed_rpm, p->max_speed_rpm) &&
         same_bits(ice->scaled_to, p->peak_efficiency) && same_bits(ice->lhv_J_per_g, p->lhv_J_per_g);
}

void hev__ice_free(hev__ice *ice, const hev__alloc *a) {
  if (!ice) return;
  if (a) hev__free(a, ice->full_load_Nm);
  memset(ice, 0, sizeof *ice);
}

/* ------------------------------------------------------------ look-ups */

/* Speed index and weight; speeds clamped to [idle, max] (NaN -> idle). */
static inline int32_t speed_cell(const hev__ice *ice, double w, double *a) {
  double x = (hev__fmin(hev__fmax(w, ice->speed0_radps), ice->max_speed_radps) - ice->speed0_radps) * ice->inv_dspeed;
  int32_t i = (int32_t)x; /* 0 <= x <= n_speed - 1 since max speed <= the last node */
  if (i > ice->n_speed - 2) i = ice->n_speed - 2;
  *a = x - i;
  return i;
}

double hev__ice_max_torque(const hev__ice *ice, double w_radps) {
  double a;
  int32_t i = speed_cell(ice, w_radps, &a);
  return ice->full_load_Nm[i] + a * (ice->full_load_Nm[i + 1] - ice->full_load_Nm[i]);
}

double hev__ice_drag_torque(const hev__ice *ice, double w_radps) {
  double a;
  int32_t i = speed_cell(ice, w_radps, &a);
  return ice->drag_Nm[i] + a * (ice->drag_Nm[i + 1] - ice->drag_Nm[i]);
}

static inline void row_at(const hev__ice *ice, double w_radps, hev__ice_row *row) {
  double a;
  int32_t i = speed_cell(ice, w_radps, &a);
  row->lo = ice->fuel_g_per_s + (size_t)i * (size_t)ice->n_torque;
  row->hi = row->lo + ice->n_torque;
  row->i = i;
  row->a = a;
  row->drag_Nm = ice->drag_Nm[i] + a * (ice->drag_Nm[i + 1] - ice->drag_Nm[i]);
  row->fuel_lo_g_per_s = row->lo[0] + a * (row->hi[0] - row->lo[0]);
  row->willans_span_Nm = ice->torque0_Nm - row->drag_Nm;
}

void hev__ice_row_at(const hev__ice *ice, double w_radps, hev__ice_row *row) { row_at(ice, w_radps, row); }


double hev__ice_fuel_rate(const hev__ice *ice, double w_radps, double T_Nm) {
  hev__ice_row row;
  row_at(ice, w_radps, &row);
  return hev__ice_row_fuel(ice, &row, T_Nm);
}
