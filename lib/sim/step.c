/* One step of the backward, quasi-static model (paper section 2.2):
 * wheel demand (eq. A5) -> candidates -> controller's choice -> state and
 * energy totals. Never allocates.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "control/ecms.h"
#include "control/memo.h"
#include "control/optimiser.h"
#include "sim/integrator.h"
#include "sim/vehicle.h"

#define RPM (3.14159265358979323846 / 30.0)

void hev__vehicle_reset(struct hev_vehicle *v, double time0_s) {
  uint32_t size = v->state.struct_size;
  memset(&v->state, 0, sizeof v->state);
  memset(&v->tot, 0, sizeof v->tot);
  v->last_choice.col = -1;
  v->state.struct_size = size;
  v->time0_s = time0_s;
  v->state.soc = v->pt.hybrid ? v->soc0 : 0.0;
  /* a charge-depleting run depletes until the SoC comes down to the CS level */
  v->cd_active = v->charge_depleting && v->soc0 > v->pt.ecms.soc_target;
  memset(&v->cd_tot, 0, sizeof v->cd_tot);
  /* key-on: the ICE off, cold (or as given), no minimum off time to serve */
  v->ice_state.on = 0;
  v->ice_state.time_in_state_s = INFINITY;
  v->ice_state.temperature_C = v->ice_t0_C;
  v->state.ice_temperature_C = v->ice_t0_C;
  /* the other nodes: as given, or soaked at the run's ambient */
  const hev__powertrain *pt = &v->pt;
  v->node_T_C[HEV__THERMAL_ICE] = v->ice_t0_C;
  for (int32_t i = 1; i < pt->thermal_net.p.n_nodes; i++)
    v->node_T_C[i] = isnan(pt->node_t0_C[i]) ? pt->thermal.ambient_C : pt->node_t0_C[i];
  v->state.battery_temperature_C = v->node_T_C[HEV__THERMAL_BATTERY];
  v->ice_state.speed_rpm = 0.0;
  v->ice_state.power_W = 0.0;
  v->state.time_s = time0_s;
  /* before the first step: a conventional ICE idles from key-on, a
   * hybrid's is off until the controller starts it */
  v->state.ice_on = !v->pt.hybrid;
  v->state.ice_speed_rpm = v->pt.hybrid ? 0.0 : v->pt.ice.idle_speed_radps / RPM;
  v->state.propulsion_mode = v->pt.hybrid ? HEV_PROPULSION_ELECTRIC : HEV_PROPULSION_PARALLEL;
  v->state.supervisor_state = v->pt.hybrid ? HEV_SUPERVISOR_HY : HEV_SUPERVISOR_ICE; /* nothing decided yet */
}

static int finite_op(const hev__op *op) {
  return isfinite(op->fuel_g_per_s) && isfinite(op->ice_power_W) && isfinite(op->ice_torque_Nm) &&
         isfinite(op->wheel_power_W) && isfinite(op->brake_power_W) && isfinite(op->loss_clutch_W) &&
         isfinite(op->loss_gearbox_W) && isfinite(op->loss_fd_W);
}

/* The energy totals of one step (both paths; aux_W is what the step's
 * auxiliaries take: the alternator's shaft power, or the LV and HV loads
 * on a hybrid's bus). */
static void account(struct hev_vehicle *v, const hev__op *op, const hev__demand *d, double dt, int deficit,
                    double aux_W) {
  hev__totals *t = &v->tot;
  double e_fuel = op->fuel_g_per_s * dt;
  t->steps++;
  t->time_s += dt;
  t->distance_m += d->speed_mps * dt;
  t->fuel_g += e_fuel;
  t->fuel_energy_J += e_fuel * v->pt.ice.lhv_J_per_g;
  if (d->power_W >= 0.0)
    t->wheel_pos_J += d->power_W * dt;
  else
    t->wheel_neg_J += d->power_W * dt;
  t->wheel_net_J += (op->wheel_power_W - op->brake_power_W) * dt;
  if (deficit) {
    t->deficit_steps++;
    t->deficit_J += (d->power_W - op->wheel_power_W) * dt;
  }
  t->ice_work_J += op->ice_power_W * dt;
  if (op->ice_power_W > 0.0) t->ice_pos_J += op->ice_power_W * dt;
  if (op->ice_on) {
    t->ice_on_s += dt;
    t->ice_work_on_J += op->ice_power_W * dt;
  }
  t->clutch_J += op->loss_clutch_W * dt;
  t->gearbox_J += op->loss_gearbox_W * dt;
  t->fd_J += op->loss_fd_W * dt;
  t->brake_J += op->brake_power_W * dt;
  t->aux_J += aux_W * dt;
}

