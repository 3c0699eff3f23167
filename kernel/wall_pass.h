// wall_pass.h - the disc-wall contacts of a force pass: the four walls as half-planes
// with a belt speed, the contact law of contact_law.h with the wall material, a history
// per disc and wall. Private to the force pass.
#ifndef DEM_WALL_PASS_H
#define DEM_WALL_PASS_H

#include "contact_law.h"
#include "pass_counts.h"
#include "protocol.h"
#include "world.h"

namespace dem {

namespace {

// The per-disc arrays the wall pass touches, their addresses taken once per pass (an Arr
// is an offset from the world; the pass's byte stores could alias it and force a reload
// per contact).
template <class R>
struct WallArrays {
  const Body<R>* body;
  Vec3<R>* acc;
  R (*fs)[kWalls];
  R (*diss)[kWalls];
  uint8_t* mask;
  explicit WallArrays(World<R>& w) : body(w.body), acc(w.acc), fs(w.wall_fs), diss(w.wall_diss), mask(w.wall_mask) {}
};

// One disc-wall contact. The wall's inward normal is -n; n points from the disc to the
// wall; t = (-ny, nx). (ux, uy) is the wall surface velocity (its belt speed enters the
// slip; its normal speed is along n and drops out of the tangential projection).
template <class R, int kLaw, int kLever, int kFriction, int kWall>
__attribute__((always_inline)) inline void wall_contact(World<R>& w, const WallArrays<R>& a, const LawConst<R>& c, uint32_t i,
                                                        R h, uint8_t* mask, PassCounts<R>* pc) {
  constexpr int nxi = kWall == DEM_WALL_LEFT ? -1 : kWall == DEM_WALL_RIGHT ? 1 : 0;
  constexpr int nyi = kWall == DEM_WALL_BOTTOM ? -1 : kWall == DEM_WALL_TOP ? 1 : 0;
  const Body<R>& b = a.body[i];
  Wall<R>& wall = w.walls[kWall];
  pc->deep |= h > b.r;
  // (v - u).t with t = (-nyi, nxi), written out per wall so no term is multiplied by 0.
  R vt_lin;
  if constexpr (kWall == DEM_WALL_LEFT) vt_lin = wall.uy - b.vy;         // t = (0, -1)
  else if constexpr (kWall == DEM_WALL_RIGHT) vt_lin = b.vy - wall.uy;   // t = (0, 1)
  else if constexpr (kWall == DEM_WALL_BOTTOM) vt_lin = b.vx - wall.ux;  // t = (1, 0)
  else vt_lin = wall.ux - b.vx;                                          // t = (-1, 0)
  bool was_sliding = false;
  R inv_m = R(0), inv_i = R(0);
  if constexpr (kFriction != kCoulomb) {
    was_sliding = (a.mask[i] & (16u << kWall)) != 0;
    inv_m = b.inv_mass;
    inv_i = b.inv_inertia;
  }
  const LawOut<R> o = contact_law<R, kLaw, kLever, kFriction, false>(c, h, vt_lin, b.omega, b.r, R(0), R(0),
                                                                   a.fs[i][kWall], was_sliding, inv_m, inv_i,
                                                                   R(0));
  const R fn = o.fn, fs = o.fs;
  a.fs[i][kWall] = fs;
  const bool slide = o.slide;
  if constexpr (kFriction != kCoulomb) pc->stiff |= o.stiff;
  *mask |= static_cast<uint8_t>((1u << kWall) | (slide ? 16u << kWall : 0u));
  ++pc->wall_contacts;
  if (slide) {
    const R work = plastic_work<R, kFriction>(c, o);
    ++pc->sliding;
    a.diss[i][kWall] = a.diss[i][kWall] + work;
    pc->plastic_dw = pc->plastic_dw + work;
  }
  // Force on the disc: -fn n + fs t.
  R fx, fy;
  if constexpr (nxi != 0) {
    fx = nxi < 0 ? fn : -fn;
    fy = nxi < 0 ? -fs : fs;
  } else {
    fx = nyi < 0 ? fs : -fs;
    fy = nyi < 0 ? fn : -fn;
  }
  Vec3<R>& f = a.acc[i];
  f.x += fx;
  f.y += fy;
  f.z += o.ai * fs;
  wall.fx -= fx;
  wall.fy -= fy;
}

// Whether the room between disc b and a side wall is less than the largest diameter:
// where a glued disc is released, and where no disc is glued (protocol.cpp).
template <class R>
inline bool near_side_wall(const World<R>& w, const Body<R>& b) {
  const R room = Num<R>::from_int(2) * w.r_bound;
  return (b.x - b.r) - w.walls[DEM_WALL_LEFT].pos < room || w.walls[DEM_WALL_RIGHT].pos - (b.x + b.r) < room;
}

// Only the discs the last rebuild found near a wall (neighbor.cpp) are visited, in
// increasing id: every other disc has no wall contact and no wall history.
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction, bool kGlued>
void wall_pass_t(World<R>& w, PassCounts<R>* pc) {
  const LawConst<R> c = law_const<R>(w.p.wall, w.p.dt);
  const R wl = w.walls[DEM_WALL_LEFT].pos, wr = w.walls[DEM_WALL_RIGHT].pos;
  const R wb = w.walls[DEM_WALL_BOTTOM].pos, wt = w.walls[DEM_WALL_TOP].pos;
  const WallArrays<R> a(w);
  const uint32_t* const near = w.near_wall;
  for (uint32_t q = 0, nq = w.n_near_wall; q < nq; ++q) {
    const uint32_t i = near[q];
    const Body<R>& b = a.body[i];
    bool released = false;
    if (kGlued && w.glued[i]) {
      // A glued disc is part of its belt: no wall contact of its own. Near a side wall it
      // is released: once the room between it and the wall is less than the largest
      // disc's diameter (the belt would crush a disc there against the wall, or drive
      // the glued disc into it); from this pass on it is free, and the kinetic energy
      // the belt gave it enters the ledger as the belt's work.
      if (kPeriodic || !near_side_wall(w, b)) continue;
      Drive<R>& d = w.drive;
      const uint8_t g = w.glued[i];
      w.glued[i] = 0;
      --d.n_glued[g - 1];
      if (g == 2) d.mass = d.mass - w.mass[i];
      ++d.n_released;
      pc->released_ke = pc->released_ke + Num<R>::from_ratio(1, 2) * w.mass[i] * (b.vx * b.vx + b.vy * b.vy);
      released = true;
    }
    uint8_t mask = 0;
    if constexpr (!kPeriodic) {
      const R hl = wall_overlap(b, DEM_WALL_LEFT, wl);
      if (hl > R(0)) wall_contact<R, kLaw, kLever, kFriction, DEM_WALL_LEFT>(w, a, c, i, hl, &mask, pc);
      const R hr = wall_overlap(b, DEM_WALL_RIGHT, wr);
      if (hr > R(0)) wall_contact<R, kLaw, kLever, kFriction, DEM_WALL_RIGHT>(w, a, c, i, hr, &mask, pc);
    }
    const R hb = wall_overlap(b, DEM_WALL_BOTTOM, wb);
    if (hb > R(0)) wall_contact<R, kLaw, kLever, kFriction, DEM_WALL_BOTTOM>(w, a, c, i, hb, &mask, pc);
    const R ht = wall_overlap(b, DEM_WALL_TOP, wt);
    if (ht > R(0)) wall_contact<R, kLaw, kLever, kFriction, DEM_WALL_TOP>(w, a, c, i, ht, &mask, pc);
    // Contacts that opened lose their history (only discs that had one are written).
    const uint8_t opened = static_cast<uint8_t>(a.mask[i] & ~mask & 15u);
    if (opened) {
      for (int k = 0; k < kWalls; ++k)
        if (opened & (1u << k)) {
          a.fs[i][k] = R(0);
          a.diss[i][k] = R(0);
        }
    }
    a.mask[i] = mask;
    if (kGlued && released) {  // its wall contacts, frozen in the belt, now store energy of the discs
      for (int k = 0; k < kWalls; ++k) {
        if (!(mask & (1u << k))) continue;
        const R h = wall_overlap(b, k, w.walls[k].pos);
        pc->released_ke = pc->released_ke + contact_energy(w.p.normal_law, w.p.wall.cn, w.p.wall.cs, h, a.fs[i][k]);
      }
    }
  }
}

// The coulomb law compiled alone (the default), or the material's law at run time.
template <class R, bool kPeriodic, int kLaw, int kLever>
void wall_pass(World<R>& w, PassCounts<R>* pc) {
  const bool coulomb = DEM_TINY || w.p.wall.friction == DEM_FRICTION_COULOMB;
  constexpr int kAny = DEM_TINY ? kCoulomb : kAnyLaw;  // DEM_TINY: coulomb only (world.h)
  if (any_glued(w)) {
    if (coulomb) wall_pass_t<R, kPeriodic, kLaw, kLever, kCoulomb, true>(w, pc);
    else wall_pass_t<R, kPeriodic, kLaw, kLever, kAny, true>(w, pc);
  } else {
    if (coulomb) wall_pass_t<R, kPeriodic, kLaw, kLever, kCoulomb, false>(w, pc);
    else wall_pass_t<R, kPeriodic, kLaw, kLever, kAny, false>(w, pc);
  }
}

}  // namespace

}  // namespace dem
#endif
