/* hevsim run: simulate one vehicle over one cycle and print the summary.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define DEFAULT_PRESET "powersplit-full-hatchback"
#define DEFAULT_CYCLE "wltc3b"

typedef struct run_args {
  const char *preset;
  const char *vehicle_file;
  const char *cycle;
  const char *trace_path;
  const char *initial_soc;
  int json;
  int cs; /* --cs: search the charge-sustaining s_const */
  int cd; /* --cd: a charge-depleting run */
  const char *repeat; /* --repeat N */
  const char *procedure; /* --procedure NAME */
  const char *ice_start; /* --ice-start cold|hot */
  const char *integrator; /* --integrator explicit|cvode */
  const char *ambient; /* --ambient DEGC */
  const char *substeps; /* --substeps N */
  const char **sets; /* --set texts in command-line order */
  int n_sets;
} run_args;

static int parse_args(int argc, char **argv, run_args *a) {
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    const char *v = NULL;
    int r;
    if (cli_is_help(arg)) {
      cli_help("run", stdout);
      return -1;
    }
    if (cli_opt_flag(arg, "--json")) {
      a->json = 1;
      continue;
    }
    if (cli_opt_flag(arg, "--cs")) {
      a->cs = 1;
      continue;
    }
    if (cli_opt_flag(arg, "--cd")) {
      a->cd = 1;
      continue;
    }
    /* Options that take one value may be given once: a second one is more
     * likely a mistake than a wish to override the first. */
    const char **once = NULL;
    const char *name = NULL;
    if ((r = cli_opt_value(argc, argv, &i, "run", name = "--preset", &v)) != 0) {
      once = &a->preset;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--vehicle", &v)) != 0) {
      once = &a->vehicle_file;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--cycle", &v)) != 0) {
      once = &a->cycle;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--trace", &v)) != 0) {
      once = &a->trace_path;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--initial-soc", &v)) != 0) {
      once = &a->initial_soc;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--repeat", &v)) != 0) {
      once = &a->repeat;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--procedure", &v)) != 0) {
      once = &a->procedure;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--ice-start", &v)) != 0) {
      once = &a->ice_start;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--integrator", &v)) != 0) {
      once = &a->integrator;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--ambient", &v)) != 0) {
      once = &a->ambient;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", name = "--substeps", &v)) != 0) {
      once = &a->substeps;
    } else if ((r = cli_opt_value(argc, argv, &i, "run", "--set", &v)) != 0) {
      if (r > 0) {
        const char *eq = strchr(v, '=');
        if (!eq || eq == v)
          return cli_usage_error("run", "--set needs key=value, got '%s'", v);
        a->sets[a->n_sets++] = v;
      }
    } else if (arg[0] == '-' && arg[1] != '\0') {
      return cli_usage_error("run", "unknown option '%s'", arg);
    } else {
      return cli_usage_error("run", "unexpected argument '%s'", arg);
    }
    if (r < 0) return CLI_USAGE;
    if (v && !v[0]) return cli_usage_error("run", "empty argument for '%s'", arg);
    if (once) {
      if (*once) return cli_usage_error("run", "%s given twice", name);
      *once = v;
    }
  }
  if (a->preset && a->vehicle_file)
    return cli_usage_error("run", "--preset and --vehicle exclude each other");
  if (a->trace_path && !a->trace_path[0])
    return cli_usage_error("run", "empty --trace file name");
  if (a->trace_path && a->vehicle_file && cli_same_file(a->trace_path, a->vehicle_file))
    return cli_usage_error("run", "--trace %s would overwrite the vehicle file %s", a->trace_path, a->vehicle_file);
  if (a->trace_path && a->cycle && !cli_is_builtin_cycle(a->cycle) && cli_same_file(a->trace_path, a->cycle))
    return cli_usage_error("run", "--trace %s would overwrite the cycle file %s", a->trace_path, a->cycle);
  if (a->cs && a->cd) return cli_usage_error("run", "--cs and --cd exclude each other");
  if (a->procedure && (a->cs || a->cd || a->repeat || a->initial_soc || a->trace_path || a->ice_start))
    return cli_usage_error("run", "--procedure sets the runs itself: it excludes --cs, --cd, --repeat, "
                                  "--initial-soc, --ice-start and --trace");
  if (a->integrator && strcmp(a->integrator, "explicit") != 0 && strcmp(a->integrator, "cvode") != 0)
    return cli_usage_error("run", "--integrator needs explicit or cvode, got '%s'", a->integrator);
  if (a->procedure && a->substeps)
    return cli_usage_error("run", "--procedure runs with the explicit integrator's single step: it excludes --substeps");
  if (a->procedure && a->ambient)
    return cli_usage_error("run", "--procedure runs at the vehicle's ambient_C: give it with --set ambient_C=...");
  if (a->procedure && a->integrator)
    return cli_usage_error("run", "--procedure runs with the explicit integrator: it excludes --integrator");
  if (a->ice_start && strcmp(a->ice_start, "cold") != 0 && strcmp(a->ice_start, "hot") != 0)
    return cli_usage_error("run", "--ice-start needs cold or hot, got '%s'", a->ice_start);
  return CLI_OK;
}

