/* The test procedures (docs/procedures.md): which runs each drives and how
 * their results combine into the regulatory figures. The runs go through
 * hev_run; the formulas are in regulation.c.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "procedure/procedure.h"

#include <math.h>
#include <string.h>

#include "cycle/cycle.h"
#include "procedure/regulation.h"
#include "sim/run.h"
#include "sim/vehicle.h"

#define DEFAULT_RCB_EFFICIENCY 0.67
#define DEFAULT_RCB_SOC_STEP 0.05
#define DEFAULT_CS_TOLERANCE 0.0005
#define DEFAULT_MAX_CD_CYCLES 64
#define FIRST_CD_CYCLES 4
/* SAE J1711's tolerance on a charge-sustaining test's net energy change,
 * used as the US procedures' criterion (docs/procedures.md section 3.1). */
#define US_CRITERION_PERCENT 1.0

static const char *const k_names[] = {"wltp", "phev-wltp", "ftp75", "hwfet", "us06"};
static const char *const k_cycles[] = {"wltc3b", "wltc3b", "ftp75", "hwfet", "us06"};
/* a hybrid's FTP: the UDDS twice, four bags (40 CFR 600.115(c), SAE J1711) */
#define HYBRID_FTP_CYCLE "udds"
#define N_PROCEDURES ((int32_t)(sizeof k_names / sizeof k_names[0]))

const char *hev__procedure_name(int32_t p) { return p >= 0 && p < N_PROCEDURES ? k_names[p] : NULL; }

int32_t hev__procedure_find(const char *name) {
  for (int32_t p = 0; p < N_PROCEDURES; p++)
    if (strcmp(k_names[p], name) == 0) return p;
  return -1;
}

const char *hev__procedure_cycle(int32_t p, int hybrid) {
  if (p == HEV_PROCEDURE_FTP75 && hybrid) return HYBRID_FTP_CYCLE;
  return p >= 0 && p < N_PROCEDURES ? k_cycles[p] : NULL;
}

int32_t hev__procedure_drives(int32_t p, const struct hev_cycle *c) {
  return p == HEV_PROCEDURE_FTP75 && c->n_phases == 2 ? 2 : 1;
}

/* One run and its phases. */
typedef struct run_out {
  hev_summary s;
  hev_phase_result ph[HEV__CYCLE_MAX_PHASES];
  double co2_g_per_km; /* the procedure's figure of the run: FTP-75 weighted, else the whole run */
} run_out;

typedef struct ctx {
  hev_vehicle *v;
  const hev_cycle *cycle;
  int32_t procedure;
  int32_t drives; /* of the cycle per test: 2 for the 4-bag FTP */
  double eta, soc_step, cs_tol;
} ctx;

static hev_run_options base_options(const ctx *c, int32_t ice_start, double initial_soc) {
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.ice_start = ice_start;
  o.initial_soc = initial_soc;
  o.repeat = c->drives;
  return o;
}

static int run(const ctx *c, hev_run_options *o, run_out *r) {
  memset(r, 0, sizeof *r);
  r->s.struct_size = sizeof r->s;
  r->ph[0].struct_size = sizeof r->ph[0];
  o->phases = r->ph;
  o->phase_capacity = HEV__CYCLE_MAX_PHASES;
  int st = hev_run(c->v, c->cycle, o, &r->s, NULL, NULL);
  if (st) return st;
  r->co2_g_per_km = r->s.co2_g_per_km;
  if (c->procedure == HEV_PROCEDURE_FTP75) { /* three bags of FTP-75, or four of the UDDS driven twice */
    double m[4] = {0.0, 0.0, 0.0, 0.0}, d[4] = {0.0, 0.0, 0.0, 0.0}; /* an FTP-75 has 3 bags, a double UDDS 4 */
    for (int i = 0; i < 4 && i < r->s.n_phases; i++) m[i] = r->ph[i].co2_g, d[i] = r->ph[i].distance_km;
    r->co2_g_per_km = r->s.n_phases == 4 ? hev__ftp_4bag_weighted(m, d) : hev__ftp75_weighted(m, d);
  }
  return HEV_OK;
}

