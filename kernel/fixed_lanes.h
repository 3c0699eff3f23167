// fixed_lanes.h - eight fixed-point numbers per AVX-512 vector (fx8), and their lane type
// Lanes<fx8>: the contact law, kick, drift and finishing of the fixed-point worlds eight
// at a time (pair_pass_avx512_fixed.cpp and disc_lanes_avx512.cpp include this file
// under their AVX-512 target).
//
// Every operation gives in each lane the raw value Fixed's operation gives on the same
// operands (kernel/fixed.h): the same rounding to nearest (ties to even), the same poison
// for an overflow, a division by zero, a negative square root or a poison operand, the
// same false comparisons with poison. host_tests/test_fixed_lanes.cpp checks every
// operation lane by lane against Fixed's, on random operands and at every boundary.
//
//   + -    wrapping int64 add or subtract, poison where either operand is poison or the
//          signed result overflowed (Fixed: the CPU's overflow flag)
//   *      the 128-bit product of the magnitudes from four 32 x 32 -> 64 products
//          (vpmuludq), rounded, range-tested, its sign put back: Fixed's product is an
//          odd function, round-to-nearest-even being symmetric
//   /      a double-precision estimate of the quotient, corrected by one unit each
//          way from the remainder |a| 2^32 - q |b| (modulo 2^64), and kept only when
//          an integer certificate holds: q |b| + rem = |a| 2^32 exactly (the high
//          words compared too) with 0 <= rem < |b|, which makes q the floor whatever
//          the estimate was; a lane the certificate rejects, or outside the estimate's
//          range (a quotient of 2^51 raw or more, |b| >= 2^61 raw), takes Fixed's own
//          division. The law's quotients (1/d, the normal, the friction work) are far
//          below that range.
//   sqrt   the same: the double square root, one step each way, kept when r^2 + rem =
//          raw 2^32 exactly with -r < rem <= r (the nearest root), else Fixed's own
//
// The estimates are the only floating point, and a result never depends on them: the
// certificate is integer arithmetic, and an estimate can only be rejected (then the lane
// costs more), never change a bit (FixedLanes.IntegerCertificatesAloneDecide skews every
// estimate). The division, square root and conversions take their rounding from the
// instruction ({rn-sae}: round to nearest, no exception raised or flagged), not from the
// MXCSR; the one other operation, the scaling by 2^32, is exact. Their inputs are
// integers, never subnormal.
//
// Internal linkage, like lanes.h: compiled only in the AVX-512 translation units.
#ifndef DEM_FIXED_LANES_H
#define DEM_FIXED_LANES_H

#include "fixed.h"
#include "lanes.h"
#include "simd.h"

#if DEM_PAIR_AVX512 && defined(DEM_LANES_AVX512)

