/* Traction battery: the default cell tables of each chemistry, user tables,
 * validation, the pack built on a uniform SoC grid, and the zero-order
 * equivalent circuit (eqs. 8, A7-A12). Equations and choices:
 * docs/model/battery.md (section numbers below).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "model/battery.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "data/tables.h"

/* Largest user table (the spec allows fewer). */
#define USER_TABLE_MAX 4096
/* Upper bounds of the scalar parameters (the spec's ranges may be tighter). */
#define CELLS_MAX 100000
#define CAPACITY_MAX_AH 1e4
#define R0_FACTOR_MAX 100.0
#define CELL_VOLTAGE_MAX 2000.0 /* a whole pack may be given as one cell */
#define SECONDS_PER_HOUR 3600.0

/* ------------------------------------------------------ chemistry data */

/* Section 6. The source cells, their limits and the embedded tables they
 * come from (lib/data/batteries/README.md). Columns are read by name; a
 * table may hold several temperatures, of which the rows at `temp_C`
 * (column `temp_col`) are used; values are multiplied by `scale` (the
 * NiMH tables are per module of 6 cells in series). */
typedef struct chem_desc {
  hev__battery_chem_info info;
  const char *ocv_table, *ocv_soc_col, *ocv_col;
  const char *r_table, *r_soc_col, *r_dis_col, *r_chg_col;
  const char *temp_col; /* NULL: every row */
  double temp_C;
  double scale; /* per cell = table value * scale (voltage and resistance) */
} chem_desc;

static const chem_desc k_chem[] = {
    {{"nmc", "Samsung 94 Ah prismatic NMC (SimSES, Collath et al. 2024)", 94.0, 2.7, 4.15, 12.0, 5.0, 1.0, 3.68},
     "batteries/simses_NMC_Samsung94Ah_OCV_from_formula", "SOC", "OCV_V",
     "batteries/simses_NMC_Samsung94Ah_Rint", "SOC", "R_DCh", "R_Ch", NULL, 0.0, 1.0},
    {{"lfp", "Sony/Murata US26650FTC1 3.0 Ah cylindrical LFP (SimSES, Naumann 2018)", 3.0, 2.0, 3.6, 9.0, 2.0,
      1.0, 3.2},
     "batteries/simses_CLFP_Sony_US26650_OCV", "SOC", "OCV",
     "batteries/simses_CLFP_Sony_US26650_Rint", "SOC", "R_DCh(T=25)", "R_Ch(T=25)", NULL, 0.0, 1.0},
    {{"nimh", "Panasonic 6.5 Ah spiral-wound NiMH of the Insight / Prius JPN (ADVISOR ESS_NIMH6, NREL HPPC 2001)",
      6.5, 1.0, 1.5, 9.0, 10.0, 0.905, 1.2},
     "batteries/advisor_ESS_NIMH6_module_ocv_r", "soc", "module_ocv_V",
     "batteries/advisor_ESS_NIMH6_module_ocv_r", "soc", "module_r_discharge_ohm", "module_r_charge_ohm",
     "temperature_C", 25.0, 1.0 / 6.0},
};
#define N_CHEM ((int32_t)(sizeof k_chem / sizeof k_chem[0]))

int hev__battery_chemistry_info(int32_t chemistry, hev__battery_chem_info *out) {
  if (!out || chemistry < 0 || chemistry >= N_CHEM) return HEV_ERR_ARG;
  *out = k_chem[chemistry].info;
  return HEV_OK;
}

/* ------------------------------------------------------ table views */

/* A piecewise-linear table read in place: x[k * stride], y[k * stride]
 * for k < n, y multiplied by scale. Constant outside [x_0, x_{n-1}]. */
typedef struct pl_view {
  const double *x, *y;
  int32_t n, stride;
  double scale;
} pl_view;

static double pl_x(const pl_view *v, int32_t k) { return v->x[(size_t)k * (size_t)v->stride]; }
static double pl_y(const pl_view *v, int32_t k) { return v->y[(size_t)k * (size_t)v->stride] * v->scale; }

