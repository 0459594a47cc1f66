/* A charge-sustaining search replays, in its later runs, the parts of each
 * step's candidates that do not depend on the battery's or the ICE's state
 * (lib/control/memo.h). That must change nothing: the search's final run,
 * largely replayed, must give the bits of a run made from scratch at the
 * equivalence factor the search found, step by step. For every hybrid
 * preset over US06 from cold (the cold-start factor on the replayed fuel),
 * one over WLTC 3b, the power split's hot US06 (deficit steps: trials at
 * other demands), with the
 * processor's lanes and with the scalar code, and the memo must have been
 * used (else the comparison proves nothing). */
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

static void run_pair(hev_context *ctx, const char *preset, const char *cycle_name, int32_t ice_start, int lanes1) {
  char what[160];
  snprintf(what, sizeof what, "%s over %s, ice_start %d, %s", preset, cycle_name, (int)ice_start,
           lanes1 ? "scalar" : "lanes");
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, cycle_name, &c), HEV_OK);
  hev_cycle_info info = HEV_CYCLE_INFO_INIT;
  assert_int_equal(hev_cycle_get_info(c, &info), HEV_OK);
  int64_t n = info.n_samples - 1;
  hev_state *ta = calloc((size_t)n, sizeof *ta), *tb = calloc((size_t)n, sizeof *tb);
  assert_non_null(ta);
  assert_non_null(tb);
  ta[0].struct_size = tb[0].struct_size = sizeof(hev_state);

  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, preset, &s), HEV_OK);
  hev_vehicle *v;
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
  if (lanes1) v->pt.lanes = 1;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.ice_start = ice_start;
  o.charge_sustaining = 1;
  o.trace = ta;
  o.trace_capacity = n;
  hev_summary a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  a.struct_size = b.struct_size = sizeof a;
  assert_int_equal(hev_run(v, c, &o, &a, NULL, NULL), HEV_OK);
  assert_non_null(v->memo);
  if (!(v->memo->replayed > v->memo->recorded))
    fail_msg("%s: the memo replayed %lld columns, recorded %lld", what, (long long)v->memo->replayed,
             (long long)v->memo->recorded);
  assert_true(a.cs_runs >= 3);

  /* from scratch at the s the search kept, no search, no memo */
  assert_int_equal(hev_spec_set(s, "ecms.s_const", a.s_const), HEV_OK);
  hev_vehicle *w;
  assert_int_equal(hev_vehicle_create(ctx, s, &w), HEV_OK);
  if (lanes1) w->pt.lanes = 1;
  o.charge_sustaining = 0;
  o.trace = tb;
  assert_int_equal(hev_run(w, c, &o, &b, NULL, NULL), HEV_OK);
  assert_null(w->memo);
  same_traces(ta, tb, n, what);
  if (memcmp(&a.fuel_g, &b.fuel_g, sizeof a.fuel_g) || memcmp(&a.soc_end, &b.soc_end, sizeof a.soc_end) ||
      memcmp(&a.co2_g_per_km, &b.co2_g_per_km, sizeof a.co2_g_per_km))
    fail_msg("%s: fuel %.17g / %.17g g, SoC %.17g / %.17g", what, a.fuel_g, b.fuel_g, a.soc_end, b.soc_end);
  assert_int_equal(a.trace_deficit_steps, b.trace_deficit_steps);
  printf("%-27s %-6s %s ice_start %d: %d runs, %lld columns replayed, %lld recorded, %.2f MiB, %d deficit steps\n",
         preset, cycle_name, lanes1 ? "scalar" : "lanes ", (int)ice_start, (int)a.cs_runs,
         (long long)v->memo->replayed, (long long)v->memo->recorded, (double)v->memo->used / 1048576.0,
         (int)a.trace_deficit_steps);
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
  for (size_t i = 0; i < sizeof presets / sizeof *presets; i++) run_pair(ctx, presets[i], "us06", HEV_ICE_START_COLD, 0);
  run_pair(ctx, "parallel-full-suv", "wltc3b", HEV_ICE_START_COLD, 0);
  run_pair(ctx, "powersplit-full-hatchback", "us06", HEV_ICE_START_HOT, 0); /* deficit steps */
  /* the scalar code's replay */
  run_pair(ctx, "parallel-full-suv", "us06", HEV_ICE_START_COLD, 1);
  run_pair(ctx, "powersplit-full-hatchback", "us06", HEV_ICE_START_HOT, 1);
  hev_context_destroy(ctx);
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
  hev__memo_keep(m, s, 0, 6, 0, &ws);
  assert_int_equal(s->cols[0].n_levels, 6);
  assert_int_equal(s->cols[0].dead, 0);
  assert_int_equal(s->cols[0].blocks[1].mech[1], 3 | 2 << 2);
  assert_true(s->cols[0].blocks[1].battery_power_W[0] == -2000.0);
  assert_int_equal(m->recorded, 1);
  hev__memo_keep(m, s, 0, 6, 0, &ws); /* kept once */
  assert_int_equal(m->recorded, 1);
  /* until the pool is full */
  for (int k = 0; k < 100; k++) hev__memo_keep(m, s, 1, 8, 0, &ws), s->cols[1].n_levels = 0;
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(memo_keys_and_room),
      cmocka_unit_test(replay_changes_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
