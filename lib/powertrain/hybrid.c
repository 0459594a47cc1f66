/* Candidate operating points of a hybrid (paper section 2.4.2, eqs. 2-7):
 * one generator for every architecture. The layout (modes and the
 * availabilities j_PX) says which modes exist and which machines act in
 * each; the same code then lays out, per mode, columns of candidates in
 * which every speed is fixed:
 *   parallel: one column per gear, levels = ICE power (or, braking,
 *             regeneration levels x idle / fuel cut-off),
 *   electric: one column per gear of a P2 machine, levels = regeneration,
 *   series:   one column per ICE speed, levels = ICE power x traction gear,
 *   split:    one column per ICE speed, levels = ICE torque,
 * and evaluates one candidate of a column at a time: the remaining power
 * goes to the machines (docs/model/hybrid.md), then the battery answers
 * (eqs. 7, A7-A12). Whatever depends only on the column's speeds (machine
 * limits and map rows, the ICE's map row and full-load torque, a series
 * drive's traction part) is looked up once per column, not per candidate
 * (docs/performance.md). Pure: reads pt, writes the step and the op.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <string.h>

#include "powertrain/powertrain.h"

#define TOL 1e-9

int32_t hev__hybrid_max_levels(const hev__powertrain *pt) {
  int32_t g = pt->gb.n_gears > 0 ? pt->gb.n_gears : 1;
  int32_t series = pt->n_ice_power * (g + 1), regen = 2 * HEV__HYBRID_REGEN_LEVELS;
  return series > regen ? series : regen;
}

int32_t hev__hybrid_max_columns(const hev__powertrain *pt) {
  int32_t g = pt->gb.n_gears > 0 ? pt->gb.n_gears : 1;
  /* at rest (2), electric (one per gear and one without), parallel (one per
   * gear), series and split (one per ICE speed each) */
  return 2 + (g + 1) + g + 2 * pt->n_ice_speed;
}

/* ------------------------------------------------------------ machines */

/* Largest shaft power a machine can deliver (dir > 0) or absorb (dir < 0)
 * at shaft speed w_shaft, as a magnitude (through its reduction and
 * coupling efficiency). */
static double em_shaft_limit(const hev__powertrain *pt, int32_t pos, double w_shaft, int dir) {
  const hev__em *em = &pt->em[pos];
  double wm = em->reduction * w_shaft;
  if (!(fabs(wm) <= em->max_speed_radps * (1.0 + TOL))) return 0.0;
  if (w_shaft <= 0.0) return 0.0;
  if (dir > 0) return hev__em_max_motor_torque(em, wm) * wm * em->coupling_efficiency;
  return -hev__em_max_generator_torque(em, wm) * wm / em->coupling_efficiency;
}

/* Machine pos at shaft speed w_shaft, for a column. */
static hev__em_node node(const hev__powertrain *pt, int32_t pos, double w_shaft) {
  hev__em_node e;
  e.pos = pos;
  e.w_shaft = w_shaft;
  e.cap_motor = em_shaft_limit(pt, pos, w_shaft, 1);
  e.cap_gen = em_shaft_limit(pt, pos, w_shaft, -1);
  e.inv_w_shaft = w_shaft > 0.0 ? 1.0 / w_shaft : 0.0;
  e.motor_k = 1.0 / (pt->em[pos].reduction * pt->em[pos].coupling_efficiency);
  e.gen_k = pt->em[pos].coupling_efficiency / pt->em[pos].reduction;
  hev__em_row_at(&pt->em[pos], pt->em[pos].reduction * w_shaft, &e.row);
  return e;
}

/* Every function below computes what the optimiser needs into r (a few
 * numbers in registers) and, only when op is not NULL, the details of the
 * candidate into op. The search evaluates with op = NULL, the chosen
 * candidate is evaluated again with op: one code path, so the chosen
 * operating point is exactly the one that was costed. HOT functions are
 * inlined into both uses so that the op = NULL version loses every detail
 * store. */
#if defined(__GNUC__) || defined(__clang__)
#define HOT static inline __attribute__((always_inline))
#else
#define HOT static inline
#endif

/* Machine pos at machine speed wm and torque Tm taking shaft power p_shaft
 * (> 0 towards the shaft): eq. 1 on the column's map row. */
HOT void em_put(const hev__powertrain *pt, int32_t pos, const hev__em_row *row, double Tm, double p_shaft,
                hev__cand *r, hev__op *op) {
  double el = hev__em_row_electric_power(&pt->em[pos], row, Tm);
  r->sum_el_W += el;
  if (!hev__em_row_feasible(row, Tm)) r->feasible = 0;
  if (op) {
    op->em_speed_radps[pos] = row->w;
    op->em_torque_Nm[pos] = Tm;
    op->em_mech_W[pos] = row->w * Tm;
    op->em_el_W[pos] = el;
    op->loss_em_W += el - p_shaft;
  }
}

