/* Hybrid component data in the vehicle description: derived defaults by
 * hand, and bad component data rejected at validation with the key and the
 * reason (issue: hybrid component models). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "support/contains.h"
#include "support/near.h"

#include "hevsim/hevsim.h"
#include "model/em.h"


#define P2_HYBRID                                                                          \
  "{\"base\": \"conventional\", \"architecture\": \"parallel\","                           \
  " \"em\": {\"p2\": {\"rated_power_kW\": 40}},"                                           \
  " \"battery\": {\"chemistry\": \"nmc\", \"energy_kWh\": 1.5, \"nominal_voltage_V\": 250}"

#include "support/spec_ctx.h"

/* Parse P2_HYBRID plus `extra` members; expect status, and the message to
 * contain needle. */
static void expect(const char *extra, int status, const char *needle) {
  char doc[2048];
  snprintf(doc, sizeof doc, "%s%s}", P2_HYBRID, extra);
  hev_spec *s = NULL;
  int st = hev_spec_from_json(ctx, doc, &s);
  if (st != status) fail_msg("%s: status %d, expected %d (%s)", extra, st, status, hev_last_error(ctx));
  if (needle) CONTAINS(hev_last_error(ctx), needle);
  hev_spec_destroy(s);
}

static void derived_defaults(void **state) {
  (void)state;
  hev_spec *s = NULL;
  char doc[1024];
  snprintf(doc, sizeof doc, "%s}", P2_HYBRID);
  assert_int_equal(hev_spec_from_json(ctx, doc, &s), HEV_OK);
  /* 250 V / 3.68 V per NMC cell = 67.9 -> 68 cells; 1.5 kWh / (68 * 3.68 V) = 5.9942 Ah */
  assert_double_near(get(s, "battery.cells_series"), 68.0, 0.0);
  assert_double_near(get(s, "battery.cell_capacity_Ah"), 1500.0 / (68 * 3.68), 1e-12);
  /* 40 kW over a base speed of 12000 / 4 rpm: 127.324 N m */
  assert_double_near(get(s, "em.p2.max_torque_Nm"), 40000.0 / (3000.0 * 3.14159265358979323846 / 30.0), 1e-9);
  assert_double_near(get(s, "em.p2.max_motor_power_kW"), 40.0, 0.0);
  assert_double_near(get(s, "em.p2.max_generator_power_kW"), 40.0, 0.0);
  assert_double_near(get(s, "em.p2.peak_efficiency"), hev__em_default_peak_efficiency(40000.0), 0.0);
  assert_double_near(get(s, "battery.coulombic_efficiency"), 1.0, 0.0);
  assert_double_near(get(s, "battery.cell_voltage_max_V"), 4.15, 0.0); /* the NMC source cell's */
  assert_double_near(get(s, "em.p3f.rated_power_kW"), 0.0, 0.0);     /* no machine there */
  /* described, validated, and a vehicle can be made of it */
  hev_vehicle *v = NULL;
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  /* the keys are introspectable (and so listed by hevsim params) */
  int32_t idx;
  assert_int_equal(hev_param_find("em.p4r.map.efficiency", &idx), HEV_OK);
  assert_int_equal(hev_param_find("battery.r0.charge_ohm", &idx), HEV_OK);
  assert_int_equal(hev_param_find("planetary.ratio", &idx), HEV_OK);
  assert_int_equal(hev_param_find("eps.dcdc_efficiency", &idx), HEV_OK);
}

