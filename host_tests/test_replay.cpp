// test_replay.cpp - bit-exact replay (README "Determinism"):
//   Golden.*    the state-hash sequences of the paper's three cases (U = 5, 0.5, 0.05)
//               against the committed files host_tests/golden/paper_u*.txt;
//   Snapshot.*  continuing from a snapshot gives exactly the hashes of the uninterrupted
//               run, at many split points; refused snapshots leave the target untouched;
//   Hash.*      what the state hash covers (any state variable) and what it does not
//               (cell size, skin, dissipation counters, reading calls);
//   FpEnv.*     flush-to-zero and denormals-are-zero are reported at init.
//
// Environment (tools/determinism.sh uses these, the defaults are make test's):
//   DEM_GOLDEN_DIR        directory of the golden files (default host_tests/golden,
//                         relative to the working directory: run from the repo root)
//   DEM_GOLDEN_CELL_SIZE  cell_size of the Golden runs (default 0 = automatic)
//   DEM_GOLDEN_SKIN       skin of the Golden runs (default 0.2, dem_default_params')
//   DEM_GOLDEN_WRITE=1    Golden.PaperU* write their files instead of comparing:
//     make build/host_tests && DEM_GOLDEN_WRITE=1 ./build/host_tests --gtest_filter='Golden.Paper*'
//   DEM_GOLDEN_SNAPSHOT_OUT=FILE  Golden.SnapshotContinuesTheGoldenRun also writes its
//                         snapshot (U = 0.5, step 7000) to FILE;
//   DEM_GOLDEN_SNAPSHOT_IN=FILE   ... continues from FILE instead (a snapshot written by
//                         another build: snapshots do not depend on the build).
#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <utility>

#if defined(__x86_64__) || defined(__SSE2__)
#include <xmmintrin.h>
#define DEM_TEST_HAS_MXCSR 1
#endif

#include "test_world.h"

using namespace demtest;

namespace {

// ---- The paper's cases ------------------------------------------------------------------
constexpr uint32_t kGoldenSteps = 20000;
constexpr uint32_t kGoldenEvery = 1000;

struct PaperCase {
  const char* file;   // in the golden directory
  const char* label;  // as printed in the file's header
  double shear_speed;
  dem_number number = DEM_NUMBER_DOUBLE;
  dem_friction_law law = DEM_FRICTION_COULOMB;
};
const PaperCase kU5 = {"paper_u5.txt", "5", 5.0};
const PaperCase kU05 = {"paper_u05.txt", "0.5", 0.5};
const PaperCase kU005 = {"paper_u005.txt", "0.05", 0.05};
// The same cases computed in fixed point (Q32.32; another RSA packing from the same seed).
const PaperCase kFixedU5 = {"paper_fixed_u5.txt", "5", 5.0, DEM_NUMBER_FIXED};
const PaperCase kFixedU05 = {"paper_fixed_u05.txt", "0.5", 0.5, DEM_NUMBER_FIXED};
const PaperCase kFixedU005 = {"paper_fixed_u005.txt", "0.05", 0.05, DEM_NUMBER_FIXED};
// The paper's experiments as the regime map reads eq (9) (exp=paper-u*): rate_capped.
const PaperCase kRcU5 = {"paper_rate_capped_u5.txt", "5", 5.0, DEM_NUMBER_DOUBLE, DEM_FRICTION_RATE_CAPPED};
const PaperCase kRcU05 = {"paper_rate_capped_u05.txt", "0.5", 0.5, DEM_NUMBER_DOUBLE, DEM_FRICTION_RATE_CAPPED};
const PaperCase kRcU005 = {"paper_rate_capped_u005.txt", "0.05", 0.05, DEM_NUMBER_DOUBLE, DEM_FRICTION_RATE_CAPPED};
const PaperCase kFixedRcU005 = {"paper_fixed_rate_capped_u005.txt", "0.05", 0.05, DEM_NUMBER_FIXED,
                                DEM_FRICTION_RATE_CAPPED};

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : std::string(fallback);
}

// A double from the environment, or fallback; a malformed value fails the test.
double env_double(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v, &end);
  if (errno != 0 || end == v || *end != '\0' || !std::isfinite(x)) {
    ADD_FAILURE() << name << "=" << v << " is not a number";
    return fallback;
  }
  return x;
}

std::string golden_path(const PaperCase& c) { return env_or("DEM_GOLDEN_DIR", "host_tests/golden") + "/" + c.file; }

std::string hex16(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

// dem_default_params (seed 1) with the given cell size and skin, RSA with the defaults,
// dem_default_protocol_def with shear_speed U, protocol started: step 0 of the case.
void start_paper(TestWorld& tw, double shear_speed, double cell_size = 0.0, double skin = -1.0,
                 dem_number number = DEM_NUMBER_DOUBLE, dem_friction_law law = DEM_FRICTION_COULOMB) {
  dem_params p = dem_default_params();
  p.number = number;
  p.disc.friction_law = law;
  p.cell_size = cell_size;
  if (skin >= 0.0) p.skin = skin;
  ASSERT_EQ(tw.init(p), DEM_OK);
  dem_rsa_def r = dem_default_rsa_def();
  uint32_t added = 0;
  ASSERT_EQ(dem_fill_rsa(tw, &r, &added), DEM_OK);
  ASSERT_GT(added, 40u);
  dem_protocol_def q = dem_default_protocol_def();
  q.shear_speed = shear_speed;
  ASSERT_EQ(dem_protocol_start(tw, &q), DEM_OK);
}

using HashSeq = std::vector<std::pair<uint64_t, uint64_t>>;  // (step, hash)

struct GoldenRun {
  HashSeq seq;
  uint32_t n_discs = 0;
  uint64_t rest_from = 0, shear_from = 0;  // first step in each phase (0: not reached)
};

// The case run from step 0 to kGoldenSteps, hashed every kGoldenEvery steps.
GoldenRun run_golden(TestWorld& tw, double shear_speed, double cell_size, double skin,
                     dem_number number = DEM_NUMBER_DOUBLE, dem_friction_law law = DEM_FRICTION_COULOMB) {
  GoldenRun g;
  start_paper(tw, shear_speed, cell_size, skin, number, law);
  if (::testing::Test::HasFatalFailure()) return g;
  g.n_discs = dem_disc_count(tw);
  for (uint32_t s = 0;; ++s) {
    const dem_phase ph = dem_world_phase(tw);
    if (ph == DEM_PHASE_REST && !g.rest_from) g.rest_from = s;
    if (ph == DEM_PHASE_SHEAR && !g.shear_from) g.shear_from = s;
    if (s % kGoldenEvery == 0) g.seq.emplace_back(s, hash_of(tw));
    if (s == kGoldenSteps) break;
    uint32_t done = 0;
    const dem_status st = dem_step(tw, 1, &done);
    if (st != DEM_OK || done != 1) {
      ADD_FAILURE() << "dem_step at step " << s << ": " << dem_status_str(st);
      return g;
    }
  }
  return g;
}

// A golden file: '#' comment lines, then "step hash" lines (decimal, 16 hex digits).
bool read_golden(const std::string& path, HashSeq* out, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    *why = "cannot open " + path + " (run from the repository root, or set DEM_GOLDEN_DIR)";
    return false;
  }
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    unsigned long long step = 0, h = 0;
    char hex[32] = {0}, extra[2] = {0};
    if (std::sscanf(line.c_str(), "%llu %31s %1s", &step, hex, extra) != 2 || std::strlen(hex) != 16 ||
        std::strspn(hex, "0123456789abcdef") != 16 || std::sscanf(hex, "%llx", &h) != 1) {
      *why = path + ":" + std::to_string(lineno) + ": not \"step hash\" (16 lower-case hex digits): " + line;
      return false;
    }
    out->emplace_back(step, h);
  }
  if (out->empty()) {
    *why = path + ": no \"step hash\" lines";
    return false;
  }
  return true;
}

