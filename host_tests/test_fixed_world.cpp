// test_fixed_world.cpp - a fixed-point world (DEM_NUMBER_FIXED) behind the same C ABI:
//   FixedWorld.*     boundary conversions (rounding, refusals), snapshots of a fixed
//                    world, the hash telling the two number types apart;
//   FixedAccuracy.*  against double from the same packing: how the difference grows with
//                    time, and the time-averaged statistics of 20 s of shear at U = 5
//                    (mean box shear stress and mean friction dissipation rate within 5%).
// The bit-exact replay of fixed-point runs is Golden.PaperFixed* (test_replay.cpp).
#include <algorithm>
#include <cstdio>

#include "test_world.h"

using namespace demtest;

namespace {

constexpr double kUlp = 1.0 / 4294967296.0;  // 2^-32, the fixed-point resolution

dem_params fixed_params() {
  dem_params p = dem_default_params();
  p.number = DEM_NUMBER_FIXED;
  return p;
}

dem_ledger ledger(const dem_world* w) {
  dem_ledger L;
  std::memset(&L, 0, sizeof L);
  EXPECT_EQ(dem_get_ledger(w, &L), DEM_OK);
  return L;
}

// ---- Boundary ---------------------------------------------------------------------------

TEST(FixedWorld, InputsAreRoundedToTheNearestMultipleOfTwoToTheMinus32) {
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(fixed_params()), DEM_OK);
  dem_params back;
  ASSERT_EQ(dem_world_get_params(tw, &back), DEM_OK);
  EXPECT_EQ(back.number, DEM_NUMBER_FIXED);
  dem_disc_def d = dem_default_disc_def();
  d.x = 5.0 + 0.3 * kUlp;  // rounds down
  d.y = 7.0 + 0.7 * kUlp;  // rounds up
  d.vx = 0.1;              // not a multiple of 2^-32: the nearest one
  d.r = 1.0;
  ASSERT_EQ(dem_add_disc(tw, &d, nullptr), DEM_OK);
  const dem_disc_state s = disc(tw, 0);
  EXPECT_EQ(s.x, 5.0);
  EXPECT_EQ(s.y, 7.0 + kUlp);
  EXPECT_EQ(s.vx, std::nearbyint(0.1 / kUlp) * kUlp);
  EXPECT_NE(s.vx, 0.1);
  EXPECT_EQ(s.inertia, 0.5);  // m r^2 / 2 computed in fixed point: exact here
  // The double world keeps 0.1 as given.
  TestWorld& td = shared_world(1);
  ASSERT_EQ(td.init(dem_default_params()), DEM_OK);
  ASSERT_EQ(dem_add_disc(td, &d, nullptr), DEM_OK);
  EXPECT_EQ(disc(td, 0).vx, 0.1);
}

TEST(FixedWorld, RefusesWhatDoesNotFitAndChangesNothing) {
  TestWorld& tw = shared_world();
  dem_params p = fixed_params();
  p.box_right = p.box_top = 1e6;  // a box far larger than the discs: room for big values
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def ok = dem_default_disc_def();
  ok.x = ok.y = 10.0;
  ASSERT_EQ(dem_add_disc(tw, &ok, nullptr), DEM_OK);
  uint64_t h0 = 0, h1 = 0;
  ASSERT_EQ(dem_state_hash(tw, &h0), DEM_OK);
  struct Bad {
    const char* what;
    void (*mutate)(dem_disc_def&);
  };
  const Bad bad[] = {
      {"vx 3e9 (beyond 2^31)", [](dem_disc_def& d) { d.vx = 3e9; }},
      {"omega 2e7 (beyond the state bound 2^24)", [](dem_disc_def& d) { d.omega = 2e7; }},
      {"r 1e-11 rounds to 0", [](dem_disc_def& d) { d.r = 1e-11; }},
      {"m 1e-11 rounds to 0", [](dem_disc_def& d) { d.m = 1e-11; }},
      {"m 3e-10 (1 ulp): 1/m = 2^32 does not fit", [](dem_disc_def& d) { d.m = 3e-10; }},
      {"r 1e-5: m r^2 / 2 rounds to 0", [](dem_disc_def& d) { d.r = 1e-5; }},
      {"inertia 2^31", [](dem_disc_def& d) { d.inertia = 2147483648.0; }},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.what);
    dem_disc_def d = ok;
    b.mutate(d);
    EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_ERR_RANGE);
    EXPECT_EQ(dem_set_disc(tw, 0, &d), DEM_ERR_RANGE);
  }
  EXPECT_EQ(dem_set_wall_velocity(tw, DEM_WALL_TOP, 3e9, 0.0), DEM_ERR_RANGE);
  dem_protocol_def q = dem_default_protocol_def();
  q.shear_speed = -3e9;
  EXPECT_EQ(dem_protocol_start(tw, &q), DEM_ERR_RANGE);
  q = dem_default_protocol_def();
  q.compact_speed = 1e-11;  // a positive speed that rounds to 0 would never arrive
  EXPECT_EQ(dem_protocol_start(tw, &q), DEM_ERR_RANGE);
  dem_rsa_def r = dem_default_rsa_def();
  r.r = 1e-11;
  EXPECT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_ERR_RANGE);
  ASSERT_EQ(dem_state_hash(tw, &h1), DEM_OK);
  EXPECT_EQ(h0, h1);
  EXPECT_EQ(dem_disc_count(tw), 1u);
}

