// disc_lanes_avx2.cpp - disc_lanes.h's kick and drift and finishing pass with four discs
// per AVX2 vector, compiled for AVX2 as pair_pass_avx2.cpp is (a target pragma; every
// function defined after it has internal linkage but the entry points, which step.cpp
// calls only on kSimdAvx2 worlds; no FMA: -ffp-contract=off).
#include "neighbor.h"
#include "num.h"
#include "simd.h"
#include "world.h"

#if DEM_PAIR_AVX2

#include "avx2_begin.h"
#include "lanes.h"
#include "disc_lanes.h"

namespace dem {

uint32_t integrate_avx2(World<double>& w, uint32_t i0, uint32_t i1, double* terms, double* lin, double* rot) {
  return integrate_blocks<v4d>(w, i0, i1, terms, lin, rot);
}

uint32_t finish_avx2(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok) {
  return finish_blocks<v4d>(w, i0, i1, pred, ok);
}

uint32_t joined_avx2(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok, double* lin, double* rot) {
  return joined_blocks<v4d>(w, i0, i1, pred, ok, lin, rot);
}

}  // namespace dem

#include "avx2_end.h"

#endif
