/* Integration of the continuous states within a step (docs/model/integration.md):
 * the battery's SoC (eq. 8) and the ICE's lumped temperature, with the
 * chosen operating point held over the step. The explicit step (the
 * default) is eq. 8 and one Euler step of the warm-up model at the step's
 * start values; the CVODE integrator (build option HEVSIM_WITH_CVODE)
 * integrates both with BDF, a dense solver and the analytic Jacobian, so
 * that OCV(SoC) and R0(SoC) change during the step. No SUNDIALS type
 * crosses this header.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_SIM_INTEGRATOR_H
#define HEV_SIM_INTEGRATOR_H

#include "control/supervisor.h"
#include "core/core.h"
#include "model/battery.h"

/* What the chosen operating point holds over the step. */
typedef struct hev__held {
  double battery_power_W; /* terminal power, > 0 discharging (ignored without a battery) */
  double fuel_power_W;    /* fuel rate * LHV */
  double brake_power_W;   /* ICE brake power (0 with the ICE off) */
} hev__held;

/* Relative and absolute tolerances of CVODE (SoC, degC). */
#define HEV__CVODE_RTOL 1e-8
#define HEV__CVODE_ATOL_SOC 1e-10
#define HEV__CVODE_ATOL_T 1e-7

/* 1 if this build has the CVODE integrator. */
int hev__cvode_available(void);

/* The CVODE workspace of one vehicle. Created once (it allocates, through
 * SUNDIALS' own allocator: SUNDIALS has no allocator hook), stepped without
 * allocating. Its own struct comes from a; SUNDIALS' objects from malloc
 * (SUNDIALS has no allocator hook). battery may be NULL (a conventional
 * vehicle: the SoC stays). battery and thermal are kept by pointer: they
 * must outlive the workspace (the vehicle's do). */
typedef struct hev__cvode hev__cvode;
int hev__cvode_create(const hev__alloc *a, const hev__battery *battery, const hev__ice_thermal *thermal,
                      hev__cvode **out, hev__err *err);
void hev__cvode_free(hev__cvode *c);
/* Integrate (soc, T) over dt with h held. HEV_OK, or HEV_ERR_SIMULATION
 * with CVODE's flag named in err; on failure the inputs are unchanged. */
int hev__cvode_step(hev__cvode *c, const hev__held *h, double dt_s, double *soc, double *temperature_C, hev__err *err);

#endif /* HEV_SIM_INTEGRATOR_H */
