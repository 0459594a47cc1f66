/* SPDX-License-Identifier: BSD-3-Clause */
#include "control/optimiser.h"

#include "control/memo.h"

#include <assert.h>
#include <math.h>

/* Lower cost; at equal cost the lower ICE speed, then the higher gear. */
static int better_key(double ca, double wa, int32_t ga, double cb, double wb, int32_t gb) {
  if (ca != cb) return ca < cb;
  if (wa != wb) return wa < wb;
  return ga > gb;
}

static int better(const hev__op *a, double ca, const hev__op *b, double cb) {
  return better_key(ca, a->ice_speed_radps, a->gear, cb, b->ice_speed_radps, b->gear);
}

int32_t hev__optimise(const hev__op *ops, int32_t n, double s_per_lhv) {
  /* Passes: admitted and within the torque reserve, then admitted and
   * feasible, then anything feasible (the caller reports that step). */
  for (int pass = 0; pass < 3; pass++) {
    int32_t best = -1;
    double best_cost = 0.0;
    for (int32_t i = 0; i < n; i++) {
      int ok = pass == 0 ? ops[i].preferred && ops[i].admitted : pass == 1 ? ops[i].feasible && ops[i].admitted
                                                                            : ops[i].feasible;
      if (!ok) continue;
      double cost = ops[i].fuel_g_per_s + s_per_lhv * ops[i].battery_chem_W; /* eq. 9-10 */
      if (!isfinite(cost)) continue; /* a broken candidate is never chosen */
      if (best < 0 || better(&ops[i], cost, &ops[best], best_cost)) {
        best = i;
        best_cost = cost;
      }
    }
    if (best >= 0) return best;
  }
  return -1;
}

/* The best candidate so far of one pass. */
typedef struct pick {
  int32_t col, level; /* col < 0: none yet */
  int32_t gear;
  double cost, ice_speed;
} pick;

static void offer(pick *p, int32_t col, int32_t level, double cost, double ice_speed, int32_t gear) {
  if (p->col >= 0 && !better_key(cost, ice_speed, gear, p->cost, p->ice_speed, p->gear)) return;
  p->col = col;
  p->level = level;
  p->gear = gear;
  p->cost = cost;
  p->ice_speed = ice_speed;
}

/* hev__control_admits with the column's ICE state, as the passes [0] and
 * [1] take it: within the ICE's power limits when it runs, and a battery
 * direction the supervisor allows (0 passes, NaN never). */
static int admits(const hev__pick_rule *rule, double ice_power_W, double battery_power_W) {
  if (!rule->admitted_class) return 0;
  if (rule->ice_on && !(ice_power_W >= rule->power_min_W && ice_power_W <= rule->power_max_W)) return 0;
  double bp = battery_power_W;
  return bp > 0.0 ? rule->allow_discharge : bp < 0.0 ? rule->allow_charge : bp == 0.0;
}

static hev__pick_rule rule_of(const hev__column *col, const hev__sup_decision *sup, const hev__ice_decision *ice,
                              double s_per_lhv) {
  int admitted_class = col->ice_on ? ice->allow_ice_on : ice->allow_ice_off;
  hev__pick_rule rule = {s_per_lhv,           admitted_class != 0,     col->ice_on, sup->allow_discharge != 0,
                         sup->allow_charge != 0, ice->power_min_W, ice->power_max_W};
  return rule;
}

/* A candidate's cost as a bound (1), if it is in the first pass (admitted,
 * feasible, within the torque reserve, of finite cost), else 0. */
static int first_pass_bound(const hev__pick_rule *rule, int32_t feasible, int32_t preferred, double fuel_g_per_s,
                            double battery_chem_W, double ice_power_W, double battery_power_W, hev__cost_bound *bound) {
  double cost = fuel_g_per_s + rule->s_per_lhv * battery_chem_W; /* eqs. 9-10 */
  if (!feasible || !preferred || !isfinite(cost) || !admits(rule, ice_power_W, battery_power_W)) return 0;
  bound->s_per_lhv = rule->s_per_lhv;
  bound->cost = cost;
  return 1;
}

