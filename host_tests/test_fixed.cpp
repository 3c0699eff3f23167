// test_fixed.cpp - the Q32.32 number type (kernel/fixed.h): exact results, rounding of
// * and / against a 128-bit reference computed here, exactly rounded sqrt, conversions,
// the poison overflow policy, the wide ledger accumulator, and a digest of a long
// sequence of operations that must be the same in every build (-O0, -O2, g++, clang++).
//
// References are computed independently of fixed.h: with the compiler's native
// __int128 division (the host may call libgcc; the kernel may not), and with x87 long
// double (64-bit significand) for the conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <type_traits>

#include "contact_law.h"
#include "fixed.h"

using dem::Fixed;
using dem::FixedWide;
using N = dem::Num<Fixed>;

namespace {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

constexpr int64_t kPoison = INT64_MIN;
constexpr int64_t kMax = INT64_MAX;
constexpr int64_t kOne = int64_t(1) << 32;

// The kernel's 128-bit raw values (FixedWide) from and to the native type: the same
// type on a 64-bit build, two words with DEM_NO_INT128 (wide_int.h).
using KI = dem::fixed_detail::i128;
using KU = dem::fixed_detail::u128;
KI kraw(i128 v) {
  return static_cast<KI>((static_cast<KU>(static_cast<uint64_t>(v >> 64)) << 64) | static_cast<uint64_t>(v));
}
i128 nraw(KI v) {
  return static_cast<i128>((static_cast<u128>(static_cast<uint64_t>(v >> 64)) << 64) | static_cast<uint64_t>(v));
}

Fixed R(int64_t raw) { return Fixed::from_raw(raw); }
Fixed F(double v) { return N::from_double(v); }

// ---- references ---------------------------------------------------------------------

// Nearest integer to num / den (den > 0), ties to even, with native 128-bit division.
i128 ref_round_div(i128 num, i128 den) {
  i128 q = num / den, r = num % den;  // truncated
  if (r < 0) {  // to floor
    q -= 1;
    r += den;
  }
  const i128 twice = 2 * r;
  if (twice > den || (twice == den && (q % 2 != 0))) q += 1;
  return q;
}

int64_t fit(i128 q) { return (q > kMax || q < -kMax) ? kPoison : static_cast<int64_t>(q); }

int64_t ref_mul(int64_t a, int64_t b) {
  if (a == kPoison || b == kPoison) return kPoison;
  return fit(ref_round_div(static_cast<i128>(a) * b, static_cast<i128>(kOne)));
}

int64_t ref_div(int64_t a, int64_t b) {
  if (a == kPoison || b == kPoison || b == 0) return kPoison;
  i128 num = static_cast<i128>(a) * kOne, den = b;
  if (den < 0) {
    num = -num;
    den = -den;
  }
  return fit(ref_round_div(num, den));
}

// The raw value a double should convert to: v 2^32 is exact in long double; nearbyintl
// rounds it once (default mode: to nearest, ties to even).
int64_t ref_from_double(double v) {
  if (!std::isfinite(v)) return kPoison;
  const long double s = std::nearbyintl(std::ldexp(static_cast<long double>(v), 32));
  if (std::fabs(s) > 9223372036854775807.0L) return kPoison;  // also catches +-2^63
  return static_cast<int64_t>(s);
}

// The double nearest to raw 2^-32: (long double)raw is exact, the scaling too, then one
// rounding to double.
double ref_to_double(int64_t raw) {
  return static_cast<double>(std::ldexp(static_cast<long double>(raw), -32));
}

// Exact raw (value 2^32) of a double whose value is a multiple of 2^-32, |d| < 2^94.
i128 exact_raw(double d) {
  int e = 0;
  const double m = std::frexp(d, &e);  // d = m 2^e, 0.5 <= |m| < 1
  const int64_t mi = static_cast<int64_t>(std::ldexp(m, 53));
  const int sh = e - 53 + 32;
  EXPECT_GE(sh, 0);
  return static_cast<i128>(mi) * (static_cast<i128>(1) << sh);
}

// Random raw values spread over every magnitude: a random bit length, a random sign.
struct RawGen {
  std::mt19937_64 g;
  explicit RawGen(uint64_t seed) : g(seed) {}
  uint64_t bits() { return g(); }
  int64_t any() {
    const int len = static_cast<int>(g() % 64);  // 0 .. 63 bits
    const uint64_t m = len == 0 ? 0 : (g() >> (64 - len));
    const int64_t v = static_cast<int64_t>(m);
    return (g() & 1) ? -v : v;
  }
  int64_t nonneg() {
    const int64_t v = any();
    return v < 0 ? -v : v;
  }
};

}  // namespace

// ---- the type's shape -----------------------------------------------------------------

TEST(FixedType, ExplicitConversionsOnly) {
  static_assert(!std::is_convertible<double, Fixed>::value, "no implicit Fixed from double");
  static_assert(!std::is_convertible<int, Fixed>::value, "no implicit Fixed from int");
  static_assert(!std::is_constructible<Fixed, double>::value, "no Fixed(double)");
  static_assert(!std::is_constructible<Fixed, int>::value, "no Fixed(int) but the literal 0");
  static_assert(!std::is_constructible<Fixed, int64_t>::value, "no Fixed(int64_t)");
  static_assert(!std::is_constructible<double, Fixed>::value, "no conversion to double");
  static_assert(!std::is_constructible<int64_t, Fixed>::value, "no conversion to int");
  static_assert(!std::is_convertible<Fixed, FixedWide>::value, "widening is explicit");
  static_assert(std::is_constructible<FixedWide, Fixed>::value, "widening exists");
  static_assert(std::is_trivially_copyable<Fixed>::value && std::is_trivially_default_constructible<Fixed>::value, "");
  static_assert(std::is_trivially_copyable<FixedWide>::value && alignof(FixedWide) == 8, "");
  EXPECT_EQ(Fixed(0).raw(), 0);  // the kernel's R(0)
  EXPECT_EQ(FixedWide(0).raw(), 0);
  // Constant expressions: kernel constants can be computed at compile time.
  static_assert(N::from_ratio(1, 2).raw() == kOne / 2, "");
  static_assert((N::from_int(3) * N::from_ratio(1, 4)).raw() == 3 * kOne / 4, "");
  static_assert(N::sqrt(N::from_int(9)).raw() == 3 * kOne, "");
  static_assert(N::from_double(0.75).raw() == 3 * kOne / 4, "");
  static_assert(N::to_double(N::from_ratio(-5, 8)) == -0.625, "");
}