/* The state after one step (both paths). */
static void update_state(struct hev_vehicle *v, const hev__op *op, const hev__demand *d, double dt,
                         double accel, double slope, int deficit, int32_t mode, double aux_W) {
  hev_state *s = &v->state;
  if (op->gear > 0 && s->gear > 0 && op->gear != s->gear) v->tot.gear_shifts++;
  s->step = v->tot.steps;
  s->mode = mode;
  s->propulsion_mode = op->mode;
  s->gear = op->gear;
  s->ice_on = op->ice_on;
  s->fuel_cut = op->fuel_cut;
  s->deficit = deficit;
  s->clutch_slip = op->clutch_slip;
  s->time_s = v->time0_s + v->tot.time_s;
  s->dt_s = dt;
  s->speed_mps = d->speed_mps;
  s->accel_mps2 = accel;
  s->slope_percent = slope;
  s->wheel_force_N = d->force_N;
  s->wheel_power_W = d->power_W;
  s->wheel_power_delivered_W = op->wheel_power_W - op->brake_power_W;
  s->brake_power_W = op->brake_power_W;
  s->ice_speed_rpm = op->ice_on ? op->ice_speed_radps / RPM : 0.0;
  s->ice_torque_Nm = op->ice_torque_Nm;
  s->ice_power_W = op->ice_power_W;
  s->fuel_rate_g_per_s = op->fuel_g_per_s;
  s->fuel_g = v->tot.fuel_g;
  s->co2_g = v->tot.fuel_g * v->fuel->co2_g_per_g;
  s->distance_m = v->tot.distance_m;
  s->aux_power_W = aux_W;
}

/* The hybrid's mode for the state (paper fig. 6's names), from what the
 * machines do: the bus's auxiliary loads, which the battery carries in every
 * mode, do not make an ICE-only step "electric assist". */
static int32_t hybrid_mode(const hev__op *op, const hev__demand *d) {
  double machines_W = 0.0; /* electrical power the machines draw, eq. 1 */
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) machines_W += op->em_el_W[p];
  if (d->speed_mps <= 0.0 && !op->ice_on) return HEV_MODE_STANDSTILL;
  if (d->power_W < 0.0) return machines_W < 0.0 ? HEV_MODE_RB : HEV_MODE_BRAKE;
  if (!op->ice_on) return HEV_MODE_EP;
  if (machines_W < -1.0) return HEV_MODE_CH;
  if (machines_W > 1.0) return HEV_MODE_EA;
  return HEV_MODE_ICE;
}

/* The heat the step's losses give the thermal network (docs/model/thermal.md). */
static void step_heat(const hev__powertrain *pt, const hev__op *op, hev__thermal_heat *h) {
  double fuel_W = op->fuel_g_per_s * pt->ice.lhv_J_per_g, brake_W = op->ice_on ? op->ice_power_W : 0.0;
  h->ice_loss_W = fuel_W - brake_W;
  /* chemical minus terminal power: R0 I^2 in both directions */
  h->battery_loss_W = pt->hybrid ? op->battery_chem_W - op->battery_power_W : 0.0;
  h->machines_W = pt->hybrid ? op->loss_em_W + op->loss_dcdc_W : 0.0;
}

/* The SoC (eq. 8; the vehicle's soc if it has no battery) and the thermal
 * network's temperatures T (in: the step's start, out: its end) after a
 * step with op held, by the run's integrator (docs/model/integration.md).
 * Changes nothing in the vehicle. */
