/* Whole runs over a cycle (lib/sim/run.h).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "sim/run.h"

#include <math.h>
#include <string.h>

#include "control/memo.h"
#include "procedure/root.h"

int32_t hev__run_phases_per_drive(const struct hev_cycle *c) { return c->n_phases > 0 ? c->n_phases : 1; }

static int check_input(struct hev_vehicle *v, const char *name, double x, double lo, int lo_open, double hi) {
  if (isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi) return HEV_OK;
  return hev__fail(&v->err, HEV_ERR_ARG, "step %d: %s must be %s %g and <= %g, got %g", (int)v->tot.steps + 1, name,
                   lo_open ? ">" : ">=", lo, hi, x);
}

int hev__run_step(struct hev_vehicle *v, double dt, double speed, double accel, double slope) {
  int st;
  if ((st = check_input(v, "dt_s", dt, 0.0, 1, HEV__STEP_MAX_DT_S)) ||
      (st = check_input(v, "speed_mps", speed, 0.0, 0, HEV__STEP_MAX_SPEED_MPS)) ||
      (st = check_input(v, "accel_mps2", accel, -HEV__STEP_MAX_ACCEL_MPS2, 0, HEV__STEP_MAX_ACCEL_MPS2)) ||
      (st = check_input(v, "slope_percent", slope, -HEV__STEP_MAX_SLOPE_PERCENT, 0, HEV__STEP_MAX_SLOPE_PERCENT)))
    return st;
  return hev__vehicle_step(v, dt, speed, accel, slope);
}

void hev__run_copy_state(const struct hev_vehicle *v, hev_state *out) {
  uint32_t size = out->struct_size;
  memcpy(out, &v->state, size < sizeof v->state ? size : sizeof v->state);
  out->struct_size = size;
}

/* The phase boundaries of one drive: named phases, or the whole cycle. */
static int32_t phase_bounds(const struct hev_cycle *c, int32_t first[], int32_t last[], const char *name[]) {
  if (c->n_phases <= 0) {
    first[0] = 0, last[0] = c->n - 1, name[0] = c->name;
    return 1;
  }
  for (int32_t p = 0; p < c->n_phases; p++)
    first[p] = c->phases[p].first, last[p] = c->phases[p].last, name[p] = c->phases[p].name;
  return c->n_phases;
}

/* At sample s of drive `drive_index` (0-based): a phase that
 * starts there marks the totals, one that ends there is written, as the
 * difference, to phases[slot0 + its index]. */
static void phase_marks(const struct hev_vehicle *v, const struct hev_cycle *c, const hev__run_io *io,
                        int32_t drive_index, int64_t slot0, int32_t s, hev__totals marks[]) {
  int32_t first[HEV__CYCLE_MAX_PHASES], last[HEV__CYCLE_MAX_PHASES];
  const char *name[HEV__CYCLE_MAX_PHASES];
  int32_t n = phase_bounds(c, first, last, name);
  for (int32_t p = 0; p < n; p++) {
    if (s == last[p]) {
      size_t at = (size_t)(slot0 + p);
      hev_phase_result *out = (hev_phase_result *)((char *)io->phases + at * io->phase_stride);
      out->struct_size = io->phase_stride;
      hev__vehicle_phase(v, &marks[p], &v->tot, out);
      out->cycle_index = drive_index;
      out->phase_index = c->n_phases > 0 ? p : 0;
      out->name = name[p];
    }
    if (s == first[p]) marks[p] = v->tot;
  }
}

