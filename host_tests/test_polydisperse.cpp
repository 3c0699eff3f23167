// test_polydisperse.cpp - random sequential addition with a radius table
// (dem_rsa_def.radii: polydisperse discs) and masses from a density.
#include <algorithm>
#include <map>
#include <set>

#include "test_world.h"

using namespace demtest;

namespace {

constexpr double kPi = 3.141592653589793;

// Every disc from `first` on: a radius of the table, mass and inertia from the definition,
// inside the box, overlapping no disc, numbered in bands of height 2 r_max.
void check_table_fill(const dem_world* w, uint32_t first, const dem_rsa_def& def, const dem_params& p) {
  const std::set<double> table(def.radii, def.radii + def.n_radii);
  const double r_max = *table.rbegin();
  const uint32_t n = dem_disc_count(w);
  std::vector<dem_disc_state> d;
  for (uint32_t i = 0; i < n; ++i) d.push_back(disc(w, i));
  for (uint32_t i = first; i < n; ++i) {
    const dem_disc_state& s = d[i];
    EXPECT_TRUE(table.count(s.r)) << "disc " << i << " radius " << s.r << " is not in the table";
    const double m = def.density > 0 ? def.density * kPi * s.r * s.r : def.m;
    EXPECT_DOUBLE_EQ(s.m, m) << "disc " << i;
    EXPECT_DOUBLE_EQ(s.inertia, 0.5 * m * s.r * s.r) << "disc " << i;
    const double slack = 1e-12;
    EXPECT_GE(s.x - p.box_left, s.r - slack);
    EXPECT_GE(p.box_right - s.x, s.r - slack);
    EXPECT_GE(s.y - p.box_bottom, s.r - slack);
    EXPECT_GE(p.box_top - s.y, s.r - slack);
    for (uint32_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dist = std::hypot(d[j].x - s.x, d[j].y - s.y);
      EXPECT_GE(dist, (s.r + d[j].r) * (1 - 4 * kEps)) << "discs " << i << " and " << j;
    }
    if (i > first) {
      const double bp = std::floor((d[i - 1].y - p.box_bottom) / (2 * r_max));
      const double bs = std::floor((s.y - p.box_bottom) / (2 * r_max));
      EXPECT_LE(bp, bs) << "discs " << i - 1 << ", " << i << " not in band order";
      if (bp == bs) {
        EXPECT_LT(d[i - 1].x, s.x);
      }
    }
  }
}

TEST(Polydisperse, TableRadiiDensityMassesAndNoOverlap) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  ASSERT_EQ(tw.init(p), DEM_OK);
  const double radii[] = {0.5, 0.75, 1.0, 1.5};
  dem_rsa_def def = dem_default_rsa_def();
  def.radii = radii;
  def.n_radii = 4;
  def.density = 2.0;
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  EXPECT_GT(added, 60u);  // the small discs fill the gaps the paper's packing leaves
  check_table_fill(tw, 0, def, p);
  std::map<double, int> count;
  for (uint32_t i = 0; i < added; ++i) ++count[disc(tw, i).r];
  EXPECT_EQ(count.size(), 4u) << "every size of the table is drawn";
  // RSA favours small discs late in the fill: more of the smallest than of the largest.
  EXPECT_GT(count[0.5], count[1.5]);
  // The same definition and seed give the same discs.
  uint64_t h1 = 0, h2 = 0;
  ASSERT_EQ(dem_state_hash(tw, &h1), DEM_OK);
  ASSERT_EQ(tw.init(p), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  ASSERT_EQ(dem_state_hash(tw, &h2), DEM_OK);
  EXPECT_EQ(h1, h2);
}

// Dilute (a few discs in a large box): hardly any throw fails, so the accepted sizes
// follow the table. Two equally likely sizes: the share of the small ones is binomial.
TEST(Polydisperse, DiluteFillSamplesTheTableUniformly) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.box_right = p.box_top = 400.0;
  ASSERT_EQ(tw.init(p), DEM_OK);
  const double radii[] = {0.5, 1.0};
  dem_rsa_def def = dem_default_rsa_def();
  def.radii = radii;
  def.n_radii = 2;
  def.m = 3.0;  // one mass for every size (density 0)
  def.max_discs = 2000;
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  ASSERT_EQ(added, 2000u);
  int small = 0;
  for (uint32_t i = 0; i < added; ++i) small += disc(tw, i).r == 0.5;
  // Mean 1000, sd sqrt(2000/4) = 22.4: within 4.5 sd.
  EXPECT_NEAR(small, 1000, 100);
  check_table_fill(tw, 0, def, p);
}

