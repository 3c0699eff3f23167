// test_energy.cpp - the energy ledger (docs/model.md eq 23 and "Energy"; dem.h dem_ledger):
// friction work of a disc dragged by a belt = Coulomb force x slip, per-contact
// dissipation and its reset, non-negative plastic work, the elastic energy as the sum
// over contacts (linear and Hertz), the energy balance of the paper's sheared packing
// (U = 5 and U = 0.05, at dt and dt/2), the order in dt of its residual, the wall work at
// the end of compaction, and the restart of the ledger when a disc is added.
#include <iostream>
#include <string>

#include "measure_util.h"

using namespace demtest;
using namespace demtest::measure;

// ---- 4. A disc dragged along the bottom wall by its belt ---------------------------------
// One disc resting on the bottom wall with overlap 0.1, no other contact, no damping. Its
// mass is huge (1e12), so it barely moves (the contact's normal force Fn stays constant
// to ~1e-8), but its moment of inertia is small (1e3), so it spins up under the friction
// torque and its contact point moves by a fair fraction of the belt's displacement. The
// belt slides at U = 1 for N = 1000 steps: the contact sticks while the spring loads
// (ck Fn / (cs U dt) = 50 steps) and then slides at the Coulomb limit (omega r reaches
// only ~U/2).
//
// Exact bookkeeping (dem.h): a sliding step books w_n = ck Fn_n (|Fs*_n| - ck Fn_n)/cs with
// Fs*_n = Fs_{n-1} + cs slip_n, slip_n = dt (U - vx_n - omega_n a) the belt's motion
// relative to the disc's contact point (a the lever). Write w_n = ck Fn_n w'_n,
// w'_n = slip_n + (Fs_{n-1} - Fs_n)/cs >= 0 (the plastic slip); a sticking step has
// slip_n = (Fs_n - Fs_{n-1})/cs. Summing, sum_sliding w'_n = s - Fs_N/cs with
// s = sum_n slip_n = U N dt - (x_N - x_0) - a (theta_N - theta_0), so with Fn_n = F0 + e_n:
//   D = ck F0 (s - Fs_N/cs) + ck sum e_n w'_n,  |ck sum e_n w'_n| <= ck max|e_n| (s - Fs_N/cs),
// i.e. Coulomb force x (belt displacement - disc surface displacement - the elastic part
// still in the spring). That bound is the tolerance, plus round-off (below).
TEST(EnergyFriction, BeltDraggedDiscDissipatesTheCoulombForceTimesTheSlip) {
  for (dem_lever lev : {DEM_LEVER_RADIUS, DEM_LEVER_CONTACT}) {
    SCOPED_TRACE(lev == DEM_LEVER_RADIUS ? "radius lever" : "contact lever");
    TestWorld& tw = shared_world();
    dem_params p = undamped_params();
    p.lever = lev;
    ASSERT_EQ(tw.init(p), DEM_OK);
    dem_disc_def d = disc_def(10.0, 0.9, 1.0, 1e12);
    d.inertia = 1e3;
    add(tw, d);
    const double U = 1.0;
    const int N = 1000;
    ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, U, 0.0), DEM_OK);
    const dem_disc_state s0 = disc(tw, 0);
    double F0 = 0, e_max = 0, h_last = 0, fs_last = 0;
    int sliding_steps = 0;
    for (int n = 1; n <= N; ++n) {
      step(tw, 1);
      ASSERT_FALSE(HasFatalFailure());
      const std::vector<dem_contact> cs = contacts(tw);
      ASSERT_EQ(cs.size(), 1u) << "step " << n;
      ASSERT_EQ(cs[0].kind, DEM_CONTACT_WALL);
      ASSERT_EQ(cs[0].j, uint32_t(DEM_WALL_BOTTOM));
      if (n == 1) F0 = cs[0].fn;
      e_max = std::fmax(e_max, std::fabs(cs[0].fn - F0));
      sliding_steps += cs[0].sliding;
      h_last = cs[0].overlap;
      fs_last = cs[0].fs;
    }
    const dem_disc_state s1 = disc(tw, 0);
    const dem_contact c = contacts(tw)[0];
    ASSERT_EQ(c.sliding, 1) << "the contact must end sliding";
    EXPECT_GT(sliding_steps, N / 2);
    EXPECT_NEAR(F0, p.disc.cn * 0.1, 1e-9 * p.disc.cn * 0.1);
    const double a = lever(p, s1.r, h_last);
    const double belt = U * N * p.dt;
    const double surface = (s1.x - s0.x) + a * (s1.theta - s0.theta);
    const double slip = belt - surface;
    // The disc's own surface motion matters: a kernel ignoring it (or its rotation) fails.
    EXPECT_GT(surface, 0.1 * belt);
    EXPECT_LT(surface, 0.9 * belt);
    const double plastic_slip = slip - fs_last / p.disc.cs;
    const double expected = p.disc.ck * F0 * plastic_slip;
    const dem_ledger l = ledger_of(tw);
    // Tolerance: the Fn bound above; the contact lever's a = r - h/2 varies by at most
    // e_max/(2 cn) over the run, moving s by that times |theta_N - theta_0|; round-off:
    // N steps each rounding the positions (|x| ~ 10, the slip and the work once or twice):
    // 16 N eps (|x| + a |theta| + U N dt) ck F0.
    const double tol = p.disc.ck * e_max * plastic_slip +
                       p.disc.ck * F0 * (lev == DEM_LEVER_CONTACT ? e_max / (2 * p.disc.cn) : 0.0) * std::fabs(s1.theta - s0.theta) +
                       16 * N * kEps * (std::fabs(s1.x) + a * std::fabs(s1.theta) + belt) * p.disc.ck * F0;
    EXPECT_NEAR(l.d_friction_dw, expected, tol)
        << "belt " << belt << " surface " << surface << " elastic part " << fs_last / p.disc.cs;
    EXPECT_EQ(l.d_friction_dd, 0.0);
    std::cout << "[ measured ] belt drag (" << (lev == DEM_LEVER_RADIUS ? "radius" : "contact")
              << " lever): d_friction_dw " << l.d_friction_dw << ", ck Fn x slip " << expected << ", |diff| "
              << std::fabs(l.d_friction_dw - expected) << " (tol " << tol << ")\n";

    // The contact's own counter: the same sum of the same steps (the only contact, since it
    // began at step 1 = the ledger's start); the same N-term sum in any order is within
    // N eps of it.
    EXPECT_NEAR(c.dissipation, l.d_friction_dw, N * kEps * l.d_friction_dw);
    ASSERT_EQ(dem_reset_contact_dissipation(tw), DEM_OK);
    EXPECT_EQ(contacts(tw)[0].dissipation, 0.0);
    EXPECT_EQ(ledger_of(tw).d_friction_dw, l.d_friction_dw) << "the reset is for the contacts only";
    step(tw, 200);
    const dem_ledger l2 = ledger_of(tw);
    const double since = l2.d_friction_dw - l.d_friction_dw;
    EXPECT_GT(since, 0.0);
    EXPECT_NEAR(contacts(tw)[0].dissipation, since, (N + 200) * kEps * l2.d_friction_dw);
  }
}