/* Parse --initial-soc: usage error for text that is not a number, input
 * error for a number outside 0..1. */
static int parse_soc(const char *text, double *soc) {
  if (!cli_decimal(text, soc)) return cli_usage_error("run", "--initial-soc needs a number, got '%s'", text);
  if (!isfinite(*soc) || *soc < 0.0 || *soc > 1.0) {
    cli_error("--initial-soc: must be between 0 and 1, got %s", text);
    return CLI_INPUT;
  }
  return CLI_OK;
}

static int load_spec(hev_context *ctx, const run_args *a, hev_spec **spec) {
  int st;
  if (a->vehicle_file) {
    st = hev_spec_from_file(ctx, a->vehicle_file, spec);
    if (st != HEV_OK) return cli_report(st, hev_last_error(ctx), a->vehicle_file);
  } else {
    st = hev_spec_from_preset(ctx, a->preset, spec);
    if (st != HEV_OK) return cli_report(st, hev_last_error(ctx), NULL);
  }
  for (int k = 0; k < a->n_sets; k++) {
    const char *eq = strchr(a->sets[k], '=');
    size_t len = (size_t)(eq - a->sets[k]);
    char *key = malloc(len + 1);
    if (!key) {
      cli_error("out of memory");
      return CLI_INTERNAL;
    }
    memcpy(key, a->sets[k], len);
    key[len] = '\0';
    st = hev_spec_set_text(*spec, key, eq + 1);
    free(key);
    if (st != HEV_OK) return cli_report(st, hev_spec_error(*spec), NULL);
  }
  return CLI_OK;
}

static int load_cycle(hev_context *ctx, const char *name, hev_cycle **cycle) {
  int st;
  if (cli_is_builtin_cycle(name)) {
    st = hev_cycle_builtin(ctx, name, cycle);
    if (st != HEV_OK) return cli_report(st, hev_last_error(ctx), NULL);
  } else {
    st = hev_cycle_from_csv(ctx, name, cycle);
    if (st == HEV_ERR_IO && !strpbrk(name, "./\\")) {
      /* Probably meant as a built-in name. */
      char detail[1024];
      snprintf(detail, sizeof detail, "%s (and not a built-in cycle: see 'hevsim cycles')",
               hev_last_error(ctx));
      return cli_report(st, detail, name);
    }
    if (st != HEV_OK) return cli_report(st, hev_last_error(ctx), name);
  }
  return CLI_OK;
}

/* A zeroed buffer of n phase results, or NULL after reporting. */
static hev_phase_result *phase_buffer(int64_t n) {
  hev_phase_result *ph = calloc((size_t)n, sizeof *ph);
  if (!ph) {
    cli_error("out of memory");
    return NULL;
  }
  ph[0].struct_size = sizeof *ph;
  return ph;
}