static double pl_eval(const pl_view *v, double s) {
  if (!(s > pl_x(v, 0))) return pl_y(v, 0);
  if (s >= pl_x(v, v->n - 1)) return pl_y(v, v->n - 1);
  int32_t lo = 0, hi = v->n - 1; /* x_lo < s < x_hi */
  while (hi - lo > 1) {
    int32_t mid = lo + (hi - lo) / 2;
    if (pl_x(v, mid) <= s)
      lo = mid;
    else
      hi = mid;
  }
  double x0 = pl_x(v, lo), x1 = pl_x(v, hi), y0 = pl_y(v, lo), y1 = pl_y(v, hi);
  return y0 + (s - x0) / (x1 - x0) * (y1 - y0);
}

static pl_view pl_user(const double *x, const double *y, int32_t n) {
  pl_view v;
  v.x = x;
  v.y = y;
  v.n = n;
  v.stride = 1;
  v.scale = 1.0;
  return v;
}

/* The tables of one chemistry, checked (a failure is a build defect). */
typedef struct chem_tables {
  pl_view ocv, r_dis, r_chg;
} chem_tables;

static int tab_fail(hev__err *err, const char *name, const char *what) {
  return hev__fail(err, HEV_ERR_UNSUPPORTED, "battery: embedded table %s: %s", name, what);
}

/* Rows of t at temperature d->temp_C (every row without a temperature
 * column): first row and count, which must be contiguous. */
static int tab_rows(const hev__table *t, const chem_desc *d, int32_t *first, int32_t *n, hev__err *err) {
  *first = 0;
  *n = t->nrows;
  if (!d->temp_col) return HEV_OK;
  int32_t ct = hev__table_col(t, d->temp_col);
  if (ct < 0) return tab_fail(err, t->name, "no temperature column");
  int32_t f = -1, m = 0;
  for (int32_t r = 0; r < t->nrows; r++)
    if (t->data[(size_t)r * (size_t)t->ncols + (size_t)ct] == d->temp_C) {
      if (f < 0) f = r;
      if (r != f + m) return tab_fail(err, t->name, "rows of one temperature not contiguous");
      m++;
    }
  if (f < 0) return tab_fail(err, t->name, "no rows at the temperature used");
  *first = f;
  *n = m;
  return HEV_OK;
}

static int tab_view(const chem_desc *d, const char *name, const char *xcol, const char *ycol, pl_view *v,
                    hev__err *err) {
  const hev__table *t = hev__table_find(name);
  if (!t) return tab_fail(err, name, "missing");
  int32_t cx = hev__table_col(t, xcol), cy = hev__table_col(t, ycol);
  if (cx < 0 || cy < 0) return tab_fail(err, name, "missing column");
  int32_t first = 0, n = 0;
  int st = tab_rows(t, d, &first, &n, err);
  if (st) return st;
  if (n < 2) return tab_fail(err, name, "fewer than 2 rows");
  const double *row0 = t->data + (size_t)first * (size_t)t->ncols;
  v->x = row0 + cx;
  v->y = row0 + cy;
  v->n = n;
  v->stride = t->ncols;
  v->scale = d->scale;
  for (int32_t k = 0; k < n; k++) {
    double x = pl_x(v, k), y = pl_y(v, k);
    if (!(x >= 0.0 && x <= 1.0) || (k > 0 && !(x > pl_x(v, k - 1))))
      return tab_fail(err, name, "SoC axis not strictly increasing within [0, 1]");
    if (!(y > 0.0) || !isfinite(y)) return tab_fail(err, name, "value not finite and > 0");
  }
  return HEV_OK;
}

static int chem_open(int32_t chemistry, chem_tables *ct, hev__err *err) {
  const chem_desc *d = &k_chem[chemistry];
  int st;
  if ((st = tab_view(d, d->ocv_table, d->ocv_soc_col, d->ocv_col, &ct->ocv, err))) return st;
  if ((st = tab_view(d, d->r_table, d->r_soc_col, d->r_dis_col, &ct->r_dis, err))) return st;
  if ((st = tab_view(d, d->r_table, d->r_soc_col, d->r_chg_col, &ct->r_chg, err))) return st;
  for (int32_t k = 1; k < ct->ocv.n; k++)
    if (pl_y(&ct->ocv, k) < pl_y(&ct->ocv, k - 1)) return tab_fail(err, d->ocv_table, "OCV decreases with SoC");
  return HEV_OK;
}

