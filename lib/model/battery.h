/* Traction battery: zero-order equivalent circuit per cell (paper section
 * 2.5.2, eqs. 8 and A7-A12), cells in series x parallel, OCV(SoC) and
 * R0(SoC) for discharge and charge per chemistry or from user tables,
 * coulombic efficiency, voltage, current and power limits. Pure model over
 * a const struct built once per vehicle. See docs/model/battery.md.
 *
 * Conventions: terminal power P and current I are positive when
 * discharging. SoC is a fraction 0..1. Pack quantities unless "cell".
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_MODEL_BATTERY_H
#define HEV_MODEL_BATTERY_H

#include <math.h>

#include "core/core.h"

enum hev__chemistry { HEV__CHEM_NMC = 0, HEV__CHEM_LFP = 1, HEV__CHEM_NIMH = 2 };

typedef struct hev__battery_params {
  int32_t chemistry;            /* enum hev__chemistry: default tables and limits */
  int32_t n_series, n_parallel; /* >= 1 */
  double cell_capacity_Ah;      /* > 0 */
  double coulombic_efficiency;  /* (0, 1], applied when charging (eq. 8, eta_c) */
  double soc_min, soc_max;      /* usable window, 0 <= min < max <= 1 */
  double cell_voltage_min_V, cell_voltage_max_V;     /* > 0; NAN = chemistry default */
  double cell_current_max_discharge_A;               /* > 0; NAN = chemistry default */
  double cell_current_max_charge_A;                  /* > 0 (magnitude); NAN = default */
  double power_max_discharge_W, power_max_charge_W;  /* > 0 (magnitudes); INFINITY = none */
  double r0_factor;             /* multiplies the default R0 tables, > 0 */
  /* Optional user tables per cell (NULL = chemistry default). SoC axes
   * strictly increasing within [0, 1]; OCV > 0 and non-decreasing with SoC
   * (every shipped chemistry's OCV rises with SoC); R0 > 0. */
  int32_t n_ocv;
  const double *ocv_soc, *ocv_V;
  int32_t n_r0;
  const double *r0_soc, *r0_discharge_ohm, *r0_charge_ohm;
  const char *key_prefix; /* "battery" for messages */
} hev__battery_params;

typedef struct hev__battery {
  int32_t n_series, n_parallel;
  double capacity_As;           /* pack charge, A*s = n_parallel * Ah * 3600 */
  double coulombic_efficiency, soc_min, soc_max;
  double v_min_V, v_max_V;      /* pack */
  double i_max_discharge_A, i_max_charge_A; /* pack, magnitudes */
  double p_max_discharge_W, p_max_charge_W; /* pack, magnitudes (INFINITY = none) */
  /* uniform SoC grid 0..1: s_i = i / (n_soc - 1), pack OCV and R0 */
  int32_t n_soc;
  double inv_dsoc;
  double *ocv_V, *r0_dis_ohm, *r0_chg_ohm;
  /* Added fields (docs/model/battery.md section 9). ocv_V owns the one
   * allocation; r0_dis_ohm and r0_chg_ohm point into it. */
  int32_t chemistry;            /* enum hev__chemistry of the parameters */
  int32_t user_ocv, user_r0;    /* 1 if that table came from the parameters */
  double dsoc;                  /* 1 / (n_soc - 1) */
  double cell_capacity_Ah;
  double cell_voltage_min_V, cell_voltage_max_V;           /* in force (defaults resolved) */
  double cell_current_max_discharge_A, cell_current_max_charge_A;
  double r0_scale;              /* pack R0 / cell table R0 = n_s / n_p * r0_factor (* Q_ref / Q_cell for defaults) */
  double energy_full_J;         /* chemical energy between SoC 0 and 1, hev__battery_energy_between(b, 0, 1) */
  /* The limits of hev__battery_within with its tolerance: lo - t |lo| and
   * hi + t |hi| of voltage, current (charge negative) and power, taken at
   * build so that the candidate search compares only. */
  double lim_v_lo, lim_v_hi, lim_i_lo, lim_i_hi, lim_p_lo, lim_p_hi;
  /* R0's factor at the battery's present temperature (docs/model/thermal.md,
   * Arrhenius): 1 at build; the step sets it from the thermal network. It
   * multiplies every R0 the functions below read. */
  double r0_temp_factor;
  /* 1 while a run holds the terminal power over a step and follows
   * OCV(SoC) within it (CVODE, sub-steps): the current then rises as the
   * SoC falls, and hev__battery_max_discharge_power bounds the window's
   * share at the window's edge (docs/model/integration.md) */
  int32_t power_held;
} hev__battery;