static void bad_machine_data(void **state) {
  (void)state;
  /* a machine on the crank that cannot turn with the idling ICE: 1500 rpm
   * over a belt of 2.7 is 555.556 rpm, below the default idle of 800 rpm */
  expect(", \"em.p0\": {\"rated_power_kW\": 10, \"max_speed_rpm\": 1500, \"reduction\": 2.7}", HEV_ERR_INCONSISTENT,
         "em.p0.max_speed_rpm: 1500 rpm over em.p0.reduction (2.7) is 555.556 rpm on the ICE's crank, below "
         "ice.idle_speed_rpm (800)");
  /* map axes not increasing */
  expect(", \"em.p2.map\": {\"speed_rpm\": [0, 3000, 2000], \"torque_Nm\": [0, 100],"
         " \"efficiency\": [0.8, 0.9, 0.85, 0.9, 0.8, 0.9]}",
         HEV_ERR_RANGE, "em.p2.map.speed_rpm");
  /* negative efficiency, and efficiency above 1: the key's range */
  expect(", \"em.p2.map\": {\"speed_rpm\": [0, 3000], \"torque_Nm\": [0, 100], \"efficiency\": [0.8, -0.1, 0.9, 0.9]}",
         HEV_ERR_RANGE, "em.p2.map.efficiency: must be >= 0, got -0.1");
  expect(", \"em.p2.map\": {\"speed_rpm\": [0, 3000], \"torque_Nm\": [0, 100], \"efficiency\": [0.8, 1.2, 0.9, 0.9]}",
         HEV_ERR_RANGE, "em.p2.map.efficiency: must be <= 1, got 1.2");
  /* zero efficiency passes the key's range but not the machine's rule */
  expect(", \"em.p2.map\": {\"speed_rpm\": [0, 3000], \"torque_Nm\": [0, 100], \"efficiency\": [0.8, 0, 0.9, 0.9]}",
         HEV_ERR_RANGE, "em.p2.map.efficiency");
  /* a map with efficiencies missing, and one with the wrong number of them */
  expect(", \"em.p2.map\": {\"speed_rpm\": [0, 3000], \"torque_Nm\": [0, 100]}", HEV_ERR_INCONSISTENT,
         "em.p2.map.efficiency");
  expect(", \"em.p2.map\": {\"speed_rpm\": [0, 3000], \"torque_Nm\": [0, 100], \"efficiency\": [0.8, 0.9, 0.9, 0.9, 0.9]}",
         HEV_ERR_RANGE, "em.p2.map.efficiency: needs 2 x 2 = 4 values");
  /* motoring limit above the rated power */
  expect(", \"em.p2.max_motor_power_kW\": 60", HEV_ERR_INCONSISTENT,
         "em.p2.max_motor_power_kW: must be at most em.p2.rated_power_kW (40), got 60");
  /* keys of a machine that is not there */
  expect(", \"em.p3f.max_torque_Nm\": 100", HEV_ERR_INCONSISTENT,
         "em.p3f.max_torque_Nm: given, but there is no machine there (em.p3f.rated_power_kW is 0)");
  /* a planetary machine outside a power split */
  expect(", \"em.p2_pla.rated_power_kW\": 20", HEV_ERR_INCONSISTENT, "needs architecture power_split");
}

static void bad_battery_data(void **state) {
  (void)state;
  /* OCV falling with SoC, which no shipped chemistry does */
  expect(", \"battery.ocv\": {\"soc\": [0, 0.5, 1], \"voltage_V\": [3.4, 3.7, 3.6]}", HEV_ERR_RANGE,
         "battery.ocv.voltage_V");
  /* SoC axis not increasing */
  expect(", \"battery.ocv\": {\"soc\": [0, 0.6, 0.5], \"voltage_V\": [3.4, 3.6, 3.7]}", HEV_ERR_RANGE,
         "battery.ocv.soc");
  /* zero cells, and a fraction of a cell */
  expect(", \"battery.cells_series\": 0", HEV_ERR_RANGE, "battery.cells_series: must be >= 1, got 0");
  expect(", \"battery.cells_parallel\": 2.5", HEV_ERR_RANGE, "battery.cells_parallel: must be a whole number, got 2.5");
  /* resistance not positive */
  expect(", \"battery.r0\": {\"soc\": [0, 1], \"discharge_ohm\": [0.001, 0], \"charge_ohm\": [0.001, 0.001]}",
         HEV_ERR_RANGE, "battery.r0.discharge_ohm");
  /* window */
  expect(", \"battery.soc_min\": 0.7, \"battery.soc_max\": 0.6, \"battery.initial_soc\": 0.65", HEV_ERR_INCONSISTENT,
         "battery.soc_min: must be below battery.soc_max (0.6), got 0.7");
  expect(", \"battery.initial_soc\": 0.95", HEV_ERR_INCONSISTENT, "battery.initial_soc: must be within");
}

