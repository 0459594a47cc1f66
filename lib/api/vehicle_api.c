/* Public entry points of hev_vehicle: argument checks, error text, then a
 * call into lib/sim.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <string.h>

#include "cycle/cycle.h"
#include "sim/integrator.h"
#include "sim/run.h"
#include "spec/spec.h"

static void apply_options(hev_vehicle *v, const hev_run_options *o);

/* A call that would change a vehicle while hev_run runs it (from the run's
 * trace callback) is refused: the run would go on from another state. */
static int refuse_in_run(hev_vehicle *v, const char *fn) {
  return hev__fail(&v->err, HEV_ERR_ARG, "%s: the vehicle is in a run (called from hev_run's trace callback)", fn);
}

int hev_vehicle_create(hev_context *ctx, const hev_spec *spec, hev_vehicle **out) {
  hev__err *err = hev__ctx_err(ctx);
  if (!out) return hev__fail(err, HEV_ERR_ARG, "hev_vehicle_create: out must not be NULL");
  *out = NULL;
  if (!spec) return hev__fail(err, HEV_ERR_ARG, "hev_vehicle_create: spec must not be NULL");
  hev__alloc a = hev__ctx_alloc(ctx);
  struct hev_vehicle *v = hev__calloc(&a, 1, sizeof *v);
  if (!v) return hev__fail(err, HEV_ERR_NOMEM, "out of memory creating a vehicle");
  v->alloc = a;
  int st = hev__vehicle_build(v, spec, &v->err);
  if (st) {
    hev__fail(err, st, "%s: %s", spec->source[0] ? spec->source : "vehicle", v->err.text);
    hev__free(&a, v);
    return st;
  }
  v->state.struct_size = sizeof v->state;
  apply_options(v, NULL);
  hev__vehicle_reset(v, 0.0);
  *out = v;
  return HEV_OK;
}

void hev_vehicle_destroy(hev_vehicle *v) {
  if (!v) return;
  hev__alloc a = v->alloc;
  hev__vehicle_release(v);
  hev__free(&a, v);
}

const char *hev_vehicle_error(const hev_vehicle *v) { return v ? v->err.text : ""; }

#define HAS_FIELD(o, f) ((o)->struct_size >= offsetof(hev_run_options, f) + sizeof((o)->f))

