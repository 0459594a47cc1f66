/* Fitting an ICE fuel map (lib/calibrate/ice_map.h, docs/calibration.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "calibrate/ice_map.h"

#include <math.h>
#include <string.h>

#include "calibrate/normal.h"

void hev__fitted_map_free(const hev__alloc *a, hev__fitted_map *map) {
  hev__free(a, map->speed_rpm);
  memset(map, 0, sizeof *map);
}

/* Samples: finite, speed and fuel >= 0, and a brake efficiency an engine
 * can have. */
static int check_samples(int64_t n, const double *w, const double *t, const double *f, double lhv, hev__err *err) {
  for (int64_t k = 0; k < n; k++) {
    const char *bad = !isfinite(w[k]) ? "speed_rpm" : !isfinite(t[k]) ? "torque_Nm" : !isfinite(f[k]) ? "fuel_g_per_s" : NULL;
    if (bad)
      return hev__fail(err, HEV_ERR_RANGE, "sample %lld: %s must be a finite number, got %g", (long long)k + 1, bad,
                       bad[0] == 's' ? w[k] : bad[0] == 't' ? t[k] : f[k]);
    if (w[k] < 0.0) return hev__fail(err, HEV_ERR_RANGE, "sample %lld: speed_rpm must be >= 0, got %g", (long long)k + 1, w[k]);
    if (f[k] < 0.0)
      return hev__fail(err, HEV_ERR_RANGE, "sample %lld: fuel_g_per_s must be >= 0, got %g", (long long)k + 1, f[k]);
    double brake_W = t[k] * w[k] * (3.14159265358979323846 / 30.0), fuel_W = f[k] * lhv;
    if (brake_W > 0.0 && fuel_W == 0.0)
      return hev__fail(err, HEV_ERR_RANGE,
                       "sample %lld: brake power %g kW (torque_Nm x speed_rpm) with no fuel (fuel_g_per_s 0): an "
                       "engine giving power burns fuel; a motored or fuel-cut point has torque <= 0",
                       (long long)k + 1, brake_W / 1000.0);
    if (brake_W > 0.0 && brake_W >= HEV__FIT_MAX_EFFICIENCY * fuel_W)
      return hev__fail(err, HEV_ERR_RANGE,
                       "sample %lld: brake power %g kW (torque_Nm x speed_rpm) is %.3g of the fuel power %g kW: no "
                       "engine reaches %g; are the units right (fuel in g/s, speed in rpm, torque in N*m)?",
                       (long long)k + 1, brake_W / 1000.0, brake_W / fuel_W, fuel_W / 1000.0,
                       HEV__FIT_MAX_EFFICIENCY);
  }
  return HEV_OK;
}

int hev__fit_available(void) { return HEVSIM_HAVE_KLU; }

/* The grid cell of x on an axis of m nodes from lo with step h, and the
 * weight of its upper node. */
static int32_t cell_of(double x, double lo, double h, int32_t m, double *wt) {
  double u = h > 0.0 ? (x - lo) / h : 0.0;
  int32_t c = (int32_t)u;
  if (c < 0) c = 0;
  if (c > m - 2) c = m - 2;
  *wt = u - c;
  return c;
}

/* Node (i, j) couples with the nodes at most 2 away in each direction:
 * every term of the fit (a sample's cell, a second difference) stays within. */
typedef struct grid {
  int32_t ns, nt;
} grid;

static int32_t rows_of(void *user, int32_t c, int *out) {
  const grid *g = user;
  int32_t i = c / g->nt, j = c % g->nt, k = 0;
  for (int32_t di = -2; di <= 2; di++)
    for (int32_t dj = -2; dj <= 2; dj++)
      if (i + di >= 0 && i + di < g->ns && j + dj >= 0 && j + dj < g->nt) out[k++] = (i + di) * g->nt + j + dj;
  return k;
}