static void user_battery_tables(void **state) {
  (void)state;
  /* OCV values longer than their SoC axis, and R0 tables of unequal lengths */
  expect(", \"battery.ocv\": {\"soc\": [0, 1], \"voltage_V\": [3.5, 3.6, 3.7, 3.8, 3.9]}", HEV_ERR_INCONSISTENT,
         "battery.ocv.voltage_V: must have as many values as battery.ocv.soc (2), got 5");
  expect(", \"battery.r0\": {\"soc\": [0, 1], \"discharge_ohm\": [0.001, 0.001], \"charge_ohm\": [1, 1, 1, 1]}",
         HEV_ERR_INCONSISTENT, "battery.r0.charge_ohm: must have as many values as battery.r0.soc (2), got 4");
  /* a table given in part is reported, not ignored */
  expect(", \"battery.ocv\": {\"soc\": [0, 0.5, 1]}", HEV_ERR_INCONSISTENT, "battery.ocv.voltage_V");
  expect(", \"battery.r0\": {\"charge_ohm\": [0.001, 0.001]}", HEV_ERR_INCONSISTENT, "battery.r0.soc");
  /* the charge resistance is optional */
  expect(", \"battery.r0\": {\"soc\": [0, 1], \"discharge_ohm\": [0.001, 0.001]}", HEV_OK, NULL);
  /* a pack described as one cell of pack voltage */
  expect(", \"battery.cells_series\": 1, \"battery.cell_capacity_Ah\": 6,"
         " \"battery.cell_voltage_min_V\": 150, \"battery.cell_voltage_max_V\": 300,"
         " \"battery.ocv\": {\"soc\": [0, 1], \"voltage_V\": [230, 270]},"
         " \"battery.r0\": {\"soc\": [0, 1], \"discharge_ohm\": [0.3, 0.3]}",
         HEV_OK, NULL);
}

