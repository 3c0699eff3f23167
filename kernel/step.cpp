// step.cpp - one step of docs/model.md: move (integrate.h), forces (pair_pass.h for the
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
#include "pair_pass_avx2.h"
#include "pass_counts.h"
#include "protocol.h"
#include "wall_pass.h"

namespace dem {

namespace {

// ---- Step 1: the integrator on the world's level (SSE2 lanes or scalar) ----------------
template <class R, bool kLanes>
void integrate_dispatch(World<R>& w) {
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  if (any_glued(w)) {  // one scalar path (the same bits as the lanes)
    if (w.any_unforced) {
      if (w.p.periodic_x) euler ? integrate<R, true, true, true, false, true>(w) : integrate<R, false, true, true, false, true>(w);
      else euler ? integrate<R, true, false, true, false, true>(w) : integrate<R, false, false, true, false, true>(w);
    } else if (w.p.periodic_x) {
      euler ? integrate<R, true, true, false, false, true>(w) : integrate<R, false, true, false, false, true>(w);
    } else {
      euler ? integrate<R, true, false, false, false, true>(w) : integrate<R, false, false, false, false, true>(w);
    }
    return;
  }
  if (w.any_unforced) {  // first step after discs were added or changed
    if (w.p.periodic_x) euler ? integrate<R, true, true, true, kLanes>(w) : integrate<R, false, true, true, kLanes>(w);
    else euler ? integrate<R, true, false, true, kLanes>(w) : integrate<R, false, false, true, kLanes>(w);
  } else if (w.p.periodic_x) {
    euler ? integrate<R, true, true, false, kLanes>(w) : integrate<R, false, true, false, kLanes>(w);
  } else {
    euler ? integrate<R, true, false, false, kLanes>(w) : integrate<R, false, false, false, kLanes>(w);
  }
}

// ---- Step 2: forces -------------------------------------------------------------------

// The disc-disc pass on the world's vector level (pair_pass.h).
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction>
void pair_pass(World<R>& w, PassCounts<R>* pc) {
  if constexpr (Num<R>::kFloatingPoint) {
#if DEM_PAIR_AVX2
    if (w.simd == kSimdAvx2) {
      pair_pass_avx2<kPeriodic, kLaw, kLever, kFriction>(w, pc);
      return;
    }
#endif
#if DEM_PAIR_SIMD
    if (w.simd == kSimdSse2) {
      constexpr uint32_t kPrefetchDiscs = 8192;
      if (w.n >= kPrefetchDiscs) pair_loop<v2d, R, kPeriodic, kLaw, kLever, kFriction, true>(w, pc);
      else pair_loop<v2d, R, kPeriodic, kLaw, kLever, kFriction, false>(w, pc);
      return;
    }
#endif
  }
  pair_loop<R, R, kPeriodic, kLaw, kLever, kFriction, false>(w, pc);
}

// The first contact whose rate-law dashpot is beyond its stability limit (the pass found
// one): disc pairs in (i, j) order, then walls; recorded in w.halt.
template <class R>
void find_stiff_contact(World<R>& w) {
  Halt<R>& hl = w.halt;
  hl.step = w.step;
  const R two = Num<R>::from_int(2);
  auto record = [&](bool wall, uint32_t i, uint32_t j, const Material<R>& m, R h, R inv_meff, R r_small,
                    R inv_meff_radius) {
    const R damp = m.rate_c * h;
    hl.wall = wall ? 1 : 0;
    hl.i = i;
    hl.j = j;
    hl.overlap = h;
    hl.ratio = damp * w.p.dt * inv_meff;
    hl.dt_max = two / (damp * inv_meff);
    hl.dt_max_radius = two / (m.rate_c * r_small * inv_meff_radius);
  };
  ContactGeom<R> g;
  R aj;
  if (w.p.disc.friction == DEM_FRICTION_RATE) {
    for (uint32_t k = 0; k < w.np; ++k) {
      if (!pair_contact(w, k, &g, &aj)) continue;
      const PairIJ pr = w.pairs[w.cur][k];
      const Body<R>& a = w.body[pr.i];
      const Body<R>& b = w.body[pr.j];
      const R inv_m = a.inv_mass + b.inv_mass;
      const R inv_meff = inv_m + g.a * g.a * a.inv_inertia + aj * aj * b.inv_inertia;
      if (!(w.p.disc.rate_c * g.h * w.p.dt * inv_meff > two)) continue;
      const R inv_radius = inv_m + a.r * a.r * a.inv_inertia + b.r * b.r * b.inv_inertia;
      record(false, pr.i, pr.j, w.p.disc, g.h, inv_meff, num_min(a.r, b.r), inv_radius);
      return;
    }
  }
  if (w.p.wall.friction == DEM_FRICTION_RATE) {
    for (uint32_t i = 0; i < w.n; ++i) {
      for (int k = 0; k < kWalls; ++k) {
        if (!wall_contact_geom(w, i, k, &g)) continue;
        const Body<R>& b = w.body[i];
        const R inv_meff = b.inv_mass + g.a * g.a * b.inv_inertia;
        if (!(w.p.wall.rate_c * g.h * w.p.dt * inv_meff > two)) continue;
        record(true, i, static_cast<uint32_t>(k), w.p.wall, g.h, inv_meff, b.r, b.inv_mass + b.r * b.r * b.inv_inertia);
        return;
      }
    }
  }
}

// The accumulators w.acc were zeroed by integrate(). Returns DEM_OK, DEM_ERR_UNSTABLE or
// DEM_ERR_TIMESTEP.
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction>
dem_status force_pass_t(World<R>& w) {
  for (int k = 0; k < kWalls; ++k) {
    w.walls[k].fx = R(0);
    w.walls[k].fy = R(0);
  }
  PassCounts<R> pc;
  pass_counts_zero(&pc);
  pair_pass<R, kPeriodic, kLaw, kLever, kFriction>(w, &pc);
  wall_pass<R, kPeriodic, kLaw, kLever>(w, &pc);
  w.n_contacts = pc.contacts;
  w.n_wall_contacts = pc.wall_contacts;
  w.n_sliding = pc.sliding;
  if (pc.deep) raise_warning(w, DEM_WARN_DEEP_OVERLAP);
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  const bool lanes = w.simd >= kSimdSse2;
  bool ok;
  if (any_glued(w)) {
    ok = euler ? finish_pass<R, true, false, false, true>(w) : finish_pass<R, false, false, false, true>(w);
  } else if (w.phase == DEM_PHASE_REST) {
    if (lanes) ok = euler ? finish_pass<R, true, true, true>(w) : finish_pass<R, false, true, true>(w);
    else ok = euler ? finish_pass<R, true, true, false>(w) : finish_pass<R, false, true, false>(w);
  } else {
    if (lanes) ok = euler ? finish_pass<R, true, false, true>(w) : finish_pass<R, false, false, true>(w);
    else ok = euler ? finish_pass<R, true, false, false>(w) : finish_pass<R, false, false, false>(w);
  }
  // Ledger: friction of this step, and the work of the wall forces F_w (on the discs,
  // the opposite of the stored reaction, glued discs' forces included): the normal part
  // over the wall's actual move this step (a compaction stops exactly on its target),
  // the tangential part over the belt's travel u_t dt; and the kinetic energy a belt
  // gave the discs it released.
  Ledger<R>& L = w.ledger;
  R ww = pc.released_ke;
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
  drive_forces(w);
  // The wall forces reach no disc check (a fixed-point overflow in their sums would
  // otherwise show only as NaN in the ledger and the readers).
  if (!(ok && is_finite(ww))) return DEM_ERR_UNSTABLE;
  if (pc.stiff) {
    find_stiff_contact(w);
    return DEM_ERR_TIMESTEP;
  }
  return DEM_OK;
}

template <class R, bool kPeriodic, int kLaw, int kLever>
dem_status force_pass_f(World<R>& w) {
  if (w.p.disc.friction == DEM_FRICTION_COULOMB) return force_pass_t<R, kPeriodic, kLaw, kLever, kCoulomb>(w);
  return force_pass_t<R, kPeriodic, kLaw, kLever, kAnyLaw>(w);
}

template <class R>
dem_status force_pass(World<R>& w) {
  const bool per = w.p.periodic_x != 0;
  const bool hertz = w.p.normal_law == DEM_NORMAL_HERTZ;
  const bool contact = w.p.lever == DEM_LEVER_CONTACT;
  if (per) {
    if (hertz) return contact ? force_pass_f<R, true, 1, 1>(w) : force_pass_f<R, true, 1, 0>(w);
    return contact ? force_pass_f<R, true, 0, 1>(w) : force_pass_f<R, true, 0, 0>(w);
  }
  if (hertz) return contact ? force_pass_f<R, false, 1, 1>(w) : force_pass_f<R, false, 1, 0>(w);
  return contact ? force_pass_f<R, false, 0, 1>(w) : force_pass_f<R, false, 0, 0>(w);
}

}  // namespace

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
  drive_kick(w);  // the top wall as a body: its velocity first, as the discs'
  if (w.simd >= kSimdSse2) integrate_dispatch<R, true>(w);
  else integrate_dispatch<R, false>(w);
  w.any_unforced = 0;
  w.travel = w.travel + w.next_move;
  move_walls(w);
  ++w.step;
  ++w.epoch;
  const dem_status fs = force_pass(w);
  if (fs != DEM_OK) {
    w.halted = fs;
    if (fs != DEM_ERR_TIMESTEP) w.halt.step = w.step;
    return w.halted;
  }
  protocol_update(w);
  return DEM_OK;
}

template dem_status world_step<double>(World<double>&);
template dem_status world_step<Fixed>(World<Fixed>&);

}  // namespace dem
