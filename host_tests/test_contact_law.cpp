// test_contact_law.cpp - the normal and tangential contact law (docs/model.md eqs 4-9),
// disc-disc and disc-wall, one step at a time, against the formulas.
//
// Tolerances. The test recomputes the kernel's intermediate quantities from the same
// doubles it reads back; the two computations may round differently (sqrt of a sum vs
// hypot, a different association of a product), so quantities agree to a few ulp:
//  - a centre distance d: within 2 ulp; an overlap h = r_i + r_j - d: within
//    kH = 8 eps (r_i + r_j) absolute (the subtraction and d's rounding, with margin);
//  - a force built from n components: within 8 eps times the sum of the magnitudes of
//    its terms (each term rounds once or twice, plus the sum, plus a = f * (1/m) and the
//    test's m * a).
#include "test_world.h"

using namespace demtest;

namespace {

struct PairCase {
  double phi;  // direction of the line of centres
  double r0, r1, m0, m1, h;
};

// Build two discs at rest, overlapping by h along direction phi, far from the walls.
void two_discs(TestWorld& tw, const dem_params& p, const PairCase& c) {
  ASSERT_EQ(tw.init(p), DEM_OK);
  const double d = c.r0 + c.r1 - c.h;
  add(tw, disc_def(10.0, 10.0, c.r0, c.m0));
  add(tw, disc_def(10.0 + d * std::cos(c.phi), 10.0 + d * std::sin(c.phi), c.r1, c.m1));
}

void check_pair_normal_force(const dem_params& p, const PairCase& c) {
  SCOPED_TRACE("phi=" + std::to_string(c.phi) + " r0=" + std::to_string(c.r0) +
               " r1=" + std::to_string(c.r1) + " law=" + std::to_string(int(p.normal_law)));
  TestWorld& tw = shared_world();
  two_discs(tw, p, c);
  dem_disc_state b0 = disc(tw, 0), b1 = disc(tw, 1);
  step(tw, 1);
  dem_disc_state s0 = disc(tw, 0), s1 = disc(tw, 1);
  // At rest with a = 0 (fresh discs): the first step does not move them.
  EXPECT_EQ(s0.x, b0.x);
  EXPECT_EQ(s0.y, b0.y);
  EXPECT_EQ(s1.x, b1.x);
  EXPECT_EQ(s1.y, b1.y);

  const double dx = s1.x - s0.x, dy = s1.y - s0.y, d = std::sqrt(dx * dx + dy * dy);
  const double h = c.r0 + c.r1 - d, nx = dx / d, ny = dy / d;
  const double kH = 8 * kEps * (c.r0 + c.r1);
  const double fn_expected = p.normal_law == DEM_NORMAL_HERTZ ? p.disc.cn * h * std::sqrt(h) : p.disc.cn * h;
  // Relative error of fn from h's error: kH / h (linear), 1.5 kH / h (Hertz), + rounding.
  const double fn_rel = 1.5 * kH / h + 8 * kEps;

  std::vector<dem_contact> cs = contacts(tw);
  ASSERT_EQ(cs.size(), 1u);
  const dem_contact& k = cs[0];
  EXPECT_EQ(k.kind, DEM_CONTACT_DISC);
  EXPECT_EQ(k.i, 0u);
  EXPECT_EQ(k.j, 1u);
  EXPECT_NEAR(k.overlap, h, kH);
  EXPECT_NEAR(k.nx, nx, 4 * kEps);
  EXPECT_NEAR(k.ny, ny, 4 * kEps);
  EXPECT_NEAR(k.fn, fn_expected, fn_rel * fn_expected);
  // The law applied to the kernel's own overlap: only the final rounding(s) differ.
  const double fn_own = p.normal_law == DEM_NORMAL_HERTZ ? p.disc.cn * k.overlap * std::sqrt(k.overlap)
                                                         : p.disc.cn * k.overlap;
  EXPECT_NEAR(k.fn, fn_own, 4 * kEps * fn_own);
  // No tangential motion at all: the slip increment is exactly 0, so is Fs.
  EXPECT_EQ(k.fs, 0.0);
  EXPECT_EQ(k.sliding, 0);
  // Contact point on disc 0 with the radius lever: x0 + r0 n.
  EXPECT_NEAR(k.cx, s0.x + c.r0 * nx, 8 * kEps * 20);
  EXPECT_NEAR(k.cy, s0.y + c.r0 * ny, 8 * kEps * 20);

  // Forces: on 0, -fn n (repulsive: away from disc 1); on 1, +fn n. Round-off: the
  // test's n differs from the kernel's by ~3 ulp, m * (f * (1/m)) by 2 ulp, the product 1.
  const double tolf = 12 * kEps * k.fn;
  EXPECT_NEAR(s0.ax * s0.m, -k.fn * nx, tolf);
  EXPECT_NEAR(s0.ay * s0.m, -k.fn * ny, tolf);
  EXPECT_NEAR(s1.ax * s1.m, k.fn * nx, tolf);
  EXPECT_NEAR(s1.ay * s1.m, k.fn * ny, tolf);
  EXPECT_NEAR(s0.ax * s0.m + s1.ax * s1.m, 0.0, tolf);
  EXPECT_NEAR(s0.ay * s0.m + s1.ay * s1.m, 0.0, tolf);
  EXPECT_GT((s1.ax - s0.ax) * dx + (s1.ay - s0.ay) * dy, 0.0) << "not repulsive";
  EXPECT_EQ(s0.alpha, 0.0);
  EXPECT_EQ(s1.alpha, 0.0);

  dem_stats st = stats(tw);
  EXPECT_EQ(st.n_contacts, 1u);
  EXPECT_EQ(st.n_wall_contacts, 0u);
  EXPECT_EQ(st.n_sliding, 0u);
  for (int w = 0; w < DEM_WALL_COUNT; ++w) {
    dem_wall_state ws = wall(tw, dem_wall(w));
    EXPECT_EQ(ws.fx, 0.0);
    EXPECT_EQ(ws.fy, 0.0);
  }
}

const PairCase kPairCases[] = {
    {0.0, 1.0, 1.0, 1.0, 1.0, 0.1},   {0.7, 1.0, 1.0, 1.0, 2.5, 0.05},
    {2.5, 0.6, 1.0, 3.0, 1.0, 0.2},   {-1.2, 1.0, 0.45, 1.0, 0.3, 0.01},
    {3.14159265358979, 1.0, 1.0, 1.0, 1.0, 0.3}, {-2.0, 0.8, 0.8, 1.7, 1.7, 1e-4},
};

}  // namespace

