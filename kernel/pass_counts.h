// pass_counts.h - what one force pass counts (contacts, sliding, friction work) on its
// way through the disc-disc and the wall contacts. Private to step.cpp.
#ifndef DEM_PASS_COUNTS_H
#define DEM_PASS_COUNTS_H

#include <stdint.h>

namespace dem {

namespace {

template <class R>
struct PassCounts {
  uint32_t contacts = 0, wall_contacts = 0, sliding = 0;
  bool deep = false;
  R plastic_dd = R(0), plastic_dw = R(0);  // friction dissipation of this step
};

}  // namespace

}  // namespace dem
#endif
