/* The cost of a hybrid's candidates (eqs. 1-7, A7-A12), written once over
 * lanes: HK_LANES 1 in hybrid.c (the full evaluation of one candidate, with
 * its details in op, and the search where no lanes are built) and
 * HK_LANES HEV__LANES in column_lanes.h (a column's candidates four or
 * eight at a time, nothing but what the optimiser needs). A branch of the scalar
 * model that depends on the candidate is a select here: both sides are
 * computed and the lane keeps the one the scalar code takes, so every lane
 * has the bits of the scalar evaluation (tests/unit/test_candidates.c).
 * Branches on the column (its machines, its gear, a slipping clutch) stay
 * branches.
 *
 *   V  lane of doubles     M  lane mask (true / false per lane)     I  lane of int32
 *   LT(a, b) .. EQ(a, b), NE (ordered)  masks    AND, ANDNOT (a and not b), OR
 *   MAX(a, b)  a > b ? a : b         MIN(a, b)  a < b ? a : b   (exactly, NaN too)
 *   SEL(m, a, b)  m ? a : b        SPLAT(x)  x in every lane    ANY(m)  some lane true
 *   PICK(m, a, b)  SEL(m, a, b), computing a only if some lane takes it and
 *                  b only if some lane takes it (for a side that divides:
 *                  the divider is what limits the search, docs/performance.md)
 *
 * Internal. SPDX-License-Identifier: BSD-3-Clause */

#ifndef HEV_POWERTRAIN_COLUMN_KERNEL_SHARED
#define HEV_POWERTRAIN_COLUMN_KERNEL_SHARED
/* The model code of a candidate computes what the optimiser needs and, in
 * its one-lane form and only when op is not NULL, the details of the
 * candidate into op. The search costs with op = NULL, the chosen candidate
 * is evaluated again with op: one source, so the chosen operating point is
 * exactly the one that was costed. HOT functions are inlined into every
 * use so that the op = NULL version loses every detail store. */
#if defined(__GNUC__) || defined(__clang__)
#define HOT static inline __attribute__((always_inline))
#else
#define HOT static inline
#endif

/* The kinds whose candidates are a plan and its slots (below). */
static inline int hev__planned(int32_t kind) {
  return kind == HEV__COL_PARALLEL || kind == HEV__COL_OVERRUN || kind == HEV__COL_SERIES || kind == HEV__COL_SPLIT;
}

/* The shape of a planned column: its kind and how many machines it has
 * where. The kernel reads the counts from here, not from the column, so
 * that the search can be compiled for one shape with constants (its loops
 * over the machines unrolled, column_lanes.h) and the same code serves
 * every shape with the column's values. */
typedef struct hk_shape {
  int32_t kind;         /* enum hev__column_kind */
  int32_t n_in, p2;     /* input-side machines (parallel); p2: the first of them is P2 */
  int32_t n_p3, n_out;  /* output-side machines, of them P3 first */
  int32_t n_gen;        /* series: generators */
  int32_t unit_slip;    /* parallel: no slipping clutch and slip_factor exactly 1 (x * 1 = x) */
} hk_shape;

static inline hk_shape hev__shape_of(const hev__column *c, int32_t kind) {
  hk_shape sh;
  sh.kind = kind;
  sh.n_in = c->n_in;
  sh.p2 = c->n_in > 0 && c->in[0]->pos == HEV_EM_P2;
  sh.n_p3 = c->n_p3;
  sh.n_out = c->n_out;
  sh.n_gen = c->n_gen;
  sh.unit_slip = !c->slip && c->slip_factor == 1.0;
  return sh;
}
#endif

#if HK_LANES == 1
/* one lane: masks are C truth values, the mask operations C's logical
 * ones (short-circuit, as the branches of the scalar model were) */
#define V double
#define M int
#define I int32_t
#define FN(name) name##_1
#define LT(a, b) ((a) < (b))
#define LE(a, b) ((a) <= (b))
#define GT(a, b) ((a) > (b))
#define GE(a, b) ((a) >= (b))
#define EQ(a, b) ((a) == (b))
#define AND(a, b) ((a) && (b))
#define ANDNOT(a, b) ((a) && !(b))
#define OR(a, b) ((a) || (b))
#define NE(a, b) ((a) < (b) || (a) > (b)) /* ordered: false for NaN */
#define MAX(a, b) ((a) > (b) ? (a) : (b))
#define MIN(a, b) ((a) < (b) ? (a) : (b))
#define SEL(m, a, b) ((m) ? (a) : (b))
#define SPLAT(x) (x)
#define MTRUE 1
#define MFALSE 0
#define ANY(m) (m)
#define PICK(m, a, b) ((m) ? (a) : (b))
#define LOAD(p) (*(p))
#define OP(stmt) \
  do {           \
    if (op) {    \
      stmt;      \
    }            \
  } while (0)
