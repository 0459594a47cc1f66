/* Reading vehicle descriptions from JSON (jansson). Nested objects and
 * dotted names are the same key: {"roadload": {"f0_N": 120}} and
 * {"roadload.f0_N": 120}. Errors carry the file, line and column.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/decimal.h"
#include "spec/spec.h"

#define MAX_BASE_DEPTH 8
#define MAX_KEY_LEN 256

typedef struct loader {
  struct hev_spec *spec;
  const char *text;
  const char *path; /* for messages: file name or "<json>" */
  hev__err *err;
  int depth;
  unsigned char *seen; /* keys this document has set (HEV__KEY_COUNT), or NULL */
} loader;

/* jansson keeps no positions of values, so a key is located in the text by
 * its name: each dotted component in turn, as a quoted string followed by
 * ':'. Used for messages only; returns 0 if not found. */
static int find_member(const char *from, const char *name, size_t len, const char **at) {
  for (const char *p = from; (p = strchr(p, '"')) != NULL; p++) {
    if (strncmp(p + 1, name, len) == 0 && p[1 + len] == '"') {
      const char *q = p + 2 + len;
      while (*q == ' ' || *q == '\t' || *q == '\r' || *q == '\n') q++;
      if (*q == ':') {
        *at = p;
        return 1;
      }
    }
  }
  return 0;
}

static void locate(const char *text, const char *key, int *line, int *col) {
  const char *at = NULL;
  *line = *col = 0;
  if (!find_member(text, key, strlen(key), &at)) {
    const char *pos = text;
    for (const char *c = key; *c;) {
      const char *dot = strchr(c, '.');
      size_t len = dot ? (size_t)(dot - c) : strlen(c);
      if (!find_member(pos, c, len, &at)) return;
      pos = at + len + 2;
      c = dot ? dot + 1 : c + len;
    }
  }
  if (!at) return;
  *line = 1;
  const char *bol = text;
  for (const char *p = text; p < at; p++)
    if (*p == '\n') {
      (*line)++;
      bol = p + 1;
    }
  *col = (int)(at - bol) + 1;
}

/* Prefix the message in err with "path:line:col". */
static int at_key(const loader *L, const char *key, int status) {
  int line, col;
  char where[320];
  locate(L->text, key, &line, &col);
  if (line)
    snprintf(where, sizeof where, "%s:%d:%d", L->path, line, col);
  else
    snprintf(where, sizeof where, "%s", L->path);
  hev__err_prefix(L->err, where);
  return status;
}

static const char *json_type_name(const json_t *v) {
  switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER:
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    default: return "null";
  }
}

