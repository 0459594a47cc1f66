/* hevsim command-line tool: declarations shared by its source files.
 * The tool uses only the public header of the library.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEVSIM_CLI_H
#define HEVSIM_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "hevsim/hevsim.h"

#if defined(__GNUC__) || defined(__clang__)
#  define CLI_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#  define CLI_PRINTF(f, a)
#endif

/* Exit codes (docs/cli.md). */
enum cli_exit {
  CLI_OK = 0,
  CLI_INTERNAL = 1,   /* internal error, or an output file could not be written */
  CLI_USAGE = 2,      /* bad command line */
  CLI_INPUT = 3,      /* a vehicle, --set value or cycle was rejected */
  CLI_SIMULATION = 4  /* the simulation failed */
};

/* Commands (cmd_*.c). argv[0] is the command name. */
int cmd_run(int argc, char **argv);
int cmd_presets(int argc, char **argv);
int cmd_cycles(int argc, char **argv);
int cmd_params(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
int cmd_fleet(int argc, char **argv);

/* MPI ranks of hevsim fleet (cmd_fleet_mpi.c). Without a launcher (or in
 * a build without MPI) there is one rank and the calls do nothing. */
typedef struct fleet_mpi {
  int active;     /* MPI_Init was called */
  int rank, size;
  int local_size; /* ranks on this machine */
} fleet_mpi;
/* 0, or -1 after reporting (MPI_Init failed, or mpirun without MPI). */
int fleet_mpi_start(int *argc, char ***argv, fleet_mpi *m);
/* The largest rc of all ranks; rank 0's value; the sum over the ranks. */
int fleet_mpi_worst(const fleet_mpi *m, int rc);
int fleet_mpi_from_root(const fleet_mpi *m, int value);
long long fleet_mpi_sum(const fleet_mpi *m, long long value);
void fleet_mpi_finish(fleet_mpi *m);

/* Diagnostics on stderr, "hevsim: ..." (diag.c). */
void cli_error(const char *fmt, ...) CLI_PRINTF(1, 2);
void cli_warning(const char *fmt, ...) CLI_PRINTF(1, 2);
/* Report a usage error of command cmd (NULL: none) and return CLI_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) CLI_PRINTF(2, 3);
/* Exit code for a library status. */
int cli_exit_for_status(int status);
/* Report a library failure: detail (falls back to the status text), with
 * "file: " in front when file is given and the detail does not name it.
 * Returns cli_exit_for_status(status). */
int cli_report(int status, const char *detail, const char *file);

/* Option parsing helpers (args.c). Both match argv[*i] against the long
 * option name; cli_opt_value accepts "--name value" and "--name=value",
 * advancing *i past a separate value. They return 1 on a match, 0 if argv[*i]
 * is another argument, -1 after reporting a missing value. */
int cli_opt_flag(const char *arg, const char *name);
int cli_opt_value(int argc, char **argv, int *i, const char *cmd, const char *name,
                  const char **value);
/* 1 if arg asks for help (-h, --help). */
int cli_is_help(const char *arg);
/* Option values: 1 if text is a decimal number (cli_decimal) or a whole
 * number (cli_whole), with its value in *out; 0 if not. */
int cli_decimal(const char *text, double *out);
int cli_whole(const char *text, long *out);
/* 1 if the paths name one file (the same text, or the same file by
 * another spelling), so that an output never replaces an input. */
int cli_same_file(const char *a, const char *b);
/* 1 if name is a built-in cycle's (the commands take it before a file). */
int cli_is_builtin_cycle(const char *name);

/* Help texts (help.c). cli_help returns 0, or -1 for an unknown command. */
void cli_print_usage(FILE *out);
int cli_help(const char *cmd, FILE *out);

/* Text output helpers (format.c). */
/* Shortest "%.Ng" text that reads back as x (N = 15..17). */
void fmt_double(char *buf, size_t size, double x);
/* Display width of UTF-8 text (code points). */
size_t fmt_width(const char *s);
/* Print s left-aligned in a field of width columns. */
void fmt_pad(FILE *out, const char *s, size_t width);

/* JSON output (output_json.c). */
void json_string(FILE *out, const char *s);
/* A number, or null when x is not finite. */
void json_number(FILE *out, double x);

/* hev_summary fields (summary.c). */
typedef struct summary_field {
  const char *name;  /* C field name */
  const char *unit;  /* "" for counts and ratios */
  size_t offset;
  int is_int;        /* int32_t, else double */
} summary_field;
const summary_field *summary_fields(size_t *count);
double summary_value(const hev_summary *s, const summary_field *f);
/* First non-finite field, or NULL when all are finite. */
const summary_field *summary_nonfinite(const hev_summary *s);
/* The same for hev_phase_result and hev_procedure_result (not their
 * struct_size, procedure and name members). */
const summary_field *phase_fields(size_t *count);
const summary_field *procedure_fields(size_t *count);
double field_value(const void *base, const summary_field *f);
const summary_field *fields_nonfinite(const void *base, const summary_field *f, size_t n);

/* Run results (output_json.c, output_text.c). */
/* charge_depleting: the run was asked for with --cd (its split is printed) */
void write_summary_text(FILE *out, const hev_summary *s, const char *vehicle, const char *cycle,
                        int charge_depleting);
/* With the run's phases (n of them; n = 0 prints none). */
void write_run_json(FILE *out, const hev_summary *s, const hev_phase_result *ph, int32_t n, const char *vehicle,
                    const char *cycle);
void write_phases_text(FILE *out, const hev_phase_result *ph, int32_t n);
/* ,"phases": [...] of n phase results (output_json.c). */
void json_phases(FILE *out, const hev_phase_result *ph, int32_t n);
/* Procedure results (output_json.c, output_text.c). */
void write_procedure_json(FILE *out, const hev_procedure_result *r, const hev_phase_result *ph, int32_t n,
                          const char *vehicle, const char *cycle);
void write_procedure_text(FILE *out, const hev_procedure_result *r, const hev_phase_result *ph, int32_t n,
                          const char *vehicle, const char *cycle);

/* Trace CSV (output_trace.c). */
typedef struct trace_csv {
  FILE *file;
  const char *path;
  int failed; /* errno of the first write failure, or -1; 0 when fine */
} trace_csv;
/* Create the file and write the header. Returns 0, or -1 after reporting. */
int trace_csv_open(trace_csv *t, const char *path);
/* hev_trace_fn: write one row; non-zero (stop the run) on a write error. */
int trace_csv_row(void *user, const hev_state *state);
/* Flush and close. Returns 0, or -1 after reporting a write error. */
int trace_csv_close(trace_csv *t);

#endif /* HEVSIM_CLI_H */
