/* The generic powertrain: which components exist and how they connect
 * (paper fig. 1), and the candidate generator that turns one step's wheel
 * demand into the set of operating points the controller chooses from
 * (paper section 2.4.2). This release has the ICE path through clutch,
 * gearbox and final drive; the electric machines of later releases add
 * candidates to the same set, never a separate code path.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_POWERTRAIN_POWERTRAIN_H
#define HEV_POWERTRAIN_POWERTRAIN_H

#include <math.h>

#include "control/ecms.h"
#include "control/supervisor.h"
#include "model/battery.h"
#include "model/driveline.h"
#include "model/em.h"
#include "model/eps.h"
#include "model/ice.h"
#include "model/planetary.h"
#include "model/thermal.h"
#include "model/road.h"
#include "powertrain/layout.h"

typedef struct hev__powertrain {
  hev__road road;
  double wheel_radius_m;
  hev__final_drive fd;
  hev__gearbox gb;
  hev__ice ice;
  double aux_power_W;        /* mechanical power the alternator takes from the ICE */
  double shift_min_radps;    /* lowest ICE speed in an engaged gear while driving */
  double launch_radps;       /* ICE speed while the launch clutch slips */
  double cutoff_radps;       /* lowest ICE speed with fuel cut-off in overrun */
  double torque_reserve;     /* fraction of full-load torque a preferred gear leaves */
  int32_t gear_rule;         /* gearbox.selection = rule: one gear a step, hev__gear_span */
  /* hybrids (hybrid = 0 for a conventional vehicle) */
  int32_t hybrid;
  hev__layout layout;
  int32_t has_em[HEV_EM_COUNT];
  hev__em em[HEV_EM_COUNT];
  hev__battery battery;
  hev__eps eps;
  hev__planetary planetary;
  hev__ecms ecms;
  hev__supervisor_params supervisor;
  hev__ice_manager_params ice_manager;
  hev__ice_thermal thermal;
  double ice_t0_C;
  /* the thermal network (lib/model/thermal.h): the ICE's node is the
   * warm-up model above, the battery's sets R0(T) */
  hev__thermal_net thermal_net;
  double battery_ea_J_per_mol, battery_tref_C; /* R0's Arrhenius factor */
  double node_t0_C[HEV__THERMAL_MAX_NODES];     /* initial temperatures of nodes 1.. (NaN: the run's ambient) */
  hev__availability avail[HEV__PM_COUNT]; /* hev__layout_availability of each mode, once per vehicle */
  int32_t n_ice_power;       /* ICE power levels per speed (0 .. full load), candidate grid */
  int32_t n_ice_speed;       /* ICE speeds for series and split modes (idle .. rated) */
  int32_t lanes;             /* candidates the search costs at a time: 1, 4 or 8 (hev__hybrid_lanes_available) */
  /* The series and split columns' ICE speeds (idle .. rated) and levels
   * are the same at every step, and so is what their candidates owe to the
   * ICE (and a series column's to its generators) alone: a row per ICE
   * speed, per vehicle (hev__hybrid_grid_fill). [0] series, [1] split;
   * NULL where the vehicle has no such mode. */
  const struct hev__grid_row *grid[2];
  int32_t grid_stride; /* entries of a row's tables */
} hev__powertrain;

/* One candidate operating point: everything needed to carry the step out
 * and to account for its energy. */
typedef struct hev__op {
  int32_t gear;          /* 0 = neutral (clutch open), 1.. */
  int32_t feasible;      /* the ICE can deliver it */
  int32_t preferred;     /* feasible and within the torque reserve */
  int32_t admitted;      /* the supervisor and ICE manager admit it (1 unless they say no) */
  int32_t clutch_slip;
  int32_t fuel_cut;
  double ice_speed_radps;
  double ice_torque_Nm;
  double ice_power_W;
  double fuel_g_per_s;
  double wheel_power_W;  /* power at the wheels through the driveline (delivered) */
  double brake_power_W;  /* absorbed by the friction brakes, >= 0 */
  double loss_clutch_W;
  double loss_gearbox_W;
  double loss_fd_W;
  double battery_power_W; /* terminal power, > 0 discharging (0 without a battery) */
  double battery_chem_W;  /* chemical power OCV * I, P_TB of the ECMS cost (eq. 10) */
  /* hybrids */
  int32_t mode;           /* enum hev__pmode */
  int32_t ice_on;
  double battery_current_A, battery_voltage_V;
  double em_speed_radps[HEV_EM_COUNT]; /* machine side */
  double em_torque_Nm[HEV_EM_COUNT];   /* machine side */
  double em_mech_W[HEV_EM_COUNT];      /* machine side, > 0 motoring */
  double em_el_W[HEV_EM_COUNT];        /* eq. 1, > 0 drawn from the bus */
  double loss_em_W;       /* sum of P_el - P_shaft over the machines (machine and coupling) */
  double loss_dcdc_W;
} hev__op;