bool write_golden(const std::string& path, const PaperCase& c, const GoldenRun& g) {
  std::ofstream out(path);
  if (!out) return false;
  const bool fixed = c.number == DEM_NUMBER_FIXED;
  const bool rc = c.law == DEM_FRICTION_RATE_CAPPED;
  out << "# Golden state hashes: the paper's case with U = " << c.label
      << (fixed ? ", in fixed point (number = DEM_NUMBER_FIXED)" : "")
      << (rc ? ", friction_law rate_capped (exp=paper-u*)" : "") << ".\n"
      << "# Made by host_tests/test_replay.cpp (Golden.Paper*): dem_default_params() (seed 1"
      << (fixed ? ", number fixed" : "") << (rc ? ", disc.friction_law DEM_FRICTION_RATE_CAPPED" : "") << "),\n"
      << "# dem_fill_rsa(dem_default_rsa_def()), dem_default_protocol_def() with shear_speed = "
      << c.label << ",\n"
      << "# dem_protocol_start, then dem_step to step " << kGoldenSteps << " (compaction, rest and shear);\n"
      << "# dem_state_hash (hex) at step 0 and every " << kGoldenEvery << " steps.\n"
      << "# Run: " << g.n_discs << " discs; rest from step " << g.rest_from << ", shear from step " << g.shear_from
      << ".\n"
      << "# Regenerate: make build/host_tests && DEM_GOLDEN_WRITE=1 ./build/host_tests --gtest_filter='Golden.Paper*'\n"
      << "# A changed hash means the physics (or the state's definition) changed: the commit\n"
      << "# that changes this file must say why. The verified compilers and optimisation\n"
      << "# levels never change it (README, \"Determinism\").\n"
      << "# step hash\n";
  for (const auto& e : g.seq) out << e.first << " " << hex16(e.second) << "\n";
  return bool(out);
}

// Empty when equal; else where they first differ, with both values (as Box2D does).
std::string compare_seq(const HashSeq& want, const HashSeq& got, const std::string& what) {
  std::ostringstream os;
  const size_t n = std::min(want.size(), got.size());
  for (size_t k = 0; k < n; ++k) {
    if (want[k].first != got[k].first) {
      os << what << ": entry " << k << " is step " << got[k].first << ", the golden file has step " << want[k].first;
      return os.str();
    }
    if (want[k].second != got[k].second) {
      os << what << ": the state hash differs first at step " << got[k].first << ": expected "
         << hex16(want[k].second) << ", actual " << hex16(got[k].second);
      if (k > 0) os << " (equal up to step " << got[k - 1].first << ")";
      os << ".\nActual sequence:\n";
      for (const auto& e : got) os << "  " << e.first << " " << hex16(e.second) << "\n";
      return os.str();
    }
  }
  if (want.size() != got.size())
    os << what << ": " << got.size() << " hashes, the golden file has " << want.size();
  return os.str();
}

void check_golden(const PaperCase& c) {
  const double cell = env_double("DEM_GOLDEN_CELL_SIZE", 0.0);
  const double skin = env_double("DEM_GOLDEN_SKIN", dem_default_params().skin);
  const bool writing = env_or("DEM_GOLDEN_WRITE", "0") == "1";
  if (!dem_fp_env_ok())
    ADD_FAILURE() << "the floating-point unit flushes subnormals (FTZ/DAZ): the golden hashes cannot match";
  GoldenRun g = run_golden(shared_world(), c.shear_speed, cell, skin, c.number, c.law);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  ASSERT_EQ(g.seq.size(), size_t(kGoldenSteps / kGoldenEvery + 1));
  EXPECT_GT(g.rest_from, 0u);
  EXPECT_GT(g.shear_from, g.rest_from) << "the three phases all lie in the golden range";
  EXPECT_LT(g.shear_from, uint64_t(kGoldenSteps));
  const std::string path = golden_path(c);
  if (writing) {
    ASSERT_TRUE(cell == 0.0 && skin == dem_default_params().skin)
        << "write the golden files with the default cell size and skin";
    ASSERT_TRUE(write_golden(path, c, g)) << "cannot write " << path;
    std::printf("wrote %s\n", path.c_str());
    return;
  }
  HashSeq want;
  std::string why;
  ASSERT_TRUE(read_golden(path, &want, &why)) << why;
  std::ostringstream what;
  what << path << " (cell_size " << cell << ", skin " << skin << ")";
  const std::string d = compare_seq(want, g.seq, what.str());
  if (!d.empty())
    ADD_FAILURE() << d << "\nEither the physics changed (then regenerate: DEM_GOLDEN_WRITE=1 ./build/host_tests "
         "--gtest_filter='Golden.Paper*', and say why in the commit) or this build is not deterministic "
         "(README, \"Determinism\": what breaks it).";
}

}  // namespace