namespace dem {

namespace {

typedef unsigned long long v8u __attribute__((vector_size(64)));
typedef unsigned long long v4u __attribute__((vector_size(32)));
typedef int v16i __attribute__((vector_size(64)));

namespace fx8_detail {

// Tests only (host_tests/fixed_lanes_probe_skew.cpp): every estimate moved by an amount
// the low words cannot see (q by 2^40: q b changes by a multiple of 2^64 when 2^24
// divides b; r by 2^32: r^2 by one when 2^31 divides r), so that only the certificates'
// high words can reject it and the lanes' results must still be Fixed's.
#ifndef DEM_FX8_SKEW
#define DEM_FX8_SKEW 0
#endif
constexpr long long kSkewQ = DEM_FX8_SKEW ? (1ll << 40) : 0, kSkewR = DEM_FX8_SKEW ? (1ll << 32) : 0;

constexpr int kRnSae = 8;  // _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC
constexpr int kSae = 8;    // _MM_FROUND_NO_EXC (a truncating conversion)

__attribute__((always_inline)) inline v8l splat(long long x) { return v8l{x, x, x, x, x, x, x, x}; }
__attribute__((always_inline)) inline v8u splatu(unsigned long long x) { return v8u{x, x, x, x, x, x, x, x}; }
__attribute__((always_inline)) inline v8d splatd(double x) { return v8d{x, x, x, x, x, x, x, x}; }
__attribute__((always_inline)) inline v8l poison() { return splat(fixed_detail::kPoison); }

// Wrapping (modulo 2^64) integer arithmetic: a lane that is rejected or poison may hold
// anything, and signed overflow is not defined.
__attribute__((always_inline)) inline v8l add(v8l a, v8l b) { return (v8l)((v8u)a + (v8u)b); }
__attribute__((always_inline)) inline v8l sub(v8l a, v8l b) { return (v8l)((v8u)a - (v8u)b); }
__attribute__((always_inline)) inline v8l neg(v8l a) { return (v8l)(0 - (v8u)a); }
__attribute__((always_inline)) inline v8l mul(v8l a, v8l b) { return (v8l)((v8u)a * (v8u)b); }  // vpmullq
__attribute__((always_inline)) inline v8l shl32(v8l a) { return (v8l)((v8u)a << 32); }
__attribute__((always_inline)) inline v8l one() { return splat(1); }

// The low 32 bits of each lane of a times those of b, 64-bit products (vpmuludq).
__attribute__((always_inline)) inline v8u mul32(v8u a, v8u b) {
#if defined(__clang__)
  return (v8u)__builtin_ia32_pmuludq512((v16i)a, (v16i)b);
#else
  return (v8u)__builtin_ia32_pmuludq512_mask((v16i)a, (v16i)b, (v8l)a, (unsigned char)0xff);
#endif
}
// |v| modulo 2^64 (poison stays INT64_MIN, as Fixed's abs).
__attribute__((always_inline)) inline v8l abs64(v8l v) { return v < 0 ? neg(v) : v; }
// int64 -> double, round to nearest (exact below 2^53).
__attribute__((always_inline)) inline v8d to_d(v8l v) {
  return __builtin_ia32_cvtqq2pd512_mask(v, splatd(0.0), (unsigned char)0xff, kRnSae);
}
__attribute__((always_inline)) inline v8d div_d(v8d a, v8d b) {
#if defined(__clang__)
  return __builtin_ia32_divpd512(a, b, kRnSae);
#else
  return __builtin_ia32_divpd512_mask(a, b, a, (unsigned char)0xff, kRnSae);
#endif
}
__attribute__((always_inline)) inline v8d sqrt_d(v8d a) {
#if defined(__clang__)
  return __builtin_ia32_sqrtpd512(a, kRnSae);
#else
  return __builtin_ia32_sqrtpd512_mask(a, a, (unsigned char)0xff, kRnSae);
#endif
}
// double -> int64 toward zero, and to nearest (INT64_MIN where out of range or NaN).
__attribute__((always_inline)) inline v8l trunc_l(v8d v) {
  return __builtin_ia32_cvttpd2qq512_mask(v, splat(0), (unsigned char)0xff, kSae);
}
__attribute__((always_inline)) inline v8l round_l(v8d v) {
  return __builtin_ia32_cvtpd2qq512_mask(v, splat(0), (unsigned char)0xff, kRnSae);
}
// The high 64 bits of the 128-bit x y + c, for x < 2^52 and y < 2^62 (unsigned) and c a
// signed addend (|c| < 2^62), from four 32 x 32 products: what the division's and the
// square root's certificates compare against the dividend's or radicand's high word.
__attribute__((always_inline)) inline v8u mul_add_hi(v8u x, v8u y, v8l c) {
  const v8u xh = x >> 32, yh = y >> 32;
  const v8u ll = mul32(x, y);
  const v8u mid = mul32(xh, y) + mul32(x, yh);  // < 2^52 + 2^62
  const v8u hh = mul32(xh, yh);
  const v8u lo = ll + (mid << 32);
  const v8u carry = (v8u)(lo < ll) & splatu(1);
  const v8u s = lo + (v8u)c;
  const v8u carry2 = (v8u)(s < lo) & splatu(1);
  return hh + (mid >> 32) + carry + carry2 + (v8u)(c >> 63);  // c >> 63: -1 for c < 0
}

// vpmovq2m: each lane's sign bit.
__attribute__((always_inline)) inline int bits(v8l m) { return __builtin_ia32_cvtq2mask512(m); }



// The lanes of `slow` by Fixed's own division or square root (the estimate's range or
// its certificate failed there; rare). Out of line: inlined, they made the AVX-512 unit
// take minutes to compile.
__attribute__((noinline)) v8l div_fallback(v8l a, v8l b, v8l r, int slow) {
  while (slow != 0) {
    const int l = __builtin_ctz(static_cast<unsigned>(slow));
    r[l] = (Fixed::from_raw(a[l]) / Fixed::from_raw(b[l])).raw();
    slow &= slow - 1;
  }
  return r;
}
__attribute__((noinline)) v8l sqrt_fallback(v8l a, v8l r, int slow) {
  while (slow != 0) {
    const int l = __builtin_ctz(static_cast<unsigned>(slow));
    r[l] = Fixed::sqrt(Fixed::from_raw(a[l])).raw();
    slow &= slow - 1;
  }
  return r;
}

}  // namespace fx8_detail

// Eight Fixed raw values. The operators are Fixed's, lane by lane; comparisons give a
// mask of -1 / 0 lanes (false wherever an operand is poison).
struct fx8 {
  v8l v;

