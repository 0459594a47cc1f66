/** \file hevsim.h
 * \brief libhevsim: fuel consumption and CO2 of hybrid electric vehicles over
 * driving cycles (after Tansini, Fontaras & Millo, Atmosphere 2023, 14, 587).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The whole public interface is this header; docs/api.md is its guide and
 * docs/abi.md the rules by which it may change.
 *
 * \par Units
 * SI unless the name says otherwise; every quantity that crosses this
 * interface carries its unit in its name (speed_mps, power_W, fuel_g).
 * Powers are positive when they flow towards the wheels (propulsion).
 *
 * \par Status
 * Every fallible function returns an int from enum hev_status (HEV_OK = 0).
 * The codes are append-only and never renumbered. hev_status_string() gives
 * static text for a code; the detail of the last failure
 * ("mass_kg: must be >= 50, got -3") is kept per handle, so that threads
 * working on different handles never see each other's messages:
 * - hev_last_error(ctx) for the constructors called with that context,
 * - hev_spec_error(spec) for hev_spec_set() and the other setters and the
 *   fits on that spec,
 * - hev_vehicle_error(vehicle) for hev_vehicle_reset(), hev_step(),
 *   hev_run() and hev_procedure_run().
 *
 * The text is owned by the library and valid until the next call that may
 * fail on the same handle. A call given a NULL handle returns HEV_ERR_ARG
 * and has nowhere to keep a message.
 *
 * \par Ownership
 * A constructor returns its object through an out-parameter (set to NULL on
 * failure); the caller destroys it with the matching destroy function
 * (hev_spec_destroy(), ...), which accepts NULL. Strings returned by the
 * library are UTF-8, owned by the library, and live as long as the object
 * they came from (static strings live forever); the caller never frees
 * them. Buffers the caller passes in (trace, phases, arrays) stay the
 * caller's: the library copies what it keeps.
 *
 * \par Structs
 * Structs that cross this interface are allocated by the caller and begin
 * with `uint32_t struct_size`, which the caller sets to sizeof(the struct)
 * (use the HEV_..._INIT macros where there is one; for output structs
 * `hev_summary s = {0}; s.struct_size = sizeof s;`, in C++
 * `hev_summary s{}; s.struct_size = sizeof s;`, since `= {0}` there draws
 * -Wmissing-field-initializers with -Wextra). The library reads and
 * writes at most struct_size bytes, so a program built against an older
 * header keeps working: fields are only ever appended (docs/abi.md).
 *
 * \par Threads
 * The library has no global mutable state and needs no global
 * initialisation. A handle (context, spec, cycle, vehicle) is used by one
 * thread at a time. A spec or cycle that is no longer modified may be read
 * by any number of threads at once (hev_spec_get() and the other readers,
 * hev_vehicle_create(), hev_run()); those calls do not write to it.
 *
 * \par Memory
 * Every handle allocates what it keeps through the allocator of the
 * context it was created in (malloc/free by default, and for a NULL
 * context); jansson's temporaries while JSON is parsed and the workspaces
 * SUNDIALS and KLU allocate themselves use malloc. hev_step()
 * and hev_run() never allocate, except once per vehicle: the CVODE
 * workspace, the first time a run asks for HEV_INTEGRATOR_CVODE, and the
 * memo of the charge-sustaining search (control.cs_memo_MiB of address space,
 * 64 MiB by default, of which the presets use 2 to 52 MiB on US06 and WLTC;
 * docs/performance.md),
 * the first time a hybrid runs with charge_sustaining or a test procedure
 * (hev_procedure_run(), whose runs share it; again for a longer cycle).
 * If that allocation fails, the runs go without the memo and give the
 * same results. An allocator that commits what it
 * returns pays for the whole of it; control.cs_memo_MiB = 0 makes none.
 */
#ifndef HEVSIM_H
#define HEVSIM_H

#include <stddef.h>
#include <stdint.h>

#include "hevsim/hevsim_export.h"
#include "hevsim/hevsim_version.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- status */

/** Status codes: the return value of every fallible function. Append-only:
 * a value is never renumbered or reused, so a program may switch on them.
 * Each function's documentation says which codes it returns, and when. */
enum hev_status {
  HEV_OK = 0,              /**< success */
  HEV_ERR_ARG = 1,         /**< invalid argument: NULL, bad struct_size, bad index, a reserved field not 0 */
  HEV_ERR_NOMEM = 2,       /**< an allocation failed; nothing was changed */
  HEV_ERR_IO = 3,          /**< a file could not be opened or read */
  HEV_ERR_PARSE = 4,       /**< malformed JSON or CSV text (detail names line and column) */
  HEV_ERR_KEY = 5,         /**< unknown parameter key */
  HEV_ERR_TYPE = 6,        /**< a value of the wrong type for its key or column */
  HEV_ERR_RANGE = 7,       /**< a value outside its allowed range, or not finite */
  HEV_ERR_NOT_FOUND = 8,   /**< unknown preset, built-in cycle or procedure name */
  HEV_ERR_UNSUPPORTED = 9, /**< a valid request this build or version cannot do (CVODE or KLU left out) */
  HEV_ERR_INCONSISTENT = 10, /**< values valid one by one but contradicting each other */
  HEV_ERR_SIMULATION = 11, /**< the simulation could not continue (detail says why) */
  HEV_ERR_ABORTED = 12,    /**< the trace callback asked to stop */
  HEV_ERR_CYCLE = 13       /**< invalid cycle data (detail names the sample or line) */
};

/** Static English text for a status code ("unknown parameter key").
 * \param[in] status a value of enum hev_status, or any other int
 * \return static text, never NULL ("unknown status" for a code this version
 *         does not know); the caller does not free it */
HEV_API const char *hev_status_string(int status);

/* --------------------------------------------------------------- version */

/** The version of the library that is running, which may be newer than the
 * header a program was built with (compare with HEVSIM_VERSION_NUMBER).
 * \return major * 10000 + minor * 100 + patch */
HEV_API int32_t hev_version_number(void);
/** The version of the library that is running, as text.
 * \return static "major.minor.patch", never NULL */
HEV_API const char *hev_version_string(void);

/* ------------------------------------------------------ context, memory */

/** Allocator used by every handle made in a context. The library copies the
 * struct, so it may live on the caller's stack; opaque must stay valid while
 * any handle made with it lives. */
typedef struct hev_allocator {
  uint32_t struct_size; /**< sizeof(hev_allocator) of the caller's header */
  void *(*alloc)(void *opaque, size_t size); /**< returns size bytes aligned for any type, or NULL on failure */
  void (*free)(void *opaque, void *ptr);     /**< releases what alloc returned; must accept NULL */
  void *opaque;         /**< passed to alloc and free unchanged */
} hev_allocator;

/** A context holds an allocator and the error text of constructors. It
 * exists because a constructor that fails has no handle of its own to keep
 * its message in. Use one per thread. */
typedef struct hev_context hev_context;

/** Create a context.
 * \param[in] allocator NULL for malloc/free, else copied into the context
 * \param[out] out the new context; NULL on failure. The caller destroys it
 *        with hev_context_destroy().
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out is NULL, allocator->struct_size is below its first
 *         published size, or alloc or free is NULL (no message: there is no
 *         context yet)
 * \retval HEV_ERR_NOMEM the allocator failed */
HEV_API int hev_context_create(const hev_allocator *allocator, hev_context **out);
/** Destroy a context and its error text.
 * The handles made in it keep a copy of its allocator and no pointer to the
 * context, so they may outlive it (docs/cycles.md); the allocator's opaque
 * must stay valid until the last of them is destroyed.
 * \param[in] ctx the context, or NULL (nothing is done) */
HEV_API void hev_context_destroy(hev_context *ctx);
/** Detail of the last failed constructor called with ctx.
 * \param[in] ctx the context, or NULL
 * \return "" if the last constructor succeeded or ctx is NULL; owned by the
 *         context, valid until the next constructor called with it */
HEV_API const char *hev_last_error(const hev_context *ctx);

/* ------------------------------------------------------------ parameters */

/** Types of parameter values (hev_param_desc.type). */
enum hev_param_type {
  HEV_PARAM_NUMBER = 0, /**< a finite double within [min, max] */
  HEV_PARAM_CHOICE = 1, /**< one word from a fixed list (choices) */
  HEV_PARAM_STRING = 2, /**< free UTF-8 text */
  HEV_PARAM_ARRAY = 3   /**< a list of finite doubles, each within [min, max] */
};

/** Description of one parameter key (docs/vehicle-file.md lists them all).
 * Its strings are static: they live forever and are never freed. */
typedef struct hev_param_desc {
  uint32_t struct_size;      /**< sizeof(hev_param_desc) of the caller's header, set before the call */
  int32_t type;              /**< enum hev_param_type */
  const char *name;          /**< dotted key, e.g. "roadload.f0_N" */
  const char *unit;          /**< "kg", "N/(km/h)", "1" for fractions, "" for text */
  const char *description;   /**< one sentence, with the default's source */
  const char *choices;       /**< HEV_PARAM_CHOICE: "a|b|c"; else "" */
  const char *default_text;  /**< default as text ("1500", "petrol_e10", "derived (see description)") */
  double default_value;      /**< NUMBER: default; NaN when derived from other keys, and for other types */
  double min_value;          /**< NUMBER and ARRAY elements: lower bound */
  double max_value;          /**< NUMBER and ARRAY elements: upper bound */
  int32_t min_exclusive;     /**< 1 if the lower bound itself is not allowed */
  int32_t max_exclusive;     /**< 1 if the upper bound itself is not allowed */
  int32_t array_min_length;  /**< ARRAY: fewest elements */
  int32_t array_max_length;  /**< ARRAY: most elements */
} hev_param_desc;

/** Initialiser of a hev_param_desc: struct_size set, everything else 0. */
#define HEV_PARAM_DESC_INIT {sizeof(hev_param_desc), 0, NULL, NULL, NULL, NULL, NULL, 0, 0, 0, 0, 0, 0, 0}

/** Number of parameter keys.
 * \return the count; keys are numbered 0 .. count - 1 */