/* One hev_run with the options set, and its output. */
static int simulate_with(const run_args *a, hev_vehicle *veh, const hev_cycle *cycle, hev_run_options *opts_p,
                         hev_summary *sum, trace_csv *trace, const hev_phase_result *ph, const char *vehicle_label) {
  if (a->trace_path && trace_csv_open(trace, a->trace_path) != 0) return CLI_INTERNAL;
  int st = hev_run(veh, cycle, opts_p, sum, a->trace_path ? trace_csv_row : NULL, trace);
  if (trace->failed) {
    trace_csv_close(trace);
    return CLI_INTERNAL;
  }
  if (a->trace_path && trace_csv_close(trace) != 0) return CLI_INTERNAL;
  if (st != HEV_OK) return cli_report(st, hev_vehicle_error(veh), NULL);

  if (a->json)
    write_run_json(stdout, sum, ph, sum->n_phases, vehicle_label, a->cycle);
  else {
    write_summary_text(stdout, sum, vehicle_label, a->cycle, opts_p && opts_p->charge_depleting);
    if (sum->n_phases > 1) write_phases_text(stdout, ph, sum->n_phases);
  }

  const summary_field *bad = summary_nonfinite(sum);
  if (bad) {
    cli_error("internal error: result %s is not a finite number", bad->name);
    return CLI_INTERNAL;
  }
  if (sum->trace_deficit_steps > 0)
    cli_warning("the vehicle could not follow the cycle in %ld of %ld steps "
                "(%.3g kWh not delivered)",
                (long)sum->trace_deficit_steps, (long)sum->n_steps, sum->deficit_energy_kWh);
  switch (sum->cs_status) {
    case HEV_CS_ALWAYS_CHARGES:
      cli_warning("no s_const balances the battery: it gains charge at every s tried down to %.4g (delta SoC "
                  "%+.5f there); the run shown has delta SoC %+.5f",
                  sum->cs_s_lo, sum->cs_delta_soc_lo, sum->delta_soc);
      break;
    case HEV_CS_ALWAYS_DISCHARGES:
      cli_warning("no s_const balances the battery: it loses charge at every s tried up to %.4g (delta SoC "
                  "%+.5f there); the run shown has delta SoC %+.5f",
                  sum->cs_s_hi, sum->cs_delta_soc_hi, sum->delta_soc);
      break;
    case HEV_CS_JUMP:
      cli_warning("no s_const balances the battery within the tolerance: delta SoC jumps from %+.5f at s = %.6g "
                  "to %+.5f at s = %.6g (the controller's discrete choices); the run shown, the closer one, has "
                  "delta SoC %+.5f",
                  sum->cs_delta_soc_lo, sum->cs_s_lo, sum->cs_delta_soc_hi, sum->cs_s_hi, sum->delta_soc);
      break;
    case HEV_CS_UNCONVERGED:
      cli_warning("the charge-sustaining search ran out of runs: delta SoC %+.5f at s = %.6g, %+.5f at s = %.6g; "
                  "the run shown has delta SoC %+.5f",
                  sum->cs_delta_soc_lo, sum->cs_s_lo, sum->cs_delta_soc_hi, sum->cs_s_hi, sum->delta_soc);
      break;
    default: break;
  }
  return CLI_OK;
}


/* The procedure and print; the handles are owned by the caller. */
static int run_procedure(const run_args *a, hev_vehicle *veh, const hev_cycle *cycle) {
  hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
  hev_procedure_result r = {0};
  r.struct_size = sizeof r;
  int32_t p;
  if (hev_procedure_from_name(a->procedure, &p) != HEV_OK)
    return cli_usage_error("run", "--procedure needs wltp, phev-wltp, ftp75, hwfet or us06, got '%s'", a->procedure);
  po.procedure = p;
  po.cycle = cycle;
  /* room for the phases of the longest charge-depleting test */
  enum { PHASE_ROOM = 64 * 8 };
  hev_phase_result *ph = phase_buffer(PHASE_ROOM);
  if (!ph) return CLI_INTERNAL;
  po.phases = ph;
  po.phase_capacity = PHASE_ROOM;
  int st = hev_procedure_run(veh, &po, &r);
  if (st != HEV_OK) {
    free(ph);
    return cli_report(st, hev_vehicle_error(veh), NULL);
  }
  const char *vehicle_label = a->vehicle_file ? a->vehicle_file : a->preset;
  const char *cycle_label = a->cycle ? a->cycle : "(the procedure's)";
  int32_t n = r.n_phases < PHASE_ROOM ? r.n_phases : PHASE_ROOM;
  if (a->json)
    write_procedure_json(stdout, &r, ph, n, vehicle_label, cycle_label);
  else
    write_procedure_text(stdout, &r, ph, n, vehicle_label, cycle_label);
  size_t nf;
  const summary_field *f = procedure_fields(&nf), *bad = fields_nonfinite(&r, f, nf);
  free(ph);
  if (bad) {
    cli_error("internal error: result %s is not a finite number", bad->name);
    return CLI_INTERNAL;
  }
  if (r.procedure != HEV_PROCEDURE_PHEV_WLTP && r.cs_status > HEV_CS_BALANCED)
    cli_warning("the balanced run did not balance the battery (delta SoC %+.5f): see cs_status", r.balanced_delta_soc);
  if (r.procedure == HEV_PROCEDURE_PHEV_WLTP && !r.cd_break_off_reached)
    cli_warning("the charge-depleting test did not reach the break-off criterion in %d cycles", (int)r.cd_cycles);
  return CLI_OK;
}