/* The machine of node nd delivering shaft power p_shaft (> 0 towards the
 * shaft): the reduction with its coupling efficiency (hev__em_from_shaft),
 * then eq. 1. */
HOT void em_set(const hev__powertrain *pt, const hev__em_node *nd, double p_shaft, hev__cand *r, hev__op *op) {
  double Tm = 0.0;
  if (nd->w_shaft > 0.0) {
    double Ts = p_shaft * nd->inv_w_shaft; /* motoring when T > 0: through the coupling's losses both ways */
    Tm = Ts * (Ts > 0.0 ? nd->motor_k : nd->gen_k);
  } else if (p_shaft != 0.0) {
    r->feasible = 0; /* a standing shaft takes no power */
  }
  em_put(pt, nd->pos, &nd->row, Tm, p_shaft, r, op);
}

/* Give `need` (W, > 0 to deliver, < 0 to absorb) to the machines listed,
 * in order, each up to its limit; returns what is left. absorb (0..1)
 * scales what they may absorb: the regeneration levels that let a full
 * battery or a charge limit leave the rest to the friction brakes. */
HOT double spread(const hev__em_node *list, int32_t n, double need, double *given, double absorb) {
  for (int32_t i = 0; i < n; i++) {
    double cap = need >= 0.0 ? list[i].cap_motor : list[i].cap_gen * absorb;
    double take = need >= 0.0 ? (need < cap ? need : cap) : (need > -cap ? need : -cap);
    given[i] = take;
    need -= take;
  }
  return need;
}

static void op_init(hev__op *op, int32_t mode) {
  memset(op, 0, sizeof *op);
  op->feasible = op->preferred = op->admitted = 1;
  op->mode = mode;
}

HOT void cand_init(hev__cand *r, const hev__column *c) {
  r->feasible = r->preferred = 1;
  r->ice_on = 0;
  r->gear = c->gear;
  r->fuel_g_per_s = r->sum_el_W = r->battery_power_W = r->battery_chem_W = r->ice_power_W = 0.0;
}

/* The battery's answer to terminal power p_tb (eqs. A7-A12 with the step's
 * OCV and R0): 1 if it and the step's power limits allow it. */
HOT int battery(const hev__powertrain *pt, const hev__hybrid_step *hs, double p_tb, hev__battery_op *b) {
  hev__battery_solve_point(&pt->battery, &hs->battery, p_tb, b);
  return b->feasible && !(p_tb > hs->p_dis_lim_W) && !(-p_tb > hs->p_chg_lim_W);
}

/* Finish a candidate whose bus balance is done: the battery's answer. */
HOT void finish(const hev__powertrain *pt, const hev__hybrid_step *hs, hev__cand *r, hev__op *op) {
  double p_tb = r->battery_power_W;
  hev__battery_op b;
  if (!battery(pt, hs, p_tb, &b)) r->feasible = 0;
  r->battery_chem_W = b.chem_power_W;
  if (!r->feasible) r->preferred = 0;
  if (op) {
    op->loss_dcdc_W = hs->dcdc_loss_W;
    op->battery_current_A = b.current_A;
    op->battery_voltage_V = b.voltage_V;
    op->battery_power_W = p_tb;
    op->battery_chem_W = b.chem_power_W;
    op->feasible = r->feasible;
    op->preferred = r->preferred;
    op->ice_on = r->ice_on;
    op->gear = r->gear;
    op->fuel_g_per_s = r->fuel_g_per_s;
  }
}

/* The ICE at speed w and torque T (power T w), fuel from the column's map
 * row; infeasible above the full-load torque t_max. */
HOT void ice_put(const hev__powertrain *pt, const hev__column *c, double w, double T, double p, int fuel_cut,
                 hev__cand *r, hev__op *op) {
  r->ice_on = 1;
  r->ice_power_W = p;
  r->fuel_g_per_s = fuel_cut ? 0.0 : c->fuel_factor * hev__ice_row_fuel(&pt->ice, &c->row, T);
  if (T > c->t_max * (1.0 + TOL)) r->feasible = 0;
  if (op) {
    op->ice_speed_radps = w;
    op->ice_torque_Nm = T;
    op->ice_power_W = p;
    op->fuel_cut = fuel_cut;
  }
}

/* Not preferred within the torque reserve below full load: every mode in
 * which the ICE runs under load keeps the same reserve, so that no mode is
 * favoured by the first pass of the optimiser only because its candidates
 * are not checked (docs/model/hybrid.md). */
