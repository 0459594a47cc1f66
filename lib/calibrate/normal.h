/* Sparse normal equations of a least-squares fit (docs/calibration.md):
 * the pattern is fixed first (each unknown couples with a few others),
 * values are summed in, and SuiteSparse KLU solves the system.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CALIBRATE_NORMAL_H
#define HEV_CALIBRATE_NORMAL_H

#include "core/core.h"

typedef struct hev__normal {
  int32_t n;         /* unknowns */
  int *Ap, *Ai;      /* CSC pattern: column c holds rows Ai[Ap[c]] .. Ai[Ap[c + 1] - 1], increasing */
  double *Ax, *rhs;  /* values, right-hand side (the solution after hev__normal_solve) */
  void *mem;         /* the one allocation */
} hev__normal;

/* The rows that column c may hold, written to out (at most max_per_col),
 * increasing; returns how many. */
typedef int32_t (*hev__normal_rows_fn)(void *user, int32_t c, int *out);

/* HEV_OK or HEV_ERR_NOMEM. */
int hev__normal_init(hev__normal *m, const hev__alloc *a, int32_t n, int32_t max_per_col, hev__normal_rows_fn rows,
                     void *user, hev__err *err);
void hev__normal_free(hev__normal *m, const hev__alloc *a);
/* M[r][c] += v; an entry outside the pattern is a caller's defect (ignored). */
void hev__normal_add(hev__normal *m, int32_t r, int32_t c, double v);
/* Add the outer product g g^T of a sparse row g (k entries at idx) and g y
 * to the right-hand side: one least-squares row (sum_j g_j x_j - y)^2. */
void hev__normal_row(hev__normal *m, const int32_t *idx, const double *g, int32_t k, double y, double weight);
/* Solve M x = rhs with KLU; x replaces rhs. HEV_OK, HEV_ERR_SIMULATION (KLU
 * failed: singular), HEV_ERR_UNSUPPORTED (no KLU in this build). */
int hev__normal_solve(hev__normal *m, hev__err *err);

#endif /* HEV_CALIBRATE_NORMAL_H */
