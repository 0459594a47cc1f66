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
#include <assert.h>
#include <math.h>
#include <string.h>

#include "powertrain/powertrain.h"

#include "core/hull.h"

#if HEVSIM_HAVE_AVX512
#include <cpuid.h>
#endif

#define TOL 1e-9

int32_t hev__hybrid_max_levels(const hev__powertrain *pt) {
  int32_t g = pt->gb.n_gears > 0 ? pt->gb.n_gears : 1;
  int32_t series = pt->n_ice_power * (g + 1), regen = 2 * HEV__HYBRID_REGEN_LEVELS;
  return series > regen ? series : regen;
}

int32_t hev__hybrid_max_nodes(const hev__powertrain *pt) {
  int32_t g = pt->gb.n_gears > 0 ? pt->gb.n_gears : 1;
  /* every machine of every column, and of the series traction parts */
  return hev__hybrid_max_columns(pt) * (3 + 4 + 2 + 5) + (g + 1) * 5;
}

int32_t hev__hybrid_max_columns(const hev__powertrain *pt) {
  int32_t g = pt->gb.n_gears > 0 ? pt->gb.n_gears : 1;
  /* at rest (2), electric (one per gear and one without), parallel (one per
   * gear), series and split (one per ICE speed each) */
  return 2 + (g + 1) + g + 2 * pt->n_ice_speed;
}

/* ------------------------------------------------------------ machines */

/* Machine pos at shaft speed w_shaft, for a column: the largest shaft power
 * it can deliver and absorb there (magnitudes, through its reduction and
 * coupling efficiency), its torque factors and its map row, from one
 * look-up of its full-load torques. */
static hev__em_node node(const hev__powertrain *pt, int32_t pos, double w_shaft) {
  const hev__em *em = &pt->em[pos];
  double wm = em->reduction * w_shaft;
  double mot = hev__em_max_motor_torque(em, wm), gen = hev__em_max_generator_torque(em, wm);
  int turning = fabs(wm) <= em->max_speed_radps * (1.0 + TOL) && w_shaft > 0.0; /* else no power */
  hev__em_node e;
  e.pos = pos;
  e.next = -1;
  e.w_shaft = w_shaft;
  e.cap_motor = turning ? mot * wm * em->coupling_efficiency : 0.0;
  e.cap_gen = turning ? -gen * wm / em->coupling_efficiency : 0.0;
  e.inv_w_shaft = w_shaft > 0.0 ? 1.0 / w_shaft : 0.0;
  e.motor_k = em->shaft_motor_k;
  e.gen_k = em->shaft_gen_k;
  hev__em_row_at_limits(em, wm, mot, gen, &e.row);
  return e;
}

/* node(), once a step: a node is a function of its machine and shaft speed
 * only, and many columns of a step share one (the output machines at the
 * final-drive or wheel speed in every column, P2 in the electric and
 * parallel columns of a gear); the columns point to it. The speed is
 * compared bit for bit (a node at -0 keeps its sign). */
static const hev__em_node *node_at(const hev__powertrain *pt, hev__hybrid_step *hs, int32_t pos, double w_shaft) {
  for (int32_t i = hs->node_first[pos]; i >= 0; i = hs->nodes[i].next)
    if (memcmp(&hs->nodes[i].w_shaft, &w_shaft, sizeof w_shaft) == 0) return &hs->nodes[i];
  /* room for every node_at of a layout: 14 machines a column at most and
   * the series traction parts (hev__hybrid_max_nodes) */
  assert(hs->n_nodes < hs->cap_nodes);
  hev__em_node *e = &hs->nodes[hs->n_nodes];
  *e = node(pt, pos, w_shaft);
  e->next = hs->node_first[pos];
  hs->node_first[pos] = hs->n_nodes++;
  return e;
}

static void op_init(hev__op *op, int32_t mode) {
  memset(op, 0, sizeof *op);
  op->feasible = op->preferred = op->admitted = 1;
  op->mode = mode;
}

/* ------------------------------------------------------------- electric */

/* The machines that drive the wheels in electric and series drive at gear
 * (1-based, 0 = none): output side first (fewer driveline losses), then P2. */
static void traction_nodes(const hev__powertrain *pt, hev__hybrid_step *hs, const hev__availability *a,
                           int32_t gear, hev__column *c) {
  static const int32_t order[] = {HEV_EM_P3F, HEV_EM_P3R, HEV_EM_P4F, HEV_EM_P4R};
  double w_gb = gear > 0 ? hs->w_fd * pt->gb.ratio[gear - 1] : 0.0;
  c->n_trac = 0;
  for (int32_t k = 0; k < 4; k++) {
    int32_t pos = order[k];
    if (!a->j_prop[pos]) continue;
    c->trac[c->n_trac++] = node_at(pt, hs, pos, pos == HEV_EM_P4F || pos == HEV_EM_P4R ? hs->w_wheel : hs->w_fd);
  }
  c->trac_p2 = a->j_prop[HEV_EM_P2] != 0;
  if (c->trac_p2) c->trac[c->n_trac++] = node_at(pt, hs, HEV_EM_P2, w_gb);
  c->gear = gear;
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
    c->spin_ok[c->n_spin] = hev__em_turns(&pt->em[p], wm);
    c->n_spin++;
  }
}

/* ------------------------------------------------------------- parallel */

/* The machines of a gear in parallel mode (input side P2 at the gearbox
 * input, P1 and P0 on the crank; P3 at the final-drive input, P4 at the
 * wheels), and for a split the output side. */
static void par_nodes(const hev__powertrain *pt, hev__hybrid_step *hs, const hev__availability *a, double w_in,
                      double w_ice, hev__column *c) {
  static const int32_t p3[] = {HEV_EM_P3F, HEV_EM_P3R}, p4[] = {HEV_EM_P4F, HEV_EM_P4R};
  c->n_in = c->n_out = 0;
  if (a->j_prop[HEV_EM_P2]) c->in[c->n_in++] = node_at(pt, hs, HEV_EM_P2, w_in);
  if (a->j_prop[HEV_EM_P1]) c->in[c->n_in++] = node_at(pt, hs, HEV_EM_P1, w_ice);
  if (a->j_prop[HEV_EM_P0]) c->in[c->n_in++] = node_at(pt, hs, HEV_EM_P0, w_ice);
  for (int k = 0; k < 2; k++)
    if (a->j_prop[p3[k]]) c->out[c->n_out++] = node_at(pt, hs, p3[k], hs->w_fd);
  c->n_p3 = c->n_out;
  for (int k = 0; k < 2; k++)
    if (a->j_prop[p4[k]]) c->out[c->n_out++] = node_at(pt, hs, p4[k], hs->w_wheel);
}

