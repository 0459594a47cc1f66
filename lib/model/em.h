/* Electric machine (paper section 2.4.1, eq. 1): efficiency map over speed
 * x torque in both quadrants (inverter included), full-load curve constant
 * torque then constant power, separate motoring and generating power
 * limits, and a speed reduction (with its efficiency) to the shaft it
 * drives. A pure model over a const struct built once per vehicle; no
 * allocation after hev__em_build. See docs/model/em.md.
 *
 * Conventions: speeds in rad/s, torques in N*m, powers in W. Mechanical
 * power is positive when the machine propels (motoring); electrical power
 * is positive when drawn from the HV bus. Eq. 1 uses the sign of POWER:
 *   P_el = P_mech * eta^(-sign(P_mech)).
 * "machine side" = the machine's own shaft; "shaft side" = the powertrain
 * shaft it is coupled to at its position (belt, crankshaft, gearbox input,
 * sun gear, final-drive input, wheel): w_machine = reduction * w_shaft.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_MODEL_EM_H
#define HEV_MODEL_EM_H

#include <math.h>

#include "core/core.h"

typedef struct hev__em_params {
  const char *key_prefix;       /* "em.p2" for messages */
  double rated_power_W;         /* > 0; rated (peak) mechanical power */
  double max_torque_Nm;         /* > 0; base speed = rated_power / max_torque */
  double max_speed_rpm;         /* machine side, > base speed (and <= 100 x base speed) */
  double reduction;             /* w_machine / w_shaft, > 0 */
  double coupling_efficiency;   /* of the reduction / belt, (0, 1], both directions */
  double max_motor_power_W;     /* motoring limit, (0, rated] */
  double max_generator_power_W; /* generating limit (> 0, magnitude), (0, rated] */
  double peak_efficiency;       /* the default map is scaled to it; (0, 1) */
  /* Optional user map (NULL = default). eff[i * n_torque + j] at speed_rpm[i]
   * (>= 0, strictly increasing) and torque_Nm[j] (strictly increasing; may
   * cover both quadrants, or torque >= 0 only, then mirrored for
   * generating; must reach positive torques), each in (0, 1]. */
  int32_t n_speed, n_torque;
  const double *map_speed_rpm;
  const double *map_torque_Nm;
  const double *map_efficiency;
  /* Added (docs/model/em.md section 7): number of values the user gave for
   * map_efficiency, checked against n_speed * n_torque; 0 = not known
   * (then n_speed * n_torque values are read). */
  int32_t n_efficiency;
} hev__em_params;

typedef struct hev__em {
  double rated_power_W, max_torque_Nm, base_speed_radps, max_speed_radps;
  double reduction, coupling_efficiency;
  double shaft_motor_k, shaft_gen_k; /* machine torque per shaft torque, 1 / (reduction eta) and eta / reduction */
  double max_motor_power_W, max_generator_power_W;
  double peak_efficiency; /* of the built map */
  /* uniform grids, machine side: w_i = i * dspeed (0 .. max speed),
   * T_j = -max_torque + j * dtorque (.. +max_torque) */
  int32_t n_speed, n_torque;
  double dspeed_radps, inv_dspeed, dtorque_Nm, inv_dtorque;
  double *efficiency; /* n_speed * n_torque, row i = speed i */
  /* Added fields (docs/model/em.md section 6). */
  int32_t user_map;        /* 1 if the map came from the parameters */
  int32_t mirrored;        /* 1 if the map is even in torque (default, or torque >= 0 user map) */
  double peak_speed_radps; /* grid node of peak_efficiency (inside the full-load envelope) */
  double peak_torque_Nm;
  double scaled_to;        /* the default map's: the peak efficiency parameter (0 for a user map) */
  double max_speed_rpm;    /* the parameter */
} hev__em;