static int advance_states(struct hev_vehicle *v, const hev__op *op, double soc, double dt, double *soc_next,
                          double *T) {
  const hev__powertrain *pt = &v->pt;
  const hev__thermal_net *net = &pt->thermal_net;
  double ambient = pt->thermal.ambient_C, q[HEV__THERMAL_MAX_NODES];
  hev__thermal_heat heat;
  step_heat(pt, op, &heat);
  if (v->integrator == HEV_INTEGRATOR_CVODE) {
    hev__held h = {op->battery_power_W, heat.ice_loss_W, heat.machines_W};
    double s = soc;
    int st = hev__cvode_step(v->cvode, &h, dt, &s, T, &v->err);
    if (st) return st;
    *soc_next = s;
    return HEV_OK;
  }
  if (v->substeps <= 1) { /* eq. 8 with the step's current, one Euler step of the network */
    *soc_next = pt->hybrid ? hev__battery_soc_after(&pt->battery, soc, op->battery_current_A, dt) : soc;
    hev__thermal_node_heat(net, &heat, q);
    hev__thermal_step(net, T, q, ambient, dt);
    return HEV_OK;
  }
  /* sub-steps with the terminal power held: the current follows OCV(SoC)
   * and R0(SoC, T), the battery's heat its current */
  double h = dt / v->substeps, s = soc;
  for (int32_t k = 0; k < v->substeps; k++) {
    if (pt->hybrid) {
      hev__battery_point bp;
      hev__battery_op b;
      double f = hev__thermal_arrhenius(pt->battery_ea_J_per_mol, pt->battery_tref_C, T[HEV__THERMAL_BATTERY]);
      hev__battery_point_at_factor(&pt->battery, s, f, &bp);
      hev__battery_solve_point(&pt->battery, &bp, op->battery_power_W, &b);
      s = hev__battery_soc_after(&pt->battery, s, b.current_A, h);
      heat.battery_loss_W = b.loss_W;
    }
    hev__thermal_node_heat(net, &heat, q);
    hev__thermal_step(net, T, q, ambient, h);
  }
  *soc_next = s;
  return HEV_OK;
}

/* The bytes of the thermal network's node temperatures (its nodes only:
 * the array has room for the most a network may have). */
static size_t node_bytes(const struct hev_vehicle *v) {
  return (size_t)v->pt.thermal_net.p.n_nodes * sizeof v->node_T_C[0];
}

/* The columns of candidates for demand d and the optimiser's choice among
 * them, admitted or not by the supervisor and the ICE manager; 0 if none
 * is feasible. */
