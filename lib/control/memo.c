/* SPDX-License-Identifier: BSD-3-Clause */
#include "control/memo.h"

#include <string.h>

/* Room for n bytes of the pool at a multiple of 64 bytes from its start
 * (cache lines if the allocator aligns it so; the replay reads unaligned
 * either way); NULL when it is full. */
static void *take(hev__memo *m, size_t n) {
  size_t at = (m->used + 63) & ~(size_t)63;
  if (at > m->cap || n > m->cap - at) return NULL;
  m->used = at + n;
  return m->pool + at;
}

hev__memo *hev__memo_create(const hev__alloc *a, int32_t n_steps, size_t budget_bytes) {
  if (n_steps <= 0) return NULL;
  hev__memo *m = hev__calloc(a, 1, sizeof *m);
  if (!m) return NULL;
  m->cap_steps = m->n_steps = n_steps;
  m->steps = hev__calloc(a, (size_t)n_steps, sizeof *m->steps);
  /* not cleared: only what is recorded is read, and pages never reached
   * cost nothing with an allocator that maps them on first use */
  m->pool = hev__malloc(a, budget_bytes);
  m->cap = budget_bytes;
  if (!m->steps || !m->pool) {
    hev__memo_destroy(a, m);
    return NULL;
  }
  return m;
}

void hev__memo_destroy(const hev__alloc *a, hev__memo *m) {
  if (!m) return;
  hev__free(a, m->pool);
  hev__free(a, m->steps);
  hev__free(a, m);
}

void hev__memo_clear(hev__memo *m, int32_t n_steps) {
  m->n_steps = n_steps < m->cap_steps ? n_steps : m->cap_steps;
  memset(m->steps, 0, (size_t)m->n_steps * sizeof *m->steps);
  m->used = 0;
}

int hev__memo_seen(const hev__memo *m, int32_t k, const hev__demand *d) {
  if (!m || k < 0 || k >= m->n_steps || m->steps[k].n_cols <= 0 || !m->steps[k].cols) return 0;
  double key[3] = {d->speed_mps, d->force_N, d->power_W};
  return memcmp(m->steps[k].key, key, sizeof key) == 0;
}

hev__memo_step *hev__memo_step_at(hev__memo *m, int32_t k, const hev__demand *d, double dcdc_hv_W, int32_t n_cols) {
  if (!m || k < 0 || k >= m->n_steps || n_cols <= 0) return NULL;
  hev__memo_step *s = &m->steps[k];
  double key[4] = {d->speed_mps, d->force_N, d->power_W, dcdc_hv_W};
  if (s->n_cols == 0) { /* first visit */
    s->cols = take(m, (size_t)n_cols * sizeof *s->cols);
    if (!s->cols) return NULL;
    memset(s->cols, 0, (size_t)n_cols * sizeof *s->cols);
    memcpy(s->key, key, sizeof key);
    s->n_cols = n_cols;
    return s;
  }
  /* bit for bit: the same demand gives the same columns */
  if (!s->cols || s->n_cols != n_cols || memcmp(s->key, key, sizeof key) != 0) return NULL;
  return s;
}

void hev__memo_keep(hev__memo *m, hev__memo_step *s, int32_t col, int32_t n_levels, int dead, int slim,
                    const hev__cand_soa *ws) {
  if (!s || col < 0 || col >= s->n_cols || n_levels <= 0 || s->cols[col].n_levels) return;
  if (dead) {
    s->cols[col].dead = 1;
    s->cols[col].n_levels = n_levels;
    m->recorded++;
    return;
  }
  /* whole blocks of four (the lanes past the column's end are copied from
   * the search's arrays, which hold whole blocks, and never read) */
  size_t nb = ((size_t)n_levels + 3) / 4;
  /* a grid column's slim record: its fuel and ICE power are its row's */
  hev__cand_slim *sb = slim ? take(m, nb * sizeof *sb) : NULL;
  hev__cand_block *b = slim ? NULL : take(m, nb * sizeof *b);
  if (!sb && !b) return;
  for (size_t k = 0; k < nb; k++)
    for (size_t q = 0; q < 4; q++) {
      size_t l = 4 * k + q;
      (sb ? sb[k].battery_power_W : b[k].battery_power_W)[q] = ws->battery_power_W[l];
      (sb ? sb[k].mech : b[k].mech)[q] = (ws->mech[l] & 3) | ws->gear[l] << 2;
      if (b) {
        b[k].fuel_map_g_per_s[q] = ws->fuel_map_g_per_s[l];
        b[k].ice_power_W[q] = ws->ice_power_W[l];
      }
    }
  s->cols[col].slim = sb;
  s->cols[col].blocks = b;
  s->cols[col].n_levels = n_levels;
  m->recorded++;
}

const hev__op_record *hev__memo_chosen(const hev__memo_step *s, int32_t col, int32_t level) {
  if (!s) return NULL;
  for (int k = 0; k < HEV__MEMO_CHOSEN; k++)
    if (s->chosen[k] && s->chosen_col[k] == col && s->chosen_level[k] == level) return s->chosen[k];
  return NULL;
}

hev__op_record *hev__memo_choose(hev__memo *m, hev__memo_step *s, int32_t col, int32_t level) {
  if (!s || col < 0 || col >= s->n_cols) return NULL;
  for (int k = 0; k < HEV__MEMO_CHOSEN; k++) /* kept already (a search that laid the step out in full): that place */
    if (s->chosen[k] && s->chosen_col[k] == col && s->chosen_level[k] == level) {
      s->latest = k;
      return s->chosen[k];
    }
  /* the place after the latest (the older record, or a free one), else the
   * latest's when the pool has no room */
  int k = s->chosen[s->latest] ? (s->latest + 1) % HEV__MEMO_CHOSEN : s->latest;
  if (!s->chosen[k] && !(s->chosen[k] = take(m, sizeof *s->chosen[k]))) {
    k = s->latest; /* the pool is full: the latest's place, if it has one */
    if (!s->chosen[k]) return NULL;
  }
  s->chosen_col[k] = col;
  s->chosen_level[k] = level;
  s->latest = k;
  return s->chosen[k];
}
