// pair_pass_wide.h - the entry points of the disc-disc pass on the wide vector levels:
// four pairs per AVX2 vector (pair_pass_avx2.cpp) and eight per AVX-512 vector
// (pair_pass_avx512.cpp), each the one translation unit compiled for its target. Called
// only for a world whose level is kSimdAvx2 or kSimdAvx512, which dem_world_init /
// dem_snapshot_load grant only when the processor and the operating system support it
// (cpu.h).
#ifndef DEM_PAIR_PASS_WIDE_H
#define DEM_PAIR_PASS_WIDE_H

#include "cpu.h"
#include "pass_counts.h"
#include "world.h"

namespace dem {

// Pairs [k0, k1) of the list; kDefer: one chunk of the owner-computes pass (pass_counts.h).
#if DEM_PAIR_AVX2
template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx2(World<double>& w, PassCounts<double>* pc, uint32_t k0, uint32_t k1, PairOuts<double>* out);
#endif
#if DEM_PAIR_AVX512
template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx512(World<double>& w, PassCounts<double>* pc, uint32_t k0, uint32_t k1, PairOuts<double>* out);
// The same pass for a fixed-point world, eight Fixed per vector (fixed_lanes.h).
template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx512_fixed(World<Fixed>& w, PassCounts<Fixed>* pc, uint32_t k0, uint32_t k1, PairOuts<Fixed>* out);
#endif

}  // namespace dem
#endif
