// disc_lanes.h - the kick and drift (integrate.h, step 1) and the finishing pass (the end
// of step 2) over blocks of N discs in AVX2 (N = 4) or AVX-512 (N = 8) lanes, for the
// common case: a double world (or, in AVX-512 lanes of Fixed, a fixed-point one:
// fixed_lanes.h) without glued discs, every disc forced, the shear or
// compaction phase (the rest phase's speed maximum stays scalar). Each lane does the
// scalar code's IEEE operations on the same operands; the viscous sums are still added
// disc by disc in disc order, so every level gives the same bits (VectorLevels.*).
//
// The templates are instantiated only in disc_lanes_avx2.cpp and disc_lanes_avx512.cpp,
// each compiled for its target, which include this file once, after their pragma (with
// DEM_LANES_AVX2: the templates, not the baseline dispatch). step.cpp calls
// integrate_wide, finish_wide and joined_wide (the two in one sweep, dem_step_joined),
// which do the whole blocks from i0 on the world's level and return where they stopped;
// the caller's scalar loop does the rest, continuing the sums. Private to step.cpp.
#ifndef DEM_DISC_LANES_H
#define DEM_DISC_LANES_H

#include <stdint.h>

#include "cpu.h"
#include "world.h"

namespace dem {

#if DEM_PAIR_AVX2
// The entry points of the two units (World::simd kSimdAvx2, kSimdAvx512): the scheme
// and the periodic wrap as the world says.
uint32_t integrate_avx2(World<double>& w, uint32_t i0, uint32_t i1, double* terms, double* lin, double* rot);
uint32_t finish_avx2(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok);
uint32_t joined_avx2(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok, double* lin, double* rot);
#endif
#if DEM_PAIR_AVX512
uint32_t integrate_avx512(World<double>& w, uint32_t i0, uint32_t i1, double* terms, double* lin, double* rot);
uint32_t finish_avx512(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok);
uint32_t joined_avx512(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok, double* lin, double* rot);
// The same for a fixed-point world, eight Fixed per vector (fixed_lanes.h).
uint32_t integrate_avx512(World<Fixed>& w, uint32_t i0, uint32_t i1, Fixed* terms, Fixed* lin, Fixed* rot);
uint32_t finish_avx512(World<Fixed>& w, uint32_t i0, uint32_t i1, Fixed* pred, bool* ok);
#endif

#if DEM_PAIR_AVX2 && !defined(DEM_LANES_AVX2)
// Discs [i0, i0 + N m) of a kSimdAvx2 or kSimdAvx512 world, for the largest whole m
// (i0 + N m <= i1): the kick and drift, the viscous terms added to *lin, *rot in disc
// order (terms null) or stored per disc. Returns i0 + N m.
inline uint32_t integrate_wide(World<double>& w, uint32_t i0, uint32_t i1, double* terms, double* lin, double* rot) {
#if DEM_PAIR_AVX512
  if (w.simd == kSimdAvx512) return integrate_avx512(w, i0, i1, terms, lin, rot);
#endif
  return integrate_avx2(w, i0, i1, terms, lin, rot);
}
// The same blocks of the finishing pass (not the rest phase): the largest squared move
// into *pred (a maximum: any order), *ok false if the state is no longer finite.
inline uint32_t finish_wide(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok) {
#if DEM_PAIR_AVX512
  if (w.simd == kSimdAvx512) return finish_avx512(w, i0, i1, pred, ok);
#endif
  return finish_avx2(w, i0, i1, pred, ok);
}
// The same blocks of the last step's finishing and this step's kick and drift in one
// sweep (integrate_lanes with kJoined): *pred and *ok as finish_wide's, the viscous sums
// as integrate_wide's with terms null.
inline uint32_t joined_wide(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok, double* lin, double* rot) {
#if DEM_PAIR_AVX512
  if (w.simd == kSimdAvx512) return joined_avx512(w, i0, i1, pred, ok, lin, rot);
#endif
  return joined_avx2(w, i0, i1, pred, ok, lin, rot);
}
#endif

#if defined(DEM_LANES_AVX2)
}  // namespace dem
#include "lanes.h"
namespace dem {
namespace {

// One block's kick and drift (integrate's operations, lane by lane): from the old
// positions, velocities and spin and the accelerations, the new ones and the block's
// viscous terms (tl, tr); theta advances. The periodic wrap is integrate's end_move.
template <class T, bool kEuler, bool kPeriodic, class L>
inline void kick_block(L& x, L& y, const L& vx0, const L& vy0, const L& w0, const L& ax, const L& ay, const L& az,
                       L& theta, const L& dt, const L& x0, const L& x1, const L& period, L* vx, L* vy, L* om,
                       L* tl, L* tr) {
  L mx, my;
  if constexpr (kEuler) {  // eq (2) as printed: positions move with the old velocity
    mx = vx0 * dt;
    my = vy0 * dt;
    theta = theta + w0 * dt;
    *vx = vx0 + ax * dt;
    *vy = vy0 + ay * dt;
    *om = w0 + az * dt;
  } else {  // central difference: x moves with the new v
    *vx = vx0 + ax * dt;
    *vy = vy0 + ay * dt;
    *om = w0 + az * dt;
    mx = *vx * dt;
    my = *vy * dt;
    theta = theta + *om * dt;
  }
  *tl = vx0 * (vx0 + *vx) + vy0 * (vy0 + *vy);
  *tr = w0 * (w0 + *om);
  x = x + mx;
  y = y + my;
  if constexpr (kPeriodic) {
    const auto up = x >= x1, down = x < x0;
    L xd = x + period;
    xd = T::sel(xd >= x1, x0, xd);
    x = T::sel(up, x - period, T::sel(down, xd, x));
  }
}

// One block's finishing (finish_pass's operations, lane by lane): the accelerations from
// the summed forces f[0..2] (eqs 10, 13-14), the largest squared coming move into *pred
// and the check into *ok.
template <class T, bool kEuler, class L, class M>
inline void finish_block(const L& vx, const L& vy, const L& om, const L& im, const L& ii, const L* f, const L& dt,
                         const L& cv, const L& cvr, const L& huge, L* ax, L* ay, L* az, L* pred, M* ok) {
  *ax = (f[0] - cv * vx) * im;
  *ay = (f[1] - cv * vy) * im;
  *az = (f[2] - cvr * om) * ii;
  L mx, my;
  if constexpr (kEuler) {
    mx = vx * dt;
    my = vy * dt;
  } else {
    mx = (vx + *ax * dt) * dt;
    my = (vy + *ay * dt) * dt;
  }
  const L p2 = mx * mx + my * my;
  *ok = T::and_(*ok, T::and_(p2 < huge, T::abs(om) < huge));
  *pred = T::sel(*pred < p2, p2, *pred);  // num_max(pred, p2)
}

// The kick and drift of blocks of discs. kJoined: the accumulators hold the last force
// pass's summed forces, not yet finished (dem_step_joined, step.cpp): each block first
// takes finish_block's accelerations from them (its largest move and check into *pred_out
// and *ok_out), then kick_block's step, the same operations on the same operands as
// finish_lanes then integrate_lanes, with one read and one write of each disc's bytes
// instead of two. The accelerations are not stored: the kick leaves the force
// accumulator at zero either way.
template <class L, class R, bool kEuler, bool kPeriodic, bool kJoined = false>
uint32_t integrate_lanes(World<R>& w, uint32_t i0, uint32_t i1, R* terms, R* lin_out, R* rot_out,
                         R* pred_out = nullptr, bool* ok_out = nullptr) {
  using T = Lanes<L>;
  constexpr int kN = T::kN;
  const L dt = T::splat(w.p.dt), cv = T::splat(w.p.cv), cvr = T::splat(w.p.cv_rot);
  const L huge = T::splat(Num<R>::huge());
  const L x0 = T::splat(w.walls[DEM_WALL_LEFT].pos), x1 = T::splat(w.walls[DEM_WALL_RIGHT].pos);
  const L period = T::splat(w.p.period);
  L pred = T::zero();
  auto ok = T::make_mask([](int) { return true; });
  R lin = *lin_out, rot = *rot_out;
  Body<R>* const body = w.body;
  Vec3<R>* const acc = w.acc;
  uint32_t i = i0;
  for (; i + kN <= i1; i += kN) {
    Body<R>* b = body + i;
    Vec3<R>* a = acc + i;
    L q[4];
    T::rows([&](int l) { return &b[l].x; }, q);
    L x = q[0], y = q[1];
    const L vx0 = q[2], vy0 = q[3];
    T::rows([&](int l) { return &b[l].omega; }, q);
    const L w0 = q[0], im = q[2], ii = q[3];
    T::rows([&](int l) { return &a[l].x; }, q);
    L theta = q[3];
    L ax = q[0], ay = q[1], az = q[2];
    if constexpr (kJoined) finish_block<T, kEuler>(vx0, vy0, w0, im, ii, q, dt, cv, cvr, huge, &ax, &ay, &az, &pred, &ok);
    L vx, vy, om, tl, tr;
    kick_block<T, kEuler, kPeriodic>(x, y, vx0, vy0, w0, ax, ay, az, theta, dt, x0, x1, period, &vx, &vy, &om, &tl,
                                     &tr);
    if (terms) {
      each_lane<kN>([&](auto l) {
        terms[2 * (i + l.v)] = tl[l.v];
        terms[2 * (i + l.v) + 1] = tr[l.v];
      });
    } else {
      each_lane<kN>([&](auto l) {
        lin = lin + tl[l.v];
        rot = rot + tr[l.v];
      });
    }
    const L zero = T::zero();
    const L row[4] = {x, y, vx, vy};
    T::unrows(row, [&](int l) { return &b[l].x; });
    const L arow[4] = {zero, zero, zero, theta};
    T::unrows(arow, [&](int l) { return &a[l].x; });
    each_lane<kN>([&](auto l) { b[l.v].omega = om[l.v]; });
  }
  if constexpr (kJoined) {
    R p = *pred_out;
    each_lane<kN>([&](auto l) { p = num_max(p, pred[l.v]); });
    *pred_out = p;
    *ok_out = *ok_out && T::bits(ok) == (1 << kN) - 1;
  }
  *lin_out = lin;
  *rot_out = rot;
  return i;
}

template <class L, class R, bool kEuler>
uint32_t finish_lanes(World<R>& w, uint32_t i0, uint32_t i1, R* pred_out, bool* ok_out) {
  using T = Lanes<L>;
  constexpr int kN = T::kN;
  const L dt = T::splat(w.p.dt), cv = T::splat(w.p.cv), cvr = T::splat(w.p.cv_rot);
  const L huge = T::splat(Num<R>::huge());
  L pred = T::zero();
  auto ok = T::make_mask([](int) { return true; });
  const Body<R>* const body = w.body;
  Vec3<R>* const acc = w.acc;
  uint32_t i = i0;
  for (; i + kN <= i1; i += kN) {
    const Body<R>* b = body + i;
    Vec3<R>* a = acc + i;
    L q[4];
    T::rows([&](int l) { return &b[l].x; }, q);
    const L vx = q[2], vy = q[3];
    T::rows([&](int l) { return &b[l].omega; }, q);
    const L om = q[0], im = q[2], ii = q[3];
    T::rows([&](int l) { return &a[l].x; }, q);
    L ax, ay, az;
    finish_block<T, kEuler>(vx, vy, om, im, ii, q, dt, cv, cvr, huge, &ax, &ay, &az, &pred, &ok);
    const L arow[4] = {ax, ay, az, q[3]};
    T::unrows(arow, [&](int l) { return &a[l].x; });
  }
  R p = *pred_out;
  each_lane<kN>([&](auto l) { p = num_max(p, pred[l.v]); });
  *pred_out = p;
  *ok_out = *ok_out && T::bits(ok) == (1 << kN) - 1;
  return i;
}

// integrate_lanes on the world's scheme and wrap.
template <class L, class R>
uint32_t integrate_blocks(World<R>& w, uint32_t i0, uint32_t i1, R* terms, R* lin, R* rot) {
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  if (w.p.periodic_x) {
    return euler ? integrate_lanes<L, R, true, true>(w, i0, i1, terms, lin, rot)
                 : integrate_lanes<L, R, false, true>(w, i0, i1, terms, lin, rot);
  }
  return euler ? integrate_lanes<L, R, true, false>(w, i0, i1, terms, lin, rot)
               : integrate_lanes<L, R, false, false>(w, i0, i1, terms, lin, rot);
}

// finish_lanes on the world's scheme.
template <class L, class R>
uint32_t finish_blocks(World<R>& w, uint32_t i0, uint32_t i1, R* pred, bool* ok) {
  return w.p.integrator == DEM_INTEGRATOR_EULER ? finish_lanes<L, R, true>(w, i0, i1, pred, ok)
                                                : finish_lanes<L, R, false>(w, i0, i1, pred, ok);
}

// The joined sweep (integrate_lanes, kJoined) on the world's scheme and wrap.
template <class L, class R>
uint32_t joined_blocks(World<R>& w, uint32_t i0, uint32_t i1, R* pred, bool* ok, R* lin, R* rot) {
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  if (w.p.periodic_x) {
    return euler ? integrate_lanes<L, R, true, true, true>(w, i0, i1, nullptr, lin, rot, pred, ok)
                 : integrate_lanes<L, R, false, true, true>(w, i0, i1, nullptr, lin, rot, pred, ok);
  }
  return euler ? integrate_lanes<L, R, true, false, true>(w, i0, i1, nullptr, lin, rot, pred, ok)
               : integrate_lanes<L, R, false, false, true>(w, i0, i1, nullptr, lin, rot, pred, ok);
}

}  // namespace
#endif

}  // namespace dem
#endif