TEST(ContactLaw, LinearNormalForceAlongLineOfCentres) {
  dem_params p = undamped_params();
  for (const PairCase& c : kPairCases) check_pair_normal_force(p, c);
}

TEST(ContactLaw, HertzNormalForceIsCnHToTheOneAndAHalf) {
  dem_params p = undamped_params();
  p.normal_law = DEM_NORMAL_HERTZ;
  for (const PairCase& c : kPairCases) check_pair_normal_force(p, c);
}

// Disc-wall normal force: for each wall, n from the disc to the wall, h = r - distance,
// force on the disc -fn n (inward), and the wall reads the opposite (force ON the wall).
TEST(ContactLaw, WallNormalForceAndWallReading) {
  dem_params p = undamped_params();  // box [0,20]^2
  const double r = 1.0, h = 0.1;
  for (int k = 0; k < DEM_WALL_COUNT; ++k) {
    SCOPED_TRACE("wall " + std::to_string(k));
    TestWorld& tw = shared_world();
    ASSERT_EQ(tw.init(p), DEM_OK);
    double x = 10, y = 10;
    switch (dem_wall(k)) {
      case DEM_WALL_LEFT: x = r - h; break;
      case DEM_WALL_RIGHT: x = 20 - r + h; break;
      case DEM_WALL_BOTTOM: y = r - h; break;
      default: y = 20 - r + h; break;
    }
    add(tw, disc_def(x, y, r, 2.0));
    step(tw, 1);
    dem_disc_state s = disc(tw, 0);
    dem_wall_state ws = wall(tw, dem_wall(k));
    double nx, ny;
    wall_normal(dem_wall(k), &nx, &ny);
    const double hh = wall_overlap(dem_wall(k), ws.position, s);
    std::vector<dem_contact> cs = contacts(tw);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].kind, DEM_CONTACT_WALL);
    EXPECT_EQ(cs[0].i, 0u);
    EXPECT_EQ(cs[0].j, uint32_t(k));
    EXPECT_EQ(cs[0].nx, nx);
    EXPECT_EQ(cs[0].ny, ny);
    EXPECT_NEAR(cs[0].overlap, hh, 8 * kEps * 20);
    EXPECT_NEAR(cs[0].overlap, h, 8 * kEps * 20);
    EXPECT_NEAR(cs[0].fn, p.disc.cn * cs[0].overlap, 4 * kEps * cs[0].fn);
    EXPECT_EQ(cs[0].fs, 0.0);
    // Contact point at the wall line for the radius lever: x + r n.
    EXPECT_NEAR(cs[0].cx, s.x + r * nx, 8 * kEps * 20);
    EXPECT_NEAR(cs[0].cy, s.y + r * ny, 8 * kEps * 20);
    const double tolf = 8 * kEps * cs[0].fn;
    EXPECT_NEAR(s.ax * s.m, -cs[0].fn * nx, tolf);
    EXPECT_NEAR(s.ay * s.m, -cs[0].fn * ny, tolf);
    EXPECT_NEAR(ws.fx, cs[0].fn * nx, tolf);
    EXPECT_NEAR(ws.fy, cs[0].fn * ny, tolf);
    EXPECT_EQ(s.alpha, 0.0);
    dem_stats st = stats(tw);
    EXPECT_EQ(st.n_contacts, 0u);
    EXPECT_EQ(st.n_wall_contacts, 1u);
    for (int o = 0; o < DEM_WALL_COUNT; ++o) {
      if (o == k) continue;
      dem_wall_state other = wall(tw, dem_wall(o));
      EXPECT_EQ(other.fx, 0.0);
      EXPECT_EQ(other.fy, 0.0);
    }
  }
}

