/* hev_step and hev_run call no allocator at all: not the handle's (the
 * other tests count those), and not the C library's either, once a vehicle
 * has its CVODE workspace and its charge-sustaining memo (made by the
 * first run that needs them). This test
 * interposes malloc, calloc, realloc and free for the whole process and
 * counts the calls made while vehicles run. Label regression: not run under
 * valgrind, which replaces malloc itself; skipped under AddressSanitizer. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hevsim/hevsim.h"

#if defined(__SANITIZE_ADDRESS__)
#define HEV_NO_INTERPOSER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HEV_NO_INTERPOSER 1
#endif
#endif

#ifndef HEV_NO_INTERPOSER
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);

/* Process-wide by nature: an interposer has nowhere else to count. */
static long g_calls;
void *malloc(size_t n) {
  g_calls++;
  return __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
  g_calls++;
  return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
  g_calls++;
  return __libc_realloc(p, n);
}
void free(void *p) {
  if (p) g_calls++;
  __libc_free(p);
}

static void runs_call_no_allocator(void **state) {
  (void)state;
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  /* the last: a thermal network of 6 user nodes (9 states: CVODE solves with KLU) */
  const char *presets[] = {"conventional", "parallel-full-suv", "powersplit-full-hatchback",
                           "powersplit-full-hatchback"};
  for (int i = 0; i < 4; i++) {
    hev_spec *s;
    hev_vehicle *v;
    assert_int_equal(hev_spec_from_preset(ctx, presets[i], &s), HEV_OK);
    if (i == 3) {
      const double cap[6] = {60, 5, 5, 5, 5, 5}, g[6] = {30, 0, 0, 0, 0, 0}, from[3] = {1, 3, 2}, to[3] = {3, 4, 5};
      const double lg[3] = {20, 10, 10};
      assert_int_equal(hev_spec_set_array(s, "thermal.nodes.heat_capacity_kJ_per_K", cap, 6), HEV_OK);
      assert_int_equal(hev_spec_set_array(s, "thermal.nodes.ambient_conductance_W_per_K", g, 6), HEV_OK);
      assert_int_equal(hev_spec_set_array(s, "thermal.links.from", from, 3), HEV_OK);
      assert_int_equal(hev_spec_set_array(s, "thermal.links.to", to, 3), HEV_OK);
      assert_int_equal(hev_spec_set_array(s, "thermal.links.conductance_W_per_K", lg, 3), HEV_OK);
    }
    assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
    hev_summary sum;
    memset(&sum, 0, sizeof sum);
    sum.struct_size = sizeof sum;
    /* each integrator this build has; CVODE's workspace is made by the
     * first reset or run that asks for it, before the counting starts */
    for (int32_t integ = HEV_INTEGRATOR_EXPLICIT; integ <= HEV_INTEGRATOR_CVODE; integ++) {
      if (!hev_integrator_available(integ)) continue;
      hev_run_options o = HEV_RUN_OPTIONS_INIT;
      o.integrator = integ;
      assert_int_equal(hev_vehicle_reset(v, &o), HEV_OK);
      long before = g_calls;
      assert_int_equal(hev_run(v, c, &o, &sum, NULL, NULL), HEV_OK);
      hev_step_input in = HEV_STEP_INPUT_INIT;
      in.speed_mps = 20.0;
      assert_int_equal(hev_step(v, &in, NULL), HEV_OK);
      long during = g_calls - before;
      if (during != 0)
        fail_msg("%s, integrator %d: %ld allocator calls while running", presets[i], (int)integ, during);
      assert_int_equal(sum.integrator, integ);
    }
    if (i == 1 || i == 2) {
      /* a charge-sustaining run: the vehicle's first makes the search's
       * memo (lib/control/memo.h), the next ones reuse it */
      hev_run_options o = HEV_RUN_OPTIONS_INIT;
      o.charge_sustaining = 1;
      o.s_const = 10.0; /* a start far from the balance: a search of several runs, the later ones replaying */
      assert_int_equal(hev_run(v, c, &o, &sum, NULL, NULL), HEV_OK);
      long before = g_calls;
      assert_int_equal(hev_run(v, c, &o, &sum, NULL, NULL), HEV_OK);
      long during = g_calls - before;
      if (during != 0) fail_msg("%s, charge-sustaining: %ld allocator calls while running", presets[i], during);
      assert_true(sum.cs_runs >= 3);
    }
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  assert_true(g_calls > 0); /* the interposer does see the library's own allocations */
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}
#else
static void runs_call_no_allocator(void **state) {
  (void)state;
  printf("  skipped: AddressSanitizer owns malloc in this build\n");
}
#endif

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(runs_call_no_allocator),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
