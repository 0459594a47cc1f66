/* Vehicle descriptions: keys, types, ranges, JSON positions, presets. */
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
#include "model/fuel.h"
#include "core/core.h"
#include "spec/keys.h"
#include "spec/params.h"


#include "support/spec_ctx.h"

static void defaults_and_nesting(void **state) {
  (void)state;
  hev_spec *s = NULL;
  assert_int_equal(hev_spec_from_json(ctx, "{}", &s), HEV_OK);
  assert_double_near(get(s, "mass_kg"), 1500.0, 0.0);
  assert_double_near(get(s, "rotating_mass_fraction"), 0.03, 0.0);
  /* derived default: 1.1 x rated speed */
  assert_double_near(get(s, "ice.max_speed_rpm"), 6050.0, 1e-9);
  const char *fam = NULL;
  assert_int_equal(hev_spec_get_string(s, "ice.family", &fam), HEV_OK);
  assert_string_equal(fam, "si");
  assert_int_equal(hev_spec_is_set(s, "mass_kg"), 0);
  hev_spec_destroy(s);

  const char *doc = "{\"mass_kg\": 1620, \"roadload\": {\"f0_N\": 99.5}, \"roadload.f2_N_per_kmh2\": 0.04,"
                    " \"fuel\": {\"type\": \"diesel_b7\"}, \"gearbox\": {\"ratios\": [4, 2, 1]}}";
  assert_int_equal(hev_spec_from_json(ctx, doc, &s), HEV_OK);
  assert_double_near(get(s, "mass_kg"), 1620.0, 0.0);
  assert_double_near(get(s, "roadload.f0_N"), 99.5, 0.0);
  assert_double_near(get(s, "roadload.f2_N_per_kmh2"), 0.04, 0.0);
  assert_int_equal(hev_spec_is_set(s, "mass_kg"), 1);
  assert_int_equal(hev_spec_get_string(s, "ice.family", &fam), HEV_OK);
  assert_string_equal(fam, "diesel"); /* derived from the fuel */
  const double *r;
  int32_t n;
  assert_int_equal(hev_spec_get_array(s, "gearbox.ratios", &r, &n), HEV_OK);
  assert_int_equal(n, 3);
  assert_double_near(r[2], 1.0, 0.0);
  hev_spec_destroy(s);
}

static void malformed_json_names_line_and_column(void **state) {
  (void)state;
  hev_spec *s = (hev_spec *)&s; /* must be reset to NULL */
  assert_int_equal(hev_spec_from_json(ctx, "{\n  \"mass_kg\": 1500,\n  \"roadload\": {\"f0_N\": }\n}", &s),
                   HEV_ERR_PARSE);
  assert_null(s);
  CONTAINS(hev_last_error(ctx), "<json>:3:");
  assert_int_equal(hev_spec_from_json(ctx, "[1, 2]", &s), HEV_ERR_PARSE);
  CONTAINS(hev_last_error(ctx), "must be a JSON object");
  assert_int_equal(hev_spec_from_json(ctx, "{\"mass_kg\": 1, \"mass_kg\": 2}", &s), HEV_ERR_PARSE);
  CONTAINS(hev_last_error(ctx), "duplicate");
  /* the same key nested and dotted */
  assert_int_equal(hev_spec_from_json(ctx, "{\"roadload\": {\"f0_N\": 120},\n \"roadload.f0_N\": 130}", &s),
                   HEV_ERR_PARSE);
  CONTAINS(hev_last_error(ctx), "<json>:2:2: roadload.f0_N: given twice in one document");
}

