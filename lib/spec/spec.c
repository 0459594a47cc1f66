/* Storage, typed access, defaults and the rules between keys.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "spec/spec.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/battery.h"
#include "model/em.h"
#include "model/fuel.h"
#include "powertrain/layout.h"
#include "spec/params.h"

static const double default_gear_ratios[] = {3.62, 2.12, 1.39, 1.03, 0.81, 0.67};

struct hev_spec *hev__spec_new(const hev__alloc *a) {
  struct hev_spec *s = hev__calloc(a, 1, sizeof *s);
  if (s) s->alloc = *a;
  return s;
}

static void slot_clear(const hev__alloc *a, hev__slot *sl) {
  hev__free(a, sl->str);
  hev__free(a, sl->arr);
  memset(sl, 0, sizeof *sl);
}

void hev__spec_free(struct hev_spec *s) {
  if (!s) return;
  hev__alloc a = s->alloc;
  for (int32_t i = 0; i < HEV__KEY_COUNT; i++) slot_clear(&a, &s->slot[i]);
  hev__free(&a, s);
}

/* All-or-nothing: on failure dst is left as it was. */
int hev__spec_copy(struct hev_spec *dst, const struct hev_spec *src) {
  hev__slot tmp[HEV__KEY_COUNT];
  memset(tmp, 0, sizeof tmp);
  for (int32_t i = 0; i < HEV__KEY_COUNT; i++) {
    const hev__slot *from = &src->slot[i];
    tmp[i] = *from;
    tmp[i].str = NULL;
    tmp[i].arr = NULL;
    int bad = 0;
    if (from->str) bad |= (tmp[i].str = hev__strdup(&dst->alloc, from->str)) == NULL;
    if (from->arr) {
      tmp[i].arr = hev__calloc(&dst->alloc, (size_t)from->n, sizeof(double));
      if (tmp[i].arr)
        memcpy(tmp[i].arr, from->arr, (size_t)from->n * sizeof(double));
      else
        bad = 1;
    }
    if (bad) {
      for (int32_t j = 0; j <= i; j++) slot_clear(&dst->alloc, &tmp[j]);
      return HEV_ERR_NOMEM;
    }
  }
  for (int32_t i = 0; i < HEV__KEY_COUNT; i++) {
    slot_clear(&dst->alloc, &dst->slot[i]);
    dst->slot[i] = tmp[i];
  }
  memcpy(dst->source, src->source, sizeof dst->source);
  return HEV_OK;
}

/* ------------------------------------------------------------ defaults */

static int fuel_is_diesel(const struct hev_spec *s) {
  const hev__fuel *f = hev__fuel_find(hev__spec_str(s, HEV__K_FUEL));
  return f && f->compression_ignition;
}

/* Nominal cell voltages that size the cell count from the pack voltage:
 * the sources' nominal values (lib/data/batteries/README.md). */
/* The chemistry's nominal cell voltage (the battery model's table). */
static double nominal_cell_voltage(int32_t chem) {
  hev__battery_chem_info ci;
  if (hev__battery_chemistry_info(chem, &ci) != HEV_OK) hev__battery_chemistry_info(HEV__CHEM_NMC, &ci);
  return ci.nominal_voltage_V;
}

/* Machine keys: the key's position and field, if id is one of them. */
static int em_key(int32_t id, int32_t *pos, int32_t *field) {
  if (id < HEV__K_EM_P0_POWER || id >= HEV__K_EM_P0_POWER + HEV_EM_COUNT * HEV__EM_KEYS_PER_POS) return 0;
  *pos = (id - HEV__K_EM_P0_POWER) / HEV__EM_KEYS_PER_POS;
  *field = (id - HEV__K_EM_P0_POWER) % HEV__EM_KEYS_PER_POS;
  return 1;
}

static double derived_em(const struct hev_spec *s, int32_t pos, int32_t field) {
  double p_W = 1000.0 * hev__spec_num(s, HEV__EM_KEY(pos, POWER));
  switch (field + HEV__K_EM_P0_POWER) {
    case HEV__K_EM_P0_TORQUE: {
      /* base speed a quarter of the maximum speed: constant power over 4:1 */
      double base = hev__spec_num(s, HEV__EM_KEY(pos, SPEED)) / 4.0 * (3.14159265358979323846 / 30.0);
      return p_W > 0.0 ? p_W / base : 0.0;
    }
    case HEV__K_EM_P0_MOTOR_POWER:
    case HEV__K_EM_P0_GEN_POWER: return p_W / 1000.0;
    case HEV__K_EM_P0_PEAK_EFF: return p_W > 0.0 ? hev__em_default_peak_efficiency(p_W) : 0.9;
    default: return 0.0;
  }
}