int hev__run_cycle(struct hev_vehicle *v, const struct hev_cycle *c, const hev__run_io *io) {
  static const hev__run_io none = {0, 0, 0, 0, 0, 0, 0};
  if (!io) io = &none;
  int st = HEV_OK;
  int32_t steps = c->n - 1;
  hev__totals marks[HEV__CYCLE_MAX_PHASES];
  hev__vehicle_reset(v, c->time_s[0]);
  v->drives = 0;
  for (int32_t r = 0; r < v->repeats; r++) { /* back to back: the state carries over */
    int64_t slot0 = (int64_t)r * hev__run_phases_per_drive(c);
    if (io->phases) phase_marks(v, c, io, r, slot0, 0, marks);
    for (int32_t k = 0; k < steps; k++) {
      double dt, speed, accel, slope;
      size_t at = (size_t)r * (size_t)steps + (size_t)k;
      hev__cycle_step(c, k, &dt, &speed, &accel, &slope);
      v->memo_step = k; /* every drive of the cycle has the same demand at k */
      /* a step's count of feasible candidates is read in the trace, by the
       * callback, and in the state the run ends with */
      v->memo_bounded = !io->trace && !io->sink && !(r == v->repeats - 1 && k == steps - 1);
      if ((st = hev__run_step(v, dt, speed, accel, slope))) {
        v->memo_bounded = 0; /* a later hev_step's count is read */
        hev__err_prefix(&v->err, c->name);
        return st;
      }
      if (io->trace) {
        hev_state *slot = (hev_state *)((char *)io->trace + at * io->trace_stride);
        slot->struct_size = io->trace_stride;
        hev__run_copy_state(v, slot);
      }
      if (io->phases) phase_marks(v, c, io, r, slot0, k + 1, marks);
      if (io->sink && io->sink(io->user, &v->state) != 0)
        return hev__fail(&v->err, HEV_ERR_ABORTED, "%s: the trace callback stopped the run at step %ld", c->name,
                         (long)at + 1);
    }
    v->drives++;
  }
  return HEV_OK;
}

/* The memo's pool is control.cs_memo_MiB (v->memo_bytes): a
 * charge-sustaining WLTC of the presets took 4.7 MiB (series-parallel) to
 * 13.3 MiB (the power split's 25 ICE speeds, slim records); the steps
 * beyond are costed in full. The pool is taken, not
 * cleared: with an allocator that maps pages on first use only the part
 * used is resident. It stays with the vehicle, so that the next search does
 * not map it again. */
void hev__run_memo_open(struct hev_vehicle *v, const struct hev_cycle *c) {
  if (v->memo_held) return; /* a procedure's: open for its runs, not cleared */
  int32_t steps = c->n - 1;
  v->memo_on = 0;
  if (v->memo && (v->memo->cap_steps < steps || v->memo->cap != v->memo_bytes)) {
    /* a longer cycle than the memo's, or another size (a fleet's next row) */
    hev__memo_destroy(&v->alloc, v->memo);
    v->memo = NULL;
  }
  if (!v->pt.hybrid || v->memo_bytes == 0) return;
  if (!v->memo) v->memo = hev__memo_create(&v->alloc, steps, v->memo_bytes);
  if (!v->memo) return; /* no memory: every step costed in full, the same results */
  hev__memo_clear(v->memo, steps);
  v->memo_on = 1;
}

void hev__run_memo_close(struct hev_vehicle *v) {
  if (!v->memo_held) v->memo_on = 0;
}

void hev__run_memo_hold(struct hev_vehicle *v, const struct hev_cycle *c) {
  v->memo_held = 0;
  hev__run_memo_open(v, c);
  v->memo_held = v->memo_on;
}

void hev__run_memo_release(struct hev_vehicle *v) {
  v->memo_held = 0;
  hev__run_memo_close(v);
}

/* The charge balance of a run at equivalence factor s: g(s) = SoC_end - SoC_start. */
typedef struct cs_search {
  struct hev_vehicle *v;
  const struct hev_cycle *cycle;
  double best_s, best_g; /* the most balanced run so far */
  double neg_s, neg_g;   /* the run closest to balance with g < 0 (neg_g = -INFINITY: none) */
  double pos_s, pos_g;   /* with g > 0 (pos_g = INFINITY: none) */
  double min_s, min_g, max_s, max_g; /* the lowest and highest s tried */
} cs_search;

static int cs_balance(void *user, double s, double *g) {
  cs_search *c = user;
  c->v->s_const = c->v->cs_last_s = s;
  c->v->cs_runs++;
  int st = hev__run_cycle(c->v, c->cycle, NULL);
  *g = c->v->state.soc - c->v->soc0;
  if (st) return st;
  if (fabs(*g) < fabs(c->best_g)) c->best_g = *g, c->best_s = s;
  if (*g < 0.0 && *g > c->neg_g) c->neg_g = *g, c->neg_s = s;
  if (*g > 0.0 && *g < c->pos_g) c->pos_g = *g, c->pos_s = s;
  if (s < c->min_s) c->min_s = s, c->min_g = *g;
  if (s > c->max_s) c->max_s = s, c->max_g = *g;
  return 0;
}

/* The search's resolution in s, relative: two runs closer than this are
 * one s as far as the search is concerned. */
#define CS_S_RESOLUTION 1e-5

