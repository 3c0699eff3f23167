// sweep.h - `demsim sweep`: many runs of demsim run, each a replayable series with its
// sidecar in a folder of its own, in parallel processes, with one summary CSV of the
// analyze figures per run; resumable (finished runs are skipped, unfinished ones redone).
//
//   demsim sweep [-j N] [out=DIR] [runs=FILE] KEY=SPEC ... [analyze.KEY=VALUE ...]
//
// SPEC: a value (every run), a list a,b,c, an integer range a:b (inclusive), or n evenly
// spaced values a:b:n; the grid is every combination, the first key varying slowest.
// runs=FILE: one run per line (key=value ... separated by blanks; '#' comments), each
// combined with the command line's keys. A run's folder is DIR/NNNN (its number in the
// grid); DIR/runs.csv names each run's keys, DIR/summary.csv holds a row per finished
// run: its number, its varied keys, its status (ok, or the exit code), then the columns
// of `demsim analyze FILE format=csv` (with the analyze.* keys).
#ifndef DEMSIM_SWEEP_H
#define DEMSIM_SWEEP_H

#include <string>
#include <vector>

namespace demsim {

// The runs of a sweep's arguments (each a list of key=value for demsim run), and the keys
// that vary; throws UsageError on a malformed SPEC or runs file.
struct SweepGrid {
  std::vector<std::vector<std::string>> runs;
  std::vector<std::string> varied;  // keys whose values differ between runs, in order
};
SweepGrid sweep_grid(const std::vector<std::string>& specs, const std::string& runs_file);

int execute_sweep(const std::vector<std::string>& args, const char* self_exe);

}  // namespace demsim

#endif
