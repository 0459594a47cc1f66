/* Calibration time: the fuel-map fit (hev_calibrate_ice_map) on a
 * 10 000-sample data set of a curved map with noise, repeated; prints the
 * median and the fastest time. A benchmark, not a test.
 *
 *   bench_calibrate [SAMPLES [GRID]]    defaults: 10000 12
 */
#define _POSIX_C_SOURCE 200809L
#include <hevsim/hevsim.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) / 9007199254740992.0;
}

static int by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  long n = argc > 1 ? atol(argv[1]) : 10000;
  int grid = argc > 2 ? atoi(argv[2]) : 12;
  if (n < 1 || grid < 2) {
    fprintf(stderr, "bench_calibrate: SAMPLES >= 1, GRID >= 2\n");
    return 2;
  }
  double *w = malloc(sizeof(double) * (size_t)n), *t = malloc(sizeof(double) * (size_t)n),
         *f = malloc(sizeof(double) * (size_t)n);
  if (!w || !t || !f) return 1;
  uint64_t seed = 11;
  for (long k = 0; k < n; k++) {
    w[k] = 1000.0 + 4000.0 * uniform(&seed);
    t[k] = 10.0 + 140.0 * uniform(&seed);
    f[k] = 0.35 + 2.1e-4 * w[k] + 0.007 * t[k] + 1.4e-6 * w[k] * t[k] + 1.05e-5 * t[k] * t[k] +
           1.4e-8 * w[k] * w[k] + 0.02 * (uniform(&seed) - 0.5);
  }
  hev_context *ctx;
  hev_spec *spec;
  if (hev_context_create(NULL, &ctx) || hev_spec_from_preset(ctx, "conventional", &spec)) return 1;
  hev_ice_fit_options o = HEV_ICE_FIT_OPTIONS_INIT;
  o.n_speed = o.n_torque = grid;
  enum { RUNS = 21 };
  double times[RUNS];
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  for (int i = 0; i < RUNS; i++) {
    double t0 = now_s();
    int st = hev_calibrate_ice_map(spec, n, w, t, f, &o, &r);
    times[i] = now_s() - t0;
    if (st) {
      fprintf(stderr, "bench_calibrate: %s\n", hev_spec_error(spec));
      return 1;
    }
  }
  qsort(times, RUNS, sizeof times[0], by_value);
  printf("fuel-map fit, %ld samples, %d x %d grid: %d runs, median %.3f ms (fastest %.3f ms), rms %.4g g/s\n", n, grid,
         grid, RUNS, 1e3 * times[RUNS / 2], 1e3 * times[0], r.rms_residual);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
  free(w), free(t), free(f);
  return 0;
}