HOT void ice_reserve(const hev__powertrain *pt, const hev__column *c, double T, hev__cand *r) {
  r->preferred = r->feasible && T <= (1.0 - pt->torque_reserve) * c->t_max;
}

/* ------------------------------------------------------------- electric */

/* The machines that drive the wheels in electric and series drive at gear
 * (1-based, 0 = none): output side first (fewer driveline losses), then P2. */
static void traction_nodes(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__availability *a,
                           int32_t gear, hev__column *c) {
  static const int32_t order[] = {HEV_EM_P3F, HEV_EM_P3R, HEV_EM_P4F, HEV_EM_P4R};
  double w_gb = gear > 0 ? hs->w_fd * pt->gb.ratio[gear - 1] : 0.0;
  c->n_trac = 0;
  for (int32_t k = 0; k < 4; k++) {
    int32_t pos = order[k];
    if (!a->j_prop[pos]) continue;
    c->trac[c->n_trac++] = node(pt, pos, pos == HEV_EM_P4F || pos == HEV_EM_P4R ? hs->w_wheel : hs->w_fd);
  }
  c->trac_p2 = a->j_prop[HEV_EM_P2] != 0;
  if (c->trac_p2) c->trac[c->n_trac++] = node(pt, HEV_EM_P2, w_gb);
  c->gear = gear;
}

/* The wheels get `share` of the demand from the traction machines of
 * column c (the brakes take the rest of a negative demand). */
HOT void traction(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, double share,
                  hev__cand *r, hev__op *op) {
  const hev__em_node *list = c->trac;
  int32_t n = c->n_trac, gear = c->gear;
  double p_w = hs->demand.power_W * share;
  /* Each machine's node: the wheels (P4), the final-drive input (P3) or the
   * gearbox input (P2); power moves between them through the driveline. */
  double given[HEV_EM_COUNT] = {0};
  double left = p_w;
  double p_fd_out = 0.0, p_fd_in = 0.0, p_gb_out = 0.0, p_gb_in = 0.0, loss_gb = 0.0;
  for (int32_t i = 0; i < n; i++) /* P4 at the wheels */
    if (list[i].pos == HEV_EM_P4F || list[i].pos == HEV_EM_P4R) left = spread(&list[i], 1, left, &given[i], 1.0);
  p_fd_out = left; /* what the final drive must carry */
  p_fd_in = hev__engine_side_power(p_fd_out, pt->fd.efficiency);
  double left_fd = p_fd_in;
  for (int32_t i = 0; i < n; i++)
    if (list[i].pos == HEV_EM_P3F || list[i].pos == HEV_EM_P3R)
      left_fd = spread(&list[i], 1, left_fd, &given[i], 1.0);
  p_gb_out = left_fd;
  if (c->trac_p2 && gear > 0) {
    p_gb_in = hev__engine_side_power(p_gb_out, pt->gb.efficiency);
    double rest = spread(&list[n - 1], 1, p_gb_in, &given[n - 1], 1.0);
    p_gb_in -= rest; /* what P2 carries */
    p_gb_out = hev__wheel_side_power(p_gb_in, pt->gb.efficiency);
    loss_gb = p_gb_in - p_gb_out;
  } else {
    p_gb_out = 0.0;
  }
  /* The driveline carries what the machines upstream give; anything not
   * covered is a shortfall (traction) or goes to the friction brakes. */
  double fd_in_actual = p_fd_in - left_fd + p_gb_out;
  double fd_out_actual = hev__wheel_side_power(fd_in_actual, pt->fd.efficiency);
  if (fd_in_actual == 0.0) fd_out_actual = 0.0;
  double p4 = 0.0;
  for (int32_t i = 0; i < n; i++)
    if (list[i].pos == HEV_EM_P4F || list[i].pos == HEV_EM_P4R) p4 += given[i];
  double delivered = fd_out_actual + p4;
  for (int32_t i = 0; i < n; i++) em_set(pt, &list[i], given[i], r, op);
  double brake = 0.0;
  if (hs->demand.power_W >= 0.0) {
    if (delivered < hs->demand.power_W * (1.0 - 1e-9) - 1e-6) r->feasible = 0;
  } else {
    brake = delivered - hs->demand.power_W; /* >= 0: the brakes take the rest */
    if (brake < -1e-6) r->feasible = 0;
    if (brake < 0.0) brake = 0.0;
  }
  if (op) {
    op->loss_gearbox_W = loss_gb;
    op->loss_fd_W = fd_in_actual - fd_out_actual;
    op->wheel_power_W = delivered;
    op->brake_power_W = brake;
  }
}

/* The machines that turn in a mode without carrying torque (the planetary
 * machine in electric drive spins at -tau r w_ring with the ICE stopped):
 * only their speed limit applies. */