static int choose(struct hev_vehicle *v, const hev__demand *d, const hev__sup_decision *sd,
                  const hev__ice_decision *id, double soc, double dt, double s, hev__op *out, int32_t *evaluated,
                  int32_t *n_feasible) {
  const hev__powertrain *pt = &v->pt;
  hev__search_stats stats = {0, 0, 0};
  double cold = hev__ice_cold_fuel_factor(&pt->thermal, v->ice_state.temperature_C); /* the step's start */
  double s_per_lhv = s / pt->ice.lhv_J_per_g;
  int found = -1;
  /* a fallback's columns are not the step's records */
  int memo = v->memo_on && !v->hstep->braking_ice_power && !v->hstep->idle_fit;
  if (memo && hev__memo_seen(v->memo, v->memo_step, d)) {
    /* A step an earlier run of a charge-sustaining search costed: the
     * columns in outline, their records replayed, and only the chosen
     * column laid out in full for its evaluation (the same bits as the
     * full layout: control/memo.h). */
    int32_t n = hev__hybrid_columns_at(pt, d, soc, dt, cold, v->hstep, v->cols, HEV__LAYOUT_OUTLINE);
    hev__memo_step *ms = hev__memo_step_at(v->memo, v->memo_step, d, v->hstep->dcdc_hv_W, n);
    hev__choice ch;
    if (ms)
      found = hev__optimise_choose(pt, v->hstep, v->cols, n, sd, id, s_per_lhv, &v->cand, v->memo, ms, 1,
                                   v->memo_bounded, NULL, &ch, &stats);
    if (found >= 0) v->memo->outlined++;
    if (found == 1) {
      /* the chosen candidate: replayed if an earlier run chose it too, else
       * its column laid out in full, evaluated and kept */
      const hev__op_record *rec = hev__memo_chosen(ms, ch.col, ch.level);
      if (rec) {
        hev__hybrid_eval_replay(pt, v->hstep, &v->cols[ch.col], rec, out);
        v->memo->chosen_replayed++;
      } else {
        hev__hybrid_columns_at(pt, d, soc, dt, cold, v->hstep, v->cols, ch.col);
        hev__hybrid_eval_kept(pt, v->hstep, &v->cols[ch.col], ch.level, out,
                              hev__memo_choose(v->memo, ms, ch.col, ch.level));
      }
      out->admitted = ch.admitted;
    }
  }
  if (found < 0) { /* the columns costed in full; in a search, those not recorded yet are recorded */
    stats.candidates = stats.feasible = stats.replayed = 0;
    /* in outline: the search makes full the columns it costs (a column its
     * bound leaves out is not laid out in full) */
    int32_t n = hev__hybrid_columns_at(pt, d, soc, dt, cold, v->hstep, v->cols, HEV__LAYOUT_OUTLINE);
    hev__memo_step *ms = memo ? hev__memo_step_at(v->memo, v->memo_step, d, v->hstep->dcdc_hv_W, n) : NULL;
    hev__choice ch;
    found = hev__optimise_choose(pt, v->hstep, v->cols, n, sd, id, s_per_lhv, &v->cand, v->memo, ms, 0,
                                 v->memo_bounded, &v->last_choice, &ch, &stats);
    if (found == 1) v->last_choice = ch; /* the next step's first guess */
    if (found == 1) { /* as hev__optimise_columns, the chosen candidate kept for the next runs */
      hev__hybrid_deepen(pt, v->hstep, &v->cols[ch.col]); /* a replayed column is still an outline */
      hev__hybrid_eval_kept(pt, v->hstep, &v->cols[ch.col], ch.level, out,
                            ms ? hev__memo_choose(v->memo, ms, ch.col, ch.level) : NULL);
      out->admitted = ch.admitted;
    }
  }
  *evaluated += stats.candidates;
  *n_feasible = stats.feasible;
  return found;
}

/* Why a moving step can have no operating point at all, whatever the
 * battery: the shafts geared to the wheels turn beyond their limits (the
 * gearbox input even in its highest gear, the machines past it). Into buf
 * as "; ..." naming the keys, or "" when none does. */
static void speed_note(const hev__powertrain *pt, const hev__demand *d, char *buf, size_t size) {
  buf[0] = '\0';
  if (!(d->speed_mps > 0.0)) return;
  const double rpm = 1.0 / RPM;
  double w_wheel = d->speed_mps / pt->wheel_radius_m, w_fd = w_wheel * pt->fd.ratio;
  size_t k = 0;
  /* the gearbox input: the ICE's in a parallel mode, P2's always */
  int geared = hev__layout_has_mode(&pt->layout, HEV__PM_PARALLEL) && pt->gb.n_gears > 0;
  double w_in = pt->gb.n_gears > 0 ? w_fd * pt->gb.ratio[pt->gb.n_gears - 1] : 0.0;
  if (geared && w_in > pt->ice.max_speed_radps && k < size)
    k += (size_t)snprintf(buf + k, size - k, "; the gearbox input turns at %.0f rpm even in its highest gear, above "
                          "ice.max_speed_rpm (%.0f)", w_in * rpm, pt->ice.max_speed_radps * rpm);
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) {
    if (!pt->has_em[p]) continue;
    double w = p == HEV_EM_P2                              ? w_in
               : p == HEV_EM_P3F || p == HEV_EM_P3R       ? w_fd
               : p == HEV_EM_P4F || p == HEV_EM_P4R       ? w_wheel
                                                          : -1.0; /* not geared to the wheels */
    double wm = w * pt->em[p].reduction;
    if (w > 0.0 && wm > pt->em[p].max_speed_radps && k < size)
      k += (size_t)snprintf(buf + k, size - k, "; %s turns at %.0f rpm, above %s.max_speed_rpm (%.0f)",
                            hev__em_key_prefix[p], wm * rpm, hev__em_key_prefix[p], pt->em[p].max_speed_radps * rpm);
  }
  if (k > 0 && k < size)
    snprintf(buf + k, size - k, " (wheel.radius_m, final_drive.ratio, gearbox.ratios and the machines' reduction "
             "set these speeds)");
}