#define HK_LANES 1
#include "powertrain/column_kernel.h"
#undef HK_LANES

/* ------------------------------------------------------------ at rest */

/* ICE idling with the clutch open while the machines on its shaft charge
 * at the column's levels (a mild hybrid's only way to charge at a
 * standstill): level l of L absorbs l / (L - 1) of what they can take. */
HOT void idle_charge(const hev__powertrain *pt, const hev__column *c, int32_t level, hk_cand_1 *r, hev__op *op) {
  double w = c->w_ice;
  double p_gen = c->n_levels > 1 ? c->p_gen_max * (double)level / (double)(c->n_levels - 1) : 0.0;
  double given[2] = {0, 0};
  spread_1(c->gen, c->n_gen, -p_gen, given, 1.0);
  for (int32_t i = 0; i < c->n_gen; i++) em_set_1(pt, c->gen[i], given[i], r, op);
  ice_put_1(pt, c, w, p_gen / w, p_gen, 0, NULL, r, op);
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
  c->w_in = c->w_ice = c->t_max = c->t_lim = c->t_pref = c->p_max = c->p_gen_max = c->p_drag = 0.0;
  c->slip_factor = 1.0;
  c->inv_w_ice = c->pla_k = c->ring_k = 0.0;
  c->grid_speed = -1;
  c->grid = NULL;
  c->ice_on = kind != HEV__COL_STOP && kind != HEV__COL_ELECTRIC;
  return c;
}

/* ICE speed i of the series and split columns (idle .. rated). */
static double grid_speed(const hev__powertrain *pt, int32_t i) {
  const hev__ice *ice = &pt->ice;
  return ice->idle_speed_radps +
         (ice->rated_speed_radps - ice->idle_speed_radps) * (double)i / (double)(pt->n_ice_speed - 1);
}

/* The ICE at speed w: map row and full-load torque, for a column. */
static void ice_at(const hev__powertrain *pt, double w, hev__column *c) {
  c->w_ice = w;
  c->inv_w_ice = 1.0 / w;
  c->t_max = hev__ice_max_torque(&pt->ice, w);
  c->t_lim = c->t_max * (1.0 + TOL);
  c->t_pref = (1.0 - pt->torque_reserve) * c->t_max;
  c->p_max = c->t_max * w;
  hev__ice_row_at(&pt->ice, w, &c->row);
}

/* Generators on the ICE shaft at speed w (eq. 3: j_ch of P1, P0). */
static void gen_nodes(const hev__powertrain *pt, hev__hybrid_step *hs, const int32_t j_ch[HEV_EM_COUNT], double w,
                      hev__column *c) {
  c->n_gen = 0;
  if (j_ch[HEV_EM_P1]) c->gen[c->n_gen++] = node_at(pt, hs, HEV_EM_P1, w);
  if (j_ch[HEV_EM_P0]) c->gen[c->n_gen++] = node_at(pt, hs, HEV_EM_P0, w);
}

/* A machine of the column beyond its maximum speed makes every candidate of
 * the column infeasible: each candidate puts every machine of its column
 * (em_put, which checks the speed first), and every turning machine (spin). */
