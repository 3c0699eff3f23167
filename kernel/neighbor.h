// neighbor.h - near-pair list: a uniform cell grid finds every pair closer than
// r_i + r_j + skin; the list is kept sorted by (i, j) and carries each pair's
// tangential history across rebuilds.
//
// Why results do not depend on the cell size or the skin: forces are only evaluated
// for touching pairs, every touching pair is guaranteed to be in the list (a rebuild
// is triggered before any disc could move half the skin), and contributions are
// accumulated in (i, j) order whatever the list holds besides.
#ifndef DEM_NEIGHBOR_H
#define DEM_NEIGHBOR_H

#include "world.h"

namespace dem {

// Displacement of disc i in the next move (the integrator computes the same numbers).
template <class R>
inline void next_move(const World<R>& w, uint32_t i, R* mx, R* my) {
  const Body<R>& b = w.body[i];
  if (w.p.integrator == DEM_INTEGRATOR_EULER) {
    *mx = b.vx * w.p.dt;
    *my = b.vy * w.p.dt;
  } else {
    *mx = (b.vx + w.acc[i].x * w.p.dt) * w.p.dt;
    *my = (b.vy + w.acc[i].y * w.p.dt) * w.p.dt;
  }
}

// Minimum-image x separation for a periodic world.
template <class R>
inline R wrap_dx(R dx, R period, R half) {
  if (dx > half) return dx - period;
  if (dx < -half) return dx + period;
  return dx;
}

// Rebuild the list from the current positions. On failure (DEM_ERR_CAPACITY when the
// pairs do not fit, DEM_ERR_GEOMETRY when a periodic box is too narrow for the
// cut-off) the list and every disc are left as they were.
template <class R>
dem_status rebuild_pairs(World<R>& w);

// The travel bound (world_step) has reached its limit: measures the discs' displacements
// since the last rebuild (how much neighbours can have closed their gaps, the largest
// displacement, the gaps to the walls). When what they leave free, less the coming step's
// move, is more than an eighth of the limit, it becomes the bound's headroom and the list
// is kept (true); otherwise (or for a NaN) the list must be rebuilt (false).
template <class R>
bool list_recheck(World<R>& w);

// Largest cut-off a pair of these discs can have: 2 r_max + skin.
template <class R>
R max_radius(const World<R>& w);

}  // namespace dem
#endif