TEST(Golden, PaperU5) { check_golden(kU5); }
TEST(Golden, PaperU05) { check_golden(kU05); }
TEST(Golden, PaperU005) { check_golden(kU005); }
TEST(Golden, PaperFixedU5) { check_golden(kFixedU5); }
TEST(Golden, PaperFixedU05) { check_golden(kFixedU05); }
TEST(Golden, PaperFixedU005) { check_golden(kFixedU005); }
TEST(Golden, PaperRateCappedU5) { check_golden(kRcU5); }
TEST(Golden, PaperRateCappedU05) { check_golden(kRcU05); }
TEST(Golden, PaperRateCappedU005) { check_golden(kRcU005); }
TEST(Golden, PaperFixedRateCappedU005) { check_golden(kFixedRcU005); }

// A snapshot in the middle of the U = 0.5 case continues with the golden hashes, in
// another buffer; or, with DEM_GOLDEN_SNAPSHOT_IN, from a file another build wrote.
TEST(Golden, SnapshotContinuesTheGoldenRun) {
  constexpr uint32_t kSplit = 7000;  // in the shear phase
  HashSeq want;
  std::string why;
  ASSERT_TRUE(read_golden(golden_path(kU05), &want, &why)) << why;
  std::vector<unsigned char> snap;
  const std::string in_file = env_or("DEM_GOLDEN_SNAPSHOT_IN", "");
  if (!in_file.empty()) {
    std::ifstream in(in_file, std::ios::binary);
    ASSERT_TRUE(bool(in)) << "cannot open " << in_file;
    snap.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } else {
    TestWorld& a = shared_world(0);
    start_paper(a, kU05.shear_speed, env_double("DEM_GOLDEN_CELL_SIZE", 0.0),
                env_double("DEM_GOLDEN_SKIN", dem_default_params().skin));
    ASSERT_FALSE(HasFatalFailure());
    step(a, kSplit);
    size_t n = 0;
    ASSERT_EQ(dem_snapshot_size(a, &n), DEM_OK);
    snap.resize(n);
    ASSERT_EQ(dem_snapshot_save(a, snap.data(), snap.size(), &n), DEM_OK);
    ASSERT_EQ(n, snap.size());
    const std::string out_file = env_or("DEM_GOLDEN_SNAPSHOT_OUT", "");
    if (!out_file.empty()) {
      std::ofstream out(out_file, std::ios::binary);
      out.write(reinterpret_cast<const char*>(snap.data()), std::streamsize(snap.size()));
      ASSERT_TRUE(bool(out)) << "cannot write " << out_file;
    }
  }
  TestWorld& b = shared_world(1);
  dem_world* w = nullptr;
  ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), snap.data(), snap.size(), &w), DEM_OK);
  ASSERT_EQ(stats(w).step, uint64_t(kSplit));
  HashSeq got;
  for (uint64_t s = kSplit;; ++s) {
    if (s % kGoldenEvery == 0) got.emplace_back(s, hash_of(w));
    if (s == kGoldenSteps) break;
    ASSERT_EQ(dem_step(w, 1, nullptr), DEM_OK) << "step " << s;
  }
  HashSeq tail;
  for (const auto& e : want)
    if (e.first >= kSplit) tail.push_back(e);
  const std::string d = compare_seq(tail, got, "U = 0.5 continued from a snapshot at step 7000");
  if (!d.empty()) ADD_FAILURE() << d;
}