/* ------------------------------------------------------ validation */

/* Section 8. The parameters with the defaults resolved. */
typedef struct resolved {
  const char *kp; /* key prefix */
  pl_view ocv, r_dis, r_chg;
  int user_ocv, user_r0;
  double eta_c, v_min, v_max, i_dis, i_chg;
} resolved;

static int range_fail(hev__err *err, const char *kp, const char *key, const char *rule, double v) {
  return hev__fail(err, HEV_ERR_RANGE, "%s.%s: must be %s, got %.10g", kp, key, rule, v);
}

/* A user SoC axis: 2..USER_TABLE_MAX values, finite, within [0, 1],
 * strictly increasing. */
static int check_axis(hev__err *err, const char *kp, const char *key, const double *x, int32_t n) {
  if (n < 2 || n > USER_TABLE_MAX)
    return hev__fail(err, HEV_ERR_RANGE, "%s.%s: needs 2 to %d values, got %d", kp, key, USER_TABLE_MAX, (int)n);
  for (int32_t k = 0; k < n; k++) {
    if (!(x[k] >= 0.0 && x[k] <= 1.0))
      return hev__fail(err, HEV_ERR_RANGE, "%s.%s: value %d must be finite and within [0, 1], got %.10g", kp, key,
                       (int)k, x[k]);
    if (k > 0 && !(x[k] > x[k - 1]))
      return hev__fail(err, HEV_ERR_RANGE, "%s.%s: must be strictly increasing, got %.10g after %.10g (value %d)",
                       kp, key, x[k], x[k - 1], (int)k);
  }
  return HEV_OK;
}

/* User table values: finite and > 0 (and non-decreasing if monotone). */
static int check_values(hev__err *err, const char *kp, const char *key, const double *y, int32_t n, int monotone) {
  for (int32_t k = 0; k < n; k++) {
    if (!(y[k] > 0.0) || !isfinite(y[k]))
      return hev__fail(err, HEV_ERR_RANGE, "%s.%s: value %d must be finite and > 0, got %.10g", kp, key, (int)k,
                       y[k]);
    if (monotone && k > 0 && y[k] < y[k - 1])
      return hev__fail(err, HEV_ERR_RANGE,
                       "%s.%s: must not decrease as SoC rises (the OCV of every supported chemistry rises "
                       "with SoC), got %.10g after %.10g (value %d)",
                       kp, key, y[k], y[k - 1], (int)k);
  }
  return HEV_OK;
}

/* A limit that NAN leaves at its default: finite (or +inf if inf_ok) and > 0. */
static int check_limit(hev__err *err, const char *kp, const char *key, double v, int inf_ok, double scale,
                       const char *rule) {
  if (isnan(v)) return HEV_OK;
  if (v > 0.0 && (isfinite(v) || inf_ok)) return HEV_OK;
  return range_fail(err, kp, key, rule, v * scale);
}

