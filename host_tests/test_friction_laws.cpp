// test_friction_laws.cpp - the friction laws of eq (9) (dem_friction_law): the sliding
// force of each against its formula on a disc dragged by a belt, the static_kinetic
// memory (drop to the kinetic level, re-stick on reversal), the rate law's stability
// stop (DEM_ERR_TIMESTEP) and the dt it names, and the energy ledger of each law.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem.h"
#include "test_world.h"

namespace {

using namespace demtest;

const dem_rsa_def kRsa = dem_default_rsa_def();

// A heavy disc (it barely moves) pressed 0.1 into the bottom wall, the belt at U.
struct Rig {
  dem_params p;
  double U;
};

void make_rig(TestWorld& tw, const Rig& r) {
  ASSERT_EQ(tw.init(r.p), DEM_OK);
  add(tw, disc_def(10.0, 0.9, 1.0, 1e6));
  ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, r.U, 0.0), DEM_OK);
}

struct Seen {
  dem_contact c;
  double vt;  // slip rate of the disc against the belt at the contact, as the kernel has it
};

Seen step_rig(TestWorld& tw, double U) {
  step(tw, 1);
  const std::vector<dem_contact> cs = contacts(tw);
  EXPECT_EQ(cs.size(), 1u);
  Seen s{};
  if (cs.size() != 1) return s;
  s.c = cs[0];
  const dem_disc_state d = disc(tw, 0);
  s.vt = (d.vx - U) + d.omega * d.r;  // bottom wall: t = (1, 0)
  return s;
}

dem_params rig_params(dem_friction_law law) {
  dem_params p = undamped_params();
  p.disc.ck = 1e-3;  // cap ck fn = 1 at h = 0.1; the first trial is cs U dt
  p.disc.friction_law = law;
  return p;
}

TEST(FrictionLaw, RateCappedSlidesAtCkFnTimesTheSlipRateOverV0) {
  for (const double U : {0.3, 2.0}) {  // below and above v0: proportional, then capped
    Rig r{rig_params(DEM_FRICTION_RATE_CAPPED), U};
    r.p.disc.v0 = 1.0;
    TestWorld& tw = shared_world();
    make_rig(tw, r);
    for (int n = 1; n <= 10; ++n) {
      const Seen s = step_rig(tw, U);
      ASSERT_EQ(s.c.sliding, 1) << "U " << U << " step " << n;
      const double cap = r.p.disc.ck * s.c.fn;
      const double want = -(s.vt > 0 ? 1.0 : -1.0) * cap * std::fmin(1.0, std::fabs(s.vt) / r.p.disc.v0);
      EXPECT_NEAR(s.c.fs, want, 8 * kEps * cap) << "U " << U << " step " << n;
      EXPECT_LE(std::fabs(s.c.fs), cap * (1 + 2 * kEps));
      if (U < 1.0) {  // far below the cap at slow slip
        EXPECT_LT(std::fabs(s.c.fs), 0.5 * cap);
      }
    }
  }
}

TEST(FrictionLaw, RateSlidesAsADashpotOfCkCsHOverV0) {
  Rig r{rig_params(DEM_FRICTION_RATE), 0.3};
  r.p.disc.v0 = 2.0;
  TestWorld& tw = shared_world();
  make_rig(tw, r);
  for (int n = 1; n <= 10; ++n) {
    const Seen s = step_rig(tw, r.U);
    ASSERT_EQ(s.c.sliding, 1) << "step " << n;
    const double want = -(r.p.disc.ck * r.p.disc.cs / r.p.disc.v0) * s.c.overlap * s.vt;
    EXPECT_NEAR(s.c.fs, want, 16 * kEps * std::fabs(want)) << "step " << n;
  }
}

// Static 0.01, kinetic 0.005: the spring builds up to ck fn = 10, the contact slides at
// ck_kinetic fn = 5 and goes on sliding there; the belt reversed, the trial force falls
// below the kinetic level and the contact sticks again; then it slides the other way.
TEST(FrictionLaw, StaticKineticDropsToTheKineticLevelAndResticksOnReversal) {
  dem_params p = rig_params(DEM_FRICTION_STATIC_KINETIC);
  p.disc.ck = 0.01;
  p.disc.ck_kinetic = 0.005;
  double U = 0.01;  // cs U dt = 0.1 per step
  TestWorld& tw = shared_world();
  make_rig(tw, Rig{p, U});
  int first_slide = -1, restick = -1, slide_back = -1;
  for (int n = 1; n <= 400; ++n) {
    if (n == 150) {
      U = -U;
      ASSERT_EQ(dem_protocol_stop(tw), DEM_OK);
      ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, U, 0.0), DEM_OK);
    }
    const Seen s = step_rig(tw, U);
    const double stat = p.disc.ck * s.c.fn, kin = p.disc.ck_kinetic * s.c.fn;
    if (s.c.sliding) {
      EXPECT_NEAR(std::fabs(s.c.fs), kin, 4 * kEps * kin) << "step " << n << ": slides at the kinetic level";
      if (first_slide < 0) first_slide = n;
      if (restick > 0 && slide_back < 0) slide_back = n;
    } else {
      EXPECT_LE(std::fabs(s.c.fs), stat * (1 + 4 * kEps)) << "step " << n;
      if (first_slide > 0 && restick < 0) restick = n;
    }
    if (n < 150 && first_slide > 0 && n > first_slide) {
      EXPECT_EQ(s.c.sliding, 1) << "step " << n << ": goes on sliding";
    }
  }
  EXPECT_GT(first_slide, 90);   // the spring reached ck fn = 10 (0.1 a step) first
  EXPECT_LT(first_slide, 110);
  EXPECT_EQ(restick, 150);      // the first reversed step re-sticks
  EXPECT_GT(slide_back, 250);   // from +5 to -10 at 0.1 a step: 150 steps
}

