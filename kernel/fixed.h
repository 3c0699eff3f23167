// fixed.h - Q32.32 fixed-point number type for the kernel, and its Num<> traits.
//
// Fixed holds a value v as the int64 raw = v * 2^32: 31 integer bits, 32 fraction bits,
// resolution 2^-32 (2.3e-10), range +-(2^31 - 2^-32) (+-2.1e9). docs/fixed_point.md has
// the range analysis for the paper's numbers and for 1e5 discs.
//
// Arithmetic is integer-only (no floating point inside, not even in the conversions to
// and from double, which work on the IEEE bit pattern), so a result depends on nothing
// but the operands: not on the compiler, the optimisation level or the FP environment.
//
//   + - (and += -=)  exact, unless the result leaves the range
//   * /              on the exact 128-bit intermediate, rounded once to nearest, ties to
//                    even (like IEEE-754); both are odd functions: (-a) * b == -(a * b)
//   sqrt             exactly rounded to nearest (a square root is never a tie)
//   unary -, abs     exact for every finite value (the range is symmetric)
//
// Overflow policy: poison, a NaN of the integers. The raw value INT64_MIN is not a
// number but the "poison" value. Every operation whose exact rounded result leaves the
// range, or that divides by zero, or takes the square root of a negative, returns
// poison; every operation with a poison operand returns poison; every comparison with
// a poison operand is false (== included, != true), as for a double NaN; to_double
// gives a quiet NaN. So an overflow anywhere is sticky in the value itself (no flag, no
// global, no context: several worlds per process are independent), and reaches the
// kernel's existing finiteness checks the way a double NaN would: finish_pass's
// `p2 < huge` and `abs(w) < huge` fail and the step returns DEM_ERR_UNSTABLE. (A sum
// that never reaches p2 or w, a wall's force sum, shows up as NaN in the ledger and
// the readers instead; docs/fixed_point.md, change 10, makes it halt too.)
// Why not saturation: a saturated value is a legal number and loses its history, e.g.
// a saturated force gives a = 2^31, a move (v + a dt) dt = 2.1e3 at dt = 1e-3 (21 at
// dt = 1e-4), which passes a bound check; a saturated wall force turns the energy
// ledger silently wrong. Poison cannot be mistaken for a number.
//
// Conversions are explicit and named; there is no implicit conversion from or to any
// built-in type, and no constructor from int or double. The one literal form is R(0):
// Fixed has an explicit constructor from a null pointer constant, so `Fixed(0)` (the
// literal zero, as the kernel writes R(0) for every R) compiles and `Fixed(1)`,
// `Fixed(n)`, `Fixed(0.5)` do not. Other constants come from exact integer ratios,
// Num<Fixed>::from_ratio(1, 2) (exactly rounded, constexpr), or from_int(n). from_double
// exists for user input at the API boundary: round to nearest (ties to even), poison
// (or false from from_double_checked) outside the range or for NaN/infinity.
//
// FixedWide is the accumulator for cumulative sums (the energy ledger): Q95.32 in an
// int128 stored as two 64-bit words (alignment 8, like the rest of the world). Adding a
// Fixed to it is exact, so a cumulative sum is the exact sum of its increments; it
// holds +-4e28. Num<Fixed>::Acc names it (Num<double>::Acc would be double).
//
// Freestanding: only <stdint.h> and the compiler's builtins. 128-bit division is never
// used (it would call __divti3/__udivti3 in libgcc): the only divisions are inside
// udiv128_64: the x86-64 128/64 divq instruction at run time on x86-64, elsewhere (and
// in constant evaluation) 64-bit hardware divisions in a two-digit long division
// (Hacker's Delight, divlu); both give the exact quotient and remainder (a test checks
// one against the other). Implementation-defined behaviour relied on (GCC and clang
// both define it so, and C++20 requires it): >> of a negative integer is arithmetic,
// and conversion of an unsigned to a signed integer is modular.
#ifndef DEM_FIXED_H
#define DEM_FIXED_H

#include <stdint.h>

#include "num.h"
#include "wide_int.h"

// The small operations are forced inline: GCC otherwise calls operator* out of line in
// the pair loop (measured: 25% of a step's time in the calls). A build for size (-Os, a
// microcontroller's flash) leaves the choice to the compiler: the same integer
// operations, so the same bits, in a fraction of the code (docs/replay.md "Other ISAs").
#if defined(__OPTIMIZE_SIZE__) || defined(DEM_FIXED_OUTLINE)
#define DEM_FIXED_INLINE inline
#else
#define DEM_FIXED_INLINE __attribute__((always_inline)) inline
#endif

