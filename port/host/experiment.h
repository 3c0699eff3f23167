// experiment.h - `demsim run`: build the world, run consolidation, rest and shear.
#ifndef DEMSIM_EXPERIMENT_H
#define DEMSIM_EXPERIMENT_H

#include <cstdint>
#include <string>
#include <vector>

#include "dem.h"
#include "init_file.h"
#include "keys.h"

namespace demsim {

// Everything a run needs, derived from the settings and checked.
struct RunPlan {
  dem_params params;
  dem_rsa_def rsa;
  dem_protocol_def protocol;
  std::string init_path;        // "" : random sequential addition
  std::vector<InitDisc> init;   // the discs of init_path
  double shear_time = 0.0;
  uint32_t output_every = 1;
  uint64_t max_steps = 0;
  std::string discs_path;       // "" : no per-disc output
  std::string stress_path;      // "" : no stress output
  std::string contacts_path;    // "" : no contacts output
  uint32_t stress_every = 10;
  uint32_t contacts_every = 10;
};

// Checks cross-key constraints and reads init=FILE. Throws UsageError.
RunPlan plan_run(const Settings& settings);

// Runs the plan: CSV on stdout (and discs=, stress=, contacts=FILE), then the kernel's warnings on
// stderr. Throws UsageError for a problem found before any output (an unwritable
// output file, an init disc the kernel refuses) and RunError when building the world
// fails. Once output has started, a failure is reported on stderr (message, then
// warnings) and the result is kExitRunError; success returns 0.
int execute_run(const RunPlan& plan);

}  // namespace demsim

#endif
