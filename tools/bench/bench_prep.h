// bench_prep.h - preparation of the sheared dense packings the step benchmarks time.
//
// Everything here runs outside the timed loops. A prepared world is plain data (see
// kernel/world.h: nothing points into itself), so it is kept in a heap buffer and
// copied with memcpy into a working buffer before each timed run; every run of a
// benchmark therefore starts from the same state.
#ifndef DEM_BENCH_PREP_H
#define DEM_BENCH_PREP_H

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "dem.h"

namespace dem_bench {

// How a packing is made.
enum class Route {
  kPaper,     // the paper's case: default params, RSA in 20 x 20 (seed 1), protocol
              // to 14 x 14 (default speeds), shear at U = 5
  kProtocol,  // the same route in a box scaled to the target count (see README.md)
  kTiled,     // fallback for 1e5: the kProtocol route in a strip 1/tiles of the final
              // width (same height, same compaction), then `tiles` copies of it side
              // by side in one periodic world, rest, shear
  kLattice,   // a near-hexagonal lattice of unit discs in a periodic square (every disc
              // touching its six neighbours, tools/lammps_compare/speed.py's packing),
              // target_discs = cols^2, sheared at once: the route for 1e6 discs
};

struct CaseDef {
  std::string name;         // benchmark name suffix, e.g. "periodic_1e4"
  Route route;
  uint32_t target_discs;    // ignored for kPaper
  int periodic_x;
  double compact_speed;     // kProtocol and kTiled
  double rest_max_time;
  uint32_t warmup_steps;    // shear steps after the shear phase began
  uint32_t tiles;           // kTiled only
  double skin = -1;         // near-pair skin; < 0: the kernel's default (0.2)
  dem_number number = DEM_NUMBER_DOUBLE;  // the world's number type
  uint32_t max_discs = 0;   // the world's disc capacity (0: DEM_MAX_DISCS); pairs and
                            // cells from dem_default_capacities
};

// Timings and counts of one preparation, for the report.
struct PrepInfo {
  uint32_t n_discs = 0;
  double box_width = 0, box_height = 0;  // final box
  double nominal_fraction = 0;           // n pi r^2 / final box area
  double seconds_total = 0;
  double seconds_rsa = 0;
  double seconds_tile = 0;               // kTiled only: copying the strip
  double seconds_compact = 0, seconds_rest = 0, seconds_warmup = 0;
  uint64_t steps_compact = 0, steps_rest = 0, steps_warmup = 0;
  uint64_t rebuilds = 0;                 // during preparation
  uint32_t strip_discs = 0;              // kTiled only: discs of one strip
  dem_stats strip_stats{};               // kTiled only: the strip when copied
  dem_stats final_stats{};
};

class Prepared {
 public:
  // Runs the preparation; on failure error() is non-empty.
  explicit Prepared(const CaseDef& def);
  const std::string& error() const { return error_; }
  const PrepInfo& info() const { return info_; }
  const CaseDef& def() const { return def_; }
  // Copy the prepared world into mem (at least bytes(), 64-aligned) and return the world
  // pointer inside mem.
  dem_world* copy_to(void* mem) const;
  size_t bytes() const { return bytes_; }

 private:
  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  CaseDef def_;
  dem_capacities caps_;
  size_t bytes_ = 0;
  std::unique_ptr<unsigned char, Free> mem_;
  dem_world* world_ = nullptr;
  std::string error_;
  PrepInfo info_;
};

// 64-aligned memory of at least `bytes` (freed with std::free).
void* aligned_block(size_t bytes);

// One-line human summary of a preparation (for stderr).
std::string describe(const CaseDef& def, const PrepInfo& info);

}  // namespace dem_bench
#endif
