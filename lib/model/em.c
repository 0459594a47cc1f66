/* Electric machine: validation, the default normalised efficiency map
 * (averaged from public maps, rescaled by base speed and maximum torque,
 * its loss level scaled to the peak efficiency), user maps, the full-load
 * curve and the uniform-grid look-ups of eq. 1.
 * Equations and choices: docs/model/em.md (section numbers below).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "model/em.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "data/grid.h"

#define PI 3.14159265358979323846
#define RPM (PI / 30.0) /* rad/s per rpm */

/* Grids (section 5): 100 speed intervals from 0 to the maximum speed,
 * 100 torque intervals per quadrant. */
#define SPEED_INTERVALS 100
#define TORQUE_HALF HEV__EM_TORQUE_HALF
#define N_TORQUE (2 * TORQUE_HALF + 1)
/* Relative tolerance of the speed and torque limits (of max speed, max torque). */
#define FEAS_TOL HEV__EM_FEAS_TOL
/* Grid efficiencies are at least this (section 5). */
#define EFF_FLOOR HEV__EM_EFF_FLOOR
/* Bounds of the scalar parameters (the spec's ranges are tighter). */
#define POWER_MAX_W 1e7
#define TORQUE_MAX_NM 1e5
#define SPEED_MAX_RPM 1e5
#define REDUCTION_MIN 1e-3
#define REDUCTION_MAX 1e3
#define SPEED_RATIO_MAX 100.0 /* max speed / base speed */
#define USER_AXIS_MAX 4096

/* ---------------------------------------------------------- source maps */

/* The public maps behind the default map (lib/data/motors/README.md,
 * docs/model/em.md section 3): permanent-magnet machines only. */
static const char *const k_sources[] = {
    "motors/advisor_MC_PM49",      "motors/advisor_MC_PM58",      "motors/advisor_MC_PM25",
    "motors/advisor_MC_PRIUS_JPN", "motors/advisor_GC_PRIUS_JPN",
};
#define N_SOURCES ((int32_t)(sizeof k_sources / sizeof k_sources[0]))

/* A source map read in place from its embedded long-format table
 * (speed-major, complete grid; checked by src_open). Only its motoring
 * quadrant is used: speed rows i0..i1 (0 < rpm <= the end of the torque
 * limit curve) and torque columns j0..nt-1 (T > 0). */
typedef struct src_view {
  hev__grid_view map;  /* speed_rpm x torque_Nm -> efficiency */
  hev__curve_view lim; /* torque limits: nodes l0..l1 (rpm >= 0, torque > 0) */
  int32_t nt;
  int32_t i0, i1, j0;
  int32_t l0, l1;
  double w_b, T_max;   /* base speed P_max / T_max (rad/s), maximum torque */
  double n_max, n_lo, t_lo; /* normalised speed range end, first measured speed and torque */
  double lambda_min;   /* 1 / (own peak efficiency) - 1 */
} src_view;

static double sv_rpm(const src_view *s, int32_t i) { return hev__grid_x(&s->map, i); }
static double sv_T(const src_view *s, int32_t j) { return hev__grid_y(&s->map, j); }
static double sv_E(const src_view *s, int32_t i, int32_t j) { return hev__grid_v(&s->map, i, j); }
static double sv_lim_rpm(const src_view *s, int32_t k) { return hev__curve_x(&s->lim, k); }
static double sv_lim_T(const src_view *s, int32_t k) { return hev__curve_y(&s->lim, k); }

/* The source's full-load torque at rpm (linear, clamped to its nodes). */
static double sv_tfl_abs(const src_view *s, double rpm) {
  if (rpm <= sv_lim_rpm(s, s->l0)) return sv_lim_T(s, s->l0);
  for (int32_t k = s->l0 + 1; k <= s->l1; k++) {
    double r1 = sv_lim_rpm(s, k);
    if (rpm <= r1) {
      double r0 = sv_lim_rpm(s, k - 1), a = (rpm - r0) / (r1 - r0);
      return sv_lim_T(s, k - 1) + a * (sv_lim_T(s, k) - sv_lim_T(s, k - 1));
    }
  }
  return sv_lim_T(s, s->l1);
}

static int src_fail(hev__err *err, const char *name, const char *what) {
  return hev__fail(err, HEV_ERR_UNSUPPORTED, "em: embedded table %s: %s", name, what);
}

