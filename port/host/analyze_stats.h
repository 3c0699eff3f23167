// analyze_stats.h - event statistics of `demsim analyze`: the Gutenberg-Richter b-value
// of event sizes (Aki's maximum-likelihood estimate) and the waiting times between events.
//
// Header-only (pure functions on in-memory vectors) so that host_tests can use it
// without linking demsim's objects.
#ifndef DEMSIM_ANALYZE_STATS_H
#define DEMSIM_ANALYZE_STATS_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "analyze_rate.h"

namespace demsim {
namespace analyze {

// Magnitude of an event of energy E: M = (2/3) log10 E, the slope of the seismic
// energy-magnitude relation (log10 E = 1.5 M + const; the constant drops out of b).
// Then N(>E) ~ E^-beta is N(>M) ~ 10^(-b M) with b = 1.5 beta.
inline double magnitude(double energy) { return (2.0 / 3.0) * std::log10(energy); }

struct BValue {
  size_t n = 0;           // events with size >= emin (and > 0)
  double emin = 0.0;      // completeness threshold used
  double b = 0.0;         // Aki (1965): log10(e) / (mean(M) - Mmin), Mmin = magnitude(emin)
  double b_error = 0.0;   // Aki: b / sqrt(n)
  double b_error_shi_bolt = 0.0;  // Shi & Bolt (1982): ln(10) b^2 sqrt(sum (M - mean M)^2 / (n (n - 1)))
  double beta = 0.0;      // energy exponent, b / 1.5
};

// Sizes are continuous (no magnitude bins), so Aki's formula needs no half-bin correction.
// Fewer than 2 events, or all at emin: b and its errors are nan.
inline BValue gr_bvalue(const std::vector<double>& sizes, double emin) {
  BValue r;
  r.emin = emin;
  double sum = 0.0;
  std::vector<double> mags;
  for (double e : sizes) {
    if (e > 0.0 && e >= emin) mags.push_back(magnitude(e));
  }
  r.n = mags.size();
  for (double m : mags) sum += m;
  const double mean = r.n ? sum / static_cast<double>(r.n) : nan();
  const double excess = mean - magnitude(emin);
  if (r.n < 2 || !(excess > 0.0) || !(emin > 0.0)) {
    r.b = r.b_error = r.b_error_shi_bolt = r.beta = nan();
    return r;
  }
  const double log10e = 0.43429448190325182765;
  const double ln10 = 2.30258509299404568402;
  r.b = log10e / excess;
  r.b_error = r.b / std::sqrt(static_cast<double>(r.n));
  double ss = 0.0;
  for (double m : mags) ss += (m - mean) * (m - mean);
  const double n = static_cast<double>(r.n);
  r.b_error_shi_bolt = ln10 * r.b * r.b * std::sqrt(ss / (n * (n - 1.0)));
  r.beta = r.b / 1.5;
  return r;
}

struct WaitStats {
  size_t n = 0;          // waiting times (one fewer than the starts)
  double mean = 0.0;     // nan when n == 0
  double std_dev = 0.0;  // sample standard deviation (n - 1); nan when n < 2
  double cv = 0.0;       // std_dev / mean: ~0 periodic, ~1 Poisson, > 1 clustered; nan when n < 2
};

// Waiting times between consecutive starts (sorted here).
inline WaitStats wait_stats(std::vector<double> starts) {
  WaitStats w;
  std::sort(starts.begin(), starts.end());
  w.n = starts.size() > 1 ? starts.size() - 1 : 0;
  w.mean = w.std_dev = w.cv = nan();
  if (w.n == 0) return w;
  double sum = 0.0;
  for (size_t k = 1; k < starts.size(); ++k) sum += starts[k] - starts[k - 1];
  w.mean = sum / static_cast<double>(w.n);
  if (w.n < 2) return w;
  double ss = 0.0;
  for (size_t k = 1; k < starts.size(); ++k) {
    const double d = starts[k] - starts[k - 1] - w.mean;
    ss += d * d;
  }
  w.std_dev = std::sqrt(ss / static_cast<double>(w.n - 1));
  w.cv = w.mean > 0.0 ? w.std_dev / w.mean : nan();
  return w;
}

}  // namespace analyze
}  // namespace demsim

#endif