// docs/model.md: a wall is a half-plane. A disc whose centre has crossed the wall line has
// h > r and is pushed back inward (and the deep overlap is reported).
TEST(ContactLaw, WallIsAHalfPlane) {
  dem_params p = undamped_params();
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def d = disc_def(0.5, 10.0);
  d.vx = -2000.0;  // moves by -2 in the first step (a = 0): centre at -1.5, past the wall
  add(tw, d);
  step(tw, 1);
  dem_disc_state s = disc(tw, 0);
  EXPECT_LT(s.x, 0.0);
  std::vector<dem_contact> cs = contacts(tw);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].j, uint32_t(DEM_WALL_LEFT));
  const double h = 1.0 - (s.x - 0.0);
  EXPECT_GT(h, 1.0);
  EXPECT_NEAR(cs[0].overlap, h, 8 * kEps * 20);
  EXPECT_GT(s.ax, 0.0) << "a disc beyond the wall line must be pushed back inward";
  EXPECT_NEAR(s.ax * s.m, p.disc.cn * cs[0].overlap, 8 * kEps * p.disc.cn * h);
  dem_stats st = stats(tw);
  EXPECT_TRUE(st.warnings & DEM_WARN_DEEP_OVERLAP);
  EXPECT_EQ(st.first_warning_step, st.step);
}

TEST(ContactLaw, DeepOverlapIsReportedOnlyBeyondTheRadius) {
  dem_params p = undamped_params();
  TestWorld& tw = shared_world();
  // h = 0.9 < r: no warning.
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(10.0, 10.0));
  add(tw, disc_def(11.1, 10.0));
  step(tw, 1);
  EXPECT_EQ(stats(tw).warnings, 0u);
  // h = 1.5 > r: DEM_WARN_DEEP_OVERLAP at step 1.
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(10.0, 10.0));
  add(tw, disc_def(10.5, 10.0));
  EXPECT_EQ(stats(tw).warnings, 0u);
  step(tw, 1);
  dem_stats st = stats(tw);
  EXPECT_TRUE(st.warnings & DEM_WARN_DEEP_OVERLAP);
  EXPECT_EQ(st.first_warning_step, 1u);
}