static void spin_nodes(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__availability *a,
                       hev__column *c) {
  c->n_spin = 0;
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) {
    if (!a->turns[p] || a->j_prop[p] || a->j_ch[p]) continue;
    double wm = p == HEV_EM_P2_PLA ? pt->planetary.sun_reduction * hev__pla_sun_speed(&pt->planetary, 0.0, hs->w_fd)
                                   : 0.0;
    c->spin_pos[c->n_spin] = p;
    c->spin_speed[c->n_spin] = wm;
    c->spin_ok[c->n_spin] = hev__em_feasible(&pt->em[p], wm, 0.0);
    c->n_spin++;
  }
}

HOT void spin(const hev__column *c, hev__cand *r, hev__op *op) {
  for (int32_t i = 0; i < c->n_spin; i++) {
    if (op) op->em_speed_radps[c->spin_pos[i]] = c->spin_speed[i];
    if (!c->spin_ok[i]) r->feasible = 0;
  }
}

/* ------------------------------------------------------------- parallel */

/* The machines of a gear in parallel mode (input side P2 at the gearbox
 * input, P1 and P0 on the crank; P3 at the final-drive input, P4 at the
 * wheels), and for a split the output side. */
static void par_nodes(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__availability *a, double w_in,
                      double w_ice, hev__column *c) {
  static const int32_t p3[] = {HEV_EM_P3F, HEV_EM_P3R}, p4[] = {HEV_EM_P4F, HEV_EM_P4R};
  c->n_in = c->n_out = 0;
  if (a->j_prop[HEV_EM_P2]) c->in[c->n_in++] = node(pt, HEV_EM_P2, w_in);
  if (a->j_prop[HEV_EM_P1]) c->in[c->n_in++] = node(pt, HEV_EM_P1, w_ice);
  if (a->j_prop[HEV_EM_P0]) c->in[c->n_in++] = node(pt, HEV_EM_P0, w_ice);
  for (int k = 0; k < 2; k++)
    if (a->j_prop[p3[k]]) c->out[c->n_out++] = node(pt, p3[k], hs->w_fd);
  c->n_p3 = c->n_out;
  for (int k = 0; k < 2; k++)
    if (a->j_prop[p4[k]]) c->out[c->n_out++] = node(pt, p4[k], hs->w_wheel);
}

/* The output machines (P3 at the final-drive input, then P4 at the wheels)
 * fill what the final-drive input lacks after p_given arrives there. */
HOT void output_side(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, double p_given,
                     double absorb, hev__cand *r, hev__op *op) {
  double p_w = hs->demand.power_W, p_fd_in = hs->p_fd_in_W;
  double given[4] = {0, 0, 0, 0};
  double fd_left = spread(c->out, c->n_p3, p_fd_in - p_given, given, absorb);
  double fd_in = p_fd_in - fd_left;
  double fd_out = hev__wheel_side_power(fd_in, pt->fd.efficiency);
  double wheel_left = spread(c->out + c->n_p3, c->n_out - c->n_p3, p_w - fd_out, given + c->n_p3, absorb);
  for (int32_t i = 0; i < c->n_out; i++) em_set(pt, &c->out[i], given[i], r, op);
  if (wheel_left > 1e-6) r->feasible = 0; /* more than everything can give */
  /* in traction, power the machines cannot absorb would go to the friction
   * brakes: not an operating point anyone would choose, and not feasible */
  if (p_w >= 0.0 && wheel_left < -1e-6) r->feasible = 0;
  if (op) {
    op->loss_fd_W = fd_in - fd_out;
    op->wheel_power_W = p_w - wheel_left;
    /* more absorbed than the machines can take: the brakes take the rest */
    if (wheel_left < 0.0) op->brake_power_W = -wheel_left;
  }
}

/* The ICE in the column's gear at crank power p_ice; machines fill the rest
 * (input side P2, P1, P0 first, then P3, P4). fuel_cut: the ICE dragged. */