HEV_API int32_t hev_param_count(void);
/** Describe key number index.
 * \param[in] index 0 <= index < hev_param_count()
 * \param[in,out] out caller's struct with struct_size set; at most
 *        struct_size bytes are written, only on success
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out is NULL, its struct_size below the first
 *         published size, or index out of range */
HEV_API int hev_param_info(int32_t index, hev_param_desc *out);
/** Index of a key by name.
 * \param[in] name dotted key, e.g. "mass_kg"
 * \param[out] index its index for hev_param_info(); unchanged on failure
 * \retval HEV_OK
 * \retval HEV_ERR_ARG name or index is NULL
 * \retval HEV_ERR_KEY no key has that name */
HEV_API int hev_param_find(const char *name, int32_t *index);

/* ------------------------------------------------------------------ spec */

/** A validated vehicle description: the values of the parameter keys
 * (docs/vehicle-file.md). A vehicle made from it copies what it needs. */
typedef struct hev_spec hev_spec;

/** Parse a vehicle description from JSON text (format: docs/vehicle-file.md).
 * Keys may be nested objects or dotted names; missing keys take defaults;
 * the whole document is then checked for the rules between keys.
 * \param[in] ctx allocator and error text (hev_last_error()); may be NULL
 * \param[in] json UTF-8 JSON text, NUL-terminated; not kept
 * \param[out] out the new spec, NULL on failure; the caller destroys it with
 *        hev_spec_destroy()
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out or json is NULL
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_PARSE malformed JSON (with line and column), a key given
 *         twice in one object, a top level that is not an object
 * \retval HEV_ERR_KEY an unknown key
 * \retval HEV_ERR_TYPE a value of the wrong JSON type for its key
 * \retval HEV_ERR_RANGE a value outside its key's range, a choice not in
 *         the list, an array of the wrong length
 * \retval HEV_ERR_NOT_FOUND an unknown "base" preset
 * \retval HEV_ERR_INCONSISTENT a rule between keys is broken, or "base"
 *         presets nest deeper than 8
 *
 * HEV_ERR_UNSUPPORTED is not returned by this release (every architecture
 * is simulated since 0.3.0); a future key a version cannot simulate would
 * give it. */
HEV_API int hev_spec_from_json(hev_context *ctx, const char *json, hev_spec **out);
/** As hev_spec_from_json(), from a file; messages name the file.
 * \param[in] ctx allocator and error text (hev_last_error()); may be NULL
 * \param[in] path file name (at most 64 MiB of JSON)
 * \param[out] out the new spec, NULL on failure; the caller destroys it with
 *        hev_spec_destroy()
 * \return the statuses of hev_spec_from_json(), plus HEV_ERR_IO (the file
 *         cannot be opened or read, or is larger than 64 MiB) and
 *         HEV_ERR_PARSE for a file that contains a NUL byte */
HEV_API int hev_spec_from_file(hev_context *ctx, const char *path, hev_spec **out);
/** A built-in preset by name (docs/presets.md; hev_preset_name() lists them).
 * \param[in] ctx allocator and error text (hev_last_error()); may be NULL
 * \param[in] name preset name, e.g. "conventional"
 * \param[out] out the new spec, NULL on failure; the caller destroys it with
 *        hev_spec_destroy()
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out or name is NULL
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_NOT_FOUND no preset has that name */
HEV_API int hev_spec_from_preset(hev_context *ctx, const char *name, hev_spec **out);
/** A deep copy of spec, allocated in ctx (so a spec can move to another
 * thread's context).
 * \param[in] ctx allocator and error text of the copy; may be NULL
 * \param[in] spec the spec to copy; only read
 * \param[out] out the copy, NULL on failure; the caller destroys it with
 *        hev_spec_destroy()
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out or spec is NULL
 * \retval HEV_ERR_NOMEM */
HEV_API int hev_spec_clone(hev_context *ctx, const hev_spec *spec, hev_spec **out);
/** Destroy a spec, its strings and arrays. Vehicles made from it stay valid.
 * \param[in] spec the spec, or NULL (nothing is done) */
HEV_API void hev_spec_destroy(hev_spec *spec);

/** Set a NUMBER key. On failure the spec is unchanged.
 * Rules between keys (idle speed below rated speed, ...) are checked when
 * a whole document is read and by hev_vehicle_create() and
 * hev_spec_validate(), so that keys can be changed one at a time in any
 * order.
 * \param[in,out] spec the spec to change
 * \param[in] key dotted key, e.g. "mass_kg"
 * \param[in] value in the key's unit (its name says it)
 * \retval HEV_OK
 * \retval HEV_ERR_ARG spec or key is NULL (no message for a NULL spec)
 * \retval HEV_ERR_KEY unknown key
 * \retval HEV_ERR_TYPE the key is not a number
 * \retval HEV_ERR_RANGE outside the key's range, not finite, or not whole
 *         for a key that counts
 *
 * The detail is in hev_spec_error(spec). */
HEV_API int hev_spec_set(hev_spec *spec, const char *key, double value);
/** Set a CHOICE or STRING key. On failure the spec is unchanged.
 * \param[in,out] spec the spec to change
 * \param[in] key dotted key, e.g. "fuel.type"
 * \param[in] value UTF-8 text, copied (at most 1000 bytes)
 * \return the statuses of hev_spec_set() (HEV_ERR_TYPE: the key is a number
 *         or an array; HEV_ERR_ARG also for a NULL value), plus
 *         HEV_ERR_RANGE for a word not in the key's choices or a text
 *         longer than 1000 bytes, and HEV_ERR_NOMEM. HEV_ERR_UNSUPPORTED
 *         (a choice this version cannot simulate) is not returned by this
 *         release. */
HEV_API int hev_spec_set_string(hev_spec *spec, const char *key, const char *value);
/** Set an ARRAY key. On failure the spec is unchanged.
 * \param[in,out] spec the spec to change
 * \param[in] key dotted key, e.g. "gearbox.ratios"
 * \param[in] values n elements in the key's unit, copied; may be NULL when
 *        n is 0
 * \param[in] n number of elements
 * \return the statuses of hev_spec_set() (HEV_ERR_ARG also for n < 0 or a
 *         NULL values with n > 0; HEV_ERR_RANGE also for a length outside
 *         the key's limits, naming the element that is out of range), plus
 *         HEV_ERR_NOMEM */
HEV_API int hev_spec_set_array(hev_spec *spec, const char *key, const double *values,
                               int32_t n);
/** Set any key from text, as the CLI's --set key=value does.
 * \param[in,out] spec the spec to change
 * \param[in] key dotted key
 * \param[in] text a number ("1600"), a word ("diesel_b7") or a JSON array
 *        ("[3.5, 2.1]"), read as the key's type
 * \return the statuses of the typed setters, with HEV_ERR_TYPE when the
 *         text does not parse as the key's type (HEV_ERR_ARG for a NULL
 *         text) */
HEV_API int hev_spec_set_text(hev_spec *spec, const char *key, const char *text);
/** Detail of the last failed setter, hev_spec_unset(), hev_spec_validate()
 * or fit (hev_calibrate_ice_map(), hev_calibrate_battery()) on spec.
 * \param[in] spec the spec, or NULL
 * \return "" if the last such call succeeded or spec is NULL; owned by the
 *         spec, valid until the next such call on it */
HEV_API const char *hev_spec_error(const hev_spec *spec);

/** Read a NUMBER key. Readers never write the spec (so many threads may
 * read one) and report by status only, without a message.
 * \param[in] spec the spec
 * \param[in] key dotted key
 * \param[out] value the value in force, in the key's unit: set, or the
 *        default, or derived from other keys; unchanged on failure
 * \retval HEV_OK
 * \retval HEV_ERR_ARG spec, key or value is NULL
 * \retval HEV_ERR_KEY unknown key
 * \retval HEV_ERR_TYPE the key is not a number */
HEV_API int hev_spec_get(const hev_spec *spec, const char *key, double *value);
/** Read a CHOICE or STRING key, without a message on failure.
 * \param[in] spec the spec
 * \param[in] key dotted key
 * \param[out] value the text in force; owned by the spec (or static for a
 *        default), valid as long as the spec is neither modified nor
 *        destroyed; unchanged on failure
 * \return the statuses of hev_spec_get() (HEV_ERR_TYPE: the key is a number
 *         or an array) */
HEV_API int hev_spec_get_string(const hev_spec *spec, const char *key, const char **value);
/** Read an ARRAY key, without a message on failure.
 * \param[in] spec the spec
 * \param[in] key dotted key
 * \param[out] values the elements in force; owned by the spec (or static
 *        for a default), valid as long as the spec is neither modified nor
 *        destroyed; NULL for an unset array without a default (n is then 0)
 * \param[out] n number of elements
 * \return the statuses of hev_spec_get() (HEV_ERR_ARG also for a NULL n;
 *         HEV_ERR_TYPE: the key is not an array) */
HEV_API int hev_spec_get_array(const hev_spec *spec, const char *key, const double **values,
                               int32_t *n);
/** Return a key to its default, as if it had never been given (since 0.3.0).
 * \param[in,out] spec the spec to change
 * \param[in] key dotted key
 * \retval HEV_OK
 * \retval HEV_ERR_ARG spec or key is NULL
 * \retval HEV_ERR_KEY unknown key */
HEV_API int hev_spec_unset(hev_spec *spec, const char *key);
/** Check the rules between keys, which the setters leave for later.
 * \param[in,out] spec the spec; only its error text is written
 * \retval HEV_OK
 * \retval HEV_ERR_ARG spec is NULL
 * \retval HEV_ERR_INCONSISTENT a rule between keys is broken (detail in
 *         hev_spec_error())
 * \retval HEV_ERR_RANGE a thermal node number that names no node */
HEV_API int hev_spec_validate(hev_spec *spec);
/** Whether a key was given explicitly (by the file or a setter).
 * \param[in] spec the spec
 * \param[in] key dotted key
 * \return 1 if given, 0 if it holds its default, or a negated status:
 *         -HEV_ERR_ARG (spec or key NULL), -HEV_ERR_KEY (unknown key) */