// ---- 5. Plastic dissipation and elastic energy in a sheared packing -----------------------
// Plastic work is ck Fn (|Fs*| - ck Fn)/cs with |Fs*| > ck Fn: never negative, so the
// cumulative terms never decrease. Every step of 2000 shear steps; round-off cannot make
// a sum of non-negative terms decrease, so the comparisons are exact.
TEST(EnergyLedger, PlasticDissipationIsNeverNegativeInAShearedRun) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 0);
  ASSERT_FALSE(HasFatalFailure());
  dem_ledger prev = ledger_of(tw);
  int steps_dd = 0, steps_dw = 0;
  for (int n = 1; n <= 2000; ++n) {
    step(tw, 1);
    ASSERT_FALSE(HasFatalFailure());
    const dem_ledger l = ledger_of(tw);
    ASSERT_GE(l.step_d_friction_dd, 0.0) << "shear step " << n;
    ASSERT_GE(l.step_d_friction_dw, 0.0) << "shear step " << n;
    ASSERT_GE(l.d_friction_dd, prev.d_friction_dd) << "shear step " << n;
    ASSERT_GE(l.d_friction_dw, prev.d_friction_dw) << "shear step " << n;
    steps_dd += l.step_d_friction_dd > 0;
    steps_dw += l.step_d_friction_dw > 0;
    prev = l;
  }
  // Not vacuous: at U = 5 both kinds of contact slide, most of the time.
  EXPECT_GT(steps_dd, 100);
  EXPECT_GT(steps_dw, 1000);
}

