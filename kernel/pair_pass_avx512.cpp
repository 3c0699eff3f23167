// pair_pass_avx512.cpp - pair_pass.h's gather -> law -> scatter with eight pairs per
// AVX-512 vector (the list's last pairs two and one at a time). As
// pair_pass_avx2.cpp: the contact law is instantiated here for the lane types v8d, v2d
// and double under an AVX-512 target pragma, every function defined after it has internal
// linkage but the entry points, which pair_pass (step.cpp) calls only on kSimdAvx512
// worlds. AVX-512 has FMA, and the build's -ffp-contract=off keeps a * b + c two
// roundings, as on every level (checked: the golden hashes on this level).
#include "pair_pass_wide.h"

#include "neighbor.h"
#include "num.h"
#include "pass_counts.h"
#include "simd.h"
#include "world.h"

#if DEM_PAIR_AVX512

#include "avx512_begin.h"
#include "contact_law.h"
#include "lanes.h"
#include "pair_pass.h"

namespace dem {

template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx512(World<double>& w, PassCounts<double>* pc, uint32_t k0, uint32_t k1, PairOuts<double>* out) {
  // Three blocks at a time for the coulomb law alone (the default, and the one the
  // benchmarks run): for every law, they took this unit's compile time from 20 to 33 s
  // (-O2), and more under the sanitizers. The other laws take two in any list.
  if constexpr (kFriction == kCoulomb) {
    if (k1 - k0 >= kLongList) {
      pair_loop<v8d, double, kPeriodic, kLaw, kLever, kFriction, false, kDefer, 3>(w, pc, k0, k1, out);
      return;
    }
  }
  pair_loop<v8d, double, kPeriodic, kLaw, kLever, kFriction, false, kDefer, 2>(w, pc, k0, k1, out);
}

#define DEM_AVX512_INSTANCE(P, L, V, F)                                                                              \
  template void pair_pass_avx512<P, L, V, F, false>(World<double>&, PassCounts<double>*, uint32_t, uint32_t,        \
                                                  PairOuts<double>*);                                                \
  template void pair_pass_avx512<P, L, V, F, true>(World<double>&, PassCounts<double>*, uint32_t, uint32_t,         \
                                                 PairOuts<double>*);
#define DEM_AVX512_INSTANCES(F)          \
  DEM_AVX512_INSTANCE(false, 0, 0, F)    \
  DEM_AVX512_INSTANCE(false, 0, 1, F)    \
  DEM_AVX512_INSTANCE(false, 1, 0, F)    \
  DEM_AVX512_INSTANCE(false, 1, 1, F)    \
  DEM_AVX512_INSTANCE(true, 0, 0, F)     \
  DEM_AVX512_INSTANCE(true, 0, 1, F)     \
  DEM_AVX512_INSTANCE(true, 1, 0, F)     \
  DEM_AVX512_INSTANCE(true, 1, 1, F)
DEM_AVX512_INSTANCES(kCoulomb)
DEM_AVX512_INSTANCES(kAnyLaw)

}  // namespace dem

#include "avx512_end.h"

#endif
