/* From a vehicle description to the parameter structs of the component
 * models (lib/model): the one place that maps keys to model inputs, used
 * by the spec's own validation and by the simulation's build.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_SPEC_PARAMS_H
#define HEV_SPEC_PARAMS_H

#include "model/battery.h"
#include "model/em.h"
#include "model/eps.h"
#include "model/ice.h"
#include "model/planetary.h"
#include "model/thermal.h"
#include "powertrain/layout.h"
#include "spec/spec.h"

/* 1 if the vehicle has a machine at position pos (rated power > 0). */
int hev__spec_has_em(const struct hev_spec *s, int32_t pos);
/* 1 if the ICE drives the wheels through a clutch and the gearbox (a
 * conventional vehicle, a parallel or series-parallel hybrid): else the
 * gear-selection and launch rules and the clutch keys do not apply. */
int hev__spec_ice_geared(const struct hev_spec *s);
/* 1 if the vehicle has a traction battery (nominal energy > 0). */
int hev__spec_has_battery(const struct hev_spec *s);

void hev__spec_ice_params(const struct hev_spec *s, double lhv_J_per_g, hev__ice_params *p);
void hev__spec_em_params(const struct hev_spec *s, int32_t pos, hev__em_params *p);
void hev__spec_battery_params(const struct hev_spec *s, hev__battery_params *p);
void hev__spec_eps(const struct hev_spec *s, hev__eps *e);
void hev__spec_planetary(const struct hev_spec *s, hev__planetary *p);
/* The thermal network's parameters (node numbers checked; the rest by
 * hev__thermal_build). */
int hev__spec_thermal_params(const struct hev_spec *s, hev__thermal_params *p, hev__err *err);
int hev__spec_layout(const struct hev_spec *s, hev__layout *l, hev__err *err);

/* The key id of a machine key: field 0..HEV__EM_KEYS_PER_POS-1 of position pos. */
#define HEV__EM_KEYS_PER_POS (HEV__K_EM_P1_POWER - HEV__K_EM_P0_POWER)
#define HEV__EM_KEY(pos, field) ((int32_t)(HEV__K_EM_P0_##field + (pos) * HEV__EM_KEYS_PER_POS))

/* The rules of the component models (machines, battery, layout), checked
 * without allocating; part of hev__spec_validate. */
int hev__spec_validate_components(const struct hev_spec *s, hev__err *err);

#endif /* HEV_SPEC_PARAMS_H */
