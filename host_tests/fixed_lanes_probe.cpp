// fixed_lanes_probe.cpp - kernel/fixed_lanes.h's operations, eight lanes at a time, for
// test_fixed_lanes.cpp. Compiled for AVX-512 like the kernel's pair_pass_avx512.cpp;
// called only on a processor that has it.
#include "fixed_lanes_probe.h"

#ifndef FIXED_LANES_PROBE_NS
#define FIXED_LANES_PROBE_NS fixed_lanes_probe
#endif

#include "cpu.h"
#include "fixed.h"  // before the target: Fixed's own functions stay baseline code, as in the kernel
#include "world.h"

#if DEM_PAIR_AVX512
#include "avx512_begin.h"
#include "fixed_lanes.h"

namespace FIXED_LANES_PROBE_NS {

using namespace fixed_lanes_probe_ops;

bool available() { return true; }

void apply(int op, const int64_t* a, const int64_t* b, int64_t* out) {
  using dem::Fixed;
  using L = dem::Lanes<dem::fx8>;
  const dem::fx8 x = L::load(reinterpret_cast<const Fixed*>(a)), y = L::load(reinterpret_cast<const Fixed*>(b));
  dem::fx8 r = L::zero();
  switch (op) {
    case kAdd: r = x + y; break;
    case kSub: r = x - y; break;
    case kNeg: r = -x; break;
    case kMul: r = x * y; break;
    case kDiv: r = x / y; break;
    case kSqrt: r = L::sqrt(x); break;
    case kAbs: r = L::abs(x); break;
    case kMin: r = L::min(x, y); break;
    case kLess: r.v = x < y; break;
    case kLessEq: r.v = x <= y; break;
    case kGreater: r.v = x > y; break;
    case kGreaterEq: r.v = x >= y; break;
    case kWrap: r = L::wrap(x, Fixed::from_raw(b[0]), Fixed::from_raw(b[1])); break;
  }
  __builtin_memcpy(out, &r.v, sizeof r.v);
}

}  // namespace FIXED_LANES_PROBE_NS

#include "avx512_end.h"

#else

namespace FIXED_LANES_PROBE_NS {
bool available() { return false; }
void apply(int, const int64_t*, const int64_t*, int64_t*) {}
}  // namespace FIXED_LANES_PROBE_NS

#endif