static int src_open(src_view *s, const char *base, hev__err *err) {
  char name[128];
  memset(s, 0, sizeof *s);
  const char *why;
  snprintf(name, sizeof name, "%s_eff_map", base);
  if (hev__grid_view_open(&s->map, name, "speed_rpm", "torque_Nm", "efficiency", 0.0, 1.0, &why))
    return src_fail(err, name, why);
  s->nt = s->map.ny;
  int32_t ns = s->map.nx, nt = s->map.ny;
  snprintf(name, sizeof name, "%s_torque_limits", base);
  if (hev__curve_view_open(&s->lim, name, "speed_rpm", "max_torque_Nm", &why)) return src_fail(err, name, why);
  int32_t nl = s->lim.n;
  /* Nodes at rpm >= 0 up to the last with a positive torque (MC_PM58 ends
   * with 0 N*m at 4000 rpm; GC_PRIUS_JPN also lists negative speeds). */
  s->l0 = 0;
  while (s->l0 < nl && sv_lim_rpm(s, s->l0) < 0.0) s->l0++;
  s->l1 = nl - 1;
  while (s->l1 > s->l0 && !(sv_lim_T(s, s->l1) > 0.0)) s->l1--;
  if (s->l1 - s->l0 < 1) return src_fail(err, name, "fewer than 2 nodes with rpm >= 0 and torque > 0");
  double p_max = 0.0;
  for (int32_t k = s->l0; k <= s->l1; k++) {
    if (k > s->l0 && !(sv_lim_rpm(s, k) > sv_lim_rpm(s, k - 1))) return src_fail(err, name, "speeds not increasing");
    if (!(sv_lim_T(s, k) > 0.0)) return src_fail(err, name, "a torque limit is not positive");
    s->T_max = hev__fmax(s->T_max, sv_lim_T(s, k));
    p_max = hev__fmax(p_max, sv_lim_rpm(s, k) * RPM * sv_lim_T(s, k));
  }
  if (!(p_max > 0.0)) return src_fail(err, name, "no positive power");
  s->w_b = p_max / s->T_max;
  /* Measured rows and columns of the motoring quadrant. */
  double rpm_end = sv_lim_rpm(s, s->l1);
  s->i0 = 0;
  while (s->i0 < ns && !(sv_rpm(s, s->i0) > 0.0)) s->i0++;
  s->i1 = ns - 1;
  while (s->i1 >= 0 && sv_rpm(s, s->i1) > rpm_end * (1.0 + 1e-12)) s->i1--;
  s->j0 = 0;
  while (s->j0 < nt && !(sv_T(s, s->j0) > 0.0)) s->j0++;
  if (s->i1 - s->i0 < 1 || nt - 1 - s->j0 < 1) return src_fail(err, base, "fewer than 2 x 2 motoring points");
  s->n_max = sv_rpm(s, s->i1) * RPM / s->w_b;
  s->n_lo = sv_rpm(s, s->i0) * RPM / s->w_b;
  s->t_lo = sv_T(s, s->j0) / s->T_max;
  /* Own peak inside its full-load curve (section 3). */
  double eta = 0.0;
  for (int32_t i = s->i0; i <= s->i1; i++) {
    double tfl = sv_tfl_abs(s, sv_rpm(s, i)) * (1.0 + 1e-9);
    for (int32_t j = s->j0; j < nt; j++)
      if (sv_T(s, j) <= tfl) eta = hev__fmax(eta, sv_E(s, i, j));
  }
  if (!(eta > 0.0 && eta < 1.0)) return src_fail(err, name, "own peak efficiency not in (0, 1)");
  s->lambda_min = 1.0 / eta - 1.0;
  return HEV_OK;
}

/* One source at one normalised speed n > 0 (section 3): the speed clamped
 * to the source's range, its row and weight, and its full-load torque. */
typedef struct src_at {
  double nc, n1, a, tfl; /* clamped speed, speed read (>= first row), weight, t_fl(nc) */
  int32_t i;
} src_at;

static void src_prepare(const src_view *s, double n, src_at *r) {
  r->nc = hev__fmin(n, s->n_max);
  r->n1 = hev__fmax(r->nc, s->n_lo);
  double rpm = r->n1 * s->w_b / RPM;
  int32_t i = s->i0;
  while (i < s->i1 - 1 && sv_rpm(s, i + 1) <= rpm) i++;
  r->i = i;
  double r0 = sv_rpm(s, i), r1 = sv_rpm(s, i + 1);
  r->a = hev__fmin(hev__fmax((rpm - r0) / (r1 - r0), 0.0), 1.0);
  r->tfl = sv_tfl_abs(s, r->nc * s->w_b / RPM) / s->T_max;
}