static double chem_limit(const struct hev_spec *s, int32_t id) {
  hev__battery_chem_info ci;
  if (hev__battery_chemistry_info(hev__spec_choice(s, HEV__K_BAT_CHEM), &ci) != HEV_OK) return 0.0;
  double ah = hev__spec_num(s, HEV__K_BAT_CELL_AH);
  switch (id) {
    case HEV__K_BAT_VMIN: return ci.voltage_min_V;
    case HEV__K_BAT_VMAX: return ci.voltage_max_V;
    case HEV__K_BAT_IMAX_DIS: return ci.c_rate_discharge * ah;
    case HEV__K_BAT_IMAX_CHG: return ci.c_rate_charge * ah;
    default: return ci.coulombic_efficiency;
  }
}

static double derived_num(const struct hev_spec *s, int32_t id) {
  int32_t pos, field;
  if (em_key(id, &pos, &field)) return derived_em(s, pos, field);
  switch (id) {
    case HEV__K_ECMS_SOC_TARGET: return hev__spec_num(s, HEV__K_BAT_SOC0);
    /* grid convergence on WLTC 3b, charge-sustaining (docs/model/hybrid.md):
     * a power split's CO2 moves by 1.2 % from 12 to 25 ICE speeds and 0.3 %
     * from 25 to 50; a series drive's by 0.2 % from 12 to 50 */
    case HEV__K_CTRL_ICE_SPEEDS: return hev__spec_choice(s, HEV__K_ARCHITECTURE) == HEV__ARCH_POWER_SPLIT ? 25.0 : 12.0;
    case HEV__K_ICE_T0:
    case HEV__K_BAT_T0: return hev__spec_num(s, HEV__K_AMBIENT);
    case HEV__K_BAT_HEATCAP: return 15.0 + 10.0 * hev__spec_num(s, HEV__K_BAT_ENERGY); /* 1 kJ/(kg K) */
    case HEV__K_SUP_SOC_INF:
    case HEV__K_SUP_SOC_MIN:
    case HEV__K_SUP_SOC_MAX:
    case HEV__K_SUP_SOC_SUP: {
      /* around the charge-sustaining target, by the dSoC of eq. 12: the
       * normal swing target +- dSoC, the aggressive limits +- 2 dSoC, inside
       * the battery's window */
      static const double k[] = {-2.0, -1.0, 1.0, 2.0};
      double lo = hev__spec_num(s, HEV__K_BAT_SOC_MIN), hi = hev__spec_num(s, HEV__K_BAT_SOC_MAX);
      double x = hev__spec_num(s, HEV__K_ECMS_SOC_TARGET) + k[id - HEV__K_SUP_SOC_INF] * hev__spec_num(s, HEV__K_ECMS_DSOC);
      return x < lo ? lo : x > hi ? hi : x;
    }
    case HEV__K_SUP_MAX_NO_EA: return hev__spec_num(s, HEV__K_ICE_POWER);
    case HEV__K_SUP_MAX_EP:
    case HEV__K_SUP_MAX_EA: {
      /* machines that drive without the ICE (P2 behind the clutch, P3, P4) */
      static const int32_t ep[] = {HEV_EM_P2, HEV_EM_P3F, HEV_EM_P3R, HEV_EM_P4F, HEV_EM_P4R};
      double kw = 0.0;
      if (id == HEV__K_SUP_MAX_EP) {
        for (int i = 0; i < 5; i++) kw += hev__spec_num(s, HEV__EM_KEY(ep[i], POWER));
        return kw;
      }
      for (int32_t p = 0; p < HEV_EM_COUNT; p++)
        if (p != HEV_EM_P2_PLA) kw += hev__spec_num(s, HEV__EM_KEY(p, POWER));
      return kw + hev__spec_num(s, HEV__K_ICE_POWER);
    }
    case HEV__K_BAT_SERIES: {
      double n = floor(hev__spec_num(s, HEV__K_BAT_VOLTAGE) / nominal_cell_voltage(hev__spec_choice(s, HEV__K_BAT_CHEM)) + 0.5);
      return n < 1.0 ? 1.0 : n;
    }
    case HEV__K_BAT_CELL_AH: {
      double cells = hev__spec_num(s, HEV__K_BAT_SERIES) * hev__spec_num(s, HEV__K_BAT_PARALLEL);
      return 1000.0 * hev__spec_num(s, HEV__K_BAT_ENERGY) /
             (cells * nominal_cell_voltage(hev__spec_choice(s, HEV__K_BAT_CHEM)));
    }
    case HEV__K_BAT_VMIN:
    case HEV__K_BAT_VMAX:
    case HEV__K_BAT_IMAX_DIS:
    case HEV__K_BAT_IMAX_CHG:
    case HEV__K_BAT_COULOMB: return chem_limit(s, id);
    case HEV__K_FUEL_DENSITY: {
      const hev__fuel *f = hev__fuel_find(hev__spec_str(s, HEV__K_FUEL));
      return f ? f->density_kg_per_l : 0.745;
    }
    case HEV__K_ICE_MAX_SPEED: return 1.1 * hev__spec_num(s, HEV__K_ICE_RATED_SPEED);
    case HEV__K_ICE_PEAK_EFF: {
      static const double by_family[] = {0.37, 0.40, 0.41}; /* si, atkinson, diesel */
      int32_t f = hev__spec_choice(s, HEV__K_ICE_FAMILY);
      return f >= 0 && f < 3 ? by_family[f] : 0.37;
    }
    default: return 0.0;
  }
}

