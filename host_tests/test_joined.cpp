// test_joined.cpp - dem_step_joined (dem.h): the same bits as dem_step (also on every
// case of test_threads.cpp), rebuild counts and states that do not depend on how steps
// are grouped into calls (the joined sweep runs within a call, the two sweeps at a call's
// last step), and its two failures: a non-finite state halts one kick and drift on, the
// same whichever sweep finds it, and a list that does not fit halts the world after the
// kick (dem_step refuses the step instead), a halt that a snapshot keeps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "dem.h"
#include "test_world.h"

namespace {

using namespace demtest;

void paper_world(TestWorld& tw, const dem_params& p) {
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def rsa = dem_default_rsa_def();
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &rsa, &added), DEM_OK);
  const dem_protocol_def q = fast_protocol();
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
}

// Steps `total` steps in calls of `per_call`; the hash and stats at every multiple of 500.
struct Trace {
  std::vector<uint64_t> hashes;
  std::vector<uint64_t> rebuilds, rechecks;
};

Trace run_grouped(TestWorld& tw, uint32_t total, uint32_t per_call) {
  Trace t;
  uint32_t at = 0;
  while (at < total) {
    const uint32_t to_mark = 500 - at % 500;
    const uint32_t n = per_call < to_mark ? per_call : to_mark;
    uint32_t done = 0;
    EXPECT_EQ(dem_step_joined(tw, n, &done), DEM_OK) << "step " << at;
    EXPECT_EQ(done, n);
    if (done != n) break;
    at += n;
    if (at % 500 == 0) {
      t.hashes.push_back(hash_of(tw));
      const dem_stats s = stats(tw);
      t.rebuilds.push_back(s.n_rebuilds);
      t.rechecks.push_back(s.n_rechecks);
    }
  }
  return t;
}

// The paper's case through compaction, rest and shear (the joined sweep only in the
// shear): in calls of 1 step (never joined), 7 and 500 steps, dem_step_joined gives
// dem_step's hashes, and the same rebuild and recheck counts whatever the grouping.
TEST(Joined, SameBitsAndListCountsForAnyGrouping) {
  const uint32_t total = 8000;
  TestWorld& tw = shared_world();
  paper_world(tw, dem_default_params());
  ASSERT_FALSE(HasFatalFailure());
  std::vector<uint64_t> ref;
  for (uint32_t at = 0; at < total; at += 500) {
    step(tw, 500);
    ref.push_back(hash_of(tw));
  }
  EXPECT_EQ(dem_world_phase(tw), DEM_PHASE_SHEAR) << "the joined sweep runs in the shear phase";
  const uint64_t plain_rebuilds = stats(tw).n_rebuilds;
  Trace first;
  for (uint32_t per_call : {1u, 7u, 500u}) {
    SCOPED_TRACE("calls of " + std::to_string(per_call));
    paper_world(tw, dem_default_params());
    ASSERT_FALSE(HasFatalFailure());
    const Trace t = run_grouped(tw, total, per_call);
    ASSERT_EQ(t.hashes.size(), ref.size());
    for (size_t k = 0; k < ref.size(); ++k) ASSERT_EQ(t.hashes[k], ref[k]) << "at step " << 500 * (k + 1);
    if (per_call == 1) {
      first = t;
      // The list is tested after the kick: other rebuilds than dem_step's.
      EXPECT_NE(t.rebuilds.back(), plain_rebuilds);
    } else {
      EXPECT_EQ(t.rebuilds, first.rebuilds);
      EXPECT_EQ(t.rechecks, first.rechecks);
    }
  }
}

