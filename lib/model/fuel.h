/* Fuels: constants for CO2, heating value and the GTR 15 Annex 7 fuel
 * consumption equations. See docs/model/fuel.md for every value's source.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_MODEL_FUEL_H
#define HEV_MODEL_FUEL_H

#include <stdint.h>

typedef struct hev__fuel {
  const char *name;           /* "petrol_e10", "diesel_b7", ... (spec key fuel.type) */
  int32_t compression_ignition;
  double lhv_J_per_g;         /* lower heating value */
  double co2_g_per_g;         /* g CO2 per g fuel (carbon balance of the GTR formula) */
  double density_kg_per_l;    /* reference test-fuel density used by default */
  /* GTR 15 Annex 7 para. 6: FC [l/100 km] = (k / rho) * (h*HC + 0.429*CO + 0.273*CO2) */
  double gtr_k;
  double gtr_hc;
  /* Willans factors, g CO2 per MJ of electric energy, for natural
   * aspiration and pressure charging (docs/model/fuel.md section 5) */
  double willans_na_g_per_MJ, willans_charged_g_per_MJ;
} hev__fuel;

/* NULL if unknown. */
const hev__fuel *hev__fuel_find(const char *name);
/* Number of fuels and fuel i (for the spec's choice list). */
int32_t hev__fuel_count(void);
const hev__fuel *hev__fuel_at(int32_t i);
/* "petrol_e10|diesel_b7|..." */
const char *hev__fuel_choices(void);
/* GTR 15 Annex 7 para. 6 with HC = CO = 0: l/100 km from CO2 in g/km at
 * density rho (kg/l). */
double hev__fuel_l_per_100km(const hev__fuel *f, double co2_g_per_km, double density_kg_per_l);

#endif /* HEV_MODEL_FUEL_H */
