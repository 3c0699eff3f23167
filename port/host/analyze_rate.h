// analyze_rate.h - the friction-rate signal of `demsim analyze` as intervals, and its
// time-weighted statistics: mean, median, coefficient of variation, quiet fraction.
//
// Header-only (pure functions on in-memory vectors) so that host_tests can use it
// without linking demsim's objects.
#ifndef DEMSIM_ANALYZE_RATE_H
#define DEMSIM_ANALYZE_RATE_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace demsim {
namespace analyze {

inline double nan() { return std::numeric_limits<double>::quiet_NaN(); }

// friction_rate of a series row is (friction energy now - at the previous row) / (t now -
// t then): the mean rate over the interval that ends at the row. So the signal is a
// sequence of intervals (t0, t1] with a constant rate, not a set of samples.
struct Interval {
  double t0;
  double t1;
  double rate;
  double dt() const { return t1 - t0; }
};

// Interval k-1 is (t[k-1], t[k]] with rate[k], k >= 1; rate[0] (which covers time before
// t[0]) is not used. t must increase strictly (the reader checks it).
inline std::vector<Interval> intervals_from_rows(const std::vector<double>& t,
                                                 const std::vector<double>& rate) {
  std::vector<Interval> out;
  for (size_t k = 1; k < t.size() && k < rate.size(); ++k) out.push_back({t[k - 1], t[k], rate[k]});
  return out;
}

// Time-weighted median: the smallest rate r with at least half the time at rates <= r.
inline double weighted_median(const std::vector<Interval>& iv) {
  if (iv.empty()) return nan();
  std::vector<Interval> sorted = iv;
  std::sort(sorted.begin(), sorted.end(),
            [](const Interval& a, const Interval& b) { return a.rate < b.rate; });
  double total = 0.0;
  for (const Interval& i : sorted) total += i.dt();
  double acc = 0.0;
  for (const Interval& i : sorted) {
    acc += i.dt();
    if (acc >= 0.5 * total) return i.rate;
  }
  return sorted.back().rate;
}

// How the reference rate (the unit of every threshold) is chosen.
enum class RefRule { Mean, Median, Fixed };

struct RateStats {
  double t_start = 0.0, t_end = 0.0, duration = 0.0;
  double energy = 0.0;       // integral of the rate over the window
  double mean_rate = 0.0;    // energy / duration
  double median_rate = 0.0;  // weighted_median
  double std_rate = 0.0;     // time-weighted population standard deviation
  double cv_rate = 0.0;      // std_rate / mean_rate (nan when mean_rate <= 0)
  double ref_rate = 0.0;     // the reference the thresholds multiply
  double quiet_threshold = 0.0;
  double quiet_fraction = 0.0;  // share of the time with rate <= quiet_threshold
};

// iv must not be empty. quiet: the quiet threshold as a multiple of the reference rate.
// "<=" so that a window with no dissipation at all (reference 0) is wholly quiet and a
// constant positive rate is never quiet.
inline RateStats rate_stats(const std::vector<Interval>& iv, RefRule rule, double fixed_ref,
                            double quiet) {
  RateStats s;
  s.t_start = iv.front().t0;
  s.t_end = iv.back().t1;
  for (const Interval& i : iv) {
    s.duration += i.dt();
    s.energy += i.rate * i.dt();
  }
  s.mean_rate = s.energy / s.duration;
  double var = 0.0;
  for (const Interval& i : iv) var += i.dt() * (i.rate - s.mean_rate) * (i.rate - s.mean_rate);
  s.std_rate = std::sqrt(var / s.duration);
  s.cv_rate = s.mean_rate > 0.0 ? s.std_rate / s.mean_rate : nan();
  s.median_rate = weighted_median(iv);
  s.ref_rate = rule == RefRule::Mean ? s.mean_rate : rule == RefRule::Median ? s.median_rate : fixed_ref;
  s.quiet_threshold = quiet * s.ref_rate;
  double quiet_time = 0.0;
  for (const Interval& i : iv) {
    if (i.rate <= s.quiet_threshold) quiet_time += i.dt();
  }
  s.quiet_fraction = quiet_time / s.duration;
  return s;
}

}  // namespace analyze
}  // namespace demsim

#endif
