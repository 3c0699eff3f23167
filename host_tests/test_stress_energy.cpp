// test_stress_energy.cpp - disc stresses (docs/model.md eqs 16-22), the box stress, and the
// energy ledger (eq 23 and "Energy"), against the definitions in dem.h recomputed from
// the contacts and disc states, and against the exact identities of docs/model.md.
#include "test_world.h"

using namespace demtest;

namespace {

const double kPi = 3.14159265358979323846;

struct Tensor {
  double t[2][2] = {{0, 0}, {0, 0}};
  double mag[2][2] = {{0, 0}, {0, 0}};  // sum of |terms|, for round-off bounds
  void add(int i, int k, double v) {
    t[i][k] += v;
    mag[i][k] += std::fabs(v);
  }
};

// Stress of every disc from the definition: V sigma_ik = sum_c F_i^c (x_k^c - x_k) - M_ik,
// F^c the contact force on the disc, x^c - x = lever * (normal from the disc),
// M = (I/2) [[-w^2, -alpha], [alpha, -w^2]]. Returns V sigma (not divided by V).
std::vector<Tensor> stress_times_volume(const dem_world* w) {
  dem_params p;
  EXPECT_EQ(dem_world_get_params(w, &p), DEM_OK);
  const uint32_t n = dem_disc_count(w);
  std::vector<dem_disc_state> d;
  for (uint32_t i = 0; i < n; ++i) d.push_back(disc(w, i));
  std::vector<Tensor> out(n);
  auto lever = [&](double r, double h) { return p.lever == DEM_LEVER_CONTACT ? r - h / 2 : r; };
  for (const dem_contact& c : contacts(w)) {
    const double tx = -c.ny, ty = c.nx;
    const double fx = -c.fn * c.nx + c.fs * tx, fy = -c.fn * c.ny + c.fs * ty;  // on i
    const double li = lever(d[c.i].r, c.overlap);
    const double rx = li * c.nx, ry = li * c.ny;
    out[c.i].add(0, 0, fx * rx);
    out[c.i].add(0, 1, fx * ry);
    out[c.i].add(1, 0, fy * rx);
    out[c.i].add(1, 1, fy * ry);
    if (c.kind == DEM_CONTACT_DISC) {  // on j: -F at lever_j * (-n)
      const double lj = lever(d[c.j].r, c.overlap);
      const double sx = -lj * c.nx, sy = -lj * c.ny;
      out[c.j].add(0, 0, -fx * sx);
      out[c.j].add(0, 1, -fx * sy);
      out[c.j].add(1, 0, -fy * sx);
      out[c.j].add(1, 1, -fy * sy);
    }
  }
  for (uint32_t i = 0; i < n; ++i) {
    const double I = d[i].inertia, wz = d[i].omega, al = d[i].alpha;
    out[i].add(0, 0, I / 2 * wz * wz);
    out[i].add(1, 1, I / 2 * wz * wz);
    out[i].add(0, 1, I / 2 * al);
    out[i].add(1, 0, -I / 2 * al);
  }
  return out;
}

std::vector<dem_stress> kernel_stresses(const dem_world* w) {
  std::vector<dem_stress> s(std::max<uint32_t>(dem_disc_count(w), 1));
  EXPECT_EQ(dem_get_stresses(w, s.data(), uint32_t(s.size())), DEM_OK);
  s.resize(dem_disc_count(w));
  return s;
}

// Checks of every disc's stress in the current state of w. Round-off: each term rounds a
// few times, the sums once per term; 16 eps of the sum of magnitudes, divided by V.
void check_disc_stresses(const dem_world* w) {
  dem_params p;
  ASSERT_EQ(dem_world_get_params(w, &p), DEM_OK);
  const std::vector<Tensor> ref = stress_times_volume(w);
  const std::vector<dem_stress> got = kernel_stresses(w);
  ASSERT_EQ(ref.size(), got.size());
  for (uint32_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("disc " + std::to_string(i));
    const dem_disc_state d = disc(w, i);
    const double V = kPi * d.r * d.r;
    const dem_stress& s = got[i];
    const Tensor& t = ref[i];
    const double g[2][2] = {{s.s11, s.s12}, {s.s21, s.s22}};
    double scale = 0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        EXPECT_NEAR(g[a][b], t.t[a][b] / V, (16 * kEps * t.mag[a][b] + 1e-300) / V) << a << b;
        scale += t.mag[a][b] / V;
      }
    // docs/model.md: sigma_12 - sigma_21 = (viscous torque) / V = -cv_rot omega / V.
    const double anti = -p.cv_rot * d.omega / V;
    EXPECT_NEAR(s.s12 - s.s21, anti, 32 * kEps * (scale + std::fabs(anti)));
    // Principal values of the symmetric part and the direction of p2.
    const double a = s.s11, b = 0.5 * (s.s12 + s.s21), c = s.s22;
    const double mean = 0.5 * (a + c), rad = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    const double tol = 16 * kEps * (std::fabs(a) + std::fabs(b) + std::fabs(c)) + 1e-300;
    EXPECT_GE(s.p1, s.p2);
    EXPECT_NEAR(s.p1, mean + rad, tol);
    EXPECT_NEAR(s.p2, mean - rad, tol);
    EXPECT_NEAR(std::hypot(s.dir_x, s.dir_y), 1.0, 8 * kEps);
    EXPECT_GE(s.dir_y, 0.0);
    if (s.dir_y == 0.0) {
      EXPECT_GT(s.dir_x, 0.0);
    }
    if (rad > 1e-6 * (std::fabs(mean) + rad)) {  // a well-defined direction
      // (S - p2) dir = 0, relative to the spread of the eigenvalues.
      const double ex = (a - s.p2) * s.dir_x + b * s.dir_y, ey = b * s.dir_x + (c - s.p2) * s.dir_y;
      EXPECT_LT(std::hypot(ex, ey), 1e-9 * (rad + std::fabs(mean)));
    }
  }
}

}  // namespace