// ---- exact results --------------------------------------------------------------------

TEST(FixedExact, RepresentableValues) {
  EXPECT_EQ(N::from_int(1).raw(), kOne);
  EXPECT_EQ(N::from_int(-7).raw(), -7 * kOne);
  EXPECT_EQ(N::from_int((int64_t(1) << 31) - 1).raw(), ((int64_t(1) << 31) - 1) * kOne);
  EXPECT_EQ(N::from_ratio(1, 2).raw(), kOne / 2);
  EXPECT_EQ(N::from_ratio(-3, 8).raw(), -3 * kOne / 8);
  EXPECT_EQ(N::from_ratio(3, -8).raw(), -3 * kOne / 8);
  EXPECT_EQ(N::from_ratio(1048577, 1048576).raw(), kOne + 4096);  // 1 + 2^-20
  EXPECT_EQ((F(1.5) + F(2.25)).raw(), F(3.75).raw());
  EXPECT_EQ((F(1.5) - F(2.25)).raw(), F(-0.75).raw());
  EXPECT_EQ((F(1.5) * F(2.25)).raw(), F(3.375).raw());
  EXPECT_EQ((F(-3.0) * F(0.25)).raw(), F(-0.75).raw());
  EXPECT_EQ((F(7.0) / F(2.0)).raw(), F(3.5).raw());
  EXPECT_EQ((F(-7.0) / F(0.5)).raw(), F(-14.0).raw());
  EXPECT_EQ((F(1e4) * F(0.25)).raw(), F(2500.0).raw());  // cn h for the paper's cn
  EXPECT_EQ((-F(2.5)).raw(), F(-2.5).raw());
  EXPECT_EQ(N::abs(F(-2.5)).raw(), F(2.5).raw());
  EXPECT_EQ(N::abs(-Fixed::max()).raw(), kMax);  // symmetric range: abs is exact
  EXPECT_EQ(N::sqrt(F(2.25)).raw(), F(1.5).raw());
  EXPECT_EQ(N::sqrt(F(0.0)).raw(), 0);
  EXPECT_EQ(N::sqrt(R(1)).raw(), int64_t(1) << 16);  // sqrt(2^-32) = 2^-16
  for (int64_t k = 0; k <= 46340; k += 7) EXPECT_EQ(N::sqrt(N::from_int(k * k)).raw(), k * kOne) << k;
  Fixed x = F(1.0);
  x += F(0.5);
  x -= F(0.25);
  EXPECT_EQ(x.raw(), F(1.25).raw());
  EXPECT_EQ(N::to_int(F(3.99)), 3);
  EXPECT_EQ(N::to_int(F(-3.99)), -3);  // toward zero, like static_cast<int64_t>(double)
  EXPECT_EQ(N::to_int(F(-0.5)), 0);
  EXPECT_EQ(N::unit(0).raw(), 0);
  EXPECT_EQ(N::unit(~uint64_t(0)).raw(), kOne - 1);  // < 1
  EXPECT_EQ(N::unit(uint64_t(1) << 63).raw(), kOne / 2);
}

TEST(FixedExact, Comparisons) {
  const Fixed a = F(-1.5), b = F(2.0);
  EXPECT_TRUE(a < b);
  EXPECT_TRUE(a <= b);
  EXPECT_TRUE(b > a);
  EXPECT_TRUE(b >= a);
  EXPECT_FALSE(a == b);
  EXPECT_TRUE(a != b);
  EXPECT_TRUE(a == F(-1.5));
  EXPECT_TRUE(a <= F(-1.5) && a >= F(-1.5));
  EXPECT_FALSE(a < a);
  EXPECT_TRUE(-Fixed::max() < Fixed::max());
  EXPECT_EQ(dem::num_min(a, b).raw(), a.raw());
  EXPECT_EQ(dem::num_max(a, b).raw(), b.raw());
}

// ---- rounding of * and / ------------------------------------------------------------------

TEST(FixedRounding, MultiplicationTies) {
  const Fixed half = N::from_ratio(1, 2);
  // raw k times 1/2: k/2 ulp, a tie for odd k; ties go to even.
  EXPECT_EQ((R(1) * half).raw(), 0);
  EXPECT_EQ((R(3) * half).raw(), 2);
  EXPECT_EQ((R(5) * half).raw(), 2);
  EXPECT_EQ((R(7) * half).raw(), 4);
  EXPECT_EQ((R(-1) * half).raw(), 0);
  EXPECT_EQ((R(-3) * half).raw(), -2);
  EXPECT_EQ((R(-5) * half).raw(), -2);
  // Not ties: 3/4 ulp -> 1, 1/4 ulp -> 0.
  EXPECT_EQ((R(3) * N::from_ratio(1, 4)).raw(), 1);
  EXPECT_EQ((R(1) * N::from_ratio(1, 4)).raw(), 0);
  EXPECT_EQ((R(-3) * N::from_ratio(1, 4)).raw(), -1);
  // Odd function: (-a) b = -(a b) for every a, b (ties to even is symmetric).
  RawGen g(11);
  for (int k = 0; k < 20000; ++k) {
    const Fixed x = R(g.any()), y = R(g.any());
    EXPECT_EQ((-x * y).raw(), (-(x * y)).raw());
  }
}

TEST(FixedRounding, MultiplicationAgainst128BitReference) {
  RawGen g(1);
  for (int k = 0; k < 400000; ++k) {
    const int64_t a = g.any(), b = g.any();
    ASSERT_EQ((R(a) * R(b)).raw(), ref_mul(a, b)) << a << " * " << b;
  }
  const int64_t edge[] = {0, 1, -1, 2, kOne / 2, kOne - 1, kOne, kOne + 1, -kOne, kMax, -kMax, kMax / 2, int64_t(1) << 47};
  for (int64_t a : edge)
    for (int64_t b : edge) ASSERT_EQ((R(a) * R(b)).raw(), ref_mul(a, b)) << a << " * " << b;
}

