// numfmt.cpp - strict number parsing and shortest round-trip number printing.
#include "numfmt.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace demsim {

void append_double(std::string& out, double v) {
  char buf[64];
  std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_u64(std::string& out, uint64_t v) {
  char buf[32];
  std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string format_double(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

std::string_view trim(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

const char* parse_real(std::string_view s, double& out) {
  if (s.empty()) return "empty value";
  if (s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-' || s.front() == '+') return "not a number";
  }
  double v = 0.0;
  std::from_chars_result r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc::result_out_of_range) return "out of the range of a double";
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return "not a number";
  if (!std::isfinite(v)) return "not a finite number";
  out = v;
  return nullptr;
}

const char* parse_whole(std::string_view s, uint64_t max, uint64_t& out) {
  if (s.empty()) return "empty value";
  std::string_view digits = s.front() == '+' ? s.substr(1) : s;
  uint64_t u = 0;
  std::from_chars_result r = std::from_chars(digits.data(), digits.data() + digits.size(), u);
  if (!digits.empty() && digits.front() != '-' && r.ec == std::errc() &&
      r.ptr == digits.data() + digits.size()) {
    if (u > max) return "too large";
    out = u;
    return nullptr;
  }
  if (r.ec == std::errc::result_out_of_range && r.ptr == digits.data() + digits.size()) {
    return "too large";
  }
  double v = 0.0;  // "1e6", "-1", "1.5", "abc"
  if (const char* why = parse_real(s, v)) return why;
  if (v < 0.0) return "must be >= 0";
  if (v != std::floor(v)) return "must be a whole number";
  if (v >= 18446744073709551616.0 || static_cast<uint64_t>(v) > max) return "too large";
  out = static_cast<uint64_t>(v);
  return nullptr;
}

}  // namespace demsim
