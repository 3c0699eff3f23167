// test_abi.cpp - the C ABI's contract: defaults, memory, argument checking ("a call that
// returns an error has changed nothing"), capacity, halting on non-finite states.
#include <functional>
#include <memory>
#include <set>

#include "test_world.h"

using namespace demtest;

// ---- Defaults ---------------------------------------------------------------------------------
TEST(Abi, DefaultsAreThePapersSet) {
  dem_params p = dem_default_params();
  EXPECT_EQ(p.dt, 1e-3);
  EXPECT_EQ(p.disc.cn, 1e4);
  EXPECT_EQ(p.disc.cs, 1e4);
  EXPECT_EQ(p.disc.ck, 0.5);
  EXPECT_EQ(p.cv, 10.0);
  EXPECT_EQ(p.cv_rot, 10.0);
  EXPECT_EQ(p.integrator, DEM_INTEGRATOR_CENTRAL);
  EXPECT_EQ(p.normal_law, DEM_NORMAL_LINEAR);
  EXPECT_EQ(p.lever, DEM_LEVER_RADIUS);
  EXPECT_EQ(p.periodic_x, 0);
  EXPECT_EQ(p.box_left, 0.0);
  EXPECT_EQ(p.box_right, 20.0);
  EXPECT_EQ(p.box_bottom, 0.0);
  EXPECT_EQ(p.box_top, 20.0);
  EXPECT_EQ(p.skin, 0.2);
  EXPECT_EQ(p.cell_size, 0.0);
  EXPECT_EQ(p.seed, 1u);
  EXPECT_EQ(p.number, DEM_NUMBER_DOUBLE);

  dem_disc_def d = dem_default_disc_def();
  EXPECT_EQ(d.r, 1.0);
  EXPECT_EQ(d.m, 1.0);
  EXPECT_EQ(d.inertia, 0.0);
  EXPECT_EQ(d.x, 0.0);
  EXPECT_EQ(d.y, 0.0);
  EXPECT_EQ(d.theta, 0.0);
  EXPECT_EQ(d.vx, 0.0);
  EXPECT_EQ(d.vy, 0.0);
  EXPECT_EQ(d.omega, 0.0);

  dem_rsa_def r = dem_default_rsa_def();
  EXPECT_EQ(r.r, 1.0);
  EXPECT_EQ(r.m, 1.0);
  EXPECT_EQ(r.inertia, 0.0);
  EXPECT_EQ(r.max_failures, 1000u);
  EXPECT_EQ(r.max_discs, 0xffffffffu);  // no limit but the capacity

  dem_protocol_def q = dem_default_protocol_def();
  EXPECT_EQ(q.target_width, 14.0);
  EXPECT_EQ(q.target_height, 14.0);
  EXPECT_EQ(q.compact_speed, 1.0);
  EXPECT_EQ(q.rest_speed, 1e-3);
  EXPECT_EQ(q.rest_max_time, 20.0);
  EXPECT_EQ(q.shear_speed, 5.0);
}

TEST(Abi, WorldSizeAndAlignment) {
  const size_t a = dem_world_align();
  EXPECT_EQ(a, 64u);  // a cache line; memory aligned to 8 is accepted (the next test)
  EXPECT_EQ(a & (a - 1), 0u);
  EXPECT_GT(dem_world_size(), 0u);
  EXPECT_EQ(dem_world_size(), size_t(DEM_WORLD_BYTES_DEFAULT));
  EXPECT_GE(alignof(dem_world_storage), a);
}

TEST(Abi, InitInTheStaticStorageTypeAndReadParamsBack) {
  std::unique_ptr<dem_world_storage> mem(new dem_world_storage);  // uninitialised
  dem_params p = dem_default_params();
  p.dt = 5e-4;
  p.disc.ck = 0.3;
  p.cv_rot = 2.5;
  p.lever = DEM_LEVER_CONTACT;
  p.normal_law = DEM_NORMAL_HERTZ;
  p.box_left = -1;
  p.box_top = 30;
  p.skin = 0.3;
  p.cell_size = 4.0;
  p.seed = 99;
  dem_world* w = nullptr;
  ASSERT_EQ(dem_world_init(mem.get(), sizeof *mem, &p, &w), DEM_OK);
  ASSERT_NE(w, nullptr);
  EXPECT_GE(reinterpret_cast<unsigned char*>(w), mem->bytes);
  EXPECT_LT(reinterpret_cast<unsigned char*>(w), mem->bytes + sizeof *mem);
  // Params read back bitwise (compared through the snapshot's params fields only).
  Snapshot a = take_snapshot(w), b = a;
  b.params = p;
  EXPECT_EQ(diff(a, b), "");
  EXPECT_EQ(dem_disc_count(w), 0u);
  dem_stats st = stats(w);
  EXPECT_EQ(st.step, 0u);
  EXPECT_EQ(st.n_discs, 0u);
  EXPECT_EQ(st.phase, DEM_PHASE_IDLE);
  EXPECT_EQ(st.warnings, 0u);
  EXPECT_EQ(dem_world_phase(w), DEM_PHASE_IDLE);
  EXPECT_EQ(wall(w, DEM_WALL_LEFT).position, -1.0);
  EXPECT_EQ(wall(w, DEM_WALL_TOP).position, 30.0);
}

TEST(Abi, StatusAndPhaseStrings) {
  std::set<std::string> seen;
  for (int s = 0; s < DEM_STATUS_COUNT; ++s) {
    const char* t = dem_status_str(dem_status(s));
    ASSERT_NE(t, nullptr) << s;
    EXPECT_GT(std::strlen(t), 0u) << s;
    EXPECT_TRUE(seen.insert(t).second) << "duplicate message for status " << s << ": " << t;
  }
  EXPECT_NE(dem_status_str(DEM_STATUS_COUNT), nullptr);
  // Values that are no enumerator. (C++ can only form values inside the enumeration's
  // range, 0..15 for dem_status, without undefined behaviour; C callers can pass any int.)
  EXPECT_NE(dem_status_str(enum_value<dem_status>(13)), nullptr);
  EXPECT_NE(dem_status_str(enum_value<dem_status>(15)), nullptr);
  EXPECT_STREQ(dem_phase_str(DEM_PHASE_IDLE), "idle");
  EXPECT_STREQ(dem_phase_str(DEM_PHASE_COMPACT), "compact");
  EXPECT_STREQ(dem_phase_str(DEM_PHASE_REST), "rest");
  EXPECT_STREQ(dem_phase_str(DEM_PHASE_SHEAR), "shear");
}