TEST(Stress, DiscStressesFollowTheDefinitionInAShearedPacking) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 300);
  ASSERT_FALSE(HasFatalFailure());
  check_disc_stresses(tw);
  step(tw, 77);
  check_disc_stresses(tw);
  dem_params p = dem_default_params();
  p.lever = DEM_LEVER_CONTACT;
  prepare_sheared(tw, p, fast_protocol(), 300);
  ASSERT_FALSE(HasFatalFailure());
  check_disc_stresses(tw);
  prepare_sheared(tw, periodic_params(), fast_protocol(), 300);
  ASSERT_FALSE(HasFatalFailure());
  check_disc_stresses(tw);
}

// One disc pressed between two walls, at rest. From the definition: bottom contact F = (0, fn) at (0, -r), top F = (0, -fn) at (0, r):
// sum F_y dy = -2 fn r, and nothing else. A load-bearing disc is in compression.
TEST(Stress, SqueezedDiscIsInVerticalCompression) {
  TestWorld& tw = shared_world();
  dem_params p = undamped_params();
  p.box_top = 1.9;
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(10.0, 0.95));
  step(tw, 1);
  const dem_stress s = kernel_stresses(tw)[0];
  const std::vector<dem_contact> cs = contacts(tw);
  ASSERT_EQ(cs.size(), 2u);
  const double V = kPi;
  EXPECT_NEAR(s.s22, -(cs[0].fn + cs[1].fn) * 1.0 / V, 16 * kEps * 2 * cs[0].fn / V);
  EXPECT_EQ(s.s11, 0.0);
  EXPECT_EQ(s.s12, 0.0);
  EXPECT_EQ(s.s21, 0.0);
  // Principal values 0 and s22, the compression along y (to round-off of the
  // eigen-decomposition, 16 eps of |s22|).
  EXPECT_LT(s.p2, 0.0);
  EXPECT_NEAR(s.p1, 0.0, 16 * kEps * std::fabs(s.s22));
  EXPECT_NEAR(s.p2, s.s22, 16 * kEps * std::fabs(s.s22));
  EXPECT_NEAR(s.dir_x, 0.0, 16 * kEps);
  EXPECT_NEAR(s.dir_y, 1.0, 16 * kEps);
}

