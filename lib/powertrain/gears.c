/* Which gears a moving step's candidates use (docs/model/driveline.md,
 * "Gear selection"). With gearbox.selection = candidates every gear is a
 * candidate and the optimiser chooses; with rule the gear is picked from
 * the demand before the optimiser, as the paper's section 2.4.2 has it for
 * parallel hybrids ("the optimal gear is identified, and a fixed ICE speed
 * is found. The only degree of freedom for optimisation is selecting the
 * ICE load point"), so a step lays out one gear's columns instead of
 * every gear's.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "powertrain/powertrain.h"

/* Whether the machines that turn with the gearbox input in gear (P2 at
 * its speed, P0 and P1 on the crank at the ICE's) are within their speed
 * limits: a gear that spins one beyond it has no candidate at all. */
static int machines_turn(const hev__powertrain *pt, double w_in, double w_ice) {
  static const int32_t pos[] = {HEV_EM_P2, HEV_EM_P1, HEV_EM_P0};
  for (int k = 0; k < 3; k++) {
    const hev__em *em = &pt->em[pos[k]];
    double w = (pos[k] == HEV_EM_P2 ? w_in : w_ice) * em->reduction;
    if (pt->has_em[pos[k]] && !hev__em_turns(em, w)) return 0; /* zero torque: its speed limit only */
  }
  return 1;
}

/* The rule: among the admissible gears (the ICE's speed at most
 * ice.max_speed_rpm and, from second gear on, at least the shift speed; the
 * machines on the gearbox input and the crank within their speed limits),
 * the highest in which the ICE alone delivers the demand within the torque
 * reserve; else the highest in which it does at full load; else the one in
 * which it delivers the most power (hev__limit_op's). Braking: the highest
 * admissible gear that turns the ICE fast enough for fuel cut-off, else the
 * highest admissible. No admissible gear (faster than top gear allows the
 * ICE): top gear, for the machines behind the clutch. At rest (a series
 * drive's traction part there): first gear. */
static int32_t rule_gear(const hev__powertrain *pt, double w_fd, double p_gb_in_W) {
  const hev__ice *ice = &pt->ice;
  int braking = !(p_gb_in_W > 0.0); /* and a NaN: asks for no torque */
  double most = -INFINITY;
  int32_t in_full_load = -1, strongest = -1, admissible = -1;
  /* from the top: the first gear within the reserve is the rule's (mostly
   * the highest admissible one, one look-up of the full-load curve) */
  for (int32_t g = pt->gb.n_gears - 1; g >= 0; g--) {
    double w_in = w_fd * pt->gb.ratio[g];
    if (!hev__gear_in_window(pt, g, w_in)) continue;
    double w_ice = hev__gear_ice_speed(pt, g, w_in);
    if (!machines_turn(pt, w_in, w_ice)) continue;
    if (braking) {
      if (w_in >= pt->cutoff_radps) return g;
      if (admissible < 0) admissible = g;
      continue;
    }
    double t_ice = p_gb_in_W / w_in + pt->aux_power_W / w_ice, t_max = hev__ice_max_torque(ice, w_ice);
    if (t_ice <= (1.0 - pt->torque_reserve) * t_max) return g;
    if (t_ice <= t_max && in_full_load < 0) in_full_load = g;
    double t_clutch = t_max - pt->aux_power_W / w_ice, p_clutch = (t_clutch > 0.0 ? t_clutch : 0.0) * w_in;
    if (p_clutch >= most) { /* a tie goes to the lower gear */
      most = p_clutch;
      strongest = g;
    }
  }
  if (admissible >= 0) return admissible;
  if (in_full_load >= 0) return in_full_load;
  return strongest >= 0 ? strongest : pt->gb.n_gears - 1;
}

void hev__gear_span(const hev__powertrain *pt, double w_fd, double p_gb_in_W, int32_t *first, int32_t *last) {
  if (!pt->gear_rule || pt->gb.n_gears < 1) {
    *first = 0;
    *last = pt->gb.n_gears - 1;
    return;
  }
  *first = *last = w_fd > 0.0 ? rule_gear(pt, w_fd, p_gb_in_W) : 0; /* at rest: first gear */
}
