// test_drives.cpp - the shear phase's drives beyond the paper's belts (dem_protocol_def):
// the spring-pulled top belt, the top wall under a normal stress, the glued (rough)
// belts; their equations of motion step by step, the load they hold, their state in the
// hash and the snapshot (exact resume), and the ledger.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem.h"
#include "test_world.h"

namespace {

using namespace demtest;

const dem_rsa_def kRsa = dem_default_rsa_def();

// The paper's packing, consolidated, and the first step of shear with protocol q.
void sheared(TestWorld& tw, const dem_params& p, dem_protocol_def q) {
  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &kRsa, nullptr), DEM_OK);
  q.compact_speed = 5.0;
  q.rest_max_time = 1.0;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  uint32_t done = 0;
  while (dem_world_phase(tw) != DEM_PHASE_SHEAR) ASSERT_EQ(dem_step(tw, 1, &done), DEM_OK);
}

dem_drive_state drive(const dem_world* w) {
  dem_drive_state d;
  EXPECT_EQ(dem_get_drive(w, &d), DEM_OK);
  return d;
}

// The belt's equation of motion, step by step: m (u_next - u) = (F_spring + F_x) dt with
// F_spring = k (x_point - x_belt) + c (-U - u) the spring's force (as reported) and F_x
// the discs' force on the wall; the belt moves by u dt.
TEST(Drives, SpringDrivenBeltFollowsItsEquationOfMotion) {
  const dem_params p = dem_default_params();
  dem_protocol_def q = dem_default_protocol_def();
  q.drive = DEM_DRIVE_SPRING;
  q.shear_speed = 0.05;
  q.k_drive = 2e3;
  q.c_drive = 30.0;
  TestWorld& tw = shared_world();
  sheared(tw, p, q);
  double max_stretch = 0.0, min_u = 0.0, max_u = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const dem_drive_state a = drive(tw);
    const dem_wall_state wa = wall(tw, DEM_WALL_TOP);
    const double want = q.k_drive * (a.spring_end - a.belt_travel) + q.c_drive * (-q.shear_speed - a.belt_velocity);
    if (n > 0) {
      ASSERT_NEAR(a.spring_force, want, 1e-9 * (std::fabs(want) + 1.0)) << "step " << n;
    }
    EXPECT_EQ(a.spring_stretch, a.spring_end - a.belt_travel);
    step(tw, 1);
    const dem_drive_state b = drive(tw);
    if (n > 0) {
      const double du = b.belt_velocity - a.belt_velocity;
      const double f = a.spring_force + wa.fx;
      ASSERT_NEAR(a.wall_mass * du, f * p.dt, 1e-9 * (std::fabs(f) * p.dt + 1e-9)) << "step " << n;
    }
    ASSERT_NEAR(b.belt_travel - a.belt_travel, b.belt_velocity * p.dt, 1e-15);
    ASSERT_NEAR(b.spring_end - a.spring_end, -q.shear_speed * p.dt, 1e-15);
    EXPECT_EQ(wall(tw, DEM_WALL_TOP).position, wa.position);  // the line stays
    max_stretch = std::fmax(max_stretch, std::fabs(b.spring_stretch));
    min_u = std::fmin(min_u, b.belt_velocity);
    max_u = std::fmax(max_u, b.belt_velocity);
  }
  EXPECT_EQ(drive(tw).wall_mass, q.wall_mass);
  // Not vacuous: the spring loaded up and the belt moved, at times faster than the driver.
  EXPECT_GT(max_stretch, 0.1);
  EXPECT_LT(min_u, -q.shear_speed);
}

