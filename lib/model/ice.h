/* Internal combustion engine: fuel map, full-load and drag curves.
 * A pure model over a const struct built once per vehicle; no allocation
 * after hev__ice_build. Speeds in rad/s inside the library, torques in N*m,
 * fuel in g/s. See docs/model/ice.md.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_MODEL_ICE_H
#define HEV_MODEL_ICE_H

#include "core/core.h"

/* Families of default (normalised) fuel maps. */
enum hev__ice_family {
  HEV__ICE_SI = 0,       /* spark ignition, Otto cycle */
  HEV__ICE_ATKINSON = 1, /* spark ignition, Atkinson cycle (hybrid engines) */
  HEV__ICE_DIESEL = 2    /* compression ignition */
};

/* What the vehicle description says about the engine. */
typedef struct hev__ice_params {
  int32_t family;           /* enum hev__ice_family, selects the default map */
  double rated_power_W;     /* maximum brake power */
  double rated_speed_rpm;   /* speed of maximum power */
  double idle_speed_rpm;
  double max_speed_rpm;     /* highest allowed speed (>= rated) */
  double peak_efficiency;   /* peak brake efficiency the default map is scaled to */
  double lhv_J_per_g;       /* lower heating value of the fuel */
  /* Optional user map; NULL pointers mean "use the default map".
   * fuel_g_per_s[i * n_torque + j] at speed_rpm[i], torque_Nm[j]. */
  int32_t n_speed, n_torque;
  const double *map_speed_rpm;
  const double *map_torque_Nm;
  const double *map_fuel_g_per_s;
  /* Optional user full-load curve (n_full_load points); NULL = default. */
  int32_t n_full_load;
  const double *full_load_speed_rpm;
  const double *full_load_torque_Nm;
} hev__ice_params;

/* The engine as the simulation uses it: every curve resampled onto one
 * uniform speed axis (and the map onto a uniform torque axis), so that a
 * look-up is an index computation (docs/performance.md). */
typedef struct hev__ice {
  double idle_speed_radps;
  double rated_speed_radps;
  double max_speed_radps;
  double rated_power_W;
  double peak_efficiency; /* achieved by the built map (checked by tests) */
  double lhv_J_per_g;
  int32_t n_speed;        /* uniform speed axis: w_i = speed0 + i * dspeed */
  double speed0_radps, dspeed_radps;
  int32_t n_torque;       /* uniform torque axis: T_j = torque0 + j * dtorque */
  double torque0_Nm, dtorque_Nm;
  double *full_load_Nm;   /* n_speed: maximum brake torque */
  double *drag_Nm;        /* n_speed: closed-throttle torque (<= 0), fuel cut off */
  double *fuel_g_per_s;   /* n_speed * n_torque, row i = speed i */
  /* row i's lower convex hull over the torque nodes T_j (torque_nodes):
   * hull[i * (n_torque + 1)] vertices, their j after it (hev__ice_row_floor) */
  double *torque_nodes;
  int32_t *hull;
  /* Added fields (docs/model/ice.md section 6). */
  int32_t family;         /* enum hev__ice_family of the parameters */
  int32_t user_map;       /* 1 if the fuel map came from the parameters */
  int32_t user_full_load; /* 1 if the full-load curve came from the parameters */
  double inv_dspeed, inv_dtorque;  /* 1 / dspeed_radps, 1 / dtorque_Nm */
  double peak_speed_radps;         /* grid node of peak_efficiency */
  double peak_torque_Nm;
  /* the parameters in their units, for hev__ice_build_from */
  double rated_speed_rpm, idle_speed_rpm, max_speed_rpm, scaled_to;
} hev__ice;

/* Build the engine from its parameters. Returns HEV_OK, HEV_ERR_NOMEM, or
 * HEV_ERR_INCONSISTENT / HEV_ERR_RANGE with the offending key named in err
 * (e.g. "ice.idle_speed_rpm: must be below ice.rated_speed_rpm (5500), got 6000").
 * Also HEV_ERR_ARG for NULL arguments, and HEV_ERR_UNSUPPORTED if an embedded
 * default table is missing or malformed (a build defect). On failure *ice is
 * zeroed and nothing stays allocated. */
int hev__ice_build(hev__ice *ice, const hev__ice_params *p, const hev__alloc *a, hev__err *err);
void hev__ice_free(hev__ice *ice, const hev__alloc *a);
/* 1 if ice (built, or zeroed) was built from parameters p with the default
 * map and full-load curve: then it is what hev__ice_build would make of p. */
int hev__ice_built_from(const hev__ice *ice, const hev__ice_params *p);

/* Maximum brake torque at speed w (rad/s); speeds outside
 * [idle, max] are clamped to the curve's ends. */
