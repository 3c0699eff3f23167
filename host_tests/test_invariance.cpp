// test_invariance.cpp - results that must not depend on implementation parameters:
// the grid cell size, the near-pair skin, how the steps are grouped into dem_step calls,
// and repeated runs (determinism). Every comparison is bitwise over all observable
// state except the pair bookkeeping (n_pairs, n_rebuilds, and the params themselves).
#include "test_world.h"

using namespace demtest;

namespace {

// RSA, fast protocol (compact at 5, rest at most 1 time unit), then `shear` steps.
Snapshot run_case(const dem_params& p, uint32_t shear) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, p, fast_protocol(), shear);
  if (::testing::Test::HasFatalFailure()) return Snapshot();
  Snapshot s = take_snapshot(tw);
  EXPECT_EQ(s.phase, DEM_PHASE_SHEAR);
  EXPECT_GT(s.count, 40u);
  EXPECT_GT(s.st.n_contacts, 0u);
  return s;
}

void expect_same(const Snapshot& a, const Snapshot& b, const char* what) {
  EXPECT_EQ(diff(a, b, /*pair_bookkeeping=*/false), "") << what;
}

}  // namespace

TEST(Invariance, FourWallBoxDoesNotDependOnCellSizeOrSkin) {
  dem_params base = dem_default_params();
  base.cell_size = 0.0;
  Snapshot a = run_case(base, 1000);
  ASSERT_FALSE(HasFatalFailure());
  Snapshot again = run_case(base, 1000);
  expect_same(a, again, "same parameters, second run (determinism)");

  dem_params p = base;
  p.cell_size = 5.0;
  Snapshot b = run_case(p, 1000);
  expect_same(a, b, "cell_size 5");

  p = base;
  p.cell_size = 2.6;
  expect_same(a, run_case(p, 1000), "cell_size 2.6");

  p = base;
  p.skin = 0.05;
  Snapshot c = run_case(p, 1000);
  expect_same(a, c, "skin 0.05");
  p.skin = 0.6;
  Snapshot d = run_case(p, 1000);
  expect_same(a, d, "skin 0.6");
  // The variants did exercise different pair lists: a smaller skin holds fewer near
  // pairs (pairs closer than r_i + r_j + skin) and rebuilds at least as often.
  EXPECT_LT(c.st.n_pairs, d.st.n_pairs);
  EXPECT_GE(c.st.n_rebuilds, d.st.n_rebuilds);
}

TEST(Invariance, PeriodicBoxDoesNotDependOnCellSizeOrSkin) {
  dem_params base = periodic_params();
  base.cell_size = 0.0;
  Snapshot a = run_case(base, 1000);
  ASSERT_FALSE(HasFatalFailure());
  dem_params p = base;
  p.cell_size = 5.0;  // 14 / 5: the grid must cope with a period that is no multiple
  expect_same(a, run_case(p, 1000), "periodic, cell_size 5");
  p = base;
  p.cell_size = 3.5;
  expect_same(a, run_case(p, 1000), "periodic, cell_size 3.5");
  p = base;
  p.skin = 0.6;
  expect_same(a, run_case(p, 1000), "periodic, skin 0.6");
  p = base;
  p.skin = 0.05;
  expect_same(a, run_case(p, 1000), "periodic, skin 0.05");
}

// dem_step(w, n) is n times dem_step(w, 1), including across protocol phase changes.
TEST(Invariance, OneCallOrManyCallsGiveTheSameSteps) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  dem_rsa_def r = dem_default_rsa_def();
  dem_protocol_def q = fast_protocol();
  const uint32_t N = 3000;  // compaction takes 600 steps, rest <= 1000: phases change inside

  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  uint32_t done = 0;
  ASSERT_EQ(dem_step(tw, N, &done), DEM_OK);
  EXPECT_EQ(done, N);
  Snapshot one = take_snapshot(tw);
  EXPECT_EQ(one.phase, DEM_PHASE_SHEAR);

  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  for (uint32_t k = 0; k < N;) {
    const uint32_t n = (k % 7) + 1 < N - k ? (k % 7) + 1 : N - k;  // irregular chunks
    ASSERT_EQ(dem_step(tw, n, &done), DEM_OK);
    ASSERT_EQ(done, n);
    k += n;
  }
  Snapshot many = take_snapshot(tw);
  EXPECT_EQ(diff(one, many), "");
  EXPECT_EQ(one.st.step, uint64_t(N));
}

