// pair_pass.h - the disc-disc contacts of a force pass over the sorted near-pair list:
// gather N pairs into lanes, the contact law (contact_law.h), scatter their forces pair
// by pair in (i, j) order. N is 1 (the scalar level, double or fixed point), 2 (an SSE2
// vector), 4 (an AVX2 vector: pair_pass_avx2.cpp instantiates this file for AVX2) or 8
// (an AVX-512 vector: pair_pass_avx512.cpp, which takes the geometry of two or three
// blocks before their laws: pair_loop; and eight Fixed per vector for a fixed-point
// world, pair_pass_avx512_fixed.cpp, fixed_lanes.h). Every lane does the scalar code's IEEE
// operations on the same operands and the forces are added in the same order, so every
// level gives the same bits. Private to the force pass.
#ifndef DEM_PAIR_PASS_H
#define DEM_PAIR_PASS_H

#include "contact_law.h"
#include "lanes.h"
#include "neighbor.h"
#include "pass_counts.h"
#include "simd.h"
#include "world.h"

namespace dem {

namespace {

// The masks a block of L accumulates over the pass: an overlap beyond a radius, a
// rate-law contact beyond its stability limit.
template <class L>
struct LaneAcc {
  typename Lanes<L>::Mask deep, stiff;
};

template <class L>
inline LaneAcc<L> lane_acc_zero() {
  const auto none = Lanes<L>::make_mask([](int) { return false; });
  return LaneAcc<L>{none, none};
}

// kSpreadBits.v[m]: bit l of m as byte l (1 or 0), for a block's flags in one store.
struct SpreadBits {
  uint64_t v[256];
  constexpr SpreadBits() : v() {
    for (int m = 0; m < 256; ++m) {
      uint64_t s = 0;
      for (int l = 0; l < 8; ++l)
        if ((m >> l) & 1) s |= uint64_t(1) << (8 * l);
      v[m] = s;
    }
  }
};
constexpr SpreadBits kSpreadBits{};

// kDefer: the owner-computes pass of one chunk of the parallel step (pass_counts.h): a
// touching pair's force goes to a disc's accumulator unless the disc is dirty, and to
// out when either disc is; the sliding pairs' work goes to out; everything else
// (history, flags, counts) is the same.
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer = false>
struct PairPass {
  LawConst<R> c;
  R period, half;
  const PairIJ* pairs;
  R* pfs;
  R* pdiss;
  uint8_t* flags;
  const Body<R>* body;
  Vec3<R>* f;
  PairOuts<R>* outp;  // the chunk's part (kDefer), written back by finish()
  PairOuts<R> out;    // a copy the pass works on, its lists' lengths from 0
  R plastic;
  uint32_t contacts, sliding;

  PairPass(World<R>& w, PairOuts<R>* deferred)
      : c(law_const<R>(w.p.disc, w.p.dt)), period(w.p.period), half(w.p.period * Num<R>::from_ratio(1, 2)),
        pairs(w.pairs[w.cur]), pfs(w.pair_fs[w.cur]), pdiss(w.pair_diss[w.cur]), flags(w.pair_flags[w.cur]),
        body(w.body), f(w.acc), outp(deferred), out(deferred ? *deferred : PairOuts<R>{nullptr, nullptr, nullptr, nullptr, 0, 0}),
        plastic(R(0)), contacts(0), sliding(0) {
    out.n_work = out.n_list = 0;
  }

  // Whether disc i is dirty (kDefer only: the serial pass has none).
  __attribute__((always_inline)) inline bool dirty(uint32_t i) const {
    if constexpr (kDefer) return out.dirty[i] != 0;
    return false;
  }

  // Touching pair k's force when one of its discs is dirty (kDefer only).
  __attribute__((always_inline)) inline void keep(uint32_t k, bool di, bool dj, R gx, R gy, R ti, R tj) {
    if constexpr (kDefer) {
      if (__builtin_expect(di || dj, 0)) {
        out.f[k] = PairOut<R>{gx, gy, ti, tj};
        out.list[out.n_list++] = k;
      }
    }
  }

