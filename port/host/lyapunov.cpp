// lyapunov.cpp - `demsim lyapunov`: predictability of the stick-slip experiments.
//
// The reference world runs the plan of `demsim run` (same keys, exp= too) up to the step
// at which the shear phase begins (or perturb_at later). Its snapshot is loaded into a
// second world, the twin, and the twin's disc k is moved by eps along x or y with
// dem_move_disc, which changes nothing else (velocities, accelerations, contact
// histories kept; the twin's ledger restarts). The reference gets no call at all: it is
// bit for bit the trajectory of `demsim run` with the same keys (its dem_state_hash is
// the state_hash_ref column, equal to the state_hash of run's series at the same step),
// whichever disc is moved. With eps = 0 the move is no change at all, so the two worlds
// stay bit-identical (same_state column). Then both are stepped one step at a time, in
// lock step, until shear_time.
#include "lyapunov.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>

#include "csv_out.h"
#include "errors.h"
#include "exp_file.h"
#include "experiment.h"
#include "kernel_check.h"
#include "keys.h"
#include "numfmt.h"
#include "progress.h"

namespace demsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The output keys (keys.h) are refused; their intervals (stress_every, contacts_every,
// checkpoint_every) are accepted and have no effect, so the experiment files of exp= work
// unchanged.

// The keys of demsim lyapunov beyond the run keys: the same key system as demsim run
// (keys.h), one table.
const std::vector<KeySpec>& lyapunov_keys() {
  static const std::vector<KeySpec> keys = [] {
    auto no_default = [](KeySpec k, const char* shown) {
      k.def = nullptr;
      k.shown = shown;
      return k;
    };
    return std::vector<KeySpec>{
        real_key("perturb_at", "0", 0.0, false, "time after the shear start at which the twin is made and perturbed"),
        real_key("eps", "1e-12", 0.0, false, "size of the displacement of the perturbed disc (0: twin runs, d = 0)"),
        no_default(whole_key("perturb_disc", "0", 0, 0xffffffffu,
                             "disc moved (id), default the disc nearest the box centre"),
                   "centre"),
        choice_key("perturb_dir", "x", "x|y", "direction of the displacement"),
        no_default(real_key("tau", "1", 0.0, true, "time scale of d_phase = sqrt(d_pos^2 + tau^2 d_vel^2)"),
                   "sqrt(mass/cn)"),
        real_key("fit_from", "1e3", 1.0, true, "fit window starts when d_pos >= fit_from * d0 (> 1)"),
        real_key("fit_to", "1e-3", 0.0, true, "fit window ends when d_pos >= fit_to * r_mean (> 0)"),
        real_key("horizon", "0.1", 0.0, true, "predictability horizon: first t with d_pos >= horizon * r_mean"),
        path_key("summary", "write the summary to FILE as a one-row CSV (also on stderr)"),
    };
  }();
  return keys;
}

// The separation of the two worlds now.
struct Separation {
  double d_pos = 0.0, d_vel = 0.0, d_phase = 0.0, d_max = 0.0;
  bool same_state = false;
  double ke_ref = 0.0, ke_pert = 0.0;  // kinetic energies of the two worlds
  uint64_t hash_ref = 0;               // dem_state_hash of the reference (run's state_hash)
};

Separation separation(const dem_world* a, const dem_world* b, uint32_t n, double tau,
                      double period, uint64_t step) {
  Separation s;
  double sp = 0.0, sv = 0.0, mx = 0.0;
  for (uint32_t i = 0; i < n; ++i) {
    dem_disc_state p, q;
    check(dem_get_disc(a, i, &p), "dem_get_disc", step);
    check(dem_get_disc(b, i, &q), "dem_get_disc", step);
    double dx = p.x - q.x;
    if (period > 0.0) dx -= period * std::nearbyint(dx / period);  // minimum image
    const double dy = p.y - q.y;
    const double dvx = p.vx - q.vx, dvy = p.vy - q.vy, dw = (p.omega - q.omega) * p.r;
    const double d2 = dx * dx + dy * dy;
    sp += d2;
    sv += dvx * dvx + dvy * dvy + dw * dw;
    if (d2 > mx) mx = d2;
  }
  s.d_pos = std::sqrt(sp);
  s.d_vel = std::sqrt(sv);
  s.d_phase = std::sqrt(sp + tau * tau * sv);
  s.d_max = std::sqrt(mx);
  uint64_t ha = 0, hb = 0;
  check(dem_state_hash(a, &ha), "dem_state_hash", step);
  check(dem_state_hash(b, &hb), "dem_state_hash", step);
  s.same_state = ha == hb;
  s.hash_ref = ha;
  dem_stats sa, sb;
  check(dem_get_stats(a, &sa), "dem_get_stats", step);
  check(dem_get_stats(b, &sb), "dem_get_stats", step);
  s.ke_ref = sa.kinetic_energy;
  s.ke_pert = sb.kinetic_energy;
  return s;
}

void field(std::string& out, double v) {
  out += ',';
  append_double(out, v);
}

void append_row(std::string& out, uint64_t step, double t, const Separation& s) {
  append_u64(out, step);
  field(out, t);
  field(out, s.d_pos);
  field(out, s.d_vel);
  field(out, s.d_phase);
  field(out, s.d_max);
  field(out, std::log10(s.d_pos));  // -inf for 0 (pandas reads it)
  field(out, std::log10(s.d_phase));
  out += s.same_state ? ",1" : ",0";
  field(out, s.ke_ref);
  field(out, s.ke_pert);
  out += ',';
  append_hex16(out, s.hash_ref);
  out += '\n';
}

uint64_t world_step(const dem_world* w) {
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  return s.step;
}

// The disc nearest the centre of the walls (lowest id on a tie).
uint32_t centre_disc(const dem_world* w, uint32_t n) {
  dem_wall_state l, r, b, t;
  check(dem_get_wall(w, DEM_WALL_LEFT, &l), "dem_get_wall", 0);
  check(dem_get_wall(w, DEM_WALL_RIGHT, &r), "dem_get_wall", 0);
  check(dem_get_wall(w, DEM_WALL_BOTTOM, &b), "dem_get_wall", 0);
  check(dem_get_wall(w, DEM_WALL_TOP, &t), "dem_get_wall", 0);
  const double cx = 0.5 * (l.position + r.position), cy = 0.5 * (b.position + t.position);
  uint32_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (uint32_t i = 0; i < n; ++i) {
    dem_disc_state s;
    check(dem_get_disc(w, i, &s), "dem_get_disc", 0);
    const double d2 = (s.x - cx) * (s.x - cx) + (s.y - cy) * (s.y - cy);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

void warn_fp_env() {
  if (!dem_fp_env_ok()) {
    std::fputs("demsim: warning: the floating-point unit flushes subnormals to zero (FTZ/DAZ): "
               "results will not be bit-reproducible\n", stderr);
  }
}

std::string num(double v) { return format_double(v); }
// Six significant digits, for the human lines on stderr (the CSVs round-trip).
std::string g6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

const char* const kLyapunovHeader =
    "step,t,d_pos,d_vel,d_phase,d_max,log10_d_pos,log10_d_phase,same_state,ke_ref,ke_pert,"
    "state_hash_ref";

const char* const kLyapunovSummaryHeader =
    "U,seed,n_discs,perturb_disc,perturb_dir,eps,t_perturb,d0,r_mean,tau,shear_time,t_last,fit_d_lo,"
    "fit_d_hi,status,fit_t_start,fit_t_end,fit_rows,lambda,lambda_se,lambda_secant,fit_r2,"
    "lambda_over_U,horizon_d,t_horizon,U_t_horizon,d_pos_end,d_pos_max,ke_ref_end,ke_pert_end";

void print_lyapunov_key_help(std::FILE* out) { print_key_help(out, lyapunov_keys()); }

LyapunovOptions parse_lyapunov_keys(const std::vector<std::string>& args,
                                    std::vector<std::string>& run_args) {
  Settings k(lyapunov_keys());
  std::vector<std::string> own;
  for (const std::string& a : args) {
    const size_t eq = a.find('=');
    const std::string_view name = eq == std::string::npos ? std::string_view() : std::string_view(a).substr(0, eq);
    if (k.has(name)) own.push_back(a);
    else run_args.push_back(a);
  }
  k.apply_all(own);
  LyapunovOptions o;
  o.perturb_at = k.real("perturb_at");
  o.eps = k.real("eps");
  o.disc_given = k.given("perturb_disc");
  o.disc = k.whole("perturb_disc");
  o.dir = k.choice("perturb_dir");
  o.tau = k.given("tau") ? k.real("tau") : 0.0;
  o.fit_from = k.real("fit_from");
  o.fit_to = k.real("fit_to");
  o.horizon = k.real("horizon");
  o.summary_path = k.path("summary");
  return o;
}

namespace {

// ---- The phases of demsim lyapunov ---------------------------------------------------------

// What the run needs: its options, the run's plan (exp= too, as demsim run), the time
// scale of d_phase, the x period of the distances.
struct LyapunovSetup {
  LyapunovOptions opt;
  RunPlan plan;
  double tau = 0.0, period = 0.0;
};

LyapunovSetup setup_lyapunov(const std::vector<std::string>& args) {
  LyapunovSetup u;
  std::vector<std::string> run_args;
  u.opt = parse_lyapunov_keys(args, run_args);
  const Settings settings = run_settings(run_args);
  for (const char* k : kOutputKeys) {
    if (settings.given(k)) {
      throw UsageError(std::string("key '") + k +
                       "' has no meaning for demsim lyapunov (it writes the separation on stdout "
                       "and summary=FILE)");
    }
  }
  u.plan = plan_run(settings);
  if (u.opt.perturb_at > 0.0 && !(u.opt.perturb_at < u.plan.shear_time)) {
    throw UsageError("key 'perturb_at' (" + num(u.opt.perturb_at) + ") must be below shear_time (" +
                     num(u.plan.shear_time) + ")");
  }
  if (!u.opt.summary_path.empty() && u.opt.summary_path == u.plan.init_path) {
    throw UsageError("keys 'init' and 'summary' name the same file '" + u.opt.summary_path + "'");
  }
  u.tau = u.opt.tau > 0.0 ? u.opt.tau : std::sqrt(settings.real("mass") / u.plan.params.disc.cn);
  u.period = u.plan.params.periodic_x ? u.plan.params.box_right - u.plan.params.box_left : 0.0;
  return u;
}

// Phase 1: the reference up to the step at which the shear phase begins, then perturb_at
// of shear alone. Returns the step; *shear_start the shear's first.
uint64_t run_reference(dem_world* ref, const LyapunovSetup& u, Progress& progress, uint64_t* shear_start) {
  const RunPlan& plan = u.plan;
  const double dt = plan.params.dt;
  uint64_t step = world_step(ref);
  while (dem_world_phase(ref) != DEM_PHASE_SHEAR) {
    if (step >= plan.max_steps) {
      throw RunError("max_steps=" + std::to_string(plan.max_steps) + " reached before the shear phase began (phase " +
                     dem_phase_str(dem_world_phase(ref)) + ")");
    }
    const dem_phase phase = dem_world_phase(ref);
    uint32_t done = 0;
    const dem_status s = dem_step(ref, 1, &done);
    step += done;
    check(s, "dem_step", step + 1);
    progress.tick(step, static_cast<double>(step) * dt, phase, 0.0, plan.shear_time);
  }
  *shear_start = dem_phase_start_step(ref);
  while (static_cast<double>(step - *shear_start) * dt < u.opt.perturb_at) {
    if (step >= plan.max_steps) {
      throw RunError("max_steps=" + std::to_string(plan.max_steps) + " reached before perturb_at");
    }
    uint32_t done = 0;
    const dem_status s = dem_step(ref, 1, &done);
    step += done;
    check(s, "dem_step", step + 1);
    progress.tick(step, static_cast<double>(step) * dt, DEM_PHASE_SHEAR,
                  static_cast<double>(step - *shear_start) * dt, plan.shear_time);
  }
  progress.clear();
  return step;
}

// Phase 2: the twin, the reference's state through a snapshot, with only its disc k
// moved by eps.
struct Twin {
  dem_world* world = nullptr;
  uint32_t n = 0, k = 0;
  double r_mean = 0.0;
};

Twin make_twin(dem_world* ref, WorldMemory& mem, const LyapunovOptions& opt, uint64_t step) {
  Twin t;
  t.n = dem_disc_count(ref);
  if (t.n == 0) throw UsageError("no discs: nothing to perturb");
  double r_sum = 0.0;
  for (uint32_t i = 0; i < t.n; ++i) {
    dem_disc_state s;
    check(dem_get_disc(ref, i, &s), "dem_get_disc", step);
    r_sum += s.r;
  }
  t.r_mean = r_sum / t.n;
  size_t size = 0, written = 0;
  check(dem_snapshot_size(ref, &size), "dem_snapshot_size", step);
  std::vector<unsigned char> snap(size);
  check(dem_snapshot_save(ref, snap.data(), snap.size(), &written), "dem_snapshot_save", step);
  check(dem_snapshot_load(mem.data(), mem.bytes(), snap.data(), written, &t.world), "dem_snapshot_load", step);
  t.k = opt.disc_given ? static_cast<uint32_t>(opt.disc) : centre_disc(ref, t.n);
  if (opt.disc_given && opt.disc >= t.n) {
    throw UsageError("bad value for key 'perturb_disc': '" + std::to_string(opt.disc) + "': the packing has " +
                     std::to_string(t.n) + " discs (0.." + std::to_string(t.n - 1) + ")");
  }
  const double dx = opt.dir == 0 ? opt.eps : 0.0, dy = opt.dir == 0 ? 0.0 : opt.eps;
  const dem_status moved = dem_move_disc(t.world, t.k, dx, dy);
  if (moved != DEM_OK) {
    throw UsageError("disc " + std::to_string(t.k) + " moved by eps=" + num(opt.eps) +
                     " is refused by the kernel: " + dem_status_str(moved));
  }
  if (opt.eps > 0.0) {  // the move may round away: half an ulp (double), 2^-32 (fixed)
    dem_disc_state a, b;
    check(dem_get_disc(ref, t.k, &a), "dem_get_disc", step);
    check(dem_get_disc(t.world, t.k, &b), "dem_get_disc", step);
    if (a.x == b.x && a.y == b.y) {
      const double c = opt.dir == 0 ? a.x : a.y;
      throw UsageError("bad value for key 'eps': '" + num(opt.eps) + "': " +
                       (c + opt.eps == c ? "below half an ulp of disc " + std::to_string(t.k) + "'s coordinate (" +
                                               num(c) + ")"
                                         : std::string("below the resolution of the world's number type")) +
                       ": the disc did not move");
    }
  }
  return t;
}

// Phase 3: both worlds stepped together to the end of the shear; the separation every
// output_every steps of shear and at the last step, on stdout.
struct Trace {
  std::vector<double> ts, dpos;
  Separation last{};
  double d0 = 0.0, d_max = 0.0;
  int rc = 0;
};

Trace step_twins(dem_world* ref, const Twin& twin, const LyapunovSetup& u, uint64_t step, uint64_t shear_start,
                 Progress& progress) {
  const RunPlan& plan = u.plan;
  const double dt = plan.params.dt;
  Trace tr;
  std::printf("%s\n", kLyapunovHeader);
  std::string row;
  auto emit = [&](uint64_t s) {
    const double t = static_cast<double>(s - shear_start) * dt;
    tr.last = separation(ref, twin.world, twin.n, u.tau, u.period, s);
    row.clear();
    append_row(row, s, t, tr.last);
    if (std::fwrite(row.data(), 1, row.size(), stdout) != row.size()) throw RunError("cannot write to stdout");
    tr.ts.push_back(t);
    tr.dpos.push_back(tr.last.d_pos);
    if (tr.last.d_pos > tr.d_max) tr.d_max = tr.last.d_pos;
  };
  emit(step);
  tr.d0 = tr.last.d_pos;
  uint64_t last_row = step;
  try {
    while (static_cast<double>(step - shear_start) * dt < plan.shear_time) {
      if (step >= plan.max_steps) {
        throw RunError("max_steps=" + std::to_string(plan.max_steps) + " reached before the end of the shear phase");
      }
      uint32_t done = 0;
      dem_status s = dem_step(ref, 1, &done);
      check(s, "dem_step (reference)", step + 1);
      s = dem_step(twin.world, 1, &done);
      check(s, "dem_step (perturbed)", step + 1);
      ++step;
      if ((step - shear_start) % plan.output_every == 0) {
        emit(step);
        last_row = step;
      }
      progress.tick(step, static_cast<double>(step) * dt, DEM_PHASE_SHEAR,
                    static_cast<double>(step - shear_start) * dt, plan.shear_time);
    }
    if (last_row != step) emit(step);
  } catch (const RunError& e) {
    progress.clear();
    std::fflush(stdout);
    std::fprintf(stderr, "demsim: %s\n", e.what());
    tr.rc = kExitRunError;
  }
  progress.clear();
  if (std::fflush(stdout) != 0 && tr.rc == 0) {
    std::fprintf(stderr, "demsim: cannot write to stdout\n");
    tr.rc = kExitRunError;
  }
  return tr;
}

// Phase 4: the growth fit and the horizon, from the rows written (also after an error:
// what was seen), on stderr and as summary=FILE. Returns the exit status.
int summarize(const LyapunovSetup& u, const Twin& twin, const Trace& tr, uint64_t perturb_step, double t_perturb,
              CsvSink& summary) {
  const LyapunovOptions& opt = u.opt;
  const RunPlan& plan = u.plan;
  int rc = tr.rc;
  const double d0 = tr.d0;
  const double d_lo = opt.fit_from * d0, d_hi = opt.fit_to * twin.r_mean;
  GrowthFit fit;
  if (d0 > 0.0) {
    fit = fit_growth(tr.ts, tr.dpos, d_lo, d_hi);
  } else {
    fit = fit_growth({}, {}, 1.0, 1.0);
    fit.status = "no_perturbation";
  }
  const double horizon_d = opt.horizon * twin.r_mean;
  // A duration: from the perturbation to the first row with d_pos >= horizon_d.
  const double t_horizon = d0 > 0.0 ? first_reaching(tr.ts, tr.dpos, horizon_d) - t_perturb : kNaN;
  const char* dir_word = opt.dir == 0 ? "x" : "y";
  const double U = plan.protocol.shear_speed;
  const double t_last = tr.ts.empty() ? kNaN : tr.ts.back();
  const bool estimated = !std::isnan(fit.slope);

  std::fprintf(stderr, "demsim: lyapunov: U=%s seed=%llu: disc %u of the twin moved by eps=%s along %s "
               "(d0 = %s) at t = %s after the shear start (step %llu); r_mean %s\n",
               num(U).c_str(), static_cast<unsigned long long>(plan.params.seed), twin.k, num(opt.eps).c_str(),
               dir_word, num(d0).c_str(), g6(t_perturb).c_str(), static_cast<unsigned long long>(perturb_step),
               num(twin.r_mean).c_str());
  if (estimated) {
    std::fprintf(stderr, "demsim: lyapunov: lambda = %.4g +- %.2g per unit time (secant %.4g, "
                 "R^2 %.3f), fit of ln d_pos over t = [%s, %s] (%zu rows; window from d_pos >= %s "
                 "to %s): %s\n",
                 fit.slope, fit.slope_se, fit.secant, fit.r2, g6(fit.t_start).c_str(), g6(fit.t_end).c_str(), fit.n,
                 num(d_lo).c_str(), fit.status == "ok" ? num(d_hi).c_str() : "the maximum of d_pos",
                 fit.status == "ok" ? "ok"
                 : fit.status == "plateau"
                     ? "plateau (d_pos stopped growing below fit_to x r_mean: the slope is a transient's)"
                     : "unsaturated (d_pos still below fit_to x r_mean at the end: run longer)");
  } else if (fit.status == "no_growth") {
    std::fprintf(stderr, "demsim: lyapunov: no estimate (no_growth): d_pos never reached %s "
                 "(fit_from x d0) up to t = %s\n", num(d_lo).c_str(), g6(t_last).c_str());
  } else {
    std::fprintf(stderr, "demsim: lyapunov: no estimate (%s)\n", fit.status.c_str());
  }
  if (std::isnan(t_horizon)) {
    std::fprintf(stderr, "demsim: lyapunov: horizon: d_pos stayed below %s (%s r_mean) up to t = %s "
                 "(d_pos at the end %s)\n", num(horizon_d).c_str(), num(opt.horizon).c_str(), g6(t_last).c_str(),
                 g6(tr.ts.empty() ? kNaN : tr.dpos.back()).c_str());
  } else {
    std::fprintf(stderr, "demsim: lyapunov: horizon: d_pos reached %s (%s r_mean) %s after the "
                 "perturbation (wall travel U t = %s)\n", num(horizon_d).c_str(), num(opt.horizon).c_str(),
                 g6(t_horizon).c_str(), g6(U * t_horizon).c_str());
  }
  if (summary.active()) {
    std::string s = std::string(kLyapunovSummaryHeader) + "\n";
    s += num(U);
    s += ',';
    append_u64(s, plan.params.seed);
    s += ',';
    append_u64(s, twin.n);
    s += ',';
    append_u64(s, twin.k);
    s += std::string(",") + dir_word;
    for (double v : {opt.eps, t_perturb, d0, twin.r_mean, u.tau, plan.shear_time, t_last, d_lo, d_hi}) field(s, v);
    s += "," + fit.status;
    field(s, fit.t_start);
    field(s, fit.t_end);
    s += ',';
    append_u64(s, fit.n);
    for (double v : {fit.slope, fit.slope_se, fit.secant, fit.r2, U > 0.0 ? fit.slope / U : kNaN, horizon_d, t_horizon,
                     U * t_horizon, tr.ts.empty() ? kNaN : tr.dpos.back(), tr.d_max, tr.last.ke_ref,
                     tr.last.ke_pert}) {
      field(s, v);
    }
    s += "\n";
    try {
      summary.write(s);
      summary.finish();
    } catch (const RunError& e) {
      std::fprintf(stderr, "demsim: %s\n", e.what());
      rc = kExitRunError;
    }
  }
  return rc;
}

}  // namespace

int execute_lyapunov(const std::vector<std::string>& args) {
  const LyapunovSetup u = setup_lyapunov(args);
  CsvSink summary;  // opened first, so an unwritable file is a usage error; removed on one
  if (!u.opt.summary_path.empty()) summary.open(u.opt.summary_path, "summary");
  try {
    WorldMemory mem_ref(u.plan.caps), mem_twin(u.plan.caps);
    dem_world* ref = build_plan_world(u.plan, mem_ref.data(), mem_ref.bytes());
    warn_fp_env();
    Progress progress;
    uint64_t shear_start = 0;
    const uint64_t step = run_reference(ref, u, progress, &shear_start);
    const double t_perturb = static_cast<double>(step - shear_start) * u.plan.params.dt;
    const Twin twin = make_twin(ref, mem_twin, u.opt, step);
    const Trace tr = step_twins(ref, twin, u, step, shear_start, progress);  // output starts
    const int rc = summarize(u, twin, tr, step, t_perturb, summary);
    print_warnings(ref);
    dem_stats a, b;
    if (dem_get_stats(ref, &a) == DEM_OK && dem_get_stats(twin.world, &b) == DEM_OK && a.warnings != b.warnings) {
      std::fputs("demsim: the perturbed world's warnings:\n", stderr);
      print_warnings(twin.world);
    }
    return rc;
  } catch (const UsageError&) {
    summary.discard();
    throw;
  } catch (const RunError&) {  // before output started: nothing on stdout
    summary.discard();
    throw;
  }
}

}  // namespace demsim
