// test_world.h - shared helpers of the host tests: world memory (RAII, reused across
// tests), bitwise snapshots of the observable state, small builders and checks.
//
// Everything here uses only the public C ABI (dem.h).
#ifndef DEM_TEST_WORLD_H
#define DEM_TEST_WORLD_H

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "dem.h"

namespace demtest {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2.22e-16
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- World memory ----------------------------------------------------------------------
// Owns dem_world_size() bytes (rounded up to the alignment, plus a little slack so that
// misaligned views of the same size fit) aligned to dem_world_align(). Not copyable.
class TestWorld {
 public:
  TestWorld() {
    align_ = dem_world_align();
    size_t need = dem_world_size() + 64;
    bytes_ = (need + align_ - 1) / align_ * align_;
    mem_ = std::aligned_alloc(align_, bytes_);
  }
  ~TestWorld() { std::free(mem_); }
  TestWorld(const TestWorld&) = delete;
  TestWorld& operator=(const TestWorld&) = delete;

  // (Re)initialise a world in this memory. Returns the kernel's status.
  dem_status init(const dem_params& p) {
    w_ = nullptr;
    return dem_world_init(mem_, dem_world_size(), &p, &w_);
  }
  dem_world* get() const { return w_; }
  operator dem_world*() const { return w_; }
  void* raw() const { return mem_; }
  size_t capacity() const { return bytes_; }  // >= dem_world_size() + 64

 private:
  void* mem_ = nullptr;
  size_t bytes_ = 0;
  size_t align_ = 8;
  dem_world* w_ = nullptr;
};

// Process-wide buffers, allocated once and reused by every test (a world is ~50 MB).
inline TestWorld& shared_world(int slot = 0) {
  static TestWorld slots[2];
  return slots[slot];
}

// ---- Small accessors (fail the test on a bad status) -------------------------------------
inline dem_disc_state disc(const dem_world* w, uint32_t i) {
  dem_disc_state s;
  std::memset(&s, 0, sizeof s);
  EXPECT_EQ(dem_get_disc(w, i, &s), DEM_OK) << "disc " << i;
  return s;
}
inline dem_wall_state wall(const dem_world* w, dem_wall k) {
  dem_wall_state s;
  std::memset(&s, 0, sizeof s);
  EXPECT_EQ(dem_get_wall(w, k, &s), DEM_OK) << "wall " << int(k);
  return s;
}
inline uint64_t hash_of(const dem_world* w) {
  uint64_t h = 0;
  EXPECT_EQ(dem_state_hash(w, &h), DEM_OK);
  return h;
}
inline dem_stats stats(const dem_world* w) {
  dem_stats s;
  std::memset(&s, 0, sizeof s);
  EXPECT_EQ(dem_get_stats(w, &s), DEM_OK);
  return s;
}
inline std::vector<dem_contact> contacts(const dem_world* w) {
  std::vector<dem_contact> out;
  dem_contact_cursor cur;
  std::memset(&cur, 0, sizeof cur);
  for (;;) {
    dem_contact c;
    std::memset(&c, 0, sizeof c);
    dem_status s = dem_contact_next(w, &cur, &c);
    if (s == DEM_END) break;
    if (s != DEM_OK) {
      ADD_FAILURE() << "dem_contact_next: " << dem_status_str(s);
      break;
    }
    out.push_back(c);
    if (out.size() > 10u * DEM_MAX_PAIRS) {
      ADD_FAILURE() << "dem_contact_next does not end";
      break;
    }
  }
  return out;
}

// Memory for a world of a given size (dem_world_bytes), 64-aligned, owned.
struct Block {
  explicit Block(size_t bytes) : size(bytes), mem(std::aligned_alloc(64, (bytes + 63) / 64 * 64)) {}
  ~Block() { std::free(mem); }
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;
  size_t size;
  void* mem;
};

inline dem_capacities caps(uint32_t d, uint32_t p, uint32_t c) {
  dem_capacities k;
  k.max_discs = d;
  k.max_pairs = p;
  k.max_cells = c;
  return k;
}

inline dem_disc_def disc_def(double x, double y, double r = 1.0, double m = 1.0) {
  dem_disc_def d = dem_default_disc_def();
  d.x = x;
  d.y = y;
  d.r = r;
  d.m = m;
  return d;
}
inline uint32_t add(dem_world* w, const dem_disc_def& d) {
  uint32_t id = 0xFFFFFFFFu;
  EXPECT_EQ(dem_add_disc(w, &d, &id), DEM_OK) << "add disc at " << d.x << "," << d.y;
  return id;
}
inline void step(dem_world* w, uint32_t n) {
  uint32_t done = 0;
  ASSERT_EQ(dem_step(w, n, &done), DEM_OK);
  ASSERT_EQ(done, n);
}

// Paper constants without damping, in the default 20 x 20 box.
inline dem_params undamped_params() {
  dem_params p = dem_default_params();
  p.cv = 0.0;
  p.cv_rot = 0.0;
  return p;
}

// A protocol that gets to the shear phase quickly (for tests that only need a sheared
// packing): walls at 5 per unit time, at most 1 time unit of rest.
inline dem_protocol_def fast_protocol() {
  dem_protocol_def q = dem_default_protocol_def();
  q.compact_speed = 5.0;
  q.rest_max_time = 1.0;
  return q;
}

// Step one at a time until the world's phase is `target`; false if not within max_steps
// or if a step fails.
inline bool step_until_phase(dem_world* w, dem_phase target, uint64_t max_steps) {
  for (uint64_t k = 0; k < max_steps; ++k) {
    if (dem_world_phase(w) == target) return true;
    uint32_t done = 0;
    dem_status s = dem_step(w, 1, &done);
    if (s != DEM_OK) {
      ADD_FAILURE() << "dem_step: " << dem_status_str(s);
      return false;
    }
  }
  return dem_world_phase(w) == target;
}

// RSA in the current box, protocol start, step to the shear phase, then shear_steps.
inline void prepare_sheared(TestWorld& tw, const dem_params& p, const dem_protocol_def& q,
                            uint32_t shear_steps) {
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &r, &added), DEM_OK);
  ASSERT_GT(added, 10u);
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  ASSERT_TRUE(step_until_phase(tw, DEM_PHASE_SHEAR, 200000));
  if (shear_steps) step(tw, shear_steps);
}

