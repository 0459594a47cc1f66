/* The candidate search in lanes (docs/performance.md): a column's
 * candidates HEV__LANES at a time, from the same kernel as the scalar
 * evaluation (column_kernel.h), so every lane has the bits
 * hev__hybrid_eval gives. Included by the translation unit of an
 * instruction set (column_avx2.c: 4 lanes, column_avx512.c: 8) after its
 * lanes header, with LANE_ENTRY(name) naming its entry points; hybrid.c
 * calls them only when the processor has that instruction set. The
 * replay of a memo's records, whose blocks are of four, is built for four
 * lanes only. Pure, allocates nothing.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <string.h>

#include "powertrain/powertrain.h"

_Static_assert(HEV__LEVEL_BLOCK % HEV__LANES == 0, "the arrays hold whole blocks of lanes");

#define HK_LANES HEV__LANES
#include "powertrain/column_kernel.h"
#undef HK_LANES

enum { LANES = HEV__LANES };

/* The shapes compiled with constants: P2 and a belt or crank machine
 * (parallel, in gear, traction and overrun), a belt machine alone, and the
 * power split's column with one machine each side. (A series column is the
 * grid's: series_grid_v.) */
#define SHAPE_LIST                                   \
  SHAPE(HEV__COL_PARALLEL, 2, 1, 0, 0, 0, 1)         \
  SHAPE(HEV__COL_PARALLEL, 1, 0, 0, 0, 0, 1)         \
  SHAPE(HEV__COL_OVERRUN, 2, 1, 0, 0, 0, 1)          \
  SHAPE(HEV__COL_OVERRUN, 1, 0, 0, 0, 0, 1)          \
  SHAPE(HEV__COL_SPLIT, 0, 0, 1, 1, 0, 1)

/* The plan of candidates l .. l + LANES - 1 of column c (parallel, overrun
 * or split; lanes past the column's end are harmless: the look-ups are
 * clamped, the results not read). Each lane's inputs are those eval_1
 * computes. */
HOT void plan_v(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, hk_shape sh, int32_t l,
                hk_plan_v *restrict pl, hk_cand_v *restrict r, int32_t *gear) {
  double n_power_1 = (double)(pt->n_ice_power - 1);
  hev__vd level = hev__iota(l);
  cand_init_v(r, c);
  for (int k = 0; k < LANES; k++) gear[k] = c->gear;
  switch (sh.kind) {
  case HEV__COL_PARALLEL:
    parallel_plan_v(pt, hs, c, sh, c->p_max * level / n_power_1, hev__false(), hev__splat(1.0), pl, r);
    break;
  case HEV__COL_OVERRUN: {
    /* level l + k: regeneration level lk, fuel cut (odd levels) or idle
     * (even) when the fuel can be cut, else level lk = l + k idling; l is
     * a multiple of LANES (even), so with the cut lk = l / 2 + k / 2 */
    static const double half_k[8] = {0.0, 0.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0};
    static const int32_t odd_k[8] = {0, 1, 0, 1, 0, 1, 0, 1};
    _Static_assert(LANES <= 8, "the constants above cover every lane");
    hev__vd lk = c->fuel_cut_ok ? hev__splat((double)(l / 2)) + hev__load(half_k) : level;
    hev__vm cut = c->fuel_cut_ok ? hev__mask(odd_k) : hev__false();
    hev__vd absorb = 1.0 - lk / (double)(HEV__HYBRID_REGEN_LEVELS - 1);
    parallel_plan_v(pt, hs, c, sh, hev__sel(cut, hev__splat(c->p_drag), hev__splat(0.0)), cut, absorb, pl, r);
    break;
  }
  default: {
    /* the grid's torque: the same product, looked up */
    hev__vd T = c->grid ? hev__load(c->grid->t_ice + l) : c->t_max * (level / n_power_1);
    split_plan_v(pt, hs, c, sh, T, c->grid ? c->grid->fuel + l : NULL, pl, r);
    break;
  }
  }
}

/* The lanes' results into the arrays at l; mech_f and mech_p: feasible and
 * within the reserve before the battery's answer. */