// Box stress: (1/A) sum over disc-wall contacts of F (x) x^c, F the force of the wall on
// the disc, x^c the contact point, A the current box area.
TEST(Stress, BoxStressFollowsTheDefinition) {
  for (int periodic = 0; periodic <= 1; ++periodic) {
    SCOPED_TRACE(periodic ? "periodic" : "four walls");
    TestWorld& tw = shared_world();
    prepare_sheared(tw, periodic ? periodic_params() : dem_default_params(), fast_protocol(), 200);
    ASSERT_FALSE(HasFatalFailure());
    dem_params p;
    ASSERT_EQ(dem_world_get_params(tw, &p), DEM_OK);
    const double L = periodic ? p.box_right - p.box_left
                              : wall(tw, DEM_WALL_RIGHT).position - wall(tw, DEM_WALL_LEFT).position;
    const double H = wall(tw, DEM_WALL_TOP).position - wall(tw, DEM_WALL_BOTTOM).position;
    Tensor t;
    for (const dem_contact& c : contacts(tw)) {
      if (c.kind != DEM_CONTACT_WALL) continue;
      const double fx = -c.fn * c.nx - c.fs * c.ny, fy = -c.fn * c.ny + c.fs * c.nx;
      t.add(0, 0, fx * c.cx);
      t.add(0, 1, fx * c.cy);
      t.add(1, 0, fy * c.cx);
      t.add(1, 1, fy * c.cy);
    }
    double out[4];
    ASSERT_EQ(dem_get_box_stress(tw, out), DEM_OK);
    const double A = L * H;
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(out[k], t.t[k / 2][k % 2] / A, 16 * kEps * t.mag[k / 2][k % 2] / A + 1e-300) << k;
    EXPECT_LT(out[3], 0.0) << "a compressed packing: s22 < 0";
    if (!periodic) {
      EXPECT_LT(out[0], 0.0);
    }
  }
}

// docs/model.md: summed over all discs, with F_w the forces that walls exert on discs at the
// contact points x_w,
//   sum_j V_j sigma_j + sum_j (m_j a_j - f_v,j) (x) x_j + sum_j M_j = sum_w F_w (x) x_w
// at every step to round-off. The pair terms cancel because both discs of a pair share
// the contact point: that holds for the contact lever (r - h/2); with the radius lever
// the two contact points are h apart. Four walls (positions are not wrapped).
TEST(Stress, GlobalIdentityHoldsToRoundOffWithTheContactLever) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.lever = DEM_LEVER_CONTACT;
  prepare_sheared(tw, p, fast_protocol(), 200);
  ASSERT_FALSE(HasFatalFailure());
  for (int rep = 0; rep < 3; ++rep) {
    const std::vector<dem_stress> sig = kernel_stresses(tw);
    Tensor lhs, rhs;
    for (uint32_t j = 0; j < sig.size(); ++j) {
      const dem_disc_state d = disc(tw, j);
      const double V = kPi * d.r * d.r;
      const double s[2][2] = {{sig[j].s11, sig[j].s12}, {sig[j].s21, sig[j].s22}};
      const double fc[2] = {d.m * d.ax + p.cv * d.vx, d.m * d.ay + p.cv * d.vy};
      const double x[2] = {d.x, d.y};
      const double I = d.inertia;
      const double M[2][2] = {{-I / 2 * d.omega * d.omega, -I / 2 * d.alpha},
                              {I / 2 * d.alpha, -I / 2 * d.omega * d.omega}};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          lhs.add(a, b, V * s[a][b]);
          lhs.add(a, b, fc[a] * x[b]);
          lhs.add(a, b, M[a][b]);
        }
    }
    for (const dem_contact& c : contacts(tw)) {
      if (c.kind != DEM_CONTACT_WALL) continue;
      const double f[2] = {-c.fn * c.nx - c.fs * c.ny, -c.fn * c.ny + c.fs * c.nx};
      const double x[2] = {c.cx, c.cy};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) rhs.add(a, b, f[a] * x[b]);
    }
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        EXPECT_NEAR(lhs.t[a][b], rhs.t[a][b], 64 * kEps * (lhs.mag[a][b] + rhs.mag[a][b]))
            << "component " << a << b << " rep " << rep;
    step(tw, 50);
  }
}