HEV_API int hev_spec_is_set(const hev_spec *spec, const char *key);

/** Number of built-in presets.
 * \return the count; presets are numbered 0 .. count - 1 */
HEV_API int32_t hev_preset_count(void);
/** Name of a built-in preset, for hev_spec_from_preset().
 * \param[in] index 0 <= index < hev_preset_count()
 * \return static text ("conventional"), or NULL when index is out of range */
HEV_API const char *hev_preset_name(int32_t index);
/** One-line description of a built-in preset.
 * \param[in] index 0 <= index < hev_preset_count()
 * \return static text, or NULL when index is out of range */
HEV_API const char *hev_preset_description(int32_t index);

/* ----------------------------------------------------------------- cycle */

/** A driving cycle: samples of time, speed and road slope (docs/cycles.md).
 * A cycle is never modified once made, so any number of threads may run
 * vehicles over it at once. */
typedef struct hev_cycle hev_cycle;

/** Summary of a cycle. Distance is the trapezoid rule over the samples,
 * as GTR 15 Annex 1 para. 8.3 defines it. */
typedef struct hev_cycle_info {
  uint32_t struct_size;  /**< sizeof(hev_cycle_info) of the caller's header, set before the call */
  int32_t n_samples;     /**< samples; the cycle has n_samples - 1 steps */
  int32_t n_phases;      /**< named phases (0 if the cycle has none) */
  double duration_s;     /**< last time minus first time */
  double distance_m;     /**< trapezoid rule over the samples (23 266 m for wltc3b) */
  double max_speed_mps;  /**< highest sample speed */
  double mean_speed_mps; /**< distance / duration */
  const char *name;      /**< "wltc3b", the file name for a CSV cycle, "custom" for arrays; lives as long as
                              the cycle */
} hev_cycle_info;

/** Initialiser of a hev_cycle_info: struct_size set, everything else 0. */
#define HEV_CYCLE_INFO_INIT {sizeof(hev_cycle_info), 0, 0, 0, 0, 0, 0, NULL}

/** One phase of a cycle: the samples from t_start_s to t_end_s. */
typedef struct hev_phase_info {
  uint32_t struct_size; /**< sizeof(hev_phase_info) of the caller's header, set before the call */
  int32_t first_sample; /**< index of the sample at t_start_s */
  int32_t last_sample;  /**< index of the sample at t_end_s */
  double t_start_s;     /**< cycle time of the phase's first sample */
  double t_end_s;       /**< cycle time of its last sample */
  double distance_m;    /**< trapezoid rule over the phase's samples */
  const char *name;     /**< "low", "medium", "high", "extra_high", "bag1", ...; lives as long as the cycle */
} hev_phase_info;

/** Initialiser of a hev_phase_info: struct_size set, everything else 0. */
#define HEV_PHASE_INFO_INIT {sizeof(hev_phase_info), 0, 0, 0, 0, 0, NULL}

/** A built-in cycle (docs/cycles.md): "wltc1", "wltc2", "wltc3a", "wltc3b",
 * "nedc", "udds", "ftp75", "hwfet", "us06".
 * \param[in] ctx allocator and error text (hev_last_error()); may be NULL
 * \param[in] name the cycle's name (hev_cycle_builtin_name() lists them)
 * \param[out] out the new cycle, NULL on failure; the caller destroys it
 *        with hev_cycle_destroy()
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out or name is NULL
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_NOT_FOUND no built-in cycle has that name */
HEV_API int hev_cycle_builtin(hev_context *ctx, const char *name, hev_cycle **out);
/** Number of built-in cycles.
 * \return the count; cycles are numbered 0 .. count - 1 */
HEV_API int32_t hev_cycle_builtin_count(void);
/** Name of a built-in cycle, for hev_cycle_builtin().
 * \param[in] index 0 <= index < hev_cycle_builtin_count()
 * \return static text, or NULL when index is out of range */
HEV_API const char *hev_cycle_builtin_name(int32_t index);
/** A cycle from a CSV file with a header row naming the columns:
 * time_s (required); speed_kmh or speed_mps (exactly one);
 * optionally slope_percent or altitude_m (slope from the altitude profile).
 * Time must increase strictly; speeds must be finite and >= 0.
 * \param[in] ctx allocator and error text (hev_last_error()); may be NULL
 * \param[in] path file name; the file is read whole and closed
 * \param[out] out the new cycle, NULL on failure; the caller destroys it
 *        with hev_cycle_destroy()
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out or path is NULL
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_IO the file cannot be opened or read
 * \retval HEV_ERR_PARSE text that is not a finite number, wrong field
 *         counts, a bad header
 * \retval HEV_ERR_CYCLE decreasing time, negative speed, impossible altitude
 *
 * The message names the file, line and column. */
HEV_API int hev_cycle_from_csv(hev_context *ctx, const char *path, hev_cycle **out);
/** A cycle from n samples in memory, named "custom".
 * \param[in] ctx allocator and error text (hev_last_error()); may be NULL
 * \param[in] n number of samples, >= 2
 * \param[in] time_s n times in s, finite and strictly increasing; copied
 * \param[in] speed_mps n speeds in m/s, finite and >= 0; copied
 * \param[in] slope_percent n slopes in % (100 * rise / run), finite; copied;
 *        NULL for a flat road
 * \param[out] out the new cycle, NULL on failure; the caller destroys it
 *        with hev_cycle_destroy()
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out, time_s or speed_mps is NULL, or n < 0
 * \retval HEV_ERR_NOMEM (also for an n too large to allocate)
 * \retval HEV_ERR_CYCLE n < 2, or a sample breaking a rule (the message
 *         names it) */
HEV_API int hev_cycle_from_arrays(hev_context *ctx, int32_t n, const double *time_s,
                                  const double *speed_mps, const double *slope_percent,
                                  hev_cycle **out);
/** Destroy a cycle. A vehicle keeps no pointer to a cycle after hev_run()
 * returns, but phase results name its phases (hev_phase_result.name).
 * \param[in] cycle the cycle, or NULL (nothing is done) */
HEV_API void hev_cycle_destroy(hev_cycle *cycle);
/** Summary of a cycle.
 * \param[in] cycle the cycle; only read
 * \param[in,out] out caller's struct with struct_size set; at most
 *        struct_size bytes are written, only on success
 * \retval HEV_OK
 * \retval HEV_ERR_ARG cycle or out is NULL, or out->struct_size is below
 *         the first published size */
HEV_API int hev_cycle_get_info(const hev_cycle *cycle, hev_cycle_info *out);
/** One phase of a cycle.
 * \param[in] cycle the cycle; only read
 * \param[in] index 0 <= index < hev_cycle_info.n_phases
 * \param[in,out] out caller's struct with struct_size set; at most
 *        struct_size bytes are written, only on success
 * \retval HEV_OK
 * \retval HEV_ERR_ARG cycle or out is NULL, out->struct_size is below the
 *         first published size, or index is out of range */
HEV_API int hev_cycle_get_phase(const hev_cycle *cycle, int32_t index, hev_phase_info *out);
/** Copy one sample of a cycle.
 * \param[in] cycle the cycle; only read
 * \param[in] index 0 <= index < hev_cycle_info.n_samples
 * \param[out] time_s its time in s; may be NULL
 * \param[out] speed_mps its speed in m/s; may be NULL
 * \param[out] slope_percent its slope in %; may be NULL
 * \retval HEV_OK
 * \retval HEV_ERR_ARG cycle is NULL or index is out of range; the outputs
 *         given are then set to 0 */
HEV_API int hev_cycle_get_sample(const hev_cycle *cycle, int32_t index, double *time_s,
                                 double *speed_mps, double *slope_percent);

/* --------------------------------------------------------------- vehicle */

/** A simulation instance made from a spec: state, workspace, tables. It
 * keeps no pointer to its spec, and allocates only when made (and once for
 * CVODE), never while stepping. */
typedef struct hev_vehicle hev_vehicle;

/** Positions of electric machines (paper section 2.4; the index of the
 * em_* arrays of hev_state). */
enum hev_em_position {
  HEV_EM_P0 = 0,     /**< belt of the ICE */
  HEV_EM_P1 = 1,     /**< ICE crankshaft */
  HEV_EM_P2 = 2,     /**< transmission input */
  HEV_EM_P2_PLA = 3, /**< planetary side of a power-split device */
  HEV_EM_P3F = 4,    /**< front final-drive input */
  HEV_EM_P3R = 5,    /**< rear final-drive input */
  HEV_EM_P4F = 6,    /**< front wheels */
  HEV_EM_P4R = 7,    /**< rear wheels */
  HEV_EM_COUNT = 8   /**< number of positions: the length of the em_* arrays (not a position) */
};

/** Outcome of the charge-sustaining search (hev_summary.cs_status, since 0.3.0). */
enum hev_cs_status {
  HEV_CS_OFF = 0,               /**< not asked, or no traction battery */
  HEV_CS_BALANCED = 1,          /**< |delta_soc| within the tolerance */
  HEV_CS_ALWAYS_CHARGES = 2,    /**< the battery gains charge at every s down to ecms.s_min */
  HEV_CS_ALWAYS_DISCHARGES = 3, /**< the battery loses charge at every s up to ecms.s_max */
  HEV_CS_JUMP = 4,              /**< delta_soc(s) jumps across the tolerance band between two values of s
                                     closer than the search resolves (the controller's discrete choices) */
  HEV_CS_UNCONVERGED = 5        /**< the search ran out of runs with the sign change still bracketed wider
                                     than its resolution (cs_s_lo, cs_s_hi) */
};

/** States of the supervisor (paper fig. 6; hev_state.supervisor_state, since
 * 0.3.0). A conventional vehicle has no supervisor and reports
 * HEV_SUPERVISOR_ICE. */
