// progress.cpp - a carriage-return progress line on stderr, only when it is a terminal.
#include "progress.h"

#include <cstdio>

#include <unistd.h>

namespace demsim {

Progress::Progress() : on_(isatty(2) == 1), last_(std::chrono::steady_clock::now()) {}

void Progress::tick(uint64_t step, double t, dem_phase phase, double shear_elapsed,
                    double shear_time) {
  if (!on_ || (++calls_ & 255u) != 0) return;
  auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  if (phase == DEM_PHASE_SHEAR) {
    std::fprintf(stderr, "\rdemsim: step %llu  t %.3f  shear %.3f / %g s\x1b[K",
                 static_cast<unsigned long long>(step), t, shear_elapsed, shear_time);
  } else {
    std::fprintf(stderr, "\rdemsim: step %llu  t %.3f  %s\x1b[K",
                 static_cast<unsigned long long>(step), t, dem_phase_str(phase));
  }
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::clear() {
  if (!drawn_) return;
  std::fputs("\r\x1b[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace demsim
