// init_file.cpp - reading the initial discs (init=FILE) from a CSV file.
#include "init_file.h"

#include <cerrno>
#include <cstring>
#include <string_view>

#include "errors.h"
#include "files.h"
#include "numfmt.h"

namespace demsim {
namespace {

enum Column { kX, kY, kR, kM, kI, kTheta, kVx, kVy, kOmega, kColumnCount };
const char* const kColumnNames[kColumnCount] = {"x", "y", "r", "m", "I", "theta", "vx", "vy", "omega"};
const bool kRequired[kColumnCount] = {true, true, true, false, false, false, false, false, false};

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  for (;;) {
    size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

[[noreturn]] void fail(const std::string& path, size_t line, const std::string& why) {
  throw UsageError(path + ":" + std::to_string(line) + ": " + why);
}

}  // namespace

std::vector<InitDisc> read_init_csv(const std::string& path, double default_m,
                                    double default_inertia) {
  std::string text;
  const std::string why = read_input(path, text, InputKind::Text);
  if (!why.empty()) throw UsageError("init=" + path + ": cannot read: " + why);
  return parse_init_csv(text, path, default_m, default_inertia);
}

std::vector<InitDisc> parse_init_csv(const std::string& text, const std::string& path, double default_m,
                                     double default_inertia) {
  std::vector<int> columns;  // file field -> Column
  bool have_header = false;
  std::vector<InitDisc> discs;
  size_t line_no = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t nl = text.find('\n', pos);
    std::string_view line(text.data() + pos, (nl == std::string::npos ? text.size() : nl) - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    ++line_no;
    if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // BOM
    if (trim(line).empty()) continue;
    std::vector<std::string_view> fields = split_fields(line);

    if (!have_header) {
      bool seen[kColumnCount] = {};
      for (std::string_view name : fields) {
        int c = 0;
        while (c < kColumnCount && name != kColumnNames[c]) ++c;
        if (c == kColumnCount) {
          fail(path, line_no,
               "unknown column " + quoted(name) + " (known: x,y,r,m,I,theta,vx,vy,omega)");
        }
        if (seen[c]) fail(path, line_no, "column " + quoted(name) + " given twice");
        seen[c] = true;
        columns.push_back(c);
      }
      for (int c = 0; c < kColumnCount; ++c) {
        if (kRequired[c] && !seen[c]) {
          fail(path, line_no, std::string("missing required column '") + kColumnNames[c] +
                                  "' (required: x,y,r)");
        }
      }
      have_header = true;
      continue;
    }

    if (fields.size() != columns.size()) {
      fail(path, line_no, std::to_string(fields.size()) + " fields, the header has " +
                              std::to_string(columns.size()));
    }
    InitDisc d{dem_default_disc_def(), line_no};
    d.def.m = default_m;
    d.def.inertia = default_inertia;
    for (size_t f = 0; f < fields.size(); ++f) {
      double v = 0.0;
      if (const char* why = parse_real(fields[f], v)) {
        fail(path, line_no, std::string("column ") + kColumnNames[columns[f]] + ": " + quoted(fields[f]) + ": " + why);
      }
      switch (columns[f]) {
        case kX: d.def.x = v; break;
        case kY: d.def.y = v; break;
        case kR: d.def.r = v; break;
        case kM: d.def.m = v; break;
        case kI: d.def.inertia = v; break;
        case kTheta: d.def.theta = v; break;
        case kVx: d.def.vx = v; break;
        case kVy: d.def.vy = v; break;
        case kOmega: d.def.omega = v; break;
      }
    }
    if (!(d.def.r > 0)) fail(path, line_no, "column r: must be > 0");
    if (!(d.def.m > 0)) fail(path, line_no, "column m: must be > 0");
    if (!(d.def.inertia >= 0)) fail(path, line_no, "column I: must be >= 0");
    discs.push_back(d);
  }
  if (!have_header) fail(path, line_no == 0 ? 1 : line_no, "empty file: expected a header row");
  if (discs.empty()) fail(path, line_no, "no disc rows after the header");
  return discs;
}

}  // namespace demsim
