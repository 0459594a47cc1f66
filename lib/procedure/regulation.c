/* The regulatory formulas (lib/procedure/regulation.h; sources in
 * docs/procedures.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "procedure/regulation.h"

#include <math.h>

/* European UF coefficients c_1 .. c_10 (the JRC utility-factor report, as
 * docs/procedures.md section 3 cites them). */
static const double k_uf_c[10] = {26.25,    -38.94,    -631.05, 5964.83,   -25094.6,
                                  60380.21, -87517.16, 75513.77, -35748.77, 7154.94};

double hev__uf_eu(double d_km) {
  if (!(d_km > 0.0)) return 0.0;
  double x = (d_km < HEV__UF_DN_KM ? d_km : HEV__UF_DN_KM) / HEV__UF_DN_KM, p = 1.0, sum = 0.0;
  for (int i = 0; i < 10; i++) {
    p *= x;
    sum += k_uf_c[i] * p;
  }
  return 1.0 - exp(-sum);
}

double hev__uf_fractional(const double *d_km, int32_t n, double *uf) {
  double d = 0.0, before = 0.0;
  for (int32_t j = 0; j < n; j++) {
    d += d_km[j];
    double now = hev__uf_eu(d);
    uf[j] = now - before;
    before = now;
  }
  return before;
}

double hev__uf_weighted(const double *uf, const double *x_cd, int32_t n, double x_cs) {
  double sum_uf = 0.0, cd = 0.0;
  for (int32_t j = 0; j < n; j++) {
    sum_uf += uf[j];
    cd += uf[j] * x_cd[j];
  }
  return cd + (1.0 - sum_uf) * x_cs;
}

double hev__ftp75_weighted(const double m[3], const double d[3]) {
  double dc = d[0] + d[1], dh = d[2] + d[1];
  if (!(dc > 0.0) || !(dh > 0.0)) return 0.0;
  return HEV__FTP_COLD_WEIGHT * (m[0] + m[1]) / dc + HEV__FTP_HOT_WEIGHT * (m[2] + m[1]) / dh;
}

double hev__ftp_4bag_weighted(const double m[4], const double d[4]) {
  double dc = d[0] + d[1], dh = d[2] + d[3];
  if (!(dc > 0.0) || !(dh > 0.0)) return 0.0;
  return HEV__FTP_COLD_WEIGHT * (m[0] + m[1]) / dc + HEV__FTP_HOT_WEIGHT * (m[2] + m[3]) / dh;
}

double hev__round_significant(double x, int digits) {
  if (x == 0.0 || !isfinite(x)) return x;
  double e = floor(log10(fabs(x))) + 1.0 - digits, scale = pow(10.0, e);
  return round(x / scale) * scale;
}

int hev__rcb_regression(const double *e, const double *m, int32_t n, double *k) {
  *k = 0.0;
  if (n < 2) return HEV__RCB_REGRESSION_TOO_FEW;
  int discharged = 0, charged = 0;
  double se = 0.0, sm = 0.0, sem = 0.0, see = 0.0;
  for (int32_t i = 0; i < n; i++) {
    if (!isfinite(e[i]) || !isfinite(m[i])) return HEV__RCB_REGRESSION_DEGENERATE;
    discharged |= e[i] <= 0.0;
    charged |= e[i] > 0.0;
    se += e[i];
    sm += m[i];
    sem += e[i] * m[i];
    see += e[i] * e[i];
  }
  if (!discharged || !charged) return HEV__RCB_REGRESSION_ONE_SIDED;
  double den = n * see - se * se;
  if (!(fabs(den) > 1e-12 * (n * see))) return HEV__RCB_REGRESSION_DEGENERATE;
  *k = hev__round_significant((n * sem - se * sm) / den, 4);
  return HEV__RCB_REGRESSION_OK;
}

double hev__rcb_willans_delta(double e_Wh, double d_km, double willans_g_per_MJ, double eta) {
  if (!(d_km > 0.0) || !(eta > 0.0)) return 0.0;
  return 0.0036 * e_Wh / eta * willans_g_per_MJ / d_km;
}

double hev__rcb_criterion_percent(double e_Wh, double fuel_energy_J) {
  if (!(fuel_energy_J > 0.0)) return 0.0;
  return 100.0 * 0.0036 * fabs(e_Wh) / (fuel_energy_J * 1e-6);
}

double hev__rcb_threshold_percent(int32_t n_phases) {
  return n_phases == 2 ? 1.5 : n_phases == 3 ? 1.0 : 0.5;
}

double hev__relative_energy_change_percent(double e_Wh, double demand_Wh) {
  if (!(demand_Wh > 0.0)) return 0.0;
  return 100.0 * fabs(e_Wh) / demand_Wh;
}

double hev__g_per_mile(double g_per_km) { return g_per_km * HEV__KM_PER_MILE; }

double hev__mpg(double l_per_100km) {
  if (!(l_per_100km > 0.0)) return 0.0;
  /* miles per gallon = (100 km / mile) / (l / gallon) / (l/100 km) */
  return 100.0 / HEV__KM_PER_MILE * HEV__L_PER_US_GALLON / l_per_100km;
}