/* Validate and build. HEV_OK, HEV_ERR_NOMEM, HEV_ERR_RANGE or
 * HEV_ERR_INCONSISTENT with "em.p2.max_torque_Nm: ..." in err (also
 * HEV_ERR_ARG for NULL arguments, HEV_ERR_UNSUPPORTED if an embedded
 * default table is missing: a build defect). hev__em_check allocates
 * nothing; hev__em_build calls it first, and on failure leaves *em zeroed
 * with nothing allocated. A NULL key_prefix reads "em". */
int hev__em_check(const hev__em_params *p, hev__err *err);
int hev__em_build(hev__em *em, const hev__em_params *p, const hev__alloc *a, hev__err *err);
void hev__em_free(hev__em *em, const hev__alloc *a);
/* 1 if em (built, or zeroed) was built from parameters p with the default
 * map: a build is a function of its parameters, so em is what
 * hev__em_build would make of p (a fleet's rows often share a machine). */
int hev__em_built_from(const hev__em *em, const hev__em_params *p);

/* Default peak efficiency for a rated power (the documented public rule). */
double hev__em_default_peak_efficiency(double rated_power_W);

/* Machine side. Torque limits at |w| (>= 0 motoring limit, <= 0
 * generating limit), each also bounded by its power limit / |w|.
 * Both are 0 beyond the maximum speed (1e-9 relative tolerance) and for a
 * NaN speed. For signed limits at w < 0 use hev__em_torque_range. */
double hev__em_max_motor_torque(const hev__em *em, double w_radps);
double hev__em_max_generator_torque(const hev__em *em, double w_radps); /* <= 0 */
/* Efficiency at (w, T) in (0, 1]; the map is symmetric in the sign of w:
 * a machine turning backwards is the same machine, so (w, T) reads the map
 * at (|w|, T * sign(w)) and eta(-w, -T) = eta(w, T); motoring (P_mech > 0)
 * always reads the motoring half. Speeds beyond the maximum and torques
 * beyond +-max_torque are clamped; NaN reads as 0; always finite. */
double hev__em_efficiency(const hev__em *em, double w_radps, double T_Nm);
/* Eq. 1: electrical power for mechanical operating point (w, T).
 * 0 when P_mech = 0, and 0 for non-finite inputs or results (which
 * hev__em_feasible rejects). P_el - P_mech >= 0 always. */
double hev__em_electric_power(const hev__em *em, double w_radps, double T_Nm);
/* 1 if w and T are finite, |w| <= max speed and T within the torque limits
 * at w (for w < 0 the limits apply to -T, as for the efficiency); a
 * relative tolerance of 1e-9 (of max speed, of max torque) is allowed. */
int hev__em_feasible(const hev__em *em, double w_radps, double T_Nm);
/* hev__em_feasible at zero torque, which every torque range holds (the
 * motoring limit >= 0 >= the generating limit): w finite and within the
 * speed limit. For a machine that turns without carrying torque. */
int hev__em_turns(const hev__em *em, double w_radps);
/* Added: the signed torque range [*T_lo, *T_hi] at signed speed w, i.e.
 * [generating limit, motoring limit] for w >= 0 and [-motoring limit,
 * -generating limit] for w < 0; both 0 beyond max speed or for NaN. */
void hev__em_torque_range(const hev__em *em, double w_radps, double *T_lo_Nm, double *T_hi_Nm);

/* Shaft side: the machine operating point that delivers shaft torque T_shaft
 * at shaft speed w_shaft through the reduction and its efficiency (power
 * positive towards the shaft: T_machine = T_shaft / (reduction * eta) when
 * motoring, * eta when generating). Motoring means w_shaft * T_shaft > 0,
 * or T_shaft > 0 at w_shaft = 0 (about to turn forwards). w_machine =
 * reduction * w_shaft. Either output may be NULL; NaN propagates. */
void hev__em_from_shaft(const hev__em *em, double w_shaft, double T_shaft, double *w_machine,
                        double *T_machine);

