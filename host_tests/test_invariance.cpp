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