#define OPARG , hev__op *op
#define OPPASS , op
#else
#define V hev__vd
#define M hev__vm
#define I hev__vi
#define FN(name) name##_v
#define LT(a, b) hev__lt((a), SPLAT_ANY(b))
#define LE(a, b) hev__le((a), SPLAT_ANY(b))
#define GT(a, b) hev__gt((a), SPLAT_ANY(b))
#define GE(a, b) hev__ge((a), SPLAT_ANY(b))
#define EQ(a, b) hev__eq((a), SPLAT_ANY(b))
#define AND(a, b) hev__and((a), (b))
#define ANDNOT(a, b) hev__andnot((a), (b))
#define OR(a, b) hev__or((a), (b))
#define NE(a, b) hev__ne((a), SPLAT_ANY(b))
#define MAX(a, b) hev__max((a), SPLAT_ANY(b))
#define MIN(a, b) hev__min((a), SPLAT_ANY(b))
#define SEL(m, a, b) hev__sel((m), (a), (b))
#define SPLAT(x) hev__splat(x)
/* the right side of a comparison: lanes, or a double for every lane */
#define SPLAT_ANY(x) _Generic((x), double: hev__splat, default: hev__same)(x)
#define MTRUE hev__true()
#define MFALSE hev__false()
#define ANY(m) hev__any(m)
#define PICK(m, a, b) hev__pick_lanes((m), (a), (b))
#define LOAD(p) hev__load(p)
#define OP(stmt) \
  do {           \
  } while (0)
#define OPARG
#define OPPASS
#endif
#define FINITE(x) EQ((x) - (x), 0.0) /* isfinite: x - x is 0 unless x is infinite or NaN */

/* The candidate (r) and plan (pl) pointers of the functions below are
 * restrict: they point into the search's workspace or a local, never into
 * the column, step or powertrain, whose constants then stay in registers. */

/* What the optimiser needs of a candidate, per lane; preferred is the
 * torque-reserve condition, and the candidate is preferred if feasible too. */
typedef struct FN(hk_cand) {
  M feasible, preferred;
  V fuel_g_per_s, ice_power_W, sum_el_W, battery_power_W, battery_chem_W;
  V fuel_map_g_per_s; /* the map's fuel rate before the cold-start factor (0 without fuel) */
  int32_t ice_on, gear; /* the column's (series: set per candidate, one lane) */
} FN(hk_cand);

HOT void FN(cand_init)(FN(hk_cand) *restrict r, const hev__column *c) {
  r->feasible = r->preferred = MTRUE;
  r->ice_on = 0;
  r->gear = c->gear;
  r->fuel_g_per_s = r->sum_el_W = r->battery_power_W = r->battery_chem_W = r->ice_power_W = SPLAT(0.0);
  r->fuel_map_g_per_s = SPLAT(0.0);
}

/* Grid cell j (at most j_max) and the weight b within it of coordinate y
 * (already clamped, >= 0, NaN mapped to 0; above j_max + 1 b > 1: the
 * linear extension of the ICE map). */
HOT I FN(cell)(V y, int32_t j_max, V *b) {
#if HK_LANES == 1
  int32_t j = (int32_t)y;
  if (j > j_max) j = j_max;
  *b = y - j;
  return j;
#else
  return hev__cell(y, j_max, b);
#endif
}

/* Bilinear on two map rows: in the cell first (b), then between the rows (a). */
HOT V FN(bilinear)(const double *lo, const double *hi, double a, I j, V b) {
#if HK_LANES == 1
  double v0 = lo[j] + b * (lo[j + 1] - lo[j]), v1 = hi[j] + b * (hi[j + 1] - hi[j]);
  return v0 + a * (v1 - v0);
#else
  return hev__bilinear(lo, hi, a, j, b);
#endif
}