/* The operating point of one terminal power request. */
typedef struct hev__battery_op {
  int32_t feasible;   /* 0: discriminant < 0, or a voltage / current / power limit broken */
  double ocv_V, r0_ohm;
  double voltage_V, current_A;
  double chem_power_W; /* OCV * I, the power taken from the chemical store */
  double loss_W;       /* R0 * I^2 */
} hev__battery_op;

int hev__battery_check(const hev__battery_params *p, hev__err *err);
int hev__battery_build(hev__battery *b, const hev__battery_params *p, const hev__alloc *a,
                       hev__err *err);
void hev__battery_free(hev__battery *b, const hev__alloc *a);

/* Pack OCV and R0 at soc (clamped to [0, 1]); R0 for discharge if P >= 0. */
double hev__battery_ocv(const hev__battery *b, double soc);
double hev__battery_r0(const hev__battery *b, double soc, double power_W);
/* Eq. A11-A12 in the stable form I = 2P / (OCV + sqrt(OCV^2 - 4 R0 P));
 * never NaN: an infeasible request sets feasible = 0 and finite fields. */
void hev__battery_solve(const hev__battery *b, double soc, double power_W, hev__battery_op *op);
/* Largest discharge power (>= 0) and largest charge power magnitude (>= 0)
 * at soc that respect every limit (and the SoC window over dt_s). */
double hev__battery_max_discharge_power(const hev__battery *b, double soc, double dt_s);
double hev__battery_max_charge_power(const hev__battery *b, double soc, double dt_s);
/* Eq. 8 over dt: coulombic efficiency applied to charging current. */
double hev__battery_soc_after(const hev__battery *b, double soc, double current_A, double dt_s);
/* Energy the pack holds between soc_a and soc_b (J, OCV integrated). */
double hev__battery_energy_between(const hev__battery *b, double soc_a, double soc_b);

/* ------------------------------------------------------------ additions */

/* Uniform SoC grid of the built tables: 1001 nodes, step 0.001. */
#define HEV__BATTERY_N_SOC 1001
/* Relative tolerance of the feasibility checks of hev__battery_solve (and
 * of the discriminant): the maximum powers below are feasible to rounding. */
#define HEV__BATTERY_TOL 1e-12
/* Smallest pack resistance hev__battery_build accepts (ohm): below it the
 * model has no physical meaning and the maximum powers overflow. */
#define HEV__BATTERY_MIN_R0 1e-9

/* The default data of one chemistry (docs/model/battery.md section 6). */
typedef struct hev__battery_chem_info {
  const char *name;                /* "nmc", "lfp", "nimh" */
  const char *cell;                /* the source cell, one line */
  double reference_capacity_Ah;    /* capacity of the source cell; default R0 scales by Q_ref / Q */
  double voltage_min_V, voltage_max_V;       /* cell limits */
  double c_rate_discharge, c_rate_charge;    /* default current limits, 1/h (A per Ah) */
  double coulombic_efficiency;     /* the source's value (coulombic_efficiency = NAN selects it) */
  double nominal_voltage_V;        /* nominal cell voltage: the default cell count is pack voltage / this */
} hev__battery_chem_info;

/* HEV_OK, or HEV_ERR_ARG for an unknown chemistry or NULL out. */
int hev__battery_chemistry_info(int32_t chemistry, hev__battery_chem_info *out);

/* One SoC's slice of the tables, for loops over many powers at one SoC
 * (the candidate search: the SoC is fixed within a step):
 *   hev__battery_point pt; hev__battery_point_at(b, soc, &pt);
 *   for (...) hev__battery_solve_point(b, &pt, P[k], &op[k]);
 * gives exactly hev__battery_solve(b, soc, P[k], &op[k]). */