HOT void parallel_op(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, double p_ice,
                     int fuel_cut, double absorb, hev__cand *r, hev__op *op) {
  double w_ice = c->w_ice, slip_factor = c->slip_factor; /* the clutch passes torque: power scales with speed */
  int slip = c->slip;
  double T = p_ice * c->inv_w_ice;
  ice_put(pt, c, w_ice, T, p_ice, fuel_cut, r, op);
  ice_reserve(pt, c, T, r);
  /* Input side: P2 at w_in, P1 and P0 on the crank (their power passes the
   * clutch), against the demand at the gearbox input. */
  const hev__em_node *in_list = c->in;
  int32_t n_in = c->n_in;
  double given_in[3] = {0, 0, 0};
  double left = hs->p_gb_in_W[c->gear - 1] - p_ice * slip_factor;
  double crank_sum = p_ice; /* power on the crank so far */
  for (int32_t i = 0; i < n_in; i++) {
    int on_crank = in_list[i].pos != HEV_EM_P2;
    double f = on_crank ? slip_factor : 1.0;
    double ask = left / f;
    /* A slipping clutch passes torque from the faster crank to the gearbox
     * only: the crank machines may take the ICE's power, never the
     * wheels' (that would create energy in the clutch). */
    if (on_crank && slip && ask < -crank_sum) ask = -crank_sum;
    double got;
    spread(&in_list[i], 1, ask, &got, absorb);
    given_in[i] = got;
    if (on_crank) crank_sum += got;
    left = (left / f - got) * f;
  }
  double crank = p_ice;
  for (int32_t i = 0; i < n_in; i++)
    if (in_list[i].pos != HEV_EM_P2) crank += given_in[i];
  double gb_in = crank * slip_factor;
  for (int32_t i = 0; i < n_in; i++)
    if (in_list[i].pos == HEV_EM_P2) gb_in += given_in[i];
  double gb_out = hev__wheel_side_power(gb_in, pt->gb.efficiency);
  for (int32_t i = 0; i < n_in; i++) em_set(pt, &in_list[i], given_in[i], r, op);
  if (op) {
    op->clutch_slip = slip;
    op->loss_clutch_W = crank - crank * slip_factor;
    op->loss_gearbox_W = gb_in - gb_out;
  }
  output_side(pt, hs, c, gb_out, absorb, r, op);
}

/* -------------------------------------------------------------- series */

/* The ICE at the column's speed and power p_ice driving the generators on
 * its shaft. */
HOT void series_generate(const hev__powertrain *pt, const hev__column *c, double p_ice, hev__cand *r, hev__op *op) {
  double T = p_ice * c->inv_w_ice;
  ice_put(pt, c, c->w_ice, T, p_ice, 0, r, op);
  ice_reserve(pt, c, T, r);
  double given[2] = {0, 0};
  double left = spread(c->gen, c->n_gen, -p_ice, given, 1.0);
  if (left < -1e-6) r->feasible = 0; /* the generators cannot take the ICE's power */
  for (int32_t i = 0; i < c->n_gen; i++) em_set(pt, &c->gen[i], given[i], r, op);
}

/* --------------------------------------------------------------- split */

HOT void split_op(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, double T_ice,
                  hev__cand *r, hev__op *op) {
  ice_put(pt, c, c->w_ice, T_ice, T_ice * c->w_ice, 0, r, op);
  ice_reserve(pt, c, T_ice, r);
  /* The planetary machine: speed by eq. 6 (looked up with the column),
   * reaction torque by eq. 5; eq. 1 for its electrical power. */
  double Tm = T_ice * c->pla_k;
  em_put(pt, HEV_EM_P2_PLA, &c->pla_row, Tm, c->pla_row.w * Tm, r, op);
  /* The ring gives tau / (1 + tau) T_ICE at the final-drive input; the
   * output machines fill the rest. */
  output_side(pt, hs, c, T_ice * c->ring_k, 1.0, r, op);
}

/* ------------------------------------------------------------ at rest */

/* ICE idling with the clutch open while the machines on its shaft charge
 * at the column's levels (a mild hybrid's only way to charge at a
 * standstill): level l of L absorbs l / (L - 1) of what they can take. */
HOT void idle_charge(const hev__powertrain *pt, const hev__column *c, int32_t level, hev__cand *r, hev__op *op) {
  double w = c->w_ice;
  double p_gen = c->n_levels > 1 ? c->p_gen_max * (double)level / (double)(c->n_levels - 1) : 0.0;
  double given[2] = {0, 0};
  spread(c->gen, c->n_gen, -p_gen, given, 1.0);
  for (int32_t i = 0; i < c->n_gen; i++) em_set(pt, &c->gen[i], given[i], r, op);
  ice_put(pt, c, w, p_gen / w, p_gen, 0, r, op);
}

/* ------------------------------------------------------------- columns */

static hev__column *column(hev__column *cols, int32_t *n, int32_t kind, int32_t mode) {
  hev__column *c = &cols[(*n)++];
  c->kind = kind;
  c->mode = mode;
  c->gear = 0;
  c->n_levels = 1;
  c->n_in = c->n_out = c->n_p3 = c->n_gen = c->n_trac = c->n_spin = 0;
  c->trac_p2 = c->slip = c->fuel_cut_ok = 0;
  c->w_in = c->w_ice = c->t_max = c->p_max = c->p_gen_max = c->p_drag = 0.0;
  c->slip_factor = 1.0;
  c->inv_w_ice = c->pla_k = c->ring_k = 0.0;
  c->ice_on = kind != HEV__COL_STOP && kind != HEV__COL_ELECTRIC;
  return c;
}

