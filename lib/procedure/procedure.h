/* The test procedures behind hev_procedure_run (docs/procedures.md).
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_PROCEDURE_PROCEDURE_H
#define HEV_PROCEDURE_PROCEDURE_H

#include "hevsim/hevsim.h"

/* "wltp", ...; NULL for an unknown value. */
const char *hev__procedure_name(int32_t procedure);
/* The enum hev_procedure of a name, or -1. */
int32_t hev__procedure_find(const char *name);
/* The built-in cycle a procedure drives by default. */
const char *hev__procedure_cycle(int32_t procedure);

/* Run the procedure o->procedure over cycle (checked by the caller: the
 * options valid, FTP-75's cycle with three phases, a battery for
 * phev-wltp); res zeroed by the caller. */
int hev__procedure_run(hev_vehicle *v, const hev_cycle *cycle, const hev_procedure_options *o,
                       hev_procedure_result *res);

#endif /* HEV_PROCEDURE_PROCEDURE_H */
