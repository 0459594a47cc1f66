/* hevsim fleet: every vehicle of a fleet file over procedures and cycles,
 * on every core, across MPI ranks, resumable (docs/fleet.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

typedef struct fleet_args {
  const char *fleet, *out, *format, *jobs, *chunk, *base_dir, *part, *merge;
  const char **procedures, **cycles;
  int n_procedures, n_cycles;
  int cs, resume, quiet;
} fleet_args;

static int parse_count(const char *what, const char *text, long lo, long hi, int32_t *out) {
  char *end;
  long n = strtol(text, &end, 10);
  if (end == text || *end != '\0') return cli_usage_error("fleet", "%s needs a whole number, got '%s'", what, text);
  if (n < lo || n > hi) {
    cli_error("fleet: %s: must be within [%ld, %ld], got %s", what, lo, hi, text);
    return CLI_INPUT;
  }
  *out = (int32_t)n;
  return CLI_OK;
}

static int parse_args(int argc, char **argv, fleet_args *a) {
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i], *v = NULL, *name = NULL, **once = NULL;
    int r;
    if (cli_is_help(arg)) {
      cli_help("fleet", stdout);
      return -1;
    }
    if (cli_opt_flag(arg, "--cs")) {
      a->cs = 1;
      continue;
    }
    if (cli_opt_flag(arg, "--resume")) {
      a->resume = 1;
      continue;
    }
    if (cli_opt_flag(arg, "--quiet")) {
      a->quiet = 1;
      continue;
    }
    if ((r = cli_opt_value(argc, argv, &i, "fleet", name = "--out", &v)) != 0) once = &a->out;
    else if ((r = cli_opt_value(argc, argv, &i, "fleet", name = "--format", &v)) != 0) once = &a->format;
    else if ((r = cli_opt_value(argc, argv, &i, "fleet", name = "--jobs", &v)) != 0) once = &a->jobs;
    else if ((r = cli_opt_value(argc, argv, &i, "fleet", name = "--chunk", &v)) != 0) once = &a->chunk;
    else if ((r = cli_opt_value(argc, argv, &i, "fleet", name = "--base-dir", &v)) != 0) once = &a->base_dir;
    else if ((r = cli_opt_value(argc, argv, &i, "fleet", name = "--part", &v)) != 0) once = &a->part;
    else if ((r = cli_opt_value(argc, argv, &i, "fleet", name = "--merge", &v)) != 0) once = &a->merge;
    else if ((r = cli_opt_value(argc, argv, &i, "fleet", "--procedure", &v)) != 0) {
      if (r > 0) a->procedures[a->n_procedures++] = v;
    } else if ((r = cli_opt_value(argc, argv, &i, "fleet", "--cycle", &v)) != 0) {
      if (r > 0) a->cycles[a->n_cycles++] = v;
    } else if (arg[0] == '-' && arg[1] != '\0') {
      return cli_usage_error("fleet", "unknown option '%s'", arg);
    } else if (!a->fleet) {
      a->fleet = arg;
      continue;
    } else {
      return cli_usage_error("fleet", "unexpected argument '%s' (one fleet file is read)", arg);
    }
    if (r < 0) return CLI_USAGE;
    if (v && !v[0]) return cli_usage_error("fleet", "empty argument for '%s'", arg);
    if (once) {
      if (*once) return cli_usage_error("fleet", "%s given twice", name);
      *once = v;
    }
  }
  if (!a->out) return cli_usage_error("fleet", "--out FILE is needed");
  if (a->merge) {
    if (a->fleet || a->n_procedures || a->n_cycles || a->part || a->resume || a->jobs || a->chunk || a->cs)
      return cli_usage_error("fleet", "--merge K joins the parts of --out: it takes no fleet file and no run options");
    return CLI_OK;
  }
  if (!a->fleet) return cli_usage_error("fleet", "no fleet file given");
  if (a->n_procedures + a->n_cycles == 0)
    return cli_usage_error("fleet", "give at least one --procedure NAME or --cycle NAME|FILE");
  if (a->format && strcmp(a->format, "csv") != 0 && strcmp(a->format, "jsonl") != 0)
    return cli_usage_error("fleet", "--format needs csv or jsonl, got '%s'", a->format);
  if (a->cs && a->n_cycles == 0) return cli_usage_error("fleet", "--cs applies to --cycle runs; none given");
  for (int k = 0; k < a->n_cycles; k++) /* a cycle file is read, never replaced (a built-in's name is no file) */
    if (!cli_is_builtin_cycle(a->cycles[k]) && cli_same_file(a->out, a->cycles[k]))
      return cli_usage_error("fleet", "--out %s would overwrite the cycle file %s", a->out, a->cycles[k]);
  return CLI_OK;
}