static int resolve(const hev__battery_params *p, resolved *r, hev__err *err) {
  memset(r, 0, sizeof *r);
  if (!p) return hev__fail(err, HEV_ERR_ARG, "battery: NULL parameters");
  const char *kp = p->key_prefix ? p->key_prefix : "battery";
  r->kp = kp;
  int st;
  if (p->chemistry < 0 || p->chemistry >= N_CHEM)
    return hev__fail(err, HEV_ERR_RANGE, "%s.chemistry: must be 0 (nmc), 1 (lfp) or 2 (nimh), got %d", kp,
                     (int)p->chemistry);
  const hev__battery_chem_info *ci = &k_chem[p->chemistry].info;
  if (p->n_series < 1 || p->n_series > CELLS_MAX)
    return hev__fail(err, HEV_ERR_RANGE, "%s.cells_series: must be 1 to %d, got %d", kp, CELLS_MAX,
                     (int)p->n_series);
  if (p->n_parallel < 1 || p->n_parallel > CELLS_MAX)
    return hev__fail(err, HEV_ERR_RANGE, "%s.cells_parallel: must be 1 to %d, got %d", kp, CELLS_MAX,
                     (int)p->n_parallel);
  if (!(p->cell_capacity_Ah > 0.0 && p->cell_capacity_Ah <= CAPACITY_MAX_AH))
    return range_fail(err, kp, "cell_capacity_Ah", "finite, > 0 and <= 10000 Ah", p->cell_capacity_Ah);
  if (!isnan(p->coulombic_efficiency) && !(p->coulombic_efficiency > 0.0 && p->coulombic_efficiency <= 1.0))
    return range_fail(err, kp, "coulombic_efficiency", "in (0, 1]", p->coulombic_efficiency);
  if (!(p->soc_min >= 0.0 && p->soc_min <= 1.0)) return range_fail(err, kp, "soc_min", "in [0, 1]", p->soc_min);
  if (!(p->soc_max >= 0.0 && p->soc_max <= 1.0)) return range_fail(err, kp, "soc_max", "in [0, 1]", p->soc_max);
  if (!(p->soc_min < p->soc_max))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s.soc_min: must be below %s.soc_max (%.10g), got %.10g", kp, kp,
                     p->soc_max, p->soc_min);
  if ((st = check_limit(err, kp, "cell_voltage_min_V", p->cell_voltage_min_V, 0, 1.0, "finite and > 0"))) return st;
  if ((st = check_limit(err, kp, "cell_voltage_max_V", p->cell_voltage_max_V, 0, 1.0, "finite and > 0"))) return st;
  if (p->cell_voltage_min_V > CELL_VOLTAGE_MAX)
    return range_fail(err, kp, "cell_voltage_min_V", "<= 2000 V", p->cell_voltage_min_V);
  if (p->cell_voltage_max_V > CELL_VOLTAGE_MAX)
    return range_fail(err, kp, "cell_voltage_max_V", "<= 2000 V", p->cell_voltage_max_V);
  if ((st = check_limit(err, kp, "cell_current_max_discharge_A", p->cell_current_max_discharge_A, 1, 1.0,
                        "> 0 (or unlimited)")))
    return st;
  if ((st = check_limit(err, kp, "cell_current_max_charge_A", p->cell_current_max_charge_A, 1, 1.0,
                        "> 0 (or unlimited)")))
    return st;
  if (!(p->power_max_discharge_W > 0.0))
    return range_fail(err, kp, "power_max_discharge_kW", "> 0 (or unlimited)", p->power_max_discharge_W / 1000.0);
  if (!(p->power_max_charge_W > 0.0))
    return range_fail(err, kp, "power_max_charge_kW", "> 0 (or unlimited)", p->power_max_charge_W / 1000.0);
  if (!(p->r0_factor > 0.0 && p->r0_factor <= R0_FACTOR_MAX))
    return range_fail(err, kp, "r0_factor", "finite, > 0 and <= 100", p->r0_factor);

  /* Tables: the chemistry's, replaced by the user's where given. */
  chem_tables ct;
  if ((st = chem_open(p->chemistry, &ct, err))) return st;
  r->ocv = ct.ocv;
  r->r_dis = ct.r_dis;
  r->r_chg = ct.r_chg;
  if (p->ocv_soc || p->ocv_V) {
    if (!p->ocv_soc || !p->ocv_V)
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s.ocv: give %s.ocv.soc and %s.ocv.voltage_V together", kp, kp,
                       kp);
    if ((st = check_axis(err, kp, "ocv.soc", p->ocv_soc, p->n_ocv))) return st;
    if ((st = check_values(err, kp, "ocv.voltage_V", p->ocv_V, p->n_ocv, 1))) return st;
    r->ocv = pl_user(p->ocv_soc, p->ocv_V, p->n_ocv);
    r->user_ocv = 1;
  }
  if (p->r0_soc || p->r0_discharge_ohm || p->r0_charge_ohm) {
    if (!p->r0_soc || !p->r0_discharge_ohm)
      return hev__fail(err, HEV_ERR_INCONSISTENT,
                       "%s.r0: give %s.r0.soc and %s.r0.discharge_ohm together (%s.r0.charge_ohm is optional)", kp,
                       kp, kp, kp);
    if ((st = check_axis(err, kp, "r0.soc", p->r0_soc, p->n_r0))) return st;
    if ((st = check_values(err, kp, "r0.discharge_ohm", p->r0_discharge_ohm, p->n_r0, 0))) return st;
    if (p->r0_charge_ohm && (st = check_values(err, kp, "r0.charge_ohm", p->r0_charge_ohm, p->n_r0, 0))) return st;
    r->r_dis = pl_user(p->r0_soc, p->r0_discharge_ohm, p->n_r0);
    r->r_chg = pl_user(p->r0_soc, p->r0_charge_ohm ? p->r0_charge_ohm : p->r0_discharge_ohm, p->n_r0);
    r->user_r0 = 1;
  }

  /* Limits with the defaults resolved (section 7). */
  r->eta_c = isnan(p->coulombic_efficiency) ? ci->coulombic_efficiency : p->coulombic_efficiency;
  r->v_min = isnan(p->cell_voltage_min_V) ? ci->voltage_min_V : p->cell_voltage_min_V;
  r->v_max = isnan(p->cell_voltage_max_V) ? ci->voltage_max_V : p->cell_voltage_max_V;
  r->i_dis = isnan(p->cell_current_max_discharge_A) ? ci->c_rate_discharge * p->cell_capacity_Ah
                                                     : p->cell_current_max_discharge_A;
  r->i_chg =
      isnan(p->cell_current_max_charge_A) ? ci->c_rate_charge * p->cell_capacity_Ah : p->cell_current_max_charge_A;
  if (!(r->v_min < r->v_max))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%s.cell_voltage_min_V: must be below %s.cell_voltage_max_V (%.10g V), got %.10g V", kp, kp,
                     r->v_max, r->v_min);
  double ocv_lo = pl_eval(&r->ocv, p->soc_min), ocv_hi = pl_eval(&r->ocv, p->soc_max);
  if (r->v_min > ocv_lo)
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%s.cell_voltage_min_V: must not exceed the cell OCV at %s.soc_min (%.10g V at SoC %.10g), "
                     "got %.10g V",
                     kp, kp, ocv_lo, p->soc_min, r->v_min);
  if (r->v_max < ocv_hi)
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%s.cell_voltage_max_V: must not be below the cell OCV at %s.soc_max (%.10g V at SoC %.10g), "
                     "got %.10g V",
                     kp, kp, ocv_hi, p->soc_max, r->v_max);
  return HEV_OK;
}