TEST(Abi, AddDiscReadsBackAndNumbersInOrder) {
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
  dem_disc_def d = disc_def(3.0, 4.0, 0.75, 2.0);
  d.theta = 0.5;
  d.vx = 1.25;
  d.vy = -0.5;
  d.omega = 3.0;
  uint32_t id = 77;
  ASSERT_EQ(dem_add_disc(tw, &d, &id), DEM_OK);
  EXPECT_EQ(id, 0u);
  d.inertia = 0.1;
  d.x = 15.0;
  ASSERT_EQ(dem_add_disc(tw, &d, &id), DEM_OK);
  EXPECT_EQ(id, 1u);
  ASSERT_EQ(dem_add_disc(tw, &d, nullptr), DEM_OK);  // out_id may be null
  EXPECT_EQ(dem_disc_count(tw), 3u);
  EXPECT_EQ(stats(tw).n_discs, 3u);
  dem_disc_state s = disc(tw, 0);
  EXPECT_EQ(s.x, 3.0);
  EXPECT_EQ(s.y, 4.0);
  EXPECT_EQ(s.theta, 0.5);
  EXPECT_EQ(s.vx, 1.25);
  EXPECT_EQ(s.vy, -0.5);
  EXPECT_EQ(s.omega, 3.0);
  EXPECT_EQ(s.ax, 0.0);
  EXPECT_EQ(s.ay, 0.0);
  EXPECT_EQ(s.alpha, 0.0);
  EXPECT_EQ(s.r, 0.75);
  EXPECT_EQ(s.m, 2.0);
  EXPECT_EQ(s.inertia, 0.5 * 2.0 * 0.75 * 0.75);
  EXPECT_EQ(disc(tw, 1).inertia, 0.1);
  EXPECT_EQ(disc(tw, 1).x, 15.0);
  // dem_set_disc replaces the state.
  dem_disc_def e = disc_def(9.0, 8.0, 0.5, 4.0);
  e.vy = 2.0;
  ASSERT_EQ(dem_set_disc(tw, 1, &e), DEM_OK);
  s = disc(tw, 1);
  EXPECT_EQ(s.x, 9.0);
  EXPECT_EQ(s.y, 8.0);
  EXPECT_EQ(s.vy, 2.0);
  EXPECT_EQ(s.r, 0.5);
  EXPECT_EQ(s.m, 4.0);
  EXPECT_EQ(s.inertia, 0.5 * 4.0 * 0.25);
  EXPECT_EQ(dem_disc_count(tw), 3u);
}

TEST(Abi, StepCountsStepsAndTime) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(10, 10));
  uint32_t done = 99;
  ASSERT_EQ(dem_step(tw, 7, &done), DEM_OK);
  EXPECT_EQ(done, 7u);
  ASSERT_EQ(dem_step(tw, 0, &done), DEM_OK);
  EXPECT_EQ(done, 0u);
  ASSERT_EQ(dem_step(tw, 3, nullptr), DEM_OK);  // out_done may be null
  dem_stats st = stats(tw);
  EXPECT_EQ(st.step, 10u);
  EXPECT_NEAR(st.time, 10 * p.dt, 16 * kEps * 10 * p.dt);
}

// ---- Memory -----------------------------------------------------------------------------------
namespace {
bool all_bytes(const void* mem, size_t n, unsigned char v) {
  const unsigned char* b = static_cast<const unsigned char*>(mem);
  for (size_t i = 0; i < n; ++i)
    if (b[i] != v) return false;
  return true;
}
}  // namespace

TEST(Abi, InitRefusesBadMemoryAndWritesNothing) {
  TestWorld& tw = shared_world(1);
  const size_t size = dem_world_size();
  unsigned char* mem = static_cast<unsigned char*>(tw.raw());
  std::memset(mem, 0xA5, tw.capacity());
  dem_params p = dem_default_params();
  dem_world* const sentinel = reinterpret_cast<dem_world*>(&p);
  dem_world* out = sentinel;
  EXPECT_EQ(dem_world_init(nullptr, size, &p, &out), DEM_ERR_NULL);
  EXPECT_EQ(dem_world_init(mem, size, &p, nullptr), DEM_ERR_NULL);
  EXPECT_EQ(dem_world_init(mem, size, nullptr, &out), DEM_ERR_NULL);
  EXPECT_EQ(dem_world_init(mem, size - 1, &p, &out), DEM_ERR_BUFFER);
  EXPECT_EQ(dem_world_init(mem, 0, &p, &out), DEM_ERR_BUFFER);
  EXPECT_EQ(dem_world_init(mem, 64, &p, &out), DEM_ERR_BUFFER);
  EXPECT_EQ(dem_world_init(mem + 1, size, &p, &out), DEM_ERR_BUFFER);
  EXPECT_EQ(dem_world_init(mem + 4, size, &p, &out), DEM_ERR_BUFFER);
  EXPECT_EQ(out, sentinel);
  EXPECT_TRUE(all_bytes(mem, tw.capacity(), 0xA5)) << "a refused init wrote to the memory";
  // And the memory still is not a world.
  EXPECT_EQ(dem_disc_count(reinterpret_cast<dem_world*>(mem)), 0u);
  dem_stats st;
  EXPECT_EQ(dem_get_stats(reinterpret_cast<dem_world*>(mem), &st), DEM_ERR_NOT_WORLD);
  // A larger, aligned buffer is fine; so is an aligned offset into it.
  EXPECT_EQ(dem_world_init(mem + 8, size, &p, &out), DEM_OK);
  EXPECT_NE(out, sentinel);
}