static int32_t column_dead(const hev__hybrid_step *hs, const hev__column *c) {
  const hev__em_node *const *lists[4] = {c->in, c->out, c->gen, c->trac};
  const int32_t counts[4] = {c->n_in, c->n_out, c->n_gen, c->n_trac};
  for (int k = 0; k < 4; k++)
    for (int32_t i = 0; i < counts[k]; i++)
      if (!lists[k][i]->row.speed_ok) return 1;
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

/* Machines on the ICE shaft that generate (eq. 3: j_ch of P1, P0), counted
 * without their nodes. */
static int32_t gen_count(const int32_t j_ch[HEV_EM_COUNT]) { return (j_ch[HEV_EM_P1] != 0) + (j_ch[HEV_EM_P0] != 0); }

/* At rest, idling in neutral: the machines on the ICE shaft generate
 * (j_ch of P1 and P0, whatever the modes say). */
static void idle_generators(const hev__powertrain *pt, int32_t j_gen[HEV_EM_COUNT]) {
  memset(j_gen, 0, HEV_EM_COUNT * sizeof *j_gen);
  j_gen[HEV_EM_P1] = pt->layout.has_em[HEV_EM_P1];
  j_gen[HEV_EM_P0] = pt->layout.has_em[HEV_EM_P0];
}

/* The series drive's traction parts of mode, one per gear (none, or each
 * of a P2 machine's), at hs->traction[first ...]: they do not depend on the
 * ICE, and every series column's candidates take theirs (eval_1, plan_v).
 * Returns how many. count_only: only that. */
static int32_t traction_parts(const hev__powertrain *pt, hev__hybrid_step *hs, int32_t mode, int32_t first,
                              int count_only) {
  const hev__availability *a = &pt->avail[mode];
  int32_t lo = 0, hi = 0, k = first; /* 1-based gears lo .. hi, 0 = none */
  if (a->j_prop[HEV_EM_P2]) lo = hs->gear_lo + 1, hi = hs->gear_hi + 1;
  if (count_only) return hi - lo + 1;
  for (int32_t g = lo; g <= hi; g++) {
    hev__column tc = {0}; /* traction_nodes sets what traction_1 reads */
    traction_nodes(pt, hs, a, g, &tc);
    hev__op *op = &hs->traction[k];
    hev__cand *r = &hs->trac_cand[k++];
    hk_cand_1 t;
    cand_init_1(&t, &tc);
    op_init(op, mode);
    traction_1(pt, hs, &tc, 1.0, &t, op);
    memset(r, 0, sizeof *r); /* what a series candidate takes from its traction part */
    r->feasible = t.feasible != 0;
    r->gear = t.gear;
    r->sum_el_W = t.sum_el_W;
  }
  hs->traction_ready = 1; /* one series mode a layout (hev__layout_modes) */
  return k - first;
}

/* ------------------------------------------------------ the ICE's grid */

/* The series and split columns' ICE speeds are the grid's (grid_speed),
 * their levels the same at every step, and so is what a candidate owes to
 * its ICE level alone: the map's fuel (both), the ICE's torque (split),
 * its power and the generators' eq. 1 and limits (series). A row per ICE
 * speed (hev__powertrain.grid) holds the ICE's part of the column (ice_at)
 * and points into tables of the column's levels and the lanes past its end
 * (at most 7; a series column's level k is candidate k * n_tractions +
 * gear). Memory: the rows of both modes, then each mode's tables, array
 * after array (series: fuel, p_ice, gen_el[0], gen_el[1], mech and hull in
 * int32, gen_out; split: fuel, t_ice, hull in int32). */
static int32_t grid_stride(const hev__powertrain *pt) { return (pt->n_ice_power + 7 + 7) / 8 * 8; }

static int grid_has(const hev__powertrain *pt, int32_t split) {
  return pt->hybrid && hev__layout_has_mode(&pt->layout, split ? HEV__PM_SPLIT : HEV__PM_SERIES);
}

/* doubles of one mode's tables (int32 two to a double: series' mech, the
 * hulls, a row's stride each) */
static size_t grid_doubles(const hev__powertrain *pt, int32_t split) {
  size_t n = (size_t)pt->n_ice_speed * (size_t)grid_stride(pt); /* even: the stride is */
  return grid_has(pt, split) ? (split ? 2 * n + n / 2 : 6 * n) : 0;
}

static size_t grid_rows(const hev__powertrain *pt) {
  return (size_t)pt->n_ice_speed * (size_t)(grid_has(pt, 0) + grid_has(pt, 1));
}

size_t hev__hybrid_grid_bytes(const hev__powertrain *pt) {
  return grid_rows(pt) * sizeof(hev__grid_row) + (grid_doubles(pt, 0) + grid_doubles(pt, 1)) * sizeof(double);
}

/* The ICE's part of a column from its grid row: ice_at's fields. */
static void ice_from_grid(const hev__grid_row *g, hev__column *c) {
  c->w_ice = g->ice.w_ice;
  c->inv_w_ice = g->ice.inv_w_ice;
  c->t_max = g->ice.t_max;
  c->t_lim = g->ice.t_lim;
  c->t_pref = g->ice.t_pref;
  c->p_max = g->ice.p_max;
  c->row = g->ice.row;
}

/* Each entry is what the search computed at that level (the plan, and a
 * series column's generators: series_plan_1, split_plan_1's ice_put, slot_1
 * at the column's speed, with the machine nodes of gen_nodes); the lanes
 * give the same bits (test_candidates compares the search with the full
 * evaluation, which computes them afresh). A generator's electric power
 * is taken as the sum it makes from -0, which is x for every x. */
void hev__hybrid_grid_fill(hev__powertrain *pt, void *mem) {
  double n_power_1 = (double)(pt->n_ice_power - 1);
  int32_t S = pt->grid_stride = grid_stride(pt);
  hev__grid_row *row = mem;
  double *t = (double *)(void *)(row + grid_rows(pt));
  for (int32_t split = 0; split < 2; split++) {
    pt->grid[split] = NULL;
    if (!grid_has(pt, split)) continue;
    pt->grid[split] = row;
    size_t n = (size_t)pt->n_ice_speed * (size_t)S;
    double *fuel = t, *t_ice = t + n, *p_ice = t + n, *el0 = t + 2 * n, *el1 = t + 3 * n;
    double *gen_out = t + 5 * n; /* series: the power the generators give the bus, -(gen_el[0] + gen_el[1]) */
    int32_t *mech = (int32_t *)(void *)(t + 4 * n), *hull = split ? (int32_t *)(void *)(t + 2 * n) : mech + n;
    t += grid_doubles(pt, split);
    for (int32_t i = 0; i < pt->n_ice_speed; i++, row++) {
      size_t at = (size_t)i * (size_t)S;
      hev__column c;
      memset(&c, 0, sizeof c);
      ice_at(pt, grid_speed(pt, i), &c);
      memset(row, 0, sizeof *row);
      row->ice = c;
      row->fuel = fuel + at;
      if (split) {
        row->t_ice = t_ice + at;
        row->hull = hull + at;
      } else {
        row->p_ice = p_ice + at;
        row->gen_el[0] = el0 + at;
        row->gen_el[1] = el1 + at;
        row->mech = mech + at;
        row->hull = hull + at;
        row->gen_out = gen_out + at;
      }
      hev__em_node nodes[2];
      hev__hybrid_step hs; /* the generators' nodes, as a step's */
      memset(&hs, 0, sizeof hs);
      for (int32_t p = 0; p < HEV_EM_COUNT; p++) hs.node_first[p] = -1;
      hs.nodes = nodes;
      hs.cap_nodes = 2;
      if (!split) {
        gen_nodes(pt, &hs, pt->avail[HEV__PM_SERIES].j_ch, c.w_ice, &c);
        for (int32_t k = 0; k < c.n_gen; k++) row->gen[k] = *c.gen[k];
        row->ice.n_gen = c.n_gen;
      }
      hk_shape sh = hev__shape_of(&c, HEV__COL_SERIES);
      for (int32_t k = 0; k < S; k++) {
        hk_cand_1 r;
        cand_init_1(&r, &c);
        if (split) {
          double T = c.t_max * ((double)k / n_power_1);
          ice_put_1(pt, &c, c.w_ice, T, T * c.w_ice, 0, NULL, &r, NULL);
          fuel[at + k] = r.fuel_map_g_per_s;
          t_ice[at + k] = T;
          continue;
        }
        hk_plan_1 pl;
        series_plan_1(pt, &c, sh, c.t_max * c.w_ice * ((double)k / n_power_1), NULL, &pl, &r, NULL);
        double el[2] = {0.0, 0.0};
        for (int32_t s = 0; s < n_slots_1(sh); s++) {
          r.sum_el_W = -0.0;
          slot_1(pt, &c, sh, s, &pl, &r, NULL);
          el[s] = r.sum_el_W;
        }
        fuel[at + k] = r.fuel_map_g_per_s;
        p_ice[at + k] = r.ice_power_W;
        el0[at + k] = el[0];
        el1[at + k] = el[1];
        mech[at + k] = (r.feasible != 0) | (r.preferred != 0) << 1;
      }
      if (split) { /* over the column's levels (its candidates), for hev__hybrid_column_beyond */
        row->n_hull = hev__lower_hull(t_ice + at, fuel + at, pt->n_ice_power, hull + at);
      } else if (pt->n_ice_power <= HEV__MAX_ICE_LEVELS) {
        /* over its feasible levels by the generated power, if that rises with the level */
        double x[HEV__MAX_ICE_LEVELS], y[HEV__MAX_ICE_LEVELS];
        int32_t idx[HEV__MAX_ICE_LEVELS], nf = 0, rising = 1;
        for (int32_t k = 0; k < pt->n_ice_power; k++) {
          gen_out[at + k] = -(el0[at + k] + el1[at + k]);
          if (!(mech[at + k] & 1)) continue;
          x[nf] = gen_out[at + k];
          y[nf] = fuel[at + k];
          idx[nf] = k;
          rising &= nf == 0 || x[nf] > x[nf - 1];
          nf++;
        }
        int32_t m = rising && nf > 0 ? hev__lower_hull(x, y, nf, hull + at) : 0;
        for (int32_t v = 0; v < m; v++) hull[at + v] = idx[hull[at + v]]; /* the levels themselves */
        row->n_hull = m;
      }
    }
  }
}

/* The grid's row of a series or split column (NULL: none, look it up). */
static const hev__grid_row *grid_row(const hev__powertrain *pt, int32_t split, int32_t i) {
  return pt->grid[split] && i >= 0 ? &pt->grid[split][i] : NULL;
}

const hev__grid_row *hev__hybrid_slim_row(const hev__powertrain *pt, const hev__column *c) {
  if (c->kind == HEV__COL_SPLIT) return grid_row(pt, 1, c->grid_speed);
  if (c->kind == HEV__COL_SERIES && c->n_tractions == 1) return grid_row(pt, 0, c->grid_speed);
  return NULL;
}

/* Candidate l of a record: its flags (mech), terminal power, map fuel and
 * ICE power; a slim record's fuel and ICE power from its grid row g (the
 * split's ICE power as split_plan makes it, T w_ice). */
typedef struct recorded {
  int32_t mech;
  double battery_power_W, fuel_map_g_per_s, ice_power_W;
} recorded;

static recorded recorded_at(const hev__column *c, const hev__cand_record *rec, const hev__grid_row *g, int32_t l) {
  recorded x;
  int32_t k = l / 4, q = l % 4;
  if (rec->slim) {
    x.mech = rec->slim[k].mech[q];
    x.battery_power_W = rec->slim[k].battery_power_W[q];
    x.fuel_map_g_per_s = g->fuel[l];
    x.ice_power_W = c->kind == HEV__COL_SPLIT ? g->t_ice[l] * c->w_ice : g->p_ice[l];
  } else {
    x.mech = rec->blocks[k].mech[q];
    x.battery_power_W = rec->blocks[k].battery_power_W[q];
    x.fuel_map_g_per_s = rec->blocks[k].fuel_map_g_per_s[q];
    x.ice_power_W = rec->blocks[k].ice_power_W[q];
  }
  return x;
}

/* Column c of the step's outline in full: what depends on its speeds (the
 * ICE's map row and full load, its machines' nodes, a split's planetary
 * machine), from the outline's kind, mode, gear and speeds alone. */
static void deepen(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *c) {
  const hev__ice *ice = &pt->ice;
  const hev__availability *a = &pt->avail[c->mode];
  switch (c->kind) {
  case HEV__COL_IDLE: {
    int32_t j_gen[HEV_EM_COUNT];
    idle_generators(pt, j_gen);
    ice_at(pt, ice->idle_speed_radps, c);
    gen_nodes(pt, hs, j_gen, c->w_ice, c);
    c->p_gen_max = 0.0;
    for (int32_t i = 0; i < c->n_gen; i++) c->p_gen_max += c->gen[i]->cap_gen;
    if (hs->idle_fit) c->p_gen_max = hev__fmin(c->p_gen_max, hev__fmax(0.0, hs->idle_p_gen_W));
    break;
  }
  case HEV__COL_ELECTRIC:
    traction_nodes(pt, hs, a, c->gear, c);
    spin_nodes(pt, hs, a, c);
    break;
  case HEV__COL_PARALLEL:
  case HEV__COL_OVERRUN:
    ice_at(pt, c->w_ice, c);
    c->slip_factor = c->w_in / c->w_ice;
    par_nodes(pt, hs, a, c->w_in, c->w_ice, c);
    if (c->kind == HEV__COL_OVERRUN) c->p_drag = hev__ice_drag_torque(ice, c->w_in) * c->w_in;
    break;
  case HEV__COL_SERIES:
    if (!hs->traction_ready) traction_parts(pt, hs, c->mode, c->first_traction, 0);
    c->grid = grid_row(pt, 0, c->grid_speed);
    if (c->grid) { /* the ICE and its generators at the grid's speed */
      ice_from_grid(c->grid, c);
      c->n_gen = c->grid->ice.n_gen;
      for (int32_t k = 0; k < c->n_gen; k++) c->gen[k] = &c->grid->gen[k];
    } else {
      ice_at(pt, c->w_ice, c);
      gen_nodes(pt, hs, a->j_ch, c->w_ice, c);
    }
    break;
  case HEV__COL_SPLIT:
    c->grid = grid_row(pt, 1, c->grid_speed);
    if (c->grid)
      ice_from_grid(c->grid, c);
    else
      ice_at(pt, c->w_ice, c);
    par_nodes(pt, hs, a, 0.0, 0.0, c); /* the output machines on the ring and the wheels */
    /* eq. 6: the planetary machine's speed is fixed by the ICE's and the
     * ring's; eq. 5 is linear in the ICE torque */
    double w_pla;
    hev__split_factors(pt, c->w_ice, hs->w_fd, &w_pla, &c->pla_k, &c->ring_k);
    hev__em_row_at(&pt->em[HEV_EM_P2_PLA], w_pla, &c->pla_row);
    break;
  default: break; /* at rest with the ICE stopped: nothing turns */
  }
  c->outline = 0;
  c->dead = column_dead(hs, c);
}

int32_t hev__hybrid_columns_at(const hev__powertrain *pt, const hev__demand *d, double soc, double dt,
                               double ice_fuel_factor, hev__hybrid_step *hs, hev__column *cols, int32_t deep) {
  if (deep >= 0) {
    /* one column after the step's outline: its shared part is in hs already */
    assert(memcmp(&hs->demand, d, sizeof *d) == 0 && deep < hs->n_cols);
    deepen(pt, hs, &cols[deep]);
    return hs->n_cols;
  }
  int32_t n = 0;
  const hev__ice *ice = &pt->ice;
  int full = deep == HEV__LAYOUT_FULL;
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
  for (int32_t g = 0; g < pt->gb.n_gears; g++)
    hs->p_gb_in_W[g] = hev__engine_side_power(hs->p_fd_in_W, pt->gb.efficiency);
  hev__gear_span(pt, hs->w_fd, hs->p_gb_in_W[0], &hs->gear_lo, &hs->gear_hi);
  hs->n_traction = 0;
  hs->traction_ready = 0;
  hs->n_nodes = 0;
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) hs->node_first[p] = -1;
  /* The outline: every column's kind, mode, gear, speeds, levels and ICE
   * state; deepen() adds the rest (full: to every column). */
  int moving = d->speed_mps > 0.0;
  /* At rest: stop-start, or idling with the clutch open while the machines
   * on the ICE shaft charge; series and split modes below can also charge
   * (the ring locked by the brakes for a split). */
  if (!moving) {
    column(cols, &n, HEV__COL_STOP, HEV__PM_ELECTRIC);
    /* idling with the clutch open, the ICE drives only the machines on its
     * shaft: decoupled from the wheels, the series path */
    hev__column *c = column(cols, &n, HEV__COL_IDLE, HEV__PM_SERIES);
    int32_t j_gen[HEV_EM_COUNT];
    idle_generators(pt, j_gen);
    c->w_ice = ice->idle_speed_radps;
    c->n_gen = gen_count(j_gen);
    c->n_levels = c->n_gen > 0 ? HEV__HYBRID_REGEN_LEVELS : 1;
  }
  for (int32_t mi = 0; mi < pt->layout.n_modes; mi++) {
    int32_t mode = pt->layout.modes[mi];
    const hev__availability *a = &pt->avail[mode];
    if (mode == HEV__PM_ELECTRIC) {
      if (!moving) continue; /* at rest: the columns above */
      int32_t lo = 0, hi = 0; /* 1-based gears of a P2 machine, 0 = none */
      if (a->j_prop[HEV_EM_P2]) lo = hs->gear_lo + 1, hi = hs->gear_hi + 1;
      for (int32_t g = lo; g <= hi; g++) {
        hev__column *c = column(cols, &n, HEV__COL_ELECTRIC, mode);
        c->gear = g;
        c->n_levels = d->power_W < 0.0 ? HEV__HYBRID_REGEN_LEVELS : 1;
      }
      continue;
    }
    if (mode == HEV__PM_PARALLEL) {
      if (!moving) continue;
      for (int32_t g = hs->gear_lo; g <= hs->gear_hi; g++) {
        double w_in = hs->w_fd * pt->gb.ratio[g];
        if (!hev__gear_in_window(pt, g, w_in)) continue;
        /* braking: overrun, unless nothing of that was feasible (then the
         * ICE's power grid as in traction, the brakes taking the rest) */
        int traction = d->power_W >= 0.0 || hs->braking_ice_power;
        hev__column *c = column(cols, &n, traction ? HEV__COL_PARALLEL : HEV__COL_OVERRUN, mode);
        c->gear = g + 1;
        c->w_in = w_in;
        c->slip = hev__gear_slips(pt, g, w_in);
        c->w_ice = hev__gear_ice_speed(pt, g, w_in);
        if (traction) {
          c->n_levels = pt->n_ice_power;
        } else {
          /* Braking in gear: the ICE idles at zero power or is dragged with
           * fuel cut off; the machines regenerate at some levels, the brakes
           * take the rest. */
          c->fuel_cut_ok = w_in >= pt->cutoff_radps && g > 0;
          c->n_levels = HEV__HYBRID_REGEN_LEVELS * (c->fuel_cut_ok ? 2 : 1);
        }
      }
      continue;
    }
    /* series and split: the ICE speed is free (idle .. rated) */
    int32_t first_trac = hs->n_traction;
    if (mode == HEV__PM_SERIES) {
      /* The traction part does not depend on the ICE: one per gear,
       * computed with the columns in full, or by the first series column
       * deepened after an outline. */
      hs->n_traction += traction_parts(pt, hs, mode, first_trac, !full);
    }
    for (int32_t i = 0; i < pt->n_ice_speed; i++) {
      hev__column *c = column(cols, &n, mode == HEV__PM_SERIES ? HEV__COL_SERIES : HEV__COL_SPLIT, mode);
      c->w_ice = grid_speed(pt, i);
      c->grid_speed = i;
      if (mode == HEV__PM_SERIES) {
        c->n_gen = gen_count(a->j_ch);
        c->first_traction = first_trac;
        c->n_tractions = hs->n_traction - first_trac;
        c->n_levels = pt->n_ice_power * c->n_tractions;
      } else {
        c->n_levels = pt->n_ice_power;
      }
    }
  }
  hs->n_cols = n;
  for (int32_t i = 0; i < n; i++) {
    cols[i].outline = 1;
    cols[i].dead = 0; /* an outline's: from the step's memo */
    cols[i].fuel_factor = ice_fuel_factor;
    if (full) deepen(pt, hs, &cols[i]);
  }
  return n;
}

