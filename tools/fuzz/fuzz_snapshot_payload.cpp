// fuzz_snapshot_payload.cpp - structure-aware: the input is one byte choosing the
// number type (even: double, odd: fixed) and a snapshot's payload; the target writes
// the header (magic, version, number type, length) and the checksum around it, so every
// mutation reaches the payload's checks: what no world can hold must be refused.
#include <vector>

#include "fuzz_world.h"
#include "snapshot.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static std::vector<uint8_t> snap;
  const size_t payload = size - 1;
  snap.assign(dem::kSnapshotPayloadStart + payload + dem::kSnapshotTrailerBytes, 0);
  dem::snapshot_put_header(snap.data(), (data[0] & 1) ? DEM_NUMBER_FIXED : DEM_NUMBER_DOUBLE, payload);
  std::memcpy(snap.data() + dem::kSnapshotPayloadStart, data + 1, payload);
  dem::snapshot_seal(snap.data(), snap.size());
  demfuzz::load_and_use(snap.data(), snap.size());
  return 0;
}