namespace dem {

namespace fixed_detail {

// The exact 128-bit intermediates: the compiler's __int128 where it has one (64-bit
// targets), two 64-bit words elsewhere (wide_int.h: every 32-bit target). Both give the
// same bits (the fixed goldens through either; host_tests/test_wide_int.cpp).
#if defined(__SIZEOF_INT128__) && !defined(DEM_NO_INT128)
__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;
#else
typedef wide::WideI i128;
typedef wide::WideU u128;
#endif

struct Zero;  // never defined: only a null pointer constant converts to const Zero*

constexpr int kFrac = 32;

constexpr int64_t kPoison = INT64_MIN;
constexpr int64_t kMaxRaw = INT64_MAX;  // the range is [-kMaxRaw, kMaxRaw]
constexpr uint64_t kOne = uint64_t(1) << kFrac;

constexpr int clz64(uint64_t x) { return __builtin_clzll(x); }  // x != 0

// Bit length of m (0 for 0).
constexpr int bitlen128(u128 m) {
  const uint64_t hi = static_cast<uint64_t>(m >> 64), lo = static_cast<uint64_t>(m);
  return hi ? 128 - clz64(hi) : lo ? 64 - clz64(lo) : 0;
}

// Quotient of the 128-bit number (u1, u0) by v, remainder in *rem. Requires u1 < v (so
// the quotient fits in 64 bits; v != 0 follows). Long division in base 2^32 with 64-bit
// hardware divisions (Hacker's Delight, 2nd ed., fig. 9-3, divlu): no libgcc call.
// The portable path; udiv128_64 below uses the CPU's 128/64 division where there is one.
constexpr uint64_t udiv128_64_portable(uint64_t u1, uint64_t u0, uint64_t v, uint64_t* rem) {
  const uint64_t b = uint64_t(1) << 32;
  const int s = clz64(v);  // normalise: the divisor's top bit set
  v <<= s;
  const uint64_t vn1 = v >> 32, vn0 = v & 0xffffffffu;
  const uint64_t un32 = s == 0 ? u1 : (u1 << s) | (u0 >> (64 - s));
  const uint64_t un10 = u0 << s;
  const uint64_t un1 = un10 >> 32, un0 = un10 & 0xffffffffu;
  uint64_t q1 = un32 / vn1, rhat = un32 - q1 * vn1;
  while (q1 >= b || q1 * vn0 > b * rhat + un1) {
    --q1;
    rhat += vn1;
    if (rhat >= b) break;
  }
  const uint64_t un21 = un32 * b + un1 - q1 * v;  // modulo 2^64: the true value fits
  uint64_t q0 = un21 / vn1;
  rhat = un21 - q0 * vn1;
  while (q0 >= b || q0 * vn0 > b * rhat + un0) {
    --q0;
    rhat += vn1;
    if (rhat >= b) break;
  }
  *rem = (un21 * b + un0 - q0 * v) >> s;
  return q1 * b + q0;
}

#if defined(__x86_64__)
// x86-64 128/64 division, for run time (constant evaluation takes the portable code).
// divq divides (rdx, rax) by a 64-bit operand: the exact quotient and remainder, the same
// numbers as the long division; it traps when the quotient needs more than 64 bits,
// which u1 < v excludes (the precondition of udiv128_64).
__attribute__((always_inline)) inline uint64_t udiv128_64_x86(uint64_t u1, uint64_t u0, uint64_t v, uint64_t* rem) {
  uint64_t q = 0, r = 0;
  __asm__("divq %4" : "=a"(q), "=d"(r) : "0"(u0), "1"(u1), "rm"(v) : "cc");
  *rem = r;
  return q;
}
#endif

constexpr uint64_t udiv128_64(uint64_t u1, uint64_t u0, uint64_t v, uint64_t* rem) {
#if defined(__x86_64__)
  if (!__builtin_is_constant_evaluated()) return udiv128_64_x86(u1, u0, v, rem);
#endif
  return udiv128_64_portable(u1, u0, v, rem);
}

// The product's rounding on x86-64 at run time, the same formula as operator*'s portable
// code in five instructions: imul gives p in (rdx, rax), bt copies bit 32 of p into the
// carry, the two adc add c = 2^31 - 1 + that bit to the 128 bits, shrd takes bits 32 ..
// 95, and the sign extension of edx against rdx is the range test (poison when it
// fails). GCC compiles the portable code to 17 instructions (the multiplication is half
// of a fixed-point step's instructions). Not with DEM_NO_INT128, which tests the
// two-word path.
#if defined(__x86_64__) && defined(__SIZEOF_INT128__) && !defined(DEM_NO_INT128)
#define DEM_FIXED_X86_MUL 1
__attribute__((always_inline)) inline int64_t mul_round_x86(int64_t a, int64_t b) {
  int64_t q = 0, t = 0;
  uint64_t hi = 0;
  bool out = false;
  __asm__(
      "imulq %[b]\n\t"
      "btq $32, %%rax\n\t"
      "adcq $0x7fffffff, %%rax\n\t"
      "adcq $0, %%rdx\n\t"
      "shrdq $32, %%rdx, %%rax\n\t"
      "movslq %%edx, %[t]\n\t"
      "cmpq %[t], %%rdx"
      : "=a"(q), "=&d"(hi), [t] "=&r"(t), "=@ccne"(out)
      : "0"(a), [b] "rm"(b)
      : "cc");
  return out ? kPoison : q;
}
#else
#define DEM_FIXED_X86_MUL 0
#endif

#if defined(__x86_64__)
// Either operand poison, on x86-64 at run time as two compare-and-branch pairs (each one
// macro-op): GCC merges two plain tests into sete, sete, or, jne, and with the overflow
// test of + and - before them. Measured: -8% per paper_60_fixed step.
__attribute__((always_inline)) inline bool either_poison_x86(int64_t a, int64_t b) {
  __asm__ goto("cmpq %[p], %[a]\n\tje %l[yes]\n\tcmpq %[p], %[b]\n\tje %l[yes]"
               :
               : [a] "r"(a), [b] "r"(b), [p] "r"(kPoison)
               : "cc"
               : yes);
  return false;
yes:
  return true;
}
#endif

// floor(sqrt(x)), bit by bit.
constexpr uint64_t isqrt64(uint64_t x) {
  if (x == 0) return 0;
  uint64_t r = 0;
  uint64_t bit = uint64_t(1) << ((63 - clz64(x)) & ~1);
  while (bit) {
    const uint64_t t = r + bit;
    if (x >= t) {
      x -= t;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  return r;
}

// 1/sqrt(X) 2^14 at the middle of each of the 192 intervals X in [k/256, (k+1)/256),
// k = 64 .. 255 (X in [1/4, 1)): sqrt(2^37 / (2k + 1)). Computed at compile time.
struct RsqrtTable {
  uint16_t v[192];
};
constexpr RsqrtTable make_rsqrt_table() {
  RsqrtTable t{};
  for (uint64_t k = 64; k < 256; ++k) t.v[k - 64] = static_cast<uint16_t>(isqrt64((uint64_t(1) << 37) / (2 * k + 1)));
  return t;
}
inline constexpr RsqrtTable kRsqrt = make_rsqrt_table();

// sqrt(n) rounded to nearest, 0 < n < 2^96, multiplications only: the former
// Fixed::sqrt, now the tests' second reference for sqrt_scaled_nearest (below).
// Normalise m = n 4^t into [2^126, 2^128); with X = (m >> 64) 2^-64 in [1/4, 1), three Newton steps
// Y <- Y (3 - X Y^2) / 2 from the table (relative error 2^-8 -> 2^-15 -> 2^-29 -> ~2^-56)
// give sqrt(m) ~ X Y 2^64 and r ~ sqrt(n) = sqrt(m) 2^-t within a few units (t >= 16);
// then an exact integer correction makes r = floor(sqrt(n)) whatever the estimate was.
constexpr uint64_t isqrt128_nearest(u128 n) {
  if (n == 0) return 0;
  const int t = (127 - (bitlen128(n) - 1)) / 2;
  const u128 m = n << (2 * t);
  const uint64_t x = static_cast<uint64_t>(m >> 64);  // X 2^64, >= 2^62
  uint64_t y = static_cast<uint64_t>(kRsqrt.v[(x >> 56) - 64]) << 47;  // Y 2^61, Y in (1, 2]
  for (int k = 0; k < 3; ++k) {
    const uint64_t y2 = static_cast<uint64_t>((static_cast<u128>(y) * y) >> 64);   // Y^2 2^58
    const uint64_t xy2 = static_cast<uint64_t>((static_cast<u128>(x) * y2) >> 64); // X Y^2 2^58
    const uint64_t d = (uint64_t(3) << 58) - xy2;                                   // (3 - X Y^2) 2^58
    y = static_cast<uint64_t>((static_cast<u128>(y) * d) >> 59);                    // Y (3 - X Y^2) / 2
  }
  const u128 s = (static_cast<u128>(x) * y) >> 61;  // sqrt(X) 2^64 ~ sqrt(m)
  uint64_t r = static_cast<uint64_t>(s >> t);        // ~ sqrt(n) < 2^48
  while (static_cast<u128>(r) * r > n) --r;
  while (static_cast<u128>(r + 1) * (r + 1) <= n) ++r;
  // r = floor(sqrt(n)); round up when n > (r + 1/2)^2 = r^2 + r + 1/4, i.e. n - r^2 > r.
  if (n - static_cast<u128>(r) * r > r) ++r;
  return r;
}

// The seed of sqrt_scaled_nearest: 1/sqrt(X) on each of the 192 intervals X in
// [k/256, (k+1)/256), k = 64 .. 255, as the chord between the interval's ends plus a
// parabola through the interval's middle: with a = 2^30 / sqrt(k/256), b = a - (the same
// at k + 1) and c = 4 (a - b/2 - 2^30 / sqrt((k + 1/2)/256)) (4 times the chord's height
// above the curve at the middle), a - b f - c f (1 - f) is 2^30 / sqrt(X) within 2^-24.1
// relative for X = (k + f)/256, f in [0, 1) (worst at k = 64). Computed at compile time
// from floor(sqrt(m 2^55)) with 64-bit integers.
struct RsqrtSeed {
  uint32_t a, b, c;
};
struct RsqrtSeedTable {
  RsqrtSeed v[192];
};
constexpr uint64_t rsqrt_seed_at(uint64_t m) {  // 2^30 / sqrt(m/512), 128 <= m <= 512
  return m == 512 ? uint64_t(1) << 30 : (uint64_t(1) << 62) / isqrt64(m << 55);
}
constexpr RsqrtSeedTable make_rsqrt_seed_table() {
  RsqrtSeedTable t{};
  for (uint64_t k = 64; k < 256; ++k) {
    const uint64_t a = rsqrt_seed_at(2 * k), e = rsqrt_seed_at(2 * k + 2), mid = rsqrt_seed_at(2 * k + 1);
    t.v[k - 64] = RsqrtSeed{static_cast<uint32_t>(a), static_cast<uint32_t>(a - e), static_cast<uint32_t>(4 * a - 2 * (a - e) - 4 * mid)};
  }
  return t;
}
inline constexpr RsqrtSeedTable kRsqrtSeed = make_rsqrt_seed_table();
// The parabola's coefficient is the chord's height, positive (the curve is convex) and
// small: an unsigned wrap-around in the table would still give exact roots, slowly.
constexpr bool rsqrt_seed_table_ok() {
  for (const RsqrtSeed& e : kRsqrtSeed.v)
    if (e.c == 0 || e.c > (uint32_t(1) << 19) || e.b > (uint32_t(1) << 24)) return false;
  return true;
}
static_assert(rsqrt_seed_table_ok(), "sqrt seed table");

// sqrt(raw 2^32) rounded to nearest, for 0 <= raw < 2^63: the same result as
// isqrt128_nearest(raw << 32), with one Newton step instead of three and one product for
// the correction instead of three to five (the step's square roots are on the pair
// loop's critical path). Normalise x = raw 4^t into [2^62, 2^64) (exact: raw has 63
// bits), X = x 2^-64 in [1/4, 1), so sqrt(raw 2^32) = sqrt(X) 2^e with e = 48 - t; from
// the seed Y ~ 1/sqrt(X) (2^-24.1), one Newton step on S = X Y ~ sqrt(X),
// S <- S (3 - S Y) / 2, gives sqrt(X) within 2^-47.6 and the truncations, so
// r = S 2^e rounded is within a unit or two of sqrt(raw 2^32) (e <= 48; nearly always
// the result itself); then rem = raw 2^32 - r^2, exact, and r moves until
// -r < rem <= r, which is r - 1/2 < sqrt(raw 2^32) < r + 1/2 in integers (whatever the
// estimate was: the loops are the proof of exactness, the error bound only says they
// rarely run).
constexpr uint64_t sqrt_scaled_nearest(uint64_t raw) {
  if (raw == 0) return 0;
  const int t = clz64(raw) >> 1;
  const uint64_t x = raw << (2 * t);                     // X 2^64, >= 2^62
  const RsqrtSeed c = kRsqrtSeed.v[(x >> 56) - 64];
  const uint64_t f = (x >> 24) & 0xffffffffu;            // position in the interval, 2^-32
  const uint64_t g = (f * ((uint64_t(1) << 32) - f)) >> 32;  // f (1 - f) 2^32
  const uint64_t y = (c.a - ((static_cast<uint64_t>(c.b) * f) >> 32) - ((static_cast<uint64_t>(c.c) * g) >> 32)) << 31;  // Y 2^61
  const uint64_t s1 = static_cast<uint64_t>((static_cast<u128>(x) * y) >> 64);    // X Y 2^61
  const uint64_t sy = static_cast<uint64_t>((static_cast<u128>(s1) * y) >> 64);   // X Y^2 2^58
  const uint64_t s = static_cast<uint64_t>((static_cast<u128>(s1) * ((uint64_t(3) << 58) - sy)) >> 59);  // sqrt(X) 2^61
  const int sh = 13 + t;                                                       // 61 - e
  uint64_t r = (s + (uint64_t(1) << (sh - 1))) >> sh;                          // < 2^48
  const u128 n = static_cast<u128>(raw) << 32;
  i128 rem = static_cast<i128>(n - static_cast<u128>(r) * r);  // |rem| < 2^97 whatever r
  while (rem > static_cast<i128>(r)) {
    rem = rem - static_cast<i128>(2 * r + 1);
    ++r;
  }
  while (rem <= -static_cast<i128>(r)) {
    rem = rem + static_cast<i128>(2 * r - 1);
    --r;
  }
  return r;
}

// round(a / b) to nearest, ties to even, for a = ua * 2^32 (as magnitudes), and the
// sign; poison when the result leaves the range or b = 0.
constexpr int64_t div_scaled(bool neg, uint64_t ua, uint64_t ub) {
  if (ub == 0) return kPoison;
  const uint64_t u1 = ua >> (64 - kFrac), u0 = ua << kFrac;
  if (u1 >= ub) return kPoison;  // quotient >= 2^64
  uint64_t rem = 0;
  uint64_t q = udiv128_64(u1, u0, ub, &rem);
  if (q > static_cast<uint64_t>(kMaxRaw)) return kPoison;
  const uint64_t rest = ub - rem;  // 2 rem vs ub without overflow
  if (rem > rest || (rem == rest && (q & 1u))) ++q;
  if (q > static_cast<uint64_t>(kMaxRaw)) return kPoison;
  return neg ? -static_cast<int64_t>(q) : static_cast<int64_t>(q);
}

constexpr uint64_t magnitude(int64_t v) { return v < 0 ? 0 - static_cast<uint64_t>(v) : static_cast<uint64_t>(v); }

// The double nearest to (-1)^neg m 2^scale (ties to even), built from its bits. The
// callers keep the result a normal number: m < 2^127 and scale = -32.
constexpr double scaled_to_double(bool neg, u128 m, int scale) {
  if (m == 0) return 0.0;
  const int len = bitlen128(m);
  uint64_t sig = 0;
  int e = 0;  // value = sig 2^e, sig in [2^52, 2^53]
  if (len <= 53) {
    sig = static_cast<uint64_t>(m) << (53 - len);
    e = scale - (53 - len);
  } else {
    const int sh = len - 53;
    sig = static_cast<uint64_t>(m >> sh);
    const u128 rem = m & ((static_cast<u128>(1) << sh) - 1), half = static_cast<u128>(1) << (sh - 1);
    if (rem > half || (rem == half && (sig & 1u))) ++sig;
    e = scale + sh;
    if (sig >> 53) {  // rounded up to 2^53
      sig >>= 1;
      ++e;
    }
  }
  const uint64_t biased = static_cast<uint64_t>(e + 52 + 1023);
  const uint64_t bits = (neg ? uint64_t(1) << 63 : 0) | (biased << 52) | (sig & ((uint64_t(1) << 52) - 1));
  return __builtin_bit_cast(double, bits);
}

constexpr double quiet_nan() { return __builtin_bit_cast(double, uint64_t(0x7ff8000000000000ull)); }

}  // namespace fixed_detail

class alignas(8) Fixed {  // alignas: 8 on 32-bit x86 too, where int64_t members align to 4
 public:
  Fixed() = default;  // trivial, like double: uninitialised
  // R(0): the literal 0 is a null pointer constant; no other integer converts.
  constexpr explicit Fixed(const fixed_detail::Zero*) : v_(0) {}

  static constexpr Fixed from_raw(int64_t raw) {
    Fixed f(nullptr);
    f.v_ = raw;
    return f;
  }
  constexpr int64_t raw() const { return v_; }
  static constexpr Fixed poison() { return from_raw(fixed_detail::kPoison); }
  static constexpr Fixed max() { return from_raw(fixed_detail::kMaxRaw); }  // 2^31 - 2^-32
  static constexpr Fixed ulp() { return from_raw(1); }                       // 2^-32
  constexpr bool is_poison() const { return v_ == fixed_detail::kPoison; }

  // n, poison when |n| >= 2^31.
  static constexpr Fixed from_int(int64_t n) {
    return (n >= (int64_t(1) << 31) || n <= -(int64_t(1) << 31)) ? poison() : from_raw(n * int64_t(fixed_detail::kOne));
  }
  // num / den exactly rounded to nearest (ties to even); poison when den = 0 or out of
  // range. The way to write the kernel's constants: from_ratio(1, 2), from_ratio(2, 5).
  static constexpr Fixed from_ratio(int64_t num, int64_t den) {
    return from_raw(fixed_detail::div_scaled((num < 0) != (den < 0), fixed_detail::magnitude(num), fixed_detail::magnitude(den)));
  }
  // Round to nearest (ties to even) from the exact value of the double. Returns false,
  // and *out = poison, for NaN, infinities and |v| that rounds to 2^31 or beyond.
  // Values below 2^-33 in magnitude round to 0 (that is not an error).
  static constexpr bool from_double_checked(double v, Fixed* out) {
    const uint64_t bits = __builtin_bit_cast(uint64_t, v);
    const bool neg = (bits >> 63) != 0;
    const int ex = static_cast<int>((bits >> 52) & 0x7ffu);
    uint64_t m = bits & ((uint64_t(1) << 52) - 1);
    *out = poison();
    if (ex == 0x7ff) return false;  // NaN or infinity
    int s = 0;                      // raw = m 2^s
    if (ex == 0) {
      s = -1074 + fixed_detail::kFrac;  // subnormal
    } else {
      m |= uint64_t(1) << 52;
      s = ex - 1075 + fixed_detail::kFrac;
    }
    uint64_t q = 0;
    if (m == 0) {
      q = 0;
    } else if (s >= 0) {
      if (64 - fixed_detail::clz64(m) + s > 63) return false;  // >= 2^63 raw
      q = m << s;
    } else if (s <= -54) {
      q = 0;  // m < 2^53: below half an ulp
    } else {
      const int sh = -s;
      q = m >> sh;
      const uint64_t rem = m & ((uint64_t(1) << sh) - 1), half = uint64_t(1) << (sh - 1);
      if (rem > half || (rem == half && (q & 1u))) ++q;
      if (q > static_cast<uint64_t>(fixed_detail::kMaxRaw)) return false;
    }
    *out = from_raw(neg ? -static_cast<int64_t>(q) : static_cast<int64_t>(q));
    return true;
  }
  static constexpr Fixed from_double(double v) {
    Fixed f(nullptr);
    from_double_checked(v, &f);
    return f;
  }
  // Nearest double (ties to even); exact when |raw| < 2^53. Poison gives a quiet NaN.
  constexpr double to_double() const {
    if (is_poison()) return fixed_detail::quiet_nan();
    return fixed_detail::scaled_to_double(v_ < 0, fixed_detail::magnitude(v_), -fixed_detail::kFrac);
  }
  // Truncated toward zero, like static_cast<int64_t>(double); poison gives 0.
  constexpr int64_t to_int() const {
    if (is_poison()) return 0;
    return v_ < 0 ? -(-v_ >> fixed_detail::kFrac) : v_ >> fixed_detail::kFrac;
  }

  // ---- arithmetic ------------------------------------------------------------------
  // The overflow test is the CPU's (the overflow flag of the add or sub); the poison
  // tests come first.
  friend DEM_FIXED_INLINE constexpr Fixed operator+(Fixed a, Fixed b) {
    if (either_poison(a, b)) return poison();
    int64_t r = 0;
    if (__builtin_add_overflow(a.v_, b.v_, &r)) return poison();
    return from_raw(r);
  }
  friend DEM_FIXED_INLINE constexpr Fixed operator-(Fixed a, Fixed b) {
    if (either_poison(a, b)) return poison();
    int64_t r = 0;
    if (__builtin_sub_overflow(a.v_, b.v_, &r)) return poison();
    return from_raw(r);
  }
  // Modulo 2^64, so -poison = poison without a test (the range is symmetric).
  friend DEM_FIXED_INLINE constexpr Fixed operator-(Fixed a) { return from_raw(static_cast<int64_t>(0 - static_cast<uint64_t>(a.v_))); }
  friend DEM_FIXED_INLINE constexpr Fixed operator*(Fixed a, Fixed b) {
    using fixed_detail::i128;
    if (either_poison(a, b)) return poison();
#if DEM_FIXED_X86_MUL
    if (!__builtin_is_constant_evaluated()) return from_raw(fixed_detail::mul_round_x86(a.v_, b.v_));
#endif
    // p / 2^32 rounded to nearest, ties to even, is floor((p + c) / 2^32) with
    // c = 2^31 - 1 + (bit 32 of p): with p = q 2^32 + rem, rem + c carries into q when
    // rem > 2^31, or rem = 2^31 and q odd. Valid for either sign; |p| <= 2^126, so
    // p + c does not overflow.
    const i128 p = static_cast<i128>(a.v_) * b.v_;
    uint64_t lo = static_cast<uint64_t>(p), hi = static_cast<uint64_t>(p >> 64);
    const uint64_t c = (fixed_detail::kOne / 2 - 1) + ((lo >> fixed_detail::kFrac) & 1u);
    lo += c;
    hi += lo < c;
    // The rounded quotient (hi, lo) >> 32 fits in an int64 iff hi is in [-2^31, 2^31);
    // its one value outside the range, INT64_MIN, is poison itself.
    if (static_cast<uint64_t>(static_cast<int64_t>(static_cast<int32_t>(hi))) != hi) return poison();
    return from_raw(static_cast<int64_t>((hi << (64 - fixed_detail::kFrac)) | (lo >> fixed_detail::kFrac)));
  }
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    if (either_poison(a, b)) return poison();
    return from_raw(fixed_detail::div_scaled((a.v_ < 0) != (b.v_ < 0), fixed_detail::magnitude(a.v_), fixed_detail::magnitude(b.v_)));
  }
  DEM_FIXED_INLINE constexpr Fixed& operator+=(Fixed b) { return *this = *this + b; }
  DEM_FIXED_INLINE constexpr Fixed& operator-=(Fixed b) { return *this = *this - b; }
  DEM_FIXED_INLINE constexpr Fixed& operator*=(Fixed b) { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) { return *this = *this / b; }

  // ---- comparisons: false whenever an operand is poison (NaN semantics) -------------
  friend DEM_FIXED_INLINE constexpr bool operator==(Fixed a, Fixed b) { return a.v_ == b.v_ && !a.is_poison(); }
  friend DEM_FIXED_INLINE constexpr bool operator!=(Fixed a, Fixed b) { return !(a == b); }
  friend DEM_FIXED_INLINE constexpr bool operator<(Fixed a, Fixed b) { return a.v_ < b.v_ && !a.is_poison(); }
  friend DEM_FIXED_INLINE constexpr bool operator>(Fixed a, Fixed b) { return b < a; }
  // b poison: a <= b only for a poison too, so one test suffices.
  friend DEM_FIXED_INLINE constexpr bool operator<=(Fixed a, Fixed b) { return a.v_ <= b.v_ && !a.is_poison(); }
  friend DEM_FIXED_INLINE constexpr bool operator>=(Fixed a, Fixed b) { return b <= a; }

  DEM_FIXED_INLINE static constexpr Fixed abs(Fixed a) { return a.v_ < 0 ? -a : a; }  // poison stays poison
  // Exactly rounded square root; poison for negative arguments.
  static constexpr Fixed sqrt(Fixed a) {
    if (a.v_ < 0) return poison();  // poison is negative
    return from_raw(static_cast<int64_t>(fixed_detail::sqrt_scaled_nearest(static_cast<uint64_t>(a.v_))));
  }

 private:
  static DEM_FIXED_INLINE constexpr bool either_poison(Fixed a, Fixed b) {
#if defined(__x86_64__)
    if (!__builtin_is_constant_evaluated()) return fixed_detail::either_poison_x86(a.v_, b.v_);
#endif
    return a.is_poison() || b.is_poison();
  }

  int64_t v_;
};

// Wide accumulator: Q95.32, the raw value an int128 (two 64-bit words so the world
// keeps alignment 8). Raw INT128_MIN is poison, with the same rules as Fixed.
class alignas(8) FixedWide {
 public:
  FixedWide() = default;
  constexpr explicit FixedWide(const fixed_detail::Zero*) : lo_(0), hi_(0) {}
  // Exact (sign extension); poison stays poison.
  constexpr explicit FixedWide(Fixed f) : lo_(0), hi_(0) {
    *this = f.is_poison() ? poison() : from_raw(f.raw());
  }

