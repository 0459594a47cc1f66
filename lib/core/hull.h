/* The lower convex hull of points (x_j, y_j) with x increasing, and the
 * least of y - m x over them (a linear function's least over points is at
 * a vertex of their lower hull): for the candidate search's floors
 * (docs/model/hybrid.md). Internal.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CORE_HULL_H
#define HEV_CORE_HULL_H

#include <stdint.h>

/* The hull's vertices (indices into x and y, increasing) into h (room for
 * n); returns how many (Andrew's monotone chain). */
int32_t hev__lower_hull(const double *x, const double *y, int32_t n, int32_t *h);
/* min over the hull h (n_h vertices) of y - m x, by bisection along it
 * (convex there), its neighbours compared too: rounding may leave it above
 * the least by a few units of the last place of its terms. */
double hev__hull_least(const double *x, const double *y, const int32_t *h, int32_t n_h, double m);

#endif /* HEV_CORE_HULL_H */
