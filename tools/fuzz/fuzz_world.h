// fuzz_world.h - what every snapshot fuzz target does with bytes that claim to be a
// snapshot: load them, and if they load, use the world as a program would. A crash, a
// sanitizer report or a broken promise (abort) is a finding:
//   - a loaded snapshot re-saves to exactly its bytes;
//   - dem_step returns a dem_status, and the world stays readable (stats, hash, contacts,
//     stresses, another snapshot).
#ifndef DEM_FUZZ_WORLD_H
#define DEM_FUZZ_WORLD_H

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "dem.h"

namespace demfuzz {

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
  std::abort();
}

// Memory for the world, reused between inputs (64-aligned).
inline void* world_memory(size_t bytes) {
  static void* mem = nullptr;
  static size_t have = 0;
  if (bytes > have) {
    std::free(mem);
    have = (bytes + 63) / 64 * 64;
    mem = std::aligned_alloc(64, have);
  }
  return mem;
}

constexpr size_t kWorldLimit = size_t{64} << 20;  // worlds larger than this are skipped

inline void use_world(dem_world* w) {
  dem_stats s;
  if (dem_get_stats(w, &s) != DEM_OK) broken("dem_get_stats on a loaded world");
  uint64_t h = 0;
  if (dem_state_hash(w, &h) != DEM_OK) broken("dem_state_hash on a loaded world");
  const uint32_t n = dem_disc_count(w);
  static std::vector<dem_stress> stress;
  stress.resize(n > 0 ? n : 1);
  const dem_status ss = dem_get_stresses(w, stress.data(), n);
  if (ss >= DEM_STATUS_COUNT) broken("dem_get_stresses returned no dem_status");
  uint32_t done = 0;
  const dem_status st = dem_step(w, 2, &done);
  if (st < DEM_OK || st >= DEM_STATUS_COUNT) broken("dem_step returned no dem_status");
  dem_contact_cursor cur;
  std::memset(&cur, 0, sizeof cur);
  dem_contact c;
  for (uint32_t k = 0; k < 100000; ++k) {
    const dem_status cs = dem_contact_next(w, &cur, &c);
    if (cs == DEM_END) break;
    if (cs < DEM_OK || cs >= DEM_STATUS_COUNT) broken("dem_contact_next returned no dem_status");
    if (cs != DEM_OK) break;  // e.g. DEM_ERR_CAPACITY: the near pairs do not fit
  }
  size_t size = 0, written = 0;
  if (dem_snapshot_size(w, &size) != DEM_OK) broken("dem_snapshot_size");
  static std::vector<uint8_t> again;
  again.resize(size);
  if (dem_snapshot_save(w, again.data(), size, &written) != DEM_OK || written != size) broken("dem_snapshot_save");
}

// Loads bytes as a snapshot into a world of its own capacities (when it is small enough)
// and checks the promises above.
inline void load_and_use(const uint8_t* data, size_t size) {
  dem_capacities saved;
  if (dem_snapshot_capacities(data, size, &saved, nullptr) != DEM_OK) return;
  const size_t bytes = dem_world_bytes(&saved);
  if (bytes == 0 || bytes > kWorldLimit) return;
  void* mem = world_memory(bytes);
  dem_world* w = nullptr;
  if (dem_snapshot_load(mem, bytes, data, size, &w) != DEM_OK) return;
  size_t n = 0, written = 0;
  if (dem_snapshot_size(w, &n) != DEM_OK || n != size) broken("a loaded snapshot's size differs from its bytes");
  static std::vector<uint8_t> again;
  again.resize(n);
  if (dem_snapshot_save(w, again.data(), n, &written) != DEM_OK || written != n ||
      std::memcmp(again.data(), data, n) != 0)
    broken("a loaded snapshot re-saves differently");
  use_world(w);
}

}  // namespace demfuzz

#endif