TEST(Polydisperse, OneRadiusWithADensityGivesDensityPiR2) {
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
  dem_rsa_def def = dem_default_rsa_def();
  def.r = 0.8;
  def.density = 0.5;
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  ASSERT_GT(added, 0u);
  const dem_disc_state s = disc(tw, 0);
  EXPECT_DOUBLE_EQ(s.m, 0.5 * kPi * 0.64);
  EXPECT_DOUBLE_EQ(s.inertia, 0.5 * s.m * 0.64);
}

TEST(Polydisperse, BadTablesAreRefusedAndChangeNothing) {
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
  uint64_t h0 = 0, h1 = 0;
  ASSERT_EQ(dem_state_hash(tw, &h0), DEM_OK);
  static const double good[] = {0.5, 1.0};
  static const double zero[] = {0.5, 0.0};
  static const double neg[] = {-1.0, 1.0};
  static const double nan[] = {1.0, kNaN};
  static const double huge[] = {1.0, 1e9};  // larger than the box: never fits, but valid
  struct Bad {
    const char* what;
    const double* radii;
    uint32_t n;
    double inertia, density;
    dem_status want;
  };
  const Bad bad[] = {
      {"n_radii 0", good, 0, 0.0, 0.0, DEM_ERR_RANGE},
      {"a radius 0", zero, 2, 0.0, 0.0, DEM_ERR_RANGE},
      {"a radius < 0", neg, 2, 0.0, 0.0, DEM_ERR_RANGE},
      {"a radius NaN", nan, 2, 0.0, 0.0, DEM_ERR_NOT_FINITE},
      {"inertia with a table", good, 2, 0.3, 0.0, DEM_ERR_RANGE},
      {"density < 0", good, 2, 0.0, -1.0, DEM_ERR_RANGE},
      {"density NaN", good, 2, 0.0, kNaN, DEM_ERR_NOT_FINITE},
      {"density 1e300: m r^2 overflows", huge, 2, 0.0, 1e300, DEM_ERR_RANGE},
      {"inertia with a density", nullptr, 0, 0.3, 1.0, DEM_ERR_RANGE},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.what);
    dem_rsa_def def = dem_default_rsa_def();
    def.radii = b.radii;
    def.n_radii = b.n;
    def.inertia = b.inertia;
    def.density = b.density;
    uint32_t added = 12345;
    EXPECT_EQ(dem_fill_rsa(tw, &def, &added), b.want);
    EXPECT_EQ(added, 12345u);
  }
  ASSERT_EQ(dem_state_hash(tw, &h1), DEM_OK);
  EXPECT_EQ(h0, h1);
  // A radius larger than the box is valid: it never fits, the fill adds the others.
  dem_rsa_def def = dem_default_rsa_def();
  def.radii = huge;
  def.n_radii = 2;
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  EXPECT_GT(added, 30u);
  for (uint32_t i = 0; i < added; ++i) EXPECT_EQ(disc(tw, i).r, 1.0);
}

// In fixed point the table's radii are rounded to 2^-32 like any input; a polydisperse
// packing then runs the paper's protocol.
TEST(Polydisperse, FixedPointWorldFillsAndShears) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.number = DEM_NUMBER_FIXED;
  ASSERT_EQ(tw.init(p), DEM_OK);
  const double radii[] = {0.6, 0.8, 1.0, 1.2};
  dem_rsa_def def = dem_default_rsa_def();
  def.radii = radii;
  def.n_radii = 4;
  def.density = 1.0 / kPi;  // mass r^2: 1 for the unit disc
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &def, &added), DEM_OK);
  EXPECT_GT(added, 50u);
  std::set<double> seen;
  for (uint32_t i = 0; i < added; ++i) seen.insert(disc(tw, i).r);
  for (double r : seen) {
    bool near_table = false;
    for (double t : radii) near_table |= std::fabs(r - t) <= 0x1p-33;
    EXPECT_TRUE(near_table) << r;
  }
  dem_protocol_def q = dem_default_protocol_def();
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
  uint32_t done = 0;
  ASSERT_EQ(dem_step(tw, 6000, &done), DEM_OK);
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR);
  EXPECT_EQ(stats(tw).warnings & DEM_WARN_DEEP_OVERLAP, 0u);
}

}  // namespace
