// test_integrator.cpp - the time integration cycle (docs/model.md "The cycle"), energy
// behaviour of central difference vs the literal Euler scheme, wall motion, and the
// conservation laws of collisions without walls or damping.
#include <random>

#include "test_world.h"

using namespace demtest;

// ---- Viscous decay of a free disc: the discrete scheme, bit for bit ---------------------
// Central difference, per step: v += a dt; x += v dt; theta += omega dt; then the force
// from the current velocity: a = (0 - cv v) * (1/m), alpha = (0 - cv_rot omega) * (1/I).
// A freshly added disc has a = 0. The test runs the same recurrence in the same
// floating-point operations (the build uses -ffp-contract=off for both), so every
// stored field must agree exactly.
namespace {
struct Mirror {
  double x, y, th, vx, vy, om, ax, ay, al;
};

void run_viscous_mirror(dem_integrator integ) {
  dem_params p = dem_default_params();
  p.integrator = integ;
  p.cv = 10.0;
  p.cv_rot = 3.0;  // distinct from cv, to tell them apart
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def d = disc_def(10.0, 10.0, 1.0, 3.0);  // 1/m inexact; drift <= v0 m / cv = 0.45
  d.vx = 1.5;
  d.vy = -0.75;
  d.omega = 2.0;
  d.theta = 0.25;
  add(tw, d);
  dem_disc_state s = disc(tw, 0);
  EXPECT_EQ(s.inertia, 0.5 * 3.0 * 1.0 * 1.0);  // inertia 0 means m r^2 / 2
  EXPECT_EQ(s.ax, 0.0);
  EXPECT_EQ(s.alpha, 0.0);
  const double m = s.m, I = s.inertia, dt = p.dt;
  Mirror q{d.x, d.y, d.theta, d.vx, d.vy, d.omega, 0.0, 0.0, 0.0};
  for (int n = 1; n <= 600; ++n) {
    step(tw, 1);
    if (integ == DEM_INTEGRATOR_CENTRAL) {
      q.vx = q.vx + q.ax * dt;
      q.vy = q.vy + q.ay * dt;
      q.om = q.om + q.al * dt;
      q.x = q.x + q.vx * dt;
      q.y = q.y + q.vy * dt;
      q.th = q.th + q.om * dt;
    } else {  // Euler: positions with the old velocity, then the velocity
      q.x = q.x + q.vx * dt;
      q.y = q.y + q.vy * dt;
      q.th = q.th + q.om * dt;
      q.vx = q.vx + q.ax * dt;
      q.vy = q.vy + q.ay * dt;
      q.om = q.om + q.al * dt;
    }
    q.ax = (0.0 - p.cv * q.vx) * (1.0 / m);
    q.ay = (0.0 - p.cv * q.vy) * (1.0 / m);
    q.al = (0.0 - p.cv_rot * q.om) * (1.0 / I);
    s = disc(tw, 0);
    ASSERT_EQ(s.vx, q.vx) << "step " << n;
    ASSERT_EQ(s.vy, q.vy) << "step " << n;
    ASSERT_EQ(s.omega, q.om) << "step " << n;
    ASSERT_EQ(s.x, q.x) << "step " << n;
    ASSERT_EQ(s.y, q.y) << "step " << n;
    ASSERT_EQ(s.theta, q.th) << "step " << n;
    ASSERT_EQ(s.ax, q.ax) << "step " << n;
    ASSERT_EQ(s.ay, q.ay) << "step " << n;
    ASSERT_EQ(s.alpha, q.al) << "step " << n;
  }
  dem_stats st = stats(tw);
  EXPECT_EQ(st.step, 600u);
  // kinetic_energy with the stored velocities (a sum of three squares: a few ulp).
  const double ke = 0.5 * m * (q.vx * q.vx + q.vy * q.vy) + 0.5 * I * q.om * q.om;
  EXPECT_NEAR(st.kinetic_energy, ke, 8 * kEps * ke);
  const double ms = std::fmax(std::sqrt(q.vx * q.vx + q.vy * q.vy), std::fabs(q.om) * 1.0);
  EXPECT_NEAR(st.max_speed, ms, 4 * kEps * ms);
}
}  // namespace