/* control.ice_power_levels' upper bound (the grid's hulls of a series
 * column are made for at most this many levels). */
#define HEV__MAX_ICE_LEVELS 201
/* Most candidates one step of a conventional vehicle can produce: its
 * gears, neutral and the limit point. */
#define HEV__MAX_OPS (HEV__MAX_GEARS + 2)
/* Regeneration levels of a braking hybrid (machines absorb 100 % .. 0 % of
 * what they can, the brakes the rest) and idle-charging levels at rest. */
#define HEV__HYBRID_REGEN_LEVELS 5

/* The step's demand at the wheels. */
typedef struct hev__demand {
  double speed_mps;
  double force_N;
  double power_W; /* force * speed, eq. A5 */
} hev__demand;

/* Fill ops (capacity HEV__MAX_OPS) with every admissible operating point
 * for demand d; returns how many. Pure: reads pt, writes ops only. */
int32_t hev__candidates(const hev__powertrain *pt, const hev__demand *d, hev__op *ops);
/* The operating point at the powertrain's limit when no candidate is
 * feasible: the admissible gear that delivers the most wheel power at full
 * load; above the speed top gear allows, the clutch open (nothing
 * delivered). Always returns 1. */
int hev__limit_op(const hev__powertrain *pt, const hev__demand *d, hev__op *op);

/* Gear g (0-based) with the gearbox input at w_in is within the ICE's
 * speed window while driving in gear: at most ice.max_speed_rpm and, from
 * second gear on, at least the shift speed (first gear runs slower with its
 * launch clutch slipping). A NaN speed is not refused here. */
static inline int hev__gear_in_window(const hev__powertrain *pt, int32_t g, double w_in) {
  return !(w_in > pt->ice.max_speed_radps || (g > 0 && w_in < pt->shift_min_radps));
}
/* The launch clutch slips in gear g at w_in: first gear below the launch
 * speed, at which the ICE then runs (hev__gear_ice_speed). */
static inline int hev__gear_slips(const hev__powertrain *pt, int32_t g, double w_in) {
  return g == 0 && w_in < pt->launch_radps;
}
static inline double hev__gear_ice_speed(const hev__powertrain *pt, int32_t g, double w_in) {
  return hev__gear_slips(pt, g, w_in) ? pt->launch_radps : w_in;
}

/* The gears (0-based, *first .. *last) whose candidates a moving step lays
 * out for gearbox-input power p_gb_in_W at final-drive input speed w_fd:
 * every gear, or with gear_rule the one the gear-selection rule picks from
 * the demand alone (docs/model/driveline.md). Admissibility (the ICE's
 * speed window, hev__gear_in_window) is the caller's check, as without the
 * rule. */
void hev__gear_span(const hev__powertrain *pt, double w_fd, double p_gb_in_W, int32_t *first, int32_t *last);

/* ------------------------------------------------------------ hybrids
 *
 * The candidate search of a hybrid works on columns: sets of candidates in
 * which every speed is fixed (a gear, or an ICE speed), so that the
 * machines' limits and map rows, the ICE's map row and full-load torque
 * are looked up once per column; the candidates of a column differ in one
 * level (ICE power, ICE torque, regeneration share). The controller
 * evaluates them one at a time (hev__hybrid_eval) and keeps no array of
 * candidates (docs/performance.md). */

/* A machine at a shaft speed fixed for a column. */
typedef struct hev__em_node {
  int32_t pos;               /* enum hev_em_position */
  int32_t next;              /* the step's next node of the same machine (hev__hybrid_step), -1: none */
  double w_shaft;            /* speed of the shaft it drives, rad/s */
  double cap_motor, cap_gen; /* shaft power it can deliver / absorb there, magnitudes, W */
  double inv_w_shaft;        /* 1 / w_shaft (0 at rest) */
  double motor_k, gen_k;     /* machine torque per shaft torque: 1 / (r eta) motoring, eta / r generating */
  hev__em_row row;           /* map row and torque range at its own speed */
} hev__em_node;

