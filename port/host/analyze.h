// analyze.h - `demsim analyze FILE.csv [key=value ...]`: stick-slip statistics of a time
// series written by demsim run (quiet fraction, variability, slip events, b-value,
// waiting times; with contacts=FILE where each event dissipates).
//
// The analysis itself is in header-only pure functions (analyze_rate.h, analyze_events.h,
// analyze_stats.h, analyze_zones.h); this is the command: keys, files, CSV output.
#ifndef DEMSIM_ANALYZE_H
#define DEMSIM_ANALYZE_H

#include <cstdio>
#include <string>
#include <vector>

namespace demsim {

// args: FILE.csv then key=value arguments. Prints CSV on stdout (built in memory first,
// so a bad input prints nothing there). Throws UsageError for a bad command line or
// input file (exit 2), RunError when the output cannot be written. Returns 0.
int execute_analyze(const std::vector<std::string>& args);

// The analyze section of `demsim help`: usage, rules, every key with its default.
void print_analyze_help(std::FILE* out);

// The header rows of the two CSV outputs (for help and tests).
extern const char* const kAnalyzeSummaryHeader;
extern const char* const kAnalyzeEventsHeader;

}  // namespace demsim

#endif