// ---- Coulomb friction against a belt --------------------------------------------------------
// A heavy disc (m = 1e6, so it barely moves: |a| <= cn h / m = 1e-3) pressed onto one wall
// with overlap h = 0.1 (fn = 1000). The wall's belt speed U along the wall's tangent t
// drags it. Each step the test recomputes the slip increment from the velocities the
// kernel used (the stored half-step ones) and the previous Fs:
//   dd = dt ((v - u) . t + omega r),  trial = Fs_old - cs dd,
// stick if |trial| <= ck fn, else Fs = sign(trial) ck fn.
namespace {

struct BeltRig {
  dem_wall k;
  double nx, ny, tx, ty;
  double ux, uy;  // belt velocity U t
};

BeltRig make_belt(TestWorld& tw, const dem_params& p, dem_wall k, double U, double m = 1e6) {
  BeltRig b;
  b.k = k;
  wall_normal(k, &b.nx, &b.ny);
  b.tx = -b.ny;
  b.ty = b.nx;
  b.ux = U * b.tx;
  b.uy = U * b.ty;
  EXPECT_EQ(tw.init(p), DEM_OK);
  const double r = 1.0, h = 0.1;
  double x = 10, y = 10;
  switch (k) {
    case DEM_WALL_LEFT: x = r - h; break;
    case DEM_WALL_RIGHT: x = 20 - r + h; break;
    case DEM_WALL_BOTTOM: y = r - h; break;
    default: y = 20 - r + h; break;
  }
  add(tw, disc_def(x, y, r, m));
  EXPECT_EQ(dem_set_wall_velocity(tw, k, b.ux, b.uy), DEM_OK);
  return b;
}

// One step's checks. Returns +1 stick, 2 slide, 0 undecidable (trial within round-off of
// the limit). fs_old is updated to the kernel's Fs.
int check_belt_step(TestWorld& tw, const dem_params& p, const BeltRig& b, double* fs_old) {
  step(tw, 1);
  dem_disc_state s = disc(tw, 0);
  std::vector<dem_contact> cs = contacts(tw);
  EXPECT_EQ(cs.size(), 1u);
  if (cs.size() != 1) return 0;
  const dem_contact& c = cs[0];
  EXPECT_EQ(c.kind, DEM_CONTACT_WALL);
  EXPECT_EQ(c.j, uint32_t(b.k));
  EXPECT_EQ(c.nx, b.nx);
  EXPECT_EQ(c.ny, b.ny);
  EXPECT_NEAR(c.fn, p.disc.cn * c.overlap, 4 * kEps * c.fn);
  const double rel = (s.vx - b.ux) * b.tx + (s.vy - b.uy) * b.ty;
  const double dd = p.dt * (rel + s.omega * s.r);
  const double trial = *fs_old - p.disc.cs * dd;
  const double limit = p.disc.ck * c.fn;
  // Round-off of the trial: its terms rounded a few times each.
  const double tol_trial = 8 * kEps * (std::fabs(*fs_old) + p.disc.cs * p.dt *
      (std::fabs(s.vx) + std::fabs(b.ux) + std::fabs(s.vy) + std::fabs(b.uy) +
       std::fabs(s.omega * s.r)));
  int branch = 0;
  if (std::fabs(trial) < limit * (1 - 8 * kEps) - tol_trial) {
    branch = 1;
    EXPECT_EQ(c.sliding, 0);
    EXPECT_NEAR(c.fs, trial, tol_trial);
  } else if (std::fabs(trial) > limit * (1 + 8 * kEps) + tol_trial) {
    branch = 2;
    EXPECT_EQ(c.sliding, 1);
    // At the Coulomb limit: |Fs| = ck fn, up to the association of ck * cn * h.
    EXPECT_NEAR(std::fabs(c.fs), limit, 2 * kEps * limit);
    EXPECT_EQ(c.fs > 0, trial > 0) << "sliding force takes the sign of the trial force";
  }
  EXPECT_LE(std::fabs(c.fs), limit * (1 + 2 * kEps));
  // Force and torque on the disc: -fn n + fs t and r fs; the wall reads the opposite force.
  const double tolf = 8 * kEps * (c.fn + std::fabs(c.fs));
  EXPECT_NEAR(s.ax * s.m, -c.fn * b.nx + c.fs * b.tx, tolf);
  EXPECT_NEAR(s.ay * s.m, -c.fn * b.ny + c.fs * b.ty, tolf);
  EXPECT_NEAR(s.alpha * s.inertia, s.r * c.fs, 8 * kEps * s.r * std::fabs(c.fs));
  dem_wall_state ws = wall(tw, b.k);
  EXPECT_NEAR(ws.fx, c.fn * b.nx - c.fs * b.tx, tolf);
  EXPECT_NEAR(ws.fy, c.fn * b.ny - c.fs * b.ty, tolf);
  EXPECT_EQ(stats(tw).n_sliding, uint32_t(c.sliding));
  *fs_old = c.fs;
  return branch;
}

}  // namespace

