/* SPDX-License-Identifier: BSD-3-Clause */
#include "core/hull.h"

int32_t hev__lower_hull(const double *x, const double *y, int32_t n, int32_t *h) {
  int32_t k = 0;
  for (int32_t j = 0; j < n; j++) {
    /* drop the last vertex while it is not below the chord to j */
    while (k >= 2 && (x[h[k - 1]] - x[h[k - 2]]) * (y[j] - y[h[k - 2]]) -
                             (y[h[k - 1]] - y[h[k - 2]]) * (x[j] - x[h[k - 2]]) <= 0.0)
      k--;
    h[k++] = j;
  }
  return k;
}

double hev__hull_least(const double *x, const double *y, const int32_t *h, int32_t n_h, double m) {
  int32_t lo = 0, hi = n_h - 1;
#define PHI(v) (y[h[v]] - m * x[h[v]])
  while (lo < hi) { /* convex along the hull: the first vertex not above the next */
    int32_t mid = (lo + hi) / 2;
    if (PHI(mid) <= PHI(mid + 1))
      hi = mid;
    else
      lo = mid + 1;
  }
  double best = PHI(lo);
  if (lo > 0 && PHI(lo - 1) < best) best = PHI(lo - 1);
  if (lo + 1 < n_h && PHI(lo + 1) < best) best = PHI(lo + 1);
#undef PHI
  return best;
}