double hev__spec_num(const struct hev_spec *s, int32_t id) {
  if (s->slot[id].set) return s->slot[id].num;
  double d = hev__keys[id].default_value;
  return d == HEV__DERIVED ? derived_num(s, id) : d;
}

const char *hev__spec_str(const struct hev_spec *s, int32_t id) {
  if (s->slot[id].set) return s->slot[id].str;
  if (id == HEV__K_ICE_FAMILY) return fuel_is_diesel(s) ? "diesel" : "si";
  return hev__keys[id].default_text;
}

int32_t hev__spec_choice(const struct hev_spec *s, int32_t id) {
  return hev__key_choice(&hev__keys[id], hev__spec_str(s, id));
}

const double *hev__spec_arr(const struct hev_spec *s, int32_t id, int32_t *n) {
  if (s->slot[id].set) {
    *n = s->slot[id].n;
    return s->slot[id].arr;
  }
  if (id == HEV__K_GEAR_RATIOS) {
    *n = (int32_t)(sizeof default_gear_ratios / sizeof default_gear_ratios[0]);
    return default_gear_ratios;
  }
  *n = 0;
  return NULL;
}

/* ------------------------------------------------------------- setters */

void hev__spec_unset(struct hev_spec *s, int32_t id) { slot_clear(&s->alloc, &s->slot[id]); }

static int type_error(const hev__key *k, const char *wanted, hev__err *err) {
  static const char *const names[] = {"a number", "one of the words", "text", "an array of numbers"};
  (void)wanted;
  if (k->type == HEV_PARAM_CHOICE)
    return hev__fail(err, HEV_ERR_TYPE, "%s: must be one of %s", k->name, k->choices);
  return hev__fail(err, HEV_ERR_TYPE, "%s: must be %s", k->name, names[k->type]);
}

int hev__spec_set_num(struct hev_spec *s, int32_t id, double v, hev__err *err) {
  const hev__key *k = &hev__keys[id];
  if (k->type != HEV_PARAM_NUMBER) return type_error(k, "number", err);
  int st = hev__key_check_number(k, v, err);
  if (st) return st;
  s->slot[id].set = 1;
  s->slot[id].num = v;
  return HEV_OK;
}

/* The offset of the first byte of v that does not begin or continue a
 * well-formed UTF-8 sequence (RFC 3629: no overlong forms, no surrogates,
 * at most U+10FFFF), or of its NUL if all do. */
static size_t utf8_invalid_at(const char *v) {
  const unsigned char *p = (const unsigned char *)v;
  size_t i = 0;
  while (p[i]) {
    unsigned c = p[i];
    int n = c < 0x80 ? 0 : c >= 0xc2 && c <= 0xdf ? 1 : c >= 0xe0 && c <= 0xef ? 2 : c >= 0xf0 && c <= 0xf4 ? 3 : -1;
    if (n < 0) return i;
    unsigned lo = 0x80, hi = 0xbf; /* the second byte's range, narrower after e0, ed, f0, f4 */
    if (c == 0xe0) lo = 0xa0;
    if (c == 0xed) hi = 0x9f;
    if (c == 0xf0) lo = 0x90;
    if (c == 0xf4) hi = 0x8f;
    for (int k = 1; k <= n; k++) {
      unsigned b = p[i + (size_t)k];
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xbf)) return i;
    }
    i += (size_t)n + 1;
  }
  return i;
}