HOT void put_v(const hk_cand_v *restrict r, hev__vm mech_f, hev__vm mech_p, int32_t l, const hev__cand_soa *out) {
  hev__store_flags2(out->mech + l, mech_f, mech_p);
  hev__store(out->fuel_map_g_per_s + l, r->fuel_map_g_per_s);
  hev__store_flags(out->feasible + l, r->feasible);
  hev__store_flags(out->preferred + l, hev__and(r->preferred, r->feasible)); /* a block left out early too */
  hev__store(out->fuel_g_per_s + l, r->fuel_g_per_s);
  hev__store(out->ice_power_W + l, r->ice_power_W);
  hev__store(out->battery_power_W + l, r->battery_power_W);
  hev__store(out->battery_chem_W + l, r->battery_chem_W);
}

/* The lane workspace of hev__cand_soa: a plan and a result per block of
 * lanes. */
typedef struct lane_block {
  hk_plan_v plan;
  hk_cand_v r;
  int32_t at; /* its first candidate */
} lane_block;

size_t LANE_ENTRY(hev__hybrid_lane_bytes)(const hev__powertrain *pt) {
  size_t blocks = ((size_t)hev__hybrid_max_levels(pt) + HEV__LEVEL_BLOCK - 1) / HEV__LEVEL_BLOCK *
                  (HEV__LEVEL_BLOCK / HEV__LANES);
  return blocks * sizeof(lane_block) + 64; /* and room to align */
}

/* The candidates of r the bound leaves feasible by their terminal power
 * (hev__replay_beyond in lanes: the cost is at least fuel + s P_bat). */
HOT hev__vm beyond_v(const hev__cost_bound *bound, const hk_cand_v *r) {
  hev__vd s = hev__splat(bound->s_per_lhv), cost = hev__splat(bound->cost);
  hev__vd b_p = s * r->battery_power_W, tol = 1e-12 * (hev__abs(r->fuel_g_per_s) + hev__abs(b_p) + hev__abs(cost));
  return hev__andnot(r->feasible, hev__gt((r->fuel_g_per_s + b_p) - cost, tol));
}

/* A series column whose ICE speed is the grid's (its row of the grid's
 * tables, hev__grid_row): a candidate is its gear's traction part (the
 * step's) and its ICE level's row, then the bus and the battery; no plan,
 * no machine. The same bits as planned_v: the row holds what the plan and
 * the generators' slots compute, and the sums are made in the slots'
 * order. With a bound, the replay's: the terminal power is known before
 * the battery's answer (hev__replay_beyond). */
HOT int series_grid_v(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, hk_shape sh,
                      const hev__cost_bound *bound, const hev__cand_soa *out) {
  const hev__grid_row *g = c->grid;
  hev__vd factor = hev__splat(c->fuel_factor);
  hev__vm any = hev__false();
  const hev__cand *one = c->n_tractions == 1 ? &hs->trac_cand[c->first_traction] : NULL;
  for (int32_t l = 0; l < c->n_levels; l += LANES) {
    hk_cand_v r;
    cand_init_v(&r, c);
    r.ice_on = 1;
    if (one) { /* one traction part: level l is the row's entry l, four in a row */
      hev__vd sum = hev__splat(one->sum_el_W);
      for (int32_t i = 0; i < sh.n_gen; i++) sum = sum + hev__load(g->gen_el[i] + l);
      r.sum_el_W = sum;
      r.feasible = one->feasible ? hev__mask_bit(g->mech + l, 1) : hev__false();
      r.preferred = hev__mask_bit(g->mech + l, 2);
      r.fuel_map_g_per_s = hev__load(g->fuel + l);
      r.ice_power_W = hev__load(g->p_ice + l);
      for (int k = 0; k < LANES; k++) out->gear[l + k] = one->gear;
    } else {
      double fuel[LANES], p_ice[LANES], sum_el[LANES];
      int32_t feasible[LANES], preferred[LANES];
      for (int k = 0; k < LANES; k++) {
        int32_t t = c->first_traction + (l + k) % c->n_tractions, kk = (l + k) / c->n_tractions;
        const hev__cand *tc = &hs->trac_cand[t];
        fuel[k] = g->fuel[kk];
        p_ice[k] = g->p_ice[kk];
        sum_el[k] = tc->sum_el_W;
        for (int32_t i = 0; i < sh.n_gen; i++) sum_el[k] = sum_el[k] + g->gen_el[i][kk];
        feasible[k] = tc->feasible && (g->mech[kk] & 1);
        preferred[k] = (g->mech[kk] & 2) != 0;
        out->gear[l + k] = tc->gear;
      }
      r.feasible = hev__mask(feasible);
      r.preferred = hev__mask(preferred);
      r.fuel_map_g_per_s = hev__load(fuel);
      r.ice_power_W = hev__load(p_ice);
      r.sum_el_W = hev__load(sum_el);
    }
    r.fuel_g_per_s = factor * r.fuel_map_g_per_s; /* ice_put's, without a fuel cut */
    bus_v(pt, hs, &r);
    hev__vm mech_f = r.feasible, mech_p = r.preferred;
    if (bound) r.feasible = beyond_v(bound, &r);
    if (hev__any(r.feasible)) {
      battery_v(pt, hs, &r);
      /* the lanes past the column's end are never read: not counted */
      any = hev__or(any, hev__and(r.feasible, hev__lt(hev__iota(l), hev__splat((double)c->n_levels))));
    }
    put_v(&r, mech_f, mech_p, l, out);
  }
  return hev__any(any);
}