  // Lane l as a Fixed (disc_lanes.h reads the lanes as it reads v8d's).
  __attribute__((always_inline)) inline Fixed operator[](int l) const { return Fixed::from_raw(v[l]); }

  friend __attribute__((always_inline)) inline fx8 operator+(fx8 a, fx8 b) {
    using namespace fx8_detail;
    const v8l r = (v8l)((v8u)a.v + (v8u)b.v);
    const v8l bad = (a.v == poison()) | (b.v == poison()) | (((a.v ^ r) & (b.v ^ r)) < 0);
    return fx8{bad ? poison() : r};
  }
  friend __attribute__((always_inline)) inline fx8 operator-(fx8 a, fx8 b) {
    using namespace fx8_detail;
    const v8l r = (v8l)((v8u)a.v - (v8u)b.v);
    const v8l bad = (a.v == poison()) | (b.v == poison()) | (((a.v ^ b.v) & (a.v ^ r)) < 0);
    return fx8{bad ? poison() : r};
  }
  // Modulo 2^64: -poison is poison (Fixed's unary minus).
  friend __attribute__((always_inline)) inline fx8 operator-(fx8 a) { return fx8{(v8l)(0 - (v8u)a.v)}; }

  // With |a| = ah 2^32 + al and |b| = bh 2^32 + bl (ah, bh < 2^31), |a b| / 2^32 =
  // ah bh 2^32 + (ah bl + al bh) + al bl / 2^32: q, its floor, and the remainder's 32
  // bits (the low half of al bl) round it, ties to even as Fixed's product. The middle
  // sum is below 2^64 - 2^33, so adding the high half of al bl cannot wrap.
  friend __attribute__((always_inline)) inline fx8 operator*(fx8 a, fx8 b) {
    using namespace fx8_detail;
    const v8u ua = (v8u)abs64(a.v), ub = (v8u)abs64(b.v);
    const v8u ah = ua >> 32, bh = ub >> 32;
    const v8u ll = mul32(ua, ub);
    const v8u s = mul32(ah, ub) + mul32(ua, bh) + (ll >> 32);
    const v8u hh = mul32(ah, bh);
    const v8u q = (hh << 32) + s;
    const v8u lo = ll & splatu(0xffffffffu), half = splatu(0x80000000u);
    const v8l up = (lo > half) | ((lo == half) & ((q & 1) != 0));  // -1 where it rounds up
    const v8u m = q - (v8u)up;
    // Out of range: ah bh >= 2^31, or the sum (or its rounding) reaches 2^63.
    const v8l bad = (a.v == poison()) | (b.v == poison()) | (hh > splatu(0x7fffffffu)) |
                    (((v8l)s | (v8l)q | (v8l)m) < 0);
    const v8l r = (a.v ^ b.v) < 0 ? (v8l)(0 - m) : (v8l)m;
    return fx8{bad ? poison() : r};
  }