double hev__ice_max_torque(const hev__ice *ice, double w_radps);
/* Closed-throttle (motoring) torque at speed w, <= 0. */
double hev__ice_drag_torque(const hev__ice *ice, double w_radps);
/* Fuel rate in g/s at speed w and brake torque T. For drag <= T <= max:
 * the map (bilinear); between the drag torque and the map's lowest torque
 * the Willans line that reaches 0 g/s at the drag torque. T below the drag
 * torque gives 0 (fuel cut off; the caller accounts for the difference).
 * T above the full-load torque is evaluated on the map's last torque row
 * extended linearly: feasibility is the caller's check. Always finite. */
double hev__ice_fuel_rate(const hev__ice *ice, double w_radps, double T_Nm);

/* One speed's slice of the map, for loops over many torques at one speed
 * (a fixed ICE speed fixes one map row, docs/performance.md):
 *   hev__ice_row r; hev__ice_row_at(ice, w, &r);
 *   for (...) f[k] = hev__ice_row_fuel(ice, &r, T[k]);
 * gives exactly hev__ice_fuel_rate(ice, w, T[k]). */
typedef struct hev__ice_row {
  const double *lo, *hi;  /* grid rows either side of w */
  int32_t i;              /* lo's row index */
  double a;               /* weight of hi, 0..1 */
  double drag_Nm;         /* hev__ice_drag_torque(ice, w) */
  double fuel_lo_g_per_s; /* fuel at torque0_Nm, start of the Willans segment */
  double willans_span_Nm; /* torque0_Nm - drag_Nm (>= 0) */
} hev__ice_row;
void hev__ice_row_at(const hev__ice *ice, double w_radps, hev__ice_row *row);
/* min over row i's torque nodes j of fuel[i][j] - m T_j, from its lower
 * convex hull (a linear function's least over points is at a hull vertex):
 * a few evaluations where the nodes are many. Rounding may leave it above
 * the least by a few units of the last place of its terms. The least of
 * the fuel less m times the torque over every torque of the map's range
 * [torque0, top] of that row is the same (the row is linear between
 * nodes). */
double hev__ice_row_floor(const hev__ice *ice, int32_t i, double m);
/* Above torque0: bilinear on the grid (linear extension above the top,
 * up to HEV__ICE_EXTRAPOLATION_SPANS map heights); between the drag torque
 * and torque0: the Willans line from 0 g/s at the drag torque to the map at
 * torque0; below the drag torque: 0 (docs/model/ice.md section 4). Inline:
 * it is the candidate search's inner loop (docs/performance.md). */
#define HEV__ICE_EXTRAPOLATION_SPANS 2.0
static inline double hev__ice_row_fuel(const hev__ice *ice, const hev__ice_row *row, double T_Nm) {
  double y = (T_Nm - ice->torque0_Nm) * ice->inv_dtorque, top = HEV__ICE_EXTRAPOLATION_SPANS * (ice->n_torque - 1);
  y = y > 0.0 ? y : 0.0; /* NaN reads as 0 */
  y = y < top ? y : top;
  int32_t j = (int32_t)y;
  if (j > ice->n_torque - 2) j = ice->n_torque - 2;
  double b = y - j;
  double v0 = row->lo[j] + b * (row->lo[j + 1] - row->lo[j]);
  double v1 = row->hi[j] + b * (row->hi[j + 1] - row->hi[j]);
  double f = v0 + row->a * (v1 - v0);
  /* Rarely taken in the candidate search, so a branch (and the division
   * only here); torque0 - drag >= 0, and T > drag makes it > 0. */
  if (!(T_Nm >= ice->torque0_Nm))
    f = T_Nm > row->drag_Nm ? row->fuel_lo_g_per_s * (T_Nm - row->drag_Nm) / row->willans_span_Nm : 0.0;
  return f > 0.0 ? f : 0.0; /* also maps NaN to 0 */
}

/* Spec keys named in hev__ice_build's messages. */
#define HEV__ICE_KEY_POWER "ice.rated_power_kW"
#define HEV__ICE_KEY_RATED "ice.rated_speed_rpm"
#define HEV__ICE_KEY_IDLE "ice.idle_speed_rpm"
#define HEV__ICE_KEY_MAX "ice.max_speed_rpm"
#define HEV__ICE_KEY_PEAK "ice.peak_efficiency"
#define HEV__ICE_KEY_LHV "fuel.type (its lower heating value)"
#define HEV__ICE_KEY_FAMILY "ice.family"
#define HEV__ICE_KEY_MAP_SPEED "ice.fuel_map.speed_rpm"
#define HEV__ICE_KEY_MAP_TORQUE "ice.fuel_map.torque_Nm"
#define HEV__ICE_KEY_MAP_FUEL "ice.fuel_map.fuel_g_per_s"
#define HEV__ICE_KEY_FL_SPEED "ice.full_load.speed_rpm"
#define HEV__ICE_KEY_FL_TORQUE "ice.full_load.torque_Nm"

#endif /* HEV_MODEL_ICE_H */