int32_t hev__hybrid_columns(const hev__powertrain *pt, const hev__demand *d, double soc, double dt,
                            double ice_fuel_factor, hev__hybrid_step *hs, hev__column *cols) {
  return hev__hybrid_columns_at(pt, d, soc, dt, ice_fuel_factor, hs, cols, HEV__LAYOUT_FULL);
}

/* One candidate of column c (whose kind is `kind`) in one lane: r always,
 * op when not NULL. */
HOT void eval_1(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, int32_t kind,
                int32_t level, hk_cand_1 *r, hev__op *op) {
  double n_power_1 = (double)(pt->n_ice_power - 1);
  hk_shape sh = hev__shape_of(c, kind);
  hk_plan_1 pl;
  cand_init_1(r, c);
  if (kind == HEV__COL_SERIES) {
    int32_t k = level / c->n_tractions, g = c->first_traction + level % c->n_tractions;
    const hev__cand *t = &hs->trac_cand[g]; /* the gear's traction part, computed once per step */
    if (op) *op = hs->traction[g];
    r->feasible = t->feasible != 0;
    r->gear = t->gear;
    r->sum_el_W = t->sum_el_W;
    /* the search takes the map's fuel from the grid's table, the full
     * evaluation (op) looks it up: test_candidates compares the two */
    series_plan_1(pt, c, sh, c->t_max * c->w_ice * ((double)k / n_power_1), c->grid && !op ? c->grid->fuel + k : NULL,
                  &pl, r, op);
  } else {
    if (op) op_init(op, c->mode);
    switch (kind) {
    case HEV__COL_STOP: break;
    case HEV__COL_IDLE: idle_charge(pt, c, level, r, op); break;
    case HEV__COL_ELECTRIC:
      traction_1(pt, hs, c, c->n_levels > 1 ? 1.0 - (double)level / (double)(c->n_levels - 1) : 1.0, r, op);
      spin_1(c, r, op);
      break;
    case HEV__COL_PARALLEL:
      parallel_plan_1(pt, hs, c, sh, c->p_max * (double)level / n_power_1, 0, 1.0, &pl, r, op);
      break;
    case HEV__COL_OVERRUN: {
      int32_t l = c->fuel_cut_ok ? level / 2 : level;
      int cut = c->fuel_cut_ok && level % 2;
      parallel_plan_1(pt, hs, c, sh, cut ? c->p_drag : 0.0, cut,
                      1.0 - (double)l / (double)(HEV__HYBRID_REGEN_LEVELS - 1), &pl, r, op);
      break;
    }
    case HEV__COL_SPLIT:
      split_plan_1(pt, hs, c, sh, c->t_max * ((double)level / n_power_1),
                   c->grid && !op ? c->grid->fuel + level : NULL, &pl, r, op);
      break;
    default: r->feasible = 0; break;
    }
  }
  /* the search (op NULL) reads nothing else of an infeasible candidate:
   * its machines are left out */
  if (hev__planned(kind) && (op || r->feasible))
    for (int32_t s = 0; s < n_slots_1(sh); s++) slot_1(pt, c, sh, s, &pl, r, op);
  bus_1(pt, hs, r);
}