  // Pair k is apart: its history is dropped (docs/model.md, eq 9).
  __attribute__((always_inline)) inline void apart(uint32_t k) {
    pfs[k] = R(0);
    pdiss[k] = R(0);
    flags[k] = 0;
  }

  // Flags and plastic work of touching pair k (book without the counts), at fl = flags +
  // k and pd = pdiss + k.
  __attribute__((always_inline)) inline void history_at(uint8_t* fl, R* pd, bool slide, R work) {
    *fl = static_cast<uint8_t>(kTouching | (slide ? kSliding : 0));
    if (slide) {
      *pd = *pd + work;
      if constexpr (kDefer) out.work[out.n_work++] = work;
      else plastic = plastic + work;
    }
  }
  __attribute__((always_inline)) inline void history(uint32_t k, bool slide, R work) {
    history_at(flags + k, pdiss + k, slide, work);
  }

  // Flags, counts and plastic work of touching pair k.
  __attribute__((always_inline)) inline void book(uint32_t k, bool slide, R work) {
    ++contacts;
    if (slide) ++sliding;
    history(k, slide, work);
  }

  // A block's pairs, the accumulators and the block's history, as locals of the block's
  // law: the forces are stored as bytes (add_row's memcpy), which may alias anything
  // whose address is known, and this pass's is (block_call): read through its members,
  // the pointers were loaded again from the stack for every pair (perf annotate). Through
  // these: -4.5% per step at 1e4 discs on AVX-512, -2.5% on AVX2 (docs/performance.md).
  struct Sink {
    const PairIJ* pk;  // pairs + k
    Vec3<R>* f;
    R* pdiss;          // pdiss + k
    uint8_t* flags;    // flags + k
  };
  __attribute__((always_inline)) inline Sink sink(uint32_t k) const { return Sink{pairs + k, f, pdiss + k, flags + k}; }

  // What a block's geometry found: every pair apart, a touching pair with coincident
  // centres (lanes only: those go one pair at a time), or touching pairs to compute.
  enum : int { kGeoApart, kGeoCoincident, kGeoTouch };

