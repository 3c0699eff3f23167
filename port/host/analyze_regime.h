// analyze_regime.h - the statistics that tell the paper's three regimes apart (demsim
// analyze's last summary columns, the regime map of tools/regime_map/): the signal's
// coefficient of variation over fixed windows, the quiet stretches, the walls' share of
// the friction, the time a packing jammed, and the drops of the macroscopic friction mu
// (the events stick-slip studies catalogue: size, duration, stress drop, recurrence).
//
// Header-only pure functions, so that host_tests can check them on synthetic data.
#ifndef DEMSIM_ANALYZE_REGIME_H
#define DEMSIM_ANALYZE_REGIME_H

#include <algorithm>
#include <cmath>
#include <vector>

#include "analyze_rate.h"

namespace demsim {
namespace analyze {

// Coefficient of variation of the signal averaged over consecutive windows of length
// `window` (the last, shorter window is left out); nan with fewer than 2 windows or a
// mean <= 0.
inline double window_cv(const std::vector<Interval>& iv, double window) {
  if (iv.empty() || !(window > 0.0)) return nan();
  std::vector<double> means;
  double t0 = iv.front().t0, acc = 0.0, len = 0.0;
  for (const Interval& i : iv) {
    // Split the interval at window boundaries (the signal is constant on it).
    double a = i.t0;
    while (a < i.t1) {
      const double end = t0 + window;
      const double b = std::min(i.t1, end);
      acc += i.rate * (b - a);
      len += b - a;
      a = b;
      if (b >= end - 1e-12 * window) {
        means.push_back(acc / len);
        t0 = end;
        acc = len = 0.0;
      }
    }
  }
  if (means.size() < 2) return nan();
  double m = 0.0;
  for (double x : means) m += x;
  m /= static_cast<double>(means.size());
  if (!(m > 0.0)) return nan();
  double v = 0.0;
  for (double x : means) v += (x - m) * (x - m);
  return std::sqrt(v / static_cast<double>(means.size())) / m;
}

struct QuietStretches {
  size_t n = 0;
  double mean = 0.0;     // mean duration of the maximal quiet runs (nan when none)
  double longest = 0.0;  // the longest
};

// Maximal runs of consecutive intervals with rate <= threshold.
inline QuietStretches quiet_stretches(const std::vector<Interval>& iv, double threshold) {
  QuietStretches q;
  double run = 0.0, total = 0.0;
  bool in = false;
  auto close = [&] {
    if (!in) return;
    ++q.n;
    total += run;
    q.longest = std::max(q.longest, run);
    run = 0.0;
    in = false;
  };
  for (const Interval& i : iv) {
    if (i.rate <= threshold) {
      run += i.dt();
      in = true;
    } else {
      close();
    }
  }
  close();
  q.mean = q.n ? total / static_cast<double>(q.n) : nan();
  if (!q.n) q.longest = nan();
  return q;
}

// The start of the final stretch in which every sample of `speed` stays below `limit`,
// if that stretch lasts at least min_duration (t and speed per row, t increasing); nan
// when the packing did not jam. A jammed packing is an absorbing static state: every
// disc at rest, the belts sliding under the discs that touch them.
inline double jam_time(const std::vector<double>& t, const std::vector<double>& speed, double limit,
                       double min_duration) {
  if (t.empty() || t.size() != speed.size()) return nan();
  size_t k = t.size();
  while (k > 0 && speed[k - 1] < limit) --k;
  if (k == t.size()) return nan();
  const double start = t[k];
  return t.back() - start >= min_duration ? start : nan();
}

struct Drop {
  double start = 0.0, end = 0.0;  // the local maximum and the minimum after it
  double mu_before = 0.0, mu_after = 0.0;
  double size() const { return mu_before - mu_after; }
  double duration() const { return end - start; }
};

// The drops of mu (slips): from a peak, down to the lowest value before mu rises again by
// more than `rebound` above it (a hysteresis: the small rises of noise inside a slip do
// not split it); those of at least min_drop are kept. The rises between them are the
// stick phases, when the drive loads the packing.
inline std::vector<Drop> mu_drops(const std::vector<double>& t, const std::vector<double>& mu, double min_drop,
                                  double rebound) {
  std::vector<Drop> out;
  const size_t n = std::min(t.size(), mu.size());
  size_t k = 0;
  while (k + 1 < n) {
    if (!(mu[k + 1] < mu[k])) {  // rising or flat: the peak is further on
      ++k;
      continue;
    }
    size_t lo = k + 1, e = k + 1;
    while (e + 1 < n && !(mu[e + 1] > mu[lo] + rebound)) {
      ++e;
      if (mu[e] < mu[lo]) lo = e;
      if (mu[e] > mu[k]) break;  // back above the peak: a new peak, not this drop
    }
    Drop d;
    d.start = t[k];
    d.end = t[lo];
    d.mu_before = mu[k];
    d.mu_after = mu[lo];
    if (d.size() >= min_drop) out.push_back(d);
    k = lo;
  }
  return out;
}

}  // namespace analyze
}  // namespace demsim

#endif