int hev__battery_check(const hev__battery_params *p, hev__err *err) {
  resolved r;
  return resolve(p, &r, err);
}

/* ------------------------------------------------------ build */

int hev__battery_build(hev__battery *b, const hev__battery_params *p, const hev__alloc *a, hev__err *err) {
  if (!b) return hev__fail(err, HEV_ERR_ARG, "battery: NULL battery");
  memset(b, 0, sizeof *b);
  if (!p || !a) return hev__fail(err, HEV_ERR_ARG, "battery: NULL parameters or allocator");
  resolved r;
  int st = resolve(p, &r, err);
  if (st) return st;
  const hev__battery_chem_info *ci = &k_chem[p->chemistry].info;
  const int32_t n = HEV__BATTERY_N_SOC;
  double *block = hev__calloc(a, (size_t)3 * (size_t)n, sizeof(double));
  if (!block) return hev__fail(err, HEV_ERR_NOMEM, "battery: out of memory for the SoC tables");

  double ns = (double)p->n_series, np = (double)p->n_parallel;
  /* Section 5: A7-A10 and the default resistance's capacity scaling. */
  double r_scale = ns / np * p->r0_factor;
  if (!r.user_r0) r_scale *= ci->reference_capacity_Ah / p->cell_capacity_Ah;

  b->n_series = p->n_series;
  b->n_parallel = p->n_parallel;
  b->capacity_As = np * p->cell_capacity_Ah * SECONDS_PER_HOUR;
  b->coulombic_efficiency = r.eta_c;
  b->soc_min = p->soc_min;
  b->soc_max = p->soc_max;
  b->v_min_V = ns * r.v_min;
  b->v_max_V = ns * r.v_max;
  b->i_max_discharge_A = np * r.i_dis;
  b->i_max_charge_A = np * r.i_chg;
  b->p_max_discharge_W = p->power_max_discharge_W;
  b->p_max_charge_W = p->power_max_charge_W;
  {
    const double t = HEV__BATTERY_TOL;
    b->lim_v_lo = b->v_min_V - t * fabs(b->v_min_V), b->lim_v_hi = b->v_max_V + t * fabs(b->v_max_V);
    b->lim_i_lo = -b->i_max_charge_A - t * fabs(-b->i_max_charge_A);
    b->lim_i_hi = b->i_max_discharge_A + t * fabs(b->i_max_discharge_A);
    b->lim_p_lo = -b->p_max_charge_W - t * fabs(-b->p_max_charge_W);
    b->lim_p_hi = b->p_max_discharge_W + t * fabs(b->p_max_discharge_W);
  }
  b->n_soc = n;
  b->inv_dsoc = (double)(n - 1);
  b->dsoc = 1.0 / (double)(n - 1);
  b->ocv_V = block;
  b->r0_dis_ohm = block + n;
  b->r0_chg_ohm = block + 2 * (size_t)n;
  for (int32_t i = 0; i < n; i++) {
    double s = (double)i / (double)(n - 1);
    b->ocv_V[i] = ns * pl_eval(&r.ocv, s);
    b->r0_dis_ohm[i] = r_scale * pl_eval(&r.r_dis, s);
    b->r0_chg_ohm[i] = r_scale * pl_eval(&r.r_chg, s);
    /* Scaling can take a valid cell resistance out of range (a tiny cell
     * capacity, a tiny factor): the pack's must stay finite and > 0. */
    double lo = hev__fmin(b->r0_dis_ohm[i], b->r0_chg_ohm[i]), hi = hev__fmax(b->r0_dis_ohm[i], b->r0_chg_ohm[i]);
    if (!(isfinite(b->ocv_V[i]) && b->ocv_V[i] > 0.0 && isfinite(hi) && lo >= HEV__BATTERY_MIN_R0)) {
      hev__free(a, block);
      memset(b, 0, sizeof *b);
      return hev__fail(err, HEV_ERR_INCONSISTENT,
                       "%s: the pack resistance at SoC %.3g is %.6g ohm with %s.cell_capacity_Ah %.6g, %s.cells_series "
                       "%d, %s.cells_parallel %d and %s.r0_factor %.6g; it must be finite and at least %g ohm",
                       p->key_prefix ? p->key_prefix : "battery", s, lo < HEV__BATTERY_MIN_R0 ? lo : hi,
                       p->key_prefix ? p->key_prefix : "battery", p->cell_capacity_Ah,
                       p->key_prefix ? p->key_prefix : "battery", (int)p->n_series,
                       p->key_prefix ? p->key_prefix : "battery", (int)p->n_parallel,
                       p->key_prefix ? p->key_prefix : "battery", p->r0_factor, HEV__BATTERY_MIN_R0);
    }
  }
  b->chemistry = p->chemistry;
  b->user_ocv = r.user_ocv;
  b->user_r0 = r.user_r0;
  b->cell_capacity_Ah = p->cell_capacity_Ah;
  b->cell_voltage_min_V = r.v_min;
  b->cell_voltage_max_V = r.v_max;
  b->cell_current_max_discharge_A = r.i_dis;
  b->cell_current_max_charge_A = r.i_chg;
  b->r0_scale = r_scale;
  b->r0_temp_factor = 1.0;
  b->energy_full_J = hev__battery_energy_between(b, 0.0, 1.0);
  return HEV_OK;
}