namespace {
struct BadParams {
  const char* what;
  std::function<void(dem_params&)> mutate;
  std::set<dem_status> expected;
};

std::vector<BadParams> bad_params() {
  // dem.h: every double must be finite, else DEM_ERR_NOT_FINITE; outside its range
  // ([..] in dem.h), DEM_ERR_RANGE.
  const std::set<dem_status> R = {DEM_ERR_RANGE}, F = {DEM_ERR_NOT_FINITE};
  return {
      {"dt 0", [](dem_params& p) { p.dt = 0; }, R},
      {"dt < 0", [](dem_params& p) { p.dt = -1e-3; }, R},
      {"dt NaN", [](dem_params& p) { p.dt = kNaN; }, F},
      {"dt inf", [](dem_params& p) { p.dt = kInf; }, F},
      {"cn < 0", [](dem_params& p) { p.disc.cn = -1; }, R},
      {"cn NaN", [](dem_params& p) { p.disc.cn = kNaN; }, F},
      {"cs < 0", [](dem_params& p) { p.disc.cs = -1; }, R},
      {"cs inf", [](dem_params& p) { p.disc.cs = kInf; }, F},
      {"ck < 0", [](dem_params& p) { p.disc.ck = -0.5; }, R},
      {"ck NaN", [](dem_params& p) { p.disc.ck = kNaN; }, F},
      {"cv < 0", [](dem_params& p) { p.cv = -10; }, R},
      {"cv_rot < 0", [](dem_params& p) { p.cv_rot = -1; }, R},
      {"cv_rot -inf", [](dem_params& p) { p.cv_rot = -kInf; }, F},
      {"integrator 2", [](dem_params& p) { set_enum(&p.integrator, 2); }, R},
      {"integrator -1", [](dem_params& p) { set_enum(&p.integrator, -1); }, R},
      {"normal_law 2", [](dem_params& p) { set_enum(&p.normal_law, 2); }, R},
      {"lever 2", [](dem_params& p) { set_enum(&p.lever, 2); }, R},
      {"number 2", [](dem_params& p) { set_enum(&p.number, 2); }, R},
      {"number -1", [](dem_params& p) { set_enum(&p.number, -1); }, R},
      // Fixed point (Q32.32): values must fit +-2^31, positive ones must not round to 0.
      {"fixed: box_right 3e9", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.box_right = 3e9; }, R},
      {"fixed: box_left -2^31", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.box_left = -2147483648.0; }, R},
      {"fixed: cn 2^31", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.disc.cn = 2147483648.0; }, R},
      {"fixed: dt 1e-11 rounds to 0", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.dt = 1e-11; }, R},
      {"fixed: cs 1e-11 rounds to 0", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.disc.cs = 1e-11; }, R},
      {"fixed: ck 1e-12 rounds to 0", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.disc.ck = 1e-12; }, R},
      {"fixed: cs 3e-10 (1 ulp), 1/cs = 2^32", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.disc.cs = 3e-10; }, R},
      {"fixed: period 2^31 - 1 - (-2)", [](dem_params& p) { set_enum(&p.number, DEM_NUMBER_FIXED); p.box_left = -2; p.box_right = 2147483647.0; }, R},
      {"periodic_x 2", [](dem_params& p) { p.periodic_x = 2; }, R},
      {"periodic_x -1", [](dem_params& p) { p.periodic_x = -1; }, R},
      {"box_left NaN", [](dem_params& p) { p.box_left = kNaN; }, F},
      {"box_top inf", [](dem_params& p) { p.box_top = kInf; }, F},
      {"box_right < box_left", [](dem_params& p) { p.box_right = -5; }, R},
      {"box_top == box_bottom", [](dem_params& p) { p.box_top = p.box_bottom; }, R},
      {"cn 0", [](dem_params& p) { p.disc.cn = 0; }, R},
      {"skin < 0", [](dem_params& p) { p.skin = -0.1; }, R},
      {"skin NaN", [](dem_params& p) { p.skin = kNaN; }, F},
      {"cell_size < 0", [](dem_params& p) { p.cell_size = -1; }, R},
      {"cell_size NaN", [](dem_params& p) { p.cell_size = kNaN; }, F},
  };
}

// A world with some history: discs with contacts (and tangential springs), moving walls,
// a partly used PRNG. Deterministic.
void build_busy_world(TestWorld& tw) {
  dem_params p = dem_default_params();
  p.seed = 11;
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  r.max_discs = 40;
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  for (uint32_t i = 0; i < dem_disc_count(tw); ++i) {
    dem_disc_state s = disc(tw, i);
    dem_disc_def d = disc_def(s.x, s.y, s.r, s.m);
    d.vx = std::sin(1.7 * i) * 3;
    d.vy = std::cos(2.3 * i) * 3;
    d.omega = std::sin(0.9 * i) * 2;
    ASSERT_EQ(dem_set_disc(tw, i, &d), DEM_OK);
  }
  ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_BOTTOM, 0.4, 0.2), DEM_OK);
  ASSERT_EQ(dem_set_wall_velocity(tw, DEM_WALL_LEFT, 0.1, -0.3), DEM_OK);
  step(tw, 300);
}

// After the busy world: more RSA (uses the PRNG) and more steps.
Snapshot continue_busy_world(TestWorld& tw) {
  dem_rsa_def r = dem_default_rsa_def();
  r.max_discs = 5;
  uint32_t added = 0;
  EXPECT_EQ(dem_fill_rsa(tw, &r, &added), DEM_OK);
  EXPECT_GT(added, 0u);
  uint32_t done = 0;
  EXPECT_EQ(dem_step(tw, 100, &done), DEM_OK);
  return take_snapshot(tw);
}
}  // namespace

