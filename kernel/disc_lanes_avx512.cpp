// disc_lanes_avx512.cpp - disc_lanes.h's kick and drift and finishing pass with eight discs
// per AVX-512 vector, compiled for AVX-512 as pair_pass_avx512.cpp is (a target pragma; every
// function defined after it has internal linkage but the entry points, which step.cpp
// calls only on kSimdAvx512 worlds; no FMA: -ffp-contract=off).
#include "neighbor.h"
#include "num.h"
#include "simd.h"
#include "world.h"

#if DEM_PAIR_AVX512

#include "avx512_begin.h"
#define DEM_LANES_AVX2 1
#include "lanes.h"
#include "fixed_lanes.h"
#include "disc_lanes.h"

namespace dem {

uint32_t integrate_avx512(World<double>& w, uint32_t i0, uint32_t i1, double* terms, double* lin, double* rot) {
  return integrate_blocks<v8d>(w, i0, i1, terms, lin, rot);
}

uint32_t finish_avx512(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok) {
  return finish_blocks<v8d>(w, i0, i1, pred, ok);
}

uint32_t joined_avx512(World<double>& w, uint32_t i0, uint32_t i1, double* pred, bool* ok, double* lin, double* rot) {
  return joined_blocks<v8d>(w, i0, i1, pred, ok, lin, rot);
}

uint32_t integrate_avx512(World<Fixed>& w, uint32_t i0, uint32_t i1, Fixed* terms, Fixed* lin, Fixed* rot) {
  return integrate_blocks<fx8>(w, i0, i1, terms, lin, rot);
}

uint32_t finish_avx512(World<Fixed>& w, uint32_t i0, uint32_t i1, Fixed* pred, bool* ok) {
  return finish_blocks<fx8>(w, i0, i1, pred, ok);
}

}  // namespace dem

#include "avx512_end.h"

#endif
