// pair_pass_avx2.h - the disc-disc pass four pairs per AVX2 vector (pair_pass_avx2.cpp,
// the one translation unit compiled for AVX2). Called only for a world whose level is
// kSimdAvx2, which dem_world_init / dem_snapshot_load grant only when the processor and
// the operating system support AVX2 (cpu.h).
#ifndef DEM_PAIR_PASS_AVX2_H
#define DEM_PAIR_PASS_AVX2_H

#include "cpu.h"
#include "pass_counts.h"
#include "world.h"

namespace dem {

#if DEM_PAIR_AVX2
// Pairs [k0, k1) of the list; kDefer: one chunk of the owner-computes pass (pass_counts.h).
template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx2(World<double>& w, PassCounts<double>* pc, uint32_t k0, uint32_t k1, PairOuts<double>* out);
#endif

}  // namespace dem
#endif