TEST(Coulomb, StickingContactAccumulatesTheSpring) {
  dem_params p = undamped_params();
  p.disc.ck = 0.5;  // limit 500; 20 steps of 0.1 each stay far below
  const double U = 0.01;
  for (int k = 0; k < DEM_WALL_COUNT; ++k) {
    SCOPED_TRACE("wall " + std::to_string(k));
    TestWorld& tw = shared_world();
    BeltRig b = make_belt(tw, p, dem_wall(k), U);
    double fs = 0;
    for (int n = 1; n <= 20; ++n) {
      EXPECT_EQ(check_belt_step(tw, p, b, &fs), 1) << "step " << n;
      // Analytic: each step adds cs (U - w) dt, where w = v.t + omega r is the disc's own
      // contact-point speed, driven by Fs: w_k ~ (1/m + r^2/I) cs U dt^2 k^2 / 2 with
      // 1/m + r^2/I = 3/m. Summed, Fs_n = n cs U dt (1 - c), c ~ cs dt^2 n^2 / (2 m)
      // (2e-6 at n = 20); bound c by twice its leading term.
      const double c = p.disc.cs * p.dt * p.dt * n * n / disc(tw, 0).m;
      EXPECT_NEAR(fs, n * p.disc.cs * U * p.dt, c * n * p.disc.cs * U * p.dt);
      if (n > 1) {  // at n = 1 the disc has not moved yet: w = 0
        EXPECT_LT(fs, n * p.disc.cs * U * p.dt);
      }
    }
    // Dragged along the belt, and turned counter-clockwise (torque r Fs > 0).
    dem_disc_state s = disc(tw, 0);
    EXPECT_GT(s.ax * b.tx + s.ay * b.ty, 0.0);
    EXPECT_GT(s.alpha, 0.0);
  }
}

TEST(Coulomb, SlidingContactIsAtTheCoulombLimit) {
  dem_params p = undamped_params();
  p.disc.ck = 1e-3;  // limit ck fn = 1; the first trial is cs U dt = 10
  const double U = 1.0;
  for (int k = 0; k < DEM_WALL_COUNT; ++k) {
    SCOPED_TRACE("wall " + std::to_string(k));
    TestWorld& tw = shared_world();
    BeltRig b = make_belt(tw, p, dem_wall(k), U);
    double fs = 0;
    for (int n = 1; n <= 5; ++n) {
      EXPECT_EQ(check_belt_step(tw, p, b, &fs), 2) << "step " << n;
      EXPECT_GT(fs, 0.0);
    }
  }
}

// Stick while the spring builds up, slide at the limit, then reverse the belt: the
// contact sticks again (trial back inside the cone) and finally slides the other way.
TEST(Coulomb, StickThenSlipThenReverse) {
  dem_params p = undamped_params();
  p.disc.ck = 0.01;  // limit 10: reached after ~100 steps at 0.1 per step
  TestWorld& tw = shared_world();
  BeltRig b = make_belt(tw, p, DEM_WALL_BOTTOM, 0.01);
  double fs = 0;
  int seen[3] = {0, 0, 0};
  int first_slide = -1;
  for (int n = 1; n <= 150; ++n) {
    int br = check_belt_step(tw, p, b, &fs);
    ++seen[br];
    if (br == 2 && first_slide < 0) first_slide = n;
  }
  EXPECT_GT(seen[1], 80);
  EXPECT_GT(seen[2], 30);
  EXPECT_GE(first_slide, 95);
  EXPECT_LE(first_slide, 105);
  EXPECT_GT(fs, 0.0);
  // Reverse: u = -0.05 t, each step adds -0.5: sticks for ~40 steps, then slides negative.
  b.ux = -0.05;
  ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, b.ux, b.uy), DEM_OK);
  int seen2[3] = {0, 0, 0};
  for (int n = 1; n <= 80; ++n) ++seen2[check_belt_step(tw, p, b, &fs)];
  EXPECT_GT(seen2[1], 30);
  EXPECT_GT(seen2[2], 30);
  EXPECT_LT(fs, 0.0);
}