/* Simulate and print; the handles are owned by the caller. */
static int simulate(const run_args *a, hev_vehicle *veh, const hev_cycle *cycle, double soc) {
  hev_run_options opts = HEV_RUN_OPTIONS_INIT;
  hev_summary sum = {0};
  trace_csv trace = {0};
  const char *vehicle_label = a->vehicle_file ? a->vehicle_file : a->preset;
  sum.struct_size = sizeof sum;
  opts.initial_soc = soc;
  opts.charge_sustaining = a->cs;
  opts.charge_depleting = a->cd;
  if (a->ice_start) opts.ice_start = strcmp(a->ice_start, "hot") == 0 ? HEV_ICE_START_HOT : HEV_ICE_START_COLD;
  if (a->integrator && strcmp(a->integrator, "cvode") == 0) opts.integrator = HEV_INTEGRATOR_CVODE;
  if (a->substeps) {
    long n = 0;
    if (!cli_whole(a->substeps, &n)) return cli_usage_error("run", "--substeps needs a whole number, got '%s'", a->substeps);
    if (n < 1 || n > 1000) { /* the library's 0 ("one") is not a count of sub-steps */
      cli_error("--substeps: must be within [1, 1000], got %s", a->substeps);
      return CLI_INPUT;
    }
    opts.substeps = (int32_t)n;
  }
  if (a->ambient) {
    if (!cli_decimal(a->ambient, &opts.ambient_C) || !isfinite(opts.ambient_C))
      return cli_usage_error("run", "--ambient needs a temperature in degC, got '%s'", a->ambient);
    if (!(opts.ambient_C >= -40.0 && opts.ambient_C <= 60.0)) { /* the library's range, without its sentinel */
      cli_error("--ambient: must be within [-40, 60] degC, got %s", a->ambient);
      return CLI_INPUT;
    }
  }
  if (a->repeat) {
    long n = 0;
    if (!cli_whole(a->repeat, &n)) return cli_usage_error("run", "--repeat needs a whole number, got '%s'", a->repeat);
    if (n < 1 || n > 1000) {
      cli_error("--repeat: must be within [1, 1000], got %s", a->repeat);
      return CLI_INPUT;
    }
    opts.repeat = (int32_t)n;
  }
  hev_cycle_info ci = HEV_CYCLE_INFO_INIT;
  hev_cycle_get_info(cycle, &ci);
  int64_t n_ph = (int64_t)(ci.n_phases > 0 ? ci.n_phases : 1) * (opts.repeat > 0 ? opts.repeat : 1);
  hev_phase_result *ph = phase_buffer(n_ph);
  if (!ph) return CLI_INTERNAL;
  opts.phases = ph;
  opts.phase_capacity = n_ph;
  int rc = simulate_with(a, veh, cycle, &opts, &sum, &trace, ph, vehicle_label);
  free(ph);
  return rc;
}
int cmd_run(int argc, char **argv) {
  run_args a = {0};
  hev_context *ctx = NULL;
  hev_spec *spec = NULL;
  hev_vehicle *veh = NULL;
  hev_cycle *cycle = NULL;
  double soc = -1.0;
  int rc;

  a.sets = calloc((size_t)argc, sizeof *a.sets);
  if (!a.sets) {
    cli_error("out of memory");
    return CLI_INTERNAL;
  }
  rc = parse_args(argc, argv, &a);
  if (rc < 0) { /* help printed */
    free(a.sets);
    return CLI_OK;
  }
  if (rc != CLI_OK) goto done;
  if (!a.vehicle_file && !a.preset) a.preset = DEFAULT_PRESET;
  if (!a.cycle && !a.procedure) a.cycle = DEFAULT_CYCLE;
  if (a.initial_soc && (rc = parse_soc(a.initial_soc, &soc)) != CLI_OK) goto done;

  int st = hev_context_create(NULL, &ctx);
  if (st != HEV_OK) {
    rc = cli_report(st, NULL, NULL);
    goto done;
  }
  if ((rc = load_spec(ctx, &a, &spec)) != CLI_OK) goto done;
  st = hev_vehicle_create(ctx, spec, &veh);
  if (st != HEV_OK) {
    rc = cli_report(st, hev_last_error(ctx), a.vehicle_file);
    goto done;
  }
  if (a.cycle && (rc = load_cycle(ctx, a.cycle, &cycle)) != CLI_OK) goto done;
  rc = a.procedure ? run_procedure(&a, veh, cycle) : simulate(&a, veh, cycle, soc);

done:
  hev_cycle_destroy(cycle);
  hev_vehicle_destroy(veh);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
  free(a.sets);
  return rc;
}