void hev__hybrid_eval(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, int32_t level,
                      hev__op *op) {
  hev__hybrid_eval_kept(pt, hs, c, level, op, NULL);
}

void hev__hybrid_eval_kept(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, int32_t level,
                           hev__op *op, hev__op_record *rec) {
  assert(!c->outline); /* an outline has no machines to cost */
  hk_cand_1 r;
  eval_1(pt, hs, c, c->kind, level, &r, op);
  if (rec) { /* eval_1 reads nothing of the battery's state, nor the fuel factor but for fuel_g_per_s */
    rec->op = *op;
    rec->fuel_map_g_per_s = r.fuel_map_g_per_s;
    rec->ice_power_W = r.ice_power_W;
    rec->sum_el_W = r.sum_el_W;
    rec->battery_power_W = r.battery_power_W;
    rec->feasible = r.feasible;
    rec->preferred = r.preferred;
    rec->ice_on = r.ice_on;
    rec->gear = r.gear;
  }
  battery_1(pt, hs, &r, op);
}

void hev__hybrid_eval_replay(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                             const hev__op_record *rec, hev__op *op) {
  assert(c->fuel_factor > 0.0 && c->fuel_factor < INFINITY);
  hk_cand_1 r;
  *op = rec->op;
  r.feasible = rec->feasible;
  r.preferred = rec->preferred;
  r.ice_on = rec->ice_on;
  r.gear = rec->gear;
  r.fuel_map_g_per_s = rec->fuel_map_g_per_s;
  /* ice_put's SEL(fuel_cut, 0, factor * map) with the cut's map fuel 0: a
   * finite factor > 0 gives the same bits */
  r.fuel_g_per_s = c->fuel_factor * rec->fuel_map_g_per_s;
  r.ice_power_W = rec->ice_power_W;
  r.sum_el_W = rec->sum_el_W;
  r.battery_power_W = rec->battery_power_W;
  r.battery_chem_W = 0.0;
  battery_1(pt, hs, &r, op);
}

