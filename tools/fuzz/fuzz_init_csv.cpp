// fuzz_init_csv.cpp - the init=FILE reader (parse_init_csv) on any text: it returns
// discs or throws UsageError; every disc it returns is accepted or refused by the kernel
// with a dem_status (nothing else may escape).
#include <cstdint>
#include <string>

#include "errors.h"
#include "fuzz_world.h"
#include "init_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const std::vector<demsim::InitDisc> discs = demsim::parse_init_csv(text, "fuzz.csv", 1.0, 0.0);
    dem_capacities c = dem_default_capacities(64);
    const size_t bytes = dem_world_bytes(&c);
    void* mem = demfuzz::world_memory(bytes);
    dem_world* w = nullptr;
    const dem_params p = dem_default_params();
    if (dem_world_init_caps(mem, bytes, &p, &c, &w) != DEM_OK) demfuzz::broken("dem_world_init_caps");
    for (const demsim::InitDisc& d : discs) {
      const dem_status s = dem_add_disc(w, &d.def, nullptr);
      if (s >= DEM_STATUS_COUNT) demfuzz::broken("dem_add_disc returned no dem_status");
    }
    demfuzz::use_world(w);
  } catch (const demsim::UsageError&) {
  }
  return 0;
}