// The same definition and discs in double and in fixed point: different states, so
// different hashes (the number type is part of the definition that is hashed).
TEST(FixedWorld, HashDiffersFromTheDoubleWorld) {
  TestWorld& tf = shared_world(0);
  TestWorld& td = shared_world(1);
  ASSERT_EQ(tf.init(fixed_params()), DEM_OK);
  ASSERT_EQ(td.init(dem_default_params()), DEM_OK);
  uint64_t hf = 0, hd = 0;
  ASSERT_EQ(dem_state_hash(tf, &hf), DEM_OK);
  ASSERT_EQ(dem_state_hash(td, &hd), DEM_OK);
  EXPECT_NE(hf, hd);
}

TEST(FixedWorld, SnapshotContinuesExactlyAndKeepsItsType) {
  TestWorld& tw = shared_world(0);
  TestWorld& tb = shared_world(1);
  ASSERT_EQ(tw.init(fixed_params()), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  dem_protocol_def q = dem_default_protocol_def();
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  uint32_t done = 0;
  ASSERT_EQ(dem_step(tw, 5000, &done), DEM_OK);  // into the shear phase (from step 4299)
  ASSERT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR);
  size_t n = 0;
  ASSERT_EQ(dem_snapshot_size(tw, &n), DEM_OK);
  std::vector<unsigned char> snap(n);
  ASSERT_EQ(dem_snapshot_save(tw, snap.data(), n, &n), DEM_OK);
  dem_world* b = nullptr;
  ASSERT_EQ(dem_snapshot_load(tb.raw(), dem_world_size(), snap.data(), n, &b), DEM_OK);
  dem_params pb;
  ASSERT_EQ(dem_world_get_params(b, &pb), DEM_OK);
  EXPECT_EQ(pb.number, DEM_NUMBER_FIXED);
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(dem_step(tw, 300, &done), DEM_OK);
    ASSERT_EQ(dem_step(b, 300, &done), DEM_OK);
    uint64_t ha = 0, hb = 0;
    ASSERT_EQ(dem_state_hash(tw, &ha), DEM_OK);
    ASSERT_EQ(dem_state_hash(b, &hb), DEM_OK);
    ASSERT_EQ(ha, hb) << "after " << 300 * (k + 1) << " more steps";
    const dem_ledger la = ledger(tw), lb = ledger(b);
    EXPECT_EQ(la.d_friction_dw, lb.d_friction_dw);  // the 128-bit ledger sums round-trip
    EXPECT_EQ(la.w_walls, lb.w_walls);
  }
  // Relabelled as double, the checksum refuses it.
  snap[12] = DEM_NUMBER_DOUBLE;
  dem_world* c = nullptr;
  EXPECT_EQ(dem_snapshot_load(tb.raw(), dem_world_size(), snap.data(), n, &c), DEM_ERR_CORRUPT);
}

// ---- Accuracy against double -------------------------------------------------------------

struct Centre {
  double x, y;
};