int hev__hybrid_idle_top(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *cols, int32_t n_cols,
                         double p_gen_W, double *battery_W, double *cap_W) {
  hev__column *c = NULL;
  for (int32_t i = 0; i < n_cols && !c; i++)
    if (cols[i].kind == HEV__COL_IDLE && cols[i].n_levels > 1) c = &cols[i];
  if (!c) return 0;
  int32_t fit = hs->idle_fit;
  double fit_W = hs->idle_p_gen_W;
  hs->idle_fit = 0;
  deepen(pt, hs, c); /* the machines' nodes are the step's: found again, not added */
  *cap_W = c->p_gen_max;
  hs->idle_fit = 1;
  hs->idle_p_gen_W = p_gen_W;
  deepen(pt, hs, c);
  hev__op op;
  hev__hybrid_eval(pt, hs, c, c->n_levels - 1, &op);
  *battery_W = op.battery_power_W;
  hs->idle_fit = fit;
  hs->idle_p_gen_W = fit_W;
  return 1;
}

void hev__hybrid_deepen(const hev__powertrain *pt, hev__hybrid_step *hs, hev__column *c) {
  if (c->outline) deepen(pt, hs, c);
}

/* A power split's floor over the column's levels: the grid row's hull of
 * (T_ICE, fuel) at the slope s/LHV a / factor (split_floor in
 * column_lanes.h, for the whole column). */
static int split_beyond(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                        const hev__cost_bound *bound) {
  const hev__grid_row *g = grid_row(pt, 1, c->grid_speed);
  if (!g || g->n_hull < 1) return 0;
  double s = bound->s_per_lhv, factor = c->fuel_factor, w_pla, pla_k, ring_k;
  hev__split_factors(pt, c->w_ice, hs->w_fd, &w_pla, &pla_k, &ring_k);
  double k_pla = w_pla * pla_k, a = ring_k - k_pla;
  double least = factor * hev__hull_least(g->t_ice, g->fuel, g->hull, g->n_hull, s * a / factor);
  double fixed = hs->dcdc_hv_W + pt->eps.hv_aux_W, t_top = g->t_ice[pt->n_ice_power - 1];
  double mag = factor * g->fuel[pt->n_ice_power - 1] + s * (fabs(fixed) + fabs(hs->p_fd_in_W) +
                                                           (fabs(k_pla) + fabs(ring_k) + fabs(a)) * fabs(t_top));
  double tol = 1e-12 * (fabs(bound->cost) + mag) + s * 2e-6 / pt->fd.efficiency;
  return (least + s * (fixed + hs->p_fd_in_W)) - bound->cost > tol;
}

/* A series candidate's terminal power is its traction part's machines, its
 * generators' (the grid row's: gen_out given to the bus) and the fixed
 * loads, exactly: its cost is at least factor F_k - s gen_out_k plus s (the
 * fixed loads + the least feasible traction part), the first from the
 * row's hull over its feasible levels. */