/* In a replay, the candidate an earlier run chose at this step, if it is in
 * the first pass now: its cost bounds the choice, since the first pass
 * then has a candidate and the choice is its least (docs/model/hybrid.md,
 * "The search's memo"). 0 if it is not. */
static int seed_bound(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *cols,
                      const hev__sup_decision *sup, const hev__ice_decision *ice, double s_per_lhv,
                      const hev__memo_step *ms, hev__cost_bound *bound) {
  int32_t at = ms->latest; /* the choice kept last (a run that replayed the older one keeps it as it was) */
  if (!(s_per_lhv >= 0.0) || !ms->chosen[at]) return 0;
  int32_t chosen_col = ms->chosen_col[at], chosen_level = ms->chosen_level[at];
  const hev__column *col = &cols[chosen_col];
  const hev__cand_record *rec = &ms->cols[chosen_col];
  if (rec->n_levels != col->n_levels || rec->dead || chosen_level >= rec->n_levels ||
      !(col->fuel_factor > 0.0 && col->fuel_factor < INFINITY))
    return 0;
  hev__pick_rule rule = rule_of(col, sup, ice, s_per_lhv);
  hev__cand x;
  hev__hybrid_replay_level(pt, hs, col, rec, chosen_level, &x);
  return first_pass_bound(&rule, x.feasible, x.preferred, x.fuel_g_per_s, x.battery_chem_W, x.ice_power_W,
                          x.battery_power_W, bound);
}

/* In a full layout, the candidate at prev (the last step's choice: its
 * column and level, if this step has them), evaluated, if it is in the
 * first pass: the same bound as seed_bound's. */
static int seed_eval(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols, int32_t n_cols,
                     const hev__sup_decision *sup, const hev__ice_decision *ice, double s_per_lhv,
                     const hev__choice *prev, hev__cost_bound *bound) {
  if (!(s_per_lhv >= 0.0) || !prev || prev->col < 0 || prev->col >= n_cols) return 0;
  hev__column *col = &cols[prev->col];
  if (prev->level < 0 || prev->level >= col->n_levels) return 0;
  hev__hybrid_deepen(pt, hs, col); /* laid out in outline: made full */
  if (col->dead) return 0;
  hev__pick_rule rule = rule_of(col, sup, ice, s_per_lhv);
  hev__op op;
  hev__hybrid_eval(pt, hs, col, prev->level, &op); /* the bits the column's evaluation gives it */
  return first_pass_bound(&rule, op.feasible, op.preferred, op.fuel_g_per_s, op.battery_chem_W, op.ice_power_W,
                          op.battery_power_W, bound);
}

/* Cost and compare the candidates of the columns whose ICE state is
 * admitted (want = 1) or not (want = 0). Within a column the ICE speed is
 * the same for every candidate, so the column's best of each pass is the
 * first of least cost (at equal cost the higher gear, as better_key); only
 * it is offered to the pass: the same choice as offering every candidate
 * in turn, since better_key is a strict weak order. With a memo's step
 * (ms), a column an earlier run costed is replayed from its record (the
 * battery's answer computed now), another one costed and recorded; in an
 * outline (the columns without their machines: hev__hybrid_columns_at)
 * every column must have its record, else 0 (the caller lays the columns
 * out in full and searches again). bounded: a column is costed or replayed
 * with a bound (hev__cost_bound): the seed's cost (NULL: none), then the
 * first pass's best so far. Returns 1. */
