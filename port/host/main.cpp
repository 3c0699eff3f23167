// main.cpp - demsim: subcommands and exit codes.
//   demsim run [exp=NAME|FILE] [key=value ...]   the experiment (exp_file.h: a named or
//                                a file's set of keys first); time-series CSV on stdout or series=FILE
//   demsim verify FILE.csv       re-run the settings of FILE.csv.run, compare state_hash
//   demsim resume FILE [max_steps=N] [threads=T]  continue the run of a checkpoint
//   demsim analyze FILE.csv [key=value ...]  stick-slip statistics of a time series (CSV)
//   demsim help | --help | -h    usage and every key with its default
// Exit codes: 0 ok, 1 kernel or run error (verify: a difference), 2 bad command line
// or input file (verify: no sidecar, malformed CSV; resume: a bad checkpoint).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <unistd.h>

#include "analyze.h"
#include "csv_out.h"
#include "errors.h"
#include "exp_file.h"
#include "experiment.h"
#include "export_lammps.h"
#include "keys.h"
#include "lyapunov.h"
#include "sweep.h"

namespace {

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: demsim run [exp=NAME|FILE] [key=value ...]\n"
      "                                    run the experiment (CSV on stdout or series=FILE)\n"
      "       demsim verify FILE.csv       re-run the run of FILE.csv (its sidecar FILE.csv.run)\n"
      "                                    and compare state_hash row by row\n"
      "       demsim resume FILE [max_steps=N] [threads=T]  continue the run of checkpoint FILE\n"
      "       demsim analyze FILE.csv [key=value ...]  stick-slip statistics of a series (CSV)\n"
      "       demsim lyapunov [key=value ...]  separation of two runs, one disc moved by eps\n"
      "       demsim sweep [-j N] [out=DIR] [runs=FILE] KEY=a,b|a:b|a:b:n ...\n"
      "                                    many runs, a folder each, a summary of analyze's figures\n"
      "       demsim export-lammps DIR [key=value ...] [at=shear|now] [steps=N] | DIR from=CHECKPOINT\n"
      "                                    the experiment as a LAMMPS deck (docs/lammps.md)\n"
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
      "Every time-series row carries state_hash, the kernel's 64-bit hash of the complete\n"
      "state. A time series in a file (series=FILE, or stdout redirected to a file) gets a\n"
      "sidecar FILE.run with every setting; demsim verify FILE re-runs it and reports\n"
      "'identical' (exit 0) or the first step whose hash differs (exit 1). checkpoint=FILE\n"
      "saves the run every checkpoint_every steps and at the end; demsim resume FILE\n"
      "continues it, the files named by keys from where the checkpoint left them\n"
      "(README.md, \"Replay and checkpoints\").\n"
      "\n"
      "keys (key=default  meaning):\n",
      out);
  demsim::print_key_help(out);
  std::fputs(
      "\n"
      "named experiments (demsim run exp=NAME [key=value ...]; keys given win over the\n"
      "experiment's; exp=path/to/file.exp reads a file of key=value lines instead):\n",
      out);
  demsim::print_experiment_help(out);
  std::fputs(
      "\n"
      "columns (README.md explains each one, its units and signs; wall forces are those\n"
      "the discs exert on the walls; stresses are tension positive):\n",
      out);
  print_columns(out, "stdout or series=FILE, every output_every steps and the last step",
                demsim::kSeriesHeader);
  print_columns(out, "discs=FILE, with each stdout row", demsim::kDiscsHeader);
  print_columns(out, "stress=FILE, at step 0 and multiples of stress_every", demsim::kStressHeader);
  print_columns(out, "contacts=FILE, at step 0 and multiples of contacts_every",
                demsim::kContactsHeader);
  demsim::print_analyze_help(out);
  print_columns(out, "demsim analyze, stdout (one row)", demsim::kAnalyzeSummaryHeader);
  print_columns(out, "demsim analyze output=events or events=FILE (one row per event)",
                demsim::kAnalyzeEventsHeader);
  std::fputs(
      "\n"
      "demsim lyapunov runs the run keys' experiment (exp= too; not the files discs,\n"
      "stress, contacts, series, checkpoint) to the shear start, moves one disc by eps in\n"
      "a twin of the world, steps both to shear_time and prints their separation; then a\n"
      "fit of ln d_pos over the growth window: lambda, its window, the horizon (stderr,\n"
      "summary=FILE). Its own keys:\n",
      out);
  demsim::print_lyapunov_key_help(out);
  print_columns(out, "demsim lyapunov, stdout, at the shear start and every output_every steps",
                demsim::kLyapunovHeader);
  print_columns(out, "demsim lyapunov, summary=FILE (one row)", demsim::kLyapunovSummaryHeader);
}

int run_command(int argc, char** argv) {
  std::vector<std::string> args(argv + 2, argv + argc);
  const demsim::Settings settings = demsim::run_settings(args);
  demsim::RunPlan plan = demsim::plan_run(settings);
  return demsim::execute_run(plan);
}

int verify_command(int argc, char** argv) {
  if (argc != 3) throw demsim::UsageError("usage: demsim verify FILE.csv");
  return demsim::execute_verify(argv[2]);
}

int resume_command(int argc, char** argv) {
  if (argc < 3) throw demsim::UsageError("usage: demsim resume FILE [max_steps=N] [threads=T]");
  std::vector<std::string> overrides(argv + 3, argv + argc);
  return demsim::execute_resume(argv[2], overrides);
}

int analyze_command(int argc, char** argv) {
  return demsim::execute_analyze(std::vector<std::string>(argv + 2, argv + argc));
}

int sweep_command(int argc, char** argv) {
  // The runs are this same program: /proc/self/exe (argv[0] may be a bare name on PATH).
  static char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) self[n] = '\0';
  return demsim::execute_sweep(std::vector<std::string>(argv + 2, argv + argc), n > 0 ? self : argv[0]);
}

int export_lammps_command(int argc, char** argv) {
  return demsim::execute_export_lammps(std::vector<std::string>(argv + 2, argv + argc));
}

int lyapunov_command(int argc, char** argv) {
  return demsim::execute_lyapunov(std::vector<std::string>(argv + 2, argv + argc));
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
  int (*command)(int, char**) = nullptr;
  if (!std::strcmp(cmd, "run")) command = run_command;
  if (!std::strcmp(cmd, "verify")) command = verify_command;
  if (!std::strcmp(cmd, "resume")) command = resume_command;
  if (!std::strcmp(cmd, "analyze")) command = analyze_command;
  if (!std::strcmp(cmd, "lyapunov")) command = lyapunov_command;
  if (!std::strcmp(cmd, "sweep")) command = sweep_command;
  if (!std::strcmp(cmd, "export-lammps")) command = export_lammps_command;
  if (!command) {
    std::fprintf(stderr, "demsim: unknown subcommand '%s'\n", cmd);
    print_usage(stderr);
    return demsim::kExitUsage;
  }
  try {
    return command(argc, argv);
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