/* hev__em_row_efficiency. */
HOT V FN(em_eff)(const hev__em *em, const hev__em_row *r, V T) {
  V y = T * r->k_torque + HEV__EM_TORQUE_HALF;
  double top = (double)(em->n_torque - 1);
  y = MIN(MAX(y, 0.0), top); /* NaN reads as 0 */
  V b;
  I j = FN(cell)(y, em->n_torque - 2, &b);
  V e = FN(bilinear)(r->lo, r->hi, r->a, j, b);
  /* e < 1 ? max(e, floor) : 1, as min(max(e, floor), 1): e is never NaN
   * (finite map, weights clamped) */
  return MIN(MAX(e, HEV__EM_EFF_FLOOR), 1.0);
}

/* hev__em_row_electric_power (eq. 1). */
HOT V FN(em_el)(const hev__em *em, const hev__em_row *r, V T) {
  V P = r->w * T;
  M pos = GT(P, 0.0), nonzero = NE(P, 0.0); /* 0 and NaN give 0 */
  if (!ANY(nonzero)) return SPLAT(0.0); /* no lane has power (an idle machine): no look-up */
  V eta = FN(em_eff)(em, r, T);
  V el = PICK(pos, P / eta, P * eta);
  return SEL(AND(nonzero, FINITE(el)), el, SPLAT(0.0));
}

/* hev__ice_row_fuel. */
HOT V FN(ice_fuel)(const hev__ice *ice, const hev__ice_row *row, V T) {
  V y = (T - ice->torque0_Nm) * ice->inv_dtorque;
  double top = HEV__ICE_EXTRAPOLATION_SPANS * (ice->n_torque - 1);
  y = MIN(MAX(y, 0.0), top); /* NaN reads as 0 */
  V b;
  I j = FN(cell)(y, ice->n_torque - 2, &b);
  V f = FN(bilinear)(row->lo, row->hi, row->a, j, b);
  /* below torque0: the Willans line to 0 g/s at the drag torque (nested,
   * so that one lane divides only when it is there) */
  f = PICK(GE(T, ice->torque0_Nm), f,
           SEL(GT(T, row->drag_Nm), row->fuel_lo_g_per_s * (T - row->drag_Nm) / row->willans_span_Nm, SPLAT(0.0)));
  return MAX(f, 0.0); /* also maps NaN to 0 */
}

/* Machine pos at machine torque Tm on the column's map row taking shaft
 * power p_shaft (> 0 towards the shaft): eq. 1 and the torque limits. */
HOT void FN(em_put)(const hev__powertrain *pt, int32_t pos, const hev__em_row *row, V Tm, V p_shaft,
                    FN(hk_cand) *restrict r OPARG) {
  V el = FN(em_el)(&pt->em[pos], row, Tm);
  r->sum_el_W = r->sum_el_W + el;
  M ok = AND(LE(Tm, row->t_hi), GE(Tm, row->t_lo)); /* NaN fails */
  r->feasible = row->speed_ok ? AND(r->feasible, ok) : MFALSE;
  OP(op->em_speed_radps[pos] = row->w; op->em_torque_Nm[pos] = Tm; op->em_mech_W[pos] = row->w * Tm;
     op->em_el_W[pos] = el; op->loss_em_W += el - p_shaft);
  (void)p_shaft;
}

/* The machine of node nd delivering shaft power p_shaft: the reduction with
 * its coupling efficiency (hev__em_from_shaft), then eq. 1. */
HOT void FN(em_set)(const hev__powertrain *pt, const hev__em_node *nd, V p_shaft, FN(hk_cand) *restrict r OPARG) {
  V Tm = SPLAT(0.0);
  if (nd->w_shaft > 0.0) {
    V Ts = p_shaft * nd->inv_w_shaft; /* motoring when T > 0: through the coupling's losses both ways */
    Tm = Ts * SEL(GT(Ts, 0.0), SPLAT(nd->motor_k), SPLAT(nd->gen_k));
  } else {
    r->feasible = AND(r->feasible, EQ(p_shaft, 0.0)); /* a standing shaft takes no power */
  }
  FN(em_put)(pt, nd->pos, &nd->row, Tm, p_shaft, r OPPASS);
}

/* Give `need` (> 0 to deliver, < 0 to absorb) to the n machines listed, in
 * order, each up to its limit; returns what is left. absorb (0..1) scales
 * what they may absorb (the regeneration levels). */