/* The bound before a power split's plan, from the grid's tables. A
 * feasible candidate's output machines give what the ring leaves of the
 * final drive's demand, need = p_fd_in - ring_k T (within the 1e-6 W of
 * output_side's checks, divided by the final drive's efficiency: that
 * much less at most), so with lossless machines (hev__cost_bound) its
 * terminal power is at least fixed + w_pla pla_k T + need = base - a T, a =
 * ring_k - w_pla pla_k (the ICE's speed, by eqs. 5-6), and its cost at least
 * fuel + s (base - a T). A block none of whose candidates can cost less
 * than the bound needs no plan: the bound would leave them all out after
 * it, or they are infeasible. Only without machines at the wheels (P4):
 * those give the wheels what the final drive lacks without its losses, so
 * they may take less than need. */
typedef struct split_floor {
  const hev__grid_row *g;
  hev__vd s, cost, base, a, k_pla, ring_k, mag0, factor, slack;
} split_floor;

/* The floor of a split column at its grid row g, from the column's speeds
 * alone; 0 if there is none to take. */
HOT int split_floor_at(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                       const hev__grid_row *g, const hev__cost_bound *bound, split_floor *f) {
  double fixed = hs->dcdc_hv_W + pt->eps.hv_aux_W, s = bound->s_per_lhv, w_pla, pla_k, ring_k;
  if (!g || !(s >= 0.0) || !isfinite(bound->cost) || !(c->fuel_factor > 0.0 && c->fuel_factor < INFINITY)) return 0;
  hev__split_factors(pt, c->w_ice, hs->w_fd, &w_pla, &pla_k, &ring_k);
  double k_pla = w_pla * pla_k;
  f->g = g;
  f->s = hev__splat(s);
  f->cost = hev__splat(bound->cost);
  f->base = hev__splat(fixed + hs->p_fd_in_W);
  f->a = hev__splat(ring_k - k_pla);
  f->k_pla = hev__splat(k_pla);
  f->ring_k = hev__splat(ring_k);
  f->mag0 = hev__splat(fabs(fixed) + fabs(hs->p_fd_in_W));
  f->factor = hev__splat(c->fuel_factor);
  /* output_side's 1e-6 W at the wheels, at the final-drive input, twice over */
  f->slack = hev__splat(s * 2e-6 / pt->fd.efficiency + 1e-12 * fabs(bound->cost));
  return 1;
}

/* 1 if no candidate of the block at l can cost less than the bound. */
HOT int split_floor_out(const split_floor *f, int32_t l) {
  hev__vd T = hev__load(f->g->t_ice + l), fuel = f->factor * hev__load(f->g->fuel + l);
  hev__vd p = f->base - f->a * T;
  hev__vd mag = f->mag0 + hev__abs(f->k_pla * T) + hev__abs(f->ring_k * T) + hev__abs(f->a * T);
  hev__vd tol = 1e-12 * (hev__abs(fuel) + f->s * mag) + f->slack;
  return hev__mask_bits(hev__gt((fuel + f->s * p) - f->cost, tol)) == (1 << LANES) - 1; /* NaN: kept */
}

/* A planned column (n >= 2 candidates) stage by stage: the plans, each
 * machine, the battery. Each loop is short and its iterations independent,
 * so that the divisions, square roots and look-ups of one block overlap
 * with the next block's instead of waiting on each other. A block whose
 * lanes are all infeasible already skips the later stages: feasibility only
 * goes down, and the optimiser reads nothing else of an infeasible
 * candidate. */