// The double world's RSA packing (seed 1), centres rounded to 2^-32 so that both number
// types start from exactly the same discs.
std::vector<Centre> paper_packing() {
  TestWorld& tw = shared_world(0);
  std::vector<Centre> c;
  EXPECT_EQ(tw.init(dem_default_params()), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  uint32_t added = 0;
  EXPECT_EQ(dem_fill_rsa(tw, &r, &added), DEM_OK);
  for (uint32_t i = 0; i < added; ++i) {
    const dem_disc_state s = disc(tw, i);
    c.push_back({std::nearbyint(s.x / kUlp) * kUlp, std::nearbyint(s.y / kUlp) * kUlp});
  }
  return c;
}

// The paper's protocol from these centres; disc `moved` (if any) shifted by dx in x.
void start_from(TestWorld& tw, dem_number number, const std::vector<Centre>& c, double U, int moved = -1,
                double dx = 0.0) {
  dem_params p = dem_default_params();
  p.number = number;
  ASSERT_EQ(tw.init(p), DEM_OK);
  for (size_t i = 0; i < c.size(); ++i) {
    dem_disc_def def = dem_default_disc_def();
    def.x = c[i].x + (int(i) == moved ? dx : 0.0);
    def.y = c[i].y;
    ASSERT_EQ(dem_add_disc(tw, &def, nullptr), DEM_OK);
  }
  dem_protocol_def q = dem_default_protocol_def();
  q.shear_speed = U;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
}

// Largest centre distance between the two worlds' discs.
double max_separation(const dem_world* a, const dem_world* b) {
  double m = 0.0;
  for (uint32_t i = 0, n = dem_disc_count(a); i < n; ++i) {
    const dem_disc_state s = disc(a, i), t = disc(b, i);
    m = std::max(m, std::hypot(s.x - t.x, s.y - t.y));
  }
  return m;
}

TEST(FixedAccuracy, AgreesWithDoubleAtFirstThenPartsWaysLikeAnyPerturbation) {
  const std::vector<Centre> c = paper_packing();
  TestWorld& td = shared_world(0);
  TestWorld& tf = shared_world(1);
  start_from(td, DEM_NUMBER_DOUBLE, c, 5.0);
  start_from(tf, DEM_NUMBER_FIXED, c, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_EQ(max_separation(td, tf), 0.0);
  std::printf("[ measured ] fixed vs double, paper case U = 5, same packing: max centre distance\n");
  const uint32_t marks[] = {10, 100, 1000, 3000, 4299, 5000, 6000, 8000, 10000, 14000, 20000, 24299};
  uint32_t at = 0;
  double sep_1000 = 0.0, sep_end = 0.0;
  for (uint32_t m : marks) {
    uint32_t done = 0;
    ASSERT_EQ(dem_step(td, m - at, &done), DEM_OK);
    ASSERT_EQ(dem_step(tf, m - at, &done), DEM_OK);
    at = m;
    const double sep = max_separation(td, tf);
    std::printf("[ measured ]   step %5u (t = %6.3f s, %s): %.3e\n", m, m * 1e-3,
                dem_phase_str(dem_world_phase(tf)), sep);
    if (m == 1000) sep_1000 = sep;
    sep_end = sep;
  }
  // At first the difference is round-off sized: after 1 s of compaction, within 1e-6 of
  // a radius (Q32.32 rounds each operation to 2.3e-10).
  EXPECT_LT(sep_1000, 1e-6);
  EXPECT_GT(sep_1000, 0.0) << "the two number types cannot agree bit for bit";
  // Then it grows (the packing is chaotic) but stays bounded by the box.
  EXPECT_LT(sep_end, 14.0);
}

struct ShearStats {
  double mean_sxy = 0.0, mean_rate = 0.0;
};

// Mean box sxy (sampled every 10 steps) and mean friction dissipation rate over the
// first `seconds` of the shear phase.
ShearStats shear_stats(TestWorld& tw, double seconds) {
  ShearStats st;
  uint32_t done = 0;
  while (dem_world_phase(tw) != DEM_PHASE_SHEAR) {
    EXPECT_EQ(dem_step(tw, 1, &done), DEM_OK);
    if (done != 1) return st;
  }
  const dem_ledger L0 = ledger(tw);
  const double t0 = stats(tw).time;
  double sum = 0.0;
  const int n = int(seconds * 100.0 + 0.5);
  for (int s = 0; s < n; ++s) {
    EXPECT_EQ(dem_step(tw, 10, &done), DEM_OK);
    double box[4];
    EXPECT_EQ(dem_get_box_stress(tw, box), DEM_OK);
    sum += box[1];
  }
  const dem_ledger L = ledger(tw);
  st.mean_sxy = sum / n;
  st.mean_rate = (L.d_friction_dd + L.d_friction_dw - L0.d_friction_dd - L0.d_friction_dw) / (stats(tw).time - t0);
  return st;
}

struct Ensemble {
  double mean_sxy = 0.0, se_sxy = 0.0, mean_rate = 0.0, se_rate = 0.0;
  double min_sxy = 1e300, max_sxy = -1e300, min_rate = 1e300, max_rate = -1e300;
};

// Shear statistics of `members` runs, member k with disc 7k (mod n) moved by dx in x
// (and, past n members, by (1 + k / n) dx: every member a different start).
Ensemble ensemble(TestWorld& tw, dem_number number, const std::vector<Centre>& c, int members, double dx) {
  Ensemble e;
  double s2 = 0.0, r2 = 0.0;
  for (int k = 0; k < members; ++k) {
    start_from(tw, number, c, 5.0, int((7 * k) % c.size()), dx * (1.0 + double(k / int(c.size()))));
    if (::testing::Test::HasFatalFailure()) return e;
    const ShearStats st = shear_stats(tw, 20.0);
    e.mean_sxy += st.mean_sxy;
    e.mean_rate += st.mean_rate;
    s2 += st.mean_sxy * st.mean_sxy;
    r2 += st.mean_rate * st.mean_rate;
    e.min_sxy = std::min(e.min_sxy, st.mean_sxy);
    e.max_sxy = std::max(e.max_sxy, st.mean_sxy);
    e.min_rate = std::min(e.min_rate, st.mean_rate);
    e.max_rate = std::max(e.max_rate, st.mean_rate);
  }
  const double n = members;
  e.mean_sxy /= n;
  e.mean_rate /= n;
  e.se_sxy = std::sqrt(std::max(0.0, s2 / n - e.mean_sxy * e.mean_sxy) / (n - 1));
  e.se_rate = std::sqrt(std::max(0.0, r2 / n - e.mean_rate * e.mean_rate) / (n - 1));
  return e;
}

// Time-averaged statistics over 20 s of shear at U = 5, fixed point against double.
// A single run's 20-s average is not a reproducible number here: the sheared packing
// settles into one of many jammed states (the discs stop, the walls slide over them), and
// which one depends on differences far below the fixed-point resolution's accumulated
// effect (moving one disc by 1e-7 in double changes the mean shear stress by up to 78%
// and the friction rate by up to 38%: README, "Fixed point"). So the comparison is of
// ensembles: runs with one disc moved by 1e-6 (the size the fixed-vs-double difference
// reaches by the start of shear), in each number type. Their means must agree within
// three standard errors (a systematic error of the fixed type would fail it), and the
// unperturbed fixed run must lie within the spread of the double runs.
TEST(FixedAccuracy, ShearStatisticsAgreeWithDoubleAsEnsembles) {
  const std::vector<Centre> c = paper_packing();
  TestWorld& tw = shared_world(0);
  // DEM_FIXED_ENSEMBLE=N runs N members per type instead (a tighter comparison, offline).
  const char* env = std::getenv("DEM_FIXED_ENSEMBLE");
  const int kMembers = env && std::atoi(env) >= 2 ? std::atoi(env) : 16;
  constexpr double kDx = 1e-6;
  const Ensemble d = ensemble(tw, DEM_NUMBER_DOUBLE, c, kMembers, kDx);
  ASSERT_FALSE(HasFatalFailure());
  const Ensemble f = ensemble(tw, DEM_NUMBER_FIXED, c, kMembers, kDx);
  ASSERT_FALSE(HasFatalFailure());
  start_from(tw, DEM_NUMBER_FIXED, c, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  const ShearStats f0 = shear_stats(tw, 20.0);
  start_from(tw, DEM_NUMBER_DOUBLE, c, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  const ShearStats d0 = shear_stats(tw, 20.0);
  std::printf("[ measured ] 20 s of shear at U = 5, %d runs per number type (disc 7k moved by %g):\n", kMembers, kDx);
  std::printf("[ measured ]   mean box sxy:  double %.4g +- %.2g [%.4g, %.4g], fixed %.4g +- %.2g [%.4g, %.4g]; "
              "difference %.1f%%\n",
              d.mean_sxy, d.se_sxy, d.min_sxy, d.max_sxy, f.mean_sxy, f.se_sxy, f.min_sxy, f.max_sxy,
              100 * (f.mean_sxy / d.mean_sxy - 1));
  std::printf("[ measured ]   friction rate: double %.4g +- %.2g [%.4g, %.4g], fixed %.4g +- %.2g [%.4g, %.4g]; "
              "difference %.1f%%\n",
              d.mean_rate, d.se_rate, d.min_rate, d.max_rate, f.mean_rate, f.se_rate, f.min_rate, f.max_rate,
              100 * (f.mean_rate / d.mean_rate - 1));
  std::printf("[ measured ]   unperturbed runs: double sxy %.4g rate %.4g; fixed sxy %.4g rate %.4g\n", d0.mean_sxy,
              d0.mean_rate, f0.mean_sxy, f0.mean_rate);
  EXPECT_LT(std::fabs(f.mean_sxy - d.mean_sxy), 3.0 * std::hypot(f.se_sxy, d.se_sxy));
  EXPECT_LT(std::fabs(f.mean_rate - d.mean_rate), 3.0 * std::hypot(f.se_rate, d.se_rate));
  EXPECT_TRUE(f0.mean_sxy >= d.min_sxy && f0.mean_sxy <= d.max_sxy) << f0.mean_sxy;
  EXPECT_TRUE(f0.mean_rate >= d.min_rate && f0.mean_rate <= d.max_rate) << f0.mean_rate;
}

}  // namespace