  static constexpr FixedWide from_raw(fixed_detail::i128 raw) {
    FixedWide w(nullptr);
    w.lo_ = static_cast<uint64_t>(raw);
    w.hi_ = static_cast<int64_t>(raw >> 64);
    return w;
  }
  constexpr fixed_detail::i128 raw() const {
    return static_cast<fixed_detail::i128>((static_cast<fixed_detail::u128>(static_cast<uint64_t>(hi_)) << 64) | lo_);
  }
  static constexpr FixedWide poison() { return from_raw(static_cast<fixed_detail::i128>(static_cast<fixed_detail::u128>(1) << 127)); }
  constexpr bool is_poison() const { return hi_ == INT64_MIN && lo_ == 0; }

  // The Fixed of the same value; poison when it does not fit.
  constexpr Fixed to_fixed() const {
    const fixed_detail::i128 r = raw();
    return (is_poison() || r > fixed_detail::kMaxRaw || r < -fixed_detail::kMaxRaw) ? Fixed::poison()
                                                                                    : Fixed::from_raw(static_cast<int64_t>(r));
  }
  constexpr double to_double() const {
    if (is_poison()) return fixed_detail::quiet_nan();
    const fixed_detail::i128 r = raw();
    const fixed_detail::u128 m = r < 0 ? 0 - static_cast<fixed_detail::u128>(r) : static_cast<fixed_detail::u128>(r);
    return fixed_detail::scaled_to_double(r < 0, m, -fixed_detail::kFrac);
  }

