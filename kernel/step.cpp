// step.cpp - one step of MODEL.md: move (integrate.h), forces (pair_pass.h for the
// disc-disc contacts, wall_pass.h for the walls; the law itself is contact_law.h), then
// the protocol's phase transitions; and when the near-pair list is rebuilt.
//
// Canonical order of accumulation (so results do not depend on cell size or skin):
// every disc's force starts at zero, receives its disc-disc contacts in (i, j) order
// of the sorted near-pair list, then its wall contacts (left, right, bottom, top),
// then the viscous terms.
#include "step.h"

#include "integrate.h"
#include "measure.h"
#include "neighbor.h"
#include "pair_pass.h"
#include "pass_counts.h"
#include "wall_pass.h"

namespace dem {

namespace {

// ---- Step 2: forces -------------------------------------------------------------------

template <class R>
void raise_warning(World<R>& w, uint32_t bit) {
  if (w.warnings & bit) return;
  if (!w.warnings) w.first_warning_step = w.step;
  w.warning_step[bit == DEM_WARN_DEEP_OVERLAP ? 0 : 1] = w.step;
  w.warnings |= bit;
}

// The accumulators w.acc were zeroed by integrate().
template <class R, bool kPeriodic, int kLaw, int kLever>
bool force_pass_t(World<R>& w) {
  for (int k = 0; k < kWalls; ++k) {
    w.walls[k].fx = R(0);
    w.walls[k].fy = R(0);
  }
  PassCounts<R> pc;
  pair_pass<R, kPeriodic, kLaw, kLever>(w, &pc);
  wall_pass<R, kPeriodic, kLaw, kLever>(w, &pc);
  w.n_contacts = pc.contacts;
  w.n_wall_contacts = pc.wall_contacts;
  w.n_sliding = pc.sliding;
  if (pc.deep) raise_warning(w, DEM_WARN_DEEP_OVERLAP);
  // Ledger: friction of this step, and the work of the wall forces F_w (on the discs,
  // the opposite of the stored reaction): the normal part over the wall's actual move
  // this step (a compaction stops exactly on its target), the tangential part over the
  // belt's travel u_t dt.
  Ledger<R>& L = w.ledger;
  R ww = R(0);
  for (int k = 0; k < kWalls; ++k) {
    const Wall<R>& wall = w.walls[k];
    if (!wall.present) continue;
    const bool vertical = k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT;
    const R fn = vertical ? wall.fx : wall.fy, ft = vertical ? wall.fy : wall.fx;
    const R ut = vertical ? wall.uy : wall.ux;
    ww = ww - (fn * wall.moved + ft * (ut * w.p.dt));
  }
  L.step_w_walls = ww;
  L.step_d_dd = pc.plastic_dd;
  L.step_d_dw = pc.plastic_dw;
  L.w_walls = L.w_walls + L.step_w_walls;
  L.d_dd = L.d_dd + L.step_d_dd;
  L.d_dw = L.d_dw + L.step_d_dw;
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  bool ok;
  if (w.phase == DEM_PHASE_REST) ok = euler ? finish_pass<R, true, true>(w) : finish_pass<R, false, true>(w);
  else ok = euler ? finish_pass<R, true, false>(w) : finish_pass<R, false, false>(w);
  // The wall forces reach no disc check (a fixed-point overflow in their sums would
  // otherwise show only as NaN in the ledger and the readers).
  return ok && is_finite(ww);
}

template <class R>
bool force_pass(World<R>& w) {
  const bool per = w.p.periodic_x != 0;
  const bool hertz = w.p.normal_law == DEM_NORMAL_HERTZ;
  const bool contact = w.p.lever == DEM_LEVER_CONTACT;
  if (per) {
    if (hertz) return contact ? force_pass_t<R, true, 1, 1>(w) : force_pass_t<R, true, 1, 0>(w);
    return contact ? force_pass_t<R, true, 0, 1>(w) : force_pass_t<R, true, 0, 0>(w);
  }
  if (hertz) return contact ? force_pass_t<R, false, 1, 1>(w) : force_pass_t<R, false, 1, 0>(w);
  return contact ? force_pass_t<R, false, 0, 1>(w) : force_pass_t<R, false, 0, 0>(w);
}

// Phase transitions, checked after the forces of a step.
template <class R>
void protocol_update(World<R>& w) {
  if (w.phase == DEM_PHASE_COMPACT) {
    for (int k = 0; k < kWalls; ++k) {
      const Wall<R>& wall = w.walls[k];
      if (wall.present && wall.has_target && !(wall.pos == wall.target)) return;
    }
    protocol_enter(w, DEM_PHASE_REST);
  } else if (w.phase == DEM_PHASE_REST) {
    const R rs = w.proto.rest_speed;
    if (w.max_speed2 < rs * rs) {
      protocol_enter(w, DEM_PHASE_SHEAR);
    } else if (Num<R>::from_int(static_cast<int64_t>(w.step - w.phase_start)) * w.p.dt >= w.proto.rest_max_time) {
      raise_warning(w, DEM_WARN_REST_TIMEOUT);
      protocol_enter(w, DEM_PHASE_SHEAR);
    }
  }
}

}  // namespace

template <class R>
void protocol_enter(World<R>& w, int phase) {
  w.phase = phase;
  w.phase_start = w.step;
  Wall<R>* wl = w.walls;
  if (phase == DEM_PHASE_REST || phase == DEM_PHASE_SHEAR) {
    for (int k = 0; k < kWalls; ++k) {
      wl[k].ux = R(0);
      wl[k].uy = R(0);
      wl[k].has_target = 0;
    }
  }
  if (phase == DEM_PHASE_SHEAR) {
    wl[DEM_WALL_BOTTOM].ux = w.proto.shear_speed;
    wl[DEM_WALL_TOP].ux = -w.proto.shear_speed;
  }
}

// Whether a wall moved a quarter of the skin since the last rebuild (the near-wall list
// assumes it did not).
template <class R>
bool walls_moved(const World<R>& w) {
  const R lim = w.skin_used * Num<R>::from_ratio(1, 4);
  for (int k = 0; k < kWalls; ++k) {
    const R d = w.walls[k].pos - w.wall_at_build[k];
    // The coming move too: the test is made before it.
    const R u = (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT) ? w.walls[k].ux : w.walls[k].uy;
    if (!(Num<R>::abs(d) + Num<R>::abs(u * w.p.dt) < lim)) return true;
  }
  return false;
}

template <class R>
dem_status world_step(World<R>& w) {
  if (w.halted != DEM_OK) return w.halted;
  // The list holds every pair closer than r_i + r_j + skin at the rebuild; it stays
  // complete while no disc has moved half the skin (travel bounds every disc's
  // displacement: the sum of each step's largest move).
  if (!w.list_valid || !(w.travel + w.next_move < w.rebuild_limit) || walls_moved(w)) {
    const dem_status s = rebuild_pairs(w);
    if (s != DEM_OK) return s;
    ++w.n_rebuilds;  // counted here: a reader's rebuild of a stale list is not a step's
  }
  if (!w.ledger.started) ledger_start(w);  // after the rebuild: every contact is listed
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  if (w.any_unforced) {  // first step after discs were added or changed
    if (w.p.periodic_x) euler ? integrate<R, true, true, true>(w) : integrate<R, false, true, true>(w);
    else euler ? integrate<R, true, false, true>(w) : integrate<R, false, false, true>(w);
    w.any_unforced = 0;
  } else if (w.p.periodic_x) {
    euler ? integrate<R, true, true, false>(w) : integrate<R, false, true, false>(w);
  } else {
    euler ? integrate<R, true, false, false>(w) : integrate<R, false, false, false>(w);
  }
  w.travel = w.travel + w.next_move;
  move_walls(w);
  ++w.step;
  ++w.epoch;
  if (!force_pass(w)) {
    w.halted = DEM_ERR_UNSTABLE;
    return w.halted;
  }
  protocol_update(w);
  return DEM_OK;
}

template dem_status world_step<double>(World<double>&);
template void protocol_enter<double>(World<double>&, int);
template dem_status world_step<Fixed>(World<Fixed>&);
template void protocol_enter<Fixed>(World<Fixed>&, int);

}  // namespace dem
