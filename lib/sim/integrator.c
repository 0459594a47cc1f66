/* The CVODE integrator of the step's continuous states (lib/sim/integrator.h,
 * docs/model/integration.md). Without SUNDIALS the functions exist and
 * report that this build has no CVODE.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "sim/integrator.h"

#include <math.h>

#if HEVSIM_HAVE_CVODE
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#if SUNDIALS_VERSION_MAJOR >= 7
#define HEV_SUN_COMM_NULL SUN_COMM_NULL
#else
#define HEV_SUN_COMM_NULL NULL
#endif

/* Most internal steps per call: a step is at most an hour (the step limit),
 * and the held operating point makes the states smooth. */
#define MAX_INTERNAL_STEPS 5000

struct hev__cvode {
  hev__alloc alloc; /* the vehicle's, for this struct; SUNDIALS allocates with malloc */
  SUNContext ctx;
  void *mem;
  N_Vector y;
  SUNMatrix J;
  SUNLinearSolver ls;
  const hev__battery *battery; /* NULL: no SoC to integrate */
  const hev__ice_thermal *thermal; /* the vehicle's: its ambient is the run's */
  hev__held held; /* of the step being integrated */
};

int hev__cvode_available(void) { return 1; }

/* The ICE's warm-up model (docs/model/control.md section 3): the heat
 * beyond the thermostat goes to the radiator. */
static double thermal_rate(const hev__cvode *c, double T) {
  const hev__ice_thermal *t = c->thermal;
  double loss = c->held.fuel_power_W - c->held.brake_power_W;
  double heat = loss > 0.0 ? t->heat_fraction * loss : 0.0;
  double r = (heat - t->conductance_W_per_K * (T - t->ambient_C)) / t->heat_capacity_J_per_K;
  return T >= t->thermostat_C && r > 0.0 ? 0.0 : r;
}

/* Eq. 8 with the current of eqs. A11-A12 at this SoC: dSoC/dt = -eta I / Q. */
static double soc_rate(const hev__cvode *c, double soc, hev__battery_op *op) {
  const hev__battery *b = c->battery;
  hev__battery_solve(b, soc, c->held.battery_power_W, op);
  double eta = op->current_A < 0.0 ? b->coulombic_efficiency : 1.0;
  return -eta * op->current_A / b->capacity_As;
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  (void)t;
  hev__cvode *c = user;
  sunrealtype *v = N_VGetArrayPointer(y), *d = N_VGetArrayPointer(ydot);
  hev__battery_op op;
  d[0] = c->battery ? soc_rate(c, v[0], &op) : 0.0;
  d[1] = thermal_rate(c, v[1]);
  return isfinite(d[0]) && isfinite(d[1]) ? 0 : 1; /* > 0: recoverable, CVODE retries smaller */
}

/* The analytic Jacobian (docs/model/integration.md): the states do not
 * couple. From I (OCV - R I) = P: dI/dOCV = -I / sqrt(D), dI/dR = I^2 /
 * sqrt(D), sqrt(D) = OCV - 2 R I; OCV(SoC), R(SoC) piecewise linear. */
static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1, N_Vector t2,
                    N_Vector t3) {
  (void)t, (void)fy, (void)t1, (void)t2, (void)t3;
  hev__cvode *c = user;
  sunrealtype *v = N_VGetArrayPointer(y);
  double j00 = 0.0;
  if (c->battery) {
    const hev__battery *b = c->battery;
    hev__battery_op op;
    soc_rate(c, v[0], &op);
    hev__battery_point slope;
    hev__battery_slopes_at(b, v[0], &slope);
    double sq = op.ocv_V - 2.0 * op.r0_ohm * op.current_A;
    double dr = c->held.battery_power_W >= 0.0 ? slope.r0_dis_ohm : slope.r0_chg_ohm;
    double di = sq > 0.0 ? (-op.current_A * slope.ocv_V + op.current_A * op.current_A * dr) / sq : 0.0;
    double eta = op.current_A < 0.0 ? b->coulombic_efficiency : 1.0;
    j00 = -eta * di / b->capacity_As;
  }
  const hev__ice_thermal *th = c->thermal;
  double j11 = v[1] >= th->thermostat_C && thermal_rate(c, v[1] - 1e-9) > 0.0
                   ? 0.0
                   : -th->conductance_W_per_K / th->heat_capacity_J_per_K;
  SM_ELEMENT_D(J, 0, 0) = j00;
  SM_ELEMENT_D(J, 0, 1) = 0.0;
  SM_ELEMENT_D(J, 1, 0) = 0.0;
  SM_ELEMENT_D(J, 1, 1) = j11;
  return isfinite(j00) ? 0 : 1;
}