namespace {
// e_elastic against the sum over the iterated contacts of cn h^2/2 (Hertz 2 cn h^2.5/5)
// + fs^2/(2 cs), at every step of a sheared run. A sum of n positive terms in another
// order differs by at most ~n eps relative: 1e-12 covers n up to ~4000 contacts.
void check_elastic_energy(dem_normal_law law, int steps) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.normal_law = law;
  prepare_sheared(tw, p, fast_protocol(), 0);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  ASSERT_EQ(stats(tw).warnings & DEM_WARN_DEEP_OVERLAP, 0u);
  double worst = 0, tangential = 0;
  for (int n = 1; n <= steps; ++n) {
    step(tw, 1);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    double e = 0, et = 0;
    const std::vector<dem_contact> cs = contacts(tw);
    for (const dem_contact& c : cs) {
      e += contact_energy(p, c);
      et += c.fs * c.fs / (2 * p.disc.cs);
    }
    const double got = ledger_of(tw).e_elastic;
    ASSERT_GT(cs.size(), 50u);
    ASSERT_NEAR(got, e, 1e-12 * e) << "shear step " << n;
    worst = std::fmax(worst, std::fabs(got - e) / e);
    tangential = std::fmax(tangential, et / e);
  }
  // Not vacuous: the tangential springs hold a visible share (a kernel dropping them fails).
  EXPECT_GT(tangential, 1e-6);
  std::cout << "[ measured ] e_elastic (" << (law == DEM_NORMAL_HERTZ ? "Hertz" : "linear")
            << "): worst relative difference " << worst << "; tangential share up to " << tangential << "\n";
}
}  // namespace

TEST(EnergyLedger, ElasticEnergyIsTheSumOverContactsLinearLaw) { check_elastic_energy(DEM_NORMAL_LINEAR, 2000); }

TEST(EnergyLedger, ElasticEnergyIsTheSumOverContactsHertzLaw) { check_elastic_energy(DEM_NORMAL_HERTZ, 2000); }

