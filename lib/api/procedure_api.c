/* Public entry points of the test procedures: argument checks, the
 * procedure's cycle, then lib/procedure.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cycle/cycle.h"
#include "fleet/fleet.h"
#include "procedure/procedure.h"
#include "sim/vehicle.h"

#define HAS_FIELD(o, f) ((o)->struct_size >= offsetof(hev_procedure_options, f) + sizeof((o)->f))

const char *hev_procedure_name(int32_t procedure) { return hev__procedure_name(procedure); }

int hev_procedure_from_name(const char *name, int32_t *procedure) {
  if (!name || !procedure) return HEV_ERR_ARG;
  int32_t p = hev__procedure_find(name);
  if (p < 0) return HEV_ERR_NOT_FOUND;
  *procedure = p;
  return HEV_OK;
}

static int check(hev_vehicle *v, const hev_procedure_options *o) {
  if (hev__check_struct_size(o->struct_size, HEV__PROCEDURE_OPTIONS_V0_SIZE))
    return hev__fail(&v->err, HEV_ERR_ARG, "hev_procedure_options: struct_size %u is smaller than %zu", o->struct_size,
                     (size_t)HEV__PROCEDURE_OPTIONS_V0_SIZE);
  if (!hev__procedure_name(o->procedure))
    return hev__fail(&v->err, HEV_ERR_RANGE, "procedure: must be an enum hev_procedure (0..4), got %d",
                     (int)o->procedure);
  /* an efficiency: the 12 V alternator's 0.67 of GTR 15 or 1; below 0.1 it is
   * no conversion path's, and the Willans correction divides by it */
  if (!(o->rcb_efficiency <= 0.0 || (o->rcb_efficiency >= 0.1 && o->rcb_efficiency <= 1.0)))
    return hev__fail(&v->err, HEV_ERR_RANGE, "rcb_efficiency: must be within [0.1, 1], or <= 0 for 0.67, got %g",
                     o->rcb_efficiency);
  if (!(o->rcb_soc_step <= 0.0 || o->rcb_soc_step <= 0.5))
    return hev__fail(&v->err, HEV_ERR_RANGE, "rcb_soc_step: must be within (0, 0.5], or <= 0 for 0.05, got %g",
                     o->rcb_soc_step);
  if (!(o->cs_tolerance <= 0.0 || o->cs_tolerance < 0.5))
    return hev__fail(&v->err, HEV_ERR_RANGE, "cs_tolerance: must be below 0.5, or <= 0 for 0.0005, got %g",
                     o->cs_tolerance);
  if (!(o->max_cd_cycles >= 0 && o->max_cd_cycles <= HEV__MAX_REPEAT))
    return hev__fail(&v->err, HEV_ERR_RANGE, "max_cd_cycles: must be within [1, %d], or 0 for 64, got %d",
                     HEV__MAX_REPEAT, (int)o->max_cd_cycles);
  if (o->reserved != 0)
    return hev__fail(&v->err, HEV_ERR_ARG, "reserved: must be 0 (HEV_PROCEDURE_OPTIONS_INIT), got %d", (int)o->reserved);
  if (o->phase_capacity < 0 || (o->phase_capacity > 0 && !o->phases))
    return hev__fail(&v->err, HEV_ERR_ARG, "phases: %lld elements given with a NULL buffer", (long long)o->phase_capacity);
  if (o->phases && (o->phases[0].struct_size < HEV__PHASE_RESULT_V0_SIZE || o->phases[0].struct_size % 8 != 0))
    return hev__fail(&v->err, HEV_ERR_ARG,
                     "phases: phases[0].struct_size must be sizeof(hev_phase_result) of the caller's header (at least "
                     "%u, a multiple of 8), got %u",
                     (unsigned)HEV__PHASE_RESULT_V0_SIZE, o->phases[0].struct_size);
  if (o->procedure == HEV_PROCEDURE_PHEV_WLTP && !v->pt.hybrid)
    return hev__fail(&v->err, HEV_ERR_UNSUPPORTED, "phev-wltp: the vehicle has no traction battery to deplete");
  if (o->procedure == HEV_PROCEDURE_PHEV_WLTP && !v->off_vehicle_charging)
    return hev__fail(&v->err, HEV_ERR_UNSUPPORTED,
                     "phev-wltp: the vehicle is not charged off-vehicle (battery.off_vehicle_charging is no): the "
                     "utility-factor weighting is for plug-in hybrids (GTR 15 Annex 8 para. 4.2.1); run wltp, or set "
                     "battery.off_vehicle_charging=yes for a plug-in hybrid");
  return HEV_OK;
}

