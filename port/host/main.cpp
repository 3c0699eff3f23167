// main.cpp - demsim: subcommands and exit codes.
//   demsim run [key=value ...]   the experiment; time-series CSV on stdout
//   demsim help | --help | -h    usage and every key with its default
// Exit codes: 0 ok, 1 kernel or run error, 2 bad command line or input file.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "csv_out.h"
#include "errors.h"
#include "experiment.h"
#include "keys.h"

namespace {

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: demsim run [key=value ...]   run the experiment (CSV on stdout)\n"
      "       demsim help                  list every key with its default\n",
      out);
}

// "  what:" then the header's columns, wrapped to lines of at most 80 characters.
void print_columns(std::FILE* out, const char* what, const char* header) {
  std::fprintf(out, "  %s:\n", what);
  std::string line = "    ";
  for (const char* p = header;;) {
    const char* comma = std::strchr(p, ',');
    std::string word(p, comma ? static_cast<size_t>(comma - p) : std::strlen(p));
    if (comma) word += ',';
    if (line.size() + word.size() > 80 && line.size() > 4) {
      std::fprintf(out, "%s\n", line.c_str());
      line = "    ";
    }
    line += word;
    if (!comma) break;
    p = comma + 1;
  }
  std::fprintf(out, "%s\n", line.c_str());
}

void print_help(std::FILE* out) {
  print_usage(out);
  std::fputs(
      "\n"
      "demsim run fills the box by random sequential addition (or reads init=FILE),\n"
      "consolidates it to box1 x box1, lets it come to rest, then shears it (bottom wall\n"
      "+U, top wall -U) for shear_time. With no keys it runs the paper's case (seed 1,\n"
      "U 5, box 20 -> 14, constants (15), 3 s of shear).\n"
      "\n"
      "keys (key=default  meaning):\n",
      out);
  demsim::print_key_help(out);
  std::fputs(
      "\n"
      "columns (README.md explains each one, its units and signs; wall forces are those\n"
      "the discs exert on the walls; stresses are tension positive):\n",
      out);
  print_columns(out, "stdout, every output_every steps and the last step", demsim::kSeriesHeader);
  print_columns(out, "discs=FILE, with each stdout row", demsim::kDiscsHeader);
  print_columns(out, "stress=FILE, at step 0 and multiples of stress_every", demsim::kStressHeader);
  print_columns(out, "contacts=FILE, at step 0 and multiples of contacts_every",
                demsim::kContactsHeader);
}

int run_command(int argc, char** argv) {
  std::vector<std::string> args(argv + 2, argv + argc);
  demsim::Settings settings;
  settings.apply_all(args);
  demsim::RunPlan plan = demsim::plan_run(settings);
  return demsim::execute_run(plan);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return demsim::kExitUsage;
  }
  const char* cmd = argv[1];
  if (!std::strcmp(cmd, "help") || !std::strcmp(cmd, "--help") || !std::strcmp(cmd, "-h")) {
    print_help(stdout);
    return 0;
  }
  if (std::strcmp(cmd, "run") != 0) {
    std::fprintf(stderr, "demsim: unknown subcommand '%s'\n", cmd);
    print_usage(stderr);
    return demsim::kExitUsage;
  }
  try {
    return run_command(argc, argv);
  } catch (const demsim::UsageError& e) {
    std::fprintf(stderr, "demsim: %s\n", e.what());
    return demsim::kExitUsage;
  } catch (const demsim::RunError& e) {
    std::fprintf(stderr, "demsim: %s\n", e.what());
    return demsim::kExitRunError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "demsim: %s\n", e.what());
    return demsim::kExitRunError;
  }
}