  // round(|a| 2^32 / |b|), ties to even, with its sign (fixed_detail::div_scaled).
  friend __attribute__((always_inline)) inline fx8 operator/(fx8 a, fx8 b) {
    using namespace fx8_detail;
    const v8l ua = abs64(a.v), ub = abs64(b.v);
    const v8d qd = div_d(to_d(ua) * splatd(4294967296.0), to_d(ub));
    // The estimate's relative error is below 3 2^-53 (three roundings), so below 2^51 it
    // is within 0.75 of the quotient and its truncation within one unit of the floor.
    v8l q = add(trunc_l(qd), splat(kSkewQ));
    v8l rem = sub(shl32(ua), mul(q, ub));  // |rem| < 2 |b| < 2^62
    const v8l lt = rem < 0;
    q = lt ? sub(q, one()) : q;
    rem = lt ? add(rem, ub) : rem;
    const v8l ge = rem >= ub;
    q = ge ? add(q, one()) : q;
    rem = ge ? sub(rem, ub) : rem;
    const v8l pois = (a.v == poison()) | (b.v == poison());
    // The certificate, in integers alone: q b + rem = |a| 2^32 exactly (rem is that
    // modulo 2^64 by construction; the high words are compared here) with 0 <= rem < b,
    // which makes q the floor of the quotient whatever the estimate was.
    const v8l fast = (ub > 0) & (ub < splat(1ll << 61)) & (q >= 0) & (q < splat(1ll << 51)) & (rem >= 0) &
                     (rem < ub) & (v8l)(mul_add_hi((v8u)q, (v8u)ub, rem) == ((v8u)ua >> 32));
    const v8l rest = sub(ub, rem);
    const v8l up = (rem > rest) | ((rem == rest) & ((q & 1) != 0));
    q = sub(q, up);
    v8l r = (a.v ^ b.v) < 0 ? neg(q) : q;
    r = pois ? poison() : r;
    const int slow = bits(~pois & ~fast);
    if (__builtin_expect(slow != 0, 0)) r = div_fallback(a.v, b.v, r, slow);
    return fx8{r};
  }

  // Fixed's sqrt: round(sqrt(raw 2^32)), poison for a negative raw (poison included).
  static __attribute__((always_inline)) inline fx8 sqrt(fx8 a) {
    using namespace fx8_detail;
    // raw to double is within 2^-53, the root halves that and adds its own rounding: the
    // root (below 2^47.5) within 2^-4.5 of sqrt(raw 2^32), r0 within one of the result.
    v8l r = add(round_l(sqrt_d(to_d(a.v) * splatd(4294967296.0))), splat(kSkewR));
    v8l rem = sub(shl32(a.v), mul(r, r));  // |rem| < 2^50
    const v8l up = rem > r;
    rem = up ? sub(rem, add(add(r, r), one())) : rem;
    r = up ? add(r, one()) : r;
    const v8l dn = rem <= neg(r);
    rem = dn ? add(rem, sub(add(r, r), one())) : rem;
    r = dn ? sub(r, one()) : r;
    // The certificate, in integers alone: r^2 + rem = raw 2^32 exactly (rem is that modulo
    // 2^64 by construction; the high words are compared here) with -r < rem <= r, which
    // is r - 1/2 < sqrt(raw 2^32) < r + 1/2 whatever the estimate was.
    const v8l ok = (rem > neg(r)) & (rem <= r) & (r >= 0) & (r < splat(1ll << 48)) &
                   (v8l)(mul_add_hi((v8u)r, (v8u)r, rem) == ((v8u)a.v >> 32));
    const v8l neg = a.v < 0, zero = a.v == 0;
    v8l out = neg ? poison() : zero ? splat(0) : r;
    const int slow = bits(~neg & ~zero & ~ok);
    if (__builtin_expect(slow != 0, 0)) out = sqrt_fallback(a.v, out, slow);
    return fx8{out};
  }