static void bad_values_name_key_value_rule_and_position(void **state) {
  (void)state;
  hev_spec *s = NULL;
  assert_int_equal(hev_spec_from_json(ctx, "{\n \"mass_kg\": 1500,\n \"roadlod\": {\"f0_N\": 1}\n}", &s), HEV_ERR_KEY);
  CONTAINS(hev_last_error(ctx), "roadlod.f0_N");
  CONTAINS(hev_last_error(ctx), "<json>:3:");

  assert_int_equal(hev_spec_from_json(ctx, "{\n  \"mass_kg\": -3\n}", &s), HEV_ERR_RANGE);
  CONTAINS(hev_last_error(ctx), "<json>:2:3: mass_kg: must be >= 50, got -3");

  assert_int_equal(hev_spec_from_json(ctx, "{\"mass_kg\": \"heavy\"}", &s), HEV_ERR_TYPE);
  CONTAINS(hev_last_error(ctx), "mass_kg: must be a number, got a string");

  assert_int_equal(hev_spec_from_json(ctx, "{\"ice\": {\"rated_power_kW\": [1]}}", &s), HEV_ERR_TYPE);
  CONTAINS(hev_last_error(ctx), "ice.rated_power_kW");

  assert_int_equal(hev_spec_from_json(ctx, "{\"fuel\": {\"type\": \"kerosene\"}}", &s), HEV_ERR_RANGE);
  CONTAINS(hev_last_error(ctx), "fuel.type: must be one of petrol_e10|");
  CONTAINS(hev_last_error(ctx), "got 'kerosene'");

  assert_int_equal(hev_spec_from_json(ctx, "{\"gearbox\": {\"ratios\": [3, \"x\"]}}", &s), HEV_ERR_TYPE);
  CONTAINS(hev_last_error(ctx), "gearbox.ratios: element 1 must be a number");

  assert_int_equal(hev_spec_from_json(ctx, "{\"gearbox\": {\"ratios\": [3, 40]}}", &s), HEV_ERR_RANGE);
  CONTAINS(hev_last_error(ctx), "element 1: gearbox.ratios: must be <= 25, got 40");

  assert_int_equal(hev_spec_from_json(ctx, "{\"architecture\": \"series\"}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "a series drive needs a generator on the ICE shaft");

  /* an empty object sets nothing: refused unless it is a group of keys
   * (it was accepted for any name, a misspelt group or a key's too) */
  assert_int_equal(hev_spec_from_json(ctx, "{\"roadlod\": {}}", &s), HEV_ERR_KEY);
  CONTAINS(hev_last_error(ctx), "1:2: unknown key 'roadlod'");
  assert_int_equal(hev_spec_from_json(ctx, "{\"mass_kg\": {}}", &s), HEV_ERR_TYPE);
  CONTAINS(hev_last_error(ctx), "mass_kg: must be a number, got an object");
  /* a key given a non-empty object is the key's wrong type, not "unknown key 'mass_kg.x'" */
  assert_int_equal(hev_spec_from_json(ctx, "{\"mass_kg\": {\"x\": 1}}", &s), HEV_ERR_TYPE);
  CONTAINS(hev_last_error(ctx), "mass_kg: must be a number, got an object");
  assert_int_equal(hev_spec_from_json(ctx, "{\"gearbox\": {\"ratios\": {}}}", &s), HEV_ERR_TYPE);
  CONTAINS(hev_last_error(ctx), "gearbox.ratios: must be an array of numbers, got an object");
  assert_int_equal(hev_spec_from_json(ctx, "{\"x\": {\"y\": {}}}", &s), HEV_ERR_KEY);
  CONTAINS(hev_last_error(ctx), "unknown key 'x.y'");
  assert_int_equal(hev_spec_from_json(ctx, "{\"roadload\": {}, \"em\": {\"p2\": {}}}", &s), HEV_OK);
  hev_spec_destroy(s);
  /* a UTF-8 byte-order mark is skipped, as the CSV readers skip it; positions
   * count from after it */
  assert_int_equal(hev_spec_from_json(ctx, "\xEF\xBB\xBF{\"mass_kg\": 1600}", &s), HEV_OK);
  hev_spec_destroy(s);
  assert_int_equal(hev_spec_from_json(ctx, "\xEF\xBB\xBF{\n \"mass_kg\": -3}", &s), HEV_ERR_RANGE);
  CONTAINS(hev_last_error(ctx), "2:2: mass_kg: must be >= 50, got -3");
}

static void rules_between_keys(void **state) {
  (void)state;
  hev_spec *s = NULL;
  assert_int_equal(hev_spec_from_json(ctx, "{\"ice\": {\"idle_speed_rpm\": 2900, \"rated_speed_rpm\": 2500}}", &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "ice.idle_speed_rpm: must be below ice.rated_speed_rpm (2500), got 2900");
  assert_int_equal(hev_spec_from_json(ctx, "{\"gearbox\": {\"ratios\": [3, 3.5]}}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "gearbox.ratios: must be strictly decreasing, element 1 is 3.5 after 3");
  /* the lumped ICE model holds the thermostat's temperature at most: above
   * it a start or an ambient would be clamped, so they are refused */
  assert_int_equal(hev_spec_from_json(ctx, "{\"ice\": {\"initial_temperature_C\": 120}}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "ice.initial_temperature_C: 120 is above ice.thermal.thermostat_C (90)");
  assert_int_equal(hev_spec_from_json(ctx, "{\"ambient_C\": 40, \"ice\": {\"thermal\": {\"thermostat_C\": 30}}}", &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "ambient_C: 40 is above ice.thermal.thermostat_C (30)");
  assert_int_equal(hev_spec_from_json(ctx, "{\"ice\": {\"initial_temperature_C\": 90}}", &s), HEV_OK); /* at it */
  hev_spec_destroy(s);
  /* null takes a base preset's key back: a user map of P2's efficiency on a
   * preset that gives its peak efficiency */
  static const char *const user_map =
      "\"map\": {\"speed_rpm\": [0, 16000], \"torque_Nm\": [0, 300], \"efficiency\": [0.9, 0.9, 0.9, 0.9]}";
  char doc[512];
  snprintf(doc, sizeof doc, "{\"base\": \"parallel-full-suv\", \"em\": {\"p2\": {%s}}}", user_map);
  assert_int_equal(hev_spec_from_json(ctx, doc, &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "em.p2.peak_efficiency: given, but a user map (em.p2.map.efficiency) sets the "
                                "efficiency itself; if a base preset gives it, null in the vehicle file (or "
                                "hev_spec_unset) takes it back");
  snprintf(doc, sizeof doc, "{\"base\": \"parallel-full-suv\", \"em\": {\"p2\": {\"peak_efficiency\": null, %s}}}",
           user_map);
  assert_int_equal(hev_spec_from_json(ctx, doc, &s), HEV_OK);
  hev_spec_destroy(s);
  /* null on a group is refused, naming the way */
  assert_int_equal(hev_spec_from_json(ctx, "{\"battery\": null}", &s), HEV_ERR_TYPE);
  CONTAINS(hev_last_error(ctx), "battery: a group of keys; null takes back one key at a time");
  /* null on a key nobody gave is no error: the default stays */
  assert_int_equal(hev_spec_from_json(ctx, "{\"mass_kg\": null}", &s), HEV_OK);
  assert_double_near(get(s, "mass_kg"), 1500.0, 0.0);
  hev_spec_destroy(s);
  /* keys of what the vehicle lacks are refused, not ignored: a conventional
   * vehicle's controller keys, a power split's or series drive's clutch */
  assert_int_equal(hev_spec_from_json(ctx, "{\"supervisor\": {\"max_ep_kW\": 5}}", &s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "supervisor.max_ep_kW: given, but a conventional vehicle has no hybrid controller "
                                "(ECMS, supervisor, ICE manager) (architecture is conventional)");
  assert_int_equal(hev_spec_from_json(ctx, "{\"base\": \"powersplit-full-hatchback\", \"clutch\": {\"disconnect\": \"no\"}}",
                                      &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "clutch.disconnect: given, but the ICE never drives the wheels through a clutch and "
                                "the gearbox (architecture is series or power_split)");
  /* the gear-selection rule where the ICE never drives through the gearbox:
   * a power split, a series drive (with a P2 machine too) */
  assert_int_equal(hev_spec_from_json(ctx, "{\"base\": \"powersplit-full-hatchback\", \"gearbox\": {\"selection\": \"rule\"}}",
                                      &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "gearbox.selection: given, but the ICE never drives the wheels through the gearbox "
                                "(architecture is series or power_split)");
  assert_int_equal(hev_spec_from_json(ctx,
                                      "{\"base\": \"series-rex-hatchback\", \"gearbox\": {\"selection\": \"rule\"}, "
                                      "\"em\": {\"p2\": {\"rated_power_kW\": 60}}}",
                                      &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "gearbox.selection: given, but the ICE never drives");
  assert_int_equal(hev_spec_from_json(ctx, "{\"base\": \"series-parallel-phev-suv\", \"gearbox\": {\"selection\": \"rule\"}}",
                                      &s),
                   HEV_OK);
  hev_spec_destroy(s);
  assert_int_equal(hev_spec_from_json(ctx, "{\"gearbox\": {\"selection\": \"shift map\"}}", &s), HEV_ERR_RANGE);
  CONTAINS(hev_last_error(ctx), "gearbox.selection");
  /* and the gear-selection rules do not bind them: an ICE of 1000 rpm rated
   * speed below gearbox.shift_min_speed_rpm (1150) */
  assert_int_equal(hev_spec_from_json(ctx, "{\"base\": \"powersplit-full-hatchback\", \"ice\": {\"rated_speed_rpm\": 1000, "
                                           "\"idle_speed_rpm\": 800}}",
                                      &s),
                   HEV_OK);
  hev_spec_destroy(s);
  assert_int_equal(hev_spec_from_json(ctx, "{\"ice\": {\"rated_speed_rpm\": 1000, \"idle_speed_rpm\": 800}}", &s),
                   HEV_ERR_INCONSISTENT); /* a conventional vehicle's gears still must */
  CONTAINS(hev_last_error(ctx), "gearbox.shift_min_speed_rpm");
  assert_int_equal(hev_spec_from_json(ctx, "{\"ice\": {\"fuel_map\": {\"speed_rpm\": [1000, 2000]}}}", &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "give all three or none (1 given)");
  assert_int_equal(hev_spec_from_json(ctx,
                                      "{\"ice\": {\"fuel_map\": {\"speed_rpm\": [1000, 2000], \"torque_Nm\": [0, 50, 100],"
                                      " \"fuel_g_per_s\": [1, 2, 3, 4, 5]}}}",
                                      &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "must have 2 x 3 = 6 elements");
  /* a road load that turns negative: 120 - 10 v + 0.001 v^2 at 540 km/h is -4988.4 N */
  assert_int_equal(hev_spec_from_json(ctx, "{\"roadload\": {\"f1_N_per_kmh\": -10, \"f2_N_per_kmh2\": 0.001}}", &s),
                   HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "must not be negative up to 540 km/h");
  CONTAINS(hev_last_error(ctx), "-4988.4 N at 540 km/h");
  /* One key at a time may pass through an inconsistent state; validate says so. */
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.idle_speed_rpm", 2990), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.rated_speed_rpm", 2500), HEV_OK);
  assert_int_equal(hev_spec_validate(s), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_spec_error(s), "ice.idle_speed_rpm");
  hev_spec_destroy(s);
}

static void setters(void **state) {
  (void)state;
  hev_spec *s = NULL;
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "mass_kg", -5), HEV_ERR_RANGE);
  assert_string_equal(hev_spec_error(s), "mass_kg: must be >= 50, got -5");
  /* a refused value prints with the digits that tell it from the bound */
  assert_int_equal(hev_spec_set(s, "mass_kg", 49.99999999999999), HEV_ERR_RANGE);
  assert_string_equal(hev_spec_error(s), "mass_kg: must be >= 50, got 49.99999999999999");
  assert_int_equal(hev_spec_set(s, "mass_kg", nextafter(60000.0, 1e9)), HEV_ERR_RANGE);
  assert_string_equal(hev_spec_error(s), "mass_kg: must be <= 60000, got 60000.00000000001");
  assert_double_near(get(s, "mass_kg"), 1500.0, 0.0); /* unchanged */
  assert_int_equal(hev_spec_set(s, "mass_kg", NAN), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(s), "mass_kg: must be a finite number, got nan");
  assert_int_equal(hev_spec_set(s, "mass_kg", INFINITY), HEV_ERR_RANGE);
  assert_int_equal(hev_spec_set(s, "no.such_key", 1), HEV_ERR_KEY);
  CONTAINS(hev_spec_error(s), "unknown key 'no.such_key'");
  assert_int_equal(hev_spec_set(s, "fuel.type", 1), HEV_ERR_TYPE);
  assert_int_equal(hev_spec_set(s, "alternator.efficiency", 0.2), HEV_ERR_RANGE); /* exclusive bound */
  CONTAINS(hev_spec_error(s), "must be > 0.2");
  assert_int_equal(hev_spec_set(s, "mass_kg", 1234.5), HEV_OK);
  assert_string_equal(hev_spec_error(s), "");

  assert_int_equal(hev_spec_set_text(s, "mass_kg", "1700"), HEV_OK);
  assert_double_near(get(s, "mass_kg"), 1700.0, 0.0);
  assert_int_equal(hev_spec_set_text(s, "mass_kg", "nan"), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(s), "mass_kg");
  assert_int_equal(hev_spec_set_text(s, "mass_kg", "12kg"), HEV_ERR_TYPE);
  CONTAINS(hev_spec_error(s), "mass_kg: must be a decimal number, got '12kg'");
  assert_int_equal(hev_spec_set_text(s, "mass_kg", "0x600"), HEV_ERR_TYPE);
  assert_int_equal(hev_spec_set_text(s, "mass_kg", " 1.6e3 "), HEV_OK);
  assert_double_near(get(s, "mass_kg"), 1600.0, 0.0);
  assert_int_equal(hev_spec_set_text(s, "mass_kg", "-inf"), HEV_ERR_RANGE);
  assert_int_equal(hev_spec_set_text(s, "mass_kg", "1e999"), HEV_ERR_RANGE); /* overflows: the text quoted */
  CONTAINS(hev_spec_error(s), "mass_kg: must be a finite number, got '1e999'");
  /* a nonzero value below DBL_MIN would read as 0: refused, not rounded */
  assert_int_equal(hev_spec_set_text(s, "rotating_mass_fraction", "1e-400"), HEV_ERR_RANGE);
  assert_string_equal(hev_spec_error(s), "rotating_mass_fraction: '1e-400' is below the smallest nonzero number "
                                         "read (2.2250738585072014e-308); write 0 for zero");
  assert_int_equal(hev_spec_set_text(s, "rotating_mass_fraction", "0e-400"), HEV_OK); /* zero is zero */
  assert_double_near(get(s, "rotating_mass_fraction"), 0.0, 0.0);
  char longest[300];
  memset(longest, '0', sizeof longest);
  longest[299] = '\0';
  assert_int_equal(hev_spec_set_text(s, "mass_kg", longest), HEV_ERR_TYPE);
  assert_string_equal(hev_spec_error(s), "mass_kg: a number of at most 255 characters, got 299");
  assert_double_near(get(s, "mass_kg"), 1600.0, 0.0); /* every refusal left it as it was */
  assert_int_equal(hev_spec_set_text(s, "fuel.type", "diesel_b7"), HEV_OK);
  assert_int_equal(hev_spec_set_text(s, "gearbox.ratios", "[3.5, 2.0, 1.2]"), HEV_OK);
  assert_int_equal(hev_spec_set_text(s, "gearbox.ratios", "3.5"), HEV_ERR_TYPE);
  assert_int_equal(hev_spec_set_text(s, "gearbox.ratios", "[]"), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(s), "must have 1 to 16 elements, got 0");
  double r[] = {4.0, NAN};
  assert_int_equal(hev_spec_set_array(s, "gearbox.ratios", r, 2), HEV_ERR_RANGE);
  assert_int_equal(hev_spec_set_array(s, "gearbox.ratios", NULL, 2), HEV_ERR_ARG);
  /* text is UTF-8, as a vehicle file's JSON is: a stray byte, a surrogate or
   * an overlong form is refused wherever the text comes from */
  assert_int_equal(hev_spec_set_string(s, "name", "a\xff b"), HEV_ERR_TYPE);
  assert_string_equal(hev_spec_error(s), "name: must be UTF-8 text, byte 2 (0xff) is not");
  assert_int_equal(hev_spec_set_string(s, "name", "x\xed\xa0\x80"), HEV_ERR_TYPE); /* U+D800 */
  assert_int_equal(hev_spec_set_string(s, "name", "\xc0\xaf"), HEV_ERR_TYPE);       /* overlong '/' */
  assert_int_equal(hev_spec_set_string(s, "name", "Prius \xc2\xab" "4\xc2\xbb \xe6\x97\xa5 \xf0\x9f\x9a\x97"), HEV_OK);
  assert_int_equal(hev_spec_set_string(s, "name", "test car"), HEV_OK);
  const char *name;
  assert_int_equal(hev_spec_get_string(s, "name", &name), HEV_OK);
  assert_string_equal(name, "test car");
  assert_int_equal(hev_spec_get_string(s, "mass_kg", &name), HEV_ERR_TYPE);
  assert_int_equal(hev_spec_get(s, "name", r), HEV_ERR_TYPE);
  assert_int_equal(hev_spec_get(s, "nope", r), HEV_ERR_KEY);
  assert_int_equal(hev_spec_get(NULL, "mass_kg", r), HEV_ERR_ARG);

  /* unset: back to the table's default (lv.load_W: 300 W, paper appendix B.2) */
  assert_int_equal(hev_spec_set(s, "lv.load_W", 500.0), HEV_OK);
  assert_double_near(get(s, "lv.load_W"), 500.0, 0.0);
  assert_int_equal(hev_spec_unset(s, "lv.load_W"), HEV_OK);
  assert_double_near(get(s, "lv.load_W"), 300.0, 0.0);
  assert_int_equal(hev_spec_unset(s, "lv.lod_W"), HEV_ERR_KEY);
  CONTAINS(hev_spec_error(s), "unknown key 'lv.lod_W'");
  assert_int_equal(hev_spec_unset(s, NULL), HEV_ERR_ARG);
  CONTAINS(hev_spec_error(s), "key must not be NULL");
  assert_int_equal(hev_spec_unset(NULL, "lv.load_W"), HEV_ERR_ARG);

  hev_spec *c = NULL;
  assert_int_equal(hev_spec_clone(ctx, s, &c), HEV_OK);
  hev_spec_destroy(s);
  assert_double_near(get(c, "mass_kg"), 1600.0, 0.0); /* the copy is independent */
  hev_spec_destroy(c);
  hev_spec_destroy(NULL);
}

static void presets_and_base(void **state) {
  (void)state;
  assert_true(hev_preset_count() >= 2);
  int found = 0;
  for (int32_t i = 0; i < hev_preset_count(); i++) {
    hev_spec *s = NULL;
    assert_non_null(hev_preset_name(i));
    assert_true(strlen(hev_preset_description(i)) > 10);
    assert_int_equal(hev_spec_from_preset(ctx, hev_preset_name(i), &s), HEV_OK);
    hev_spec_destroy(s);
    found += strcmp(hev_preset_name(i), "conventional") == 0;
  }
  assert_int_equal(found, 1);
  assert_null(hev_preset_name(hev_preset_count()));
  assert_null(hev_preset_name(-1));
  hev_spec *s = NULL;
  assert_int_equal(hev_spec_from_preset(ctx, "warp_drive", &s), HEV_ERR_NOT_FOUND);
  CONTAINS(hev_last_error(ctx), "no preset named 'warp_drive'");
  /* A file based on a preset overrides only what it names. */
  assert_int_equal(hev_spec_from_json(ctx, "{\"base\": \"conventional_diesel\", \"mass_kg\": 1700}", &s), HEV_OK);
  assert_double_near(get(s, "mass_kg"), 1700.0, 0.0);
  assert_double_near(get(s, "ice.rated_power_kW"), 85.0, 0.0);   /* from conventional_diesel */
  assert_double_near(get(s, "roadload.f0_N"), 120.0, 0.0);       /* from its base, conventional */
  hev_spec_destroy(s);
  assert_int_equal(hev_spec_from_json(ctx, "{\"base\": \"nope\"}", &s), HEV_ERR_NOT_FOUND);
  CONTAINS(hev_last_error(ctx), "nope");
}

static void files(void **state) {
  (void)state;
  hev_spec *s = NULL;
  assert_int_equal(hev_spec_from_file(ctx, "/nonexistent/dir/car.json", &s), HEV_ERR_IO);
  CONTAINS(hev_last_error(ctx), "/nonexistent/dir/car.json: cannot open");
  char path[] = "test_spec_tmp.json";
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs("{\n  \"mass_kg\": 1500,\n  \"wheel\": {\"radius_m\": 9}\n}\n", f);
  fclose(f);
  assert_int_equal(hev_spec_from_file(ctx, path, &s), HEV_ERR_RANGE);
  CONTAINS(hev_last_error(ctx), "test_spec_tmp.json:3:13: wheel.radius_m: must be <= 1.5, got 9");
  remove(path);
}

static void introspection(void **state) {
  (void)state;
  /* the key's choices are exactly the fuels the model knows */
  assert_string_equal(hev__keys[HEV__K_FUEL].choices, hev__fuel_choices());
  /* the machines' key prefixes in messages are those of the key table */
  for (int p = 0; p < HEV_EM_COUNT; p++) {
    char key[64];
    int32_t at = -1;
    snprintf(key, sizeof key, "%s.rated_power_kW", hev__em_key_prefix[p]);
    assert_int_equal(hev_param_find(key, &at), HEV_OK);
    assert_int_equal(at, HEV__EM_KEY(p, POWER));
  }
  int32_t n = hev_param_count();
  assert_true(n > 20);
  hev_param_desc d = HEV_PARAM_DESC_INIT;
  int32_t idx = -1;
  assert_int_equal(hev_param_find("mass_kg", &idx), HEV_OK);
  assert_int_equal(hev_param_info(idx, &d), HEV_OK);
  assert_string_equal(d.name, "mass_kg");
  assert_string_equal(d.unit, "kg");
  assert_int_equal(d.type, HEV_PARAM_NUMBER);
  assert_double_near(d.default_value, 1500.0, 0.0);
  assert_int_equal(hev_param_find("nope", &idx), HEV_ERR_KEY);
  assert_int_equal(hev_param_info(n, &d), HEV_ERR_ARG);
  d.struct_size = 4;
  assert_int_equal(hev_param_info(0, &d), HEV_ERR_ARG);
  /* every key: a name, a unit string, a description, a default text */
  for (int32_t i = 0; i < n; i++) {
    hev_param_desc e = HEV_PARAM_DESC_INIT;
    assert_int_equal(hev_param_info(i, &e), HEV_OK);
    assert_true(strlen(e.name) > 0 && strlen(e.description) > 10);
    assert_non_null(e.unit);
    assert_true(strlen(e.default_text) > 0 || e.type == HEV_PARAM_STRING);
    if (e.type == HEV_PARAM_NUMBER && !isnan(e.default_value))
      assert_true(e.default_value >= e.min_value && e.default_value <= e.max_value);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(defaults_and_nesting),
    cmocka_unit_test(malformed_json_names_line_and_column),
    cmocka_unit_test(bad_values_name_key_value_rule_and_position),
    cmocka_unit_test(rules_between_keys),
    cmocka_unit_test(setters),
    cmocka_unit_test(presets_and_base),
    cmocka_unit_test(files),
    cmocka_unit_test(introspection),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
