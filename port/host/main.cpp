// main.cpp - demsim: subcommands and exit codes.
//   demsim run [key=value ...]   the experiment; time-series CSV on stdout
//   demsim help | --help | -h    usage and every key with its default
// Exit codes: 0 ok, 1 kernel or run error, 2 bad command line or input file.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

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

void print_help(std::FILE* out) {
  print_usage(out);
  std::fputs(
      "\n"
      "demsim run fills the box by random sequential addition (or reads init=FILE),\n"
      "consolidates it to box1 x box1, lets it come to rest, then shears it (bottom wall\n"
      "+U, top wall -U) for shear_time. With no keys it runs the paper's case (seed 1,\n"
      "U 5, box 20 -> 14, constants (15), 3 s of shear).\n"
      "\n"
      "stdout: step,t,phase,n_discs,n_contacts,n_wall_contacts,n_sliding,kinetic_energy,\n"
      "        max_speed,wall_{left,right}_x,wall_{bottom,top}_y,f{x,y}_{left,right,bottom,top}\n"
      "        (forces the discs exert on each wall), a row every output_every steps.\n"
      "\n"
      "keys (key=default  meaning):\n",
      out);
  demsim::print_key_help(out);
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