void hev__battery_free(hev__battery *b, const hev__alloc *a) {
  if (!b) return;
  if (a) hev__free(a, b->ocv_V);
  memset(b, 0, sizeof *b);
}

/* ------------------------------------------------------ look-ups */

/* Section 4: grid position of soc, clamped to [0, 1] (NaN to 0). */
static void grid_at(const hev__battery *b, double soc, int32_t *i, double *w) {
  double s = hev__fmin(hev__fmax(soc, 0.0), 1.0); /* fmax(NaN, 0) = 0 */
  double x = s * b->inv_dsoc;
  int32_t k = (int32_t)x;
  if (k > b->n_soc - 2) k = b->n_soc - 2;
  *i = k;
  *w = x - (double)k;
}

static double lerp_at(const double *y, int32_t i, double w) { return y[i] + w * (y[i + 1] - y[i]); }

double hev__battery_ocv(const hev__battery *b, double soc) {
  int32_t i = 0;
  double w = 0.0;
  grid_at(b, soc, &i, &w);
  return lerp_at(b->ocv_V, i, w);
}

void hev__battery_slopes_at(const hev__battery *b, double soc, hev__battery_point *slope) {
  int32_t i = 0;
  double w = 0.0;
  grid_at(b, soc, &i, &w);
  slope->ocv_V = (b->ocv_V[i + 1] - b->ocv_V[i]) * b->inv_dsoc;
  slope->r0_dis_ohm = (b->r0_dis_ohm[i + 1] - b->r0_dis_ohm[i]) * b->inv_dsoc * b->r0_temp_factor;
  slope->r0_chg_ohm = (b->r0_chg_ohm[i + 1] - b->r0_chg_ohm[i]) * b->inv_dsoc * b->r0_temp_factor;
  if (!(soc > 0.0 && soc < 1.0)) slope->ocv_V = slope->r0_dis_ohm = slope->r0_chg_ohm = 0.0; /* held outside */
}

