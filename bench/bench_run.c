/* Whole-run throughput: repeated hev_run of one preset over one built-in
 * cycle. A benchmark, not a test: it asserts nothing and is not run by
 * ctest. Prints the median and the fastest run time (the machines are
 * shared: quote medians), microseconds per step, candidates per step and
 * the candidate rate, and the memory hev_vehicle_create allocated.
 *
 *   bench_run [PRESET [CYCLE [SECONDS [--cs] [KEY=VALUE ...]]]]    defaults: conventional wltc3b 2
 *
 * --cs times charge-sustaining runs (the s search included) and prints how
 * many runs the search made; KEY=VALUE sets a key of the preset
 * (gearbox.selection=rule).
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime under -std=c11 */
#include <hevsim/hevsim.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* An allocator that counts the bytes live: malloc with a size header. */
typedef struct counter {
  size_t live, peak;
} counter;

static void *count_alloc(void *opaque, size_t size) {
  counter *c = opaque;
  size_t *p = malloc(size + sizeof(size_t) * 2);
  if (!p) return NULL;
  p[0] = size;
  c->live += size;
  if (c->live > c->peak) c->peak = c->live;
  return p + 2; /* 16-byte aligned like malloc's */
}

static void count_free(void *opaque, void *ptr) {
  counter *c = opaque;
  if (!ptr) return;
  size_t *p = (size_t *)ptr - 2;
  c->live -= p[0];
  free(p);
}

static int by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  const char *preset = argc > 1 ? argv[1] : "conventional";
  const char *cycle_name = argc > 2 ? argv[2] : "wltc3b";
  double seconds = argc > 3 ? atof(argv[3]) : 2.0;
  int cs = 0;
  counter mem = {0, 0};
  hev_allocator al = {sizeof al, count_alloc, count_free, &mem};
  hev_context *ctx;
  hev_spec *spec;
  hev_cycle *cycle;
  hev_vehicle *car;
  if (hev_context_create(&al, &ctx)) return 1;
  if (hev_spec_from_preset(ctx, preset, &spec) || hev_cycle_builtin(ctx, cycle_name, &cycle)) {
    fprintf(stderr, "bench_run: %s\n", hev_last_error(ctx));
    return 1;
  }
  /* then --cs, and KEY=VALUE settings of the preset's keys */
  for (int i = 4; i < argc; i++) {
    const char *eq = strchr(argv[i], '=');
    char key[128];
    if (!strcmp(argv[i], "--cs")) {
      cs = 1;
      continue;
    }
    if (!eq || eq - argv[i] >= (ptrdiff_t)sizeof key) {
      fprintf(stderr, "bench_run: argument %d: expected --cs or KEY=VALUE, got %s\n", i, argv[i]);
      return 1;
    }
    snprintf(key, sizeof key, "%.*s", (int)(eq - argv[i]), argv[i]);
    if (hev_spec_set_text(spec, key, eq + 1)) {
      fprintf(stderr, "bench_run: %s\n", hev_spec_error(spec));
      return 1;
    }
  }
  size_t before = mem.live;
  if (hev_vehicle_create(ctx, spec, &car)) {
    fprintf(stderr, "bench_run: %s\n", hev_last_error(ctx));
    return 1;
  }
  size_t vehicle_bytes = mem.live - before;
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.charge_sustaining = cs;
  enum { MAX_RUNS = 100000 };
  static double times[MAX_RUNS];
  int runs = 0;
  double t0 = now_s(), t = t0;
  while ((t - t0 < seconds || runs == 0) && runs < MAX_RUNS) {
    if (hev_run(car, cycle, &o, &sum, NULL, NULL)) {
      fprintf(stderr, "bench_run: %s\n", hev_vehicle_error(car));
      return 1;
    }
    double t1 = now_s();
    times[runs++] = t1 - t;
    t = t1;
  }
  qsort(times, (size_t)runs, sizeof times[0], by_value);
  double median = runs % 2 ? times[runs / 2] : 0.5 * (times[runs / 2 - 1] + times[runs / 2]);
  /* with --cs the summary's candidates are those of the final run only */
  int sims = cs && sum.cs_runs > 0 ? sum.cs_runs : 1;
  double per_step = sum.candidates / sum.n_steps;
  printf("%s on %s%s: %d runs, median %.3f ms (fastest %.3f ms), %.3f us/step, %.2f g/km\n", preset, cycle_name,
         cs ? " --cs" : "", runs, 1e3 * median, 1e3 * times[0], 1e6 * median / sims / sum.n_steps, sum.co2_g_per_km);
  if (cs) printf("  charge-sustaining search: %d runs, cs_status %d, delta SoC %+.5f\n", sum.cs_runs, sum.cs_status,
                 sum.delta_soc);
  if (sum.candidates > 0)
    printf("  %.0f candidates per step, %.1f ns per candidate, %.1f million candidates/s\n", per_step,
           1e9 * median / sims / sum.candidates, 1e-6 * sum.candidates * sims / median);
  printf("  hev_vehicle: %.1f KiB allocated at creation\n", (double)vehicle_bytes / 1024.0);
  hev_vehicle_destroy(car);
  hev_cycle_destroy(cycle);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
  return 0;
}