// ---- Energy ledger ----------------------------------------------------------------------------
namespace {
dem_ledger ledger(const dem_world* w) {
  dem_ledger l;
  std::memset(&l, 0, sizeof l);
  EXPECT_EQ(dem_get_ledger(w, &l), DEM_OK);
  return l;
}
double kinetic(const dem_world* w) {
  double k = 0;
  for (uint32_t i = 0; i < dem_disc_count(w); ++i) {
    const dem_disc_state s = disc(w, i);
    k += 0.5 * s.m * (s.vx * s.vx + s.vy * s.vy) + 0.5 * s.inertia * s.omega * s.omega;
  }
  return k;
}
}  // namespace

// Free discs with viscous damping only. The kick of step n is v_new = v_old + a dt with
// a = -cv v_old / m, so m (v_new^2 - v_old^2)/2 = -dt cv v_old (v_old + v_new)/2 exactly:
// the ledger's viscous term is the kinetic energy lost, and the residual is round-off
// (~ steps * eps * K0). Freshly added discs have a = 0: the first kick applies no
// viscous force, so the first step's viscous work is 0.
TEST(Ledger, ViscousDecayIsAccountedExactly) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.cv_rot = 4.0;
  ASSERT_EQ(tw.init(p), DEM_OK);
  const double v[3][3] = {{1.0, -0.5, 2.0}, {-0.3, 0.8, -1.0}, {0.2, 0.1, 0.0}};
  for (int i = 0; i < 3; ++i) {
    dem_disc_def d = disc_def(4.0 + 5 * i, 10.0, 0.5 + 0.25 * i, 1.0 + i);
    d.vx = v[i][0];
    d.vy = v[i][1];
    d.omega = v[i][2];
    add(tw, d);
  }
  const double K0 = kinetic(tw);
  std::vector<dem_disc_state> old;
  for (uint32_t i = 0; i < 3; ++i) old.push_back(disc(tw, i));
  for (int n = 1; n <= 300; ++n) {
    step(tw, 1);
    const dem_ledger l = ledger(tw);
    double dv = 0;
    for (uint32_t i = 0; i < 3; ++i) {
      const dem_disc_state s = disc(tw, i);
      dv += p.dt * (p.cv * (old[i].vx * (old[i].vx + s.vx) + old[i].vy * (old[i].vy + s.vy)) / 2 +
                    p.cv_rot * old[i].omega * (old[i].omega + s.omega) / 2);
      old[i] = s;
    }
    if (n == 1) dv = 0;  // the kick used a = 0
    EXPECT_NEAR(l.step_d_viscous, dv, 16 * kEps * dv + 1e-300) << "step " << n;
    ASSERT_EQ(l.w_walls, 0.0);
    ASSERT_EQ(l.e_elastic, 0.0);
    ASSERT_EQ(l.d_friction_dd, 0.0);
    ASSERT_EQ(l.d_friction_dw, 0.0);
  }
  const dem_ledger l = ledger(tw);
  const double K = kinetic(tw);
  EXPECT_NEAR(l.e_initial, K0, 8 * kEps * K0);
  EXPECT_NEAR(l.e_kinetic, K, 8 * kEps * K0);
  EXPECT_NEAR(l.d_viscous, K0 - K, 300 * 8 * kEps * K0);
  EXPECT_NEAR(l.e_residual, 0.0, 300 * 8 * kEps * K0);
  EXPECT_GT(l.d_viscous, 0.5 * K0);  // not vacuous: most of the energy is gone
}

