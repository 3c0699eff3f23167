// snapshot.h - the state hash and snapshots (layout in snapshot.cpp; the state's
// fields in state.h).
#ifndef DEM_SNAPSHOT_H
#define DEM_SNAPSHOT_H

#include "world.h"

namespace dem {

template <class R>
uint64_t state_hash(const World<R>& w);

template <class R>
uint64_t snapshot_size(const World<R>& w);

// Write the snapshot into out (snapshot_size bytes).
template <class R>
void snapshot_write(const World<R>& w, uint8_t* out, uint64_t total);

// Rewrites the checksum of a snapshot of len bytes for its other bytes: for tests and
// fuzzers that change the payload on purpose (a loader must then refuse what no world
// could hold, not only what an accident garbled).
void snapshot_seal(uint8_t* snap, uint64_t len);
// Writes the header (magic, format version, number type, payload length) at out.
void snapshot_put_header(uint8_t* out, uint32_t number, uint64_t payload_bytes);
constexpr uint64_t kSnapshotPayloadStart = 24;  // header bytes before the payload
constexpr uint64_t kSnapshotTrailerBytes = 8;   // the checksum after it

// Magic, version, number type, length and checksum of a snapshot of len bytes.
dem_status snapshot_header(const uint8_t* in, uint64_t len);
// The number type the header names (after snapshot_header accepted it).
uint32_t snapshot_number(const uint8_t* in);

// The capacities of the world that saved a snapshot, and the least its state needs
// (its discs and near pairs with history).
struct SnapshotCaps {
  Caps saved, needed;
};
template <class R>
dem_status snapshot_caps_of(const uint8_t* in, uint64_t len, SnapshotCaps* out);

// The definition stored in a snapshot whose header checked out.
dem_status snapshot_params(const uint8_t* in, uint64_t len, dem_params* out);

// Read the state into w: with store == false only check it (w is not touched, read or
// written, so it may be uninitialised memory); with store == true write it.
template <class R>
dem_status snapshot_read(World<R>& w, const uint8_t* in, uint64_t len, bool store);

}  // namespace dem
#endif