static int set_value(const loader *L, const char *key, json_t *v) {
  int32_t id = hev__key_find(key);
  if (id < 0)
    return at_key(L, key, hev__fail(L->err, HEV_ERR_KEY, "unknown key '%s' (hevsim params lists the keys)", key));
  const hev__key *k = &hev__keys[id];
  if (L->seen) {
    /* {"roadload": {"f0_N": 1}, "roadload.f0_N": 2} names one key twice */
    if (L->seen[id])
      return at_key(L, key, hev__fail(L->err, HEV_ERR_PARSE, "%s: given twice in one document", key));
    L->seen[id] = 1;
  }
  int st;
  if (json_is_null(v)) { /* null: as if never given (a base preset's value undone), as hev_spec_unset */
    hev__spec_unset(L->spec, id);
    return HEV_OK;
  }
  switch (k->type) {
    case HEV_PARAM_NUMBER:
      if (!json_is_number(v))
        return at_key(L, key, hev__fail(L->err, HEV_ERR_TYPE, "%s: must be a number, got %s", key,
                                        json_type_name(v)));
      st = hev__spec_set_num(L->spec, id, json_number_value(v), L->err);
      break;
    case HEV_PARAM_CHOICE:
    case HEV_PARAM_STRING:
      if (!json_is_string(v))
        return at_key(L, key, hev__fail(L->err, HEV_ERR_TYPE, "%s: must be a string, got %s", key,
                                        json_type_name(v)));
      st = hev__spec_set_str(L->spec, id, json_string_value(v), L->err);
      break;
    default: {
      if (!json_is_array(v))
        return at_key(L, key, hev__fail(L->err, HEV_ERR_TYPE, "%s: must be an array of numbers, got %s",
                                        key, json_type_name(v)));
      size_t n = json_array_size(v);
      if (n > (size_t)k->max_len)
        return at_key(L, key, hev__fail(L->err, HEV_ERR_RANGE, "%s: must have %d to %d elements, got %zu",
                                        key, (int)k->min_len, (int)k->max_len, n));
      double *tmp = hev__calloc(&L->spec->alloc, n ? n : 1, sizeof *tmp);
      if (!tmp) return hev__fail(L->err, HEV_ERR_NOMEM, "%s: out of memory", key);
      for (size_t i = 0; i < n; i++) {
        json_t *e = json_array_get(v, i);
        if (!json_is_number(e)) {
          hev__free(&L->spec->alloc, tmp);
          return at_key(L, key, hev__fail(L->err, HEV_ERR_TYPE, "%s: element %zu must be a number, got %s",
                                          key, i, json_type_name(e)));
        }
        tmp[i] = json_number_value(e);
      }
      st = hev__spec_set_arr(L->spec, id, tmp, (int32_t)n, L->err);
      hev__free(&L->spec->alloc, tmp);
    }
  }
  return st ? at_key(L, key, st) : HEV_OK;
}

/* 1 if some key is in group `prefix` (its name begins with prefix and a dot). */
static int is_group(const char *prefix) {
  size_t n = strlen(prefix);
  for (int32_t id = 0; id < HEV__KEY_COUNT; id++)
    if (strncmp(hev__keys[id].name, prefix, n) == 0 && hev__keys[id].name[n] == '.') return 1;
  return 0;
}

static int walk(const loader *L, json_t *obj, const char *prefix) {
  const char *name;
  json_t *v;
  json_object_foreach(obj, name, v) {
    char key[MAX_KEY_LEN];
    if (!*prefix && strcmp(name, "base") == 0) continue; /* read first, by hev__spec_load_json */
    int len = snprintf(key, sizeof key, "%s%s%s", prefix, *prefix ? "." : "", name);
    if (len < 0 || (size_t)len >= sizeof key)
      return hev__fail(L->err, HEV_ERR_KEY, "%s: key '%s%s' is too long", L->path, prefix, name);
    int st;
    if (json_is_null(v) && is_group(key))
      return at_key(L, key, hev__fail(L->err, HEV_ERR_TYPE, "%s: a group of keys; null takes back one key at a time "
                                      "(such as %s.<key>: null)", key, key));
    if (json_is_object(v) && (json_object_size(v) == 0 || hev__key_find(key) >= 0) && !is_group(key))
      st = set_value(L, key, v); /* a key given an object, or no key at all: either is refused, naming it */
    else
      st = json_is_object(v) ? walk(L, v, key) : set_value(L, key, v);
    if (st) return st;
  }
  return HEV_OK;
}

static int load_base(loader *L, json_t *base) {
  if (!json_is_string(base))
    return at_key(L, "base", hev__fail(L->err, HEV_ERR_TYPE, "base: must be a preset name, got %s",
                                       json_type_name(base)));
  if (L->depth >= MAX_BASE_DEPTH)
    return at_key(L, "base", hev__fail(L->err, HEV_ERR_INCONSISTENT,
                                       "base: presets based on each other more than %d deep",
                                       MAX_BASE_DEPTH));
  int st = hev__spec_load_preset(L->spec, json_string_value(base), L->depth + 1, L->err);
  return st ? at_key(L, "base", st) : HEV_OK;
}