// operator* has two paths: the x86-64 instructions at run time (fixed.h mul_round_x86)
// and the portable code in constant evaluation (and on every other target). The same
// operands through both: a table computed by the compiler against the run-time products,
// random operands of every length and the range's ends (results next to +-(2^63 - 1),
// exactly -2^63 = poison, ties at the ends).
namespace {
struct MulCase {
  int64_t a, b, p;
};
struct MulCases {
  MulCase v[600];
};
constexpr uint64_t cx_next(uint64_t* s) {
  *s ^= *s << 13;
  *s ^= *s >> 7;
  *s ^= *s << 17;
  return *s;
}
constexpr MulCases make_mul_cases() {
  MulCases c{};
  const int64_t edge[] = {0, 1, -1, 3, kOne / 2, kOne - 1, kOne, kOne + 1, -kOne, -kOne - 1, kMax, -kMax, kMax - 1,
                          int64_t(1) << 62, -(int64_t(1) << 62), int64_t(1) << 33, (int64_t(1) << 33) + 1,
                          -(int64_t(1) << 33), (int64_t(1) << 31) + 1, int64_t(3037000499), -int64_t(3037000500)};
  const int ne = sizeof edge / sizeof edge[0];
  uint64_t s = 0x9e3779b97f4a7c15ull;
  for (int k = 0; k < 600; ++k) {
    int64_t a = 0, b = 0;
    if (k < ne * ne) {
      a = edge[k / ne];
      b = edge[k % ne];
    } else {
      const int la = static_cast<int>(cx_next(&s) % 64), lb = static_cast<int>(cx_next(&s) % 64);
      a = la == 0 ? 0 : static_cast<int64_t>(cx_next(&s) >> (64 - la));
      b = lb == 0 ? 0 : static_cast<int64_t>(cx_next(&s) >> (64 - lb));
      if (cx_next(&s) & 1) a = -a;
      if (cx_next(&s) & 1) b = -b;
    }
    c.v[k] = MulCase{a, b, (Fixed::from_raw(a) * Fixed::from_raw(b)).raw()};
  }
  return c;
}
constexpr MulCases kMulCases = make_mul_cases();
}  // namespace

TEST(FixedRounding, MultiplicationRunTimeEqualsConstantEvaluation) {
  for (const MulCase& m : kMulCases.v) {
    ASSERT_EQ((R(m.a) * R(m.b)).raw(), m.p) << m.a << " * " << m.b;
    ASSERT_EQ(m.p, ref_mul(m.a, m.b)) << m.a << " * " << m.b;
  }
  // Results at the range's ends: q 2^32 + rem over q near +-2^63, rem around the tie.
  std::mt19937_64 g(43);
  for (int k = 0; k < 200000; ++k) {
    const int64_t b = static_cast<int64_t>((g() >> 33) | 1) * ((g() & 1) ? 1 : -1);  // up to 2^31 raw (< 1.0)
    const int64_t q = (g() & 1) ? kMax - static_cast<int64_t>(g() % 4) : -kMax + static_cast<int64_t>(g() % 4) - 1;
    // a ~ q 2^32 / b: a b / 2^32 lands next to q (or beyond the range).
    const i128 a0 = (static_cast<i128>(q) * (static_cast<i128>(1) << 32)) / b;  // q 2^32 (no shift of a negative)
    for (int d = -2; d <= 2; ++d) {
      const i128 a = a0 + d;
      if (a > kMax || a < -kMax) continue;
      ASSERT_EQ((R(static_cast<int64_t>(a)) * R(b)).raw(), ref_mul(static_cast<int64_t>(a), b)) << static_cast<int64_t>(a) << " * " << b;
    }
  }
  EXPECT_TRUE((R(-(int64_t(1) << 62)) * R(int64_t(1) << 33)).is_poison());  // exactly -2^63
  EXPECT_EQ((R(kMax) * R(kOne)).raw(), kMax);
  EXPECT_TRUE((R(kMax) * R(kOne + 1)).is_poison());
  EXPECT_TRUE((Fixed::poison() * R(0)).is_poison());
  EXPECT_TRUE((R(0) * Fixed::poison()).is_poison());
}

TEST(FixedRounding, DivisionTies) {
  const Fixed two = N::from_int(2);
  EXPECT_EQ((R(1) / two).raw(), 0);
  EXPECT_EQ((R(3) / two).raw(), 2);
  EXPECT_EQ((R(5) / two).raw(), 2);
  EXPECT_EQ((R(-3) / two).raw(), -2);
  EXPECT_EQ((R(-5) / two).raw(), -2);
  EXPECT_EQ((R(5) / -two).raw(), -2);
  EXPECT_EQ((N::from_int(1) / N::from_int(3)).raw(), 1431655765);  // 2^32 / 3 = 1431655765.33
  EXPECT_EQ((N::from_int(2) / N::from_int(3)).raw(), 2863311531);  // .67 rounds up
  EXPECT_EQ(N::from_ratio(1, 1000).raw(), 4294967);                // dt = 1e-3: 4294967.296
  EXPECT_EQ(N::from_ratio(1, 10000).raw(), 429497);                // 1/cs: 429496.73
}

TEST(FixedRounding, DivisionAgainst128BitReference) {
  RawGen g(2);
  for (int k = 0; k < 400000; ++k) {
    const int64_t a = g.any(), b = g.any();
    ASSERT_EQ((R(a) / R(b)).raw(), ref_div(a, b)) << a << " / " << b;
  }
  const int64_t edge[] = {0, 1, -1, 2, 3, kOne / 2, kOne - 1, kOne, kOne + 1, -kOne, kMax, -kMax, kMax - 1, int64_t(1) << 62};
  for (int64_t a : edge)
    for (int64_t b : edge) ASSERT_EQ((R(a) / R(b)).raw(), ref_div(a, b)) << a << " / " << b;
  // from_ratio is the same rounding of num 2^32 / den, for any int64 num and den.
  for (int k = 0; k < 100000; ++k) {
    const int64_t n = g.any(), d = g.any();
    const int64_t want = d == 0 ? kPoison : fit(ref_round_div(static_cast<i128>(d < 0 ? -n : n) * kOne, d < 0 ? -static_cast<i128>(d) : d));
    ASSERT_EQ(N::from_ratio(n, d).raw(), want) << n << " / " << d;
  }
}

