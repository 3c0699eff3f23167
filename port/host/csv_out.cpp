// csv_out.cpp - the time-series CSV (stdout) and the per-disc CSV (discs=FILE).
#include "csv_out.h"

#include <cerrno>
#include <cstring>

#include "errors.h"
#include "kernel_check.h"
#include "numfmt.h"

namespace demsim {

const char* const kSeriesHeader =
    "step,t,phase,n_discs,n_contacts,n_wall_contacts,n_sliding,kinetic_energy,max_speed,"
    "wall_left_x,wall_right_x,wall_bottom_y,wall_top_y,"
    "fx_left,fy_left,fx_right,fy_right,fx_bottom,fy_bottom,fx_top,fy_top";

const char* const kDiscsHeader = "step,t,id,x,y,theta,vx,vy,omega,r";

namespace {

void field(std::string& out, double v) {
  out += ',';
  append_double(out, v);
}

void field(std::string& out, uint64_t v) {
  out += ',';
  append_u64(out, v);
}

}  // namespace

void append_series_row(std::string& out, const dem_world* w) {
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  dem_wall_state wall[DEM_WALL_COUNT];
  for (int i = 0; i < DEM_WALL_COUNT; ++i) {
    check(dem_get_wall(w, static_cast<dem_wall>(i), &wall[i]), "dem_get_wall", s.step);
  }
  append_u64(out, s.step);
  field(out, s.time);
  out += ',';
  out += dem_phase_str(s.phase);
  field(out, uint64_t{s.n_discs});
  field(out, uint64_t{s.n_contacts});
  field(out, uint64_t{s.n_wall_contacts});
  field(out, uint64_t{s.n_sliding});
  field(out, s.kinetic_energy);
  field(out, s.max_speed);
  for (int i = 0; i < DEM_WALL_COUNT; ++i) field(out, wall[i].position);
  for (int i = 0; i < DEM_WALL_COUNT; ++i) {
    field(out, wall[i].fx);
    field(out, wall[i].fy);
  }
  out += '\n';
}

void append_disc_rows(std::string& out, const dem_world* w) {
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  std::string prefix;
  append_u64(prefix, s.step);
  field(prefix, s.time);
  prefix += ',';
  const uint32_t n = dem_disc_count(w);
  for (uint32_t id = 0; id < n; ++id) {
    dem_disc_state d;
    check(dem_get_disc(w, id, &d), "dem_get_disc", s.step);
    out += prefix;
    append_u64(out, id);
    field(out, d.x);
    field(out, d.y);
    field(out, d.theta);
    field(out, d.vx);
    field(out, d.vy);
    field(out, d.omega);
    field(out, d.r);
    out += '\n';
  }
}

CsvSink::~CsvSink() {
  if (f_ && own_) std::fclose(f_);
}

void CsvSink::use_stdout() {
  f_ = stdout;
  own_ = false;
  name_ = "stdout";
  static char buf[1 << 16];
  std::setvbuf(stdout, buf, _IOFBF, sizeof buf);
}

void CsvSink::open(const std::string& path, const char* key) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    throw UsageError(std::string(key) + "=" + path + ": cannot open for writing: " +
                     std::strerror(errno));
  }
  f_ = f;
  own_ = true;
  name_ = path;
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

void CsvSink::write(const std::string& text) {
  if (!f_) return;
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) {
    throw RunError("error writing " + name_ + ": " + std::strerror(errno));
  }
}

void CsvSink::finish() {
  if (!f_) return;
  bool bad = std::fflush(f_) != 0 || std::ferror(f_);
  if (own_) bad = std::fclose(f_) != 0 || bad;
  f_ = nullptr;
  if (bad) throw RunError("error writing " + name_);
}

}  // namespace demsim