typedef struct hev__battery_point {
  double ocv_V, r0_dis_ohm, r0_chg_ohm;
} hev__battery_point;
void hev__battery_point_at(const hev__battery *b, double soc, hev__battery_point *pt);
/* The same with R0 times r0_temp_factor instead of b's (CVODE's states). */
void hev__battery_point_at_factor(const hev__battery *b, double soc, double r0_temp_factor, hev__battery_point *pt);
/* d/dSoC of the same tables at soc (the segment's slope, per unit SoC; 0
 * outside (0, 1), where the tables are held): the CVODE Jacobian. */
void hev__battery_slopes_at(const hev__battery *b, double soc, hev__battery_point *slope);
static inline int hev__battery_within(double v, double lo, double hi) {
  const double t = HEV__BATTERY_TOL;
  return v >= lo - t * fabs(lo) && v <= hi + t * fabs(hi);
}
/* Inline: the candidate search solves the battery for every candidate
 * (docs/performance.md). */
static inline void hev__battery_solve_point(const hev__battery *b, const hev__battery_point *pt, double power_W,
                                            hev__battery_op *op) {
  double ocv = pt->ocv_V;
  double r0 = power_W >= 0.0 ? pt->r0_dis_ohm : pt->r0_chg_ohm; /* R0 by direction */
  op->ocv_V = ocv;
  op->r0_ohm = r0;
  op->feasible = 0;
  double disc = ocv * ocv - 4.0 * r0 * power_W;
  if (!isfinite(power_W) || !isfinite(disc)) {
    /* Section 3: nothing to solve; the zero-current point. */
    op->voltage_V = ocv;
    op->current_A = 0.0;
    op->chem_power_W = 0.0;
    op->loss_W = 0.0;
    return;
  }
  if (disc < 0.0) {
    if (disc < -HEV__BATTERY_TOL * ocv * ocv) {
      /* Beyond OCV^2 / (4 R0): the maximum-power point, reported infeasible. */
      double im = ocv / (2.0 * r0);
      op->voltage_V = 0.5 * ocv;
      op->current_A = im;
      op->chem_power_W = ocv * im;
      op->loss_W = r0 * im * im;
      return;
    }
    disc = 0.0; /* rounding at the maximum-power point */
  }
  double sq = sqrt(disc);
  double I = 2.0 * power_W / (ocv + sq); /* eqs. A11-A12, stable form */
  double V = 0.5 * (ocv + sq);           /* eq. A12 */
  op->voltage_V = V;
  op->current_A = I;
  op->chem_power_W = ocv * I;
  op->loss_W = r0 * I * I;
  op->feasible = V >= b->lim_v_lo && V <= b->lim_v_hi && I >= b->lim_i_lo && I <= b->lim_i_hi &&
                 power_W >= b->lim_p_lo && power_W <= b->lim_p_hi; /* hev__battery_within, its bounds taken once */
}

/* Extensions of the parameters' meaning (all documented in battery.md):
 *  - coulombic_efficiency = NAN selects the chemistry's value;
 *  - the current limits accept INFINITY (no current limit);
 *  - r0_charge_ohm = NULL with r0_soc and r0_discharge_ohm given: the
 *    charge resistance equals the discharge resistance;
 *  - r0_factor multiplies the R0 tables in force, default or user;
 *  - key_prefix = NULL means "battery". */

/* Notes on the functions above:
 *  - hev__battery_solve: feasible is 1 only if the discriminant is >= 0 and
 *    V, I and P are within every limit (relative tolerance HEV__BATTERY_TOL).
 *    A negative discriminant gives the maximum-power point (V = OCV/2,
 *    I = OCV/(2 R0)); a non-finite power gives the zero-current point.
 *  - the maximum powers: dt_s <= 0 (or not finite) leaves the SoC window out;
 *    hev__battery_solve(b, soc, max, op) and (b, soc, -max_charge, op) are
 *    feasible, and soc_after of their current stays in the window to rounding.
 *  - hev__battery_energy_between is signed (> 0 for soc_b > soc_a), exact for
 *    the piecewise-linear OCV of the grid (held constant outside [0, 1]);
 *    0 for non-finite arguments. */

#endif /* HEV_MODEL_BATTERY_H */