  // The geometry of pairs k .. k + N - 1 (N the lanes of L) and what the law needs of
  // their discs, when the block has touching pairs (kGeoTouch). Reads the discs and the
  // block's own history only, so the next block's can be taken before this one's forces
  // are added (pair_loop).
  template <class L>
  struct Geo {
    L nx, ny, h, vt_lin, aom, ar, bom, br, inv_m, inv_ii, inv_ij;
    typename Lanes<L>::Mask touch;
    int tm;
  };
  template <class L>
  __attribute__((always_inline)) inline int geo(uint32_t k, L one, Geo<L>* g) const {
    using T = Lanes<L>;
    const PairIJ* pk = pairs + k;
    const Body<R>* bd = body;
    auto a = [pk, bd](int l) -> const Body<R>& { return bd[pk[l].i]; };
    auto b = [pk, bd](int l) -> const Body<R>& { return bd[pk[l].j]; };
    // The lanes' body fields: on AVX2 and AVX-512 each Body's two halves loaded whole and
    // transposed (Lanes::rows), else gathered field by field (the velocities once a lane
    // touches). The same values either way.
    L ax, ay, avx, avy, aom, ar, aim, aii, bx, by, bvx, bvy, bom, br, bim, bii;
    if constexpr (T::kRows) {
      static_assert(offsetof(Body<R>, y) == 8 && offsetof(Body<R>, vx) == 16 && offsetof(Body<R>, vy) == 24 &&
                        offsetof(Body<R>, omega) == 32 && offsetof(Body<R>, r) == 40 &&
                        offsetof(Body<R>, inv_mass) == 48 && offsetof(Body<R>, inv_inertia) == 56,
                    "Body is two rows of four doubles");
      L q[4];
      T::rows([&](int l) { return &a(l).x; }, q);
      ax = q[0], ay = q[1], avx = q[2], avy = q[3];
      T::rows([&](int l) { return &a(l).omega; }, q);
      aom = q[0], ar = q[1], aim = q[2], aii = q[3];
      T::rows([&](int l) { return &b(l).x; }, q);
      bx = q[0], by = q[1], bvx = q[2], bvy = q[3];
      T::rows([&](int l) { return &b(l).omega; }, q);
      bom = q[0], br = q[1], bim = q[2], bii = q[3];
    } else {
      ax = T::make([&](int l) { return a(l).x; });
      ay = T::make([&](int l) { return a(l).y; });
      ar = T::make([&](int l) { return a(l).r; });
      bx = T::make([&](int l) { return b(l).x; });
      by = T::make([&](int l) { return b(l).y; });
      br = T::make([&](int l) { return b(l).r; });
    }
    L dx = bx - ax;
    if constexpr (kPeriodic) dx = T::wrap(dx, period, half);
    const L dy = by - ay;
    const L rs = ar + br;
    const L d2 = dx * dx + dy * dy;
    const auto touch = d2 < rs * rs;
    const int tm = T::bits(touch);
    g->touch = touch;
    g->tm = tm;
    if (tm == 0) return kGeoApart;  // the common case of a near pair: nothing to compute
    L nx, ny, h;
    if constexpr (T::kN == 1) {
      pair_normal(dx, dy, d2, rs, one, &nx, &ny, &h);
    } else {
      // Coincident centres (d2 = 0, their normal is +x) go one pair at a time, so the
      // lanes need no select on the normal's critical path.
      if (T::bits(T::and_(touch, T::not_(d2 > T::zero())))) return kGeoCoincident;
      // A lane that is apart is computed too (finite or not: no trap) and ignored.
      pair_normal_nonzero(dx, dy, d2, rs, one, &nx, &ny, &h);
    }
    if constexpr (!T::kRows) {  // the rest of the fields once a lane touches
      avx = T::make([&](int l) { return a(l).vx; });
      avy = T::make([&](int l) { return a(l).vy; });
      aom = T::make([&](int l) { return a(l).omega; });
      aim = T::make([&](int l) { return a(l).inv_mass; });
      aii = T::make([&](int l) { return a(l).inv_inertia; });
      bvx = T::make([&](int l) { return b(l).vx; });
      bvy = T::make([&](int l) { return b(l).vy; });
      bom = T::make([&](int l) { return b(l).omega; });
      bim = T::make([&](int l) { return b(l).inv_mass; });
      bii = T::make([&](int l) { return b(l).inv_inertia; });
    }
    const L dvx = avx - bvx;
    const L dvy = avy - bvy;
    g->nx = nx;
    g->ny = ny;
    g->h = h;
    g->vt_lin = dvy * nx - dvx * ny;  // (v_i - v_j).t, t = (-ny, nx)
    g->aom = aom, g->ar = ar, g->bom = bom, g->br = br;
    g->inv_m = g->inv_ii = g->inv_ij = T::zero();  // kCoulomb: unused
    if constexpr (kFriction != kCoulomb) {
      g->inv_m = aim + bim;
      g->inv_ii = aii;
      g->inv_ij = bii;
    }
    return kGeoTouch;
  }

  // Pairs k .. k + N - 1: their geometry and law lane by lane, then each pair's force
  // added in list order (lane 0 first).
  template <class L>
  __attribute__((always_inline)) inline void block(uint32_t k, LaneAcc<L>& acc, const LawConst<L>& cl) {
    using T = Lanes<L>;
    Geo<L> g;
    const int s = geo<L>(k, cl.one, &g);
    if (s == kGeoApart) {
      for (int l = 0; l < T::kN; ++l) apart(k + l);
      return;
    }
    if constexpr (T::kN > 1) {
      if (s == kGeoCoincident) {
        LaneAcc<R> acc1 = lane_acc_zero<R>();
        for (int l = 0; l < T::kN; ++l) block<R>(k + l, acc1, c);
        acc.deep = T::or_(acc.deep, T::make_mask([&](int) { return acc1.deep; }));
        acc.stiff = T::or_(acc.stiff, T::make_mask([&](int) { return acc1.stiff; }));
        return;
      }
    }
    law<L>(k, g, acc, cl);
  }

