// errors.h - the two kinds of failure of demsim and their exit codes.
#ifndef DEMSIM_ERRORS_H
#define DEMSIM_ERRORS_H

#include <stdexcept>
#include <string>

namespace demsim {

// A problem with the command line or an input file: exit code 2, nothing written.
struct UsageError : std::runtime_error {
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

// A kernel call failed or the run could not finish: exit code 1.
struct RunError : std::runtime_error {
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

constexpr int kExitRunError = 1;
constexpr int kExitUsage = 2;

}  // namespace demsim

#endif