HOT V FN(spread)(const hev__em_node *const *list, int32_t n, V need, V *given, V absorb) {
  for (int32_t i = 0; i < n; i++) {
    M deliver = GE(need, 0.0);
    V cap = SEL(deliver, SPLAT(list[i]->cap_motor), list[i]->cap_gen * absorb);
    V take = SEL(deliver, MIN(need, cap), MAX(need, -cap));
    given[i] = take;
    need = need - take;
  }
  return need;
}

/* hev__wheel_side_power and hev__engine_side_power. */
HOT V FN(wheel_side)(V p, double eta) { return PICK(GE(p, 0.0), p * eta, p / eta); }
HOT V FN(engine_side)(V p, double eta) { return PICK(GE(p, 0.0), p / eta, p * eta); }

/* The ICE at the column's speed w and torque T (power p), fuel from the
 * column's map row; infeasible above full load, not preferred within the
 * torque reserve (every mode in which the ICE runs keeps the same reserve,
 * docs/model/hybrid.md). fuel_cut: dragged, no fuel. fuel_pre: the map's
 * fuel at T looked up before (the grid's table, hev__hybrid_grid_fill:
 * the same code on the same T), NULL: looked up here. */
HOT void FN(ice_put)(const hev__powertrain *pt, const hev__column *c, double w, V T, V p, M fuel_cut,
                     const double *fuel_pre, FN(hk_cand) *restrict r OPARG) {
  r->ice_on = 1;
  r->ice_power_W = p;
  V fuel_map = fuel_pre ? LOAD(fuel_pre) : FN(ice_fuel)(&pt->ice, &c->row, T);
  r->fuel_map_g_per_s = SEL(fuel_cut, SPLAT(0.0), fuel_map); /* kept by a search's memo */
  r->fuel_g_per_s = SEL(fuel_cut, SPLAT(0.0), c->fuel_factor * fuel_map);
  r->feasible = ANDNOT(r->feasible, GT(T, c->t_lim));
  OP(op->ice_speed_radps = w; op->ice_torque_Nm = T; op->ice_power_W = p; op->fuel_cut = fuel_cut != 0);
  (void)w;
}

HOT void FN(ice_reserve)(const hev__column *c, V T, FN(hk_cand) *restrict r) { r->preferred = LE(T, c->t_pref); }

/* The battery's answer to terminal power p (eqs. A7-A12 with the step's OCV
 * and R0, hev__battery_solve_point) and the step's power limits. */
HOT void FN(battery)(const hev__powertrain *pt, const hev__hybrid_step *hs, FN(hk_cand) *restrict r OPARG) {
  const hev__battery *bat = &pt->battery;
  V p = r->battery_power_W;
  double ocv = hs->battery.ocv_V;
  V r0 = SEL(GE(p, 0.0), SPLAT(hs->battery.r0_dis_ohm), SPLAT(hs->battery.r0_chg_ohm)); /* by direction */
  V disc = ocv * ocv - 4.0 * r0 * p;
  M finite = AND(FINITE(p), FINITE(disc));
  /* beyond OCV^2 / (4 R0): the maximum-power point, infeasible; rounding
   * below 0 at that point reads as 0 */
  M beyond = LT(disc, -HEV__BATTERY_TOL * ocv * ocv);
  disc = SEL(LT(disc, 0.0), SPLAT(0.0), disc);
#if HK_LANES == 1
  V sq = sqrt(disc);
#else
  V sq = hev__sqrt(disc);
#endif
  V I_ = 2.0 * p / (ocv + sq); /* eqs. A11-A12, stable form */
  V U = 0.5 * (ocv + sq);      /* eq. A12 */
  M within = AND(AND(AND(GE(U, bat->lim_v_lo), LE(U, bat->lim_v_hi)), AND(GE(I_, bat->lim_i_lo), LE(I_, bat->lim_i_hi))),
                 AND(GE(p, bat->lim_p_lo), LE(p, bat->lim_p_hi)));
  M ok = ANDNOT(ANDNOT(ANDNOT(AND(finite, within), beyond), GT(p, hs->p_dis_lim_W)), GT(-p, hs->p_chg_lim_W));
  r->battery_chem_W = SEL(finite, PICK(beyond, ocv * (ocv / (2.0 * r0)), ocv * I_), SPLAT(0.0));
  r->feasible = AND(r->feasible, ok);
  r->preferred = AND(r->preferred, r->feasible);
  OP(op->loss_dcdc_W = hs->dcdc_loss_W; op->battery_current_A = finite ? (beyond ? ocv / (2.0 * r0) : I_) : 0.0;
     op->battery_voltage_V = finite ? (beyond ? 0.5 * ocv : U) : ocv; op->battery_power_W = p;
     op->battery_chem_W = r->battery_chem_W; op->feasible = r->feasible != 0; op->preferred = r->preferred != 0;
     op->ice_on = r->ice_on; op->gear = r->gear; op->fuel_g_per_s = r->fuel_g_per_s);
}

