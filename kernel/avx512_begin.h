// avx512_begin.h - included (after a unit's baseline headers) by the translation units
// compiled for AVX-512: every function defined from here to avx512_end.h gets the
// AVX-512 target (F, DQ, BW, VL, and AVX2 under it), and the AVX-512 lane types
// (DEM_LANES_AVX512: lanes.h's v8d, fixed_lanes.h's fx8) are defined. No include guard:
// it opens a region, which avx512_end.h closes.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,avx512f,avx512dq,avx512bw,avx512vl"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512dq,avx512bw,avx512vl")
#endif
#ifndef DEM_LANES_AVX512
#define DEM_LANES_AVX512 1
#endif
