// csv_out.cpp - the CSV writers: time series (stdout), discs=FILE, stress=FILE, contacts=FILE.
#include "csv_out.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "errors.h"
#include "files.h"
#include "kernel_check.h"
#include "numfmt.h"

namespace demsim {

const char* const kSeriesHeader =
    "step,t,phase,n_discs,n_contacts,n_wall_contacts,n_sliding,kinetic_energy,max_speed,"
    "wall_left_x,wall_right_x,wall_bottom_y,wall_top_y,"
    "fx_left,fy_left,fx_right,fy_right,fx_bottom,fy_bottom,fx_top,fy_top,"
    "sxx_box,sxy_box,syx_box,syy_box,"
    "w_walls,e_kinetic,e_elastic,d_friction_dd,d_friction_dw,d_viscous,e_residual,"
    "friction_rate,e_initial,mu,mu_top,spring_stretch,belt_velocity,n_glued,state_hash";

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

uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

void append_hex16(std::string& out, uint64_t v) {
  static const char digits[] = "0123456789abcdef";
  for (int k = 15; k >= 0; --k) out += digits[(v >> (4 * k)) & 15u];
}

uint64_t append_series_row(std::string& out, const dem_world* w, SeriesMemory& mem) {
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
  double rate = mem.have_prev ? (friction - mem.friction) / (s.time - mem.t) : 0.0;
  // The ledger restarted since the previous row (a belt glued its discs, discs were
  // changed): the rate since the restart.
  const double start_t = s.step > 0 ? static_cast<double>(L.start_step) * (s.time / static_cast<double>(s.step)) : 0.0;
  if (mem.have_prev && start_t > mem.t && s.time > start_t) rate = friction / (s.time - start_t);
  field(out, rate);
  field(out, L.e_initial);
  // Macroscopic friction: the box's shear over its normal stress (positive for U > 0),
  // and the top wall's tangential over its normal force (the spring-slider's reading).
  field(out, box[3] != 0.0 ? box[1] / box[3] : 0.0);
  const dem_wall_state& top = wall[DEM_WALL_TOP];
  field(out, top.fy != 0.0 ? top.fx / top.fy : 0.0);
  dem_drive_state drive;
  check(dem_get_drive(w, &drive), "dem_get_drive", s.step);
  field(out, drive.spring_stretch);
  field(out, drive.belt_velocity);
  field(out, uint64_t{drive.n_glued_bottom + drive.n_glued_top});
  uint64_t hash = 0;
  check(dem_state_hash(w, &hash), "dem_state_hash", s.step);
  out += ',';
  append_hex16(out, hash);
  out += '\n';
  mem.have_prev = true;
  mem.t = s.time;
  mem.friction = friction;
  return hash;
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
  const std::string problem = stream_output_problem(path);
  if (!problem.empty()) throw UsageError(std::string(key) + "=" + path + ": cannot write: " + problem);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    throw UsageError(std::string(key) + "=" + path + ": cannot open for writing: " +
                     std::strerror(errno));
  }
  f_ = f;
  own_ = true;
  regular_ = is_regular_fd(fileno(f));
  name_ = path;
  bytes_ = 0;
  fnv_ = kFnvInit;
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

void check_continuable(const std::string& path, const char* key, uint64_t length, uint64_t fnv) {
  const std::string what = std::string(key) + "=" + path + ": ";
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw UsageError(what + "cannot open: " + std::strerror(errno));
  if (!is_regular_fd(fileno(f))) {
    std::fclose(f);
    throw UsageError(what + "is no longer a regular file");
  }
  std::vector<char> buf(1 << 16);
  uint64_t h = kFnvInit, left = length;
  while (left > 0) {
    const size_t want = left < buf.size() ? static_cast<size_t>(left) : buf.size();
    const size_t got = std::fread(buf.data(), 1, want, f);
    h = fnv1a(h, buf.data(), got);
    left -= got;
    if (got < want) break;
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) throw UsageError(what + "read error");
  if (left > 0) {
    throw UsageError(what + "shorter (" + std::to_string(length - left) +
                     " bytes) than at the checkpoint (" + std::to_string(length) + " bytes)");
  }
  if (h != fnv) {
    throw UsageError(what + "its first " + std::to_string(length) +
                     " bytes differ from those at the checkpoint");
  }
}

void CsvSink::open_at(const std::string& path, const char* key, uint64_t length, uint64_t fnv) {
  std::FILE* f = std::fopen(path.c_str(), "r+b");
  if (!f || ftruncate(fileno(f), static_cast<off_t>(length)) != 0 ||
      std::fseek(f, static_cast<long>(length), SEEK_SET) != 0) {
    const int e = errno;
    if (f) std::fclose(f);
    throw RunError(std::string(key) + "=" + path + ": cannot continue the file: " +
                   std::strerror(e));
  }
  f_ = f;
  own_ = true;
  regular_ = true;  // check_continuable read it as one
  name_ = path;
  bytes_ = length;
  fnv_ = fnv;
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

void CsvSink::write(const std::string& text) {
  if (!f_) return;
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) {
    throw RunError("error writing " + name_ + ": " + std::strerror(errno));
  }
  bytes_ += text.size();
  if (own_ && track_) fnv_ = fnv1a(fnv_, text.data(), text.size());
}

void CsvSink::sync() {
  if (!f_) return;
  if (std::fflush(f_) != 0 || std::ferror(f_)) throw RunError("error writing " + name_);
  // A file's bytes up to a checkpoint must survive a crash after it; stdout may be a pipe.
  if (own_ && fsync(fileno(f_)) != 0) {
    throw RunError("error writing " + name_ + ": " + std::strerror(errno));
  }
}

void CsvSink::discard() {
  if (!f_ || !own_) return;
  std::fclose(f_);
  if (regular_) std::remove(name_.c_str());  // never a pipe or a device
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