int hev__spec_set_str(struct hev_spec *s, int32_t id, const char *v, hev__err *err) {
  const hev__key *k = &hev__keys[id];
  if (k->type != HEV_PARAM_CHOICE && k->type != HEV_PARAM_STRING) return type_error(k, "text", err);
  if (k->type == HEV_PARAM_CHOICE) {
    if (hev__key_choice(k, v) < 0)
      return hev__fail(err, HEV_ERR_RANGE, "%s: must be one of %s, got '%s'", k->name, k->choices, v);
  } else if (strlen(v) > 1000) {
    return hev__fail(err, HEV_ERR_RANGE, "%s: must be at most 1000 bytes long, got %zu", k->name,
                     strlen(v));
  } else {
    size_t at = utf8_invalid_at(v);
    if (v[at]) /* a vehicle file's text is UTF-8 (JSON); so is the text set another way */
      return hev__fail(err, HEV_ERR_TYPE, "%s: must be UTF-8 text, byte %zu (0x%02x) is not", k->name, at + 1,
                       (unsigned)(unsigned char)v[at]);
  }
  char *copy = hev__strdup(&s->alloc, v);
  if (!copy) return hev__fail(err, HEV_ERR_NOMEM, "%s: out of memory", k->name);
  hev__free(&s->alloc, s->slot[id].str);
  s->slot[id].str = copy;
  s->slot[id].set = 1;
  return HEV_OK;
}

int hev__spec_set_arr(struct hev_spec *s, int32_t id, const double *v, int32_t n, hev__err *err) {
  const hev__key *k = &hev__keys[id];
  if (k->type != HEV_PARAM_ARRAY) return type_error(k, "array", err);
  if (n < k->min_len || n > k->max_len)
    return hev__fail(err, HEV_ERR_RANGE, "%s: must have %d to %d elements, got %d", k->name,
                     (int)k->min_len, (int)k->max_len, (int)n);
  for (int32_t i = 0; i < n; i++) {
    int st = hev__key_check_number(k, v[i], err);
    if (st) {
      char where[64];
      snprintf(where, sizeof where, "element %d", (int)i);
      hev__err_prefix(err, where);
      return st;
    }
  }
  double *copy = hev__calloc(&s->alloc, (size_t)n, sizeof *copy);
  if (!copy) return hev__fail(err, HEV_ERR_NOMEM, "%s: out of memory", k->name);
  memcpy(copy, v, (size_t)n * sizeof *copy);
  hev__free(&s->alloc, s->slot[id].arr);
  s->slot[id].arr = copy;
  s->slot[id].n = n;
  s->slot[id].set = 1;
  return HEV_OK;
}

/* ------------------------------------------------------ rules between keys */

#define NAME(id) hev__keys[HEV__K_##id].name

static int need_below(const struct hev_spec *s, int32_t lo, int32_t hi, int strict, hev__err *err) {
  double a = hev__spec_num(s, lo), b = hev__spec_num(s, hi);
  if (strict ? a < b : a <= b) return HEV_OK;
  return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must be %s %s (%.10g), got %.10g", hev__keys[lo].name,
                   strict ? "below" : "at most", hev__keys[hi].name, b, a);
}

static int strictly_monotone(const struct hev_spec *s, int32_t id, int decreasing, hev__err *err) {
  int32_t n;
  const double *v = hev__spec_arr(s, id, &n);
  for (int32_t i = 1; i < n; i++)
    if (decreasing ? !(v[i] < v[i - 1]) : !(v[i] > v[i - 1]))
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must be strictly %s, element %d is %.10g after %.10g",
                       hev__keys[id].name, decreasing ? "decreasing" : "increasing", (int)i, v[i], v[i - 1]);
  return HEV_OK;
}

/* Road load F0 + F1 v + F2 v^2 (eq. A2) must not turn negative (a road
 * that pushes the car) at any speed a cycle may ask for. */
