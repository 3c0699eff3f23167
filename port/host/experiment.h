// experiment.h - `demsim run`: build the world, run consolidation, rest and shear.
#ifndef DEMSIM_EXPERIMENT_H
#define DEMSIM_EXPERIMENT_H

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem.h"
#include "init_file.h"
#include "keys.h"
#include "replay.h"

namespace demsim {

// dem_world_bytes(caps) bytes aligned to dem_world_align() (at least max_align_t), owned:
// the memory of one world in the host port. Throws RunError when it cannot be had.
class WorldMemory {
 public:
  explicit WorldMemory(const dem_capacities& caps);
  ~WorldMemory();
  WorldMemory(const WorldMemory&) = delete;
  WorldMemory& operator=(const WorldMemory&) = delete;
  void* data() const { return mem_; }
  size_t bytes() const { return bytes_; }
  const dem_capacities& caps() const { return caps_; }

 private:
  void* mem_ = nullptr;
  size_t bytes_ = 0, align_ = 8;
  dem_capacities caps_;
};

// Everything a run needs, derived from the settings and checked.
struct RunPlan {
  dem_params params;
  dem_rsa_def rsa;              // its radii pointer is set from `radii` where it is used
  std::vector<double> radii;    // radius table (radius_dist.h); empty: one radius
  dem_protocol_def protocol;
  std::string init_path;        // "" : random sequential addition
  std::vector<InitDisc> init;   // the discs of init_path
  double shear_time = 0.0;
  uint32_t output_every = 1;
  uint64_t max_steps = 0;
  uint32_t threads = 1;         // dem_step_parallel on this many threads when > 1
  bool stop_on_deep_overlap = true;  // on_deep_overlap=stop
  std::string discs_path;       // "" : no per-disc output
  std::string stress_path;      // "" : no stress output
  std::string contacts_path;    // "" : no contacts output
  std::string dump_path;        // "" : no LAMMPS dump (frames_out.h)
  std::string vtk_dir;          // "" : no ParaView series
  std::string series_path;      // "" : the time series on stdout
  std::string checkpoint_path;  // "" : no checkpoints
  uint64_t checkpoint_every = 0;  // 0: a checkpoint only at the end
  uint32_t stress_every = 10;
  uint32_t contacts_every = 10;
  // dem_reset_contact_dissipation after each contacts block: set when contacts= is
  // given, and kept by verify (which writes no contacts) so it makes the same calls.
  bool reset_dissipation = false;
  std::vector<std::string> assignments;  // every effective key=value (sidecar, checkpoint)
  // The world's capacities, sized from the run: the init file's discs, or the most discs
  // random sequential addition can place in the box (a hexagonal packing of the smallest
  // radius); 6 near pairs and 4 grid cells per disc (dem_default_capacities).
  dem_capacities caps;
};

// Checks cross-key constraints and reads init=FILE (unless read_init is false: resume
// takes the discs from the checkpoint). Throws UsageError.
RunPlan plan_run(const Settings& settings, bool read_init = true);

// The world of plan in mem (bytes long, aligned to dem_world_align(); at least
// dem_world_bytes(&plan.caps)): dem_world_init_caps,
// the discs of init= (or random sequential addition), then the protocol started; not
// stepped. Throws UsageError for an init disc the kernel refuses, RunError for another
// kernel failure. (run and verify; demsim lyapunov builds its reference world so.)
dem_world* build_plan_world(const RunPlan& plan, void* mem, size_t bytes);

// The kernel's warnings that concern a finished run (deep overlap, rest timeout), one
// "demsim: warning: ..." line each on stderr.
void print_warnings(const dem_world* w, bool deep_overlap_said = false);

// demsim run. Time series on stdout or series=FILE (with its sidecar FILE.run; for
// stdout, when it is a regular file), discs=, stress=, contacts=FILE, checkpoints, then
// the kernel's warnings on stderr. Throws UsageError for a problem found before any
// output (an unwritable output file, an init disc the kernel refuses) and RunError when
// building the world fails. Once output has started, a failure is reported on stderr
// (message, then warnings) and the result is kExitRunError; success returns 0.
int execute_run(const RunPlan& plan);

// demsim verify CSV: re-runs the settings of CSV.run with every output off and compares
// step and state_hash row by row. Prints "identical (...)" and returns 0, or prints
// "differs at step S: ..." and returns 1. Throws UsageError when CSV or its sidecar is
// missing or malformed, or the replay cannot start.
int execute_verify(const std::string& csv_path);

// demsim resume CHECKPOINT [max_steps=N]: continues the run of a checkpoint. Throws
// UsageError (nothing written) for a corrupt, truncated or wrong-version checkpoint or
// output files that are not those the checkpoint recorded; then as execute_run.
int execute_resume(const std::string& checkpoint_path, const std::vector<std::string>& overrides);

// A checkpoint read, its settings planned (overrides: key=value in place of its own)
// and its snapshot loaded into memory of its own; checked against its header. Throws
// UsageError. (resume; export-lammps from=CHECKPOINT.)
struct OpenedCheckpoint {
  Checkpoint checkpoint;
  RunPlan plan;
  std::unique_ptr<WorldMemory> memory;
  dem_world* world = nullptr;
};
OpenedCheckpoint open_checkpoint(const std::string& checkpoint_path, const std::vector<std::string>& overrides);

}  // namespace demsim

#endif