/* What the optimiser needs of one candidate. */
typedef struct hev__cand {
  int32_t feasible, preferred, ice_on, gear;
  double ice_power_W;     /* brake power, for the ICE manager's rate limit */
  double fuel_g_per_s;
  double sum_el_W;        /* the machines' electrical power, eq. 1 */
  double battery_power_W; /* terminal, eq. 7, > 0 discharging */
  double battery_chem_W;  /* OCV * I, the P_TB of eq. 10 */
} hev__cand;

/* The candidates of one column, structure of arrays (capacity
 * hev__hybrid_max_levels rounded up to a multiple of HEV__LEVEL_BLOCK, a
 * multiple of the search's lanes: it fills whole blocks of lanes). */
#define HEV__LEVEL_BLOCK 8
typedef struct hev__cand_soa {
  int32_t *feasible, *preferred, *gear;
  double *fuel_g_per_s, *battery_power_W, *battery_chem_W, *ice_power_W;
  /* what does not depend on the battery's state, for a search's memo
   * (hev__cand_record): mech bit 0 feasible before the battery's answer,
   * bit 1 within the torque reserve; the map's fuel rate before the
   * cold-start factor */
  int32_t *mech;
  double *fuel_map_g_per_s;
  void *lanes; /* the search's workspace, hev__hybrid_lane_bytes */
} hev__cand_soa;

/* A column's candidates as far as they do not depend on the battery's
 * state (SoC, temperature), the ICE's temperature or the controller: the
 * powertrain's answer to the step's demand, the same in every run of a
 * cycle (a charge-sustaining search runs it several times;
 * docs/performance.md). In blocks of four candidates, one stream for the
 * replay: mech is hev__cand_soa.mech | gear << 2, battery_power_W eq. 7's
 * terminal power. */
typedef struct hev__cand_block {
  double fuel_map_g_per_s[4], ice_power_W[4], battery_power_W[4];
  int32_t mech[4];
} hev__cand_block;
/* A grid column's blocks (hev__hybrid_slim_row): its fuel rates and ICE
 * powers are the grid row's at each level, as the search took them, so
 * only the rest is kept (48 bytes a block instead of 112). */
typedef struct hev__cand_slim {
  double battery_power_W[4];
  int32_t mech[4];
} hev__cand_slim;
typedef struct hev__cand_record {
  int32_t n_levels;         /* 0: none recorded */
  int32_t dead;             /* the column was dead (hev__column.dead): no blocks */
  hev__cand_block *blocks;  /* ceil(n_levels / 4); NULL in a slim record */
  hev__cand_slim *slim;     /* ceil(n_levels / 4) of a grid column; else NULL */
} hev__cand_record;

enum hev__column_kind {
  HEV__COL_STOP = 0,     /* at rest, ICE off: one candidate */
  HEV__COL_IDLE = 1,     /* at rest, ICE idling, machines on its shaft charging: levels */
  HEV__COL_ELECTRIC = 2, /* ICE off, one gear; levels = regeneration shares when braking */
  HEV__COL_PARALLEL = 3, /* in gear, traction: levels = ICE power 0 .. full load */
  HEV__COL_OVERRUN = 4,  /* in gear, braking: regeneration levels x (idle at zero power, fuel cut-off) */
  HEV__COL_SERIES = 5,   /* one ICE speed: levels = ICE power x traction gear */
  HEV__COL_SPLIT = 6     /* one ICE speed: levels = ICE torque 0 .. full load */
};

