// test_vector_paths.cpp - the disc-disc pass's AVX2 path (four pairs per vector) and its
// SSE2 path (two pairs) give the same bits. The kernel picks AVX2 at init when the
// processor has it (World::avx2, kernel/cpu.h); these tests turn the flag off in a twin
// world (an internal field: this file includes kernel/world.h) and compare the state
// hashes of the two runs step block by step block. The scalar path is compared with
// both by `make determinism` (its -DDEM_PAIR_SIMD=0 and -DDEM_PAIR_AVX2=0 builds).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "dem.h"
#include "test_world.h"
#include "world.h"

namespace {

using demtest::shared_world;

dem::World<double>& internal(dem_world* w) { return *reinterpret_cast<dem::World<double>*>(w); }

struct Case {
  const char* name;
  dem_params params;
  dem_rsa_def rsa;
  dem_protocol_def proto;
};

// Steps both worlds in blocks and fails at the first block whose hashes differ.
void expect_same_runs(const Case& c, uint32_t blocks, uint32_t steps_per_block) {
  dem_world* w[2];
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(shared_world(k).init(c.params), DEM_OK) << c.name;
    w[k] = shared_world(k).get();
    uint32_t added = 0;
    ASSERT_EQ(dem_fill_rsa(w[k], &c.rsa, &added), DEM_OK) << c.name;
    ASSERT_GT(added, 10u) << c.name;
    ASSERT_EQ(dem_protocol_start(w[k], &c.proto), DEM_OK) << c.name;
  }
  if (!internal(w[0]).avx2) GTEST_SKIP() << "this processor has no AVX2: one path only";
  internal(w[1]).avx2 = 0;
  uint64_t contacts = 0;
  for (uint32_t b = 0; b < blocks; ++b) {
    uint64_t h[2];
    for (int k = 0; k < 2; ++k) {
      uint32_t done = 0;
      ASSERT_EQ(dem_step(w[k], steps_per_block, &done), DEM_OK) << c.name << " block " << b;
      ASSERT_EQ(dem_state_hash(w[k], &h[k]), DEM_OK);
    }
    ASSERT_EQ(h[0], h[1]) << c.name << ": AVX2 and SSE2 runs differ after " << (b + 1) * steps_per_block
                          << " steps";
    contacts += demtest::stats(w[0]).n_contacts;
  }
  // The comparison means something only if the pairs were in contact.
  EXPECT_GT(contacts, blocks * 10ull) << c.name;
  EXPECT_EQ(dem_world_phase(w[0]), DEM_PHASE_SHEAR) << c.name << ": the run should reach the shear";
}

TEST(VectorPaths, PaperCaseSameBitsWithAndWithoutAvx2) {
  Case c{"paper", dem_default_params(), dem_default_rsa_def(), dem_default_protocol_def()};
  c.proto.compact_speed = 5.0;  // reach the shear within the test's steps
  c.proto.rest_max_time = 1.0;
  expect_same_runs(c, 40, 250);
}

// Periodic x (the seam's minimum image in the lanes), Hertz contacts, the contact lever
// and a table of radii: every branch of the four-pair lanes.
TEST(VectorPaths, PeriodicHertzContactLeverPolydisperseSameBits) {
  Case c{"periodic-hertz-lever-poly", dem_default_params(), dem_default_rsa_def(), dem_default_protocol_def()};
  c.params.periodic_x = 1;
  c.params.normal_law = DEM_NORMAL_HERTZ;
  c.params.lever = DEM_LEVER_CONTACT;
  c.params.box_right = 30.0;
  static const double radii[] = {0.6, 0.8, 1.0, 1.2};
  c.rsa.radii = radii;
  c.rsa.n_radii = 4;
  c.rsa.density = 1.0;  // mass pi r^2 (rsa.m is then ignored)
  c.proto.target_width = 30.0;
  c.proto.target_height = 15.0;
  c.proto.compact_speed = 5.0;
  c.proto.rest_max_time = 1.0;
  expect_same_runs(c, 40, 250);
}

}  // namespace
