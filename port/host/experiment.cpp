// experiment.cpp - `demsim run`: build the world, run consolidation, rest and shear.
#include "experiment.h"
#include "radius_dist.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <new>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "csv_out.h"
#include "frames_out.h"
#include "errors.h"
#include "kernel_check.h"
#include "numfmt.h"
#include "progress.h"
#include "replay.h"
#include "signals.h"
#include "step_threads.h"

namespace demsim {
namespace {

// The Choice keys' word order matches the kernel's enum values.
static_assert(DEM_INTEGRATOR_CENTRAL == 0 && DEM_INTEGRATOR_EULER == 1, "integrator words");
static_assert(DEM_NORMAL_LINEAR == 0 && DEM_NORMAL_HERTZ == 1, "normal_law words");
static_assert(DEM_LEVER_RADIUS == 0 && DEM_LEVER_CONTACT == 1, "lever words");

// The model's keys into the kernel's definitions, by the offsets of the kernel's own
// table (keys.h): no key is copied by hand.
void apply_kernel_keys(const Settings& k, dem_params* params, dem_protocol_def* proto) {
  for (const KeySpec& s : key_table()) {
    if (!s.kernel) continue;
    unsigned char* base = s.kernel->group == 0 ? reinterpret_cast<unsigned char*>(params)
                                               : reinterpret_cast<unsigned char*>(proto);
    unsigned char* at = base + s.kernel->offset;
    switch (s.kernel->type) {
      case DEM_PARAM_REAL: {
        const double v = k.real(s.name);
        std::memcpy(at, &v, sizeof v);
        break;
      }
      case DEM_PARAM_ENUM: {
        const int v = k.choice(s.name);
        std::memcpy(at, &v, sizeof v);
        break;
      }
      case DEM_PARAM_INT: {
        const int v = static_cast<int>(k.whole(s.name));
        std::memcpy(at, &v, sizeof v);
        break;
      }
      case DEM_PARAM_U64: {
        const uint64_t v = k.whole(s.name);
        std::memcpy(at, &v, sizeof v);
        break;
      }
    }
  }
}

// A definition the kernel refuses is a usage error naming the key (and the kernel's field).
[[noreturn]] void refused(const char* what, const dem_refusal& why, dem_status s) {
  const std::string key = key_of_field(why.field);
  throw UsageError("bad value for key '" + key + "': " + why.rule + " (the kernel refuses " + what + "." +
                   why.field + ": " + dem_status_str(s) + ")");
}

void check_definition(const dem_params& p) {
  dem_refusal why;
  const dem_status s = dem_params_check(&p, &why);
  if (s != DEM_OK) refused("dem_params", why, s);
}

void check_protocol(const dem_protocol_def& q) {
  dem_refusal why;
  const dem_status s = dem_protocol_check(&q, &why);
  if (s != DEM_OK) refused("dem_protocol_def", why, s);
}

// The capacities of the run's world: its init discs, or the most discs RSA can place in
// the initial box (area box0^2 in either geometry): a hexagonal packing of the smallest
// radius, A / (2 sqrt(3) r_min^2), plus a margin; never fewer than 16. Near pairs: the
// kernel's default 6 per disc, or more when the skin is large against the radii: a disc
// has at most 0.91 (2 r_max + skin)^2 / r_min^2 neighbours within the cut-off (the
// densest packing), each pair counted once.
dem_capacities run_capacities(const RunPlan& p, double box0) {
  double discs = 0.0;
  double r_min = p.rsa.r, r_max = p.rsa.r;
  if (!p.init_path.empty()) {
    discs = static_cast<double>(p.init.size());
    if (!p.init.empty()) r_min = r_max = p.init.front().def.r;
    for (const InitDisc& d : p.init) {
      r_min = std::min(r_min, d.def.r);
      r_max = std::max(r_max, d.def.r);
    }
  } else {
    for (double r : p.radii) {
      r_min = std::min(r_min, r);
      r_max = std::max(r_max, r);
    }
    if (!p.radii.empty()) r_max = *std::max_element(p.radii.begin(), p.radii.end());
    discs = box0 * box0 / (2.0 * std::sqrt(3.0) * r_min * r_min) + 16.0;
  }
  discs = std::max(16.0, discs);
  if (!(discs < 2147483647.0)) {
    throw UsageError("the run needs room for " + format_double(std::floor(discs)) +
                     " discs, more than a world can hold (2^31 - 1): a smaller box0 or a larger radius");
  }
  dem_capacities c = dem_default_capacities(static_cast<uint32_t>(discs));
  const double reach = (2.0 * r_max + p.params.skin) / r_min;
  const double per_disc = std::max(6.0, std::ceil(0.91 * reach * reach / 2.0) + 1.0);
  const double pairs = per_disc * static_cast<double>(c.max_discs);
  if (!(pairs < 2147483647.0)) {
    throw UsageError("the run needs room for " + format_double(std::floor(pairs)) + " near pairs (up to " +
                     format_double(per_disc) + " per disc: skin=" + format_double(p.params.skin) +
                     " against a radius of " + format_double(r_min) +
                     "), more than a world can hold (2^31 - 1): a larger radius, a smaller skin or box0");
  }
  c.max_pairs = std::max(c.max_pairs, static_cast<uint32_t>(pairs));
  return c;
}

// The machine's memory in bytes (0: unknown).
double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace

std::string halt_detail(const dem_world* w) {
  dem_halt h;
  if (dem_get_halt(w, &h) != DEM_OK || h.status != DEM_ERR_TIMESTEP) return "";
  std::string what = h.kind == DEM_CONTACT_DISC
                         ? "disc " + std::to_string(h.i) + " - disc " + std::to_string(h.j)
                         : "disc " + std::to_string(h.i) + " - wall " + std::to_string(h.j);
  return "\n  contact " + what + " (overlap " + format_double(h.overlap) + ") at step " + std::to_string(h.step) +
         ": its rate-law dashpot c = (ck cs / v0) h has c dt / m_eff = " + format_double(h.ratio) +
         " > 2 (explicitly unstable)\n  largest stable dt for this contact now: " + format_double(h.dt_max) +
         "; for any overlap up to a disc radius: " + format_double(h.dt_max_radius) +
         " (dt=" + format_double(h.dt_max_radius) + " runs)";
}

// (Public: experiment.h; demsim lyapunov uses these two.)
void print_warnings(const dem_world* w, bool deep_overlap_said) {
  dem_stats s;
  if (dem_get_stats(w, &s) != DEM_OK) return;
  if ((s.warnings & DEM_WARN_DEEP_OVERLAP) && !deep_overlap_said) {
    std::fprintf(stderr,
                 "demsim: warning: an overlap exceeded a disc radius (first at step %llu): the run is no "
                 "longer the model\n",
                 static_cast<unsigned long long>(s.deep_overlap_step));
  }
  if (s.warnings & DEM_WARN_REST_TIMEOUT) {
    std::fprintf(stderr,
                 "demsim: warning: the rest phase ended on rest_max_time, not at rest "
                 "(at step %llu)\n",
                 static_cast<unsigned long long>(s.rest_timeout_step));
  }
}

WorldMemory::WorldMemory(const dem_capacities& caps) : caps_(caps) {
  align_ = dem_world_align();
  if (align_ < alignof(std::max_align_t)) align_ = alignof(std::max_align_t);
  bytes_ = dem_world_bytes(&caps);
  if (bytes_ == 0) throw RunError("the world's capacities are out of range");
  const double machine = physical_memory();
  if (machine > 0.0 && static_cast<double>(bytes_) > machine) {
    throw UsageError("a world of " + std::to_string(caps.max_discs) + " discs and " + std::to_string(caps.max_pairs) +
                     " near pairs needs " + format_double(static_cast<double>(bytes_)) +
                     " bytes, more than this machine's memory (" + format_double(machine) +
                     " bytes): a smaller box0 or a larger radius");
  }
  size_t rounded = (bytes_ + align_ - 1) / align_ * align_;  // aligned_alloc's rule
  mem_ = std::aligned_alloc(align_, rounded);
  if (!mem_) throw RunError("cannot allocate " + std::to_string(rounded) + " bytes for a world");
}
WorldMemory::~WorldMemory() { std::free(mem_); }

// Builds the world in mem: discs from init or RSA, then the protocol.
dem_world* build_plan_world(const RunPlan& plan, void* mem, size_t bytes) {
  dem_world* w = nullptr;
  check(dem_world_init_caps(mem, bytes, &plan.params, &plan.caps, &w), "dem_world_init_caps", 0);
  if (!plan.init_path.empty()) {
    for (const InitDisc& d : plan.init) {
      dem_status s = dem_add_disc(w, &d.def, nullptr);
      if (s != DEM_OK) {
        throw UsageError(plan.init_path + ":" + std::to_string(d.line) +
                         ": disc refused by the kernel: " + dem_status_str(s));
      }
    }
  } else {
    dem_rsa_def rsa = plan.rsa;
    if (!plan.radii.empty()) {
      rsa.radii = plan.radii.data();
      rsa.n_radii = static_cast<uint32_t>(plan.radii.size());
    }
    check(dem_fill_rsa(w, &rsa, nullptr), "dem_fill_rsa", 0);
  }
  check(dem_protocol_start(w, &plan.protocol), "dem_protocol_start", 0);
  return w;
}

namespace {

dem_world* build_world(const RunPlan& plan, WorldMemory& mem) {
  return build_plan_world(plan, mem.data(), mem.bytes());
}


// DEM_WARN_FP_ENV: said once, at the start, on stderr.
void warn_fp_env(const dem_world* w) {
  dem_stats s;
  const bool raised = dem_get_stats(w, &s) == DEM_OK && (s.warnings & DEM_WARN_FP_ENV) != 0;
  if (!dem_fp_env_ok()) {
    std::fputs("demsim: warning: the floating-point unit flushes subnormals to zero (FTZ/DAZ): "
               "results will not be bit-reproducible\n", stderr);
  } else if (raised) {
    std::fputs("demsim: warning: the checkpointed run started with a floating-point unit that "
               "flushed subnormals to zero (FTZ/DAZ): results will not be bit-reproducible\n",
               stderr);
  }
}

double shear_elapsed_of(const dem_world* w, uint64_t step, double dt) {
  return static_cast<double>(step - dem_phase_start_step(w)) * dt;
}

std::string capped_message(const RunPlan& plan, const dem_world* w) {
  return "max_steps=" + std::to_string(plan.max_steps) +
         " reached before the end of the shear phase (phase " + dem_phase_str(dem_world_phase(w)) + ")";
}

// The outputs of a run; verify has none of them active.
struct Sinks {
  CsvSink series, discs, stress, contacts, dump;
  VtkSeries vtk;
  void track_fnv() {
    series.track_fnv();
    discs.track_fnv();
    stress.track_fnv();
    contacts.track_fnv();
    dump.track_fnv();
  }
  void discard() {
    series.discard();
    discs.discard();
    stress.discard();
    contacts.discard();
    dump.discard();
  }
  void sync() {
    series.sync();
    discs.sync();
    stress.sync();
    contacts.sync();
    dump.sync();
  }
  void finish() {
    series.finish();
    discs.finish();
    stress.finish();
    contacts.finish();
    dump.finish();
  }
};

// The CLI's own state at a checkpoint (with the world's): the point "every output of
// step S written, step S+1 not taken".
struct LoopPoint {
  SeriesMemory memory;        // the previous series row (friction_rate)
  uint64_t last_row = 0;      // step of the last series row written
  std::string last_row_text;  // that row, without its '\n'
};

// Why a run ends after the world's current step: its state decides (phase, step), so a
// resumed run ends where the uninterrupted one did. Stopped means "go on"; Exploded: an
// overlap beyond a disc radius (on_deep_overlap=stop); Interrupted: SIGINT or SIGTERM.
enum class LoopEnd { Done, Capped, Stopped, Exploded, Interrupted };

LoopEnd end_now(const RunPlan& plan, const dem_world* w) {
  const uint64_t step = dem_world_step(w);
  const double shear_elapsed = static_cast<double>(step - dem_phase_start_step(w)) * plan.params.dt;
  if (dem_world_phase(w) == DEM_PHASE_SHEAR && shear_elapsed >= plan.shear_time) return LoopEnd::Done;
  if (step >= plan.max_steps) return LoopEnd::Capped;
  return LoopEnd::Stopped;
}

// Called with each series row's step and state_hash; returning false stops the run.
using RowObserver = std::function<bool(uint64_t step, uint64_t hash)>;

// Fails (UsageError) unless path can take a checkpoint: a new or regular file (not a
// symlink, a device or a directory) in a writable directory (files.h).
void probe_checkpoint(const std::string& path) {
  const std::string problem = replace_problem(path);
  if (!problem.empty()) throw UsageError("checkpoint=" + path + ": cannot write: " + problem);
}

// Every output file's length and FNV-1a now (stdout is not recorded).
std::vector<CheckpointOutput> output_marks(const Sinks& out) {
  std::vector<CheckpointOutput> marks;
  const std::pair<const char*, const CsvSink*> files[] = {
      {"series", &out.series}, {"discs", &out.discs}, {"stress", &out.stress}, {"contacts", &out.contacts},
      {"dump", &out.dump}};
  for (const auto& f : files) {
    if (f.second->is_file()) marks.push_back({f.first, f.second->bytes(), f.second->fnv()});
  }
  return marks;
}

// Writes the checkpoint of the world now with the CLI's point `at` and output marks.
void save_checkpoint(const RunPlan& plan, const dem_world* w, Sinks& out, const LoopPoint& at,
                     const std::vector<CheckpointOutput>& marks) {
  // The outputs' bytes up to the marks are on disk before the checkpoint names them.
  out.sync();
  Checkpoint c;
  dem_stats stats;
  check(dem_get_stats(w, &stats), "dem_get_stats", 0);
  c.step = stats.step;
  check(dem_state_hash(w, &c.state_hash), "dem_state_hash", c.step);
  c.last_row = at.last_row;
  c.last_row_text = at.last_row_text;
  c.memory = at.memory;
  c.outputs = marks;
  c.settings = plan.assignments;
  size_t size = 0;
  check(dem_snapshot_size(w, &size), "dem_snapshot_size", c.step);
  c.snapshot.assign(size, '\0');
  size_t written = 0;
  check(dem_snapshot_save(w, &c.snapshot[0], size, &written), "dem_snapshot_save", c.step);
  c.snapshot.resize(written);
  const std::string why = write_file_atomic(plan.checkpoint_path, encode_checkpoint(c));
  if (!why.empty()) throw RunError("checkpoint at step " + std::to_string(c.step) + ": " + why);
}

// The run from `at`: in a new run (resumed false) the outputs of step 0 first; then
// steps to the end of the shear phase (or max_steps), each followed by its outputs and,
// every checkpoint_every steps, a checkpoint; then the last series row and the final
// checkpoint. A resumed run starts with a step: a world fresh from a snapshot is never
// read before it is stepped. Throws RunError on a kernel failure.
LoopEnd run_loop(const RunPlan& plan, dem_world* w, Sinks& out, LoopPoint& at, Progress& progress,
                 const RowObserver& observe, bool resumed) {
  // Stress rows need one dem_stress per disc; the run never adds discs.
  std::vector<dem_stress> stress_buf(out.stress.active() ? dem_disc_count(w) : 0);
  std::vector<dem_stress> frame_stress(out.vtk.active() ? dem_disc_count(w) : 0);
  std::string buf;
  bool stop = false;
  auto write_rows = [&](uint64_t s) {
    buf.clear();
    const uint64_t hash = append_series_row(buf, w, at.memory);
    out.series.write(buf);
    at.last_row = s;
    at.last_row_text.assign(buf, 0, buf.size() - 1);
    if (out.discs.active()) {
      buf.clear();
      append_disc_rows(buf, w);
      out.discs.write(buf);
    }
    if (out.dump.active()) {
      buf.clear();
      append_dump_frame(buf, w, frame_stress);
      out.dump.write(buf);
    }
    if (out.vtk.active()) out.vtk.write_frame(w, s, frame_stress);
    if (observe && !observe(s, hash)) stop = true;
  };
  // A series row every output_every steps; stress= and contacts= blocks at multiples of
  // their intervals (step 0 included).
  auto outputs = [&](uint64_t s) {
    if (s % plan.output_every == 0) write_rows(s);
    if (out.stress.active() && s % plan.stress_every == 0) {
      buf.clear();
      append_stress_rows(buf, w, stress_buf);
      out.stress.write(buf);
    }
    if (plan.reset_dissipation && s % plan.contacts_every == 0) {
      if (out.contacts.active()) {
        buf.clear();
        append_contact_rows(buf, w);
        out.contacts.write(buf);
      }
      // The next block's dissipation covers the time since this one.
      check(dem_reset_contact_dissipation(w), "dem_reset_contact_dissipation", s);
    }
  };

  dem_stats stats;
  check(dem_get_stats(w, &stats), "dem_get_stats", 0);
  uint64_t step = stats.step;
  const double dt = plan.params.dt;
  const bool checkpoints = !plan.checkpoint_path.empty();

  if (!resumed) {
    outputs(step);
    if (stop) return LoopEnd::Stopped;
  }
  LoopEnd end;
  std::unique_ptr<StepThreads> pool;  // threads=T: the same steps, on T threads
  if (plan.threads > 1) pool.reset(new StepThreads(plan.threads));
  while ((end = end_now(plan, w)) == LoopEnd::Stopped) {
    const dem_phase phase = dem_world_phase(w);
    uint32_t done = 0;
    dem_status s = pool ? pool->step(w, 1, &done) : dem_step(w, 1, &done);
    step += done;
    // A step that halts the world was taken (its number is step); a refused one was not.
    check(s, "dem_step", (s == DEM_ERR_UNSTABLE || s == DEM_ERR_TIMESTEP) ? step : step + 1, w);
    outputs(step);
    if (stop) return LoopEnd::Stopped;
    if (plan.stop_on_deep_overlap && (dem_world_warnings(w) & DEM_WARN_DEEP_OVERLAP)) {
      end = LoopEnd::Exploded;
      break;
    }
    if (stop_signal() != 0) {  // this step's rows are written: a clean place to stop
      end = LoopEnd::Interrupted;
      break;
    }
    if (checkpoints && plan.checkpoint_every && step % plan.checkpoint_every == 0 &&
        end_now(plan, w) == LoopEnd::Stopped) {
      save_checkpoint(plan, w, out, at, output_marks(out));
    }
    progress.tick(step, static_cast<double>(step) * dt, phase,
                  phase == DEM_PHASE_SHEAR ? shear_elapsed_of(w, step, dt) : 0.0, plan.shear_time);
  }
  if (end == LoopEnd::Interrupted) {  // the point after this step's outputs: resumable
    if (checkpoints) save_checkpoint(plan, w, out, at, output_marks(out));
    return end;
  }
  if (end == LoopEnd::Exploded) {  // the state that broke the model, for inspection
    if (at.last_row != step) write_rows(step);
    return end;
  }
  // The final checkpoint holds the point before the last row: a resume that raises
  // max_steps goes on from there as if the run had never stopped.
  const LoopPoint before_last = at;
  const std::vector<CheckpointOutput> marks = checkpoints ? output_marks(out) : std::vector<CheckpointOutput>();
  if (at.last_row != step) write_rows(step);
  if (checkpoints) save_checkpoint(plan, w, out, before_last, marks);
  return stop ? LoopEnd::Stopped : end;
}

// run and resume: the loop, then closing the outputs; a failure after output started
// is reported here (exit 1).
int finish_run(const RunPlan& plan, dem_world* w, Sinks& out, LoopPoint& at, bool resumed) {
  Progress progress;
  catch_stop_signals();
  LoopEnd end = LoopEnd::Done;
  try {
    end = run_loop(plan, w, out, at, progress, RowObserver(), resumed);
    if (end == LoopEnd::Interrupted) out.sync();  // on disk before the process goes
    out.finish();
    if (out.vtk.active()) out.vtk.finish(plan.params.dt);
    progress.clear();
    if (end == LoopEnd::Capped) throw RunError(capped_message(plan, w));
  } catch (const RunError& e) {
    progress.clear();
    std::fflush(stdout);
    std::fprintf(stderr, "demsim: %s\n", e.what());
    print_warnings(w);
    return kExitRunError;
  }
  const unsigned long long step = dem_world_step(w);
  if (end == LoopEnd::Interrupted) {
    const int sig = stop_signal();
    std::fprintf(stderr, "demsim: interrupted by %s at step %llu: the outputs hold every row to it\n",
                 sig == SIGTERM ? "SIGTERM" : "SIGINT", step);
    if (!plan.checkpoint_path.empty()) {
      std::fprintf(stderr, "demsim: checkpoint %s written; go on with: demsim resume %s\n", plan.checkpoint_path.c_str(),
                   plan.checkpoint_path.c_str());
    } else {
      std::fprintf(stderr, "demsim: no checkpoint= was set: the run cannot be resumed\n");
    }
    return 128 + sig;
  }
  if (end == LoopEnd::Exploded) {
    dem_stats s;
    check(dem_get_stats(w, &s), "dem_get_stats", step);
    std::fprintf(stderr,
                 "demsim: stopped at step %llu: an overlap exceeded a disc radius (the run is no longer the model; "
                 "dt or the stiffness?); the outputs are kept for inspection (on_deep_overlap=warn runs on)\n",
                 static_cast<unsigned long long>(s.deep_overlap_step));
    print_warnings(w, /*deep_overlap_said=*/true);
    return kExitRunError;
  }
  print_warnings(w);
  return 0;
}

// The path of stdout when it is an empty regular file (a fresh `> FILE`), else "".
std::string stdout_file_path() {
  struct stat st;
  if (fstat(1, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size != 0) return "";
  char buf[4096];
  const ssize_t n = readlink("/proc/self/fd/1", buf, sizeof buf - 1);
  if (n <= 0) return "";
  const std::string path(buf, static_cast<size_t>(n));
  struct stat named;  // the name still leads to that file (not deleted or replaced)
  if (stat(path.c_str(), &named) != 0 || named.st_dev != st.st_dev || named.st_ino != st.st_ino) {
    return "";
  }
  return path;
}

// Rebuilds Settings from key=value lines (a sidecar's or a checkpoint's), each with the
// place it came from for errors, then applies overrides (key=value) in place of the
// lines of the same keys.
Settings settings_from(const std::vector<std::pair<std::string, std::string>>& lines,
                       const std::vector<std::string>& overrides) {
  Settings st;
  for (const auto& l : lines) {
    const std::string key = l.first.substr(0, l.first.find('='));
    bool overridden = false;
    for (const std::string& o : overrides) overridden = overridden || o.substr(0, o.find('=')) == key;
    if (overridden) continue;
    try {
      st.apply(l.first);
    } catch (const UsageError& e) {
      throw UsageError(l.second + ": " + e.what());
    }
  }
  st.apply_all(overrides);
  return st;
}

}  // namespace

RunPlan plan_run(const Settings& k, bool read_init) {
  RunPlan p;
  const double box0 = k.real("box0"), box1 = k.real("box1");
  if (box1 > box0) {
    throw UsageError("bad value for key 'box1': " + format_double(box1) +
                     " must be <= box0 (" + format_double(box0) + ")");
  }
  const bool periodic = k.whole("periodic_x") != 0;

  p.params = dem_default_params();
  p.protocol = dem_default_protocol_def();
  apply_kernel_keys(k, &p.params, &p.protocol);
  // The wall keys are resolved (cn_wall defaults to cn ...): the walls carry their own
  // material, equal to the discs' unless a wall key says otherwise (the same results,
  // and the same state hash, as walls that follow the discs).
  p.params.wall_follows_disc = 0;
  p.params.box_left = 0.0;
  p.params.box_bottom = 0.0;
  if (periodic) {  // period box1; same area as box0 x box0
    p.params.box_right = box1;
    p.params.box_top = box0 * box0 / box1;
  } else {
    p.params.box_right = box0;
    p.params.box_top = box0;
  }
  check_definition(p.params);
  p.rsa = dem_default_rsa_def();
  p.rsa.r = k.real("radius");
  p.rsa.m = k.real("mass");
  p.rsa.inertia = k.real("inertia");
  p.rsa.max_failures = static_cast<uint32_t>(k.whole("rsa_failures"));
  p.rsa.density = k.real("density");
  RadiusDistDef rd;
  rd.dist = static_cast<RadiusDist>(k.choice("radius_dist"));
  rd.radius = k.real("radius");
  rd.r_min = k.real("r_min");
  rd.r_max = k.real("r_max");
  rd.sigma = k.real("r_sigma");
  rd.exponent = k.real("r_exponent");
  p.radii = radius_table(rd);
  if ((!p.radii.empty() || p.rsa.density > 0.0) && p.rsa.inertia != 0.0) {
    throw UsageError("key 'inertia' must be 0 with radius_dist or density (discs are uniform)");
  }

  p.protocol.target_width = box1;
  p.protocol.target_height = box1;
  check_protocol(p.protocol);

  p.shear_time = k.real("shear_time");
  p.output_every = static_cast<uint32_t>(k.whole("output_every"));
  p.max_steps = k.whole("max_steps");
  p.threads = static_cast<uint32_t>(k.whole("threads"));
  p.stop_on_deep_overlap = k.choice("on_deep_overlap") == 0;
  // The shear phase alone takes shear_time / dt steps: a run that cannot end within
  // max_steps is refused now, not after hours of output.
  const double shear_steps = std::ceil(p.shear_time / p.params.dt);
  if (!(shear_steps <= static_cast<double>(p.max_steps))) {
    throw UsageError("shear_time=" + format_double(p.shear_time) + " at dt=" + format_double(p.params.dt) + " takes " +
                     format_double(shear_steps) + " steps, more than max_steps=" + std::to_string(p.max_steps) +
                     " (raise max_steps, or shorten the run)");
  }
  p.stress_every = static_cast<uint32_t>(k.whole("stress_every"));
  p.contacts_every = static_cast<uint32_t>(k.whole("contacts_every"));
  p.discs_path = k.path("discs");
  p.stress_path = k.path("stress");
  p.contacts_path = k.path("contacts");
  p.dump_path = k.path("dump");
  p.vtk_dir = k.path("vtk");
  p.init_path = k.path("init");
  p.series_path = k.path("series");
  p.checkpoint_path = k.path("checkpoint");
  p.checkpoint_every = k.whole("checkpoint_every");
  p.reset_dissipation = !p.contacts_path.empty();
  p.assignments = k.assignments();
  if (p.checkpoint_every != 0 && p.checkpoint_path.empty()) {
    throw UsageError("key 'checkpoint_every' needs checkpoint=FILE");
  }
  // Two outputs in one file would interleave; an output over init would destroy it.
  const char* files[] = {"init", "discs", "stress", "contacts", "series", "checkpoint", "dump", "vtk"};
  const size_t n_files = sizeof files / sizeof files[0];
  for (size_t a = 0; a < n_files; ++a) {
    for (size_t b = a + 1; b < n_files; ++b) {
      const std::string& pa = k.path(files[a]);
      if (!pa.empty() && pa == k.path(files[b])) {
        throw UsageError(std::string("keys '") + files[a] + "' and '" + files[b] +
                         "' name the same file '" + pa + "'");
      }
    }
  }
  if (!p.series_path.empty() && p.checkpoint_path == p.series_path + ".run") {
    throw UsageError("key 'checkpoint' names the sidecar of series= ('" + p.checkpoint_path + "')");
  }
  if (read_init && !p.init_path.empty()) {
    p.init = read_init_csv(p.init_path, k.real("mass"), k.real("inertia"));
  }
  p.caps = run_capacities(p, box0);
  return p;
}

int execute_run(const RunPlan& plan) {
  WorldMemory mem(plan.caps);
  dem_world* w = build_world(plan, mem);
  warn_fp_env(w);

  Sinks out;
  try {
    if (!plan.discs_path.empty()) out.discs.open(plan.discs_path, "discs");
    if (!plan.stress_path.empty()) out.stress.open(plan.stress_path, "stress");
    if (!plan.contacts_path.empty()) out.contacts.open(plan.contacts_path, "contacts");
    if (!plan.dump_path.empty()) out.dump.open(plan.dump_path, "dump");
    if (!plan.vtk_dir.empty()) out.vtk.open(plan.vtk_dir);
    if (!plan.series_path.empty()) out.series.open(plan.series_path, "series");
    if (!plan.checkpoint_path.empty()) {
      probe_checkpoint(plan.checkpoint_path);
      // A resume continues each file output from its length at the checkpoint: a pipe
      // or a device cannot be continued.
      const std::pair<const char*, const CsvSink*> files[] = {
          {"series", &out.series}, {"discs", &out.discs}, {"stress", &out.stress}, {"contacts", &out.contacts},
          {"dump", &out.dump}};
      for (const auto& f : files) {
        if (f.second->is_file() && !f.second->is_regular()) {
          throw UsageError(std::string(f.first) + "=" + f.second->name() +
                           ": with checkpoint=, outputs go to regular files (a resume continues them)");
        }
      }
      out.track_fnv();
    }
    // The replay sidecar, next to the time series when it is a regular file (never
    // beside a pipe or a device: /dev/null.run).
    const std::string named = plan.series_path.empty() ? stdout_file_path()
                              : out.series.is_regular() ? plan.series_path
                                                        : std::string();
    if (!named.empty()) {
      const std::string why = write_file_atomic(named + ".run", sidecar_text(plan.assignments));
      if (!why.empty() && !plan.series_path.empty()) {
        throw UsageError("series=" + plan.series_path + ": cannot write its sidecar: " + why);
      }
      if (!why.empty()) {
        std::fprintf(stderr, "demsim: warning: no replay sidecar for stdout: %s\n", why.c_str());
      }
    }
  } catch (const UsageError&) {  // nothing written: leave no half set of files behind
    out.discard();
    throw;
  }
  if (plan.series_path.empty()) out.series.use_stdout();
  // From here on, output has started: errors are RunErrors.
  try {
    out.series.write(std::string(kSeriesHeader) + "\n");
    if (out.discs.active()) out.discs.write(std::string(kDiscsHeader) + "\n");
    if (out.stress.active()) out.stress.write(std::string(kStressHeader) + "\n");
    if (out.contacts.active()) out.contacts.write(std::string(kContactsHeader) + "\n");
  } catch (const RunError& e) {
    std::fprintf(stderr, "demsim: %s\n", e.what());
    return kExitRunError;
  }
  LoopPoint at;
  return finish_run(plan, w, out, at, /*resumed=*/false);
}

int execute_verify(const std::string& csv_path) {
  const std::vector<SeriesHash> rows = read_series_hashes(csv_path);
  const std::string sidecar = csv_path + ".run";
  std::vector<std::pair<std::string, std::string>> lines;
  for (const SidecarLine& l : read_sidecar(sidecar)) {
    lines.emplace_back(l.text, sidecar + ":" + std::to_string(l.line));
  }
  RunPlan plan = plan_run(settings_from(lines, {}));
  // Every output off (the user's files stay as they are); the contacts' dissipation
  // counters are still reset where the run reset them, so the calls are the run's.
  plan.discs_path.clear();
  plan.stress_path.clear();
  plan.contacts_path.clear();
  plan.dump_path.clear();
  plan.vtk_dir.clear();
  plan.series_path.clear();
  plan.checkpoint_path.clear();

  WorldMemory mem(plan.caps);
  dem_world* w = nullptr;
  try {
    w = build_world(plan, mem);
  } catch (const RunError& e) {
    throw UsageError(std::string("cannot replay: ") + e.what());
  }
  warn_fp_env(w);

  size_t k = 0;
  std::string diff;
  auto hex = [](uint64_t v) {
    std::string s;
    append_hex16(s, v);
    return s;
  };
  const RowObserver observe = [&](uint64_t step, uint64_t hash) {
    if (k >= rows.size()) {
      diff = "differs at step " + std::to_string(step) + ": expected no row (" + csv_path +
             " ends at step " + (rows.empty() ? std::string("-") : std::to_string(rows.back().step)) +
             "), got " + hex(hash);
    } else if (rows[k].step > step) {
      diff = "differs at step " + std::to_string(step) + ": expected no row (" + csv_path + ":" +
             std::to_string(rows[k].line) + " is step " + std::to_string(rows[k].step) + "), got " +
             hex(hash);
    } else if (rows[k].step < step) {
      diff = "differs at step " + std::to_string(rows[k].step) + ": expected " + hex(rows[k].hash) +
             ", got no row (the replay's next row is step " + std::to_string(step) + ")";
    } else if (rows[k].hash != hash) {
      diff = "differs at step " + std::to_string(step) + ": expected " + hex(rows[k].hash) +
             ", got " + hex(hash);
    }
    ++k;
    return diff.empty();
  };
  Sinks out;  // none active
  LoopPoint at;
  Progress progress;
  std::string replay_error;
  uint64_t replay_last = 0;
  try {
    run_loop(plan, w, out, at, progress, observe, /*resumed=*/false);
  } catch (const RunError& e) {
    replay_error = e.what();
  }
  progress.clear();
  replay_last = at.last_row;
  if (diff.empty() && k < rows.size()) {
    diff = "differs at step " + std::to_string(rows[k].step) + ": expected " + hex(rows[k].hash) +
           ", got no row (the replay ended at step " + std::to_string(replay_last) + ")";
  }
  if (!replay_error.empty()) {
    std::fprintf(stderr, "demsim: warning: the replay ended on an error: %s\n", replay_error.c_str());
  }
  if (!diff.empty()) {
    std::printf("%s\n", diff.c_str());
    return kExitRunError;
  }
  std::printf("identical (%zu rows, last step %llu, hash %s)\n", rows.size(),
              static_cast<unsigned long long>(rows.empty() ? 0 : rows.back().step),
              rows.empty() ? "-" : hex(rows.back().hash).c_str());
  return 0;
}

OpenedCheckpoint open_checkpoint(const std::string& checkpoint_path, const std::vector<std::string>& overrides) {
  OpenedCheckpoint oc;
  std::string bytes;
  const std::string why = read_input(checkpoint_path, bytes, InputKind::Binary);
  if (!why.empty()) throw UsageError("checkpoint " + checkpoint_path + ": cannot read: " + why);
  oc.checkpoint = decode_checkpoint(bytes, checkpoint_path);
  const Checkpoint& c = oc.checkpoint;
  std::vector<std::pair<std::string, std::string>> lines;
  for (const std::string& s : c.settings) lines.emplace_back(s, "checkpoint " + checkpoint_path);
  oc.plan = plan_run(settings_from(lines, overrides), /*read_init=*/false);
  dem_capacities saved;
  const dem_status sc = dem_snapshot_capacities(c.snapshot.data(), c.snapshot.size(), &saved, nullptr);
  if (sc != DEM_OK) throw UsageError("checkpoint " + checkpoint_path + ": " + dem_status_str(sc));
  oc.memory.reset(new WorldMemory(saved));
  const dem_status s = dem_snapshot_load(oc.memory->data(), oc.memory->bytes(), c.snapshot.data(), c.snapshot.size(),
                                         &oc.world);
  if (s != DEM_OK) throw UsageError("checkpoint " + checkpoint_path + ": " + dem_status_str(s));
  dem_stats stats;
  uint64_t hash = 0;
  if (dem_get_stats(oc.world, &stats) != DEM_OK || dem_state_hash(oc.world, &hash) != DEM_OK || stats.step != c.step ||
      hash != c.state_hash) {
    throw UsageError("checkpoint " + checkpoint_path + ": the snapshot is not the state its header names (step, state_hash)");
  }
  return oc;
}

int execute_resume(const std::string& checkpoint_path, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    if (o.compare(0, 10, "max_steps=") != 0 && o.compare(0, 8, "threads=") != 0) {
      throw UsageError("resume accepts only max_steps=N and threads=T after the checkpoint, not " + quoted(o));
    }
  }
  OpenedCheckpoint oc = open_checkpoint(checkpoint_path, overrides);
  const Checkpoint& c = oc.checkpoint;
  const RunPlan& plan = oc.plan;
  dem_world* w = oc.world;
  // The final checkpoint of a finished run: nothing to continue unless max_steps was raised.
  const LoopEnd ended = end_now(plan, w);
  if (ended == LoopEnd::Done) {
    std::fprintf(stderr, "demsim: checkpoint %s is at the end of the run (step %llu): nothing to continue\n",
                 checkpoint_path.c_str(), static_cast<unsigned long long>(c.step));
    return 0;
  }
  if (ended == LoopEnd::Capped) {
    std::fprintf(stderr, "demsim: %s (resume with a larger max_steps=N to go on)\n",
                 capped_message(plan, w).c_str());
    return kExitRunError;
  }