/* The ICE at speed w: map row and full-load torque, for a column. */
static void ice_at(const hev__powertrain *pt, double w, hev__column *c) {
  c->w_ice = w;
  c->inv_w_ice = 1.0 / w;
  c->t_max = hev__ice_max_torque(&pt->ice, w);
  c->p_max = c->t_max * w;
  hev__ice_row_at(&pt->ice, w, &c->row);
}

/* Generators on the ICE shaft at speed w (eq. 3: j_ch of P1, P0). */
static void gen_nodes(const hev__powertrain *pt, const int32_t j_ch[HEV_EM_COUNT], double w, hev__column *c) {
  c->n_gen = 0;
  if (j_ch[HEV_EM_P1]) c->gen[c->n_gen++] = node(pt, HEV_EM_P1, w);
  if (j_ch[HEV_EM_P0]) c->gen[c->n_gen++] = node(pt, HEV_EM_P0, w);
}

/* A machine of the column beyond its maximum speed makes every candidate of
 * the column infeasible: each candidate puts every machine of its column
 * (em_put, which checks the speed first), and every turning machine (spin). */
static int32_t column_dead(const hev__hybrid_step *hs, const hev__column *c) {
  const hev__em_node *lists[4] = {c->in, c->out, c->gen, c->trac};
  const int32_t counts[4] = {c->n_in, c->n_out, c->n_gen, c->n_trac};
  for (int k = 0; k < 4; k++)
    for (int32_t i = 0; i < counts[k]; i++)
      if (!lists[k][i].row.speed_ok) return 1;
  if (c->kind == HEV__COL_SPLIT && !c->pla_row.speed_ok) return 1;
  for (int32_t i = 0; i < c->n_spin; i++)
    if (!c->spin_ok[i]) return 1;
  if (c->kind == HEV__COL_SERIES) { /* every traction part infeasible: so is every candidate */
    int any = 0;
    for (int32_t g = 0; g < c->n_tractions; g++) any |= hs->trac_cand[c->first_traction + g].feasible;
    if (!any) return 1;
  }
  return 0;
}