static int check_options(hev_vehicle *v, const hev_run_options *o) {
  if (!o) return HEV_OK;
  if (hev__check_struct_size(o->struct_size, HEV__RUN_OPTIONS_V0_SIZE))
    return hev__fail(&v->err, HEV_ERR_ARG, "hev_run_options: struct_size %u is smaller than %zu", o->struct_size,
                     (size_t)HEV__RUN_OPTIONS_V0_SIZE);
  if (!(o->initial_soc < 0.0) && !(o->initial_soc >= 0.0 && o->initial_soc <= 1.0))
    return hev__fail(&v->err, HEV_ERR_RANGE,
                     "initial_soc: must be within [0, 1], or negative for the vehicle's default, got %g",
                     o->initial_soc);
  if (v->pt.hybrid && o->initial_soc >= 0.0 &&
      (o->initial_soc < v->pt.battery.soc_min || o->initial_soc > v->pt.battery.soc_max))
    return hev__fail(&v->err, HEV_ERR_RANGE,
                     "initial_soc: must be within the battery's window [%g, %g] (battery.soc_min, battery.soc_max), got %g",
                     v->pt.battery.soc_min, v->pt.battery.soc_max, o->initial_soc);
  if (o->trace_capacity < 0 || (o->trace_capacity > 0 && !o->trace))
    return hev__fail(&v->err, HEV_ERR_ARG, "trace: %lld elements given with a NULL buffer",
                     (long long)o->trace_capacity);
  if (HAS_FIELD(o, charge_sustaining) && o->charge_sustaining != 0 && o->charge_sustaining != 1)
    return hev__fail(&v->err, HEV_ERR_RANGE, "charge_sustaining: must be 0 or 1, got %d", (int)o->charge_sustaining);
  if (HAS_FIELD(o, reserved0) && o->reserved0 != 0)
    return hev__fail(&v->err, HEV_ERR_ARG, "reserved0: must be 0 (HEV_RUN_OPTIONS_INIT), got %d", (int)o->reserved0);
  if (HAS_FIELD(o, s_const) && !(o->s_const <= 0.0 || (isfinite(o->s_const) && o->s_const <= 1000.0)))
    return hev__fail(&v->err, HEV_ERR_RANGE, "s_const: must be within (0, 1000], or <= 0 for the vehicle's, got %g",
                     o->s_const);
  /* the charge-sustaining search brackets s within the ECMS clamp */
  if (HAS_FIELD(o, s_const) && o->s_const > 0.0 && v->pt.hybrid &&
      (o->s_const < v->pt.ecms.s_min || o->s_const > v->pt.ecms.s_max))
    return hev__fail(&v->err, HEV_ERR_RANGE, "s_const: must be within [ecms.s_min, ecms.s_max] = [%g, %g], got %g",
                     v->pt.ecms.s_min, v->pt.ecms.s_max, o->s_const);
  if (HAS_FIELD(o, cs_tolerance) && !(o->cs_tolerance <= 0.0 || (isfinite(o->cs_tolerance) && o->cs_tolerance < 0.5)))
    return hev__fail(&v->err, HEV_ERR_RANGE, "cs_tolerance: must be below 0.5, or <= 0 for 0.0005, got %g",
                     o->cs_tolerance);
  if (HAS_FIELD(o, charge_depleting) && o->charge_depleting != 0 && o->charge_depleting != 1)
    return hev__fail(&v->err, HEV_ERR_RANGE, "charge_depleting: must be 0 or 1, got %d", (int)o->charge_depleting);
  if (HAS_FIELD(o, charge_depleting) && o->charge_depleting && o->charge_sustaining)
    return hev__fail(&v->err, HEV_ERR_INCONSISTENT,
                     "charge_depleting and charge_sustaining exclude each other: a run depletes the battery or "
                     "sustains its charge");
  if (HAS_FIELD(o, repeat) && !(o->repeat >= 0 && o->repeat <= HEV__MAX_REPEAT))
    return hev__fail(&v->err, HEV_ERR_RANGE, "repeat: must be within [1, %d], or 0 for 1, got %d", HEV__MAX_REPEAT,
                     (int)o->repeat);
  if (HAS_FIELD(o, ice_start) && !(o->ice_start >= HEV_ICE_START_VEHICLE && o->ice_start <= HEV_ICE_START_GIVEN))
    return hev__fail(&v->err, HEV_ERR_RANGE, "ice_start: must be an enum hev_ice_start (0..3), got %d",
                     (int)o->ice_start);
  if (HAS_FIELD(o, reserved3) && o->reserved3 != 0)
    return hev__fail(&v->err, HEV_ERR_ARG, "reserved3: must be 0 (HEV_RUN_OPTIONS_INIT), got %d", (int)o->reserved3);
  if (HAS_FIELD(o, ice_temperature_C) && o->ice_start == HEV_ICE_START_GIVEN) {
    /* above the thermostat the lumped model would clamp it: refused, not clipped */
    double top = v->pt.thermal.thermostat_C;
    if (!(o->ice_temperature_C >= -40.0 && o->ice_temperature_C <= top))
      return hev__fail(&v->err, HEV_ERR_RANGE,
                       "ice_temperature_C: must be within [-40, %g] (ice.thermal.thermostat_C), got %g", top,
                       o->ice_temperature_C);
  }
  if (HAS_FIELD(o, phase_capacity) && (o->phase_capacity < 0 || (o->phase_capacity > 0 && !o->phases)))
    return hev__fail(&v->err, HEV_ERR_ARG, "phases: %lld elements given with a NULL buffer",
                     (long long)o->phase_capacity);
  if (HAS_FIELD(o, integrator) && o->integrator != HEV_INTEGRATOR_EXPLICIT && o->integrator != HEV_INTEGRATOR_CVODE)
    return hev__fail(&v->err, HEV_ERR_RANGE, "integrator: must be an enum hev_integrator (0 explicit, 1 cvode), got %d",
                     (int)o->integrator);
  if (HAS_FIELD(o, reserved4) && o->reserved4 != 0)
    return hev__fail(&v->err, HEV_ERR_ARG, "reserved4: must be 0 (HEV_RUN_OPTIONS_INIT), got %d", (int)o->reserved4);
  if (HAS_FIELD(o, ambient_C) && isnan(o->ambient_C)) /* NaN is not the sentinel "below -273.15" */
    return hev__fail(&v->err, HEV_ERR_RANGE, "ambient_C: must be within [-40, 60] degC (or the sentinel "
                     "HEV_RUN_OPTIONS_INIT sets, for the vehicle's), got nan");
  if (HAS_FIELD(o, ambient_C) && o->ambient_C >= -273.15 && !(o->ambient_C >= -40.0 && o->ambient_C <= 60.0))
    return hev__fail(&v->err, HEV_ERR_RANGE,
                     "ambient_C: must be within [-40, 60] degC, or below -273.15 for the vehicle's, got %g",
                     o->ambient_C);
  if (HAS_FIELD(o, ambient_C) && o->ambient_C >= -273.15 && o->ambient_C > v->pt.thermal.thermostat_C)
    return hev__fail(&v->err, HEV_ERR_INCONSISTENT, "ambient_C: %g is above ice.thermal.thermostat_C (%g)",
                     o->ambient_C, v->pt.thermal.thermostat_C);
  if (HAS_FIELD(o, substeps) && !(o->substeps >= 0 && o->substeps <= 1000))
    return hev__fail(&v->err, HEV_ERR_RANGE, "substeps: must be within [1, 1000], or 0 for 1, got %d",
                     (int)o->substeps);
  if (HAS_FIELD(o, reserved5) && o->reserved5 != 0)
    return hev__fail(&v->err, HEV_ERR_ARG, "reserved5: must be 0 (HEV_RUN_OPTIONS_INIT), got %d", (int)o->reserved5);
  if (HAS_FIELD(o, substeps) && o->substeps > 1 && HAS_FIELD(o, integrator) && o->integrator == HEV_INTEGRATOR_CVODE)
    return hev__fail(&v->err, HEV_ERR_INCONSISTENT,
                     "substeps: sub-steps are the explicit integrator's; CVODE chooses its own steps");
  if (HAS_FIELD(o, integrator) && o->integrator == HEV_INTEGRATOR_CVODE) {
    if (!hev__cvode_available())
      return hev__fail(&v->err, HEV_ERR_UNSUPPORTED,
                       "integrator: this build of the library has no CVODE (configure with HEVSIM_WITH_CVODE=ON and "
                       "libsundials-dev installed)");
    /* made once, here and not while stepping: creating it allocates */
    if (!v->cvode) {
      hev__cvode_model m = {v->pt.hybrid ? &v->pt.battery : NULL, &v->pt.thermal_net, &v->pt.thermal.ambient_C,
                            v->pt.battery_ea_J_per_mol, v->pt.battery_tref_C};
      int st = hev__cvode_create(&v->alloc, &m, &v->cvode, &v->err);
      if (st) return st;
    }
  }
  return HEV_OK;
}

