// measure_util.h - small helpers of the measurement tests (test_stress.cpp,
// test_energy.cpp): tensors with a round-off scale, contact forces and levers, ledger and
// stress readers, a copy of a packing into a fresh world. Public C ABI only; builds on
// test_world.h (not modified).
#ifndef DEM_MEASURE_UTIL_H
#define DEM_MEASURE_UTIL_H

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "test_world.h"

namespace demtest {
namespace measure {

constexpr double kPi = 3.14159265358979323846;

// A 2x2 tensor t[i][k] and, per component, the sum of the magnitudes of the terms that
// went into it: the natural scale of its round-off (a sum of n terms, each rounded a few
// times, is off by at most ~ (n + few) eps of that sum).
struct Tensor {
  double t[2][2] = {{0, 0}, {0, 0}};
  double mag[2][2] = {{0, 0}, {0, 0}};
  void add(int i, int k, double v) {
    t[i][k] += v;
    mag[i][k] += std::fabs(v);
  }
  // a (x) b
  void add_outer(const double a[2], const double b[2], double s = 1.0) {
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k) add(i, k, s * a[i] * b[k]);
  }
  double max_abs() const {
    double m = 0;
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k) m = std::fmax(m, std::fabs(t[i][k]));
    return m;
  }
};

inline dem_params params_of(const dem_world* w) {
  dem_params p;
  std::memset(&p, 0, sizeof p);
  EXPECT_EQ(dem_world_get_params(w, &p), DEM_OK);
  return p;
}

inline dem_ledger ledger_of(const dem_world* w) {
  dem_ledger l;
  std::memset(&l, 0, sizeof l);
  EXPECT_EQ(dem_get_ledger(w, &l), DEM_OK);
  return l;
}

inline std::vector<dem_stress> stresses_of(const dem_world* w) {
  const uint32_t n = dem_disc_count(w);
  std::vector<dem_stress> s(std::max<uint32_t>(n, 1));
  EXPECT_EQ(dem_get_stresses(w, s.data(), uint32_t(s.size())), DEM_OK);
  s.resize(n);
  return s;
}

inline std::vector<dem_disc_state> discs_of(const dem_world* w) {
  std::vector<dem_disc_state> d;
  for (uint32_t i = 0; i < dem_disc_count(w); ++i) d.push_back(disc(w, i));
  return d;
}

// The contact force on disc i (for a wall contact: the force of the wall on the disc):
// -fn n + fs t, t = (-ny, nx). The other disc of a pair receives the opposite.
inline void force_on_i(const dem_contact& c, double f[2]) {
  f[0] = -c.fn * c.nx - c.fs * c.ny;
  f[1] = -c.fn * c.ny + c.fs * c.nx;
}

// Lever arm of a disc of radius r in a contact of overlap h (dem.h, dem_lever).
inline double lever(const dem_params& p, double r, double h) {
  return p.lever == DEM_LEVER_CONTACT ? r - h / 2 : r;
}

// Elastic energy of one contact (dem.h, ledger): cn h^2/2 (Hertz 2 cn h^2.5/5) +
// fs^2/(2 cs).
inline double contact_energy(const dem_params& p, const dem_contact& c) {
  const double h = c.overlap;
  double e = p.normal_law == DEM_NORMAL_HERTZ ? 0.4 * p.disc.cn * h * h * std::sqrt(h) : 0.5 * p.disc.cn * h * h;
  if (p.disc.cs > 0) e += c.fs * c.fs / (2 * p.disc.cs);
  return e;
}

inline double kinetic_of(const std::vector<dem_disc_state>& d) {
  double k = 0;
  for (const dem_disc_state& s : d)
    k += 0.5 * s.m * (s.vx * s.vx + s.vy * s.vy) + 0.5 * s.inertia * s.omega * s.omega;
  return k;
}

// Box area from the wall positions (four walls).
inline double box_area(const dem_world* w) {
  return (wall(w, DEM_WALL_RIGHT).position - wall(w, DEM_WALL_LEFT).position) *
         (wall(w, DEM_WALL_TOP).position - wall(w, DEM_WALL_BOTTOM).position);
}

// A fresh four-wall world (params p, but the box of `from`) holding `from`'s discs with
// their positions, angles and velocities. Contact histories are not carried (the ABI
// has no way to set them): both copies of a comparison must be made this way.
inline void copy_packing(const dem_world* from, TestWorld& to, const dem_params& p) {
  dem_params q = p;
  q.box_left = wall(from, DEM_WALL_LEFT).position;
  q.box_right = wall(from, DEM_WALL_RIGHT).position;
  q.box_bottom = wall(from, DEM_WALL_BOTTOM).position;
  q.box_top = wall(from, DEM_WALL_TOP).position;
  ASSERT_EQ(to.init(q), DEM_OK);
  for (const dem_disc_state& s : discs_of(from)) {
    dem_disc_def d = disc_def(s.x, s.y, s.r, s.m);
    d.inertia = s.inertia;
    d.theta = s.theta;
    d.vx = s.vx;
    d.vy = s.vy;
    d.omega = s.omega;
    add(to, d);
  }
}

}  // namespace measure
}  // namespace demtest

#endif