  // The file outputs continue where the checkpoint left them: check them all first.
  struct Continued {
    const char* key;
    const std::string* path;
    CsvSink* sink;
    const CheckpointOutput* rec;
  };
  Sinks out;
  std::vector<Continued> files;
  const std::pair<const char*, const std::string*> wanted[] = {{"series", &plan.series_path},
                                                               {"discs", &plan.discs_path},
                                                               {"stress", &plan.stress_path},
                                                               {"contacts", &plan.contacts_path},
                                                               {"dump", &plan.dump_path}};
  CsvSink* sinks[] = {&out.series, &out.discs, &out.stress, &out.contacts, &out.dump};
  for (size_t i = 0; i < 5; ++i) {
    const CheckpointOutput* rec = nullptr;
    for (const CheckpointOutput& o : c.outputs) {
      if (o.key == wanted[i].first) rec = &o;
    }
    if (wanted[i].second->empty() != (rec == nullptr)) {
      throw UsageError("checkpoint " + checkpoint_path + ": output '" + wanted[i].first +
                       "' does not match its settings (corrupt header)");
    }
    if (rec) files.push_back({wanted[i].first, wanted[i].second, sinks[i], rec});
  }
  for (const Continued& f : files) check_continuable(*f.path, f.key, f.rec->length, f.rec->fnv);
  if (!plan.checkpoint_path.empty()) probe_checkpoint(plan.checkpoint_path);
  warn_fp_env(w);