int hev__fit_ice_map(const hev__alloc *a, int64_t n, const double *w, const double *t, const double *f,
                     int32_t ns, int32_t nt, double smoothness, double lhv, hev__fitted_map *map,
                     hev_fit_report *rep, hev__err *err) {
  memset(map, 0, sizeof *map);
  int st = check_samples(n, w, t, f, lhv, err);
  if (st) return st;
  int32_t nn = ns * nt;
  if (n < nn)
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%lld samples are too few for a %d x %d grid: give at least %d (one per node), or a coarser grid",
                     (long long)n, (int)ns, (int)nt, (int)nn);
  double w_lo = w[0], w_hi = w[0], t_lo = t[0], t_hi = t[0];
  for (int64_t k = 1; k < n; k++) {
    w_lo = fmin(w_lo, w[k]), w_hi = fmax(w_hi, w[k]);
    t_lo = fmin(t_lo, t[k]), t_hi = fmax(t_hi, t[k]);
  }
  if (!(w_hi - w_lo > 0.01 * w_hi))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "speed_rpm: the samples span %g to %g rpm: no excitation in speed to fit a map over", w_lo, w_hi);
  if (!(t_hi - t_lo > 0.01 * fmax(fabs(t_hi), fabs(t_lo))))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "torque_Nm: the samples span %g to %g N*m: no excitation in torque to fit a map over", t_lo, t_hi);
  double hw = (w_hi - w_lo) / (ns - 1), ht = (t_hi - t_lo) / (nt - 1);

  /* one allocation: axes, values, cell counts */
  size_t n_cells = (size_t)(ns - 1) * (nt - 1);
  char *mem = hev__calloc(a, 1, sizeof(double) * ((size_t)ns + nt + nn) + sizeof(int32_t) * n_cells);
  if (!mem) return hev__fail(err, HEV_ERR_NOMEM, "out of memory fitting a %d x %d map", (int)ns, (int)nt);
  map->n_speed = ns, map->n_torque = nt;
  map->speed_rpm = (double *)(void *)mem;
  map->torque_Nm = map->speed_rpm + ns;
  map->fuel_g_per_s = map->torque_Nm + nt;
  int32_t *count = (int32_t *)(void *)(map->fuel_g_per_s + nn);
  for (int32_t i = 0; i < ns; i++) map->speed_rpm[i] = w_lo + hw * i;
  for (int32_t j = 0; j < nt; j++) map->torque_Nm[j] = t_lo + ht * j;
  map->speed_rpm[ns - 1] = w_hi, map->torque_Nm[nt - 1] = t_hi;
  grid g = {ns, nt};
  hev__normal m;
  if ((st = hev__normal_init(&m, a, nn, 25, rows_of, &g, err))) {
    hev__fitted_map_free(a, map);
    return st;
  }

  /* the data: each sample bilinear in its cell (the model's interpolation) */
  for (int64_t k = 0; k < n; k++) {
    double a_w, a_t;
    int32_t ci = cell_of(w[k], w_lo, hw, ns, &a_w), cj = cell_of(t[k], t_lo, ht, nt, &a_t);
    count[ci * (nt - 1) + cj]++;
    int32_t node[4] = {ci * nt + cj, (ci + 1) * nt + cj, ci * nt + cj + 1, (ci + 1) * nt + cj + 1};
    double wt[4] = {(1 - a_w) * (1 - a_t), a_w * (1 - a_t), (1 - a_w) * a_t, a_w * a_t};
    hev__normal_row(&m, node, wt, 4, f[k], 1.0);
  }
  /* the smoothness penalty: second differences along speed and along torque,
   * weighted by the samples per node so that it does not fade with more data */
  double lambda = smoothness * (double)n / (double)nn;
  static const double d2[3] = {1.0, -2.0, 1.0}, d1[2] = {1.0, -1.0};
  for (int32_t i = 0; i < ns; i++)
    for (int32_t j = 0; j < nt; j++) {
      if (i > 0 && i < ns - 1) {
        int32_t node[3] = {(i - 1) * nt + j, i * nt + j, (i + 1) * nt + j};
        hev__normal_row(&m, node, d2, 3, 0.0, lambda);
      }
      if (j > 0 && j < nt - 1) {
        int32_t node[3] = {i * nt + j - 1, i * nt + j, i * nt + j + 1};
        hev__normal_row(&m, node, d2, 3, 0.0, lambda);
      }
      /* Second differences leave a map bilinear in the whole grid free; samples
       * on one line (an operating line) then fix only part of it. A first
       * difference of a weight too small to move a fitted node decides the
       * rest: the map is extended flat from the data. */
      if (i + 1 < ns) {
        int32_t node[2] = {i * nt + j, (i + 1) * nt + j};
        hev__normal_row(&m, node, d1, 2, 0.0, HEV__FIT_FLAT_WEIGHT * lambda);
      }
      if (j + 1 < nt) {
        int32_t node[2] = {i * nt + j, i * nt + j + 1};
        hev__normal_row(&m, node, d1, 2, 0.0, HEV__FIT_FLAT_WEIGHT * lambda);
      }
    }
  /* KLU: the normal equations are symmetric positive definite once the
   * penalty ties the nodes without data to their neighbours */
  st = hev__normal_solve(&m, err);
  if (!st) memcpy(map->fuel_g_per_s, m.rhs, sizeof(double) * (size_t)nn);
  hev__normal_free(&m, a);
  if (st) {
    hev__fitted_map_free(a, map);
    return st;
  }

  /* a fuel rate below zero (extrapolated corners) is set to 0, and counted */
  memset(rep, 0, sizeof *rep);
  for (int32_t c = 0; c < nn; c++)
    if (map->fuel_g_per_s[c] < 0.0) map->fuel_g_per_s[c] = 0.0, rep->n_clamped++;
  double ss = 0.0, ss_tot = 0.0, mean = 0.0, max_abs = 0.0;
  for (int64_t k = 0; k < n; k++) mean += f[k];
  mean /= (double)n;
  for (int64_t k = 0; k < n; k++) {
    double a_w, a_t;
    int32_t ci = cell_of(w[k], w_lo, hw, ns, &a_w), cj = cell_of(t[k], t_lo, ht, nt, &a_t);
    const double *x = map->fuel_g_per_s;
    double v0 = x[ci * nt + cj] + a_t * (x[ci * nt + cj + 1] - x[ci * nt + cj]);
    double v1 = x[(ci + 1) * nt + cj] + a_t * (x[(ci + 1) * nt + cj + 1] - x[(ci + 1) * nt + cj]);
    double e = v0 + a_w * (v1 - v0) - f[k];
    ss += e * e, ss_tot += (f[k] - mean) * (f[k] - mean);
    if (fabs(e) > max_abs) max_abs = fabs(e);
  }
  for (size_t c = 0; c < n_cells; c++) rep->n_empty_cells += count[c] == 0;
  rep->n_samples = (int32_t)(n < INT32_MAX ? n : INT32_MAX);
  rep->n_nodes = nn;
  rep->rms_residual = sqrt(ss / (double)n);
  rep->max_abs_residual = max_abs;
  rep->r_squared = ss_tot > 0.0 ? 1.0 - ss / ss_tot : 1.0;
  return HEV_OK;
}
