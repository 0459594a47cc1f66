/* A charge-sustaining search's memo (docs/performance.md): the search runs
 * the same cycle several times at different equivalence factors, and a
 * step's candidates differ from run to run only in what depends on the
 * battery's state (SoC, temperature), on the ICE's temperature (the
 * cold-start factor) and on the controller's admission. The rest, the
 * powertrain's answer to the step's demand, is recorded by the run that
 * first costs a column and replayed by the next ones (hev__cand_record):
 * the same numbers, without the power distribution and the maps; so are the
 * step's last two chosen candidates (hev__op_record), whose full evaluation
 * a later run that chooses one of them again replays (a search's runs
 * alternate between the two sides of the balance, and a step's choice
 * with them). Keyed by
 * the step of the cycle and checked against its demand, so a step whose
 * demand differs (a deficit step's trials) is costed in full.
 * Made once per vehicle, by its first charge-sustaining run (again for a
 * longer cycle), cleared by every such run, never allocated in a step.
 * Once its pool is full, a step reached but not recorded tries an outline
 * in every later run and gives up at its first column (a little time, no
 * other effect).
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CONTROL_MEMO_H
#define HEV_CONTROL_MEMO_H

#include "core/core.h"
#include "powertrain/powertrain.h"

/* Chosen candidates a step keeps. */
#define HEV__MEMO_CHOSEN 2

/* One step of the cycle: its demand (the key) and a record per column. */
typedef struct hev__memo_step {
  double key[4];          /* speed, force, power (bits), the DC/DC's HV power */
  int32_t n_cols;         /* 0: not reached yet */
  hev__cand_record *cols; /* n_cols, from the pool (NULL: no room) */
  /* the candidates the last two runs to keep one chose, [latest] the last
   * one's, and their records (from the pool; NULL: none yet, or no room) */
  int32_t chosen_col[HEV__MEMO_CHOSEN], chosen_level[HEV__MEMO_CHOSEN];
  hev__op_record *chosen[HEV__MEMO_CHOSEN];
  int32_t latest;
} hev__memo_step;

typedef struct hev__memo {
  int32_t cap_steps;     /* room in steps */
  int32_t n_steps;       /* steps of the run's cycle (<= cap_steps) */
  hev__memo_step *steps;
  char *pool; /* records, taken in order until it is full */
  size_t used, cap;
  int64_t recorded, replayed; /* columns, since the memo was made (for the tests and benchmarks) */
  int64_t outlined;           /* steps searched on an outline of their columns (step.c) */
  int64_t chosen_replayed;    /* steps whose chosen candidate was replayed from its record (step.c) */
  int64_t seeded;             /* steps whose replay an earlier run's choice bounded (optimiser.c; not the last step's) */
} hev__memo;

/* A memo for n_steps steps with at most budget_bytes of records; NULL when
 * the allocation fails (the run then costs every step in full). */
hev__memo *hev__memo_create(const hev__alloc *a, int32_t n_steps, size_t budget_bytes);
void hev__memo_destroy(const hev__alloc *a, hev__memo *m);
/* Forget every record, for a run of n_steps steps (<= cap_steps). */
void hev__memo_clear(hev__memo *m, int32_t n_steps);
/* Step k with demand d and n_cols columns: its entry, made on the first
 * visit; NULL if k is outside the memo, the demand is not the one recorded
 * or there is no room. */
hev__memo_step *hev__memo_step_at(hev__memo *m, int32_t k, const hev__demand *d, double dcdc_hv_W, int32_t n_cols);
/* 1 if step k has an entry (a run reached it) for demand d. */
int hev__memo_seen(const hev__memo *m, int32_t k, const hev__demand *d);
/* Record column col (n_levels candidates, costed into ws; dead: the column
 * was dead, nothing else is kept; slim: its fuel and ICE power are its grid
 * row's, hev__hybrid_slim_row, and are not kept) of step s, if there is
 * room. */
void hev__memo_keep(hev__memo *m, hev__memo_step *s, int32_t col, int32_t n_levels, int dead, int slim,
                    const hev__cand_soa *ws);

/* Step s's record of candidate `level` of column col, if it is one of those
 * kept there; else NULL. */
const hev__op_record *hev__memo_chosen(const hev__memo_step *s, int32_t col, int32_t level);
/* Room for the record of step s's chosen candidate (col, level), to be
 * filled by hev__hybrid_eval_kept; it becomes the latest: its own place if
 * it is kept already, else a free place or the older one's (the latest's
 * when the pool is full). NULL if there is no room at all. */
hev__op_record *hev__memo_choose(hev__memo *m, hev__memo_step *s, int32_t col, int32_t level);

#endif /* HEV_CONTROL_MEMO_H */
