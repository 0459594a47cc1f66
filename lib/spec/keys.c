/* SPDX-License-Identifier: BSD-3-Clause */
#include "spec/keys.h"

#include <math.h>
#include <string.h>

#define ROW_NUM(id, nm, un, def, lo, hi, fl, tx) \
  {nm, HEV_PARAM_NUMBER, un, "", #def, def, lo, hi, fl, 0, 0, tx},
#define ROW_CHO(id, nm, ch, def, tx) {nm, HEV_PARAM_CHOICE, "", ch, def, 0.0, 0.0, 0.0, 0, 0, 0, tx},
#define ROW_STR(id, nm, def, tx) {nm, HEV_PARAM_STRING, "", "", def, 0.0, 0.0, 0.0, 0, 0, 0, tx},
#define ROW_ARR(id, nm, un, lo, hi, mn, mx, def, tx) \
  {nm, HEV_PARAM_ARRAY, un, "", def, 0.0, lo, hi, 0, mn, mx, tx},

const hev__key hev__keys[HEV__KEY_COUNT] = {HEV__KEYS(ROW_NUM, ROW_CHO, ROW_STR, ROW_ARR)};

int32_t hev__key_find(const char *name) {
  for (int32_t i = 0; i < HEV__KEY_COUNT; i++)
    if (strcmp(hev__keys[i].name, name) == 0) return i;
  return -1;
}

int32_t hev__key_choice(const hev__key *k, const char *word) {
  size_t len = strlen(word);
  int32_t index = 0;
  for (const char *p = k->choices; *p; index++) {
    const char *bar = strchr(p, '|');
    size_t n = bar ? (size_t)(bar - p) : strlen(p);
    if (n == len && strncmp(p, word, n) == 0) return index;
    if (!bar) break;
    p = bar + 1;
  }
  return -1;
}

int hev__key_check_number(const hev__key *k, double v, hev__err *err) {
  if (!isfinite(v)) return hev__fail(err, HEV_ERR_RANGE, "%s: must be a finite number, got %g", k->name, v);
  int minx = (k->flags & HEV__MINX) != 0, maxx = (k->flags & HEV__MAXX) != 0;
  char got[32]; /* digits enough that a refused value never reads as one in range */
  hev__fmt_exact(got, sizeof got, v);
  if (minx ? !(v > k->min) : !(v >= k->min))
    return hev__fail(err, HEV_ERR_RANGE, "%s: must be %s %.10g, got %s", k->name, minx ? ">" : ">=", k->min, got);
  if (maxx ? !(v < k->max) : !(v <= k->max))
    return hev__fail(err, HEV_ERR_RANGE, "%s: must be %s %.10g, got %s", k->name, maxx ? "<" : "<=", k->max, got);
  if ((k->flags & HEV__INT) && v != floor(v))
    return hev__fail(err, HEV_ERR_RANGE, "%s: must be a whole number, got %s", k->name, got);
  return HEV_OK;
}
