/* Fitting the battery's OCV(SoC) and R0(SoC) for discharge and charge to a
 * measured time series of current and terminal voltage
 * (lib/calibrate/battery_fit.h, docs/calibration.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "calibrate/battery_fit.h"

#include <math.h>
#include <string.h>

#include "calibrate/normal.h"

/* Unknowns: block b (0 OCV, 1 R0 discharge, 2 R0 charge) at SoC node j is
 * b * n + j. A column couples with every block's nodes at most 2 away. */
typedef struct pattern {
  int32_t n;
} pattern;

static int32_t rows_of(void *user, int32_t c, int *out) {
  const pattern *p = user;
  int32_t j = c % p->n, k = 0;
  for (int32_t b = 0; b < 3; b++)
    for (int32_t d = -2; d <= 2; d++)
      if (j + d >= 0 && j + d < p->n) out[k++] = b * p->n + j + d;
  return k;
}

/* The SoC cell of s on the grid lo + h i (i = 0 .. n - 1) and the weight of
 * its upper node. */
static int32_t cell_of(double s, double lo, double h, int32_t n, double *w) {
  double u = (s - lo) / h;
  int32_t c = (int32_t)u;
  if (c < 0) c = 0;
  if (c > n - 2) c = n - 2;
  *w = u - c;
  return c;
}

