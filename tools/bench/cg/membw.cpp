// membw.cpp - this machine's read bandwidth and compute on one and on two cores, the
// ceilings of dem_step_parallel's speed-up (docs/performance.md "Threads"):
//   g++ -O2 -pthread tools/bench/cg/membw.cpp -o build/membw && build/membw
// A sum over a 512 MB array split between T threads (GB/s read), and a chain of
// dependent multiply-adds per thread (the time for T times the work: 2.0x is perfect).
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

int main() {
  const size_t n = size_t(1) << 26;  // 64 Mi doubles
  std::vector<double> a(n, 1.0);
  for (int rep = 0; rep < 3; ++rep) {
    for (int t : {1, 2}) {
      std::vector<double> part(t);
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<std::thread> th;
      for (int k = 0; k < t; ++k)
        th.emplace_back([&, k] {
          double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
          for (size_t i = n * k / t, e = n * (k + 1) / t; i < e; i += 4) {
            s0 += a[i];
            s1 += a[i + 1];
            s2 += a[i + 2];
            s3 += a[i + 3];
          }
          part[k] = s0 + s1 + s2 + s3;
        });
      for (auto& x : th) x.join();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("read, %d thread%s: %5.1f GB/s (sum %.0f)\n", t, t > 1 ? "s" : " ", n * 8 / s / 1e9, part[0]);
    }
    for (int t : {1, 2}) {
      std::vector<double> out(t);
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<std::thread> th;
      for (int k = 0; k < t; ++k)
        th.emplace_back([&, k] {
          double x = 1.0 + k, y = 1.0;
          for (long i = 0; i < 200000000L; ++i) {
            x = x * 0.999999 + 1e-9;
            y = y * 0.999998 + 1e-9;
          }
          out[k] = x + y;
        });
      for (auto& x : th) x.join();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("compute, %d thread%s: %.2f s for %d times the work (%.3f)\n", t, t > 1 ? "s" : " ", s, t, out[0]);
    }
  }
  return 0;
}