static int ice_start_of(int32_t procedure) {
  return procedure == HEV_PROCEDURE_HWFET || procedure == HEV_PROCEDURE_US06 ? HEV_ICE_START_HOT : HEV_ICE_START_COLD;
}

static void copy_phases(const hev_phase_result *ph, int64_t n, const hev_procedure_options *o) {
  if (!o->phases) return;
  uint32_t stride = o->phases[0].struct_size;
  for (int64_t i = 0; i < n && i < o->phase_capacity; i++) {
    hev_phase_result *out = (hev_phase_result *)((char *)o->phases + (size_t)i * stride);
    memcpy(out, &ph[i], stride < sizeof ph[i] ? stride : sizeof ph[i]);
    out->struct_size = stride;
  }
}

/* The RCB regression: runs at the test's initial SoC +- 1 and 2 steps (those
 * inside the battery's window), with the test itself. */
static int regression(const ctx *c, const run_out *test, hev_procedure_result *res) {
  const hev__battery *b = &c->v->pt.battery;
  double e[5], m[5];
  int32_t n = 0;
  for (int k = -2; k <= 2; k++) {
    double soc = test->s.soc_start + k * c->soc_step;
    if (k == 0) {
      e[n] = test->s.delta_e_reess_Wh, m[n++] = test->co2_g_per_km;
      continue;
    }
    if (soc < b->soc_min || soc > b->soc_max) continue; /* not a test the battery allows */
    hev_run_options o = base_options(c, test->s.ice_start, soc);
    run_out r;
    int st = run(c, &o, &r);
    if (st) return st;
    res->rcb_runs++;
    e[n] = r.s.delta_e_reess_Wh, m[n++] = r.co2_g_per_km;
  }
  res->rcb_runs++; /* the test */
  double k;
  res->rcb_regression_status = hev__rcb_regression(e, m, n, &k);
  res->rcb_k_co2_g_per_km_per_Wh = k;
  res->co2_rcb_regression_g_per_km = res->rcb_regression_status == HEV_RCB_REGRESSION_OK
                                         ? test->co2_g_per_km - k * test->s.delta_e_reess_Wh
                                         : test->co2_g_per_km;
  return HEV_OK;
}

/* No s_const balances the battery (a jump of delta SoC(s) across the
 * tolerance): the balanced figure interpolated linearly to delta SoC = 0
 * between the search's runs closest to balance from each side, as SAE
 * J1711 corrects to zero net energy change by a line through tests. */
static int interpolate_balance(const ctx *c, int32_t start, double initial_soc, const hev_summary *bal,
                               hev_procedure_result *res) {
  double g_lo = bal->cs_delta_soc_lo, g_hi = bal->cs_delta_soc_hi;
  if (!(g_lo < 0.0 && g_hi > 0.0)) return HEV_OK; /* no bracket: the closest run stands */
  run_out lo, hi;
  hev_run_options o = base_options(c, start, initial_soc);
  o.s_const = bal->cs_s_lo;
  int st = run(c, &o, &lo);
  if (st) return st;
  o = base_options(c, start, initial_soc);
  o.s_const = bal->cs_s_hi;
  if ((st = run(c, &o, &hi))) return st;
  double w = -lo.s.delta_soc / (hi.s.delta_soc - lo.s.delta_soc); /* the runs reproduce the search's */
  if (!(w >= 0.0 && w <= 1.0)) return HEV_OK;
  res->co2_balanced_g_per_km = lo.co2_g_per_km + w * (hi.co2_g_per_km - lo.co2_g_per_km);
  res->balanced_interpolated = 1;
  return HEV_OK;
}

/* The charge-sustaining test from initial_soc (< 0: the vehicle's): the
 * uncorrected run, the criterion, the three corrections and the headline
 * figure. The phases of the run behind the headline go to o. */
