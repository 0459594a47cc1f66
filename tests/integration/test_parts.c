/* A vehicle's rebuild (a fleet's next row) takes the ICE and machines a
 * previous vehicle built from the same parameters instead of building them
 * again (lib/sim/vehicle.h, hev__vehicle_parts). That must change nothing:
 *  - a part taken again is byte for byte the part a fresh build makes, and
 *    so is every run of the vehicle, for every preset;
 *  - a part whose parameters differ (each parameter its build reads, in its
 *    last digits), or that has a user map, is built, not taken; the parts
 *    kept stay for a later vehicle;
 *  - the parts kept are bounded (the oldest are freed) and all freed. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sim/vehicle.h"
#include "spec/spec.h"
#include "support/counting_alloc.h"

static const char *const presets[] = {"conventional",
                                      "conventional-hatchback",
                                      "parallel-full-suv",
                                      "parallel-mild-hatchback",
                                      "parallel-phev-suv",
                                      "powersplit-full-hatchback",
                                      "series-parallel-phev-suv",
                                      "series-rex-hatchback"};

static void same_ice(const hev__ice *a, const hev__ice *b, const char *what) {
  hev__ice x, y; /* the fields (memcpy: padding too) but the tables' addresses, then the tables */
  memcpy(&x, a, sizeof x);
  memcpy(&y, b, sizeof y);
  x.full_load_Nm = x.drag_Nm = x.fuel_g_per_s = y.full_load_Nm = y.drag_Nm = y.fuel_g_per_s = NULL;
  x.hull = y.hull = NULL;
  x.torque_nodes = y.torque_nodes = NULL;
  if (memcmp(&x, &y, sizeof x) != 0) fail_msg("%s: the ICE's fields differ", what);
  size_t n = (size_t)a->n_speed * ((size_t)a->n_torque + 2);
  if (memcmp(a->full_load_Nm, b->full_load_Nm, n * sizeof(double)) != 0) fail_msg("%s: the ICE's tables differ", what);
  size_t nh = (size_t)a->n_speed * ((size_t)a->n_torque + 1);
  if (memcmp(a->hull, b->hull, nh * sizeof(int32_t)) != 0) fail_msg("%s: the ICE's hulls differ", what);
}

static void same_em(const hev__em *a, const hev__em *b, const char *what, int p) {
  hev__em x, y;
  memcpy(&x, a, sizeof x);
  memcpy(&y, b, sizeof y);
  x.efficiency = y.efficiency = NULL;
  if (memcmp(&x, &y, sizeof x) != 0) fail_msg("%s: machine %d's fields differ", what, p);
  size_t n = (size_t)a->n_speed * (size_t)a->n_torque;
  if (memcmp(a->efficiency, b->efficiency, n * sizeof(double)) != 0) fail_msg("%s: machine %d's map differs", what, p);
}

/* Vehicle w built from spec s with the parts, as the fleet's threads do. */
static struct hev_vehicle *build_from(const hev__alloc *a, const hev_spec *s, hev__vehicle_parts *parts) {
  struct hev_vehicle *w = calloc(1, sizeof *w);
  assert_non_null(w);
  w->alloc = *a;
  if (hev__vehicle_build_from(w, s, parts, &w->err) != HEV_OK) fail_msg("build: %s", w->err.text);
  w->state.struct_size = sizeof w->state;
  assert_int_equal(hev_vehicle_reset(w, NULL), HEV_OK);
  return w;
}

static void drop(struct hev_vehicle *w) {
  hev__vehicle_release(w);
  free(w);
}

static void same_run(hev_vehicle *a, hev_vehicle *b, const hev_cycle *c, const char *what) {
  hev_summary x, y;
  memset(&x, 0, sizeof x);
  memset(&y, 0, sizeof y);
  x.struct_size = y.struct_size = sizeof x;
  assert_int_equal(hev_run(a, c, NULL, &x, NULL, NULL), HEV_OK);
  assert_int_equal(hev_run(b, c, NULL, &y, NULL, NULL), HEV_OK);
  if (memcmp(&x, &y, sizeof x) != 0) fail_msg("%s: the summaries differ (fuel %.17g / %.17g g)", what, x.fuel_g, y.fuel_g);
}

/* Every preset, rebuilt with another mass from the parts of its first build:
 * every part taken, the same bytes and the same run as a fresh build. */
