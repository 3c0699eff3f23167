// test_preparation.cpp - random sequential addition (docs/model.md experiment 1) and the
// consolidation protocol (experiments 2-3: compact, rest, shear).
#include <algorithm>
#include <set>

#include "test_world.h"

using namespace demtest;

namespace {

// The checks every RSA result must pass: discs of the requested kind, at rest, inside
// the box, overlapping no other disc, numbered in space order (bands of height 2r from
// the bottom, left to right within a band).
void check_rsa_result(const dem_world* w, uint32_t first, const dem_rsa_def& def, double left,
                      double right, double bottom, double top) {
  const uint32_t n = dem_disc_count(w);
  std::vector<dem_disc_state> d;
  for (uint32_t i = 0; i < n; ++i) d.push_back(disc(w, i));
  for (uint32_t i = first; i < n; ++i) {
    const dem_disc_state& s = d[i];
    EXPECT_EQ(s.r, def.r);
    EXPECT_EQ(s.m, def.m);
    EXPECT_EQ(s.inertia, def.inertia == 0 ? 0.5 * def.m * def.r * def.r : def.inertia);
    EXPECT_EQ(s.vx, 0.0);
    EXPECT_EQ(s.vy, 0.0);
    EXPECT_EQ(s.omega, 0.0);
    // Inside: the throw overlaps no side, i.e. r <= x - left and r <= right - x. The
    // kernel may evaluate the distance with one rounding more or less (1 ulp of 20).
    const double slack = 4 * kEps * std::max(std::fabs(right), std::fabs(top));
    EXPECT_GE(s.x - left, s.r - slack) << "disc " << i;
    EXPECT_GE(right - s.x, s.r - slack) << "disc " << i;
    EXPECT_GE(s.y - bottom, s.r - slack) << "disc " << i;
    EXPECT_GE(top - s.y, s.r - slack) << "disc " << i;
    // No overlap with any other disc (earlier, existing or later): d >= r_i + r_j.
    for (uint32_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = d[j].x - s.x, dy = d[j].y - s.y;
      const double dist = std::sqrt(dx * dx + dy * dy);
      EXPECT_GE(dist, (s.r + d[j].r) * (1 - 4 * kEps)) << "discs " << i << " and " << j;
    }
    // Space order.
    if (i > first) {
      const dem_disc_state& p = d[i - 1];
      const double band_p = std::floor((p.y - bottom) / (2 * def.r));
      const double band_s = std::floor((s.y - bottom) / (2 * def.r));
      EXPECT_LE(band_p, band_s) << "discs " << i - 1 << ", " << i << " not in band order";
      if (band_p == band_s) {
        EXPECT_LT(p.x, s.x) << "discs " << i - 1 << ", " << i << " not left to right";
      }
    }
  }
}

}  // namespace

// docs/model.md: over 200 seeds the procedure gives 58.4 discs on average (sd 2.4). The mean
// of 50 seeds has a standard error 2.4/sqrt(50) = 0.34; [56, 61] is about +-7 of them.
TEST(Rsa, FiftySeedsInThePapersBox) {
  TestWorld& tw = shared_world();
  dem_rsa_def def = dem_default_rsa_def();
  ASSERT_EQ(def.max_failures, 1000u);
  double sum = 0;
  std::set<double> first_x;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    dem_params p = dem_default_params();
    p.seed = seed;
    ASSERT_EQ(tw.init(p), DEM_OK);
    uint32_t added = 0;
    ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
    EXPECT_EQ(added, dem_disc_count(tw));
    EXPECT_EQ(stats(tw).n_discs, added);
    EXPECT_GT(added, 40u);
    EXPECT_LT(added, 80u);
    sum += added;
    check_rsa_result(tw, 0, def, 0, 20, 0, 20);
    if (added) first_x.insert(disc(tw, 0).x);
  }
  const double mean = sum / 50;
  EXPECT_GE(mean, 56.0);
  EXPECT_LE(mean, 61.0);
  EXPECT_GT(first_x.size(), 40u) << "seeds do not change the result";
}

TEST(Rsa, SameSeedSameDiscs) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.seed = 7;
  dem_rsa_def def = dem_default_rsa_def();
  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &def, nullptr), DEM_OK);
  Snapshot a = take_snapshot(tw);
  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &def, nullptr), DEM_OK);
  Snapshot b = take_snapshot(tw);
  EXPECT_EQ(diff(a, b), "");
  EXPECT_GT(a.count, 40u);
}

