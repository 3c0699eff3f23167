// analyze_input.cpp - reading the time series and the contacts file for `demsim analyze`.
#include "analyze_input.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>

#include <sys/stat.h>

#include "errors.h"
#include "numfmt.h"
#include "replay.h"

namespace demsim {
namespace analyze {
namespace {

// Lines of a file, read in large blocks: a contacts file of a long run has millions of
// rows, and getc per character would dominate the analysis.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "rb")) {
    if (!f_) throw UsageError(path + ": cannot read: " + std::strerror(errno));
    struct stat st;
    if (fstat(fileno(f_), &st) == 0 && S_ISDIR(st.st_mode)) {
      std::fclose(f_);
      throw UsageError(path + ": cannot read: is a directory");
    }
  }
  ~LineReader() { std::fclose(f_); }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // The next line without its '\n' (and '\r'); false at the end of the file.
  bool next(std::string_view& line) {
    for (;;) {
      const size_t nl = buf_.find('\n', pos_);
      if (nl != std::string::npos) {
        line = std::string_view(buf_).substr(pos_, nl - pos_);
        pos_ = nl + 1;
        break;
      }
      if (eof_) {
        if (pos_ >= buf_.size()) return false;
        line = std::string_view(buf_).substr(pos_);
        pos_ = buf_.size();
        break;
      }
      fill();
    }
    ++number_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
  }

  size_t number() const { return number_; }  // of the last line returned, from 1
  std::string where() const { return path_ + ":" + std::to_string(number_) + ": "; }

 private:
  void fill() {
    buf_.erase(0, pos_);
    pos_ = 0;
    char block[1 << 16];
    const size_t got = std::fread(block, 1, sizeof block, f_);
    if (std::memchr(block, 0, got)) throw UsageError(path_ + ": holds a NUL byte: not a text file");
    buf_.append(block, got);
    if (got < sizeof block) {
      if (std::ferror(f_)) throw UsageError(path_ + ": read error");
      eof_ = true;
    }
  }

  std::string path_;
  std::FILE* f_;
  std::string buf_;
  size_t pos_ = 0;
  bool eof_ = false;
  size_t number_ = 0;
};

void split_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  for (size_t start = 0;;) {
    const size_t at = line.find(',', start);
    out.push_back(line.substr(start, at == std::string_view::npos ? at : at - start));
    if (at == std::string_view::npos) return;
    start = at + 1;
  }
}

// The header of a CSV file and the positions of the columns asked for by name.
class Columns {
 public:
  Columns(LineReader& in, const std::string& path, const char* what) {
    std::string_view line;
    if (!in.next(line)) throw UsageError(path + ": empty file, not " + what);
    header_.assign(line);
    split_fields(header_, names_);
    path_ = path;
    what_ = what;
  }
  size_t count() const { return names_.size(); }
  // The column's position, or count() when there is none.
  size_t find(const std::string& name) const {
    for (size_t k = 0; k < names_.size(); ++k) {
      if (names_[k] == name) return k;
    }
    return names_.size();
  }
  size_t index(const char* name) const {
    for (size_t k = 0; k < names_.size(); ++k) {
      if (names_[k] == name) return k;
    }
    throw UsageError(path_ + ":1: no column '" + name + "' (not " + what_ + "?)");
  }

 private:
  std::string header_;
  std::vector<std::string_view> names_;  // views into header_
  std::string path_;
  std::string what_;
};

void check_field_count(const LineReader& in, const std::vector<std::string_view>& f, size_t n) {
  if (f.size() != n) {
    throw UsageError(in.where() + std::to_string(f.size()) + " fields, the header has " +
                     std::to_string(n));
  }
}

double real_field(const LineReader& in, std::string_view text, const char* column) {
  double v = 0.0;
  if (const char* why = parse_real(text, v)) {
    throw UsageError(in.where() + column + " " + quoted(text) + ": " + why);
  }
  return v;
}

uint32_t index_field(const LineReader& in, std::string_view text, const char* column) {
  uint64_t v = 0;
  if (const char* why = parse_whole(text, 0xffffffffu, v)) {
    throw UsageError(in.where() + column + " " + quoted(text) + ": " + why);
  }
  return static_cast<uint32_t>(v);
}

}  // namespace

