// test_vector_paths.cpp - the vector levels of the disc-disc pass (dem_params.simd:
// scalar, two pairs per SSE2 vector, four per AVX2 vector, eight per AVX-512 vector)
// give the same bits on every path the kernel has: the paper's case, periodic x, Hertz
// contacts, the contact lever, polydisperse discs, the literal Euler scheme, every
// friction law, walls of their own material, a list long enough for AVX-512's three
// blocks at a time. Each case runs on every level this processor has and the state hashes are
// compared block by block with the scalar run's, and so are the contacts' measurements
// (each pair's plastic work, which the state hash leaves out: dem_contact.dissipation).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "dem.h"
#include "test_world.h"

namespace {

using demtest::shared_world;

struct Case {
  const char* name;
  dem_params params;
  dem_rsa_def rsa;
  dem_protocol_def proto;
  uint32_t blocks = 40, steps_per_block = 250;
  uint32_t min_pairs = 0;  // the near pairs the run must reach (a path taken only for long lists)
};

// The levels this processor offers a world of that number type (scalar first: the
// reference). A fixed-point world has scalar and AVX-512 (kernel/fixed_lanes.h).
std::vector<dem_simd> levels(dem_number number = DEM_NUMBER_DOUBLE) {
  std::vector<dem_simd> out;
  for (dem_simd s : {DEM_SIMD_SCALAR, DEM_SIMD_SSE2, DEM_SIMD_AVX2, DEM_SIMD_AVX512}) {
    dem_params p = dem_default_params();
    p.number = number;
    p.simd = s;
    if (dem_params_check(&p, nullptr) == DEM_OK) out.push_back(s);
  }
  return out;
}

const char* level_name(dem_simd s) {
  return s == DEM_SIMD_SCALAR ? "scalar" : s == DEM_SIMD_SSE2 ? "sse2" : s == DEM_SIMD_AVX2 ? "avx2" : "avx512";
}

// FNV-1a of every contact's (kind, i, j, sliding, dissipation, fs) in dem_contact_next's
// order: the measurements the state hash leaves out, bit for bit.
uint64_t contacts_digest(const dem_world* w) {
  uint64_t h = 1469598103934665603ull;
  auto add = [&h](const void* p, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  dem_contact_cursor cur{};
  dem_contact c;
  dem_status st;
  while ((st = dem_contact_next(w, &cur, &c)) == DEM_OK) {
    const int kind = static_cast<int>(c.kind);
    add(&kind, sizeof kind);
    add(&c.i, sizeof c.i);
    add(&c.j, sizeof c.j);
    add(&c.sliding, sizeof c.sliding);
    add(&c.dissipation, sizeof c.dissipation);
    add(&c.fs, sizeof c.fs);
  }
  EXPECT_EQ(st, DEM_END);
  return h;
}

// After every block of the case on level s: the state hash and the contacts' digest
// (two entries per block); the contacts seen, summed.
std::vector<uint64_t> run(const Case& c, dem_simd s, uint64_t* contacts, uint64_t* sliding) {
  std::vector<uint64_t> out;
  dem_params p = c.params;
  p.simd = s;
  EXPECT_EQ(shared_world(0).init(p), DEM_OK) << c.name;
  dem_world* w = shared_world(0).get();
  if (!w) return out;
  uint32_t added = 0;
  EXPECT_EQ(dem_fill_rsa(w, &c.rsa, &added), DEM_OK) << c.name;
  EXPECT_GT(added, 10u) << c.name;
  EXPECT_EQ(dem_protocol_start(w, &c.proto), DEM_OK) << c.name;
  *contacts = *sliding = 0;
  for (uint32_t b = 0; b < c.blocks; ++b) {
    uint32_t done = 0;
    const dem_status st = dem_step(w, c.steps_per_block, &done);
    EXPECT_EQ(st, DEM_OK) << c.name << " on " << level_name(s) << ", block " << b;
    if (st != DEM_OK) break;
    uint64_t h = 0;
    EXPECT_EQ(dem_state_hash(w, &h), DEM_OK);
    out.push_back(h);
    out.push_back(contacts_digest(w));
    *contacts += demtest::stats(w).n_contacts;
    *sliding += demtest::stats(w).n_sliding;
  }
  EXPECT_EQ(dem_world_phase(w), DEM_PHASE_SHEAR) << c.name << ": the run should reach the shear";
  EXPECT_GE(demtest::stats(w).n_pairs, c.min_pairs) << c.name << ": the list is too short for the path";
  return out;
}

void expect_same_on_every_level(const Case& c) {
  const std::vector<dem_simd> ls = levels(c.params.number);
  ASSERT_FALSE(ls.empty());
  uint64_t contacts = 0, sliding = 0;
  const std::vector<uint64_t> ref = run(c, ls[0], &contacts, &sliding);
  ASSERT_EQ(ref.size(), 2 * c.blocks) << c.name;
  // The comparison means something only if the pairs touched and slid.
  EXPECT_GT(contacts, c.blocks * 10ull) << c.name;
  EXPECT_GT(sliding, 0ull) << c.name;
  if (ls.size() == 1) GTEST_SKIP() << "this processor has the scalar level only";
  for (size_t k = 1; k < ls.size(); ++k) {
    uint64_t c2 = 0, s2 = 0;
    const std::vector<uint64_t> got = run(c, ls[k], &c2, &s2);
    ASSERT_EQ(got.size(), ref.size()) << c.name << " on " << level_name(ls[k]);
    for (size_t b = 0; b < ref.size(); ++b) {
      ASSERT_EQ(got[b], ref[b]) << c.name << ": " << level_name(ls[k]) << " and scalar differ in "
                                << (b % 2 ? "the contacts' measurements" : "the state hash") << " after "
                                << (b / 2 + 1) * c.steps_per_block << " steps";
    }
  }
}

Case paper_case(const char* name) {
  Case c{name, dem_default_params(), dem_default_rsa_def(), dem_default_protocol_def()};
  c.proto.compact_speed = 5.0;  // reach the shear within the test's steps
  c.proto.rest_max_time = 1.0;
  return c;
}

// The first "flags" line of /proc/cpuinfo with a space at each end ("" off Linux x86).
std::string cpuinfo_flags() {
  std::FILE* f = std::fopen("/proc/cpuinfo", "r");
  if (!f) return "";
  char line[8192];
  std::string out;
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, "flags", 5) == 0) {
      const char* c = std::strchr(line, ':');
      if (c) out = std::string(" ") + (c + 1);
      break;
    }
  }
  std::fclose(f);
  for (char& ch : out) if (ch == '\n' || ch == '\t') ch = ' ';
  if (!out.empty()) out += " ";
  return out;
}