  friend constexpr FixedWide operator+(FixedWide a, FixedWide b) {
    using fixed_detail::i128;
    using fixed_detail::u128;
    const i128 x = a.raw(), y = b.raw();
    const i128 r = static_cast<i128>(static_cast<u128>(x) + static_cast<u128>(y));
    const bool ovf = ((x ^ r) & (y ^ r)) < 0;
    return (a.is_poison() || b.is_poison() || ovf) ? poison() : from_raw(r);
  }
  friend constexpr FixedWide operator-(FixedWide a) { return a.is_poison() ? a : from_raw(-a.raw()); }
  friend constexpr FixedWide operator-(FixedWide a, FixedWide b) { return a + (-b); }
  friend constexpr FixedWide operator+(FixedWide a, Fixed b) { return a + FixedWide(b); }
  friend constexpr FixedWide operator+(Fixed a, FixedWide b) { return FixedWide(a) + b; }
  friend constexpr FixedWide operator-(FixedWide a, Fixed b) { return a - FixedWide(b); }
  constexpr FixedWide& operator+=(FixedWide b) { return *this = *this + b; }
  constexpr FixedWide& operator+=(Fixed b) { return *this = *this + b; }
  constexpr FixedWide& operator-=(FixedWide b) { return *this = *this - b; }
  constexpr FixedWide& operator-=(Fixed b) { return *this = *this - b; }

