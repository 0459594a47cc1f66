/* The test procedures behind hev_procedure_run (docs/procedures.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_PROCEDURE_PROCEDURE_H
#define HEV_PROCEDURE_PROCEDURE_H

#include "hevsim/hevsim.h"

/* "wltp", ...; NULL for an unknown value. */
const char *hev__procedure_name(int32_t procedure);
/* The enum hev_procedure of a name, or -1. */
int32_t hev__procedure_find(const char *name);
struct hev_cycle;
/* The built-in cycle a procedure drives by default (a hybrid's FTP: the
 * UDDS, driven twice). */
const char *hev__procedure_cycle(int32_t procedure, int hybrid);
/* Drives of cycle c per test: 2 for the FTP on a two-phase cycle (the UDDS:
 * the 4-bag FTP), else 1. */
int32_t hev__procedure_drives(int32_t procedure, const struct hev_cycle *c);

/* Run the procedure o->procedure over cycle (checked by the caller: the
 * options valid, the FTP's cycle with three phases or two, a battery for
 * phev-wltp); res zeroed by the caller. */
int hev__procedure_run(hev_vehicle *v, const hev_cycle *cycle, const hev_procedure_options *o,
                       hev_procedure_result *res);

#endif /* HEV_PROCEDURE_PROCEDURE_H */