enum hev_supervisor_state {
  HEV_SUPERVISOR_EP = 0,  /**< electric propulsion imposed (ICE off) */
  HEV_SUPERVISOR_RB = 1,  /**< regenerative braking (motive power <= 0) */
  HEV_SUPERVISOR_CH = 2,  /**< the battery must charge */
  HEV_SUPERVISOR_EA = 3,  /**< electric assist: ICE on, the battery may help, no charging */
  HEV_SUPERVISOR_HY = 4,  /**< no restriction: the optimiser chooses */
  HEV_SUPERVISOR_ICE = 5  /**< ICE only: the battery not used for propulsion */
};

/** Propulsion modes of the generic powertrain (paper section 2.4.2;
 * hev_state.propulsion_mode, since 0.3.0). */
enum hev_propulsion_mode {
  HEV_PROPULSION_PARALLEL = 0, /**< the ICE coupled to the wheels through the gearbox (a conventional vehicle's
                                    only mode, at rest too) */
  HEV_PROPULSION_ELECTRIC = 1, /**< ICE off and decoupled (at rest: stop-start) */
  HEV_PROPULSION_SERIES = 2,   /**< the ICE decoupled from the wheels, driving the generators on its shaft (also
                                    a hybrid's ICE idling at rest with the clutch open) */
  HEV_PROPULSION_SPLIT = 3     /**< the ICE on the carrier of the planetary gear set */
};

/** Operating modes of the supervisor (paper fig. 6); conventional vehicles
 * report HEV_MODE_STANDSTILL at rest, HEV_MODE_BRAKE while braking and
 * HEV_MODE_ICE otherwise. */
enum hev_mode {
  HEV_MODE_STANDSTILL = 0, /**< vehicle at rest (a hybrid: with the ICE off; idling counts as HEV_MODE_ICE) */
  HEV_MODE_ICE = 1,        /**< ICE alone drives */
  HEV_MODE_BRAKE = 2,      /**< negative wheel power, friction brakes / engine drag */
  HEV_MODE_EP = 3,         /**< electric propulsion */
  HEV_MODE_RB = 4,         /**< regenerative braking */
  HEV_MODE_CH = 5,         /**< ICE charges the battery */
  HEV_MODE_EA = 6,         /**< electric assist */
  HEV_MODE_HY = 7          /**< hybrid, imposed solution (not produced by this release; see hev_supervisor_state) */
};

/** One time step of the backward model: the vehicle follows speed_mps (mean
 * over the step) with acceleration accel_mps2 on slope_percent for dt_s
 * (the wheel force of eq. A1 follows from them). */
typedef struct hev_step_input {
  uint32_t struct_size; /**< sizeof(hev_step_input) of the caller's header (HEV_STEP_INPUT_INIT sets it) */
  double dt_s;          /**< step length, 0 < dt_s <= 3600 */
  double speed_mps;     /**< mean speed over the step, 0 .. 150 */
  double accel_mps2;    /**< acceleration, -50 .. 50 */
  double slope_percent; /**< 100 * rise / run, -100 .. 100 */
} hev_step_input;

/** Initialiser of a hev_step_input: a 1 s step at rest on a flat road. */
#define HEV_STEP_INPUT_INIT {sizeof(hev_step_input), 1.0, 0.0, 0.0, 0.0}

/** The operating point chosen for the last step and the state after it
 * (docs/outputs.md defines every field; the trace CSV has one column each). */
typedef struct hev_state {
  uint32_t struct_size;     /**< set by the caller to sizeof(hev_state) of its header; kept as it is */
  int32_t step;             /**< steps done since reset */
  int32_t mode;             /**< enum hev_mode */
  int32_t gear;             /**< 0 = neutral / clutch open, 1.. engaged gear */
  int32_t ice_on;           /**< 1 if the ICE runs (fuelled or dragged in gear) */
  int32_t fuel_cut;         /**< 1 if the ICE is dragged with fuel cut off */
  int32_t deficit;          /**< 1 if the demanded wheel power could not be delivered */
  int32_t clutch_slip;      /**< 1 if the launch clutch slips */
  double time_s;            /**< time at the end of the step */
  double dt_s;              /**< the step's length (input) */
  double speed_mps;         /**< the step's mean speed (input) */
  double accel_mps2;        /**< the step's acceleration (input) */
  double slope_percent;     /**< the step's slope (input) */
  double wheel_force_N;     /**< eq. A1 */
  double wheel_power_W;     /**< demanded, eq. A5 */
  double wheel_power_delivered_W; /**< equals wheel_power_W unless deficit */
  double brake_power_W;     /**< >= 0, dissipated by friction brakes */
  double ice_speed_rpm;     /**< ICE crankshaft speed */
  double ice_torque_Nm;     /**< brake torque (negative when dragged) */
  double ice_power_W;       /**< ICE brake power */
  double fuel_rate_g_per_s; /**< fuel mass flow of the operating point, the cold-start factor included */
  double fuel_g;            /**< cumulative since reset */
  double co2_g;             /**< cumulative since reset */
  double distance_m;        /**< cumulative since reset */
  double aux_power_W;       /**< auxiliaries: the alternator's mechanical power, or a hybrid's LV and HV loads on the bus */
  double soc;               /**< traction battery state of charge, 0..1 (0 if there is none) */
  double battery_voltage_V; /**< traction battery terminal voltage (0 if there is none) */
  double battery_current_A; /**< > 0 discharging */
  double battery_power_W;   /**< terminal power, > 0 discharging */
  double em_speed_rpm[HEV_EM_COUNT];  /**< machine-side speed (before the reduction) by enum hev_em_position; 0 if absent */
  double em_torque_Nm[HEV_EM_COUNT];  /**< machine-side torque (before the reduction and coupling) by enum hev_em_position; 0 if absent */
  double em_power_mech_W[HEV_EM_COUNT]; /**< machine-side mechanical power, speed x torque, > 0 motoring (the coupling loss is not in it); 0 if absent */
  double em_power_el_W[HEV_EM_COUNT]; /**< eq. 1, > 0 drawn from the bus */
  /* since 0.3.0 */
  double ice_temperature_C; /**< lumped ICE temperature (docs/model/control.md; every vehicle since 0.4.0) */
  double equivalence_factor;/**< s(SoC) of eqs. 11-12 used in the step (hybrids) */
  double fc_eq_g_per_s;     /**< FC_eq of eq. 9 of the chosen candidate (hybrids) */
  int32_t supervisor_state; /**< enum hev_supervisor_state (fig. 6); HEV_SUPERVISOR_ICE for a conventional vehicle */
  int32_t n_feasible;       /**< feasible candidates the optimiser chose from (exact in a trace, through the step callback, in hev_step() and in the state a run ends with; a run's other steps leave out candidates surely dearer than the choice uncounted) */
  int32_t n_candidates;     /**< candidates the optimiser evaluated (hybrids; retries of a deficit step included) */
  int32_t propulsion_mode;  /**< enum hev_propulsion_mode of the chosen operating point */
  int32_t reserved2;        /**< padding that keeps the next field 8-byte aligned; no meaning */
  /* since 0.5.0 */
  double battery_temperature_C; /**< lumped traction battery temperature (docs/model/thermal.md; the ambient
                                     without a battery) */
} hev_state;

/** The ICE temperature at the start of a run (hev_run_options.ice_start,
 * since 0.4.0). */
enum hev_ice_start {
  HEV_ICE_START_VEHICLE = 0, /**< the vehicle's ice.initial_temperature_C (default: ambient, a cold start) */
  HEV_ICE_START_COLD = 1,    /**< at ambient_C: the cold start of the WLTP type 1 test and of FTP-75 bag 1 */
  HEV_ICE_START_HOT = 2,     /**< at ice.thermal.thermostat_C: a warmed-up ICE (HWFET, US06) */
  HEV_ICE_START_GIVEN = 3    /**< at hev_run_options.ice_temperature_C */
};

/** How the continuous states (battery SoC, ICE temperature) advance within
 * a step (hev_run_options.integrator, since 0.4.0; docs/model/integration.md). */
enum hev_integrator {
  HEV_INTEGRATOR_EXPLICIT = 0, /**< eq. 8 and one Euler step at the step's start values (default) */
  HEV_INTEGRATOR_CVODE = 1     /**< SUNDIALS CVODE (BDF) with the chosen operating point held; a build option */
};

/** Whether this build of the library has an integrator (since 0.4.0):
 * CVODE is a build option (docs/building.md).
 * \param[in] integrator a value of enum hev_integrator
 * \return 1 if runs may ask for it, else 0 (also for an unknown value) */
HEV_API int32_t hev_integrator_available(int32_t integrator);

/** The results of one phase of a run (since 0.4.0; docs/outputs.md). A run
 * with repeats has one per phase of every repeat. Each figure is the
 * difference of the run's totals between the phase's first and last
 * sample, so the phases add up to the summary. */
typedef struct hev_phase_result {
  uint32_t struct_size;        /**< written by the library: the stride of the caller's buffer, from phases[0] */
  int32_t cycle_index;         /**< which drive of the cycle, 0-based (hev_run_options.repeat) */
  int32_t phase_index;         /**< the phase's index in the cycle (hev_cycle_get_phase); 0 for a cycle without */
  int32_t reserved;            /**< padding that keeps the next field 8-byte aligned; no meaning */
  const char *name;            /**< "low", "bag1", ...; the cycle's name for a cycle without phases (lives as long
                                    as the cycle; for a procedure's own cycle, until the vehicle runs the next
                                    procedure or is destroyed) */
  /** run time at the phase's start, s (repeats count on) */
  double t_start_s, t_end_s;   /**< run time at its end, s */
  double distance_km;          /**< trapezoid distance of the phase */
  double fuel_g;               /**< fuel burnt in the phase */
  double co2_g;                /**< its CO2 */
  double co2_g_per_km;         /**< 0 below 1 m */
  double fuel_l_per_100km;     /**< by GTR 15 Annex 7 from co2_g_per_km */
  double fuel_energy_J;        /**< fuel mass * lower heating value */
  double delta_e_reess_Wh;     /**< traction battery energy change, > 0 charged */
  double ice_on_time_s;        /**< time with the ICE running (fuelled or dragged) */
  double wheel_energy_pos_kWh; /**< positive demanded wheel energy: the phase's energy demand */
} hev_phase_result;

