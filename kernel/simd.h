// simd.h - the SSE2, AVX2 and AVX-512 vocabulary of the double passes: GCC vector
// extensions and __builtin_ia32_* builtins, no intrinsics header, so the kernel stays
// freestanding. Private to step.cpp's passes.
//
// Where the target has SSE2, the double passes compute in SSE2 lanes: the disc-disc
// pass two pairs at a time (pair_pass.h), integrate and finish_pass the x and y of a
// disc together (integrate.h); where the processor also has AVX2 the disc-disc pass
// takes four pairs at a time and the kick, drift and finishing four discs
// (pair_pass_avx2.cpp, disc_lanes_avx2.cpp), with AVX-512 eight (the *_avx512.cpp;
// cpu.h). Each lane does the IEEE operations of the scalar code on the same operands,
// so the results are the same bits (checked against -DDEM_PAIR_SIMD=0, the scalar code,
// which other targets use (and fixed point below AVX-512), against -DDEM_PAIR_AVX2=0, and
// level by level: VectorLevels.*).
#ifndef DEM_SIMD_H
#define DEM_SIMD_H

#include "cpu.h"
#include "world.h"

#ifndef DEM_PAIR_SIMD
#if defined(__SSE2__) && defined(__GNUC__)
#define DEM_PAIR_SIMD 1
#else
#define DEM_PAIR_SIMD 0
#endif
#endif

namespace dem {

namespace {

#if DEM_PAIR_SIMD
typedef double v2d __attribute__((vector_size(16)));
typedef long long v2l __attribute__((vector_size(16)));
// Two adjacent doubles (8-byte aligned), as memcpy does it: no alignment or aliasing
// assumption.
inline v2d load2(const double* p) {
  v2d v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store2(double* p, v2d v) { __builtin_memcpy(p, &v, sizeof v); }
// {a[0], b[0]} and {a[1], b[1]} (unpcklpd, unpckhpd).
inline v2d lo_lanes(v2d a, v2d b) { return __builtin_shufflevector(a, b, 0, 2); }
inline v2d hi_lanes(v2d a, v2d b) { return __builtin_shufflevector(a, b, 1, 3); }
#if DEM_PAIR_AVX2
// Four pairs per vector (PairPass::four), in functions compiled for AVX2 and called only
// when the processor has it (World::avx2, cpu.h). No FMA: a * b + c stays two roundings.
#define DEM_AVX2 __attribute__((target("avx2")))
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4l __attribute__((vector_size(32)));
#endif
#if DEM_PAIR_AVX512
// Eight pairs per vector (pair_pass_avx512.cpp), on processors with AVX-512 F, DQ, VL
// and BW (World::simd kSimdAvx512, cpu.h).
typedef double v8d __attribute__((vector_size(64)));
typedef long long v8l __attribute__((vector_size(64)));
#endif
// load2/store2 take (x, y) and (vx, vy) of a Body and (x, y) of a Vec3 as pairs.
static_assert(offsetof(Body<double>, y) == offsetof(Body<double>, x) + sizeof(double) &&
                  offsetof(Body<double>, vy) == offsetof(Body<double>, vx) + sizeof(double) &&
                  offsetof(Vec3<double>, y) == offsetof(Vec3<double>, x) + sizeof(double),
              "x, y and vx, vy adjacent");
#endif

}  // namespace

}  // namespace dem
#endif
