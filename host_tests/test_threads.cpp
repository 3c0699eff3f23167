// test_threads.cpp - dem_step_parallel (the step's chunks on the host's threads,
// port/host/step_threads.h) gives dem_step's bits for any number of threads and any
// chunking: the paper's case, a periodic lattice of 1e4 discs under shear, polydisperse
// Hertz discs with the contact lever, glued belts, every friction law, fixed point,
// every vector level; the same halt (DEM_ERR_TIMESTEP); and refuses bad arguments
// without stepping; the host pool runs every chunk once. dem_step_joined gives the same
// bits on every one of these cases too (its own tests: test_joined.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "dem.h"
#include "step_threads.h"
#include "test_world.h"

namespace {

using demtest::shared_world;

// A case: how to build its world in slot 0 or 1, and how many blocks of steps to run.
struct Case {
  std::string name;
  std::function<void(dem_world*)> build;  // after init: discs and the protocol
  dem_params params;
  uint32_t blocks, steps_per_block;
};

// Runs c on slot `slot` with stepper `step` and returns the hash after every block (and
// the halt status of the last step, if any).
std::vector<uint64_t> run(const Case& c, int slot, const std::function<dem_status(dem_world*, uint32_t, uint32_t*)>& step,
                          dem_status* last, uint64_t* contacts) {
  std::vector<uint64_t> out;
  EXPECT_EQ(shared_world(slot).init(c.params), DEM_OK) << c.name;
  dem_world* w = shared_world(slot).get();
  if (!w) return out;
  c.build(w);
  *last = DEM_OK;
  *contacts = 0;
  for (uint32_t b = 0; b < c.blocks; ++b) {
    uint32_t done = 0;
    *last = step(w, c.steps_per_block, &done);
    uint64_t h = 0;
    EXPECT_EQ(dem_state_hash(w, &h), DEM_OK);
    out.push_back(h);
    out.push_back(done);
    *contacts += demtest::stats(w).n_contacts;
    if (*last != DEM_OK) break;
  }
  return out;
}

// The serial run, then threads 1, 2 and 3 with chunks of min_items (small: many chunks
// even in a small world), then dem_step_joined, block by block.
void expect_same_for_any_threads(const Case& c, uint32_t min_items, dem_status expect_last = DEM_OK) {
  dem_status last_ref;
  uint64_t contacts = 0;
  const std::vector<uint64_t> ref = run(c, 0, dem_step, &last_ref, &contacts);
  ASSERT_FALSE(ref.empty());
  EXPECT_EQ(last_ref, expect_last) << c.name;
  // The comparison needs contacts (a halting case: some before its halt).
  EXPECT_GT(contacts, expect_last == DEM_OK ? 10ull * c.blocks : 0ull) << c.name;
  // Another stepper against dem_step's run, block by block.
  auto same_as_ref = [&](const std::string& who, const std::function<dem_status(dem_world*, uint32_t, uint32_t*)>& step) {
    dem_status last;
    uint64_t c2 = 0;
    const std::vector<uint64_t> got = run(c, 1, step, &last, &c2);
    EXPECT_EQ(last, last_ref) << c.name << ", " << who;
    ASSERT_EQ(got.size(), ref.size()) << c.name << ", " << who;
    for (size_t k = 0; k < ref.size(); k += 2) {
      ASSERT_EQ(got[k + 1], ref[k + 1]) << c.name << ": steps done, " << who << ", block " << k / 2;
      ASSERT_EQ(got[k], ref[k]) << c.name << ": " << who << " and dem_step differ after block " << k / 2;
    }
  };
  for (unsigned t : {1u, 2u, 3u}) {
    StepThreads pool(t, min_items);
    same_as_ref(std::to_string(t) + " threads",
                [&](dem_world* w, uint32_t n, uint32_t* done) { return pool.step(w, n, done); });
  }
  same_as_ref("dem_step_joined", dem_step_joined);
}

Case paper(const std::string& name) {
  Case c;
  c.name = name;
  c.params = dem_default_params();
  c.blocks = 40;
  c.steps_per_block = 250;
  c.build = [](dem_world* w) {
    dem_rsa_def rsa = dem_default_rsa_def();
    uint32_t added = 0;
    ASSERT_EQ(dem_fill_rsa(w, &rsa, &added), DEM_OK);
    dem_protocol_def q = dem_default_protocol_def();
    q.compact_speed = 5.0;  // compaction, rest and shear within the test
    q.rest_max_time = 1.0;
    ASSERT_EQ(dem_protocol_start(w, &q), DEM_OK);
  };
  return c;
}

TEST(Threads, PaperCaseEveryPhase) {
  Case c = paper("paper");
  expect_same_for_any_threads(c, 4);  // 58 discs in chunks of 4 or more
}

TEST(Threads, PaperCaseFixedPoint) {
  Case c = paper("paper fixed");
  c.params.number = DEM_NUMBER_FIXED;
  c.blocks = 16;
  expect_same_for_any_threads(c, 4);
}

TEST(Threads, EveryVectorLevel) {
  for (dem_simd s : {DEM_SIMD_SCALAR, DEM_SIMD_SSE2, DEM_SIMD_AVX2, DEM_SIMD_AVX512}) {
    Case c = paper(std::string("paper simd ") + std::to_string(static_cast<int>(s)));
    c.params.simd = s;
    if (dem_params_check(&c.params, nullptr) != DEM_OK) continue;  // not on this processor
    c.blocks = 12;
    expect_same_for_any_threads(c, 3);  // odd chunk edges cut the vector blocks
  }
}

// Periodic x, Hertz contacts, the contact lever and four radii; the rate_capped law.
TEST(Threads, PolydispersePeriodicHertzLever) {
  Case c = paper("polydisperse");
  c.params.periodic_x = 1;
  c.params.normal_law = DEM_NORMAL_HERTZ;
  c.params.lever = DEM_LEVER_CONTACT;
  c.params.box_right = 30.0;
  c.params.disc.friction_law = DEM_FRICTION_RATE_CAPPED;
  c.params.disc.v0 = 0.5;
  c.build = [](dem_world* w) {
    static const double radii[] = {0.6, 0.8, 1.0, 1.2};
    dem_rsa_def rsa = dem_default_rsa_def();
    rsa.radii = radii;
    rsa.n_radii = 4;
    rsa.density = 1.0;
    uint32_t added = 0;
    ASSERT_EQ(dem_fill_rsa(w, &rsa, &added), DEM_OK);
    dem_protocol_def q = dem_default_protocol_def();
    q.compact_speed = 5.0;
    q.rest_max_time = 1.0;
    q.target_width = 30.0;
    q.target_height = 15.0;
    q.shear_speed = 0.5;
    ASSERT_EQ(dem_protocol_start(w, &q), DEM_OK);
  };
  expect_same_for_any_threads(c, 5);
}

// Glued belts (the glued paths of the kick and the finishing), the spring drive and
// walls of their own static/kinetic material.
TEST(Threads, GluedBeltsSpringDriveStaticKineticWalls) {
  Case c = paper("glued");
  c.params.wall_follows_disc = 0;
  c.params.wall = c.params.disc;
  c.params.wall.friction_law = DEM_FRICTION_STATIC_KINETIC;
  c.params.wall.ck_kinetic = 0.3;
  c.build = [](dem_world* w) {
    dem_rsa_def rsa = dem_default_rsa_def();
    uint32_t added = 0;
    ASSERT_EQ(dem_fill_rsa(w, &rsa, &added), DEM_OK);
    dem_protocol_def q = dem_default_protocol_def();
    q.compact_speed = 5.0;
    q.rest_max_time = 1.0;
    q.wall_rough = DEM_WALL_GLUED;
    q.drive = DEM_DRIVE_SPRING;
    ASSERT_EQ(dem_protocol_start(w, &q), DEM_OK);
  };
  expect_same_for_any_threads(c, 4);
}

// The literal Euler scheme.
TEST(Threads, EulerScheme) {
  Case c = paper("euler");
  c.params.integrator = DEM_INTEGRATOR_EULER;
  c.params.cv = c.params.cv_rot = 30.0;
  c.blocks = 20;
  expect_same_for_any_threads(c, 4);
}

// The rate law at a step too large: the same halt, at the same step, the same contact.
TEST(Threads, RateLawHaltsAtTheSameContact) {
  Case c = paper("rate halt");
  c.params.disc.friction_law = DEM_FRICTION_RATE;
  c.blocks = 40;
  expect_same_for_any_threads(c, 4, DEM_ERR_TIMESTEP);
  dem_halt a, b;
  ASSERT_EQ(dem_get_halt(shared_world(0).get(), &a), DEM_OK);
  ASSERT_EQ(dem_get_halt(shared_world(1).get(), &b), DEM_OK);
  EXPECT_EQ(a.status, DEM_ERR_TIMESTEP);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.i, b.i);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(std::memcmp(&a.overlap, &b.overlap, sizeof a.overlap), 0);
}

