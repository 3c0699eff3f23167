// ab_dl LIB_A LIB_B SNAP STEPS ROUNDS: two builds of libdem.so in one process, stepped in
// turns on the same snapshot, for an A/B that this VM's phases cannot tilt.
//
// ab.sh alternates two processes a few seconds apart; this VM's speed moves by up to 2x
// within minutes (docs/performance.md), so its minimums can come from different phases.
// Here each library gets its own world from SNAP (dlopen with RTLD_LOCAL: two copies of
// every dem_ symbol side by side), one untimed step builds both near-pair lists, and each
// round times dem_step(w, STEPS) of A and of B back to back (A B, then B A next round), so
// the two times of a round are milliseconds apart. Prints the minimum of each, the median
// of the rounds' B/A ratios, and both state hashes at the end (the same when the builds
// claim the same bits: both worlds took the same steps).
//
// LIB@FUNCTION steps that library with FUNCTION, which has dem_step's signature
// (dem_step_joined): `ab_dl L L@dem_step_joined ...` compares the two steppers of one build.
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dem.h"

namespace {

struct Lib {
  decltype(&dem_snapshot_capacities) caps;
  decltype(&dem_world_bytes) bytes;
  decltype(&dem_snapshot_load_caps) load;
  decltype(&dem_step) step;
  decltype(&dem_state_hash) hash;
  dem_world* w = nullptr;
};

template <class F>
void sym(void* h, const char* name, F* out) {
  void* p = dlsym(h, name);
  if (!p) {
    std::fprintf(stderr, "ab_dl: %s: %s\n", name, dlerror());
    std::exit(2);
  }
  *out = reinterpret_cast<F>(p);
}

Lib open_lib(const char* spec, const std::vector<char>& snap) {
  const std::string s = spec;
  const size_t at = s.rfind('@');
  const std::string path = at == std::string::npos ? s : s.substr(0, at);
  const std::string fn = at == std::string::npos ? "dem_step" : s.substr(at + 1);
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    std::fprintf(stderr, "ab_dl: %s\n", dlerror());
    std::exit(2);
  }
  Lib l;
  sym(h, "dem_snapshot_capacities", &l.caps);
  sym(h, "dem_world_bytes", &l.bytes);
  sym(h, "dem_snapshot_load_caps", &l.load);
  sym(h, fn.c_str(), &l.step);
  sym(h, "dem_state_hash", &l.hash);
  dem_capacities saved{}, needed{};
  if (l.caps(snap.data(), snap.size(), &saved, &needed) != DEM_OK) {
    std::fprintf(stderr, "ab_dl: not a snapshot\n");
    std::exit(2);
  }
  const size_t n = l.bytes(&saved);
  void* mem = std::aligned_alloc(64, (n + 63) / 64 * 64);
  if (!mem || l.load(mem, n, &saved, snap.data(), snap.size(), &l.w) != DEM_OK) {
    std::fprintf(stderr, "ab_dl: %s: the snapshot does not load\n", path.c_str());
    std::exit(2);
  }
  return l;
}

double time_steps(Lib& l, uint32_t n) {
  const auto t0 = std::chrono::steady_clock::now();
  if (l.step(l.w, n, nullptr) != DEM_OK) {
    std::fprintf(stderr, "ab_dl: a step failed\n");
    std::exit(1);
  }
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: ab_dl LIB_A LIB_B SNAP STEPS ROUNDS\n");
    return 2;
  }
  FILE* f = std::fopen(argv[3], "rb");
  if (!f) {
    std::perror(argv[3]);
    return 2;
  }
  std::vector<char> snap;
  char buf[1 << 16];
  for (size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) snap.insert(snap.end(), buf, buf + got);
  std::fclose(f);
  const uint32_t steps = static_cast<uint32_t>(std::strtoul(argv[4], nullptr, 10));
  const int rounds = std::atoi(argv[5]);
  if (steps == 0 || rounds <= 0) {
    std::fprintf(stderr, "ab_dl: STEPS and ROUNDS must be positive\n");
    return 2;
  }
  Lib a = open_lib(argv[1], snap), b = open_lib(argv[2], snap);
  time_steps(a, 1);  // the first step builds the list (a snapshot holds none)
  time_steps(b, 1);
  double ma = 1e300, mb = 1e300;
  std::vector<double> ratio;
  for (int r = 0; r < rounds; ++r) {
    double ta, tb;
    if (r % 2 == 0) {
      ta = time_steps(a, steps);
      tb = time_steps(b, steps);
    } else {
      tb = time_steps(b, steps);
      ta = time_steps(a, steps);
    }
    ma = std::min(ma, ta);
    mb = std::min(mb, tb);
    ratio.push_back(tb / ta);
  }
  std::sort(ratio.begin(), ratio.end());
  const double med = ratio[ratio.size() / 2];
  uint64_t ha = 0, hb = 0;
  a.hash(a.w, &ha);
  b.hash(b.w, &hb);
  std::printf("A min %.1f ns/step, B min %.1f ns/step (%+.1f%%); B/A per round: median %+.1f%%, range %+.1f%% .. %+.1f%%; "
              "hashes %016" PRIx64 " %016" PRIx64 "%s\n",
              ma, mb, 100 * (mb - ma) / ma, 100 * (med - 1), 100 * (ratio.front() - 1), 100 * (ratio.back() - 1), ha,
              hb, ha == hb ? " (equal)" : " (differ)");
  return 0;
}
