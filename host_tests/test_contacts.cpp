// test_contacts.cpp - the contact iteration (dem_contact_next) in a sheared dense
// packing: order, counts, consistency with the contact law, the force and torque sums
// on every disc and wall, cursor invalidation, and an O(N^2) brute-force oracle.
#include <set>
#include <utility>

#include "test_world.h"

using namespace demtest;

namespace {

struct World {
  dem_params p;
  std::vector<dem_disc_state> d;
  dem_wall_state w[DEM_WALL_COUNT];
};
World read_world(const dem_world* w) {
  World s;
  EXPECT_EQ(dem_world_get_params(w, &s.p), DEM_OK);
  for (uint32_t i = 0; i < dem_disc_count(w); ++i) s.d.push_back(disc(w, i));
  for (int k = 0; k < DEM_WALL_COUNT; ++k) s.w[k] = wall(w, dem_wall(k));
  return s;
}

// Vector from disc i to disc j (minimum image when periodic).
void separation(const World& s, uint32_t i, uint32_t j, double* dx, double* dy) {
  *dx = s.d[j].x - s.d[i].x;
  *dy = s.d[j].y - s.d[i].y;
  if (s.p.periodic_x) {
    const double L = s.p.box_right - s.p.box_left;
    if (*dx > L / 2) *dx -= L;
    if (*dx < -L / 2) *dx += L;
  }
}

// Every check on one snapshot of the contacts. Returns the number of sliding contacts.
int check_contacts(const dem_world* w) {
  const World s = read_world(w);
  const dem_params& p = s.p;
  const dem_stats st = stats(w);
  const std::vector<dem_contact> cs = contacts(w);
  const double box = std::fmax(std::fabs(p.box_right), std::fabs(p.box_top)) + 20;
  uint32_t ndisc = 0, nwall = 0, nslide = 0;
  bool in_walls = false;
  long long prev_i = -1, prev_j = -1;
  for (const dem_contact& c : cs) {
    // Order: disc pairs by (i, j), then wall contacts by (disc, wall).
    if (c.kind == DEM_CONTACT_WALL && !in_walls) {
      in_walls = true;
      prev_i = prev_j = -1;
    }
    EXPECT_FALSE(in_walls && c.kind == DEM_CONTACT_DISC) << "disc contact after wall contacts";
    EXPECT_TRUE(c.i > prev_i || (c.i == prev_i && c.j > prev_j))
        << "order: (" << prev_i << "," << prev_j << ") then (" << c.i << "," << c.j << ")";
    prev_i = c.i;
    prev_j = c.j;
    EXPECT_LT(c.i, s.d.size());
    const dem_disc_state& a = s.d[c.i];
    EXPECT_GT(c.overlap, 0.0);
    EXPECT_NEAR(std::hypot(c.nx, c.ny), 1.0, 4 * kEps);
    // The law: fn = cn h (4 ulp: the product and the association), |fs| <= ck fn.
    EXPECT_NEAR(c.fn, p.disc.cn * c.overlap, 4 * kEps * c.fn);
    EXPECT_LE(std::fabs(c.fs), p.disc.ck * c.fn * (1 + 4 * kEps));
    if (c.sliding) {
      ++nslide;
      EXPECT_NEAR(std::fabs(c.fs), p.disc.ck * c.fn, 4 * kEps * p.disc.ck * c.fn);
    }
    if (c.kind == DEM_CONTACT_DISC) {
      ++ndisc;
      EXPECT_LT(c.i, c.j);
      EXPECT_LT(c.j, s.d.size());
      if (c.j >= s.d.size()) continue;
      const dem_disc_state& b = s.d[c.j];
      double dx, dy;
      separation(s, c.i, c.j, &dx, &dy);
      const double dist = std::sqrt(dx * dx + dy * dy);
      // Positions are the ones the forces were computed from (x moves before forces).
      EXPECT_NEAR(c.overlap, a.r + b.r - dist, 8 * kEps * box);
      EXPECT_NEAR(c.nx, dx / dist, 8 * kEps * box / dist);
      EXPECT_NEAR(c.ny, dy / dist, 8 * kEps * box / dist);
      EXPECT_NEAR(c.cx, a.x + a.r * c.nx, 8 * kEps * box);
      EXPECT_NEAR(c.cy, a.y + a.r * c.ny, 8 * kEps * box);
    } else {
      ++nwall;
      EXPECT_LT(c.j, uint32_t(DEM_WALL_COUNT));
      if (c.j >= DEM_WALL_COUNT) continue;
      const dem_wall k = dem_wall(c.j);
      EXPECT_EQ(s.w[k].present, 1);
      double nx, ny;
      wall_normal(k, &nx, &ny);
      EXPECT_EQ(c.nx, nx);
      EXPECT_EQ(c.ny, ny);
      EXPECT_NEAR(c.overlap, wall_overlap(k, s.w[k].position, a), 8 * kEps * box);
      EXPECT_NEAR(c.cx, a.x + a.r * nx, 8 * kEps * box);
      EXPECT_NEAR(c.cy, a.y + a.r * ny, 8 * kEps * box);
    }
  }
  EXPECT_EQ(ndisc, st.n_contacts);
  EXPECT_EQ(nwall, st.n_wall_contacts);
  EXPECT_EQ(nslide, st.n_sliding);
  return int(nslide);
}

// Force and torque sums. For every disc i,
//   m a = sum over its contacts of (-fn n + fs t) [as i] or (fn n - fs t) [as j] - cv v,
//   I alpha = sum of r fs (as i or j: the same sign) - cv_rot omega,
// and each wall reads the sum of (fn n - fs t) over its contacts. Round-off: each term
// rounds a couple of times and the sum once per term; 16 eps of the sum of magnitudes.
void check_force_sums(const dem_world* w) {
  const World s = read_world(w);
  const dem_params& p = s.p;
  const size_t n = s.d.size();
  std::vector<double> fx(n, 0), fy(n, 0), tq(n, 0), ax(n, 0), ay(n, 0), at(n, 0);
  double wx[DEM_WALL_COUNT] = {0}, wy[DEM_WALL_COUNT] = {0}, wa[DEM_WALL_COUNT] = {0};
  for (size_t i = 0; i < n; ++i) {
    fx[i] = -p.cv * s.d[i].vx;
    fy[i] = -p.cv * s.d[i].vy;
    tq[i] = -p.cv_rot * s.d[i].omega;
    ax[i] = std::fabs(fx[i]);
    ay[i] = std::fabs(fy[i]);
    at[i] = std::fabs(tq[i]);
  }
  for (const dem_contact& c : contacts(w)) {
    const double tx = -c.ny, ty = c.nx;
    const double gx = -c.fn * c.nx + c.fs * tx, gy = -c.fn * c.ny + c.fs * ty;  // on i
    const double mag = c.fn + std::fabs(c.fs);
    fx[c.i] += gx;
    fy[c.i] += gy;
    tq[c.i] += s.d[c.i].r * c.fs;
    ax[c.i] += mag;
    ay[c.i] += mag;
    at[c.i] += s.d[c.i].r * std::fabs(c.fs);
    if (c.kind == DEM_CONTACT_DISC) {
      fx[c.j] -= gx;
      fy[c.j] -= gy;
      tq[c.j] += s.d[c.j].r * c.fs;
      ax[c.j] += mag;
      ay[c.j] += mag;
      at[c.j] += s.d[c.j].r * std::fabs(c.fs);
    } else {
      wx[c.j] -= gx;
      wy[c.j] -= gy;
      wa[c.j] += mag;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const dem_disc_state& d = s.d[i];
    EXPECT_NEAR(d.ax * d.m, fx[i], 16 * kEps * ax[i]) << "disc " << i;
    EXPECT_NEAR(d.ay * d.m, fy[i], 16 * kEps * ay[i]) << "disc " << i;
    EXPECT_NEAR(d.alpha * d.inertia, tq[i], 16 * kEps * at[i]) << "disc " << i;
  }
  for (int k = 0; k < DEM_WALL_COUNT; ++k) {
    EXPECT_NEAR(s.w[k].fx, wx[k], 16 * kEps * wa[k]) << "wall " << k;
    EXPECT_NEAR(s.w[k].fy, wy[k], 16 * kEps * wa[k]) << "wall " << k;
  }
}

// Brute force: every pair with d < r_i + r_j, every disc-wall pair with h > 0, from the
// reported positions. Pairs within 1e-12 of touching are ambiguous (the kernel's d may
// round differently) and excluded from the comparison in both directions.
void check_oracle(const dem_world* w) {
  const World s = read_world(w);
  const size_t n = s.d.size();
  std::set<std::pair<uint32_t, uint32_t>> brute, ambiguous, got_pairs, brute_w, amb_w, got_w;
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) {
      double dx, dy;
      separation(s, i, j, &dx, &dy);
      const double h = s.d[i].r + s.d[j].r - std::sqrt(dx * dx + dy * dy);
      if (std::fabs(h) < 1e-12) ambiguous.insert({i, j});
      else if (h > 0) brute.insert({i, j});
    }
    for (int k = 0; k < DEM_WALL_COUNT; ++k) {
      if (!s.w[k].present) continue;
      const double h = wall_overlap(dem_wall(k), s.w[k].position, s.d[i]);
      if (std::fabs(h) < 1e-12) amb_w.insert({i, uint32_t(k)});
      else if (h > 0) brute_w.insert({i, uint32_t(k)});
    }
  }
  for (const dem_contact& c : contacts(w)) {
    if (c.kind == DEM_CONTACT_DISC) got_pairs.insert({c.i, c.j});
    else got_w.insert({c.i, c.j});
  }
  for (const auto& q : brute) EXPECT_TRUE(got_pairs.count(q)) << "missing pair " << q.first << "," << q.second;
  for (const auto& q : got_pairs)
    EXPECT_TRUE(brute.count(q) || ambiguous.count(q)) << "spurious pair " << q.first << "," << q.second;
  for (const auto& q : brute_w) EXPECT_TRUE(got_w.count(q)) << "missing wall contact " << q.first << "," << q.second;
  for (const auto& q : got_w)
    EXPECT_TRUE(brute_w.count(q) || amb_w.count(q)) << "spurious wall contact " << q.first << "," << q.second;
  EXPECT_GT(brute.size(), n);  // a dense packing: more contacts than discs
}

}  // namespace

