// test_stress.cpp - identities of the disc stresses (docs/model.md "Stress per disc, eqs
// (16)-(22)") in sheared and resting packings of the paper's box: the antisymmetric part
// is the viscous torque, the global virial identity (exact with the contact lever, with
// an overlap term with the radius lever), and the static mean disc stress = box stress.
//
// Definitions used (dem.h): V sigma_ik = sum_c F_i^c (x_k^c - x_k) - M_ik, V = pi r^2,
// x^c = x + lever n, M = (I/2) [[-omega^2, -alpha], [alpha, -omega^2]]; the force on disc
// i of a contact is -fn n + fs t, t = (-ny, nx), the other disc of a pair gets the
// opposite at x_j - lever_j n; a wall contact's force is the wall's force on the disc.
#include <iostream>
#include <string>

#include "measure_util.h"

using namespace demtest;
using namespace demtest::measure;

namespace {

// Sum over contacts of |F^c| * lever, per disc: the magnitude of the contact terms of
// V sigma (every component of F (x) (lever n) is at most |F| lever in magnitude).
std::vector<double> contact_term_magnitude(const dem_params& p, const std::vector<dem_disc_state>& d,
                                           const std::vector<dem_contact>& cs) {
  std::vector<double> m(d.size(), 0.0);
  for (const dem_contact& c : cs) {
    const double f = std::hypot(c.fn, c.fs);
    m[c.i] += f * lever(p, d[c.i].r, c.overlap);
    if (c.kind == DEM_CONTACT_DISC) m[c.j] += f * lever(p, d[c.j].r, c.overlap);
  }
  return m;
}

// The global virial identity of docs/model.md at the current state of w:
//   L = sum_j V_j sigma_j + sum_j (m_j a_j - f_v,j) (x) x_j + sum_j M_j,
//   R = sum_w F_w (x) x_w  [+ sum_pairs F_i (x) (h n) when with_overlap_term],
// with f_v = -cv v. Derivation: summing the definition over discs, sum_c F^c (x) x^c
// minus (sum_c F^c) (x) x_j, and sum_c F^c = m a - f_v (a = f/m with f = contacts +
// viscous). A pair puts F on i at x_i + l_i n and -F on j at x_j - l_j n: together
// F (x) (x_i - x_j + (l_i + l_j) n) = F (x) ((l_i + l_j - d) n), d = |x_j - x_i|. With the
// contact lever l_i + l_j = r_i + r_j - h = d: nothing. With the radius lever
// l_i + l_j - d = h: the pair adds + F_i (x) (h n) (F_i the force on the lower disc i, n
// from i to j), i.e. F_i times the vector from j's contact point x_j - r_j n to i's
// x_i + r_i n. *overlap receives that sum (computed whether or not it is used).
struct Virial {
  Tensor lhs, rhs, overlap;
  double internal = 0;  // sum over contacts of |F| (l_i + l_j): round-off scale of V sigma
};
Virial virial(const dem_world* w, bool with_overlap_term) {
  const dem_params p = params_of(w);
  const std::vector<dem_disc_state> d = discs_of(w);
  const std::vector<dem_stress> sig = stresses_of(w);
  const std::vector<dem_contact> cs = contacts(w);
  Virial v;
  for (size_t j = 0; j < d.size(); ++j) {
    const dem_disc_state& s = d[j];
    const double V = kPi * s.r * s.r;
    const double vs[2][2] = {{V * sig[j].s11, V * sig[j].s12}, {V * sig[j].s21, V * sig[j].s22}};
    const double fc[2] = {s.m * s.ax + p.cv * s.vx, s.m * s.ay + p.cv * s.vy};  // m a - f_v
    const double x[2] = {s.x, s.y};
    const double hI = s.inertia / 2;
    const double M[2][2] = {{-hI * s.omega * s.omega, -hI * s.alpha}, {hI * s.alpha, -hI * s.omega * s.omega}};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        v.lhs.add(a, b, vs[a][b]);
        v.lhs.add(a, b, fc[a] * x[b]);
        v.lhs.add(a, b, M[a][b]);
      }
  }
  for (const dem_contact& c : cs) {
    double f[2];
    force_on_i(c, f);
    const double li = lever(p, d[c.i].r, c.overlap);
    if (c.kind == DEM_CONTACT_WALL) {
      const double xw[2] = {c.cx, c.cy};
      v.rhs.add_outer(f, xw);
      v.internal += std::hypot(c.fn, c.fs) * li;
    } else {
      const double hn[2] = {c.overlap * c.nx, c.overlap * c.ny};
      v.overlap.add_outer(f, hn);
      if (with_overlap_term) v.rhs.add_outer(f, hn);
      v.internal += std::hypot(c.fn, c.fs) * (li + lever(p, d[c.j].r, c.overlap));
    }
  }
  return v;
}

}  // namespace