/* Normalised loss ratio l_s(n, t) = lambda_s(n, t) / lambda_s,min with
 * lambda = 1/eta - 1 = loss / output power (section 3, eqs. 3-4): torque
 * clamped to the source's full-load curve; below its first measured speed
 * or torque the LOSS is held (lambda scales as n1 t1 / (n t)). t > 0. */
static double src_ell(const src_view *s, const src_at *r, double t) {
  double tc = hev__fmin(t, r->tfl), t1 = hev__fmax(tc, s->t_lo);
  double T = t1 * s->T_max;
  int32_t j = s->j0;
  while (j < s->nt - 2 && sv_T(s, j + 1) <= T) j++;
  double T0 = sv_T(s, j), T1 = sv_T(s, j + 1);
  double b = hev__fmin(hev__fmax((T - T0) / (T1 - T0), 0.0), 1.0);
  double e0 = sv_E(s, r->i, j) + b * (sv_E(s, r->i, j + 1) - sv_E(s, r->i, j));
  double e1 = sv_E(s, r->i + 1, j) + b * (sv_E(s, r->i + 1, j + 1) - sv_E(s, r->i + 1, j));
  double e = e0 + r->a * (e1 - e0);
  double lambda = (1.0 / e - 1.0) * (r->n1 * t1) / (r->nc * tc);
  return lambda / s->lambda_min;
}

/* --------------------------------------------------------- validation */

static const char *prefix_of(const hev__em_params *p) { return p->key_prefix ? p->key_prefix : "em"; }

static int bad_scalar(hev__err *err, const char *prefix, const char *key, const char *rule, double v) {
  return hev__fail(err, HEV_ERR_RANGE, "%s%s: must be %s, got %.10g", prefix, key, rule, v);
}

/* A user axis: n values, finite, strictly increasing, >= 0 if nonneg. */
static int check_axis(const char *prefix, const char *key, const double *v, int32_t n, int nonneg, hev__err *err) {
  if (n < 2 || n > USER_AXIS_MAX)
    return hev__fail(err, HEV_ERR_RANGE, "%s%s: needs 2 to %d values, got %d", prefix, key, USER_AXIS_MAX, (int)n);
  for (int32_t i = 0; i < n; i++) {
    if (!isfinite(v[i]) || (nonneg && v[i] < 0.0))
      return hev__fail(err, HEV_ERR_RANGE, "%s%s: value %d must be finite%s, got %.10g", prefix, key, (int)i,
                       nonneg ? " and >= 0" : "", v[i]);
    if (i > 0 && !(v[i] > v[i - 1]))
      return hev__fail(err, HEV_ERR_RANGE, "%s%s: must be strictly increasing, got %.10g after %.10g (value %d)",
                       prefix, key, v[i], v[i - 1], (int)i);
  }
  return HEV_OK;
}

static int check_user_map(const hev__em_params *p, hev__err *err) {
  const char *k = prefix_of(p);
  int any = p->map_speed_rpm || p->map_torque_Nm || p->map_efficiency;
  if (!any) return HEV_OK;
  if (!(p->map_speed_rpm && p->map_torque_Nm && p->map_efficiency))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s.map: give %s%s, %s%s and %s%s together (missing %s%s)", k, k,
                     HEV__EM_KEY_MAP_SPEED, k, HEV__EM_KEY_MAP_TORQUE, k, HEV__EM_KEY_MAP_EFF, k,
                     !p->map_speed_rpm    ? HEV__EM_KEY_MAP_SPEED
                     : !p->map_torque_Nm  ? HEV__EM_KEY_MAP_TORQUE
                                          : HEV__EM_KEY_MAP_EFF);
  int st;
  if ((st = check_axis(k, HEV__EM_KEY_MAP_SPEED, p->map_speed_rpm, p->n_speed, 1, err))) return st;
  if ((st = check_axis(k, HEV__EM_KEY_MAP_TORQUE, p->map_torque_Nm, p->n_torque, 0, err))) return st;
  if (!(p->map_torque_Nm[p->n_torque - 1] > 0.0))
    return hev__fail(err, HEV_ERR_RANGE,
                     "%s%s: must reach positive (motoring) torques, got %.10g at most (a map of torques >= 0 is "
                     "mirrored for generating)",
                     k, HEV__EM_KEY_MAP_TORQUE, p->map_torque_Nm[p->n_torque - 1]);
  int32_t n = p->n_speed * p->n_torque;
  if (p->n_efficiency != 0 && p->n_efficiency != n)
    return hev__fail(err, HEV_ERR_RANGE, "%s%s: needs %d x %d = %d values (%s%s x %s%s), got %d", k,
                     HEV__EM_KEY_MAP_EFF, (int)p->n_speed, (int)p->n_torque, (int)n, k, HEV__EM_KEY_MAP_SPEED, k,
                     HEV__EM_KEY_MAP_TORQUE, (int)p->n_efficiency);
  for (int32_t i = 0; i < p->n_speed; i++)
    for (int32_t j = 0; j < p->n_torque; j++) {
      double e = p->map_efficiency[(size_t)i * (size_t)p->n_torque + (size_t)j];
      if (!(e > 0.0 && e <= 1.0))
        return hev__fail(err, HEV_ERR_RANGE, "%s%s: value %d (%.10g rpm, %.10g N*m) must be in (0, 1], got %.10g", k,
                         HEV__EM_KEY_MAP_EFF, (int)(i * p->n_torque + j), p->map_speed_rpm[i], p->map_torque_Nm[j],
                         e);
    }
  return HEV_OK;
}