/** Run options. Fields left at their INIT values mean "spec default";
 * fields beyond the caller's struct_size take their defaults too. Every
 * value is checked before the run starts: a refused option changes nothing. */
typedef struct hev_run_options {
  uint32_t struct_size;    /**< sizeof(hev_run_options) of the caller's header (HEV_RUN_OPTIONS_INIT sets it) */
  double initial_soc;      /**< < 0: the vehicle's default; else 0..1, within the battery's window. Ignored by
                                vehicles without a traction battery. The run's start only: ecms.soc_target
                                (by default the key battery.initial_soc) stays the vehicle's */
  hev_state *trace;        /**< optional caller buffer, one hev_state per step, written during the run and never
                                kept; set trace[0].struct_size = sizeof(hev_state) (the stride) */
  int64_t trace_capacity;  /**< elements in trace; HEV_ERR_ARG if too few */
  /* since 0.3.0 */
  int32_t charge_sustaining; /**< 1: search s_const so that the run ends at its initial SoC */
  int32_t reserved0;       /**< must be 0 */
  double s_const;          /**< <= 0: the vehicle's ecms.s_const; else this value, within [ecms.s_min, ecms.s_max] */
  double cs_tolerance;     /**< |delta SoC| the search accepts, below 0.5; <= 0: 0.0005 */
  /* since 0.3.0 */
  int32_t charge_depleting; /**< 1: a plug-in's charge-depleting run (docs/model/hybrid.md): from a full battery
                                 (battery.soc_max unless initial_soc says otherwise), no cold-start warm-up of an
                                 ICE that is off while the SoC is above the CS level; the summary reports the
                                 charge-depleting and the charge-sustaining parts. Excludes charge_sustaining. */
  int32_t repeat;           /**< drive the cycle this many times back to back (1..1000; 0 means 1) */
  /* since 0.4.0 */
  int32_t ice_start;        /**< enum hev_ice_start: the ICE temperature at the start of the run */
  int32_t reserved3;        /**< must be 0 */
  double ice_temperature_C; /**< with HEV_ICE_START_GIVEN: the ICE temperature at the start, -40 degC up to
                                 ice.thermal.thermostat_C */
  hev_phase_result *phases; /**< optional caller buffer: one hev_phase_result per phase driven (a cycle without
                                 phases counts as one), in order; set phases[0].struct_size =
                                 sizeof(hev_phase_result) (the stride) */
  int64_t phase_capacity;   /**< elements in phases; HEV_ERR_ARG if too few (hev_summary.n_phases tells) */
  int32_t integrator;       /**< enum hev_integrator of the SoC and ICE temperature within each step */
  int32_t reserved4;        /**< must be 0 */
  double ambient_C;         /**< the run's ambient temperature, -40..60 degC; below -273.15 (INIT: -300): the
                                 vehicle's ambient_C */
  int32_t substeps;         /**< HEV_INTEGRATOR_EXPLICIT: Euler sub-steps per step with the operating point
                                 held, 1..1000 (0 means 1) */
  int32_t reserved5;        /**< must be 0 */
} hev_run_options;

/** Initialiser of a hev_run_options: every option at its default. */
#define HEV_RUN_OPTIONS_INIT \
  {sizeof(hev_run_options), -1.0, NULL, 0, 0, 0, 0.0, 0.0, 0, 1, 0, 0, 0.0, NULL, 0, 0, 0, -300.0, 0, 0}

/** Results of a run. Every field is defined in docs/outputs.md; the CLI's
 * `hevsim run --json` prints them under the same names. */
typedef struct hev_summary {
  uint32_t struct_size;         /**< set by the caller to sizeof(hev_summary) of its header; at most this many
                                     bytes are written */
  int32_t n_steps;              /**< steps simulated */
  int32_t trace_deficit_steps;  /**< steps where the demanded power was not delivered */
  int32_t gear_shifts;          /**< changes between two engaged gears */
  double duration_s;            /**< simulated time */
  double distance_km;           /**< trapezoid rule over the cycle (GTR 15 Annex 1 para. 8.3) */
  double fuel_g;                /**< fuel burnt */
  double fuel_l;                /**< by GTR 15 Annex 7 for the fuel (docs/outputs.md) */
  double fuel_l_per_100km;      /**< from co2_g_per_km by GTR 15 Annex 7 */
  double co2_g;                 /**< fuel_g times the fuel's CO2 per g */
  double co2_g_per_km;          /**< co2_g / distance_km */
  double fuel_energy_J;         /**< fuel mass * lower heating value */
  double wheel_energy_pos_kWh;  /**< sum of positive demanded wheel energy */
  double wheel_energy_neg_kWh;  /**< sum of negative demanded wheel energy (<= 0) */
  double deficit_energy_kWh;    /**< demanded but not delivered */
  double ice_on_time_s;         /**< time with the ICE running (fuelled or dragged) */
  double ice_mean_power_kW;     /**< mean ICE brake power while the ICE runs */
  double ice_energy_kWh;        /**< positive ICE brake energy */
  double loss_engine_kWh;       /**< fuel energy minus ICE brake energy */
  double loss_clutch_kWh;       /**< launch clutch slip */
  double loss_gearbox_kWh;      /**< gearbox, both directions */
  double loss_final_drive_kWh;  /**< final drive, both directions */
  double loss_brakes_kWh;       /**< friction brakes */
  double aux_energy_kWh;        /**< energy to the auxiliaries (alternator; a hybrid's bus loads) */
  double storage_change_kWh;    /**< traction battery energy change, > 0 charged */
  double audit_residual_rel;    /**< energy audit residual / fuel energy (no fuel: / the energy that flowed) */
  double soc_start;             /**< traction battery SoC at the start (0 without one) */
  double soc_end;               /**< and at the end */
  /* since 0.3.0 */
  double delta_soc;             /**< soc_end - soc_start */
  double delta_e_reess_Wh;      /**< = storage_change_kWh * 1000 (the REESS energy balance) */
  double loss_em_kWh;           /**< electric machines (inverters and couplings included) */
  double loss_battery_kWh;      /**< battery: ohmic, coulombic */
  double loss_dcdc_kWh;         /**< DC/DC converter */
  double s_const;               /**< equivalence factor s_const used (eq. 11); 0 without a battery */
  int32_t ice_starts;           /**< ICE starts during the run */
  int32_t cs_runs;              /**< runs of the charge-sustaining search (0 if not asked); the reported run is the most balanced, run once more (not counted) only when it was not the last or a trace, phases or a callback is asked for */
  int32_t cs_balanced;          /**< 1 if |delta_soc| met the tolerance, 0 if no s balances (see docs) */
  int32_t control_overrides;    /**< steps where no candidate the supervisor and ICE manager admit was
                                     feasible, so their restriction was set aside */
  double time_mode_s[8];        /**< time in each enum hev_mode */
  double candidates;            /**< candidates the optimiser evaluated over the run (a count; hybrids) */
  int32_t cs_status;            /**< enum hev_cs_status */
  int32_t reserved1;            /**< padding that keeps the next field 8-byte aligned; no meaning */
  /** the s of the search's run closest to balance from below (delta_soc < 0), or its lowest s if every run
   * charged */
  double cs_s_lo, cs_delta_soc_lo; /**< the delta_soc of that run */
  /** the s of the run closest to balance from above (delta_soc > 0), or the highest s if every run
   * discharged */
  double cs_s_hi, cs_delta_soc_hi; /**< the delta_soc of that run */
  /* since 0.3.0: the parts of a charge-depleting run (0 otherwise) */
  int32_t cd_reached_cs_level;  /**< 1 if the SoC came down to the CS level (ecms.soc_target) during the run */
  int32_t repeats;              /**< times the cycle was driven */
  double cd_range_km;           /**< distance driven until the SoC reached the CS level (the whole run if it did
                                     not) */
  /** fuel of the charge-depleting part, g */
  double cd_fuel_g, cd_co2_g;   /**< CO2 of the charge-depleting part, g */
  double cd_delta_e_reess_Wh;   /**< battery energy balance of that part (< 0: depleted) */
  double cs_part_distance_km;   /**< the rest of the run, after the CS level was reached */
  /** fuel of the rest of the run, g */
  double cs_part_fuel_g, cs_part_co2_g; /**< CO2 of the rest of the run, g */
  double cs_part_delta_e_reess_Wh; /**< battery energy balance of the rest of the run */
  double time_supervisor_s[6];  /**< time in each enum hev_supervisor_state */
  double time_propulsion_s[4];  /**< time in each enum hev_propulsion_mode */
  /* since 0.4.0 */
  int32_t n_phases;             /**< phase results of the run (written to hev_run_options.phases if given) */
  int32_t ice_start;            /**< enum hev_ice_start of the run */
  double ice_start_temperature_C; /**< the ICE temperature it started from */
  int32_t integrator;           /**< enum hev_integrator of the run */
  int32_t reserved5;            /**< padding that keeps the next field 8-byte aligned; no meaning */
  double ambient_C;             /**< the run's ambient temperature */
  int32_t substeps;             /**< explicit sub-steps per step (1 unless asked) */
  int32_t reserved6;            /**< padding that keeps the size a multiple of 8; no meaning */
} hev_summary;

/** Per-step trace callback of hev_run(): called after every step with the
 * state after it. The run is in progress: on the same vehicle it may call
 * the readers (hev_get_state(), hev_get_summary(), hev_vehicle_error());
 * hev_run(), hev_step(), hev_vehicle_reset() and hev_procedure_run() on it
 * are refused with HEV_ERR_ARG, and it must not destroy the vehicle.
 * \param user the pointer given to hev_run(), unchanged
 * \param state the state after the step, valid only during the call
 * \return 0 to go on, non-zero to stop the run (hev_run() then returns
 *         HEV_ERR_ABORTED) */
typedef int (*hev_trace_fn)(void *user, const hev_state *state);