// docs/model.md: sigma_12 - sigma_21 = (viscous torque)/V = -cv_rot omega / V for every disc.
// From the definition: V (s12 - s21) = -(torque of the contact forces) - (M12 - M21)
// = -tau_c + I alpha = tau_viscous. Checked for every disc at every one of 2000 shear
// steps. Tolerance 1e-9 of the disc's stress scale (the magnitudes of its terms: sum_c
// |F| lever + I |alpha| + I omega^2 + cv_rot |omega|, over V); round-off is ~1e-15 of it.
TEST(StressIdentity, AntisymmetricPartIsTheViscousTorqueAtEveryShearStep) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 0);
  ASSERT_FALSE(HasFatalFailure());
  const dem_params p = params_of(tw);
  ASSERT_GT(p.cv_rot, 0.0);
  double worst = 0, strongest = 0;  // worst error / scale; largest |cv_rot omega/V| / scale
  long checked = 0;
  for (int n = 1; n <= 2000; ++n) {
    step(tw, 1);
    ASSERT_FALSE(HasFatalFailure());
    const std::vector<dem_disc_state> d = discs_of(tw);
    const std::vector<dem_stress> sig = stresses_of(tw);
    const std::vector<double> cm = contact_term_magnitude(p, d, contacts(tw));
    for (size_t j = 0; j < d.size(); ++j) {
      const double V = kPi * d[j].r * d[j].r;
      const double visc = -p.cv_rot * d[j].omega / V;
      const double scale = (cm[j] + d[j].inertia * (std::fabs(d[j].alpha) + d[j].omega * d[j].omega)) / V +
                           std::fabs(visc);
      const double err = std::fabs((sig[j].s12 - sig[j].s21) - visc);
      ASSERT_LE(err, 1e-9 * scale) << "disc " << j << " shear step " << n << ": s12 - s21 = "
                                   << sig[j].s12 - sig[j].s21 << ", -cv_rot omega / V = " << visc;
      if (scale > 0) {
        worst = std::fmax(worst, err / scale);
        strongest = std::fmax(strongest, std::fabs(visc) / scale);
      }
      ++checked;
    }
  }
  // Not vacuous: somewhere the viscous torque is far above the tolerance (a kernel that
  // left it out of alpha, or out of the stress, would fail there).
  EXPECT_GT(strongest, 1e-5);
  std::cout << "[ measured ] antisymmetric part: " << checked << " disc-steps, worst error " << worst
            << " of the scale; largest viscous part " << strongest << " of the scale\n";
  RecordProperty("antisym_worst_relative_error", std::to_string(worst));
}