/* A share f of demand d (its force and power scale with f). */
static hev__demand share_of(const hev__demand *d, double f) {
  hev__demand x = *d;
  x.force_N *= f;
  x.power_W *= f;
  return x;
}

/* The largest share f of demand d (to 1/4096) for which a candidate is
 * feasible, its choice into v->hop; found: whether f = 0 (nothing of the
 * demand) already has one. Without it, the largest of 1/2, 1/4, ...
 * 1/4096 that has one (feasibility is not monotone in the share); then
 * bisection between it and twice it. Returns 0 if no share has one. */
static int largest_share(struct hev_vehicle *v, const hev__demand *d, const hev__sup_decision *sd,
                         const hev__ice_decision *id, double soc, double dt, double s, int found,
                         int32_t *evaluated, int32_t *n_feasible) {
  double lo = 0.0, hi = 1.0;
  int32_t nf_try = 0;
  for (int i = 1; !found && i <= 12; i++) {
    hev__demand part = share_of(d, ldexp(1.0, -i));
    found = choose(v, &part, sd, id, soc, dt, s, &v->hop, evaluated, n_feasible);
    if (found) lo = ldexp(1.0, -i), hi = 2.0 * lo;
  }
  while (found && hi - lo > 1.0 / 4096.0) { /* bisection to 1/4096 of the demand */
    double f = 0.5 * (lo + hi);
    hev__demand part = share_of(d, f);
    if (choose(v, &part, sd, id, soc, dt, s, &v->hop_try, evaluated, &nf_try)) {
      lo = f;
      v->hop = v->hop_try;
      *n_feasible = nf_try;
    } else {
      hi = f;
    }
  }
  return found;
}

/* One hybrid step: every candidate of every allowed mode, the ECMS choice
 * (eqs. 9-12), the battery's SoC (eq. 8) and the energy totals. */
