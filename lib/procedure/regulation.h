/* The regulatory formulas of the procedures (docs/procedures.md): the
 * European utility factor, the FTP-75 bag weighting, the charge-balance
 * (RCB) correction three ways and its criterion, US units. Pure functions
 * of numbers; the runs that feed them are in procedure.c.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_PROCEDURE_REGULATION_H
#define HEV_PROCEDURE_REGULATION_H

#include <stdint.h>

/* European utility factor of a charge-depleting distance d (km):
 * UF(d) = 1 - exp(-sum_{i=1..10} c_i (d / 800 km)^i). 0 for d <= 0 (and
 * NaN); beyond 800 km, where the polynomial is not meant to be read, the
 * value at 800 km. */
#define HEV__UF_DN_KM 800.0
double hev__uf_eu(double d_km);

/* Fractional utility factors of n consecutive phases of distances d_km[j]:
 * uf[j] = UF(d_1 + ... + d_j) - UF(d_1 + ... + d_(j-1)). Returns their sum,
 * UF(total). */
double hev__uf_fractional(const double *d_km, int32_t n, double *uf);

/* UF-weighted value of a plug-in (GTR 15 Annex 8 para. 4.2.1):
 * sum_j uf_j x_j + (1 - sum_j uf_j) x_cs. */
double hev__uf_weighted(const double *uf, const double *x_cd, int32_t n, double x_cs);

/* FTP-75 composite (40 CFR 600.113): 0.43 (m1 + m2) / (d1 + d2) +
 * 0.57 (m3 + m2) / (d3 + d2) for bag masses m (g, or any quantity) and
 * distances d; 0 when a distance sum is not > 0. */
#define HEV__FTP_COLD_WEIGHT 0.43
#define HEV__FTP_HOT_WEIGHT 0.57
double hev__ftp75_weighted(const double m[3], const double d[3]);
/* The 4-bag FTP of a hybrid (40 CFR 600.115(c), SAE J1711): the UDDS cold
 * (bags 1, 2) and hot (bags 3, 4), 0.43 (m1 + m2) / (d1 + d2) +
 * 0.57 (m3 + m4) / (d3 + d4); 0 when a distance sum is not > 0. */
double hev__ftp_4bag_weighted(const double m[4], const double d[4]);

/* RCB regression (GTR 15 Annex 8 Appendix 2): the slope
 * K = (n sum E M - sum E sum M) / (n sum E^2 - (sum E)^2) of M (g/km)
 * over E (Wh) of n runs, rounded to 4 significant digits as the
 * regulation rounds it. */
enum hev__rcb_regression_status {
  HEV__RCB_REGRESSION_OK = 0,
  HEV__RCB_REGRESSION_TOO_FEW = 1,   /* fewer than 2 runs */
  HEV__RCB_REGRESSION_ONE_SIDED = 2, /* no run with E <= 0, or none with E > 0 (the regulation needs both) */
  HEV__RCB_REGRESSION_DEGENERATE = 3 /* the E do not spread (zero denominator) or a value is not finite */
};
int hev__rcb_regression(const double *e_Wh, const double *m_g_per_km, int32_t n, double *k_g_per_km_per_Wh);

/* x rounded to `digits` significant digits (half away from zero); 0 and
 * non-finite x are returned as they are. */
double hev__round_significant(double x, int digits);

/* The Willans-factor correction (GTR 15 Annex 6 Appendix 2, per km):
 * dM = 0.0036 dE / eta * W / d in g/km for dE in Wh, W in g CO2/MJ and d in
 * km; the corrected value is M - dM (a discharged battery, dE < 0, adds
 * CO2). 0 when d is not > 0 or eta not > 0. */
double hev__rcb_willans_delta(double e_Wh, double d_km, double willans_g_per_MJ, double eta);

/* The RCB correction criterion: |dE| as a percentage of the fuel energy,
 * 100 * 0.0036 |dE [Wh]| / E_fuel [MJ]; 0 without fuel energy. */
double hev__rcb_criterion_percent(double e_Wh, double fuel_energy_J);
/* Its threshold for a WLTC driven to phase n_phases (GTR 15 Table A8/5):
 * 2 phases (city) 1.5 %, 3 phases 1 %, 4 phases 0.5 %; 0.5 % otherwise. */
double hev__rcb_threshold_percent(int32_t n_phases);

/* The plug-in break-off criterion: the relative electric energy change of
 * a cycle, 100 |dE| / cycle energy demand (both Wh); the charge-depleting
 * test ends at the first cycle below HEV__BREAK_OFF_PERCENT. */
#define HEV__BREAK_OFF_PERCENT 4.0
double hev__relative_energy_change_percent(double e_Wh, double demand_Wh);

/* US units. */
#define HEV__KM_PER_MILE 1.609344
#define HEV__L_PER_US_GALLON 3.785411784
double hev__g_per_mile(double g_per_km);
/* Miles per US gallon from litres per 100 km; 0 for l/100 km not > 0. */
double hev__mpg(double l_per_100km);

#endif /* HEV_PROCEDURE_REGULATION_H */
