// wall_pass.h - the disc-wall contacts of a force pass: the four walls as half-planes
// with a belt speed, the same contact law and constants as disc-disc contacts, a history
// per disc and wall. Private to step.cpp.
#ifndef DEM_WALL_PASS_H
#define DEM_WALL_PASS_H

#include "contact_law.h"
#include "pass_counts.h"
#include "world.h"

namespace dem {

namespace {

// One disc-wall contact. The wall's inward normal is -n; n points from the disc to the
// wall; t = (-ny, nx). (ux, uy) is the wall surface velocity (its belt speed enters the
// slip; its normal speed is along n and drops out of the tangential projection).
template <class R, int kLaw, int kLever, int kWall>
inline void wall_contact(World<R>& w, uint32_t i, R h, uint8_t* mask, PassCounts<R>* pc) {
  constexpr int nxi = kWall == DEM_WALL_LEFT ? -1 : kWall == DEM_WALL_RIGHT ? 1 : 0;
  constexpr int nyi = kWall == DEM_WALL_BOTTOM ? -1 : kWall == DEM_WALL_TOP ? 1 : 0;
  const Body<R>& b = w.body[i];
  Wall<R>& wall = w.walls[kWall];
  pc->deep |= h > b.r;
  const R fn = normal_force<R, kLaw>(w.p.cn, h);
  const R a = lever_arm<R, kLever>(b.r, h);
  // (v - u).t with t = (-nyi, nxi), written out per wall so no term is multiplied by 0.
  R vt_lin;
  if constexpr (kWall == DEM_WALL_LEFT) vt_lin = wall.uy - b.vy;         // t = (0, -1)
  else if constexpr (kWall == DEM_WALL_RIGHT) vt_lin = b.vy - wall.uy;   // t = (0, 1)
  else if constexpr (kWall == DEM_WALL_BOTTOM) vt_lin = b.vx - wall.ux;  // t = (1, 0)
  else vt_lin = wall.ux - b.vx;                                          // t = (-1, 0)
  const R vt = vt_lin + b.w * a;
  bool slide;
  R work = R(0);
  const R fs = tangential_force(w.wall_fs[i][kWall], vt, w.p.dt, w.p.cs, w.p.inv_cs, w.p.ck * fn, &slide, &work);
  w.wall_fs[i][kWall] = fs;
  *mask |= static_cast<uint8_t>((1u << kWall) | (slide ? 16u << kWall : 0u));
  ++pc->wall_contacts;
  if (slide) {
    ++pc->sliding;
    w.wall_diss[i][kWall] = w.wall_diss[i][kWall] + work;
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
  Vec3<R>& f = w.acc[i];
  f.x += fx;
  f.y += fy;
  f.z += a * fs;
  wall.fx -= fx;
  wall.fy -= fy;
}

// Only the discs the last rebuild found near a wall (neighbor.cpp) are visited, in
// increasing id: every other disc has no wall contact and no wall history.
template <class R, bool kPeriodic, int kLaw, int kLever>
void wall_pass(World<R>& w, PassCounts<R>* pc) {
  const R wl = w.walls[DEM_WALL_LEFT].pos, wr = w.walls[DEM_WALL_RIGHT].pos;
  const R wb = w.walls[DEM_WALL_BOTTOM].pos, wt = w.walls[DEM_WALL_TOP].pos;
  for (uint32_t q = 0, nq = w.n_near_wall; q < nq; ++q) {
    const uint32_t i = w.near_wall[q];
    const Body<R>& b = w.body[i];
    uint8_t mask = 0;
    if constexpr (!kPeriodic) {
      const R hl = b.r - (b.x - wl);
      if (hl > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_LEFT>(w, i, hl, &mask, pc);
      const R hr = b.r - (wr - b.x);
      if (hr > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_RIGHT>(w, i, hr, &mask, pc);
    }
    const R hb = b.r - (b.y - wb);
    if (hb > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_BOTTOM>(w, i, hb, &mask, pc);
    const R ht = b.r - (wt - b.y);
    if (ht > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_TOP>(w, i, ht, &mask, pc);
    // Contacts that opened lose their history (only discs that had one are written).
    const uint8_t opened = static_cast<uint8_t>(w.wall_mask[i] & ~mask & 15u);
    if (opened) {
      for (int k = 0; k < kWalls; ++k)
        if (opened & (1u << k)) {
          w.wall_fs[i][k] = R(0);
          w.wall_diss[i][k] = R(0);
        }
    }
    w.wall_mask[i] = mask;
  }
}

}  // namespace

}  // namespace dem
#endif
