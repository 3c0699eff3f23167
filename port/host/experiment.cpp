// experiment.cpp - `demsim run`: build the world, run consolidation, rest and shear.
#include "experiment.h"

#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "csv_out.h"
#include "errors.h"
#include "kernel_check.h"
#include "numfmt.h"
#include "progress.h"

namespace demsim {
namespace {

// The Choice keys' word order matches the kernel's enum values.
static_assert(DEM_INTEGRATOR_CENTRAL == 0 && DEM_INTEGRATOR_EULER == 1, "integrator words");
static_assert(DEM_NORMAL_LINEAR == 0 && DEM_NORMAL_HERTZ == 1, "normal_law words");
static_assert(DEM_LEVER_RADIUS == 0 && DEM_LEVER_CONTACT == 1, "lever words");

// dem_world_size() bytes aligned to dem_world_align(), owned.
class WorldMemory {
 public:
  WorldMemory() {
    align_ = dem_world_align();
    if (align_ < alignof(std::max_align_t)) align_ = alignof(std::max_align_t);
    bytes_ = dem_world_size();
    size_t rounded = (bytes_ + align_ - 1) / align_ * align_;  // aligned_alloc's rule
    mem_ = std::aligned_alloc(align_, rounded);
    if (!mem_) throw RunError("cannot allocate " + std::to_string(rounded) + " bytes for the world");
  }
  ~WorldMemory() { std::free(mem_); }
  WorldMemory(const WorldMemory&) = delete;
  WorldMemory& operator=(const WorldMemory&) = delete;
  void* data() const { return mem_; }
  size_t bytes() const { return bytes_; }