static int series_beyond(const hev__powertrain *pt, hev__hybrid_step *hs, const hev__column *c,
                         const hev__cost_bound *bound) {
  const hev__grid_row *g = grid_row(pt, 0, c->grid_speed);
  if (!g || g->n_hull < 1) return 0;
  if (!hs->traction_ready) traction_parts(pt, hs, c->mode, c->first_traction, 0); /* an outline counts them only */
  double trac = INFINITY, trac_mag = 0.0;
  for (int32_t t = 0; t < c->n_tractions; t++) {
    const hev__cand *tc = &hs->trac_cand[c->first_traction + t];
    if (tc->feasible && tc->sum_el_W < trac) trac = tc->sum_el_W;
    if (tc->feasible && fabs(tc->sum_el_W) > trac_mag) trac_mag = fabs(tc->sum_el_W);
  }
  if (trac == INFINITY) return 1; /* no traction part is feasible: no candidate is */
  double s = bound->s_per_lhv, factor = c->fuel_factor, fixed = hs->dcdc_hv_W + pt->eps.hv_aux_W;
  double least = factor * hev__hull_least(g->gen_out, g->fuel, g->hull, g->n_hull, s / factor);
  int32_t top = g->hull[g->n_hull - 1];
  double mag = factor * g->fuel[top] + s * (fabs(g->gen_out[top]) + trac_mag + fabs(fixed));
  return (least + s * (fixed + trac)) - bound->cost > 1e-12 * (fabs(bound->cost) + mag);
}

/* A parallel column in gear without a slipping clutch or machines past the
 * gearbox (hev__hybrid_column_beyond): the ICE map row's floor of fuel -
 * s/LHV w T over its torques, plus s/LHV (fixed + p_gb_in). */
static int parallel_beyond(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                           const hev__cost_bound *bound) {
  static const int32_t downstream[] = {HEV_EM_P3F, HEV_EM_P3R, HEV_EM_P4F, HEV_EM_P4R};
  if (c->slip || c->gear < 1) return 0;
  for (int k = 0; k < 4; k++)
    if (pt->avail[c->mode].j_prop[downstream[k]]) return 0;
  const hev__ice *ice = &pt->ice;
  hev__ice_row row = c->row;
  if (c->outline) hev__ice_row_at(ice, c->w_ice, &row); /* an outline has no ICE row */
  double s = bound->s_per_lhv, factor = c->fuel_factor, lambda = s * c->w_ice, m = lambda / factor;
  /* the two rows' hulls mixed as the row mixes them (the least of a sum is
   * at least the sum of the leasts), and below torque0 the Willans line,
   * whose least over [0, torque0] is at an end (torque0's value is the
   * map's at node 0) */
  double least =
      factor * ((1.0 - row.a) * hev__ice_row_floor(ice, row.i, m) + row.a * hev__ice_row_floor(ice, row.i + 1, m));
  if (ice->torque0_Nm > 0.0) {
    double f0 = row.drag_Nm < 0.0 ? row.fuel_lo_g_per_s * (0.0 - row.drag_Nm) / row.willans_span_Nm : 0.0;
    if (factor * f0 < least) least = factor * f0;
  }
  int32_t last = ice->n_torque - 1;
  double fixed = hs->dcdc_hv_W + pt->eps.hv_aux_W, p_gb = hs->p_gb_in_W[c->gear - 1];
  double top = ice->torque0_Nm + last * ice->dtorque_Nm, f_top = row.lo[last] > row.hi[last] ? row.lo[last] : row.hi[last];
  double slack = s * 2e-6 / (pt->fd.efficiency * pt->gb.efficiency); /* output_side's 1e-6 W at the wheels */
  double tol = 1e-12 * (fabs(bound->cost) + factor * f_top + lambda * fabs(top) + s * (fabs(fixed) + fabs(p_gb))) + slack;
  return (least + s * (fixed + p_gb)) - bound->cost > tol;
}

int hev__hybrid_column_beyond(const hev__powertrain *pt, hev__hybrid_step *hs, const hev__column *c,
                              const hev__cost_bound *bound) {
  double s = bound ? bound->s_per_lhv : -1.0, factor = c->fuel_factor;
  if (!(s >= 0.0) || !isfinite(bound->cost) || !(factor > 0.0 && factor < INFINITY)) return 0;
  const int32_t *j_prop = pt->avail[c->mode].j_prop;
  switch (c->kind) {
  case HEV__COL_PARALLEL: return parallel_beyond(pt, hs, c, bound);
  case HEV__COL_SERIES: return series_beyond(pt, hs, c, bound);
  case HEV__COL_SPLIT: /* without machines at the wheels (split_floor) */
    return !j_prop[HEV_EM_P4F] && !j_prop[HEV_EM_P4R] && split_beyond(pt, hs, c, bound);
  default: return 0;
  }
}

int hev__hybrid_lanes_supported(int32_t lanes) {
  switch (lanes) {
  case 1: return 1;
#if HEVSIM_HAVE_AVX2
  case 4: return __builtin_cpu_supports("avx2");
#endif
#if HEVSIM_HAVE_AVX512
  case 8:
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
#endif
  default: return 0;
  }
}

/* Eight lanes only where they were measured faster than four: AMD's
 * family 1Ah (Zen 5), whose 512-bit units are full width. On family 19h
 * (Zen 4) a 512-bit operation takes two 256-bit halves and eight lanes
 * were slower; other processors with AVX-512 were not measured, and some
 * lower their clock for it (docs/performance.md). */