/* --part R/K */
static int parse_part(const char *text, int32_t *index, int32_t *count) {
  char *end;
  long r = strtol(text, &end, 10);
  if (end == text || *end != '/') return cli_usage_error("fleet", "--part needs R/K (part R of K, from 0), got '%s'", text);
  const char *k_text = end + 1;
  long k = strtol(k_text, &end, 10);
  if (end == k_text || *end != '\0') return cli_usage_error("fleet", "--part needs R/K (part R of K, from 0), got '%s'", text);
  if (k < 2 || k > 4096 || r < 0 || r >= k) {
    cli_error("fleet: --part %s: K must be within [2, 4096] and R within [0, K-1]", text);
    return CLI_INPUT;
  }
  *index = (int32_t)r;
  *count = (int32_t)k;
  return CLI_OK;
}

/* ----------------------------------------------------------- progress */

typedef struct progress {
  int tty;
  int started;
  double t0, last;
  int64_t done0;
} progress;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void duration_text(char *buf, size_t n, double s) {
  if (!(s >= 0.0) || s > 1e8) {
    snprintf(buf, n, "?");
    return;
  }
  long t = (long)(s + 0.5);
  if (t >= 3600)
    snprintf(buf, n, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else
    snprintf(buf, n, "%ldm%02lds", t / 60, t % 60);
}

/* hev_fleet_progress_fn: a bar on a terminal, else a line every 10 s and at the end. */
static int on_progress(void *user, int64_t done, int64_t total) {
  progress *p = user;
  double t = now_s();
  if (!p->started) {
    p->started = 1;
    p->t0 = p->last = t;
    p->done0 = done;
  }
  double elapsed = t - p->t0, rate = elapsed > 0.0 ? (double)(done - p->done0) / elapsed : 0.0;
  double pct = total > 0 ? 100.0 * (double)done / (double)total : 100.0;
  char eta[32];
  duration_text(eta, sizeof eta, rate > 0.0 ? (double)(total - done) / rate : -1.0);
  if (p->tty) {
    char bar[31];
    int fill = (int)(pct * 0.3);
    for (int i = 0; i < 30; i++) bar[i] = i < fill ? '#' : '.';
    bar[30] = '\0';
    fprintf(stderr, "\rhevsim fleet [%s] %lld/%lld rows %5.1f%%  %.1f rows/s  ETA %s   ", bar, (long long)done,
            (long long)total, pct, rate, eta);
    if (done >= total) fputc('\n', stderr);
    fflush(stderr);
  } else if (done >= total || t - p->last >= 10.0) {
    fprintf(stderr, "hevsim fleet: %lld/%lld rows (%.1f%%), %.1f rows/s, ETA %s\n", (long long)done, (long long)total,
            pct, rate, eta);
    p->last = t;
  }
  return 0;
}

/* ---------------------------------------------------------------- run */

static int do_merge(hev_context *ctx, const fleet_args *a) {
  int32_t k = 0;
  int rc = parse_count("--merge", a->merge, 2, 4096, &k);
  if (rc) return rc;
  int st = hev_fleet_merge(ctx, a->out, k);
  if (st) return cli_report(st, hev_last_error(ctx), NULL);
  if (!a->quiet) cli_error("fleet: joined %d parts into %s", (int)k, a->out);
  return CLI_OK;
}

static int run_fleet(hev_context *ctx, const fleet_args *a, const fleet_mpi *m) {
  hev_fleet_options o = HEV_FLEET_OPTIONS_INIT;
  hev_fleet_report rep = {0};
  progress prog = {0};
  int rc;
  rep.struct_size = sizeof rep;
  o.format = a->format && strcmp(a->format, "jsonl") == 0 ? HEV_FLEET_JSONL : HEV_FLEET_CSV;
  o.procedures = a->procedures;
  o.n_procedures = a->n_procedures;
  o.cycles = a->cycles;
  o.n_cycles = a->n_cycles;
  o.charge_sustaining = a->cs;
  o.resume = a->resume;
  o.base_dir = a->base_dir;
  if (a->jobs && (rc = parse_count("--jobs", a->jobs, 1, 1024, &o.jobs))) return rc;
  if (!a->jobs && m->size > 1) { /* the ranks on a machine share its cores */
    int32_t per = hev_fleet_max_jobs() / (m->local_size > 0 ? m->local_size : 1);
    o.jobs = per > 0 ? per : 1;
  }
  if (a->chunk && (rc = parse_count("--chunk", a->chunk, 1, 1000000, &o.chunk_rows))) return rc;
  if (a->part && (rc = parse_part(a->part, &o.part_index, &o.part_count))) return rc;
  if (m->size > 1) {
    if (a->part) return cli_usage_error("fleet", "--part splits the fleet by hand: not under mpirun, which splits it");
    o.part_index = m->rank;
    o.part_count = m->size;
  }
  if (o.jobs > hev_fleet_max_jobs() && hev_fleet_max_jobs() == 1 && m->rank == 0 && !a->quiet)
    cli_warning("this build has no OpenMP: the fleet runs on one thread");
  if (!a->quiet && m->rank == 0) {
    prog.tty = isatty(fileno(stderr));
    o.progress = on_progress;
    o.progress_user = &prog;
  }
  int st = hev_fleet_run(ctx, a->fleet, a->out, &o, &rep);
  rc = st ? cli_report(st, hev_last_error(ctx), NULL) : CLI_OK;
  int worst = fleet_mpi_worst(m, rc);
  if (m->size > 1) {
    int merged = CLI_OK;
    if (m->rank == 0 && worst == CLI_OK) {
      st = hev_fleet_merge(ctx, a->out, m->size);
      if (st) merged = cli_report(st, hev_last_error(ctx), NULL);
    }
    merged = fleet_mpi_from_root(m, merged);
    if (worst == CLI_OK) worst = merged;
  }
  long long results = fleet_mpi_sum(m, rep.results), failed = fleet_mpi_sum(m, rep.results_failed);
  if (worst != CLI_OK) return worst;
  if (!a->quiet && m->rank == 0) {
    if (rep.rows_resumed) cli_error("fleet: %lld rows were done before (resumed)", (long long)rep.rows_resumed);
    if (failed && m->size == 1)
      cli_error("fleet: %lld results written, %lld failed (the first in row %lld): see the status column of %s",
                results, failed, (long long)rep.first_failed_row, a->out);
    else if (failed)
      cli_error("fleet: %lld results written, %lld failed: see the status column of %s", results, failed, a->out);
    else
      cli_error("fleet: %lld results written to %s, all ok (%d ranks x %d threads)", results, a->out, (int)m->size,
                (int)rep.jobs);
  }
  return failed ? CLI_INPUT : CLI_OK;
}

int cmd_fleet(int argc, char **argv) {
  fleet_mpi m;
  if (fleet_mpi_start(&argc, &argv, &m) != 0) return CLI_INTERNAL;
  fleet_args a = {0};
  hev_context *ctx = NULL;
  a.procedures = calloc((size_t)argc + 1, sizeof *a.procedures);
  a.cycles = calloc((size_t)argc + 1, sizeof *a.cycles);
  int rc = a.procedures && a.cycles ? parse_args(argc, argv, &a) : (cli_error("out of memory"), CLI_INTERNAL);
  if (rc == CLI_OK) {
    int st = hev_context_create(NULL, &ctx);
    if (st != HEV_OK)
      rc = cli_report(st, NULL, NULL);
    else if (a.merge)
      rc = m.rank == 0 ? do_merge(ctx, &a) : CLI_OK;
    else
      rc = run_fleet(ctx, &a, &m);
  }
  hev_context_destroy(ctx);
  free(a.procedures);
  free(a.cycles);
  fleet_mpi_finish(&m);
  return rc < 0 ? CLI_OK : rc;
}