// A packing compacted with the rate law at the paper's dt: the overlaps grow past the
// dashpot's limit c dt / m_eff = 2, and the run stops there with the contact named,
// before it blows up; at the dt it names for any overlap up to a radius, it runs.
TEST(FrictionLaw, RateStopsAtItsStabilityLimitAndRunsAtTheDtItNames) {
  dem_params p = dem_default_params();
  p.disc.friction_law = DEM_FRICTION_RATE;
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &kRsa, nullptr), DEM_OK);
  dem_protocol_def q = dem_default_protocol_def();
  q.shear_speed = 0.05;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  uint32_t done = 0;
  const dem_status s = dem_step(tw, 20000, &done);
  ASSERT_EQ(s, DEM_ERR_TIMESTEP);
  dem_halt h;
  ASSERT_EQ(dem_get_halt(tw, &h), DEM_OK);
  EXPECT_EQ(h.status, DEM_ERR_TIMESTEP);
  EXPECT_EQ(h.step, stats(tw).step);
  EXPECT_EQ(h.kind, DEM_CONTACT_DISC);
  EXPECT_LT(h.i, h.j);
  EXPECT_GT(h.ratio, 2.0);
  EXPECT_LT(h.ratio, 2.1);  // caught as it crossed, not after
  // Unit discs, radius lever: m_eff = 1/6, c = ck cs h / v0 = 5000 h.
  EXPECT_NEAR(h.dt_max, 2.0 / (5000.0 * h.overlap * 6.0), 1e-12);
  EXPECT_LT(h.dt_max, p.dt);
  EXPECT_NEAR(h.dt_max_radius, 2.0 / (5000.0 * 1.0 * 6.0), 1e-15);
  bool named = false;  // the contact is one the iterator lists, with that overlap
  for (const dem_contact& c : contacts(tw))
    if (c.kind == DEM_CONTACT_DISC && c.i == h.i && c.j == h.j) named = std::fabs(c.overlap - h.overlap) < 1e-12;
  EXPECT_TRUE(named);
  EXPECT_EQ(dem_step(tw, 1, &done), DEM_ERR_TIMESTEP);  // halted
  EXPECT_EQ(done, 0u);
  // At the named dt it runs through consolidation, rest and 2 s of shear.
  p.dt = h.dt_max_radius;
  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &kRsa, nullptr), DEM_OK);
  q.compact_speed = 3.0;
  q.rest_max_time = 1.0;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  const uint32_t n = static_cast<uint32_t>(6.0 / p.dt);
  ASSERT_EQ(dem_step(tw, n, &done), DEM_OK);
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR);
  EXPECT_EQ(stats(tw).warnings & DEM_WARN_DEEP_OVERLAP, 0u);
}

// The ledger closes for every law: over 5 s of shear at U = 0.5 of the paper's packing the
// residual stays a small part of the friction dissipated.
TEST(FrictionLaw, LedgerClosesForEveryLaw) {
  for (const dem_friction_law law :
       {DEM_FRICTION_COULOMB, DEM_FRICTION_RATE_CAPPED, DEM_FRICTION_STATIC_KINETIC, DEM_FRICTION_RATE}) {
    dem_params p = dem_default_params();
    p.disc.friction_law = law;
    if (law == DEM_FRICTION_RATE) p.dt = 5e-5;
    TestWorld& tw = shared_world();
    ASSERT_EQ(tw.init(p), DEM_OK);
    ASSERT_EQ(dem_fill_rsa(tw, &kRsa, nullptr), DEM_OK);
    dem_protocol_def q = fast_protocol();
    q.shear_speed = 0.5;
    ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
    uint32_t done = 0;
    while (dem_world_phase(tw) != DEM_PHASE_SHEAR) ASSERT_EQ(dem_step(tw, 100, &done), DEM_OK);
    dem_ledger a, b;
    ASSERT_EQ(dem_get_ledger(tw, &a), DEM_OK);
    ASSERT_EQ(dem_step(tw, static_cast<uint32_t>(5.0 / p.dt), &done), DEM_OK);
    ASSERT_EQ(dem_get_ledger(tw, &b), DEM_OK);
    const double friction = (b.d_friction_dd + b.d_friction_dw) - (a.d_friction_dd + a.d_friction_dw);
    const double residual = b.e_residual - a.e_residual;
    EXPECT_GT(friction, 100.0) << law;
    EXPECT_LT(std::fabs(residual), 2e-3 * friction) << "law " << law << ": residual " << residual << " of "
                                                     << friction;
    std::printf("[ measured ] friction law %d: 5 s of shear at U = 0.5, residual %.3g of friction %.4g (%.2g)\n", law,
                residual, friction, residual / friction);
  }
}

}  // namespace