  friend __attribute__((always_inline)) inline v8l operator<(fx8 a, fx8 b) {
    return (a.v < b.v) & (a.v != fx8_detail::poison());
  }
  friend __attribute__((always_inline)) inline v8l operator<=(fx8 a, fx8 b) {
    return (a.v <= b.v) & (a.v != fx8_detail::poison());
  }
  friend __attribute__((always_inline)) inline v8l operator>(fx8 a, fx8 b) { return b < a; }
  friend __attribute__((always_inline)) inline v8l operator>=(fx8 a, fx8 b) { return b <= a; }
};

template <>
struct Lanes<fx8> {
  using Mask = v8l;
  static constexpr int kN = 8;
  static constexpr bool kRows = true;  // rows(): Body and accumulator rows loaded whole
  static constexpr bool kReciprocalOk = false;  // Fixed divides
  // Eight rows of four Fixed as four lane vectors, and back: Lanes<v8d>'s transposes,
  // which move 64-bit lanes without looking at them.
  template <class P>
  __attribute__((always_inline)) static inline void rows(P p, fx8 out[4]) {
    v8d q[4];
    Lanes<v8d>::rows([&](int l) { return reinterpret_cast<const double*>(p(l)); }, q);
    each_lane<4>([&](auto k) { out[k.v].v = (v8l)q[k.v]; });
  }
  template <class P>
  __attribute__((always_inline)) static inline void unrows(const fx8 in[4], P p) {
    const v8d q[4] = {(v8d)in[0].v, (v8d)in[1].v, (v8d)in[2].v, (v8d)in[3].v};
    Lanes<v8d>::unrows(q, [&](int l) { return reinterpret_cast<double*>(p(l)); });
  }
  __attribute__((always_inline)) static inline fx8 zero() { return fx8{fx8_detail::splat(0)}; }
  __attribute__((always_inline)) static inline fx8 splat(Fixed v) { return fx8{fx8_detail::splat(v.raw())}; }
  template <class F>
  __attribute__((always_inline)) static inline fx8 make(F f) {
    return fx8{v8l{f(0).raw(), f(1).raw(), f(2).raw(), f(3).raw(), f(4).raw(), f(5).raw(), f(6).raw(), f(7).raw()}};
  }
  // Lane l's {a[l], b[l], c[l], d[l]}: a pair's force as a whole accumulator row
  // (Lanes<v8d>::Rows's transposes on the raw values).
  struct Rows {
    Lanes<v8d>::Rows r;
    __attribute__((always_inline)) Rows(fx8 a, fx8 b, fx8 c, fx8 d) : r((v8d)a.v, (v8d)b.v, (v8d)c.v, (v8d)d.v) {}
    template <int l>
    __attribute__((always_inline)) v4l get() const {
      return (v4l)r.template get<l>();
    }
  };
  // Fixed's + on the four raw values of an accumulator row and a force row.
  __attribute__((always_inline)) static inline void add_row(Fixed* acc, v4l row) {
    v4l a;
    __builtin_memcpy(&a, acc, sizeof a);
    const v4l p = v4l{fixed_detail::kPoison, fixed_detail::kPoison, fixed_detail::kPoison, fixed_detail::kPoison};
    const v4l r = (v4l)((v4u)a + (v4u)row);
    const v4l bad = (a == p) | (row == p) | (((a ^ r) & (row ^ r)) < 0);
    const v4l out = bad ? p : r;
    __builtin_memcpy(static_cast<void*>(acc), &out, sizeof out);
  }
  template <class F>
  __attribute__((always_inline)) static inline Mask make_mask(F f) {
    return (Mask)Lanes<v8d>::make_mask(f);  // the same lanes (long against long long)
  }
  __attribute__((always_inline)) static inline fx8 load(const Fixed* p) {
    fx8 v;
    __builtin_memcpy(&v.v, p, sizeof v.v);
    return v;
  }
  __attribute__((always_inline)) static inline void store(Fixed* p, fx8 v) { __builtin_memcpy(static_cast<void*>(p), &v.v, sizeof v.v); }
  __attribute__((always_inline)) static inline fx8 sel(Mask m, fx8 a, fx8 b) { return fx8{m ? a.v : b.v}; }
  __attribute__((always_inline)) static inline fx8 neg_if(Mask m, fx8 v) { return sel(m, -v, v); }
  __attribute__((always_inline)) static inline fx8 abs(fx8 v) { return fx8{fx8_detail::abs64(v.v)}; }
  __attribute__((always_inline)) static inline fx8 sqrt(fx8 v) { return fx8::sqrt(v); }
  __attribute__((always_inline)) static inline fx8 min(fx8 a, fx8 b) { return sel(b < a, b, a); }  // num_min
  __attribute__((always_inline)) static inline Mask and_(Mask a, Mask b) { return a & b; }
  __attribute__((always_inline)) static inline Mask or_(Mask a, Mask b) { return a | b; }
  __attribute__((always_inline)) static inline Mask not_(Mask a) { return ~a; }
  __attribute__((always_inline)) static inline int bits(Mask m) { return fx8_detail::bits(m); }
  // wrap_dx per lane: dx - period beyond half, dx + period below -half, else dx.
  __attribute__((always_inline)) static inline fx8 wrap(fx8 dx, Fixed period, Fixed half) {
    const fx8 pv = splat(period), hv = splat(half);
    return sel(dx > hv, dx - pv, sel(dx < -hv, dx + pv, dx));
  }
};

}  // namespace

}  // namespace dem

#endif
#endif
