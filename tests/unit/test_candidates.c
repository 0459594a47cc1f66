/* The candidate search of a hybrid against the full evaluation of each
 * candidate: the optimiser costs a column's candidates from
 * hev__hybrid_eval_column (only what it needs, the battery in a loop of its
 * own) and then carries out the chosen one from hev__hybrid_eval. Both must
 * give the same feasibility, preference, fuel rate, battery power and
 * chemical power to the last bit, for every candidate of every column of
 * every hybrid preset over demands that cover driving, braking, rest, the
 * machines' and the battery's limits. And the search must choose what a
 * brute-force scan over the fully evaluated candidates chooses
 * (hev__optimise, the array form), with the bound of a run whose feasible
 * counts nobody reads (hev__cost_bound) and without. Every search: scalar,
 * and in four (AVX2) and eight (AVX-512) lanes where built and supported. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "control/optimiser.h"
#include "sim/vehicle.h"

/* The hybrid presets, and variants whose columns take other paths of the
 * search: a series drive with two generators on its ICE shaft (P0 and P1)
 * and a P2 machine through a three-speed gearbox besides P3r (a traction
 * part per gear), a power split with a machine at the wheels (no floor
 * before the plan), and the gear-selection rule's one gear a step. Each
 * variant: up to three KEY=VALUE settings. */
static const struct {
  const char *preset, *set[3];
} presets[] = {{"parallel-full-suv", {NULL}},         {"parallel-mild-hatchback", {NULL}},
               {"parallel-phev-suv", {NULL}},         {"powersplit-full-hatchback", {NULL}},
               {"series-parallel-phev-suv", {NULL}},  {"series-rex-hatchback", {NULL}},
               {"series-rex-hatchback", {"em.p0.rated_power_kW=10", "em.p2.rated_power_kW=60", "gearbox.ratios=[2.5, 1.5, 1.0]"}},
               {"powersplit-full-hatchback", {"em.p4r.rated_power_kW=30"}},
               {"parallel-full-suv", {"gearbox.selection=rule"}},
               {"parallel-mild-hatchback", {"gearbox.selection=rule"}},
               {"series-parallel-phev-suv", {"em.p2.rated_power_kW=60", "gearbox.ratios=[2.5, 1.5, 1.0]", "gearbox.selection=rule"}}};
static const double speeds_kmh[] = {0.0, 3.0, 12.0, 35.0, 70.0, 120.0, 165.0};
static const double powers_kW[] = {-60.0, -8.0, -0.5, 0.0, 2.0, 12.0, 35.0, 80.0, 250.0};
static const double socs[] = {0.12, 0.5, 0.93};

typedef struct fixture {
  hev_context *ctx;
  hev_vehicle *car;
  hev__op *ops; /* every candidate of one step, fully evaluated */
  int32_t cap;
  long floored; /* parallel columns whose floor was checked */
} fixture;

