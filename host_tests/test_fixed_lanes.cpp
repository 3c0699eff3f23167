// test_fixed_lanes.cpp - the fixed-point lanes (kernel/fixed_lanes.h: eight Fixed per
// AVX-512 vector, the disc-disc pass of a fixed-point world on that level) give in every
// lane the raw value of Fixed's own operation (kernel/fixed.h) on the same operands:
// random operands of every size, the rounding ties of * and /, poison, the range's ends,
// division by zero, negative square roots, and the quotients the division's estimate
// does not cover (its exact fallback). Skipped on a processor without AVX-512.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "dem.h"
#include "fixed.h"
#include "fixed_lanes_probe.h"
#include "neighbor.h"

using dem::Fixed;
namespace probe = fixed_lanes_probe;

namespace {

constexpr int64_t kPoison = INT64_MIN;
constexpr int64_t kOne = int64_t(1) << 32;

bool have_lanes() {
  if (!probe::available()) return false;
  dem_params p = dem_default_params();
  p.number = DEM_NUMBER_FIXED;
  p.simd = DEM_SIMD_AVX512;
  return dem_params_check(&p, nullptr) == DEM_OK;
}

Fixed F(int64_t raw) { return Fixed::from_raw(raw); }

// Fixed's answer for one lane.
int64_t scalar(probe::Op op, int64_t a, int64_t b, int64_t period, int64_t half) {
  const Fixed x = F(a), y = F(b);
  switch (op) {
    case probe::kAdd: return (x + y).raw();
    case probe::kSub: return (x - y).raw();
    case probe::kNeg: return (-x).raw();
    case probe::kMul: return (x * y).raw();
    case probe::kDiv: return (x / y).raw();
    case probe::kSqrt: return Fixed::sqrt(x).raw();
    case probe::kAbs: return Fixed::abs(x).raw();
    case probe::kMin: return dem::num_min(x, y).raw();
    case probe::kLess: return x < y ? -1 : 0;
    case probe::kLessEq: return x <= y ? -1 : 0;
    case probe::kGreater: return x > y ? -1 : 0;
    case probe::kGreaterEq: return x >= y ? -1 : 0;
    case probe::kWrap: return dem::wrap_dx(x, F(period), F(half)).raw();
  }
  return 0;
}

const char* name(probe::Op op) {
  static const char* const n[] = {"+", "-", "unary -", "*", "/", "sqrt", "abs", "min", "<", "<=", ">", ">=", "wrap"};
  return n[op];
}

// Operands of every kind: any 64 bits, any length and sign, the special values, and
// pairs built to hit the rounding ties of * and /.
struct Gen {
  std::mt19937_64 rng{20261224};
  int64_t any_length() {
    const uint64_t v = rng() >> (rng() % 64);
    return (rng() & 1) ? -static_cast<int64_t>(v >> 1) : static_cast<int64_t>(v >> 1);
  }
  int64_t special() {
    static const int64_t s[] = {0, 1, -1, kOne, -kOne, kOne / 2, -kOne / 2, kPoison, INT64_MAX, -INT64_MAX,
                                int64_t(1) << 61, (int64_t(1) << 61) - 1, -(int64_t(1) << 61), int64_t(1) << 62,
                                int64_t(1) << 31, (int64_t(1) << 31) - 1, int64_t(1) << 50, (int64_t(1) << 50) + 1,
                                int64_t(3) << 40, INT64_MAX - 1, 2, 3};
    return s[rng() % (sizeof s / sizeof s[0])];
  }
  int64_t one_of() {
    switch (rng() % 4) {
      case 0: return static_cast<int64_t>(rng());
      case 1: return special();
      default: return any_length();
    }
  }
  // a * b with the product's low 32 bits exactly 2^31 (a tie) or near it.
  void mul_tie(int64_t* a, int64_t* b) {
    const int s = static_cast<int>(rng() % 32);
    *a = static_cast<int64_t>((rng() >> 40) | 1) << s;
    *b = static_cast<int64_t>((rng() >> 40) | 1) << (31 - s);
    if (rng() & 1) *a += static_cast<int64_t>(rng() % 3) - 1;
    if (rng() & 1) *a = -*a;
    if (rng() & 1) *b = -*b;
  }
  // |a| 2^32 / |b| = q + 1/2 exactly (a tie): |b| = 2^33 c, |a| = (2q + 1) c.
  void div_tie(int64_t* a, int64_t* b) {
    const int64_t c = static_cast<int64_t>(rng() >> (34 + rng() % 28)) | 1;
    const int64_t q = static_cast<int64_t>(rng() >> (34 + rng() % 30));  // shifts below 64
    *b = c << 33;
    *a = (2 * q + 1) * c;
    if (*b <= 0 || *a < 0) *a = 1, *b = int64_t(1) << 33;
    if (rng() & 1) *a = -*a;
    if (rng() & 1) *b = -*b;
  }
};

// rounds x 8 lanes of op against Fixed's, with operands from pick(&a, &b).
// kWrap: the period and half in b[0], b[1].
using Apply = void (*)(int, const int64_t*, const int64_t*, int64_t*);

template <class Pick>
void check(probe::Op op, int rounds, Pick pick, int64_t period = 0, int64_t half = 0, Apply apply = probe::apply) {
  int64_t a[8], b[8], got[8];
  long bad = 0;
  for (int r = 0; r < rounds; ++r) {
    for (int l = 0; l < 8; ++l) pick(&a[l], &b[l]);
    if (op == probe::kWrap) b[0] = period, b[1] = half;
    apply(op, a, b, got);
    for (int l = 0; l < 8; ++l) {
      const int64_t want = scalar(op, a[l], b[l], b[0], b[1]);
      if (got[l] != want && ++bad <= 5) {
        ADD_FAILURE() << name(op) << " lane " << l << ": a " << a[l] << " b " << b[l] << " gave " << got[l]
                      << ", Fixed gives " << want;
      }
    }
  }
  EXPECT_EQ(bad, 0) << name(op);
}

TEST(FixedLanes, EveryOperationLaneByLaneAsFixed) {
  if (!have_lanes()) GTEST_SKIP() << "no AVX-512 fixed-point lanes on this processor";
  Gen g;
  for (int op = probe::kAdd; op <= probe::kGreaterEq; ++op) {
    check(static_cast<probe::Op>(op), 40000, [&](int64_t* a, int64_t* b) { *a = g.one_of(), *b = g.one_of(); });
  }
}

TEST(FixedLanes, RoundingTiesOfProductAndQuotient) {
  if (!have_lanes()) GTEST_SKIP() << "no AVX-512 fixed-point lanes on this processor";
  Gen g;
  check(probe::kMul, 40000, [&](int64_t* a, int64_t* b) { g.mul_tie(a, b); });
  check(probe::kDiv, 40000, [&](int64_t* a, int64_t* b) { g.div_tie(a, b); });
}

// The contact law's own sizes: values below 2^40 raw (256), quotients and roots from
// them, where the estimates decide (their boundaries: a quotient near 2^50 raw, a
// divisor near 2^61).
TEST(FixedLanes, QuotientsAndRootsOfTheLawsSizes) {
  if (!have_lanes()) GTEST_SKIP() << "no AVX-512 fixed-point lanes on this processor";
  Gen g;
  auto small = [&]() { return g.any_length() >> (g.rng() % 24); };
  check(probe::kDiv, 40000, [&](int64_t* a, int64_t* b) { *a = small(), *b = small(); });
  check(probe::kSqrt, 40000, [&](int64_t* a, int64_t* b) { *a = g.any_length(), *b = 0; });
  // Perfect squares (raw k^2: the root k 2^16) and their neighbours.
  check(probe::kSqrt, 20000, [&](int64_t* a, int64_t* b) {
    const int64_t k = static_cast<int64_t>(g.rng() >> (33 + g.rng() % 30));
    *a = k * k + static_cast<int64_t>(g.rng() % 3) - 1, *b = 0;
  });
  // Quotients about 2^50 raw (a 2^32 / b with a / b near 2^18), divisors about 2^61.
  check(probe::kDiv, 40000, [&](int64_t* a, int64_t* b) {
    *b = static_cast<int64_t>(g.rng() >> (20 + g.rng() % 40)) | 1;
    *a = (*b << 4) * (int64_t(1) << 14) + static_cast<int64_t>(g.rng() % 5) - 2;
    if (*a < 0) *a = INT64_MAX;
  });
  check(probe::kDiv, 20000, [&](int64_t* a, int64_t* b) {
    *b = (int64_t(1) << 61) + static_cast<int64_t>(g.rng() % 5) - 2;
    *a = g.any_length();
  });
}

TEST(FixedLanes, MinimumImageWrap) {
  if (!have_lanes()) GTEST_SKIP() << "no AVX-512 fixed-point lanes on this processor";
  Gen g;
  const int64_t period = 30 * kOne, half = 15 * kOne;
  auto pick = [&](int64_t* a, int64_t* b) {
    const uint64_t k = g.rng() % 4;
    *a = k == 0 ? g.special() : k == 1 ? half + static_cast<int64_t>(g.rng() % 5) - 2
                                       : static_cast<int64_t>(g.rng() % uint64_t(4 * period)) - 2 * period;
    if (g.rng() & 1) *a = static_cast<int64_t>(0 - static_cast<uint64_t>(*a));  // modulo 2^64: poison stays
    *b = 0;
  };
  check(probe::kWrap, 20000, pick, period, half);
}

// The division's and the square root's estimates only propose: with every estimate
// moved by an amount the remainder's low word cannot see (q + 2^40 for a divisor that
// 2^24 divides, r + 2^32 for a root that 2^31 divides; DEM_FX8_SKEW), the lanes still
// give Fixed's results, because the exact high words reject the estimate and the lane
// takes Fixed's own operation.
TEST(FixedLanes, IntegerCertificatesAloneDecide) {
  if (!have_lanes() || !fixed_lanes_probe_skew::available()) GTEST_SKIP() << "no AVX-512 fixed-point lanes";
  Gen g;
  check(probe::kDiv, 20000, [&](int64_t* a, int64_t* b) {
    *b = static_cast<int64_t>((g.rng() >> (40 + g.rng() % 20)) | 1) << 24;
    *a = g.any_length() >> (g.rng() % 30);
  }, 0, 0, fixed_lanes_probe_skew::apply);
  check(probe::kSqrt, 20000, [&](int64_t* a, int64_t* b) {
    const int64_t k = static_cast<int64_t>(g.rng() >> (48 + g.rng() % 12)) | 1;
    *a = (k * k) << 30;  // sqrt(raw 2^32) = k 2^31
    *b = 0;
  }, 0, 0, fixed_lanes_probe_skew::apply);
  // And everything else still agrees under the skew (the fallback on every lane).
  for (int op : {probe::kDiv, probe::kSqrt}) {
    check(static_cast<probe::Op>(op), 10000, [&](int64_t* a, int64_t* b) { *a = g.one_of(), *b = g.one_of(); }, 0, 0,
          fixed_lanes_probe_skew::apply);
  }
}

}  // namespace
