/* The optimiser (paper section 2.6.3, fig. 8): among the candidates the
 * supervisor and ICE manager leave, the one of least equivalent fuel
 * consumption, eq. 9-10: FC_eq = FC_ICE + s * P_TB / LHV. Without a
 * traction battery P_TB = 0 and this is the least fuel rate. P_TB is the
 * battery's chemical power OCV * I (hev__op.battery_chem_W), so that a
 * candidate pays for the battery's ohmic losses (docs/model/ecms.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CONTROL_OPTIMISER_H
#define HEV_CONTROL_OPTIMISER_H

#include "powertrain/powertrain.h"

/* Index of the chosen candidate, or -1 if none is feasible. Candidates the
 * controller admits come first, and among them those within the torque
 * reserve; ties (equal cost) go to the
 * lower ICE speed, then to the higher gear, so the choice is deterministic.
 * s_per_lhv = s / LHV in g/J. */
int32_t hev__optimise(const hev__op *ops, int32_t n, double s_per_lhv);

/* What a hybrid step's search saw. */
typedef struct hev__search_stats {
  int32_t candidates; /* evaluated (the columns of an ICE state not admitted only when needed) */
  int32_t feasible;   /* of them feasible */
  int32_t replayed;   /* columns replayed from a memo's records */
} hev__search_stats;

/* The same choice over the columns of a hybrid step, evaluated a column at
 * a time into ws (capacity hev__hybrid_max_levels) and compared at once:
 * nothing is kept but the best of each pass. The
 * candidate the supervisor (sup) and ICE manager (ice) admit is marked
 * admitted. The chosen candidate is evaluated again, in full, into *best.
 * ms (NULL: none) is the step's entry of a search's memo (control/memo.h):
 * its columns' records are replayed, the others costed and recorded;
 * bounded and prev as hev__optimise_choose's (the same choice).
 * Returns 1 if one was chosen, 0 if none is feasible. */
struct hev__memo;
struct hev__memo_step;
/* The search's choice: candidate level of column col; admitted: the
 * supervisor and the ICE manager admit it. */
typedef struct hev__choice {
  int32_t col, level, admitted;
} hev__choice;
/* hev__optimise_columns without the chosen candidate's full evaluation:
 * 1 chosen, 0 none feasible. outline: the columns are an outline
 * (hev__hybrid_columns_at) and every one the search costs is replayed from
 * ms; -1 if one has no record (lay them out in full and search again).
 * bounded: the first pass's best so far bounds the later columns
 * (hev__cost_bound), and with outline the candidate an earlier run chose
 * at this step, if it is in the first pass now, bounds them all: the same
 * choice, but stats->feasible then counts only the candidates costed (for
 * a run whose steps' counts nobody reads); without outline, the candidate
 * at prev (NULL: none; the last step's choice), evaluated first, does. */
int hev__optimise_choose(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols,
                         int32_t n_cols, const hev__sup_decision *sup, const hev__ice_decision *ice, double s_per_lhv,
                         const hev__cand_soa *ws, struct hev__memo *memo, struct hev__memo_step *ms, int outline,
                         int bounded, const hev__choice *prev, hev__choice *choice, hev__search_stats *stats);
int hev__optimise_columns(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols,
                          int32_t n_cols, const hev__sup_decision *sup, const hev__ice_decision *ice,
                          double s_per_lhv, const hev__cand_soa *ws, struct hev__memo *memo,
                          struct hev__memo_step *ms, int bounded, const struct hev__choice *prev, hev__op *best,
                          hev__search_stats *stats);

/* One column's best candidate of each pass ([0] admitted and within the
 * torque reserve, [1] admitted, [2] feasible): level -1 if none; the first
 * of least cost. For optimiser_avx2.c, which finds it in lanes for columns
 * of one gear (all but a series column with several traction parts). */
typedef struct hev__column_pick {
  int32_t level[3];
  double cost[3];
  int32_t n_feasible;
} hev__column_pick;
/* What decides a candidate's passes in a column: eqs. 9-10 and
 * hev__control_admits with the column's ICE state. */
typedef struct hev__pick_rule {
  double s_per_lhv;
  int32_t admitted_class; /* the column's ICE state is admitted */
  int32_t ice_on, allow_discharge, allow_charge;
  double power_min_W, power_max_W;
} hev__pick_rule;
void hev__optimise_pick_avx2(const hev__cand_soa *ws, int32_t n, const hev__pick_rule *rule, hev__column_pick *out);

#endif /* HEV_CONTROL_OPTIMISER_H */
