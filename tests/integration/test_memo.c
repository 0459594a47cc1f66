/* A charge-sustaining search replays, in its later runs, the parts of each
 * step's candidates that do not depend on the battery's or the ICE's state
 * (lib/control/memo.h), and searches a step whose columns are all recorded
 * on an outline of them. That must change nothing:
 *  - the search's final run, largely replayed, gives the bits of a run made
 *    from scratch at the equivalence factor the search found, step by step:
 *    every hybrid preset over US06 from cold (the cold-start factor on the
 *    replayed fuel), one over WLTC 3b, a cycle driven twice, the power
 *    split's hot US06 (deficit steps: trials at other demands), with the
 *    processor's lanes and with the scalar code; the memo must have been
 *    used, and most steps searched on an outline (else this proves nothing);
 *  - the whole search (its s, runs, results) is the same without the memo
 *    (an allocator that refuses it), its replays bounded by an earlier
 *    run's choice; so are a procedure's results, whose runs share a memo;
 *  - the outline has every field the search reads of a column as the full
 *    layout has it, and a column laid out alone gives its candidates' bits;
 *    a candidate's record (the chosen one's, which a later run replays when
 *    it chooses it again) gives them at another battery state and
 *    cold-start factor;
 *  - without a trace the search's last run is not repeated when it is the one
 *    reported, with the same summary;
 *  - control.cs_memo_MiB: none, or too small for the cycle, the same results;
 *  - the memo's own rules (keys, room, clearing). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "control/memo.h"
#include "control/optimiser.h"
#include "sim/vehicle.h"

static const char *const presets[] = {"parallel-full-suv",        "parallel-mild-hatchback", "parallel-phev-suv",
                                      "powersplit-full-hatchback", "series-parallel-phev-suv", "series-rex-hatchback"};

/* The state fields a run writes (the struct's padding and size aside are
 * equal too: both traces are zeroed first). */
static void same_traces(const hev_state *a, const hev_state *b, int64_t n, const char *what) {
  for (int64_t k = 0; k < n; k++)
    if (memcmp(&a[k], &b[k], sizeof a[k]) != 0)
      fail_msg("%s: step %lld differs (soc %.17g / %.17g, fuel %.17g / %.17g)", what, (long long)k, a[k].soc,
               b[k].soc, a[k].fuel_rate_g_per_s, b[k].fuel_rate_g_per_s);
}

/* lanes: the search's width, 0 for the processor's (hev__hybrid_lanes_available), else 1, 4 or 8 (supported) */
static void run_pair(hev_context *ctx, const char *preset, const char *cycle_name, int32_t ice_start, int32_t lanes,
                     int32_t repeat) {
  char what[160], width[16];
  snprintf(width, sizeof width, "%s", lanes == 1 ? "scalar" : lanes ? (lanes == 4 ? "4 lanes" : "8 lanes") : "lanes");
  snprintf(what, sizeof what, "%s over %s x%d, ice_start %d, %s", preset, cycle_name, (int)repeat, (int)ice_start,
           width);
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, cycle_name, &c), HEV_OK);
  hev_cycle_info info = HEV_CYCLE_INFO_INIT;
  assert_int_equal(hev_cycle_get_info(c, &info), HEV_OK);
  int64_t n = (int64_t)(info.n_samples - 1) * repeat;
  hev_state *ta = calloc((size_t)n, sizeof *ta), *tb = calloc((size_t)n, sizeof *tb);
  assert_non_null(ta);
  assert_non_null(tb);
  ta[0].struct_size = tb[0].struct_size = sizeof(hev_state);

  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, preset, &s), HEV_OK);
  hev_vehicle *v;
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
  if (lanes) v->pt.lanes = lanes;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.ice_start = ice_start;
  o.repeat = repeat;
  o.charge_sustaining = 1;
  o.trace = ta;
  o.trace_capacity = n;
  hev_summary a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  a.struct_size = b.struct_size = sizeof a;
  assert_int_equal(hev_run(v, c, &o, &a, NULL, NULL), HEV_OK);
  assert_non_null(v->memo);
  assert_int_equal(v->memo_on, 0); /* a later hev_step costs in full */
  if (!(v->memo->replayed > v->memo->recorded) || v->memo->outlined < n || v->memo->chosen_replayed < n / 2)
    fail_msg("%s: the memo replayed %lld columns, recorded %lld, %lld steps on an outline, %lld chosen candidates "
             "replayed",
             what, (long long)v->memo->replayed, (long long)v->memo->recorded, (long long)v->memo->outlined,
             (long long)v->memo->chosen_replayed);
  assert_true(a.cs_runs >= 3);

  /* from scratch at the s the search kept, no search, no memo */
  assert_int_equal(hev_spec_set(s, "ecms.s_const", a.s_const), HEV_OK);
  hev_vehicle *w;
  assert_int_equal(hev_vehicle_create(ctx, s, &w), HEV_OK);
  if (lanes) w->pt.lanes = lanes;
  o.charge_sustaining = 0;
  o.trace = tb;
  assert_int_equal(hev_run(w, c, &o, &b, NULL, NULL), HEV_OK);
  assert_null(w->memo);
  same_traces(ta, tb, n, what);
  if (memcmp(&a.fuel_g, &b.fuel_g, sizeof a.fuel_g) || memcmp(&a.soc_end, &b.soc_end, sizeof a.soc_end) ||
      memcmp(&a.co2_g_per_km, &b.co2_g_per_km, sizeof a.co2_g_per_km))
    fail_msg("%s: fuel %.17g / %.17g g, SoC %.17g / %.17g", what, a.fuel_g, b.fuel_g, a.soc_end, b.soc_end);
  assert_int_equal(a.trace_deficit_steps, b.trace_deficit_steps);
  printf("%-27s %-6s x%d %-7s ice_start %d: %d runs, %lld columns replayed, %lld recorded, %lld steps on an outline, "
         "%lld chosen replayed, %.2f MiB, %d deficit steps\n",
         preset, cycle_name, (int)repeat, width, (int)ice_start, (int)a.cs_runs,
         (long long)v->memo->replayed, (long long)v->memo->recorded, (long long)v->memo->outlined,
         (long long)v->memo->chosen_replayed, (double)v->memo->used / 1048576.0, (int)a.trace_deficit_steps);
  hev_vehicle_destroy(w);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  free(ta);
  free(tb);
}

