// test_periodic.cpp - periodic x (docs/model.md, "Periodic x"): no left/right walls, x kept in
// [box_left, box_right), contacts across the seam.
#include "test_world.h"

using namespace demtest;

namespace {
dem_params seam_params(double left, double right) {
  dem_params p = undamped_params();
  p.periodic_x = 1;
  p.box_left = left;
  p.box_right = right;
  return p;
}
}  // namespace

// Discs crossing the seam in both directions reappear on the other side: x stays in
// [left, right) and equals the unwrapped straight-line position modulo the period.
// The unwrapped position is the test's own sum of v dt; the kernel's wrapped value
// differs from it by a multiple of the period and the rounding of each wrap and step
// (<= steps * ulp(period)): 1e-9 is far above that and far below any real error.
TEST(Periodic, DiscsCrossingTheSeamReappearOnTheOtherSide) {
  const double boxes[][2] = {{0.0, 14.0}, {-3.5, 10.5}};
  for (const auto& bx : boxes) {
    const double left = bx[0], right = bx[1], L = right - left;
    SCOPED_TRACE("box [" + std::to_string(left) + ", " + std::to_string(right) + ")");
    TestWorld& tw = shared_world();
    dem_params p = seam_params(left, right);
    ASSERT_EQ(tw.init(p), DEM_OK);
    EXPECT_EQ(wall(tw, DEM_WALL_LEFT).present, 0);
    EXPECT_EQ(wall(tw, DEM_WALL_RIGHT).present, 0);
    EXPECT_EQ(wall(tw, DEM_WALL_BOTTOM).present, 1);
    EXPECT_EQ(wall(tw, DEM_WALL_TOP).present, 1);
    dem_disc_def a = disc_def(right - 0.5, 5.0, 0.5);
    a.vx = 1.7;
    dem_disc_def b = disc_def(left + 0.4, 15.0, 0.5);
    b.vx = -1.3;
    add(tw, a);
    add(tw, b);
    double ua = a.x, ub = b.x;
    int wraps_a = 0, wraps_b = 0;
    double prev_a = a.x, prev_b = b.x;
    for (int n = 0; n < 2000; ++n) {
      step(tw, 1);
      ua += a.vx * p.dt;
      ub += b.vx * p.dt;
      dem_disc_state sa = disc(tw, 0), sb = disc(tw, 1);
      ASSERT_GE(sa.x, left);
      ASSERT_LT(sa.x, right);
      ASSERT_GE(sb.x, left);
      ASSERT_LT(sb.x, right);
      EXPECT_EQ(sa.y, 5.0);
      EXPECT_EQ(sb.y, 15.0);
      EXPECT_EQ(sa.vx, a.vx);
      EXPECT_EQ(sb.vx, b.vx);
      const double ka = std::round((sa.x - ua) / L), kb = std::round((sb.x - ub) / L);
      ASSERT_NEAR(sa.x - ua, ka * L, 1e-9) << "step " << n;
      ASSERT_NEAR(sb.x - ub, kb * L, 1e-9) << "step " << n;
      if (sa.x < prev_a) ++wraps_a;
      if (sb.x > prev_b) ++wraps_b;
      prev_a = sa.x;
      prev_b = sb.x;
    }
    EXPECT_EQ(wraps_a, 1);  // 3.4 in 2000 steps from 0.5 before the seam: one wrap
    EXPECT_EQ(wraps_b, 1);  // -2.6 from 0.4 after the seam: one wrap
    EXPECT_EQ(stats(tw).n_contacts, 0u);
  }
}

// A step that ends a hair to the left of box_left: left + (-1e-16) + period rounds to
// box_right itself in floating point, which is outside [left, right). The kernel must
// still report x in [left, right). Likewise a disc a hair left of box_right moving right.
// Six more discs, far apart, make eight: after the first step (a new disc's, scalar) the
// kick and drift take whole blocks of four or eight discs in lanes (disc_lanes.h), so
// the rounding is met there too, every step.
TEST(Periodic, WrappedPositionStaysInTheHalfOpenInterval) {
  TestWorld& tw = shared_world();
  dem_params p = seam_params(0.0, 14.0);
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def a = disc_def(0.0, 5.0, 0.5);
  a.vx = -1e-13;  // x after one step: -1e-16, and -1e-16 + 14 == 14 in doubles
  dem_disc_def b = disc_def(std::nextafter(14.0, 0.0), 15.0, 0.5);
  b.vx = 1e-13;
  ASSERT_EQ(-1e-16 + 14.0, 14.0);
  add(tw, a);
  add(tw, b);
  for (int k = 1; k <= 6; ++k) add(tw, disc_def(2.0 * k, 5.0 + (k % 2) * 5.0, 0.5));
  for (int n = 0; n < 5; ++n) {
    step(tw, 1);
    for (uint32_t i = 0; i < 2; ++i) {
      dem_disc_state s = disc(tw, i);
      EXPECT_GE(s.x, 0.0) << "disc " << i << " step " << n;
      EXPECT_LT(s.x, 14.0) << "disc " << i << " step " << n;
    }
  }
}

