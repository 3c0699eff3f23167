// test_hardening.cpp - inputs at the edges of what the kernel allows, and inputs no
// world can hold: boxes of any size for RSA and the neighbour grid, and snapshots whose
// checksum is valid but whose payload was changed (a crafted or buggy writer).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "dem.h"
#include "snapshot.h"
#include "test_world.h"

namespace {

using namespace demtest;

struct Block {
  explicit Block(size_t bytes) : size(bytes), mem(std::aligned_alloc(64, (bytes + 63) / 64 * 64)) {}
  ~Block() { std::free(mem); }
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;
  size_t size;
  void* mem;
};

dem_capacities caps(uint32_t d, uint32_t p, uint32_t c) {
  dem_capacities k;
  k.max_discs = d;
  k.max_pairs = p;
  k.max_cells = c;
  return k;
}

// RSA in square boxes from 1e10 to 1e300 wide: the cell grid grows its cells until
// they fit (its cell counts were multiplied before they were bounded: an int64
// overflow, then writes beyond the cells, for sides from about 8e9). A fill without a
// limit is refused, nothing added (the box holds more than the world); a limited one
// places its discs.
TEST(Hardening, RsaInBoxesOfAnySize) {
  const dem_capacities c = caps(64, 384, 256);
  Block b(dem_world_bytes(&c));
  for (double side : {1e10, 1e19, 1e20, 1e300}) {
    SCOPED_TRACE("box side " + std::to_string(side));
    dem_params p = dem_default_params();
    p.box_right = side;
    p.box_top = side;
    dem_world* w = nullptr;
    ASSERT_EQ(dem_world_init_caps(b.mem, b.size, &p, &c, &w), DEM_OK);
    dem_rsa_def r = dem_default_rsa_def();
    uint32_t added = 99;
    EXPECT_EQ(dem_fill_rsa(w, &r, &added), DEM_ERR_CAPACITY);
    EXPECT_EQ(dem_disc_count(w), 0u);
    r.max_discs = 40;
    ASSERT_EQ(dem_fill_rsa(w, &r, &added), DEM_OK);
    EXPECT_EQ(added, 40u);
    EXPECT_EQ(dem_disc_count(w), 40u);
    uint32_t done = 0;
    EXPECT_EQ(dem_step(w, 3, &done), DEM_OK);
  }
}

// The neighbour grid over discs 1e20 apart in a box 1e300 wide: a defined number of
// cells (a cast of an out-of-range double was undefined behaviour, and the product of
// two cell counts overflowed), and the pair that touches is found.
TEST(Hardening, NeighbourGridOverHugeDistances) {
  dem_params p = dem_default_params();
  p.box_right = 1e300;
  p.box_top = 1e300;
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(5.0, 5.0, 1.0));
  add(tw, disc_def(6.9, 5.0, 1.0));
  add(tw, disc_def(1e20, 1e20, 1.0));
  step(tw, 2);
  EXPECT_EQ(stats(tw).n_contacts, 1u);
  p.periodic_x = 1;
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(5.0, 5.0, 1.0));
  add(tw, disc_def(6.9, 5.0, 1.0));
  add(tw, disc_def(1e20, 1e20, 1.0));
  step(tw, 2);
  EXPECT_EQ(stats(tw).n_contacts, 1u);
}