// ---- Snapshots: continuing gives the uninterrupted run ---------------------------------------
namespace {

constexpr uint32_t kRefSteps = kGoldenSteps;

struct StepInfo {
  uint64_t hash = 0;
  dem_phase phase = DEM_PHASE_IDLE;
  uint32_t n_contacts = 0, n_sliding = 0;
  double d_friction = 0.0;  // plastic work of the step that led here (dd + dw)
  bool opened = false, closed = false;            // a disc-disc contact of the previous state
                                                  // is gone / one is new
  bool wall_opened = false, wall_closed = false;  // the same for disc-wall contacts
};

// Disc-disc and disc-wall contact keys, each sorted (contacts come in (i, j) order).
void contact_keys(const dem_world* w, std::vector<uint64_t>* dd, std::vector<uint64_t>* dw) {
  dd->clear();
  dw->clear();
  for (const dem_contact& c : contacts(w))
    (c.kind == DEM_CONTACT_DISC ? dd : dw)->push_back((uint64_t(c.i) << 32) | c.j);
}

bool has_missing(const std::vector<uint64_t>& from, const std::vector<uint64_t>& in) {
  return std::any_of(from.begin(), from.end(),
                     [&](uint64_t k) { return !std::binary_search(in.begin(), in.end(), k); });
}

// The uninterrupted run: the state after s steps, s = 0 .. kRefSteps.
std::vector<StepInfo> reference_run(TestWorld& tw, double shear_speed) {
  std::vector<StepInfo> at(kRefSteps + 1);
  start_paper(tw, shear_speed);
  if (::testing::Test::HasFatalFailure()) return {};
  std::vector<uint64_t> dd, dw, pdd, pdw;
  for (uint32_t s = 0; s <= kRefSteps; ++s) {
    if (s > 0 && dem_step(tw, 1, nullptr) != DEM_OK) {
      ADD_FAILURE() << "dem_step at step " << s;
      return {};
    }
    StepInfo& e = at[s];
    e.hash = hash_of(tw);
    const dem_stats st = stats(tw);
    e.phase = st.phase;
    e.n_contacts = st.n_contacts;
    e.n_sliding = st.n_sliding;
    dem_ledger L;
    EXPECT_EQ(dem_get_ledger(tw, &L), DEM_OK);
    e.d_friction = L.step_d_friction_dd + L.step_d_friction_dw;
    contact_keys(tw, &dd, &dw);
    if (s > 0) {
      e.opened = has_missing(pdd, dd);
      e.closed = has_missing(dd, pdd);
      e.wall_opened = has_missing(pdw, dw);
      e.wall_closed = has_missing(dw, pdw);
    }
    std::swap(dd, pdd);
    std::swap(dw, pdw);
  }
  return at;
}

struct Split {
  uint64_t step;
  std::string why;
};

// Fixed split points, the phase changes, a slip event, contacts opening and closing.
std::vector<Split> split_points(const std::vector<StepInfo>& at) {
  std::vector<Split> out;
  for (uint64_t s : {0, 1, 2, 3, 10, 999, 1000, 1001, 2345, 5000, 7777, 10000, 15000, 19999})
    out.push_back({s, "fixed"});
  uint64_t rest = 0, shear = 0;
  for (uint64_t s = 0; s < at.size(); ++s) {
    if (!rest && at[s].phase == DEM_PHASE_REST) rest = s;
    if (!shear && at[s].phase == DEM_PHASE_SHEAR) shear = s;
  }
  if (rest) {
    for (uint64_t s : {rest - 1, rest, rest + 1}) out.push_back({s, "compaction -> rest"});
  }
  if (shear) {
    for (uint64_t s : {shear - 1, shear, shear + 1}) out.push_back({s, "rest -> shear"});
    out.push_back({(rest + shear) / 2, "middle of the rest phase"});
  }
  // Slip events: the step of largest plastic work with contacts sliding in it and in the
  // next step, in each phase that has one.
  for (dem_phase ph : {DEM_PHASE_COMPACT, DEM_PHASE_REST, DEM_PHASE_SHEAR}) {
    uint64_t best = 0;
    for (uint64_t s = 1; s + 1 < at.size(); ++s)
      if (at[s].phase == ph && at[s].n_sliding > 0 && at[s + 1].n_sliding > 0 &&
          (!best || at[s].d_friction > at[best].d_friction))
        best = s;
    if (best) out.push_back({best, std::string("slip event (largest friction work) in ") + dem_phase_str(ph)});
  }
  // Just after a contact opened / closed: the first two such steps of each phase.
  struct Event {
    bool StepInfo::*flag;
    const char* what;
  };
  for (const Event ev : {Event{&StepInfo::opened, "a disc-disc contact opened"},
                         Event{&StepInfo::closed, "a disc-disc contact closed"},
                         Event{&StepInfo::wall_opened, "a disc-wall contact opened"},
                         Event{&StepInfo::wall_closed, "a disc-wall contact closed"}})
    for (dem_phase ph : {DEM_PHASE_COMPACT, DEM_PHASE_REST, DEM_PHASE_SHEAR}) {
      int found = 0;
      for (uint64_t s = 1; s + 1 < at.size() && found < 2; ++s)
        if (at[s].phase == ph && at[s].*ev.flag) {
          out.push_back({s, std::string("just after ") + ev.what + " in " + dem_phase_str(ph)});
          ++found;
        }
    }
  std::sort(out.begin(), out.end(), [](const Split& a, const Split& b) { return a.step < b.step; });
  return out;
}

std::vector<unsigned char> save(const dem_world* w) {
  size_t n = 0;
  EXPECT_EQ(dem_snapshot_size(w, &n), DEM_OK);
  std::vector<unsigned char> buf(n);
  size_t written = 0;
  EXPECT_EQ(dem_snapshot_save(w, buf.data(), buf.size(), &written), DEM_OK);
  EXPECT_EQ(written, n);
  return buf;
}

void check_continuation(double shear_speed) {
  TestWorld& a = shared_world(0);
  TestWorld& b = shared_world(1);
  const std::vector<StepInfo> at = reference_run(a, shear_speed);
  ASSERT_EQ(at.size(), size_t(kRefSteps + 1));
  const std::vector<Split> splits = split_points(at);
  for (const char* need : {"slip event (largest friction work) in shear", "just after a disc-disc contact opened in shear",
                           "just after a disc-disc contact closed in shear", "rest -> shear"})
    EXPECT_TRUE(std::any_of(splits.begin(), splits.end(), [&](const Split& s) { return s.why == need; }))
        << "no split point of the kind: " << need;

  // Second uninterrupted run: the snapshots and observables at each split point s, at
  // s + 1 and at the end of its continuation, s + kContinue.
  constexpr uint64_t kContinue = 2000;
  const auto end_of = [&](uint64_t s) { return std::min<uint64_t>(s + kContinue, kRefSteps); };
  struct Saved {
    std::vector<unsigned char> snap, snap_end;
    Snapshot obs, obs_next, obs_end;
  };
  std::vector<Saved> saved(splits.size());
  start_paper(a, shear_speed);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  for (uint64_t s = 0; s <= kRefSteps; ++s) {
    if (s > 0) {
      ASSERT_EQ(dem_step(a, 1, nullptr), DEM_OK);
    }
    ASSERT_EQ(hash_of(a), at[s].hash) << "a second run differs at step " << s;
    for (size_t k = 0; k < splits.size(); ++k) {
      if (splits[k].step == s) {
        saved[k].snap = save(a);
        saved[k].obs = take_snapshot(a);
      }
      if (splits[k].step + 1 == s) saved[k].obs_next = take_snapshot(a);
      if (end_of(splits[k].step) == s) {
        saved[k].snap_end = save(a);
        saved[k].obs_end = take_snapshot(a);
      }
    }
  }

  for (size_t k = 0; k < splits.size(); ++k) {
    const uint64_t s0 = splits[k].step;
    SCOPED_TRACE("split at step " + std::to_string(s0) + ": " + splits[k].why);
    dem_world* w = nullptr;
    ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), saved[k].snap.data(), saved[k].snap.size(), &w), DEM_OK);
    ASSERT_EQ(static_cast<void*>(w), b.raw());
    EXPECT_EQ(hash_of(w), at[s0].hash);
    EXPECT_TRUE(save(w) == saved[k].snap) << "saving the loaded world gives other bytes";
    EXPECT_EQ(diff(saved[k].obs, take_snapshot(w), /*pair_bookkeeping=*/false), "") << "right after the load";
    const uint64_t end = end_of(s0);
    uint64_t s = s0;
    for (; s < end; ++s) {
      ASSERT_EQ(dem_step(w, 1, nullptr), DEM_OK) << "step " << s + 1;
      if (s == s0) {
        EXPECT_EQ(diff(saved[k].obs_next, take_snapshot(w), false), "") << "one step after the load";
      }
      const uint64_t h = hash_of(w);
      if (h != at[s + 1].hash) {
        ADD_FAILURE() << "continued from step " << s0 << ", the hash differs first at step " << s + 1
                      << ": expected " << hex16(at[s + 1].hash) << ", actual " << hex16(h);
        break;
      }
    }
    if (s == end) {
      EXPECT_TRUE(save(w) == saved[k].snap_end) << "the continued run's snapshot at step " << end << " differs";
      EXPECT_EQ(diff(saved[k].obs_end, take_snapshot(w), false), "") << "at step " << end;
    }
  }
}

}  // namespace

