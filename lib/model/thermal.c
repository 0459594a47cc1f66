/* The lumped thermal network (lib/model/thermal.h, docs/model/thermal.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "model/thermal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define R_GAS_J_PER_MOL_K 8.314462618 /* CODATA 2018 */
#define KELVIN 273.15

int hev__thermal_build(hev__thermal_net *net, const hev__thermal_params *p, hev__err *err) {
  memset(net, 0, sizeof *net);
  if (p->n_nodes < 2 || p->n_nodes > HEV__THERMAL_MAX_NODES)
    return hev__fail(err, HEV_ERR_RANGE, "thermal network: %d nodes, must be 2 to %d", (int)p->n_nodes,
                     HEV__THERMAL_MAX_NODES);
  if (p->n_links < 0 || p->n_links > HEV__THERMAL_MAX_LINKS)
    return hev__fail(err, HEV_ERR_RANGE, "thermal network: %d links, must be 0 to %d", (int)p->n_links,
                     HEV__THERMAL_MAX_LINKS);
  for (int32_t i = 0; i < p->n_nodes; i++) {
    if (!(p->capacity_J_per_K[i] > 0.0 && isfinite(p->capacity_J_per_K[i])))
      return hev__fail(err, HEV_ERR_RANGE, "thermal node %d: heat capacity must be > 0 and finite, got %g J/K",
                       (int)i + 1, p->capacity_J_per_K[i]);
    if (!(p->sink_G_W_per_K[i] >= 0.0 && isfinite(p->sink_G_W_per_K[i])))
      return hev__fail(err, HEV_ERR_RANGE, "thermal node %d: conductance to its sink must be >= 0, got %g W/K",
                       (int)i + 1, p->sink_G_W_per_K[i]);
  }
  for (int32_t k = 0; k < p->n_links; k++) {
    int32_t a = p->link_a[k], b = p->link_b[k];
    if (a < 0 || a >= p->n_nodes || b < 0 || b >= p->n_nodes || a == b)
      return hev__fail(err, HEV_ERR_RANGE, "thermal link %d: joins nodes %d and %d; each must be one of 1 to %d, "
                       "and they must differ", (int)k + 1, (int)a + 1, (int)b + 1, (int)p->n_nodes);
    if (!(p->link_G_W_per_K[k] >= 0.0 && isfinite(p->link_G_W_per_K[k])))
      return hev__fail(err, HEV_ERR_RANGE, "thermal link %d: conductance must be >= 0, got %g W/K", (int)k + 1,
                       p->link_G_W_per_K[k]);
  }
  if (p->machines_node < -1 || p->machines_node >= p->n_nodes)
    return hev__fail(err, HEV_ERR_RANGE, "thermal.machines_node: %d is not a node (0 for none, 1 to %d)",
                     (int)p->machines_node + 1, (int)p->n_nodes);
  net->p = *p;
  /* the sum of conductances at each node bounds the explicit step */
  double g_sum[HEV__THERMAL_MAX_NODES];
  for (int32_t i = 0; i < p->n_nodes; i++) g_sum[i] = p->sink_G_W_per_K[i];
  for (int32_t k = 0; k < p->n_links; k++) {
    g_sum[p->link_a[k]] += p->link_G_W_per_K[k];
    g_sum[p->link_b[k]] += p->link_G_W_per_K[k];
  }
  net->max_step_s = INFINITY;
  int32_t fastest = 0;
  for (int32_t i = 0; i < p->n_nodes; i++) {
    net->inv_capacity[i] = 1.0 / p->capacity_J_per_K[i];
    if (g_sum[i] > 0.0 && p->capacity_J_per_K[i] / g_sum[i] < net->max_step_s)
      net->max_step_s = p->capacity_J_per_K[i] / g_sum[i], fastest = i;
  }
  /* column j holds row j (the diagonal) and the rows i linked to j: d(dT_i/dt)/dT_j */
  int32_t n = 0;
  for (int32_t j = 0; j < p->n_nodes; j++) {
    net->col_start[j] = n;
    net->row_index[n++] = j;
    for (int32_t k = 0; k < p->n_links; k++) {
      if (p->link_a[k] == j) net->row_index[n++] = p->link_b[k];
      else if (p->link_b[k] == j) net->row_index[n++] = p->link_a[k];
    }
  }
  net->col_start[p->n_nodes] = n;
  if (net->max_step_s < HEV__THERMAL_MIN_TIME_CONSTANT_S) {
    char which[96]; /* the node by its number (1 the ICE, 2 the battery, 3 on the user's) and its key */
    if (fastest == HEV__THERMAL_ICE)
      snprintf(which, sizeof which, "node 1, the ICE (ice.thermal.heat_capacity_kJ_per_K)");
    else if (fastest == HEV__THERMAL_BATTERY)
      snprintf(which, sizeof which, "node 2, the battery (battery.thermal.heat_capacity_kJ_per_K)");
    else
      snprintf(which, sizeof which, "node %d (thermal.nodes.heat_capacity_kJ_per_K[%d])", (int)fastest + 1,
               (int)fastest - 2);
    return hev__fail(err, HEV_ERR_RANGE,
                     "thermal network: %s: its heat capacity over its conductances is %g s, the least is %g s "
                     "(merge so fast a node with its neighbour)",
                     which, net->max_step_s, HEV__THERMAL_MIN_TIME_CONSTANT_S);
  }
  net->nnz = n;
  return HEV_OK;
}

static double positive_or_zero(double x) { return x > 0.0 ? x : 0.0; } /* NaN: 0 */

