/* Whole runs over a cycle: the loop behind hev_run and the procedures, the
 * phase results of a run, and the charge-sustaining search of s_const.
 * Arguments are checked by the callers (lib/api).
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_SIM_RUN_H
#define HEV_SIM_RUN_H

#include "cycle/cycle.h"
#include "sim/vehicle.h"

/* Where a run writes what it reports besides the vehicle's totals; every
 * member may be zero. */
typedef struct hev__run_io {
  hev_state *trace;       /* one state per step, stride bytes apart */
  uint32_t trace_stride;
  uint32_t phase_stride;  /* bytes between phase results */
  hev_phase_result *phases;
  int64_t phase_capacity; /* checked by the caller: room for every phase of the run */
  hev_trace_fn sink;
  void *user;
} hev__run_io;

/* Phase results of one drive of the cycle (a cycle without phases: one). */
int32_t hev__run_phases_per_drive(const struct hev_cycle *c);

/* One step with its inputs checked against the hev_step limits (the error
 * names the input, its value and the rule). */
int hev__run_step(struct hev_vehicle *v, double dt, double speed, double accel, double slope);
/* Copy the state, at most out->struct_size bytes, keeping that size. */
void hev__run_copy_state(const struct hev_vehicle *v, hev_state *out);

/* Reset to the cycle's first time, then drive the cycle v->repeats times
 * back to back (the state carries over). v->drives counts the drives
 * completed (a failed run's partial drive is not counted, nor its phases). */
int hev__run_cycle(struct hev_vehicle *v, const struct hev_cycle *c, const hev__run_io *io);

/* Search s_const so that a run ends at its initial SoC within tol
 * (docs/model/hybrid.md); sets v->s_const, the cs_* fields and
 * v->cs_runs. The vehicle's last run is one of the search's, not
 * necessarily at the s it keeps. */
int hev__run_charge_sustain(struct hev_vehicle *v, const struct hev_cycle *c, double tol);
/* The memo of the runs of cycle c that follow (control/memo.h): a
 * charge-sustaining search and its final run replay the candidates' parts
 * that do not depend on the battery's or the ICE's state from the first run
 * that costed them. Made by the vehicle's first such run (and for a longer
 * cycle), cleared by the others; without memory for it the runs cost every
 * step (the same results). hev__run_memo_close stops its use. */
void hev__run_memo_open(struct hev_vehicle *v, const struct hev_cycle *c);
void hev__run_memo_close(struct hev_vehicle *v);
/* The memo opened (cleared) for every run of cycle c until
 * hev__run_memo_release, which hev__run_memo_open and _close then leave
 * alone: a procedure's runs of one vehicle over one cycle (from other
 * initial SoCs, ICE temperatures and equivalence factors) replay what the
 * first one costed. */
void hev__run_memo_hold(struct hev_vehicle *v, const struct hev_cycle *c);
void hev__run_memo_release(struct hev_vehicle *v);

#endif /* HEV_SIM_RUN_H */