// ---- Disc-disc tangential force and torques ------------------------------------------------
// Two moving, spinning discs in contact, one step: the stick force is -cs dd with
// dd = dt ((vi - vj) . t + omega_i l_i + omega_j l_j), the force on i is -fn n + fs t (on j
// the opposite) and the torques are l_i fs and l_j fs (same sign), where l is the lever:
// r (DEM_LEVER_RADIUS) or r - h/2 (DEM_LEVER_CONTACT).
namespace {
void check_disc_disc_tangential(dem_lever lever, double phi, double v0x, double v0y, double w0,
                                double v1x, double v1y, double w1) {
  SCOPED_TRACE("lever " + std::to_string(int(lever)) + " phi " + std::to_string(phi));
  dem_params p = undamped_params();
  p.lever = lever;
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  const double r0 = 1.0, r1 = 0.7, d = r0 + r1 - 0.1;
  dem_disc_def a = disc_def(10.0, 10.0, r0, 1.0);
  a.vx = v0x; a.vy = v0y; a.omega = w0;
  dem_disc_def c = disc_def(10.0 + d * std::cos(phi), 10.0 + d * std::sin(phi), r1, 2.0);
  c.vx = v1x; c.vy = v1y; c.omega = w1;
  add(tw, a);
  add(tw, c);
  step(tw, 1);  // a = 0: velocities unchanged, positions advanced; forces at new positions
  dem_disc_state s0 = disc(tw, 0), s1 = disc(tw, 1);
  EXPECT_EQ(s0.vx, v0x);
  EXPECT_EQ(s1.omega, w1);
  const double dx = s1.x - s0.x, dy = s1.y - s0.y, dist = std::sqrt(dx * dx + dy * dy);
  const double nx = dx / dist, ny = dy / dist, tx = -ny, ty = nx;
  const double h = r0 + r1 - dist;
  const double l0 = lever == DEM_LEVER_CONTACT ? r0 - h / 2 : r0;
  const double l1 = lever == DEM_LEVER_CONTACT ? r1 - h / 2 : r1;
  const double dd = p.dt * ((s0.vx - s1.vx) * tx + (s0.vy - s1.vy) * ty + s0.omega * l0 + s1.omega * l1);
  std::vector<dem_contact> cs = contacts(tw);
  ASSERT_EQ(cs.size(), 1u);
  const dem_contact& k = cs[0];
  ASSERT_LT(p.disc.cs * std::fabs(dd), 0.5 * p.disc.ck * k.fn) << "test setup: must stick";
  // Round-off: dd's terms (each ~|v| or |omega| l, 1e-16 relative; the normal's error
  // ~4 eps moves (v).t by 4 eps |v|) and h's error in the lever.
  const double mag = std::fabs(s0.vx) + std::fabs(s1.vx) + std::fabs(s0.vy) + std::fabs(s1.vy) +
                     std::fabs(s0.omega) * r0 + std::fabs(s1.omega) * r1;
  const double tol = 16 * kEps * p.disc.cs * p.dt * mag;
  EXPECT_NEAR(k.fs, -p.disc.cs * dd, tol);
  EXPECT_EQ(k.sliding, 0);
  EXPECT_NEAR(k.cx, s0.x + l0 * nx, 16 * kEps * 20);
  EXPECT_NEAR(k.cy, s0.y + l0 * ny, 16 * kEps * 20);
  const double tolf = 8 * kEps * (k.fn + std::fabs(k.fs));
  EXPECT_NEAR(s0.ax * s0.m, -k.fn * nx + k.fs * tx, tolf);
  EXPECT_NEAR(s0.ay * s0.m, -k.fn * ny + k.fs * ty, tolf);
  EXPECT_NEAR(s1.ax * s1.m, k.fn * nx - k.fs * tx, tolf);
  EXPECT_NEAR(s1.ay * s1.m, k.fn * ny - k.fs * ty, tolf);
  const double tolt = 16 * kEps * std::fabs(k.fs) * r0 + 1e-300;
  EXPECT_NEAR(s0.alpha * s0.inertia, l0 * k.fs, tolt);
  EXPECT_NEAR(s1.alpha * s1.inertia, l1 * k.fs, tolt);
}
}  // namespace