static void reviewed_rules(void **state) {
  (void)state;
  /* one reduction for the sun machine: the planetary set's */
  hev_spec *s = NULL;
  char doc[1024];
  snprintf(doc, sizeof doc, "%s",
           "{\"architecture\": \"power_split\", \"em\": {\"p2_pla\": {\"rated_power_kW\": 42, \"reduction\": 2},"
           " \"p3f\": {\"rated_power_kW\": 53}}, \"battery\": {\"chemistry\": \"nimh\","
           " \"energy_kWh\": 1.3, \"nominal_voltage_V\": 201.6}}");
  assert_int_equal(hev_spec_from_json(ctx, doc, &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "em.p2_pla.reduction: the machine on the sun gear is coupled by planetary.sun_reduction");
  /* planetary keys without a planetary set, and why */
  expect(", \"planetary.ratio\": 2.6", HEV_ERR_INCONSISTENT,
         "planetary.ratio: given, but the vehicle has no planetary gear set (architecture is not power_split)");
  /* a peak efficiency that a user map would ignore */
  expect(", \"em.p2\": {\"peak_efficiency\": 0.95, \"map\": {\"speed_rpm\": [0, 12000], \"torque_Nm\": [0, 130],"
         " \"efficiency\": [0.9, 0.9, 0.9, 0.9]}}",
         HEV_ERR_INCONSISTENT, "em.p2.peak_efficiency: given, but a user map (em.p2.map.efficiency) sets the efficiency");
  /* a derived default obeys the key's range: 40 kW over 100 / 4 rpm is 15 279 N m > 10 000 */
  expect(", \"em.p2.max_speed_rpm\": 100", HEV_ERR_RANGE, "derived default: em.p2.max_torque_Nm: must be <= 10000");
  /* and says what it is derived from, from the key's description */
  expect(", \"battery.cell_capacity_Ah\": 2000", HEV_ERR_RANGE,
         "derived default: battery.cell_current_max_discharge_A: must be <= 10000, got 24000 (its default: the "
         "chemistry's C-rate times the cell capacity; give the key, or change what it comes from)");
  /* a cell capacity too small to be a cell */
  expect(", \"battery.cell_capacity_Ah\": 1e-308", HEV_ERR_RANGE, "battery.cell_capacity_Ah: must be >= 0.001");
  /* the default peak efficiency of a 40 kW machine by the public rule, by hand:
   * 0.93 + 0.02 * (40 - 7.5) / (75 - 7.5) = 0.939630 */
  snprintf(doc, sizeof doc, "%s}", P2_HYBRID);
  assert_int_equal(hev_spec_from_json(ctx, doc, &s), HEV_OK);
  assert_double_near(get(s, "em.p2.peak_efficiency"), 0.93 + 0.02 * 32.5 / 67.5, 1e-6);
  hev_spec_destroy(s);
}

/* The controller's keys against each other and the battery's window: each
 * accepted before, and the run then clamped or misread them. */
static void control_keys_in_order(void **state) {
  (void)state;
  expect(", \"ecms.s_min\": 50, \"ecms.s_max\": 0.001", HEV_ERR_INCONSISTENT,
         "ecms.s_min: must not exceed ecms.s_max (0.001), got 50");
  expect(", \"ecms.s_min\": 2, \"ecms.s_max\": 2, \"ecms.s_const\": 2", HEV_OK, NULL); /* s fixed: allowed */
  expect(", \"ecms.s_const\": 30", HEV_ERR_INCONSISTENT,
         "ecms.s_const: must be within [ecms.s_min, ecms.s_max] = [0.1, 20], got 30");
  expect(", \"ecms.s_max\": 2", HEV_ERR_INCONSISTENT, "ecms.s_const: must be within [ecms.s_min, ecms.s_max] = [0.1, 2], got 2.5, the default");
  expect(", \"ecms.soc_target\": 0.05", HEV_ERR_INCONSISTENT,
         "ecms.soc_target: must be within [battery.soc_min, battery.soc_max] = [0.2, 0.9], got 0.05");
  /* fig. 6's thresholds out of order, against a derived neighbour */
  expect(", \"supervisor.soc_min\": 0.85", HEV_ERR_INCONSISTENT,
         "supervisor.soc_min: must not exceed supervisor.soc_max (0.7, derived), got 0.85");
  expect(", \"supervisor.soc_inf\": 0.5, \"supervisor.soc_min\": 0.4", HEV_ERR_INCONSISTENT,
         "supervisor.soc_inf: must not exceed supervisor.soc_min (0.4), got 0.5");
  expect(", \"supervisor.soc_max\": 0.7, \"supervisor.soc_sup\": 0.65", HEV_ERR_INCONSISTENT,
         "supervisor.soc_max: must not exceed supervisor.soc_sup (0.65), got 0.7");
  /* equal thresholds collapse a region: allowed */
  expect(", \"supervisor.soc_inf\": 0.5, \"supervisor.soc_min\": 0.5, \"supervisor.soc_max\": 0.6,"
         " \"supervisor.soc_sup\": 0.6", HEV_OK, NULL);
}

static void battery_and_architecture(void **state) {
  (void)state;
  hev_spec *s = NULL;
  assert_int_equal(hev_spec_from_json(ctx, "{\"battery\": {\"energy_kWh\": 1.2}}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "a conventional vehicle has no traction battery");
  assert_int_equal(hev_spec_from_json(ctx, "{\"architecture\": \"parallel\", \"em.p0.rated_power_kW\": 12}", &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "battery.energy_kWh: a parallel hybrid needs a traction battery");
  assert_int_equal(hev_spec_from_json(ctx, "{\"battery.cells_series\": 100}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "battery.cells_series: given, but the vehicle has no traction battery");
  assert_int_equal(hev_spec_from_json(ctx, "{\"battery.chemistry\": \"lfp\"}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "battery.chemistry: given, but the vehicle has no traction battery");
  /* keys of other absent components */
  assert_int_equal(hev_spec_from_json(ctx, "{\"eps\": {\"hv_aux_W\": 3000}}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "eps.hv_aux_W: given, but a conventional vehicle has no HV bus (architecture is "
                                "conventional)");
  /* a machine on a conventional car: its key and value */
  assert_int_equal(hev_spec_from_json(ctx, "{\"em.p2.rated_power_kW\": 20}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "em.p2.rated_power_kW: a conventional vehicle has no electric machine, got 20");
  /* a power split with the paper's vehicle 6 machines */
  assert_int_equal(hev_spec_from_json(ctx,
                                      "{\"architecture\": \"power_split\", \"em\": {\"p2_pla\": {\"rated_power_kW\": 42},"
                                      " \"p3f\": {\"rated_power_kW\": 53}}, \"battery\": {\"chemistry\": \"nimh\","
                                      " \"energy_kWh\": 1.3, \"nominal_voltage_V\": 201.6}, \"planetary.ratio\": 2.6}",
                                      &s),
                   HEV_OK);
  /* 201.6 V / 1.2 V = 168 NiMH cells, 1.3 kWh / 201.6 V = 6.448 Ah */
  assert_double_near(get(s, "battery.cells_series"), 168.0, 0.0);
  assert_double_near(get(s, "battery.cell_capacity_Ah"), 1300.0 / 201.6, 1e-12);
  assert_double_near(get(s, "battery.coulombic_efficiency"), 0.905, 0.0);
  hev_spec_destroy(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(derived_defaults),
    cmocka_unit_test(bad_machine_data),
    cmocka_unit_test(bad_battery_data),
    cmocka_unit_test(battery_and_architecture),
    cmocka_unit_test(control_keys_in_order),
    cmocka_unit_test(user_battery_tables),
    cmocka_unit_test(reviewed_rules),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
