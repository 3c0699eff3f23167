// pair_pass_avx2.cpp - pair_pass.h's gather -> law -> scatter with four pairs per AVX2
// vector. The whole of the contact law is instantiated here for the lane type v4d, so
// this translation unit is compiled for AVX2 (a target pragma, not a Makefile flag:
// every target and compiler gets it right) and nothing else may run from it: every
// function it defines after the pragma has internal linkage but the entry points, which
// pair_pass (step.cpp) calls only on kSimdAvx2 worlds. No FMA: a * b + c stays two
// roundings, as in the other levels. The headers before the pragma are the baseline
// code the other translation units share.
#include "pair_pass_wide.h"

#include "neighbor.h"
#include "num.h"
#include "pass_counts.h"
#include "simd.h"
#include "world.h"

#if DEM_PAIR_AVX2

#include "avx2_begin.h"
#include "contact_law.h"
#include "lanes.h"
#include "pair_pass.h"

namespace dem {

template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx2(World<double>& w, PassCounts<double>* pc, uint32_t k0, uint32_t k1, PairOuts<double>* out) {
  if (w.n >= kPrefetchDiscs) pair_loop<v4d, double, kPeriodic, kLaw, kLever, kFriction, true, kDefer>(w, pc, k0, k1, out);
  else pair_loop<v4d, double, kPeriodic, kLaw, kLever, kFriction, false, kDefer>(w, pc, k0, k1, out);
}

#define DEM_AVX2_INSTANCE(P, L, V, F)                                                                              \
  template void pair_pass_avx2<P, L, V, F, false>(World<double>&, PassCounts<double>*, uint32_t, uint32_t,        \
                                                  PairOuts<double>*);                                                \
  template void pair_pass_avx2<P, L, V, F, true>(World<double>&, PassCounts<double>*, uint32_t, uint32_t,         \
                                                 PairOuts<double>*);
#define DEM_AVX2_INSTANCES(F)          \
  DEM_AVX2_INSTANCE(false, 0, 0, F)    \
  DEM_AVX2_INSTANCE(false, 0, 1, F)    \
  DEM_AVX2_INSTANCE(false, 1, 0, F)    \
  DEM_AVX2_INSTANCE(false, 1, 1, F)    \
  DEM_AVX2_INSTANCE(true, 0, 0, F)     \
  DEM_AVX2_INSTANCE(true, 0, 1, F)     \
  DEM_AVX2_INSTANCE(true, 1, 0, F)     \
  DEM_AVX2_INSTANCE(true, 1, 1, F)
DEM_AVX2_INSTANCES(kCoulomb)
DEM_AVX2_INSTANCES(kAnyLaw)

}  // namespace dem

#include "avx2_end.h"

#endif