TEST(Integrator, CentralDifferenceViscousDecayIsTheDiscreteSchemeExactly) {
  run_viscous_mirror(DEM_INTEGRATOR_CENTRAL);
}

TEST(Integrator, EulerViscousDecayIsTheDiscreteSchemeExactly) {
  run_viscous_mirror(DEM_INTEGRATOR_EULER);
}

// The same decay against the continuous solution v0 exp(-k t), k = cv/m (cv_rot/I).
// The first step applies no drag (a = 0), so after n steps v = v0 q^(n-1), q = 1 - k dt.
// With x = k dt <= 1/2, -x - x^2 <= ln(1 - x) <= -x - x^2/2, hence
//   exp(-(n-1) x^2) <= v_n / (v0 exp(-k (n-1) dt)) <= exp(-(n-1) x^2 / 2)
// (the first-order error: relative (k t)(k dt)/2 .. (k t)(k dt)). Round-off: 1e-12.
TEST(Integrator, ViscousDecayFollowsTheExponentialToFirstOrder) {
  dem_params p = dem_default_params();
  p.cv = 10.0;
  p.cv_rot = 4.0;
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def d = disc_def(10.0, 10.0, 1.0, 2.0);  // I = 1
  d.vx = 1.0;
  d.omega = -3.0;
  add(tw, d);
  const int N = 1000;
  step(tw, N);
  dem_disc_state s = disc(tw, 0);
  const double t = (N - 1) * p.dt;
  struct {
    double v, v0, k;
  } cases[] = {{s.vx, d.vx, p.cv / s.m}, {s.omega, d.omega, p.cv_rot / s.inertia}};
  for (const auto& c : cases) {
    const double x = c.k * p.dt;
    ASSERT_LE(x, 0.5);
    const double ratio = c.v / (c.v0 * std::exp(-c.k * t));
    EXPECT_GE(ratio, std::exp(-(N - 1) * x * x) * (1 - 1e-12));
    EXPECT_LE(ratio, std::exp(-(N - 1) * x * x / 2) * (1 + 1e-12));
  }
  EXPECT_EQ(s.vy, 0.0);
}

// A free disc without damping moves in a straight line at constant velocity.
TEST(Integrator, FreeUndampedDiscKeepsItsVelocity) {
  dem_params p = undamped_params();
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def d = disc_def(5.0, 7.0, 0.5, 1.3);
  d.vx = 0.7;
  d.vy = 0.3;
  d.omega = -1.1;
  add(tw, d);
  double x = d.x, y = d.y, th = d.theta;
  for (int n = 0; n < 1000; ++n) {
    step(tw, 1);
    x = x + d.vx * p.dt;
    y = y + d.vy * p.dt;
    th = th + d.omega * p.dt;
  }
  dem_disc_state s = disc(tw, 0);
  EXPECT_EQ(s.vx, d.vx);
  EXPECT_EQ(s.vy, d.vy);
  EXPECT_EQ(s.omega, d.omega);
  EXPECT_EQ(s.x, x);
  EXPECT_EQ(s.y, y);
  EXPECT_EQ(s.theta, th);
  EXPECT_EQ(s.ax, 0.0);
  EXPECT_EQ(s.alpha, 0.0);
}