static void replay_changes_nothing(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  /* cold: the warm-up and the cold-start factor on the replayed fuel (the
   * cycles are short enough for valgrind) */
  for (size_t i = 0; i < sizeof presets / sizeof *presets; i++) run_pair(ctx, presets[i], "us06", HEV_ICE_START_COLD, 0, 1);
  run_pair(ctx, "parallel-full-suv", "wltc3b", HEV_ICE_START_COLD, 0, 1);
  run_pair(ctx, "powersplit-full-hatchback", "us06", HEV_ICE_START_HOT, 0, 1); /* deficit steps */
  run_pair(ctx, "parallel-phev-suv", "hwfet", HEV_ICE_START_COLD, 0, 2); /* a drive's records serve the next */
  /* the scalar code's replay, and the widths the processor has besides its own */
  run_pair(ctx, "parallel-full-suv", "us06", HEV_ICE_START_COLD, 1, 1);
  for (int32_t lanes = 4; lanes <= 8; lanes += 4)
    if (hev__hybrid_lanes_supported(lanes) && lanes != hev__hybrid_lanes_available()) {
      run_pair(ctx, "parallel-full-suv", "us06", HEV_ICE_START_COLD, lanes, 1);
      run_pair(ctx, "powersplit-full-hatchback", "us06", HEV_ICE_START_COLD, lanes, 1); /* slim records */
      run_pair(ctx, "series-rex-hatchback", "us06", HEV_ICE_START_COLD, lanes, 1);
    }
  hev_context_destroy(ctx);
}

/* A step's chosen candidates: two kept, the latest marked; a third takes
 * the older one's place, one kept already keeps its place, and with the
 * pool full a new one takes the latest's place. */
static void memo_keeps_two_choices(void **state) {
  (void)state;
  hev__alloc a = hev__alloc_default();
  hev__demand d = {10.0, 500.0, 5000.0};
  hev__memo *m = hev__memo_create(&a, 2, 1 << 16);
  assert_non_null(m);
  hev__memo_step *s = hev__memo_step_at(m, 0, &d, 0.0, 2);
  assert_non_null(s);
  assert_null(hev__memo_chosen(s, 0, 3));
  hev__op_record *r1 = hev__memo_choose(m, s, 0, 3), *r2 = hev__memo_choose(m, s, 1, 5);
  assert_non_null(r1);
  assert_non_null(r2);
  assert_true(r1 != r2);
  assert_ptr_equal(hev__memo_chosen(s, 0, 3), r1); /* the older one is still found */
  assert_ptr_equal(hev__memo_chosen(s, 1, 5), r2);
  assert_int_equal(s->chosen_col[s->latest], 1);
  assert_ptr_equal(hev__memo_choose(m, s, 0, 3), r1); /* kept already: its place, now the latest */
  assert_int_equal(s->chosen_col[s->latest], 0);
  assert_ptr_equal(hev__memo_chosen(s, 1, 5), r2);
  assert_ptr_equal(hev__memo_choose(m, s, 1, 7), r2); /* a third: the older one's place */
  assert_null(hev__memo_chosen(s, 1, 5));
  assert_ptr_equal(hev__memo_chosen(s, 0, 3), r1);
  assert_ptr_equal(hev__memo_chosen(s, 1, 7), r2);
  assert_ptr_equal(hev__memo_choose(m, s, 1, 7), r2); /* the latest again: the other one stays */
  assert_ptr_equal(hev__memo_chosen(s, 0, 3), r1);
  assert_null(hev__memo_choose(m, s, -1, 0)); /* no such column */
  assert_null(hev__memo_choose(m, s, 2, 0));
  hev__memo_destroy(&a, m);
  /* a pool with room for one step's columns and one chosen record: the
   * second choice takes the first one's place; a step with no room for
   * any gets none */
  assert_true(2 * sizeof(hev__cand_record) <= 64);
  m = hev__memo_create(&a, 2, 64 + sizeof(hev__op_record));
  assert_non_null(m);
  s = hev__memo_step_at(m, 0, &d, 0.0, 2);
  assert_non_null(s);
  r1 = hev__memo_choose(m, s, 0, 3);
  assert_non_null(r1);
  assert_ptr_equal(hev__memo_choose(m, s, 1, 5), r1);
  assert_null(hev__memo_chosen(s, 0, 3));
  assert_ptr_equal(hev__memo_chosen(s, 1, 5), r1);
  assert_null(hev__memo_step_at(m, 1, &d, 0.0, 2)); /* no room for the next step's columns */
  hev__memo_destroy(&a, m);
}

/* The memo's own rules: a step's entry exists for its first demand only,
 * a full pool records nothing more, a clear forgets everything. */