SeriesInput read_series(const std::string& path, const RowSelection& sel) {
  LineReader in(path);
  const Columns cols(in, path, "a demsim time series");
  const size_t c_t = cols.index("t");
  const size_t c_rate = cols.index(sel.signal.c_str());
  const size_t c_phase = sel.shear_only ? cols.index("phase") : 0;
  const size_t none = cols.count();
  const size_t c_speed = cols.find("max_speed"), c_drop = cols.find(sel.drop_signal);
  const size_t c_dd = cols.find("d_friction_dd"), c_dw = cols.find("d_friction_dw");
  SeriesInput s;
  s.have_friction = c_dd != none && c_dw != none;
  std::vector<std::string_view> f;
  std::string_view line;
  bool have_prev = false, prev_selected = false, selection_ended = false;
  double prev_t = 0.0;
  while (in.next(line)) {
    split_fields(line, f);
    check_field_count(in, f, cols.count());
    const double t = real_field(in, f[c_t], "t");
    const double rate = real_field(in, f[c_rate], sel.signal.c_str());
    if (have_prev && !(t > prev_t)) {
      throw UsageError(in.where() + "t does not increase (" + std::string(f[c_t]) + " after " +
                       format_double(prev_t) + ")");
    }
    const bool selected = (!sel.shear_only || f[c_phase] == "shear") && t >= sel.t_from &&
                          t <= sel.t_to;
    if (selected && selection_ended) {
      throw UsageError(in.where() + "the selected rows are not contiguous (a row of the " +
                       "selection after rows outside it)");
    }
    if (!selected && prev_selected) selection_ended = true;
    if (selected) {
      if (prev_selected) s.intervals.push_back({prev_t, t, rate});
      ++s.n_rows;
      s.t.push_back(t);
      if (c_speed != none) s.max_speed.push_back(real_field(in, f[c_speed], "max_speed"));
      if (c_drop != none) s.drop_signal.push_back(real_field(in, f[c_drop], sel.drop_signal.c_str()));
      if (s.have_friction) {
        s.dd1 = real_field(in, f[c_dd], "d_friction_dd");
        s.dw1 = real_field(in, f[c_dw], "d_friction_dw");
        if (s.n_rows == 1) {
          s.dd0 = s.dd1;
          s.dw0 = s.dw1;
        }
      }
    }
    have_prev = true;
    prev_selected = selected;
    prev_t = t;
  }
  if (s.n_rows < 2) {
    throw UsageError(path + ": " + std::to_string(s.n_rows) + " row(s)" +
                     (sel.shear_only ? " of phase shear" : "") +
                     " in t_from..t_to; at least 2 are needed" +
                     (sel.shear_only ? " (phase=all takes every row)" : ""));
  }
  return s;
}

size_t read_contacts(const std::string& path, ZoneAccumulator& acc) {
  LineReader in(path);
  const Columns cols(in, path, "a demsim contacts file");
  const size_t c_t = cols.index("t"), c_i = cols.index("i"), c_j = cols.index("j");
  const size_t c_kind = cols.index("kind"), c_cx = cols.index("cx"), c_cy = cols.index("cy");
  const size_t c_d = cols.index("dissipation");
  std::vector<std::string_view> f;
  std::string_view line;
  size_t rows = 0;
  double prev_t = -std::numeric_limits<double>::infinity();
  while (in.next(line)) {
    split_fields(line, f);
    check_field_count(in, f, cols.count());
    ContactSample c;
    c.t = real_field(in, f[c_t], "t");
    if (c.t < prev_t) {
      throw UsageError(in.where() + "t goes back (" + std::string(f[c_t]) + " after " +
                       format_double(prev_t) + ")");
    }
    prev_t = c.t;
    c.i = index_field(in, f[c_i], "i");
    c.j = index_field(in, f[c_j], "j");
    if (f[c_kind] != "disc" && f[c_kind] != "wall") {
      throw UsageError(in.where() + "kind " + quoted(f[c_kind]) + ": not disc or wall");
    }
    c.wall = f[c_kind] == "wall";
    c.cx = real_field(in, f[c_cx], "cx");
    c.cy = real_field(in, f[c_cy], "cy");
    c.dissipation = real_field(in, f[c_d], "dissipation");
    acc.add(c);
    ++rows;
  }
  return rows;
}

double sidecar_period_x(const std::string& series_path) {
  const std::string path = series_path + ".run";
  std::string text;
  if (!read_input(path, text, InputKind::Text).empty()) return 0.0;  // no sidecar: not known to be periodic
  bool periodic = false;
  std::string box1;
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    const std::string_view line = trim(std::string_view(text).substr(start, nl - start));
    if (line == "periodic_x=1") periodic = true;
    if (line.substr(0, 5) == "box1=") box1 = std::string(line.substr(5));
    start = nl + 1;
  }
  if (!periodic) return 0.0;
  double period = 0.0;
  if (parse_real(box1, period) || !(period > 0.0)) {
    throw UsageError(path + ": periodic_x=1 without a valid box1 (give period_x=)");
  }
  return period;
}

double sidecar_shear_speed(const std::string& series_path) {
  std::string text;
  if (!read_input(series_path + ".run", text, InputKind::Text).empty()) return nan();
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    const std::string_view line = trim(std::string_view(text).substr(start, nl - start));
    if (line.substr(0, 2) == "U=") {
      double u = 0.0;
      if (!parse_real(line.substr(2), u)) return u;
    }
    start = nl + 1;
  }
  return nan();
}

}  // namespace analyze
}  // namespace demsim
