/* Sparse normal equations solved with KLU (lib/calibrate/normal.h).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "calibrate/normal.h"

#include <string.h>

#if HEVSIM_HAVE_KLU
#include <klu.h>
#endif

int hev__normal_init(hev__normal *m, const hev__alloc *a, int32_t n, int32_t max_per_col, hev__normal_rows_fn rows,
                     void *user, hev__err *err) {
  memset(m, 0, sizeof *m);
  size_t nz_max = (size_t)n * (size_t)max_per_col;
  size_t bytes = sizeof(double) * (nz_max + (size_t)n) + sizeof(int) * ((size_t)n + 1 + nz_max);
  m->mem = hev__calloc(a, 1, bytes);
  if (!m->mem) return hev__fail(err, HEV_ERR_NOMEM, "out of memory for a fit of %d unknowns", (int)n);
  m->n = n;
  m->Ax = m->mem;
  m->rhs = m->Ax + nz_max;
  m->Ap = (int *)(void *)(m->rhs + n);
  m->Ai = m->Ap + n + 1;
  int nz = 0;
  for (int32_t c = 0; c < n; c++) {
    m->Ap[c] = nz;
    nz += rows(user, c, m->Ai + nz);
  }
  m->Ap[n] = nz;
  return HEV_OK;
}

void hev__normal_free(hev__normal *m, const hev__alloc *a) {
  hev__free(a, m->mem);
  memset(m, 0, sizeof *m);
}

void hev__normal_add(hev__normal *m, int32_t r, int32_t c, double v) {
  for (int k = m->Ap[c]; k < m->Ap[c + 1]; k++)
    if (m->Ai[k] == r) {
      m->Ax[k] += v;
      return;
    }
}

void hev__normal_row(hev__normal *m, const int32_t *idx, const double *g, int32_t k, double y, double weight) {
  for (int32_t p = 0; p < k; p++) {
    m->rhs[idx[p]] += weight * g[p] * y;
    for (int32_t q = 0; q < k; q++) hev__normal_add(m, idx[p], idx[q], weight * g[p] * g[q]);
  }
}

int hev__normal_solve(hev__normal *m, hev__err *err) {
#if HEVSIM_HAVE_KLU
  klu_common common;
  klu_defaults(&common);
  klu_symbolic *sym = klu_analyze(m->n, m->Ap, m->Ai, &common);
  klu_numeric *num = sym ? klu_factor(m->Ap, m->Ai, m->Ax, sym, &common) : NULL;
  /* a reciprocal condition this small means some unknown is not fixed by
   * the data and the penalties together: refused rather than guessed */
  int regular = num && klu_rcond(sym, num, &common) && common.rcond > 1e-15;
  int solved = regular && klu_solve(sym, num, m->n, 1, m->rhs, &common);
  if (num) klu_free_numeric(&num, &common);
  if (sym) klu_free_symbolic(&sym, &common);
  if (!solved)
    return hev__fail(err, HEV_ERR_SIMULATION,
                     "the fit's normal equations could not be solved (KLU status %d, reciprocal condition %.3g)",
                     (int)common.status, num ? common.rcond : 0.0);
  return HEV_OK;
#else
  (void)m;
  return hev__fail(err, HEV_ERR_UNSUPPORTED,
                   "calibration: this build has no KLU (configure with HEVSIM_WITH_KLU=ON and libsuitesparse-dev)");
#endif
}