int hev__em_check(const hev__em_params *p, hev__err *err) {
  if (!p) return hev__fail(err, HEV_ERR_ARG, "em: NULL parameters");
  const char *k = prefix_of(p);
  if (!(isfinite(p->rated_power_W) && p->rated_power_W > 0.0 && p->rated_power_W <= POWER_MAX_W))
    return bad_scalar(err, k, HEV__EM_KEY_POWER, "finite, > 0 and at most 10000 kW", p->rated_power_W / 1000.0);
  if (!(isfinite(p->max_torque_Nm) && p->max_torque_Nm > 0.0 && p->max_torque_Nm <= TORQUE_MAX_NM))
    return bad_scalar(err, k, HEV__EM_KEY_TORQUE, "finite, > 0 and at most 100000 N*m", p->max_torque_Nm);
  if (!(isfinite(p->max_speed_rpm) && p->max_speed_rpm > 0.0 && p->max_speed_rpm <= SPEED_MAX_RPM))
    return bad_scalar(err, k, HEV__EM_KEY_SPEED, "finite, > 0 and at most 100000 rpm", p->max_speed_rpm);
  if (!(p->reduction >= REDUCTION_MIN && p->reduction <= REDUCTION_MAX))
    return bad_scalar(err, k, HEV__EM_KEY_REDUCTION, "within [0.001, 1000]", p->reduction);
  if (!(p->coupling_efficiency > 0.0 && p->coupling_efficiency <= 1.0))
    return bad_scalar(err, k, HEV__EM_KEY_COUPLING, "within (0, 1]", p->coupling_efficiency);
  if (!(isfinite(p->max_motor_power_W) && p->max_motor_power_W > 0.0))
    return bad_scalar(err, k, HEV__EM_KEY_MOTOR_POWER, "finite and > 0 kW", p->max_motor_power_W / 1000.0);
  if (!(isfinite(p->max_generator_power_W) && p->max_generator_power_W > 0.0))
    return bad_scalar(err, k, HEV__EM_KEY_GEN_POWER, "finite and > 0 kW (a magnitude)",
                      p->max_generator_power_W / 1000.0);
  if (!(p->peak_efficiency > 0.0 && p->peak_efficiency < 1.0))
    return bad_scalar(err, k, HEV__EM_KEY_PEAK, "within (0, 1)", p->peak_efficiency);
  if (!(p->max_motor_power_W <= p->rated_power_W * (1.0 + 1e-12)))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s%s: must be at most %s%s (%.10g), got %.10g", k,
                     HEV__EM_KEY_MOTOR_POWER, k, HEV__EM_KEY_POWER, p->rated_power_W / 1000.0,
                     p->max_motor_power_W / 1000.0);
  if (!(p->max_generator_power_W <= p->rated_power_W * (1.0 + 1e-12)))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s%s: must be at most %s%s (%.10g), got %.10g", k,
                     HEV__EM_KEY_GEN_POWER, k, HEV__EM_KEY_POWER, p->rated_power_W / 1000.0,
                     p->max_generator_power_W / 1000.0);
  double base_rpm = p->rated_power_W / p->max_torque_Nm / RPM;
  if (!(p->max_speed_rpm > base_rpm))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%s%s: must be above the base speed %s%s / %s%s (%.10g rpm), got %.10g", k, HEV__EM_KEY_SPEED,
                     k, HEV__EM_KEY_POWER, k, HEV__EM_KEY_TORQUE, base_rpm, p->max_speed_rpm);
  if (!(p->max_speed_rpm <= SPEED_RATIO_MAX * base_rpm))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%s%s: must be at most 100 times the base speed %s%s / %s%s (%.10g rpm), got %.10g; check "
                     "the units of %s%s",
                     k, HEV__EM_KEY_SPEED, k, HEV__EM_KEY_POWER, k, HEV__EM_KEY_TORQUE, base_rpm, p->max_speed_rpm,
                     k, HEV__EM_KEY_TORQUE);
  return check_user_map(p, err);
}

