// kernel_check.h - turning a failed kernel call into a RunError.
#ifndef DEMSIM_KERNEL_CHECK_H
#define DEMSIM_KERNEL_CHECK_H

#include <string>

#include "dem.h"
#include "errors.h"

namespace demsim {

// What a halted world says about where it stopped (DEM_ERR_TIMESTEP: the contact, its
// overlap, the largest stable dt), or "".
std::string halt_detail(const dem_world* w);

// Throws RunError "call at step N: <dem_status_str>" unless s is DEM_OK; with the
// world, the halt's details for a world that halted.
inline void check(dem_status s, const char* call, uint64_t step, const dem_world* w = nullptr) {
  if (s == DEM_OK) return;
  std::string msg = std::string(call) + " failed at step " + std::to_string(step) + ": " + dem_status_str(s);
  if (w) msg += halt_detail(w);
  throw RunError(msg);
}

}  // namespace demsim

#endif