TEST(Contacts, IterationIsOrderedAndConsistentInAShearedPacking) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 200);
  ASSERT_FALSE(HasFatalFailure());
  int sliding = 0;
  for (int k = 0; k < 20; ++k) {
    sliding += check_contacts(tw);
    step(tw, 10);
  }
  // Shearing at U = 5 against walls with ck = 0.5 slides some contacts.
  EXPECT_GT(sliding, 0);
}

TEST(Contacts, IterationIsConsistentDuringCompaction) {
  // While the walls move: wall overlaps are computed from the moved walls.
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  dem_protocol_def q = fast_protocol();
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  for (int k = 0; k < 12; ++k) {
    step(tw, 50);
    ASSERT_EQ(dem_world_phase(tw), DEM_PHASE_COMPACT);
    check_contacts(tw);
    check_force_sums(tw);
  }
}

TEST(Contacts, ForcesAndTorquesAreTheSumsOverContacts) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 300);
  ASSERT_FALSE(HasFatalFailure());
  for (int k = 0; k < 5; ++k) {
    check_force_sums(tw);
    step(tw, 37);
  }
  prepare_sheared(tw, periodic_params(), fast_protocol(), 300);
  ASSERT_FALSE(HasFatalFailure());
  check_force_sums(tw);
}

TEST(Contacts, SteppingDuringAnIterationInvalidatesTheCursor) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 10);
  ASSERT_FALSE(HasFatalFailure());
  dem_contact_cursor cur;
  std::memset(&cur, 0, sizeof cur);
  dem_contact c;
  ASSERT_EQ(dem_contact_next(tw, &cur, &c), DEM_OK);
  ASSERT_EQ(dem_contact_next(tw, &cur, &c), DEM_OK);
  step(tw, 1);
  EXPECT_EQ(dem_contact_next(tw, &cur, &c), DEM_ERR_STATE);
  EXPECT_EQ(dem_contact_next(tw, &cur, &c), DEM_ERR_STATE);
  // A fresh cursor iterates the new contacts.
  std::memset(&cur, 0, sizeof cur);
  EXPECT_EQ(dem_contact_next(tw, &cur, &c), DEM_OK);
  // An iteration run to its end stays at the end.
  while (dem_contact_next(tw, &cur, &c) == DEM_OK) {
  }
  EXPECT_EQ(dem_contact_next(tw, &cur, &c), DEM_END);
}

TEST(Contacts, MatchABruteForceOracle) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 100);
  ASSERT_FALSE(HasFatalFailure());
  for (int k = 0; k < 5; ++k) {
    check_oracle(tw);
    step(tw, 100);
  }
  prepare_sheared(tw, periodic_params(), fast_protocol(), 100);
  ASSERT_FALSE(HasFatalFailure());
  for (int k = 0; k < 5; ++k) {
    check_oracle(tw);
    check_contacts(tw);
    step(tw, 100);
  }
}