// Walls move by their normal velocity (ux for left/right, uy for bottom/top); the
// tangential component is a belt speed and does not move the line. Positions after n
// steps: p0 + n u dt up to n roundings of p + u dt (n eps |p|).
TEST(Integrator, WallsMoveByTheirNormalVelocityOnly) {
  dem_params p = dem_default_params();
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  struct {
    dem_wall k;
    double ux, uy, normal;
  } walls[] = {{DEM_WALL_LEFT, 0.5, 3.0, 0.5},
               {DEM_WALL_RIGHT, -0.25, -7.0, -0.25},
               {DEM_WALL_BOTTOM, 9.0, 0.125, 0.125},
               {DEM_WALL_TOP, -2.0, -1.0, -1.0}};
  double p0[DEM_WALL_COUNT];
  for (const auto& w : walls) {
    dem_wall_state s = wall(tw, w.k);
    EXPECT_EQ(s.present, 1);
    p0[w.k] = s.position;
    ASSERT_EQ(dem_set_wall_velocity(tw, w.k, w.ux, w.uy), DEM_OK);
    s = wall(tw, w.k);
    EXPECT_EQ(s.ux, w.ux);
    EXPECT_EQ(s.uy, w.uy);
    EXPECT_EQ(s.position, p0[w.k]) << "setting a velocity does not move the wall";
  }
  EXPECT_EQ(p0[DEM_WALL_LEFT], 0.0);
  EXPECT_EQ(p0[DEM_WALL_RIGHT], 20.0);
  EXPECT_EQ(p0[DEM_WALL_BOTTOM], 0.0);
  EXPECT_EQ(p0[DEM_WALL_TOP], 20.0);
  const int N = 400;
  step(tw, N);
  for (const auto& w : walls) {
    dem_wall_state s = wall(tw, w.k);
    const double expected = p0[w.k] + N * w.normal * p.dt;
    EXPECT_NEAR(s.position, expected, 2 * N * kEps * 20) << "wall " << int(w.k);
    EXPECT_EQ(s.ux, w.ux);
    EXPECT_EQ(s.uy, w.uy);
    EXPECT_EQ(s.fx, 0.0);
    EXPECT_EQ(s.fy, 0.0);
  }
}

// ---- Undamped oscillator: central difference vs Euler ---------------------------------------
// Two unit discs in a row between the left and right walls, everything along x (no
// tangential slip: velocities along n, no spin): walls at 0 and 3.8, so the three
// overlaps (wall-0, 0-1, 1-wall) always sum to 0.2. At equilibrium each is h_eq = 0.2/3.
// Disc 0 starts displaced by delta = 0.02 toward disc 1. In displacement u from
// equilibrium the system is linear: K = cn [[2,-1],[-1,2]], modes (1,1) with
// w1^2 = cn/m and (1,-1) with w2^2 = 3 cn/m, holding 1/4 and 3/4 of E_osc0 = cn delta^2.
// Every overlap stays >= h_eq - 2 delta > 0 (each mode amplitude <= delta), so no
// contact opens. Energy E = K + sum cn h^2 / 2 = E_eq + E_osc (the cross term vanishes
// because the overlaps have a constant sum), E_eq = 3 cn h_eq^2 / 2.
namespace {
struct Osc {
  double E_half;  // kinetic with the stored (half-step) velocities + elastic
  double E_on;    // kinetic with on-step velocities v + a dt/2 + elastic
  double H;       // E_on - dt^2/8 sum m a^2 (leapfrog's exact invariant, linear system)
  size_t ncontacts;
};

const double kOscL = 3.8, kOscHeq = 0.2 / 3, kOscDelta = 0.02;

void build_oscillator(TestWorld& tw, dem_integrator integ) {
  dem_params p = undamped_params();
  p.integrator = integ;
  p.box_left = 0.0;
  p.box_right = kOscL;
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(1.0 - kOscHeq + kOscDelta, 10.0));
  add(tw, disc_def(kOscL - 1.0 + kOscHeq, 10.0));
}