static void memo_keys_and_room(void **state) {
  (void)state;
  hev__alloc a = hev__alloc_default();
  enum { N = 8 };
  hev__memo *m = hev__memo_create(&a, 3, 4096);
  assert_non_null(m);
  hev__demand d = {10.0, 500.0, 5000.0}, e = d;
  e.power_W = nextafter(d.power_W, 0.0); /* one bit apart */
  hev__memo_step *s = hev__memo_step_at(m, 1, &d, 300.0, 2);
  assert_non_null(s);
  assert_ptr_equal(hev__memo_step_at(m, 1, &d, 300.0, 2), s);
  assert_null(hev__memo_step_at(m, 1, &e, 300.0, 2));  /* another demand */
  assert_null(hev__memo_step_at(m, 1, &d, 301.0, 2));  /* another DC/DC load */
  assert_null(hev__memo_step_at(m, 1, &d, 300.0, 3));  /* other columns */
  assert_null(hev__memo_step_at(m, 3, &d, 300.0, 2));  /* beyond the cycle */
  assert_null(hev__memo_step_at(m, -1, &d, 300.0, 2));
  /* a column's record from the search's arrays */
  int32_t flags[N] = {1, 3, 0, 1, 2, 3, 1, 0}, gear[N] = {2, 2, 2, 2, 2, 2, 2, 2}, zero[N] = {0};
  double fuel[N], p[N], bp[N];
  for (int l = 0; l < N; l++) fuel[l] = 0.1 * l, p[l] = 1000.0 * l, bp[l] = -500.0 * l;
  hev__cand_soa ws = {zero, zero, gear, fuel, bp, bp, p, flags, fuel, NULL};
  hev__memo_keep(m, s, 0, 6, 0, 0, &ws);
  assert_int_equal(s->cols[0].n_levels, 6);
  assert_int_equal(s->cols[0].dead, 0);
  assert_int_equal(s->cols[0].blocks[1].mech[1], 3 | 2 << 2);
  assert_true(s->cols[0].blocks[1].battery_power_W[0] == -2000.0);
  assert_int_equal(m->recorded, 1);
  hev__memo_keep(m, s, 0, 6, 0, 0, &ws); /* kept once */
  assert_int_equal(m->recorded, 1);
  assert_null(s->cols[0].slim);
  /* a grid column's: the terminal power and the flags only, in 48 bytes a block */
  size_t used = m->used;
  hev__memo_keep(m, s, 1, 6, 0, 1, &ws);
  assert_null(s->cols[1].blocks);
  assert_non_null(s->cols[1].slim);
  assert_int_equal(s->cols[1].slim[1].mech[1], 3 | 2 << 2);
  assert_true(s->cols[1].slim[1].battery_power_W[0] == -2000.0);
  assert_true(m->used - used <= 2 * sizeof(hev__cand_slim) + 63);
  assert_int_equal(m->recorded, 2);
  s->cols[1].n_levels = 0, s->cols[1].slim = NULL;
  /* until the pool is full */
  for (int k = 0; k < 100; k++) hev__memo_keep(m, s, 1, 8, 0, 0, &ws), s->cols[1].n_levels = 0;
  assert_true(m->used <= m->cap);
  int64_t kept = m->recorded;
  assert_true(kept > 2 && kept < 100);
  hev__memo_clear(m, 2);
  assert_int_equal(m->n_steps, 2);
  assert_int_equal(m->used, 0);
  assert_null(hev__memo_step_at(m, 2, &d, 300.0, 2)); /* the new cycle is shorter */
  assert_non_null(s = hev__memo_step_at(m, 1, &e, 300.0, 2)); /* forgotten: a new first demand */
  assert_int_equal(s->cols[0].n_levels, 0);
  hev__memo_destroy(&a, m);
  hev__memo_destroy(&a, NULL);
  assert_null(hev__memo_create(&a, 0, 4096));
}


/* An allocator that refuses the memo's pool (anything of 32 MiB or more):
 * the search then runs without the memo. */
static void *no_big_alloc(void *opaque, size_t size) {
  (void)opaque;
  return size >= ((size_t)32 << 20) ? NULL : malloc(size);
}
static void plain_free(void *opaque, void *p) {
  (void)opaque;
  free(p);
}

/* The whole search, not only its final run: the same s, runs and results
 * with the memo as without it (the memo refused by the allocator). */
static void search_with_and_without(void **state) {
  (void)state;
  hev_allocator al = {sizeof al, no_big_alloc, plain_free, NULL};
  hev_context *with, *without;
  assert_int_equal(hev_context_create(NULL, &with), HEV_OK);
  assert_int_equal(hev_context_create(&al, &without), HEV_OK);
  /* one of each architecture (valgrind runs this test too) */
  const char *cycles[] = {"us06", "hwfet"}, *some[] = {"parallel-full-suv", "powersplit-full-hatchback",
                                                        "series-rex-hatchback"};
  for (size_t i = 0; i < sizeof some / sizeof *some; i++)
    for (int k = 0; k < 2; k++) {
      hev_summary r[2];
      for (int m = 0; m < 2; m++) {
        hev_context *ctx = m ? without : with;
        hev_cycle *c;
        hev_spec *s;
        hev_vehicle *v;
        assert_int_equal(hev_cycle_builtin(ctx, cycles[k], &c), HEV_OK);
        assert_int_equal(hev_spec_from_preset(ctx, some[i], &s), HEV_OK);
        assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
        hev_run_options o = HEV_RUN_OPTIONS_INIT;
        o.charge_sustaining = 1;
        o.ice_start = HEV_ICE_START_COLD;
        memset(&r[m], 0, sizeof r[m]);
        r[m].struct_size = sizeof r[m];
        assert_int_equal(hev_run(v, c, &o, &r[m], NULL, NULL), HEV_OK);
        if (m) assert_null(v->memo);
        else assert_true(v->memo != NULL && v->memo->replayed > 0 && v->memo->seeded > 0);
        hev_vehicle_destroy(v);
        hev_spec_destroy(s);
        hev_cycle_destroy(c);
      }
      if (memcmp(&r[0], &r[1], sizeof r[0]) != 0) /* every figure (both zeroed first) */
        fail_msg("%s over %s: s %.17g / %.17g, runs %d / %d, fuel %.17g / %.17g", some[i], cycles[k], r[0].s_const,
                 r[1].s_const, (int)r[0].cs_runs, (int)r[1].cs_runs, r[0].fuel_g, r[1].fuel_g);
    }
  hev_context_destroy(with);
  hev_context_destroy(without);
}

