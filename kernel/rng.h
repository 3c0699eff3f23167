// rng.h - the kernel's own PRNG: xoshiro256** seeded by splitmix64.
//
// Integer-only, so a seed gives the same stream on every platform and compiler (no
// <random>, no libc rand). Its state is part of the world (hashed and snapshotted).
#ifndef DEM_RNG_H
#define DEM_RNG_H

#include <stdint.h>

namespace dem {

struct Rng {
  uint64_t s[4];
};

inline uint64_t splitmix64(uint64_t* x) {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline void rng_seed(Rng* r, uint64_t seed) {
  uint64_t x = seed;
  for (int k = 0; k < 4; ++k) r->s[k] = splitmix64(&x);
}

inline uint64_t rotl64(uint64_t v, int k) { return (v << k) | (v >> (64 - k)); }

inline uint64_t rng_next(Rng* r) {
  uint64_t* s = r->s;
  const uint64_t result = rotl64(s[1] * 5, 7) * 9;
  const uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl64(s[3], 45);
  return result;
}

}  // namespace dem
#endif
