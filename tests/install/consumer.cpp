// consumer.c in C++, against the installed header: built with -std=c++11
// -Wall -Wextra -pedantic -Werror -Wzero-as-null-pointer-constant (no literal
// 0 for a pointer in any HEV_..._INIT macro) and -Wmissing-field-initializers
// (the C++ form of an output struct is `hev_summary s{};`, not `= {0}`).
#include <cstdio>
#include <hevsim/hevsim.h>

int main() {
  // Every initialiser of the header: pointers NULL, struct_size set.
  hev_param_desc desc = HEV_PARAM_DESC_INIT;
  hev_cycle_info cycle_info = HEV_CYCLE_INFO_INIT;
  hev_phase_info phase_info = HEV_PHASE_INFO_INIT;
  hev_step_input step = HEV_STEP_INPUT_INIT;
  hev_run_options options = HEV_RUN_OPTIONS_INIT;
  hev_procedure_options procedure = HEV_PROCEDURE_OPTIONS_INIT;
  hev_ice_fit_options ice_fit = HEV_ICE_FIT_OPTIONS_INIT;
  hev_battery_fit_options battery_fit = HEV_BATTERY_FIT_OPTIONS_INIT;
  hev_fleet_options fleet = HEV_FLEET_OPTIONS_INIT;
  if (desc.name != nullptr || desc.default_text != nullptr || cycle_info.name != nullptr ||
      phase_info.name != nullptr || options.trace != nullptr || options.phases != nullptr ||
      procedure.cycle != nullptr || procedure.phases != nullptr || fleet.procedures != nullptr ||
      fleet.cycles != nullptr || fleet.base_dir != nullptr || fleet.progress != nullptr ||
      fleet.progress_user != nullptr || step.struct_size != sizeof step ||
      ice_fit.struct_size != sizeof ice_fit || battery_fit.struct_size != sizeof battery_fit) {
    std::fprintf(stderr, "consumer.cpp: an INIT macro left a pointer set or struct_size wrong\n");
    return 1;
  }

  hev_context *ctx = nullptr;
  hev_spec *spec = nullptr;
  hev_cycle *cycle = nullptr;
  hev_vehicle *vehicle = nullptr;
  hev_summary s{};
  s.struct_size = sizeof s;
  int rc = hev_context_create(nullptr, &ctx);
  if (rc == HEV_OK) rc = hev_spec_from_preset(ctx, "conventional", &spec);
  if (rc == HEV_OK) rc = hev_cycle_builtin(ctx, "wltc3b", &cycle);
  if (rc == HEV_OK) rc = hev_vehicle_create(ctx, spec, &vehicle);
  if (rc == HEV_OK) rc = hev_run(vehicle, cycle, &options, &s, nullptr, nullptr);
  if (rc == HEV_OK)
    std::printf("hevsim %s: co2_g_per_km=%.6f distance_km=%.6f\n", hev_version_string(), s.co2_g_per_km,
                s.distance_km);
  else
    std::fprintf(stderr, "consumer.cpp: %s: %s%s\n", hev_status_string(rc), hev_last_error(ctx),
                 vehicle ? hev_vehicle_error(vehicle) : "");
  hev_vehicle_destroy(vehicle);
  hev_cycle_destroy(cycle);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
  return rc == HEV_OK ? 0 : 1;
}