int32_t hev__hybrid_columns(const hev__powertrain *pt, const hev__demand *d, double soc, double dt,
                            double ice_fuel_factor, hev__hybrid_step *hs, hev__column *cols) {
  int32_t n = 0;
  const hev__ice *ice = &pt->ice;
  hs->demand = *d;
  hs->w_wheel = d->speed_mps / pt->wheel_radius_m;
  hs->w_fd = hs->w_wheel * pt->fd.ratio;
  hs->p_dis_max_W = hev__battery_max_discharge_power(&pt->battery, soc, dt);
  hs->p_chg_max_W = hev__battery_max_charge_power(&pt->battery, soc, dt);
  hs->p_dis_lim_W = hs->p_dis_max_W * (1.0 + TOL) + TOL; /* with the tolerance: once a step, not a candidate */
  hs->p_chg_lim_W = hs->p_chg_max_W * (1.0 + TOL) + TOL;
  hev__battery_point_at(&pt->battery, soc, &hs->battery);
  hs->dcdc_hv_W = hev__eps_dcdc_hv_power(&pt->eps, pt->eps.lv_load_W);
  hs->dcdc_loss_W = hev__eps_dcdc_loss(&pt->eps);
  /* demand at the final-drive and gearbox inputs if only those drive */
  hs->p_fd_in_W = hev__engine_side_power(d->power_W, pt->fd.efficiency);
  for (int32_t g = 0; g < pt->gb.n_gears; g++) hs->p_gb_in_W[g] = hev__engine_side_power(hs->p_fd_in_W, pt->gb.efficiency);
  hs->n_traction = 0;
  int moving = d->speed_mps > 0.0;
  /* At rest: stop-start, or idling with the clutch open while the machines
   * on the ICE shaft charge; series and split modes below can also charge
   * (the ring locked by the brakes for a split). */
  if (!moving) {
    column(cols, &n, HEV__COL_STOP, HEV__PM_ELECTRIC);
    /* idling with the clutch open, the ICE drives only the machines on its
     * shaft: decoupled from the wheels, the series path */
    hev__column *c = column(cols, &n, HEV__COL_IDLE, HEV__PM_SERIES);
    int32_t j_gen[HEV_EM_COUNT] = {0};
    j_gen[HEV_EM_P1] = pt->layout.has_em[HEV_EM_P1];
    j_gen[HEV_EM_P0] = pt->layout.has_em[HEV_EM_P0];
    ice_at(pt, ice->idle_speed_radps, c);
    gen_nodes(pt, j_gen, c->w_ice, c);
    for (int32_t i = 0; i < c->n_gen; i++) c->p_gen_max += c->gen[i].cap_gen;
    c->n_levels = c->n_gen > 0 ? HEV__HYBRID_REGEN_LEVELS : 1;
  }
  for (int32_t mi = 0; mi < pt->layout.n_modes; mi++) {
    int32_t mode = pt->layout.modes[mi];
    const hev__availability *a = &pt->avail[mode];
    if (mode == HEV__PM_ELECTRIC) {
      if (!moving) continue; /* at rest: the columns above */
      int32_t gears = a->j_prop[HEV_EM_P2] ? pt->gb.n_gears : 0;
      for (int32_t g = gears > 0 ? 1 : 0; g <= gears; g++) {
        hev__column *c = column(cols, &n, HEV__COL_ELECTRIC, mode);
        traction_nodes(pt, hs, a, g, c);
        spin_nodes(pt, hs, a, c);
        c->n_levels = d->power_W < 0.0 ? HEV__HYBRID_REGEN_LEVELS : 1;
      }
      continue;
    }
    if (mode == HEV__PM_PARALLEL) {
      if (!moving) continue;
      for (int32_t g = 0; g < pt->gb.n_gears; g++) {
        double w_in = hs->w_fd * pt->gb.ratio[g];
        if (w_in > ice->max_speed_radps) continue;
        if (g > 0 && w_in < pt->shift_min_radps) continue;
        hev__column *c = column(cols, &n, d->power_W >= 0.0 ? HEV__COL_PARALLEL : HEV__COL_OVERRUN, mode);
        c->gear = g + 1;
        c->w_in = w_in;
        c->slip = g == 0 && w_in < pt->launch_radps;
        ice_at(pt, c->slip ? pt->launch_radps : w_in, c);
        c->slip_factor = w_in / c->w_ice;
        par_nodes(pt, hs, a, w_in, c->w_ice, c);
        if (d->power_W >= 0.0) {
          c->n_levels = pt->n_ice_power;
        } else {
          /* Braking in gear: the ICE idles at zero power or is dragged with
           * fuel cut off; the machines regenerate at some levels, the brakes
           * take the rest. */
          c->fuel_cut_ok = w_in >= pt->cutoff_radps && g > 0;
          c->p_drag = hev__ice_drag_torque(ice, w_in) * w_in;
          c->n_levels = HEV__HYBRID_REGEN_LEVELS * (c->fuel_cut_ok ? 2 : 1);
        }
      }
      continue;
    }
    /* series and split: the ICE speed is free (idle .. rated) */
    int32_t first_trac = hs->n_traction;
    if (mode == HEV__PM_SERIES) {
      /* The traction part does not depend on the ICE: one per gear. */
      int32_t gears = a->j_prop[HEV_EM_P2] ? pt->gb.n_gears : 0;
      for (int32_t g = gears > 0 ? 1 : 0; g <= gears; g++) {
        hev__column tc;
        traction_nodes(pt, hs, a, g, &tc);
        hev__op *op = &hs->traction[hs->n_traction];
        hev__cand *r = &hs->trac_cand[hs->n_traction++];
        cand_init(r, &tc);
        op_init(op, mode);
        traction(pt, hs, &tc, 1.0, r, op);
      }
    }
    for (int32_t i = 0; i < pt->n_ice_speed; i++) {
      hev__column *c = column(cols, &n, mode == HEV__PM_SERIES ? HEV__COL_SERIES : HEV__COL_SPLIT, mode);
      ice_at(pt, ice->idle_speed_radps +
                     (ice->rated_speed_radps - ice->idle_speed_radps) * (double)i / (double)(pt->n_ice_speed - 1),
             c);
      if (mode == HEV__PM_SERIES) {
        gen_nodes(pt, a->j_ch, c->w_ice, c);
        c->first_traction = first_trac;
        c->n_tractions = hs->n_traction - first_trac;
        c->n_levels = pt->n_ice_power * c->n_tractions;
      } else {
        par_nodes(pt, hs, a, 0.0, 0.0, c); /* the output machines on the ring and the wheels */
        /* eq. 6: the planetary machine's speed is fixed by the ICE's and the ring's */
        hev__em_row_at(&pt->em[HEV_EM_P2_PLA],
                       pt->planetary.sun_reduction * hev__pla_sun_speed(&pt->planetary, c->w_ice, hs->w_fd),
                       &c->pla_row);
        c->pla_k = hev__pla_machine_torque(&pt->planetary, 1.0); /* eq. 5 is linear in the ICE torque */
        c->ring_k = hev__pla_output_torque(&pt->planetary, 1.0) * hs->w_fd;
        c->n_levels = pt->n_ice_power;
      }
    }
  }
  for (int32_t i = 0; i < n; i++) {
    cols[i].dead = column_dead(hs, &cols[i]);
    cols[i].fuel_factor = ice_fuel_factor;
  }
  return n;
}