/* The bus balance, eq. 7 (hev__eps_battery_power). */
HOT void FN(bus)(const hev__powertrain *pt, const hev__hybrid_step *hs, FN(hk_cand) *restrict r) {
  r->battery_power_W = r->sum_el_W + hs->dcdc_hv_W + pt->eps.hv_aux_W;
}

/* ------------------------------------------------------------- traction */

/* The wheels get `share` of the demand from the traction machines of
 * column c (the brakes take the rest of a negative demand): the wheels'
 * machines (P4), the final-drive input (P3), the gearbox input (P2); power
 * moves between them through the driveline. */
HOT void FN(traction)(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, V share,
                      FN(hk_cand) *restrict r OPARG) {
  const hev__em_node *const *list = c->trac;
  int32_t n = c->n_trac, gear = c->gear;
  V p_w = hs->demand.power_W * share;
  V given[HEV_EM_COUNT];
  for (int32_t i = 0; i < n; i++) given[i] = SPLAT(0.0);
  V left = p_w, one = SPLAT(1.0), loss_gb = SPLAT(0.0);
  for (int32_t i = 0; i < n; i++) /* P4 at the wheels */
    if (list[i]->pos == HEV_EM_P4F || list[i]->pos == HEV_EM_P4R) left = FN(spread)(list + i, 1, left, &given[i], one);
  V p_fd_in = FN(engine_side)(left, pt->fd.efficiency); /* what the final drive must carry */
  V left_fd = p_fd_in;
  for (int32_t i = 0; i < n; i++)
    if (list[i]->pos == HEV_EM_P3F || list[i]->pos == HEV_EM_P3R)
      left_fd = FN(spread)(list + i, 1, left_fd, &given[i], one);
  V p_gb_out = SPLAT(0.0);
  if (c->trac_p2 && gear > 0) {
    V p_gb_in = FN(engine_side)(left_fd, pt->gb.efficiency);
    V rest = FN(spread)(list + n - 1, 1, p_gb_in, &given[n - 1], one);
    p_gb_in = p_gb_in - rest; /* what P2 carries */
    p_gb_out = FN(wheel_side)(p_gb_in, pt->gb.efficiency);
    loss_gb = p_gb_in - p_gb_out;
  }
  /* The driveline carries what the machines upstream give; anything not
   * covered is a shortfall (traction) or goes to the friction brakes. */
  V fd_in_actual = p_fd_in - left_fd + p_gb_out;
  V fd_out_actual = SEL(EQ(fd_in_actual, 0.0), SPLAT(0.0), FN(wheel_side)(fd_in_actual, pt->fd.efficiency));
  V p4 = SPLAT(0.0);
  for (int32_t i = 0; i < n; i++)
    if (list[i]->pos == HEV_EM_P4F || list[i]->pos == HEV_EM_P4R) p4 = p4 + given[i];
  V delivered = fd_out_actual + p4;
  for (int32_t i = 0; i < n; i++) FN(em_set)(pt, list[i], given[i], r OPPASS);
  double demand = hs->demand.power_W;
  V brake = SPLAT(0.0);
  if (demand >= 0.0) {
    r->feasible = ANDNOT(r->feasible, LT(delivered, demand * (1.0 - 1e-9) - 1e-6));
  } else {
    brake = delivered - demand; /* >= 0: the brakes take the rest */
    r->feasible = ANDNOT(r->feasible, LT(brake, -1e-6));
    brake = SEL(LT(brake, 0.0), SPLAT(0.0), brake);
  }
  OP(op->loss_gearbox_W = loss_gb; op->loss_fd_W = fd_in_actual - fd_out_actual; op->wheel_power_W = delivered;
     op->brake_power_W = brake);
  (void)loss_gb;
  (void)brake;
}

