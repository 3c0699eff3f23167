// pair_pass_avx512.h - the body of the double AVX-512 disc-disc pass and its
// instantiation list, shared by its two units: pair_pass_avx512.cpp (the coulomb law) and
// pair_pass_avx512_laws.cpp (every other friction law). Two units, so that make -j2
// compiles them at once: as one they were the longest compile of every build (36 s at
// -O2, 347 s under the sanitizers). Included after avx512_begin.h and pair_pass.h.
#ifndef DEM_PAIR_PASS_AVX512_H
#define DEM_PAIR_PASS_AVX512_H

namespace dem {

template <bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass_avx512(World<double>& w, PassCounts<double>* pc, uint32_t k0, uint32_t k1, PairOuts<double>* out) {
  // Three blocks at a time for the coulomb law alone (the default, and the one the
  // benchmarks run): for every law, they took this unit's compile time from 20 to 33 s
  // (-O2), and more under the sanitizers. The other laws take two in any list.
  if constexpr (kFriction == kCoulomb) {
    if (k1 - k0 >= kLongList) {
      pair_loop<v8d, double, kPeriodic, kLaw, kLever, kFriction, false, kDefer, 3>(w, pc, k0, k1, out);
      return;
    }
  }
  pair_loop<v8d, double, kPeriodic, kLaw, kLever, kFriction, false, kDefer, 2>(w, pc, k0, k1, out);
}

#define DEM_AVX512_INSTANCE(P, L, V, F)                                                                              \
  template void pair_pass_avx512<P, L, V, F, false>(World<double>&, PassCounts<double>*, uint32_t, uint32_t,        \
                                                  PairOuts<double>*);                                                \
  template void pair_pass_avx512<P, L, V, F, true>(World<double>&, PassCounts<double>*, uint32_t, uint32_t,         \
                                                 PairOuts<double>*);
#define DEM_AVX512_INSTANCES(F)          \
  DEM_AVX512_INSTANCE(false, 0, 0, F)    \
  DEM_AVX512_INSTANCE(false, 0, 1, F)    \
  DEM_AVX512_INSTANCE(false, 1, 0, F)    \
  DEM_AVX512_INSTANCE(false, 1, 1, F)    \
  DEM_AVX512_INSTANCE(true, 0, 0, F)     \
  DEM_AVX512_INSTANCE(true, 0, 1, F)     \
  DEM_AVX512_INSTANCE(true, 1, 0, F)     \
  DEM_AVX512_INSTANCE(true, 1, 1, F)

}  // namespace dem
#endif
