// fuzz_keys.cpp - demsim run's key parser and the run plan: the input is the arguments,
// one per line; every argument list gives a plan or a UsageError (a kernel refusal names
// its key), and nothing else may escape. exp= is limited to the embedded experiments
// (no files are read).
#include <cstdint>
#include <string>
#include <vector>

#include "errors.h"
#include "exp_file.h"
#include "experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args;
  std::string cur;
  for (size_t k = 0; k <= size; ++k) {
    if (k == size || data[k] == '\n') {
      const bool file_ref = cur.compare(0, 4, "exp=") == 0 &&
                            (cur.find('/') != std::string::npos || cur.find(".exp") != std::string::npos);
      if (!file_ref) args.push_back(cur);
      cur.clear();
    } else {
      cur += static_cast<char>(data[k]);
    }
  }
  try {
    const demsim::Settings st = demsim::run_settings(args);
    (void)demsim::plan_run(st, /*read_init=*/false);
  } catch (const demsim::UsageError&) {
  }
  return 0;
}