TEST(VectorLevels, LevelsThisProcessorHas) {
  const std::vector<dem_simd> ls = levels();
  ASSERT_FALSE(ls.empty());
  EXPECT_EQ(ls[0], DEM_SIMD_SCALAR);  // every target has it
  // The kernel's own CPUID test against Linux's reading of it: a level the processor has
  // is offered (else its tests here would skip it without a word).
  const std::string flags = cpuinfo_flags();
  auto has = [&](const char* f) { return flags.find(std::string(" ") + f + " ") != std::string::npos; };
  auto offered = [&](dem_simd s) {
    for (dem_simd x : ls) if (x == s) return true;
    return false;
  };
  if (!flags.empty()) {
    EXPECT_EQ(offered(DEM_SIMD_AVX2), has("avx2"));
    EXPECT_EQ(offered(DEM_SIMD_AVX512), has("avx512f") && has("avx512dq") && has("avx512bw") && has("avx512vl"));
  }
  // Fixed point has scalar and, where the processor has it, AVX-512; asking for SSE2 or
  // AVX2 names the field.
  const std::vector<dem_simd> fl = levels(DEM_NUMBER_FIXED);
  ASSERT_FALSE(fl.empty());
  EXPECT_EQ(fl[0], DEM_SIMD_SCALAR);
  EXPECT_EQ(fl.size(), offered(DEM_SIMD_AVX512) ? 2u : 1u);
  if (fl.size() == 2) {
    EXPECT_EQ(fl[1], DEM_SIMD_AVX512);
  }
  dem_params p = dem_default_params();
  p.number = DEM_NUMBER_FIXED;
  p.simd = DEM_SIMD_SSE2;
  dem_refusal why;
  EXPECT_EQ(dem_params_check(&p, &why), DEM_ERR_RANGE);
  EXPECT_STREQ(why.field, "simd");
  p.simd = DEM_SIMD_AVX2;
  EXPECT_EQ(dem_params_check(&p, &why), DEM_ERR_RANGE);
  EXPECT_STREQ(why.field, "simd");
  p.simd = DEM_SIMD_AUTO;
  EXPECT_EQ(dem_params_check(&p, &why), DEM_OK);
  EXPECT_STREQ(why.field, "");
}

TEST(VectorLevels, PaperCase) { expect_same_on_every_level(paper_case("paper")); }

// Periodic x (the seam's minimum image in the lanes), Hertz contacts, the contact lever
// and a table of radii: every branch of the geometry in the lanes.
Case periodic_hertz_lever_poly(const char* name) {
  Case c = paper_case(name);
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
  return c;
}
TEST(VectorLevels, PeriodicHertzContactLeverPolydisperse) {
  expect_same_on_every_level(periodic_hertz_lever_poly("periodic-hertz-lever-poly"));
}

