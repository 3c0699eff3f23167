// test_analyze.cpp - the analysis of `demsim analyze` on synthetic series with known
// answers: rate statistics, planted events, a power law's b-value, waiting times of
// periodic and Poisson events, dissipating zones from planted contacts.
//
// The analysis is header-only (port/host/analyze_*.h), so this test needs none of
// demsim's objects.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "../port/host/analyze_events.h"
#include "../port/host/analyze_rate.h"
#include "../port/host/analyze_regime.h"
#include "../port/host/analyze_stats.h"
#include "../port/host/analyze_zones.h"

namespace {

using namespace demsim::analyze;

// Uniform in (0, 1] from the standard-specified mt19937_64 stream (the library's
// distributions are not specified bit for bit; this is).
struct Uniform {
  std::mt19937_64 gen;
  explicit Uniform(uint64_t seed) : gen(seed) {}
  double operator()() { return (static_cast<double>(gen() >> 11) + 1.0) * 0x1p-53; }
};

// Rows every dt from t = 0 with rate[k] at row k (row 0's rate is not used).
std::vector<Interval> series(const std::vector<double>& rate, double dt) {
  std::vector<double> t(rate.size());
  for (size_t k = 0; k < t.size(); ++k) t[k] = static_cast<double>(k) * dt;
  return intervals_from_rows(t, rate);
}

EventRules rules(double on, double off, double merge_gap = 0.0, double min_duration = 0.0) {
  EventRules r;
  r.on_rate = on;
  r.off_rate = off;
  r.merge_gap = merge_gap;
  r.min_duration = min_duration;
  return r;
}

// ---- rate statistics ------------------------------------------------------------------------

TEST(AnalyzeRate, IntervalsEndAtTheirRow) {
  const std::vector<Interval> iv = intervals_from_rows({0.0, 0.5, 2.0}, {99.0, 1.0, 3.0});
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_EQ(iv[0].t0, 0.0);
  EXPECT_EQ(iv[0].t1, 0.5);
  EXPECT_EQ(iv[0].rate, 1.0);  // the row at 0.5 reports the rate over (0, 0.5]
  EXPECT_EQ(iv[1].rate, 3.0);
}

TEST(AnalyzeRate, ConstantSeriesIsNeverQuietAndHasNoEvents) {
  const std::vector<Interval> iv = series(std::vector<double>(501, 7.0), 0.01);
  const RateStats s = rate_stats(iv, RefRule::Mean, 0.0, 0.1);
  EXPECT_NEAR(s.mean_rate, 7.0, 1e-12);
  EXPECT_EQ(s.median_rate, 7.0);
  EXPECT_NEAR(s.duration, 5.0, 1e-12);
  EXPECT_NEAR(s.energy, 35.0, 1e-10);
  EXPECT_LT(s.cv_rate, 1e-12);
  EXPECT_EQ(s.quiet_fraction, 0.0);
  EXPECT_TRUE(detect_events(iv, rules(2.0 * s.ref_rate, s.ref_rate)).empty());
}

TEST(AnalyzeRate, SilentSeriesIsWhollyQuiet) {
  const std::vector<Interval> iv = series(std::vector<double>(101, 0.0), 0.01);
  const RateStats s = rate_stats(iv, RefRule::Mean, 0.0, 0.1);
  EXPECT_EQ(s.quiet_fraction, 1.0);
  EXPECT_TRUE(std::isnan(s.cv_rate));
  EXPECT_TRUE(detect_events(iv, rules(2.0 * s.ref_rate, s.ref_rate)).empty());
}

TEST(AnalyzeRate, StatisticsAreTimeWeighted) {
  // 3 time units at rate 0, then 1 at rate 10 (rows at unequal spacing).
  const std::vector<Interval> iv = intervals_from_rows({0.0, 1.0, 3.0, 4.0}, {5.0, 0.0, 0.0, 10.0});
  const RateStats s = rate_stats(iv, RefRule::Mean, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(s.mean_rate, 2.5);
  EXPECT_DOUBLE_EQ(s.cv_rate, std::sqrt(3.0));  // std = sqrt(0.75 * 2.5^2 + 0.25 * 7.5^2)
  EXPECT_DOUBLE_EQ(s.quiet_fraction, 0.75);
  EXPECT_EQ(s.median_rate, 0.0);
  const RateStats m = rate_stats(iv, RefRule::Median, 0.0, 0.1);
  EXPECT_EQ(m.ref_rate, 0.0);
  const RateStats f = rate_stats(iv, RefRule::Fixed, 40.0, 0.1);
  EXPECT_EQ(f.quiet_threshold, 4.0);
  // Half the time at 1, half at 3: the median is the smallest rate with half the time at
  // or below it.
  EXPECT_EQ(weighted_median(intervals_from_rows({0.0, 1.0, 2.0}, {0.0, 3.0, 1.0})), 1.0);
}

// ---- events -----------------------------------------------------------------------------

TEST(AnalyzeEvents, PlantedEventsAreFoundWithTheirEnergyAndPeak) {
  std::vector<double> rate(1001, 1.0);
  for (size_t k = 101; k <= 120; ++k) rate[k] = 50.0;                   // box
  for (size_t k = 401; k <= 449; ++k) {  // tent, peak 80 at row 425
    rate[k] = 80.0 - std::fabs(425.0 - static_cast<double>(k)) * 3.0;
  }
  for (size_t k = 701; k <= 705; ++k) rate[k] = 30.0;                   // short box
  for (size_t k = 801; k <= 810; ++k) rate[k] = 5.0;                    // above off, never above on
  const std::vector<Interval> iv = series(rate, 0.01);
  const std::vector<Event> ev = detect_events(iv, rules(10.0, 2.0));
  ASSERT_EQ(ev.size(), 3u);

  EXPECT_NEAR(ev[0].start, 1.00, 1e-12);  // rows 101..120 cover (1.00, 1.20]
  EXPECT_NEAR(ev[0].end, 1.20, 1e-12);
  EXPECT_NEAR(ev[0].energy, 20 * 50.0 * 0.01, 1e-9);
  EXPECT_NEAR(ev[0].excess, 20 * 48.0 * 0.01, 1e-9);
  EXPECT_EQ(ev[0].peak_rate, 50.0);
  EXPECT_NEAR(ev[0].t_peak, 1.01, 1e-12);  // first of the tied rows
  EXPECT_FALSE(ev[0].truncated);

  // The tent is above off = 2 for rows 401..449 (its flanks reach 80 - 24*3 = 8): the
  // event holds the flanks below on = 10 too (hysteresis on whole runs).
  EXPECT_NEAR(ev[1].start, 4.00, 1e-12);
  EXPECT_NEAR(ev[1].end, 4.49, 1e-12);
  double tent = 0.0;
  for (size_t k = 401; k <= 449; ++k) tent += rate[k] * 0.01;
  EXPECT_NEAR(ev[1].energy, tent, 1e-9);
  EXPECT_EQ(ev[1].peak_rate, 80.0);
  EXPECT_NEAR(ev[1].t_peak, 4.25, 1e-12);

  EXPECT_NEAR(ev[2].start, 7.00, 1e-12);
  EXPECT_NEAR(ev[2].duration(), 0.05, 1e-12);
  EXPECT_NEAR(ev[2].energy, 5 * 30.0 * 0.01, 1e-9);
}

TEST(AnalyzeEvents, CloseEventsMergeAndShortOnesGo) {
  std::vector<double> rate(301, 0.0);
  for (size_t k = 101; k <= 110; ++k) rate[k] = 20.0;
  for (size_t k = 114; k <= 120; ++k) rate[k] = 20.0;  // gap (1.10, 1.13]: 0.03
  rate[200] = 20.0;                                   // one interval: 0.01 long
  const std::vector<Interval> iv = series(rate, 0.01);

  EXPECT_EQ(detect_events(iv, rules(10.0, 1.0, 0.02)).size(), 3u);
  const std::vector<Event> merged = detect_events(iv, rules(10.0, 1.0, 0.05));
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_NEAR(merged[0].start, 1.00, 1e-12);
  EXPECT_NEAR(merged[0].end, 1.20, 1e-12);
  EXPECT_NEAR(merged[0].energy, 17 * 20.0 * 0.01, 1e-9);  // the quiet gap adds nothing
  EXPECT_NEAR(merged[0].excess, 17 * 19.0 * 0.01 - 3 * 1.0 * 0.01, 1e-9);  // the gap is below off

  const std::vector<Event> long_only = detect_events(iv, rules(10.0, 1.0, 0.0, 0.05));
  ASSERT_EQ(long_only.size(), 2u);  // 0.10 and 0.07 long stay, 0.01 goes
  EXPECT_NEAR(long_only[1].start, 1.13, 1e-12);
}

TEST(AnalyzeEvents, EventsAtTheWindowEdgesAreTruncated) {
  std::vector<double> rate(101, 0.0);
  for (size_t k = 1; k <= 5; ++k) rate[k] = 20.0;
  for (size_t k = 50; k <= 52; ++k) rate[k] = 20.0;
  for (size_t k = 95; k <= 100; ++k) rate[k] = 20.0;
  const std::vector<Event> ev = detect_events(series(rate, 0.01), rules(10.0, 1.0));
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_TRUE(ev[0].truncated);
  EXPECT_FALSE(ev[1].truncated);
  EXPECT_TRUE(ev[2].truncated);
}

// ---- b-value ------------------------------------------------------------------------------

TEST(AnalyzeStats, AkiFormulaOnAKnownSample) {
  // M = 0, 2/3, 4/3: mean - Mmin = 2/3, b = log10(e) / (2/3).
  const BValue r = gr_bvalue({1.0, 10.0, 100.0}, 1.0);
  EXPECT_EQ(r.n, 3u);
  EXPECT_NEAR(r.b, 1.5 * 0.43429448190325182765, 1e-14);
  EXPECT_NEAR(r.b_error, r.b / std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(r.beta, 0.43429448190325182765, 1e-14);
  // Shi-Bolt: sum (M - mean)^2 = 8/9, sqrt(8/9 / 6).
  EXPECT_NEAR(r.b_error_shi_bolt, std::log(10.0) * r.b * r.b * std::sqrt(8.0 / 54.0), 1e-13);
  EXPECT_TRUE(std::isnan(gr_bvalue({5.0}, 5.0).b));       // one event
  EXPECT_TRUE(std::isnan(gr_bvalue({5.0, 5.0}, 5.0).b));  // all at emin
}

TEST(AnalyzeStats, BValueOfAPowerLawWithinThreeSigma) {
  // N(>E) = (E / Emin)^-beta with beta = 0.8, i.e. b = 1.2; below Emin a crowd of small
  // events that the completeness threshold must keep out.
  const double beta = 0.8, emin = 3.0;
  Uniform u(20240601);
  std::vector<double> sizes;
  for (int k = 0; k < 3000; ++k) sizes.push_back(emin * std::pow(u(), -1.0 / beta));
  for (int k = 0; k < 3000; ++k) sizes.push_back(emin * u());  // incomplete part: < emin
  const BValue r = gr_bvalue(sizes, emin);
  EXPECT_EQ(r.n, 3000u);
  EXPECT_NEAR(r.b, 1.5 * beta, 3.0 * r.b_error);
  EXPECT_NEAR(r.beta, beta, 3.0 * r.b_error / 1.5);
  EXPECT_NEAR(r.b_error_shi_bolt, r.b_error, 0.1 * r.b_error);  // both b / sqrt(n) here
  // A steeper law gives a larger b (the estimate is not a constant).
  std::vector<double> steep;
  for (int k = 0; k < 3000; ++k) steep.push_back(emin * std::pow(u(), -1.0 / 2.0));
  const BValue s = gr_bvalue(steep, emin);
  EXPECT_NEAR(s.b, 3.0, 3.0 * s.b_error);
}

// ---- waiting times -----------------------------------------------------------------------

TEST(AnalyzeStats, PeriodicEventsHaveWaitCvZero) {
  std::vector<double> starts;
  for (int k = 0; k < 50; ++k) starts.push_back(2.5 * k + 1.0);
  const WaitStats w = wait_stats(starts);
  EXPECT_EQ(w.n, 49u);
  EXPECT_NEAR(w.mean, 2.5, 1e-12);
  EXPECT_LT(w.cv, 1e-12);
}

TEST(AnalyzeStats, PoissonEventsHaveWaitCvOne) {
  Uniform u(7);
  std::vector<double> starts;
  double t = 0.0;
  for (int k = 0; k < 5001; ++k) {
    starts.push_back(t);
    t += -std::log(u()) * 0.3;  // exponential waits, mean 0.3
  }
  const WaitStats w = wait_stats(starts);
  EXPECT_EQ(w.n, 5000u);
  EXPECT_NEAR(w.mean, 0.3, 0.3 * 4.0 / std::sqrt(5000.0));
  EXPECT_NEAR(w.cv, 1.0, 0.05);  // standard error of the CV ~ 1/sqrt(n) = 0.014
}

TEST(AnalyzeStats, PlantedPeriodicBurstsEndToEnd) {
  std::vector<double> rate(2001, 0.5);
  for (size_t k = 50; k + 5 < rate.size(); k += 100) {
    for (size_t j = 0; j < 5; ++j) rate[k + j] = 100.0;
  }
  const std::vector<Interval> iv = series(rate, 0.01);
  const RateStats s = rate_stats(iv, RefRule::Mean, 0.0, 0.1);
  EXPECT_NEAR(s.quiet_fraction, 0.95, 0.002);  // 0.5 <= 0.1 x mean (about 5.5)
  const std::vector<Event> ev = detect_events(iv, rules(2.0 * s.ref_rate, s.ref_rate));
  ASSERT_EQ(ev.size(), 20u);
  std::vector<double> starts;
  for (const Event& e : ev) starts.push_back(e.start);
  const WaitStats w = wait_stats(starts);
  EXPECT_NEAR(w.mean, 1.0, 1e-9);
  EXPECT_LT(w.cv, 1e-9);
}

// ---- dissipating zones ---------------------------------------------------------------------

ContactSample contact(double t, uint32_t i, uint32_t j, double x, double y, double d, bool wall = false) {
  ContactSample c;
  c.t = t;
  c.i = i;
  c.j = j;
  c.wall = wall;
  c.cx = x;
  c.cy = y;
  c.dissipation = d;
  return c;
}

std::vector<Event> one_event(double start, double end) {
  Event e;
  e.start = start;
  e.end = end;
  return {e};
}

// Two blocks inside the event (t 1.5, 2), one at its start (t 1: the interval before it).
std::vector<EventZones> zones_of(const std::vector<ContactSample>& rows, double period_x = 0.0) {
  ZoneAccumulator acc(one_event(1.0, 2.0));
  for (const ContactSample& c : rows) acc.add(c);
  ZoneRules r;
  r.share = 0.05;
  r.distance = 4.0;
  r.period_x = period_x;
  return acc.finish(r);
}

std::vector<ContactSample> background(double t) {
  std::vector<ContactSample> rows;
  for (uint32_t k = 0; k < 20; ++k) {
    rows.push_back(contact(t, 100 + k, 200 + k, 1.0 + 0.6 * k, 7.0, 0.01));  // spread out, weak
  }
  return rows;
}

TEST(AnalyzeZones, TwoZonesFarApart) {
  std::vector<ContactSample> rows = background(1.5);
  rows.push_back(contact(1.0, 9, 10, 7.0, 7.0, 1000.0));  // before the event: not counted
  rows.push_back(contact(1.5, 1, 2, 2.0, 2.0, 6.0));
  rows.push_back(contact(1.5, 3, 4, 12.0, 12.0, 5.0));
  rows.push_back(contact(2.0, 1, 2, 2.5, 2.0, 3.0));  // same contact, next block
  rows.push_back(contact(2.0, 3, 4, 12.0, 11.0, 5.0));
  const std::vector<EventZones> z = zones_of(rows);
  ASSERT_EQ(z.size(), 1u);
  EXPECT_EQ(z[0].n_blocks, 2u);
  EXPECT_NEAR(z[0].contact_energy, 19.0 + 20 * 0.01, 1e-12);
  EXPECT_EQ(z[0].n_hot, 2u);
  EXPECT_EQ(z[0].n_zones, 2u);
  // The hot contact is the one with the larger sum (3-4: 10 > 1-2: 9), at its largest
  // block (a tie: the first, at 12, 12).
  EXPECT_TRUE(z[0].have_hot);
  EXPECT_EQ(z[0].hot_i, 3u);
  EXPECT_EQ(z[0].hot_j, 4u);
  EXPECT_FALSE(z[0].hot_wall);
  EXPECT_EQ(z[0].hot_x, 12.0);
  EXPECT_EQ(z[0].hot_y, 12.0);
  EXPECT_NEAR(z[0].hot_share, 10.0 / 19.2, 1e-12);
}

TEST(AnalyzeZones, OneZoneWhenTheHotContactsAreNeighbours) {
  std::vector<ContactSample> rows = background(1.5);
  rows.push_back(contact(1.5, 1, 2, 2.0, 2.0, 6.0));
  rows.push_back(contact(1.5, 3, 4, 4.0, 3.0, 5.0));   // 2.2 from the first
  rows.push_back(contact(2.0, 5, 2, 7.0, 3.5, 4.0, true));  // 3.04 from the second: chained
  const std::vector<EventZones> z = zones_of(rows);
  EXPECT_EQ(z[0].n_hot, 3u);
  EXPECT_EQ(z[0].n_zones, 1u);
  EXPECT_EQ(z[0].hot_i, 1u);
}

TEST(AnalyzeZones, PeriodicXJoinsZonesAcrossTheSeam) {
  std::vector<ContactSample> rows;
  rows.push_back(contact(1.5, 1, 2, 0.5, 5.0, 6.0));
  rows.push_back(contact(1.5, 3, 4, 13.5, 5.0, 5.0));  // 13 apart, 1 apart across x = 0 = 14
  EXPECT_EQ(zones_of(rows)[0].n_zones, 2u);
  EXPECT_EQ(zones_of(rows, 14.0)[0].n_zones, 1u);
}

TEST(AnalyzeZones, NoBlockInTheEventGivesNoHotContact) {
  const std::vector<EventZones> z = zones_of({contact(1.0, 1, 2, 0.0, 0.0, 5.0),
                                              contact(2.5, 1, 2, 0.0, 0.0, 5.0)});
  EXPECT_EQ(z[0].n_blocks, 0u);
  EXPECT_FALSE(z[0].have_hot);
  EXPECT_EQ(z[0].n_zones, 0u);
}

TEST(AnalyzeZones, SingleLinkageCountsChainsAsOne) {
  EXPECT_EQ(count_clusters({0, 3, 6, 9}, {0, 0, 0, 0}, 4.0, 0.0), 1u);
  EXPECT_EQ(count_clusters({0, 3, 10, 13, 30}, {0, 0, 0, 0, 0}, 4.0, 0.0), 3u);
  EXPECT_EQ(count_clusters({}, {}, 4.0, 0.0), 0u);
}

}  // namespace

// ---- the regime statistics (analyze_regime.h) ----------------------------------------------

namespace {
std::vector<demsim::analyze::Interval> steps_of(const std::vector<double>& rates, double dt) {
  std::vector<demsim::analyze::Interval> iv;
  for (size_t k = 0; k < rates.size(); ++k) iv.push_back({k * dt, (k + 1) * dt, rates[k]});
  return iv;
}
}  // namespace

TEST(AnalyzeRegime, WindowCvOfAKnownSignal) {
  using namespace demsim::analyze;
  // 0.1 s intervals; windows of 0.5 s: means 1, 3, 1, 3 -> mean 2, population sd 1: cv 0.5.
  std::vector<double> r;
  for (int w = 0; w < 4; ++w)
    for (int k = 0; k < 5; ++k) r.push_back(w % 2 ? 3.0 : 1.0);
  EXPECT_NEAR(window_cv(steps_of(r, 0.1), 0.5), 0.5, 1e-12);
  // A constant signal: 0; one window only: nan.
  EXPECT_NEAR(window_cv(steps_of(std::vector<double>(20, 7.0), 0.1), 0.5), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(window_cv(steps_of(std::vector<double>(5, 7.0), 0.1), 0.5)));
  // Windows that cut intervals: 0.25 s windows over 0.1 s intervals of 1, 3, 1, 3, ...
  std::vector<double> a;
  for (int k = 0; k < 40; ++k) a.push_back(k % 2 ? 3.0 : 1.0);
  const double cv = window_cv(steps_of(a, 0.1), 0.25);  // means 1.8, 2.2, 1.8, ...: cv 0.1
  EXPECT_NEAR(cv, 0.1, 1e-9);
}

TEST(AnalyzeRegime, QuietStretchesCountMaximalRuns) {
  using namespace demsim::analyze;
  // quiet (<= 0.5): runs of 3, 1 and 2 intervals of 0.1 s.
  const std::vector<double> r = {0, 0, 0, 9, 0, 9, 9, 0.5, 0.2, 9};
  const QuietStretches q = quiet_stretches(steps_of(r, 0.1), 0.5);
  EXPECT_EQ(q.n, 3u);
  EXPECT_NEAR(q.mean, 0.2, 1e-12);
  EXPECT_NEAR(q.longest, 0.3, 1e-12);
  const QuietStretches none = quiet_stretches(steps_of({9, 9}, 0.1), 0.5);
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(AnalyzeRegime, JamTimeIsTheStartOfTheFinalStillStretch) {
  using namespace demsim::analyze;
  std::vector<double> t, v;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.1 * k);
    v.push_back(k < 40 ? 1.0 : k == 55 ? 0.5 : 1e-4);  // still from t = 5.6 on (a twitch at 5.5)
  }
  EXPECT_NEAR(jam_time(t, v, 1e-3, 2.0), 5.6, 1e-12);
  EXPECT_TRUE(std::isnan(jam_time(t, v, 1e-3, 5.0)));  // 4.4 s still: shorter than asked
  v.back() = 1.0;
  EXPECT_TRUE(std::isnan(jam_time(t, v, 1e-3, 2.0)));  // moving at the end: no jam
}

TEST(AnalyzeRegime, MuDropsFromPeakToTroughWithHysteresis) {
  using namespace demsim::analyze;
  // A sawtooth: rises of 0.1 over 10 rows, then a drop of 0.08 over 3 rows, whose middle
  // row rises by 0.002 (noise below the rebound of 0.005): one drop each, not two.
  std::vector<double> t, mu;
  double m = 0.2;
  for (int c = 0; c < 5; ++c) {
    for (int k = 0; k < 10; ++k) {
      mu.push_back(m);
      m += 0.01;
    }
    mu.push_back(m);
    mu.push_back(m - 0.05);
    mu.push_back(m - 0.048);
    mu.push_back(m - 0.09);
    m -= 0.09;
  }
  for (size_t k = 0; k < mu.size(); ++k) t.push_back(0.1 * k);
  const std::vector<Drop> d = mu_drops(t, mu, 0.01, 0.005);
  ASSERT_EQ(d.size(), 5u);
  for (const Drop& x : d) {
    EXPECT_NEAR(x.size(), 0.09, 1e-12);
    EXPECT_NEAR(x.duration(), 0.3, 1e-12);
  }
  EXPECT_NEAR(d[1].start - d[0].start, 1.4, 1e-12);  // the recurrence
  // Below min_drop: none.
  EXPECT_TRUE(mu_drops(t, mu, 0.1, 0.005).empty());
}