int32_t hev_integrator_available(int32_t integrator) {
  return integrator == HEV_INTEGRATOR_EXPLICIT || (integrator == HEV_INTEGRATOR_CVODE && hev__cvode_available());
}

/* The ICE temperature a run starts from (enum hev_ice_start). */
static double ice_start_temperature(const hev_vehicle *v, int32_t how, double given) {
  const hev__ice_thermal *t = &v->pt.thermal;
  switch (how) {
  case HEV_ICE_START_COLD: return t->ambient_C;
  case HEV_ICE_START_HOT: return t->thermostat_C;
  case HEV_ICE_START_GIVEN: return given;
  default: return isfinite(v->pt.ice_t0_C) ? v->pt.ice_t0_C : t->ambient_C;
  }
}

/* Initial SoC and s_const of the run: the options', or the vehicle's. */
static void apply_options(hev_vehicle *v, const hev_run_options *o) {
  v->charge_depleting = o && HAS_FIELD(o, charge_depleting) && o->charge_depleting && v->pt.hybrid;
  v->repeats = o && HAS_FIELD(o, repeat) && o->repeat > 0 ? o->repeat : 1;
  /* a charge-depleting run starts from a full battery unless told otherwise */
  double soc_default = v->charge_depleting ? v->pt.battery.soc_max : v->soc0_spec;
  v->soc0 = o && o->initial_soc >= 0.0 ? o->initial_soc : soc_default;
  v->s_const = o && HAS_FIELD(o, s_const) && o->s_const > 0.0 ? o->s_const : v->s_const_spec;
  /* the run's ambient: the thermal model's (and so a cold start's) */
  v->pt.thermal.ambient_C = o && HAS_FIELD(o, ambient_C) && o->ambient_C >= -273.15 ? o->ambient_C : v->ambient_spec_C;
  v->ice_start = o && HAS_FIELD(o, ice_start) ? o->ice_start : HEV_ICE_START_VEHICLE;
  v->integrator = o && HAS_FIELD(o, integrator) ? o->integrator : HEV_INTEGRATOR_EXPLICIT;
  v->substeps = o && HAS_FIELD(o, substeps) && o->substeps > 1 ? o->substeps : 1;
  if (v->pt.hybrid) v->pt.battery.power_held = v->integrator == HEV_INTEGRATOR_CVODE || v->substeps > 1;
  v->ice_t0_C = ice_start_temperature(v, v->ice_start, o && HAS_FIELD(o, ice_temperature_C) ? o->ice_temperature_C : 0.0);
  v->drives = v->phases_per_drive = 0;
  v->cs_runs = 0;
  v->cs_balanced = 0;
  v->cs_status = HEV_CS_OFF;
  v->cs_s_lo = v->cs_g_lo = v->cs_s_hi = v->cs_g_hi = 0.0;
}

