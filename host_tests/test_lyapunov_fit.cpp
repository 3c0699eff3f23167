// test_lyapunov_fit.cpp - the growth-window fit of `demsim lyapunov` (port/host/lyapunov.h)
// on synthetic separations with known exponents. The fit is header-only, so this test
// needs none of demsim's objects (no Makefile change: host_tests/*.cpp is a wildcard).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../port/host/lyapunov.h"

namespace {

using demsim::first_reaching;
using demsim::fit_growth;
using demsim::GrowthFit;

// d(t) = d0 exp(lambda t) on a grid of step h from 0 to t1.
void exponential(double d0, double lambda, double h, double t1, std::vector<double>& t,
                 std::vector<double>& d) {
  t.clear();
  d.clear();
  for (int i = 0; i * h <= t1 + 1e-12; ++i) {
    t.push_back(i * h);
    d.push_back(d0 * std::exp(lambda * i * h));
  }
}

TEST(LyapunovFit, PureExponentialIsExact) {
  std::vector<double> t, d;
  exponential(1e-12, 0.7, 0.01, 60.0, t, d);
  const GrowthFit f = fit_growth(t, d, 1e-9, 1e-3);
  EXPECT_EQ(f.status, "ok");
  EXPECT_NEAR(f.slope, 0.7, 1e-9);
  EXPECT_NEAR(f.secant, 0.7, 1e-9);
  EXPECT_LT(f.slope_se, 1e-9);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_NEAR(f.intercept, std::log(1e-12), 1e-6);
  // The window: the first row at or above 1e-9, to the first at or above 1e-3 (included).
  EXPECT_GE(d[f.first], 1e-9);
  EXPECT_LT(d[f.first - 1], 1e-9);
  EXPECT_GE(d[f.last], 1e-3);
  EXPECT_LT(d[f.last - 1], 1e-3);
  EXPECT_EQ(f.n, f.last - f.first + 1);
  EXPECT_DOUBLE_EQ(f.t_start, t[f.first]);
  EXPECT_NEAR(f.t_start, std::log(1e3) / 0.7, 0.011);
  EXPECT_NEAR(f.t_end, std::log(1e9) / 0.7, 0.011);
}

TEST(LyapunovFit, TransientAndSaturationAreLeftOut) {
  // Flat at 1e-12 up to t = 5, then growth at 2 per unit time up to 0.5, then flat.
  std::vector<double> t, d;
  for (int i = 0; i <= 4000; ++i) {
    const double ti = i * 0.01;
    t.push_back(ti);
    d.push_back(ti < 5 ? 1e-12 : std::fmin(1e-12 * std::exp(2.0 * (ti - 5)), 0.5));
  }
  const GrowthFit f = fit_growth(t, d, 1e3 * 1e-12, 1e-3);
  EXPECT_EQ(f.status, "ok");
  EXPECT_NEAR(f.slope, 2.0, 1e-9);
  EXPECT_GT(f.t_start, 5.0);
}

TEST(LyapunovFit, NoisyExponentialGivesTheSlopeWithinItsError) {
  std::vector<double> t, d;
  exponential(1e-12, 0.3, 0.1, 200.0, t, d);
  for (size_t i = 0; i < d.size(); ++i) d[i] *= std::exp(0.5 * std::sin(1.7 * static_cast<double>(i)));
  const GrowthFit f = fit_growth(t, d, 1e-9, 1e-3);
  EXPECT_EQ(f.status, "ok");
  EXPECT_NEAR(f.slope, 0.3, 5 * f.slope_se + 1e-3);
  EXPECT_GT(f.slope_se, 0.0);
  EXPECT_LT(f.r2, 1.0);
}

TEST(LyapunovFit, StatusesWithoutSaturation) {
  std::vector<double> t, d;
  // Never reaches d_lo.
  exponential(1e-12, 0.01, 0.1, 10.0, t, d);
  GrowthFit f = fit_growth(t, d, 1e-9, 1e-3);
  EXPECT_EQ(f.status, "no_growth");
  EXPECT_TRUE(std::isnan(f.slope));
  // Still growing at the end: the window ends at the last row (the maximum).
  exponential(1e-12, 1.0, 0.1, 10.0, t, d);
  f = fit_growth(t, d, 1e-9, 1e-3);
  EXPECT_EQ(f.status, "unsaturated");
  EXPECT_EQ(f.last, d.size() - 1);
  EXPECT_NEAR(f.slope, 1.0, 1e-9);
  // Growth up to t = 5, then frozen for 50: the window ends at the maximum; plateau.
  t.clear();
  d.clear();
  for (int i = 0; i <= 550; ++i) {
    const double ti = i * 0.1;
    t.push_back(ti);
    d.push_back(1e-12 * std::exp(3.0 * std::fmin(ti, 5.0)) * (ti > 5.0 ? 0.99 : 1.0));
  }
  f = fit_growth(t, d, 1e-9, 1e-3);
  EXPECT_EQ(f.status, "plateau");
  EXPECT_NEAR(f.t_end, 5.0, 1e-9);
  EXPECT_NEAR(f.slope, 3.0, 1e-9);
  // Fewer than 3 rows in the window.
  f = fit_growth({0.0, 1.0, 2.0}, {1e-12, 1e-12, 1e-6}, 1e-9, 1e-3);
  EXPECT_EQ(f.status, "short");
  EXPECT_TRUE(std::isnan(f.slope));
}

TEST(LyapunovFit, FirstReaching) {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> d = {1, 5, 3, 10, 2};
  EXPECT_EQ(first_reaching(t, d, 5.0), 1.0);
  EXPECT_EQ(first_reaching(t, d, 6.0), 3.0);
  EXPECT_EQ(first_reaching(t, d, 5.0, 2), 3.0);
  EXPECT_TRUE(std::isnan(first_reaching(t, d, 11.0)));
}

}  // namespace