double hev__battery_r0(const hev__battery *b, double soc, double power_W) {
  int32_t i = 0;
  double w = 0.0;
  grid_at(b, soc, &i, &w);
  return lerp_at(power_W >= 0.0 ? b->r0_dis_ohm : b->r0_chg_ohm, i, w) * b->r0_temp_factor;
}

/* ------------------------------------------------------ operating point */

void hev__battery_point_at_factor(const hev__battery *b, double soc, double r0_temp_factor, hev__battery_point *pt) {
  int32_t i = 0;
  double w = 0.0;
  grid_at(b, soc, &i, &w);
  pt->ocv_V = lerp_at(b->ocv_V, i, w);
  pt->r0_dis_ohm = lerp_at(b->r0_dis_ohm, i, w) * r0_temp_factor;
  pt->r0_chg_ohm = lerp_at(b->r0_chg_ohm, i, w) * r0_temp_factor;
}

void hev__battery_point_at(const hev__battery *b, double soc, hev__battery_point *pt) {
  hev__battery_point_at_factor(b, soc, b->r0_temp_factor, pt);
}

void hev__battery_solve(const hev__battery *b, double soc, double power_W, hev__battery_op *op) {
  hev__battery_point pt;
  hev__battery_point_at(b, soc, &pt);
  hev__battery_solve_point(b, &pt, power_W, op);
}

/* ------------------------------------------------------ maximum powers */

double hev__battery_max_discharge_power(const hev__battery *b, double soc, double dt_s) {
  int32_t i = 0;
  double w = 0.0;
  grid_at(b, soc, &i, &w);
  double ocv = lerp_at(b->ocv_V, i, w), r0 = lerp_at(b->r0_dis_ohm, i, w) * b->r0_temp_factor;
  /* Section 7: every limit as a current limit on the physical branch
   * I <= OCV / (2 R0), where P = I (OCV - R0 I) rises with I. */
  double im = ocv / (2.0 * r0);                          /* discriminant */
  im = hev__fmin(im, hev__fmax((ocv - b->v_min_V) / r0, 0.0));      /* V >= V_min */
  im = hev__fmin(im, b->i_max_discharge_A);                   /* I <= I_max */
  if (dt_s > 0.0 && isfinite(dt_s))                      /* SoC(t + dt) >= soc_min */
    im = hev__fmin(im, hev__fmax((soc - b->soc_min) * b->capacity_As / dt_s, 0.0));
  double p = im * (ocv - r0 * im);
  if (b->power_held && dt_s > 0.0 && isfinite(dt_s)) {
    /* The power held over the step draws a current that rises as the OCV
     * falls; at most the current of the window's edge (OCV at soc_min, the
     * larger R0 of the two ends), whose mean over the step must stay within
     * the window's charge. */
    int32_t j = 0;
    double u = 0.0;
    grid_at(b, b->soc_min, &j, &u);
    double ocv_e = lerp_at(b->ocv_V, j, u), r_e = hev__fmax(r0, lerp_at(b->r0_dis_ohm, j, u) * b->r0_temp_factor);
    double iw = hev__fmax((soc - b->soc_min) * b->capacity_As / dt_s, 0.0);
    /* a window current at or beyond the edge's maximum-power current is
     * not reached on the physical branch there: the window does not bind */
    if (iw < ocv_e / (2.0 * r_e)) p = hev__fmin(p, iw * (ocv_e - r_e * iw));
  }
  p = hev__fmin(p, b->p_max_discharge_W);
  return p > 0.0 ? p : 0.0;
}

