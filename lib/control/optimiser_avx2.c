/* The optimiser's pick within a column in AVX2 lanes (optimiser.c, sweep):
 * the same costs (eqs. 9-10, the same additions and products, so the same
 * bits), the same admission (hev__control_admits with the column's ICE
 * state) and the first candidate of least cost of each pass. Built with
 * -mavx2 where the compiler can (CMakeLists.txt); called only when the
 * processor has AVX2.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "control/optimiser.h"

#if defined(__AVX2__)
#include <math.h>

#include "powertrain/lanes_avx2.h"

void hev__optimise_pick_avx2(const hev__cand_soa *ws, int32_t n, const hev__pick_rule *rule, hev__column_pick *out) {
  const hev__vd inf = hev__splat(INFINITY), zero = hev__splat(0.0), end = hev__splat((double)n);
  const hev__vm all = hev__true(), none = hev__false();
  hev__vm admitted_class = rule->admitted_class ? all : none, dis = rule->allow_discharge ? all : none,
          chg = rule->allow_charge ? all : none;
  hev__vd s = hev__splat(rule->s_per_lhv), p_min = hev__splat(rule->power_min_W), p_max = hev__splat(rule->power_max_W);
  /* each lane's first least key of each pass (an infinite key: not in the pass) */
  hev__vd least[3] = {inf, inf, inf}, at[3] = {zero, zero, zero};
  int n_feasible = 0;
  for (int32_t l = 0; l < n; l += HEV__LANES) {
    hev__vd index = hev__iota(l);
    hev__vm feasible = hev__and(hev__mask(ws->feasible + l), hev__lt(index, end)); /* the arrays' padding is out */
    int bits = hev__mask_bits(feasible);
    if (!bits) continue; /* no candidate of the block in any pass */
    n_feasible += __builtin_popcount((unsigned)bits);
    hev__vd cost = hev__load(ws->fuel_g_per_s + l) + s * hev__load(ws->battery_chem_W + l);
    hev__vm valid = hev__and(feasible, hev__eq(cost - cost, zero)); /* finite: a broken candidate is never chosen */
    hev__vd P = hev__load(ws->ice_power_W + l), bp = hev__load(ws->battery_power_W + l);
    hev__vm admitted = hev__and(valid, admitted_class);
    if (rule->ice_on) admitted = hev__and(admitted, hev__and(hev__ge(P, p_min), hev__le(P, p_max)));
    admitted = hev__and(admitted, hev__or(hev__or(hev__and(hev__gt(bp, zero), dis), hev__and(hev__lt(bp, zero), chg)),
                                          hev__eq(bp, zero)));
    hev__vd key[3] = {hev__sel(hev__and(admitted, hev__mask(ws->preferred + l)), cost, inf),
                      hev__sel(admitted, cost, inf), hev__sel(valid, cost, inf)};
    for (int k = 0; k < 3; k++) {
      hev__vm lower = hev__lt(key[k], least[k]); /* strictly: a lane keeps its first */
      least[k] = hev__sel(lower, key[k], least[k]);
      at[k] = hev__sel(lower, index, at[k]);
    }
  }
  out->n_feasible = n_feasible;
  for (int k = 0; k < 3; k++) { /* the least over the lanes, the first candidate of it */
    if (!hev__any(hev__lt(least[k], inf))) { /* none in the pass */
      out->level[k] = -1;
      out->cost[k] = INFINITY;
      continue;
    }
    double v[HEV__LANES], i[HEV__LANES];
    _mm256_storeu_pd(v, least[k]);
    _mm256_storeu_pd(i, at[k]);
    int32_t best = -1;
    double c = INFINITY;
    for (int q = 0; q < HEV__LANES; q++)
      if (v[q] < c || (v[q] == c && v[q] < INFINITY && (int32_t)i[q] < best)) {
        c = v[q];
        best = (int32_t)i[q];
      }
    out->level[k] = best;
    out->cost[k] = c;
  }
}
#else
typedef int hev__no_avx2_pick; /* not built for AVX2: optimiser.c never calls this unit */
#endif
