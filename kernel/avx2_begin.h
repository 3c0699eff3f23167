// avx2_begin.h - included (after a unit's baseline headers) by the translation units
// compiled for AVX2 (pair_pass_avx2.cpp, disc_lanes_avx2.cpp): every function defined
// from here to avx2_end.h gets the AVX2 target (no FMA: -ffp-contract=off), and lanes.h's
// AVX2 lane type v4d is defined (DEM_LANES_AVX2). No include guard: it opens a region,
// which avx2_end.h closes (as avx512_begin.h does for AVX-512).
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#ifndef DEM_LANES_AVX2
#define DEM_LANES_AVX2 1
#endif
