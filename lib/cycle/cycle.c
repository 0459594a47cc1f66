/* Driving cycles: storage, validation of caller arrays, step values,
 * distances and slopes.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "cycle/cycle.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Copy at most size - 1 bytes of s, never cutting a UTF-8 sequence in two,
 * because the name is handed out as UTF-8. */
static void copy_name(char *dst, size_t size, const char *s) {
  size_t n = strlen(s);
  if (n >= size) {
    n = size - 1;
    while (n > 0 && ((unsigned char)s[n] & 0xC0u) == 0x80u) n--;
  }
  memcpy(dst, s, n);
  dst[n] = '\0';
}

int hev__cycle_alloc(const hev__alloc *a, hev__err *err, int32_t n, const char *name,
                     struct hev_cycle **out) {
  *out = NULL;
  /* time, speed, per-sample slope (n each) and step slope (n - 1). */
  if (n < 2 || (size_t)n > (SIZE_MAX / sizeof(double) - 1) / 4)
    return hev__fail(err, HEV_ERR_NOMEM, "cycle of %ld samples is too large", (long)n);
  struct hev_cycle *c = hev__calloc(a, 1, sizeof *c);
  if (!c) return hev__fail(err, HEV_ERR_NOMEM, "out of memory for a cycle of %ld samples", (long)n);
  double *block = hev__calloc(a, 4 * (size_t)n - 1, sizeof(double));
  if (!block) {
    hev__free(a, c);
    return hev__fail(err, HEV_ERR_NOMEM, "out of memory for a cycle of %ld samples", (long)n);
  }
  c->alloc = *a;
  copy_name(c->name, sizeof c->name, name);
  c->n = n;
  c->time_s = block;
  c->speed_mps = block + n;
  c->slope_percent = block + 2 * (size_t)n;
  c->step_slope_percent = block + 3 * (size_t)n;
  c->n_phases = 0;
  *out = c;
  return HEV_OK;
}

void hev__cycle_free(struct hev_cycle *c) {
  if (!c) return;
  /* A copy, because the allocator lives in *c, which it frees. */
  hev__alloc a = c->alloc;
  hev__free(&a, c->time_s);
  hev__free(&a, c);
}

void hev__cycle_fmt_num(char *buf, size_t size, double x) { hev__fmt_exact(buf, size, x); }

void hev__cycle_slopes_from_samples(struct hev_cycle *c) {
  for (int32_t k = 0; k + 1 < c->n; k++)
    c->step_slope_percent[k] = 0.5 * (c->slope_percent[k] + c->slope_percent[k + 1]);
}

int32_t hev__cycle_slopes_from_altitude(struct hev_cycle *c, const double *altitude_m,
                                        double *dh_m, double *ds_m) {
  double prev = 0.0;
  for (int32_t k = 0; k + 1 < c->n; k++) {
    double dt = c->time_s[k + 1] - c->time_s[k];
    double ds = 0.5 * (c->speed_mps[k] + c->speed_mps[k + 1]) * dt;
    double dh = altitude_m[k + 1] - altitude_m[k];
    double slope;
    if (ds == 0.0) {
      /* At standstill the altitude change is GPS noise: no road to measure. */
      slope = prev;
    } else if (fabs(dh) >= ds) {
      *dh_m = dh;
      *ds_m = ds;
      return k;
    } else {
      /* Rise over horizontal run; (ds - dh)(ds + dh) loses less than ds^2 - dh^2. */
      slope = 100.0 * dh / sqrt((ds - dh) * (ds + dh));
    }
    c->step_slope_percent[k] = slope;
    c->slope_percent[k] = slope;
    prev = slope;
  }
  c->slope_percent[c->n - 1] = c->step_slope_percent[c->n - 2];
  return -1;
}

void hev__cycle_step(const struct hev_cycle *c, int32_t k, double *dt_s, double *speed_mps,
                     double *accel_mps2, double *slope_percent) {
  double dt = 0.0, v = 0.0, acc = 0.0, slope = 0.0;
  if (c && k >= 0 && k + 1 < c->n) {
    dt = c->time_s[k + 1] - c->time_s[k];
    v = 0.5 * (c->speed_mps[k] + c->speed_mps[k + 1]);
    acc = (c->speed_mps[k + 1] - c->speed_mps[k]) / dt;
    slope = c->step_slope_percent[k];
  }
  if (dt_s) *dt_s = dt;
  if (speed_mps) *speed_mps = v;
  if (accel_mps2) *accel_mps2 = acc;
  if (slope_percent) *slope_percent = slope;
}

double hev__cycle_distance(const struct hev_cycle *c, int32_t first, int32_t last) {
  if (!c || c->n < 1) return 0.0;
  if (first < 0) first = 0;
  if (last > c->n - 1) last = c->n - 1;
  double d = 0.0;
  for (int32_t k = first; k < last; k++)
    d += 0.5 * (c->speed_mps[k] + c->speed_mps[k + 1]) * (c->time_s[k + 1] - c->time_s[k]);
  return d;
}