// ---- 6. Energy balance of the paper's case -----------------------------------------------
namespace {

struct Balance {
  double end_fraction = 0;       // |e_residual| / w_walls at the end
  double worst_fraction = 0;     // max |e_residual| / w_walls once w_walls >= floor
  double shear_fraction = 0;     // |delta e_residual| / delta w_walls over the shear phase
  double w_end = 0, res_end = 0, w_shear = 0, floor = 0;
  double res_at_shear = 0, w_at_shear = 0;
};

// RSA 20 x 20 seed 1, the default protocol (consolidation at 1 per unit time, rest), then
// 10 time units of shear at U, time step dt_factor x 1e-3. The ledger runs from the first
// step. Checked at every step once w_walls is above the floor
//   W0 = 2 N m u_c^2,
// the work a wall moving at u_c = compact_speed does in bouncing each of the N discs
// (mass m) off it once (elastically: the disc leaves at 2 u_c). Below it the ledger
// holds a few impacts, whose residual is the central difference's O(omega dt / 2) offset
// of the half-step kinetic energy (omega = sqrt(cn/m) = 100, so ~5% of the impact energy,
// not a drift); above it the work is that of compressing and shearing the packing.
Balance run_balance(double U, double dt_factor) {
  Balance b;
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.dt *= dt_factor;
  dem_protocol_def q = dem_default_protocol_def();
  q.shear_speed = U;
  EXPECT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  uint32_t added = 0;
  EXPECT_EQ(dem_fill_rsa(tw, &r, &added), DEM_OK);
  EXPECT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  b.floor = 2.0 * added * r.m * q.compact_speed * q.compact_speed;
  const uint64_t shear_steps = uint64_t(std::llround(10.0 / p.dt));
  uint64_t shear_start = 0;
  bool in_shear = false;
  dem_ledger l = ledger_of(tw);
  for (uint64_t k = 0;; ++k) {
    if (k > 200000 + shear_steps) {
      ADD_FAILURE() << "no end";
      break;
    }
    if (dem_step(tw, 1, nullptr) != DEM_OK) {
      ADD_FAILURE() << "step failed";
      break;
    }
    l = ledger_of(tw);
    if (l.w_walls >= b.floor) b.worst_fraction = std::fmax(b.worst_fraction, std::fabs(l.e_residual) / l.w_walls);
    if (!in_shear && dem_world_phase(tw) == DEM_PHASE_SHEAR) {
      in_shear = true;
      shear_start = stats(tw).step;
      b.res_at_shear = l.e_residual;
      b.w_at_shear = l.w_walls;
    }
    if (in_shear && stats(tw).step - shear_start >= shear_steps) break;
  }
  const dem_stats st = stats(tw);
  EXPECT_EQ(st.warnings, 0u) << "a warning (deep overlap or rest timeout) was raised";
  EXPECT_EQ(l.start_step, 0u);
  b.w_end = l.w_walls;
  b.res_end = l.e_residual;
  b.end_fraction = std::fabs(l.e_residual) / l.w_walls;
  b.w_shear = l.w_walls - b.w_at_shear;
  b.shear_fraction = std::fabs(l.e_residual - b.res_at_shear) / b.w_shear;
  return b;
}

void check_balance(double U) {
  for (double f : {1.0, 0.5}) {
    const std::string tag = "U=" + std::to_string(U) + " dt=" + std::to_string(1e-3 * f);
    SCOPED_TRACE(tag);
    const Balance b = run_balance(U, f);
    ASSERT_FALSE(::testing::Test::HasFailure());
    EXPECT_GT(b.w_shear, 0.0);
    EXPECT_LT(b.end_fraction, 0.01) << "|e_residual| / w_walls at the end";
    EXPECT_LT(b.worst_fraction, 0.01) << "max |e_residual| / w_walls once w_walls >= " << b.floor;
    EXPECT_LT(b.shear_fraction, 0.01) << "residual of the shear phase / its wall work";
    std::cout << "[ measured ] " << tag << ": w_walls " << b.w_end << ", e_residual " << b.res_end
              << ", end fraction " << b.end_fraction << ", worst fraction (w_walls >= " << b.floor << ") "
              << b.worst_fraction << "; at shear start w " << b.w_at_shear << " residual " << b.res_at_shear
              << "; shear phase only: w " << b.w_shear << ", fraction " << b.shear_fraction << "\n";
    const std::string key = std::string(U > 1 ? "U5" : "U0.05") + (f < 1 ? "_dt_half" : "_dt");
    ::testing::Test::RecordProperty(key + "_end_fraction", std::to_string(b.end_fraction));
    ::testing::Test::RecordProperty(key + "_worst_fraction", std::to_string(b.worst_fraction));
    ::testing::Test::RecordProperty(key + "_shear_fraction", std::to_string(b.shear_fraction));
  }
}

}  // namespace

// docs/model.md "Energy": the residual is the integrator's error and must stay small: below 1%
// of the wall work, at the end and at every step once the wall work is above the floor.
TEST(EnergyBalance, PaperCaseUEquals5ResidualBelowOnePercent) { check_balance(5.0); }

TEST(EnergyBalance, PaperCaseUEquals005ResidualBelowOnePercent) { check_balance(0.05); }

// What bounds the residual: from one resting packing (copied into fresh worlds at dt,
// dt/2 and dt/4, so all three start alike, without tangential histories) shear for 0.5
// time units at U = 5. An integrator (or quadrature) error of order p scales as dt^p, a
// bookkeeping error per unit of work not at all: the ratio of the residuals of dt and
// dt/2 is 2^p. The measured order must round to 1 (p in [0.75, 1.25]); over 0.5 time
// units the three runs stay close (their wall work agrees to ~0.1%).
TEST(EnergyBalance, ShearResidualIsFirstOrderInTheTimeStep) {
  TestWorld& src = shared_world(0);
  dem_protocol_def q = dem_default_protocol_def();
  prepare_sheared(src, dem_default_params(), q, 0);
  ASSERT_FALSE(HasFatalFailure());
  double res[3], ww[3];
  const double fs[3] = {1.0, 0.5, 0.25};
  for (int k = 0; k < 3; ++k) {
    dem_params p = dem_default_params();
    p.dt *= fs[k];
    TestWorld& tw = shared_world(1);
    copy_packing(src, tw, p);
    ASSERT_FALSE(HasFatalFailure());
    ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, q.shear_speed, 0.0), DEM_OK);
    ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_TOP, -q.shear_speed, 0.0), DEM_OK);
    step(tw, uint32_t(std::llround(0.5 / p.dt)));
    ASSERT_FALSE(HasFatalFailure());
    const dem_ledger l = ledger_of(tw);
    res[k] = l.e_residual;
    ww[k] = l.w_walls;
    std::cout << "[ measured ] restart at dt " << p.dt << ": w_walls " << ww[k] << ", e_residual " << res[k]
              << " (" << res[k] / ww[k] << ")\n";
  }
  for (int k = 0; k < 2; ++k) {
    ASSERT_GT(res[k + 1], 0.0);
    const double order = std::log2(res[k] / res[k + 1]);
    EXPECT_GE(order, 0.75) << "dt " << fs[k] << " vs " << fs[k + 1];
    EXPECT_LE(order, 1.25) << "dt " << fs[k] << " vs " << fs[k + 1];
    RecordProperty("residual_order_" + std::to_string(k), std::to_string(order));
  }
}