void hev__thermal_node_heat(const hev__thermal_net *net, const hev__thermal_heat *h, double *q_W) {
  const hev__thermal_params *p = &net->p;
  for (int32_t i = 0; i < p->n_nodes; i++) q_W[i] = 0.0;
  double ice = positive_or_zero(h->ice_loss_W) * p->ice_heat_fraction;
  q_W[HEV__THERMAL_ICE] = isnan(ice) ? 0.0 : ice; /* f = 0 times an infinite loss */
  q_W[HEV__THERMAL_BATTERY] = positive_or_zero(h->battery_loss_W);
  if (p->machines_node >= 0) q_W[p->machines_node] += positive_or_zero(h->machines_W);
}

static double sink_of(const hev__thermal_params *p, int32_t i, double ambient_C) {
  return isnan(p->sink_C[i]) ? ambient_C : p->sink_C[i];
}

/* The heat flow into each node, W: its source, from its sink, from its links. */
static void heat_flows(const hev__thermal_net *net, const double *T, const double *q_W, double ambient_C,
                       double *flow) {
  const hev__thermal_params *p = &net->p;
  for (int32_t i = 0; i < p->n_nodes; i++) flow[i] = q_W[i] - p->sink_G_W_per_K[i] * (T[i] - sink_of(p, i, ambient_C));
  for (int32_t k = 0; k < p->n_links; k++) {
    double f = p->link_G_W_per_K[k] * (T[p->link_b[k]] - T[p->link_a[k]]); /* b -> a */
    flow[p->link_a[k]] += f;
    flow[p->link_b[k]] -= f;
  }
}

/* At the thermostat the ICE node's heating goes to the radiator. */
static int ice_held(const hev__thermal_net *net, double T_ice, double flow_ice) {
  return T_ice >= net->p.thermostat_C && flow_ice > 0.0;
}

void hev__thermal_rates(const hev__thermal_net *net, const double *T, const double *q_W, double ambient_C,
                        double *dTdt) {
  double flow[HEV__THERMAL_MAX_NODES];
  heat_flows(net, T, q_W, ambient_C, flow);
  for (int32_t i = 0; i < net->p.n_nodes; i++) dTdt[i] = flow[i] * net->inv_capacity[i];
  if (ice_held(net, T[HEV__THERMAL_ICE], flow[HEV__THERMAL_ICE])) dTdt[HEV__THERMAL_ICE] = 0.0;
}

void hev__thermal_jacobian(const hev__thermal_net *net, const double *T, const double *q_W, double ambient_C,
                           double *values) {
  const hev__thermal_params *p = &net->p;
  double flow[HEV__THERMAL_MAX_NODES];
  heat_flows(net, T, q_W, ambient_C, flow);
  int held = ice_held(net, T[HEV__THERMAL_ICE], flow[HEV__THERMAL_ICE]);
  for (int32_t j = 0; j < p->n_nodes; j++) {
    int32_t at = net->col_start[j];
    values[at] = -p->sink_G_W_per_K[j] * net->inv_capacity[j]; /* the diagonal, completed below */
    for (int32_t k = 0; k < p->n_links; k++) {
      int32_t i = p->link_a[k] == j ? p->link_b[k] : p->link_b[k] == j ? p->link_a[k] : -1;
      if (i < 0) continue;
      values[at] -= p->link_G_W_per_K[k] * net->inv_capacity[j];
      values[++at] = p->link_G_W_per_K[k] * net->inv_capacity[i]; /* d(dT_i/dt)/dT_j */
    }
  }
  if (!held) return;
  /* the ICE node's row is zero: its diagonal and its entries in the linked columns */
  for (int32_t j = 0; j < p->n_nodes; j++)
    for (int32_t k = net->col_start[j]; k < net->col_start[j + 1]; k++)
      if (net->row_index[k] == HEV__THERMAL_ICE) values[k] = 0.0;
}

void hev__thermal_step(const hev__thermal_net *net, double *T, const double *q_W, double ambient_C, double dt_s) {
  const hev__thermal_params *p = &net->p;
  for (int32_t i = 0; i < p->n_nodes; i++)
    if (isnan(T[i]) || T[i] == -INFINITY) T[i] = sink_of(p, i, ambient_C);
  if (T[HEV__THERMAL_ICE] > p->thermostat_C) T[HEV__THERMAL_ICE] = p->thermostat_C;
  if (!(dt_s > 0.0) || !isfinite(dt_s)) return;
  double steps = ceil(dt_s / net->max_step_s);
  int32_t m = dt_s <= net->max_step_s ? 1 : steps < HEV__THERMAL_MAX_SUBSTEPS ? (int32_t)steps : HEV__THERMAL_MAX_SUBSTEPS;
  double h = dt_s / m, flow[HEV__THERMAL_MAX_NODES];
  for (int32_t s = 0; s < m; s++) {
    heat_flows(net, T, q_W, ambient_C, flow);
    for (int32_t i = 0; i < p->n_nodes; i++) {
      double next = T[i] + h / p->capacity_J_per_K[i] * flow[i]; /* explicit Euler */
      if (!isnan(next)) T[i] = next;
    }
    /* the thermostat opens: the radiator takes the excess */
    if (T[HEV__THERMAL_ICE] > p->thermostat_C) T[HEV__THERMAL_ICE] = p->thermostat_C;
  }
}

double hev__thermal_arrhenius(double activation_J_per_mol, double reference_C, double temperature_C) {
  if (!(activation_J_per_mol != 0.0) || !(temperature_C > -KELVIN)) return 1.0;
  return exp(activation_J_per_mol / R_GAS_J_PER_MOL_K * (1.0 / (temperature_C + KELVIN) - 1.0 / (reference_C + KELVIN)));
}