// Stress confinement: the top wall's equation of motion, and the load it holds on
// average, within 1 % over 20 s of shear, while the packing dilates.
TEST(Drives, StressConfinedWallHoldsTheNormalLoad) {
  const dem_params p = dem_default_params();
  dem_protocol_def q = dem_default_protocol_def();
  q.confine = DEM_CONFINE_STRESS;
  q.shear_speed = 0.5;
  q.p_normal = 400.0;
  q.c_normal = 50.0;
  TestWorld& tw = shared_world();
  sheared(tw, p, q);
  const double y0 = wall(tw, DEM_WALL_TOP).position;
  const double width = wall(tw, DEM_WALL_RIGHT).position - wall(tw, DEM_WALL_LEFT).position;
  double sum = 0.0, ymin = y0, ymax = y0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const dem_drive_state a = drive(tw);
    const dem_wall_state wa = wall(tw, DEM_WALL_TOP);
    if (k > 0) {
      EXPECT_EQ(a.normal_load, -q.p_normal * width);
    }
    step(tw, 1);
    const dem_drive_state b = drive(tw);
    const dem_wall_state wb = wall(tw, DEM_WALL_TOP);
    if (k > 0) {
      const double f = wa.fy + a.normal_load - q.c_normal * a.wall_velocity;
      ASSERT_NEAR(a.wall_mass * (b.wall_velocity - a.wall_velocity), f * p.dt, 1e-9 * (std::fabs(f) * p.dt + 1e-9));
    }
    ASSERT_NEAR(wb.position - wa.position, b.wall_velocity * p.dt, 1e-13);
    sum += wb.fy;
    ymin = std::fmin(ymin, wb.position);
    ymax = std::fmax(ymax, wb.position);
  }
  const double mean = sum / n, load = q.p_normal * width;
  EXPECT_NEAR(mean, load, 0.01 * load) << "mean force of the discs on the top wall against the load";
  EXPECT_GT(ymax - ymin, 0.05);  // the wall moved: dilation and compaction under shear
  std::printf("[ measured ] stress confinement: mean normal force %.6g against the load %.6g (%.2g), top wall in [%.4g, %.4g]\n",
              mean, load, mean / load - 1.0, ymin, ymax);
}

// Glued belts: every glued disc moves with its belt (velocity equal, no rotation); none of
// their wall contacts is listed or slides; in periodic x they stay glued; with side walls
// none comes within a diameter of one (released there) and no overlap grows beyond a
// radius (the crushing of a free disc between a glued one and a side wall).
TEST(Drives, GluedDiscsMoveWithTheirBelt) {
  for (const int periodic : {1, 0}) {
    SCOPED_TRACE(periodic ? "periodic x" : "four walls");
    dem_params p = dem_default_params();
    dem_protocol_def q = dem_default_protocol_def();
    if (periodic) {
      p.periodic_x = 1;
      p.box_right = 14.0;
      p.box_top = 400.0 / 14.0;
    }
    q.wall_rough = DEM_WALL_GLUED;
    q.shear_speed = periodic ? 2.0 : 0.5;
    q.drive = DEM_DRIVE_SPRING;
    TestWorld& tw = shared_world();
    sheared(tw, p, q);
    dem_drive_state d = drive(tw);
    EXPECT_GE(d.n_glued_bottom, 1u);
    EXPECT_GE(d.n_glued_top, 1u);
    EXPECT_GE(d.n_glued_bottom + d.n_glued_top, 4u);
    EXPECT_EQ(d.wall_mass > q.wall_mass, true);  // the top belt carries its glued discs
    for (int block = 0; block < 40; ++block) {
      step(tw, 500);
      d = drive(tw);
      const dem_wall_state bot = wall(tw, DEM_WALL_BOTTOM), top = wall(tw, DEM_WALL_TOP);
      // A disc is glued when it moves exactly as a belt and does not turn.
      auto glued = [&](uint32_t i) {
        const dem_disc_state s = disc(tw, i);
        return s.omega == 0.0 && ((s.vx == bot.ux && s.vy == bot.uy) || (s.vx == top.ux && s.vy == top.uy));
      };
      uint32_t seen = 0;
      for (uint32_t i = 0; i < dem_disc_count(tw); ++i) seen += glued(i) ? 1u : 0u;
      // Their wall contacts are part of the belt: none is listed (so none slides).
      for (const dem_contact& c : contacts(tw))
        if (c.kind == DEM_CONTACT_WALL) {
          EXPECT_FALSE(glued(c.i)) << "glued disc " << c.i << " listed on wall " << c.j;
        }
      EXPECT_GE(seen, d.n_glued_bottom + d.n_glued_top) << "every glued disc at its belt's velocity";
    }
    EXPECT_EQ(stats(tw).warnings & DEM_WARN_DEEP_OVERLAP, 0u);
    if (periodic) {
      EXPECT_EQ(d.n_released, 0u);
    }
    else EXPECT_GT(d.n_released, 0u);  // 10 length units of belt travel in a 14-wide box
  }
}