/* The machines that turn without torque: their speed limit only. */
HOT void FN(spin)(const hev__column *c, FN(hk_cand) *restrict r OPARG) {
  for (int32_t i = 0; i < c->n_spin; i++) {
    OP(op->em_speed_radps[c->spin_pos[i]] = c->spin_speed[i]);
    if (!c->spin_ok[i]) r->feasible = MFALSE;
  }
}

/* -------------------------------------------- parallel, series, split
 *
 * A candidate of these kinds in two parts, so that the search can run each
 * part over a whole column before the next (short loops whose iterations
 * overlap; docs/performance.md): the distribution (the ICE, and how much
 * power each machine of the column gives or takes) into a plan, then each
 * machine's eq. 1 in the column's order of machines (the slots). */
typedef struct FN(hk_plan) {
  V given[7]; /* shaft power of slot s's machine */
  V t_pla;    /* split: the planetary machine's torque (slot 0) */
} FN(hk_plan);

/* The output machines (P3 at the final-drive input, then P4 at the wheels)
 * fill what the final-drive input lacks after p_given arrives there. */
HOT void FN(output_side)(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, hk_shape sh,
                         V p_given, V absorb, V *given, FN(hk_cand) *restrict r OPARG) {
  double p_w = hs->demand.power_W, p_fd_in = hs->p_fd_in_W;
  V fd_left = FN(spread)(c->out, sh.n_p3, p_fd_in - p_given, given, absorb);
  V fd_in = p_fd_in - fd_left;
  V fd_out = FN(wheel_side)(fd_in, pt->fd.efficiency);
  V wheel_left = FN(spread)(c->out + sh.n_p3, sh.n_out - sh.n_p3, p_w - fd_out, given + sh.n_p3, absorb);
  r->feasible = ANDNOT(r->feasible, GT(wheel_left, 1e-6)); /* more than everything can give */
  /* in traction, power the machines cannot absorb would go to the friction
   * brakes: not an operating point anyone would choose, and not feasible */
  if (p_w >= 0.0) r->feasible = ANDNOT(r->feasible, LT(wheel_left, -1e-6));
  OP(op->loss_fd_W = fd_in - fd_out; op->wheel_power_W = p_w - wheel_left;
     /* more absorbed than the machines can take: the brakes take the rest */
     if (wheel_left < 0.0) op->brake_power_W = -wheel_left);
}

/* The ICE in the column's gear at crank power p_ice; machines fill the rest
 * (input side P2, P1, P0 first, then P3, P4). fuel_cut: the ICE dragged.
 * Slots: the input side's machines, then the output side's.
 *
 * The input side, quasi-static. On the crank (speed w_ice) the ICE's torque
 * and the crank machines' (P1, P0, at the crank through their reductions)
 * make the clutch's torque; the gearbox input (speed w_in) gets what the
 * clutch passes and P2:
 *
 *   T_ice + T_crank = T_clutch,     P_crank = T_clutch w_ice = p_ice + P_P1 + P_P0
 *   P_gb_in = T_clutch w_in + P_P2 = slip_factor P_crank + P_P2   (slip_factor = w_in / w_ice)
 *   P_clutch,loss = T_clutch (w_ice - w_in) = (1 - slip_factor) P_crank
 *
 * and a slipping clutch (w_ice > w_in) passes torque from the crank to the
 * gearbox only: T_clutch >= 0, P_crank >= 0. Without slip (slip_factor 1)
 * the order of the machines changes nothing of the clutch; the rule is P2,
 * then P1, then P0, each up to its limit, against the demand at the
 * gearbox input P_need (hs->p_gb_in_W).
 *
 * With slip, the order decides how much power the clutch burns. A deficit
 * (P_need > slip_factor p_ice) keeps P2 first: power a crank machine gave
 * would reach the gearbox only as slip_factor of it. A surplus of a firing
 * ICE (p_ice > 0, slip_factor p_ice > P_need) goes to the crank machines
 * first: they take
 *
 *   P_P1 + P_P0 = -(p_ice - P_need / slip_factor)   (down to -p_ice, T_clutch = 0)
 *
 * so that the clutch passes only T_clutch = P_need / w_in, and loses
 * (1 - slip_factor) P_need / slip_factor instead of (1 - slip_factor) p_ice;
 * P2 takes what they cannot (P2 taking it at w_in instead would leave the
 * ICE's surplus torque to the clutch, (1 - slip_factor) of its power lost
 * there: at a crawl nearly all). Per lane: the crank machines' pass before
 * P2 asks nothing of a lane without a surplus, the pass after P2 nothing
 * of a lane with one. */