TEST(Abi, InitRefusesBadParamsAndLeavesALiveWorldAlone) {
  TestWorld& tw = shared_world();
  build_busy_world(tw);
  ASSERT_FALSE(HasFatalFailure());
  const Snapshot before = take_snapshot(tw);
  for (const BadParams& b : bad_params()) {
    SCOPED_TRACE(b.what);
    dem_params p = dem_default_params();
    b.mutate(p);
    dem_world* const sentinel = reinterpret_cast<dem_world*>(&p);
    dem_world* out = sentinel;
    const dem_status s = dem_world_init(tw.raw(), dem_world_size(), &p, &out);
    EXPECT_TRUE(b.expected.count(s)) << "got " << dem_status_str(s);
    EXPECT_EQ(out, sentinel);
    EXPECT_EQ(diff(before, take_snapshot(tw)), "");
  }
}

// Every call that takes a world, with valid other arguments, must return `want` for
// this handle. One list, so a call added to the ABI is added here once.
void expect_every_call_refuses(dem_world* w, dem_status want) {
  dem_params p;
  dem_disc_def d = disc_def(5, 5);
  dem_disc_state ds;
  dem_wall_state ws;
  dem_rsa_def r = dem_default_rsa_def();
  dem_protocol_def q = dem_default_protocol_def();
  dem_stats st;
  dem_contact_cursor cur;
  std::memset(&cur, 0, sizeof cur);
  dem_contact c;
  uint32_t u = 0;
  EXPECT_EQ(dem_world_get_params(w, &p), want);
  EXPECT_EQ(dem_add_disc(w, &d, &u), want);
  EXPECT_EQ(dem_set_disc(w, 0, &d), want);
  EXPECT_EQ(dem_move_disc(w, 0, 1e-3, 0.0), want);
  EXPECT_EQ(dem_disc_count(w), 0u);
  EXPECT_EQ(dem_get_disc(w, 0, &ds), want);
  EXPECT_EQ(dem_get_wall(w, DEM_WALL_LEFT, &ws), want);
  EXPECT_EQ(dem_set_wall_velocity(w, DEM_WALL_LEFT, 0, 0), want);
  EXPECT_EQ(dem_fill_rsa(w, &r, &u), want);
  EXPECT_EQ(dem_protocol_start(w, &q), want);
  EXPECT_EQ(dem_step(w, 1, &u), want);
  EXPECT_EQ(dem_get_stats(w, &st), want);
  EXPECT_EQ(dem_contact_next(w, &cur, &c), want);
  EXPECT_EQ(dem_protocol_stop(w), want);
  EXPECT_EQ(dem_reset_contact_dissipation(w), want);
  dem_stress sig[4];
  double box[4];
  dem_ledger led;
  EXPECT_EQ(dem_get_stresses(w, sig, 4), want);
  EXPECT_EQ(dem_get_box_stress(w, box), want);
  EXPECT_EQ(dem_get_ledger(w, &led), want);
  uint64_t hash = 0;
  size_t bytes = 0;
  unsigned char buf[64];
  EXPECT_EQ(dem_state_hash(w, &hash), want);
  EXPECT_EQ(dem_snapshot_size(w, &bytes), want);
  EXPECT_EQ(dem_snapshot_save(w, buf, sizeof buf, &bytes), want);
}

TEST(Abi, NotAWorld) {
  TestWorld& tw = shared_world(1);
  for (unsigned char fill : {0x00, 0xA5}) {
    SCOPED_TRACE("fill " + std::to_string(int(fill)));
    std::memset(tw.raw(), fill, tw.capacity());
    expect_every_call_refuses(static_cast<dem_world*>(tw.raw()), DEM_ERR_NOT_WORLD);
    EXPECT_TRUE(all_bytes(tw.raw(), tw.capacity(), fill)) << "a call wrote into a non-world";
  }
}

TEST(Abi, NullWorldAndNullOutputs) {
  expect_every_call_refuses(nullptr, DEM_ERR_NULL);
}