// Each drive is in the state hash and the snapshot: a snapshot taken mid-shear resumes to
// the very same hashes; the drives change the hash (against the paper's belts).
TEST(Drives, InTheHashAndTheSnapshot) {
  dem_params p = dem_default_params();
  dem_protocol_def q = dem_default_protocol_def();
  q.shear_speed = 0.5;
  TestWorld& a = shared_world(0);
  TestWorld& b = shared_world(1);
  sheared(a, p, q);
  step(a, 10);
  uint64_t h_paper = 0;
  ASSERT_EQ(dem_state_hash(a, &h_paper), DEM_OK);
  struct Variant {
    const char* name;
    void (*set)(dem_protocol_def&);
  };
  const Variant variants[] = {
      {"spring", [](dem_protocol_def& d) { d.drive = DEM_DRIVE_SPRING; }},
      {"stress", [](dem_protocol_def& d) { d.confine = DEM_CONFINE_STRESS; }},
      {"glued", [](dem_protocol_def& d) { d.wall_rough = DEM_WALL_GLUED; }},
      {"all", [](dem_protocol_def& d) {
         d.drive = DEM_DRIVE_SPRING;
         d.confine = DEM_CONFINE_STRESS;
         d.wall_rough = DEM_WALL_GLUED;
       }},
  };
  for (const Variant& v : variants) {
    SCOPED_TRACE(v.name);
    dem_protocol_def qv = q;
    v.set(qv);
    sheared(a, p, qv);
    step(a, 10);
    uint64_t h = 0;
    ASSERT_EQ(dem_state_hash(a, &h), DEM_OK);
    EXPECT_NE(h, h_paper);
    step(a, 2000);
    size_t size = 0;
    ASSERT_EQ(dem_snapshot_size(a, &size), DEM_OK);
    std::vector<unsigned char> snap(size);
    ASSERT_EQ(dem_snapshot_save(a, snap.data(), size, nullptr), DEM_OK);
    dem_world* c = nullptr;
    ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), snap.data(), size, &c), DEM_OK);
    for (int k = 0; k < 30; ++k) {
      step(a, 100);
      step(c, 100);
      uint64_t ha = 0, hc = 0;
      ASSERT_EQ(dem_state_hash(a, &ha), DEM_OK);
      ASSERT_EQ(dem_state_hash(c, &hc), DEM_OK);
      ASSERT_EQ(ha, hc) << "block " << k;
    }
    const dem_drive_state da = drive(a), dc = drive(c);
    EXPECT_EQ(da.belt_travel, dc.belt_travel);
    EXPECT_EQ(da.wall_velocity, dc.wall_velocity);
    EXPECT_EQ(da.n_glued_bottom + da.n_glued_top, dc.n_glued_bottom + dc.n_glued_top);
  }
}

// The ledger with the top wall as a body and with glued discs: residual a small part of
// the friction over 10 s of shear.
TEST(Drives, LedgerCloses) {
  struct Case {
    const char* name;
    dem_drive drive;
    dem_confine confine;
    dem_wall_rough rough;
    double tol;
  };
  const Case cases[] = {{"spring", DEM_DRIVE_SPRING, DEM_CONFINE_VOLUME, DEM_WALL_SMOOTH, 3e-3},
                        {"stress", DEM_DRIVE_VELOCITY, DEM_CONFINE_STRESS, DEM_WALL_SMOOTH, 1e-2},
                        {"glued", DEM_DRIVE_VELOCITY, DEM_CONFINE_VOLUME, DEM_WALL_GLUED, 3e-3}};
  for (const Case& k : cases) {
    dem_protocol_def q = dem_default_protocol_def();
    q.drive = k.drive;
    q.confine = k.confine;
    q.wall_rough = k.rough;
    q.shear_speed = 0.5;
    TestWorld& tw = shared_world();
    sheared(tw, dem_default_params(), q);
    step(tw, 1);
    dem_ledger a, b;
    ASSERT_EQ(dem_get_ledger(tw, &a), DEM_OK);
    step(tw, 10000);
    ASSERT_EQ(dem_get_ledger(tw, &b), DEM_OK);
    const double friction = (b.d_friction_dd + b.d_friction_dw) - (a.d_friction_dd + a.d_friction_dw);
    const double residual = b.e_residual - a.e_residual;
    EXPECT_GT(friction, 100.0) << k.name;
    EXPECT_LT(std::fabs(residual), k.tol * friction) << k.name << ": residual " << residual << " of " << friction;
    std::printf("[ measured ] %s: 10 s of shear at U = 0.5, ledger residual %.3g of friction %.4g (%.2g)\n", k.name,
                residual, friction, residual / friction);
  }
}

}  // namespace