// The global identity with the contact lever (both discs of a pair at one point): exact
// to round-off at every one of 2000 shear steps, four walls (positions are not wrapped).
// Tolerance 1e-9 of the sum of the magnitudes of all the terms (round-off ~1e-15 of it).
TEST(StressIdentity, GlobalVirialHoldsAtEveryShearStepWithTheContactLever) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.lever = DEM_LEVER_CONTACT;
  prepare_sheared(tw, p, fast_protocol(), 0);
  ASSERT_FALSE(HasFatalFailure());
  double worst = 0;
  for (int n = 1; n <= 2000; ++n) {
    step(tw, 1);
    ASSERT_FALSE(HasFatalFailure());
    const Virial v = virial(tw, false);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const double scale = v.lhs.mag[a][b] + v.rhs.mag[a][b] + v.internal;
        const double err = std::fabs(v.lhs.t[a][b] - v.rhs.t[a][b]);
        ASSERT_LE(err, 1e-9 * scale) << "component " << a << b << " shear step " << n << ": lhs "
                                     << v.lhs.t[a][b] << " rhs " << v.rhs.t[a][b];
        worst = std::fmax(worst, err / scale);
      }
  }
  std::cout << "[ measured ] virial, contact lever: worst error " << worst << " of the term magnitudes\n";
}

// The same with the default radius lever: the two contact points of a pair are h n apart
// and each pair adds F_i (x) (h n) (derivation at virial()). Holds to round-off with that
// term at every one of 2000 shear steps; the term itself is far above the tolerance
// (so a wrong sign, or leaving it out, fails), and is compressive along n (-fn h n n).
TEST(StressIdentity, GlobalVirialWithTheRadiusLeverHasThePairOverlapTerm) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 0);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_EQ(params_of(tw).lever, DEM_LEVER_RADIUS);
  double worst = 0, term = 0;
  for (int n = 1; n <= 2000; ++n) {
    step(tw, 1);
    ASSERT_FALSE(HasFatalFailure());
    const Virial v = virial(tw, true);
    double mags = 0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const double scale = v.lhs.mag[a][b] + v.rhs.mag[a][b] + v.internal;
        const double err = std::fabs(v.lhs.t[a][b] - v.rhs.t[a][b]);
        ASSERT_LE(err, 1e-9 * scale) << "component " << a << b << " shear step " << n << ": lhs "
                                     << v.lhs.t[a][b] << " rhs " << v.rhs.t[a][b] << " (overlap term "
                                     << v.overlap.t[a][b] << ")";
        worst = std::fmax(worst, err / scale);
        mags += scale;
      }
    // The overlap term's trace is -sum fn h < 0 (t.n = 0): compression.
    EXPECT_LT(v.overlap.t[0][0] + v.overlap.t[1][1], 0.0) << "shear step " << n;
    term = std::fmax(term, v.overlap.max_abs() / mags);
  }
  EXPECT_GT(term, 1e-6) << "the overlap term must be far above the 1e-9 tolerance";
  std::cout << "[ measured ] virial, radius lever: worst error " << worst
            << " of the term magnitudes; overlap term up to " << term << " of them\n";
}

namespace {

// Consolidation (walls at 5 per unit time) and rest (default rest criterion and time
// limit): the world is left at the first shear step, whose forces are those of the
// resting packing (the belts start after the force pass). Fails if rest timed out.
void prepare_at_rest(TestWorld& tw, dem_lever lev) {
  dem_params p = dem_default_params();
  p.lever = lev;
  dem_protocol_def q = dem_default_protocol_def();
  q.compact_speed = 5.0;
  prepare_sheared(tw, p, q, 0);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  const dem_stats st = stats(tw);
  ASSERT_EQ(st.warnings & DEM_WARN_REST_TIMEOUT, 0u) << "the packing did not come to rest";
  ASSERT_EQ(st.warnings & DEM_WARN_DEEP_OVERLAP, 0u);
  ASSERT_LT(st.max_speed, q.rest_speed);
}

struct StaticCheck {
  Tensor mean;      // sum_j V_j sigma_j / A
  double box[4];    // dem_get_box_stress
  Tensor overlap;   // sum_pairs F_i (x) (h n) / A
  double scale = 0; // largest |box component|
};
StaticCheck static_check(const dem_world* w) {
  StaticCheck s;
  const double A = box_area(w);
  const std::vector<dem_disc_state> d = discs_of(w);
  const std::vector<dem_stress> sig = stresses_of(w);
  for (size_t j = 0; j < d.size(); ++j) {
    const double V = kPi * d[j].r * d[j].r;
    s.mean.add(0, 0, V * sig[j].s11 / A);
    s.mean.add(0, 1, V * sig[j].s12 / A);
    s.mean.add(1, 0, V * sig[j].s21 / A);
    s.mean.add(1, 1, V * sig[j].s22 / A);
  }
  EXPECT_EQ(dem_get_box_stress(w, s.box), DEM_OK);
  for (const dem_contact& c : contacts(w)) {
    if (c.kind != DEM_CONTACT_DISC) continue;
    double f[2];
    force_on_i(c, f);
    const double hn[2] = {c.overlap * c.nx, c.overlap * c.ny};
    s.overlap.add_outer(f, hn, 1.0 / A);
  }
  for (int k = 0; k < 4; ++k) s.scale = std::fmax(s.scale, std::fabs(s.box[k]));
  return s;
}

}  // namespace

