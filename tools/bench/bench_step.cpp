// bench_step.cpp - Google Benchmark: time per step of sheared dense packings.
//
// BM_Step/<case>: one iteration = one dem_step(w, k) call (k = 1 unless the name says
// batch<k>). BM_StepJoined/<case>_batch<k>: one dem_step_joined(w, k) call (the same
// bits; beside a BM_Step of the same k). Every run starts from a copy of the same
// prepared world (prepared once per case, lazily, outside the timed loop; see
// bench_prep.h and README.md).
//
// Extra flags (before or among the --benchmark_* flags):
//   --dem_1e5_route=tiled|protocol  how the 1e5 packing is made (default tiled, the
//                                   fallback: the protocol route is too slow, README.md)
//   --dem_compact_speed_1e5=S       compact_speed of the 1e5 protocol route (default 15)
//   --dem_skin=S                    near-pair skin of every case (default: the
//                                   kernel's, 0.2; results do not depend on it)
//   --dem_prep_only                 prepare the selected cases, print, do not time
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "bench_prep.h"
#include "step_threads.h"
#include "dem.h"

namespace {

using dem_bench::CaseDef;
using dem_bench::Prepared;
using dem_bench::Route;

// Prepared worlds, one per case, kept for the whole run.
std::map<std::string, std::unique_ptr<Prepared>>& cache() {
  static std::map<std::string, std::unique_ptr<Prepared>> c;
  return c;
}

// The working copy every timed run steps, grown to the largest prepared world.
void* work_buffer(size_t bytes) {
  static void* w = nullptr;
  static size_t have = 0;
  if (bytes > have) {
    std::free(w);
    w = dem_bench::aligned_block(bytes);
    have = bytes;
  }
  return w;
}

const Prepared& prepared(const CaseDef& def) {
  auto& c = cache();
  auto it = c.find(def.name);
  if (it == c.end()) {
    it = c.emplace(def.name, std::unique_ptr<Prepared>(new Prepared(def))).first;
    const Prepared& p = *it->second;
    if (p.error().empty())
      std::fprintf(stderr, "%s\n", dem_bench::describe(def, p.info()).c_str());
    else
      std::fprintf(stderr, "prep %s FAILED: %s\n", def.name.c_str(), p.error().c_str());
  }
  return *it->second;
}

// Two copies stepped the same number of steps must agree bit for bit (the world is
// plain data and the kernel deterministic). Checked once per case.
std::string check_copy(const Prepared& p) {
  static std::map<std::string, std::string> done;
  auto it = done.find(p.def().name);
  if (it != done.end()) return it->second;
  std::string err;
  const uint32_t steps = 20;
  dem_disc_state a[3], b[3];
  const uint32_t n = p.info().n_discs;
  const uint32_t probe[3] = {0, n / 2, n - 1};
  for (int pass = 0; pass < 2 && err.empty(); ++pass) {
    dem_world* w = p.copy_to(work_buffer(p.bytes()));
    if (dem_disc_count(w) != n) { err = "copied world has a different disc count"; break; }
    uint32_t k = 0;
    dem_status st = dem_step(w, steps, &k);
    if (st != DEM_OK) { err = std::string("dem_step on a copy: ") + dem_status_str(st); break; }
    for (int i = 0; i < 3; ++i) dem_get_disc(w, probe[i], pass ? &b[i] : &a[i]);
  }
  if (err.empty() && std::memcmp(a, b, sizeof a) != 0)
    err = "two copies of the prepared world diverged (non-deterministic step?)";
  done[p.def().name] = err;
  return err;
}

// threads 0: dem_step (joined: dem_step_joined); T >= 1: dem_step_parallel on T threads
// (port/host/step_threads.h), timed in wall-clock time (UseRealTime) like the serial
// reference it is compared with.
void bm_step(benchmark::State& state, CaseDef def, uint32_t k, unsigned threads = 0, bool joined = false) {
  const Prepared& p = prepared(def);
  if (!p.error().empty()) { state.SkipWithError(p.error().c_str()); return; }
  const std::string copy_err = check_copy(p);
  if (!copy_err.empty()) { state.SkipWithError(copy_err.c_str()); return; }

  dem_world* w = p.copy_to(work_buffer(p.bytes()));
  dem_stats s0{};
  dem_get_stats(w, &s0);
  const double n = s0.n_discs;
  uint64_t steps = 0;
  std::unique_ptr<StepThreads> pool;
  if (threads) {
    pool.reset(new StepThreads(threads));
    pool->reserve(w);  // the scratch's allocation outside the timing
  }
  for (auto _ : state) {
    uint32_t done = 0;
    dem_status st = pool ? pool->step(w, k, &done) : joined ? dem_step_joined(w, k, &done) : dem_step(w, k, &done);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(done);
    steps += done;
    if (st != DEM_OK) {
      state.SkipWithError((std::string("dem_step: ") + dem_status_str(st)).c_str());
      break;
    }
  }
  dem_stats s1{};
  dem_get_stats(w, &s1);
  benchmark::DoNotOptimize(s1);

  using C = benchmark::Counter;
  const double sd = static_cast<double>(steps);
  // Inverted rates: seconds (CPU time) per step and per disc-step; the console shows
  // them with an SI prefix (e.g. 1.1us, 25ns), the CSV in seconds.
  state.counters["time_per_step"] = C(sd, C::kIsRate | C::kInvert);
  state.counters["time_per_disc_step"] = C(sd * n, C::kIsRate | C::kInvert);
  state.counters["n_discs"] = C(n);
  // State at the end of the timed run.
  state.counters["contacts_per_disc"] = C(s1.n_contacts / n);     // disc-disc pairs / disc
  state.counters["wall_contacts"] = C(s1.n_wall_contacts);
  state.counters["pairs_per_disc"] = C(s1.n_pairs / n);           // near pairs / disc
  state.counters["sliding_frac"] =
      C(double(s1.n_sliding) / double(s1.n_contacts + s1.n_wall_contacts));
  state.counters["rebuilds_per_1k_steps"] =
      C(sd > 0 ? 1000.0 * double(s1.n_rebuilds - s0.n_rebuilds) / sd : 0.0);
  state.counters["prep_s"] = C(p.info().seconds_total);
  // The world's memory per disc it holds (its capacities sized to the case).
  state.counters["bytes_per_disc"] = C(double(p.bytes()) / n);
  if (s1.warnings != s0.warnings)
    state.SetLabel("warnings raised during the run: " + std::to_string(s1.warnings));
}

std::string human_bytes(double b) {
  char buf[64];
  if (b >= 1 << 20) std::snprintf(buf, sizeof buf, "%.1f MiB", b / (1 << 20));
  else std::snprintf(buf, sizeof buf, "%.1f KiB", b / 1024);
  return buf;
}

void print_memory() {
  const double size = double(dem_world_size());
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "dem_world_size() = %zu bytes (%s; DEM_WORLD_BYTES bound %llu), align %zu; "
                "DEM_MAX_DISCS %u, DEM_MAX_PAIRS %u, DEM_MAX_CELLS %u; "
                "whole world per disc slot %.1f bytes, per pair slot %.1f bytes",
                dem_world_size(), human_bytes(size).c_str(),
                (unsigned long long)DEM_WORLD_BYTES_DEFAULT, dem_world_align(),
                (unsigned)DEM_MAX_DISCS, (unsigned)DEM_MAX_PAIRS, (unsigned)DEM_MAX_CELLS,
                size / DEM_MAX_DISCS, size / DEM_MAX_PAIRS);
  std::fprintf(stderr, "memory: %s\n", buf);
  benchmark::AddCustomContext("dem_world_size_bytes", std::to_string(dem_world_size()));
  benchmark::AddCustomContext("dem_max_discs", std::to_string(DEM_MAX_DISCS));
  benchmark::AddCustomContext("dem_max_pairs", std::to_string(DEM_MAX_PAIRS));
  std::snprintf(buf, sizeof buf, "%.1f", size / DEM_MAX_DISCS);
  benchmark::AddCustomContext("world_bytes_per_disc_slot", buf);
  std::snprintf(buf, sizeof buf, "%.1f", size / DEM_MAX_PAIRS);
  benchmark::AddCustomContext("world_bytes_per_pair_slot", buf);
}