HOT void FN(parallel_plan)(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, hk_shape sh,
                           V p_ice, M fuel_cut, V absorb, FN(hk_plan) *restrict pl, FN(hk_cand) *restrict r OPARG) {
  double slip_factor = c->slip_factor; /* the clutch passes torque: power scales with speed */
  V T = p_ice * c->inv_w_ice;
  FN(ice_put)(pt, c, c->w_ice, T, p_ice, fuel_cut, NULL, r OPPASS);
  FN(ice_reserve)(c, T, r);
  /* Input side: P2 at w_in, P1 and P0 on the crank (their power passes the
   * clutch), against the demand at the gearbox input. */
  const hev__em_node *const *in_list = c->in;
  int32_t n_in = sh.n_in;
  V *given_in = pl->given;
  V left = hs->p_gb_in_W[c->gear - 1] - (sh.unit_slip ? p_ice : p_ice * slip_factor);
  V crank_sum = p_ice; /* power on the crank so far */
  /* A slipping clutch with P2 and a crank machine: the ICE's surplus to the
   * crank machines first (above). Without slip every lane takes the branch
   * below as before. */
  int crank_first = !sh.unit_slip && c->slip && sh.p2 && n_in > 1;
  M surplus = MFALSE;
  V first[HEV_EM_COUNT];
  if (crank_first) {
    surplus = AND(GT(p_ice, 0.0), LT(left, 0.0));
    for (int32_t i = 1; i < n_in; i++) {
      first[i] = SPLAT(0.0);
      if (!ANY(surplus)) continue;
      /* x / 1 = x exactly: skipped */
      V ask = slip_factor != 1.0 ? left / slip_factor : left;
      ask = SEL(LT(ask, -crank_sum), -crank_sum, ask); /* T_clutch >= 0 */
      ask = SEL(surplus, ask, SPLAT(0.0));
      V got;
      FN(spread)(in_list + i, 1, ask, &got, absorb);
      first[i] = got;
      crank_sum = SEL(surplus, crank_sum + got, crank_sum);
      left = SEL(surplus, slip_factor != 1.0 ? (left / slip_factor - got) * slip_factor : left - got, left);
    }
  }
  for (int32_t i = 0; i < n_in; i++) {
    int on_crank = !(sh.p2 && i == 0);
    /* x / 1 = x exactly: skipped */
    int scaled = on_crank && !sh.unit_slip && slip_factor != 1.0;
    V ask = left;
    if (scaled) ask = left / slip_factor;
    /* A slipping clutch passes torque from the faster crank to the gearbox
     * only: the crank machines may take the ICE's power, never the
     * wheels' (that would create energy in the clutch). */
    if (on_crank && !sh.unit_slip && c->slip) ask = SEL(LT(ask, -crank_sum), -crank_sum, ask);
    /* a lane whose surplus the pass above gave the crank machines */
    if (on_crank && crank_first) ask = SEL(surplus, SPLAT(0.0), ask);
    V got;
    FN(spread)(in_list + i, 1, ask, &got, absorb);
    V next = scaled ? (left / slip_factor - got) * slip_factor : left - got;
    if (on_crank && crank_first) {
      got = SEL(surplus, first[i], got);
      next = SEL(surplus, left, next);
    }
    given_in[i] = got;
    if (on_crank) crank_sum = crank_first ? SEL(surplus, crank_sum, crank_sum + got) : crank_sum + got; /* the pass above counted it */
    left = next;
  }
  V crank = p_ice;
  for (int32_t i = 0; i < n_in; i++)
    if (!(sh.p2 && i == 0)) crank = crank + given_in[i];
  V gb_in = sh.unit_slip ? crank : crank * slip_factor;
  if (sh.p2 && n_in > 0) gb_in = gb_in + given_in[0];
  V gb_out = FN(wheel_side)(gb_in, pt->gb.efficiency);
  OP(op->clutch_slip = c->slip; op->loss_clutch_W = crank - crank * slip_factor; op->loss_gearbox_W = gb_in - gb_out);
  FN(output_side)(pt, hs, c, sh, gb_out, absorb, pl->given + n_in, r OPPASS);
}

/* The ICE at the column's speed and power p_ice driving the generators on
 * its shaft (the slots); fuel_pre as for ice_put. */