TEST(Rsa, MaxDiscsStopsTheFill) {
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
  dem_rsa_def def = dem_default_rsa_def();
  def.max_discs = 10;
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  EXPECT_EQ(added, 10u);
  EXPECT_EQ(dem_disc_count(tw), 10u);
  check_rsa_result(tw, 0, def, 0, 20, 0, 20);
}

// RSA appends to existing discs and avoids them; other radius, mass and inertia.
TEST(Rsa, AvoidsExistingDiscsAndHonoursTheDefinition) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.box_left = -3;
  p.box_right = 11;
  p.box_bottom = 2;
  p.box_top = 16;
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(4.0, 9.0, 4.0, 5.0));
  dem_disc_def small = disc_def(-2.0, 15.0, 0.5);
  add(tw, small);
  dem_rsa_def def = dem_default_rsa_def();
  def.r = 0.7;
  def.m = 2.0;
  def.inertia = 0.3;
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  EXPECT_GT(added, 20u);
  EXPECT_EQ(dem_disc_count(tw), added + 2);
  check_rsa_result(tw, 2, def, p.box_left, p.box_right, p.box_bottom, p.box_top);
  dem_disc_state big = disc(tw, 0);
  EXPECT_EQ(big.x, 4.0);
  EXPECT_EQ(big.r, 4.0);
}