typedef struct hev__column {
  int32_t kind, mode;     /* enum hev__column_kind, enum hev__pmode */
  int32_t gear;           /* 1-based, 0 = none */
  int32_t n_levels;       /* candidates in the column */
  int32_t ice_on;         /* the ICE runs in every candidate of the column (else in none) */
  int32_t dead;           /* every candidate is infeasible (a machine beyond its speed limit) */
  int32_t outline;        /* laid out in outline only (hev__hybrid_columns_at): never costed */
  int32_t slip;           /* parallel: the launch clutch slips */
  double slip_factor;     /* parallel: gearbox input speed / ICE speed (1 without slip) */
  int32_t fuel_cut_ok;    /* overrun: fuel cut-off allowed at this speed */
  double w_in;            /* parallel: gearbox input speed */
  double w_ice, t_max, p_max; /* ICE speed, full-load torque and power there */
  double t_lim, t_pref;   /* t_max with the feasibility tolerance; within the torque reserve below it */
  double inv_w_ice;       /* 1 / w_ice (0 without the ICE) */
  double pla_k, ring_k;   /* split: planetary machine torque and ring power (at the final drive) per ICE torque */
  double p_drag;          /* overrun: power the dragged ICE absorbs (< 0) */
  double p_gen_max;       /* idle: what the generators can absorb */
  hev__ice_row row;       /* the ICE map row at w_ice */
  int32_t grid_speed;     /* series, split: the ICE speed's index in the grid (0 .. n_ice_speed - 1) */
  const struct hev__grid_row *grid; /* series, split: its row of the grid (NULL: none, computed) */
  double fuel_factor;     /* on the map's fuel: the cold-start factor of the step (1 when warm) */
  /* machines: input side (P2 at the gearbox input, P1/P0 on the crank),
   * output side (P3 at the final-drive input, then P4 at the wheels) */
  const hev__em_node *in[3], *out[4]; /* the step's nodes (hev__hybrid_step.nodes) */
  int32_t n_in, n_p3, n_out;
  const hev__em_node *gen[2]; /* series, idle: generators on the ICE shaft */
  int32_t n_gen;
  const hev__em_node *trac[5]; /* electric: traction machines, output side first, P2 last */
  int32_t n_trac, trac_p2;
  hev__em_row pla_row;    /* split: the planetary machine at its eq. 6 speed */
  int32_t n_spin;         /* machines that turn without torque (speed limit only) */
  int32_t spin_pos[HEV_EM_COUNT], spin_ok[HEV_EM_COUNT];
  double spin_speed[HEV_EM_COUNT];
  int32_t first_traction, n_tractions; /* series: the step's traction parts, one per gear */
} hev__column;

/* A series or split column's row of the grid (hev__powertrain.grid): the
 * ICE's part of the column at that speed and, at level k (ICE power for
 * series, torque for split), what the plan and a series column's
 * generators give, the bits the search computes. */
typedef struct hev__grid_row {
  hev__column ice; /* the column's ICE fields at that speed: w_ice, inv_w_ice, t_max, t_lim, t_pref, p_max, row */
  hev__em_node gen[2]; /* series: the generators' nodes at that speed (ice.n_gen of them; a column's gen points here) */
  const double *fuel;      /* the map's fuel rate */
  const double *t_ice;     /* split: the ICE's torque */
  const double *p_ice;     /* series: the ICE's power */
  const double *gen_el[2]; /* series: each generator's electric power (eq. 1), slot by slot */
  const int32_t *mech;     /* series: bit 0 feasible as far as the ICE and generators decide, bit 1 within the torque reserve */
  const double *gen_out;   /* series: the power the generators give the bus, -(gen_el[0] + gen_el[1]) */
  const int32_t *hull;     /* the lower convex hull over the levels, n_hull vertices (0: none): split of (t_ice,
                            * fuel); series of (the power the generators give, fuel) over the feasible levels */
  int32_t n_hull;
} hev__grid_row;

/* The grid row whose tables hold column c's fuel rate and ICE power at
 * every level (a split column, a series column with one traction part:
 * level k is the row's entry k), for a slim record; NULL for any other
 * column. In outline too. */
const hev__grid_row *hev__hybrid_slim_row(const hev__powertrain *pt, const hev__column *c);

/* A split column's planetary factors at ICE speed w_ice and final-drive
 * speed w_fd: the planetary machine's speed (eq. 6), its torque per ICE
 * torque (eq. 5, linear) and the ring's power at the final drive per ICE
 * torque. */
static inline void hev__split_factors(const hev__powertrain *pt, double w_ice, double w_fd, double *w_pla,
                                      double *pla_k, double *ring_k) {
  *w_pla = pt->planetary.sun_reduction * hev__pla_sun_speed(&pt->planetary, w_ice, w_fd);
  *pla_k = hev__pla_machine_torque(&pt->planetary, 1.0);
  *ring_k = hev__pla_output_torque(&pt->planetary, 1.0) * w_fd;
}