Osc measure(TestWorld& tw, const dem_params& p) {
  Osc o{0, 0, 0, 0};
  double u = 0, kh = 0, kon = 0, a2 = 0;
  for (uint32_t i = 0; i < 2; ++i) {
    dem_disc_state s = disc(tw, i);
    kh += 0.5 * s.m * (s.vx * s.vx + s.vy * s.vy) + 0.5 * s.inertia * s.omega * s.omega;
    const double vx = s.vx + s.ax * p.dt / 2, vy = s.vy + s.ay * p.dt / 2;
    kon += 0.5 * s.m * (vx * vx + vy * vy);
    a2 += s.m * (s.ax * s.ax + s.ay * s.ay);
  }
  std::vector<dem_contact> cs = contacts(tw);
  for (const dem_contact& c : cs) u += 0.5 * p.disc.cn * c.overlap * c.overlap;
  o.E_half = kh + u;
  o.E_on = kon + u;
  o.H = o.E_on - p.dt * p.dt / 8 * a2;
  o.ncontacts = cs.size();
  return o;
}
}  // namespace

TEST(Integrator, CentralDifferenceKeepsOscillatorEnergyBounded) {
  TestWorld& tw = shared_world();
  build_oscillator(tw, DEM_INTEGRATOR_CENTRAL);
  dem_params p;
  ASSERT_EQ(dem_world_get_params(tw, &p), DEM_OK);
  const double E_eq = 3 * 0.5 * p.disc.cn * kOscHeq * kOscHeq;
  const double E_osc0 = p.disc.cn * kOscDelta * kOscDelta;  // = 4
  step(tw, 1);  // the first step only evaluates the forces (fresh discs: a = 0, v = 0)
  Osc o0 = measure(tw, p);
  ASSERT_EQ(o0.ncontacts, 3u);
  EXPECT_NEAR(o0.E_half - E_eq, E_osc0, 1e-9 * E_osc0);
  // Bounds for leapfrog on a linear mode of frequency w (q = (w dt)^2 / 4), with
  // E_osc = E - E_eq the oscillating part:
  //  - H = v_n^2/2 + w^2 x^2/2 (1 - q) is conserved exactly (up to round-off);
  //  - E_on - H = q w^2 x^2 / 2 in [0, q E_on], so |E_on - E_on(0)| <= q/(1-q) Eo with
  //    Eo = E_on(0) - E_eq;
  //  - E_half - E_on = v_n w^2 x dt/2 + q w^2 x^2/2 and |v w x| <= E_on: the half-step
  //    kinetic energy oscillates by up to (w dt/2 + q) E_on, O(w dt) = 9% here; with the
  //    same at step 0 and the drift of E_on: |E_half - E_half(0)| <=
  //    ((w dt/2 + q)/(1-q) + q/(1-q) + q) Eo = 11% of Eo.
  // With w = w2 (the fastest mode) the bounds hold for the sum over the two modes.
  const double w2 = std::sqrt(3 * p.disc.cn / 1.0);
  const double q = w2 * p.dt * w2 * p.dt / 4;  // 0.0075
  const double Eo = o0.E_on - E_eq;            // E_osc0 plus the on-step kinetic (a dt/2)^2/2
  const double tol_on = q / (1 - q) * Eo;      // 0.76% of Eo
  const double tol_half = ((w2 * p.dt / 2 + q) / (1 - q) + q / (1 - q) + q) * Eo;
  // Round-off: each step perturbs the energy by ~ eps E (E ~ 18 E_osc); over 1e5 steps a
  // random walk gives ~1e-12 E_osc, a systematic drift at most ~1e5 * 1e-14 = 1e-9.
  const double tol_H = 1e-9 * E_osc0;
  double worst_on = 0, worst_half = 0, worst_H = 0;
  for (int chunk = 0; chunk < 10000; ++chunk) {
    step(tw, 10);
    Osc o = measure(tw, p);
    ASSERT_EQ(o.ncontacts, 3u) << "a contact opened at chunk " << chunk;
    worst_on = std::fmax(worst_on, std::fabs(o.E_on - o0.E_on));
    worst_half = std::fmax(worst_half, std::fabs(o.E_half - o0.E_half));
    worst_H = std::fmax(worst_H, std::fabs(o.H - o0.H));
  }
  EXPECT_EQ(stats(tw).step, 100001u);
  EXPECT_LE(worst_H, tol_H) << "leapfrog's invariant drifts: not the central difference";
  EXPECT_LE(worst_on, tol_on);
  EXPECT_LE(worst_half, tol_half);
}