// A resting packing: the virial identity with m a - f_v ~ 0 and M ~ 0 reduces (contact
// lever) to sum V sigma = sum_w F_w (x) x_w, i.e. the area-weighted mean disc stress is
// the box stress. What is left is the out-of-balance and viscous terms of a packing with
// every |v| < rest_speed: within 1e-3 of the largest box-stress component.
TEST(StressStatic, MeanDiscStressIsTheBoxStressAtRestWithTheContactLever) {
  TestWorld& tw = shared_world();
  prepare_at_rest(tw, DEM_LEVER_CONTACT);
  ASSERT_FALSE(HasFatalFailure());
  const StaticCheck s = static_check(tw);
  ASSERT_LT(s.box[0], 0.0) << "compressed";
  ASSERT_LT(s.box[3], 0.0) << "compressed";
  double worst = 0;
  for (int k = 0; k < 4; ++k) {
    const double diff = s.mean.t[k / 2][k % 2] - s.box[k];
    EXPECT_LE(std::fabs(diff), 1e-3 * s.scale) << "component " << k << ": mean " << s.mean.t[k / 2][k % 2]
                                                << " box " << s.box[k];
    worst = std::fmax(worst, std::fabs(diff) / s.scale);
  }
  std::cout << "[ measured ] contact lever at rest: |mean - box| up to " << worst << " of max|box| ("
            << s.scale << ")\n";
  RecordProperty("static_contact_lever_relative_difference", std::to_string(worst));
}

// With the radius lever the same resting comparison is off by the pairs' overlap term
// over A (test GlobalVirialWithTheRadiusLeverHasThePairOverlapTerm): mean - box equals
// overlap / A within the same 1e-3, while mean - box alone exceeds 1e-3 (the overlap
// term is ~ h/(2r) ~ a few % of the stress), so the 1e-3 agreement needs the contact
// lever or the correction.
TEST(StressStatic, RadiusLeverMeanDiscStressDiffersFromTheBoxStressByTheOverlapTerm) {
  TestWorld& tw = shared_world();
  prepare_at_rest(tw, DEM_LEVER_RADIUS);
  ASSERT_FALSE(HasFatalFailure());
  const StaticCheck s = static_check(tw);
  double worst = 0, uncorrected = 0;
  for (int k = 0; k < 4; ++k) {
    const double diff = s.mean.t[k / 2][k % 2] - s.box[k];
    const double corr = s.overlap.t[k / 2][k % 2];
    EXPECT_LE(std::fabs(diff - corr), 1e-3 * s.scale)
        << "component " << k << ": mean - box " << diff << ", overlap term / A " << corr;
    worst = std::fmax(worst, std::fabs(diff - corr) / s.scale);
    uncorrected = std::fmax(uncorrected, std::fabs(diff) / s.scale);
  }
  EXPECT_GT(uncorrected, 1e-3) << "without the overlap term the radius lever would agree too";
  std::cout << "[ measured ] radius lever at rest: |mean - box - overlap/A| up to " << worst
            << ", |mean - box| up to " << uncorrected << " of max|box| (" << s.scale << ")\n";
  RecordProperty("static_radius_lever_uncorrected_relative_difference", std::to_string(uncorrected));
}