int hev_vehicle_reset(hev_vehicle *v, const hev_run_options *options) {
  if (!v) return HEV_ERR_ARG;
  if (v->in_run) return refuse_in_run(v, "hev_vehicle_reset");
  hev__err_clear(&v->err);
  int st = check_options(v, options);
  if (st) return st;
  apply_options(v, options);
  hev__vehicle_reset(v, 0.0);
  return HEV_OK;
}

int hev_step(hev_vehicle *v, const hev_step_input *in, hev_state *state_out) {
  if (!v) return HEV_ERR_ARG;
  if (v->in_run) return refuse_in_run(v, "hev_step");
  hev__err_clear(&v->err);
  if (!in) return hev__fail(&v->err, HEV_ERR_ARG, "hev_step: input must not be NULL");
  if (hev__check_struct_size(in->struct_size, HEV__STEP_INPUT_V0_SIZE))
    return hev__fail(&v->err, HEV_ERR_ARG, "hev_step_input: struct_size %u is smaller than %zu", in->struct_size,
                     (size_t)HEV__STEP_INPUT_V0_SIZE);
  if (state_out && hev__check_struct_size(state_out->struct_size, HEV__STATE_V0_SIZE))
    return hev__fail(&v->err, HEV_ERR_ARG, "hev_state: struct_size %u is smaller than %zu (its first published size)",
                     state_out->struct_size, (size_t)HEV__STATE_V0_SIZE);
  int st = hev__run_step(v, in->dt_s, in->speed_mps, in->accel_mps2, in->slope_percent);
  if (!st && state_out) hev__run_copy_state(v, state_out);
  return st;
}

int hev_get_state(const hev_vehicle *v, hev_state *out) {
  if (!v || !out || out->struct_size < HEV__STATE_V0_SIZE) return HEV_ERR_ARG;
  hev__run_copy_state(v, out);
  return HEV_OK;
}

int hev_get_summary(const hev_vehicle *v, hev_summary *out) {
  if (!v || !out || out->struct_size < HEV__SUMMARY_V0_SIZE) return HEV_ERR_ARG;
  hev__vehicle_summary(v, out);
  return HEV_OK;
}