/** Make a vehicle from a spec: checks the rules between keys, builds the
 * component models and the workspace. The vehicle starts reset, with the
 * default options.
 * \param[in] ctx allocator of the vehicle and error text (hev_last_error());
 *        may be NULL
 * \param[in] spec the description; only read, and not kept: it may be
 *        modified or destroyed afterwards
 * \param[out] out the new vehicle, NULL on failure; the caller destroys it
 *        with hev_vehicle_destroy()
 * \retval HEV_OK
 * \retval HEV_ERR_ARG out or spec is NULL
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_RANGE a value the component models refuse (a thermal node
 *         number that names no node, ...)
 * \retval HEV_ERR_INCONSISTENT values that contradict each other (a rule
 *         between keys, a fuel without data, a layout that cannot drive)
 * \retval HEV_ERR_UNSUPPORTED an embedded default table this build cannot
 *         use (not expected from a release build) */
HEV_API int hev_vehicle_create(hev_context *ctx, const hev_spec *spec, hev_vehicle **out);
/** Destroy a vehicle and everything it allocated (the CVODE workspace, a
 * procedure's cycle).
 * \param[in] vehicle the vehicle, or NULL (nothing is done) */
HEV_API void hev_vehicle_destroy(hev_vehicle *vehicle);
/** Detail of the last failure on vehicle.
 * \param[in] vehicle the vehicle, or NULL
 * \return "" if the last call on it succeeded or vehicle is NULL; owned by
 *         the vehicle, valid until the next call on it that may fail */
HEV_API const char *hev_vehicle_error(const hev_vehicle *vehicle);
/** Back to the initial state (time 0, cumulative figures 0), for stepping
 * with hev_step(). hev_run() resets by itself.
 * \param[in,out] vehicle the vehicle
 * \param[in] options initial SoC, ICE start, ambient, integrator and the
 *        other options of a run (trace, phases and repeat are not used);
 *        NULL for the defaults; not kept
 * \retval HEV_OK
 * \retval HEV_ERR_ARG vehicle is NULL (no message), options->struct_size is
 *         below the first published size, a reserved field is not 0, or
 *         a call from the trace callback of a run of the vehicle
 * \retval HEV_ERR_RANGE an option out of its range (initial_soc outside
 *         [0, 1] or the battery's window, ...)
 * \retval HEV_ERR_INCONSISTENT options that exclude each other
 *         (charge_depleting with charge_sustaining, substeps with CVODE, an
 *         ambient above the thermostat)
 * \retval HEV_ERR_UNSUPPORTED HEV_INTEGRATOR_CVODE in a build without it
 * \retval HEV_ERR_NOMEM the CVODE workspace, made the first time it is asked
 *
 * On failure the vehicle is not reset and keeps its state. */
HEV_API int hev_vehicle_reset(hev_vehicle *vehicle, const hev_run_options *options);
/** Simulate one step: the backward model (eqs. A1-A5) gives the wheel
 * power, the controller (figs. 6-7, eqs. 9-12) chooses the operating point,
 * and the states advance (eq. 8). Never allocates.
 * A step the powertrain cannot fully deliver is simulated at its limit and
 * flagged (state.deficit), not an error.
 * \param[in,out] vehicle the vehicle
 * \param[in] input the step; not kept
 * \param[in,out] state_out NULL, or the caller's struct with struct_size
 *        set, which receives the state after the step (at most struct_size
 *        bytes; struct_size itself is kept)
 * \retval HEV_OK
 * \retval HEV_ERR_ARG vehicle or input is NULL, a struct_size below the
 *         struct's first published size, an input not finite or out of the
 *         ranges of hev_step_input, or a call from the trace callback of a
 *         run of the vehicle
 * \retval HEV_ERR_SIMULATION no operating point could be found or it is not
 *         finite, or CVODE failed (the detail names the step) */
HEV_API int hev_step(hev_vehicle *vehicle, const hev_step_input *input, hev_state *state_out);
/** The state after the last step (or after reset).
 * \param[in] vehicle the vehicle; only read
 * \param[in,out] out the caller's struct with struct_size set; at most
 *        struct_size bytes are written (struct_size itself is kept)
 * \retval HEV_OK
 * \retval HEV_ERR_ARG vehicle or out is NULL, or out->struct_size is below
 *         hev_state's first published size (out is then left as it is) */
HEV_API int hev_get_state(const hev_vehicle *vehicle, hev_state *out);
/** Reset, then simulate the whole cycle and fill summary; with
 * options->charge_sustaining, first search s_const so that the run ends at
 * its initial SoC (docs/model/hybrid.md). Allocates nothing, except the
 * CVODE workspace the first time a run asks for it.
 * \param[in,out] vehicle the vehicle; left in the state after the run
 * \param[in] cycle the cycle; only read, not kept (phase results name its
 *        phases, so it must outlive their use)
 * \param[in] options NULL for the defaults; the caller's trace and phases
 *        buffers are written during the call and not kept
 * \param[in,out] summary NULL, or the caller's struct with struct_size set;
 *        at most struct_size bytes are written
 * \param[in] sink NULL, or called after every step of the run (of the final
 *        run only, with the charge-sustaining search)
 * \param[in] user passed to sink unchanged
 * \retval HEV_OK
 * \retval HEV_ERR_ARG vehicle or cycle is NULL, a struct_size below the
 *         first published size, a reserved field not 0, a trace or phases
 *         buffer that is NULL with a capacity, too small for the run, or
 *         whose first element's struct_size is not a valid stride, or a
 *         call from the trace callback of a run of the vehicle (the run
 *         goes on)
 * \retval HEV_ERR_RANGE an option out of its range, or more steps than an
 *         int32_t counts
 * \retval HEV_ERR_INCONSISTENT options that exclude each other, or repeat
 *         > 1 with a cycle that does not end at the speed it starts with
 * \retval HEV_ERR_UNSUPPORTED HEV_INTEGRATOR_CVODE in a build without it
 * \retval HEV_ERR_NOMEM the CVODE workspace, made the first time it is asked
 * \retval HEV_ERR_SIMULATION a step failed (as hev_step())
 * \retval HEV_ERR_ABORTED sink returned non-zero
 *
 * Options and buffers are checked before anything runs. After
 * HEV_ERR_SIMULATION or HEV_ERR_ABORTED the summary holds what was
 * simulated until then. */
HEV_API int hev_run(hev_vehicle *vehicle, const hev_cycle *cycle, const hev_run_options *options,
                    hev_summary *summary, hev_trace_fn sink, void *user);
/** Summary of what was simulated since the last reset (for hev_step users).
 * \param[in] vehicle the vehicle; only read
 * \param[in,out] out the caller's struct with struct_size set; at most
 *        struct_size bytes are written
 * \retval HEV_OK
 * \retval HEV_ERR_ARG vehicle or out is NULL, or out->struct_size is below
 *         hev_summary's first published size */
HEV_API int hev_get_summary(const hev_vehicle *vehicle, hev_summary *out);

/* ------------------------------------------------------------ procedures */

/** Test procedures (since 0.4.0; docs/procedures.md). */
enum hev_procedure {
  HEV_PROCEDURE_WLTP = 0,      /**< WLTP type 1 test, charge-sustaining: cold-start WLTC, RCB correction */
  HEV_PROCEDURE_PHEV_WLTP = 1, /**< plug-in WLTP: charge-depleting test to the break-off criterion, the
                                    charge-sustaining test, utility-factor weighting */
  HEV_PROCEDURE_FTP75 = 2,     /**< EPA FTP, cold start, 0.43 / 0.57 weighting: FTP-75's three bags, a hybrid's
                                    four (the UDDS twice, SAE J1711) */
  HEV_PROCEDURE_HWFET = 3,     /**< EPA highway fuel economy test, warmed-up ICE */
  HEV_PROCEDURE_US06 = 4       /**< EPA US06, warmed-up ICE */
};

/** Outcome of the RCB regression (hev_procedure_result.rcb_regression_status). */
enum hev_rcb_regression {
  HEV_RCB_REGRESSION_OK = 0,         /**< K_CO2 fitted */
  HEV_RCB_REGRESSION_TOO_FEW = 1,    /**< fewer than two runs inside the battery's SoC window */
  HEV_RCB_REGRESSION_ONE_SIDED = 2,  /**< no run discharged, or none charged: the regulation needs both */
  HEV_RCB_REGRESSION_DEGENERATE = 3, /**< the runs' delta E do not spread */
  HEV_RCB_REGRESSION_NOT_RUN = 4     /**< no traction battery */
};

/** Name of a procedure, as `hevsim run --procedure` takes it.
 * \param[in] procedure a value of enum hev_procedure
 * \return static "wltp", "phev-wltp", "ftp75", "hwfet" or "us06"; NULL for
 *         an unknown value */
HEV_API const char *hev_procedure_name(int32_t procedure);
/** The enum hev_procedure of a name.
 * \param[in] name "wltp", "phev-wltp", "ftp75", "hwfet" or "us06"
 * \param[out] procedure its value; unchanged on failure
 * \retval HEV_OK
 * \retval HEV_ERR_ARG name or procedure is NULL
 * \retval HEV_ERR_NOT_FOUND no procedure has that name */
HEV_API int hev_procedure_from_name(const char *name, int32_t *procedure);

/** Procedure options. Fields left at their INIT values mean the documented default. */
typedef struct hev_procedure_options {
  uint32_t struct_size;      /**< sizeof(hev_procedure_options) of the caller's header (the INIT macro sets it) */
  int32_t procedure;         /**< enum hev_procedure */
  const hev_cycle *cycle;    /**< NULL: the procedure's (wltc3b; ftp75, a hybrid's udds driven twice; hwfet;
                                  us06); else the caller's, only read */
  double rcb_efficiency;     /**< eta of the Willans correction, 0.1 to 1; <= 0: 0.67 (docs/procedures.md) */
  double rcb_soc_step;       /**< initial SoCs of the regression: the vehicle's +- 1 and 2 steps, at most 0.5;
                                  <= 0: 0.05 */
  double cs_tolerance;       /**< |delta SoC| of the balanced run, below 0.5; <= 0: 0.0005 */
  int32_t max_cd_cycles;     /**< phev-wltp: most cycles the charge-depleting test drives (1..1000; 0: 64) */
  int32_t reserved;          /**< must be 0 */
  hev_phase_result *phases;  /**< optional caller buffer: the phases of the test (phev-wltp: its
                                  charge-depleting test); set phases[0].struct_size = sizeof(hev_phase_result) */
  int64_t phase_capacity;    /**< elements in phases: at most this many are written (n_phases says how many
                                  there were) */
} hev_procedure_options;