static int sweep(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols, int32_t n_cols,
                 const hev__sup_decision *sup, const hev__ice_decision *ice, double s_per_lhv,
                 const hev__cand_soa *ws, hev__memo *memo, hev__memo_step *ms, int outline, int want,
                 int bounded, const hev__cost_bound *seed, pick p[3], hev__search_stats *st) {
  /* bounded: the replays are bounded by the seed's cost, then by the first
   * pass's best so far (once it has one, the choice is its least) */
  hev__cost_bound b = {s_per_lhv, INFINITY};
  const hev__cost_bound *bound = NULL;
  if (seed) b = *seed, bound = &b;
  bounded = bounded && s_per_lhv >= 0.0;
  for (int32_t c = 0; c < n_cols; c++) {
    if (bounded && p[0].col >= 0 && !(p[0].cost >= b.cost)) b.cost = p[0].cost, bound = &b;
    hev__column *col = &cols[c];
    int admitted_class = col->ice_on ? ice->allow_ice_on : ice->allow_ice_off;
    if ((admitted_class != 0) != want) continue;
    const hev__cand_record *rec = ms ? &ms->cols[c] : NULL;
    /* fuel_factor * 0 = 0 where the fuel is cut only for a finite factor > 0 */
    int replay = rec && rec->n_levels == col->n_levels && col->fuel_factor > 0.0 && col->fuel_factor < INFINITY;
    st->candidates += col->n_levels;
    /* a column none of whose candidates can win is not costed, nor laid out
     * in full, nor recorded: a later run of a search that cannot leave it
     * out lays the step out again and records it then */
    if (!replay && bound && hev__hybrid_column_beyond(pt, hs, col, bound)) continue;
    if (outline && !replay) return 0;
    if (!replay) hev__hybrid_deepen(pt, hs, col); /* costed: in full, if laid out in outline */
    int dead = replay ? rec->dead : col->dead;
    if (dead) { /* every candidate infeasible (a machine beyond its speed limit): nothing to cost or offer */
      if (rec && !replay) hev__memo_keep(memo, ms, c, col->n_levels, 1, 0, ws);
      continue;
    }
    if (replay) {
      st->replayed++;
      if (!hev__hybrid_replay_column(pt, hs, col, rec, bound, ws)) continue; /* nothing feasible to pick */
    } else {
      /* a column recorded is costed in full */
      int any = hev__hybrid_eval_column(pt, hs, col, rec ? NULL : bound, ws);
      if (rec) hev__memo_keep(memo, ms, c, col->n_levels, 0, hev__hybrid_slim_row(pt, col) != NULL, ws);
      if (!any) continue; /* nothing feasible to pick */
    }
    /* Pass k's best so far: an infinite cost is none (every cost offered
     * is finite, so the first candidate of a pass is taken). */
    int32_t best[3] = {-1, -1, -1}, gear[3] = {0, 0, 0};
    double cost_best[3] = {INFINITY, INFINITY, INFINITY};
    /* hev__control_admits with the column's ICE state: the ICE's power
     * limits when it runs, the battery's direction (0 passes, NaN never) */
    hev__pick_rule rule = rule_of(col, sup, ice, s_per_lhv);
    /* a series column with several traction parts has one gear per part;
     * any other column one gear: the first of least cost wins a tie */
    int gear_varies = col->kind == HEV__COL_SERIES && col->n_tractions > 1;
#if HEVSIM_HAVE_AVX2
    if (pt->lanes >= 4 && !gear_varies && col->n_levels > 1) { /* one candidate: the loop below */
      hev__column_pick cp;
      hev__optimise_pick_avx2(ws, col->n_levels, &rule, &cp);
      st->feasible += cp.n_feasible;
      for (int k = 0; k < 3; k++)
        if (cp.level[k] >= 0) offer(&p[k], c, cp.level[k], cp.cost[k], col->w_ice, ws->gear[cp.level[k]]);
      continue;
    }
#endif
#define TAKE(k)                                                                      \
  if (cost < cost_best[k] || (gear_varies && cost == cost_best[k] && g > gear[k])) { \
    best[k] = l;                                                                     \
    cost_best[k] = cost;                                                             \
    gear[k] = g;                                                                     \
  }
    for (int32_t l = 0; l < col->n_levels; l++) {
      if (!ws->feasible[l]) continue;
      st->feasible++;
      double cost = ws->fuel_g_per_s[l] + s_per_lhv * ws->battery_chem_W[l]; /* eqs. 9-10 */
      if (!isfinite(cost)) continue; /* a broken candidate is never chosen */
      int32_t g = ws->gear[l];
      TAKE(2)
      if (!admits(&rule, ws->ice_power_W[l], ws->battery_power_W[l])) continue;
      TAKE(1)
      if (ws->preferred[l]) TAKE(0)
    }
#undef TAKE
    for (int k = 0; k < 3; k++)
      if (best[k] >= 0) offer(&p[k], c, best[k], cost_best[k], col->w_ice, gear[k]);
  }
  return 1;
}