// 1e4 discs on a jittered lattice in a periodic box, sheared from the first step (the
// bench's lattice route): the kernel's own chunk size, many chunks per stage.
TEST(Threads, PeriodicLattice1e4) {
  Case c;
  c.name = "lattice 1e4";
  c.params = dem_default_params();
  c.blocks = 6;
  c.steps_per_block = 100;
  const uint32_t cols = 93, rows = 107;  // 9951 discs
  const double sp = 1.98, W = sp * cols, y0 = 0.99, dy = (W - 2 * y0) / (rows - 1);
  c.params.periodic_x = 1;
  c.params.box_left = 0;
  c.params.box_right = W;
  c.params.box_bottom = 0;
  c.params.box_top = W;
  c.build = [=](dem_world* w) {
    uint64_t g = 7;
    auto jitter = [&g]() {
      uint64_t z = (g += 0x9E3779B97F4A7C15ull);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      return (double(z >> 11) / 9007199254740992.0 - 0.5) * 0.01;
    };
    for (uint32_t j = 0; j < rows; ++j) {
      for (uint32_t i = 0; i < cols; ++i) {
        dem_disc_def d = dem_default_disc_def();
        d.x = std::fmod((i + 0.5 * (j % 2) + 0.25) * sp + jitter() + W, W);
        d.y = y0 + j * dy + ((j > 0 && j + 1 < rows) ? jitter() : 0.0);
        ASSERT_EQ(dem_add_disc(w, &d, nullptr), DEM_OK);
      }
    }
    dem_protocol_def q = dem_default_protocol_def();
    q.target_width = W;
    q.target_height = W;
    q.rest_max_time = 0.0;
    ASSERT_EQ(dem_protocol_start(w, &q), DEM_OK);
  };
  expect_same_for_any_threads(c, 0);
}