/* What the columns of one step share. */
typedef struct hev__hybrid_step {
  hev__demand demand;
  double w_wheel, w_fd;                /* wheel and final-drive input speeds */
  hev__battery_point battery;          /* OCV and R0 at the step's SoC */
  double p_dis_max_W, p_chg_max_W;     /* battery limits over the step */
  double p_dis_lim_W, p_chg_lim_W;     /* the same with the feasibility tolerance */
  double dcdc_hv_W, dcdc_loss_W;       /* eq. A6 for the LV load */
  double p_fd_in_W;                    /* the demand at the final-drive input */
  double p_gb_in_W[HEV__MAX_GEARS];    /* and at the gearbox input, per gear */
  int32_t gear_lo, gear_hi;            /* the gears (0-based) the step lays out: hev__gear_span */
  int32_t n_cols;                      /* the step's columns (hev__hybrid_columns_at) */
  /* set by the caller: braking in gear laid out as traction is (the ICE's
   * power grid, the brakes taking what the machines cannot absorb), the
   * fallback when no braking candidate is feasible (docs/model/hybrid.md) */
  int32_t braking_ice_power;
  /* set by the caller: at rest, the idle column's top charging level at
   * idle_p_gen_W (its levels its fractions), not at all the machines can
   * absorb: the fallback when nothing at rest is feasible, a battery window
   * the levels miss (hev__hybrid_idle_top; docs/model/hybrid.md) */
  int32_t idle_fit;
  double idle_p_gen_W;
  int32_t n_traction, traction_ready;  /* traction_ready: the parts below computed (an outline counts them only) */
  hev__op traction[HEV__MAX_GEARS + 1]; /* series: the traction part of each gear */
  hev__cand trac_cand[HEV__MAX_GEARS + 1];
  /* the distinct machine nodes of the step's columns, which point to them:
   * a node is computed once a step (cap_nodes: hev__hybrid_max_nodes) */
  int32_t n_nodes, cap_nodes;
  int32_t node_first[HEV_EM_COUNT]; /* a machine's first node, -1: none yet (then hev__em_node.next) */
  hev__em_node *nodes;
} hev__hybrid_step;

/* Most columns one step of this vehicle can have, most candidates in a
 * column (the workspace sizes). */
int32_t hev__hybrid_max_columns(const hev__powertrain *pt);
int32_t hev__hybrid_max_levels(const hev__powertrain *pt);
/* Most machine nodes one step can have (hev__hybrid_step.cap_nodes). */
int32_t hev__hybrid_max_nodes(const hev__powertrain *pt);
/* 1 if the search can cost `lanes` (1, 4 or 8) candidates at a time on
 * this processor: 4 where the library has its AVX2 unit and the processor
 * AVX2, 8 where it has its AVX-512 unit and the processor AVX-512 F, VL and
 * DQ besides. */
int hev__hybrid_lanes_supported(int32_t lanes);
/* The lanes a vehicle's search uses on this processor (the value for
 * hev__powertrain.lanes): 8 where supported and measured faster than 4
 * (docs/performance.md: processors whose 512-bit units are full width), else
 * 4 where supported, else 1. Every width gives the same bits. */
int32_t hev__hybrid_lanes_available(void);
/* Bytes of the workspace hev__hybrid_eval_column needs besides the arrays
 * (hev__cand_soa.lanes; 0: none) for every width the processor supports
 * (a test may set pt->lanes to any of them); 0 if pt->lanes is 1. */
size_t hev__hybrid_lane_bytes(const hev__powertrain *pt);
/* A cost the search's choice is known to be at most (a candidate of the
 * first pass has it): an evaluation or a replay may leave out, as
 * infeasible, a candidate whose cost (eqs. 9-10) is surely above it. With
 * s_per_lhv >= 0 the cost is at least fuel + s_per_lhv * P_bat, since the
 * chemical power OCV * I is at least the terminal power U * I (the ohmic
 * loss R I^2 >= 0), and P_bat (eq. 7) at least the sum of the machines'
 * shaft powers and the bus's fixed loads, a machine's electric power being
 * at least its shaft power (eq. 1 with efficiencies <= 1, both ways);
 * "surely" leaves a relative margin of 1e-12 for the rounding. Never for a
 * column being recorded: what it leaves out is not costed. */