// The 128/64 long division the kernel uses instead of libgcc's __udivti3.
TEST(FixedRounding, LongDivision128By64) {
  std::mt19937_64 g(3);
  auto check = [](uint64_t u1, uint64_t u0, uint64_t v) {
    const u128 n = (static_cast<u128>(u1) << 64) | u0;
    uint64_t rem = 0;
    const uint64_t q = dem::fixed_detail::udiv128_64(u1, u0, v, &rem);
    ASSERT_EQ(q, static_cast<uint64_t>(n / v)) << u1 << ":" << u0 << " / " << v;
    ASSERT_EQ(rem, static_cast<uint64_t>(n % v)) << u1 << ":" << u0 << " / " << v;
    // The portable long division (constant evaluation, targets without divq) too.
    uint64_t rem_p = 0;
    ASSERT_EQ(dem::fixed_detail::udiv128_64_portable(u1, u0, v, &rem_p), q) << u1 << ":" << u0 << " / " << v;
    ASSERT_EQ(rem_p, rem);
  };
  for (int k = 0; k < 300000; ++k) {
    const int lv = 1 + static_cast<int>(g() % 64);
    uint64_t v = g() >> (64 - lv);
    if (v == 0) v = 1;
    const uint64_t u1 = g() % v, u0 = g();
    check(u1, u0, v);
  }
  const uint64_t vs[] = {1, 2, 3, 0xffffffffu, 0x100000000ull, 0x100000001ull, uint64_t(1) << 63, ~uint64_t(0), (uint64_t(1) << 63) + 1};
  for (uint64_t v : vs) {
    check(0, 0, v);
    check(0, ~uint64_t(0), v);
    check(v - 1, ~uint64_t(0), v);
    check(v - 1, 0, v);
    check(v / 2, v, v);
  }
}

// ---- sqrt ------------------------------------------------------------------------------------

namespace {
// r is sqrt(raw 2^-32) rounded to nearest: with n = raw 2^32 (the radicand in ulp^2),
// r - 1/2 <= sqrt(n) < r + 1/2, i.e. (2r - 1)^2 <= 4n < (2r + 1)^2 in integers (no ties:
// 4n is even, (2r + 1)^2 odd). It also implies the floor form r'^2 <= n < (r' + 1)^2 for
// r' = r or r - 1, which is checked too.
void expect_sqrt_nearest(int64_t raw) {
  const int64_t r = N::sqrt(R(raw)).raw();
  ASSERT_GE(r, 0) << raw;
  const u128 n = static_cast<u128>(raw) << 32, four_n = n * 4;
  const u128 lo = static_cast<u128>(2 * r - 1), hi = static_cast<u128>(2 * r + 1);
  if (r > 0) {
    ASSERT_LE(lo * lo, four_n) << raw << " -> " << r;
  }
  ASSERT_LT(four_n, hi * hi) << raw << " -> " << r;
  const u128 rf = static_cast<u128>(r) * static_cast<u128>(r) <= n ? static_cast<u128>(r) : static_cast<u128>(r - 1);
  ASSERT_TRUE(rf * rf <= n && n < (rf + 1) * (rf + 1)) << raw;
}
}  // namespace

TEST(FixedSqrt, ExactlyRoundedRandom) {
  RawGen g(4);
  for (int k = 0; k < 300000; ++k) expect_sqrt_nearest(g.nonneg());
}

TEST(FixedSqrt, EdgesAndNearSquares) {
  for (int64_t raw = 0; raw < 5000; ++raw) expect_sqrt_nearest(raw);  // tiny
  for (int64_t raw = kMax; raw > kMax - 5000; --raw) expect_sqrt_nearest(raw);  // huge
  for (int sh = 0; sh < 63; ++sh) {
    const int64_t p = int64_t(1) << sh;
    expect_sqrt_nearest(p);
    expect_sqrt_nearest(p - 1);
    expect_sqrt_nearest(p + 1);
  }
  // Radicands next to (r + 1/2)^2, where the rounding decision is closest: raw = the
  // integer nearest to (r + 1/2)^2 / 2^32, and its neighbours.
  std::mt19937_64 g(5);
  for (int k = 0; k < 100000; ++k) {
    const uint64_t r = g() >> (64 - 47);  // sqrt results up to 2^47
    const u128 t = (static_cast<u128>(2 * r + 1) * (2 * r + 1)) / 4;  // floor((r + 1/2)^2)
    const u128 raw = t >> 32;
    for (int d = -1; d <= 1; ++d) {
      const i128 x = static_cast<i128>(raw) + d;
      if (x >= 0 && x <= kMax) expect_sqrt_nearest(static_cast<int64_t>(x));
    }
  }
  // Radicands just below a perfect square s^2 (the Newton step overshoots the floor
  // there; the integer correction must bring it back).
  for (int k = 0; k < 200000; ++k) {
    const uint64_t s = (g() >> (64 - 47)) | (uint64_t(1) << 32);  // results 2^32 .. 2^47
    const u128 sq = static_cast<u128>(s) * s;
    const u128 raw = (sq - 1) >> 32;  // raw 2^32 < s^2
    for (int d = -1; d <= 0; ++d) {
      const i128 x = static_cast<i128>(raw) + d;
      if (x >= 0 && x <= kMax) expect_sqrt_nearest(static_cast<int64_t>(x));
    }
  }
  EXPECT_EQ(N::sqrt(R(kMax)).raw(), 199032864766430);  // sqrt((2^63 - 1) 2^32) = 199032864766430.08
  EXPECT_TRUE(N::sqrt(R(-1)).is_poison());
  EXPECT_TRUE(N::sqrt(F(-4.0)).is_poison());
  EXPECT_TRUE(N::sqrt(Fixed::poison()).is_poison());
}