/** Initialiser of a hev_procedure_options: the WLTP with every default. */
#define HEV_PROCEDURE_OPTIONS_INIT {sizeof(hev_procedure_options), 0, NULL, 0.0, 0.0, 0.0, 0, 0, NULL, 0}

/** Results of a procedure; every field is defined in docs/procedures.md. */
typedef struct hev_procedure_result {
  uint32_t struct_size;          /**< set by the caller to sizeof(hev_procedure_result) of its header */
  int32_t procedure;             /**< enum hev_procedure */
  int32_t n_phases;              /**< phase results of the test (options.phases holds the first phase_capacity) */
  int32_t rcb_applies;           /**< 1: the battery was discharged beyond the RCB criterion's threshold */
  int32_t rcb_regression_status; /**< enum hev_rcb_regression */
  int32_t rcb_runs;              /**< runs of the regression */
  int32_t cs_status;             /**< enum hev_cs_status of the balanced run */
  int32_t cs_runs;               /**< runs of its s_const search */
  double distance_km;            /**< of the test (the charge-sustaining test for phev-wltp) */
  double co2_g_per_km;           /**< the headline result of the procedure */
  double fuel_l_per_100km;       /**< from co2_g_per_km by GTR 15 Annex 7 */
  double co2_g_per_mi;           /**< co2_g_per_km in g/mi */
  double fuel_mpg;               /**< fuel_l_per_100km in miles per US gallon */
  double cs_co2_g_per_km;        /**< charge-sustaining test, uncorrected */
  double cs_delta_e_reess_Wh;    /**< its battery energy balance (> 0 charged) */
  double cs_fuel_energy_MJ;      /**< its fuel energy */
  double rcb_criterion_percent;  /**< 100 |delta E| / fuel energy */
  double rcb_threshold_percent;  /**< 0.5, 1 or 1.5 by the phases driven */
  double rcb_k_co2_g_per_km_per_Wh; /**< K_CO2 of the regression (4 significant digits) */
  double co2_rcb_regression_g_per_km; /**< corrected to delta E = 0 by the regression */
  double co2_rcb_willans_g_per_km;    /**< corrected by the Willans factor */
  double co2_balanced_g_per_km;  /**< the run whose s_const balances the battery */
  double balanced_delta_soc;     /**< delta SoC of that run */
  double balanced_s_const;       /**< its s_const (eq. 11) */
  /* plug-ins (phev-wltp) */
  int32_t cd_cycles;             /**< cycles the charge-depleting test drove, the confirmation cycle included */
  int32_t cd_transition_cycle;   /**< n, 1-based: the cycle before the first below the break-off criterion */
  int32_t cd_break_off_reached;  /**< 0: max_cd_cycles ran out first, beyond 800 km (then every cycle counts as depleting; short of 800 km the procedure is refused) */
  int32_t reserved1;             /**< padding that keeps the next field 8-byte aligned; no meaning */
  double cd_range_km;            /**< R_CDC: distance to the end of the transition cycle */
  double cd_electric_range_km;   /**< distance until the SoC came down to the CS level */
  double uf_sum;                 /**< utility factor of R_CDC: the sum of the phases' fractional UFs */
  double co2_cd_g_per_km;        /**< UF-weighted mean over the charge-depleting phases */
  double co2_weighted_g_per_km;  /**< sum UF_j CO2_j + (1 - sum UF_j) CO2_CS */
  double fuel_weighted_l_per_100km; /**< fuel consumption weighted as co2_weighted_g_per_km */
  double ec_cd_Wh_per_km;        /**< UF-weighted mean battery energy per km over the depleting phases */
  double ec_weighted_Wh_per_km;  /**< sum UF_j EC_j (battery energy: no charger losses) */
  double co2_cs_g_per_km;        /**< CO2_CS of the weighting: the charge-sustaining test's wltp headline */
  double cs_hot_co2_g_per_km;    /**< the charge-sustaining test again from a warm ICE (uncorrected): the cold
                                      start's extra is cs_co2_g_per_km minus this */
  /* since 0.5.0 */
  int32_t balanced_interpolated; /**< 1: no s_const balanced the battery (cs_status HEV_CS_JUMP), and
                                      co2_balanced_g_per_km is interpolated to delta SoC = 0 between the search's
                                      two runs that bracket it (docs/procedures.md section 3.4) */
  int32_t reserved2;             /**< padding that keeps the struct's size a multiple of 8; no meaning */
} hev_procedure_result;

/** Run a test procedure on vehicle and fill result (docs/procedures.md).
 * Runs the vehicle several times (hev_run()) and allocates through the
 * vehicle's context (cycles, the charge-depleting test's phases). The
 * vehicle is left in the state of the procedure's last run and keeps the
 * procedure's own cycle (named by the phase results) until the next
 * procedure or hev_vehicle_destroy().
 * \param[in,out] vehicle the vehicle
 * \param[in] options the procedure and its options; not kept
 * \param[in,out] result the caller's struct with struct_size set; at most
 *        struct_size bytes are written, only on success
 * \retval HEV_OK
 * \retval HEV_ERR_ARG vehicle, options or result is NULL, a struct_size
 *         below the first published size, reserved not 0, a phases buffer
 *         that is NULL with a capacity or whose phases[0].struct_size is
 *         not a valid stride, a call from the trace callback of a run of
 *         the vehicle
 * \retval HEV_ERR_RANGE procedure is not an enum hev_procedure, or an
 *         option out of its range
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_UNSUPPORTED phev-wltp without a traction battery
 * \retval HEV_ERR_INCONSISTENT ftp75 with a cycle of neither three phases
 *         nor two
 * \retval HEV_ERR_SIMULATION a run failed
 *
 * A failing run's status (as hev_run()) is returned as it is; the detail,
 * in hev_vehicle_error(), starts with the procedure's name. */
HEV_API int hev_procedure_run(hev_vehicle *vehicle, const hev_procedure_options *options,
                              hev_procedure_result *result);

/* ----------------------------------------------------------- calibration */

/** Options of the fuel-map fit (since 0.4.0; docs/calibration.md). */
typedef struct hev_ice_fit_options {
  uint32_t struct_size; /**< sizeof(hev_ice_fit_options) of the caller's header (the INIT macro sets it) */
  int32_t n_speed;   /**< grid nodes along speed, 2..64; 0: 10 */
  int32_t n_torque;  /**< grid nodes along torque, 2..64; 0: 10 */
  int32_t reserved;  /**< must be 0 */
  double smoothness; /**< weight of the second-difference penalty per sample and node, below 1e6; <= 0: 0.001;
                          NaN is refused */
} hev_ice_fit_options;

/** Initialiser of a hev_ice_fit_options: a 10 x 10 grid, smoothness 0.001. */
#define HEV_ICE_FIT_OPTIONS_INIT {sizeof(hev_ice_fit_options), 0, 0, 0, 0.0}

/** How well a fit went (since 0.4.0). */
typedef struct hev_fit_report {
  uint32_t struct_size;     /**< set by the caller to sizeof(hev_fit_report) of its header */
  int32_t n_samples;        /**< samples fitted */
  int32_t n_nodes;          /**< unknowns of the fit (grid nodes) */
  int32_t n_empty_cells;    /**< grid cells (battery: SoC intervals) without a sample: there the curve is
                                 extrapolated by the penalty */
  int32_t n_clamped;        /**< nodes set to the nearest allowed value: a fuel rate below 0 set to 0 (battery: an
                                 R0 below 1 micro-ohm, an OCV below the node before it) */
  int32_t reserved;         /**< padding that keeps the next field 8-byte aligned; no meaning */
  double rms_residual;      /**< root mean square of fitted minus measured, in the data's unit (fuel map: g/s;
                                 battery: V of the pack) */
  double max_abs_residual;  /**< the largest |fitted - measured|, in the same unit */
  double r_squared;         /**< 1 - residual sum of squares / total sum of squares */
} hev_fit_report;

/** Fit spec's fuel map (ice.fuel_map.speed_rpm, torque_Nm, fuel_g_per_s) to
 * n measured samples of ICE speed, brake torque and fuel rate: regularised
 * least squares on a uniform grid over the samples' range, solved with
 * SuiteSparse KLU (docs/calibration.md). Sets the three keys on spec, all
 * or none: on failure the spec is unchanged.
 * \param[in,out] spec the spec whose map is set; its fuel.type gives the
 *        heating value of the unit check
 * \param[in] n number of samples, > 0
 * \param[in] speed_rpm n ICE speeds in rpm; not kept
 * \param[in] torque_Nm n brake torques in N m; not kept
 * \param[in] fuel_g_per_s n fuel rates in g/s; not kept
 * \param[in] options NULL for the defaults
 * \param[in,out] report NULL, or the caller's struct with struct_size set;
 *        at most struct_size bytes are written, only on success
 * \retval HEV_OK
 * \retval HEV_ERR_ARG spec or an array is NULL, n <= 0, a struct_size
 *         below the first published size, reserved not 0
 * \retval HEV_ERR_RANGE an option out of its range, a value not finite or
 *         negative, a brake efficiency no engine has (a unit mistake), a
 *         fitted value beyond its key's range
 * \retval HEV_ERR_INCONSISTENT too few samples, no spread in speed or
 *         torque, a fuel without data
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_UNSUPPORTED a build without KLU
 * \retval HEV_ERR_SIMULATION the solve failed
 *
 * The message (hev_spec_error()) names the sample, the value and the rule. */
HEV_API int hev_calibrate_ice_map(hev_spec *spec, int64_t n, const double *speed_rpm, const double *torque_Nm,
                                  const double *fuel_g_per_s, const hev_ice_fit_options *options,
                                  hev_fit_report *report);

