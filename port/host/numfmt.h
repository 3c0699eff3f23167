// numfmt.h - strict number parsing and shortest round-trip number printing.
#ifndef DEMSIM_NUMFMT_H
#define DEMSIM_NUMFMT_H

#include <cstdint>
#include <string>
#include <string_view>

namespace demsim {

// Appends the shortest text that reads back as exactly v (std::to_chars).
void append_double(std::string& out, double v);
void append_u64(std::string& out, uint64_t v);
std::string format_double(double v);

// Parses all of s (an optional leading '+' is accepted) as a finite double. Returns
// nullptr on success, else a short reason ("not a number", "not finite", ...).
const char* parse_real(std::string_view s, double& out);

// Parses all of s as a whole number in [0, max]; "1e6" is accepted when it is exactly
// a whole number. Returns nullptr on success, else a short reason.
const char* parse_whole(std::string_view s, uint64_t max, uint64_t& out);

// s without leading and trailing blanks (space, tab, CR).
std::string_view trim(std::string_view s);

}  // namespace demsim

#endif