// ---- Consolidation ----------------------------------------------------------------------------
// RSA, then the default protocol: the walls move in at 1 per unit time until [3,17]^2
// (3 units: 3000 steps of 1e-3), hold until at rest, then shear at U = 5.
TEST(Consolidation, CompactRestThenShearInThePapersBox) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  const uint32_t n = dem_disc_count(tw);
  dem_protocol_def q = dem_default_protocol_def();
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_IDLE);
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_COMPACT);
  EXPECT_EQ(stats(tw).phase, DEM_PHASE_COMPACT);
  // While a protocol drives the walls, the caller may not.
  for (int k = 0; k < DEM_WALL_COUNT; ++k)
    EXPECT_EQ(dem_set_wall_velocity(tw, dem_wall(k), 0.0, 0.0), DEM_ERR_STATE);

  dem_phase last = DEM_PHASE_COMPACT;
  uint64_t rest_start = 0, shear_start = 0;
  bool saw_rest = false;
  for (uint64_t k = 1; k <= 60000 && last != DEM_PHASE_SHEAR; ++k) {
    step(tw, 1);
    if (HasFatalFailure()) return;
    const dem_phase ph = dem_world_phase(tw);
    ASSERT_GE(int(ph), int(last)) << "phases go compact -> rest -> shear";
    const dem_wall_state L = wall(tw, DEM_WALL_LEFT), R = wall(tw, DEM_WALL_RIGHT),
                         B = wall(tw, DEM_WALL_BOTTOM), T = wall(tw, DEM_WALL_TOP);
    if (ph == DEM_PHASE_COMPACT) {
      // Walls move in at compact_speed, never past the target.
      if (k < 2990) {
        EXPECT_NEAR(L.position, k * p.dt * q.compact_speed, 2 * k * kEps * 20) << "step " << k;
        EXPECT_NEAR(T.position, 20 - k * p.dt * q.compact_speed, 2 * k * kEps * 20);
        EXPECT_EQ(L.ux, q.compact_speed);
        EXPECT_EQ(R.ux, -q.compact_speed);
        EXPECT_EQ(B.uy, q.compact_speed);
        EXPECT_EQ(T.uy, -q.compact_speed);
      }
      EXPECT_LE(L.position, 3.0);
      EXPECT_GE(R.position, 17.0);
      EXPECT_LE(B.position, 3.0);
      EXPECT_GE(T.position, 17.0);
    }
    if (ph == DEM_PHASE_REST) {
      if (!saw_rest) {
        saw_rest = true;
        rest_start = stats(tw).step;
        // "Step at which the current phase began": the step that ended the previous phase
        // or the first step of this one (the header does not say which).
        EXPECT_GE(dem_phase_start_step(tw) + 1, rest_start);
        EXPECT_LE(dem_phase_start_step(tw), rest_start + 1);
        // 3 units at 1 per unit time: 3000 steps (one more if the last one snaps).
        EXPECT_GE(rest_start, 2999u);
        EXPECT_LE(rest_start, 3001u);
      }
      EXPECT_EQ(L.position, 3.0);
      EXPECT_EQ(R.position, 17.0);
      EXPECT_EQ(B.position, 3.0);
      EXPECT_EQ(T.position, 17.0);
      for (const dem_wall_state& w : {L, R, B, T}) {
        EXPECT_EQ(w.ux, 0.0);
        EXPECT_EQ(w.uy, 0.0);
      }
    }
    if (ph == DEM_PHASE_SHEAR) {
      dem_stats st = stats(tw);
      shear_start = st.step;
      EXPECT_TRUE(saw_rest);
      EXPECT_GE(dem_phase_start_step(tw) + 1, shear_start);
      EXPECT_LE(dem_phase_start_step(tw), shear_start + 1);
      EXPECT_EQ(L.position, 3.0);
      EXPECT_EQ(R.position, 17.0);
      EXPECT_EQ(B.position, 3.0);
      EXPECT_EQ(T.position, 17.0);
      EXPECT_EQ(B.ux, q.shear_speed);
      EXPECT_EQ(T.ux, -q.shear_speed);
      EXPECT_EQ(L.ux, 0.0);
      EXPECT_EQ(R.ux, 0.0);
      for (const dem_wall_state& w : {L, R, B, T}) EXPECT_EQ(w.uy, 0.0);
      EXPECT_EQ(st.warnings & DEM_WARN_REST_TIMEOUT, 0u) << "rest ended on the time limit";
      EXPECT_EQ(st.warnings, 0u);
      EXPECT_LT(st.max_speed, q.rest_speed);
      EXPECT_LE((shear_start - rest_start) * p.dt, q.rest_max_time + p.dt);
      double ms = 0;
      for (uint32_t i = 0; i < n; ++i) {
        dem_disc_state s = disc(tw, i);
        EXPECT_GT(s.x, 3.0) << "disc " << i;
        EXPECT_LT(s.x, 17.0) << "disc " << i;
        EXPECT_GT(s.y, 3.0) << "disc " << i;
        EXPECT_LT(s.y, 17.0) << "disc " << i;
        ms = std::max({ms, std::sqrt(s.vx * s.vx + s.vy * s.vy), std::fabs(s.omega) * s.r});
      }
      EXPECT_NEAR(st.max_speed, ms, 4 * kEps * ms);
      EXPECT_LT(ms, q.rest_speed);
    }
    last = ph;
  }
  ASSERT_EQ(last, DEM_PHASE_SHEAR);
  EXPECT_GT(shear_start, rest_start);
  // The shear goes on: the box keeps its size and the belts drive the packing.
  step(tw, 500);
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR);
  EXPECT_EQ(wall(tw, DEM_WALL_TOP).position, 17.0);
  EXPECT_EQ(wall(tw, DEM_WALL_RIGHT).position, 17.0);
  EXPECT_GT(stats(tw).max_speed, q.rest_speed);
}

