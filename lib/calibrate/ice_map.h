/* Fitting an ICE fuel map to measured samples (docs/calibration.md):
 * regularised least squares on a uniform speed x torque grid, bilinear in
 * each cell like the map the model reads; the sparse normal equations are
 * solved with SuiteSparse KLU.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CALIBRATE_ICE_MAP_H
#define HEV_CALIBRATE_ICE_MAP_H

#include "core/core.h"
#include "hevsim/hevsim.h"

#define HEV__FIT_DEFAULT_NODES 10
#define HEV__FIT_MAX_NODES 64
#define HEV__FIT_DEFAULT_SMOOTHNESS 1e-3
/* Bound of the smoothness, both fits (docs/calibration.md): lambda =
 * smoothness x samples / nodes makes it the penalty's weight relative to the
 * data's at a node. At 1e6 the curves' second differences are down to the
 * values' rounding; beyond, smoothing gains nothing and the data's share of
 * the normal equations is lost to rounding (inf: NaN, a failed solve). */
#define HEV__FIT_MAX_SMOOTHNESS 1e6
#define HEV__FIT_MAX_SMOOTHNESS_TEXT "1e6" /* for messages */
/* Weight of the first differences, relative to the smoothness penalty:
 * they only decide what neither the data nor the second differences do. */
#define HEV__FIT_FLAT_WEIGHT 1e-8
/* A sample whose brake power is this share of its fuel power or more is a
 * unit mistake, not an engine (no ICE converts half its fuel into work). */
#define HEV__FIT_MAX_EFFICIENCY 0.55

/* 1 if this build has KLU (the fit needs it). */
int hev__fit_available(void);

/* The fitted map: axes and values (fuel[i * n_torque + j] at speed i,
 * torque j), n_speed x n_torque nodes; owned by the caller. */
typedef struct hev__fitted_map {
  int32_t n_speed, n_torque;
  double *speed_rpm, *torque_Nm, *fuel_g_per_s;
} hev__fitted_map;

/* Fit n samples. lhv_J_per_g is the fuel's, for the unit check. Fills map
 * (arrays allocated with a; hev__fitted_map_free) and report. Errors name
 * the sample, the value and the rule: HEV_ERR_RANGE (not finite, negative,
 * a brake efficiency no engine has), HEV_ERR_INCONSISTENT (too few samples,
 * no spread in speed or torque), HEV_ERR_NOMEM, HEV_ERR_UNSUPPORTED (no KLU
 * in this build), HEV_ERR_SIMULATION (KLU failed). */
int hev__fit_ice_map(const hev__alloc *a, int64_t n, const double *speed_rpm, const double *torque_Nm,
                     const double *fuel_g_per_s, int32_t n_speed, int32_t n_torque, double smoothness,
                     double lhv_J_per_g, hev__fitted_map *map, hev_fit_report *report, hev__err *err);
void hev__fitted_map_free(const hev__alloc *a, hev__fitted_map *map);

#endif /* HEV_CALIBRATE_ICE_MAP_H */