/* One candidate of column c (whose kind is `kind`): r always, op when not
 * NULL. */
HOT void eval(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, int32_t kind,
              int32_t level, hev__cand *r, hev__op *op) {
  int32_t n_power = pt->n_ice_power;
  if (kind == HEV__COL_SERIES) {
    int32_t k = level / c->n_tractions, g = c->first_traction + level % c->n_tractions;
    *r = hs->trac_cand[g]; /* the gear's traction part, computed once per step */
    if (op) *op = hs->traction[g];
    series_generate(pt, c, c->t_max * c->w_ice * ((double)k / (double)(n_power - 1)), r, op);
  } else {
    cand_init(r, c);
    if (op) op_init(op, c->mode);
    switch (kind) {
    case HEV__COL_STOP: break;
    case HEV__COL_IDLE: idle_charge(pt, c, level, r, op); break;
    case HEV__COL_ELECTRIC:
      traction(pt, hs, c, c->n_levels > 1 ? 1.0 - (double)level / (double)(c->n_levels - 1) : 1.0, r, op);
      spin(c, r, op);
      break;
    case HEV__COL_PARALLEL:
      parallel_op(pt, hs, c, c->p_max * (double)level / (double)(n_power - 1), 0, 1.0, r, op);
      break;
    case HEV__COL_OVERRUN: {
      int32_t l = c->fuel_cut_ok ? level / 2 : level;
      int cut = c->fuel_cut_ok && level % 2;
      parallel_op(pt, hs, c, cut ? c->p_drag : 0.0, cut, 1.0 - (double)l / (double)(HEV__HYBRID_REGEN_LEVELS - 1), r,
                  op);
      break;
    }
    case HEV__COL_SPLIT: split_op(pt, hs, c, c->t_max * ((double)level / (double)(n_power - 1)), r, op); break;
    default: r->feasible = 0; break;
    }
  }
  r->battery_power_W = r->sum_el_W + hs->dcdc_hv_W + pt->eps.hv_aux_W; /* eq. 7 (hev__eps_battery_power) */
}

void hev__hybrid_eval(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, int32_t level,
                      hev__op *op) {
  hev__cand r;
  eval(pt, hs, c, c->kind, level, &r, op);
  finish(pt, hs, &r, op);
}

/* Candidate l of the column into the arrays. */
HOT void put(const hev__cand *r, int32_t l, const hev__cand_soa *out) {
  out->feasible[l] = r->feasible;
  out->preferred[l] = r->preferred;
  out->gear[l] = r->gear;
  out->fuel_g_per_s[l] = r->fuel_g_per_s;
  out->ice_power_W[l] = r->ice_power_W;
  out->battery_power_W[l] = r->battery_power_W;
}

/* One loop per kind, so that each is compiled with its kind fixed. */
#define EVAL_LOOP(KIND)                                        \
  case KIND:                                                   \
    for (int32_t l = 0; l < c->n_levels; l++) {                \
      hev__cand r;                                             \
      eval(pt, hs, c, KIND, l, &r, NULL);                      \
      put(&r, l, out);                                         \
    }                                                          \
    break

void hev__hybrid_eval_column(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                             const hev__cand_soa *out) {
  if (c->dead) { /* every candidate infeasible, known from the column (column_dead) */
    for (int32_t l = 0; l < c->n_levels; l++) out->feasible[l] = out->preferred[l] = 0;
    return;
  }
  switch (c->kind) {
    EVAL_LOOP(HEV__COL_STOP);
    EVAL_LOOP(HEV__COL_IDLE);
    EVAL_LOOP(HEV__COL_ELECTRIC);
    EVAL_LOOP(HEV__COL_PARALLEL);
    EVAL_LOOP(HEV__COL_OVERRUN);
    EVAL_LOOP(HEV__COL_SERIES);
    EVAL_LOOP(HEV__COL_SPLIT);
    default:
      for (int32_t l = 0; l < c->n_levels; l++) out->feasible[l] = out->preferred[l] = 0;
      break;
  }
  /* The battery for the whole column in a loop of its own: its square root
   * and division then overlap from one candidate to the next. Same as
   * finish(). */
  for (int32_t l = 0; l < c->n_levels; l++) {
    if (!out->feasible[l]) { /* already out: the optimiser reads nothing else of it */
      out->preferred[l] = 0;
      continue;
    }
    hev__battery_op b;
    int ok = battery(pt, hs, out->battery_power_W[l], &b);
    out->battery_chem_W[l] = b.chem_power_W;
    out->feasible[l] = ok;
    out->preferred[l] = out->preferred[l] && ok;
  }
}