TEST(Snapshot, ContinuingGivesTheUninterruptedHashesU5) { check_continuation(5.0); }
TEST(Snapshot, ContinuingGivesTheUninterruptedHashesU005) { check_continuation(0.05); }

// A snapshot of a snapshot-loaded world loads again; the world memory can be copied.
TEST(Snapshot, ReloadAndMemcpyContinueIdentically) {
  TestWorld& a = shared_world(0);
  TestWorld& b = shared_world(1);
  start_paper(a, 0.5);
  ASSERT_FALSE(HasFatalFailure());
  step(a, 4321);
  std::vector<unsigned char> s1 = save(a);
  dem_world* w = nullptr;
  ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), s1.data(), s1.size(), &w), DEM_OK);
  std::vector<unsigned char> s2 = save(w);
  ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), s2.data(), s2.size(), &w), DEM_OK);
  EXPECT_TRUE(save(w) == s1);
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ(dem_step(a, 1, nullptr), DEM_OK);
    ASSERT_EQ(dem_step(w, 1, nullptr), DEM_OK);
    ASSERT_EQ(hash_of(a), hash_of(w)) << "step " << 4321 + k + 1;
  }
  // memcpy of the world's bytes (the world holds no pointer into itself).
  std::memcpy(b.raw(), a.raw(), dem_world_size());
  dem_world* c = static_cast<dem_world*>(b.raw());
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ(dem_step(a, 1, nullptr), DEM_OK);
    ASSERT_EQ(dem_step(c, 1, nullptr), DEM_OK);
    ASSERT_EQ(hash_of(a), hash_of(c)) << "memcpy copy, step " << 4821 + k + 1;
  }
  EXPECT_EQ(diff(take_snapshot(a), take_snapshot(c)), "");
}

// ---- Snapshots: refused input ------------------------------------------------------------------
namespace {

// The target memory, byte for byte.
std::vector<unsigned char> bytes_of(const TestWorld& tw) {
  const unsigned char* p = static_cast<const unsigned char*>(tw.raw());
  return std::vector<unsigned char>(p, p + dem_world_size());
}

// Loading `snap` into tw must give `expected`, leave *out alone and tw's memory as it was.
void expect_refused(TestWorld& tw, const std::vector<unsigned char>& before, const unsigned char* snap, size_t len,
                    dem_status expected, const std::string& what) {
  dem_world* const sentinel = reinterpret_cast<dem_world*>(&tw);
  dem_world* out = sentinel;
  const dem_status s = dem_snapshot_load(tw.raw(), dem_world_size(), snap, len, &out);
  EXPECT_EQ(s, expected) << what << ": got \"" << dem_status_str(s) << "\", expected \"" << dem_status_str(expected)
                         << "\"";
  EXPECT_EQ(out, sentinel) << what;
  EXPECT_TRUE(std::memcmp(tw.raw(), before.data(), before.size()) == 0) << what << ": the target memory was written";
}

void refusals_into(TestWorld& target, const std::vector<unsigned char>& snap, const char* target_what) {
  SCOPED_TRACE(target_what);
  const std::vector<unsigned char> before = bytes_of(target);
  const size_t len = snap.size();
  ASSERT_GT(len, 1000u);

  // One flipped byte: header, payload (strided), checksum. The format version (bytes
  // 8-11) and number type (12-15) are checked before the checksum: DEM_ERR_VERSION;
  // (but for a flip that names the other known number type);
  // every other byte: DEM_ERR_CORRUPT (magic, length, or checksum).
  // (Each refusal compares the whole target, ~50 MB: the payload is sampled.)
  std::vector<size_t> positions;
  for (size_t k = 0; k < 40; ++k) positions.push_back(k);
  for (size_t k = 40; k < len - 16; k += (len - 56) / 48 + 1) positions.push_back(k);
  for (size_t k = len - 16; k < len; ++k) positions.push_back(k);
  for (size_t pos : positions)
    for (unsigned char mask : {0x01, 0x80}) {
      if (mask == 0x80 && pos >= 40 && pos < len - 16) continue;
      std::vector<unsigned char> bad = snap;
      bad[pos] ^= mask;
      // Byte 12 ^ 1 names the other number type (fixed): a known one, so the checksum
      // (which covers the header) is what refuses it.
      const bool other_known_type = pos == 12 && mask == 0x01;
      const dem_status want = (pos >= 8 && pos < 16 && !other_known_type) ? DEM_ERR_VERSION : DEM_ERR_CORRUPT;
      expect_refused(target, before, bad.data(), bad.size(), want,
                     "byte " + std::to_string(pos) + " ^ " + std::to_string(mask) + " of " + std::to_string(len));
    }
  // Another format version or number type, the rest intact.
  for (uint32_t version : {0u, 1u, 3u, 0xFFFFFFFFu}) {
    std::vector<unsigned char> bad = snap;
    for (int k = 0; k < 4; ++k) bad[8 + k] = static_cast<unsigned char>(version >> (8 * k));
    expect_refused(target, before, bad.data(), bad.size(), DEM_ERR_VERSION, "version " + std::to_string(version));
  }
  {
    std::vector<unsigned char> bad = snap;
    bad[12] = 2;  // a number type this build does not have
    expect_refused(target, before, bad.data(), bad.size(), DEM_ERR_VERSION, "number type 2");
  }
  // Truncated (the length field no longer matches; very short: no header).
  for (size_t n : {size_t(0), size_t(1), size_t(8), size_t(23), size_t(24), size_t(31), size_t(32), len / 2, len - 9,
                   len - 8, len - 1})
    expect_refused(target, before, snap.data(), n, DEM_ERR_CORRUPT, "truncated to " + std::to_string(n));
  // Padded.
  for (size_t extra : {size_t(1), size_t(7), size_t(8), size_t(4096)}) {
    std::vector<unsigned char> bad = snap;
    bad.resize(len + extra, 0);
    expect_refused(target, before, bad.data(), bad.size(), DEM_ERR_CORRUPT, "padded by " + std::to_string(extra));
  }
  // Two snapshots back to back.
  {
    std::vector<unsigned char> bad = snap;
    bad.insert(bad.end(), snap.begin(), snap.end());
    expect_refused(target, before, bad.data(), bad.size(), DEM_ERR_CORRUPT, "two snapshots concatenated");
  }
  // Bad arguments.
  dem_world* out = nullptr;
  EXPECT_EQ(dem_snapshot_load(target.raw(), dem_world_size(), nullptr, len, &out), DEM_ERR_NULL);
  EXPECT_EQ(dem_snapshot_load(target.raw(), dem_world_size(), snap.data(), len, nullptr), DEM_ERR_NULL);
  EXPECT_EQ(dem_snapshot_load(nullptr, dem_world_size(), snap.data(), len, &out), DEM_ERR_NULL);
  EXPECT_EQ(dem_snapshot_load(target.raw(), dem_world_size() - 1, snap.data(), len, &out), DEM_ERR_BUFFER);
  EXPECT_EQ(dem_snapshot_load(static_cast<unsigned char*>(target.raw()) + 1, dem_world_size(), snap.data(), len, &out),
            DEM_ERR_BUFFER);
  EXPECT_EQ(out, nullptr);
  EXPECT_TRUE(std::memcmp(target.raw(), before.data(), before.size()) == 0) << "bad arguments wrote the target";
}

}  // namespace