/* ------------------------------------------------------------ building */

static double node_w(const hev__em *em, int32_t i) { return i * em->dspeed_radps; }
static double node_T(const hev__em *em, int32_t j) { return (j - TORQUE_HALF) * em->dtorque_Nm; }
static double *cell(hev__em *em, int32_t i, int32_t j) {
  return em->efficiency + (size_t)i * (size_t)em->n_torque + (size_t)j;
}

/* Full-load torque at rated power, the envelope of the map (section 4). */
static double envelope(const hev__em *em, double w) {
  return w > 0.0 ? hev__fmin(em->max_torque_Nm, em->rated_power_W / w) : em->max_torque_Nm;
}
static int in_envelope(const hev__em *em, int32_t i, int32_t j) {
  double w = node_w(em, i), T = fabs(node_T(em, j));
  return w <= em->max_speed_radps * (1.0 + FEAS_TOL) && T <= envelope(em, w) * (1.0 + FEAS_TOL);
}

/* Default map (section 3): the mean normalised loss ratio of the sources
 * at (n, t) = (w / w_b, T / T_max), scaled so that the lowest value inside
 * the envelope gives peak_efficiency (eq. 6), mirrored for generating. */
static int build_default_map(hev__em *em, const hev__em_params *p, hev__err *err) {
  src_view src[N_SOURCES];
  src_at at[N_SOURCES];
  int st;
  for (int32_t q = 0; q < N_SOURCES; q++)
    if ((st = src_open(&src[q], k_sources[q], err))) return st;
  /* Mean normalised loss ratio at every node with w > 0 and T > 0, kept in
   * the efficiency array for now. */
  for (int32_t i = 1; i < em->n_speed; i++) {
    double n = node_w(em, i) / em->base_speed_radps;
    for (int32_t q = 0; q < N_SOURCES; q++) src_prepare(&src[q], n, &at[q]);
    for (int32_t j = TORQUE_HALF + 1; j < em->n_torque; j++) {
      double t = node_T(em, j) / em->max_torque_Nm, sum = 0.0;
      for (int32_t q = 0; q < N_SOURCES; q++) sum += src_ell(&src[q], &at[q], t);
      *cell(em, i, j) = sum / N_SOURCES;
    }
  }
  /* The lines w = 0 and T = 0 (P_mech = 0 there) copy their neighbours. */
  for (int32_t j = TORQUE_HALF + 1; j < em->n_torque; j++) *cell(em, 0, j) = *cell(em, 1, j);
  for (int32_t i = 0; i < em->n_speed; i++) *cell(em, i, TORQUE_HALF) = *cell(em, i, TORQUE_HALF + 1);
  /* Lowest loss ratio inside the envelope. */
  double l_min = INFINITY;
  int32_t i_pk = 1, j_pk = TORQUE_HALF + 1;
  for (int32_t i = 1; i < em->n_speed; i++)
    for (int32_t j = TORQUE_HALF + 1; j < em->n_torque; j++)
      if (in_envelope(em, i, j) && *cell(em, i, j) < l_min) {
        l_min = *cell(em, i, j);
        i_pk = i;
        j_pk = j;
      }
  if (!(l_min > 0.0 && isfinite(l_min)))
    return hev__fail(err, HEV_ERR_UNSUPPORTED, "em: default map has no finite loss ratio in its envelope");
  /* eq. 6: lambda = lambda_pk * l / l_min, eta = 1 / (1 + lambda). */
  double eta_pk = p->peak_efficiency, lambda_pk = 1.0 / eta_pk - 1.0;
  for (int32_t i = 0; i < em->n_speed; i++)
    for (int32_t j = TORQUE_HALF; j < em->n_torque; j++) {
      double *c = cell(em, i, j);
      double e = 1.0 / (1.0 + lambda_pk * hev__fmax(*c / l_min, 1.0));
      *c = hev__fmax(hev__fmin(e, eta_pk), EFF_FLOOR);
    }
  *cell(em, i_pk, j_pk) = eta_pk;
  for (int32_t i = 0; i < em->n_speed; i++)
    for (int32_t k = 1; k <= TORQUE_HALF; k++) *cell(em, i, TORQUE_HALF - k) = *cell(em, i, TORQUE_HALF + k);
  em->mirrored = 1;
  return HEV_OK;
}