/* The bound of a replay leaves out only candidates surely above the seed's
 * cost. Two columns of a real step get a candidate of the same cost (the
 * same record values): with zero battery power, where the bound's estimate
 * is the cost itself, and with an ideal battery (R0 = 0), where the
 * chemical and the terminal power differ only by rounding. The seed is the
 * one in the column of the higher ICE speed; the other wins the tie (the
 * lower ICE speed), bounded or not. */
static void bound_keeps_ties(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *s;
  hev_vehicle *v;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
  const hev__powertrain *pt = &v->pt;
  hev__memo *memo = hev__memo_create(&v->alloc, 1, (size_t)1 << 20);
  assert_non_null(memo);
  hev__sup_decision sd = {0, 1, 1, 1, 1};
  hev__ice_decision id;
  memset(&id, 0, sizeof id);
  id.allow_ice_on = id.allow_ice_off = 1;
  id.power_min_W = -INFINITY;
  id.power_max_W = INFINITY;
  double s_per_lhv = 1.0 / pt->ice.lhv_J_per_g, soc = 0.55;
  static const double p_bat_W[] = {0.0, 1.0, -1.0, 333.3, -333.3, 1234.5, -1234.5, 12345.6, -12345.6};
  int compared = 0;
  for (int ideal = 0; ideal < 2; ideal++)
    for (size_t q = 0; q < sizeof p_bat_W / sizeof *p_bat_W; q++) {
      if (!ideal && q > 0) break; /* with R0 > 0 only zero power ties the estimate */
      hev__memo_clear(memo, 1);
      hev__demand d = {60.0 / 3.6, 900.0, 900.0 * 60.0 / 3.6};
      hev__hybrid_step *hs = v->hstep;
      int32_t n = hev__hybrid_columns(pt, &d, soc, 1.0, 1.0, hs, v->cols);
      hev__memo_step *ms = hev__memo_step_at(memo, 0, &d, hs->dcdc_hv_W, n);
      assert_non_null(ms);
      hev__choice ch;
      hev__search_stats st;
      assert_int_equal(hev__optimise_choose(pt, hs, v->cols, n, &sd, &id, s_per_lhv, &v->cand, memo, ms, 0, 0, NULL, &ch, &st),
                       1);
      /* two parallel columns, the second of the lower ICE speed */
      int32_t a = -1, b = -1;
      for (int32_t c = 0; c + 1 < n; c++)
        if (v->cols[c].kind == HEV__COL_PARALLEL && v->cols[c + 1].kind == HEV__COL_PARALLEL &&
            v->cols[c + 1].w_ice < v->cols[c].w_ice && !ms->cols[c].dead && !ms->cols[c + 1].dead) {
          a = c, b = c + 1;
          break;
        }
      assert_true(a >= 0 && ms->cols[a].n_levels > 4 && ms->cols[b].n_levels > 4);
      /* a candidate cheaper than any other: no fuel, the battery at p (an
       * ideal battery gives it all back, a real one at 0 W costs nothing) */
      int32_t level = 2;
      for (int k = 0; k < 2; k++) {
        hev__cand_block *blk = &ms->cols[k ? b : a].blocks[level / 4];
        int32_t gear = v->cols[k ? b : a].gear;
        blk->fuel_map_g_per_s[level % 4] = 0.0;
        blk->battery_power_W[level % 4] = p_bat_W[q];
        blk->ice_power_W[level % 4] = 0.0;
        blk->mech[level % 4] = 3 | gear << 2;
      }
      assert_non_null(hev__memo_choose(memo, ms, a, level)); /* the seed: column a's */
      hev__hybrid_columns_at(pt, &d, soc, 1.0, 1.0, hs, v->cols, HEV__LAYOUT_OUTLINE);
      if (ideal) hs->battery.r0_dis_ohm = hs->battery.r0_chg_ohm = 0.0;
      hev__choice plain, bounded;
      int64_t seeded = memo->seeded;
      assert_int_equal(
          hev__optimise_choose(pt, hs, v->cols, n, &sd, &id, s_per_lhv, &v->cand, memo, ms, 1, 0, NULL, &plain, &st), 1);
      assert_int_equal(
          hev__optimise_choose(pt, hs, v->cols, n, &sd, &id, s_per_lhv, &v->cand, memo, ms, 1, 1, NULL, &bounded, &st), 1);
      assert_true(memo->seeded == seeded + 1); /* the seed was in the first pass */
      if (plain.col != b || plain.level != level) /* the premise: the tie is the least, b wins it */
        fail_msg("p %g W, R0 %s: the plain search chose column %d level %d, not %d", p_bat_W[q], ideal ? "0" : "> 0",
                 (int)plain.col, (int)plain.level, (int)b);
      if (bounded.col != plain.col || bounded.level != plain.level || bounded.admitted != plain.admitted)
        fail_msg("p %g W, R0 %s: bounded column %d level %d, plain %d %d", p_bat_W[q], ideal ? "0" : "> 0",
                 (int)bounded.col, (int)bounded.level, (int)plain.col, (int)plain.level);
      compared++;
    }
  assert_int_equal(compared, 1 + (int)(sizeof p_bat_W / sizeof *p_bat_W));
  hev__memo_destroy(&v->alloc, memo);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
}