// rest_max_time = 0 skips the rest: with nothing to consolidate the shear starts at once
// (the belts act from the first step's forces, as LAMMPS's fix wall/gran shear does: the
// LAMMPS export's check relies on it), and after a consolidation it starts on the step
// the walls reach the target, with no rest-timeout warning.
TEST(Consolidation, NoRestPhaseWhenRestMaxTimeIsZero) {
  TestWorld& tw = shared_world();
  const dem_params p = dem_default_params();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def d = dem_default_disc_def();
  d.x = 10;
  d.y = 0.99;  // pressed onto the bottom belt
  ASSERT_EQ(dem_add_disc(tw, &d, nullptr), DEM_OK);
  dem_protocol_def q = dem_default_protocol_def();
  q.target_width = q.target_height = 20;  // the box as it is
  q.rest_max_time = 0;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR);
  EXPECT_EQ(wall(tw, DEM_WALL_BOTTOM).ux, q.shear_speed);
  step(tw, 1);
  // The belt dragged the disc at the first step's forces: its velocity after the second
  // kick points along +x.
  step(tw, 1);
  EXPECT_GT(disc(tw, 0).vx, 0.0);
  EXPECT_EQ(stats(tw).warnings & DEM_WARN_REST_TIMEOUT, 0u);

  // Glued belts need a force pass to know which discs touch them: one step of rest,
  // then the shear with the disc glued, no warning.
  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_add_disc(tw, &d, nullptr), DEM_OK);
  q.wall_rough = DEM_WALL_GLUED;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_REST);
  step(tw, 1);
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR);
  dem_drive_state ds;
  ASSERT_EQ(dem_get_drive(tw, &ds), DEM_OK);
  EXPECT_EQ(ds.n_glued_bottom, 1u);
  EXPECT_EQ(stats(tw).warnings & DEM_WARN_REST_TIMEOUT, 0u);

  // With a consolidation: compact, then shear on the step the walls stop.
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  q = dem_default_protocol_def();
  q.rest_max_time = 0;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  uint64_t k = 0;
  while (dem_world_phase(tw) == DEM_PHASE_COMPACT && k < 10000) {
    step(tw, 1);
    ++k;
    if (HasFatalFailure()) return;
  }
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR) << "compact went straight to shear";
  EXPECT_EQ(wall(tw, DEM_WALL_TOP).position, 17.0);
  EXPECT_GE(k, 2999u);
  EXPECT_LE(k, 3001u);
  EXPECT_EQ(stats(tw).warnings & DEM_WARN_REST_TIMEOUT, 0u);
}

// Periodic x: only the bottom and top walls move; the left and right are absent.
TEST(Consolidation, PeriodicMovesOnlyBottomAndTop) {
  TestWorld& tw = shared_world();
  dem_params p = periodic_params();
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &r, &added), DEM_OK);
  EXPECT_GT(added, 40u);
  // Inside [0, 14) in x, clear of the bottom and top walls, and no overlap with any
  // disc, also across the seam (minimum image).
  std::vector<dem_disc_state> d;
  for (uint32_t i = 0; i < added; ++i) d.push_back(disc(tw, i));
  for (uint32_t i = 0; i < added; ++i) {
    EXPECT_GE(d[i].x, 0.0);
    EXPECT_LT(d[i].x, 14.0);
    EXPECT_GE(d[i].y - p.box_bottom, d[i].r - 4 * kEps * 30);
    EXPECT_GE(p.box_top - d[i].y, d[i].r - 4 * kEps * 30);
    for (uint32_t j = i + 1; j < added; ++j) {
      double dx = d[j].x - d[i].x;
      if (dx > 7) dx -= 14;
      if (dx < -7) dx += 14;
      const double dy = d[j].y - d[i].y;
      EXPECT_GE(std::sqrt(dx * dx + dy * dy), (d[i].r + d[j].r) * (1 - 4 * kEps))
          << "discs " << i << ", " << j;
    }
  }
  dem_protocol_def q = fast_protocol();
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  EXPECT_EQ(wall(tw, DEM_WALL_LEFT).present, 0);
  EXPECT_EQ(wall(tw, DEM_WALL_RIGHT).present, 0);
  const double centre = (p.box_bottom + p.box_top) / 2;
  step(tw, 10);
  EXPECT_EQ(wall(tw, DEM_WALL_BOTTOM).uy, q.compact_speed);
  EXPECT_EQ(wall(tw, DEM_WALL_TOP).uy, -q.compact_speed);
  EXPECT_EQ(wall(tw, DEM_WALL_LEFT).ux, 0.0);
  EXPECT_EQ(wall(tw, DEM_WALL_RIGHT).ux, 0.0);
  ASSERT_TRUE(step_until_phase(tw, DEM_PHASE_SHEAR, 100000));
  dem_wall_state B = wall(tw, DEM_WALL_BOTTOM), T = wall(tw, DEM_WALL_TOP);
  EXPECT_NEAR(T.position - B.position, q.target_height, 8 * kEps * 30);
  EXPECT_NEAR((T.position + B.position) / 2, centre, 8 * kEps * 30);
  EXPECT_EQ(B.ux, q.shear_speed);
  EXPECT_EQ(T.ux, -q.shear_speed);
  for (uint32_t i = 0; i < added; ++i) {
    dem_disc_state s = disc(tw, i);
    EXPECT_GE(s.x, 0.0);
    EXPECT_LT(s.x, 14.0);
    EXPECT_GT(s.y, B.position);
    EXPECT_LT(s.y, T.position);
  }
}
