/* Candidate operating points of the ICE path (docs/model/driveline.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#include <string.h>

#include "powertrain/powertrain.h"

/* The ICE idles with the clutch open: it only carries the alternator. */
static void neutral_op(const hev__powertrain *pt, double wheel_power, hev__op *op) {
  memset(op, 0, sizeof *op);
  double w = pt->ice.idle_speed_radps;
  op->ice_speed_radps = w;
  op->ice_torque_Nm = pt->aux_power_W / w;
  op->ice_power_W = pt->aux_power_W;
  op->fuel_g_per_s = hev__ice_fuel_rate(&pt->ice, w, op->ice_torque_Nm);
  op->brake_power_W = wheel_power < 0.0 ? -wheel_power : 0.0;
  op->feasible = op->preferred = op->admitted = 1;
  op->ice_on = 1; /* no stop-start without an electric machine */
}

/* Gear g (0-based index) at gearbox input speed w_in: traction (p_w >= 0)
 * or overrun with the ICE dragged and fuel cut off as far as it can absorb. */
static int gear_op(const hev__powertrain *pt, const hev__demand *d, int32_t g, hev__op *op) {
  double p_w = d->power_W;
  double w_wheel = d->speed_mps / pt->wheel_radius_m;
  double w_in = w_wheel * pt->fd.ratio * pt->gb.ratio[g];
  const hev__ice *ice = &pt->ice;
  memset(op, 0, sizeof *op);
  op->gear = g + 1;
  op->admitted = 1;
  op->ice_on = 1;
  if (w_in > ice->max_speed_radps) return 0;
  double p_fd_in = hev__engine_side_power(p_w, pt->fd.efficiency);
  double p_gb_in = hev__engine_side_power(p_fd_in, pt->gb.efficiency);
  if (p_w >= 0.0) {
    /* Only first gear may run below the shift speed: with a slipping clutch. */
    if (!hev__gear_in_window(pt, g, w_in)) return 0;
    int slip = hev__gear_slips(pt, g, w_in);
    double w_ice = hev__gear_ice_speed(pt, g, w_in);
    double t_clutch = p_gb_in / w_in;
    double t_ice = t_clutch + pt->aux_power_W / w_ice;
    double t_max = hev__ice_max_torque(ice, w_ice);
    op->clutch_slip = slip;
    op->ice_speed_radps = w_ice;
    op->ice_torque_Nm = t_ice;
    op->ice_power_W = t_ice * w_ice;
    op->fuel_g_per_s = hev__ice_fuel_rate(ice, w_ice, t_ice);
    op->wheel_power_W = p_w;
    op->loss_fd_W = p_fd_in - p_w;
    op->loss_gearbox_W = p_gb_in - p_fd_in;
    op->loss_clutch_W = t_clutch * (w_ice - w_in);
    op->feasible = t_ice <= t_max;
    op->preferred = t_ice <= (1.0 - pt->torque_reserve) * t_max;
    return 1;
  }
  /* Overrun: below the cut-off speed the driver declutches (neutral op). */
  if (w_in < pt->cutoff_radps) return 0;
  double t_aux = pt->aux_power_W / w_in;
  double t_req = p_gb_in / w_in + t_aux;
  double t_drag = hev__ice_drag_torque(ice, w_in);
  op->ice_speed_radps = w_in;
  op->feasible = op->preferred = 1;
  if (t_req >= t_drag) {
    op->ice_torque_Nm = t_req;
    op->fuel_g_per_s = hev__ice_fuel_rate(ice, w_in, t_req);
    op->wheel_power_W = p_w;
  } else {
    /* The ICE absorbs its drag torque; the friction brakes take the rest. */
    op->ice_torque_Nm = t_drag;
    op->fuel_g_per_s = 0.0;
    p_gb_in = t_drag * w_in - pt->aux_power_W;
    p_fd_in = hev__wheel_side_power(p_gb_in, pt->gb.efficiency);
    op->wheel_power_W = hev__wheel_side_power(p_fd_in, pt->fd.efficiency);
    op->brake_power_W = op->wheel_power_W - p_w;
  }
  op->fuel_cut = op->fuel_g_per_s <= 0.0;
  op->ice_power_W = op->ice_torque_Nm * w_in;
  op->loss_fd_W = p_fd_in - op->wheel_power_W;
  op->loss_gearbox_W = p_gb_in - p_fd_in;
  return 1;
}

int32_t hev__candidates(const hev__powertrain *pt, const hev__demand *d, hev__op *ops) {
  int32_t n = 0;
  if (d->speed_mps <= 0.0) {
    neutral_op(pt, d->power_W, &ops[n++]);
    return n;
  }
  int32_t first, last;
  double p_gb_in = hev__engine_side_power(hev__engine_side_power(d->power_W, pt->fd.efficiency), pt->gb.efficiency);
  hev__gear_span(pt, d->speed_mps / pt->wheel_radius_m * pt->fd.ratio, p_gb_in, &first, &last);
  for (int32_t g = first; g <= last; g++) n += gear_op(pt, d, g, &ops[n]);
  if (d->power_W < 0.0) neutral_op(pt, d->power_W, &ops[n++]);
  return n;
}

int hev__limit_op(const hev__powertrain *pt, const hev__demand *d, hev__op *op) {
  const hev__ice *ice = &pt->ice;
  double w_wheel = d->speed_mps / pt->wheel_radius_m;
  int found = 0;
  for (int32_t g = 0; g < pt->gb.n_gears; g++) {
    double w_in = w_wheel * pt->fd.ratio * pt->gb.ratio[g];
    if (!hev__gear_in_window(pt, g, w_in)) continue;
    double w_ice = hev__gear_ice_speed(pt, g, w_in);
    double t_max = hev__ice_max_torque(ice, w_ice);
    double t_clutch = t_max - pt->aux_power_W / w_ice;
    if (t_clutch < 0.0) t_clutch = 0.0;
    double p_gb_in = t_clutch * w_in;
    double p_fd_in = hev__wheel_side_power(p_gb_in, pt->gb.efficiency);
    double p_w = hev__wheel_side_power(p_fd_in, pt->fd.efficiency);
    if (found && p_w <= op->wheel_power_W) continue;
    found = 1;
    memset(op, 0, sizeof *op);
    op->admitted = 1;
    op->ice_on = 1;
    op->gear = g + 1;
    op->clutch_slip = hev__gear_slips(pt, g, w_in);
    op->ice_speed_radps = w_ice;
    op->ice_torque_Nm = t_clutch + pt->aux_power_W / w_ice;
    op->ice_power_W = op->ice_torque_Nm * w_ice;
    op->fuel_g_per_s = hev__ice_fuel_rate(ice, w_ice, op->ice_torque_Nm);
    op->wheel_power_W = p_w;
    op->loss_fd_W = p_fd_in - p_w;
    op->loss_gearbox_W = p_gb_in - p_fd_in;
    op->loss_clutch_W = t_clutch * (w_ice - w_in);
  }
  if (!found) {
    /* Faster than the ICE's maximum speed allows in top gear: no ICE path
     * exists, the clutch stays open and the whole demand is a deficit. */
    neutral_op(pt, 0.0, op);
    found = 1;
  }
  return found;
}
