// cg_step.cpp - instruction counts (callgrind) and min-of-N timings of dem_step on the
// benchmark packings, outside Google Benchmark (tools/bench/cg/README.md).
//   cg_step prep DIR [1e5|1e6]    prepare the cases (bench_prep), save DIR/<case>.snap
//   cg_step run SNAP N [joined]   load, N steps in run_steps(), print the state hash
//                                 (callgrind: --toggle-collect=run_steps); joined: one
//                                 dem_step_joined(w, N) call instead of N dem_step calls
//   cg_step time SNAP N REPS      load, REPS times: copy, time N steps; min ns/step
//   cg_step threads SNAP N REPS T...  the same, alternating dem_step (T = 0) and
//                                 dem_step_parallel on T threads within each round; min
//                                 ns/step per T, and whether every T gave one hash
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "../bench_prep.h"
#include "dem.h"
#include "step_threads.h"

using dem_bench::CaseDef;
using dem_bench::Route;

// Worlds of a snapshot's capacities (the 1e6 lattice's exceed dem_world_storage): g_base
// the loaded one, g_mem its copy for each timed run.
static size_t g_bytes;
static void* g_mem;
static void* g_base;

static void* world_buffer(size_t bytes) {
  void* p = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
  if (!p) { std::fprintf(stderr, "out of memory\n"); std::exit(1); }
  return p;
}

// The copy of the loaded world in g_mem (a world's bytes are position independent).
static dem_world* copy_base(const dem_world* w0) {
  std::memcpy(g_mem, g_base, g_bytes);
  return reinterpret_cast<dem_world*>(static_cast<char*>(g_mem) + (reinterpret_cast<const char*>(w0) - static_cast<char*>(g_base)));
}

__attribute__((noinline)) uint64_t run_steps(dem_world* w, uint32_t n, StepThreads* pool = nullptr, bool joined = false) {
  uint64_t h = 0;
  dem_status st = DEM_OK;
  if (joined) st = dem_step_joined(w, n, nullptr);
  for (uint32_t k = 0; k < n && !joined && st == DEM_OK; ++k) st = pool ? pool->step(w, 1, nullptr) : dem_step(w, 1, nullptr);
  if (st != DEM_OK) { std::fprintf(stderr, "step failed\n"); std::exit(1); }
  dem_state_hash(w, &h);
  return h;
}

// Loads SNAP into g_base (and sizes g_mem alike).
static dem_world* load(const char* path) {
  FILE* f = std::fopen(path, "rb");
  if (!f) { std::perror(path); std::exit(1); }
  std::vector<char> buf;
  char tmp[1 << 16];
  size_t got;
  while ((got = std::fread(tmp, 1, sizeof tmp, f)) > 0) buf.insert(buf.end(), tmp, tmp + got);
  std::fclose(f);
  dem_capacities saved{}, needed{};
  if (dem_snapshot_capacities(buf.data(), buf.size(), &saved, &needed) != DEM_OK) {
    std::fprintf(stderr, "%s: not a snapshot\n", path);
    std::exit(1);
  }
  g_bytes = dem_world_bytes(&saved);
  g_base = world_buffer(g_bytes);
  g_mem = world_buffer(g_bytes);
  dem_world* w = nullptr;
  if (dem_snapshot_load_caps(g_base, g_bytes, &saved, buf.data(), buf.size(), &w) != DEM_OK) {
    std::fprintf(stderr, "load %s failed\n", path);
    std::exit(1);
  }
  return w;
}

// REPS rounds; in each, for every T of ts (0: dem_step, else dem_step_parallel on a pool
// of T threads), a copy of w0 stepped N times and timed. The minimum ns per step and the
// last state hash per T, and whether any round's hash differed from the first T's.
struct Timed {
  std::vector<double> best;
  std::vector<uint64_t> hash;
  bool differ = false;
};

