/* SPDX-License-Identifier: BSD-3-Clause */
#include "core/core.h"

#include "core/decimal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void *default_alloc(void *opaque, size_t size) {
  (void)opaque;
  return malloc(size);
}

static void default_free(void *opaque, void *ptr) {
  (void)opaque;
  free(ptr);
}

hev__alloc hev__alloc_default(void) {
  hev__alloc a = {default_alloc, default_free, NULL};
  return a;
}

void *hev__malloc(const hev__alloc *a, size_t size) {
  return a->alloc(a->opaque, size == 0 ? 1 : size);
}

void *hev__calloc(const hev__alloc *a, size_t count, size_t size) {
  if (size != 0 && count > SIZE_MAX / size) return NULL;
  void *p = hev__malloc(a, count * size);
  if (p) memset(p, 0, count * size == 0 ? 1 : count * size);
  return p;
}

void hev__free(const hev__alloc *a, void *ptr) {
  if (ptr) a->free(a->opaque, ptr);
}

char *hev__strdup(const hev__alloc *a, const char *s) {
  size_t n = strlen(s) + 1;
  char *d = hev__malloc(a, n);
  if (d) memcpy(d, s, n);
  return d;
}

int hev__vfail(hev__err *err, int status, const char *fmt, va_list ap) {
  if (err) vsnprintf(err->text, sizeof err->text, fmt, ap);
  return status;
}

int hev__fail(hev__err *err, int status, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  hev__vfail(err, status, fmt, ap);
  va_end(ap);
  return status;
}

void hev__err_prefix(hev__err *err, const char *prefix) {
  if (!err) return;
  /* Truncation is fine: the front of a message says the most. */
  char tmp[2 * HEV__ERR_LEN];
  snprintf(tmp, sizeof tmp, "%s: %s", prefix, err->text);
  memcpy(err->text, tmp, HEV__ERR_LEN - 1);
  err->text[HEV__ERR_LEN - 1] = '\0';
}

void hev__err_clear(hev__err *err) {
  if (err) err->text[0] = '\0';
}

hev__alloc hev__ctx_alloc(const hev_context *ctx) {
  return ctx ? ctx->alloc : hev__alloc_default();
}

hev__err *hev__ctx_err(hev_context *ctx) {
  if (!ctx) return NULL;
  hev__err_clear(&ctx->err);
  return &ctx->err;
}

const char *const hev__em_key_prefix[HEV_EM_COUNT] = {"em.p0",  "em.p1",  "em.p2",  "em.p2_pla",
                                                      "em.p3f", "em.p3r", "em.p4f", "em.p4r"};

int hev__check_struct_size(uint32_t struct_size, size_t minimum) {
  return struct_size >= minimum ? HEV_OK : HEV_ERR_ARG;
}

int hev__parse_number(const char *text, double *out) {
  char buf[HEV__DECIMAL_MAX_LEN + 1];
  while (*text == ' ' || *text == '\t') text++;
  size_t n = strlen(text);
  while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t')) n--;
  if (n > HEV__DECIMAL_MAX_LEN) return HEV__DECIMAL_TOO_LONG;
  memcpy(buf, text, n);
  buf[n] = '\0';
  return hev__decimal(buf, out);
}

void hev__fmt_exact(char *buf, size_t size, double x) {
  static const int digits[] = {10, 15, 16, 17};
  for (size_t i = 0; i < sizeof digits / sizeof digits[0]; i++) {
    snprintf(buf, size, "%.*g", digits[i], x);
    if (!isfinite(x) || strtod(buf, NULL) == x) return;
  }
}