double hev__battery_max_charge_power(const hev__battery *b, double soc, double dt_s) {
  int32_t i = 0;
  double w = 0.0;
  grid_at(b, soc, &i, &w);
  double ocv = lerp_at(b->ocv_V, i, w), r0 = lerp_at(b->r0_chg_ohm, i, w) * b->r0_temp_factor;
  /* Charging current magnitude J = -I; |P| = J (OCV + R0 J) rises with J. */
  double jm = hev__fmax((b->v_max_V - ocv) / r0, 0.0);        /* V <= V_max */
  jm = hev__fmin(jm, b->i_max_charge_A);                      /* |I| <= I_max */
  if (dt_s > 0.0 && isfinite(dt_s))                      /* SoC(t + dt) <= soc_max */
    jm = hev__fmin(jm, hev__fmax((b->soc_max - soc) * b->capacity_As / (b->coulombic_efficiency * dt_s), 0.0));
  double p = jm * (ocv + r0 * jm);
  p = hev__fmin(p, b->p_max_charge_W);
  return p > 0.0 ? p : 0.0;
}

/* ------------------------------------------------------ SoC and energy */

double hev__battery_soc_after(const hev__battery *b, double soc, double current_A, double dt_s) {
  /* Eq. 8 with I > 0 discharging: the charge stored is eta_c times the
   * charge that flows in; the charge drawn is the charge that flows out. */
  double q = current_A * dt_s;
  if (current_A < 0.0) q *= b->coulombic_efficiency;
  return soc - q / b->capacity_As;
}

/* Integral over grid units x in [u, v], 0 <= u <= v <= n - 1, of the
 * piecewise-linear OCV (section 10). */
static double ocv_integral_grid(const hev__battery *b, double u, double v) {
  const double *y = b->ocv_V;
  int32_t last = b->n_soc - 2;
  int32_t i = (int32_t)u, j = (int32_t)v;
  if (i > last) i = last;
  if (j > last) j = last;
  double fu = lerp_at(y, i, u - (double)i), fv = lerp_at(y, j, v - (double)j);
  if (i == j) return (v - u) * 0.5 * (fu + fv);
  double sum = ((double)(i + 1) - u) * 0.5 * (fu + y[i + 1]);
  for (int32_t k = i + 1; k < j; k++) sum += 0.5 * (y[k] + y[k + 1]);
  sum += (v - (double)j) * 0.5 * (y[j] + fv);
  return sum;
}

double hev__battery_energy_between(const hev__battery *b, double soc_a, double soc_b) {
  if (!isfinite(soc_a) || !isfinite(soc_b)) return 0.0;
  double sign = 1.0;
  if (soc_b < soc_a) {
    double t = soc_a;
    soc_a = soc_b;
    soc_b = t;
    sign = -1.0;
  }
  double top = (double)(b->n_soc - 1);
  double xa = soc_a * b->inv_dsoc, xb = soc_b * b->inv_dsoc;
  double e = 0.0; /* in V * grid units */
  if (xa < 0.0) e += (hev__fmin(xb, 0.0) - xa) * b->ocv_V[0];
  if (xb > top) e += (xb - hev__fmax(xa, top)) * b->ocv_V[b->n_soc - 1];
  double u = hev__fmax(xa, 0.0), v = hev__fmin(xb, top);
  if (v > u) e += ocv_integral_grid(b, u, v);
  return sign * e * b->dsoc * b->capacity_As;
}