static void parts_taken_again_are_the_parts_built(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, "udds", &c), HEV_OK);
  hev__vehicle_parts *parts = calloc(1, sizeof *parts);
  assert_non_null(parts);
  for (size_t i = 0; i < sizeof presets / sizeof *presets; i++) {
    hev_spec *s;
    hev_vehicle *first, *fresh;
    assert_int_equal(hev_spec_from_preset(ctx, presets[i], &s), HEV_OK);
    assert_int_equal(hev_vehicle_create(ctx, s, &first), HEV_OK);
    hev__alloc a = first->alloc;
    int n_em = 0;
    for (int p = 0; p < HEV_EM_COUNT; p++) n_em += first->pt.has_em[p];
    hev__vehicle_keep_parts(first, parts);
    assert_int_equal(parts->n_ice, 1);
    assert_int_equal(parts->n_em, n_em);
    hev_vehicle_destroy(first);

    double mass;
    assert_int_equal(hev_spec_get(s, "mass_kg", &mass), HEV_OK);
    assert_int_equal(hev_spec_set(s, "mass_kg", mass + 100.0), HEV_OK);
    struct hev_vehicle *w = build_from(&a, s, parts);
    assert_int_equal(parts->n_ice, 0); /* every part taken */
    assert_int_equal(parts->n_em, 0);
    assert_int_equal(hev_vehicle_create(ctx, s, &fresh), HEV_OK);
    same_ice(&w->pt.ice, &fresh->pt.ice, presets[i]);
    for (int p = 0; p < HEV_EM_COUNT; p++) {
      assert_int_equal(w->pt.has_em[p], fresh->pt.has_em[p]);
      if (w->pt.has_em[p]) same_em(&w->pt.em[p], &fresh->pt.em[p], presets[i], p);
    }
    same_run(w, fresh, c, presets[i]);
    drop(w);
    hev_vehicle_destroy(fresh);
    hev_spec_destroy(s);
  }
  assert_int_equal(parts->n_ice + parts->n_em, 0); /* every part was taken: nothing left to free */
  free(parts);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* A part whose parameters differ is built anew, the part kept stays; a
 * user map is never taken. */