TEST(Coulomb, DiscDiscSlipIncrementAndTorques) {
  for (dem_lever lv : {DEM_LEVER_RADIUS, DEM_LEVER_CONTACT}) {
    check_disc_disc_tangential(lv, 0.6, 0.3, -0.2, 0.5, -0.1, 0.4, -0.25);
    check_disc_disc_tangential(lv, -2.2, -0.7, 0.1, -1.5, 0.2, 0.2, 2.0);
  }
}

// The sign, unambiguously: disc 0 spins counter-clockwise against disc 1 on its right.
// Its contact point moves +y relative to disc 1, so friction on 0 is -y (fs < 0), the
// torque on 0 opposes its spin and disc 1 is driven clockwise, like a gear.
TEST(Coulomb, SpinningDiscDrivesItsNeighbourLikeAGear) {
  dem_params p = undamped_params();
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def a = disc_def(10.0, 10.0);
  a.omega = 1.0;
  add(tw, a);
  add(tw, disc_def(11.9, 10.0));
  step(tw, 1);
  dem_disc_state s0 = disc(tw, 0), s1 = disc(tw, 1);
  std::vector<dem_contact> cs = contacts(tw);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_LT(cs[0].fs, 0.0);
  EXPECT_LT(s0.ay, 0.0);
  EXPECT_GT(s1.ay, 0.0);
  EXPECT_LT(s0.alpha, 0.0);
  EXPECT_LT(s1.alpha, 0.0);
  // First step: dd = dt omega r = 1e-3, fs = -cs dd = -10 (radius lever).
  EXPECT_NEAR(cs[0].fs, -p.disc.cs * p.dt * 1.0 * 1.0, 8 * kEps * 10);
}

// ---- Rotation sign (docs/model.md) ------------------------------------------------------------------
// A disc squeezed between the bottom wall moving +x at U and the top wall moving -x at U
// must end up turning counter-clockwise at U/r with no sustained slip: with both contacts
// stuck, zero slip at the bottom, (vx - U) + omega r = 0, and at the top,
// -(vx + U) + omega r = 0, give vx = 0, omega = U/r. The viscous torque -cv_rot omega is
// then balanced by the two stuck springs: 2 r Fs = cv_rot omega.
// Transients decay with the viscous rate cv/m = 10/s; 5 s leave e^-50 of them: 1% is
// a generous bound on the residual.
TEST(Rotation, SqueezedDiscTurnsCounterClockwiseAtUOverR) {
  const double cases[][2] = {{1.0, 1.0}, {0.5, 1.0}, {1.0, 0.5}, {5.0, 1.0}};
  for (const auto& c : cases) {
    const double U = c[0], r = c[1];
    SCOPED_TRACE("U=" + std::to_string(U) + " r=" + std::to_string(r));
    dem_params p = dem_default_params();  // cv = cv_rot = 10
    p.box_bottom = 0.0;
    p.box_top = 2 * r - 0.1 * r;  // overlap 0.05 r with each wall
    TestWorld& tw = shared_world();
    ASSERT_EQ(tw.init(p), DEM_OK);
    add(tw, disc_def(10.0, p.box_top / 2, r, 1.0));
    ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, U, 0.0), DEM_OK);
    ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_TOP, -U, 0.0), DEM_OK);
    step(tw, 5000);
    dem_disc_state s = disc(tw, 0);
    EXPECT_GT(s.omega, 0.0) << "must turn counter-clockwise";
    EXPECT_NEAR(s.omega, U / r, 0.01 * U / r);
    EXPECT_LT(std::fabs(s.vx), 0.01 * U);
    std::vector<dem_contact> cs = contacts(tw);
    ASSERT_EQ(cs.size(), 2u);
    double torque = 0;
    for (const dem_contact& k : cs) {
      EXPECT_EQ(k.kind, DEM_CONTACT_WALL);
      EXPECT_EQ(k.sliding, 0) << "wall " << k.j;
      torque += r * k.fs;
    }
    EXPECT_NEAR(torque, p.cv_rot * s.omega, 0.01 * p.cv_rot * U / r);
    EXPECT_EQ(stats(tw).n_sliding, 0u);
  }
}