// A list of more than 1024 pairs, which AVX-512 takes three blocks of eight at a time
// (pair_pass.h, kLongList), polydisperse in periodic x.
TEST(VectorLevels, LongListPeriodicPolydisperse) {
  Case c = paper_case("long list");
  c.params.periodic_x = 1;
  c.params.box_right = 90.0;
  static const double radii[] = {0.7, 0.85, 1.0, 1.15};
  c.rsa.radii = radii;
  c.rsa.n_radii = 4;
  c.params.box_top = c.params.box_bottom + 40.0;
  c.proto.target_width = 90.0;
  c.proto.target_height = 27.0;
  c.blocks = 20;
  c.min_pairs = 1200;
  expect_same_on_every_level(c);
}

Case euler(const char* name) {
  Case c = paper_case(name);
  c.params.integrator = DEM_INTEGRATOR_EULER;
  c.params.cv = c.params.cv_rot = 30.0;  // the literal scheme gains energy: damp it harder
  c.blocks = 20;
  return c;
}
TEST(VectorLevels, EulerScheme) { expect_same_on_every_level(euler("euler")); }

// The friction laws on disc-disc contacts (their lanes), walls of their own material with
// another law (the wall pass), in four walls and periodic x.
Case rate_capped_discs_static_kinetic_walls(const char* name) {
  Case c = paper_case(name);
  c.params.disc.friction_law = DEM_FRICTION_RATE_CAPPED;
  c.params.disc.v0 = 0.5;
  c.params.wall_follows_disc = 0;
  c.params.wall = c.params.disc;
  c.params.wall.friction_law = DEM_FRICTION_STATIC_KINETIC;
  c.params.wall.ck = 0.8;
  c.params.wall.ck_kinetic = 0.4;
  c.params.wall.cn = 2e4;
  c.proto.shear_speed = 0.5;
  return c;
}
TEST(VectorLevels, RateCappedDiscsStaticKineticWalls) {
  expect_same_on_every_level(rate_capped_discs_static_kinetic_walls("rate_capped/static_kinetic walls"));
}

Case static_kinetic_periodic_hertz(const char* name) {
  Case c = paper_case(name);
  c.params.disc.friction_law = DEM_FRICTION_STATIC_KINETIC;
  c.params.periodic_x = 1;
  c.params.normal_law = DEM_NORMAL_HERTZ;
  c.params.box_right = 30.0;
  c.proto.target_width = 30.0;
  c.proto.target_height = 10.0;  // 88 unit discs: area fraction 0.92
  c.proto.shear_speed = 0.5;
  return c;
}
TEST(VectorLevels, StaticKineticPeriodicHertz) {
  expect_same_on_every_level(static_kinetic_periodic_hertz("static_kinetic periodic hertz"));
}

Case rate_law(const char* name) {
  Case c = paper_case(name);
  c.params.disc.friction_law = DEM_FRICTION_RATE;
  c.params.dt = 1e-4;  // stable for overlaps up to 0.67 (DEM_ERR_TIMESTEP beyond)
  c.params.lever = DEM_LEVER_CONTACT;
  c.proto.compact_speed = 10.0;
  c.proto.rest_max_time = 0.2;
  c.proto.shear_speed = 0.5;
  c.blocks = 30;
  c.steps_per_block = 1000;
  return c;
}
TEST(VectorLevels, RateLawAtAStableStep) { expect_same_on_every_level(rate_law("rate")); }

// The same cases in fixed point: its AVX-512 lanes (kernel/fixed_lanes.h) against its
// scalar code.
Case fixed_point(Case c) {
  c.params.number = DEM_NUMBER_FIXED;
  return c;
}

TEST(VectorLevels, FixedPaperCase) { expect_same_on_every_level(fixed_point(paper_case("fixed paper"))); }

// Shorter runs than double's: fixed point steps about six times slower.
Case fewer_blocks(Case c, uint32_t blocks) {
  c.blocks = blocks;
  return c;
}

TEST(VectorLevels, FixedPeriodicHertzContactLeverPolydisperse) {
  expect_same_on_every_level(fixed_point(fewer_blocks(periodic_hertz_lever_poly("fixed periodic-hertz-lever-poly"), 20)));
}

TEST(VectorLevels, FixedRateCappedDiscsStaticKineticWalls) {
  expect_same_on_every_level(
      fixed_point(fewer_blocks(rate_capped_discs_static_kinetic_walls("fixed rate_capped/static_kinetic walls"), 20)));
}

TEST(VectorLevels, FixedStaticKineticPeriodicHertz) {
  expect_same_on_every_level(fixed_point(fewer_blocks(static_kinetic_periodic_hertz("fixed static_kinetic periodic hertz"), 20)));
}

TEST(VectorLevels, FixedEulerScheme) { expect_same_on_every_level(fixed_point(euler("fixed euler"))); }

TEST(VectorLevels, FixedRateLawAtAStableStep) {
  expect_same_on_every_level(fixed_point(fewer_blocks(rate_law("fixed rate"), 15)));
}

}  // namespace