int hev__fit_battery(const hev__alloc *a, int64_t n, const double *time_s, const double *current_A,
                     const double *voltage_V, const double *soc_in, double soc0, double capacity_As,
                     double coulombic_efficiency, int32_t n_soc, double smoothness, hev__fitted_battery *out,
                     hev_fit_report *rep, hev__err *err) {
  memset(out, 0, sizeof *out);
  for (int64_t k = 0; k < n; k++) {
    const char *bad = !isfinite(time_s[k])      ? "time_s"
                      : !isfinite(current_A[k]) ? "current_A"
                      : !isfinite(voltage_V[k]) ? "voltage_V"
                      : soc_in && !isfinite(soc_in[k]) ? "soc"
                                                       : NULL;
    if (bad) return hev__fail(err, HEV_ERR_RANGE, "sample %lld: %s must be a finite number", (long long)k + 1, bad);
    if (!(voltage_V[k] > 0.0))
      return hev__fail(err, HEV_ERR_RANGE, "sample %lld: voltage_V must be > 0, got %g", (long long)k + 1, voltage_V[k]);
    if (k > 0 && !(time_s[k] > time_s[k - 1]))
      return hev__fail(err, HEV_ERR_RANGE, "sample %lld: time_s must increase, got %g after %g", (long long)k + 1,
                       time_s[k], time_s[k - 1]);
    if (soc_in && !(soc_in[k] >= 0.0 && soc_in[k] <= 1.0))
      return hev__fail(err, HEV_ERR_RANGE, "sample %lld: soc must be within [0, 1], got %g", (long long)k + 1, soc_in[k]);
  }
  int32_t nu = 3 * n_soc;
  if (n < nu)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%lld samples are too few for %d SoC nodes: give at least %d",
                     (long long)n, (int)n_soc, (int)nu);
  /* the SoC of each sample: given, or eq. 8 from the current (trapezoid) */
  /* the samples' SoC, then the nodes' SoC, OCV, R0 discharge, R0 charge, and the cells' counts */
  double *mem = hev__calloc(a, (size_t)n + 5 * (size_t)n_soc, sizeof(double));
  if (!mem) return hev__fail(err, HEV_ERR_NOMEM, "out of memory for a battery fit of %lld samples", (long long)n);
  double *soc = mem;
  soc[0] = soc_in ? soc_in[0] : soc0;
  for (int64_t k = 1; k < n; k++) {
    if (soc_in) {
      soc[k] = soc_in[k];
      continue;
    }
    double i = 0.5 * (current_A[k] + current_A[k - 1]), eta = i < 0.0 ? coulombic_efficiency : 1.0;
    soc[k] = soc[k - 1] - eta * i * (time_s[k] - time_s[k - 1]) / capacity_As;
  }
  double lo = soc[0], hi = soc[0], i_lo = current_A[0], i_hi = current_A[0];
  int64_t n_dis = 0, n_chg = 0;
  for (int64_t k = 0; k < n; k++) {
    lo = fmin(lo, soc[k]), hi = fmax(hi, soc[k]);
    i_lo = fmin(i_lo, current_A[k]), i_hi = fmax(i_hi, current_A[k]);
    n_dis += current_A[k] > 0.0, n_chg += current_A[k] < 0.0;
  }
  if (!(lo >= 0.0 && hi <= 1.0)) {
    hev__free(a, mem);
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "the SoC integrated from the current runs from %g to %g, outside [0, 1]: check the current's sign "
                     "(> 0 discharging), its unit (A) and the capacity",
                     lo, hi);
  }
  if (!(hi - lo > 0.01)) {
    hev__free(a, mem);
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "the samples span SoC %g to %g: too little to fit OCV(SoC) over (at least 0.01)", lo, hi);
  }
  if (!(i_hi - i_lo > 0.0) || n_dis == 0) {
    hev__free(a, mem);
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "current_A: no excitation (from %g to %g A, %lld discharging samples): OCV and R0 cannot be told "
                     "apart without discharge current that changes",
                     i_lo, i_hi, (long long)n_dis);
  }
  double h = (hi - lo) / (n_soc - 1);
  pattern pat = {n_soc};
  hev__normal m;
  int st = hev__normal_init(&m, a, nu, 15, rows_of, &pat, err);
  if (st) {
    hev__free(a, mem);
    return st;
  }
  /* the data: V_k = OCV(SoC_k) - I_k R0(SoC_k, direction), linear in the unknowns */
  for (int64_t k = 0; k < n; k++) {
    double w;
    int32_t c = cell_of(soc[k], lo, h, n_soc, &w);
    int32_t b = current_A[k] >= 0.0 ? 1 : 2;
    int32_t idx[4] = {c, c + 1, b * n_soc + c, b * n_soc + c + 1};
    double g[4] = {1.0 - w, w, -current_A[k] * (1.0 - w), -current_A[k] * w};
    hev__normal_row(&m, idx, g, 4, voltage_V[k], 1.0);
  }
  /* smoothness: second differences in each block, scaled to the block's
   * data (OCV by 1, R0 by the current squared); and a weak tie of the
   * charge to the discharge resistance, which decides R0 charge where no
   * sample charges */
  double i2 = 0.0;
  for (int64_t k = 0; k < n; k++) i2 += current_A[k] * current_A[k];
  i2 /= (double)n;
  double lambda = smoothness * (double)n / (double)n_soc;
  for (int32_t b = 0; b < 3; b++)
    for (int32_t j = 1; j < n_soc - 1; j++) {
      int32_t idx[3] = {b * n_soc + j - 1, b * n_soc + j, b * n_soc + j + 1};
      const double g[3] = {1.0, -2.0, 1.0};
      hev__normal_row(&m, idx, g, 3, 0.0, lambda * (b == 0 ? 1.0 : i2));
    }
  for (int32_t j = 0; j < n_soc; j++) {
    int32_t idx[2] = {n_soc + j, 2 * n_soc + j};
    const double g[2] = {1.0, -1.0};
    hev__normal_row(&m, idx, g, 2, 0.0, 1e-6 * lambda * i2 + (n_chg == 0 ? lambda * i2 : 0.0));
  }
  if ((st = hev__normal_solve(&m, err))) {
    hev__normal_free(&m, a);
    hev__free(a, mem);
    return st;
  }
  out->n_soc = n_soc;
  out->soc = mem + n;
  out->ocv_V = out->soc + n_soc;
  out->r0_dis_ohm = out->ocv_V + n_soc;
  out->r0_chg_ohm = out->r0_dis_ohm + n_soc;
  out->mem = mem;
  for (int32_t j = 0; j < n_soc; j++) {
    out->soc[j] = j == n_soc - 1 ? hi : lo + h * j;
    out->ocv_V[j] = m.rhs[j];
    out->r0_dis_ohm[j] = m.rhs[n_soc + j];
    out->r0_chg_ohm[j] = m.rhs[2 * n_soc + j];
  }
  hev__normal_free(&m, a);
  memset(rep, 0, sizeof *rep);
  /* R0 must be > 0 and the OCV non-decreasing for the model: a node that
   * breaks either is set to the nearest allowed value and counted */
  for (int32_t j = 0; j < n_soc; j++) {
    if (out->r0_dis_ohm[j] < HEV__BFIT_MIN_R0) out->r0_dis_ohm[j] = HEV__BFIT_MIN_R0, rep->n_clamped++;
    if (out->r0_chg_ohm[j] < HEV__BFIT_MIN_R0) out->r0_chg_ohm[j] = HEV__BFIT_MIN_R0, rep->n_clamped++;
    if (j > 0 && out->ocv_V[j] < out->ocv_V[j - 1]) out->ocv_V[j] = out->ocv_V[j - 1], rep->n_clamped++;
  }
  double ss = 0.0, ss_tot = 0.0, mean = 0.0, max_abs = 0.0;
  for (int64_t k = 0; k < n; k++) mean += voltage_V[k];
  mean /= (double)n;
  int32_t *count = (int32_t *)(void *)(out->r0_chg_ohm + n_soc); /* n_soc doubles of room */
  memset(count, 0, sizeof(double) * (size_t)n_soc);
  for (int64_t k = 0; k < n; k++) {
    double w;
    int32_t c = cell_of(soc[k], lo, h, n_soc, &w);
    const double *r = current_A[k] >= 0.0 ? out->r0_dis_ohm : out->r0_chg_ohm;
    double v = out->ocv_V[c] + w * (out->ocv_V[c + 1] - out->ocv_V[c]) - current_A[k] * (r[c] + w * (r[c + 1] - r[c]));
    double e = v - voltage_V[k];
    ss += e * e, ss_tot += (voltage_V[k] - mean) * (voltage_V[k] - mean);
    if (fabs(e) > max_abs) max_abs = fabs(e);
    count[c]++;
  }
  for (int32_t c = 0; c < n_soc - 1; c++) rep->n_empty_cells += count[c] == 0;
  rep->n_samples = (int32_t)(n < INT32_MAX ? n : INT32_MAX);
  rep->n_nodes = nu;
  rep->rms_residual = sqrt(ss / (double)n);
  rep->max_abs_residual = max_abs;
  rep->r_squared = ss_tot > 0.0 ? 1.0 - ss / ss_tot : 1.0;
  out->n_charge_samples = n_chg;
  return HEV_OK;
}

void hev__fitted_battery_free(const hev__alloc *a, hev__fitted_battery *b) {
  hev__free(a, b->mem);
  memset(b, 0, sizeof *b);
}
