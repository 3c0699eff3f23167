// num.h - the number type the kernel computes in, behind one set of traits.
//
// Every kernel routine is a template over R. Num<R> gives the few operations that are
// not plain arithmetic (sqrt, abs, conversions at the API boundary), so a fixed-point
// type can replace double without touching the physics. Conversions are explicit.
#ifndef DEM_NUM_H
#define DEM_NUM_H

#include <stdint.h>

namespace dem {

template <class R>
struct Num;

template <>
struct Num<double> {
  // IEEE-754 sqrt is correctly rounded, so it is bit-reproducible; built with
  // -fno-math-errno it compiles to one instruction (no libm call: see check-freestanding).
  static inline double sqrt(double v) { return __builtin_sqrt(v); }
  static inline double abs(double v) { return __builtin_fabs(v); }
  static inline double from_double(double v) { return v; }
  static inline double to_double(double v) { return v; }
  static inline double from_int(int64_t v) { return static_cast<double>(v); }
  // Constants are exact ratios of integers (so a fixed-point type rounds them exactly).
  static constexpr double from_ratio(int64_t n, int64_t d) {
    return static_cast<double>(n) / static_cast<double>(d);
  }
  // Truncation toward zero, for cell indices and counts; saturating at +-2^62 (and NaN to
  // 0), so that a box of any size gives a defined number of cells, which the callers then
  // bound (a cast of an out-of-range double is undefined behaviour).
  static inline int64_t to_int(double v) {
    constexpr double kLim = 4611686018427387904.0;  // 2^62
    if (!(v < kLim)) return v == v ? int64_t(1) << 62 : 0;
    if (!(v > -kLim)) return -(int64_t(1) << 62);
    return static_cast<int64_t>(v);
  }
  using Acc = double;  // accumulator of cumulative sums (the ledger)
  // Whether x * (1/c) may stand for x / c in measurements: for double it is within an
  // ulp or two; a fixed-point 1/c can be relatively far off (1e-4 in Q32.32: 6.3e-7).
  static constexpr bool kReciprocalOk = true;
  // Results depend on the floating-point environment (DEM_WARN_FP_ENV is raised for it).
  static constexpr bool kFloatingPoint = true;
  // A uniform number in [0, 1) from 64 random bits: the top 53 bits, exactly.
  static inline double unit(uint64_t bits) {
    return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);
  }
  // Largest magnitude a healthy state can hold; anything beyond means the run blew up.
  static inline double huge() { return 1e150; }
};

template <class R>
inline R num_min(R a, R b) { return b < a ? b : a; }
template <class R>
inline R num_max(R a, R b) { return a < b ? b : a; }

// Finite check without libm: NaN fails every comparison, infinities fail the bound.
inline bool is_finite(double v) { return v == v && v - v == 0.0; }

}  // namespace dem
#endif