  // Output starts: each file cut to its length at the checkpoint and continued; a time
  // series on stdout starts afresh: its header, then the last row before the checkpoint.
  try {
    for (const Continued& f : files) f.sink->open_at(*f.path, f.key, f.rec->length, f.rec->fnv);
    if (!plan.vtk_dir.empty()) out.vtk.open(plan.vtk_dir);  // frames after the checkpoint are rewritten
    if (!plan.checkpoint_path.empty()) out.track_fnv();
    if (plan.series_path.empty()) {
      out.series.use_stdout();
      out.series.write(std::string(kSeriesHeader) + "\n");
      if (!c.last_row_text.empty()) out.series.write(c.last_row_text + "\n");
    } else {  // the same settings (max_steps perhaps raised): verify replays them
      const std::string err = write_file_atomic(plan.series_path + ".run", sidecar_text(plan.assignments));
      if (!err.empty()) std::fprintf(stderr, "demsim: warning: sidecar not rewritten: %s\n", err.c_str());
    }
  } catch (const RunError& e) {
    std::fprintf(stderr, "demsim: %s\n", e.what());
    return kExitRunError;
  }
  LoopPoint at;
  at.memory = c.memory;
  at.last_row = c.last_row;
  at.last_row_text = c.last_row_text;
  return finish_run(plan, w, out, at, /*resumed=*/true);
}

}  // namespace demsim