// The wall work of a step is the work of the wall's force over the wall's motion. During
// compaction the walls have no belt speed, so the work of step n is
//   sum_w F_w . (p_w(n) - p_w(n-1)) n_w
// (F_w the force of wall w on the discs at the force pass, -(fx, fy) of dem_get_wall), which
// is dt F_w . u_w while a wall moves at u_w. In the step that brings a wall onto its
// target it moves less than u_w dt (the last move is clamped): the work must be that of
// the actual move. Tolerance (round-off): after n steps a wall's position carries the
// rounding of n additions, up to n eps |p| (|p| <= 20); a target can therefore shorten
// a move by that much, and a move read as a difference of positions is off by 2 eps |p|:
// sum_w |F_w| (n + 2) eps 20, plus a few eps of the work itself. A clamped move that is
// credited a full u dt is off by |F| u dt: ~1e6 times more at n = 3000.
TEST(EnergyLedger, WallWorkIsTheWorkOverTheWallsMotionUpToTheCompactionTarget) {
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  const dem_protocol_def q = dem_default_protocol_def();
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  double pos[DEM_WALL_COUNT];
  for (int k = 0; k < DEM_WALL_COUNT; ++k) pos[k] = wall(tw, dem_wall(k)).position;
  int checked = 0;
  while (dem_world_phase(tw) == DEM_PHASE_COMPACT) {
    step(tw, 1);
    ASSERT_FALSE(HasFatalFailure());
    const double n = double(stats(tw).step);
    double work = 0, fsum = 0, wsum = 0;
    for (int k = 0; k < DEM_WALL_COUNT; ++k) {
      const dem_wall_state s = wall(tw, dem_wall(k));
      const bool vertical = k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT;
      const double f_on_discs = vertical ? -s.fx : -s.fy;
      work += f_on_discs * (s.position - pos[k]);
      wsum += std::fabs(f_on_discs * (s.position - pos[k]));
      fsum += std::fabs(f_on_discs);
      pos[k] = s.position;
    }
    const dem_ledger l = ledger_of(tw);
    const double tol = fsum * (n + 2) * kEps * 20.0 + 8 * kEps * wsum + 1e-300;
    EXPECT_NEAR(l.step_w_walls, work, tol)
        << "step " << stats(tw).step << " (phase " << dem_phase_str(dem_world_phase(tw)) << ")";
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

// ---- 7. The ledger restarts when a disc is added ----------------------------------------
// A disc added to a sheared packing (in its largest void, so it touches nothing, with a
// velocity so that it carries kinetic energy): from then on the ledger reports start_step
// = the step of the addition, zero cumulative terms, and e_initial = the energy of the
// state then (kinetic of all discs + elastic of all contacts); stepping on, the start
// stays there and the cumulative terms are the sums of the increments since.
TEST(EnergyLedger, RestartsWhenADiscIsAdded) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 300);
  ASSERT_FALSE(HasFatalFailure());
  const dem_params p = params_of(tw);
  const dem_ledger before = ledger_of(tw);
  ASSERT_GT(before.w_walls, 0.0);
  ASSERT_GT(before.d_viscous, 0.0);
  const uint64_t now = stats(tw).step;
  ASSERT_LT(before.start_step, now);

  // The point of largest clearance (distance to the nearest disc surface or wall line).
  const std::vector<dem_disc_state> d = discs_of(tw);
  const double x0 = wall(tw, DEM_WALL_LEFT).position, x1 = wall(tw, DEM_WALL_RIGHT).position;
  const double y0 = wall(tw, DEM_WALL_BOTTOM).position, y1 = wall(tw, DEM_WALL_TOP).position;
  // A grid of spacing 0.05, then one of 0.005 around the best point.
  auto clearance = [&](double x, double y) {
    double c = std::fmin(std::fmin(x - x0, x1 - x), std::fmin(y - y0, y1 - y));
    for (const dem_disc_state& s : d) c = std::fmin(c, std::hypot(x - s.x, y - s.y) - s.r);
    return c;
  };
  double best = -1, bx = 0, by = 0;
  for (double x = x0 + 0.05; x < x1; x += 0.05)
    for (double y = y0 + 0.05; y < y1; y += 0.05)
      if (clearance(x, y) > best) {
        best = clearance(x, y);
        bx = x;
        by = y;
      }
  const double cx = bx, cy = by;
  for (double x = cx - 0.05; x <= cx + 0.05; x += 0.005)
    for (double y = cy - 0.05; y <= cy + 0.05; y += 0.005)
      if (clearance(x, y) > best) {
        best = clearance(x, y);
        bx = x;
        by = y;
      }
  ASSERT_GT(best, 0.05) << "no void in the packing";
  // Half the clearance: the neighbours move ~|v| dt per step, far less than best/2.
  const double rn = best / 2, vn = 0.3;
  dem_disc_def nd = disc_def(bx, by, rn, rn * rn);  // the discs' density
  nd.vx = vn;
  const double K_before = kinetic_of(d);
  double E_el = 0;
  for (const dem_contact& c : contacts(tw)) E_el += contact_energy(p, c);
  add(tw, nd);

  const dem_ledger at = ledger_of(tw);
  EXPECT_EQ(at.start_step, now);
  EXPECT_EQ(at.w_walls, 0.0);
  EXPECT_EQ(at.d_friction_dd, 0.0);
  EXPECT_EQ(at.d_friction_dw, 0.0);
  EXPECT_EQ(at.d_viscous, 0.0);
  EXPECT_EQ(at.step_w_walls, 0.0);
  // The energy then: the old discs' kinetic energy, the new disc's m v^2/2 (exact: the
  // disc was added with it), the contacts' elastic energy; sums of ~200 positive terms.
  const double E_then = K_before + 0.5 * nd.m * vn * vn + E_el;
  EXPECT_NEAR(at.e_initial, E_then, 1e-12 * E_then);
  EXPECT_NEAR(at.e_initial, at.e_kinetic + at.e_elastic, 1e-12 * E_then);
  EXPECT_NEAR(at.e_residual, 0.0, 1e-12 * E_then);

  // Step on: the ledger starts at the first step after the addition (same state) and
  // stays started. Cumulative = sum of the increments since (n terms: n eps of the sum
  // of magnitudes).
  double sw = 0, sww = 0, sdd = 0, sdw = 0, sv = 0;
  const int n = 50;
  for (int k = 1; k <= n; ++k) {
    step(tw, 1);
    ASSERT_FALSE(HasFatalFailure());
    const dem_ledger l = ledger_of(tw);
    ASSERT_EQ(l.start_step, now) << "step " << k;
    // Measured again at the start (after the pair list is rebuilt with the new disc: the
    // same terms, summed in another order).
    ASSERT_NEAR(l.e_initial, at.e_initial, 1e-12 * E_then) << "step " << k;
    sw += l.step_w_walls;
    sww += std::fabs(l.step_w_walls);
    sdd += l.step_d_friction_dd;
    sdw += l.step_d_friction_dw;
    sv += l.step_d_viscous;
  }
  const dem_ledger l = ledger_of(tw);
  EXPECT_NEAR(l.w_walls, sw, 2 * n * kEps * sww);
  EXPECT_NEAR(l.d_friction_dd, sdd, 2 * n * kEps * sdd);
  EXPECT_NEAR(l.d_friction_dw, sdw, 2 * n * kEps * sdw);
  EXPECT_NEAR(l.d_viscous, sv, 2 * n * kEps * sv);
  EXPECT_GT(sv, 0.0);
  // Restarted: 50 steps of shear do far less work than the 300 + preparation before.
  EXPECT_LT(std::fabs(l.w_walls), 0.5 * before.w_walls);
  EXPECT_EQ(dem_disc_count(tw), uint32_t(d.size() + 1));
  std::cout << "[ measured ] ledger restart: disc r " << rn << " added at step " << now << " (" << bx << ", " << by
            << "); e_initial " << at.e_initial << ", w_walls before " << before.w_walls << ", after " << n
            << " steps " << l.w_walls << "\n";
}