// cs = 0 is documented as frictionless: no tangential force whatever the slip.
TEST(Coulomb, ZeroTangentialStiffnessIsFrictionless) {
  dem_params p = undamped_params();
  p.disc.cs = 0.0;
  TestWorld& tw = shared_world();
  BeltRig b = make_belt(tw, p, DEM_WALL_BOTTOM, 3.0, 1.0);
  dem_disc_def d = disc_def(5.0, 5.0);
  d.omega = 4.0;
  add(tw, d);
  add(tw, disc_def(6.8, 5.3));
  for (int n = 0; n < 10; ++n) {
    step(tw, 1);
    for (const dem_contact& c : contacts(tw)) {
      EXPECT_EQ(c.fs, 0.0);
      EXPECT_EQ(c.sliding, 0);
    }
  }
  EXPECT_EQ(stats(tw).n_contacts, 1u);
  EXPECT_EQ(stats(tw).n_wall_contacts, 1u);
  EXPECT_EQ(disc(tw, 0).alpha, 0.0);
  EXPECT_EQ(disc(tw, 1).alpha, 0.0);
  (void)b;
}

// dem_set_disc keeps the disc's contact histories: a stuck spring carries on from its
// old value (Fs = Fs_old - cs dd), not from zero. A disc moved out of contact loses the
// history at the next step; brought back, its spring starts from zero again.
TEST(Coulomb, SetDiscKeepsContactHistoryUntilTheContactOpens) {
  dem_params p = undamped_params();
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  // Heavy discs (m = 1e6) stay in contact; disc 0's spin loads the spring by
  // cs dt omega r = 5 per step, far below ck fn = 500.
  dem_disc_def a = disc_def(10.0, 10.0, 1.0, 1e6);
  a.omega = 0.5;
  add(tw, a);
  add(tw, disc_def(11.9, 10.0, 1.0, 1e6));
  step(tw, 20);
  auto only = [&]() {
    std::vector<dem_contact> cs = contacts(tw);
    EXPECT_EQ(cs.size(), 1u);
    return cs.empty() ? dem_contact{} : cs[0];
  };
  auto slip_force = [&](double fs_old) {
    dem_disc_state s0 = disc(tw, 0), s1 = disc(tw, 1);
    const dem_contact c = only();
    const double tx = -c.ny, ty = c.nx;
    const double dd = p.dt * ((s0.vx - s1.vx) * tx + (s0.vy - s1.vy) * ty + s0.omega * s0.r + s1.omega * s1.r);
    return fs_old - p.disc.cs * dd;
  };
  const double fs20 = only().fs;
  ASSERT_LT(fs20, -50.0) << "test setup: a loaded spring";
  // Re-set disc 1 to its own current state.
  dem_disc_state s1 = disc(tw, 1);
  dem_disc_def d1 = disc_def(s1.x, s1.y, s1.r, s1.m);
  d1.vx = s1.vx;
  d1.vy = s1.vy;
  d1.omega = s1.omega;
  d1.theta = s1.theta;
  ASSERT_EQ(dem_set_disc(tw, 1, &d1), DEM_OK);
  step(tw, 1);
  dem_contact c = only();
  EXPECT_EQ(c.sliding, 0);
  // Round-off: a few ulp of |Fs| (~1e-14); 1e-12 |Fs| is ample, and 1e10 times smaller
  // than the difference a dropped history would make.
  EXPECT_NEAR(c.fs, slip_force(fs20), 1e-12 * std::fabs(fs20));
  // Move disc 1 away: the contact opens, its history goes.
  d1.x = 13.0;
  d1.vx = d1.vy = d1.omega = 0;
  ASSERT_EQ(dem_set_disc(tw, 1, &d1), DEM_OK);
  step(tw, 1);
  EXPECT_EQ(contacts(tw).size(), 0u);
  // Back into contact: the spring starts from zero.
  dem_disc_state s0 = disc(tw, 0);
  d1.x = s0.x + 1.9;
  d1.y = s0.y;
  ASSERT_EQ(dem_set_disc(tw, 1, &d1), DEM_OK);
  step(tw, 1);
  c = only();
  EXPECT_NEAR(c.fs, slip_force(0.0), 1e-12 * std::fabs(fs20));
  EXPECT_GT(std::fabs(c.fs - fs20), 0.5 * std::fabs(fs20));
}