HOT int planned_v(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c, hk_shape sh,
                  const hev__cost_bound *bound, const hev__cand_soa *out) {
  lane_block *w = (lane_block *)(((uintptr_t)out->lanes + 63) & ~(uintptr_t)63);
  int32_t nb = (c->n_levels + LANES - 1) / LANES, slots = n_slots_v(sh), n = 0;
  split_floor fl;
  int floor = sh.kind == HEV__COL_SPLIT && sh.n_out == sh.n_p3 && bound && split_floor_at(pt, hs, c, c->grid, bound, &fl);
  /* The blocks planned, w[0 .. n - 1]; a block the floor leaves out gets
   * its flags only (with a bound the column is not recorded, and the
   * optimiser reads nothing else of an infeasible candidate). */
  for (int32_t b = 0; b < nb; b++) {
    int32_t l = b * LANES;
    if (floor && split_floor_out(&fl, l)) { /* no candidate of the block can win: no plan */
      hev__store_flags(out->feasible + l, hev__false());
      hev__store_flags(out->preferred + l, hev__false());
      continue;
    }
    w[n].at = l;
    plan_v(pt, hs, c, sh, l, &w[n].plan, &w[n].r, out->gear + l);
    n++;
  }
  if (bound) { /* hev__cost_bound with lossless machines: out before their maps */
    double fixed = hs->dcdc_hv_W + pt->eps.hv_aux_W;
    hev__vd s = hev__splat(bound->s_per_lhv), cost = hev__splat(bound->cost);
    hev__vd tol0 = hev__splat(fabs(bound->cost)), fixed_v = hev__splat(fixed), fixed_abs = hev__splat(fabs(fixed));
    for (int32_t b = 0; b < n; b++) {
      hk_cand_v *r = &w[b].r;
      if (!hev__any(r->feasible)) continue; /* its plan may be unset */
      hev__vd p = r->sum_el_W + fixed_v, mag = hev__abs(r->sum_el_W) + fixed_abs;
      for (int32_t k = 0; k < slots; k++) {
        hev__vd g = slot_power_v(c, sh, k, &w[b].plan); /* its electric power is at least that */
        p = p + g;
        mag = mag + hev__abs(g);
      }
      hev__vd tol = 1e-12 * (hev__abs(r->fuel_g_per_s) + s * mag + tol0);
      r->feasible = hev__andnot(r->feasible, hev__gt((r->fuel_g_per_s + s * p) - cost, tol));
    }
  }
  for (int32_t s = 0; s < slots; s++)
    for (int32_t b = 0; b < n; b++)
      if (hev__any(w[b].r.feasible)) slot_v(pt, c, sh, s, &w[b].plan, &w[b].r);
  hev__vm any = hev__false();
  for (int32_t b = 0; b < n; b++) {
    int32_t l = w[b].at;
    hev__vm mech_f = w[b].r.feasible, mech_p = w[b].r.preferred;
    if (hev__any(mech_f)) {
      bus_v(pt, hs, &w[b].r);
      battery_v(pt, hs, &w[b].r);
      /* the lanes past the column's end are never read: not counted */
      any = hev__or(any, hev__and(w[b].r.feasible, hev__lt(hev__iota(l), hev__splat((double)c->n_levels))));
    } else if (bound) { /* not recorded: the flags are all the optimiser reads */
      hev__store_flags(out->feasible + l, hev__false());
      hev__store_flags(out->preferred + l, hev__false());
      continue;
    }
    put_v(&w[b].r, mech_f, mech_p, l, out);
  }
  return hev__any(any);
}

/* planned_v compiled for the shapes of common layouts, with the shape's
 * counts as constants (the same operations in the same order: the same
 * bits); any other shape runs the general instance. */
#define SHAPE(K, N_IN, P2, N_P3, N_OUT, N_GEN, UNIT)                                                              \
  if (sh.kind == (K) && sh.n_in == (N_IN) && sh.p2 == (P2) && sh.n_p3 == (N_P3) && sh.n_out == (N_OUT) &&          \
      sh.n_gen == (N_GEN) && sh.unit_slip == (UNIT))                                                                \
    return 1 + planned_v(pt, hs, c, (hk_shape){(K), (N_IN), (P2), (N_P3), (N_OUT), (N_GEN), (UNIT)}, bound, out);