// Discs in a row, two of them pressed together with a dashpot of 1e300: the state
// becomes non-finite within a few steps. dem_step_joined halts at dem_step's step, with
// the same count of steps done, and leaves the discs one kick and drift on: the same
// state in one call of 10 steps (the joined sweep finds it) and in calls of 1 (the
// step's own finishing finds it, then kicks), and another state than dem_step's.
TEST(Joined, NonFiniteHaltsOneKickOnForAnyGrouping) {
  auto build = [](TestWorld& tw) {
    dem_params p = undamped_params();
    p.disc.cn = 1e300;
    ASSERT_EQ(tw.init(p), DEM_OK);
    for (int k = 0; k < 9; ++k) add(tw, disc_def(1.5 + 2.05 * k, 4.0));  // apart
    add(tw, disc_def(10, 10));
    add(tw, disc_def(11, 10));
    for (int k = 0; k < 9; ++k) add(tw, disc_def(1.5 + 2.05 * k, 16.0));
  };
  TestWorld& tw = shared_world(0);
  build(tw);
  ASSERT_FALSE(HasFatalFailure());
  uint32_t plain_done = 99;
  ASSERT_EQ(dem_step(tw, 10, &plain_done), DEM_ERR_UNSTABLE);
  dem_halt plain_halt;
  ASSERT_EQ(dem_get_halt(tw, &plain_halt), DEM_OK);
  const Snapshot plain = take_snapshot(tw);

  Snapshot joined[2];
  for (int g = 0; g < 2; ++g) {
    SCOPED_TRACE(g == 0 ? "one call" : "calls of 1");
    build(tw);
    ASSERT_FALSE(HasFatalFailure());
    uint32_t done = 0;
    dem_status s = DEM_OK;
    if (g == 0) {
      s = dem_step_joined(tw, 10, &done);
    } else {
      for (int k = 0; k < 10 && s == DEM_OK; ++k) {
        uint32_t d = 0;
        s = dem_step_joined(tw, 1, &d);
        done += d;
      }
    }
    EXPECT_EQ(s, DEM_ERR_UNSTABLE);
    EXPECT_EQ(done, plain_done);
    EXPECT_EQ(dem_world_step(tw), uint64_t(plain_done));
    dem_halt h;
    ASSERT_EQ(dem_get_halt(tw, &h), DEM_OK);
    EXPECT_EQ(h.status, DEM_ERR_UNSTABLE);
    EXPECT_EQ(h.step, plain_halt.step);
    joined[g] = take_snapshot(tw);
    // Halted: later calls do nothing.
    for (int k = 0; k < 2; ++k) {
      uint32_t d = 99;
      EXPECT_EQ(dem_step_joined(tw, 5, &d), DEM_ERR_UNSTABLE);
      EXPECT_EQ(d, 0u);
    }
    EXPECT_EQ(diff(joined[g], take_snapshot(tw)), "");
  }
  EXPECT_EQ(diff(joined[0], joined[1]), "");
  EXPECT_NE(diff(plain, joined[0]), "") << "the joined halt is one kick on from dem_step's";
  // The kick left every force accumulator at zero; dem_step's halt keeps the finishing's
  // accelerations, some of them not finite.
  bool plain_bad = false;
  for (uint32_t i = 0; i < joined[0].count; ++i) {
    EXPECT_EQ(joined[0].discs[i].ax, 0.0) << "disc " << i;
    if (!(plain.discs[i].ax == plain.discs[i].ax) || plain.discs[i].ax != 0.0) plain_bad = true;
  }
  EXPECT_TRUE(plain_bad);
}

// The paper's discs at the start of a fast compaction, in a world of c's capacities in b.
dem_world* compaction_world(const Block& b, const dem_capacities& c) {
  const dem_params p = dem_default_params();
  dem_world* w = nullptr;
  EXPECT_EQ(dem_world_init_caps(b.mem, b.size, &p, &c, &w), DEM_OK);
  if (!w) return nullptr;
  dem_rsa_def rsa = dem_default_rsa_def();
  uint32_t added = 0;
  EXPECT_EQ(dem_fill_rsa(w, &rsa, &added), DEM_OK);
  const dem_protocol_def q = fast_protocol();
  EXPECT_EQ(dem_protocol_start(w, &q), DEM_OK);
  return w;
}

