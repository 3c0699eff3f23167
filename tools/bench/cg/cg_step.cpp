// cg_step.cpp - instruction counts (callgrind) and min-of-N timings of dem_step on the
// benchmark packings, outside Google Benchmark (tools/bench/cg/README.md).
//   cg_step prep DIR [1e5]        prepare the cases (bench_prep), save DIR/<case>.snap
//   cg_step run SNAP N            load, N steps in run_steps(), print the state hash
//                                 (callgrind: --toggle-collect=run_steps)
//   cg_step time SNAP N REPS      load, REPS times: copy, time N steps; min ns/step
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "../bench_prep.h"
#include "dem.h"

using dem_bench::CaseDef;
using dem_bench::Route;

static dem_world_storage g_mem, g_base;

__attribute__((noinline)) uint64_t run_steps(dem_world* w, uint32_t n) {
  uint64_t h = 0;
  for (uint32_t k = 0; k < n; ++k) {
    if (dem_step(w, 1, nullptr) != DEM_OK) { std::fprintf(stderr, "step failed\n"); std::exit(1); }
  }
  dem_state_hash(w, &h);
  return h;
}

static dem_world* load(const char* path, void* mem) {
  FILE* f = std::fopen(path, "rb");
  if (!f) { std::perror(path); std::exit(1); }
  std::vector<char> buf;
  char tmp[1 << 16];
  size_t got;
  while ((got = std::fread(tmp, 1, sizeof tmp, f)) > 0) buf.insert(buf.end(), tmp, tmp + got);
  std::fclose(f);
  dem_world* w = nullptr;
  if (dem_snapshot_load(mem, sizeof(dem_world_storage), buf.data(), buf.size(), &w) != DEM_OK) {
    std::fprintf(stderr, "load %s failed\n", path);
    std::exit(1);
  }
  return w;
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
    for (const CaseDef& c : cases) {
      dem_bench::Prepared p(c);
      if (!p.error().empty()) { std::fprintf(stderr, "%s: %s\n", c.name.c_str(), p.error().c_str()); return 1; }
      dem_world* w = p.copy_to(&g_mem);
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
    }
    return 0;
  }
  if (argc >= 4 && !std::strcmp(argv[1], "run")) {
    dem_world* w = load(argv[2], &g_mem);
    const uint32_t n = static_cast<uint32_t>(std::atol(argv[3]));
    std::printf("%016" PRIx64 "\n", run_steps(w, n));
    return 0;
  }
  if (argc >= 5 && !std::strcmp(argv[1], "time")) {
    dem_world* w0 = load(argv[2], &g_base);
    (void)w0;
    const uint32_t n = static_cast<uint32_t>(std::atol(argv[3]));
    const int reps = std::atoi(argv[4]);
    double best = 1e300;
    uint64_t h = 0;
    for (int r = 0; r < reps; ++r) {
      std::memcpy(&g_mem, &g_base, sizeof g_mem);
      dem_world* w = reinterpret_cast<dem_world*>(reinterpret_cast<char*>(&g_mem) +
                                                  (reinterpret_cast<char*>(w0) - reinterpret_cast<char*>(&g_base)));
      const auto t0 = std::chrono::steady_clock::now();
      h = run_steps(w, n);
      const auto t1 = std::chrono::steady_clock::now();
      best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
    }
    std::printf("%.1f ns/step  hash %016" PRIx64 "\n", best, h);
    return 0;
  }
  std::fprintf(stderr, "usage: cg_step prep DIR | run SNAP N | time SNAP N REPS\n");
  return 2;
}