HOT void FN(series_plan)(const hev__powertrain *pt, const hev__column *c, hk_shape sh, V p_ice,
                         const double *fuel_pre, FN(hk_plan) *restrict pl, FN(hk_cand) *restrict r OPARG) {
  V T = p_ice * c->inv_w_ice;
  FN(ice_put)(pt, c, c->w_ice, T, p_ice, MFALSE, fuel_pre, r OPPASS);
  FN(ice_reserve)(c, T, r);
  V left = FN(spread)(c->gen, sh.n_gen, -p_ice, pl->given, SPLAT(1.0));
  r->feasible = ANDNOT(r->feasible, LT(left, -1e-6)); /* the generators cannot take the ICE's power */
}

/* Slots: the planetary machine, then the output machines; fuel_pre as for
 * ice_put. */
HOT void FN(split_plan)(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, hk_shape sh,
                        V T_ice, const double *fuel_pre, FN(hk_plan) *restrict pl, FN(hk_cand) *restrict r OPARG) {
  /* The planetary machine: speed by eq. 6 (looked up with the column),
   * reaction torque by eq. 5. */
  pl->t_pla = T_ice * c->pla_k;
#if HK_LANES != 1
  /* A block none of whose candidates the planetary machine can hold (a
   * third of a power split's blocks) is out: slot 0's torque check (em_put)
   * would fail in every lane, and nothing else of it is read. */
  if (!ANY(AND(LE(pl->t_pla, c->pla_row.t_hi), GE(pl->t_pla, c->pla_row.t_lo)))) {
    r->feasible = MFALSE;
    return;
  }
#endif
  FN(ice_put)(pt, c, c->w_ice, T_ice, T_ice * c->w_ice, MFALSE, fuel_pre, r OPPASS);
  FN(ice_reserve)(c, T_ice, r);
  /* The ring gives tau / (1 + tau) T_ICE at the final-drive input; the
   * output machines fill the rest. */
  FN(output_side)(pt, hs, c, sh, T_ice * c->ring_k, SPLAT(1.0), pl->given + 1, r OPPASS);
}

/* Slots of a column of these kinds. */
HOT int32_t FN(n_slots)(hk_shape sh) {
  return sh.kind == HEV__COL_SERIES ? sh.n_gen : sh.kind == HEV__COL_SPLIT ? 1 + sh.n_out : sh.n_in + sh.n_out;
}

/* Slot s of the plan: its machine's eq. 1 and limits. */
/* The mechanical power slot s's machine takes: at its shaft, or at the
 * machine for the planetary one (slot 0 of a split), whose torque the plan
 * fixes. Its electric power is at least that (eq. 1, efficiencies <= 1). */
HOT V FN(slot_power)(const hev__column *c, hk_shape sh, int32_t s, const FN(hk_plan) *restrict pl) {
  return sh.kind == HEV__COL_SPLIT && s == 0 ? c->pla_row.w * pl->t_pla : pl->given[s];
}

HOT void FN(slot)(const hev__powertrain *pt, const hev__column *c, hk_shape sh, int32_t s,
                  const FN(hk_plan) *restrict pl, FN(hk_cand) *restrict r OPARG) {
  if (sh.kind == HEV__COL_SERIES) {
    FN(em_set)(pt, c->gen[s], pl->given[s], r OPPASS);
  } else if (sh.kind == HEV__COL_SPLIT) {
    if (s == 0)
      FN(em_put)(pt, HEV_EM_P2_PLA, &c->pla_row, pl->t_pla, FN(slot_power)(c, sh, 0, pl), r OPPASS);
    else
      FN(em_set)(pt, c->out[s - 1], pl->given[s], r OPPASS);
  } else {
    FN(em_set)(pt, s < sh.n_in ? c->in[s] : c->out[s - sh.n_in], pl->given[s], r OPPASS);
  }
}

#undef V
#undef M
#undef I
#undef FN
#undef SEL
#undef SPLAT
#undef OP
#undef OPARG
#undef OPPASS
#undef LT
#undef LE
#undef GT
#undef GE
#undef EQ
#undef AND
#undef ANDNOT
#undef OR
#undef NE
#undef MAX
#undef MIN
#undef MTRUE
#undef MFALSE
#undef ANY
#undef PICK
#undef LOAD
#undef SPLAT_ANY
#undef FINITE
