// pair_pass_avx512_fixed.cpp - pair_pass.h's gather -> law -> scatter for a fixed-point
// world, eight pairs per AVX-512 vector of Fixed (fixed_lanes.h), the list's last pairs
// one at a time. Compiled for AVX-512 as pair_pass_avx512.cpp is (its own unit, so the
// two compile in parallel); step.cpp calls it only on kSimdAvx512 worlds, and only for
// the serial pass: the parallel step's chunks take the scalar code, whose bits are the
// same.
#include "pair_pass_wide.h"

#include "neighbor.h"
#include "num.h"
#include "pass_counts.h"
#include "simd.h"
#include "world.h"

#if DEM_PAIR_AVX512

#include "avx512_begin.h"
#include "contact_law.h"
#include "fixed_lanes.h"
#include "lanes.h"
#include "pair_pass.h"

namespace dem {

// One block of eight at a time: two (as double takes them) measured the same per step
// and took 14% longer to compile.
template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx512_fixed(World<Fixed>& w, PassCounts<Fixed>* pc, uint32_t k0, uint32_t k1, PairOuts<Fixed>* out) {
  static_assert(!kDefer, "the serial pass only");
  pair_loop<fx8, Fixed, kPeriodic, kLaw, kLever, kFriction, false, kDefer, 1>(w, pc, k0, k1, out);
}

#define DEM_AVX512_FIXED_INSTANCE(P, L, V, F)                                                                     \
  template void pair_pass_avx512_fixed<P, L, V, F, false>(World<Fixed>&, PassCounts<Fixed>*, uint32_t, uint32_t, \
                                                        PairOuts<Fixed>*);
#define DEM_AVX512_FIXED_INSTANCES(F)       \
  DEM_AVX512_FIXED_INSTANCE(false, 0, 0, F) \
  DEM_AVX512_FIXED_INSTANCE(false, 0, 1, F) \
  DEM_AVX512_FIXED_INSTANCE(false, 1, 0, F) \
  DEM_AVX512_FIXED_INSTANCE(false, 1, 1, F) \
  DEM_AVX512_FIXED_INSTANCE(true, 0, 0, F)  \
  DEM_AVX512_FIXED_INSTANCE(true, 0, 1, F)  \
  DEM_AVX512_FIXED_INSTANCE(true, 1, 0, F)  \
  DEM_AVX512_FIXED_INSTANCE(true, 1, 1, F)
DEM_AVX512_FIXED_INSTANCES(kCoulomb)
DEM_AVX512_FIXED_INSTANCES(kAnyLaw)

}  // namespace dem

#include "avx512_end.h"

#endif