TEST(Snapshot, RefusedSnapshotsLeaveTheTargetUnchanged) {
  TestWorld& a = shared_world(0);
  TestWorld& b = shared_world(1);
  start_paper(a, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  step(a, 6000);  // shearing: contacts with history, dissipation counters
  const std::vector<unsigned char> snap = save(a);
  const uint64_t h = hash_of(a);

  // The target holds a live world: it must still hold it, byte for byte, and run on.
  start_paper(b, 0.05);
  ASSERT_FALSE(HasFatalFailure());
  step(b, 2500);
  const uint64_t hb = hash_of(b);
  refusals_into(b, snap, "target: a live world");
  EXPECT_EQ(hash_of(b), hb);
  step(b, 10);

  // The target is not a world.
  std::memset(b.raw(), 0x5A, dem_world_size());
  refusals_into(b, snap, "target: not a world");

  // The intact snapshot still loads (the refusals were about the bytes changed).
  dem_world* w = nullptr;
  ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), snap.data(), snap.size(), &w), DEM_OK);
  EXPECT_EQ(hash_of(w), h);
  for (dem_status s : {DEM_ERR_CORRUPT, DEM_ERR_VERSION}) EXPECT_GT(std::strlen(dem_status_str(s)), 10u);
}

TEST(Snapshot, SaveRefusesASmallBufferAndWritesNothing) {
  TestWorld& a = shared_world(0);
  start_paper(a, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  step(a, 3500);
  size_t n = 0;
  ASSERT_EQ(dem_snapshot_size(a, &n), DEM_OK);
  std::vector<unsigned char> buf(n + 16, 0xC3);
  size_t written = 12345;
  EXPECT_EQ(dem_snapshot_save(a, buf.data(), n - 1, &written), DEM_ERR_BUFFER);
  EXPECT_EQ(dem_snapshot_save(a, buf.data(), 0, &written), DEM_ERR_BUFFER);
  EXPECT_EQ(written, 12345u);
  EXPECT_TRUE(std::all_of(buf.begin(), buf.end(), [](unsigned char c) { return c == 0xC3; }));
  EXPECT_EQ(dem_snapshot_save(a, nullptr, n, &written), DEM_ERR_NULL);
  EXPECT_EQ(dem_snapshot_save(nullptr, buf.data(), n, &written), DEM_ERR_NULL);
  EXPECT_EQ(dem_snapshot_size(a, nullptr), DEM_ERR_NULL);
  // Exactly the size: written, the bytes past it untouched; null out_written is allowed.
  EXPECT_EQ(dem_snapshot_save(a, buf.data(), n, nullptr), DEM_OK);
  EXPECT_TRUE(std::all_of(buf.begin() + std::ptrdiff_t(n), buf.end(), [](unsigned char c) { return c == 0xC3; }));
  EXPECT_EQ(std::memcmp(buf.data(), "DEMSNAP1", 8), 0);
}

// ---- The state hash ----------------------------------------------------------------------------
namespace {

// Hash after every step, 0 .. steps.
std::vector<uint64_t> hash_every_step(TestWorld& tw, double shear_speed, double cell_size, double skin, uint32_t steps) {
  std::vector<uint64_t> out;
  start_paper(tw, shear_speed, cell_size, skin);
  if (::testing::Test::HasFatalFailure()) return out;
  out.push_back(hash_of(tw));
  for (uint32_t s = 0; s < steps; ++s) {
    if (dem_step(tw, 1, nullptr) != DEM_OK) {
      ADD_FAILURE() << "dem_step at step " << s;
      break;
    }
    out.push_back(hash_of(tw));
  }
  return out;
}

std::string first_difference(const std::vector<uint64_t>& a, const std::vector<uint64_t>& b) {
  for (size_t k = 0; k < a.size() && k < b.size(); ++k)
    if (a[k] != b[k]) return "first differs at step " + std::to_string(k) + ": " + hex16(a[k]) + " vs " + hex16(b[k]);
  if (a.size() != b.size()) return "lengths " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  return "";
}

}  // namespace

// The cell size and the skin are caches' settings: the hash sequence does not depend on
// them (nor on the capacities: tools/determinism.sh checks a build with other ones).
TEST(Hash, DoesNotDependOnCellSizeOrSkin) {
  TestWorld& tw = shared_world(0);
  const std::vector<uint64_t> base = hash_every_step(tw, 5.0, 0.0, 0.2, kGoldenSteps);
  ASSERT_EQ(base.size(), size_t(kGoldenSteps + 1));
  const struct {
    double cell, skin;
  } variants[] = {{5.0, 0.2}, {2.6, 0.05}, {0.0, 0.6}, {7.0, 1.0}};
  for (const auto& v : variants)
    EXPECT_EQ(first_difference(base, hash_every_step(tw, 5.0, v.cell, v.skin, kGoldenSteps)), "")
        << "cell_size " << v.cell << ", skin " << v.skin
        << " (dem.h: the hash does not depend on the cell size or the skin)";
}

// Any single state variable changed by one ulp changes the hash. dem_set_disc restarts
// the energy ledger, so each variant is compared with the same call giving the original
// values.
TEST(Hash, ChangesWithAnySingleDiscVariable) {
  TestWorld& a = shared_world(0);
  TestWorld& b = shared_world(1);
  start_paper(a, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  step(a, 6000);
  const std::vector<unsigned char> snap = save(a);
  const uint32_t n = dem_disc_count(a);
  std::set<uint64_t> seen;
  for (uint32_t id : {0u, n / 2, n - 1}) {
    const dem_disc_state s = disc(a, id);
    dem_disc_def d = dem_default_disc_def();
    d.x = s.x;
    d.y = s.y;
    d.r = s.r;
    d.m = s.m;
    d.inertia = s.inertia;
    d.theta = s.theta;
    d.vx = s.vx;
    d.vy = s.vy;
    d.omega = s.omega;
    dem_world* w = nullptr;
    ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), snap.data(), snap.size(), &w), DEM_OK);
    ASSERT_EQ(dem_set_disc(w, id, &d), DEM_OK);
    const uint64_t same = hash_of(w);
    EXPECT_TRUE(seen.insert(same).second);
    struct Field {
      const char* name;
      double dem_disc_def::*f;
    };
    for (const Field f : {Field{"x", &dem_disc_def::x}, Field{"y", &dem_disc_def::y}, Field{"r", &dem_disc_def::r},
                          Field{"m", &dem_disc_def::m}, Field{"inertia", &dem_disc_def::inertia},
                          Field{"theta", &dem_disc_def::theta}, Field{"vx", &dem_disc_def::vx},
                          Field{"vy", &dem_disc_def::vy}, Field{"omega", &dem_disc_def::omega}}) {
      dem_disc_def e = d;
      e.*f.f = std::nextafter(d.*f.f, kInf);
      ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), snap.data(), snap.size(), &w), DEM_OK);
      ASSERT_EQ(dem_set_disc(w, id, &e), DEM_OK) << f.name;
      const uint64_t h = hash_of(w);
      EXPECT_NE(h, same) << "disc " << id << " " << f.name << " + 1 ulp";
      EXPECT_TRUE(seen.insert(h).second) << "disc " << id << " " << f.name << ": a hash seen before";
    }
  }
}

