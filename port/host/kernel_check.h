// kernel_check.h - turning a failed kernel call into a RunError.
#ifndef DEMSIM_KERNEL_CHECK_H
#define DEMSIM_KERNEL_CHECK_H

#include <string>

#include "dem.h"
#include "errors.h"

namespace demsim {

// Throws RunError "call at step N: <dem_status_str>" unless s is DEM_OK.
inline void check(dem_status s, const char* call, uint64_t step) {
  if (s == DEM_OK) return;
  throw RunError(std::string(call) + " failed at step " + std::to_string(step) + ": " +
                 dem_status_str(s));
}

}  // namespace demsim

#endif