// The fast square root (fixed_detail::sqrt_scaled_nearest: a chord-and-parabola seed, one Newton step,
// one correction) against a bit-by-bit reference and the former three-step Newton
// (isqrt128_nearest), raw by raw: on random radicands of every length, at every
// normalisation boundary (powers of 4), at every seed interval's ends for every
// normalisation shift, next to perfect squares and next to (r + 1/2)^2.
namespace {
u128 ref_isqrt_floor(u128 n) {  // bit by bit
  u128 r = 0, bit = static_cast<u128>(1) << 126;
  while (bit > n) bit >>= 2;
  while (bit) {
    if (n >= r + bit) {
      n -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  return r;
}
uint64_t ref_sqrt_nearest(uint64_t raw) {
  const u128 n = static_cast<u128>(raw) << 32, f = ref_isqrt_floor(n);
  return static_cast<uint64_t>(n - f * f > f ? f + 1 : f);  // n > (f + 1/2)^2 = f^2 + f + 1/4
}
void expect_fast_sqrt(int64_t raw) {
  if (raw < 0) return;
  const uint64_t u = static_cast<uint64_t>(raw);
  const uint64_t r = dem::fixed_detail::sqrt_scaled_nearest(u);
  ASSERT_EQ(r, ref_sqrt_nearest(u)) << raw;
  ASSERT_EQ(r, dem::fixed_detail::isqrt128_nearest(static_cast<KU>(u) << 32)) << raw;
  ASSERT_EQ(N::sqrt(R(raw)).raw(), static_cast<int64_t>(r)) << raw;
}
}  // namespace

static_assert(dem::fixed_detail::sqrt_scaled_nearest(0) == 0, "");
static_assert(dem::fixed_detail::sqrt_scaled_nearest(1) == 65536, "");  // sqrt(2^32)
static_assert(dem::fixed_detail::sqrt_scaled_nearest(uint64_t(4) << 32) == uint64_t(2) << 32, "");
static_assert(dem::fixed_detail::sqrt_scaled_nearest(uint64_t(INT64_MAX)) == 199032864766430ull, "");

TEST(FixedSqrt, FastAgainstBitByBitReference) {
  RawGen g(41);
  for (int k = 0; k < 300000; ++k) expect_fast_sqrt(g.nonneg());
  std::mt19937_64 h(42);
  for (int k = 0; k < 300000; ++k) expect_fast_sqrt(static_cast<int64_t>(h() >> 1));  // 2^62 .. 2^63: e = 48
  for (int64_t raw = 0; raw < 20000; ++raw) expect_fast_sqrt(raw);
  for (int64_t raw = kMax; raw > kMax - 20000; --raw) expect_fast_sqrt(raw);
  // Powers of 2 and 4 (the normalisation shift changes there) and their neighbours.
  for (int sh = 0; sh < 63; ++sh) {
    const int64_t p = int64_t(1) << sh;
    for (int64_t d = -3; d <= 3; ++d) expect_fast_sqrt(p + d);
    for (int64_t d = -3; d <= 3; ++d) expect_fast_sqrt(p + p / 2 + d);
  }
  // Every seed interval's ends, x = k 2^56 (k = 64 .. 256), for every shift 2t: raw = x 4^-t.
  for (int t = 0; t < 32; ++t) {
    for (uint64_t k = 64; k <= 256; ++k) {
      const u128 x = static_cast<u128>(k) << 56;
      const u128 raw = x >> (2 * t);
      for (int d = -2; d <= 2; ++d) {
        const i128 v = static_cast<i128>(raw) + d;
        if (v >= 0 && v <= kMax) expect_fast_sqrt(static_cast<int64_t>(v));
      }
    }
  }
  // Next to perfect squares s^2 and to (s + 1/2)^2 (in ulp^2: raw 2^32), results of every size.
  for (int k = 0; k < 300000; ++k) {
    const uint64_t s = h() >> (16 + h() % 48);  // 1 .. 48 bits
    const u128 sq = static_cast<u128>(s) * s, mid = sq + s;  // floor((s + 1/2)^2)
    for (const u128 m : {sq, mid}) {
      const u128 raw = m >> 32;
      for (int d = -1; d <= 1; ++d) {
        const i128 v = static_cast<i128>(raw) + d;
        if (v >= 0 && v <= kMax) expect_fast_sqrt(static_cast<int64_t>(v));
      }
    }
  }
  // Radicands the paper case takes (squared distances of touching unit discs, ~4).
  for (int k = 0; k < 200000; ++k) expect_fast_sqrt((int64_t(15) << 30) + static_cast<int64_t>(h() % (uint64_t(1) << 32)));
}

// ---- conversions ---------------------------------------------------------------------------

TEST(FixedConvert, DyadicRoundTrip) {
  // Every double m 2^e with at most 32 fraction bits and |value| < 2^31 is a Fixed;
  // from_double and to_double must be exact inverses on them.
  std::mt19937_64 g(6);
  for (int k = 0; k < 200000; ++k) {
    const int e = -32 + static_cast<int>(g() % 63);  // lowest bit weight 2^e, e in [-32, 30]
    const int top = 30 - e;                           // bits available below 2^31
    const int len = 1 + static_cast<int>(g() % static_cast<uint64_t>(top < 53 ? top + 1 : 53));
    const uint64_t m = (g() >> (64 - len)) | 1;
    const double v = ((g() & 1) ? -1.0 : 1.0) * std::ldexp(static_cast<double>(m), e);
    ASSERT_LT(std::fabs(v), 2147483648.0);
    Fixed f(0);
    ASSERT_TRUE(Fixed::from_double_checked(v, &f)) << v;
    ASSERT_EQ(f.raw(), static_cast<int64_t>(std::ldexp(v, 32))) << v;  // exact
    ASSERT_EQ(N::to_double(f), v) << v;
  }
  const double vals[] = {0.0, -0.0, 0.5, -0.5, 1.0, 2.25, 1e4, 20.0, 600.0, 0.0009765625, std::ldexp(1.0, -32),
                         -std::ldexp(1.0, -32), 2147483647.0, -2147483647.0, std::ldexp(1.0, 31) - std::ldexp(1.0, -21)};
  for (double v : vals) {
    EXPECT_EQ(N::to_double(F(v)), v) << v;
    EXPECT_EQ(F(v).raw(), ref_from_double(v)) << v;
  }
  // The largest double below 2^31 (2^31 - 2^-21; 2^31 - 2^-32 is not a double).
  EXPECT_EQ(F(std::ldexp(1.0, 31) - std::ldexp(1.0, -21)).raw(), kMax - ((int64_t(1) << 11) - 1));
}

TEST(FixedConvert, FromDoubleRoundsToNearest) {
  std::mt19937_64 g(7);
  for (int k = 0; k < 300000; ++k) {
    // Random doubles of every magnitude from 2^-40 to 2^32 (some out of range).
    const double v = ((g() & 1) ? -1.0 : 1.0) * std::ldexp(1.0 + static_cast<double>(g() >> 12) * 0x1p-52,
                                                           -40 + static_cast<int>(g() % 73));
    Fixed f(0);
    const bool ok = Fixed::from_double_checked(v, &f);
    const int64_t want = ref_from_double(v);
    ASSERT_EQ(f.raw(), want) << v;
    ASSERT_EQ(ok, want != kPoison) << v;
  }
  EXPECT_EQ(F(0.1).raw(), 429496730);  // 0.1 2^32 = 429496729.6
  EXPECT_EQ(F(1e-3).raw(), 4294967);
  EXPECT_EQ(F(std::ldexp(1.0, -33)).raw(), 0);      // tie -> even 0
  EXPECT_EQ(F(std::ldexp(3.0, -33)).raw(), 2);      // 1.5 ulp -> 2
  EXPECT_EQ(F(-std::ldexp(3.0, -33)).raw(), -2);
  EXPECT_EQ(F(std::ldexp(5.0, -33)).raw(), 2);      // 2.5 ulp -> 2
  EXPECT_EQ(F(std::ldexp(1.0, -34) * 3).raw(), 1);  // 0.75 ulp -> 1
  EXPECT_EQ(F(1e-300).raw(), 0);
  EXPECT_EQ(F(4.9e-324).raw(), 0);  // subnormal
  EXPECT_EQ(F(-0.0).raw(), 0);
}

TEST(FixedConvert, FromDoubleRangeCheck) {
  Fixed f(0);
  EXPECT_FALSE(Fixed::from_double_checked(2147483648.0, &f));  // 2^31
  EXPECT_TRUE(f.is_poison());
  EXPECT_FALSE(Fixed::from_double_checked(-2147483648.0, &f));  // -2^31: raw INT64_MIN is poison
  EXPECT_FALSE(Fixed::from_double_checked(std::ldexp(1.0, 31) - std::ldexp(1.0, -34), &f));  // rounds to 2^31
  EXPECT_FALSE(Fixed::from_double_checked(1e300, &f));
  EXPECT_FALSE(Fixed::from_double_checked(HUGE_VAL, &f));
  EXPECT_FALSE(Fixed::from_double_checked(-HUGE_VAL, &f));
  EXPECT_FALSE(Fixed::from_double_checked(std::nan(""), &f));
  EXPECT_TRUE(Fixed::from_double_checked(-2147483647.5, &f));
  EXPECT_EQ(f.raw(), -kMax + (kOne / 2 - 1));
  EXPECT_TRUE(N::from_double(3e9).is_poison());
}

TEST(FixedConvert, ToDoubleRoundsToNearest) {
  RawGen g(8);
  for (int k = 0; k < 300000; ++k) {
    const int64_t raw = g.any();
    if (raw == kPoison) continue;
    const double d = N::to_double(R(raw));
    ASSERT_EQ(d, ref_to_double(raw)) << raw;
  }
  // Ties above 2^53: raw = 2^53 + 1 is halfway between two doubles; even wins.
  EXPECT_EQ(N::to_double(R((int64_t(1) << 53) + 1)), std::ldexp(1.0, 21));
  EXPECT_EQ(N::to_double(R((int64_t(1) << 53) + 3)), std::ldexp(static_cast<double>((int64_t(1) << 53) + 4), -32));
  EXPECT_EQ(N::to_double(R(kMax)), 2147483648.0);  // nearest double to 2^31 - 2^-32
  EXPECT_TRUE(std::isnan(N::to_double(Fixed::poison())));
  EXPECT_EQ(N::to_int(Fixed::poison()), 0);
}

// ---- overflow policy: poison -------------------------------------------------------------

TEST(FixedOverflow, EdgesGivePoison) {
  const Fixed mx = Fixed::max(), u = Fixed::ulp();
  EXPECT_EQ((mx - u + u).raw(), kMax);  // the edge itself is fine
  EXPECT_TRUE((mx + u).is_poison());
  EXPECT_TRUE((-mx - u).is_poison());
  EXPECT_TRUE((mx - (-u)).is_poison());
  EXPECT_TRUE((mx + mx).is_poison());
  EXPECT_TRUE((-mx + -mx).is_poison());
  EXPECT_EQ((mx + -mx).raw(), 0);
  EXPECT_TRUE((R(-(int64_t(1) << 62)) + R(-(int64_t(1) << 62))).is_poison());  // exactly -2^63: not a number
  EXPECT_TRUE((N::from_int(65536) * N::from_int(32768)).is_poison());  // 2^31
  EXPECT_EQ((N::from_int(65536) * N::from_int(32767)).raw(), 2147418112 * kOne);
  EXPECT_TRUE((N::from_int(-65536) * N::from_int(32768)).is_poison());  // -2^31 is out too
  EXPECT_TRUE((mx * N::from_ratio(3, 2)).is_poison());
  EXPECT_TRUE((N::from_int(1) / Fixed(0)).is_poison());
  EXPECT_TRUE((Fixed(0) / Fixed(0)).is_poison());
  EXPECT_TRUE((N::from_int(1 << 20) / N::from_ratio(1, 1 << 12)).is_poison());  // 2^32
  EXPECT_TRUE((mx / R(kOne - 1)).is_poison());
  EXPECT_EQ((mx / N::from_int(1)).raw(), kMax);
  EXPECT_TRUE(N::from_int(int64_t(1) << 31).is_poison());
  EXPECT_TRUE(N::from_int(-(int64_t(1) << 31)).is_poison());
  EXPECT_EQ(N::from_int(-((int64_t(1) << 31) - 1)).raw(), -kMax + (kOne - 1));
  EXPECT_TRUE(N::from_ratio(1, 0).is_poison());
  EXPECT_TRUE(N::from_ratio(int64_t(1) << 31, 1).is_poison());
  EXPECT_TRUE(N::from_ratio(INT64_MIN, 1).is_poison());
  EXPECT_EQ(N::from_ratio(INT64_MIN, INT64_MIN).raw(), kOne);
}

TEST(FixedOverflow, PoisonIsStickyAndFailsEveryComparison) {
  const Fixed p = Fixed::poison(), one = N::from_int(1), z(0);
  const Fixed results[] = {p + one, one + p, p - one, one - p, -p, p * z, z * p, p * one, p / one, one / p,
                           N::abs(p), N::sqrt(p), FixedWide(p).to_fixed()};
  for (const Fixed& r : results) EXPECT_TRUE(r.is_poison());
  Fixed acc = one;
  acc += p;
  acc -= one;
  EXPECT_TRUE(acc.is_poison());
  EXPECT_FALSE(p == p);
  EXPECT_TRUE(p != p);
  EXPECT_FALSE(p < one);
  EXPECT_FALSE(one < p);
  EXPECT_FALSE(p <= one);
  EXPECT_FALSE(one <= p);
  EXPECT_FALSE(p > one);
  EXPECT_FALSE(one > p);
  EXPECT_FALSE(p >= one);
  EXPECT_FALSE(one >= p);
  EXPECT_FALSE(p < p);
  EXPECT_FALSE(p <= p);
  EXPECT_FALSE(dem::is_finite(p));
  EXPECT_TRUE(dem::is_finite(-Fixed::max()));
  // An overflow early in a chain survives multiplication by zero (a saturated value
  // would not): the kernel's bound check at the end still sees it.
  const Fixed f = (Fixed::max() + Fixed::ulp()) * z;
  EXPECT_TRUE(f.is_poison());
  // finish_pass: ok &= (p2 < huge) & (abs(w) < huge), as written for doubles.
  const Fixed px = N::from_int(30000) * N::from_int(30000);  // 9e8: fine
  EXPECT_TRUE(is_finite(px));
  const Fixed p2 = px * px + px * px;  // overflows
  const Fixed huge = N::huge();
  EXPECT_FALSE(p2 < huge);
  EXPECT_FALSE(N::abs(p2) < huge);
  EXPECT_TRUE(N::from_int(1000) * N::from_int(1000) < huge);
  // cell_index: `if (!(t >= R(0))) return 0;` sends poison to cell 0, as NaN.
  EXPECT_TRUE(!(p >= Fixed(0)));
}

// ---- the wide accumulator ------------------------------------------------------------------

TEST(FixedWideAcc, ExactSumsBeyondTheFixedRange) {
  // 1e5 discs: ~1e8 energy units per second, 1e5 per step; 1e6 steps (1000 s at dt 1e-3)
  // sum to 1e11, 47 times the Fixed range, exactly.
  const Fixed inc = N::from_ratio(100000, 1) + N::from_ratio(1, 3);
  FixedWide s(0);
  for (int k = 0; k < 1000000; ++k) s += inc;
  EXPECT_EQ(nraw(s.raw()), static_cast<i128>(inc.raw()) * 1000000);
  EXPECT_TRUE(s.to_fixed().is_poison());  // does not fit a Fixed
  EXPECT_NEAR(N::to_double(s), 1e11 + 1e6 / 3.0, 1e-3);
  FixedWide t = s;
  t -= s;
  EXPECT_EQ(t.raw(), 0);
  EXPECT_EQ(FixedWide(N::from_ratio(-5, 4)).to_fixed().raw(), -5 * kOne / 4);  // sign extension
  EXPECT_TRUE(FixedWide(N::from_int(1)) > FixedWide(N::from_int(-1)));
  EXPECT_TRUE((FixedWide(0) + Fixed::max() + Fixed::ulp()).to_fixed().is_poison());
  EXPECT_EQ((FixedWide(0) + Fixed::max() + Fixed::ulp() - Fixed::ulp()).to_fixed().raw(), kMax);
  // Poison is sticky here too, and so is the (remote) int128 overflow.
  FixedWide q = s;
  q += Fixed::poison();
  q += N::from_int(1);
  EXPECT_TRUE(q.is_poison());
  EXPECT_TRUE(std::isnan(N::to_double(q)));
  EXPECT_FALSE(q == q);
  const FixedWide big = FixedWide::from_raw(kraw(~(static_cast<i128>(1) << 127)));  // INT128_MAX
  EXPECT_TRUE((big + FixedWide(Fixed::ulp())).is_poison());  // wraps onto the poison raw
  EXPECT_TRUE((big + FixedWide(N::from_int(1))).is_poison());  // wraps past it
  EXPECT_TRUE((-big - FixedWide(N::from_int(1))).is_poison());
  EXPECT_TRUE((-big + -big).is_poison());
}

TEST(FixedWideAcc, ToDoubleRoundsToNearest) {
  std::mt19937_64 g(9);
  for (int k = 0; k < 200000; ++k) {
    const int len = static_cast<int>(g() % 120);
    const u128 m = len == 0 ? 0 : (((static_cast<u128>(g()) << 64) | g()) >> (128 - len));
    const i128 raw = (g() & 1) ? -static_cast<i128>(m) : static_cast<i128>(m);
    const double d = FixedWide::from_raw(kraw(raw)).to_double();
    if (len < 64) {
      ASSERT_EQ(d, ref_to_double(static_cast<int64_t>(raw))) << len;
      continue;
    }
    // |d| >= 2^31: its neighbours are multiples of 2^-32 too; none is closer, and a tie
    // goes to the even significand.
    const i128 at = exact_raw(d), up = exact_raw(std::nextafter(d, HUGE_VAL)), dn = exact_raw(std::nextafter(d, -HUGE_VAL));
    const i128 e0 = at > raw ? at - raw : raw - at, e1 = up > raw ? up - raw : raw - up, e2 = dn > raw ? dn - raw : raw - dn;
    ASSERT_LE(e0, e1) << len;
    ASSERT_LE(e0, e2) << len;
    if (e0 == e1 || e0 == e2) {
      int e = 0;
      const int64_t sig = static_cast<int64_t>(std::ldexp(std::frexp(d, &e), 53));
      ASSERT_EQ(sig % 2, 0) << len;
    }
  }
}

// ---- the kernel's contact law with R = Fixed ------------------------------------------------

TEST(FixedKernel, ContactLawAgreesWithDouble) {
  // The templates of contact_law.h instantiate with Fixed unchanged and agree with the
  // double results to the resolution of the inputs (the paper's constants).
  const double dt = 1e-3, cn = 1e4, cs = 1e4, ck = 0.5;
  std::mt19937_64 g(10);
  std::uniform_real_distribution<double> uh(0.0, 0.3), uv(-20.0, 20.0), uf(-2000.0, 2000.0);
  for (int k = 0; k < 20000; ++k) {
    const double h = uh(g), vt = uv(g), fs_old = uf(g);
    const double fn_d = dem::normal_force<double, DEM_NORMAL_LINEAR>(cn, h);
    const Fixed fn_f = dem::normal_force<Fixed, DEM_NORMAL_LINEAR>(F(cn), F(h));
    ASSERT_NEAR(N::to_double(fn_f), fn_d, 1e-5);
    const double hz_d = dem::normal_force<double, DEM_NORMAL_HERTZ>(cn, h);
    const Fixed hz_f = dem::normal_force<Fixed, DEM_NORMAL_HERTZ>(F(cn), F(h));
    ASSERT_NEAR(N::to_double(hz_f), hz_d, 1e-5);
    // The law of contact_law.h with a coulomb material, no rotation (vt is the slip rate).
    dem::Material<double> md{cn, cs, ck, 0.3, 1.0, 1.0 / cs, ck * cs, 1.0, DEM_FRICTION_COULOMB};
    dem::Material<Fixed> mf{F(cn), F(cs), F(ck), F(0.3), N::from_int(1), N::from_ratio(1, 10000), F(ck * cs),
                            N::from_int(1), DEM_FRICTION_COULOMB};
    const auto cd = dem::law_const<double>(md, dt);
    const auto cf = dem::law_const<Fixed>(mf, F(dt));
    const auto od = dem::contact_law<double, DEM_NORMAL_LINEAR, DEM_LEVER_RADIUS, dem::kCoulomb, false>(
        cd, h, vt, 0.0, 1.0, 0.0, 0.0, fs_old, false, 0.0, 0.0, 0.0);
    const auto of = dem::contact_law<Fixed, DEM_NORMAL_LINEAR, DEM_LEVER_RADIUS, dem::kCoulomb, false>(
        cf, F(h), F(vt), Fixed(0), N::from_int(1), Fixed(0), Fixed(0), F(fs_old), false, Fixed(0), Fixed(0), Fixed(0));
    const double fs_d = od.fs;
    const Fixed fs_f = of.fs;
    const bool sd = od.slide, sf = of.slide;
    const double wd = sd ? dem::plastic_work<double, dem::kCoulomb>(cd, od) : 0.0;
    const Fixed wf = sf ? dem::plastic_work<Fixed, dem::kCoulomb>(cf, of) : Fixed(0);
    // dt = 1e-3 is not a Fixed (relative error 7e-8): cs dt vt differs by up to 1.4e-5.
    ASSERT_NEAR(N::to_double(fs_f), fs_d, 1e-4);
    // Plastic work cap (|Fs*| - cap) / cs: |Fs*| carries that 1.4e-5, cap = ck cn h the
    // 1.2e-6 of h's rounding, and 1/cs = 1e-4 is off by 6.3e-7 relative.
    const double cap = ck * fn_d, excess = std::fabs(fs_old - cs * dt * vt) - cap;
    if (std::fabs(excess) > 1e-3) {
      ASSERT_EQ(sf, sd);
      if (sd) {
        ASSERT_NEAR(N::to_double(wf), wd, (cap * 2e-5 + excess * 2e-6) / cs + 1e-6 * wd + 1e-8);
      }
    }
    const double e_d = dem::contact_energy(DEM_NORMAL_LINEAR, cn, cs, h, fs_d);
    const Fixed e_f = dem::contact_energy(DEM_NORMAL_LINEAR, F(cn), F(cs), F(h), fs_f);
    ASSERT_NEAR(N::to_double(e_f), e_d, 1e-4);
  }
}

// ---- determinism: the same bits in every build ---------------------------------------------

// A digest of 1.2 million operations on random operands. The arithmetic is integer-only
// with no undefined behaviour, so the optimiser and the compiler cannot change a result;
// this test pins that: the constant was computed once and must come out of every build
// (make OPT=-O0, the default -O2, OPT=-O3, CXX=clang++). docs/fixed_point.md explains.
TEST(FixedDeterminism, GoldenDigestOfOperations) {
  RawGen g(12345);
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the raw results
  auto mix = [&h](int64_t v) {
    uint64_t u = static_cast<uint64_t>(v);
    for (int k = 0; k < 8; ++k) {
      h ^= u & 0xffu;
      h *= 1099511628211ull;
      u >>= 8;
    }
  };
  Fixed chain = N::from_ratio(1, 3);
  for (int k = 0; k < 100000; ++k) {
    const Fixed a = R(g.any()), b = R(g.any());
    mix((a + b).raw());
    mix((a - b).raw());
    mix((a * b).raw());
    mix((a / b).raw());
    mix(N::sqrt(N::abs(a)).raw());
    mix(N::from_ratio(a.raw(), b.raw()).raw());
    mix(N::unit(g.bits()).raw());
    mix(N::to_int(a));
    mix((a < b) + 2 * (a <= b) + 4 * (a == b));
    double d = N::to_double(a);
    int64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    mix(bits);
    mix(N::from_double(d * 1.0000001).raw());
    // A physics-like chain: x += v dt with a damped, forced v.
    chain = chain + (N::from_ratio(1, 1000) * (chain * N::from_ratio(-1, 7) + N::unit(g.bits())));
    mix(chain.raw());
  }
  EXPECT_EQ(h, 0xb09e2882032edc52ull) << std::hex << "digest 0x" << h;
}
