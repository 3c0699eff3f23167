// fuzz_checkpoint.cpp - a checkpoint file as demsim resume reads it: the text header
// (decode_checkpoint: a Checkpoint or a UsageError), then its settings planned and its
// snapshot loaded and used (fuzz_world.h's promises).
#include <cstdint>
#include <string>
#include <vector>

#include "errors.h"
#include "experiment.h"
#include "fuzz_world.h"
#include "keys.h"
#include "replay.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const demsim::Checkpoint c = demsim::decode_checkpoint(bytes, "fuzz.ck");
    demfuzz::load_and_use(reinterpret_cast<const uint8_t*>(c.snapshot.data()), c.snapshot.size());
    demsim::Settings st;
    for (const std::string& s : c.settings) {
      if (s.compare(0, 4, "exp=") == 0) continue;  // no files read
      st.apply(s);
    }
    (void)demsim::plan_run(st, /*read_init=*/false);
  } catch (const demsim::UsageError&) {
  }
  return 0;
}