  // kB blocks of lanes, k, k + N, ..: all their geometries first (their square roots and
  // divisions are long and independent), then each block's law and forces in list order.
  template <class L, int kB>
  __attribute__((always_inline)) inline void blocks(uint32_t k, LaneAcc<L>& acc, const LawConst<L>& cl) {
    constexpr uint32_t kN = Lanes<L>::kN;
    Geo<L> g[kB];
    int s[kB];
    each_lane<kB>([&](auto b) __attribute__((always_inline)) { s[b.v] = geo<L>(k + b.v * kN, cl.one, &g[b.v]); });
    each_lane<kB>([&](auto b) __attribute__((always_inline)) {
      if (s[b.v] == kGeoTouch) law<L>(k + b.v * kN, g[b.v], acc, cl);
      else block_call<L>(k + b.v * kN, acc, cl);
    });
  }

  // block out of line: the rare and the once-per-pass blocks of pair_loop, which inlined
  // tripled its code (7 -> 20 KB for AVX-512) and slowed the paper case by a third.
  template <class L>
  __attribute__((noinline)) void block_call(uint32_t k, LaneAcc<L>& acc, const LawConst<L>& cl) {
    block<L>(k, acc, cl);
  }

  // The law of a block with touching pairs (geo), and its forces and history.
  template <class L>
  __attribute__((always_inline)) inline void law(uint32_t k, const Geo<L>& gm, LaneAcc<L>& acc, const LawConst<L>& cl) {
    using T = Lanes<L>;
    const auto touch = gm.touch;
    const int tm = gm.tm;
    const L nx = gm.nx, ny = gm.ny;
    acc.deep = T::or_(acc.deep, T::and_(gm.h > T::min(gm.ar, gm.br), touch));
    typename T::Mask was_sliding = T::make_mask([](int) { return false; });
    if constexpr (kFriction != kCoulomb) {
      const uint8_t* fl = flags + k;
      was_sliding = T::make_mask([fl](int l) { return (fl[l] & kSliding) != 0; });
    }
    const LawOut<L> o = contact_law<L, kLaw, kLever, kFriction, true>(
        cl, gm.h, gm.vt_lin, gm.aom, gm.ar, gm.bom, gm.br,
        T::load(pfs + k), was_sliding, gm.inv_m, gm.inv_ii, gm.inv_ij);
    if constexpr (kFriction != kCoulomb) acc.stiff = T::or_(acc.stiff, T::and_(o.stiff, touch));
    // Force on j: fn n - fs t; on i the opposite, -fn n + fs t.
    const L gx = o.fn * nx + o.fs * ny;
    const L gy = o.fn * ny - o.fs * nx;
    const L ti = o.ai * o.fs, tj = o.aj * o.fs;
    const int st = T::bits(o.slide);
    if constexpr (T::kN == 1) {  // one pair: its work only when it slides
      pfs[k] = o.fs;
      const bool slide = st != 0;
      const R work = slide ? plastic_work<L, kFriction>(cl, o) : R(0);
      book(k, slide, work);
      const uint32_t i = pairs[k].i, j = pairs[k].j;
      const bool di = dirty(i), dj = dirty(j);
      keep(k, di, dj, gx, gy, ti, tj);
      if (!di) {
        f[i].x -= gx;
        f[i].y -= gy;
        f[i].z += ti;
      }
      if (!dj) {
        f[j].x += gx;
        f[j].y += gy;
        f[j].z += tj;
      }
    } else if constexpr (!Num<R>::kFloatingPoint) {  // fixed-point lanes (fixed_lanes.h)
#if DEM_PAIR_AVX2
      // As double's rows below, with two differences: the friction work only when a
      // touching lane slides (a division per lane), and the rows are Fixed's raw values,
      // added with Fixed's + lane by lane (Lanes<fx8>::add_row): x + (-g) is exactly
      // Fixed's x - g (poison and overflow included: -g is exact, and -poison is poison),
      // and theta + 0 is theta.
      T::store(pfs + k, T::sel(touch, o.fs, T::zero()));
      contacts += static_cast<uint32_t>(__builtin_popcount(tm));
      sliding += static_cast<uint32_t>(__builtin_popcount(st & tm));
      const L work = (st & tm) ? plastic_work<L, kFriction>(cl, o) : T::zero();
      const typename T::Rows ri(-gx, -gy, ti, T::zero()), rj(gx, gy, tj, T::zero());
      const Sink sk = sink(k);
      each_lane<T::kN>([&](auto l) __attribute__((always_inline)) {
        emit_rows<L, l.v>(sk, k, tm, st, work, ri.template get<l.v>(), rj.template get<l.v>());
      });
#endif
    } else {
#if DEM_PAIR_SIMD
      const L work = plastic_work<L, kFriction>(cl, o);  // read for the sliding lanes only
      if constexpr (T::kRows) {
        // Each lane's forces as whole accumulator rows: (-gx, -gy, ti, -0) on i, (gx, gy,
        // tj, -0) on j. x + (-g) is x - g (IEEE defines the difference so), and x + (-0)
        // is x for every x, -0 included: theta, the row's fourth double, keeps its bits.
        const L mz = T::splat(-0.0);
        const typename T::Rows ri(-gx, -gy, ti, mz), rj(gx, gy, tj, mz);
        // The block's tangential forces in one store (0 where apart), its counts at once.
        T::store(pfs + k, T::sel(touch, o.fs, T::zero()));
        contacts += static_cast<uint32_t>(__builtin_popcount(tm));
        sliding += static_cast<uint32_t>(__builtin_popcount(st & tm));
        // The serial AVX-512 pass writes the block's history at once (block_history):
        // 5-8% less per step on the paper's case, the same elsewhere within the noise
        // (docs/performance.md). AVX2 keeps it pair by pair: a first form of it made its
        // paper case 3.6-5.9% slower (16 registers).
        const Sink sk = sink(k);
        if constexpr (!kDefer && T::kN == 8) {
          block_history<L>(k, tm, st, touch, work);
          each_lane<T::kN>([&](auto l) __attribute__((always_inline)) {
            if (tm & (1 << l.v)) emit_forces<L, l.v>(sk, k, ri.template get<l.v>(), rj.template get<l.v>());
          });
        } else {
          each_lane<T::kN>([&](auto l) __attribute__((always_inline)) {
            emit_rows<L, l.v>(sk, k, tm, st, work, ri.template get<l.v>(), rj.template get<l.v>());
          });
        }
      } else {
        const typename T::XY g(gx, gy);
        each_lane<T::kN>([&](auto l) __attribute__((always_inline)) { emit<L, l.v>(k, tm, st, o.fs, work, g, ti, tj); });
      }
#endif
    }
  }

#if DEM_PAIR_SIMD
  // Lane l of a vector block: pair k + l's force added (its (x, y) as one vector), or its
  // reset when apart. A template, so every lane index is a constant (a loop over them
  // went through the stack).
  template <class L, int l>
  __attribute__((always_inline)) inline void emit(uint32_t k, int tm, int st, L fs, L work,
                                                  const typename Lanes<L>::XY& g, L ti, L tj) {
    if (!(tm & (1 << l))) {
      apart(k + l);
      return;
    }
    pfs[k + l] = fs[l];
    const bool slide = (st & (1 << l)) != 0;
    book(k + l, slide, work[l]);
    const v2d gl = g.template get<l>();
    const uint32_t i = pairs[k + l].i, j = pairs[k + l].j;
    const bool di = dirty(i), dj = dirty(j);
    keep(k + l, di, dj, gl[0], gl[1], ti[l], tj[l]);
    if (!di) {
      store2(&f[i].x, load2(&f[i].x) - gl);
      f[i].z += ti[l];
    }
    if (!dj) {
      store2(&f[j].x, load2(&f[j].x) + gl);
      f[j].z += tj[l];
    }
  }


#if DEM_PAIR_AVX2
  // emit with the forces as accumulator rows (kRows lanes: AVX2, AVX-512): one 32-byte
  // load, add and store per disc instead of two for (x, y) and z.
  // The block has stored pfs and added the counts (the rest of book: history).
  template <class L, int l, class V>
  __attribute__((always_inline)) inline void emit_rows(Sink sk, uint32_t k, int tm, int st, L work, V ri, V rj) {
    if (!(tm & (1 << l))) {
      sk.pdiss[l] = R(0);  // apart (its pfs is stored)
      sk.flags[l] = 0;
      return;
    }
    history_at(sk.flags + l, sk.pdiss + l, (st & (1 << l)) != 0, work[l]);
    emit_forces<L, l>(sk, k, ri, rj);
  }
  // The serial pass's history of a block of eight at once, what history() does pair by
  // pair: a sliding pair's plastic work added to its own, 0 for a pair apart (the lanes
  // written are those two kinds only: a masked store, and a load only when one slides),
  // the flags in one store, and the step's friction work in list order. Without a branch
  // per pair on touching and sliding.
  template <class L>
  __attribute__((always_inline)) inline void block_history(uint32_t k, int tm, int st, typename Lanes<L>::Mask touch,
                                                           L work) {
    using T = Lanes<L>;
    constexpr int kAll = (1 << T::kN) - 1;
    static_assert(T::kN == 8, "eight flags in one 64-bit store");
    const int sl = st & tm, apart = ~tm & kAll;
    if (sl) {
      const L pd = T::load(pdiss + k);
      T::store_lanes(pdiss + k, T::sel(touch, pd + work, T::zero()), sl | apart);
    } else if (apart) {
      T::store_lanes(pdiss + k, T::zero(), apart);
    }
    const uint64_t fl = kSpreadBits.v[tm] * kTouching | kSpreadBits.v[sl] * kSliding;
    __builtin_memcpy(flags + k, &fl, sizeof fl);
    for (int m = sl; m; m &= m - 1) plastic = plastic + work[__builtin_ctz(static_cast<unsigned>(m))];
  }
  // Touching pair k + l's forces added as rows (or kept, when a disc is dirty).
  template <class L, int l, class V>
  __attribute__((always_inline)) inline void emit_forces(Sink sk, uint32_t k, V ri, V rj) {
    const uint32_t i = sk.pk[l].i, j = sk.pk[l].j;
    const bool di = dirty(i), dj = dirty(j);
    keep(k + l, di, dj, row_value(rj[0]), row_value(rj[1]), row_value(ri[2]), row_value(rj[2]));
    if (!di) add_row<L>(sk.f + i, ri);
    if (!dj) add_row<L>(sk.f + j, rj);
  }
  // A row's element as R: a double, or a Fixed's raw value (fixed_lanes.h's rows).
  template <class E>
  __attribute__((always_inline)) static inline R row_value(E e) {
    if constexpr (Num<R>::kFloatingPoint) {
      return e;
    } else {
      return R::from_raw(e);
    }
  }
  // An accumulator row plus a force row: the IEEE add, or Fixed's + per raw value.
  template <class L, class V>
  __attribute__((always_inline)) static inline void add_row(Vec3<R>* a, V row) {
    static_assert(sizeof(Vec3<R>) == sizeof(V), "an accumulator is one row of four numbers");
    if constexpr (Num<R>::kFloatingPoint) {
      V v;
      __builtin_memcpy(&v, a, sizeof v);
      v = v + row;
      __builtin_memcpy(a, &v, sizeof v);
    } else {
      Lanes<L>::add_row(&a->x, row);
    }
  }
#endif
#endif

