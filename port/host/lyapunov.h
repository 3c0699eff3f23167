// lyapunov.h - `demsim lyapunov`: predictability of the stick-slip experiments.
//
// Two worlds share the consolidated packing at the start of the shear phase; in one of
// them, the twin, a disc is moved by eps along x or y (dem_move_disc: nothing else
// changes; the reference is exactly the trajectory of `demsim run`). Both are stepped in
// lock step and the CSV on stdout gives their separation against the time since the
// shear start. The summary (stderr, and summary=FILE as a one-row CSV) gives a fit of
// ln d(t) over the growth window (README "Predictability: demsim lyapunov").
#ifndef DEMSIM_LYAPUNOV_H
#define DEMSIM_LYAPUNOV_H

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace demsim {

extern const char* const kLyapunovHeader;         // stdout: "step,t,d_pos,...,state_hash_ref"
extern const char* const kLyapunovSummaryHeader;  // summary=FILE: "U,seed,...,d_pos_max"

// The keys demsim lyapunov adds to the run keys.
struct LyapunovOptions {
  double perturb_at = 0.0;   // perturb_at=: shear time before the twin is made (>= 0, < shear_time)
  double eps = 1e-12;        // eps=: size of the displacement (>= 0; 0 gives twin runs)
  bool disc_given = false;   // perturb_disc= given; else the disc nearest the box centre
  uint64_t disc = 0;         // perturb_disc=
  int dir = 0;               // perturb_dir=x|y: 0 x, 1 y
  double tau = 0.0;          // tau=: time scale of d_phase (> 0); 0: sqrt(mass / cn)
  double fit_from = 1e3;     // fit_from=: window starts when d_pos >= fit_from * d0  (> 1)
  double fit_to = 1e-3;      // fit_to=: window ends when d_pos >= fit_to * r_mean    (> 0)
  double horizon = 0.1;      // horizon=: predictability horizon at d_pos = horizon * r_mean (> 0)
  std::string summary_path;  // summary=FILE: the summary as a one-row CSV
};

// Every key demsim lyapunov takes beyond the run keys: "  key=default  meaning" lines.
void print_lyapunov_key_help(std::FILE* out);

// Takes the lyapunov keys out of args into the result; the other arguments go to
// run_args unchanged, in order. Throws UsageError (bad value, a key twice).
LyapunovOptions parse_lyapunov_keys(const std::vector<std::string>& args,
                                    std::vector<std::string>& run_args);

// The fit of ln d(t) over the growth window (a pure function of the rows).
struct GrowthFit {
  std::string status;      // "ok": d reached d_hi, the window ends there;
                           // "unsaturated": d never reached d_hi, the window ends at the
                           //   maximum of d, less than the window's length before the end;
                           // "plateau": the same, but d stayed at or below that maximum
                           //   for longer than the window (growth stopped: a frozen or
                           //   jammed state), so the slope is that of a transient;
                           // "no_growth": d never reached d_lo; "short": fewer than 3 rows
  size_t first = 0, last = 0;  // rows of the window, inclusive
  size_t n = 0;                // rows in the fit
  double t_start = 0.0, t_end = 0.0;
  double slope = 0.0;       // least-squares slope of ln d against t: lambda per unit time
  double slope_se = 0.0;    // its standard error from the residuals (rows are correlated:
                            // read it as a lower bound of the uncertainty)
  double intercept = 0.0;   // ln d at t = 0 of the fitted line
  double r2 = 0.0;          // coefficient of determination of the fit
  double secant = 0.0;      // (ln d[last] - ln d[first]) / (t[last] - t[first])
};

// Window: from the first row with d >= d_lo to the first later row with d >= d_hi (that
// row included), or, when d never reaches d_hi, to the first row of the maximum of d
// after the window's start. Rows with d <= 0 are left out of the fit. t must increase.
// slope etc. are NaN for no_growth and short.
inline GrowthFit fit_growth(const std::vector<double>& t, const std::vector<double>& d,
                            double d_lo, double d_hi);

// t of the first row at or after `from` with d >= level; NaN when there is none.
inline double first_reaching(const std::vector<double>& t, const std::vector<double>& d,
                             double level, size_t from = 0);

// demsim lyapunov [key=value ...]: returns the exit code; throws UsageError (nothing on
// stdout) or RunError (a kernel failure before output started).
int execute_lyapunov(const std::vector<std::string>& args);

// ---- The fit and the crossing, header-only (a test needs none of demsim's objects) ----

inline double first_reaching(const std::vector<double>& t, const std::vector<double>& d, double level,
                             size_t from) {
  for (size_t i = from; i < d.size() && i < t.size(); ++i) {
    if (d[i] >= level) return t[i];
  }
  return std::numeric_limits<double>::quiet_NaN();
}

inline GrowthFit fit_growth(const std::vector<double>& t, const std::vector<double>& d, double d_lo,
                            double d_hi) {
  GrowthFit f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.slope = f.slope_se = f.intercept = f.r2 = f.secant = nan;
  f.t_start = f.t_end = nan;
  const size_t n = t.size() < d.size() ? t.size() : d.size();
  size_t first = n;
  for (size_t i = 0; i < n && first == n; ++i) {
    if (d[i] >= d_lo) first = i;
  }
  if (first == n) {
    f.status = "no_growth";
    return f;
  }
  size_t last = n;
  for (size_t i = first; i < n && last == n; ++i) {
    if (d[i] >= d_hi) last = i;
  }
  const bool saturated = last < n;
  if (!saturated) {  // the window ends at the (first) maximum of d after its start
    last = first;
    for (size_t i = first; i < n; ++i) {
      if (d[i] > d[last]) last = i;
    }
  }
  f.first = first;
  f.last = last;
  f.t_start = t[first];
  f.t_end = t[last];
  // Least squares of y = ln d on t, centred for accuracy.
  double st = 0.0, sy = 0.0;
  size_t m = 0;
  for (size_t i = first; i <= last; ++i) {
    if (!(d[i] > 0.0)) continue;
    st += t[i];
    sy += std::log(d[i]);
    ++m;
  }
  f.n = m;
  if (m < 3) {
    f.status = "short";
    return f;
  }
  const double tm = st / static_cast<double>(m), ym = sy / static_cast<double>(m);
  double stt = 0.0, sty = 0.0, syy = 0.0;
  for (size_t i = first; i <= last; ++i) {
    if (!(d[i] > 0.0)) continue;
    const double a = t[i] - tm, b = std::log(d[i]) - ym;
    stt += a * a;
    sty += a * b;
    syy += b * b;
  }
  f.slope = sty / stt;
  f.intercept = ym - f.slope * tm;
  const double sse = syy - f.slope * sty;  // residual sum of squares
  f.slope_se = std::sqrt((sse > 0.0 ? sse : 0.0) / static_cast<double>(m - 2) / stt);
  f.r2 = syy > 0.0 ? 1.0 - (sse > 0.0 ? sse : 0.0) / syy : 1.0;
  if (d[first] > 0.0 && d[last] > 0.0 && t[last] > t[first]) {
    f.secant = (std::log(d[last]) - std::log(d[first])) / (t[last] - t[first]);
  }
  if (saturated) {
    f.status = "ok";
  } else {  // flat for longer after the maximum than the growth before it took
    f.status = t[n - 1] - t[last] > t[last] - t[first] ? "plateau" : "unsaturated";
  }
  return f;
}

}  // namespace demsim

#endif
