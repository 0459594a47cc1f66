/* SPDX-License-Identifier: BSD-3-Clause */
#include "model/road.h"

#include <math.h>

void hev__road_init(hev__road *r, double mass_kg, double rotating_mass_fraction, double f0_N,
                    double f1_N_per_kmh, double f2_N_per_kmh2) {
  r->mass_kg = mass_kg;
  r->inertia_kg = rotating_mass_fraction * mass_kg;
  r->f0_N = f0_N;
  r->f1_N_per_mps = f1_N_per_kmh * 3.6;
  r->f2_N_per_mps2 = f2_N_per_kmh2 * 3.6 * 3.6;
}

double hev__road_force(const hev__road *r, double v, double a, double slope_percent) {
  double resist = v > 0.0 ? r->f0_N + (r->f1_N_per_mps + r->f2_N_per_mps2 * v) * v : 0.0; /* A2 */
  double grade = slope_percent / 100.0;
  /* tan -> sin; a flat road (most cycles' every step) skips the square root
   * and division, whose answer there is grade itself (+-0) */
  double sin_alpha = grade == 0.0 ? grade : grade / sqrt(1.0 + grade * grade);
  return resist + a * (r->mass_kg + r->inertia_kg) + r->mass_kg * HEV__GRAVITY * sin_alpha; /* A3, A4 */
}
