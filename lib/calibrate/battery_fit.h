/* Fitting the battery's OCV(SoC) and R0(SoC) for discharge and charge to a
 * measured time series (docs/calibration.md): the zero-order equivalent
 * circuit V = OCV(SoC) - R0(SoC, direction) I (eqs. A7-A12) is linear in
 * the nodes' values, so the fit is linear least squares with a smoothness
 * penalty, solved with KLU (lib/calibrate/normal.h). Pack values.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CALIBRATE_BATTERY_FIT_H
#define HEV_CALIBRATE_BATTERY_FIT_H

#include "core/core.h"
#include "hevsim/hevsim.h"

#define HEV__BFIT_DEFAULT_NODES 11
#define HEV__BFIT_MAX_NODES 101
/* Least pack R0 a fitted node takes (ohm): a thousand times the model's
 * least, so that the cell value and back stays above it. */
#define HEV__BFIT_MIN_R0 1e-6

typedef struct hev__fitted_battery {
  int32_t n_soc;
  int64_t n_charge_samples;       /* 0: R0 charge is the discharge one (no sample decides it) */
  double *soc, *ocv_V, *r0_dis_ohm, *r0_chg_ohm; /* n_soc each, pack values */
  void *mem;
} hev__fitted_battery;

/* Fit n samples of time, current (> 0 discharging) and terminal voltage;
 * the SoC is soc_in if not NULL, else eq. 8 from soc0 with the capacity and
 * the coulombic efficiency. Errors name the sample, the value and the rule:
 * HEV_ERR_RANGE (not finite, time not increasing, a voltage <= 0, an SoC
 * outside [0, 1]), HEV_ERR_INCONSISTENT (too few samples, too little SoC
 * span, no current excitation, an integrated SoC outside [0, 1]: a sign,
 * unit or capacity mistake), HEV_ERR_NOMEM, HEV_ERR_UNSUPPORTED (no KLU),
 * HEV_ERR_SIMULATION (the solve failed). */
int hev__fit_battery(const hev__alloc *a, int64_t n, const double *time_s, const double *current_A,
                     const double *voltage_V, const double *soc_in, double soc0, double capacity_As,
                     double coulombic_efficiency, int32_t n_soc, double smoothness, hev__fitted_battery *out,
                     hev_fit_report *rep, hev__err *err);
void hev__fitted_battery_free(const hev__alloc *a, hev__fitted_battery *b);

#endif /* HEV_CALIBRATE_BATTERY_FIT_H */