// The periodic variant of the paper's box: period 14, the same area 400 (height 400/14).
inline dem_params periodic_params() {
  dem_params p = dem_default_params();
  p.periodic_x = 1;
  p.box_left = 0.0;
  p.box_right = 14.0;
  p.box_bottom = 0.0;
  p.box_top = 400.0 / 14.0;
  return p;
}

// ---- Snapshots ---------------------------------------------------------------------------
// Everything the ABI lets a caller observe. Compared field by field, bitwise (so NaN and
// the sign of zero count), never with memcmp over structs that may have padding.
struct Snapshot {
  dem_params params;
  uint32_t count = 0;
  std::vector<dem_disc_state> discs;
  dem_wall_state walls[DEM_WALL_COUNT];
  dem_stats st;
  dem_phase phase = DEM_PHASE_IDLE;
  uint64_t phase_start = 0;
  std::vector<dem_contact> cts;
  std::vector<dem_stress> stresses;
  double box_stress[4] = {0, 0, 0, 0};
  dem_ledger ledger;
};

inline Snapshot take_snapshot(const dem_world* w) {
  Snapshot s;
  std::memset(&s.params, 0, sizeof s.params);
  EXPECT_EQ(dem_world_get_params(w, &s.params), DEM_OK);
  s.count = dem_disc_count(w);
  s.discs.reserve(s.count);
  for (uint32_t i = 0; i < s.count; ++i) s.discs.push_back(disc(w, i));
  for (int k = 0; k < DEM_WALL_COUNT; ++k) s.walls[k] = wall(w, dem_wall(k));
  s.st = stats(w);
  s.phase = dem_world_phase(w);
  s.phase_start = dem_phase_start_step(w);
  s.cts = contacts(w);
  s.stresses.resize(s.count ? s.count : 1);
  EXPECT_EQ(dem_get_stresses(w, s.stresses.data(), uint32_t(s.stresses.size())), DEM_OK);
  s.stresses.resize(s.count);
  EXPECT_EQ(dem_get_box_stress(w, s.box_stress), DEM_OK);
  std::memset(&s.ledger, 0, sizeof s.ledger);
  EXPECT_EQ(dem_get_ledger(w, &s.ledger), DEM_OK);
  return s;
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

namespace detail {
struct Differ {
  std::ostringstream os;
  int n = 0;
  void d(const char* what, double a, double b) {
    if (!same_bits(a, b) && n++ < 12) os << what << ": " << a << " vs " << b << "\n";
  }
  template <class T>
  void i(const char* what, T a, T b) {
    if (!(a == b) && n++ < 12) os << what << ": " << uint64_t(a) << " vs " << uint64_t(b) << "\n";
  }
};
}  // namespace detail

// Empty string when a and b are bitwise equal. With pair_bookkeeping false, the fields
// that legitimately depend on skin and cell size (params, n_pairs, n_rebuilds) are skipped.
inline std::string diff(const Snapshot& a, const Snapshot& b, bool pair_bookkeeping = true) {
  detail::Differ D;
  if (pair_bookkeeping) {
    const dem_params &p = a.params, &q = b.params;
    D.d("dt", p.dt, q.dt);
    D.d("cn", p.disc.cn, q.disc.cn);
    D.d("cs", p.disc.cs, q.disc.cs);
    D.d("ck", p.disc.ck, q.disc.ck);
    D.d("cv", p.cv, q.cv);
    D.d("cv_rot", p.cv_rot, q.cv_rot);
    D.i("integrator", int(p.integrator), int(q.integrator));
    D.i("normal_law", int(p.normal_law), int(q.normal_law));
    D.i("lever", int(p.lever), int(q.lever));
    D.i("periodic_x", p.periodic_x, q.periodic_x);
    D.d("box_left", p.box_left, q.box_left);
    D.d("box_right", p.box_right, q.box_right);
    D.d("box_bottom", p.box_bottom, q.box_bottom);
    D.d("box_top", p.box_top, q.box_top);
    D.d("skin", p.skin, q.skin);
    D.d("cell_size", p.cell_size, q.cell_size);
    D.i("seed", p.seed, q.seed);
    D.i("number", int(p.number), int(q.number));
  }
  D.i("count", a.count, b.count);
  for (size_t k = 0; k < a.discs.size() && k < b.discs.size(); ++k) {
    const dem_disc_state &x = a.discs[k], &y = b.discs[k];
    std::string pre = "disc " + std::to_string(k) + " ";
    D.d((pre + "x").c_str(), x.x, y.x);
    D.d((pre + "y").c_str(), x.y, y.y);
    D.d((pre + "theta").c_str(), x.theta, y.theta);
    D.d((pre + "vx").c_str(), x.vx, y.vx);
    D.d((pre + "vy").c_str(), x.vy, y.vy);
    D.d((pre + "omega").c_str(), x.omega, y.omega);
    D.d((pre + "ax").c_str(), x.ax, y.ax);
    D.d((pre + "ay").c_str(), x.ay, y.ay);
    D.d((pre + "alpha").c_str(), x.alpha, y.alpha);
    D.d((pre + "r").c_str(), x.r, y.r);
    D.d((pre + "m").c_str(), x.m, y.m);
    D.d((pre + "inertia").c_str(), x.inertia, y.inertia);
  }
  for (int k = 0; k < DEM_WALL_COUNT; ++k) {
    const dem_wall_state &x = a.walls[k], &y = b.walls[k];
    std::string pre = "wall " + std::to_string(k) + " ";
    D.d((pre + "position").c_str(), x.position, y.position);
    D.d((pre + "ux").c_str(), x.ux, y.ux);
    D.d((pre + "uy").c_str(), x.uy, y.uy);
    D.d((pre + "fx").c_str(), x.fx, y.fx);
    D.d((pre + "fy").c_str(), x.fy, y.fy);
    D.i((pre + "present").c_str(), x.present, y.present);
  }
  const dem_stats &s = a.st, &t = b.st;
  D.i("step", s.step, t.step);
  D.d("time", s.time, t.time);
  D.i("stats.phase", int(s.phase), int(t.phase));
  D.i("n_discs", s.n_discs, t.n_discs);
  D.i("n_contacts", s.n_contacts, t.n_contacts);
  D.i("n_wall_contacts", s.n_wall_contacts, t.n_wall_contacts);
  D.i("n_sliding", s.n_sliding, t.n_sliding);
  if (pair_bookkeeping) {
    D.i("n_pairs", s.n_pairs, t.n_pairs);
    D.i("n_rebuilds", s.n_rebuilds, t.n_rebuilds);
    D.i("n_rechecks", s.n_rechecks, t.n_rechecks);
  }
  D.d("kinetic_energy", s.kinetic_energy, t.kinetic_energy);
  D.d("max_speed", s.max_speed, t.max_speed);
  D.i("warnings", s.warnings, t.warnings);
  D.i("first_warning_step", s.first_warning_step, t.first_warning_step);
  D.i("deep_overlap_step", s.deep_overlap_step, t.deep_overlap_step);
  D.i("rest_timeout_step", s.rest_timeout_step, t.rest_timeout_step);
  D.i("phase", int(a.phase), int(b.phase));
  D.i("phase_start", a.phase_start, b.phase_start);
  D.i("contact count", a.cts.size(), b.cts.size());
  for (size_t k = 0; k < a.cts.size() && k < b.cts.size(); ++k) {
    const dem_contact &x = a.cts[k], &y = b.cts[k];
    std::string pre = "contact " + std::to_string(k) + " ";
    D.i((pre + "kind").c_str(), int(x.kind), int(y.kind));
    D.i((pre + "i").c_str(), x.i, y.i);
    D.i((pre + "j").c_str(), x.j, y.j);
    D.d((pre + "cx").c_str(), x.cx, y.cx);
    D.d((pre + "cy").c_str(), x.cy, y.cy);
    D.d((pre + "nx").c_str(), x.nx, y.nx);
    D.d((pre + "ny").c_str(), x.ny, y.ny);
    D.d((pre + "overlap").c_str(), x.overlap, y.overlap);
    D.d((pre + "fn").c_str(), x.fn, y.fn);
    D.d((pre + "fs").c_str(), x.fs, y.fs);
    D.i((pre + "sliding").c_str(), x.sliding, y.sliding);
    D.d((pre + "dissipation").c_str(), x.dissipation, y.dissipation);
  }
  for (size_t k = 0; k < a.stresses.size() && k < b.stresses.size(); ++k) {
    const dem_stress &x = a.stresses[k], &y = b.stresses[k];
    std::string pre = "stress " + std::to_string(k) + " ";
    D.d((pre + "s11").c_str(), x.s11, y.s11);
    D.d((pre + "s12").c_str(), x.s12, y.s12);
    D.d((pre + "s21").c_str(), x.s21, y.s21);
    D.d((pre + "s22").c_str(), x.s22, y.s22);
    D.d((pre + "p1").c_str(), x.p1, y.p1);
    D.d((pre + "p2").c_str(), x.p2, y.p2);
    D.d((pre + "dir_x").c_str(), x.dir_x, y.dir_x);
    D.d((pre + "dir_y").c_str(), x.dir_y, y.dir_y);
  }
  for (int k = 0; k < 4; ++k) D.d("box_stress", a.box_stress[k], b.box_stress[k]);
  const dem_ledger &l = a.ledger, &m = b.ledger;
  D.i("ledger start_step", l.start_step, m.start_step);
  D.d("ledger w_walls", l.w_walls, m.w_walls);
  D.d("ledger e_kinetic", l.e_kinetic, m.e_kinetic);
  D.d("ledger e_elastic", l.e_elastic, m.e_elastic);
  D.d("ledger e_initial", l.e_initial, m.e_initial);
  D.d("ledger d_friction_dd", l.d_friction_dd, m.d_friction_dd);
  D.d("ledger d_friction_dw", l.d_friction_dw, m.d_friction_dw);
  D.d("ledger d_viscous", l.d_viscous, m.d_viscous);
  D.d("ledger e_residual", l.e_residual, m.e_residual);
  D.d("ledger step_w_walls", l.step_w_walls, m.step_w_walls);
  D.d("ledger step_d_friction_dd", l.step_d_friction_dd, m.step_d_friction_dd);
  D.d("ledger step_d_friction_dw", l.step_d_friction_dw, m.step_d_friction_dw);
  D.d("ledger step_d_viscous", l.step_d_viscous, m.step_d_viscous);
  if (D.n > 12) D.os << "... " << (D.n - 12) << " more differences\n";
  return D.os.str();
}

// ---- Geometry helpers ---------------------------------------------------------------------
// Unit normal from a disc toward a wall, and the tangent t = (-ny, nx) (docs/model.md).
inline void wall_normal(dem_wall k, double* nx, double* ny) {
  switch (k) {
    case DEM_WALL_LEFT: *nx = -1; *ny = 0; break;
    case DEM_WALL_RIGHT: *nx = 1; *ny = 0; break;
    case DEM_WALL_BOTTOM: *nx = 0; *ny = -1; break;
    default: *nx = 0; *ny = 1; break;
  }
}
// Overlap of a disc with a wall (half-plane): r minus the signed distance to the line.
inline double wall_overlap(dem_wall k, double wall_pos, const dem_disc_state& s) {
  switch (k) {
    case DEM_WALL_LEFT: return s.r - (s.x - wall_pos);
    case DEM_WALL_RIGHT: return s.r - (wall_pos - s.x);
    case DEM_WALL_BOTTOM: return s.r - (s.y - wall_pos);
    default: return s.r - (wall_pos - s.y);
  }
}

// Write an arbitrary int into an enum field (out-of-range enum values without relying
// on an out-of-range enum conversion).
template <class E>
inline void set_enum(E* field, int value) {
  static_assert(sizeof(E) == sizeof(int), "enum is int-sized");
  std::memcpy(field, &value, sizeof value);
}
template <class E>
inline E enum_value(int value) {
  E e;
  set_enum(&e, value);
  return e;
}

}  // namespace demtest

#endif