static int charge_sustaining(const ctx *c, double initial_soc, const hev_procedure_options *po,
                             hev_procedure_result *res, double *headline) {
  hev_vehicle *v = c->v;
  int32_t start = ice_start_of(c->procedure);
  hev_run_options o = base_options(c, start, initial_soc);
  run_out test;
  int st = run(c, &o, &test);
  if (st) return st;
  int32_t n_ph = test.s.n_phases;
  res->distance_km = test.s.distance_km;
  res->cs_co2_g_per_km = test.co2_g_per_km;
  res->cs_delta_e_reess_Wh = test.s.delta_e_reess_Wh;
  res->cs_fuel_energy_MJ = test.s.fuel_energy_J * 1e-6;
  /* The criterion c = |dE_REESS| / E_fuel (GTR 15 Annex 8 App. 2; SAE J1711's
   * net energy change over fuel energy) has no value for a test that moved
   * the battery without fuel: it was no charge-sustaining test. */
  if (!(test.s.fuel_energy_J > 0.0) && test.s.delta_e_reess_Wh != 0.0)
    return hev__fail(&v->err, HEV_ERR_INCONSISTENT,
                     "the charge-sustaining test burnt no fuel while the battery changed by %+.1f Wh: the RCB "
                     "criterion 100 x 0.0036 |dE_REESS| / E_fuel (GTR 15 Annex 8 Appendix 2) has no value; it started "
                     "at SoC %.3g: start it at the charge-sustaining level (ecms.soc_target %.3g)",
                     test.s.delta_e_reess_Wh, test.s.soc_start, v->pt.ecms.soc_target);
  res->rcb_criterion_percent = hev__rcb_criterion_percent(test.s.delta_e_reess_Wh, test.s.fuel_energy_J);
  int us = c->procedure >= HEV_PROCEDURE_FTP75;
  res->rcb_threshold_percent = us ? US_CRITERION_PERCENT : hev__rcb_threshold_percent(c->cycle->n_phases);
  res->rcb_applies = test.s.delta_e_reess_Wh < 0.0 && res->rcb_criterion_percent > res->rcb_threshold_percent;
  res->co2_rcb_willans_g_per_km =
      test.co2_g_per_km - hev__rcb_willans_delta(test.s.delta_e_reess_Wh, test.s.distance_km, v->willans_g_per_MJ, c->eta);
  res->rcb_regression_status = HEV_RCB_REGRESSION_NOT_RUN;
  res->co2_rcb_regression_g_per_km = test.co2_g_per_km;
  res->co2_balanced_g_per_km = test.co2_g_per_km;
  res->balanced_s_const = test.s.s_const;
  res->cs_hot_co2_g_per_km = test.co2_g_per_km;
  if (start != HEV_ICE_START_HOT) { /* the same test from a warm ICE: what the cold start costs */
    hev_run_options oh = base_options(c, HEV_ICE_START_HOT, initial_soc);
    run_out hot;
    if ((st = run(c, &oh, &hot))) return st;
    res->cs_hot_co2_g_per_km = hot.co2_g_per_km;
  }
  if (!v->pt.hybrid) { /* nothing to correct */
    *headline = test.co2_g_per_km;
    copy_phases(test.ph, n_ph, po);
    res->n_phases = n_ph;
    return HEV_OK;
  }
  if ((st = regression(c, &test, res))) return st;
  hev_run_options ob = base_options(c, start, initial_soc);
  ob.charge_sustaining = 1;
  ob.cs_tolerance = c->cs_tol;
  run_out bal;
  if ((st = run(c, &ob, &bal))) return st;
  res->co2_balanced_g_per_km = bal.co2_g_per_km;
  res->balanced_delta_soc = bal.s.delta_soc;
  res->balanced_s_const = bal.s.s_const;
  res->cs_status = bal.s.cs_status;
  res->cs_runs = bal.s.cs_runs;
  if (bal.s.cs_status == HEV_CS_JUMP && (st = interpolate_balance(c, start, initial_soc, &bal.s, res))) return st;
  if (us) { /* the EPA tests a hybrid charge-balanced (SAE J1711) */
    *headline = res->co2_balanced_g_per_km;
    copy_phases(bal.ph, bal.s.n_phases, po);
    res->n_phases = bal.s.n_phases;
  } else { /* WLTP: corrected only if the criterion says so, by the regression where it can be made */
    *headline = !res->rcb_applies ? test.co2_g_per_km
                : res->rcb_regression_status == HEV_RCB_REGRESSION_OK ? res->co2_rcb_regression_g_per_km
                                                                       : res->co2_rcb_willans_g_per_km;
    copy_phases(test.ph, n_ph, po);
    res->n_phases = n_ph;
  }
  return HEV_OK;
}