  friend constexpr bool operator==(FixedWide a, FixedWide b) { return a.raw() == b.raw() && !a.is_poison(); }
  friend constexpr bool operator!=(FixedWide a, FixedWide b) { return !(a == b); }
  friend constexpr bool operator<(FixedWide a, FixedWide b) { return a.raw() < b.raw() && !a.is_poison(); }
  friend constexpr bool operator>(FixedWide a, FixedWide b) { return b < a; }
  friend constexpr bool operator<=(FixedWide a, FixedWide b) { return a.raw() <= b.raw() && !a.is_poison() && !b.is_poison(); }
  friend constexpr bool operator>=(FixedWide a, FixedWide b) { return b <= a; }

 private:
  uint64_t lo_;
  int64_t hi_;
};

static_assert(sizeof(Fixed) == 8 && alignof(Fixed) == 8, "Fixed is one int64");
static_assert(sizeof(FixedWide) == 16 && alignof(FixedWide) == 8, "FixedWide keeps the world's alignment 8");
static_assert(__is_trivially_copyable(Fixed) && __is_trivially_copyable(FixedWide), "memcpy-able world");
static_assert(__is_standard_layout(Fixed) && __is_standard_layout(FixedWide), "plain data");

template <>
struct Num<Fixed> {
  using Acc = FixedWide;  // for cumulative sums (the ledger)
  static constexpr bool kReciprocalOk = false;  // see Num<double>; divide instead
  static constexpr bool kFloatingPoint = false;  // the FP environment cannot change a step
  static constexpr Fixed sqrt(Fixed v) { return Fixed::sqrt(v); }
  static constexpr Fixed abs(Fixed v) { return Fixed::abs(v); }
  static constexpr Fixed from_double(double v) { return Fixed::from_double(v); }  // API input only
  static constexpr double to_double(Fixed v) { return v.to_double(); }
  static constexpr double to_double(FixedWide v) { return v.to_double(); }
  static constexpr Fixed from_int(int64_t v) { return Fixed::from_int(v); }
  static constexpr Fixed from_ratio(int64_t num, int64_t den) { return Fixed::from_ratio(num, den); }
  static constexpr int64_t to_int(Fixed v) { return v.to_int(); }  // toward zero; poison -> 0
  // Uniform in [0, 1) from 64 random bits: the top 32 bits, exactly (k 2^-32).
  static constexpr Fixed unit(uint64_t bits) { return Fixed::from_raw(static_cast<int64_t>(bits >> 32)); }
  // Bound on the state checks (p2, |omega|): 2^24 = 1.7e7, 128 times below the range end.
  static constexpr Fixed huge() { return Fixed::from_int(int64_t(1) << 24); }
};

// Finite check (num.h has the double one): false only for poison.
constexpr bool is_finite(Fixed v) { return !v.is_poison(); }
constexpr bool is_finite(FixedWide v) { return !v.is_poison(); }

#undef DEM_FIXED_INLINE
#undef DEM_FIXED_X86_MUL

}  // namespace dem
#endif