// Bad arguments are refused before any step.
TEST(Threads, RefusesBadArgumentsWithoutStepping) {
  ASSERT_EQ(shared_world(0).init(dem_default_params()), DEM_OK);
  dem_world* w = shared_world(0).get();
  dem_rsa_def rsa = dem_default_rsa_def();
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(w, &rsa, &added), DEM_OK);
  const size_t need = dem_step_scratch_bytes(w);
  EXPECT_GT(need, 4096u);
  EXPECT_EQ(dem_step_scratch_bytes(nullptr), 0u);
  std::vector<uint64_t> scratch(need / 8 + 2);
  StepThreads pool(2);
  dem_executor ex = *pool.executor();
  uint64_t h0 = 0, h1 = 0;
  ASSERT_EQ(dem_state_hash(w, &h0), DEM_OK);
  uint32_t done = 99;
  EXPECT_EQ(dem_step_parallel(w, 10, &done, nullptr, scratch.data(), need), DEM_ERR_NULL);
  EXPECT_EQ(done, 0u);
  EXPECT_EQ(dem_step_parallel(w, 10, &done, &ex, nullptr, need), DEM_ERR_NULL);
  EXPECT_EQ(dem_step_parallel(w, 10, &done, &ex, scratch.data(), need - 1), DEM_ERR_BUFFER);
  EXPECT_EQ(dem_step_parallel(w, 10, &done, &ex, reinterpret_cast<unsigned char*>(scratch.data()) + 4, need),
            DEM_ERR_BUFFER);
  dem_executor bad = ex;
  bad.threads = 0;
  EXPECT_EQ(dem_step_parallel(w, 10, &done, &bad, scratch.data(), need), DEM_ERR_RANGE);
  bad = ex;
  bad.run = nullptr;
  EXPECT_EQ(dem_step_parallel(w, 10, &done, &bad, scratch.data(), need), DEM_ERR_NULL);
  EXPECT_EQ(dem_step_parallel(nullptr, 10, &done, &ex, scratch.data(), need), DEM_ERR_NULL);
  ASSERT_EQ(dem_state_hash(w, &h1), DEM_OK);
  EXPECT_EQ(h0, h1);
  EXPECT_EQ(dem_world_step(w), 0u);
  // And the good call steps.
  EXPECT_EQ(dem_step_parallel(w, 10, &done, &ex, scratch.data(), need), DEM_OK);
  EXPECT_EQ(done, 10u);
  EXPECT_EQ(dem_world_step(w), 10u);
}

}  // namespace

// The pool itself: every chunk of a run exactly once, for counts below, at and beyond a
// stage's 32 (a run of more is several stages), and none for zero; the results land
// whichever thread took a chunk (its own share first, then the others').
TEST(Threads, PoolRunsEveryChunkOnce) {
  struct Task {
    std::atomic<uint32_t> hits[100];
  };
  for (unsigned t : {1u, 2u, 3u}) {
    StepThreads pool(t);
    const dem_executor* ex = pool.executor();
    for (uint32_t n : {0u, 1u, 2u, 7u, 31u, 32u, 33u, 64u, 100u}) {
      for (int round = 0; round < 20; ++round) {
        Task task;
        for (auto& h : task.hits) h.store(0);
        ex->run([](void* p, uint32_t c) { static_cast<Task*>(p)->hits[c].fetch_add(1); }, &task, n, ex->user);
        for (uint32_t c = 0; c < 100; ++c)
          ASSERT_EQ(task.hits[c].load(), c < n ? 1u : 0u) << "threads " << t << ", " << n << " chunks, chunk " << c;
      }
    }
  }
}
