/* Internal foundations shared by every module: the per-handle allocator
 * and the error text buffer. Nothing here is exported.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CORE_CORE_H
#define HEV_CORE_CORE_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include "hevsim/hevsim.h"

#if defined(__GNUC__) || defined(__clang__)
#  define HEV__PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#  define HEV__PRINTF(f, a)
#endif

/* A copy of the caller's allocator, kept in every handle so that a handle
 * never depends on the lifetime of the context it came from. */
typedef struct hev__alloc {
  void *(*alloc)(void *opaque, size_t size);
  void (*free)(void *opaque, void *ptr);
  void *opaque;
} hev__alloc;

/* The malloc/free allocator. */
hev__alloc hev__alloc_default(void);
void *hev__malloc(const hev__alloc *a, size_t size);
/* Zeroed array of count elements of size bytes; NULL on overflow. */
void *hev__calloc(const hev__alloc *a, size_t count, size_t size);
void hev__free(const hev__alloc *a, void *ptr);
char *hev__strdup(const hev__alloc *a, const char *s);

/* fmin and fmax as glibc's on x86-64 give them, without the function call
 * (a step of the hybrid model takes a few dozen): a NaN argument yields the
 * other, two NaNs the first, and a tie (+0 against -0) the second argument.
 * The C standard leaves the tie and the NaNs' payloads to the library: these
 * make the results the same on every platform. tests/unit/test_minmax.c
 * checks them against the C library. */
static inline double hev__fmin(double x, double y) { return x < y || y != y ? x : y; }
static inline double hev__fmax(double x, double y) { return x > y || y != y ? x : y; }

/* Error text of one handle. */
#define HEV__ERR_LEN 1024
typedef struct hev__err {
  char text[HEV__ERR_LEN];
} hev__err;

/* Write the message (printf format) to err (may be NULL) and return status,
 * so that failures read `return hev__fail(err, HEV_ERR_RANGE, "...", ...);` */
int hev__fail(hev__err *err, int status, const char *fmt, ...) HEV__PRINTF(3, 4);
int hev__vfail(hev__err *err, int status, const char *fmt, va_list ap) HEV__PRINTF(3, 0);
/* Put "prefix: " in front of the message already in err (file names). */
void hev__err_prefix(hev__err *err, const char *prefix);
void hev__err_clear(hev__err *err);

/* The context (lib/api/context.c); exposed so that constructors in every
 * module can reach the allocator and the error text. ctx may be NULL:
 * then the default allocator is used and errors are returned as status only. */
struct hev_context {
  hev__alloc alloc;
  hev__err err;
};
hev__alloc hev__ctx_alloc(const hev_context *ctx);
hev__err *hev__ctx_err(hev_context *ctx);

/* Read a whole text as a number (hev__decimal, core/decimal.h), leading and
 * trailing blanks allowed. Returns its hev__decimal_status (0: read). */
int hev__parse_number(const char *text, double *out);

/* x as the shortest of %.10g, %.15g, %.16g and %.17g that reads back as x,
 * for messages: a value refused for a rule never prints as one that obeys
 * it (49.99999999999999 against ">= 50"). */
void hev__fmt_exact(char *buf, size_t size, double x);

/* The spec key prefix of each machine position, by enum hev_em_position
 * ("em.p0" .. "em.p4r"): one table for every message that names a machine. */
extern const char *const hev__em_key_prefix[HEV_EM_COUNT];

/* Status of a struct_size field: HEV_OK if at least `minimum` bytes, which is
 * the size of the struct's first version. */
int hev__check_struct_size(uint32_t struct_size, size_t minimum);

/* The sizes of the first version of each caller-allocated input struct:
 * the end of its last field in 0.1.0. Fields appended later must not move
 * these, so that programs built against the older header keep working. */
#define HEV__ALLOCATOR_V0_SIZE (offsetof(hev_allocator, opaque) + sizeof(void *))
#define HEV__PARAM_DESC_V0_SIZE (offsetof(hev_param_desc, array_max_length) + sizeof(int32_t))
#define HEV__STEP_INPUT_V0_SIZE (offsetof(hev_step_input, slope_percent) + sizeof(double))
#define HEV__RUN_OPTIONS_V0_SIZE (offsetof(hev_run_options, trace_capacity) + sizeof(int64_t))
#define HEV__STATE_V0_SIZE (offsetof(hev_state, em_power_el_W) + sizeof(double) * HEV_EM_COUNT)
/* Most repetitions of a cycle in one run (hev_run_options.repeat). */
#define HEV__MAX_REPEAT 1000
#define HEV__PHASE_RESULT_V0_SIZE (offsetof(hev_phase_result, wheel_energy_pos_kWh) + sizeof(double))
#define HEV__PROCEDURE_OPTIONS_V0_SIZE (offsetof(hev_procedure_options, phase_capacity) + sizeof(int64_t))
#define HEV__PROCEDURE_RESULT_V0_SIZE (offsetof(hev_procedure_result, cs_hot_co2_g_per_km) + sizeof(double))
#define HEV__ICE_FIT_OPTIONS_V0_SIZE (offsetof(hev_ice_fit_options, smoothness) + sizeof(double))
#define HEV__BATTERY_FIT_OPTIONS_V0_SIZE (offsetof(hev_battery_fit_options, smoothness) + sizeof(double))
#define HEV__FIT_REPORT_V0_SIZE (offsetof(hev_fit_report, r_squared) + sizeof(double))
#define HEV__SUMMARY_V0_SIZE (offsetof(hev_summary, soc_end) + sizeof(double))

#endif /* HEV_CORE_CORE_H */