/* User map at (rpm, T): bilinear, clamped to the axes (section 7). */
static double user_eff(const hev__em_params *p, int mirrored, double rpm, double T) {
  const double *s = p->map_speed_rpm, *t = p->map_torque_Nm, *f = p->map_efficiency;
  int32_t ns = p->n_speed, nt = p->n_torque;
  if (mirrored) T = fabs(T);
  rpm = hev__fmin(hev__fmax(rpm, s[0]), s[ns - 1]);
  T = hev__fmin(hev__fmax(T, t[0]), t[nt - 1]);
  int32_t i = 0, j = 0;
  while (i < ns - 2 && s[i + 1] <= rpm) i++;
  while (j < nt - 2 && t[j + 1] <= T) j++;
  double a = (rpm - s[i]) / (s[i + 1] - s[i]), b = (T - t[j]) / (t[j + 1] - t[j]);
  const double *r0 = f + (size_t)i * (size_t)nt, *r1 = r0 + nt;
  double v0 = r0[j] + b * (r0[j + 1] - r0[j]), v1 = r1[j] + b * (r1[j + 1] - r1[j]);
  return v0 + a * (v1 - v0);
}

static void build_user_map(hev__em *em, const hev__em_params *p) {
  em->user_map = 1;
  em->mirrored = p->map_torque_Nm[0] >= 0.0;
  for (int32_t i = 0; i < em->n_speed; i++)
    for (int32_t j = 0; j < em->n_torque; j++) {
      double e = user_eff(p, em->mirrored, node_w(em, i) / RPM, node_T(em, j));
      *cell(em, i, j) = hev__fmax(hev__fmin(e, 1.0), EFF_FLOOR);
    }
}