void hev__cvode_free(hev__cvode *c) {
  if (!c) return;
  if (c->mem) CVodeFree(&c->mem);
  if (c->ls) SUNLinSolFree(c->ls);
  if (c->J) SUNMatDestroy(c->J);
  if (c->y) N_VDestroy(c->y);
  if (c->ctx) SUNContext_Free(&c->ctx);
  hev__alloc a = c->alloc;
  hev__free(&a, c);
}

int hev__cvode_create(const hev__alloc *a, const hev__battery *battery, const hev__ice_thermal *thermal,
                      hev__cvode **out, hev__err *err) {
  *out = NULL;
  hev__cvode *c = hev__calloc(a, 1, sizeof *c);
  if (!c) return hev__fail(err, HEV_ERR_NOMEM, "out of memory for the CVODE integrator");
  c->alloc = *a;
  c->battery = battery;
  c->thermal = thermal;
  int flag = SUNContext_Create(HEV_SUN_COMM_NULL, &c->ctx);
  if (!flag) c->y = N_VNew_Serial(2, c->ctx);
  if (!flag && c->y) {
    N_VConst(0.0, c->y);
    c->J = SUNDenseMatrix(2, 2, c->ctx);
  }
  if (!flag && c->J) c->ls = SUNLinSol_Dense(c->y, c->J, c->ctx);
  if (!flag && c->ls) c->mem = CVodeCreate(CV_BDF, c->ctx);
  if (flag || !c->mem) {
    hev__cvode_free(c);
    return hev__fail(err, HEV_ERR_NOMEM, "could not create the CVODE integrator (SUNDIALS flag %d)", flag);
  }
  N_Vector atol = N_VClone(c->y);
  if (!atol) {
    hev__cvode_free(c);
    return hev__fail(err, HEV_ERR_NOMEM, "could not create the CVODE integrator (tolerances)");
  }
  NV_Ith_S(atol, 0) = HEV__CVODE_ATOL_SOC;
  NV_Ith_S(atol, 1) = HEV__CVODE_ATOL_T;
  if ((flag = CVodeInit(c->mem, rhs, 0.0, c->y)) || (flag = CVodeSVtolerances(c->mem, HEV__CVODE_RTOL, atol)) ||
      (flag = CVodeSetUserData(c->mem, c)) || (flag = CVodeSetLinearSolver(c->mem, c->ls, c->J)) ||
      (flag = CVodeSetJacFn(c->mem, jacobian)) || (flag = CVodeSetMaxNumSteps(c->mem, MAX_INTERNAL_STEPS))) {
    N_VDestroy(atol);
    hev__cvode_free(c);
    return hev__fail(err, HEV_ERR_UNSUPPORTED, "could not set up CVODE (flag %d)", flag);
  }
  N_VDestroy(atol); /* CVodeSVtolerances keeps its own copy */
  *out = c;
  return HEV_OK;
}

int hev__cvode_step(hev__cvode *c, const hev__held *h, double dt_s, double *soc, double *temperature_C, hev__err *err) {
  c->held = *h;
  sunrealtype *v = N_VGetArrayPointer(c->y);
  v[0] = c->battery ? *soc : 0.0;
  v[1] = *temperature_C;
  int flag = CVodeReInit(c->mem, 0.0, c->y);
  sunrealtype t = 0.0;
  if (!flag) flag = CVodeSetStopTime(c->mem, dt_s);
  if (!flag) flag = CVode(c->mem, dt_s, c->y, &t, CV_NORMAL);
  if (flag < 0 || !isfinite(v[0]) || !isfinite(v[1]))
    /* the flag's number only: CVodeGetReturnFlagName allocates its text */
    return hev__fail(err, HEV_ERR_SIMULATION, "CVODE could not integrate the step of %g s (CVODE flag %d)", dt_s,
                     flag);
  if (c->battery) *soc = v[0];
  /* the thermostat holds: an overshoot within CVODE's tolerance is the radiator's */
  *temperature_C = v[1] > c->thermal->thermostat_C ? c->thermal->thermostat_C : v[1];
  return HEV_OK;
}

#else /* no SUNDIALS in this build */

int hev__cvode_available(void) { return 0; }

int hev__cvode_create(const hev__alloc *a, const hev__battery *battery, const hev__ice_thermal *thermal,
                      hev__cvode **out, hev__err *err) {
  (void)a, (void)battery, (void)thermal;
  *out = NULL;
  return hev__fail(err, HEV_ERR_UNSUPPORTED,
                   "integrator: this build has no CVODE (configure with HEVSIM_WITH_CVODE=ON and libsundials-dev)");
}

void hev__cvode_free(hev__cvode *c) { (void)c; }

int hev__cvode_step(hev__cvode *c, const hev__held *h, double dt_s, double *soc, double *temperature_C, hev__err *err) {
  (void)c, (void)h, (void)dt_s, (void)soc, (void)temperature_C;
  return hev__fail(err, HEV_ERR_UNSUPPORTED, "integrator: this build has no CVODE");
}

#endif