// ---- Rechecks of the near-pair list (kernel/neighbor.cpp, list_recheck) ------------------
namespace {

// 7 x 11 discs of radius 1.000001 on a triangular lattice of spacing 2 (overlaps 2e-6), rows
// from y = y0, in the periodic box of period 14 (7 columns tile it), all moving at (vx,
// vy), no damping: a packing that moves as one body (its rows drift apart only slowly).
Snapshot run_moving_lattice(double skin, double vx, double vy, double y0, uint32_t steps,
                            uint32_t* max_wall_contacts) {
  TestWorld& tw = shared_world();
  dem_params p = periodic_params();
  p.cv = 0.0;
  p.cv_rot = 0.0;
  p.skin = skin;
  EXPECT_EQ(tw.init(p), DEM_OK);
  for (int row = 0; row < 11; ++row) {
    for (int col = 0; col < 7; ++col) {
      dem_disc_def d = dem_default_disc_def();
      d.r = 1.000001;
      d.x = std::fmod(1.0 + 2.0 * col + (row % 2), 14.0);  // in [0, 14)
      d.y = y0 + row * std::sqrt(3.0);
      d.vx = vx;
      d.vy = vy;
      EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_OK);
    }
  }
  *max_wall_contacts = 0;
  for (uint32_t k = 0; k < steps; k += 50) {
    uint32_t done = 0;
    EXPECT_EQ(dem_step(tw, 50, &done), DEM_OK);
    const uint32_t nw = stats(tw).n_wall_contacts;
    if (nw > *max_wall_contacts) *max_wall_contacts = nw;
  }
  return take_snapshot(tw);
}

}  // namespace

// The travel bound runs out every 0.1 / (4 dt) = 25 steps, which without rechecks is a
// rebuild each time (80 in 2000 steps). The neighbours' displacements stay nearly equal,
// so the rechecks keep the list until the largest displacement nears the bound for discs
// of cells two apart (about 1.2 here): a few rebuilds. The results are those of the skins
// 0.05 and 0.6, which rebuild at other steps.
TEST(Invariance, RechecksKeepTheListOfAPackingMovingAsOneBody) {
  uint32_t nw = 0;
  const Snapshot a = run_moving_lattice(0.2, 4.0, 0.0, 6.0, 2000, &nw);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_EQ(a.st.step, 2000u);
  // Each row's 7 contacts hold (a row is balanced); the rows' 140 push them slowly apart.
  EXPECT_GE(a.st.n_contacts, 77u);
  EXPECT_GE(a.st.n_rechecks, 40u);
  EXPECT_LE(a.st.n_rebuilds, 12u) << "rechecks " << a.st.n_rechecks;
  EXPECT_GE(a.st.n_rebuilds, 4u);   // the largest displacement (8) does force rebuilds
  EXPECT_EQ(nw, 0u);
  expect_same(a, run_moving_lattice(0.05, 4.0, 0.0, 6.0, 2000, &nw), "skin 0.05");
  expect_same(a, run_moving_lattice(0.6, 4.0, 0.0, 6.0, 2000, &nw), "skin 0.6");
}

// The same packing moving up and sideways into the top wall: the discs outside the
// near-wall list approach it, and a recheck must rebuild before they can reach it (a disc
// that touched the wall unlisted would feel no force: the skins would part).
TEST(Invariance, RechecksRebuildBeforeADiscReachesAWall) {
  uint32_t nw = 0, nw2 = 0;
  const Snapshot a = run_moving_lattice(0.2, 3.0, 5.0, 4.0, 2000, &nw);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_GT(nw, 0u);  // it did reach the wall
  EXPECT_GE(a.st.n_rechecks, 10u);
  expect_same(a, run_moving_lattice(0.05, 3.0, 5.0, 4.0, 2000, &nw2), "skin 0.05");
  EXPECT_EQ(nw, nw2);
  expect_same(a, run_moving_lattice(0.6, 3.0, 5.0, 4.0, 2000, &nw2), "skin 0.6");
  EXPECT_EQ(nw, nw2);
}