int hev__em_build(hev__em *em, const hev__em_params *p, const hev__alloc *a, hev__err *err) {
  if (!em) return hev__fail(err, HEV_ERR_ARG, "em: NULL machine");
  memset(em, 0, sizeof *em);
  if (!p || !a) return hev__fail(err, HEV_ERR_ARG, "em: NULL parameters or allocator");
  int st;
  if ((st = hev__em_check(p, err))) return st;

  em->rated_power_W = p->rated_power_W;
  em->max_torque_Nm = p->max_torque_Nm;
  em->max_speed_rpm = p->max_speed_rpm;
  em->scaled_to = p->map_efficiency ? 0.0 : p->peak_efficiency;
  em->base_speed_radps = p->rated_power_W / p->max_torque_Nm;
  em->max_speed_radps = p->max_speed_rpm * RPM;
  em->reduction = p->reduction;
  em->coupling_efficiency = p->coupling_efficiency;
  em->shaft_motor_k = 1.0 / (p->reduction * p->coupling_efficiency);
  em->shaft_gen_k = p->coupling_efficiency / p->reduction;
  em->max_motor_power_W = p->max_motor_power_W;
  em->max_generator_power_W = p->max_generator_power_W;

  /* Speed axis (section 5): w_i = i dw, 0 .. max speed in 100 intervals
   * (the full-load curve is analytic, no node needs to sit on the base speed). */
  em->n_speed = SPEED_INTERVALS + 1;
  em->dspeed_radps = em->max_speed_radps / SPEED_INTERVALS;
  em->inv_dspeed = 1.0 / em->dspeed_radps;
  /* Torque axis: T_j = (j - 100) dT, dT = max torque / 100, T = 0 on node 100. */
  em->n_torque = N_TORQUE;
  em->dtorque_Nm = em->max_torque_Nm / TORQUE_HALF;
  em->inv_dtorque = 1.0 / em->dtorque_Nm;

  em->efficiency = hev__calloc(a, (size_t)em->n_speed * (size_t)em->n_torque, sizeof *em->efficiency);
  if (!em->efficiency) {
    memset(em, 0, sizeof *em);
    return hev__fail(err, HEV_ERR_NOMEM, "%s: out of memory for the efficiency map", prefix_of(p));
  }
  if (p->map_efficiency) {
    build_user_map(em, p);
  } else if ((st = build_default_map(em, p, err))) {
    hev__em_free(em, a);
    return st;
  }
  /* Peak: highest node inside the envelope (section 6). */
  em->peak_efficiency = 0.0;
  for (int32_t i = em->n_speed - 1; i >= 0; i--) /* on ties: higher speed, motoring half */
    for (int32_t j = em->n_torque - 1; j >= 0; j--)
      if (in_envelope(em, i, j) && *cell(em, i, j) > em->peak_efficiency) {
        em->peak_efficiency = *cell(em, i, j);
        em->peak_speed_radps = node_w(em, i);
        em->peak_torque_Nm = node_T(em, j);
      }
  return HEV_OK;
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

int hev__em_built_from(const hev__em *em, const hev__em_params *p) {
  /* every parameter hev__em_build reads but the messages' key_prefix */
  return em->efficiency && !em->user_map && !p->map_efficiency && !p->map_speed_rpm && !p->map_torque_Nm &&
         same_bits(em->rated_power_W, p->rated_power_W) && same_bits(em->max_torque_Nm, p->max_torque_Nm) &&
         same_bits(em->max_speed_rpm, p->max_speed_rpm) && same_bits(em->reduction, p->reduction) &&
         same_bits(em->coupling_efficiency, p->coupling_efficiency) &&
         same_bits(em->max_motor_power_W, p->max_motor_power_W) &&
         same_bits(em->max_generator_power_W, p->max_generator_power_W) && same_bits(em->scaled_to, p->peak_efficiency);
}

void hev__em_free(hev__em *em, const hev__alloc *a) {
  if (!em) return;
  if (a) hev__free(a, em->efficiency);
  memset(em, 0, sizeof *em);
}

/* ------------------------------------------------- default peak efficiency */

/* FASTSim's motor sizing rule (section 8): the efficiency curve of a
 * machine of P kW is f (large + (0.95 - max large)) + (1 - f) small,
 * f = clip((P - 7.5) / (75 - 7.5), 0, 1), over the power-fraction table;
 * the peak is its maximum (linear interpolation peaks on a node). */
#define FASTSIM_SMALL_KW 7.5
#define FASTSIM_LARGE_KW 75.0
#define FASTSIM_MODERN_MAX 0.95

double hev__em_default_peak_efficiency(double rated_power_W) {
  double kw = rated_power_W / 1000.0;
  double f = (kw - FASTSIM_SMALL_KW) / (FASTSIM_LARGE_KW - FASTSIM_SMALL_KW);
  f = f > 0.0 ? (f < 1.0 ? f : 1.0) : 0.0; /* NaN -> 0 */
  const hev__table *t = hev__table_find("motors/fastsim_mc_eff_vs_power_fraction");
  int32_t cl = t ? hev__table_col(t, "large_baseline_eff") : -1;
  int32_t cs = t ? hev__table_col(t, "small_baseline_eff") : -1;
  if (!t || cl < 0 || cs < 0 || t->nrows < 1) /* a build defect; the closed form of the shipped table */
    return 0.93 + 0.02 * f;
  double large_max = 0.0;
  for (int32_t k = 0; k < t->nrows; k++) large_max = hev__fmax(large_max, t->data[(size_t)k * (size_t)t->ncols + (size_t)cl]);
  double best = 0.0;
  for (int32_t k = 0; k < t->nrows; k++) {
    const double *row = t->data + (size_t)k * (size_t)t->ncols;
    best = hev__fmax(best, f * (row[cl] + (FASTSIM_MODERN_MAX - large_max)) + (1.0 - f) * row[cs]);
  }
  return best;
}

/* ------------------------------------------------------------ look-ups */

static double speed_limit(const hev__em *em) { return em->max_speed_radps * (1.0 + FEAS_TOL); }

double hev__em_max_motor_torque(const hev__em *em, double w_radps) {
  double aw = fabs(w_radps);
  if (!(aw <= speed_limit(em))) return 0.0; /* also NaN */
  return hev__fmin(em->max_torque_Nm, em->max_motor_power_W / aw); /* aw = 0: max torque */
}

double hev__em_max_generator_torque(const hev__em *em, double w_radps) {
  double aw = fabs(w_radps);
  if (!(aw <= speed_limit(em))) return 0.0;
  return -hev__fmin(em->max_torque_Nm, em->max_generator_power_W / aw);
}

void hev__em_torque_range(const hev__em *em, double w_radps, double *T_lo_Nm, double *T_hi_Nm) {
  double mot = hev__em_max_motor_torque(em, w_radps), gen = hev__em_max_generator_torque(em, w_radps);
  double lo = w_radps < 0.0 ? -mot : gen, hi = w_radps < 0.0 ? -gen : mot;
  if (T_lo_Nm) *T_lo_Nm = lo;
  if (T_hi_Nm) *T_hi_Nm = hi;
}

int hev__em_turns(const hev__em *em, double w_radps) {
  return isfinite(w_radps) && fabs(w_radps) <= speed_limit(em);
}

int hev__em_feasible(const hev__em *em, double w_radps, double T_Nm) {
  if (!(isfinite(w_radps) && isfinite(T_Nm))) return 0;
  double lo, hi, tol = FEAS_TOL * em->max_torque_Nm;
  if (!(fabs(w_radps) <= speed_limit(em))) return 0;
  hev__em_torque_range(em, w_radps, &lo, &hi);
  return T_Nm <= hi + tol && T_Nm >= lo - tol;
}

/* Section 5: (|w|, T sign(w)), clamped to the grid (NaN -> 0), bilinear. */
double hev__em_efficiency(const hev__em *em, double w_radps, double T_Nm) {
  if (w_radps < 0.0) {
    w_radps = -w_radps;
    T_Nm = -T_Nm;
  }
  double x = hev__fmin(hev__fmin(hev__fmax(w_radps, 0.0), em->max_speed_radps) * em->inv_dspeed, (double)(em->n_speed - 1));
  int32_t i = (int32_t)x;
  if (i > em->n_speed - 2) i = em->n_speed - 2;
  double a = x - i;
  double y = hev__fmin(hev__fmax(T_Nm * em->inv_dtorque + TORQUE_HALF, 0.0), (double)(em->n_torque - 1));
  int32_t j = (int32_t)y;
  if (j > em->n_torque - 2) j = em->n_torque - 2;
  double b = y - j;
  const double *r0 = em->efficiency + (size_t)i * (size_t)em->n_torque + (size_t)j, *r1 = r0 + em->n_torque;
  double v0 = r0[0] + b * (r0[1] - r0[0]), v1 = r1[0] + b * (r1[1] - r1[0]);
  double e = v0 + a * (v1 - v0);
  return e < 1.0 ? (e > EFF_FLOOR ? e : EFF_FLOOR) : 1.0;
}

/* Eq. 1 with the sign of the mechanical power (section 2). */
double hev__em_electric_power(const hev__em *em, double w_radps, double T_Nm) {
  double P = w_radps * T_Nm;
  if (!(P > 0.0 || P < 0.0)) return 0.0; /* 0 and NaN */
  double eta = hev__em_efficiency(em, w_radps, T_Nm);
  double P_el = P > 0.0 ? P / eta : P * eta;
  return isfinite(P_el) ? P_el : 0.0;
}

void hev__em_row_at_limits(const hev__em *em, double w_radps, double mot, double gen, hev__em_row *row) {
  double w = w_radps < 0.0 ? -w_radps : w_radps; /* section 5: the map at (|w|, T sign(w)) */
  /* fmin(fmin(fmax(w, 0), max speed) * inv_dspeed, n_speed - 1): NaN and
   * -0 read as +0 as fmax gives them, then nothing is NaN */
  double x = hev__fmin(hev__fmin(w > 0.0 ? w : 0.0, em->max_speed_radps) * em->inv_dspeed,
                         (double)(em->n_speed - 1));
  int32_t i = (int32_t)x;
  if (i > em->n_speed - 2) i = em->n_speed - 2;
  row->lo = em->efficiency + (size_t)i * (size_t)em->n_torque;
  row->hi = row->lo + em->n_torque;
  row->a = x - i;
  row->flip = w_radps < 0.0;
  row->k_torque = row->flip ? -em->inv_dtorque : em->inv_dtorque; /* (-T) k = T (-k) exactly */
  row->w = w_radps;
  /* hev__em_torque_range from the full-load torques */
  double tol = FEAS_TOL * em->max_torque_Nm;
  double lo = w_radps < 0.0 ? -mot : gen, hi = w_radps < 0.0 ? -gen : mot;
  row->t_lo = lo - tol;
  row->t_hi = hi + tol;
  row->speed_ok = isfinite(w_radps) && fabs(w_radps) <= speed_limit(em);
}

void hev__em_row_at(const hev__em *em, double w_radps, hev__em_row *row) {
  hev__em_row_at_limits(em, w_radps, hev__em_max_motor_torque(em, w_radps), hev__em_max_generator_torque(em, w_radps),
                        row);
}

/* Section 1: power-consistent reduction, coupling losses in the direction
 * of power flow. */
void hev__em_from_shaft(const hev__em *em, double w_shaft, double T_shaft, double *w_machine,
                        double *T_machine) {
  double r = em->reduction, eta = em->coupling_efficiency, P = w_shaft * T_shaft;
  int motoring = P > 0.0 || (w_shaft == 0.0 && T_shaft > 0.0);
  if (w_machine) *w_machine = r * w_shaft;
  if (T_machine) *T_machine = motoring ? T_shaft / (r * eta) : T_shaft * eta / r;
}