// Sliding on a belt (the Coulomb rig): each step's plastic work is ck fn (|Fs*| - ck fn)/cs
// with the trial force recomputed from the kernel's velocities and the previous Fs; the
// contact's own dissipation counter accumulates the same, and resets on request.
TEST(Ledger, SlidingFrictionWorkIsThePlasticWork) {
  dem_params p = undamped_params();
  p.disc.ck = 1e-3;
  const double U = 1.0;
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(10.0, 0.9, 1.0, 1e6));
  ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, U, 0.0), DEM_OK);
  double fs_old = 0, diss_prev = 0, dw_prev = 0, ww_prev = 0;
  for (int n = 1; n <= 20; ++n) {
    step(tw, 1);
    const dem_disc_state s = disc(tw, 0);
    const std::vector<dem_contact> cs = contacts(tw);
    ASSERT_EQ(cs.size(), 1u);
    const dem_contact& c = cs[0];
    ASSERT_EQ(c.sliding, 1);
    const double trial = fs_old - p.disc.cs * p.dt * ((s.vx - U) + s.omega * s.r);
    const double cap = p.disc.ck * c.fn;
    const double work = cap * (std::fabs(trial) - cap) / p.disc.cs;
    // Round-off: |trial| - cap cancels little (trial ~ 10 cap); a few ulp of |trial|.
    const double tol = 16 * kEps * cap * std::fabs(trial) / p.disc.cs;
    const dem_ledger l = ledger(tw);
    EXPECT_NEAR(l.step_d_friction_dw, work, tol) << "step " << n;
    EXPECT_NEAR(l.d_friction_dw - dw_prev, l.step_d_friction_dw, 4 * kEps * l.d_friction_dw);
    EXPECT_NEAR(c.dissipation - diss_prev, work, tol + 4 * kEps * c.dissipation) << "step " << n;
    EXPECT_EQ(l.d_friction_dd, 0.0);
    EXPECT_NEAR(l.w_walls - ww_prev, l.step_w_walls, 4 * kEps * std::fabs(l.w_walls) + 1e-300);
    // The belt drives the disc: positive work, dt (F of the wall on the disc) . u, F.u = fs U.
    EXPECT_GT(l.step_w_walls, 0.0);
    EXPECT_NEAR(l.step_w_walls, p.dt * c.fs * U, 8 * kEps * p.dt * std::fabs(c.fs) * U);
    fs_old = c.fs;
    diss_prev = c.dissipation;
    dw_prev = l.d_friction_dw;
    ww_prev = l.w_walls;
  }
  const double total = ledger(tw).d_friction_dw;
  ASSERT_EQ(dem_reset_contact_dissipation(tw), DEM_OK);
  EXPECT_EQ(contacts(tw)[0].dissipation, 0.0);
  EXPECT_EQ(ledger(tw).d_friction_dw, total) << "the reset is for the contacts only";
}

// The undamped oscillator of test_integrator.cpp (two discs between two walls, all along
// x, no friction work, static walls): the ledger's residual is -(E_half(n) - e_initial),
// the O(w dt) oscillation of the half-step kinetic energy, bounded there by
// ((w dt/2 + q)/(1-q) + q/(1-q) + q) Eo with q = (w dt)^2/4, w^2 = 3 cn/m, Eo ~ E_osc0.
// The ledger's terms are also checked against their definitions.
TEST(Ledger, UndampedOscillatorResidualIsTheLeapfrogOscillation) {
  TestWorld& tw = shared_world();
  dem_params p = undamped_params();
  const double L = 3.8, heq = 0.2 / 3, delta = 0.02;
  p.box_right = L;
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(1.0 - heq + delta, 10.0));
  add(tw, disc_def(L - 1.0 + heq, 10.0));
  const double E_osc0 = p.disc.cn * delta * delta;
  const double w2 = std::sqrt(3 * p.disc.cn), q = w2 * p.dt * w2 * p.dt / 4;
  // Eo = E_osc0 + the on-step kinetic energy at step 0, (a dt / 2)^2 m/2 with
  // |a| <= 2 cn delta for each disc: <= 2 (cn delta dt)^2 = 0.08 here, i.e. 2% of E_osc0.
  const double Eo = E_osc0 * 1.02;
  const double tol = ((w2 * p.dt / 2 + q) / (1 - q) + q / (1 - q) + q) * Eo;
  double worst = 0;
  for (int n = 1; n <= 5000; ++n) {
    step(tw, 1);
    if (n % 10) continue;
    const dem_ledger l = ledger(tw);
    double el = 0;
    for (const dem_contact& c : contacts(tw)) el += 0.5 * p.disc.cn * c.overlap * c.overlap + c.fs * c.fs / (2 * p.disc.cs);
    const double K = kinetic(tw);
    ASSERT_NEAR(l.e_kinetic, K, 8 * kEps * (K + el));
    ASSERT_NEAR(l.e_elastic, el, 8 * kEps * (K + el));
    ASSERT_EQ(l.w_walls, 0.0);
    ASSERT_EQ(l.d_viscous, 0.0);
    ASSERT_EQ(l.d_friction_dd + l.d_friction_dw, 0.0);
    ASSERT_NEAR(l.e_residual, -(l.e_kinetic + l.e_elastic - l.e_initial), 16 * kEps * l.e_initial);
    worst = std::fmax(worst, std::fabs(l.e_residual));
  }
  EXPECT_LE(worst, tol);
  EXPECT_GT(worst, 0.0);
}

