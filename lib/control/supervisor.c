/* The supervisor (paper section 2.6.1, fig. 6): from the motive power and the
 * battery SoC, which classes of candidate the optimiser may see. The domain
 * table and the reasons for each cell are in docs/model/control.md.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "control/supervisor.h"

#include <math.h>

const char *hev__sup_state_name(int32_t state) {
  static const char *const names[HEV__SUP_STATE_COUNT] = {"EP", "RB", "CH", "EA", "HY", "ICE"};
  return state >= 0 && state < HEV__SUP_STATE_COUNT ? names[state] : "?";
}

static void decide(hev__sup_decision *d, int32_t state, int32_t ice_off, int32_t ice_on, int32_t discharge,
                   int32_t charge) {
  d->state = state;
  d->allow_ice_off = ice_off;
  d->allow_ice_on = ice_on;
  d->allow_discharge = discharge;
  d->allow_charge = charge;
}

/* SoC rows of fig. 6's y axis, bottom to top. */
enum { ROW_BELOW_INF, ROW_BELOW_MIN, ROW_WINDOW, ROW_ABOVE_MAX, ROW_ABOVE_SUP };

void hev__supervise(const hev__supervisor_params *p, double power_W, double soc, hev__sup_decision *d) {
  if (isnan(power_W) || isnan(soc)) {
    decide(d, HEV__SUP_HY, 1, 1, 1, 1);
    return;
  }
  /* Boundaries: SoC_INF and SoC_SUP are the edges of the aggressive regions
   * ("below and above which"), so SoC == SoC_INF and SoC == SoC_SUP are not in
   * them; [SoC_MIN, SoC_MAX] is the standard window, both ends included. */
  int row = soc < p->soc_inf    ? ROW_BELOW_INF
            : soc < p->soc_min  ? ROW_BELOW_MIN
            : soc <= p->soc_max ? ROW_WINDOW
            : soc <= p->soc_sup ? ROW_ABOVE_MAX
                                : ROW_ABOVE_SUP;
  /* Power thresholds are maxima ("the maximum power in electric propulsion"),
   * so a power equal to one is still within it; zero is no propulsion. The
   * thresholds need not be ordered (a series vehicle has MAX_EP > MAX_NO_EA):
   * each is tested for what it means. */
  double p_all = hev__fmax(p->max_ea_W, hev__fmax(p->max_ep_W, p->max_no_ea_W)); /* the most the powertrain gives */
  int braking = power_W <= 0.0;
  int ep = power_W <= p->max_ep_W;        /* electric propulsion can deliver it */
  int alone = power_W <= p->max_no_ea_W;  /* the ICE can deliver it without electric assist */
  int within = power_W <= p_all;          /* the powertrain can deliver it at all */

  switch (row) {
  case ROW_BELOW_INF: /* aggressive recovery whatever the power: ICE on, no discharge */
    decide(d, braking || alone ? HEV__SUP_CH : HEV__SUP_ICE, 0, 1, 0, 1);
    break;
  case ROW_BELOW_MIN: /* recover without forcing: charge where the ICE can, assist where it cannot */
    if (braking) decide(d, HEV__SUP_RB, 1, 1, 1, 1);
    else if (alone) decide(d, HEV__SUP_CH, 0, 1, 0, 1);
    else if (within) decide(d, HEV__SUP_EA, 0, 1, 1, 0);
    else decide(d, HEV__SUP_HY, 0, 1, 1, 1);
    break;
  case ROW_WINDOW: /* free choice for the optimiser within what the powertrain can do */
    if (braking) decide(d, HEV__SUP_RB, 1, 1, 1, 1);
    else if (ep) decide(d, HEV__SUP_HY, 1, 1, 1, 1);
    else if (alone) decide(d, HEV__SUP_HY, 0, 1, 1, 1);
    else if (within) decide(d, HEV__SUP_EA, 0, 1, 1, 0);
    else decide(d, HEV__SUP_HY, 0, 1, 1, 1);
    break;
  case ROW_ABOVE_MAX: /* favour discharge: electric drive where possible, no ICE-driven charging */
    if (braking) decide(d, HEV__SUP_RB, 1, 1, 1, 1);
    else if (ep) decide(d, HEV__SUP_EP, 1, 0, 1, 0);
    else if (within) decide(d, HEV__SUP_EA, 0, 1, 1, 0);
    else decide(d, HEV__SUP_HY, 0, 1, 1, 1);
    break;
  default: /* above SoC_SUP: as above SoC_MAX, and no charging at all, regeneration included */
    if (braking) decide(d, HEV__SUP_RB, 1, 1, 1, 0);
    else if (ep) decide(d, HEV__SUP_EP, 1, 0, 1, 0);
    else if (within) decide(d, HEV__SUP_EA, 0, 1, 1, 0);
    else decide(d, HEV__SUP_HY, 0, 1, 1, 0);
    break;
  }

  /* Mild hybrids (paper section 3.3.2): the battery drives the wheels only
   * when "the TB SoC is above a certain threshold" and "the motive power
   * request is significant". Propulsion steps only (braking and standstill
   * have no electric assist to restrict), and not above SoC_SUP, where the
   * battery must not charge and so must be allowed to discharge. */
  if (!braking && row != ROW_ABOVE_SUP) {
    int low_soc = p->ea_min_soc > 0.0 && !(soc >= p->ea_min_soc);
    int low_power = p->ea_min_power_W > 0.0 && !(power_W >= p->ea_min_power_W);
    if (low_soc || low_power) decide(d, row == ROW_BELOW_INF && alone ? HEV__SUP_CH : HEV__SUP_ICE, 0, 1, 0, 1);
  }
}
