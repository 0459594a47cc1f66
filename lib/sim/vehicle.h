/* The simulation instance behind hev_vehicle: the powertrain built from a
 * spec, the state, the running totals and the candidate workspace. All
 * memory is allocated at creation; stepping never allocates.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_SIM_VEHICLE_H
#define HEV_SIM_VEHICLE_H

#include "core/core.h"
#include "model/fuel.h"
#include "control/optimiser.h"
#include "powertrain/powertrain.h"

struct hev_spec;

/* Entries of hev_summary.time_mode_s: the values of enum hev_mode. */
#define HEV__MODE_COUNT 8

/* Running sums since reset; energies in J, signed where it says so. */
typedef struct hev__totals {
  int32_t steps, deficit_steps, gear_shifts;
  double time_s, distance_m, fuel_g, fuel_energy_J;
  double wheel_pos_J, wheel_neg_J; /* demanded, eq. A5 */
  double wheel_net_J;              /* what the vehicle received: delivered traction + demanded braking */
  double deficit_J;
  double ice_on_s, ice_work_on_J, ice_pos_J, ice_work_J; /* ICE brake work, signed */
  double clutch_J, gearbox_J, fd_J, brake_J, aux_J, storage_J;
  double em_J, battery_J, dcdc_J; /* hybrid losses */
  int32_t ice_starts;
  int32_t control_overrides; /* steps where nothing the controller admits was feasible */
  double time_mode_s[HEV__MODE_COUNT];
  double time_supervisor_s[6];    /* by enum hev_supervisor_state */
  double time_propulsion_s[4];    /* by enum hev_propulsion_mode */
  double candidates; /* evaluated by the optimiser (a count) */
} hev__totals;

struct hev_vehicle {
  hev__alloc alloc;
  hev__err err;
  hev__powertrain pt;
  const hev__fuel *fuel;
  double fuel_density_kg_per_l;
  double willans_g_per_MJ; /* of the fuel and ice.aspiration (the charge-balance correction) */
  hev_state state;  /* the library's full-size copy */
  double time0_s;   /* time of the first sample (hev_run), 0 for hev_step */
  hev__totals tot;
  hev__op ops[HEV__MAX_OPS];
  /* hybrids */
  hev__column *cols;       /* candidate columns, hev__hybrid_max_columns entries */
  hev__hybrid_step *hstep; /* what the columns of a step share */
  hev__cand_soa cand;      /* one column's candidates, hev__hybrid_max_levels entries each */
  void *cand_mem;          /* the one allocation behind cand */
  void *grid_mem;          /* the ICE grid behind pt.grid (hev__hybrid_grid_fill) */
  hev__op hop;             /* the chosen candidate of the last hybrid step */
  hev__choice last_choice; /* its column and level in a full layout (col -1: none), a bound's first guess */
  hev__op hop_try;         /* a deficit step's trial */
  double soc0;        /* initial SoC of the run */
  double s_const;     /* equivalence factor in force (ecms.s_const, or the run's) */
  double soc0_spec, s_const_spec; /* the vehicle description's */
  int32_t off_vehicle_charging; /* battery.off_vehicle_charging: a plug-in hybrid (phev-wltp) */
  int32_t cs_runs, cs_balanced;   /* the last charge-sustaining search: its runs */
  double cs_last_s;               /* the s of its last run (the vehicle's state is that run's) */
  int32_t cs_status;              /* enum hev_cs_status */
  double cs_s_lo, cs_g_lo, cs_s_hi, cs_g_hi; /* its runs closest to balance from each side */
  /* a charge-depleting run */
  int32_t charge_depleting;       /* the run is one */
  int32_t cd_active;              /* the SoC has not yet come down to the CS level */
  int32_t repeats;                /* times the cycle is driven */
  hev__totals cd_tot;             /* the totals when the CS level was reached */
  hev__ice_state ice_state; /* the ICE manager's view: on, time in state, temperature (node 0's) */
  double node_T_C[HEV__THERMAL_MAX_NODES]; /* the thermal network's temperatures */
  int32_t ice_start;        /* enum hev_ice_start of the run */
  double ice_t0_C;          /* the ICE temperature the run starts from */
  int32_t drives;           /* drives of the cycle since the reset (lib/sim/run.c) */
  int32_t phases_per_drive; /* phase results per drive of the run's cycle; 0 for hev_step */
  struct hev_cycle *procedure_cycle; /* the last procedure's own cycle: its phase names are in the results */
  int32_t integrator;       /* enum hev_integrator of the run */
  int32_t substeps;         /* explicit sub-steps per step */
  double ambient_spec_C;    /* the vehicle description's ambient_C (pt.thermal.ambient_C is the run's) */
  struct hev__cvode *cvode; /* created by the first run that asks for CVODE */
  struct hev__memo *memo;   /* charge-sustaining runs' memo of their steps (control/memo.h), made by the first */
  size_t memo_bytes;        /* control.cs_memo_MiB: its pool (0: none) */
  int32_t memo_on;          /* a charge-sustaining run uses it */
  int32_t memo_held;        /* a procedure keeps it on for all its runs of one cycle (lib/procedure) */
  int32_t memo_step;        /* the step of the cycle being run, its key there */
  int32_t memo_bounded;     /* the step's feasible count is not read: its replay may be bounded (optimiser.h) */
  int32_t in_run;           /* hev_run is in progress: its trace callback may only read the vehicle */
};

/* Build from a validated spec; on failure err names the key. */
int hev__vehicle_build(struct hev_vehicle *v, const struct hev_spec *spec, hev__err *err);
void hev__vehicle_release(struct hev_vehicle *v);
/* The parts a vehicle's rebuild can take again instead of building them:
 * the ICE's and the machines' tables, functions of their parameters (a
 * fleet's rows often differ in the road load and the mass only). */
#define HEV__PARTS_ICE 8 /* the last vehicles' engines kept (a mixed fleet: one per preset) */
#define HEV__PARTS_EM 16 /* and machines */
typedef struct hev__vehicle_parts {
  int32_t n_ice, n_em; /* oldest first */
  hev__ice ice[HEV__PARTS_ICE];
  hev__em em[HEV__PARTS_EM];
} hev__vehicle_parts;
/* Move v's parts of default maps into *parts (v keeps the others, which
 * its release frees), freeing the oldest parts kept when there is no room. */
void hev__vehicle_keep_parts(struct hev_vehicle *v, hev__vehicle_parts *parts);
/* hev__vehicle_build taking from *parts (NULL: none) what was built from
 * the same parameters; the rest stays in *parts. */
int hev__vehicle_build_from(struct hev_vehicle *v, const struct hev_spec *spec, hev__vehicle_parts *parts,
                            hev__err *err);
/* Free what *parts holds. */
void hev__vehicle_free_parts(const hev__alloc *a, hev__vehicle_parts *parts);
void hev__vehicle_reset(struct hev_vehicle *v, double time0_s);
/* One step with checked inputs. */
int hev__vehicle_step(struct hev_vehicle *v, double dt_s, double speed_mps, double accel_mps2,
                      double slope_percent);
/* The results of the phase between the totals `from` and `to`; fills
 * everything but cycle_index, phase_index and name. */
void hev__vehicle_phase(const struct hev_vehicle *v, const hev__totals *from, const hev__totals *to,
                        hev_phase_result *out);
/* The summary of the totals (the energy audit included). */
void hev__vehicle_summary(const struct hev_vehicle *v, hev_summary *out);

#endif /* HEV_SIM_VEHICLE_H */