static void open_preset(fixture *f, const char *name, const char *const set[3]) {
  hev_spec *spec = NULL;
  assert_int_equal(hev_context_create(NULL, &f->ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(f->ctx, name, &spec), HEV_OK);
  for (int i = 0; i < 3 && set[i]; i++) {
    char key[64];
    const char *eq = strchr(set[i], '=');
    assert_non_null(eq);
    snprintf(key, sizeof key, "%.*s", (int)(eq - set[i]), set[i]);
    if (hev_spec_set_text(spec, key, eq + 1)) fail_msg("%s: %s", set[i], hev_spec_error(spec));
  }
  assert_int_equal(hev_vehicle_create(f->ctx, spec, &f->car), HEV_OK);
  hev_spec_destroy(spec);
  f->cap = 0;
  f->ops = NULL;
  f->floored = 0;
}

static void close_preset(fixture *f) {
  free(f->ops);
  hev_vehicle_destroy(f->car);
  hev_context_destroy(f->ctx);
}

/* Columns of one demand; returns their count and checks every candidate. */
static int32_t check_demand(fixture *f, double v_kmh, double p_kW, double soc, int32_t *n_all, long *n_dead) {
  struct hev_vehicle *v = f->car;
  const hev__powertrain *pt = &v->pt;
  hev__demand d;
  d.speed_mps = v_kmh / 3.6;
  d.power_W = 1000.0 * p_kW;
  d.force_N = d.speed_mps > 0.0 ? d.power_W / d.speed_mps : 0.0;
  int32_t n = hev__hybrid_columns(pt, &d, soc, 1.0, 1.0, v->hstep, v->cols);
  assert_true(n > 0 && n <= hev__hybrid_max_columns(pt));
  int32_t all = 0;
  long dead_infeasible = 0;
  for (int32_t c = 0; c < n; c++) {
    const hev__column *col = &v->cols[c];
    assert_true(col->n_levels >= 1 && col->n_levels <= hev__hybrid_max_levels(pt));
    hev__hybrid_eval_column(pt, v->hstep, col, NULL, &v->cand);
    double least = INFINITY, s_per_lhv = 2.5 / pt->ice.lhv_J_per_g; /* the column's cheapest feasible candidate */
    for (int32_t l = 0; l < col->n_levels; l++) {
      if (all >= f->cap) {
        f->cap = f->cap ? 2 * f->cap : 4096;
        f->ops = realloc(f->ops, (size_t)f->cap * sizeof *f->ops);
        assert_non_null(f->ops);
      }
      hev__op *op = &f->ops[all++];
      hev__hybrid_eval(pt, v->hstep, col, l, op);
      /* the optimiser reads the numbers of feasible candidates only */
      int same = op->feasible == v->cand.feasible[l] && op->preferred == v->cand.preferred[l] &&
                 op->ice_on == col->ice_on;
      if (same && op->feasible)
        same = op->gear == v->cand.gear[l] &&
               memcmp(&op->fuel_g_per_s, &v->cand.fuel_g_per_s[l], sizeof(double)) == 0 &&
               memcmp(&op->battery_power_W, &v->cand.battery_power_W[l], sizeof(double)) == 0 &&
               memcmp(&op->battery_chem_W, &v->cand.battery_chem_W[l], sizeof(double)) == 0 &&
               memcmp(&op->ice_power_W, &v->cand.ice_power_W[l], sizeof(double)) == 0;
      /* what a memo's record keeps of it (the fuel factor here is 1: the
       * map's fuel is the fuel), and a grid column's fuel and ICE power
       * are its grid row's, which a slim record replays */
      if (same && op->feasible) {
        const hev__grid_row *g = hev__hybrid_slim_row(pt, col);
        double g_ice = !g ? 0.0 : col->kind == HEV__COL_SPLIT ? g->t_ice[l] * col->w_ice : g->p_ice[l];
        same = memcmp(&op->fuel_g_per_s, &v->cand.fuel_map_g_per_s[l], sizeof(double)) == 0 &&
               (v->cand.mech[l] & 1) && (!op->preferred || (v->cand.mech[l] & 2)) &&
               (!g || (memcmp(&g->fuel[l], &v->cand.fuel_map_g_per_s[l], sizeof(double)) == 0 &&
                       memcmp(&g_ice, &v->cand.ice_power_W[l], sizeof(double)) == 0));
      }
      dead_infeasible += col->dead;
      if (col->dead) assert_false(op->feasible);
      if (!same)
        fail_msg("%.1f km/h %.1f kW SoC %.2f column %d (kind %d) level %d: search says feasible %d preferred %d "
                 "gear %d fuel %.17g P_TB %.17g chem %.17g, full evaluation %d %d %d %.17g %.17g %.17g (ICE on %d/%d)",
                 v_kmh, p_kW, soc, (int)c, (int)col->kind, (int)l, v->cand.feasible[l], v->cand.preferred[l],
                 v->cand.gear[l], v->cand.fuel_g_per_s[l], v->cand.battery_power_W[l], v->cand.battery_chem_W[l],
                 op->feasible, op->preferred, op->gear, op->fuel_g_per_s, op->battery_power_W, op->battery_chem_W,
                 op->ice_on, col->ice_on);
      /* the full evaluation is self-consistent: a NaN never passes as feasible */
      if (op->feasible) assert_true(isfinite(op->fuel_g_per_s) && isfinite(op->battery_chem_W));
      if (op->feasible && op->fuel_g_per_s + s_per_lhv * op->battery_chem_W < least)
        least = op->fuel_g_per_s + s_per_lhv * op->battery_chem_W;
      /* in traction no feasible candidate wastes power in the brakes */
      if (op->feasible && p_kW >= 0.0 && op->brake_power_W > 1e-6)
        fail_msg("%.1f km/h %.1f kW: a feasible traction candidate brakes %.3g W (column %d, level %d)", v_kmh, p_kW,
                 op->brake_power_W, (int)c, (int)l);
    }
    /* the column's floor is one: at its cheapest candidate's cost, the
     * column is never said to be beyond the bound */
    hev__cost_bound at_least = {s_per_lhv, least};
    if (isfinite(least) && hev__hybrid_column_beyond(pt, v->hstep, col, &at_least))
      fail_msg("%.1f km/h %.1f kW SoC %.2f column %d (kind %d): floored beyond its cheapest candidate (%.17g g/s)", v_kmh,
               p_kW, soc, (int)c, (int)col->kind, least);
    f->floored += isfinite(least) && (col->kind == HEV__COL_PARALLEL || col->kind == HEV__COL_SPLIT || col->kind == HEV__COL_SERIES);
  }
  *n_all = all;
  *n_dead += dead_infeasible;
  return n;
}

/* lanes: the search's lanes (1: the scalar search every build has; 4 and
 * 8: AVX2 and AVX-512, where built and supported). */
static void search_equals_full_evaluation_in(int32_t lanes) {
  long floored = 0;
  for (size_t p = 0; p < sizeof presets / sizeof presets[0]; p++) {
    fixture f;
    open_preset(&f, presets[p].preset, presets[p].set);
    struct hev_vehicle *v = f.car;
    if (v->pt.lanes > 1) v->pt.lanes = lanes; /* its workspace serves every supported width */
    assert_int_equal(v->pt.lanes, lanes);
    long checked = 0, dead = 0;
    int chose = 0;
    for (size_t i = 0; i < sizeof speeds_kmh / sizeof speeds_kmh[0]; i++)
      for (size_t j = 0; j < sizeof powers_kW / sizeof powers_kW[0]; j++)
        for (size_t k = 0; k < sizeof socs / sizeof socs[0]; k++) {
          if (speeds_kmh[i] == 0.0 && powers_kW[j] != 0.0) continue; /* at rest nothing is demanded */
          int32_t all = 0;
          int32_t n_cols = check_demand(&f, speeds_kmh[i], powers_kW[j], socs[k], &all, &dead);
          checked += all;
          /* the search's choice = the brute-force choice over the full
           * evaluations, under every mix of what the supervisor and the ICE
           * manager admit, with the bound and without */
          for (int mix = 0; mix < 4; mix++) {
            hev__sup_decision sup;
            hev__ice_decision ice;
            memset(&sup, 0, sizeof sup);
            memset(&ice, 0, sizeof ice);
            sup.allow_charge = mix != 3;
            sup.allow_discharge = 1;
            ice.allow_ice_on = mix != 1;  /* 1: electric only */
            ice.allow_ice_off = mix != 2; /* 2: the ICE on */
            ice.power_min_W = -INFINITY;
            ice.power_max_W = mix == 3 ? 20e3 : INFINITY; /* 3: a rate limit, no charging */
            for (int32_t a = 0; a < all; a++)
              f.ops[a].admitted = hev__control_admits(&sup, &ice, f.ops[a].ice_on, f.ops[a].ice_power_W,
                                                      f.ops[a].battery_power_W);
            double s_per_lhv = 2.5 / v->pt.ice.lhv_J_per_g;
            int32_t brute = hev__optimise(f.ops, all, s_per_lhv);
            /* unbounded, then bounded (hev__cost_bound) from a first guess
             * that moves over the columns and levels: in the first pass, out
             * of it, or none */
            for (int bounded = 0; bounded < 2; bounded++) {
              hev__choice prev = {(int32_t)((i + j + k + (size_t)mix) % (size_t)(n_cols + 1)) - 1,
                                  (int32_t)(i * 7 + j * 3 + k), 0};
              if (prev.col >= 0) prev.level %= v->cols[prev.col].n_levels;
              hev__op best;
              hev__search_stats st;
              int found = hev__optimise_columns(&v->pt, v->hstep, v->cols, n_cols, &sup, &ice, s_per_lhv, &v->cand,
                                                NULL, NULL, bounded, &prev, &best, &st);
              assert_true(st.candidates <= all);
              if (mix == 0) assert_int_equal(st.candidates, all);
              assert_int_equal(found, brute >= 0);
              if (found) {
                chose++;
                assert_memory_equal(&best.fuel_g_per_s, &f.ops[brute].fuel_g_per_s, sizeof(double));
                assert_memory_equal(&best.battery_chem_W, &f.ops[brute].battery_chem_W, sizeof(double));
                assert_int_equal(best.gear, f.ops[brute].gear);
                assert_int_equal(best.mode, f.ops[brute].mode);
                assert_int_equal(best.admitted, f.ops[brute].admitted);
              }
            }
          }
        }
    /* the demands reach both feasible and infeasible steps */
    assert_true(checked > 1000);
    printf("  %-26s %-24s %ld candidates, %ld in columns known infeasible, %ld columns' floors checked (%d lanes)\n",
           presets[p].preset, presets[p].set[0] ? presets[p].set[0] : "", checked, dead, f.floored, (int)lanes);
    floored += f.floored;
    assert_true(chose > 10);
    close_preset(&f);
  }
  assert_true(floored > 100); /* the parallel hybrids' and the power split's columns */
}

static void search_equals_full_evaluation(void **state) {
  (void)state;
  search_equals_full_evaluation_in(hev__hybrid_lanes_available());
}

static void search_equals_full_evaluation_in_4_lanes(void **state) {
  (void)state;
  if (!hev__hybrid_lanes_supported(4) || hev__hybrid_lanes_available() == 4) skip(); /* none, or the test above */
  search_equals_full_evaluation_in(4);
}

static void search_equals_full_evaluation_in_8_lanes(void **state) {
  (void)state;
  if (!hev__hybrid_lanes_supported(8) || hev__hybrid_lanes_available() == 8) skip();
  search_equals_full_evaluation_in(8);
}

static void scalar_search_equals_full_evaluation(void **state) {
  (void)state;
  search_equals_full_evaluation_in(1);
}

/* A slipping launch clutch at a crawl (parallel-full-suv, first gear at
 * 0.1 km/h, 4.8 W at the wheels: wltc3b's step 12): the ICE runs at the
 * launch speed, and of its crank power the gearbox input needs only
 * P_need / slip_factor through the clutch. The crank machine (P0) takes
 * the rest before P2 does, so a level whose ICE power P0 can absorb charges
 * through P0, leaves P2 idle, and loses in the clutch only
 * (1 - slip_factor) P_need / slip_factor, not (1 - slip_factor) P_ICE
 * (P2 first: it would take the surplus as torque at the gearbox input's
 * few rpm, a few watts, and leave the rest to the clutch). A level below
 * the need (a deficit) keeps P2 first. Every level: the clutch passes
 * torque one way (loss >= 0), and the crank no more than the ICE gives. */
static void slipping_clutch_surplus_to_the_crank(void **state) {
  (void)state;
  fixture f;
  static const char *const none[3] = {NULL};
  open_preset(&f, "parallel-full-suv", none);
  struct hev_vehicle *v = f.car;
  const hev__powertrain *pt = &v->pt;
  hev__demand d;
  d.speed_mps = 0.1 / 3.6;
  d.power_W = 4.777;
  d.force_N = d.power_W / d.speed_mps;
  int32_t n = hev__hybrid_columns(pt, &d, 0.5, 1.0, 1.0, v->hstep, v->cols);
  int slipping = 0, surplus = 0, charged = 0;
  for (int32_t c = 0; c < n; c++) {
    const hev__column *col = &v->cols[c];
    if (col->kind != HEV__COL_PARALLEL || !col->slip) continue;
    slipping++;
    double sf = col->slip_factor, p_need = v->hstep->p_gb_in_W[col->gear - 1];
    assert_true(sf > 0.0 && sf < 0.05 && p_need > 0.0);
    hev__op op;
    for (int32_t l = 1; l < col->n_levels; l++) {
      hev__hybrid_eval(pt, v->hstep, col, l, &op);
      double p_ice = op.ice_power_W, crank = op.loss_clutch_W / (1.0 - sf);
      assert_true(op.clutch_slip && op.loss_clutch_W >= 0.0 && crank <= p_ice * (1.0 + 1e-12));
      if (!(p_ice * sf > p_need)) continue; /* a deficit: P2 first, as before */
      surplus++;
      assert_true(op.em_el_W[HEV_EM_P0] < 0.0); /* P0 charges */
      if (op.em_mech_W[HEV_EM_P2] > -1e-6) { /* P0 took all of the surplus */
        charged++;
        if (fabs(crank - p_need / sf) > 1e-9 * p_ice)
          fail_msg("level %d: P_ICE %.6g W, the clutch passes %.9g W of crank power, the demand needs %.9g W",
                   (int)l, p_ice, crank, p_need / sf);
      }
    }
  }
  printf("  %d slipping column(s), %d levels with a surplus, %d of them all to P0\n", slipping, surplus, charged);
  assert_true(slipping >= 1 && surplus >= 10 && charged >= 5);
  close_preset(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(search_equals_full_evaluation),
      cmocka_unit_test(search_equals_full_evaluation_in_4_lanes),
      cmocka_unit_test(search_equals_full_evaluation_in_8_lanes),
      cmocka_unit_test(scalar_search_equals_full_evaluation),
      cmocka_unit_test(slipping_clutch_surplus_to_the_crank),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