// Every refused call on a busy world: the right status, and the whole observable state
// bitwise unchanged. At the end the world must continue exactly as a world that never
// saw the refused calls (this also covers state the ABI does not show: contact
// histories, the PRNG, the near-pair list).
TEST(Abi, RefusedCallsChangeNothing) {
  TestWorld& tw = shared_world();
  build_busy_world(tw);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_GT(stats(tw).n_contacts + stats(tw).n_wall_contacts, 0u) << "test setup: want contacts";
  const Snapshot reference_end = continue_busy_world(tw);

  build_busy_world(tw);
  ASSERT_FALSE(HasFatalFailure());
  dem_world* w = tw;
  const Snapshot before = take_snapshot(w);
  const uint32_t n = dem_disc_count(w);
  int calls = 0;
  auto refused = [&](const char* what, dem_status expected, dem_status got) {
    ++calls;
    EXPECT_EQ(got, expected) << what << ": got " << dem_status_str(got);
    EXPECT_EQ(diff(before, take_snapshot(w)), "") << what;
  };

  // Outputs.
  refused("get_params out null", DEM_ERR_NULL, dem_world_get_params(w, nullptr));
  refused("get_disc out null", DEM_ERR_NULL, dem_get_disc(w, 0, nullptr));
  refused("get_wall out null", DEM_ERR_NULL, dem_get_wall(w, DEM_WALL_TOP, nullptr));
  refused("get_stats out null", DEM_ERR_NULL, dem_get_stats(w, nullptr));
  dem_contact c;
  dem_contact_cursor cur;
  std::memset(&cur, 0, sizeof cur);
  refused("contact_next cursor null", DEM_ERR_NULL, dem_contact_next(w, nullptr, &c));
  refused("contact_next out null", DEM_ERR_NULL, dem_contact_next(w, &cur, nullptr));
  std::vector<dem_stress> sig(n);
  refused("get_stresses out null", DEM_ERR_NULL, dem_get_stresses(w, nullptr, n));
  refused("get_stresses count < n", DEM_ERR_BUFFER, dem_get_stresses(w, sig.data(), n - 1));
  refused("get_box_stress out null", DEM_ERR_NULL, dem_get_box_stress(w, nullptr));
  refused("get_ledger out null", DEM_ERR_NULL, dem_get_ledger(w, nullptr));

  // Indices.
  dem_disc_state ds;
  dem_wall_state ws;
  refused("get_disc n", DEM_ERR_INDEX, dem_get_disc(w, n, &ds));
  refused("get_disc max", DEM_ERR_INDEX, dem_get_disc(w, 0xFFFFFFFFu, &ds));
  refused("get_wall 4", DEM_ERR_INDEX, dem_get_wall(w, enum_value<dem_wall>(4), &ws));
  // 7: the largest value C++ can form for dem_wall (range 0..7) without undefined behaviour.
  refused("get_wall 7", DEM_ERR_INDEX, dem_get_wall(w, enum_value<dem_wall>(7), &ws));
  refused("set_wall_velocity 4", DEM_ERR_INDEX, dem_set_wall_velocity(w, enum_value<dem_wall>(4), 0, 0));
  refused("set_wall_velocity 7", DEM_ERR_INDEX,
          dem_set_wall_velocity(w, enum_value<dem_wall>(7), 0, 0));
  dem_disc_def good = disc_def(10, 10);
  refused("set_disc n", DEM_ERR_INDEX, dem_set_disc(w, n, &good));
  refused("set_disc max", DEM_ERR_INDEX, dem_set_disc(w, 0xFFFFFFFFu, &good));
  refused("move_disc n", DEM_ERR_INDEX, dem_move_disc(w, n, 1e-3, 0.0));
  // Moves: non-finite, or out of the box (the box is [0, 20]^2 here; far beyond it).
  refused("move_disc dx NaN", DEM_ERR_NOT_FINITE, dem_move_disc(w, 0, kNaN, 0.0));
  refused("move_disc dy inf", DEM_ERR_NOT_FINITE, dem_move_disc(w, 0, 0.0, kInf));
  refused("move_disc out of the box", DEM_ERR_GEOMETRY, dem_move_disc(w, 0, 1e3, 0.0));
  refused("move_disc below the box", DEM_ERR_GEOMETRY, dem_move_disc(w, 0, 0.0, -1e3));

  // Wall velocities.
  refused("wall ux NaN", DEM_ERR_NOT_FINITE, dem_set_wall_velocity(w, DEM_WALL_LEFT, kNaN, 0));
  refused("wall uy inf", DEM_ERR_NOT_FINITE, dem_set_wall_velocity(w, DEM_WALL_TOP, 0, kInf));
  refused("wall ux -inf", DEM_ERR_NOT_FINITE, dem_set_wall_velocity(w, DEM_WALL_RIGHT, -kInf, 1));

  // Disc definitions, through dem_add_disc (out_id untouched) and dem_set_disc.
  struct BadDisc {
    const char* what;
    std::function<void(dem_disc_def&)> mutate;
    dem_status expected;
  };
  const BadDisc bad_discs[] = {
      {"x NaN", [](dem_disc_def& d) { d.x = kNaN; }, DEM_ERR_NOT_FINITE},
      {"y inf", [](dem_disc_def& d) { d.y = kInf; }, DEM_ERR_NOT_FINITE},
      {"r NaN", [](dem_disc_def& d) { d.r = kNaN; }, DEM_ERR_NOT_FINITE},
      {"m inf", [](dem_disc_def& d) { d.m = kInf; }, DEM_ERR_NOT_FINITE},
      {"inertia NaN", [](dem_disc_def& d) { d.inertia = kNaN; }, DEM_ERR_NOT_FINITE},
      {"theta inf", [](dem_disc_def& d) { d.theta = kInf; }, DEM_ERR_NOT_FINITE},
      {"vx NaN", [](dem_disc_def& d) { d.vx = kNaN; }, DEM_ERR_NOT_FINITE},
      {"vy -inf", [](dem_disc_def& d) { d.vy = -kInf; }, DEM_ERR_NOT_FINITE},
      {"omega NaN", [](dem_disc_def& d) { d.omega = kNaN; }, DEM_ERR_NOT_FINITE},
      {"r 0", [](dem_disc_def& d) { d.r = 0; }, DEM_ERR_RANGE},
      {"r < 0", [](dem_disc_def& d) { d.r = -1; }, DEM_ERR_RANGE},
      {"m 0", [](dem_disc_def& d) { d.m = 0; }, DEM_ERR_RANGE},
      {"m < 0", [](dem_disc_def& d) { d.m = -2; }, DEM_ERR_RANGE},
      {"inertia < 0", [](dem_disc_def& d) { d.inertia = -0.5; }, DEM_ERR_RANGE},
      {"x left of the box", [](dem_disc_def& d) { d.x = -1; }, DEM_ERR_GEOMETRY},
      {"x right of the box", [](dem_disc_def& d) { d.x = 25; }, DEM_ERR_GEOMETRY},
      {"y below the box", [](dem_disc_def& d) { d.y = -0.5; }, DEM_ERR_GEOMETRY},
      {"y above the box", [](dem_disc_def& d) { d.y = 1e9; }, DEM_ERR_GEOMETRY},
  };
  for (const BadDisc& b : bad_discs) {
    dem_disc_def d = good;
    b.mutate(d);
    uint32_t id = 12345;
    refused((std::string("add_disc ") + b.what).c_str(), b.expected, dem_add_disc(w, &d, &id));
    EXPECT_EQ(id, 12345u) << b.what << ": out_id written by a refused call";
    refused((std::string("set_disc ") + b.what).c_str(), b.expected, dem_set_disc(w, 3, &d));
  }
  refused("add_disc def null", DEM_ERR_NULL, dem_add_disc(w, nullptr, nullptr));
  refused("set_disc def null", DEM_ERR_NULL, dem_set_disc(w, 0, nullptr));

  // RSA definitions.
  struct BadRsa {
    const char* what;
    std::function<void(dem_rsa_def&)> mutate;
    dem_status expected;
  };
  const BadRsa bad_rsa[] = {
      {"r 0", [](dem_rsa_def& r) { r.r = 0; }, DEM_ERR_RANGE},
      {"r < 0", [](dem_rsa_def& r) { r.r = -1; }, DEM_ERR_RANGE},
      {"r NaN", [](dem_rsa_def& r) { r.r = kNaN; }, DEM_ERR_NOT_FINITE},
      {"m 0", [](dem_rsa_def& r) { r.m = 0; }, DEM_ERR_RANGE},
      {"m inf", [](dem_rsa_def& r) { r.m = kInf; }, DEM_ERR_NOT_FINITE},
      {"inertia < 0", [](dem_rsa_def& r) { r.inertia = -1; }, DEM_ERR_RANGE},
      {"max_failures 0", [](dem_rsa_def& r) { r.max_failures = 0; }, DEM_ERR_RANGE},
  };
  for (const BadRsa& b : bad_rsa) {
    dem_rsa_def r = dem_default_rsa_def();
    b.mutate(r);
    refused((std::string("fill_rsa ") + b.what).c_str(), b.expected, dem_fill_rsa(w, &r, nullptr));
  }
  refused("fill_rsa def null", DEM_ERR_NULL, dem_fill_rsa(w, nullptr, nullptr));

  // Protocol definitions.
  struct BadProtocol {
    const char* what;
    std::function<void(dem_protocol_def&)> mutate;
    std::set<dem_status> expected;
  };
  const BadProtocol bad_protocols[] = {
      {"target_width NaN", [](dem_protocol_def& q) { q.target_width = kNaN; }, {DEM_ERR_NOT_FINITE}},
      {"target_height inf", [](dem_protocol_def& q) { q.target_height = kInf; }, {DEM_ERR_NOT_FINITE}},
      {"compact_speed NaN", [](dem_protocol_def& q) { q.compact_speed = kNaN; }, {DEM_ERR_NOT_FINITE}},
      {"shear_speed inf", [](dem_protocol_def& q) { q.shear_speed = kInf; }, {DEM_ERR_NOT_FINITE}},
      {"target_width 0", [](dem_protocol_def& q) { q.target_width = 0; }, {DEM_ERR_RANGE}},
      {"target_height < 0", [](dem_protocol_def& q) { q.target_height = -14; }, {DEM_ERR_RANGE}},
      {"compact_speed < 0", [](dem_protocol_def& q) { q.compact_speed = -1; }, {DEM_ERR_RANGE}},
      {"compact_speed 0", [](dem_protocol_def& q) { q.compact_speed = 0; }, {DEM_ERR_RANGE}},
      {"rest_speed < 0", [](dem_protocol_def& q) { q.rest_speed = -1e-3; }, {DEM_ERR_RANGE}},
      {"rest_max_time < 0", [](dem_protocol_def& q) { q.rest_max_time = -1; }, {DEM_ERR_RANGE}},
  };
  for (const BadProtocol& b : bad_protocols) {
    dem_protocol_def q = dem_default_protocol_def();
    b.mutate(q);
    const dem_status s = dem_protocol_start(w, &q);
    ++calls;
    EXPECT_TRUE(b.expected.count(s)) << "protocol " << b.what << ": got " << dem_status_str(s);
    EXPECT_EQ(diff(before, take_snapshot(w)), "") << "protocol " << b.what;
  }
  refused("protocol_start def null", DEM_ERR_NULL, dem_protocol_start(w, nullptr));
  refused("world_get_params null world", DEM_ERR_NULL, dem_world_get_params(nullptr, nullptr));

  EXPECT_GT(calls, 60);
  // The world continues exactly like one that never saw the refused calls.
  EXPECT_EQ(diff(reference_end, continue_busy_world(tw)), "");
}