int hev_run(hev_vehicle *v, const hev_cycle *cycle, const hev_run_options *options, hev_summary *summary,
            hev_trace_fn sink, void *user) {
  if (!v) return HEV_ERR_ARG;
  if (v->in_run) return refuse_in_run(v, "hev_run");
  hev__err_clear(&v->err);
  if (!cycle) return hev__fail(&v->err, HEV_ERR_ARG, "hev_run: cycle must not be NULL");
  if (summary && hev__check_struct_size(summary->struct_size, HEV__SUMMARY_V0_SIZE))
    return hev__fail(&v->err, HEV_ERR_ARG,
                     "hev_summary: struct_size %u is smaller than %zu (its first published size)",
                     summary->struct_size, (size_t)HEV__SUMMARY_V0_SIZE);
  int st = check_options(v, options);
  if (st) return st;
  int32_t repeats = options && HAS_FIELD(options, repeat) && options->repeat > 0 ? options->repeat : 1;
  int64_t steps = (int64_t)(cycle->n - 1) * repeats;
  if (repeats > 1 && cycle->speed_mps[cycle->n - 1] != cycle->speed_mps[0])
    return hev__fail(&v->err, HEV_ERR_INCONSISTENT,
                     "repeat: %s ends at %g km/h and starts at %g km/h; only a cycle that ends at the speed it "
                     "starts with can be driven back to back",
                     cycle->name, 3.6 * cycle->speed_mps[cycle->n - 1], 3.6 * cycle->speed_mps[0]);
  if (steps > INT32_MAX)
    return hev__fail(&v->err, HEV_ERR_RANGE, "repeat: %d x %d steps is more than a run can count (%d)", (int)repeats,
                     (int)(cycle->n - 1), (int)INT32_MAX);
  hev_state *trace = options ? options->trace : NULL;
  if (trace && options->trace_capacity < steps && repeats == 1)
    return hev__fail(&v->err, HEV_ERR_ARG, "trace: room for %lld states, the cycle has %lld steps",
                     (long long)options->trace_capacity, (long long)steps);
  if (trace && options->trace_capacity < steps)
    return hev__fail(&v->err, HEV_ERR_ARG, "trace: room for %lld states, the run has %lld steps (%d steps x %d repeats)",
                     (long long)options->trace_capacity, (long long)steps, (int)(cycle->n - 1), (int)repeats);
  if (trace && (trace[0].struct_size < HEV__STATE_V0_SIZE || trace[0].struct_size % 8 != 0))
    return hev__fail(&v->err, HEV_ERR_ARG,
                     "trace: trace[0].struct_size must be sizeof(hev_state) of the caller's header (at least %u, a "
                     "multiple of 8), got %u",
                     (unsigned)HEV__STATE_V0_SIZE, trace[0].struct_size);
  hev_phase_result *phases = options && HAS_FIELD(options, phases) ? options->phases : NULL;
  int64_t n_phases = (int64_t)hev__run_phases_per_drive(cycle) * repeats;
  if (phases && options->phase_capacity < n_phases)
    return hev__fail(&v->err, HEV_ERR_ARG, "phases: room for %lld results, the run has %lld phases (%d x %d repeats)",
                     (long long)options->phase_capacity, (long long)n_phases, (int)hev__run_phases_per_drive(cycle),
                     (int)repeats);
  if (phases && (phases[0].struct_size < HEV__PHASE_RESULT_V0_SIZE || phases[0].struct_size % 8 != 0))
    return hev__fail(&v->err, HEV_ERR_ARG,
                     "phases: phases[0].struct_size must be sizeof(hev_phase_result) of the caller's header (at least "
                     "%u, a multiple of 8), got %u",
                     (unsigned)HEV__PHASE_RESULT_V0_SIZE, phases[0].struct_size);
  /* The caller's struct_size of trace[0] (phases[0]) sets the stride of the buffer. */
  hev__run_io io = {trace, trace ? trace[0].struct_size : 0, phases ? phases[0].struct_size : 0, phases,
                    phases ? options->phase_capacity : 0, sink, user};
  apply_options(v, options);
  v->in_run = 1;
  if (options && HAS_FIELD(options, charge_sustaining) && options->charge_sustaining && v->pt.hybrid) {
    double tol = HAS_FIELD(options, cs_tolerance) && options->cs_tolerance > 0.0 ? options->cs_tolerance : 0.0005;
    hev__run_memo_open(v, cycle); /* the search's runs and the final one */
    if ((st = hev__run_charge_sustain(v, cycle, tol))) {
      v->in_run = 0;
      hev__run_memo_close(v);
      if (summary) hev__vehicle_summary(v, summary);
      return st;
    }
  }
  /* The run reported is the search's most balanced one: if that was its
   * last, the vehicle's state is that run's, and it is run again only to
   * give a trace, phases or the step callback. */
  int32_t runs = v->cs_runs;
  int again = !runs || trace || phases || sink || memcmp(&v->cs_last_s, &v->s_const, sizeof v->s_const) != 0;
  if (again) st = hev__run_cycle(v, cycle, &io);
  v->in_run = 0;
  hev__run_memo_close(v);
  v->phases_per_drive = hev__run_phases_per_drive(cycle);
  v->cs_runs = runs;
  if (summary) hev__vehicle_summary(v, summary);
  return st;
}
