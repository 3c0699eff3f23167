// pair_pass_avx512.h - the disc-disc pass eight pairs per AVX-512 vector
// (pair_pass_avx512.cpp, the one translation unit compiled for AVX-512). Called only for
// a world whose level is kSimdAvx512, which dem_world_init / dem_snapshot_load grant only
// when the processor and the operating system support AVX-512 F, DQ, BW and VL (cpu.h).
#ifndef DEM_PAIR_PASS_AVX512_H
#define DEM_PAIR_PASS_AVX512_H

#include "cpu.h"
#include "pass_counts.h"
#include "world.h"

namespace dem {

#if DEM_PAIR_AVX512
// Pairs [k0, k1) of the list; kDefer: one chunk of the owner-computes pass (pass_counts.h).
template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx512(World<double>& w, PassCounts<double>* pc, uint32_t k0, uint32_t k1, PairOuts<double>* out);
#endif

}  // namespace dem
#endif
