// errors.h - the two kinds of failure of demsim and their exit codes.
#ifndef DEMSIM_ERRORS_H
#define DEMSIM_ERRORS_H

#include <stdexcept>
#include <string>
#include <string_view>

namespace demsim {

// A problem with the command line or an input file: exit code 2, nothing written.
struct UsageError : std::runtime_error {
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

// A kernel call failed or the run could not finish: exit code 1.
struct RunError : std::runtime_error {
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

// User input quoted in a message, cut to a few dozen characters: 'abc', or
// 'abcdefgh...' (10485760 characters); control bytes shown as '?'.
inline std::string quoted(std::string_view text) {
  constexpr size_t kShown = 48;
  std::string s = "'";
  for (size_t k = 0; k < text.size() && k < kShown; ++k) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    s += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (text.size() > kShown) return s + "...' (" + std::to_string(text.size()) + " characters)";
  return s + "'";
}

constexpr int kExitRunError = 1;
constexpr int kExitUsage = 2;

}  // namespace demsim

#endif
