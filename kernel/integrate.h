// integrate.h - the integrator: the kick and drift of step 1 (eqs 1-2, central
// difference or the paper's literal forward Euler), the walls' move (eq 3), and the end
// of step 2 where the summed forces become accelerations (viscous terms eq 10,
// eqs 13-14). Private to step.cpp.
#ifndef DEM_INTEGRATE_H
#define DEM_INTEGRATE_H

#include "simd.h"
#include "world.h"

namespace dem {

namespace {

// ---- Step 1: move discs and walls ---------------------------------------------------

// Also books the viscous dissipation: the viscous force of the last force pass,
// -cv v_old, works over this kick on (v_old + v_new)/2 (the kinetic-energy identity of
// the scheme: K(new) - K(old) = dt sum F . (v_old + v_new)/2 exactly).
// kLanes: x and y in SSE2 lanes (the same operations; the vector levels), else scalar.
// kGlued: some discs are glued to a belt (protocol.h): they move with it, at its
// velocity, without turning, and book no viscous work (they are part of the belt).
//
// Discs [i0, i1). With terms null, the viscous sums accumulate in disc order onto *lin
// and *rot (which hold the sums of the discs before i0); otherwise disc i's two terms
// go to terms[2 i], terms[2 i + 1] (zeros for a disc that books none) and a serial sum
// in disc order (integrate_sum) makes the same additions: the parallel step (step.cpp)
// gives the serial step's bits.
template <class R, bool kEuler, bool kPeriodic, bool kUnforced, bool kLanes, bool kGlued = false>
void integrate(World<R>& w, uint32_t i0, uint32_t i1, R* terms, R* lin_out, R* rot_out) {
  const R dt = w.p.dt;
  R lin = *lin_out, rot = *rot_out;  // sum v_old.(v_old + v_new), sum omega_old (omega_old + omega_new)
  auto book = [&](uint32_t i, R tl, R tr) {
    if (terms) {
      terms[2 * i] = tl;
      terms[2 * i + 1] = tr;
    } else {
      lin = lin + tl;
      rot = rot + tr;
    }
  };
  auto book_none = [&](uint32_t i) {
    if (terms) terms[2 * i] = terms[2 * i + 1] = R(0);
  };
  const R x0 = w.walls[DEM_WALL_LEFT].pos, x1 = w.walls[DEM_WALL_RIGHT].pos, period = w.p.period;
  Body<R>* body = w.body;
  Vec3<R>* acc = w.acc;
  // Every disc's move ends here: the periodic wrap back into [x0, x1).
  auto end_move = [&](Body<R>& b) {
    if constexpr (kPeriodic) {
      if (b.x >= x1) {
        b.x -= period;
      } else if (b.x < x0) {
        b.x += period;
        if (b.x >= x1) b.x = x0;  // -tiny + period rounds to period: same point, kept in range
      }
    }
  };
  for (uint32_t i = i0; i < i1; ++i) {
    Body<R>& b = body[i];
    if constexpr (kGlued) {
      if (w.glued[i]) {
        const Wall<R>& wall = w.walls[w.glued[i] == 1 ? DEM_WALL_BOTTOM : DEM_WALL_TOP];
        b.vx = wall.ux;
        b.vy = wall.uy;
        b.omega = R(0);
        acc[i] = Vec3<R>{R(0), R(0), R(0), acc[i].theta};
        if constexpr (kUnforced) w.unforced[i] = 0;
        book_none(i);
        b.x += b.vx * dt;
        b.y += b.vy * dt;
        end_move(b);
        continue;
      }
    }
    const Vec3<R> a = acc[i];
    R theta = a.theta;
    const R vx0 = b.vx, vy0 = b.vy, w0 = b.omega;
    R mx, my;
#if DEM_PAIR_SIMD
    if constexpr (Num<R>::kFloatingPoint && kLanes) {  // (x, y) in two lanes: the same operations
      const v2d dtv = v2d{dt, dt};
      const v2d v0 = load2(&b.vx), axy = load2(&a.x);
      v2d v, m;
      if constexpr (kEuler) {
        m = v0 * dtv;
        theta += b.omega * dt;
        v = v0 + axy * dtv;
        b.omega += a.z * dt;
      } else {
        v = v0 + axy * dtv;
        b.omega += a.z * dt;
        m = v * dtv;
        theta += b.omega * dt;
      }
      acc[i] = Vec3<R>{R(0), R(0), R(0), theta};  // x, y, z: the force accumulator of step 2
      store2(&b.vx, v);
      if (!kUnforced || !w.unforced[i]) {
        const v2d t = v0 * (v0 + v);
        book(i, t[0] + t[1], w0 * (w0 + b.omega));
      } else {
        book_none(i);
      }
      if constexpr (kUnforced) w.unforced[i] = 0;
      store2(&b.x, load2(&b.x) + m);
      end_move(b);
      continue;
    }
#endif
    if constexpr (kEuler) {  // eq (2) as printed: positions move with the old velocity
      mx = b.vx * dt;
      my = b.vy * dt;
      theta += b.omega * dt;
      b.vx += a.x * dt;
      b.vy += a.y * dt;
      b.omega += a.z * dt;
    } else {                 // central difference: v at half steps, x moves with the new v
      b.vx += a.x * dt;
      b.vy += a.y * dt;
      b.omega += a.z * dt;
      mx = b.vx * dt;
      my = b.vy * dt;
      theta += b.omega * dt;
    }
    acc[i] = Vec3<R>{R(0), R(0), R(0), theta};  // x, y, z: the force accumulator of step 2
    if (!kUnforced || !w.unforced[i]) {  // a disc added since the last force pass had no
      book(i, vx0 * (vx0 + b.vx) + vy0 * (vy0 + b.vy), w0 * (w0 + b.omega));  // viscous force in its a
    } else {
      book_none(i);
    }
    if constexpr (kUnforced) w.unforced[i] = 0;
    b.x += mx;
    b.y += my;
    end_move(b);
  }
  *lin_out = lin;
  *rot_out = rot;
}

// The parallel step's viscous sums: the terms of discs [0, n) added in disc order (a
// disc without terms holds zeros: x + 0 = x, and the sums start at +0 and never become
// -0 under round-to-nearest, so the zeros change no bit).
template <class R>
void integrate_sum(const R* terms, uint32_t n, R* lin_out, R* rot_out) {
  R lin = R(0), rot = R(0);
  for (uint32_t i = 0; i < n; ++i) {
    lin = lin + terms[2 * i];
    rot = rot + terms[2 * i + 1];
  }
  *lin_out = lin;
  *rot_out = rot;
}

// The viscous dissipation of the step's kick (the sums of integrate).
template <class R>
void integrate_ledger(World<R>& w, R lin, R rot) {
  const R half_dt = w.p.dt * Num<R>::from_ratio(1, 2);
  w.ledger.step_d_visc = (w.p.cv * lin + w.p.cv_rot * rot) * half_dt;
  w.ledger.d_visc = w.ledger.d_visc + w.ledger.step_d_visc;
}

// Eq (3): the normal velocity moves a wall line; a compaction target stops it exactly.
template <class R>
void move_walls(World<R>& w) {
  for (int k = 0; k < kWalls; ++k) {
    Wall<R>& wall = w.walls[k];
    if (!wall.present) continue;
    const R u = (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT) ? wall.ux : wall.uy;
    R pos = wall.pos + u * w.p.dt;
    if (wall.has_target) {
      if ((u > R(0) && pos > wall.target) || (u < R(0) && pos < wall.target)) pos = wall.target;
    }
    wall.moved = pos - wall.pos;  // the ledger books the normal work over the actual move
    wall.pos = pos;
  }
}

// ---- End of step 2: accelerations ---------------------------------------------------

// Viscous terms (eq 10), accelerations (eqs 13-14), and what the next step needs to
// know: the largest move of the coming step (the list's travel bound, world_step), and
// the largest speed (rest criterion). Returns false when the state is no longer finite.
// kGlued: a glued disc's force (its contacts with other discs) loads its belt, and it
// has no acceleration of its own.
//
// Discs [i0, i1); the maxima and the check go to *out (finish_store keeps them). The
// maxima do not depend on the order they are taken in, so chunks of discs combined in
// any order give the serial pass's numbers.
template <class R>
struct FinishOut {
  R pred, speed2;  // max squared move of the coming step, max disc_speed2
  bool ok;
};

template <class R, bool kEuler, bool kRest, bool kLanes, bool kGlued = false>
FinishOut<R> finish_pass(World<R>& w, uint32_t i0, uint32_t i1) {
  const R dt = w.p.dt, cv = w.p.cv, cvr = w.p.cv_rot, huge = Num<R>::huge();
  R pred = R(0), speed2 = R(0);
  bool ok = true;
  // The arrays' addresses once (an Arr is an offset from the world; a byte store could
  // alias it and force a reload per disc).
  const Body<R>* const body = w.body;
  Vec3<R>* const acc = w.acc;
  for (uint32_t i = i0; i < i1; ++i) {
    const Body<R>& b = body[i];
    Vec3<R>& a = acc[i];
    if constexpr (kGlued) {
      if (w.glued[i]) {
        Wall<R>& wall = w.walls[w.glued[i] == 1 ? DEM_WALL_BOTTOM : DEM_WALL_TOP];
        wall.fx += a.x;
        wall.fy += a.y;
        a.x = a.y = a.z = R(0);
        const R mx = b.vx * dt, my = b.vy * dt;
        const R p2 = mx * mx + my * my;
        ok &= static_cast<int>(p2 < huge);
        pred = num_max(pred, p2);
        continue;
      }
    }
#if DEM_PAIR_SIMD
    if constexpr (Num<R>::kFloatingPoint && kLanes) {  // (x, y) in two lanes: the same operations
      const v2d vxy = load2(&b.vx);
      const v2d axy = (load2(&a.x) - v2d{cv, cv} * vxy) * v2d{b.inv_mass, b.inv_mass};
      a.z = (a.z - cvr * b.omega) * b.inv_inertia;
      store2(&a.x, axy);
      const v2d dtv = v2d{dt, dt};
      v2d m;
      if constexpr (kEuler) m = vxy * dtv;
      else m = (vxy + axy * dtv) * dtv;
      const v2d q = m * m;
      const R p2 = q[0] + q[1];
      ok &= static_cast<int>(p2 < huge) & static_cast<int>(Num<R>::abs(b.omega) < huge);
      pred = num_max(pred, p2);
      if constexpr (kRest) speed2 = num_max(speed2, disc_speed2(b));
      continue;
    }
#endif
    const R fx = a.x - cv * b.vx;
    const R fy = a.y - cv * b.vy;
    const R tq = a.z - cvr * b.omega;
    a.x = fx * b.inv_mass;
    a.y = fy * b.inv_mass;
    a.z = tq * b.inv_inertia;
    R mx, my;
    if constexpr (kEuler) {
      mx = b.vx * dt;
      my = b.vy * dt;
    } else {
      mx = (b.vx + a.x * dt) * dt;
      my = (b.vy + a.y * dt) * dt;
    }
    const R p2 = mx * mx + my * my;
    // NaN and infinities fail the bounds (p2 carries v and a; a.z reaches w next step).
    ok &= static_cast<int>(p2 < huge) & static_cast<int>(Num<R>::abs(b.omega) < huge);
    pred = num_max(pred, p2);
    if constexpr (kRest) speed2 = num_max(speed2, disc_speed2(b));
  }
  return FinishOut<R>{pred, speed2, ok};
}

// Two chunks' FinishOut as one.
template <class R>
FinishOut<R> finish_join(FinishOut<R> a, const FinishOut<R>& b) {
  return FinishOut<R>{num_max(a.pred, b.pred), num_max(a.speed2, b.speed2), a.ok && b.ok};
}

// What the next step needs of the pass: its largest move, and in the rest phase the
// largest speed. Returns whether the state is still finite.
template <class R>
bool finish_store(World<R>& w, const FinishOut<R>& o, bool rest) {
  w.next_move = Num<R>::sqrt(o.pred);
  if (rest) w.max_speed2 = o.speed2;
  return o.ok;
}

}  // namespace

}  // namespace dem
#endif
