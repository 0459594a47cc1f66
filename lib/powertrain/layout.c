/* SPDX-License-Identifier: BSD-3-Clause */
#include "powertrain/layout.h"

#include <string.h>


int32_t hev__em_shaft(int32_t pos) {
  static const int32_t shaft[HEV_EM_COUNT] = {HEV__SHAFT_ICE,       HEV__SHAFT_ICE,         HEV__SHAFT_GEARBOX_IN,
                                              HEV__SHAFT_SUN,       HEV__SHAFT_FD_FRONT,    HEV__SHAFT_FD_REAR,
                                              HEV__SHAFT_WHEEL_FRONT, HEV__SHAFT_WHEEL_REAR};
  return pos >= 0 && pos < HEV_EM_COUNT ? shaft[pos] : -1;
}

/* Machines on the ICE shaft (they turn whenever the ICE does) and machines
 * downstream of the point where the ICE can be decoupled from the wheels. */
static int on_ice_shaft(int32_t pos) { return pos == HEV_EM_P0 || pos == HEV_EM_P1; }
static int downstream(int32_t pos) {
  return pos == HEV_EM_P2 || pos == HEV_EM_P3F || pos == HEV_EM_P3R || pos == HEV_EM_P4F || pos == HEV_EM_P4R;
}

static int any(const int32_t *has, int (*pred)(int32_t)) {
  for (int32_t p = 0; p < HEV_EM_COUNT; p++)
    if (has[p] && pred(p)) return 1;
  return 0;
}

static int is_output_side(int32_t pos) { return downstream(pos) && pos != HEV_EM_P2; }


int hev__layout_init(hev__layout *l, int32_t arch, const int32_t has[HEV_EM_COUNT], int32_t disconnect,
                     hev__err *err) {
  memset(l, 0, sizeof *l);
  l->architecture = arch;
  l->disconnect = disconnect != 0;
  int32_t n = 0;
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) {
    l->has_em[p] = has[p] != 0;
    n += l->has_em[p];
  }
  if (arch != HEV__ARCH_POWER_SPLIT && has[HEV_EM_P2_PLA])
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "%s.rated_power_kW: a machine on the planetary side needs architecture power_split", hev__em_key_prefix[HEV_EM_P2_PLA]);
  switch (arch) {
    case HEV__ARCH_CONVENTIONAL:
      for (int32_t p = 0; p < HEV_EM_COUNT; p++) /* the spec names the key and value first (hev__spec_layout) */
        if (has[p])
          return hev__fail(err, HEV_ERR_INCONSISTENT,
                           "%s.rated_power_kW: a conventional vehicle has no electric machine (choose a hybrid "
                           "architecture)", hev__em_key_prefix[p]);
      l->modes[l->n_modes++] = HEV__PM_PARALLEL;
      break;
    case HEV__ARCH_PARALLEL:
      if (n == 0)
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "architecture: a parallel hybrid needs at least one machine (em.<position>.rated_power_kW > 0)");
      l->modes[l->n_modes++] = HEV__PM_PARALLEL;
      /* electric drive needs a machine that can turn the wheels with the ICE
       * stopped: P3/P4, or P2 behind a disconnect clutch */
      if (any(l->has_em, is_output_side) || (l->disconnect && has[HEV_EM_P2]))
        l->modes[l->n_modes++] = HEV__PM_ELECTRIC;
      break;
    case HEV__ARCH_SERIES:
    case HEV__ARCH_SERIES_PARALLEL:
      if (!any(l->has_em, on_ice_shaft))
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "architecture: a series drive needs a generator on the ICE shaft (em.p0 or em.p1)");
      if (!any(l->has_em, downstream))
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "architecture: a series drive needs a traction machine (em.p2, em.p3f, em.p3r, em.p4f or em.p4r)");
      if (arch == HEV__ARCH_SERIES_PARALLEL && !l->disconnect)
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "clutch.disconnect: a series-parallel drive switches to series with a clutch between the ICE "
                         "and the driveline");
      if (arch == HEV__ARCH_SERIES_PARALLEL) l->modes[l->n_modes++] = HEV__PM_PARALLEL;
      l->modes[l->n_modes++] = HEV__PM_ELECTRIC;
      l->modes[l->n_modes++] = HEV__PM_SERIES;
      break;
    case HEV__ARCH_POWER_SPLIT:
      if (!has[HEV_EM_P2_PLA])
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "architecture: a power split needs the machine on the planetary side (em.p2_pla)");
      if (!any(l->has_em, is_output_side))
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "architecture: a power split needs a traction machine on the output (em.p3f, em.p3r, em.p4f or em.p4r)");
      if (has[HEV_EM_P2])
        return hev__fail(err, HEV_ERR_INCONSISTENT,
                         "%s.rated_power_kW: a power split has no gearbox input for a P2 machine", hev__em_key_prefix[HEV_EM_P2]);
      l->modes[l->n_modes++] = HEV__PM_ELECTRIC;
      l->modes[l->n_modes++] = HEV__PM_SPLIT;
      break;
    default: return hev__fail(err, HEV_ERR_RANGE, "architecture: unknown value %d", (int)arch);
  }
  return HEV_OK;
}

int hev__layout_has_mode(const hev__layout *l, int32_t mode) {
  for (int32_t i = 0; i < l->n_modes; i++)
    if (l->modes[i] == mode) return 1;
  return 0;
}

void hev__layout_availability(const hev__layout *l, int32_t mode, hev__availability *a) {
  memset(a, 0, sizeof *a);
  if (!hev__layout_has_mode(l, mode)) return;
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) {
    if (!l->has_em[p]) continue;
    switch (mode) {
      case HEV__PM_PARALLEL:
        /* Clutch closed, a gear engaged: every machine turns with the
         * driveline. Machines on the ICE side of the gearbox (P0, P1, P2)
         * can also take ICE power for charging (eq. 3); P3 and P4 charge
         * through the road, which is eq. 2 with their power negative. */
        a->j_prop[p] = 1;
        a->j_ch[p] = on_ice_shaft(p) || p == HEV_EM_P2;
        a->turns[p] = 1;
        break;
      case HEV__PM_ELECTRIC:
        /* ICE off, decoupled (P2 behind the open disconnect clutch). The
         * planetary machine turns freely (no reaction torque without ICE
         * torque) and only has its speed limit to respect. */
        a->j_prop[p] = downstream(p) && (p != HEV_EM_P2 || l->disconnect);
        a->turns[p] = a->j_prop[p] || p == HEV_EM_P2_PLA;
        break;
      case HEV__PM_SERIES:
        /* ICE decoupled from the wheels: generators on its shaft charge,
         * machines downstream of the open clutch drive. */
        a->j_prop[p] = downstream(p);
        a->j_ch[p] = on_ice_shaft(p);
        a->turns[p] = 1;
        break;
      case HEV__PM_SPLIT:
        /* Eq. 5 fixes the planetary machine's torque by the ICE's: it is the
         * charging path; output-side machines drive. */
        a->j_prop[p] = is_output_side(p);
        a->j_ch[p] = p == HEV_EM_P2_PLA || on_ice_shaft(p);
        a->turns[p] = 1;
        break;
      default: break;
    }
  }
  a->ice_runs = mode != HEV__PM_ELECTRIC;
  a->ice_to_wheels = mode == HEV__PM_PARALLEL || mode == HEV__PM_SPLIT;
}
