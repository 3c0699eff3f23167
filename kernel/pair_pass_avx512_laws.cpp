// pair_pass_avx512_laws.cpp - the double AVX-512 disc-disc pass (pair_pass_avx512.h)
// for every friction law but coulomb, which pair_pass_avx512.cpp instantiates: one unit
// each, compiled at once (make -j2).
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

// Every friction law but coulomb (pair_pass_avx512.cpp).
DEM_AVX512_INSTANCES(kAnyLaw)

}  // namespace dem

#include "avx512_end.h"

#endif