/* The bounded evaluation leaves out only candidates whose cost is above the
 * bound: for every planned column of every hybrid preset at a grid of
 * demands, with the bound at the cost of one candidate after another, each
 * candidate of cost at most the bound keeps its bits, and some of those
 * above it are left out (else this proves nothing). Also with nearly
 * lossless machines and battery (peak efficiency 0.999, R0 / 100), where
 * the bound's estimate is nearly the cost: an estimate a few per mille too
 * high leaves out a candidate it must keep. */
static void bounded_evaluation_leaves_out_only_dearer(void **state) {
  (void)state;
  static const double speeds_kmh[] = {8.0, 35.0, 70.0, 120.0};
  static const double powers_kW[] = {-20.0, 3.0, 15.0, 40.0, 70.0};
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  long kept = 0, left_out = 0;
  for (size_t i = 0; i < 2 * (sizeof presets / sizeof *presets); i++) {
    hev_spec *s;
    hev_vehicle *v;
    size_t preset = i % (sizeof presets / sizeof *presets);
    assert_int_equal(hev_spec_from_preset(ctx, presets[preset], &s), HEV_OK);
    if (i >= sizeof presets / sizeof *presets) { /* nearly lossless */
      static const char *const pos[] = {"p0", "p1", "p2", "p2_pla", "p3f", "p3r", "p4f", "p4r"};
      for (size_t k = 0; k < sizeof pos / sizeof *pos; k++) {
        char key[64];
        double kw;
        snprintf(key, sizeof key, "em.%s.rated_power_kW", pos[k]);
        if (hev_spec_get(s, key, &kw) != HEV_OK || !(kw > 0.0)) continue;
        snprintf(key, sizeof key, "em.%s.peak_efficiency", pos[k]);
        assert_int_equal(hev_spec_set(s, key, 0.999), HEV_OK);
      }
      assert_int_equal(hev_spec_set(s, "battery.r0_factor", 0.01), HEV_OK);
    }
    assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
    const hev__powertrain *pt = &v->pt;
    if (pt->lanes < 4) { /* the bound is the lanes' */
      hev_vehicle_destroy(v);
      hev_spec_destroy(s);
      continue;
    }
    int32_t max_lev = hev__hybrid_max_levels(pt);
    double *cost = calloc((size_t)max_lev, sizeof *cost);
    int32_t *feasible = calloc((size_t)max_lev, sizeof *feasible);
    assert_non_null(cost);
    assert_non_null(feasible);
    double s_per_lhv = 2.5 / pt->ice.lhv_J_per_g;
    const hev__cand_soa *ws = &v->cand;
    for (size_t a = 0; a < sizeof speeds_kmh / sizeof *speeds_kmh; a++)
      for (size_t b = 0; b < sizeof powers_kW / sizeof *powers_kW; b++) {
        hev__demand d;
        d.speed_mps = speeds_kmh[a] / 3.6;
        d.power_W = 1000.0 * powers_kW[b];
        d.force_N = d.power_W / d.speed_mps;
        int32_t n = hev__hybrid_columns(pt, &d, 0.55, 1.0, 1.0, v->hstep, v->cols);
        for (int32_t c = 0; c < n; c++) {
          const hev__column *col = &v->cols[c];
          int planned = col->kind == HEV__COL_PARALLEL || col->kind == HEV__COL_OVERRUN || col->kind == HEV__COL_SERIES ||
                        col->kind == HEV__COL_SPLIT; /* the kernel's planned columns */
          if (!planned || col->n_levels < 2 || col->dead) continue;
          hev__hybrid_eval_column(pt, v->hstep, col, NULL, ws);
          for (int32_t l = 0; l < col->n_levels; l++) {
            feasible[l] = ws->feasible[l];
            cost[l] = ws->fuel_g_per_s[l] + s_per_lhv * ws->battery_chem_W[l];
          }
          for (int32_t j = 0; j < col->n_levels; j += 3) {
            if (!feasible[j]) continue;
            hev__cost_bound bound = {s_per_lhv, cost[j]};
            hev__hybrid_eval_column(pt, v->hstep, col, &bound, ws);
            for (int32_t l = 0; l < col->n_levels; l++) {
              if (!feasible[l]) continue;
              double c_l = ws->fuel_g_per_s[l] + s_per_lhv * ws->battery_chem_W[l];
              if (cost[l] <= cost[j]) {
                if (!ws->feasible[l] || memcmp(&c_l, &cost[l], sizeof c_l) != 0)
                  fail_msg("%s%s, %.0f km/h, %.0f kW, column %d (kind %d): level %d of cost %.17g left out by the "
                           "bound %.17g",
                           presets[preset], preset == i ? "" : " (nearly lossless)", speeds_kmh[a], powers_kW[b],
                           (int)c, (int)col->kind, (int)l, cost[l], cost[j]);
                kept++;
              } else if (!ws->feasible[l]) {
                left_out++;
              }
            }
          }
        }
      }
    free(cost);
    free(feasible);
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  if (hev__hybrid_lanes_available() >= 4) assert_true(kept > 10000 && left_out > 10000);
  printf("bounded evaluation: %ld candidates at most the bound kept, %ld above it left out\n", kept, left_out);
  hev_context_destroy(ctx);
}

/* A run whose steps' feasible counts nobody reads (no trace) bounds its
 * columns by the first pass's best so far (hev__cost_bound, in lanes):
 * every hybrid preset over WLTC 3b, UDDS and US06, cold, without a trace,
 * gives the summary of the same run with a trace (not bounded) and of the
 * scalar code (which costs every candidate), and its last state the trace's
 * last. */
static void bounded_runs_change_nothing(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  static const char *const cycles[] = {"wltc3b", "udds", "us06"};
  for (size_t i = 0; i < sizeof presets / sizeof *presets; i++)
    for (size_t k = 0; k < sizeof cycles / sizeof *cycles; k++) {
      hev_cycle *c;
      hev_spec *s;
      hev_vehicle *v;
      assert_int_equal(hev_cycle_builtin(ctx, cycles[k], &c), HEV_OK);
      assert_int_equal(hev_spec_from_preset(ctx, presets[i], &s), HEV_OK);
      assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
      hev_cycle_info info = HEV_CYCLE_INFO_INIT;
      assert_int_equal(hev_cycle_get_info(c, &info), HEV_OK);
      int64_t n = info.n_samples - 1;
      hev_state *trace = calloc((size_t)n, sizeof *trace), last;
      assert_non_null(trace);
      trace[0].struct_size = sizeof *trace;
      hev_summary r[3];
      for (int m = 0; m < 3; m++) { /* bounded, traced, scalar */
        hev_run_options o = HEV_RUN_OPTIONS_INIT;
        o.ice_start = HEV_ICE_START_COLD;
        if (m == 1) o.trace = trace, o.trace_capacity = n;
        v->pt.lanes = m == 2 ? 1 : hev__hybrid_lanes_available();
        memset(&r[m], 0, sizeof r[m]);
        r[m].struct_size = sizeof r[m];
        assert_int_equal(hev_run(v, c, &o, &r[m], NULL, NULL), HEV_OK);
        if (m == 0) {
          memset(&last, 0, sizeof last);
          last.struct_size = sizeof last;
          assert_int_equal(hev_get_state(v, &last), HEV_OK);
        }
      }
      for (int m = 1; m < 3; m++)
        if (memcmp(&r[0], &r[m], sizeof r[0]) != 0)
          fail_msg("%s over %s: the bounded run's summary differs from the %s one (fuel %.17g / %.17g g)", presets[i],
                   cycles[k], m == 1 ? "traced" : "scalar", r[0].fuel_g, r[m].fuel_g);
      if (memcmp(&last, &trace[n - 1], sizeof last) != 0)
        fail_msg("%s over %s: the bounded run's last state differs from the trace's", presets[i], cycles[k]);
      free(trace);
      hev_vehicle_destroy(v);
      hev_spec_destroy(s);
      hev_cycle_destroy(c);
    }
  hev_context_destroy(ctx);
}

/* A procedure's runs (the test, the hot test, the regression's, the
 * search's) share one memo: the same results as without it. */
static void procedures_with_and_without(void **state) {
  (void)state;
  hev_allocator al = {sizeof al, no_big_alloc, plain_free, NULL};
  hev_context *with, *without;
  assert_int_equal(hev_context_create(NULL, &with), HEV_OK);
  assert_int_equal(hev_context_create(&al, &without), HEV_OK);
  static const struct {
    const char *preset;
    int32_t procedure;
  } cases[] = {{"parallel-full-suv", HEV_PROCEDURE_WLTP},
               {"powersplit-full-hatchback", HEV_PROCEDURE_FTP75},
               {"parallel-phev-suv", HEV_PROCEDURE_PHEV_WLTP}};
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    hev_procedure_result r[2];
    for (int m = 0; m < 2; m++) {
      hev_context *ctx = m ? without : with;
      hev_spec *s;
      hev_vehicle *v;
      assert_int_equal(hev_spec_from_preset(ctx, cases[i].preset, &s), HEV_OK);
      assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
      hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
      po.procedure = cases[i].procedure;
      memset(&r[m], 0, sizeof r[m]);
      r[m].struct_size = sizeof r[m];
      assert_int_equal(hev_procedure_run(v, &po, &r[m]), HEV_OK);
      if (m) {
        assert_null(v->memo);
      } else {
        assert_non_null(v->memo);
        assert_int_equal(v->memo_on + v->memo_held, 0); /* released with the procedure */
        if (!(v->memo->replayed > 3 * v->memo->recorded && v->memo->seeded > 0))
          fail_msg("%s: %lld columns replayed, %lld recorded, %lld steps seeded", cases[i].preset,
                   (long long)v->memo->replayed, (long long)v->memo->recorded, (long long)v->memo->seeded);
      }
      hev_vehicle_destroy(v);
      hev_spec_destroy(s);
    }
    if (memcmp(&r[0], &r[1], sizeof r[0]) != 0)
      fail_msg("%s: CO2 %.17g / %.17g g/km", cases[i].preset, r[0].co2_g_per_km, r[1].co2_g_per_km);
  }
  hev_context_destroy(with);
  hev_context_destroy(without);
}