static int hybrid_step(struct hev_vehicle *v, const hev__demand *d, double dt, double accel, double slope) {
  hev__powertrain *pt = &v->pt;
  double soc = v->state.soc;
  /* R0 at the battery's temperature of the step's start (docs/model/thermal.md) */
  pt->battery.r0_temp_factor =
      hev__thermal_arrhenius(pt->battery_ea_J_per_mol, pt->battery_tref_C, v->node_T_C[HEV__THERMAL_BATTERY]);
  hev__ecms e = pt->ecms;
  e.s_const = v->s_const; /* the run's s_const (a charge-sustaining search varies it) */
  double s = hev__ecms_s(&e, soc); /* eqs. 11-12, clamped to [s_min, s_max] */
  /* The supervisor (fig. 6) and the ICE manager (fig. 7) shrink the set the
   * optimiser sees; if nothing they admit is feasible, the rest is used. */
  hev__sup_decision sd;
  hev__ice_decision id;
  hev__supervise(&pt->supervisor, d->power_W, soc, &sd);
  hev__ice_manager_params im = pt->ice_manager;
  if (v->cd_active) { /* depleting: the ICE starts only when power or speed needs it, and not to warm up */
    im.warm_up_only_when_on = 1;
    im.start_only_when_forced = 1;
  }
  hev__ice_manage(&im, &sd, &v->ice_state, d->speed_mps, dt, &id);
  int32_t evaluated = 0, n_feasible = 0; /* n_feasible: of the search that chose */
  int found = choose(v, d, &sd, &id, soc, dt, s, &v->hop, &evaluated, &n_feasible);
  if (found && !v->hop.admitted && id.power_min_W > -INFINITY) {
    /* the powertrain cannot take the warm-up demand (a full battery, a
     * parallel hybrid at standstill): warm up at the power it can take */
    id.power_min_W = -INFINITY;
    found = choose(v, d, &sd, &id, soc, dt, s, &v->hop, &evaluated, &n_feasible);
  }
  if (!found && d->power_W < 0.0 && d->speed_mps > 0.0 && hev__layout_has_mode(&pt->layout, HEV__PM_PARALLEL)) {
    /* Braking, and nothing absorbs it: a battery that can neither give the
     * bus its loads nor take more (at soc_min, say). In gear the ICE may
     * then give power as in traction while the brakes take the rest. */
    v->hstep->braking_ice_power = 1;
    found = choose(v, d, &sd, &id, soc, dt, s, &v->hop, &evaluated, &n_feasible);
    v->hstep->braking_ice_power = 0;
  }
  int deficit = 0;
  if (!found && d->power_W > 0.0) {
    /* Nothing delivers the demand: the most the powertrain gives, reported
     * as a deficit. Coasting (nothing delivered) first; if that is
     * possible, bisection on the share of the demand keeps the largest
     * share found feasible (to 1/4096 of the demand). */
    hev__demand none = share_of(d, 0.0);
    found = choose(v, &none, &sd, &id, soc, dt, s, &v->hop, &evaluated, &n_feasible);
    deficit = 1;
    found = largest_share(v, d, &sd, &id, soc, dt, s, found, &evaluated, &n_feasible);
  }
  if (!found && d->power_W < 0.0 && d->speed_mps > 0.0) {
    /* Braking, and no candidate takes the whole of it: the regeneration
     * levels step over the battery's window (a heavy vehicle's braking
     * against a battery at its lowest SoC: the lowest level leaves the
     * bus's loads to a battery that cannot give them, the next one charges
     * beyond its limit). The friction brakes can take any part of a
     * braking demand: the powertrain takes the largest share it can (to
     * 1/4096), else none, and the brakes the rest. The vehicle follows the
     * cycle: no deficit. */
    found = largest_share(v, d, &sd, &id, soc, dt, s, 0, &evaluated, &n_feasible);
    if (!found) {
      hev__demand none = share_of(d, 0.0);
      found = choose(v, &none, &sd, &id, soc, dt, s, &v->hop, &evaluated, &n_feasible);
    }
    /* the brakes take the rest of the whole demand: wheel - brake = the demand */
    if (found) v->hop.brake_power_W = v->hop.wheel_power_W - d->power_W;
  }
  if (!found && d->speed_mps <= 0.0) {
    /* At rest, and nothing is feasible: a battery window that the idle
     * column's charging levels (quarters of what the machines on the ICE's
     * shaft can absorb) miss (a long standstill step, over which the SoC
     * window allows little power; a pack of high resistance). The top level
     * is then placed where the battery's power is mid-window, found by
     * bisection on the machines' mechanical power (the battery's power falls
     * as it rises: eq. 1, eq. 7), the other levels its fractions. */
    hev__hybrid_step *hs = v->hstep;
    double cold = hev__ice_cold_fuel_factor(&pt->thermal, v->ice_state.temperature_C);
    int32_t n = hev__hybrid_columns_at(pt, d, soc, dt, cold, hs, v->cols, HEV__LAYOUT_OUTLINE);
    double target = 0.5 * (hs->p_dis_max_W - hs->p_chg_max_W), bp = 0.0, cap = 0.0, lo = 0.0, hi = 0.0;
    if (hev__hybrid_idle_top(pt, hs, v->cols, n, 0.0, &bp, &cap) && cap > 0.0) {
      hi = cap;
      for (int i = 0; i < 64 && hi - lo > 1e-9 * cap; i++) {
        double p = 0.5 * (lo + hi);
        hev__hybrid_idle_top(pt, hs, v->cols, n, p, &bp, &cap);
        if (bp > target) lo = p; /* not enough: the battery still gives more than mid-window */
        else hi = p;
      }
      hs->idle_fit = 1;
      hs->idle_p_gen_W = 0.5 * (lo + hi);
      found = choose(v, d, &sd, &id, soc, dt, s, &v->hop, &evaluated, &n_feasible);
      hs->idle_fit = 0;
    }
  }
  if (!found) { /* the battery's window named: the candidates' levels may step over a narrow one */
    char note[HEV__ERR_LEN];
    speed_note(pt, d, note, sizeof note);
    return hev__fail(&v->err, HEV_ERR_SIMULATION,
                     "step %d: no operating point at %.4g km/h, %.4g kW at the wheels, SoC %.4f (battery, machine and "
                     "ICE limits exclude every candidate; the battery can give %.4g kW and take %.4g kW, the bus's "
                     "loads are %.4g kW%s)",
                     (int)v->tot.steps + 1, d->speed_mps * 3.6, d->power_W / 1000.0, soc, v->hstep->p_dis_max_W / 1000.0,
                     v->hstep->p_chg_max_W / 1000.0, (v->hstep->dcdc_hv_W + pt->eps.hv_aux_W) / 1000.0, note);
  }
  const hev__op *op = &v->hop;
  /* Every loss is >= 0: a negative one would be energy made from nothing,
   * which the audit cannot see (it books it as a loss). */
  const double tol = -1e-6;
  if (!(op->loss_clutch_W >= tol && op->loss_gearbox_W >= tol && op->loss_fd_W >= tol && op->loss_em_W >= tol &&
        op->loss_dcdc_W >= tol && op->brake_power_W >= tol)) /* NaN fails too */
    return hev__fail(&v->err, HEV_ERR_SIMULATION,
                     "step %d: internal error, a negative loss (clutch %g, gearbox %g, final drive %g, machines %g, "
                     "DC/DC %g, brakes %g W)",
                     (int)v->tot.steps + 1, op->loss_clutch_W, op->loss_gearbox_W, op->loss_fd_W, op->loss_em_W,
                     op->loss_dcdc_W, op->brake_power_W);
  double soc_next = 0.0, T[HEV__THERMAL_MAX_NODES];
  memcpy(T, v->node_T_C, node_bytes(v));
  int adv = advance_states(v, op, soc, dt, &soc_next, T);
  if (adv) return adv;
  double stored = hev__battery_energy_between(&pt->battery, soc, soc_next); /* > 0 charged */
  /* checked before anything is booked, so a failed step changes nothing */
  if (!(isfinite(soc_next) && isfinite(op->fuel_g_per_s) && isfinite(op->battery_power_W) && isfinite(stored)))
    return hev__fail(&v->err, HEV_ERR_SIMULATION, "step %d: the chosen operating point is not finite",
                     (int)v->tot.steps + 1);

  double aux_W = pt->eps.lv_load_W + pt->eps.hv_aux_W; /* supplied from the bus */
  hev__totals *t = &v->tot;
  if (!op->admitted) t->control_overrides++; /* counted and reported */
  account(v, op, d, dt, deficit, aux_W);
  t->em_J += op->loss_em_W * dt;
  t->dcdc_J += op->loss_dcdc_W * dt;
  t->storage_J += stored;
  t->battery_J += -op->battery_power_W * dt - stored; /* terminal energy out minus store change */
  int32_t mode = hybrid_mode(op, d);
  t->time_mode_s[mode] += dt;
  update_state(v, op, d, dt, accel, slope, deficit, mode, aux_W);
  hev_state *st = &v->state;
  st->soc = soc_next;
  st->battery_voltage_V = op->battery_voltage_V;
  st->battery_current_A = op->battery_current_A;
  st->battery_power_W = op->battery_power_W;
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) {
    st->em_speed_rpm[p] = op->em_speed_radps[p] / RPM;
    st->em_torque_Nm[p] = op->em_torque_Nm[p];
    st->em_power_mech_W[p] = op->em_mech_W[p];
    st->em_power_el_W[p] = op->em_el_W[p];
  }
  memcpy(v->node_T_C, T, node_bytes(v));
  v->ice_state.temperature_C = T[HEV__THERMAL_ICE];
  st->battery_temperature_C = T[HEV__THERMAL_BATTERY];
  /* counts the starts (off -> on) the ICE manager's state sees */
  hev__ice_state_advance(&v->ice_state, op->ice_on, dt, op->ice_on ? op->ice_speed_radps / RPM : 0.0, &t->ice_starts);
  v->ice_state.power_W = op->ice_on ? op->ice_power_W : 0.0; /* for the power rate limit */
  st->ice_temperature_C = v->ice_state.temperature_C;
  st->supervisor_state = sd.state;
  t->time_supervisor_s[sd.state] += dt;
  t->time_propulsion_s[op->mode] += dt;
  st->equivalence_factor = s;
  st->fc_eq_g_per_s = hev__ecms_equivalent_fuel(op->fuel_g_per_s, s, op->battery_chem_W, pt->ice.lhv_J_per_g);
  st->n_feasible = n_feasible;
  if (v->cd_active && soc_next <= pt->ecms.soc_target) { /* the CS level reached: the depleting part ends here */
    v->cd_active = 0;
    v->cd_tot = v->tot;
  }
  st->n_candidates = evaluated;
  t->candidates += evaluated;
  return HEV_OK;
}