/** Options of the battery fit (since 0.4.0; docs/calibration.md). */
typedef struct hev_battery_fit_options {
  uint32_t struct_size; /**< sizeof(hev_battery_fit_options) of the caller's header (the INIT macro sets it) */
  int32_t n_soc;       /**< SoC nodes of the fitted curves, 2..101; 0: 11 */
  double initial_soc;  /**< without a measured SoC: the SoC at the first sample, within [0, 1]; < 0:
                            battery.initial_soc; NaN is refused (with a measured SoC too) */
  double smoothness;   /**< weight of the second-difference penalty per sample and node, below 1e6 (as the fuel
                            map's); <= 0: 0.001; NaN is refused */
} hev_battery_fit_options;

/** Initialiser of a hev_battery_fit_options: 11 nodes, the spec's initial
 * SoC, smoothness 0.001. */
#define HEV_BATTERY_FIT_OPTIONS_INIT {sizeof(hev_battery_fit_options), 0, -1.0, 0.0}

/** Fit spec's battery curves (battery.ocv.soc, battery.ocv.voltage_V,
 * battery.r0.soc, battery.r0.discharge_ohm and, if any sample charges,
 * battery.r0.charge_ohm; per cell, from the pack's cells_series,
 * cells_parallel and r0_factor) to n measured samples of time, pack
 * current and pack terminal voltage. Without soc the SoC is integrated by
 * eq. 8 from options.initial_soc with the spec's capacity and coulombic
 * efficiency. The model is the zero-order circuit V = OCV(SoC) - R0(SoC,
 * direction) I (eqs. A7-A12), fitted by regularised least squares solved
 * with KLU (docs/calibration.md). The keys are set all or none: on failure
 * the spec is unchanged.
 * \param[in,out] spec the spec whose curves are set
 * \param[in] n number of samples, > 0
 * \param[in] time_s n times in s, increasing; not kept
 * \param[in] current_A n pack currents in A, > 0 discharging; not kept
 * \param[in] voltage_V n pack terminal voltages in V, > 0; not kept
 * \param[in] soc NULL, or n measured SoCs within [0, 1]; not kept
 * \param[in] options NULL for the defaults
 * \param[in,out] report NULL, or the caller's struct with struct_size set;
 *        at most struct_size bytes are written, only on success
 * \retval HEV_OK
 * \retval HEV_ERR_ARG spec or a required array is NULL, n <= 0, a
 *         struct_size below the first published size
 * \retval HEV_ERR_RANGE an option or a sample out of its range, a fitted
 *         value beyond its key's range (a unit mistake)
 * \retval HEV_ERR_INCONSISTENT the vehicle has no traction battery
 *         (battery.energy_kWh is 0), too few samples, too little SoC span,
 *         no current excitation, an integrated SoC outside [0, 1]
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_UNSUPPORTED a build without KLU
 * \retval HEV_ERR_SIMULATION the solve failed
 *
 * The message (hev_spec_error()) names the sample, the value and the rule. */
HEV_API int hev_calibrate_battery(hev_spec *spec, int64_t n, const double *time_s, const double *current_A,
                                  const double *voltage_V, const double *soc, const hev_battery_fit_options *options,
                                  hev_fit_report *report);

/* ------------------------------------------------------------ fleet runs */

/* A fleet is a CSV file with one vehicle a row: a column `id`, a column
 * `base` (a preset name, else a vehicle file) and any number of columns
 * named by parameter key, whose non-empty cells are set on the base as by
 * hev_spec_set_text (docs/fleet.md). A fleet run simulates every vehicle
 * over every procedure and cycle asked for and writes one output row per
 * vehicle and run, in input order, with the figures of hev_procedure_result
 * or hev_summary and a status: a bad row is reported in its output rows
 * and never stops the run. Since 0.5.0. */

/** Output formats of a fleet run. */
enum hev_fleet_format {
  HEV_FLEET_CSV = 0,  /**< a header row, then one row per vehicle and run */
  HEV_FLEET_JSONL = 1 /**< one JSON object per line per vehicle and run */
};

/** Progress of a fleet run, called from the calling thread once before the
 * first chunk and after every chunk committed to the output. rows_done
 * counts the rows of this part done (resumed ones included), rows_total the
 * rows of this part. Return 0 to go on, non-zero to stop the run
 * (hev_fleet_run returns HEV_ERR_ABORTED; what was committed is kept for
 * hev_fleet_options.resume). */
typedef int (*hev_fleet_progress_fn)(void *user, int64_t rows_done, int64_t rows_total);

/** Fleet run options. */
typedef struct hev_fleet_options {
  uint32_t struct_size;           /**< sizeof(hev_fleet_options), set by HEV_FLEET_OPTIONS_INIT */
  int32_t format;                 /**< enum hev_fleet_format */
  const char *const *procedures;  /**< n_procedures names ("wltp", ...: hev_procedure_from_name) */
  const char *const *cycles;      /**< n_cycles built-in cycle names or cycle CSV files */
  int32_t n_procedures;           /**< runs per vehicle: n_procedures + n_cycles, at least 1 */
  int32_t n_cycles;               /**< entries of cycles */
  int32_t charge_sustaining;      /**< cycles: 1 searches s_const (hev_run_options.charge_sustaining) */
  int32_t jobs;                   /**< threads, 1..1024; 0: one per core (hev_fleet_max_jobs) */
  int32_t chunk_rows;             /**< rows committed to the output at a time, 1..1000000; 0: 256
                                       (a resumed run takes its journal's) */
  int32_t resume;                 /**< 1: continue from the journal next to the output, if there is one */
  int32_t part_index;             /**< with part_count > 1: this process's part, 0..part_count-1 */
  int32_t part_count;             /**< 0 or 1: the whole fleet to out_path; K > 1 (at most 4096): chunk k
                                       when k mod K = part_index, to a part file that hev_fleet_merge joins */
  const char *base_dir;           /**< directory of relative vehicle files in `base`; NULL: the fleet file's */
  hev_fleet_progress_fn progress; /**< may be NULL */
  void *progress_user;            /**< passed to progress as it is */
} hev_fleet_options;

/** hev_fleet_options with struct_size set, CSV output, every core, and
 * nothing else asked for (give procedures or cycles). */
#define HEV_FLEET_OPTIONS_INIT {sizeof(hev_fleet_options), 0, NULL, NULL, 0, 0, 0, 0, 0, 0, 0, 0, NULL, NULL, NULL}

/** What a fleet run did. */
typedef struct hev_fleet_report {
  uint32_t struct_size;     /**< the caller sets sizeof(hev_fleet_report); at most that much is written */
  int32_t jobs;             /**< threads used */
  int64_t rows;             /**< vehicle rows in the fleet file */
  int64_t rows_part;        /**< of them in this part (rows when there are no parts) */
  int64_t rows_resumed;     /**< rows of this part found done in the journal, not run again */
  int64_t results;          /**< output rows written by this call (vehicle x run) */
  int64_t results_failed;   /**< of them with an error status */
  int64_t first_failed_row; /**< 1-based row number of the first failed result of this call, 0 if none */
} hev_fleet_report;

/** Run a fleet (docs/fleet.md): read fleet_path, write out_path (or its
 * part file) through a journal, atomically chunk by chunk, so that a run
 * killed at any point and started again with options->resume loses and
 * repeats nothing. The results do not depend on jobs, chunk_rows or the
 * parts. The handles the run makes allocate through ctx's allocator, from
 * several threads when jobs > 1 (the allocator must then be thread-safe).
 * \param[in] ctx the context whose allocator the run uses and whose
 *        hev_last_error() names the file, row and column of a failure
 * \param[in] fleet_path the fleet CSV: `id`, `base` (a preset or a vehicle
 *        file), then one column per parameter key
 * \param[in] out_path the output file (CSV or JSON Lines), written anew;
 *        neither it nor a file named after it may be the fleet file
 * \param[in] options what to run, on how many threads; not kept
 * \param[out] report what the run did; may be NULL
 * \retval HEV_OK also when rows failed: each failed row has its status and
 *         message in the output, and report counts them
 * \retval HEV_ERR_ARG a NULL argument, a struct_size too small, an option
 *         out of its range
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_IO a file that cannot be read or written (a cycle that is
 *         not built in is read as a file)
 * \retval HEV_ERR_PARSE a bad header row (malformed CSV, a column unnamed
 *         or named twice, no `id` or `base`); a malformed data row is
 *         one of the failed rows instead, and the run goes on
 * \retval HEV_ERR_NOT_FOUND an unknown procedure
 * \retval HEV_ERR_CYCLE a cycle file that is not a valid cycle
 * \retval HEV_ERR_INCONSISTENT a journal of another run (with resume);
 *         out_path, or its work file, journal or part file, is the fleet
 *         file under any name (another spelling, a link): nothing written
 * \retval HEV_ERR_ABORTED progress asked to stop; what was committed is
 *         kept for a resumed run */
HEV_API int hev_fleet_run(hev_context *ctx, const char *fleet_path, const char *out_path,
                          const hev_fleet_options *options, hev_fleet_report *report);
/** Join the part_count complete part files of out_path (hev_fleet_run()
 * with part_count > 1) into out_path, in input order, then remove them. The
 * output equals that of one hev_fleet_run() over the whole fleet byte for
 * byte.
 * \param[in] ctx the context (allocator, hev_last_error())
 * \param[in] out_path the output file the parts were written for
 * \param[in] part_count the number of parts, 2 to 4096
 * \retval HEV_OK
 * \retval HEV_ERR_ARG a NULL argument or part_count out of range
 * \retval HEV_ERR_NOMEM
 * \retval HEV_ERR_IO a part that cannot be read, or the output not written
 * \retval HEV_ERR_INCONSISTENT a part missing, incomplete or of another run */
HEV_API int hev_fleet_merge(hev_context *ctx, const char *out_path, int32_t part_count);
/** Threads a fleet run can use.
 * \return the cores, or 1 in a build without OpenMP */
HEV_API int32_t hev_fleet_max_jobs(void);

#ifdef __cplusplus
}
#endif

#endif /* HEVSIM_H */