  template <class L>
  __attribute__((always_inline)) inline LawConst<L> splat_const() const {
    if constexpr (Lanes<L>::kN == 1) {
      return c;
    } else {
      using T = Lanes<L>;
      LawConst<L> v;
      v.dt = T::splat(c.dt);
      v.cn = T::splat(c.cn);
      v.cs = T::splat(c.cs);
      v.ck = T::splat(c.ck);
      v.inv_cs = T::splat(c.inv_cs);
      v.half_inv_cs = T::splat(c.half_inv_cs);
      v.two_cs = T::splat(c.two_cs);
      v.ck_kinetic = T::splat(c.ck_kinetic);
      v.rate_c = T::splat(c.rate_c);
      v.inv_v0 = T::splat(c.inv_v0);
      v.v0 = T::splat(c.v0);
      v.half = T::splat(c.half);
      v.one = T::splat(c.one);
      v.two = T::splat(c.two);
      v.friction = c.friction;
      return v;
    }
  }

  // Adds this pass's counts to *pc (a deferred pass's friction work is pair_fixup's, its
  // lists' lengths go to out).
  void finish(PassCounts<R>* pc, bool deep, bool stiff) const {
    PassCounts<R> mine;
    pass_counts_zero(&mine);
    mine.contacts = contacts;
    mine.sliding = sliding;
    mine.deep = deep;
    mine.stiff = stiff;
    pass_counts_merge(pc, mine);
    if constexpr (kDefer) {
      outp->n_work = out.n_work;
      outp->n_list = out.n_list;
    } else {
      pc->plastic_dd = pc->plastic_dd + plastic;
    }
  }
};

// A large world, whose discs j of the pairs kAhead further on are fetched ahead on the
// SSE2 and AVX2 levels (the i come in increasing order, the j are scattered; past about
// 1e4 discs, 96 bytes each, they no longer fit in a 1 MB L2). Measured: -12% per step at
// 1e5 discs, neutral at 1e4; in a small world it only adds instructions.
constexpr uint32_t kPrefetchDiscs = 8192;
// A list long enough for AVX-512's three blocks at a time (pair_loop).
constexpr uint32_t kLongList = 1024;

// The pass with lanes of L, then the rest of the list two and one pair at a time.
// kPrefetch: w.n >= kPrefetchDiscs (a separate loop). kBlocks: the blocks of AVX-512
// lanes taken at a time, 2 or 3; 1 for the other lanes.
// Pairs [k0, np) of the list (the whole list, or a chunk's segment in the parallel
// step); out: the chunk's part (kDefer), else null.
template <class L, class R, bool kPeriodic, int kLaw, int kLever, int kFriction, bool kPrefetch, bool kDefer = false,
          int kBlocks = 1>
__attribute__((noinline)) void pair_loop(World<R>& w, PassCounts<R>* pc, uint32_t k0, uint32_t np,
                                         PairOuts<R>* out) {
  PairPass<R, kPeriodic, kLaw, kLever, kFriction, kDefer> pp(w, out);
  constexpr uint32_t kN = Lanes<L>::kN;
  uint32_t k = k0;
  LaneAcc<L> acc = lane_acc_zero<L>();
  const LawConst<L> cl = pp.template splat_const<L>();
  constexpr uint32_t kAhead = 16;
  // The j discs of pairs [k1 + kAhead, k1 + kAhead + n) fetched ahead (kPrefetch).
  auto prefetch = [&](uint32_t k1, uint32_t n) __attribute__((always_inline)) {
    for (uint32_t l = 0; l < n; ++l) {
      const uint32_t j = pp.pairs[k1 + kAhead + l].j;
      __builtin_prefetch(&pp.body[j]);
      __builtin_prefetch(&pp.f[j], 1);
    }
  };
  if constexpr (kBlocks > 1) {
    // AVX-512 lanes take three blocks at a time (blocks) in a long list (the coulomb law:
    // pair_pass_avx512.cpp), two in a short one and for a long one's rest: the blocks'
    // geometries first, then their laws and forces in list order. Against one block at a time: -14% per step at 1e3
    // discs with two blocks, a further -7% at 1e3 and -10% at 1e4 with three. A short
    // list (the paper case's 117 pairs) keeps two, in its own loop: three, or two in the
    // loop that also had three, made the step 4-7% slower (its code about twice the
    // size). On AVX2 (16 registers, against 32) two blocks' values spilled: +6%
    // instructions and no time gained, so it takes one block at a time.
    // Nothing is fetched ahead: with three blocks, fetching the j discs 16 or 48 pairs
    // ahead made the step 7-9% slower at 1e4 and 1e5 discs; at 1e6 the runs disagreed
    // (-3.5% to +3.4%).
    static_assert(kN == 8 && !kPrefetch, "AVX-512 lanes, not fetched ahead");
    if constexpr (kBlocks == 3) {
      for (; k + 3 * kN - 1 < np; k += 3 * kN) pp.template blocks<L, 3>(k, acc, cl);
    }
    for (; k + 2 * kN - 1 < np; k += 2 * kN) pp.template blocks<L, 2>(k, acc, cl);
    if (k + kN - 1 < np) {
      pp.template block_call<L>(k, acc, cl);
      k += kN;
    }
  } else {
    if constexpr (kPrefetch && kN > 1) {
      for (; k + kAhead + kN - 1 < np; k += kN) {
        prefetch(k, kN);
        pp.template block<L>(k, acc, cl);
      }
    }
    for (; k + kN - 1 < np; k += kN) pp.template block<L>(k, acc, cl);
  }
  bool deep = Lanes<L>::bits(acc.deep) != 0, stiff = Lanes<L>::bits(acc.stiff) != 0;
#if DEM_PAIR_SIMD
  if constexpr (kN >= 4 && Num<R>::kFloatingPoint) {  // at most 7 pairs left: no four-lane tail for eight lanes, it
                            // cost a third of the AVX-512 unit's compile time
    LaneAcc<v2d> acc2 = lane_acc_zero<v2d>();
    const LawConst<v2d> cl2 = pp.template splat_const<v2d>();
    for (; k + 1 < np; k += 2) pp.template block<v2d>(k, acc2, cl2);
    deep |= Lanes<v2d>::bits(acc2.deep) != 0;
    stiff |= Lanes<v2d>::bits(acc2.stiff) != 0;
  }
#endif
  if constexpr (kN > 1) {
    LaneAcc<R> acc1 = lane_acc_zero<R>();
    for (; k < np; ++k) pp.template block<R>(k, acc1, pp.c);
    deep |= acc1.deep;
    stiff |= acc1.stiff;
  }
  pp.finish(pc, deep, stiff);
}

// The owner-computes pass's leftovers (pass_counts.h), chunk by chunk, so in list order:
// the forces of the pairs with a dirty disc, added to their dirty discs only (a clean
// disc's share was added by its chunk), and the friction work of the sliding pairs.
// Every dirty disc receives all its pairs here, in list order, after nothing: the serial
// pass's additions in its order; the work's sum is the serial pass's too.
// part(c): chunk c's PairOuts.
template <class R, class Part>
void pair_fixup(World<R>& w, uint32_t chunks, const Part& part, PassCounts<R>* pc) {
  const PairIJ* pairs = w.pairs[w.cur];
  Vec3<R>* f = w.acc;
  R plastic = R(0);
  for (uint32_t c = 0; c < chunks; ++c) {
    const PairOuts<R>& o = part(c);
    for (uint32_t m = 0; m < o.n_list; ++m) {
      const uint32_t k = o.list[m];
      const PairOut<R>& po = o.f[k];
      const uint32_t i = pairs[k].i, j = pairs[k].j;
      if (o.dirty[i]) {
        f[i].x -= po.gx;
        f[i].y -= po.gy;
        f[i].z += po.ti;
      }
      if (o.dirty[j]) {
        f[j].x += po.gx;
        f[j].y += po.gy;
        f[j].z += po.tj;
      }
    }
    for (uint32_t m = 0; m < o.n_work; ++m) plastic = plastic + o.work[m];
  }
  pc->plastic_dd = pc->plastic_dd + plastic;
}

// The first pair of the list whose i is >= disc (np when none).
inline uint32_t first_pair_of(const PairIJ* pairs, uint32_t np, uint32_t disc) {
  uint32_t lo = 0, hi = np;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (pairs[mid].i < disc) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

}  // namespace

}  // namespace dem
#endif