// A world at capacity: dem_add_disc and dem_fill_rsa refuse with DEM_ERR_CAPACITY and
// add nothing. Filling 1e5 discs one by one is fast (~1e5 checked appends).
TEST(Abi, CapacityOfDiscs) {
  TestWorld& tw = shared_world();
  // Tiny discs on a grid with a small skin: no near pairs, so the readers used by the
  // snapshots can list the (empty) contacts within DEM_MAX_PAIRS.
  dem_params p = dem_default_params();
  p.skin = 1e-3;
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_disc_def tiny = disc_def(0.5, 0.5, 0.01);
  const uint32_t side = 400;  // 400 x 400 grid points, spacing 0.0475 > 2 r + skin
  for (uint32_t i = 0; i + 5 < DEM_MAX_DISCS; ++i) {
    tiny.x = 0.5 + 0.0475 * (i % side);
    tiny.y = 0.5 + 0.0475 * (i / side);
    ASSERT_EQ(dem_add_disc(tw, &tiny, nullptr), DEM_OK) << i;
  }
  ASSERT_EQ(dem_disc_count(tw), uint32_t(DEM_MAX_DISCS - 5));
  // RSA would accept ~58 discs of radius 1: more than the 5 that fit. Refused, nothing added.
  dem_rsa_def r = dem_default_rsa_def();
  Snapshot before = take_snapshot(tw);
  EXPECT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_ERR_CAPACITY);
  EXPECT_EQ(diff(before, take_snapshot(tw)), "");
  // With max_discs = 5 they fit.
  r.max_discs = 5;
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &r, &added), DEM_OK);
  EXPECT_EQ(added, 5u);
  ASSERT_EQ(dem_disc_count(tw), uint32_t(DEM_MAX_DISCS));
  before = take_snapshot(tw);
  uint32_t id = 4242;
  EXPECT_EQ(dem_add_disc(tw, &tiny, &id), DEM_ERR_CAPACITY);
  EXPECT_EQ(id, 4242u);
  r.max_discs = 1;
  EXPECT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_ERR_CAPACITY);
  EXPECT_EQ(diff(before, take_snapshot(tw)), "");
}