int hev__spec_load_json(struct hev_spec *s, const char *text, const char *path, int depth,
                        hev__err *err) {
  unsigned char seen[HEV__KEY_COUNT];
  memset(seen, 0, sizeof seen);
  if (strncmp(text, "\xEF\xBB\xBF", 3) == 0) text += 3; /* a UTF-8 byte-order mark, as the CSV readers skip it */
  loader L = {s, text, path ? path : "<json>", err, depth, seen};
  json_error_t je;
  json_t *root = json_loads(text, JSON_REJECT_DUPLICATES, &je);
  if (!root) return hev__fail(err, HEV_ERR_PARSE, "%s:%d:%d: %s", L.path, je.line, je.column, je.text);
  int st = HEV_OK;
  if (!json_is_object(root)) {
    st = hev__fail(err, HEV_ERR_PARSE, "%s:1:1: a vehicle description must be a JSON object, got %s", L.path,
                   json_type_name(root));
  } else {
    json_t *base = json_object_get(root, "base");
    if (base) st = load_base(&L, base);
    if (!st) st = walk(&L, root, "");
  }
  json_decref(root);
  return st;
}

/* The CLI's --set key=value and hev_spec_set_text: the text is read as the
 * key's type. */
int hev__spec_set_text(struct hev_spec *spec, int32_t id, const char *text, hev__err *err) {
  const char *key = hev__keys[id].name;
  const hev__key *k = &hev__keys[id];
  if (k->type == HEV_PARAM_CHOICE || k->type == HEV_PARAM_STRING) return hev__spec_set_str(spec, id, text, err);
  if (k->type == HEV_PARAM_NUMBER) {
    double v;
    switch (hev__parse_number(text, &v)) {
    case HEV__DECIMAL_OK: return hev__spec_set_num(spec, id, v, err);
    case HEV__DECIMAL_NOT_FINITE: return hev__fail(err, HEV_ERR_RANGE, "%s: must be a finite number, got '%s'", key, text);
    case HEV__DECIMAL_UNDERFLOW:
      return hev__fail(err, HEV_ERR_RANGE,
                       "%s: '%s' is below the smallest nonzero number read (" HEV__DECIMAL_MIN_TEXT
                       "); write 0 for zero",
                       key, text);
    case HEV__DECIMAL_TOO_LONG:
      return hev__fail(err, HEV_ERR_TYPE, "%s: a number of at most %d characters, got %zu", key,
                       HEV__DECIMAL_MAX_LEN, strlen(text));
    default: return hev__fail(err, HEV_ERR_TYPE, "%s: must be a decimal number, got '%s'", key, text);
    }
  }
  json_error_t je;
  json_t *arr = json_loads(text, JSON_DECODE_ANY, &je);
  size_t n = arr && json_is_array(arr) ? json_array_size(arr) : 0;
  double *tmp = arr ? hev__calloc(&spec->alloc, n ? n : 1, sizeof *tmp) : NULL;
  int st = HEV_OK;
  if (!arr || !json_is_array(arr))
    st = hev__fail(err, HEV_ERR_TYPE, "%s: must be a JSON array of numbers such as [3.5, 2.1], got '%s'", key, text);
  else if (!tmp)
    st = hev__fail(err, HEV_ERR_NOMEM, "%s: out of memory", key);
  for (size_t i = 0; !st && i < n; i++) {
    json_t *e = json_array_get(arr, i);
    if (!json_is_number(e))
      st = hev__fail(err, HEV_ERR_TYPE, "%s: element %zu must be a number, got %s", key, i, json_type_name(e));
    else
      tmp[i] = json_number_value(e);
  }
  if (!st && n > (size_t)k->max_len)
    st = hev__fail(err, HEV_ERR_RANGE, "%s: must have %d to %d elements, got %zu", key, (int)k->min_len,
                   (int)k->max_len, n);
  if (!st) st = hev__spec_set_arr(spec, id, tmp, (int32_t)n, err);
  hev__free(&spec->alloc, tmp);
  json_decref(arr);
  return st;
}