/* The outline of a step's columns has every field the search reads of a
 * column as the full layout has it, and a column laid out alone in full
 * (the chosen one) gives every candidate the bits of the full layout's; so
 * does each candidate's record replayed at another state. */
static void outline_matches_the_full_layout(void **state) {
  (void)state;
  static const double speeds_kmh[] = {0.0, 3.0, 12.0, 35.0, 70.0, 120.0, 165.0};
  static const double powers_kW[] = {-60.0, -8.0, -0.5, 0.0, 2.0, 12.0, 35.0, 80.0};
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  long compared = 0, replayed = 0;
  for (size_t i = 0; i < sizeof presets / sizeof *presets; i++) {
    hev_spec *s;
    hev_vehicle *v;
    assert_int_equal(hev_spec_from_preset(ctx, presets[i], &s), HEV_OK);
    assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
    const hev__powertrain *pt = &v->pt;
    int32_t max_cols = hev__hybrid_max_columns(pt), max_lev = hev__hybrid_max_levels(pt);
    hev__column *full = calloc((size_t)max_cols, sizeof *full);
    hev__op *ops = calloc((size_t)max_lev * (size_t)max_cols, sizeof *ops), op;
    hev__op_record *recs = calloc((size_t)max_lev * (size_t)max_cols, sizeof *recs);
    assert_non_null(recs);
    hev__hybrid_step hs_full;
    assert_non_null(full);
    assert_non_null(ops);
    for (size_t a = 0; a < sizeof speeds_kmh / sizeof *speeds_kmh; a++)
      for (size_t b = 0; b < sizeof powers_kW / sizeof *powers_kW; b++) {
        hev__demand d;
        d.speed_mps = speeds_kmh[a] / 3.6;
        d.power_W = 1000.0 * powers_kW[b];
        d.force_N = d.speed_mps > 0.0 ? d.power_W / d.speed_mps : 0.0;
        double soc = 0.55, factor = 1.25;
        int32_t n = hev__hybrid_columns(pt, &d, soc, 1.0, factor, v->hstep, v->cols);
        memcpy(full, v->cols, (size_t)n * sizeof *full);
        hs_full = *v->hstep;
        int32_t m = hev__hybrid_columns_at(pt, &d, soc, 1.0, factor, v->hstep, v->cols, HEV__LAYOUT_OUTLINE);
        assert_int_equal(m, n);
        const hev__hybrid_step *ho = v->hstep;
        assert_memory_equal(&ho->battery, &hs_full.battery, sizeof ho->battery);
        assert_memory_equal(&ho->p_dis_lim_W, &hs_full.p_dis_lim_W, sizeof(double));
        assert_memory_equal(&ho->p_chg_lim_W, &hs_full.p_chg_lim_W, sizeof(double));
        assert_memory_equal(&ho->dcdc_hv_W, &hs_full.dcdc_hv_W, sizeof(double));
        assert_int_equal(ho->n_traction, hs_full.n_traction);
        for (int32_t c = 0; c < n; c++) {
          const hev__column *o = &v->cols[c], *f = &full[c];
          assert_int_equal(o->outline, 1);
          assert_int_equal(f->outline, 0);
          assert_int_equal(o->kind, f->kind);
          assert_int_equal(o->mode, f->mode);
          assert_int_equal(o->gear, f->gear);
          assert_int_equal(o->n_levels, f->n_levels);
          assert_int_equal(o->ice_on, f->ice_on);
          assert_memory_equal(&o->w_ice, &f->w_ice, sizeof(double)); /* the tie-break */
          assert_memory_equal(&o->fuel_factor, &f->fuel_factor, sizeof(double));
          if (f->kind == HEV__COL_SERIES) assert_int_equal(o->n_tractions, f->n_tractions);
        }
        /* each column alone in full: its candidates as in the full layout */
        hev__hybrid_columns(pt, &d, soc, 1.0, factor, v->hstep, v->cols); /* the reference, again */
        int32_t at = 0;
        for (int32_t c = 0; c < n; c++)
          for (int32_t l = 0; l < v->cols[c].n_levels; l++) hev__hybrid_eval(pt, v->hstep, &v->cols[c], l, &ops[at++]);
        at = 0;
        for (int32_t c = 0; c < n; c++) {
          assert_int_equal(hev__hybrid_columns_at(pt, &d, soc, 1.0, factor, v->hstep, v->cols, c), n);
          assert_int_equal(v->cols[c].outline, 0);
          assert_int_equal(v->cols[c].dead, full[c].dead);
          for (int32_t l = 0; l < v->cols[c].n_levels; l++) {
            hev__hybrid_eval_kept(pt, v->hstep, &v->cols[c], l, &op, &recs[at]);
            if (memcmp(&op, &ops[at++], sizeof op) != 0)
              fail_msg("%s, %.0f km/h, %.1f kW: column %d (kind %d) level %d differs alone", presets[i], speeds_kmh[a],
                       powers_kW[b], (int)c, (int)full[c].kind, (int)l);
            compared++;
          }
        }
        /* each candidate's record replayed at another battery state and
         * cold-start factor, on an outline: the bits of a fresh evaluation */
        double soc2 = 0.35, factor2 = 1.0;
        hev__hybrid_columns(pt, &d, soc2, 1.0, factor2, v->hstep, v->cols);
        at = 0;
        for (int32_t c = 0; c < n; c++)
          for (int32_t l = 0; l < v->cols[c].n_levels; l++) hev__hybrid_eval(pt, v->hstep, &v->cols[c], l, &ops[at++]);
        hev__hybrid_columns_at(pt, &d, soc2, 1.0, factor2, v->hstep, v->cols, HEV__LAYOUT_OUTLINE);
        at = 0;
        for (int32_t c = 0; c < n; c++)
          for (int32_t l = 0; l < v->cols[c].n_levels; l++) {
            hev__hybrid_eval_replay(pt, v->hstep, &v->cols[c], &recs[at], &op);
            if (memcmp(&op, &ops[at++], sizeof op) != 0)
              fail_msg("%s, %.0f km/h, %.1f kW: column %d (kind %d) level %d differs replayed", presets[i],
                       speeds_kmh[a], powers_kW[b], (int)c, (int)full[c].kind, (int)l);
            replayed++;
          }
      }
    free(recs);
    free(ops);
    free(full);
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  assert_true(compared > 10000 && replayed == compared);
  hev_context_destroy(ctx);
}

/* Without a trace the search's last run, when it is the one reported, is
 * not run again: the summary is the same, bit for bit, as with a trace
 * (which makes the final run). */
static void final_run_left_out(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  int left_out = 0;
  for (size_t i = 0; i < sizeof presets / sizeof *presets; i++) {
    hev_cycle *c;
    hev_spec *s;
    hev_vehicle *v;
    assert_int_equal(hev_cycle_builtin(ctx, "us06", &c), HEV_OK);
    assert_int_equal(hev_spec_from_preset(ctx, presets[i], &s), HEV_OK);
    assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
    hev_cycle_info info = HEV_CYCLE_INFO_INIT;
    assert_int_equal(hev_cycle_get_info(c, &info), HEV_OK);
    hev_state *tr = calloc((size_t)info.n_samples, sizeof *tr);
    assert_non_null(tr);
    tr[0].struct_size = sizeof *tr;
    hev_summary a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    a.struct_size = b.struct_size = sizeof a;
    hev_run_options o = HEV_RUN_OPTIONS_INIT;
    o.charge_sustaining = 1;
    assert_int_equal(hev_run(v, c, &o, &a, NULL, NULL), HEV_OK); /* no trace */
    left_out += memcmp(&v->cs_last_s, &a.s_const, sizeof a.s_const) == 0;
    o.trace = tr;
    o.trace_capacity = info.n_samples - 1;
    assert_int_equal(hev_run(v, c, &o, &b, NULL, NULL), HEV_OK);
    if (memcmp(&a, &b, sizeof a) != 0)
      fail_msg("%s: the summary without a trace differs (fuel %.17g / %.17g g, runs %d / %d)", presets[i], a.fuel_g,
               b.fuel_g, (int)a.cs_runs, (int)b.cs_runs);
    assert_true(a.cs_runs >= 2);
    free(tr);
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
    hev_cycle_destroy(c);
  }
  assert_true(left_out >= 3); /* the case this tests does occur */
  hev_context_destroy(ctx);
}

/* control.cs_memo_MiB: 0 makes no memo, 1 MiB fills up within the first
 * run of a power split's US06 (the steps beyond are costed in full, the
 * outline of a step not recorded gives up); the results are those of the
 * default 64 MiB. */
static void memo_size_key(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, "us06", &c), HEV_OK);
  const double mib[3] = {64.0, 0.0, 1.0};
  hev_summary r[3];
  for (int k = 0; k < 3; k++) {
    hev_spec *s;
    hev_vehicle *v;
    assert_int_equal(hev_spec_from_preset(ctx, "powersplit-full-hatchback", &s), HEV_OK);
    assert_int_equal(hev_spec_set(s, "control.cs_memo_MiB", mib[k]), HEV_OK);
    assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
    hev_run_options o = HEV_RUN_OPTIONS_INIT;
    o.charge_sustaining = 1;
    memset(&r[k], 0, sizeof r[k]);
    r[k].struct_size = sizeof r[k];
    assert_int_equal(hev_run(v, c, &o, &r[k], NULL, NULL), HEV_OK);
    if (k == 1) assert_null(v->memo);
    if (k == 2) {
      assert_non_null(v->memo);
      assert_true(v->memo->cap == ((size_t)1 << 20) && v->memo->used <= v->memo->cap);
      assert_true(v->memo->used > v->memo->cap / 2 && v->memo->replayed > 0);
    }
    if (k > 0 && memcmp(&r[k], &r[0], sizeof r[0]) != 0)
      fail_msg("control.cs_memo_MiB %g: fuel %.17g g, s %.17g, runs %d; 64 MiB: %.17g g, s %.17g, runs %d", mib[k],
               r[k].fuel_g, r[k].s_const, (int)r[k].cs_runs, r[0].fuel_g, r[0].s_const, (int)r[0].cs_runs);
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "powersplit-full-hatchback", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "control.cs_memo_MiB", 2049.0), HEV_ERR_RANGE);
  const char *e = hev_spec_error(s);
  if (!strstr(e, "control.cs_memo_MiB") || !strstr(e, "2049") || !strstr(e, "2048"))
    fail_msg("the refusal names the key, the value and the rule: %s", e);
  assert_int_equal(hev_spec_set(s, "control.cs_memo_MiB", 1.5), HEV_ERR_RANGE);
  e = hev_spec_error(s);
  if (!strstr(e, "control.cs_memo_MiB") || !strstr(e, "1.5") || !strstr(e, "whole"))
    fail_msg("the refusal names the key, the value and the rule: %s", e);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(memo_keys_and_room),
      cmocka_unit_test(memo_keeps_two_choices),
      cmocka_unit_test(outline_matches_the_full_layout),
      cmocka_unit_test(replay_changes_nothing),
      cmocka_unit_test(search_with_and_without),
      cmocka_unit_test(procedures_with_and_without),
      cmocka_unit_test(bound_keeps_ties),
      cmocka_unit_test(bounded_runs_change_nothing),
      cmocka_unit_test(bounded_evaluation_leaves_out_only_dearer),
      cmocka_unit_test(final_run_left_out),
      cmocka_unit_test(memo_size_key),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
