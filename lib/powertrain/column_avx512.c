/* The candidate search in AVX-512 lanes (column_lanes.h), eight at a time.
 * Built with -mavx512f -mavx512vl -mavx512dq where the compiler can
 * (CMakeLists.txt); a memo's records are replayed in AVX2 lanes.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "powertrain/powertrain.h"

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
#include "powertrain/lanes_avx512.h"
#define LANE_ENTRY(name) name##_avx512
#include "powertrain/column_lanes.h"
#else
typedef int hev__no_avx512; /* not built for AVX-512: hybrid.c never calls this unit */
#endif