/* The charge-depleting test: the cycle back to back from a full battery
 * until a cycle's relative electric energy change falls below the break-off
 * criterion, then the charge-sustaining test from the CS level; the
 * depleting phases weighted by their fractional utility factors. */
static int plug_in(const ctx *c, const hev_procedure_options *po, int32_t max_cycles, hev_procedure_result *res) {
  hev_vehicle *v = c->v;
  int32_t ppd = c->cycle->n_phases > 0 ? c->cycle->n_phases : 1;
  hev_phase_result *ph = hev__calloc(&v->alloc, (size_t)max_cycles * (size_t)ppd, sizeof *ph);
  double *uf = hev__calloc(&v->alloc, (size_t)max_cycles * (size_t)ppd * 3, sizeof *uf);
  if (!ph || !uf) {
    hev__free(&v->alloc, ph);
    hev__free(&v->alloc, uf);
    return hev__fail(&v->err, HEV_ERR_NOMEM, "phev-wltp: out of memory for %d cycles of phases", (int)max_cycles);
  }
  double *d = uf + (size_t)max_cycles * ppd, *x = d + (size_t)max_cycles * ppd;
  hev_summary s = {0};
  s.struct_size = sizeof s;
  int st = HEV_OK;
  int32_t n_cycles = max_cycles < FIRST_CD_CYCLES ? max_cycles : FIRST_CD_CYCLES, confirmation = 0;
  for (;;) { /* doubling the cycles driven until one breaks off: at most twice the cycles needed */
    hev_run_options o = base_options(c, HEV_ICE_START_COLD, -1.0);
    o.charge_depleting = 1;
    o.repeat = n_cycles;
    ph[0].struct_size = sizeof ph[0];
    o.phases = ph;
    o.phase_capacity = (int64_t)max_cycles * ppd;
    if ((st = hev_run(v, c->cycle, &o, &s, NULL, NULL))) goto done;
    for (int32_t k = 0; k < n_cycles && !confirmation; k++) {
      double e = 0.0, demand = 0.0;
      for (int32_t p = 0; p < ppd; p++) e += ph[k * ppd + p].delta_e_reess_Wh, demand += ph[k * ppd + p].wheel_energy_pos_kWh;
      if (hev__relative_energy_change_percent(e, 1000.0 * demand) < HEV__BREAK_OFF_PERCENT) confirmation = k + 1;
    }
    if (confirmation || n_cycles >= max_cycles) break;
    n_cycles = 2 * n_cycles < max_cycles ? 2 * n_cycles : max_cycles;
  }
  if (!confirmation && s.distance_km < HEV__UF_DN_KM) {
    /* the undriven rest of the depletion would be weighted as charge-
     * sustaining: a biased figure (GTR 15 Annex 8 para. 3.2.4.5.1); beyond
     * d_n the utility factor no longer grows and the rest weighs nothing */
    st = hev__fail(&v->err, HEV_ERR_INCONSISTENT,
                   "phev-wltp: no cycle of the charge-depleting test reached the break-off criterion (relative "
                   "energy change below %g %%) within max_cd_cycles = %d (%.1f km, less than the %g km over which "
                   "the utility factor grows): raise max_cd_cycles",
                   HEV__BREAK_OFF_PERCENT, (int)max_cycles, s.distance_km, HEV__UF_DN_KM);
    goto done;
  }
  res->cd_break_off_reached = confirmation > 0;
  res->cd_cycles = confirmation ? confirmation : n_cycles;
  res->cd_transition_cycle = confirmation ? confirmation - 1 : n_cycles;
  res->cd_electric_range_km = s.cd_range_km;
  int32_t k = res->cd_transition_cycle * ppd; /* the phases weighted as charge-depleting */
  double co2_cd = 0.0, ec_cd = 0.0;
  for (int32_t j = 0; j < k; j++) d[j] = ph[j].distance_km, res->cd_range_km += d[j];
  res->uf_sum = hev__uf_fractional(d, k, uf);
  for (int32_t j = 0; j < k; j++) {
    double ec = ph[j].distance_km > 0.0 ? -ph[j].delta_e_reess_Wh / ph[j].distance_km : 0.0;
    co2_cd += uf[j] * ph[j].co2_g_per_km;
    ec_cd += uf[j] * ec;
    x[j] = ph[j].co2_g_per_km;
  }
  res->co2_cd_g_per_km = res->uf_sum > 0.0 ? co2_cd / res->uf_sum : 0.0;
  res->ec_cd_Wh_per_km = res->uf_sum > 0.0 ? ec_cd / res->uf_sum : 0.0;
  res->ec_weighted_Wh_per_km = ec_cd;
  copy_phases(ph, (int64_t)res->cd_cycles * ppd, po);
  int32_t n_cd_phases = res->cd_cycles * ppd;
  /* the charge-sustaining test from the CS level; its phases are not the ones reported */
  hev_procedure_options no_phases = *po;
  no_phases.phases = NULL;
  double co2_cs;
  if ((st = charge_sustaining(c, v->pt.ecms.soc_target, &no_phases, res, &co2_cs))) goto done;
  res->n_phases = n_cd_phases;
  res->co2_cs_g_per_km = co2_cs;
  res->co2_weighted_g_per_km = hev__uf_weighted(uf, x, k, co2_cs);
  /* l/100 km is linear in CO2 at the fuel's density: weighting either gives the same */
  res->fuel_weighted_l_per_100km = hev__fuel_l_per_100km(v->fuel, res->co2_weighted_g_per_km, v->fuel_density_kg_per_l);
done:
  hev__free(&v->alloc, ph);
  hev__free(&v->alloc, uf);
  return st;
}