typedef struct hev__cost_bound {
  double s_per_lhv; /* >= 0 */
  double cost;
} hev__cost_bound;
/* column_avx2.c: the workspace, and the column in lanes (0 if the column is
 * left to the scalar code; else 1 + hev__hybrid_eval_column's answer). */
size_t hev__hybrid_lane_bytes_avx2(const hev__powertrain *pt);
int hev__hybrid_eval_column_avx2(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                                 const hev__cost_bound *bound, const hev__cand_soa *out);
/* column_avx512.c: the same in eight lanes (a memo's records are replayed
 * in four: hev__hybrid_replay_column_avx2). */
size_t hev__hybrid_lane_bytes_avx512(const hev__powertrain *pt);
int hev__hybrid_eval_column_avx512(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                                   const hev__cost_bound *bound, const hev__cand_soa *out);
/* Column c's candidates from its record (the same column of the same
 * demand, an earlier run) and the battery's answer at this step's state:
 * the numbers hev__hybrid_eval_column gives (the same code for the
 * battery, the record's values for the rest). c->fuel_factor must be
 * finite and > 0 (then fuel_factor * 0 = 0 where the fuel is cut). */
/* hev__hybrid_replay_column returns 1 if a candidate is feasible (0: the
 * column has none to pick from); the _avx2 one 1 + that (0: left to the
 * scalar code). */
int hev__hybrid_replay_column(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                              const hev__cand_record *rec, const hev__cost_bound *bound, const hev__cand_soa *out);
int hev__hybrid_replay_column_avx2(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                                   const hev__cand_record *rec, const hev__cost_bound *bound,
                                   const hev__cand_soa *out);
/* Candidate `level` of column c from its record, as
 * hev__hybrid_replay_column gives it without a bound (its feasible,
 * preferred, gear, fuel, ICE, battery and chemical powers). */
void hev__hybrid_replay_level(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                              const hev__cand_record *rec, int32_t level, hev__cand *out);
/* 1 if no candidate of column c (laid out in full or in outline) can cost
 * less than the bound: a floor for the whole column, before its
 * candidates. A parallel column in gear without a slipping clutch and
 * without machines downstream of the gearbox: a feasible candidate's
 * machines give the gearbox input what the ICE leaves of its demand
 * (p_gb_in, to output_side's 1e-6 W through the driveline), so with
 * lossless machines its terminal power is at least fixed + p_gb_in - P_ICE,
 * and its cost at least the least over the ICE's torques of fuel - s/LHV
 * P_ICE, plus s/LHV (fixed + p_gb_in): the map row's hulls bound that
 * (hev__ice_row_floor). A power split's column without machines at the
 * wheels: the floor of column_lanes.h's split_floor over its levels, from
 * its grid row's hull. A series column: its candidates' terminal power is
 * exactly their traction part's, their generators' and the fixed loads, so
 * the least over its feasible levels of the fuel less s/LHV the generated
 * power (its grid row's hull), plus s/LHV (fixed + the least feasible
 * traction part). 0 for any other column. */
int hev__hybrid_column_beyond(const hev__powertrain *pt, hev__hybrid_step *hs, const hev__column *c,
                              const hev__cost_bound *bound);
/* 1 if the bound leaves out a candidate of fuel rate fuel (the cold-start
 * factor's) and terminal power p (bound NULL: never). */
static inline int hev__replay_beyond(const hev__cost_bound *bound, double fuel, double p) {
  if (!bound) return 0;
  double b_p = bound->s_per_lhv * p, tol = 1e-12 * (fabs(fuel) + fabs(b_p) + fabs(bound->cost));
  return (fuel + b_p) - bound->cost > tol; /* NaN: no */
}
/* Bytes the grid's rows and tables of pt need (0: no series or split
 * mode), and the grid made in mem (aligned for doubles), pointed to by
 * pt->grid. */
size_t hev__hybrid_grid_bytes(const hev__powertrain *pt);
void hev__hybrid_grid_fill(hev__powertrain *pt, void *mem);
/* Lay out the columns of demand d with the battery at soc over dt_s (room
 * for hev__hybrid_max_columns(pt)); returns how many. ice_fuel_factor (>= 1,
 * 1 when warm) multiplies the ICE map's fuel rate in every candidate: the
 * cold-start factor (hev__ice_cold_fuel_factor). */