static int wide_lanes_pay(void) {
#if HEVSIM_HAVE_AVX512
  unsigned eax, ebx, ecx, edx;
  if (!__get_cpuid(0, &eax, &ebx, &ecx, &edx)) return 0;
  int amd = ebx == 0x68747541u && edx == 0x69746e65u && ecx == 0x444d4163u; /* "AuthenticAMD" */
  if (!amd || !__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return 0;
  unsigned family = (eax >> 8) & 0xFu;
  if (family == 0xFu) family += (eax >> 20) & 0xFFu;
  return family >= 0x1Au;
#else
  return 0;
#endif
}

int32_t hev__hybrid_lanes_available(void) {
  if (hev__hybrid_lanes_supported(8) && wide_lanes_pay()) return 8;
  if (hev__hybrid_lanes_supported(4)) return 4;
  return 1;
}

size_t hev__hybrid_lane_bytes(const hev__powertrain *pt) {
  size_t bytes = 0;
#if HEVSIM_HAVE_AVX2
  if (pt->lanes > 1 && hev__hybrid_lanes_supported(4)) bytes = hev__hybrid_lane_bytes_avx2(pt);
#endif
#if HEVSIM_HAVE_AVX512
  if (pt->lanes > 1 && hev__hybrid_lanes_supported(8)) {
    size_t b8 = hev__hybrid_lane_bytes_avx512(pt);
    if (b8 > bytes) bytes = b8;
  }
#endif
  (void)pt;
  return bytes;
}

/* The scalar search: one loop per kind, so that each is compiled with its
 * kind fixed. */
#define SCALAR_LOOP(KIND)                       \
  case KIND:                                    \
    for (int32_t l = 0; l < n; l++) {           \
      hk_cand_1 r;                              \
      eval_1(pt, hs, c, KIND, l, &r, NULL);     \
      out->feasible[l] = r.feasible != 0;       \
      out->preferred[l] = r.preferred != 0;     \
      out->mech[l] = out->feasible[l] | out->preferred[l] << 1; \
      out->fuel_map_g_per_s[l] = r.fuel_map_g_per_s; \
      out->gear[l] = r.gear;                    \
      out->fuel_g_per_s[l] = r.fuel_g_per_s;    \
      out->ice_power_W[l] = r.ice_power_W;      \
      out->battery_power_W[l] = r.battery_power_W; \
    }                                           \
    break

int hev__hybrid_eval_column(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                            const hev__cost_bound *bound, const hev__cand_soa *out) {
  int32_t n = c->n_levels, kind = c->kind;
  assert(!c->outline); /* an outline has no machines to cost */
  if (c->dead) { /* every candidate infeasible, known from the column (column_dead) */
    for (int32_t l = 0; l < n; l++) out->feasible[l] = out->preferred[l] = out->mech[l] = 0;
    return 0;
  }
#if HEVSIM_HAVE_AVX512
  if (pt->lanes == 8 && out->lanes) {
    int lanes = hev__hybrid_eval_column_avx512(pt, hs, c, bound, out);
    if (lanes) return lanes - 1;
  }
#endif
#if HEVSIM_HAVE_AVX2
  int lanes = pt->lanes == 4 && out->lanes ? hev__hybrid_eval_column_avx2(pt, hs, c, bound, out) : 0;
  if (lanes) return lanes - 1;
#endif
  (void)bound; /* the scalar code costs every candidate */
  switch (kind) {
    SCALAR_LOOP(HEV__COL_STOP);
    SCALAR_LOOP(HEV__COL_IDLE);
    SCALAR_LOOP(HEV__COL_ELECTRIC);
    SCALAR_LOOP(HEV__COL_PARALLEL);
    SCALAR_LOOP(HEV__COL_OVERRUN);
    SCALAR_LOOP(HEV__COL_SERIES);
    SCALAR_LOOP(HEV__COL_SPLIT);
  default:
    for (int32_t l = 0; l < n; l++) out->feasible[l] = out->preferred[l] = out->mech[l] = 0;
    return 0;
  }
  /* The battery for the whole column in a loop of its own: its square root
   * and division then overlap from one candidate to the next. */
  for (int32_t l = 0; l < n; l++) {
    if (!out->feasible[l]) { /* already out: the optimiser reads nothing else of it */
      out->preferred[l] = 0;
      continue;
    }
    hk_cand_1 r;
    r.feasible = 1;
    r.preferred = out->preferred[l] != 0;
    r.battery_power_W = out->battery_power_W[l];
    battery_1(pt, hs, &r, NULL);
    out->battery_chem_W[l] = r.battery_chem_W;
    out->feasible[l] = r.feasible != 0;
    out->preferred[l] = r.preferred != 0;
  }
  return 1; /* not counted: the scalar search is the fallback, not the fast path */
}

void hev__hybrid_replay_level(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                              const hev__cand_record *rec, int32_t level, hev__cand *out) {
  recorded x = recorded_at(c, rec, rec->slim ? hev__hybrid_slim_row(pt, c) : NULL, level);
  int32_t m = x.mech;
  memset(out, 0, sizeof *out);
  out->gear = m >> 2;
  out->fuel_g_per_s = c->fuel_factor * x.fuel_map_g_per_s;
  out->ice_power_W = x.ice_power_W;
  out->battery_power_W = x.battery_power_W;
  if (!(m & 1)) return;
  hk_cand_1 r; /* as hev__hybrid_replay_column */
  r.feasible = 1;
  r.preferred = (m & 2) != 0;
  r.battery_power_W = out->battery_power_W;
  battery_1(pt, hs, &r, NULL);
  out->battery_chem_W = r.battery_chem_W;
  out->feasible = r.feasible != 0;
  out->preferred = r.preferred != 0;
}

int hev__hybrid_replay_column(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                              const hev__cand_record *rec, const hev__cost_bound *bound, const hev__cand_soa *out) {
#if HEVSIM_HAVE_AVX2
  int lanes = pt->lanes >= 4 ? hev__hybrid_replay_column_avx2(pt, hs, c, rec, bound, out) : 0;
  if (lanes) return lanes - 1;
#endif
  int any = 0;
  const hev__grid_row *g = rec->slim ? hev__hybrid_slim_row(pt, c) : NULL;
  for (int32_t l = 0; l < rec->n_levels; l++) { /* the battery as in hev__hybrid_eval_column */
    recorded x = recorded_at(c, rec, g, l);
    int32_t m = x.mech;
    double bp = x.battery_power_W;
    out->mech[l] = m & 3;
    out->gear[l] = m >> 2;
    out->fuel_map_g_per_s[l] = x.fuel_map_g_per_s;
    out->fuel_g_per_s[l] = c->fuel_factor * x.fuel_map_g_per_s;
    out->ice_power_W[l] = x.ice_power_W;
    out->battery_power_W[l] = bp;
    if (!(m & 1) || hev__replay_beyond(bound, out->fuel_g_per_s[l], bp)) {
      out->feasible[l] = out->preferred[l] = 0;
      out->battery_chem_W[l] = 0.0;
      continue;
    }
    hk_cand_1 r;
    r.feasible = 1;
    r.preferred = (m & 2) != 0;
    r.battery_power_W = bp;
    battery_1(pt, hs, &r, NULL);
    out->battery_chem_W[l] = r.battery_chem_W;
    out->feasible[l] = r.feasible != 0;
    out->preferred[l] = r.preferred != 0;
    any |= out->feasible[l];
  }
  return any;
}
