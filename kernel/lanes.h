// lanes.h - the lane types the contact law is written over, and the few operations it
// needs beyond + - * / and the comparisons: select, abs, sqrt, min, masks.
//
// A lane type is one number (double, or the fixed-point type: one contact at a time) or
// a vector of doubles (v2d: two contacts per SSE2 vector; v4d: four per AVX2 vector,
// defined only in the translation units compiled for AVX2 or AVX-512; v8d: eight per
// AVX-512 vector, only in those compiled for AVX-512), or of Fixed (fx8: eight per
// AVX-512 vector, fixed_lanes.h). Every operation does in each lane
// what the scalar operation does on the same operands, so the law gives the same bits
// on every lane type. rows/unrows move whole Body and accumulator rows in and out of
// lanes (pair_pass.h, disc_lanes.h).
//
// Everything here has internal linkage (an anonymous namespace): each wide translation
// unit instantiates its own copies under its target, and they can never be mixed with
// the baseline ones by the linker.
#ifndef DEM_LANES_H
#define DEM_LANES_H

#include "neighbor.h"
#include "num.h"
#include "simd.h"

namespace dem {

namespace {

template <class L>
struct Lanes;

// f(Ix<0>{}), .., f(Ix<N - 1>{}) in order, each lane index a constant (a loop over the
// lanes of a vector went through the stack).
template <int l>
struct Ix {
  static constexpr int v = l;
};
template <int N, int l = 0, class F>
__attribute__((always_inline)) inline void each_lane(F&& f) {
  if constexpr (l < N) {
    f(Ix<l>{});
    each_lane<N, l + 1>(f);
  }
}

// One number per lane (double or Fixed): a mask is a bool.
template <class R>
struct ScalarLanes {
  using Mask = bool;
  static constexpr int kN = 1;
  static constexpr bool kRows = false;  // no rows(): fields gathered one by one (make)
  // x * (1/c) may stand for x / c (Num<R>::kReciprocalOk: double, not fixed point).
  static constexpr bool kReciprocalOk = Num<R>::kReciprocalOk;
  __attribute__((always_inline)) static inline R zero() { return R(0); }
  __attribute__((always_inline)) static inline R splat(R v) { return v; }
  template <class F>
  __attribute__((always_inline)) static inline R make(F f) {
    return f(0);
  }
  template <class F>
  __attribute__((always_inline)) static inline bool make_mask(F f) {
    return f(0);
  }
  __attribute__((always_inline)) static inline R load(const R* p) { return *p; }
  __attribute__((always_inline)) static inline R sel(bool m, R a, R b) { return m ? a : b; }
  // m ? -v : v (for a double: v with its sign bit flipped where m).
  __attribute__((always_inline)) static inline R neg_if(bool m, R v) { return m ? -v : v; }
  __attribute__((always_inline)) static inline R abs(R v) { return Num<R>::abs(v); }
  __attribute__((always_inline)) static inline R sqrt(R v) { return Num<R>::sqrt(v); }
  __attribute__((always_inline)) static inline R min(R a, R b) { return num_min(a, b); }
  __attribute__((always_inline)) static inline bool and_(bool a, bool b) { return a && b; }
  __attribute__((always_inline)) static inline bool or_(bool a, bool b) { return a || b; }
  __attribute__((always_inline)) static inline bool not_(bool a) { return !a; }
  __attribute__((always_inline)) static inline int bits(bool m) { return m ? 1 : 0; }
  // Minimum-image x separation (neighbor.h).
  __attribute__((always_inline)) static inline R wrap(R dx, R period, R half) { return wrap_dx(dx, period, half); }
};

template <>
struct Lanes<double> : ScalarLanes<double> {};
template <>
struct Lanes<Fixed> : ScalarLanes<Fixed> {};

// What the vectors of doubles (v2d, v4d, v8d) do alike, over the compilers' vector
// extensions: the masks' logic, select, sign flips and the periodic wrap. D, the lane
// type, adds what takes its target's own instructions (zero, splat, loads, square root,
// min, bits, rows).
template <class V, class D>
struct VectorLanes {
  using Mask = decltype(V{} < V{});  // the compiler's comparison result (long or long long lanes)
  static constexpr int kN = static_cast<int>(sizeof(V) / sizeof(double));
  static constexpr bool kReciprocalOk = true;
  __attribute__((always_inline)) static inline V sel(Mask m, V a, V b) { return (V)((m & (Mask)a) | (~m & (Mask)b)); }
  // The sign bit in every lane.
  __attribute__((always_inline)) static inline Mask sign() { return (Mask)D::splat(-0.0); }
  __attribute__((always_inline)) static inline V neg_if(Mask m, V v) { return (V)((Mask)v ^ (m & sign())); }
  __attribute__((always_inline)) static inline V abs(V v) { return (V)((Mask)v & ~sign()); }
  __attribute__((always_inline)) static inline Mask and_(Mask a, Mask b) { return a & b; }
  __attribute__((always_inline)) static inline Mask or_(Mask a, Mask b) { return a | b; }
  __attribute__((always_inline)) static inline Mask not_(Mask a) { return ~a; }
  // wrap_dx per lane: dx - period, dx - (-period) = dx + period, or dx - 0 = dx.
  __attribute__((always_inline)) static inline V wrap(V dx, double period, double half) {
    const V pv = D::splat(period);
    const Mask up = dx > D::splat(half), down = dx < D::splat(-half);
    return dx - (V)((up & (Mask)pv) | (down & (Mask)(-pv)));
  }
};

#if DEM_PAIR_SIMD
// Two doubles per SSE2 vector (baseline on x86-64).
template <>
struct Lanes<v2d> : VectorLanes<v2d, Lanes<v2d>> {
  static constexpr bool kRows = false;
  __attribute__((always_inline)) static inline v2d zero() { return v2d{0.0, 0.0}; }
  __attribute__((always_inline)) static inline v2d splat(double v) { return v2d{v, v}; }
  // The (x, y) force of each lane as one vector: {gx[l], gy[l]} (unpcklpd, unpckhpd).
  struct XY {
    v2d gx, gy;
    __attribute__((always_inline)) XY(v2d x, v2d y) : gx(x), gy(y) {}
    template <int l>
    __attribute__((always_inline)) v2d get() const {
      if constexpr (l == 0) return lo_lanes(gx, gy);
      else return hi_lanes(gx, gy);
    }
  };
  template <class F>
  __attribute__((always_inline)) static inline v2d make(F f) {
    return v2d{f(0), f(1)};
  }
  template <class F>
  __attribute__((always_inline)) static inline Mask make_mask(F f) {
    return Mask{f(0) ? -1 : 0, f(1) ? -1 : 0};
  }
  __attribute__((always_inline)) static inline v2d load(const double* p) { return load2(p); }
  __attribute__((always_inline)) static inline v2d sqrt(v2d v) { return __builtin_ia32_sqrtpd(v); }
  // minpd(b, a) is b < a ? b : a per lane, num_min(a, b).
  __attribute__((always_inline)) static inline v2d min(v2d a, v2d b) { return __builtin_ia32_minpd(b, a); }
  __attribute__((always_inline)) static inline int bits(Mask m) { return __builtin_ia32_movmskpd((v2d)m); }
};
#endif

// The AVX2 lanes, only in the translation units compiled for AVX2 or beyond (avx2_begin.h
// defines DEM_LANES_AVX2 and the target before this file is included;
// disc_lanes_avx512.cpp defines it for disc_lanes.h's templates).
#if DEM_PAIR_AVX2 && defined(DEM_LANES_AVX2)
template <>
struct Lanes<v4d> : VectorLanes<v4d, Lanes<v4d>> {
  static constexpr bool kRows = true;  // rows(): bodies loaded whole and transposed
  __attribute__((always_inline)) static inline v4d zero() { return v4d{0.0, 0.0, 0.0, 0.0}; }
  __attribute__((always_inline)) static inline v4d splat(double v) { return v4d{v, v, v, v}; }
  // {gx[l], gy[l]} per lane: (x, y) of lanes 0 and 2 in one vector, of 1 and 3 in another,
  // then their halves.
  struct XY {
    v4d glo, ghi;
    __attribute__((always_inline)) XY(v4d x, v4d y)
        : glo(__builtin_shufflevector(x, y, 0, 4, 2, 6)), ghi(__builtin_shufflevector(x, y, 1, 5, 3, 7)) {}
    template <int l>
    __attribute__((always_inline)) v2d get() const {
      if constexpr (l % 2 == 0) return __builtin_shufflevector(glo, glo, l, l + 1);
      else return __builtin_shufflevector(ghi, ghi, l - 1, l);
    }
  };
  // Lane l's {a[l], b[l], c[l], d[l]} as one vector: a pair's force as a whole
  // accumulator row (x, y, z, theta), added with one load, add and store per disc.
  struct Rows {
    v4d r[4];
    __attribute__((always_inline)) Rows(v4d a, v4d b, v4d c, v4d d) {
      const v4d in[4] = {a, b, c, d};
      rows([&](int l) { return reinterpret_cast<const double*>(&in[l]); }, r);
    }
    template <int l>
    __attribute__((always_inline)) v4d get() const {
      return r[l];
    }
  };
  template <class F>
  __attribute__((always_inline)) static inline v4d make(F f) {
    return v4d{f(0), f(1), f(2), f(3)};
  }
  // Four rows of four doubles (p(l)[0..3], 32 bytes each) as four lane vectors, out[k]
  // = {p(0)[k], .., p(3)[k]}: four loads and a 4x4 transpose (eight shuffles) instead of
  // sixteen scalar loads and their inserts. The values are the rows' own: no bit changes.
  template <class P>
  __attribute__((always_inline)) static inline void rows(P p, v4d out[4]) {
    const v4d r0 = load(p(0)), r1 = load(p(1)), r2 = load(p(2)), r3 = load(p(3));
    const v4d t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6);  // a0 a1 c0 c1
    const v4d t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);  // b0 b1 d0 d1
    const v4d t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6);  // a2 a3 c2 c3
    const v4d t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);  // b2 b3 d2 d3
    out[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    out[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    out[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    out[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  }
  // rows' inverse: four lane vectors in[k] stored as four rows, p(l)[k] = in[k][l] (the
  // 4x4 transpose is its own inverse).
  template <class P>
  __attribute__((always_inline)) static inline void unrows(const v4d in[4], P p) {
    v4d r[4];
    rows([&](int l) { return reinterpret_cast<const double*>(&in[l]); }, r);
    each_lane<4>([&](auto l) { __builtin_memcpy(p(l.v), &r[l.v], sizeof(v4d)); });
  }
  template <class F>
  __attribute__((always_inline)) static inline Mask make_mask(F f) {
    return Mask{f(0) ? -1 : 0, f(1) ? -1 : 0, f(2) ? -1 : 0, f(3) ? -1 : 0};
  }
  __attribute__((always_inline)) static inline v4d load(const double* p) {
    v4d v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  }
  __attribute__((always_inline)) static inline void store(double* p, v4d v) { __builtin_memcpy(p, &v, sizeof v); }
  __attribute__((always_inline)) static inline v4d sqrt(v4d v) { return __builtin_ia32_sqrtpd256(v); }
  __attribute__((always_inline)) static inline v4d min(v4d a, v4d b) { return __builtin_ia32_minpd256(b, a); }
  __attribute__((always_inline)) static inline int bits(Mask m) { return __builtin_ia32_movmskpd256((v4d)m); }
};
#endif

// The AVX-512 lanes, only in the translation units compiled for AVX-512 (their
// avx512_begin.h defines DEM_LANES_AVX512 and the target before this file is included).
// Eight pairs per vector and 32 registers: the law's constants and both discs' fields fit
// without the spills of the AVX2 block.
#if DEM_PAIR_AVX512 && defined(DEM_LANES_AVX512)
template <>
struct Lanes<v8d> : VectorLanes<v8d, Lanes<v8d>> {
  static constexpr bool kRows = true;
  __attribute__((always_inline)) static inline v8d zero() { return v8d{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}; }
  __attribute__((always_inline)) static inline v8d splat(double v) { return v8d{v, v, v, v, v, v, v, v}; }
  // {gx[l], gy[l]} per lane: (x, y) of the even lanes in one vector, of the odd in another.
  struct XY {
    v8d glo, ghi;
    __attribute__((always_inline)) XY(v8d x, v8d y)
        : glo(__builtin_shufflevector(x, y, 0, 8, 2, 10, 4, 12, 6, 14)),
          ghi(__builtin_shufflevector(x, y, 1, 9, 3, 11, 5, 13, 7, 15)) {}
    template <int l>
    __attribute__((always_inline)) v2d get() const {
      if constexpr (l % 2 == 0) return __builtin_shufflevector(glo, glo, l, l + 1);
      else return __builtin_shufflevector(ghi, ghi, l - 1, l);
    }
  };
  // Lane l's {a[l], b[l], c[l], d[l]} as one four-double vector (Lanes<v4d>::Rows):
  // lanes m and m + 4 in the halves of r[m].
  struct Rows {
    v8d r[4];
    __attribute__((always_inline)) Rows(v8d a, v8d b, v8d c, v8d d) {
      const v8d in[4] = {a, b, c, d};
      transpose_halves(in, r);
    }
    template <int l>
    __attribute__((always_inline)) v4d get() const {
      if constexpr (l < 4) return __builtin_shufflevector(r[l], r[l], 0, 1, 2, 3);
      else return __builtin_shufflevector(r[l - 4], r[l - 4], 4, 5, 6, 7);
    }
  };
  template <class F>
  __attribute__((always_inline)) static inline v8d make(F f) {
    return v8d{f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)};
  }
  // Eight rows of four doubles as four lane vectors, out[k] = {p(0)[k], .., p(7)[k]}: rows
  // l and l + 4 share a vector (its two halves), and each half is transposed as
  // Lanes<v4d>::rows does it.
  template <class P>
  __attribute__((always_inline)) static inline void rows(P p, v8d out[4]) {
    const v8d r[4] = {pair_rows(p(0), p(4)), pair_rows(p(1), p(5)), pair_rows(p(2), p(6)), pair_rows(p(3), p(7))};
    transpose_halves(r, out);
  }
  // The 4x4 transpose of Lanes<v4d>::rows in each half: out[k] = {in[0][k], .., in[3][k]
  // | in[0][4 + k], .., in[3][4 + k]}.
  __attribute__((always_inline)) static inline void transpose_halves(const v8d in[4], v8d out[4]) {
    const v8d t0 = __builtin_shufflevector(in[0], in[1], 0, 8, 2, 10, 4, 12, 6, 14);
    const v8d t1 = __builtin_shufflevector(in[0], in[1], 1, 9, 3, 11, 5, 13, 7, 15);
    const v8d t2 = __builtin_shufflevector(in[2], in[3], 0, 8, 2, 10, 4, 12, 6, 14);
    const v8d t3 = __builtin_shufflevector(in[2], in[3], 1, 9, 3, 11, 5, 13, 7, 15);
    out[0] = __builtin_shufflevector(t0, t2, 0, 1, 8, 9, 4, 5, 12, 13);
    out[1] = __builtin_shufflevector(t1, t3, 0, 1, 8, 9, 4, 5, 12, 13);
    out[2] = __builtin_shufflevector(t0, t2, 2, 3, 10, 11, 6, 7, 14, 15);
    out[3] = __builtin_shufflevector(t1, t3, 2, 3, 10, 11, 6, 7, 14, 15);
  }
  // rows' inverse: four lane vectors in[k] stored as eight rows, p(l)[k] = in[k][l]. The
  // same shuffles on in[] give {row m, row m + 4} in vector m.
  template <class P>
  __attribute__((always_inline)) static inline void unrows(const v8d in[4], P p) {
    v8d r[4];
    transpose_halves(in, r);
    each_lane<4>([&](auto m) {
      const v4d lo = __builtin_shufflevector(r[m.v], r[m.v], 0, 1, 2, 3);
      const v4d hi = __builtin_shufflevector(r[m.v], r[m.v], 4, 5, 6, 7);
      __builtin_memcpy(p(m.v), &lo, sizeof lo);
      __builtin_memcpy(p(m.v + 4), &hi, sizeof hi);
    });
  }
  // Row a (4 doubles) in the low half, row b in the high half. GCC 12 loads b and then
  // joins the halves with a shuffle; its insert builtin takes b from memory in the same
  // instruction (vinsertf64x4 with a memory operand, which clang makes of the shuffle
  // itself): one instruction less per row pair, 16 per block of the pair pass.
  __attribute__((always_inline)) static inline v8d pair_rows(const double* a, const double* b) {
    v4d lo, hi;
    __builtin_memcpy(&lo, a, sizeof lo);
    __builtin_memcpy(&hi, b, sizeof hi);
#if defined(__GNUC__) && !defined(__clang__)
    const v8d w = __builtin_shufflevector(lo, lo, 0, 1, 2, 3, -1, -1, -1, -1);
    return __builtin_ia32_insertf64x4_mask(w, hi, 1, w, static_cast<unsigned char>(0xff));
#else
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#endif
  }
  template <class F>
  __attribute__((always_inline)) static inline Mask make_mask(F f) {
    return Mask{f(0) ? -1 : 0, f(1) ? -1 : 0, f(2) ? -1 : 0, f(3) ? -1 : 0,
                f(4) ? -1 : 0, f(5) ? -1 : 0, f(6) ? -1 : 0, f(7) ? -1 : 0};
  }
  __attribute__((always_inline)) static inline v8d load(const double* p) {
    v8d v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  }
  __attribute__((always_inline)) static inline void store(double* p, v8d v) { __builtin_memcpy(p, &v, sizeof v); }
  // The lanes l with bit l of m set stored (vmovupd with a mask: the others untouched).
  __attribute__((always_inline)) static inline void store_lanes(double* p, v8d v, int m) {
    __builtin_ia32_storeupd512_mask(p, v, static_cast<unsigned char>(m));
  }
  // vsqrtpd, correctly rounded as sqrtsd (4: the current rounding direction).
  __attribute__((always_inline)) static inline v8d sqrt(v8d v) {
#if defined(__clang__)
    return __builtin_ia32_sqrtpd512(v, 4);
#else
    return __builtin_ia32_sqrtpd512_mask(v, v, (unsigned char)0xff, 4);
#endif
  }
  // b < a ? b : a per lane: minpd(b, a), num_min(a, b).
  __attribute__((always_inline)) static inline v8d min(v8d a, v8d b) { return sel(b < a, b, a); }
  // vpmovq2m: each lane's sign bit.
  __attribute__((always_inline)) static inline int bits(Mask m) { return __builtin_ia32_cvtq2mask512((v8l)m); }
};
#endif

}  // namespace

}  // namespace dem
#endif
