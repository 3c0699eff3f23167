// radius_dist.h - polydisperse discs for demsim run: the radius distributions
// (radius_dist=uniform|lognormal|powerlaw) as quantile tables for dem_rsa_def.radii.
//
// The kernel draws each RSA throw's radius as one entry of the table with equal
// probability, so a table of the distribution's quantiles at (k + 1/2)/n, k = 0..n-1,
// samples it (to within the table's resolution: kRadiusTableSize levels). The table is
// computed here, in the host, with libm (the kernel has no transcendental functions);
// its keys are in the replay sidecar, so `demsim verify` recomputes the same table on
// the same platform.
#ifndef DEMSIM_RADIUS_DIST_H
#define DEMSIM_RADIUS_DIST_H

#include <vector>

namespace demsim {

enum class RadiusDist { Mono = 0, Uniform = 1, Lognormal = 2, Powerlaw = 3 };  // key order

struct RadiusDistDef {
  RadiusDist dist = RadiusDist::Mono;
  double radius = 1.0;    // mono: the radius; lognormal: the median
  double r_min = 0.5;     // uniform, powerlaw: support [r_min, r_max]
  double r_max = 1.5;
  double sigma = 0.25;    // lognormal: standard deviation of ln r
  double exponent = 2.5;  // powerlaw: density p(r) ~ r^-exponent on [r_min, r_max]
};

constexpr int kRadiusTableSize = 1024;

// The quantile table (empty for Mono). Throws UsageError naming the key for a bad
// combination (r_max <= r_min, ...).
std::vector<double> radius_table(const RadiusDistDef& def);

// The standard normal quantile function (Acklam's rational approximation refined by one
// Halley step: relative error below 1e-15 on (0, 1)).
double normal_quantile(double p);

}  // namespace demsim

#endif
