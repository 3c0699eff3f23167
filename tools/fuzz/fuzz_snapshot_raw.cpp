// fuzz_snapshot_raw.cpp - dem_snapshot_load on raw bytes: header, length and checksum
// included (almost every mutation is refused by the checksum: the payload target below
// goes past it).
#include "fuzz_world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  demfuzz::load_and_use(data, size);
  return 0;
}
