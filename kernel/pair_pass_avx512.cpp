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
#include "pair_pass_avx512.h"

namespace dem {

// The coulomb law (the default); the others: pair_pass_avx512_laws.cpp.
DEM_AVX512_INSTANCES(kCoulomb)

}  // namespace dem

#include "avx512_end.h"

#endif