int hev__optimise_choose(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols,
                         int32_t n_cols, const hev__sup_decision *sup, const hev__ice_decision *ice, double s_per_lhv,
                         const hev__cand_soa *ws, hev__memo *memo, hev__memo_step *ms, int outline, int bounded,
                         const hev__choice *prev, hev__choice *choice, hev__search_stats *stats) {
  /* The passes of hev__optimise: [0] admitted and within the torque
   * reserve, [1] admitted and feasible, [2] feasible. */
  pick p[3] = {{-1, 0, 0, 0.0, 0.0}, {-1, 0, 0, 0.0, 0.0}, {-1, 0, 0, 0.0, 0.0}};
  hev__search_stats st = {0, 0, 0};
  /* A column whose ICE state (on, or off) the ICE manager does not admit
   * holds no admitted candidate: it is costed only if no admitted candidate
   * is feasible, for the third pass. No choice changes: its candidates
   * could only win that pass, and ICE-on and ICE-off candidates never tie
   * (their ICE speeds differ). */
  hev__cost_bound seed;
  int seeded = !bounded ? 0
               : outline  ? ms && seed_bound(pt, hs, cols, sup, ice, s_per_lhv, ms, &seed)
                          : seed_eval(pt, hs, cols, n_cols, sup, ice, s_per_lhv, prev, &seed);
  if (!sweep(pt, hs, cols, n_cols, sup, ice, s_per_lhv, ws, memo, ms, outline, 1, bounded, seeded ? &seed : NULL, p,
             &st))
    return -1;
  /* The seed is a candidate of the first pass, so the pass's least costs at
   * most as much (the same bits: the sweep costs it with the same code). */
  int seed_kept = !seeded || (p[0].col >= 0 && p[0].cost <= seed.cost);
  assert(seed_kept);
  if (!seed_kept) /* cannot be; if it were, the step is searched again unbounded */
    return outline ? -1
                   : hev__optimise_choose(pt, hs, cols, n_cols, sup, ice, s_per_lhv, ws, memo, ms, 0, 0, NULL, choice,
                                          stats);
  if (p[0].col < 0 && p[1].col < 0 &&
      !sweep(pt, hs, cols, n_cols, sup, ice, s_per_lhv, ws, memo, ms, outline, 0, 0, NULL, p, &st))
    return -1;
  if (stats) *stats = st;
  if (memo) memo->replayed += st.replayed, memo->seeded += seeded && outline; /* a search that gave up (-1) is not counted */
  for (int k = 0; k < 3; k++) {
    if (p[k].col < 0) continue;
    choice->col = p[k].col;
    choice->level = p[k].level;
    choice->admitted = k < 2;
    return 1;
  }
  return 0;
}

int hev__optimise_columns(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols,
                          int32_t n_cols, const hev__sup_decision *sup, const hev__ice_decision *ice,
                          double s_per_lhv, const hev__cand_soa *ws, hev__memo *memo, hev__memo_step *ms,
                          int bounded, const hev__choice *prev, hev__op *best, hev__search_stats *stats) {
  hev__choice ch;
  int found =
      hev__optimise_choose(pt, hs, cols, n_cols, sup, ice, s_per_lhv, ws, memo, ms, 0, bounded, prev, &ch, stats);
  if (found <= 0) return 0;
  hev__hybrid_eval(pt, hs, &cols[ch.col], ch.level, best); /* the chosen one in full */
  best->admitted = ch.admitted;
  return 1;
}