int LANE_ENTRY(hev__hybrid_eval_column)(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                                        const hev__cost_bound *bound, const hev__cand_soa *out) {
  int32_t n = c->n_levels, kind = c->kind;
  if (kind == HEV__COL_SERIES && n >= 2) /* every series column has its grid row; without one, the scalar code */
    return c->grid ? 1 + series_grid_v(pt, hs, c, hev__shape_of(c, kind), bound, out) : 0;
  if (hev__planned(kind) && n >= 2) {
    hk_shape sh = hev__shape_of(c, kind);
    SHAPE_LIST
    return 1 + planned_v(pt, hs, c, sh, bound, out);
  }
  if (kind == HEV__COL_ELECTRIC && n >= 2) { /* braking: the regeneration levels */
    for (int32_t l = 0; l < n; l += LANES) {
      hk_cand_v r;
      cand_init_v(&r, c);
      traction_v(pt, hs, c, 1.0 - hev__iota(l) / (double)(n - 1), &r);
      spin_v(c, &r);
      bus_v(pt, hs, &r);
      hev__vm mech_f = r.feasible, mech_p = r.preferred;
      battery_v(pt, hs, &r);
      put_v(&r, mech_f, mech_p, l, out);
      for (int k = 0; k < LANES; k++) out->gear[l + k] = c->gear;
    }
    return 2; /* not counted: a braking column has a feasible candidate nearly always */
  }
  return 0; /* one candidate, or at rest: the scalar code */
}

#if HEV__LANES == 4 /* a memo's record is in blocks of four (hev__cand_block) */
/* hev__hybrid_replay_column in lanes: the record's blocks of four (it
 * holds whole blocks: the lanes past the column's end are never read), the
 * battery as in planned_v. A block with no lane feasible before the
 * battery (or within the bound) gets its flags only: the optimiser's pick
 * and the scalar loop read nothing else of an infeasible candidate. */
int LANE_ENTRY(hev__hybrid_replay_column)(const hev__powertrain *pt, const hev__hybrid_step *hs, const hev__column *c,
                                          const hev__cand_record *rec, const hev__cost_bound *bound,
                                          const hev__cand_soa *out) {
  int32_t n = rec->n_levels;
  hev__vd factor = hev__splat(c->fuel_factor), w_ice = hev__splat(c->w_ice);
  hev__vm any = hev__false();
  /* a slim record: the fuel and ICE power from the grid row's tables */
  const hev__grid_row *g = rec->slim ? hev__hybrid_slim_row(pt, c) : NULL;
  int split = c->kind == HEV__COL_SPLIT;
  for (int32_t l = 0; l < n; l += LANES) {
    const hev__cand_block *blk = g ? NULL : &rec->blocks[l / LANES];
    const hev__cand_slim *sb = g ? &rec->slim[l / LANES] : NULL;
    const char *at = g ? (const char *)sb : (const char *)blk;
    const int32_t *mech = g ? sb->mech : blk->mech;
    /* the records are read in the order the first run wrote them: ahead
     * is what comes next (this column's or the next one's) */
    __builtin_prefetch(at + 1024);
    __builtin_prefetch(at + 1088);
    hk_cand_v r;
    hev__vm mech_f = hev__mask_bit(mech, 1), mech_p = hev__mask_bit(mech, 2);
    r.fuel_map_g_per_s = g ? hev__load(g->fuel + l) : hev__load(blk->fuel_map_g_per_s);
    r.fuel_g_per_s = factor * r.fuel_map_g_per_s;
    r.battery_power_W = hev__load(g ? sb->battery_power_W : blk->battery_power_W);
    r.feasible = mech_f;
    if (bound) r.feasible = beyond_v(bound, &r);
    if (!hev__any(r.feasible)) { /* the pick reads nothing else of a block with no lane feasible */
      hev__store_flags(out->feasible + l, hev__false());
      hev__store_flags(out->preferred + l, hev__false());
      continue;
    }
    r.preferred = mech_p;
    r.battery_chem_W = hev__splat(0.0);
    battery_v(pt, hs, &r);
    /* the split's ICE power as split_plan_v makes it, T w_ice */
    r.ice_power_W = !g ? hev__load(blk->ice_power_W) : split ? hev__load(g->t_ice + l) * w_ice : hev__load(g->p_ice + l);
    put_v(&r, mech_f, mech_p, l, out);
    __m128i gear = _mm_srai_epi32(_mm_loadu_si128((const __m128i *)(const void *)mech), 2);
    _mm_storeu_si128((__m128i *)(void *)(out->gear + l), gear);
    /* the lanes past the column's end are never read: not counted */
    any = hev__or(any, hev__and(r.feasible, hev__lt(hev__iota(l), hev__splat((double)n))));
  }
  return 1 + hev__any(any);
}
#endif