static Timed time_rounds(const dem_world* w0, uint32_t n, int reps, const std::vector<unsigned>& ts) {
  std::vector<std::unique_ptr<StepThreads>> pools;
  for (unsigned t : ts) {
    pools.emplace_back(t ? new StepThreads(t) : nullptr);
    if (t) pools.back()->reserve(w0);
  }
  Timed out;
  out.best.assign(ts.size(), 1e300);
  out.hash.assign(ts.size(), 0);
  for (int r = 0; r < reps; ++r) {
    for (size_t q = 0; q < ts.size(); ++q) {
      dem_world* w = copy_base(w0);
      const auto t0 = std::chrono::steady_clock::now();
      out.hash[q] = run_steps(w, n, pools[q].get());
      const auto t1 = std::chrono::steady_clock::now();
      out.best[q] = std::min(out.best[q], std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
      if (out.hash[q] != out.hash[0]) out.differ = true;  // in any round, not only the last
    }
  }
  return out;
}

int main(int argc, char** argv) {
  if (argc >= 3 && !std::strcmp(argv[1], "prep")) {
    std::vector<CaseDef> cases = {
        {"paper_60", Route::kPaper, 0, 0, 1.0, 20.0, 500, 1},
        {"walls_1e3", Route::kProtocol, 1000, 0, 1.0, 20.0, 500, 1},
        {"periodic_1e4", Route::kProtocol, 10000, 1, 2.0, 1.0, 500, 1},
        {"paper_60_fixed", Route::kPaper, 0, 0, 1.0, 20.0, 500, 1},
        {"walls_1e3_fixed", Route::kProtocol, 1000, 0, 1.0, 20.0, 500, 1},
    };
    cases[3].number = cases[4].number = DEM_NUMBER_FIXED;
    if (argc >= 4 && !std::strcmp(argv[3], "1e5"))  // only the 1e5 case (about a minute)
      cases = {{"periodic_1e5_tiled9", Route::kTiled, 100000, 1, 2.0, 1.0, 500, 9}};
    if (argc >= 4 && !std::strcmp(argv[3], "1e6")) {  // only bench_step's 1e6 lattice
      cases = {{"lattice_1e6", Route::kLattice, 1000000, 1, 0.0, 0.0, 20, 1}};
      cases[0].max_discs = 1002000;
    }
    for (const CaseDef& c : cases) {
      dem_bench::Prepared p(c);
      if (!p.error().empty()) { std::fprintf(stderr, "%s: %s\n", c.name.c_str(), p.error().c_str()); return 1; }
      void* mem = world_buffer(p.bytes());
      dem_world* w = p.copy_to(mem);
      size_t sz = 0, wr = 0;
      dem_status st = dem_snapshot_size(w, &sz);
      std::vector<char> buf(sz);
      if (st == DEM_OK) st = dem_snapshot_save(w, buf.data(), sz, &wr);
      if (st != DEM_OK) { std::fprintf(stderr, "%s: snapshot: %s\n", c.name.c_str(), dem_status_str(st)); return 1; }
      std::string path = std::string(argv[2]) + "/" + c.name + ".snap";
      FILE* f = std::fopen(path.c_str(), "wb");
      if (!f) { std::perror(path.c_str()); return 1; }  // e.g. DIR does not exist
      const bool ok = std::fwrite(buf.data(), 1, wr, f) == wr;
      if (std::fclose(f) != 0 || !ok) { std::fprintf(stderr, "%s: write failed\n", path.c_str()); return 1; }
      std::fprintf(stderr, "%s: %u discs -> %s\n", c.name.c_str(), p.info().n_discs, path.c_str());
      std::free(mem);
    }
    return 0;
  }
  if (argc >= 4 && !std::strcmp(argv[1], "run")) {
    dem_world* w = load(argv[2]);
    const uint32_t n = static_cast<uint32_t>(std::atol(argv[3]));
    std::printf("%016" PRIx64 "\n", run_steps(w, n, nullptr, argc >= 5 && !std::strcmp(argv[4], "joined")));
    return 0;
  }
  if (argc >= 5 && !std::strcmp(argv[1], "time")) {
    const Timed t = time_rounds(load(argv[2]), static_cast<uint32_t>(std::atol(argv[3])), std::atoi(argv[4]), {0});
    std::printf("%.1f ns/step  hash %016" PRIx64 "\n", t.best[0], t.hash[0]);
    return 0;
  }
  if (argc >= 6 && !std::strcmp(argv[1], "threads")) {
    std::vector<unsigned> ts;
    for (int a = 5; a < argc; ++a) ts.push_back(static_cast<unsigned>(std::atoi(argv[a])));
    const Timed t = time_rounds(load(argv[2]), static_cast<uint32_t>(std::atol(argv[3])), std::atoi(argv[4]), ts);
    for (size_t q = 0; q < ts.size(); ++q)
      std::printf("T=%u%s %.1f ns/step  x%.2f of the first  hash %016" PRIx64 "\n", ts[q], ts[q] ? "" : " (dem_step)",
                  t.best[q], t.best[0] / t.best[q], t.hash[q]);
    std::printf("%s\n", t.differ ? "HASHES DIFFER" : "hashes equal");
    return t.differ ? 1 : 0;
  }
  std::fprintf(stderr, "usage: cg_step prep DIR [1e5|1e6] | run SNAP N [joined] | time SNAP N REPS | threads SNAP N REPS T...\n");
  return 2;
}