// A state that becomes non-finite halts the world: DEM_ERR_UNSTABLE, then for every
// later dem_step, with nothing done. With cn = 1e300 two discs overlapping by 1 get
// a = 1e300: after the next step they are ~1e297 apart in overlap terms and cn h
// overflows to infinity (the run goes non-finite within a few steps).
TEST(Abi, NonFiniteRunHalts) {
  TestWorld& tw = shared_world();
  dem_params p = undamped_params();
  p.disc.cn = 1e300;
  ASSERT_EQ(tw.init(p), DEM_OK);
  add(tw, disc_def(10, 10));
  add(tw, disc_def(11, 10));
  uint32_t done = 99;
  dem_status s = dem_step(tw, 10, &done);
  EXPECT_EQ(s, DEM_ERR_UNSTABLE);
  EXPECT_LT(done, 10u);
  const Snapshot halted = take_snapshot(tw);
  // The failing step may or may not count as done; the step counter agrees with one.
  EXPECT_GE(halted.st.step, uint64_t(done));
  EXPECT_LE(halted.st.step, uint64_t(done) + 1);
  for (int k = 0; k < 3; ++k) {
    done = 99;
    EXPECT_EQ(dem_step(tw, 5, &done), DEM_ERR_UNSTABLE);
    EXPECT_EQ(done, 0u);
  }
  EXPECT_EQ(diff(halted, take_snapshot(tw)), "");
}

// A protocol drives the walls: the caller cannot set wall velocities (DEM_ERR_STATE),
// whatever the phase.
TEST(Abi, ProtocolOwnsTheWalls) {
  TestWorld& tw = shared_world();
  prepare_sheared(tw, dem_default_params(), fast_protocol(), 5);
  ASSERT_FALSE(HasFatalFailure());
  Snapshot before = take_snapshot(tw);
  for (int k = 0; k < DEM_WALL_COUNT; ++k)
    EXPECT_EQ(dem_set_wall_velocity(tw, dem_wall(k), 1.0, 0.0), DEM_ERR_STATE);
  EXPECT_EQ(diff(before, take_snapshot(tw)), "");
}

// A periodic box narrower than a disc cannot hold it (DEM_ERR_GEOMETRY): refused either
// when the world is made or when the disc arrives.
TEST(Abi, PeriodicBoxTooNarrow) {
  TestWorld& tw = shared_world();
  dem_params p = dem_default_params();
  p.periodic_x = 1;
  p.box_right = 1.5;
  const dem_status s = tw.init(p);
  if (s == DEM_OK) {
    Snapshot before = take_snapshot(tw);
    dem_disc_def d = disc_def(0.7, 10.0);
    EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_ERR_GEOMETRY);
    dem_rsa_def r = dem_default_rsa_def();
    // RSA cannot place a disc either (it would overlap its own image): refused, or
    // nothing added.
    const dem_status f = dem_fill_rsa(tw, &r, nullptr);
    EXPECT_TRUE(f == DEM_OK || f == DEM_ERR_GEOMETRY) << dem_status_str(f);
    EXPECT_EQ(diff(before, take_snapshot(tw)), "");
  } else {
    EXPECT_EQ(s, DEM_ERR_GEOMETRY);
  }
}

// Compaction moves the walls toward the box centre until the target box: a target
// larger than the current box cannot be reached that way and must be refused.
TEST(Abi, ProtocolTargetLargerThanTheBoxIsRefused) {
  TestWorld& tw = shared_world();
  const double targets[][2] = {{30.0, 14.0}, {14.0, 25.0}};
  for (const auto& t : targets) {
    ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
    dem_rsa_def r = dem_default_rsa_def();
    r.max_discs = 10;
    ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
    const Snapshot before = take_snapshot(tw);
    dem_protocol_def q = dem_default_protocol_def();
    q.target_width = t[0];
    q.target_height = t[1];
    const dem_status s = dem_protocol_start(tw, &q);
    EXPECT_TRUE(s == DEM_ERR_RANGE || s == DEM_ERR_GEOMETRY)
        << "target " << q.target_width << " x " << q.target_height << " in a 20 x 20 box: got "
        << dem_status_str(s);
    EXPECT_EQ(diff(before, take_snapshot(tw)), "");
  }
}

// Periodic: the target width must equal the period.
TEST(Abi, PeriodicProtocolTargetWidthMustBeThePeriod) {
  TestWorld& tw = shared_world();
  ASSERT_EQ(tw.init(periodic_params()), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  r.max_discs = 10;
  ASSERT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_OK);
  const Snapshot before = take_snapshot(tw);
  dem_protocol_def q = dem_default_protocol_def();
  q.target_width = 12.0;
  const dem_status s = dem_protocol_start(tw, &q);
  EXPECT_TRUE(s == DEM_ERR_RANGE || s == DEM_ERR_GEOMETRY) << dem_status_str(s);
  EXPECT_EQ(diff(before, take_snapshot(tw)), "");
  q.target_width = 14.0;
  EXPECT_EQ(dem_protocol_start(tw, &q), DEM_OK);
}