// Every definition and protocol number that can change the results is in the hash, and
// the caches (skin, cell size, vector level) are not: driven by the parameter table, so
// a new parameter is covered the day it is added.
TEST(Hash, ChangesWithTheDefinitionAndProtocol) {
  TestWorld& tw = shared_world(0);
  const dem_params p0 = dem_default_params();
  ASSERT_EQ(tw.init(p0), DEM_OK);
  std::set<uint64_t> seen = {hash_of(tw)};
  // A definition in which field f is used: walls of their own material for wall.*, the
  // law that reads ck_kinetic or v0 for those.
  auto base_for = [&](const std::string& field) {
    dem_params p = p0;
    if (field.rfind("wall.", 0) == 0) {
      p.wall_follows_disc = 0;
      p.wall = p.disc;
    }
    dem_material& m = field.rfind("wall.", 0) == 0 ? p.wall : p.disc;
    if (field.find("ck_kinetic") != std::string::npos) m.friction_law = DEM_FRICTION_STATIC_KINETIC;
    if (field.find("v0") != std::string::npos) m.friction_law = DEM_FRICTION_RATE_CAPPED;
    return p;
  };
  uint32_t reals = 0, enums = 0, caches = 0;
  for (uint32_t k = 0; k < dem_param_count(); ++k) {
    const dem_param_info& f = *dem_param_get(k);
    if (f.group != 0) continue;
    const std::string field = f.field;
    dem_params p = base_for(field);
    ASSERT_EQ(tw.init(p), DEM_OK) << field;
    const uint64_t before = hash_of(tw);
    seen.insert(before);
    unsigned char* at = reinterpret_cast<unsigned char*>(&p) + f.offset;
    if (f.type == DEM_PARAM_REAL) {
      double v;
      std::memcpy(&v, at, sizeof v);
      v = v == 0.0 ? 0.25 : std::nextafter(v, kInf);
      if (field == "disc.ck_kinetic" || field == "wall.ck_kinetic") v = std::nextafter(0.3, 0.0);  // stays <= ck
      std::memcpy(at, &v, sizeof v);
      ++reals;
    } else if (f.type == DEM_PARAM_ENUM || f.type == DEM_PARAM_INT) {
      int v;
      std::memcpy(&v, at, sizeof v);
      v = v + 1 <= f.max ? v + 1 : v - 1;
      if (field == "number" || field == "wall_follows_disc") continue;  // hashes differ by design elsewhere
      if (field == "simd") v = DEM_SIMD_SCALAR;
      if (field == "periodic_x") p.box_right = 30.0;  // wide enough to be periodic
      std::memcpy(at, &v, sizeof v);
      ++enums;
    } else {
      p.seed = 2;
    }
    ASSERT_EQ(tw.init(p), DEM_OK) << field;
    const uint64_t after = hash_of(tw);
    if (!f.affects_results) {
      EXPECT_EQ(after, before) << field << " is a cache: the hash must not depend on it";
      ++caches;
    } else if (field != "periodic_x") {
      EXPECT_TRUE(seen.insert(after).second) << field << " changed: the hash must change";
    }
  }
  EXPECT_GE(reals, 19u);
  EXPECT_GE(enums, 6u);
  EXPECT_EQ(caches, 3u);  // skin, cell_size, simd
  // Protocol: shear speed one ulp apart.
  start_paper(tw, 5.0);
  const uint64_t u5 = hash_of(tw);
  start_paper(tw, std::nextafter(5.0, kInf));
  EXPECT_NE(hash_of(tw), u5) << "shear_speed + 1 ulp";
}

