// exp_file.h - experiment files: `demsim run exp=NAME` or `exp=path/to/file.exp`.
//
// An experiment file holds run keys, one key=value a line; '#' starts a comment (at the
// start of a line, or after a blank); blank lines are allowed. The keys are exactly
// demsim run's keys (keys.cpp), except exp itself. The named experiments are the files
// of port/host/experiments/*.exp, embedded in the binary when it is built (the Makefile
// generates their string table), so `exp=NAME` works from any directory and from an
// installed binary.
#ifndef DEMSIM_EXP_FILE_H
#define DEMSIM_EXP_FILE_H

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "keys.h"

namespace demsim {

// One embedded experiment: its name (the file name without .exp), the path of its source
// in the repository, and its text. The table ends with a {nullptr, nullptr, nullptr} row.
// Defined in the generated $(BUILD)/host/experiments_gen.cpp.
struct EmbeddedExperiment {
  const char* name;
  const char* source;
  const char* text;
};
extern const EmbeddedExperiment kEmbeddedExperiments[];

// One key=value line of an experiment, and where it came from ("FILE:LINE") for errors.
struct ExpLine {
  std::string text;
  std::string where;
};

// The key=value lines of exp=REF: a name of the embedded table, or a file (a value with a
// '/' or ending in ".exp"; relative to the current directory). Only the syntax is checked
// here. Throws UsageError for an unknown name, an unreadable file or a line that is not
// key=value.
std::vector<ExpLine> read_experiment(const std::string& ref);
// The key=value lines of an experiment's text (label names it in messages).
std::vector<ExpLine> parse_experiment(const std::string& text, const std::string& label);

// The Settings of `demsim run ARGS`: when ARGS hold exp=REF (at most once), the
// experiment's lines first, each checked (unknown key, bad value, a key twice: an error
// naming the file and line), then every argument, which wins over the file whatever its
// position. exp=REF itself is kept as a setting, so the replay sidecar records it (it is
// inert there: the sidecar also holds every effective key). Throws UsageError.
Settings run_settings(const std::vector<std::string>& args);

// "  NAME  first comment line of the file" for every embedded experiment.
void print_experiment_help(std::FILE* out);

}  // namespace demsim

#endif