int32_t hev__hybrid_columns(const hev__powertrain *pt, const hev__demand *d, double soc, double dt_s,
                            double ice_fuel_factor, hev__hybrid_step *hs, hev__column *cols);
/* The same columns (the same order and count) in part: deep is
 * HEV__LAYOUT_FULL (hev__hybrid_columns), a column's index (that column
 * made full, the others left as they are), or HEV__LAYOUT_OUTLINE (every column in
 * outline: kind, mode, gear, levels, ICE state and speed, fuel factor, the
 * series traction parts counted, dead = 0; no machine nodes, no ICE row,
 * nothing a candidate could be costed with). The step's shared part (hs:
 * speeds, battery point and limits, DC/DC, demands) is always complete; a
 * column's index must follow the outline (or full layout) of the same step (d, soc, dt_s),
 * whose shared part it keeps. For a memo's replay (control/memo.h), which
 * needs no more. */
#define HEV__LAYOUT_FULL (-1)
#define HEV__LAYOUT_OUTLINE (-2)
int32_t hev__hybrid_columns_at(const hev__powertrain *pt, const hev__demand *d, double soc, double dt_s,
                               double ice_fuel_factor, hev__hybrid_step *hs, hev__column *cols, int32_t deep);
/* Column c of a step laid out in outline (hev__hybrid_columns_at) made
 * full, as HEV__LAYOUT_FULL would have made it; nothing if it is full. */
void hev__hybrid_deepen(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *c);
/* At rest, with the step laid out (hev__hybrid_columns_at): the battery's
 * terminal power when the machines on the idling ICE's shaft absorb p_gen_W
 * from it (the idle column's top level at p_gen_W), into *battery_W, and
 * the most they can absorb, into *cap_W. 0 if the step has no idle column
 * (a vehicle without machines on the ICE's shaft). */
int hev__hybrid_idle_top(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols, int32_t n_cols,
                         double p_gen_W, double *battery_W, double *cap_W);
/* Candidate `level` (0 .. n_levels - 1) of column c, in full: machine
 * operating points (eqs. 1-6), the bus balance (eq. 7) and the battery's
 * answer (eqs. A7-A12). Infeasible candidates have feasible = 0. */
void hev__hybrid_eval(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, int32_t level,
                      hev__op *op);
/* A candidate's answer as far as it does not depend on the battery's state
 * or the ICE's temperature: hev__hybrid_eval's before eqs. A7-A12 and the
 * cold-start factor. A search's memo keeps the chosen candidate's of each
 * step (control/memo.h), so that a later run that chooses it again needs
 * neither the column in full nor the machines. */
typedef struct hev__op_record {
  hev__op op; /* the machines, ICE and driveline; its battery fields not yet */
  double fuel_map_g_per_s, ice_power_W, sum_el_W, battery_power_W;
  int32_t feasible, preferred, ice_on, gear;
} hev__op_record;
/* hev__hybrid_eval that also keeps that part in *rec (NULL: none). */
void hev__hybrid_eval_kept(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, int32_t level,
                           hev__op *op, hev__op_record *rec);
/* The candidate of rec in full at this step's state: the numbers
 * hev__hybrid_eval gives for the candidate rec was kept from (the same
 * column of the same demand), with c->fuel_factor (finite and > 0, as for
 * hev__hybrid_replay_column) and the step's battery (hs, an outline's is
 * enough). */
void hev__hybrid_eval_replay(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                             const hev__op_record *rec, hev__op *op);
/* Every candidate of column c, only what the optimiser needs, into out:
 * the same numbers hev__hybrid_eval gives (it is the same code). bound
 * (NULL: none): in lanes, a planned column's candidate whose cost with
 * lossless machines is surely above it is left out after the power
 * distribution, before the machines' maps and the battery
 * (hev__cost_bound). Returns 0 if it knows that no candidate is feasible
 * (the optimiser then reads nothing of out), else 1. */
int hev__hybrid_eval_column(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                            const hev__cost_bound *bound, const hev__cand_soa *out);

#endif /* HEV_POWERTRAIN_POWERTRAIN_H */