// The ledger restarts whenever discs are added or changed: afterwards its cumulative
// terms are those of the steps since then only.
TEST(Ledger, RestartsWhenDiscsChange) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 100);
  ASSERT_FALSE(HasFatalFailure());
  const dem_ledger before = ledger(tw);
  ASSERT_GT(before.w_walls, 0.0);
  const uint64_t now = stats(tw).step;
  dem_disc_state s = disc(tw, 0);
  dem_disc_def d = disc_def(s.x, s.y, s.r, s.m);
  d.vx = s.vx;
  d.vy = s.vy;
  d.omega = s.omega;
  d.theta = s.theta;
  ASSERT_EQ(dem_set_disc(tw, 0, &d), DEM_OK);
  step(tw, 1);
  const dem_ledger l = ledger(tw);
  EXPECT_GE(l.start_step, now);
  EXPECT_LE(l.start_step, now + 1);
  EXPECT_NEAR(l.w_walls, l.step_w_walls, 4 * kEps * std::fabs(l.w_walls));
  EXPECT_NEAR(l.d_viscous, l.step_d_viscous, 4 * kEps * l.d_viscous);
  EXPECT_NEAR(l.d_friction_dd, l.step_d_friction_dd, 4 * kEps * l.d_friction_dd);
  EXPECT_NEAR(l.d_friction_dw, l.step_d_friction_dw, 4 * kEps * l.d_friction_dw);
  EXPECT_LT(std::fabs(l.w_walls), 0.5 * before.w_walls);
}

// In a sheared packing every dissipation is non-negative, the cumulative terms are the
// sums of the step increments, and the per-contact counters since a reset add up to at
// most the ledger's friction since then (contacts that ended took theirs with them).
TEST(Ledger, ShearedPackingBookkeeping) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 200);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_EQ(dem_reset_contact_dissipation(tw), DEM_OK);
  for (const dem_contact& c : contacts(tw)) EXPECT_EQ(c.dissipation, 0.0);
  dem_ledger prev = ledger(tw);
  const dem_ledger at_reset = prev;
  for (int n = 0; n < 200; ++n) {
    step(tw, 1);
    const dem_ledger l = ledger(tw);
    EXPECT_GE(l.step_d_friction_dd, 0.0);
    EXPECT_GE(l.step_d_friction_dw, 0.0);
    EXPECT_GE(l.step_d_viscous, 0.0);
    EXPECT_NEAR(l.d_friction_dd - prev.d_friction_dd, l.step_d_friction_dd, 4 * kEps * l.d_friction_dd);
    EXPECT_NEAR(l.d_friction_dw - prev.d_friction_dw, l.step_d_friction_dw, 4 * kEps * l.d_friction_dw);
    EXPECT_NEAR(l.d_viscous - prev.d_viscous, l.step_d_viscous, 4 * kEps * l.d_viscous);
    EXPECT_NEAR(l.w_walls - prev.w_walls, l.step_w_walls, 4 * kEps * std::fabs(l.w_walls));
    prev = l;
  }
  double sum_dd = 0, sum_dw = 0;
  for (const dem_contact& c : contacts(tw)) {
    EXPECT_GE(c.dissipation, 0.0);
    (c.kind == DEM_CONTACT_DISC ? sum_dd : sum_dw) += c.dissipation;
  }
  const double dd = prev.d_friction_dd - at_reset.d_friction_dd, dw = prev.d_friction_dw - at_reset.d_friction_dw;
  EXPECT_LE(sum_dd, dd * (1 + 1e-12));
  EXPECT_LE(sum_dw, dw * (1 + 1e-12));
  EXPECT_GT(dd + dw, 0.0) << "shear at U = 5 slides some contacts";
}
