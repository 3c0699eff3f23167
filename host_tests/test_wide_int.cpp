// test_wide_int.cpp - the two-word 128-bit integers of kernel/wide_int.h (what fixed.h
// uses on targets without __int128) against the compiler's __int128, bit for bit, on
// edge and random operands: every operation fixed.h uses. The fixed goldens through the
// two-word path: make determinism's no-int128 build (DEM_NO_INT128).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "wide_int.h"

namespace {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;
using dem::wide::WideI;
using dem::wide::WideU;

WideU wu(u128 v) { return WideU(static_cast<uint64_t>(v >> 64), static_cast<uint64_t>(v)); }
WideI wi(i128 v) { return WideI(wu(static_cast<u128>(v))); }
u128 nu(WideU v) { return (static_cast<u128>(v.hi) << 64) | v.lo; }
i128 ni(WideI v) { return static_cast<i128>(nu(static_cast<WideU>(v))); }

std::vector<u128> operands() {
  std::vector<u128> v;
  const uint64_t edges[] = {0, 1, 2, 3, 0x7fffffffull, 0x80000000ull, 0xffffffffull, 0x100000000ull,
                            0x7fffffffffffffffull, 0x8000000000000000ull, 0xfffffffffffffffeull,
                            0xffffffffffffffffull};
  for (uint64_t h : edges)
    for (uint64_t l : edges) v.push_back((static_cast<u128>(h) << 64) | l);
  std::mt19937_64 g(12345);
  for (int k = 0; k < 400; ++k) {
    const u128 x = (static_cast<u128>(g()) << 64) | g();
    v.push_back(x >> (g() % 128));  // every magnitude
    v.push_back(x);
  }
  return v;
}

TEST(WideInt, Mul64x64IsTheFullProduct) {
  std::mt19937_64 g(7);
  const uint64_t edges[] = {0, 1, 0xffffffffull, 0x100000000ull, 0xffffffffffffffffull, 0x8000000000000000ull};
  for (uint64_t a : edges)
    for (uint64_t b : edges) {
      uint64_t hi = 0, lo = 0;
      dem::wide::mul_64x64(a, b, &hi, &lo);
      const u128 p = static_cast<u128>(a) * b;
      EXPECT_EQ(hi, static_cast<uint64_t>(p >> 64));
      EXPECT_EQ(lo, static_cast<uint64_t>(p));
    }
  for (int k = 0; k < 100000; ++k) {
    const uint64_t a = g() >> (g() % 64), b = g() >> (g() % 64);
    uint64_t hi = 0, lo = 0;
    dem::wide::mul_64x64(a, b, &hi, &lo);
    const u128 p = static_cast<u128>(a) * b;
    ASSERT_EQ(hi, static_cast<uint64_t>(p >> 64)) << a << " * " << b;
    ASSERT_EQ(lo, static_cast<uint64_t>(p)) << a << " * " << b;
  }
  constexpr uint64_t kHi = [] {
    uint64_t hi = 0, lo = 0;
    dem::wide::mul_64x64(0xffffffffffffffffull, 0xffffffffffffffffull, &hi, &lo);
    return hi;
  }();
  static_assert(kHi == 0xfffffffffffffffeull, "constexpr");
}

TEST(WideInt, UnsignedOperationsMatchInt128) {
  const std::vector<u128> v = operands();
  for (u128 a : v) {
    for (int s : {0, 1, 31, 32, 33, 63, 64, 65, 96, 127}) {
      ASSERT_EQ(nu(wu(a) << s), a << s) << s;
      ASSERT_EQ(nu(wu(a) >> s), a >> s) << s;
    }
    EXPECT_EQ(static_cast<uint64_t>(wu(a)), static_cast<uint64_t>(a));
    EXPECT_EQ(nu(-wu(a)), 0 - a);
    EXPECT_EQ(static_cast<bool>(wu(a)), a != 0);
  }
  for (size_t i = 0; i < v.size(); i += 3) {
    for (size_t j = 0; j < v.size(); j += 5) {
      const u128 a = v[i], b = v[j];
      ASSERT_EQ(nu(wu(a) + wu(b)), a + b);
      ASSERT_EQ(nu(wu(a) - wu(b)), a - b);
      ASSERT_EQ(nu(wu(a) * wu(b)), a * b);
      ASSERT_EQ(nu(wu(a) & wu(b)), a & b);
      ASSERT_EQ(nu(wu(a) | wu(b)), a | b);
      ASSERT_EQ(nu(wu(a) ^ wu(b)), a ^ b);
      ASSERT_EQ(wu(a) < wu(b), a < b);
      ASSERT_EQ(wu(a) <= wu(b), a <= b);
      ASSERT_EQ(wu(a) > wu(b), a > b);
      ASSERT_EQ(wu(a) >= wu(b), a >= b);
      ASSERT_EQ(wu(a) == wu(b), a == b);
      ASSERT_EQ(wu(a) != wu(b), a != b);
    }
  }
  // From 64-bit values as fixed.h writes them: implicit, zero-extended.
  const WideU one = 1;
  EXPECT_EQ(nu(one << 127), static_cast<u128>(1) << 127);
  EXPECT_EQ(nu(0 - WideU(5)), 0 - static_cast<u128>(5));
}

TEST(WideInt, SignedOperationsMatchInt128) {
  const std::vector<u128> v = operands();
  for (u128 ua : v) {
    const i128 a = static_cast<i128>(ua);
    for (int s : {0, 1, 31, 32, 33, 63, 64, 65, 96, 127}) {
      ASSERT_EQ(ni(wi(a) >> s), a >> s) << s;  // arithmetic
      ASSERT_EQ(ni(wi(a) << s), static_cast<i128>(ua << s)) << s;
    }
    EXPECT_EQ(ni(-wi(a)), static_cast<i128>(0 - ua));
    EXPECT_EQ(static_cast<int64_t>(wi(a)), static_cast<int64_t>(a));
    EXPECT_EQ(static_cast<uint64_t>(wi(a)), static_cast<uint64_t>(a));
    EXPECT_EQ(wi(a) < 0, a < 0);
  }
  for (size_t i = 0; i < v.size(); i += 3) {
    for (size_t j = 0; j < v.size(); j += 5) {
      const i128 a = static_cast<i128>(v[i]), b = static_cast<i128>(v[j]);
      ASSERT_EQ(ni(wi(a) + wi(b)), static_cast<i128>(v[i] + v[j]));
      ASSERT_EQ(ni(wi(a) - wi(b)), static_cast<i128>(v[i] - v[j]));
      ASSERT_EQ(ni(wi(a) * wi(b)), static_cast<i128>(v[i] * v[j]));
      ASSERT_EQ(ni(wi(a) ^ wi(b)), a ^ b);
      ASSERT_EQ(ni(wi(a) & wi(b)), a & b);
      ASSERT_EQ(ni(wi(a) | wi(b)), a | b);
      ASSERT_EQ(wi(a) != wi(b), a != b);
      ASSERT_EQ(wi(a) < wi(b), a < b);
      ASSERT_EQ(wi(a) <= wi(b), a <= b);
      ASSERT_EQ(wi(a) > wi(b), a > b);
      ASSERT_EQ(wi(a) >= wi(b), a >= b);
      ASSERT_EQ(wi(a) == wi(b), a == b);
    }
  }
  // From int64 as fixed.h writes them: sign-extended; products of two int64s exact.
  std::mt19937_64 g(99);
  for (int k = 0; k < 100000; ++k) {
    const int64_t x = static_cast<int64_t>(g()) >> (g() % 64), y = static_cast<int64_t>(g()) >> (g() % 64);
    ASSERT_EQ(ni(WideI(x) * y), static_cast<i128>(x) * y) << x << " * " << y;
  }
  EXPECT_EQ(ni(WideI(int64_t(-1))), static_cast<i128>(-1));
  EXPECT_EQ(ni(WideI(INT64_MIN)), static_cast<i128>(INT64_MIN));
  // Mixed signedness converts as __int128 does: an unsigned 2^63 stays positive, a
  // negative value sign-extends into the unsigned type.
  const uint64_t big = uint64_t(1) << 63;
  EXPECT_EQ(ni(WideI(big)), static_cast<i128>(big));
  EXPECT_EQ(nu(WideU(int64_t(-1))), static_cast<u128>(int64_t(-1)));
  EXPECT_EQ(nu(WideU(-7)), static_cast<u128>(-7));
  EXPECT_EQ(ni(WideI(0xffffffffu)), static_cast<i128>(0xffffffffu));
  EXPECT_EQ(ni(WideI(-3) * WideI(5u)), static_cast<i128>(-15));
}

}  // namespace
