// avx512_end.h - closes the AVX-512 region avx512_begin.h opened.
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
