// pair_pass.h - the disc-disc contacts of a force pass (eqs 4-9 through contact_law.h)
// over the sorted near-pair list: one pair at a time (scalar, and the fixed-point type),
// two per SSE2 vector, four per AVX2 vector where the processor has it. Every path does
// the scalar code's IEEE operations on the same operands and adds the forces pair by
// pair in (i, j) order, so all three give the same bits. Private to step.cpp.
#ifndef DEM_PAIR_PASS_H
#define DEM_PAIR_PASS_H

#include "contact_law.h"
#include "neighbor.h"
#include "pass_counts.h"
#include "simd.h"
#include "world.h"

namespace dem {

namespace {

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

}  // namespace

}  // namespace dem
#endif