// Take our own --dem_* flags out of argv.
struct Options {
  std::string route_1e5 = "tiled";
  double compact_speed_1e5 = 15.0;
  bool prep_only = false;
  double skin = -1;
};

Options take_options(int* argc, char** argv) {
  Options o;
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--dem_1e5_route=", 0) == 0) o.route_1e5 = a.substr(16);
    else if (a.rfind("--dem_compact_speed_1e5=", 0) == 0)
      o.compact_speed_1e5 = std::atof(a.c_str() + 24);
    else if (a.rfind("--dem_skin=", 0) == 0) o.skin = std::atof(a.c_str() + 11);
    else if (a == "--dem_prep_only") o.prep_only = true;
    else argv[out++] = argv[i];
  }
  *argc = out;
  if (o.route_1e5 != "tiled" && o.route_1e5 != "protocol") {
    std::fprintf(stderr, "--dem_1e5_route must be tiled or protocol\n");
    std::exit(2);
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt = take_options(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  print_memory();

  // name, route, target discs, periodic_x, compact_speed, rest_max_time, warm-up
  // shear steps, tiles
  std::vector<CaseDef> cases = {
      {"paper_60", Route::kPaper, 0, 0, 1.0, 20.0, 500, 1},
      {"walls_1e3", Route::kProtocol, 1000, 0, 1.0, 20.0, 500, 1},
      {"periodic_1e4", Route::kProtocol, 10000, 1, 2.0, 1.0, 500, 1},
  };
  if (opt.route_1e5 == "protocol")
    cases.push_back({"periodic_1e5", Route::kProtocol, 100000, 1, opt.compact_speed_1e5, 1.0,
                     500, 1});
  else  // fallback (README.md): nine copies of a strip made along the same route
    cases.push_back({"periodic_1e5_tiled9", Route::kTiled, 100000, 1, 2.0, 1.0, 500, 9});

  // The fixed-point number type (DEM_NUMBER_FIXED) on the two wall-bounded cases.
  cases.push_back({"paper_60_fixed", Route::kPaper, 0, 0, 1.0, 20.0, 500, 1});
  cases.push_back({"walls_1e3_fixed", Route::kProtocol, 1000, 0, 1.0, 20.0, 500, 1});
  cases[4].number = cases[5].number = DEM_NUMBER_FIXED;
  // 1e6 discs: the lattice, in a world sized for it (capacities per world).
  cases.push_back({"lattice_1e6", Route::kLattice, 1000000, 1, 0.0, 0.0, 20, 1});
  cases[6].max_discs = 1002000;  // 931 x 1075 discs
  // The small cases in worlds sized to them: the memory a caller would give.
  for (int k : {0, 1, 4, 5}) cases[k].max_discs = cases[k].route == Route::kPaper ? 64 : 1400;
  for (CaseDef& c : cases) c.skin = opt.skin;

  // k > 1: calls of k steps (the paper's case's 100: the per-call overhead), each with a
  // BM_StepJoined twin (dem_step_joined's joined sweep runs within a call).
  struct Reg { CaseDef def; uint32_t k; benchmark::TimeUnit unit; };
  std::vector<Reg> regs;
  regs.push_back({cases[0], 1, benchmark::kNanosecond});
  regs.push_back({cases[0], 100, benchmark::kMicrosecond});
  regs.push_back({cases[1], 1, benchmark::kMicrosecond});
  regs.push_back({cases[2], 1, benchmark::kMicrosecond});
  regs.push_back({cases[2], 20, benchmark::kMillisecond});
  regs.push_back({cases[3], 1, benchmark::kMillisecond});
  regs.push_back({cases[3], 5, benchmark::kMillisecond});
  regs.push_back({cases[4], 1, benchmark::kMicrosecond});
  regs.push_back({cases[5], 1, benchmark::kMicrosecond});
  regs.push_back({cases[6], 1, benchmark::kMillisecond});
  regs.push_back({cases[6], 5, benchmark::kMillisecond});

  if (opt.prep_only) {
    std::string f = benchmark::GetBenchmarkFilter();
    std::regex filter(f.empty() || f == "all" ? ".*" : f);
    int rc = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
      if (!std::regex_search("BM_Step/" + cases[i].name, filter)) continue;
      const Prepared& p = prepared(cases[i]);
      if (!p.error().empty()) rc = 1;
    }
    return rc;
  }

  for (const Reg& r : regs) {
    for (bool joined : {false, true}) {
      if (joined && r.k == 1) continue;
      std::string name = std::string(joined ? "BM_StepJoined/" : "BM_Step/") + r.def.name;
      if (r.k != 1) name += "_batch" + std::to_string(r.k);
      CaseDef def = r.def;
      uint32_t k = r.k;
      benchmark::RegisterBenchmark(name.c_str(), [def, k, joined](benchmark::State& s) { bm_step(s, def, k, 0, joined); })
          ->Unit(r.unit);
    }
  }
  // Threads that keep the bits (dem_step_parallel): wall-clock time per step, serial
  // first, then 1 and 2 threads, on the large cases. The same hashes (host_tests/
  // test_threads.cpp); here only the speed.
  for (int c : {2, 3, 6}) {
    for (unsigned t : {0u, 1u, 2u}) {
      const std::string name = "BM_StepThreads/" + cases[c].name + (t ? "/threads:" + std::to_string(t) : "/serial");
      CaseDef def = cases[c];
      benchmark::RegisterBenchmark(name.c_str(), [def, t](benchmark::State& s) { bm_step(s, def, 1, t); })
          ->Unit(c == 2 ? benchmark::kMicrosecond : benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