static void parts_of_other_parameters_are_built(void **state) {
  (void)state;
  counter counts = {0, 0, 0, 0};
  hev_allocator al = {sizeof al, count_alloc, count_free, &counts};
  hev_context *ctx;
  assert_int_equal(hev_context_create(&al, &ctx), HEV_OK);
  hev__vehicle_parts *parts = calloc(1, sizeof *parts);
  assert_non_null(parts);
  hev_spec *s;
  hev_vehicle *first, *fresh;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  assert_int_equal(hev_vehicle_create(ctx, s, &first), HEV_OK);
  hev__alloc a = first->alloc;
  hev__vehicle_keep_parts(first, parts);
  hev_vehicle_destroy(first);
  assert_int_equal(parts->n_ice, 1);
  assert_int_equal(parts->n_em, 2); /* P0 and P2 */

  /* the P2 machine's torque one bit up, the ICE's peak efficiency too */
  double t, eta;
  assert_int_equal(hev_spec_get(s, "em.p2.max_torque_Nm", &t), HEV_OK);
  assert_int_equal(hev_spec_set(s, "em.p2.max_torque_Nm", nextafter(t, INFINITY)), HEV_OK);
  assert_int_equal(hev_spec_get(s, "ice.peak_efficiency", &eta), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.peak_efficiency", nextafter(eta, 1.0)), HEV_OK);
  struct hev_vehicle *w = build_from(&a, s, parts);
  assert_int_equal(parts->n_ice, 1); /* built: the kept one stays */
  assert_int_equal(parts->n_em, 1);  /* P0 taken, P2 built */
  assert_int_equal(hev_vehicle_create(ctx, s, &fresh), HEV_OK);
  same_ice(&w->pt.ice, &fresh->pt.ice, "ICE of another peak efficiency");
  same_em(&w->pt.em[HEV_EM_P2], &fresh->pt.em[HEV_EM_P2], "P2 of another torque", HEV_EM_P2);
  same_em(&w->pt.em[HEV_EM_P0], &fresh->pt.em[HEV_EM_P0], "P0 taken", HEV_EM_P0);
  hev_vehicle_destroy(fresh);

  /* back to the first parameters: the parts kept from the first build */
  assert_int_equal(hev_spec_set(s, "em.p2.max_torque_Nm", t), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.peak_efficiency", eta), HEV_OK);
  hev__vehicle_keep_parts(w, parts);
  drop(w);
  assert_int_equal(parts->n_ice, 2);
  assert_int_equal(parts->n_em, 3);
  w = build_from(&a, s, parts);
  assert_int_equal(parts->n_ice, 1);
  assert_int_equal(parts->n_em, 1);
  assert_int_equal(hev_vehicle_create(ctx, s, &fresh), HEV_OK);
  same_ice(&w->pt.ice, &fresh->pt.ice, "the first ICE again");
  same_em(&w->pt.em[HEV_EM_P2], &fresh->pt.em[HEV_EM_P2], "the first P2 again", HEV_EM_P2);
  hev_vehicle_destroy(fresh);

  /* a user map for the P2 machine (the default map's own axes and values
   * would give the same machine; a user map is never taken all the same) */
  static const double rpm[] = {0.0, 2000.0, 6000.0}, nm[] = {0.0, 100.0, 300.0},
                      eff[] = {0.8, 0.85, 0.8, 0.85, 0.93, 0.9, 0.82, 0.9, 0.88};
  assert_int_equal(hev_spec_unset(s, "em.p2.peak_efficiency"), HEV_OK); /* a user map's own */
  assert_int_equal(hev_spec_set_array(s, "em.p2.map.speed_rpm", rpm, 3), HEV_OK);
  assert_int_equal(hev_spec_set_array(s, "em.p2.map.torque_Nm", nm, 3), HEV_OK);
  assert_int_equal(hev_spec_set_array(s, "em.p2.map.efficiency", eff, 9), HEV_OK);
  hev__vehicle_keep_parts(w, parts);
  drop(w);
  int32_t kept = parts->n_em;
  w = build_from(&a, s, parts);
  assert_int_equal(w->pt.em[HEV_EM_P2].user_map, 1);
  assert_int_equal(parts->n_em, kept - 1); /* P0 taken only */
  hev__vehicle_keep_parts(w, parts); /* P0 kept; the user-map machine is not (w's release frees it) */
  assert_int_equal(parts->n_em, kept);
  assert_null(w->pt.em[HEV_EM_P0].efficiency);
  assert_non_null(w->pt.em[HEV_EM_P2].efficiency);
  drop(w);
  w = build_from(&a, s, parts);
  assert_int_equal(w->pt.em[HEV_EM_P2].user_map, 1);
  assert_int_equal(parts->n_em, kept - 1);
  drop(w);
  hev__vehicle_free_parts(&a, parts);
  assert_int_equal(parts->n_ice + parts->n_em, 0);
  free(parts);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
  assert_int_equal(counts.live_blocks, 0); /* nothing leaked, nothing freed twice */
}

/* Each parameter the ICE's or a machine's build reads, changed in its last
 * digits (or to another choice), makes that part built, not taken, and the
 * part built is the fresh build's. */
static void every_parameter_counts(void **state) {
  (void)state;
  static const char *const ice_keys[] = {"ice.rated_power_kW", "ice.rated_speed_rpm", "ice.idle_speed_rpm",
                                         "ice.max_speed_rpm", "ice.peak_efficiency"};
  static const char *const em_keys[] = {"em.p2.rated_power_kW",        "em.p2.max_torque_Nm",
                                        "em.p2.max_speed_rpm",         "em.p2.reduction",
                                        "em.p2.coupling_efficiency",   "em.p2.max_motor_power_kW",
                                        "em.p2.max_generator_power_kW", "em.p2.peak_efficiency"};
  static const struct {
    const char *key, *value;
  } choices[] = {{"ice.family", "si"}, {"fuel.type", "petrol_e5"}};
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  size_t n_num = sizeof ice_keys / sizeof *ice_keys + sizeof em_keys / sizeof *em_keys;
  size_t n_all = n_num + sizeof choices / sizeof *choices;
  for (size_t i = 0; i < n_all; i++) {
    int is_ice = i < sizeof ice_keys / sizeof *ice_keys || i >= n_num;
    hev_spec *s;
    hev_vehicle *first, *fresh;
    assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
    /* every value set, so that a change of one does not move a derived other */
    for (size_t k = 0; k < n_num; k++) {
      const char *key = k < sizeof ice_keys / sizeof *ice_keys ? ice_keys[k] : em_keys[k - sizeof ice_keys / sizeof *ice_keys];
      double x;
      assert_int_equal(hev_spec_get(s, key, &x), HEV_OK);
      assert_int_equal(hev_spec_set(s, key, x), HEV_OK);
    }
    assert_int_equal(hev_vehicle_create(ctx, s, &first), HEV_OK);
    hev__alloc a = first->alloc;
    hev__vehicle_parts *parts = calloc(1, sizeof *parts);
    assert_non_null(parts);
    hev__vehicle_keep_parts(first, parts);
    hev_vehicle_destroy(first);
    const char *what;
    if (i < n_num) {
      what = i < sizeof ice_keys / sizeof *ice_keys ? ice_keys[i] : em_keys[i - sizeof ice_keys / sizeof *ice_keys];
      double x;
      assert_int_equal(hev_spec_get(s, what, &x), HEV_OK);
      /* up for a rated power (the power limits set equal to it stay below), else down */
      double f = strstr(what, "rated_power") ? 1.0 + 1e-9 : 1.0 - 1e-9;
      if (hev_spec_set(s, what, x * f) != HEV_OK) fail_msg("%s: %s", what, hev_spec_error(s));
    } else {
      what = choices[i - n_num].key;
      assert_int_equal(hev_spec_set_string(s, what, choices[i - n_num].value), HEV_OK);
    }
    struct hev_vehicle *w = build_from(&a, s, parts);
    /* the changed part built (the one kept stays), the other taken */
    if (parts->n_ice != (is_ice ? 1 : 0) || parts->n_em != (is_ice ? 0 : 1))
      fail_msg("%s: %d ICEs and %d machines left of the parts kept", what, (int)parts->n_ice, (int)parts->n_em);
    assert_int_equal(hev_vehicle_create(ctx, s, &fresh), HEV_OK);
    same_ice(&w->pt.ice, &fresh->pt.ice, what);
    same_em(&w->pt.em[HEV_EM_P2], &fresh->pt.em[HEV_EM_P2], what, HEV_EM_P2);
    same_em(&w->pt.em[HEV_EM_P0], &fresh->pt.em[HEV_EM_P0], what, HEV_EM_P0);
    hev_vehicle_destroy(fresh);
    drop(w);
    hev__vehicle_free_parts(&a, parts);
    free(parts);
    hev_spec_destroy(s);
  }
  hev_context_destroy(ctx);
}

/* Many vehicles of other engines and machines: at most HEV__PARTS_ICE and
 * HEV__PARTS_EM kept, the oldest freed; everything freed in the end (an
 * allocator that counts). */
static void parts_kept_are_bounded(void **state) {
  (void)state;
  counter counts = {0, 0, 0, 0};
  hev_allocator al = {sizeof al, count_alloc, count_free, &counts};
  hev_context *ctx;
  assert_int_equal(hev_context_create(&al, &ctx), HEV_OK);
  hev__vehicle_parts *parts = calloc(1, sizeof *parts);
  assert_non_null(parts);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "series-parallel-phev-suv", &s), HEV_OK); /* three machines */
  hev_vehicle *first;
  assert_int_equal(hev_vehicle_create(ctx, s, &first), HEV_OK);
  hev__alloc a = first->alloc;
  hev_vehicle_destroy(first);
  long live0 = counts.live_blocks;
  for (int k = 0; k < 12; k++) {
    assert_int_equal(hev_spec_set(s, "ice.rated_power_kW", 90.0 + k), HEV_OK);
    assert_int_equal(hev_spec_set(s, "em.p1.rated_power_kW", 60.0 + k), HEV_OK);
    assert_int_equal(hev_spec_set(s, "em.p3f.rated_power_kW", 50.0 + k), HEV_OK);
    struct hev_vehicle *w = build_from(&a, s, parts);
    hev__vehicle_keep_parts(w, parts);
    drop(w);
    assert_true(parts->n_ice == (k + 1 < HEV__PARTS_ICE ? k + 1 : HEV__PARTS_ICE));
    assert_true(parts->n_em <= HEV__PARTS_EM);
  }
  assert_int_equal(parts->n_em, HEV__PARTS_EM);
  /* the oldest out: the last engine is kept, the first one is not */
  assert_true(parts->ice[parts->n_ice - 1].rated_power_W == 101000.0);
  assert_true(parts->ice[0].rated_power_W == 1000.0 * (90.0 + 12 - HEV__PARTS_ICE));
  hev__vehicle_free_parts(&a, parts);
  assert_int_equal(counts.live_blocks, live0);
  free(parts);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(parts_taken_again_are_the_parts_built),
      cmocka_unit_test(parts_of_other_parameters_are_built),
      cmocka_unit_test(every_parameter_counts),
      cmocka_unit_test(parts_kept_are_bounded),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