// dem_move_disc moves one disc and keeps everything else (velocities, accelerations,
// contact histories); a move by (0, 0) is no change at all; a move and the opposite
// move of a dyadic amount restore the state exactly (the hash too, but the ledger,
// which restarts).
TEST(Abi, MoveDiscKeepsTheDynamicStateAndZeroIsNoChange) {
  TestWorld& tw = shared_world();
  build_busy_world(tw);
  ASSERT_FALSE(HasFatalFailure());
  const Snapshot before = take_snapshot(tw);
  uint64_t h0 = 0, h1 = 0;
  ASSERT_EQ(dem_state_hash(tw, &h0), DEM_OK);
  ASSERT_EQ(dem_move_disc(tw, 2, 0.0, 0.0), DEM_OK);
  ASSERT_EQ(dem_state_hash(tw, &h1), DEM_OK);
  EXPECT_EQ(h0, h1);
  EXPECT_EQ(diff(before, take_snapshot(tw)), "");
  const dem_disc_state a = disc(tw, 2);
  ASSERT_EQ(dem_move_disc(tw, 2, 0.0078125, -0.015625), DEM_OK);  // 2^-7, -2^-6
  const dem_disc_state b = disc(tw, 2);
  EXPECT_EQ(b.x, a.x + 0.0078125);
  EXPECT_EQ(b.y, a.y - 0.015625);
  EXPECT_EQ(b.vx, a.vx);
  EXPECT_EQ(b.vy, a.vy);
  EXPECT_EQ(b.omega, a.omega);
  EXPECT_EQ(b.ax, a.ax);  // kept (dem_set_disc would zero them)
  EXPECT_EQ(b.ay, a.ay);
  EXPECT_EQ(b.alpha, a.alpha);
  uint64_t h2 = 0;
  ASSERT_EQ(dem_state_hash(tw, &h2), DEM_OK);
  EXPECT_NE(h2, h0);
  // Back: the discs, walls and contacts as before (only the ledger restarted).
  ASSERT_EQ(dem_move_disc(tw, 2, -0.0078125, 0.015625), DEM_OK);
  const dem_disc_state c = disc(tw, 2);
  EXPECT_EQ(c.x, a.x);
  EXPECT_EQ(c.y, a.y);
  for (uint32_t i = 0; i < dem_disc_count(tw); ++i) EXPECT_EQ(disc(tw, i).ax, before.discs[i].ax);
}

// ---- Refusals name their field -----------------------------------------------------------------

// Every row of the parameter table: a value outside its range is refused by
// dem_params_check with that very field named (and dem_world_init refuses it the same way).
TEST(Abi, ParamsCheckNamesEveryRefusedField) {
  const dem_params p0 = dem_default_params();
  ASSERT_EQ(dem_params_check(&p0, nullptr), DEM_OK);
  uint32_t tried = 0;
  for (uint32_t k = 0; k < dem_param_count(); ++k) {
    const dem_param_info& f = *dem_param_get(k);
    if (f.group != 0) continue;
    dem_params p = p0;
    p.wall_follows_disc = 0;  // so that the wall rows are checked too
    p.wall = p.disc;
    unsigned char* at = reinterpret_cast<unsigned char*>(&p) + f.offset;
    if (f.type == DEM_PARAM_REAL) {
      if (!(f.min > -1e300)) continue;  // box positions: any value
      const double bad = f.min_open ? f.min : std::nextafter(f.min, -kInf);
      std::memcpy(at, &bad, sizeof bad);
    } else if (f.type == DEM_PARAM_ENUM || f.type == DEM_PARAM_INT) {
      const int bad = static_cast<int>(f.max) + 1;
      std::memcpy(at, &bad, sizeof bad);
    } else {
      continue;  // seed: any value
    }
    dem_refusal why{"", ""};
    EXPECT_EQ(dem_params_check(&p, &why), DEM_ERR_RANGE) << f.field;
    EXPECT_STREQ(why.field, f.field);
    EXPECT_GT(std::strlen(why.rule), 5u) << f.field;
    TestWorld& tw = shared_world(0);
    EXPECT_EQ(tw.init(p), DEM_ERR_RANGE) << f.field;
    ++tried;
  }
  EXPECT_GE(tried, 20u);
  // NaN: not finite, named; the first refused field wins.
  dem_params p = p0;
  p.cv = kNaN;
  p.disc.ck = -1.0;
  dem_refusal why{"", ""};
  EXPECT_EQ(dem_params_check(&p, &why), DEM_ERR_NOT_FINITE);
  EXPECT_STREQ(why.field, "cv");
  // A cross-field rule.
  p = p0;
  p.disc.friction_law = DEM_FRICTION_STATIC_KINETIC;
  p.disc.ck_kinetic = 0.6;
  EXPECT_EQ(dem_params_check(&p, &why), DEM_ERR_RANGE);
  EXPECT_STREQ(why.field, "disc.ck_kinetic");
}

TEST(Abi, RefusedWorldCallsNameTheirField) {
  TestWorld& tw = shared_world(0);
  ASSERT_EQ(tw.init(dem_default_params()), DEM_OK);
  dem_refusal why;
  ASSERT_EQ(dem_last_refusal(tw, &why), DEM_OK);
  EXPECT_STREQ(why.field, "");
  dem_disc_def d = dem_default_disc_def();
  d.x = d.y = 5.0;
  d.r = -1.0;
  EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_ERR_RANGE);
  ASSERT_EQ(dem_last_refusal(tw, &why), DEM_OK);
  EXPECT_STREQ(why.field, "dem_disc_def.r");
  d.r = 1.0;
  d.y = 50.0;
  EXPECT_EQ(dem_add_disc(tw, &d, nullptr), DEM_ERR_GEOMETRY);
  ASSERT_EQ(dem_last_refusal(tw, &why), DEM_OK);
  EXPECT_STREQ(why.field, "dem_disc_def.y");
  dem_rsa_def r = dem_default_rsa_def();
  r.density = -2.0;
  EXPECT_EQ(dem_fill_rsa(tw, &r, nullptr), DEM_ERR_RANGE);
  ASSERT_EQ(dem_last_refusal(tw, &why), DEM_OK);
  EXPECT_STREQ(why.field, "dem_rsa_def.density");
  dem_protocol_def q = dem_default_protocol_def();
  q.compact_speed = 0.0;
  EXPECT_EQ(dem_protocol_start(tw, &q), DEM_ERR_RANGE);
  ASSERT_EQ(dem_last_refusal(tw, &why), DEM_OK);
  EXPECT_STREQ(why.field, "compact_speed");
  EXPECT_EQ(dem_protocol_check(&q, &why), DEM_ERR_RANGE);
  EXPECT_STREQ(why.field, "compact_speed");
  EXPECT_EQ(dem_disc_count(tw), 0u);  // nothing was added by the refused calls
}