int hev__vehicle_step(struct hev_vehicle *v, double dt, double speed, double accel, double slope) {
  hev__demand d;
  d.speed_mps = speed;
  d.force_N = hev__road_force(&v->pt.road, speed, accel, slope); /* eqs. A1-A4 */
  d.power_W = d.force_N * speed;                                 /* eq. A5 */
  if (v->pt.hybrid) return hybrid_step(v, &d, dt, accel, slope);
  int32_t n = hev__candidates(&v->pt, &d, v->ops);
  int32_t k = hev__optimise(v->ops, n, 0.0);
  int deficit = 0;
  hev__op *op;
  if (k >= 0) {
    op = &v->ops[k];
  } else {
    /* Nothing delivers the demand: run at the limit and report it (never clip silently). */
    op = &v->ops[HEV__MAX_OPS - 1];
    hev__limit_op(&v->pt, &d, op);
    deficit = 1;
  }
  if (!finite_op(op))
    return hev__fail(&v->err, HEV_ERR_SIMULATION, "step %d: the chosen operating point is not finite",
                     (int)v->tot.steps + 1);
  /* a cold ICE burns more for the same work (the same factor on every
   * candidate: the choice of gear does not change) */
  op->fuel_g_per_s *= hev__ice_cold_fuel_factor(&v->pt.thermal, v->ice_state.temperature_C);
  double soc_unused = 0.0, T[HEV__THERMAL_MAX_NODES];
  memcpy(T, v->node_T_C, node_bytes(v));
  int st = advance_states(v, op, 0.0, dt, &soc_unused, T);
  if (st) return st;
  int32_t mode = d.speed_mps <= 0.0 ? HEV_MODE_STANDSTILL : d.power_W < 0.0 ? HEV_MODE_BRAKE : HEV_MODE_ICE;
  account(v, op, &d, dt, deficit, v->pt.aux_power_W);
  v->tot.time_mode_s[mode] += dt;
  v->tot.time_supervisor_s[HEV_SUPERVISOR_ICE] += dt; /* no supervisor: the ICE alone */
  v->tot.time_propulsion_s[op->mode] += dt;
  update_state(v, op, &d, dt, accel, slope, deficit, mode, v->pt.aux_power_W);
  v->state.supervisor_state = HEV_SUPERVISOR_ICE;
  memcpy(v->node_T_C, T, node_bytes(v));
  v->ice_state.temperature_C = T[HEV__THERMAL_ICE];
  v->state.ice_temperature_C = T[HEV__THERMAL_ICE];
  v->state.battery_temperature_C = T[HEV__THERMAL_BATTERY];
  return HEV_OK;
}
