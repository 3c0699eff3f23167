// step.cpp - the integrator (eqs 1-3), the force pass (eqs 4-14) and the protocol's
// phase transitions. The contact law itself is in contact_law.h.
//
// Canonical order of accumulation (so results do not depend on cell size or skin):
// every disc's force starts at zero, receives its disc-disc contacts in (i, j) order
// of the sorted near-pair list, then its wall contacts (left, right, bottom, top),
// then the viscous terms.
#include "step.h"

#include "contact_law.h"
#include "cpu.h"
#include "measure.h"
#include "neighbor.h"

// Where the target has SSE2, the double passes compute in SSE2 lanes (GCC vector
// extensions and __builtin_ia32_* builtins, no header): the disc-disc pass two pairs at a
// time (PairPass::two), integrate and finish_pass the x and y of a disc together. Each
// lane does the IEEE operations of the scalar code on the same operands, so the results
// are the same bits (checked against -DDEM_PAIR_SIMD=0, the scalar code, which the
// fixed-point type and other targets use).
#ifndef DEM_PAIR_SIMD
#if defined(__SSE2__) && defined(__GNUC__)
#define DEM_PAIR_SIMD 1
#else
#define DEM_PAIR_SIMD 0
#endif
#endif

namespace dem {

namespace {

#if DEM_PAIR_SIMD
typedef double v2d __attribute__((vector_size(16)));
typedef long long v2l __attribute__((vector_size(16)));
// Two adjacent doubles (8-byte aligned), as memcpy does it: no alignment or aliasing
// assumption.
inline v2d load2(const double* p) {
  v2d v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store2(double* p, v2d v) { __builtin_memcpy(p, &v, sizeof v); }
// {a[0], b[0]} and {a[1], b[1]} (unpcklpd, unpckhpd).
inline v2d lo_lanes(v2d a, v2d b) { return __builtin_shufflevector(a, b, 0, 2); }
inline v2d hi_lanes(v2d a, v2d b) { return __builtin_shufflevector(a, b, 1, 3); }
#if DEM_PAIR_AVX2
// Four pairs per vector (PairPass::four), in functions compiled for AVX2 and called only
// when the processor has it (World::avx2, cpu.h). No FMA: a * b + c stays two roundings.
#define DEM_AVX2 __attribute__((target("avx2")))
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4l __attribute__((vector_size(32)));
#endif
// load2/store2 take (x, y) and (vx, vy) of a Body and (x, y) of a Vec3 as pairs.
static_assert(offsetof(Body<double>, y) == offsetof(Body<double>, x) + sizeof(double) &&
                  offsetof(Body<double>, vy) == offsetof(Body<double>, vx) + sizeof(double) &&
                  offsetof(Vec3<double>, y) == offsetof(Vec3<double>, x) + sizeof(double),
              "x, y and vx, vy adjacent");
#endif

// ---- Step 1: move discs and walls ---------------------------------------------------

// Also books the viscous dissipation: the viscous force of the last force pass,
// -cv v_old, works over this kick on (v_old + v_new)/2 (the kinetic-energy identity of
// the scheme: K(new) - K(old) = dt sum F . (v_old + v_new)/2 exactly).
template <class R, bool kEuler, bool kPeriodic, bool kUnforced>
void integrate(World<R>& w) {
  const R dt = w.p.dt;
  R lin = R(0), rot = R(0);  // sum v_old.(v_old + v_new), sum omega_old (omega_old + omega_new)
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
  for (uint32_t i = 0, n = w.n; i < n; ++i) {
    Body<R>& b = body[i];
    const Vec3<R> a = acc[i];
    R theta = a.theta;
    const R vx0 = b.vx, vy0 = b.vy, w0 = b.w;
    R mx, my;
#if DEM_PAIR_SIMD
    if constexpr (Num<R>::kFloatingPoint) {  // (x, y) in two lanes: the same operations
      const v2d dtv = v2d{dt, dt};
      const v2d v0 = load2(&b.vx), axy = load2(&a.x);
      v2d v, m;
      if constexpr (kEuler) {
        m = v0 * dtv;
        theta += b.w * dt;
        v = v0 + axy * dtv;
        b.w += a.z * dt;
      } else {
        v = v0 + axy * dtv;
        b.w += a.z * dt;
        m = v * dtv;
        theta += b.w * dt;
      }
      acc[i] = Vec3<R>{R(0), R(0), R(0), theta};  // x, y, z: the force accumulator of step 2
      store2(&b.vx, v);
      if (!kUnforced || !w.unforced[i]) {
        const v2d t = v0 * (v0 + v);
        lin = lin + (t[0] + t[1]);
        rot = rot + w0 * (w0 + b.w);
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
      theta += b.w * dt;
      b.vx += a.x * dt;
      b.vy += a.y * dt;
      b.w += a.z * dt;
    } else {                 // central difference: v at half steps, x moves with the new v
      b.vx += a.x * dt;
      b.vy += a.y * dt;
      b.w += a.z * dt;
      mx = b.vx * dt;
      my = b.vy * dt;
      theta += b.w * dt;
    }
    acc[i] = Vec3<R>{R(0), R(0), R(0), theta};  // x, y, z: the force accumulator of step 2
    if (!kUnforced || !w.unforced[i]) {  // a disc added since the last force pass had no
      lin = lin + (vx0 * (vx0 + b.vx) + vy0 * (vy0 + b.vy));  // viscous force in its a
      rot = rot + w0 * (w0 + b.w);
    }
    if constexpr (kUnforced) w.unforced[i] = 0;
    b.x += mx;
    b.y += my;
    end_move(b);
  }
  const R half_dt = dt * Num<R>::from_ratio(1, 2);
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

// ---- Step 2: forces -------------------------------------------------------------------

template <class R>
void raise_warning(World<R>& w, uint32_t bit) {
  if (w.warnings & bit) return;
  if (!w.warnings) w.first_warning_step = w.step;
  w.warning_step[bit == DEM_WARN_DEEP_OVERLAP ? 0 : 1] = w.step;
  w.warnings |= bit;
}

template <class R>
struct PassCounts {
  uint32_t contacts = 0, wall_contacts = 0, sliding = 0;
  bool deep = false;
  R plastic_dd = R(0), plastic_dw = R(0);  // friction dissipation of this step
};

// The disc-disc pass. One near pair's contact (eqs 4-9) is PairPass::one; the forces
// are added to f[i] and f[j] pair by pair in list order.
template <class R, bool kPeriodic, int kLaw, int kLever>
struct PairPass {
  R dt, cn, cs, ck, inv_cs, period, half;
  const PairIJ* pairs;
  R* pfs;
  R* pdiss;
  uint8_t* flags;
  const Body<R>* body;
  Vec3<R>* f;
  R plastic;
  uint32_t contacts, sliding;
  bool deep;

  explicit PairPass(World<R>& w)
      : dt(w.p.dt), cn(w.p.cn), cs(w.p.cs), ck(w.p.ck), inv_cs(w.p.inv_cs), period(w.p.period),
        half(w.p.period * Num<R>::from_ratio(1, 2)), pairs(w.pairs[w.cur]), pfs(w.pair_fs[w.cur]),
        pdiss(w.pair_diss[w.cur]), flags(w.pair_flags[w.cur]), body(w.body), f(w.acc), plastic(R(0)),
        contacts(0), sliding(0), deep(false) {}

  __attribute__((always_inline)) inline void one(uint32_t k) {
    const uint32_t i = pairs[k].i, j = pairs[k].j;
    const Body<R>& a = body[i];
    const Body<R>& b = body[j];
    R dx = b.x - a.x;
    if constexpr (kPeriodic) dx = wrap_dx(dx, period, half);
    const R dy = b.y - a.y;
    const R rs = a.r + b.r;
    const R d2 = dx * dx + dy * dy;
    if (!(d2 < rs * rs)) {  // apart: the history is dropped (MODEL.md, eq 9 paragraph)
      pfs[k] = R(0);
      pdiss[k] = R(0);
      flags[k] = 0;
      return;
    }
    R d, nx, ny;
    if (d2 > R(0)) {
      d = Num<R>::sqrt(d2);
      const R inv = Num<R>::from_int(1) / d;
      nx = dx * inv;
      ny = dy * inv;
    } else {  // coincident centres: any normal will do, pick +x
      d = R(0);
      nx = Num<R>::from_int(1);
      ny = R(0);
    }
    const R h = rs - d;
    deep |= h > num_min(a.r, b.r);
    const R fn = normal_force<R, kLaw>(cn, h);
    const R ai = lever_arm<R, kLever>(a.r, h), aj = lever_arm<R, kLever>(b.r, h);
    // Slip rate of i relative to j at the contact, along t = (-ny, nx), eq (7).
    const R dvx = a.vx - b.vx, dvy = a.vy - b.vy;
    const R vt = (dvy * nx - dvx * ny) + a.w * ai + b.w * aj;
    bool slide;
    R work = R(0);
    const R fs = tangential_force(pfs[k], vt, dt, cs, inv_cs, ck * fn, &slide, &work);
    pfs[k] = fs;
    // Force on j: fn n - fs t; on i the opposite, -fn n + fs t.
    const R gx = fn * nx + fs * ny;
    const R gy = fn * ny - fs * nx;
    scatter(k, i, j, slide, work, gx, gy, ai * fs, aj * fs);
  }

  // Flags, counts and plastic work of touching pair k.
  __attribute__((always_inline)) inline void book(uint32_t k, bool slide, R work) {
    flags[k] = static_cast<uint8_t>(kTouching | (slide ? kSliding : 0));
    ++contacts;
    if (slide) {
      ++sliding;
      pdiss[k] = pdiss[k] + work;
      plastic = plastic + work;
    }
  }

  __attribute__((always_inline)) inline void scatter(uint32_t k, uint32_t i, uint32_t j, bool slide, R work, R gx,
                                                     R gy, R ti, R tj) {
    book(k, slide, work);
    f[i].x -= gx;
    f[i].y -= gy;
    f[i].z += ti;
    f[j].x += gx;
    f[j].y += gy;
    f[j].z += tj;
  }

#if DEM_PAIR_SIMD
  // scatter() with the force as an (x, y) vector: f[i].x -= gx and f[i].y -= gy as one
  // subpd, the same operations.
  __attribute__((always_inline)) inline void scatter2(uint32_t k, uint32_t i, uint32_t j, bool slide, R work, v2d g,
                                                      R ti, R tj) {
    book(k, slide, work);
    store2(&f[i].x, load2(&f[i].x) - g);
    f[i].z += ti;
    store2(&f[j].x, load2(&f[j].x) + g);
    f[j].z += tj;
  }

  v2l deepv = v2l{0, 0};  // lanes of two() that were deep; folded into deep by finish()
  void finish() { deep |= __builtin_ia32_movmskpd((v2d)deepv) != 0; }

  // Two pairs k, k + 1 at once: their geometry and contact law lane by lane (each lane
  // the same IEEE operations on the same operands as one(), so the same bits), then the
  // forces added scalar, pair k first. Pairs that are apart or have coincident centres
  // go through one().
  __attribute__((always_inline)) inline void two(uint32_t k) {
    const uint32_t i0 = pairs[k].i, j0 = pairs[k].j, i1 = pairs[k + 1].i, j1 = pairs[k + 1].j;
    const Body<R>& a0 = body[i0];
    const Body<R>& b0 = body[j0];
    const Body<R>& a1 = body[i1];
    const Body<R>& b1 = body[j1];
    v2d dx = v2d{b0.x, b1.x} - v2d{a0.x, a1.x};
    if constexpr (kPeriodic) {  // wrap_dx lane by lane: dx - period, dx - (-period) = dx + period, or dx - 0 = dx
      const v2d pv = v2d{period, period};
      const v2l up = dx > v2d{half, half}, down = dx < v2d{-half, -half};
      dx = dx - (v2d)((up & (v2l)pv) | (down & (v2l)(-pv)));
    }
    const v2d dy = v2d{b0.y, b1.y} - v2d{a0.y, a1.y};
    const v2d ar = v2d{a0.r, a1.r}, br = v2d{b0.r, b1.r};
    const v2d rs = ar + br;
    const v2d d2 = dx * dx + dy * dy;
    const v2l touch = d2 < rs * rs;
    const int tm = __builtin_ia32_movmskpd((v2d)touch);
    if (tm == 0) {  // both apart
      pfs[k] = pfs[k + 1] = R(0);
      pdiss[k] = pdiss[k + 1] = R(0);
      flags[k] = flags[k + 1] = 0;
      return;
    }
    if (__builtin_ia32_movmskpd((v2d)(touch & ~(d2 > v2d{0.0, 0.0})))) {  // coincident centres
      one(k);
      one(k + 1);
      return;
    }
    // A lane that is apart is computed too (d2 > 0, finite or not: no trap) and ignored.
    const v2d d = __builtin_ia32_sqrtpd(d2);
    const v2d inv = v2d{1.0, 1.0} / d;
    const v2d nx = dx * inv, ny = dy * inv;
    const v2d h = rs - d;
    deepv |= (h > __builtin_ia32_minpd(br, ar)) & touch;  // minpd(b.r, a.r) is num_min(a.r, b.r)
    v2d fn;
    if constexpr (kLaw == DEM_NORMAL_HERTZ) fn = v2d{cn, cn} * h * __builtin_ia32_sqrtpd(h);
    else fn = v2d{cn, cn} * h;
    v2d ai = ar, aj = br;
    if constexpr (kLever == DEM_LEVER_CONTACT) {
      const v2d hh = h * v2d{0.5, 0.5};
      ai = ar - hh;
      aj = br - hh;
    }
    const v2d dvx = v2d{a0.vx, a1.vx} - v2d{b0.vx, b1.vx}, dvy = v2d{a0.vy, a1.vy} - v2d{b0.vy, b1.vy};
    const v2d vt = (dvy * nx - dvx * ny) + v2d{a0.w, a1.w} * ai + v2d{b0.w, b1.w} * aj;
    // tangential_force, lane by lane.
    const v2d cap = v2d{ck, ck} * fn;
    const v2d dd = v2d{dt, dt} * vt;
    const v2d trial = v2d{pfs[k], pfs[k + 1]} - v2d{cs, cs} * dd;
    const v2l sign = v2l{(long long)0x8000000000000000ull, (long long)0x8000000000000000ull};
    const v2d mag = (v2d)((v2l)trial & ~sign);
    const v2l stick = mag <= cap;
    const v2l neg = trial < v2d{0.0, 0.0};
    const v2d capped = (v2d)((v2l)cap ^ (neg & sign));  // trial < 0 ? -cap : cap
    const v2d fs = (v2d)((stick & (v2l)trial) | (~stick & (v2l)capped));
    const v2d work = cap * (mag - cap) * v2d{inv_cs, inv_cs};  // used for sliding lanes only
    const v2d gx = fn * nx + fs * ny;
    const v2d gy = fn * ny - fs * nx;
    const v2d ti = ai * fs, tj = aj * fs;
    const int st = __builtin_ia32_movmskpd((v2d)stick);
    if (tm & 1) {
      pfs[k] = fs[0];
      scatter2(k, i0, j0, !(st & 1), work[0], lo_lanes(gx, gy), ti[0], tj[0]);
    } else {
      pfs[k] = R(0);
      pdiss[k] = R(0);
      flags[k] = 0;
    }
    if (tm & 2) {
      pfs[k + 1] = fs[1];
      scatter2(k + 1, i1, j1, !(st & 2), work[1], hi_lanes(gx, gy), ti[1], tj[1]);
    } else {
      pfs[k + 1] = R(0);
      pdiss[k + 1] = R(0);
      flags[k + 1] = 0;
    }
  }

#if DEM_PAIR_AVX2
  // Pairs k .. k + 3 at once, as two() does for two: every lane the same IEEE operations
  // on the same operands as one(), the forces then added pair by pair in list order.
  // Four pairs that are all apart, or with coincident centres, go through two().
  __attribute__((always_inline)) DEM_AVX2 inline void four(uint32_t k) {
    const PairIJ* pk = pairs + k;
    const Body<R>& a0 = body[pk[0].i];
    const Body<R>& a1 = body[pk[1].i];
    const Body<R>& a2 = body[pk[2].i];
    const Body<R>& a3 = body[pk[3].i];
    const Body<R>& b0 = body[pk[0].j];
    const Body<R>& b1 = body[pk[1].j];
    const Body<R>& b2 = body[pk[2].j];
    const Body<R>& b3 = body[pk[3].j];
    v4d dx = v4d{b0.x, b1.x, b2.x, b3.x} - v4d{a0.x, a1.x, a2.x, a3.x};
    if constexpr (kPeriodic) {
      const v4d pv = v4d{period, period, period, period};
      const v4d hv = v4d{half, half, half, half};
      const v4l up = dx > hv, down = dx < -hv;
      dx = dx - (v4d)((up & (v4l)pv) | (down & (v4l)(-pv)));
    }
    const v4d dy = v4d{b0.y, b1.y, b2.y, b3.y} - v4d{a0.y, a1.y, a2.y, a3.y};
    const v4d ar = v4d{a0.r, a1.r, a2.r, a3.r}, br = v4d{b0.r, b1.r, b2.r, b3.r};
    const v4d rs = ar + br;
    const v4d d2 = dx * dx + dy * dy;
    const v4d zero = v4d{0.0, 0.0, 0.0, 0.0};
    const v4l touch = d2 < rs * rs;
    const int tm = __builtin_ia32_movmskpd256((v4d)touch);
    if (tm == 0 || __builtin_ia32_movmskpd256((v4d)(touch & ~(d2 > zero)))) {
      two(k);  // all apart (cheap there), or coincident centres (one() in two())
      two(k + 2);
      return;
    }
    // A lane that is apart is computed too (d2 > 0, finite or not: no trap) and ignored.
    const v4d d = __builtin_ia32_sqrtpd256(d2);
    const v4d one4 = v4d{1.0, 1.0, 1.0, 1.0};
    const v4d inv = one4 / d;
    const v4d nx = dx * inv, ny = dy * inv;
    const v4d h = rs - d;
    deepv4 |= (h > __builtin_ia32_minpd256(br, ar)) & touch;  // minpd(b.r, a.r) is num_min(a.r, b.r)
    const v4d cnv = v4d{cn, cn, cn, cn};
    v4d fn;
    if constexpr (kLaw == DEM_NORMAL_HERTZ) fn = cnv * h * __builtin_ia32_sqrtpd256(h);
    else fn = cnv * h;
    v4d ai = ar, aj = br;
    if constexpr (kLever == DEM_LEVER_CONTACT) {
      const v4d hh = h * v4d{0.5, 0.5, 0.5, 0.5};
      ai = ar - hh;
      aj = br - hh;
    }
    const v4d dvx = v4d{a0.vx, a1.vx, a2.vx, a3.vx} - v4d{b0.vx, b1.vx, b2.vx, b3.vx};
    const v4d dvy = v4d{a0.vy, a1.vy, a2.vy, a3.vy} - v4d{b0.vy, b1.vy, b2.vy, b3.vy};
    const v4d vt = (dvy * nx - dvx * ny) + v4d{a0.w, a1.w, a2.w, a3.w} * ai + v4d{b0.w, b1.w, b2.w, b3.w} * aj;
    // tangential_force, lane by lane.
    const v4d cap = v4d{ck, ck, ck, ck} * fn;
    const v4d dd = v4d{dt, dt, dt, dt} * vt;
    v4d fs_old;
    __builtin_memcpy(&fs_old, pfs + k, sizeof fs_old);
    const v4d trial = fs_old - v4d{cs, cs, cs, cs} * dd;
    const long long sb = (long long)0x8000000000000000ull;
    const v4l sign = v4l{sb, sb, sb, sb};
    const v4d mag = (v4d)((v4l)trial & ~sign);
    const v4l stick = mag <= cap;
    const v4l neg = trial < zero;
    const v4d capped = (v4d)((v4l)cap ^ (neg & sign));  // trial < 0 ? -cap : cap
    const v4d fs = (v4d)((stick & (v4l)trial) | (~stick & (v4l)capped));
    const v4d work = cap * (mag - cap) * v4d{inv_cs, inv_cs, inv_cs, inv_cs};  // sliding lanes only
    const v4d gx = fn * nx + fs * ny;
    const v4d gy = fn * ny - fs * nx;
    const v4d ti = ai * fs, tj = aj * fs;
    const int st = __builtin_ia32_movmskpd256((v4d)stick);
    const v4d glo = __builtin_shufflevector(gx, gy, 0, 4, 2, 6);  // (gx, gy) of lanes 0 and 2
    const v4d ghi = __builtin_shufflevector(gx, gy, 1, 5, 3, 7);  // of lanes 1 and 3
    lane4<0>(k, tm, st, fs, work, __builtin_shufflevector(glo, glo, 0, 1), ti, tj);
    lane4<1>(k, tm, st, fs, work, __builtin_shufflevector(ghi, ghi, 0, 1), ti, tj);
    lane4<2>(k, tm, st, fs, work, __builtin_shufflevector(glo, glo, 2, 3), ti, tj);
    lane4<3>(k, tm, st, fs, work, __builtin_shufflevector(ghi, ghi, 2, 3), ti, tj);
  }
  // The forces of lane L of four() (pair k + L), or its reset when apart. A template, so
  // every lane index is a constant (a loop over them went through the stack).
  template <int L>
  __attribute__((always_inline)) DEM_AVX2 inline void lane4(uint32_t k, int tm, int st, v4d fs, v4d work, v2d g,
                                                            v4d ti, v4d tj) {
    if (tm & (1 << L)) {
      pfs[k + L] = fs[L];
      scatter2(k + L, pairs[k + L].i, pairs[k + L].j, !(st & (1 << L)), work[L], g, ti[L], tj[L]);
    } else {
      pfs[k + L] = R(0);
      pdiss[k + L] = R(0);
      flags[k + L] = 0;
    }
  }
  v4l deepv4 = v4l{0, 0, 0, 0};
  DEM_AVX2 void finish4() { deep |= __builtin_ia32_movmskpd256((v4d)deepv4) != 0; }
#endif
#endif
};

// kPrefetch: in a large world the discs j of the pairs kAhead further on are fetched
// ahead (the i come in increasing order, the j are scattered; past about 1e4 discs, 96
// bytes each, they no longer fit in a 1 MB L2). Measured: -12% per step at 1e5 discs,
// neutral at 1e4; in a small world it only adds instructions, so it is a separate loop.
template <class R, bool kPeriodic, int kLaw, int kLever, bool kPrefetch>
__attribute__((noinline)) void pair_loop(World<R>& w, PassCounts<R>* pc) {
  PairPass<R, kPeriodic, kLaw, kLever> pp(w);
  uint32_t k = 0;
  const uint32_t np = w.np;
#if DEM_PAIR_SIMD
  if constexpr (Num<R>::kFloatingPoint) {
    constexpr uint32_t kAhead = 16;
    if constexpr (kPrefetch) {
      const PairIJ* pairs = pp.pairs;
      const Body<R>* body = pp.body;
      const Vec3<R>* f = pp.f;
      for (; k + kAhead + 1 < np; k += 2) {
        const uint32_t j0 = pairs[k + kAhead].j, j1 = pairs[k + kAhead + 1].j;
        __builtin_prefetch(&body[j0]);
        __builtin_prefetch(&f[j0], 1);
        __builtin_prefetch(&body[j1]);
        __builtin_prefetch(&f[j1], 1);
        pp.two(k);
      }
    }
    for (; k + 1 < np; k += 2) pp.two(k);
    pp.finish();
  }
#endif
  for (; k < np; ++k) pp.one(k);
  pc->contacts = pp.contacts;
  pc->sliding += pp.sliding;
  pc->deep |= pp.deep;
  pc->plastic_dd = pp.plastic;
}

#if DEM_PAIR_AVX2
// pair_loop with four pairs per step (PairPass::four), compiled for AVX2.
template <class R, bool kPeriodic, int kLaw, int kLever, bool kPrefetch>
__attribute__((noinline)) DEM_AVX2 void pair_loop4(World<R>& w, PassCounts<R>* pc) {
  PairPass<R, kPeriodic, kLaw, kLever> pp(w);
  uint32_t k = 0;
  const uint32_t np = w.np;
  if constexpr (kPrefetch) {
    constexpr uint32_t kAhead = 16;
    const PairIJ* pairs = pp.pairs;
    for (; k + kAhead + 3 < np; k += 4) {
      for (uint32_t l = 0; l < 4; ++l) {
        const uint32_t j = pairs[k + kAhead + l].j;
        __builtin_prefetch(&pp.body[j]);
        __builtin_prefetch(&pp.f[j], 1);
      }
      pp.four(k);
    }
  }
  for (; k + 3 < np; k += 4) pp.four(k);
  for (; k + 1 < np; k += 2) pp.two(k);
  for (; k < np; ++k) pp.one(k);
  pp.finish();
  pp.finish4();
  pc->contacts = pp.contacts;
  pc->sliding += pp.sliding;
  pc->deep |= pp.deep;
  pc->plastic_dd = pp.plastic;
}
#endif

template <class R, bool kPeriodic, int kLaw, int kLever>
void pair_pass(World<R>& w, PassCounts<R>* pc) {
  constexpr uint32_t kPrefetchDiscs = 8192;
#if DEM_PAIR_AVX2
  if constexpr (Num<R>::kFloatingPoint) {
    if (w.avx2) {
      if (w.n >= kPrefetchDiscs) pair_loop4<R, kPeriodic, kLaw, kLever, true>(w, pc);
      else pair_loop4<R, kPeriodic, kLaw, kLever, false>(w, pc);
      return;
    }
  }
#endif
  if (DEM_PAIR_SIMD && Num<R>::kFloatingPoint && w.n >= kPrefetchDiscs)
    pair_loop<R, kPeriodic, kLaw, kLever, true>(w, pc);
  else
    pair_loop<R, kPeriodic, kLaw, kLever, false>(w, pc);
}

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

// Viscous terms (eq 10), accelerations (eqs 13-14), and what the next step needs to
// know: the largest move of the coming step (the list's travel bound, world_step), and
// the largest speed (rest criterion). Returns false when the state is no longer finite.
template <class R, bool kEuler, bool kRest>
bool finish_pass(World<R>& w) {
  const R dt = w.p.dt, cv = w.p.cv, cvr = w.p.cv_rot, huge = Num<R>::huge();
  R pred = R(0), speed2 = R(0);
  bool ok = true;
  for (uint32_t i = 0, n = w.n; i < n; ++i) {
    const Body<R>& b = w.body[i];
    Vec3<R>& a = w.acc[i];
#if DEM_PAIR_SIMD
    if constexpr (Num<R>::kFloatingPoint) {  // (x, y) in two lanes: the same operations
      const v2d vxy = load2(&b.vx);
      const v2d axy = (load2(&a.x) - v2d{cv, cv} * vxy) * v2d{b.inv_mass, b.inv_mass};
      a.z = (a.z - cvr * b.w) * b.inv_inertia;
      store2(&a.x, axy);
      const v2d dtv = v2d{dt, dt};
      v2d m;
      if constexpr (kEuler) m = vxy * dtv;
      else m = (vxy + axy * dtv) * dtv;
      const v2d q = m * m;
      const R p2 = q[0] + q[1];
      ok &= static_cast<int>(p2 < huge) & static_cast<int>(Num<R>::abs(b.w) < huge);
      pred = num_max(pred, p2);
      if constexpr (kRest) speed2 = num_max(speed2, disc_speed2(b));
      continue;
    }
#endif
    const R fx = a.x - cv * b.vx;
    const R fy = a.y - cv * b.vy;
    const R tq = a.z - cvr * b.w;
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
    ok &= static_cast<int>(p2 < huge) & static_cast<int>(Num<R>::abs(b.w) < huge);
    pred = num_max(pred, p2);
    if constexpr (kRest) speed2 = num_max(speed2, disc_speed2(b));
  }
  w.next_move = Num<R>::sqrt(pred);
  if constexpr (kRest) w.max_speed2 = speed2;
  return ok;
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
