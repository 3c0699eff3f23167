// cpu.h - what the processor offers beyond the build's baseline, asked once per world
// (dem_world_init, dem_snapshot_load; kept in World::avx2, a cache): no library call and
// no global, so it holds in the freestanding kernel and for several worlds.
#ifndef DEM_CPU_H
#define DEM_CPU_H

#include <stdint.h>

// The disc-disc pass computes four pairs per AVX2 vector where the processor and the
// operating system support it (pair_pass.h). Off with -DDEM_PAIR_AVX2=0, or without SSE2
// lanes (DEM_PAIR_SIMD=0), or off x86-64.
#ifndef DEM_PAIR_AVX2
#if defined(__x86_64__) && defined(__GNUC__) && (!defined(DEM_PAIR_SIMD) || DEM_PAIR_SIMD)
#define DEM_PAIR_AVX2 1
#else
#define DEM_PAIR_AVX2 0
#endif
#endif

// Eight pairs per AVX-512 vector where the processor and the operating system support it
// (pair_pass_avx512.cpp). Off with -DDEM_PAIR_AVX512=0; needs the AVX2 level.
#ifndef DEM_PAIR_AVX512
#define DEM_PAIR_AVX512 DEM_PAIR_AVX2
#endif
#if DEM_PAIR_AVX512 && !DEM_PAIR_AVX2
#error "DEM_PAIR_AVX512 needs DEM_PAIR_AVX2"
#endif

namespace dem {

// AVX2 instructions (CPUID.7.0:EBX bit 5), and the OS saving the YMM registers on a
// context switch (CPUID.1:ECX OSXSAVE and AVX, XCR0 bits 1 and 2).
inline bool cpu_has_avx2() {
#if DEM_PAIR_AVX2
  uint32_t a, b, c, d;
  __asm__ volatile("cpuid" : "=a"(a), "=b"(b), "=c"(c), "=d"(d) : "a"(0u), "c"(0u));
  if (a < 7) return false;
  __asm__ volatile("cpuid" : "=a"(a), "=b"(b), "=c"(c), "=d"(d) : "a"(1u), "c"(0u));
  const bool osxsave = (c >> 27) & 1u, avx = (c >> 28) & 1u;
  if (!osxsave || !avx) return false;
  uint32_t xlo, xhi;
  __asm__ volatile("xgetbv" : "=a"(xlo), "=d"(xhi) : "c"(0u));
  (void)xhi;
  if ((xlo & 6u) != 6u) return false;
  __asm__ volatile("cpuid" : "=a"(a), "=b"(b), "=c"(c), "=d"(d) : "a"(7u), "c"(0u));
  return (b >> 5) & 1u;
#else
  return false;
#endif
}

// AVX-512 F, DQ, BW and VL (CPUID.7.0:EBX bits 16, 17, 30, 31) on top of AVX2, and the OS
// saving the opmask and ZMM registers (XCR0 bits 5, 6 and 7).
inline bool cpu_has_avx512() {
#if DEM_PAIR_AVX512
  if (!cpu_has_avx2()) return false;
  uint32_t a, b, c, d;
  uint32_t xlo, xhi;
  __asm__ volatile("xgetbv" : "=a"(xlo), "=d"(xhi) : "c"(0u));
  (void)xhi;
  if ((xlo & 0xe6u) != 0xe6u) return false;
  __asm__ volatile("cpuid" : "=a"(a), "=b"(b), "=c"(c), "=d"(d) : "a"(7u), "c"(0u));
  const uint32_t need = (1u << 16) | (1u << 17) | (1u << 30) | (1u << 31);
  return (b & need) == need;
#else
  return false;
#endif
}

}  // namespace dem
#endif