// A compaction that needs more near pairs than the world holds: dem_step refuses the
// step and leaves the world running; dem_step_joined's rebuild after the kick cannot
// refuse, so the world halts with DEM_ERR_CAPACITY, its steps before it the same bits
// as dem_step's, and a snapshot keeps the halt.
TEST(Joined, FullListHaltsAfterTheKick) {
  // The smallest pair capacity that holds the first list but not a later one.
  uint32_t cap = 0;
  uint64_t refused_at = 0;
  for (uint32_t pairs = 10; pairs < 400 && !cap; pairs += 5) {
    const dem_capacities c = caps(64, pairs, 64);
    Block b(dem_world_bytes(&c));
    dem_world* w = compaction_world(b, c);
    ASSERT_NE(w, nullptr);
    uint32_t done = 0;
    const dem_status s = dem_step(w, 4000, &done);
    if (s == DEM_ERR_CAPACITY && done > 0) {
      cap = pairs;
      refused_at = dem_world_step(w);
      dem_halt h;
      ASSERT_EQ(dem_get_halt(w, &h), DEM_OK);
      EXPECT_EQ(h.status, DEM_OK) << "dem_step refuses without halting";
    }
  }
  ASSERT_NE(cap, 0u) << "no capacity between the first list and the compacted one";
  const dem_capacities c = caps(64, cap, 64);
  Block b(dem_world_bytes(&c));
  dem_world* w = compaction_world(b, c);
  ASSERT_NE(w, nullptr);
  uint32_t done = 0;
  EXPECT_EQ(dem_step_joined(w, 4000, &done), DEM_ERR_CAPACITY);
  // The lists are built at other steps, so the overflow may come some steps apart; the
  // halting step counts, as a step that halts DEM_ERR_UNSTABLE does.
  EXPECT_GT(done, 0u);
  EXPECT_LT(done, refused_at + 100);
  EXPECT_EQ(dem_world_step(w), uint64_t(done));
  dem_halt h;
  ASSERT_EQ(dem_get_halt(w, &h), DEM_OK);
  EXPECT_EQ(h.status, DEM_ERR_CAPACITY);
  EXPECT_EQ(h.step, dem_world_step(w));
  const uint64_t halted = hash_of(w);
  uint32_t d = 99;
  EXPECT_EQ(dem_step_joined(w, 3, &d), DEM_ERR_CAPACITY);
  EXPECT_EQ(d, 0u);
  EXPECT_EQ(dem_step(w, 3, &d), DEM_ERR_CAPACITY);
  EXPECT_EQ(d, 0u);
  EXPECT_EQ(hash_of(w), halted);
  // The snapshot keeps the halt.
  size_t size = 0, wrote = 0;
  ASSERT_EQ(dem_snapshot_size(w, &size), DEM_OK);
  std::vector<char> snap(size);
  ASSERT_EQ(dem_snapshot_save(w, snap.data(), size, &wrote), DEM_OK);
  Block b2(dem_world_bytes(&c));
  dem_world* w2 = nullptr;
  ASSERT_EQ(dem_snapshot_load_caps(b2.mem, b2.size, &c, snap.data(), wrote, &w2), DEM_OK);
  EXPECT_EQ(hash_of(w2), halted);
  dem_halt h2;
  ASSERT_EQ(dem_get_halt(w2, &h2), DEM_OK);
  EXPECT_EQ(h2.status, DEM_ERR_CAPACITY);
  EXPECT_EQ(dem_step(w2, 1, &d), DEM_ERR_CAPACITY);
  // Before the halt, and before dem_step's refusal, the two steppers' bits agree.
  const uint32_t before = static_cast<uint32_t>(std::min<uint64_t>(dem_world_step(w) - 1, refused_at));
  ASSERT_GT(before, 0u);
  Block b3(dem_world_bytes(&c)), b4(dem_world_bytes(&c));
  dem_world* w3 = compaction_world(b3, c);
  dem_world* w4 = compaction_world(b4, c);
  ASSERT_TRUE(w3 && w4);
  ASSERT_EQ(dem_step(w3, before, &d), DEM_OK);
  ASSERT_EQ(dem_step_joined(w4, before, &d), DEM_OK);
  EXPECT_EQ(hash_of(w3), hash_of(w4));
}

}  // namespace