/* The first step of the search away from the vehicle's s, as a factor:
 * near enough that the two runs' secant is a good guess of the balancing
 * s, far enough that both are rarely on one stair of the staircase. */
#define CS_FIRST_STEP 1.2

/* A bracket found from the vehicle's s: a run there, then runs against the
 * sign of its charge balance (g rises with s: a dearer battery charges
 * more), each at the secant's root through the last two when it lies 1.2
 * to 4 times further on, else 2 times further (1.2 for a root just ahead),
 * down to ecms.s_min or up to ecms.s_max, until the sign changes; then
 * Illinois regula falsi in the bracket from its two runs (not run again).
 * No balancing s is reported with its reason (enum hev_cs_status), not
 * hidden (docs/model/hybrid.md). */
int hev__run_charge_sustain(struct hev_vehicle *v, const struct hev_cycle *cycle, double tol) {
  /* The candidate grid makes SoC_end(s) a staircase: keep the most balanced
   * run seen, which may be closer than the last secant step. */
  cs_search c = {v, cycle, v->s_const, INFINITY, 0.0, -INFINITY, 0.0, INFINITY, INFINITY, 0.0, -INFINITY, 0.0};
  const hev__ecms *e = &v->pt.ecms;
  double a = fmin(e->s_max, fmax(e->s_min, v->s_const)), ga, b, gb;
  int st;
  if ((st = cs_balance(&c, a, &ga))) return st;
  double lo = a, hi = a, g_lo = ga, g_hi = ga;
  if (fabs(ga) > tol) {
    b = ga > 0.0 ? fmax(e->s_min, a / CS_FIRST_STEP) : fmin(e->s_max, a * CS_FIRST_STEP);
    /* at the bound already: nothing further that way to run */
    if (b == a) gb = ga;
    else if ((st = cs_balance(&c, b, &gb))) return st;
    /* log(s_max / s_min) / log(1.2) steps at most: the key ranges allow
     * s_max / s_min up to 1e6, 76 steps */
    for (int k = 0; k < 128 && b != a && (ga < 0.0) == (gb < 0.0) && fabs(gb) > tol; k++) {
      if (b <= e->s_min || b >= e->s_max) break;
      int down = gb > 0.0; /* it still charges: lower s */
      double x = gb != ga ? b - gb * (b - a) / (gb - ga) : NAN; /* the secant's root */
      double ratio = isfinite(x) && x > 0.0 ? (down ? b / x : x / b) : 2.0;
      if (!(ratio >= CS_FIRST_STEP)) ratio = ratio > 1.0 ? CS_FIRST_STEP : 2.0; /* behind, or a flat stair */
      if (ratio > 4.0) ratio = 4.0;
      a = b, ga = gb;
      b = down ? fmax(e->s_min, a / ratio) : fmin(e->s_max, a * ratio);
      if ((st = cs_balance(&c, b, &gb))) return st;
    }
    lo = fmin(a, b), hi = fmax(a, b);
    g_lo = lo == a ? ga : gb, g_hi = lo == a ? gb : ga;
  }
  int converged = 1;
  if ((g_lo < 0.0) != (g_hi < 0.0) || fabs(g_lo) <= tol || fabs(g_hi) <= tol) {
    hev__root_result r; /* the bracket's ends are known: not run again */
    if ((st = hev__root_illinois_from(cs_balance, &c, lo, g_lo, hi, g_hi, tol, CS_S_RESOLUTION * hi, 20, &r))) return st;
    converged = r.converged;
  }
  v->s_const = c.best_s;
  v->cs_balanced = fabs(c.best_g) <= tol;
  v->cs_status = v->cs_balanced          ? HEV_CS_BALANCED
                 : !isfinite(c.neg_g)    ? HEV_CS_ALWAYS_CHARGES
                 : !isfinite(c.pos_g)    ? HEV_CS_ALWAYS_DISCHARGES
                 : converged             ? HEV_CS_JUMP
                                         : HEV_CS_UNCONVERGED;
  v->cs_s_lo = isfinite(c.neg_g) ? c.neg_s : c.min_s;
  v->cs_g_lo = isfinite(c.neg_g) ? c.neg_g : c.min_g;
  v->cs_s_hi = isfinite(c.pos_g) ? c.pos_s : c.max_s;
  v->cs_g_hi = isfinite(c.pos_g) ? c.pos_g : c.max_g;
  return HEV_OK;
}