/* One machine speed, many torques (the candidate search, docs/performance.md):
 * the map row and the torque range at w looked up once. The inline
 * functions below give exactly what hev__em_efficiency,
 * hev__em_electric_power and hev__em_feasible give at (w, T). */
#define HEV__EM_TORQUE_HALF 100 /* torque intervals per quadrant of the built map */
#define HEV__EM_FEAS_TOL 1e-9   /* relative tolerance of the limits (of max speed, max torque) */
#define HEV__EM_EFF_FLOOR 1e-3  /* least map efficiency */
typedef struct hev__em_row {
  const double *lo, *hi; /* map rows either side of |w| */
  double a;              /* weight of hi, 0..1 */
  int32_t flip;          /* w < 0: the map is read at -T */
  double k_torque;       /* grid units per N*m, negated when flip: the torque's grid coordinate is T k_torque */
  int32_t speed_ok;      /* w finite and |w| <= max speed (with tolerance) */
  double w;              /* the signed machine speed */
  double t_lo, t_hi;     /* torque range at w, widened by the tolerance */
} hev__em_row;
void hev__em_row_at(const hev__em *em, double w_radps, hev__em_row *row);
/* The same with the full-load torques at w given (hev__em_max_motor_torque
 * and hev__em_max_generator_torque at w: a caller that has them). */
void hev__em_row_at_limits(const hev__em *em, double w_radps, double motor_Nm, double generator_Nm,
                           hev__em_row *row);

static inline double hev__em_row_efficiency(const hev__em *em, const hev__em_row *r, double T_Nm) {
  double y = T_Nm * r->k_torque + HEV__EM_TORQUE_HALF, top = (double)(em->n_torque - 1);
  y = y > 0.0 ? y : 0.0; /* NaN reads as 0 */
  y = y < top ? y : top;
  int32_t j = (int32_t)y;
  if (j > em->n_torque - 2) j = em->n_torque - 2;
  double b = y - j;
  double v0 = r->lo[j] + b * (r->lo[j + 1] - r->lo[j]), v1 = r->hi[j] + b * (r->hi[j + 1] - r->hi[j]);
  double e = v0 + r->a * (v1 - v0);
  return e < 1.0 ? (e > HEV__EM_EFF_FLOOR ? e : HEV__EM_EFF_FLOOR) : 1.0;
}

/* Eq. 1 at (r->w, T). */
static inline double hev__em_row_electric_power(const hev__em *em, const hev__em_row *r, double T_Nm) {
  double P = r->w * T_Nm;
  if (!(P > 0.0 || P < 0.0)) return 0.0; /* 0 and NaN */
  double eta = hev__em_row_efficiency(em, r, T_Nm);
  double P_el = P > 0.0 ? P / eta : P * eta;
  return isfinite(P_el) ? P_el : 0.0;
}

static inline int hev__em_row_feasible(const hev__em_row *r, double T_Nm) {
  return r->speed_ok && T_Nm <= r->t_hi && T_Nm >= r->t_lo; /* NaN fails */
}

/* Spec key suffixes named in the messages, after p->key_prefix ("em.p2"). */
#define HEV__EM_KEY_POWER ".rated_power_kW"
#define HEV__EM_KEY_TORQUE ".max_torque_Nm"
#define HEV__EM_KEY_SPEED ".max_speed_rpm"
#define HEV__EM_KEY_REDUCTION ".reduction"
#define HEV__EM_KEY_COUPLING ".coupling_efficiency"
#define HEV__EM_KEY_MOTOR_POWER ".max_motor_power_kW"
#define HEV__EM_KEY_GEN_POWER ".max_generator_power_kW"
#define HEV__EM_KEY_PEAK ".peak_efficiency"
#define HEV__EM_KEY_MAP_SPEED ".map.speed_rpm"
#define HEV__EM_KEY_MAP_TORQUE ".map.torque_Nm"
#define HEV__EM_KEY_MAP_EFF ".map.efficiency"

#endif /* HEV_MODEL_EM_H */