// A sheared world that uses every block of the state: the spring drive, the stress
// confinement and glued belts (the extension block), contacts with history.
std::vector<uint8_t> rich_snapshot(const dem_capacities& c, Block& b) {
  dem_params p = dem_default_params();
  dem_world* w = nullptr;
  EXPECT_EQ(dem_world_init_caps(b.mem, b.size, &p, &c, &w), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  EXPECT_EQ(dem_fill_rsa(w, &r, nullptr), DEM_OK);
  dem_protocol_def q = fast_protocol();
  q.drive = DEM_DRIVE_SPRING;
  q.confine = DEM_CONFINE_STRESS;
  q.wall_rough = DEM_WALL_GLUED;
  q.shear_speed = 0.5;
  EXPECT_EQ(dem_protocol_start(w, &q), DEM_OK);
  EXPECT_TRUE(step_until_phase(w, DEM_PHASE_SHEAR, 200000));
  uint32_t done = 0;
  EXPECT_EQ(dem_step(w, 200, &done), DEM_OK);
  dem_drive_state d;
  EXPECT_EQ(dem_get_drive(w, &d), DEM_OK);
  EXPECT_GT(d.n_glued_bottom + d.n_glued_top, 0u);
  EXPECT_GT(stats(w).n_contacts, 0u);
  size_t size = 0, written = 0;
  EXPECT_EQ(dem_snapshot_size(w, &size), DEM_OK);
  std::vector<uint8_t> snap(size);
  EXPECT_EQ(dem_snapshot_save(w, snap.data(), size, &written), DEM_OK);
  EXPECT_EQ(written, size);
  return snap;
}

// Every byte of the payload overwritten (four bytes 0x5f, the value a fuzzer found in
// the phase; or one byte 0xff) and the checksum made valid again: each such snapshot is
// refused, or it is a world's state: it re-saves to the same bytes and steps to a
// dem_status (an out-of-range phase or halt used to load, and dem_step then returned
// 1600085855).
TEST(Hardening, ChangedSnapshotsLoadOnlyWhatAWorldCanHold) {
  const dem_capacities c = caps(64, 384, 256);
  Block b(dem_world_bytes(&c)), target(dem_world_bytes(&c));
  const std::vector<uint8_t> snap = rich_snapshot(c, b);
  ASSERT_FALSE(snap.empty());
  const size_t end = snap.size() - dem::kSnapshotTrailerBytes;
  std::vector<uint8_t> m, again(snap.size());
  size_t loaded = 0, refused = 0;
  for (int pattern = 0; pattern < 2; ++pattern) {
    for (size_t k = dem::kSnapshotPayloadStart; k < end; ++k) {
      m = snap;
      if (pattern == 0) {
        for (size_t j = k; j < k + 4 && j < end; ++j) m[j] = 0x5f;
      } else {
        m[k] = 0xff;
      }
      if (m == snap) continue;
      dem::snapshot_seal(m.data(), m.size());
      dem_world* w = nullptr;
      const dem_status s = dem_snapshot_load(target.mem, target.size, m.data(), m.size(), &w);
      if (s != DEM_OK) {
        ++refused;
        ASSERT_TRUE(s == DEM_ERR_CORRUPT || s == DEM_ERR_CAPACITY || s == DEM_ERR_BUFFER || s == DEM_ERR_VERSION)
            << "offset " << k << ": " << dem_status_str(s);
        continue;
      }
      ++loaded;
      size_t written = 0;
      ASSERT_EQ(dem_snapshot_save(w, again.data(), again.size(), &written), DEM_OK) << "offset " << k;
      ASSERT_EQ(written, m.size()) << "offset " << k;
      ASSERT_TRUE(std::memcmp(again.data(), m.data(), m.size()) == 0) << "offset " << k << ": re-saved differently";
      const dem_phase ph = dem_world_phase(w);
      ASSERT_TRUE(ph >= DEM_PHASE_IDLE && ph <= DEM_PHASE_SHEAR) << "offset " << k << ": phase " << int(ph);
      uint32_t done = 0;
      const dem_status st = dem_step(w, 3, &done);
      ASSERT_TRUE(st >= DEM_OK && st < DEM_STATUS_COUNT) << "offset " << k << ": dem_step returned " << int(st);
    }
  }
  // Both kinds occur: numbers may change (positions, velocities); enums, counts and
  // flags may not.
  EXPECT_GT(loaded, 100u);
  EXPECT_GT(refused, 100u);
}

}  // namespace
