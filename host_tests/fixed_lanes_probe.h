// fixed_lanes_probe.h - eight-lane fixed-point operations (kernel/fixed_lanes.h) for the
// tests, from a translation unit compiled for AVX-512 (fixed_lanes_probe.cpp).
#ifndef FIXED_LANES_PROBE_H
#define FIXED_LANES_PROBE_H

#include <stdint.h>

namespace fixed_lanes_probe_ops {
enum Op { kAdd, kSub, kNeg, kMul, kDiv, kSqrt, kAbs, kMin, kLess, kLessEq, kGreater, kGreaterEq, kWrap };
}

// The lanes as the kernel compiles them.
namespace fixed_lanes_probe {
using namespace fixed_lanes_probe_ops;
// Whether the build has the AVX-512 lanes (the processor is the caller's question).
bool available();
// out[l] = op(a[l], b[l]) as raw values, eight lanes; a comparison gives -1 or 0 per lane;
// kWrap: wrap(a[l], period b[0], half b[1]).
void apply(int op, const int64_t* a, const int64_t* b, int64_t* out);
}  // namespace fixed_lanes_probe

// The same with the division's and square root's estimates skewed (DEM_FX8_SKEW,
// fixed_lanes_probe_skew.cpp): wrong by amounts only their certificates' high words see.
namespace fixed_lanes_probe_skew {
bool available();
void apply(int op, const int64_t* a, const int64_t* b, int64_t* out);
}  // namespace fixed_lanes_probe_skew
#endif