static int violation(hev__cycle_violation *v, int32_t sample, int32_t limit, const char *column, double value) {
  v->sample = sample;
  v->limit = limit;
  v->column = column;
  v->value = value;
  switch (limit) { /* the texts from the limits themselves */
    case HEV__LIMIT_SPEED:
      snprintf(v->rule, sizeof v->rule, "speed must be at most %g m/s (%g km/h)", HEV__STEP_MAX_SPEED_MPS,
               3.6 * HEV__STEP_MAX_SPEED_MPS);
      break;
    case HEV__LIMIT_DT: snprintf(v->rule, sizeof v->rule, "a step may last at most %g s", HEV__STEP_MAX_DT_S); break;
    case HEV__LIMIT_ACCEL:
      snprintf(v->rule, sizeof v->rule, "the acceleration must stay within +-%g m/s^2", HEV__STEP_MAX_ACCEL_MPS2);
      break;
    default:
      snprintf(v->rule, sizeof v->rule, "the road slope over the step ending here must stay within +-%g %%",
               HEV__STEP_MAX_SLOPE_PERCENT);
      break;
  }
  return 1;
}

int hev__cycle_find_violation(const struct hev_cycle *c, hev__cycle_violation *v) {
  for (int32_t i = 0; i < c->n; i++) {
    if (c->speed_mps[i] > HEV__STEP_MAX_SPEED_MPS) return violation(v, i, HEV__LIMIT_SPEED, "speed", c->speed_mps[i]);
    if (i == 0) continue;
    double dt = c->time_s[i] - c->time_s[i - 1];
    if (!(dt <= HEV__STEP_MAX_DT_S)) return violation(v, i, HEV__LIMIT_DT, "time_s", dt);
    double a = (c->speed_mps[i] - c->speed_mps[i - 1]) / dt;
    if (!(fabs(a) <= HEV__STEP_MAX_ACCEL_MPS2)) return violation(v, i, HEV__LIMIT_ACCEL, "speed", a);
    if (!(fabs(c->step_slope_percent[i - 1]) <= HEV__STEP_MAX_SLOPE_PERCENT))
      return violation(v, i, HEV__LIMIT_SLOPE, "slope", c->step_slope_percent[i - 1]);
  }
  return 0;
}

int hev__cycle_from_arrays(const hev__alloc *a, hev__err *err, int32_t n, const double *time_s,
                           const double *speed_mps, const double *slope_percent,
                           struct hev_cycle **out) {
  char got[40], prev[40];
  *out = NULL;
  if (n < 2) return hev__fail(err, HEV_ERR_CYCLE, "at least 2 samples needed, got %ld", (long)n);
  /* Validate before allocating, so that bad data never costs an allocation. */
  for (int32_t i = 0; i < n; i++) {
    if (!isfinite(time_s[i])) {
      hev__cycle_fmt_num(got, sizeof got, time_s[i]);
      return hev__fail(err, HEV_ERR_CYCLE, "sample %ld (time_s): time must be finite, got %s",
                       (long)i, got);
    }
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      hev__cycle_fmt_num(got, sizeof got, time_s[i]);
      hev__cycle_fmt_num(prev, sizeof prev, time_s[i - 1]);
      return hev__fail(err, HEV_ERR_CYCLE,
                       "sample %ld (time_s): time must increase strictly, got %s after %s",
                       (long)i, got, prev);
    }
    if (!isfinite(speed_mps[i]) || speed_mps[i] < 0.0) {
      hev__cycle_fmt_num(got, sizeof got, speed_mps[i]);
      return hev__fail(err, HEV_ERR_CYCLE,
                       "sample %ld (speed_mps): speed must be finite and >= 0, got %s", (long)i,
                       got);
    }
    if (slope_percent && !isfinite(slope_percent[i])) {
      hev__cycle_fmt_num(got, sizeof got, slope_percent[i]);
      return hev__fail(err, HEV_ERR_CYCLE,
                       "sample %ld (slope_percent): slope must be finite, got %s", (long)i, got);
    }
  }
  struct hev_cycle *c;
  int st = hev__cycle_alloc(a, err, n, "custom", &c);
  if (st != HEV_OK) return st;
  memcpy(c->time_s, time_s, (size_t)n * sizeof(double));
  memcpy(c->speed_mps, speed_mps, (size_t)n * sizeof(double));
  if (slope_percent) memcpy(c->slope_percent, slope_percent, (size_t)n * sizeof(double));
  hev__cycle_slopes_from_samples(c);
  hev__cycle_violation bad;
  if (hev__cycle_find_violation(c, &bad)) {
    hev__cycle_fmt_num(got, sizeof got, bad.value);
    hev__cycle_free(c);
    return hev__fail(err, HEV_ERR_CYCLE, "sample %ld (%s): %s, got %s", (long)bad.sample, bad.column, bad.rule,
                     got);
  }
  *out = c;
  return HEV_OK;
}
