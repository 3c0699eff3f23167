// progress.h - a carriage-return progress line on stderr, only when it is a terminal.
#ifndef DEMSIM_PROGRESS_H
#define DEMSIM_PROGRESS_H

#include <chrono>
#include <cstdint>

#include "dem.h"

namespace demsim {

class Progress {
 public:
  Progress();  // on only when isatty(2)
  ~Progress() { clear(); }
  // Cheap to call every step: redraws at most a few times a second.
  void tick(uint64_t step, double t, dem_phase phase, double shear_elapsed, double shear_time);
  void clear();  // erase the line (before other messages and at the end)

 private:
  bool on_;
  bool drawn_ = false;
  uint32_t calls_ = 0;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace demsim

#endif
