// radius_dist.cpp - quantile tables of the radius distributions (radius_dist.h).
#include "radius_dist.h"

#include <cmath>
#include <string>

#include "errors.h"
#include "numfmt.h"

namespace demsim {

double normal_quantile(double p) {
  // P. J. Acklam's algorithm: rational approximations on the central region and the
  // tails (relative error 1.15e-9), then one Halley step on erfc for full precision.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425, hi = 1.0 - lo;
  double x;
  if (p < lo) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= hi) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

std::vector<double> radius_table(const RadiusDistDef& def) {
  std::vector<double> t;
  if (def.dist == RadiusDist::Mono) return t;
  if (def.dist != RadiusDist::Lognormal && !(def.r_max > def.r_min)) {
    throw UsageError("bad value for key 'r_max': " + format_double(def.r_max) + " must be > r_min (" +
                     format_double(def.r_min) + ")");
  }
  const int n = kRadiusTableSize;
  t.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n;
    double r = 0.0;
    switch (def.dist) {
      case RadiusDist::Uniform:
        r = def.r_min + u * (def.r_max - def.r_min);
        break;
      case RadiusDist::Lognormal:
        r = def.radius * std::exp(def.sigma * normal_quantile(u));
        break;
      case RadiusDist::Powerlaw: {
        const double s = 1.0 - def.exponent;  // CDF ~ r^s (s != 0), or ln r (s == 0)
        if (std::fabs(s) < 1e-12) {
          r = def.r_min * std::pow(def.r_max / def.r_min, u);
        } else {
          const double a = std::pow(def.r_min, s), b = std::pow(def.r_max, s);
          r = std::pow(a + u * (b - a), 1.0 / s);
        }
        break;
      }
      case RadiusDist::Mono:
        break;
    }
    if (!(r > 0.0) || !std::isfinite(r)) {
      throw UsageError("the radius distribution gives a radius " + format_double(r) +
                       " (check radius, r_min, r_max, r_sigma, r_exponent)");
    }
    t.push_back(r);
  }
  return t;
}

}  // namespace demsim