// Euler (x += v_old dt, v += a dt) multiplies each linear mode's energy by exactly
// 1 + (w dt)^2 per step: E_osc(n) = E_osc0 (1/4 (1+q1)^(n-1) + 3/4 (1+q2)^(n-1)), q = (w dt)^2,
// while the three contacts are closed (round-off: E_eq/E_osc0 ~ 17 times eps per step,
// < 1e-12 over 200 steps; 1e-9 leaves margin, a wrong scheme is off by O(dt^2) = 1e-2).
// For a convex potential (max(h,0)^2 is convex in x) Euler's energy never decreases:
// E(n+1) - E(n) >= m a^2 dt^2 / 2. A contact can only open once
// sqrt(4 E_osc / (3 cn)) >= h_eq, i.e. E_osc >= 3 cn h_eq^2 / 4 = 8.33 E_osc0; before
// that the linear law above holds, and after 200 steps it would give 270 E_osc0. Either
// way E_osc(200) > 8 E_osc0: the literal scheme pumps energy into an undamped packing.
TEST(Integrator, EulerOptionGainsEnergy) {
  TestWorld& tw = shared_world();
  build_oscillator(tw, DEM_INTEGRATOR_EULER);
  dem_params p;
  ASSERT_EQ(dem_world_get_params(tw, &p), DEM_OK);
  ASSERT_EQ(p.integrator, DEM_INTEGRATOR_EULER);
  const double E_eq = 3 * 0.5 * p.disc.cn * kOscHeq * kOscHeq;
  const double E_osc0 = p.disc.cn * kOscDelta * kOscDelta;
  const double q1 = p.disc.cn * p.dt * p.dt, q2 = 3 * p.disc.cn * p.dt * p.dt;
  double prev = 0;
  int linear_steps = 0;
  bool linear = true;  // until a contact first opens
  for (int n = 1; n <= 200; ++n) {
    step(tw, 1);
    // Euler: positions and velocities are at the same time level, E_half is the energy.
    Osc o = measure(tw, p);
    const double E_osc = o.E_half - E_eq;
    if (n > 1) {
      EXPECT_GE(o.E_half, prev * (1 - 1e-13)) << "step " << n;
    }
    prev = o.E_half;
    if (o.ncontacts != 3) linear = false;
    if (linear) {
      ++linear_steps;
      const double lin = E_osc0 * (0.25 * std::pow(1 + q1, n - 1) + 0.75 * std::pow(1 + q2, n - 1));
      EXPECT_NEAR(E_osc, lin, 1e-9 * lin) << "step " << n;
    }
  }
  EXPECT_GT(linear_steps, 50);
  EXPECT_GT(prev - E_eq, 8 * E_osc0);
}

