// test_capacities.cpp - worlds sized per world (dem_capacities): the memory formula at
// compile time and at run time, results that do not depend on the capacities (the
// paper's golden hashes in a tiny world and a large one), full capacities that refuse
// without changing anything, worlds that move with memcpy, snapshots that load into any
// world that holds them.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "dem.h"
#include "test_world.h"

namespace {

using namespace demtest;

// The golden file's (step, hash) lines.
std::vector<std::pair<uint64_t, uint64_t>> golden(const char* file) {
  std::vector<std::pair<uint64_t, uint64_t>> out;
  std::ifstream in(std::string("host_tests/golden/") + file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    unsigned long long s = 0, h = 0;
    if (std::sscanf(line.c_str(), "%llu %llx", &s, &h) == 2) out.emplace_back(s, h);
  }
  return out;
}

TEST(Capacities, CompileTimeAndRunTimeBytesAgree) {
  const dem_capacities cs[] = {caps(1, 1, 1), caps(64, 384, 256), caps(64, 1024, 16), caps(1000, 6000, 4000),
                               caps(100000, 600000, 262144), caps(1000000, 6000000, 4000000)};
  for (const dem_capacities& c : cs) {
    EXPECT_EQ(dem_world_bytes(&c), size_t(DEM_WORLD_BYTES(c.max_discs, c.max_pairs, c.max_cells)))
        << c.max_discs << " discs";
  }
  const dem_capacities d = caps(DEM_MAX_DISCS, DEM_MAX_PAIRS, DEM_MAX_CELLS);
  EXPECT_EQ(dem_world_size(), dem_world_bytes(&d));
  EXPECT_EQ(dem_world_size(), size_t(DEM_WORLD_BYTES_DEFAULT));
  // Out of range: 0 bytes, and init refuses.
  for (const dem_capacities& bad : {caps(0, 1, 1), caps(1, 0, 1), caps(1, 1, 0), caps(0x80000000u, 1, 1)}) {
    EXPECT_EQ(dem_world_bytes(&bad), 0u);
    Block b(1 << 20);
    dem_world* w = nullptr;
    const dem_params p = dem_default_params();
    EXPECT_EQ(dem_world_init_caps(b.mem, b.size, &p, &bad, &w), DEM_ERR_RANGE);
  }
  EXPECT_EQ(dem_world_bytes(nullptr), 0u);
  // A 64-disc world is tens of KB, not megabytes: 207 bytes per disc, 50 per pair, 4 per cell.
  const dem_capacities t = dem_default_capacities(64);
  EXPECT_EQ(t.max_pairs, 384u);
  EXPECT_EQ(t.max_cells, 256u);
  EXPECT_LT(dem_world_bytes(&t), 64u * 1024u);
  const dem_capacities m = dem_default_capacities(1000000);
  const double per_disc = double(dem_world_bytes(&m)) / 1e6;
  EXPECT_GT(per_disc, 207.0 + 6 * 50.0);
  EXPECT_LT(per_disc, 207.0 + 6 * 50.0 + 4 * 4.0 + 1.0);
  std::printf("[ measured ] world bytes: 64 discs %zu, 1e6 discs %zu (%.1f per disc with 6 pairs and 4 cells each)\n",
              dem_world_bytes(&t), dem_world_bytes(&m), per_disc);
}

// The paper's case (U = 5) in worlds of other capacities gives the golden hashes; memory
// too small for the capacities is refused.
TEST(Capacities, GoldenHashesDoNotDependOnCapacities) {
  const auto want = golden("paper_u5.txt");
  ASSERT_EQ(want.size(), 21u);
  for (const dem_capacities& c : {caps(64, 1024, 16), caps(58, 200, 1), caps(2048, 8192, 1024), caps(200000, 10, 4)}) {
    SCOPED_TRACE(std::to_string(c.max_discs) + " discs, " + std::to_string(c.max_pairs) + " pairs, " +
                 std::to_string(c.max_cells) + " cells");
    Block b(dem_world_bytes(&c));
    const dem_params p = dem_default_params();
    dem_world* w = nullptr;
    EXPECT_EQ(dem_world_init_caps(b.mem, b.size - 1, &p, &c, &w), DEM_ERR_BUFFER);
    ASSERT_EQ(dem_world_init_caps(b.mem, b.size, &p, &c, &w), DEM_OK);
    dem_capacities got;
    ASSERT_EQ(dem_world_get_capacities(w, &got), DEM_OK);
    EXPECT_EQ(got.max_discs, c.max_discs);
    dem_rsa_def r = dem_default_rsa_def();
    uint32_t added = 0;
    ASSERT_EQ(dem_fill_rsa(w, &r, &added), DEM_OK);
    ASSERT_EQ(added, 58u);
    dem_protocol_def q = dem_default_protocol_def();
    ASSERT_EQ(dem_protocol_start(w, &q), DEM_OK);
    if (c.max_pairs == 10) {  // too few near pairs: the first step is refused, nothing changed
      const uint64_t h = hash_of(w);
      uint32_t done = 7;
      EXPECT_EQ(dem_step(w, 1, &done), DEM_ERR_CAPACITY);
      EXPECT_EQ(done, 0u);
      EXPECT_EQ(hash_of(w), h) << "a refused step changed the world";
      continue;
    }
    uint64_t at = 0;
    for (const auto& e : want) {
      uint32_t done = 0;
      ASSERT_EQ(dem_step(w, static_cast<uint32_t>(e.first - at), &done), DEM_OK);
      at += done;
      ASSERT_EQ(hash_of(w), e.second) << "step " << e.first;
    }
  }
}

TEST(Capacities, FullWorldsRefuseWithoutChangingAnything) {
  const dem_capacities c = caps(20, 200, 64);
  Block b(dem_world_bytes(&c));
  const dem_params p = dem_default_params();
  dem_world* w = nullptr;
  ASSERT_EQ(dem_world_init_caps(b.mem, b.size, &p, &c, &w), DEM_OK);
  const uint64_t h0 = hash_of(w);
  dem_rsa_def r = dem_default_rsa_def();  // the paper's box holds 58: more than 20
  uint32_t added = 7;
  EXPECT_EQ(dem_fill_rsa(w, &r, &added), DEM_ERR_CAPACITY);
  EXPECT_EQ(dem_disc_count(w), 0u);
  EXPECT_EQ(hash_of(w), h0);
  r.max_discs = 20;  // stop at the capacity instead
  ASSERT_EQ(dem_fill_rsa(w, &r, &added), DEM_OK);
  EXPECT_EQ(added, 20u);
  const uint64_t h1 = hash_of(w);
  dem_disc_def d = dem_default_disc_def();
  d.x = d.y = 10.0;
  EXPECT_EQ(dem_add_disc(w, &d, nullptr), DEM_ERR_CAPACITY);
  EXPECT_EQ(hash_of(w), h1);
}

// A world moves with memcpy to another block (its arrays are reached by offsets from
// the block itself), and goes on as the original.
TEST(Capacities, SmallWorldMovesWithMemcpy) {
  const dem_capacities c = dem_default_capacities(64);
  Block a(dem_world_bytes(&c)), b(dem_world_bytes(&c));
  const dem_params p = dem_default_params();
  dem_world* w = nullptr;
  ASSERT_EQ(dem_world_init_caps(a.mem, a.size, &p, &c, &w), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  ASSERT_EQ(dem_fill_rsa(w, &r, nullptr), DEM_OK);
  dem_protocol_def q = fast_protocol();
  ASSERT_EQ(dem_protocol_start(w, &q), DEM_OK);
  step(w, 3000);
  std::memcpy(b.mem, a.mem, a.size);
  dem_world* v = static_cast<dem_world*>(b.mem);
  std::memset(a.mem, 0xA5, a.size);  // the original is gone: the copy must not refer to it
  ASSERT_EQ(dem_world_init_caps(a.mem, a.size, &p, &c, &w), DEM_OK);
  ASSERT_EQ(dem_fill_rsa(w, &r, nullptr), DEM_OK);
  ASSERT_EQ(dem_protocol_start(w, &q), DEM_OK);
  step(w, 3000);
  for (int k = 0; k < 10; ++k) {
    step(w, 100);
    step(v, 100);
    ASSERT_EQ(hash_of(w), hash_of(v)) << "block " << k;
  }
}

// Snapshots record the saving world's capacities and what their state needs; they load
// into those, or into any capacities that hold the state, with the same continuation.
TEST(Capacities, SnapshotsLoadIntoAnyWorldThatHoldsThem) {
  TestWorld& big = shared_world(0);
  ASSERT_EQ(big.init(dem_default_params()), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  ASSERT_EQ(dem_fill_rsa(big, &r, nullptr), DEM_OK);
  dem_protocol_def q = fast_protocol();
  ASSERT_EQ(dem_protocol_start(big, &q), DEM_OK);
  step(big, 4000);
  size_t n = 0;
  ASSERT_EQ(dem_snapshot_size(big, &n), DEM_OK);
  std::vector<unsigned char> snap(n);
  ASSERT_EQ(dem_snapshot_save(big, snap.data(), n, nullptr), DEM_OK);
  dem_capacities saved, needed;
  ASSERT_EQ(dem_snapshot_capacities(snap.data(), n, &saved, &needed), DEM_OK);
  EXPECT_EQ(saved.max_discs, uint32_t(DEM_MAX_DISCS));
  EXPECT_EQ(saved.max_pairs, uint32_t(DEM_MAX_PAIRS));
  EXPECT_EQ(needed.max_discs, 58u);
  EXPECT_GT(needed.max_pairs, 50u);
  EXPECT_LT(needed.max_pairs, 300u);
  // Into a tiny world.
  const dem_capacities t = dem_default_capacities(64);
  Block b(dem_world_bytes(&t));
  dem_world* w = nullptr;
  EXPECT_EQ(dem_snapshot_load(b.mem, b.size, snap.data(), n, &w), DEM_ERR_BUFFER);  // its own capacities do not fit
  ASSERT_EQ(dem_snapshot_load_caps(b.mem, b.size, &t, snap.data(), n, &w), DEM_OK);
  EXPECT_EQ(hash_of(w), hash_of(big));
  for (int k = 0; k < 10; ++k) {
    step(big, 200);
    step(w, 200);
    ASSERT_EQ(hash_of(w), hash_of(big)) << "block " << k;
  }
  // Too small for its discs or its pairs: refused, the memory untouched.
  std::vector<unsigned char> before(static_cast<unsigned char*>(b.mem), static_cast<unsigned char*>(b.mem) + b.size);
  for (const dem_capacities& bad : {caps(57, 384, 256), caps(64, needed.max_pairs - 1, 256)}) {
    dem_world* x = nullptr;
    EXPECT_EQ(dem_snapshot_load_caps(b.mem, b.size, &bad, snap.data(), n, &x), DEM_ERR_CAPACITY);
    EXPECT_EQ(x, nullptr);
    EXPECT_EQ(std::memcmp(b.mem, before.data(), b.size), 0);
  }
  // And a snapshot of the tiny world, into the default capacities.
  size_t m = 0;
  ASSERT_EQ(dem_snapshot_size(w, &m), DEM_OK);
  std::vector<unsigned char> s2(m);
  ASSERT_EQ(dem_snapshot_save(w, s2.data(), m, nullptr), DEM_OK);
  ASSERT_EQ(dem_snapshot_capacities(s2.data(), m, &saved, nullptr), DEM_OK);
  EXPECT_EQ(saved.max_discs, 64u);
  TestWorld& other = shared_world(1);
  dem_world* y = nullptr;
  const dem_capacities d = caps(DEM_MAX_DISCS, DEM_MAX_PAIRS, DEM_MAX_CELLS);
  ASSERT_EQ(dem_snapshot_load_caps(other.raw(), dem_world_size(), &d, s2.data(), m, &y), DEM_OK);
  step(y, 300);
  step(w, 300);
  EXPECT_EQ(hash_of(y), hash_of(w));
}

}  // namespace
