// fixed_paths.cpp - the x86-64 run-time paths of kernel/fixed.h against the portable
// ones, on random and edge operands (tools/bench/cg/README.md):
//   udiv128_64_x86 (divq)        vs udiv128_64_portable (long division)
//   operator* (rounding by carry) vs the former formula (floor, then + 1 by the remainder)
// Build: g++ -std=c++17 -O2 -fno-math-errno -Ikernel -Ikernel/include
//        tools/bench/cg/fixed_paths.cpp -o build/fixed_paths && build/fixed_paths [N]
#include <cstdio>
#include <cstdlib>

#include "fixed.h"

using namespace dem;
using namespace dem::fixed_detail;

static uint64_t g_s = 88172645463325252ull;
static uint64_t rnd() {
  g_s ^= g_s << 13;
  g_s ^= g_s >> 7;
  g_s ^= g_s << 17;
  return g_s;
}

static int64_t pick() {
  static const int64_t edge[] = {0, 1, -1, 2, -2, INT64_MIN, INT64_MAX, -INT64_MAX, INT64_MAX - 1,
                                 int64_t(1) << 32, -(int64_t(1) << 32), int64_t(1) << 31, -(int64_t(1) << 31),
                                 (int64_t(1) << 31) + 1, int64_t(1) << 62, -(int64_t(1) << 62), 3037000499ll,
                                 0x7fffffff, int64_t(0x80000000ll) * 3};
  const uint64_t r = rnd();
  const int ne = sizeof edge / sizeof edge[0];
  switch (r % 6) {
    case 0: return edge[(r >> 8) % ne];
    case 1: return static_cast<int64_t>(rnd());
    case 2: return static_cast<int64_t>(rnd()) >> (rnd() % 64);
    case 3: return (static_cast<int64_t>(rnd() % 65536) - 32768) * (int64_t(1) << (rnd() % 47));  // ties
    case 4: return static_cast<int64_t>((rnd() >> (rnd() % 64)) | 0x80000000ull) * ((rnd() & 1) ? 1 : -1);
    default: return edge[(r >> 8) % ne] + static_cast<int64_t>(rnd() % 5) - 2;
  }
}

// The former operator*: floor, then + 1 by the remainder and the parity.
static int64_t mul_ref(int64_t a, int64_t b) {
  if (a == kPoison || b == kPoison) return kPoison;
  const i128 p = static_cast<i128>(a) * b;
  i128 q = p >> kFrac;
  const uint64_t rem = static_cast<uint64_t>(p) & (kOne - 1);
  q += static_cast<i128>((rem + (static_cast<uint64_t>(q) & 1u) + (kOne / 2 - 1)) >> kFrac);
  if (q > kMaxRaw || q < -kMaxRaw) return kPoison;
  return static_cast<int64_t>(q);
}

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 20000000;
  long bad = 0;
  for (long k = 0; k < n; ++k) {
    const int64_t a = pick(), b = pick();
    if ((Fixed::from_raw(a) * Fixed::from_raw(b)).raw() != mul_ref(a, b) && bad++ < 10)
      std::printf("mul %lld %lld\n", (long long)a, (long long)b);
#if defined(__x86_64__)
    uint64_t v = rnd() >> (rnd() % 64);
    if (!v) v = 1;
    const uint64_t u1 = (rnd() & 1) ? v - 1 : rnd() % v, u0 = rnd();
    uint64_t r1 = 0, r2 = 0;
    const uint64_t q1 = udiv128_64_portable(u1, u0, v, &r1), q2 = udiv128_64_x86(u1, u0, v, &r2);
    if ((q1 != q2 || r1 != r2) && bad++ < 10)
      std::printf("udiv %llu %llu %llu\n", (unsigned long long)u1, (unsigned long long)u0, (unsigned long long)v);
#endif
  }
  std::printf("fixed_paths: %ld operand sets, %ld mismatches\n", n, bad);
  return bad != 0;
}