 private:
  void* mem_ = nullptr;
  size_t bytes_ = 0, align_ = 8;
};

void print_warnings(const dem_world* w) {
  dem_stats s;
  if (dem_get_stats(w, &s) != DEM_OK) return;
  if (s.warnings & DEM_WARN_DEEP_OVERLAP) {
    std::fprintf(stderr,
                 "demsim: warning: an overlap exceeded a disc radius: the run is unstable "
                 "(first at step %llu)\n",
                 static_cast<unsigned long long>(s.deep_overlap_step));
  }
  if (s.warnings & DEM_WARN_REST_TIMEOUT) {
    std::fprintf(stderr,
                 "demsim: warning: the rest phase ended on rest_max_time, not at rest "
                 "(at step %llu)\n",
                 static_cast<unsigned long long>(s.rest_timeout_step));
  }
}

// Builds the world in mem: discs from init or RSA, then the protocol.
dem_world* build_world(const RunPlan& plan, WorldMemory& mem) {
  dem_world* w = nullptr;
  check(dem_world_init(mem.data(), mem.bytes(), &plan.params, &w), "dem_world_init", 0);
  if (!plan.init_path.empty()) {
    for (const InitDisc& d : plan.init) {
      dem_status s = dem_add_disc(w, &d.def, nullptr);
      if (s != DEM_OK) {
        throw UsageError(plan.init_path + ":" + std::to_string(d.line) +
                         ": disc refused by the kernel: " + dem_status_str(s));
      }
    }
  } else {
    check(dem_fill_rsa(w, &plan.rsa, nullptr), "dem_fill_rsa", 0);
  }
  check(dem_protocol_start(w, &plan.protocol), "dem_protocol_start", 0);
  return w;
}

}  // namespace

RunPlan plan_run(const Settings& k) {
  RunPlan p;
  const double box0 = k.real("box0"), box1 = k.real("box1");
  if (box1 > box0) {
    throw UsageError("bad value for key 'box1': " + format_double(box1) +
                     " must be <= box0 (" + format_double(box0) + ")");
  }
  const bool periodic = k.whole("periodic_x") != 0;

  p.params = dem_default_params();
  p.params.dt = k.real("dt");
  p.params.cn = k.real("cn");
  p.params.cs = k.real("cs");
  p.params.ck = k.real("ck");
  p.params.cv = k.real("cv");
  p.params.cv_rot = k.real("cv_rot");
  p.params.integrator = static_cast<dem_integrator>(k.choice("integrator"));
  p.params.normal_law = static_cast<dem_normal_law>(k.choice("normal_law"));
  p.params.lever = static_cast<dem_lever>(k.choice("lever"));
  p.params.periodic_x = periodic ? 1 : 0;
  p.params.box_left = 0.0;
  p.params.box_bottom = 0.0;
  if (periodic) {  // period box1; same area as box0 x box0
    p.params.box_right = box1;
    p.params.box_top = box0 * box0 / box1;
  } else {
    p.params.box_right = box0;
    p.params.box_top = box0;
  }
  p.params.skin = k.real("skin");
  p.params.cell_size = k.real("cell_size");
  p.params.seed = k.whole("seed");
  p.params.number = DEM_NUMBER_DOUBLE;

  p.rsa = dem_default_rsa_def();
  p.rsa.r = k.real("radius");
  p.rsa.m = k.real("mass");
  p.rsa.inertia = k.real("inertia");
  p.rsa.max_failures = static_cast<uint32_t>(k.whole("rsa_failures"));

  p.protocol = dem_default_protocol_def();
  p.protocol.target_width = box1;
  p.protocol.target_height = box1;
  p.protocol.compact_speed = k.real("compact_speed");
  p.protocol.rest_speed = k.real("rest_speed");
  p.protocol.rest_max_time = k.real("rest_max_time");
  p.protocol.shear_speed = k.real("U");

  p.shear_time = k.real("shear_time");
  p.output_every = static_cast<uint32_t>(k.whole("output_every"));
  p.max_steps = k.whole("max_steps");
  p.stress_every = static_cast<uint32_t>(k.whole("stress_every"));
  p.contacts_every = static_cast<uint32_t>(k.whole("contacts_every"));
  p.discs_path = k.path("discs");
  p.stress_path = k.path("stress");
  p.contacts_path = k.path("contacts");
  p.init_path = k.path("init");
  // Two outputs in one file would interleave; an output over init would destroy it.
  const char* files[] = {"init", "discs", "stress", "contacts"};
  for (size_t a = 0; a < 4; ++a) {
    for (size_t b = a + 1; b < 4; ++b) {
      const std::string& pa = k.path(files[a]);
      if (!pa.empty() && pa == k.path(files[b])) {
        throw UsageError(std::string("keys '") + files[a] + "' and '" + files[b] +
                         "' name the same file '" + pa + "'");
      }
    }
  }
  if (!p.init_path.empty()) {
    p.init = read_init_csv(p.init_path, k.real("mass"), k.real("inertia"));
  }
  return p;
}

int execute_run(const RunPlan& plan) {
  WorldMemory mem;
  dem_world* w = build_world(plan, mem);

  CsvSink series, discs, stress, contacts;
  try {
    if (!plan.discs_path.empty()) discs.open(plan.discs_path, "discs");
    if (!plan.stress_path.empty()) stress.open(plan.stress_path, "stress");
    if (!plan.contacts_path.empty()) contacts.open(plan.contacts_path, "contacts");
  } catch (const UsageError&) {  // nothing written: leave no half set of files behind
    discs.discard();
    stress.discard();
    contacts.discard();
    throw;
  }
  series.use_stdout();
  // Stress rows need one dem_stress per disc; the run never adds discs.
  std::vector<dem_stress> stress_buf(stress.active() ? dem_disc_count(w) : 0);
  // From here on, output has started: errors are RunErrors.

  Progress progress;
  try {
    std::string buf;
    SeriesMemory memory;
    auto write_rows = [&] {
      buf.clear();
      append_series_row(buf, w, memory);
      series.write(buf);
      if (discs.active()) {
        buf.clear();
        append_disc_rows(buf, w);
        discs.write(buf);
      }
    };
    // stress= and contacts= blocks at step 0 and at multiples of their intervals.
    auto write_blocks = [&](uint64_t at) {
      if (stress.active() && at % plan.stress_every == 0) {
        buf.clear();
        append_stress_rows(buf, w, stress_buf);
        stress.write(buf);
      }
      if (contacts.active() && at % plan.contacts_every == 0) {
        buf.clear();
        append_contact_rows(buf, w);
        contacts.write(buf);
        // The next block's dissipation covers the time since this one.
        check(dem_reset_contact_dissipation(w), "dem_reset_contact_dissipation", at);
      }
    };
    series.write(std::string(kSeriesHeader) + "\n");
    if (discs.active()) discs.write(std::string(kDiscsHeader) + "\n");
    if (stress.active()) stress.write(std::string(kStressHeader) + "\n");
    if (contacts.active()) contacts.write(std::string(kContactsHeader) + "\n");

    dem_stats stats;
    check(dem_get_stats(w, &stats), "dem_get_stats", 0);
    uint64_t step = stats.step;
    const double dt = plan.params.dt;
    auto shear_elapsed = [&] {
      return static_cast<double>(step - dem_phase_start_step(w)) * dt;
    };
    write_rows();
    write_blocks(step);
    uint64_t last_row = step;
    bool capped = false;
    for (;;) {
      const dem_phase phase = dem_world_phase(w);
      if (phase == DEM_PHASE_SHEAR && shear_elapsed() >= plan.shear_time) break;
      if (step >= plan.max_steps) {
        capped = true;
        break;
      }
      uint32_t done = 0;
      dem_status s = dem_step(w, 1, &done);
      step += done;
      check(s, "dem_step", step + 1);
      if (step % plan.output_every == 0) {
        write_rows();
        last_row = step;
      }
      write_blocks(step);
      progress.tick(step, static_cast<double>(step) * dt, phase,
                    phase == DEM_PHASE_SHEAR ? shear_elapsed() : 0.0, plan.shear_time);
    }
    if (last_row != step) write_rows();
    series.finish();
    discs.finish();
    stress.finish();
    contacts.finish();
    progress.clear();
    if (capped) {
      throw RunError("max_steps=" + std::to_string(plan.max_steps) +
                     " reached before the end of the shear phase (phase " +
                     dem_phase_str(dem_world_phase(w)) + ")");
    }
  } catch (const RunError& e) {
    progress.clear();
    std::fflush(stdout);
    std::fprintf(stderr, "demsim: %s\n", e.what());
    print_warnings(w);
    return kExitRunError;
  }
  print_warnings(w);
  return 0;
}

}  // namespace demsim