// ---- Conservation in collisions -------------------------------------------------------------
// Many discs with random velocities and spins in a huge box (walls out of reach), no
// damping. The contact forces act in equal and opposite pairs, so the total momentum
// is conserved up to round-off: each step each disc in contact rounds v + a dt (eps |v|)
// and m (f (1/m)) (eps |f| dt); free discs add a = 0 exactly. Bound over the run:
// steps * eps * sum m|v| ~ 3000 * 2.2e-16 = 7e-13 of sum m|v|, so 1e-12.
// With the contact lever (r - h/2 for both discs) the torques of a pair about any point
// cancel too, so the total angular momentum sum m x * v + I omega is conserved by the
// central difference: L(n+1) = sum m x_n * v_(n+1/2) + I omega = L(n) + dt sum (x * f + tau)
// = L(n). With the radius lever each contact adds dt h Fs: not conserved.
namespace {
struct Totals {
  double px, py, L, scale_p, scale_L;
};
Totals totals(const dem_world* w) {
  Totals t{0, 0, 0, 0, 0};
  for (uint32_t i = 0; i < dem_disc_count(w); ++i) {
    dem_disc_state s = disc(w, i);
    t.px += s.m * s.vx;
    t.py += s.m * s.vy;
    const double l = s.m * (s.x * s.vy - s.y * s.vx) + s.inertia * s.omega;
    t.L += l;
    t.scale_p += s.m * std::sqrt(s.vx * s.vx + s.vy * s.vy);
    t.scale_L += s.m * (std::fabs(s.x * s.vy) + std::fabs(s.y * s.vx)) + s.inertia * std::fabs(s.omega);
  }
  return t;
}

void build_gas(TestWorld& tw, dem_lever lever) {
  dem_params p = undamped_params();
  p.lever = lever;
  p.box_left = -200;
  p.box_right = 200;
  p.box_bottom = -200;
  p.box_top = 200;
  ASSERT_EQ(tw.init(p), DEM_OK);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) {
      dem_disc_def d = disc_def(-16.8 + 2.4 * i, -16.8 + 2.4 * j, 0.6 + 0.4 * U(rng), 0.5 + 1.5 * U(rng));
      d.vx = -2 + 4 * U(rng);
      d.vy = -2 + 4 * U(rng);
      d.omega = -3 + 6 * U(rng);
      add(tw, d);
    }
}
}  // namespace

TEST(Conservation, CollisionsConserveMomentum) {
  TestWorld& tw = shared_world();
  build_gas(tw, DEM_LEVER_RADIUS);
  Totals t0 = totals(tw);
  std::vector<dem_disc_state> before;
  for (uint32_t i = 0; i < dem_disc_count(tw); ++i) before.push_back(disc(tw, i));
  uint64_t contact_steps = 0;
  for (int chunk = 0; chunk < 30; ++chunk) {
    step(tw, 100);
    dem_stats st = stats(tw);
    contact_steps += st.n_contacts;
    EXPECT_EQ(st.n_wall_contacts, 0u);
    Totals t = totals(tw);
    EXPECT_NEAR(t.px, t0.px, 1e-12 * t0.scale_p) << "chunk " << chunk;
    EXPECT_NEAR(t.py, t0.py, 1e-12 * t0.scale_p) << "chunk " << chunk;
  }
  // Not vacuous: collisions happened and changed most velocities.
  EXPECT_GT(contact_steps, 30u);
  int changed = 0;
  for (uint32_t i = 0; i < dem_disc_count(tw); ++i) {
    dem_disc_state s = disc(tw, i);
    if (s.vx != before[i].vx || s.vy != before[i].vy) ++changed;
  }
  EXPECT_GT(changed, 100);
}

TEST(Conservation, ContactLeverConservesAngularMomentum) {
  TestWorld& tw = shared_world();
  build_gas(tw, DEM_LEVER_CONTACT);
  Totals t0 = totals(tw);
  step(tw, 3000);
  Totals t = totals(tw);
  EXPECT_NEAR(t.px, t0.px, 1e-12 * t0.scale_p);
  EXPECT_NEAR(t.py, t0.py, 1e-12 * t0.scale_p);
  EXPECT_NEAR(t.L, t0.L, 1e-12 * t0.scale_L);

  // The radius lever (the paper's) does not conserve it: the same run drifts by far more
  // than the round-off bound (each stuck or sliding contact adds dt h Fs per step).
  build_gas(tw, DEM_LEVER_RADIUS);
  step(tw, 3000);
  Totals r = totals(tw);
  EXPECT_GT(std::fabs(r.L - t0.L), 100 * 1e-12 * t0.scale_L);
}
