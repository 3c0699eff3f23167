// test_hardening.cpp - inputs at the edges of what the kernel allows, and inputs no
// world can hold: boxes of any size for RSA and the neighbour grid, and snapshots whose
// checksum is valid but whose payload was changed (a crafted or buggy writer).
#include <gtest/gtest.h>

#include <algorithm>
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
  for (int periodic : {0, 1}) {
    SCOPED_TRACE(periodic ? "periodic x" : "walls");
    p.periodic_x = periodic;
    ASSERT_EQ(tw.init(p), DEM_OK);
    add(tw, disc_def(5.0, 5.0, 1.0));
    add(tw, disc_def(6.9, 5.0, 1.0));
    add(tw, disc_def(1e20, 1e20, 1.0));
    step(tw, 2);
    EXPECT_EQ(stats(tw).n_contacts, 1u);
  }
}

// Extreme but allowed inputs, stepped (make sanitize runs this under ASan, UBSan and
// float-cast-overflow): discs of radius 1e-9 and 1e9, speeds of 1e149, a shear speed of
// 1e100, discs at the corners of a box 1e149 wide (disc numbers stay below 1e150). Every step returns a dem_status and
// the world stays readable; what it computes is not the question here.
TEST(Hardening, ExtremeButAllowedInputsStep) {
  struct Case {
    const char* name;
    double box, r, v, shear;
  };
  const Case cases[] = {{"tiny discs", 1e-6, 1e-9, 0.0, 0.0},   {"huge discs", 1e12, 1e9, 0.0, 0.0},
                        {"fast discs", 20.0, 1.0, 1e149, 0.0},  {"fast belts", 20.0, 1.0, 0.0, 1e100},
                        {"corners of 1e149", 1e149, 1.0, 1.0, 0.0}};
  TestWorld& tw = shared_world();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    dem_params p = dem_default_params();
    p.box_right = c.box;
    p.box_top = c.box;
    ASSERT_EQ(tw.init(p), DEM_OK);
    const double at[4][2] = {{0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}};
    for (const auto& xy : at) {
      dem_disc_def d = disc_def(xy[0] * c.box, xy[1] * c.box, std::min(c.r, 0.2 * c.box));
      if (c.box == 1e149) {  // at the very corners
        d.x = xy[0] < 0.5 ? 2.0 : c.box - 2.0;
        d.y = xy[1] < 0.5 ? 2.0 : c.box * (1.0 - 1e-16) - 2.0;
      }
      d.vx = c.v;
      d.vy = -c.v;
      add(tw, d);
    }
    if (c.shear > 0.0) {
      dem_protocol_def q = dem_default_protocol_def();
      q.target_width = c.box;
      q.target_height = c.box;
      q.shear_speed = c.shear;
      q.rest_max_time = 0.001;
      ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
    }
    for (int k = 0; k < 20; ++k) {
      uint32_t done = 0;
      const dem_status s = dem_step(tw, 5, &done);
      ASSERT_TRUE(s >= DEM_OK && s < DEM_STATUS_COUNT) << int(s);
      if (s != DEM_OK) break;
    }
    dem_stats st;
    EXPECT_EQ(dem_get_stats(tw, &st), DEM_OK);
    uint64_t h = 0;
    EXPECT_EQ(dem_state_hash(tw, &h), DEM_OK);
  }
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