#define ROADLOAD_CHECK_KMH 540.0
static int roadload_positive(const struct hev_spec *s, hev__err *err) {
  double f0 = hev__spec_num(s, HEV__K_F0), f1 = hev__spec_num(s, HEV__K_F1), f2 = hev__spec_num(s, HEV__K_F2);
  double v_min = ROADLOAD_CHECK_KMH; /* the speed of least road load */
  if (f2 > 0.0 && -f1 / (2.0 * f2) < ROADLOAD_CHECK_KMH) v_min = -f1 / (2.0 * f2);
  if (v_min < 0.0 || f1 >= 0.0) v_min = 0.0;
  double f = f0 + (f1 + f2 * v_min) * v_min;
  if (f >= 0.0) return HEV_OK;
  return hev__fail(err, HEV_ERR_INCONSISTENT,
                   "roadload: F0 + F1 v + F2 v^2 must not be negative up to %.0f km/h; with %s %.10g, %s %.10g "
                   "and %s %.10g it is %.6g N at %.6g km/h",
                   ROADLOAD_CHECK_KMH, hev__keys[HEV__K_F0].name, f0, hev__keys[HEV__K_F1].name, f1,
                   hev__keys[HEV__K_F2].name, f2, f, v_min);
}

int hev__spec_validate(const struct hev_spec *s, hev__err *err) {
  int st;
  if ((st = roadload_positive(s, err))) return st;
  if ((st = hev__spec_validate_components(s, err))) return st;
  if ((st = need_below(s, HEV__K_ICE_IDLE_SPEED, HEV__K_ICE_RATED_SPEED, 1, err))) return st;
  if ((st = need_below(s, HEV__K_ICE_RATED_SPEED, HEV__K_ICE_MAX_SPEED, 0, err))) return st;
  if ((st = need_below(s, HEV__K_ICE_IDLE_SPEED, HEV__K_ICE_CUTOFF_SPEED, 0, err))) return st;
  /* the gear-selection and launch rules bind only where the ICE drives
   * through the gearbox (a power split's or a series drive's ICE never does) */
  if (hev__spec_ice_geared(s) && ((st = need_below(s, HEV__K_ICE_IDLE_SPEED, HEV__K_GEAR_SHIFT_MIN, 0, err)) ||
                                   (st = need_below(s, HEV__K_GEAR_SHIFT_MIN, HEV__K_ICE_MAX_SPEED, 1, err)) ||
                                   (st = need_below(s, HEV__K_ICE_IDLE_SPEED, HEV__K_CLUTCH_LAUNCH, 0, err)) ||
                                   (st = need_below(s, HEV__K_CLUTCH_LAUNCH, HEV__K_ICE_MAX_SPEED, 0, err))))
    return st;
  if ((st = strictly_monotone(s, HEV__K_GEAR_RATIOS, 1, err))) return st;

  int map_set = s->slot[HEV__K_ICE_MAP_SPEED].set + s->slot[HEV__K_ICE_MAP_TORQUE].set +
                s->slot[HEV__K_ICE_MAP_FUEL].set;
  if (map_set != 0 && map_set != 3)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s, %s and %s: give all three or none (%d given)",
                     NAME(ICE_MAP_SPEED), NAME(ICE_MAP_TORQUE), NAME(ICE_MAP_FUEL), map_set);
  if (map_set) {
    int32_t ns, nt, nf;
    hev__spec_arr(s, HEV__K_ICE_MAP_SPEED, &ns);
    hev__spec_arr(s, HEV__K_ICE_MAP_TORQUE, &nt);
    hev__spec_arr(s, HEV__K_ICE_MAP_FUEL, &nf);
    if ((int64_t)ns * nt != nf)
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must have %d x %d = %d elements (speeds x torques), got %d",
                       NAME(ICE_MAP_FUEL), (int)ns, (int)nt, (int)(ns * nt), (int)nf);
    if ((st = strictly_monotone(s, HEV__K_ICE_MAP_SPEED, 0, err))) return st;
    if ((st = strictly_monotone(s, HEV__K_ICE_MAP_TORQUE, 0, err))) return st;
  }
  int fl_set = s->slot[HEV__K_ICE_FL_SPEED].set + s->slot[HEV__K_ICE_FL_TORQUE].set;
  if (fl_set == 1)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s and %s: give both or none", NAME(ICE_FL_SPEED),
                     NAME(ICE_FL_TORQUE));
  if (fl_set) {
    int32_t a, b;
    hev__spec_arr(s, HEV__K_ICE_FL_SPEED, &a);
    hev__spec_arr(s, HEV__K_ICE_FL_TORQUE, &b);
    if (a != b)
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must have as many elements as %s (%d), got %d",
                       NAME(ICE_FL_TORQUE), NAME(ICE_FL_SPEED), (int)a, (int)b);
    if ((st = strictly_monotone(s, HEV__K_ICE_FL_SPEED, 0, err))) return st;
  }
  return HEV_OK;
}
