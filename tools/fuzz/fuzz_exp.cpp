// fuzz_exp.cpp - the .exp reader (parse_experiment) on any text, its lines applied as
// run keys and planned: a plan or a UsageError, nothing else.
#include <cstdint>
#include <string>
#include <vector>

#include "errors.h"
#include "exp_file.h"
#include "experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const std::vector<demsim::ExpLine> lines = demsim::parse_experiment(text, "fuzz.exp");
    demsim::Settings st;
    for (const demsim::ExpLine& l : lines) {
      if (l.text.compare(0, 4, "exp=") == 0) continue;  // no nested experiments (no files read)
      st.apply(l.text);
    }
    (void)demsim::plan_run(st, /*read_init=*/false);
  } catch (const demsim::UsageError&) {
  }
  return 0;
}