/* Every figure of a result (the fleet's columns of a procedure: its
 * doubles and counts), so that none that is not finite is returned as a
 * result (it would be a defect of the procedure's arithmetic). */
static int figures_finite(hev_vehicle *v, const hev_procedure_result *r) {
  int32_t n = 0;
  const hev__fleet_field *f = hev__fleet_procedure_fields(&n);
  for (int32_t i = 0; i < n; i++) {
    double x = hev__fleet_field_value(r, &f[i]);
    if (!isfinite(x))
      return hev__fail(&v->err, HEV_ERR_SIMULATION, "internal error: the result's %s is not finite (%g)", f[i].name, x);
  }
  return HEV_OK;
}

int hev_procedure_run(hev_vehicle *v, const hev_procedure_options *options, hev_procedure_result *result) {
  if (!v) return HEV_ERR_ARG;
  if (v->in_run) /* called from hev_run's trace callback: the procedure's runs would replace that run's */
    return hev__fail(&v->err, HEV_ERR_ARG, "hev_procedure_run: the vehicle is in a run (called from hev_run's trace callback)");
  hev__err_clear(&v->err);
  if (!options || !result)
    return hev__fail(&v->err, HEV_ERR_ARG, "hev_procedure_run: %s must not be NULL", options ? "result" : "options");
  if (hev__check_struct_size(result->struct_size, HEV__PROCEDURE_RESULT_V0_SIZE))
    return hev__fail(&v->err, HEV_ERR_ARG, "hev_procedure_result: struct_size %u is smaller than %zu",
                     result->struct_size, (size_t)HEV__PROCEDURE_RESULT_V0_SIZE);
  int st = check(v, options);
  if (st) return st;
  const char *name = hev__procedure_name(options->procedure);
  struct hev_cycle *own = NULL;
  const struct hev_cycle *cycle = options->cycle;
  if (!cycle) {
    if ((st = hev__cycle_builtin_load(&v->alloc, &v->err, hev__procedure_cycle(options->procedure, v->pt.hybrid), &own))) return st;
    cycle = own;
  }
  if (options->procedure == HEV_PROCEDURE_FTP75 && cycle->n_phases != 3 && cycle->n_phases != 2) {
    hev__cycle_free(own);
    return hev__fail(&v->err, HEV_ERR_INCONSISTENT,
                     "ftp75: the cycle must have three phases (the FTP-75's bags 1, 2, 3) or two (the UDDS's, driven "
                     "twice for the 4-bag test) for the 0.43 / 0.57 weighting; %s has %d",
                     cycle->name, (int)cycle->n_phases);
  }
  hev_procedure_result r;
  memset(&r, 0, sizeof r);
  r.struct_size = result->struct_size;
  r.procedure = options->procedure;
  st = hev__procedure_run(v, cycle, options, &r);
  if (own) { /* kept: the phase results name its phases */
    hev__cycle_free(v->procedure_cycle);
    v->procedure_cycle = own;
  }
  if (!st) st = figures_finite(v, &r);
  if (st) {
    hev__err_prefix(&v->err, name);
    return st;
  }
  memcpy(result, &r, result->struct_size < sizeof r ? result->struct_size : sizeof r);
  return HEV_OK;
}