// Two discs touching across the seam feel each other: r = 0.5 at x = 0.5 and x = 13.7
// (period 14) are 0.8 apart through the seam, overlap 0.2; disc 0 is pushed +x (away
// from disc 1, which lies to its left through the seam), disc 1 -x. A second case off
// the axis: disc 1 at y + 0.3, n = (-0.8, 0.3)/0.854.
TEST(Periodic, ContactAcrossTheSeam) {
  for (double dy : {0.0, 0.3}) {
    SCOPED_TRACE("dy " + std::to_string(dy));
    TestWorld& tw = shared_world();
    dem_params p = seam_params(0.0, 14.0);
    ASSERT_EQ(tw.init(p), DEM_OK);
    add(tw, disc_def(0.5, 10.0, 0.5));
    add(tw, disc_def(13.7, 10.0 + dy, 0.5));
    add(tw, disc_def(7.0, 10.0, 0.5));  // far from both: no contact
    step(tw, 1);
    dem_disc_state s0 = disc(tw, 0), s1 = disc(tw, 1), s2 = disc(tw, 2);
    // Minimum image of disc 1 seen from disc 0.
    const double dx = (s1.x - 14.0) - s0.x, ddy = s1.y - s0.y;
    const double d = std::sqrt(dx * dx + ddy * ddy), h = 1.0 - d;
    ASSERT_GT(h, 0.1);
    std::vector<dem_contact> cs = contacts(tw);
    ASSERT_EQ(cs.size(), 1u);
    const dem_contact& c = cs[0];
    EXPECT_EQ(c.kind, DEM_CONTACT_DISC);
    EXPECT_EQ(c.i, 0u);
    EXPECT_EQ(c.j, 1u);
    // The seam shift 13.7 - 14 rounds once more: 8 ulp of the period.
    EXPECT_NEAR(c.overlap, h, 8 * kEps * 14);
    EXPECT_NEAR(c.nx, dx / d, 8 * kEps * 14);
    EXPECT_NEAR(c.ny, ddy / d, 8 * kEps * 14);
    EXPECT_LT(c.nx, 0.0);
    EXPECT_NEAR(c.fn, p.disc.cn * c.overlap, 4 * kEps * c.fn);
    EXPECT_GT(s0.ax, 0.0);
    EXPECT_LT(s1.ax, 0.0);
    const double tolf = 16 * kEps * c.fn;
    EXPECT_NEAR(s0.ax * s0.m, -c.fn * c.nx, tolf);
    EXPECT_NEAR(s0.ay * s0.m, -c.fn * c.ny, tolf);
    EXPECT_NEAR(s1.ax * s1.m, c.fn * c.nx, tolf);
    EXPECT_NEAR(s1.ay * s1.m, c.fn * c.ny, tolf);
    EXPECT_EQ(s2.ax, 0.0);
    EXPECT_EQ(s2.ay, 0.0);
    // Contact point: on disc 0, r n from its centre (it may lie outside [0, 14)).
    EXPECT_NEAR(c.cx, s0.x + 0.5 * c.nx, 8 * kEps * 14);
    EXPECT_EQ(stats(tw).n_contacts, 1u);
  }
}

// A periodic world has no left and right walls: their velocity cannot be set, and a
// disc must have x in [left, right).
TEST(Periodic, NoSideWallsAndHalfOpenBox) {
  TestWorld& tw = shared_world();
  dem_params p = seam_params(0.0, 14.0);
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(3.0, 5.0));
  Snapshot before = take_snapshot(tw);
  EXPECT_EQ(dem_set_wall_velocity(tw, DEM_WALL_LEFT, 1.0, 0.0), DEM_ERR_STATE);
  EXPECT_EQ(dem_set_wall_velocity(tw, DEM_WALL_RIGHT, 0.0, 0.0), DEM_ERR_STATE);
  dem_disc_def d = disc_def(14.0, 5.0);
  EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_ERR_GEOMETRY);
  d.x = -0.1;
  EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_ERR_GEOMETRY);
  EXPECT_EQ(dem_set_disc(tw, 0, &d), DEM_ERR_GEOMETRY);
  EXPECT_EQ(diff(before, take_snapshot(tw)), "");
  // x = left is inside; a disc may straddle the seam.
  d.x = 0.0;
  EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_OK);
  EXPECT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, 1.0, 0.0), DEM_OK);
}