static int procedure_run(hev_vehicle *v, const hev_cycle *cycle, const hev_procedure_options *o,
                         hev_procedure_result *res);

int hev__procedure_run(hev_vehicle *v, const hev_cycle *cycle, const hev_procedure_options *o,
                       hev_procedure_result *res) {
  /* Every run of the procedure drives the same cycle with the same vehicle:
   * the memo serves them all (the same results, docs/procedures.md). */
  hev__run_memo_hold(v, cycle);
  int st = procedure_run(v, cycle, o, res);
  hev__run_memo_release(v);
  return st;
}

static int procedure_run(hev_vehicle *v, const hev_cycle *cycle, const hev_procedure_options *o,
                         hev_procedure_result *res) {
  ctx c = {v, cycle, o->procedure, hev__procedure_drives(o->procedure, cycle),
           o->rcb_efficiency > 0.0 ? o->rcb_efficiency : DEFAULT_RCB_EFFICIENCY,
           o->rcb_soc_step > 0.0 ? o->rcb_soc_step : DEFAULT_RCB_SOC_STEP,
           o->cs_tolerance > 0.0 ? o->cs_tolerance : DEFAULT_CS_TOLERANCE};
  int st;
  double headline = 0.0;
  if (o->procedure == HEV_PROCEDURE_PHEV_WLTP) {
    if ((st = plug_in(&c, o, o->max_cd_cycles > 0 ? o->max_cd_cycles : DEFAULT_MAX_CD_CYCLES, res))) return st;
    headline = res->co2_weighted_g_per_km;
  } else if ((st = charge_sustaining(&c, -1.0, o, res, &headline))) {
    return st;
  }
  res->co2_g_per_km = headline;
  res->fuel_l_per_100km = hev__fuel_l_per_100km(v->fuel, headline, v->fuel_density_kg_per_l);
  res->co2_g_per_mi = hev__g_per_mile(headline);
  res->fuel_mpg = hev__mpg(res->fuel_l_per_100km);
  return HEV_OK;
}
