// csv_out.cpp - the CSV writers: time series (stdout), discs=FILE, stress=FILE, contacts=FILE.
#include "csv_out.h"

#include <cerrno>
#include <cmath>
#include <cstring>

#include "errors.h"
#include "kernel_check.h"
#include "numfmt.h"

namespace demsim {

const char* const kSeriesHeader =
    "step,t,phase,n_discs,n_contacts,n_wall_contacts,n_sliding,kinetic_energy,max_speed,"
    "wall_left_x,wall_right_x,wall_bottom_y,wall_top_y,"
    "fx_left,fy_left,fx_right,fy_right,fx_bottom,fy_bottom,fx_top,fy_top,"
    "sxx_box,sxy_box,syx_box,syy_box,"
    "w_walls,e_kinetic,e_elastic,d_friction_dd,d_friction_dw,d_viscous,e_residual,"
    "friction_rate,e_initial";

const char* const kDiscsHeader = "step,t,id,x,y,theta,vx,vy,omega,r";

const char* const kStressHeader = "step,t,id,x,y,r,s11,s12,s21,s22,p1,p2,compression_angle";

const char* const kContactsHeader =
    "step,t,i,j,kind,cx,cy,nx,ny,overlap,fn,fs,sliding,dissipation";

namespace {

void field(std::string& out, double v) {
  out += ',';
  append_double(out, v);
}

void field(std::string& out, uint64_t v) {
  out += ',';
  append_u64(out, v);
}

// "step,t," of the world's current state.
std::string row_prefix(const dem_stats& s) {
  std::string prefix;
  append_u64(prefix, s.step);
  field(prefix, s.time);
  prefix += ',';
  return prefix;
}

}  // namespace

double compression_angle(const dem_stress& s) {
  const double pi = 3.14159265358979323846;
  double a = std::atan2(s.dir_y, s.dir_x);  // dir_y >= 0: a in [0, pi]
  if (!(a >= 0.0 && a < pi)) a = 0.0;        // pi itself (rounding) is the direction 0
  return a + 0.0;                            // no -0
}

void append_series_row(std::string& out, const dem_world* w, SeriesMemory& mem) {
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  double box[4];
  check(dem_get_box_stress(w, box), "dem_get_box_stress", s.step);
  dem_ledger L;
  check(dem_get_ledger(w, &L), "dem_get_ledger", s.step);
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
  for (int i = 0; i < 4; ++i) field(out, box[i]);
  field(out, L.w_walls);
  field(out, L.e_kinetic);
  field(out, L.e_elastic);
  field(out, L.d_friction_dd);
  field(out, L.d_friction_dw);
  field(out, L.d_viscous);
  field(out, L.e_residual);
  const double friction = L.d_friction_dd + L.d_friction_dw;
  const double rate = mem.have_prev ? (friction - mem.friction) / (s.time - mem.t) : 0.0;
  field(out, rate);
  field(out, L.e_initial);
  out += '\n';
  mem.have_prev = true;
  mem.t = s.time;
  mem.friction = friction;
}

void append_disc_rows(std::string& out, const dem_world* w) {
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  const std::string prefix = row_prefix(s);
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

void append_stress_rows(std::string& out, const dem_world* w, std::vector<dem_stress>& scratch) {
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  const uint32_t n = dem_disc_count(w);
  if (scratch.size() < n) scratch.resize(n);  // the CLI sizes it once, before the run
  check(dem_get_stresses(w, scratch.data(), static_cast<uint32_t>(scratch.size())),
        "dem_get_stresses", s.step);
  const std::string prefix = row_prefix(s);
  for (uint32_t id = 0; id < n; ++id) {
    dem_disc_state d;
    check(dem_get_disc(w, id, &d), "dem_get_disc", s.step);
    const dem_stress& st = scratch[id];
    out += prefix;
    append_u64(out, id);
    field(out, d.x);
    field(out, d.y);
    field(out, d.r);
    field(out, st.s11);
    field(out, st.s12);
    field(out, st.s21);
    field(out, st.s22);
    field(out, st.p1);
    field(out, st.p2);
    field(out, compression_angle(st));
    out += '\n';
  }
}

void append_contact_rows(std::string& out, const dem_world* w) {
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  const std::string prefix = row_prefix(s);
  dem_contact_cursor cur;
  std::memset(&cur, 0, sizeof cur);
  for (;;) {
    dem_contact c;
    const dem_status st = dem_contact_next(w, &cur, &c);
    if (st == DEM_END) break;
    check(st, "dem_contact_next", s.step);
    out += prefix;
    append_u64(out, c.i);
    field(out, uint64_t{c.j});
    out += c.kind == DEM_CONTACT_WALL ? ",wall" : ",disc";
    field(out, c.cx);
    field(out, c.cy);
    field(out, c.nx);
    field(out, c.ny);
    field(out, c.overlap);
    field(out, c.fn);
    field(out, c.fs);
    field(out, uint64_t{c.sliding ? 1u : 0u});
    field(out, c.dissipation);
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

void CsvSink::discard() {
  if (!f_ || !own_) return;
  std::fclose(f_);
  std::remove(name_.c_str());
  f_ = nullptr;
}

void CsvSink::finish() {
  if (!f_) return;
  bool bad = std::fflush(f_) != 0 || std::ferror(f_);
  if (own_) bad = std::fclose(f_) != 0 || bad;
  f_ = nullptr;
  if (bad) throw RunError("error writing " + name_);
}

}  // namespace demsim
