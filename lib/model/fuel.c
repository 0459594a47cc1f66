/* Fuels: GTR 15 Annex 7 para. 6 coefficients, reference densities, heating
 * values. Every number and its source: docs/model/fuel.md.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "model/fuel.h"

#include <stddef.h>
#include <string.h>

/* Mass fraction of a component blended at volume fraction v (density rho_c)
 * into a base fuel (density rho_b): v rho_c / (v rho_c + (1 - v) rho_b). */
#define MASS_FRACTION(v, rho_c, rho_b) ((v) * (rho_c) / ((v) * (rho_c) + (1.0 - (v)) * (rho_b)))
/* Heating value of a blend by mass fraction x of the component. */
#define BLEND_LHV(x, lhv_c, lhv_b) ((x) * (lhv_c) + (1.0 - (x)) * (lhv_b))

/* CO2MPAS defaults (co2mpas/defaults.py): LHV in J/g (= kJ/kg), densities
 * in g/l; used only for the blend arithmetic and the LHV. */
#define LHV_GASOLINE 43200.0
#define LHV_ETHANOL 26800.0
#define LHV_DIESEL 43100.0
#define LHV_BIODIESEL 37900.0
#define LHV_LPG 46000.0
#define RHO_GASOLINE 745.0
#define RHO_ETHANOL 794.0
#define RHO_DIESEL 832.0
#define RHO_BIODIESEL 890.0

/* g CO2 per g fuel that makes the GTR equation and the carbon balance
 * agree exactly: FC = k / rho * 0.273 CO2 [l/100 km] means a fuel mass of
 * 10 k 0.273 CO2 g/km, so CO2 / fuel = 1 / (10 k 0.273). */
#define CO2_PER_FUEL(k) (1.0 / (10.0 * (k) * 0.273))

#define E_LHV(v) BLEND_LHV(MASS_FRACTION((v), RHO_ETHANOL, RHO_GASOLINE), LHV_ETHANOL, LHV_GASOLINE)
#define B_LHV(v) BLEND_LHV(MASS_FRACTION((v), RHO_BIODIESEL, RHO_DIESEL), LHV_BIODIESEL, LHV_DIESEL)

/* Willans factors of the 2013 GTR draft's Table A6.App2/2, g CO2/kWh,
 * per MJ (/ 3.6); E10 and B7 are not in that table: the values CO2MPAS uses
 * for gasoline and diesel (docs/model/fuel.md section 5). */
#define PER_MJ(g_per_kWh) ((g_per_kWh) / 3.6)

/* name, compression ignition, LHV, CO2 per g, density (kg/l), k, HC factor,
 * Willans natural aspiration, Willans pressure charged.
 * Densities: middle of the reference-fuel range where one was seen. */
static const hev__fuel k_fuels[] = {
    {"petrol_e10", 0, E_LHV(0.10), CO2_PER_FUEL(0.1206), 0.7495, 0.1206, 0.829, 174.0, 184.0},
    {"petrol_e5", 0, E_LHV(0.05), CO2_PER_FUEL(0.118), 0.7495, 0.118, 0.848, PER_MJ(628.0), PER_MJ(666.0)},
    {"petrol_e0", 0, LHV_GASOLINE, CO2_PER_FUEL(0.1155), 0.745, 0.1155, 0.866, PER_MJ(630.0), PER_MJ(668.0)},
    {"diesel_b7", 1, B_LHV(0.07), CO2_PER_FUEL(0.1165), 0.835, 0.1165, 0.858, 161.0, 161.0},
    {"diesel_b5", 1, B_LHV(0.05), CO2_PER_FUEL(0.1163), 0.835, 0.1163, 0.860, PER_MJ(581.0), PER_MJ(581.0)},
    {"diesel_b0", 1, LHV_DIESEL, CO2_PER_FUEL(0.1156), 0.835, 0.1156, 0.865, PER_MJ(581.0), PER_MJ(581.0)},
    {"lpg", 0, LHV_LPG, CO2_PER_FUEL(0.1212), 0.538, 0.1212, 0.825, PER_MJ(557.0), PER_MJ(591.0)},
};
#define N_FUELS ((int32_t)(sizeof k_fuels / sizeof k_fuels[0]))

static const char k_choices[] = "petrol_e10|petrol_e5|petrol_e0|diesel_b7|diesel_b5|diesel_b0|lpg";

const hev__fuel *hev__fuel_find(const char *name) {
  if (!name) return NULL;
  for (int32_t i = 0; i < N_FUELS; i++)
    if (strcmp(k_fuels[i].name, name) == 0) return &k_fuels[i];
  return NULL;
}

int32_t hev__fuel_count(void) { return N_FUELS; }

const hev__fuel *hev__fuel_at(int32_t i) { return i >= 0 && i < N_FUELS ? &k_fuels[i] : NULL; }

const char *hev__fuel_choices(void) { return k_choices; }

/* GTR 15 Annex 7 para. 6 with HC = CO = 0: FC = (k / rho) * 0.273 * CO2.
 * 0 for a NULL fuel or a density that is not > 0. */
double hev__fuel_l_per_100km(const hev__fuel *f, double co2_g_per_km, double density_kg_per_l) {
  if (!f || !(density_kg_per_l > 0.0)) return 0.0;
  return f->gtr_k / density_kg_per_l * (0.273 * co2_g_per_km);
}