// Walls of their own material equal to the discs' hash as walls that follow the discs;
// a world of the paper's model hashes the same with or without the extension block's
// unused fields set.
TEST(Hash, WallMaterialEqualToTheDiscsHashesAsFollowing) {
  TestWorld& tw = shared_world(0);
  dem_params p = dem_default_params();
  ASSERT_EQ(tw.init(p), DEM_OK);
  const uint64_t h0 = hash_of(tw);
  p.wall_follows_disc = 0;
  p.wall = p.disc;
  ASSERT_EQ(tw.init(p), DEM_OK);
  EXPECT_EQ(hash_of(tw), h0);
  p.wall.ck = 0.6;
  ASSERT_EQ(tw.init(p), DEM_OK);
  EXPECT_NE(hash_of(tw), h0);
  p = dem_default_params();
  p.disc.v0 = 3.0;  // unused by the coulomb law
  p.disc.ck_kinetic = 0.1;
  ASSERT_EQ(tw.init(p), DEM_OK);
  EXPECT_EQ(hash_of(tw), h0);
}

// Reading calls and dem_reset_contact_dissipation leave the hash (and the run) alone;
// the counters are in the snapshot, not in the hash.
TEST(Hash, IgnoresReadsAndDissipationCounters) {
  TestWorld& a = shared_world(0);
  TestWorld& b = shared_world(1);
  start_paper(a, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  step(a, 6000);
  const uint64_t h = hash_of(a);
  const Snapshot obs = take_snapshot(a);  // every reader of the ABI
  const std::vector<unsigned char> snap = save(a);
  EXPECT_EQ(hash_of(a), h);
  bool any_dissipation = false;
  for (const dem_contact& c : obs.cts) any_dissipation |= c.dissipation > 0.0;
  ASSERT_TRUE(any_dissipation) << "the test needs contacts that dissipated";
  dem_world* w = nullptr;
  ASSERT_EQ(dem_snapshot_load(b.raw(), dem_world_size(), snap.data(), snap.size(), &w), DEM_OK);
  EXPECT_EQ(hash_of(w), h);
  // A loaded world's near-pair list is stale: readers rebuild it, which changes nothing.
  EXPECT_EQ(diff(obs, take_snapshot(w), /*pair_bookkeeping=*/false), "") << "reads of a loaded world";
  EXPECT_EQ(hash_of(w), h) << "reads of a loaded world changed its hash";
  EXPECT_TRUE(save(w) == snap) << "reads of a loaded world changed its snapshot";
  ASSERT_EQ(dem_reset_contact_dissipation(w), DEM_OK);
  EXPECT_EQ(hash_of(w), h);
  EXPECT_FALSE(save(w) == snap) << "the counters are saved in snapshots";
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(dem_step(a, 1, nullptr), DEM_OK);
    ASSERT_EQ(dem_step(w, 1, nullptr), DEM_OK);
    ASSERT_EQ(hash_of(a), hash_of(w)) << "step " << 6000 + k + 1;
  }
}

// ---- The floating-point environment ------------------------------------------------------------
// Flush-to-zero and denormals-are-zero change results: dem_fp_env_ok() reports them and
// dem_world_init raises DEM_WARN_FP_ENV at step 0.
TEST(FpEnv, FlushToZeroAndDenormalsAreZeroAreReportedAtInit) {
  TestWorld& tw = shared_world(0);
  const dem_params p = dem_default_params();
  EXPECT_EQ(dem_fp_env_ok(), 1) << "this process runs with FTZ or DAZ set";
  ASSERT_EQ(tw.init(p), DEM_OK);
  EXPECT_EQ(stats(tw).warnings & DEM_WARN_FP_ENV, 0u);
#ifdef DEM_TEST_HAS_MXCSR
  const unsigned saved = _mm_getcsr();
  for (unsigned bit : {0x8000u /* FTZ */, 0x0040u /* DAZ */}) {
    _mm_setcsr(saved | bit);
    const int ok = dem_fp_env_ok();
    const dem_status s = tw.init(p);
    _mm_setcsr(saved);  // before any check: gtest itself must not run with FTZ/DAZ
    EXPECT_EQ(ok, 0) << "MXCSR bit " << bit;
    ASSERT_EQ(s, DEM_OK);
    const dem_stats st = stats(tw);
    EXPECT_NE(st.warnings & DEM_WARN_FP_ENV, 0u) << "MXCSR bit " << bit;
    EXPECT_EQ(st.first_warning_step, 0u);
  }
  EXPECT_EQ(dem_fp_env_ok(), 1);
#else
  GTEST_SKIP() << "no MXCSR on this target";
#endif
}

// A fixed-point world computes in integers only: with flush-to-zero, denormals-are-zero
// and rounding toward zero all set, it raises no warning and reproduces its golden
// hashes (the first 5000 steps of the U = 5 case: compaction, rest and shear).
TEST(FpEnv, FixedPointWorldIgnoresTheFloatingPointEnvironment) {
#ifdef DEM_TEST_HAS_MXCSR
  HashSeq want;
  std::string why;
  ASSERT_TRUE(read_golden(golden_path(kFixedU5), &want, &why)) << why;
  TestWorld& tw = shared_world(0);
  HashSeq got;
  bool steps_ok = true;
  uint32_t warnings = 0;
  const unsigned saved = _mm_getcsr();
  _mm_setcsr(saved | 0x8000u | 0x0040u | 0x6000u);  // FTZ, DAZ, round toward zero
  {
    dem_params p = dem_default_params();
    p.number = DEM_NUMBER_FIXED;
    dem_rsa_def r = dem_default_rsa_def();
    dem_protocol_def q = dem_default_protocol_def();
    dem_world* w = nullptr;
    steps_ok = dem_world_init(tw.raw(), dem_world_size(), &p, &w) == DEM_OK && dem_fill_rsa(w, &r, nullptr) == DEM_OK &&
               dem_protocol_start(w, &q) == DEM_OK;
    for (uint32_t s = 0; steps_ok && s <= 5000; s += kGoldenEvery) {
      uint64_t h = 0;
      uint32_t done = 0;
      steps_ok = dem_state_hash(w, &h) == DEM_OK;
      got.emplace_back(s, h);
      if (s < 5000) steps_ok = steps_ok && dem_step(w, kGoldenEvery, &done) == DEM_OK;
    }
    dem_stats st;
    if (steps_ok && dem_get_stats(w, &st) == DEM_OK) warnings = st.warnings;
  }
  _mm_setcsr(saved);
  ASSERT_TRUE(steps_ok);
  EXPECT_EQ(warnings, 0u);
  want.resize(got.size());
  EXPECT_EQ(compare_seq(want, got, golden_path(kFixedU5) + " with FTZ, DAZ and round toward zero"), "");
#else
  GTEST_SKIP() << "no MXCSR on this target";
#endif
}
