// bench_prep.cpp - see bench_prep.h.
#include "bench_prep.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace dem_bench {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRsaFraction = 0.455;   // RSA, 1000 failures, large box (measured)
constexpr double kTargetFraction = 0.94; // the paper's 14 x 14 box for 60 discs
constexpr uint32_t kChunk = 100;         // steps per dem_step call during preparation
constexpr uint64_t kMaxPrepSteps = 5000000;

double now_s() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

std::string status_error(const char* what, dem_status st) {
  return std::string(what) + ": " + dem_status_str(st);
}

// Step until warmup steps into the shear phase, timing each phase.
std::string run_protocol(dem_world* w, uint32_t warmup, PrepInfo* info) {
  uint64_t steps = 0;
  dem_stats s{};
  dem_get_stats(w, &s);
  uint64_t step0 = s.step;
  int phase = dem_world_phase(w);
  double t_phase = now_s();
  uint64_t s_phase = step0;
  auto close_phase = [&](int ph, uint64_t step_now) {
    double dt = now_s() - t_phase;
    uint64_t ds = step_now - s_phase;
    if (ph == DEM_PHASE_COMPACT) { info->seconds_compact += dt; info->steps_compact += ds; }
    if (ph == DEM_PHASE_REST) { info->seconds_rest += dt; info->steps_rest += ds; }
    if (ph == DEM_PHASE_SHEAR) { info->seconds_warmup += dt; info->steps_warmup += ds; }
    t_phase = now_s();
    s_phase = step_now;
  };
  for (;;) {
    const uint64_t cur = step0 + steps;
    const int ph = dem_world_phase(w);
    if (ph != phase) {
      // The phase changed inside the last chunk, at dem_phase_start_step (the time of
      // the chunk is charged to the old phase).
      uint64_t boundary = dem_phase_start_step(w);
      if (boundary < s_phase || boundary > cur) boundary = cur;
      close_phase(phase, boundary);
      s_phase = boundary;
      phase = ph;
    }
    if (ph == DEM_PHASE_SHEAR && cur - dem_phase_start_step(w) >= warmup) {
      close_phase(phase, cur);
      return "";
    }
    if (ph == DEM_PHASE_IDLE) return "protocol not running";
    if (steps >= kMaxPrepSteps) return "preparation did not reach the shear phase";
    uint32_t n = kChunk;
    if (ph == DEM_PHASE_SHEAR) {
      uint64_t left = warmup - (cur - dem_phase_start_step(w));
      if (left < n) n = static_cast<uint32_t>(left);
    }
    uint32_t done = 0;
    dem_status st = dem_step(w, n, &done);
    steps += done;
    if (st != DEM_OK) return status_error("dem_step during preparation", st);
  }
}


// Geometry of the scaled route (README.md): RSA at about 0.455 area fraction in
// box0 x box0, compaction to box1 x box1 (0.94).
struct Scaled {
  double box0, box1;
};
Scaled scaled_box(uint32_t n) {
  Scaled g;
  g.box0 = std::sqrt(n * kPi / kRsaFraction);
  g.box1 = g.box0 * std::sqrt(kRsaFraction / kTargetFraction);
  return g;
}

// Build a world in mem along the paper's or the scaled route and step it until
// `warmup` steps into the shear phase. For the scaled periodic route the box is
// [0, box1 / tiles] x [0, box0^2 / box1] (the area of box0 x box0 when tiles = 1) and
// the RSA stops at DEM_MAX_DISCS / tiles discs.
std::string build_route(void* mem, size_t bytes, const dem_capacities& caps, const CaseDef& def, uint32_t tiles,
                        uint32_t warmup, dem_world** out, PrepInfo* info) {
  dem_params p = dem_default_params();
  dem_rsa_def rsa = dem_default_rsa_def();
  dem_protocol_def q = dem_default_protocol_def();
  rsa.max_discs = caps.max_discs / tiles;
  if (def.skin >= 0) p.skin = def.skin;
  p.number = def.number;
  q.rest_max_time = def.rest_max_time;
  if (def.route != Route::kPaper) {
    const Scaled g = scaled_box(def.target_discs);
    p.periodic_x = def.periodic_x;
    if (def.periodic_x) {
      // Only the horizontal walls move; the period is already the final width.
      p.box_left = 0; p.box_right = g.box1 / tiles;
      p.box_bottom = 0; p.box_top = g.box0 * g.box0 / g.box1;
    } else {
      p.box_left = 0; p.box_right = g.box0;
      p.box_bottom = 0; p.box_top = g.box0;
    }
    q.compact_speed = def.compact_speed;
    q.target_width = def.periodic_x ? p.box_right - p.box_left : g.box1;
    q.target_height = g.box1;
  }
  dem_status st = dem_world_init_caps(mem, bytes, &p, &caps, out);
  if (st != DEM_OK) return status_error("dem_world_init_caps", st);
  const double t = now_s();
  uint32_t added = 0;
  st = dem_fill_rsa(*out, &rsa, &added);
  info->seconds_rsa += now_s() - t;
  if (st != DEM_OK) return status_error("dem_fill_rsa", st);
  if (added == 0) return "dem_fill_rsa added no discs";
  st = dem_protocol_start(*out, &q);
  if (st != DEM_OK) return status_error("dem_protocol_start", st);
  return run_protocol(*out, warmup, info);
}

// Copy `tiles` side-by-side images of the periodic strip `src` into a new periodic
// world in mem (velocities kept, contact histories lost), then rest and shear it.
std::string build_tiled(void* mem, size_t bytes, const dem_capacities& caps, const dem_world* src,
                        const CaseDef& def, dem_world** out, PrepInfo* info) {
  dem_params p;
  dem_world_get_params(src, &p);
  dem_wall_state wb, wt;
  dem_get_wall(src, DEM_WALL_BOTTOM, &wb);
  dem_get_wall(src, DEM_WALL_TOP, &wt);
  const double w0 = p.box_right - p.box_left;
  p.box_right = p.box_left + w0 * def.tiles;
  p.box_bottom = wb.position;
  p.box_top = wt.position;
  dem_status st = dem_world_init_caps(mem, bytes, &p, &caps, out);
  if (st != DEM_OK) return status_error("dem_world_init_caps (tiled)", st);
  const double t = now_s();
  const uint32_t n = dem_disc_count(src);
  dem_disc_state s;
  for (uint32_t k = 0; k < def.tiles; ++k) {
    for (uint32_t i = 0; i < n; ++i) {
      dem_get_disc(src, i, &s);
      dem_disc_def d = dem_default_disc_def();
      d.x = s.x + k * w0;
      if (!(d.x < p.box_right)) d.x = p.box_left;  // rounding at the seam
      d.y = s.y; d.theta = s.theta;
      d.vx = s.vx; d.vy = s.vy; d.omega = s.omega;
      d.r = s.r; d.m = s.m; d.inertia = s.inertia;
      st = dem_add_disc(*out, &d, nullptr);
      if (st != DEM_OK) return status_error("dem_add_disc (tiled)", st);
    }
  }
  info->seconds_tile = now_s() - t;
  dem_protocol_def q = dem_default_protocol_def();
  q.target_width = p.box_right - p.box_left;
  q.target_height = p.box_top - p.box_bottom;  // already there: compaction is a no-op
  q.compact_speed = def.compact_speed;
  q.rest_max_time = def.rest_max_time;
  st = dem_protocol_start(*out, &q);
  if (st != DEM_OK) return status_error("dem_protocol_start (tiled)", st);
  return run_protocol(*out, def.warmup_steps, info);
}

// The lattice of tools/lammps_compare/speed.py: cols x rows unit discs, spacing 1.98
// along x (overlap 0.02), the rows spaced so that the bottom and top rows press on the
// walls with overlap 0.01, jittered by +-0.005 (a fixed generator); x periodic with
// period 1.98 cols, a square box. Shear at U = 5 from the first step (no compaction, no
// rest).
std::string build_lattice(void* mem, size_t bytes, const dem_capacities& caps, const CaseDef& def, dem_world** out,
                          PrepInfo* info) {
  // Rows 1.72 apart (every disc touching its six neighbours) in a square: rows = cols
  // 2 / sqrt(3), cols rows = target_discs.
  const uint32_t cols = static_cast<uint32_t>(std::lround(std::sqrt(double(def.target_discs) * std::sqrt(3.0) / 2.0)));
  const uint32_t rows = static_cast<uint32_t>(std::lround(cols * 2.0 / std::sqrt(3.0)));
  const double sp = 1.98, r = 1.0, W = sp * cols, y0 = r - 0.01, dy = (W - 2 * y0) / (rows - 1);
  dem_params p = dem_default_params();
  if (def.skin >= 0) p.skin = def.skin;
  p.number = def.number;
  p.periodic_x = 1;
  p.box_left = 0;
  p.box_right = W;
  p.box_bottom = 0;
  p.box_top = W;
  dem_status st = dem_world_init_caps(mem, bytes, &p, &caps, out);
  if (st != DEM_OK) return status_error("dem_world_init_caps (lattice)", st);
  const double t = now_s();
  uint64_t g = 7;  // splitmix64: the jitter, the same on every machine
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
      st = dem_add_disc(*out, &d, nullptr);
      if (st != DEM_OK) return status_error("dem_add_disc (lattice)", st);
    }
  }
  info->seconds_rsa = now_s() - t;
  dem_protocol_def q = dem_default_protocol_def();
  q.target_width = W;
  q.target_height = W;
  q.rest_max_time = 0.0;
  st = dem_protocol_start(*out, &q);
  if (st != DEM_OK) return status_error("dem_protocol_start (lattice)", st);
  return run_protocol(*out, def.warmup_steps, info);
}

}  // namespace

void* aligned_block(size_t bytes) {
  void* m = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
  if (!m) {
    std::fprintf(stderr, "cannot allocate %zu bytes\n", bytes);
    std::exit(1);
  }
  return m;
}

Prepared::Prepared(const CaseDef& def) : def_(def) {
  caps_ = dem_default_capacities(def.max_discs ? def.max_discs : DEM_MAX_DISCS);
  if (!def.max_discs) caps_ = dem_capacities{DEM_MAX_DISCS, DEM_MAX_PAIRS, DEM_MAX_CELLS};
  bytes_ = dem_world_bytes(&caps_);
  mem_.reset(static_cast<unsigned char*>(aligned_block(bytes_)));
  const double t0 = now_s();
  if (def.route == Route::kTiled) {
    // The strip stops as soon as it reaches the shear phase; the tiled world rests
    // again (the histories are lost in the copy) and then shears.
    std::unique_ptr<unsigned char, Free> strip_mem(static_cast<unsigned char*>(aligned_block(bytes_)));
    dem_world* strip = nullptr;
    error_ = build_route(strip_mem.get(), bytes_, caps_, def, def.tiles, 0, &strip, &info_);
    if (!error_.empty()) return;
    dem_get_stats(strip, &info_.strip_stats);
    info_.strip_discs = info_.strip_stats.n_discs;
    error_ = build_tiled(mem_.get(), bytes_, caps_, strip, def, &world_, &info_);
  } else if (def.route == Route::kLattice) {
    error_ = build_lattice(mem_.get(), bytes_, caps_, def, &world_, &info_);
  } else {
    error_ = build_route(mem_.get(), bytes_, caps_, def, 1, def.warmup_steps, &world_, &info_);
  }
  if (!error_.empty()) return;

  dem_get_stats(world_, &info_.final_stats);
  info_.n_discs = info_.final_stats.n_discs;
  info_.rebuilds = info_.final_stats.n_rebuilds + info_.strip_stats.n_rebuilds;
  dem_wall_state wb, wt, wl, wr;
  dem_get_wall(world_, DEM_WALL_BOTTOM, &wb);
  dem_get_wall(world_, DEM_WALL_TOP, &wt);
  dem_get_wall(world_, DEM_WALL_LEFT, &wl);
  dem_get_wall(world_, DEM_WALL_RIGHT, &wr);
  dem_params pp;
  dem_world_get_params(world_, &pp);
  info_.box_width = pp.periodic_x ? (pp.box_right - pp.box_left) : (wr.position - wl.position);
  info_.box_height = wt.position - wb.position;
  info_.nominal_fraction = info_.n_discs * kPi / (info_.box_width * info_.box_height);
  info_.seconds_total = now_s() - t0;
}

dem_world* Prepared::copy_to(void* mem) const {
  const size_t offset = reinterpret_cast<const unsigned char*>(world_) -
                        reinterpret_cast<const unsigned char*>(mem_.get());
  std::memcpy(mem, mem_.get(), offset + bytes_);
  return reinterpret_cast<dem_world*>(static_cast<unsigned char*>(mem) + offset);
}

std::string describe(const CaseDef& def, const PrepInfo& in) {
  char buf[1024];
  const dem_stats& s = in.final_stats;
  std::snprintf(buf, sizeof buf,
                "prep %-22s n=%u box %.2f x %.2f (nominal fraction %.3f); %.2f s total: "
                "rsa %.2f s, tiling %.2f s (strip of %u discs, warnings 0x%x), compact %llu steps %.2f s, rest %llu steps "
                "%.2f s, shear warm-up %llu steps %.2f s; %llu rebuilds; contacts/disc %.3f, "
                "wall contacts %u, pairs/disc %.3f, sliding %u, KE %.17g, max speed %.3g, "
                "warnings 0x%x (first at step %llu)",
                def.name.c_str(), in.n_discs, in.box_width, in.box_height, in.nominal_fraction,
                in.seconds_total, in.seconds_rsa, in.seconds_tile, in.strip_discs,
                in.strip_stats.warnings, (unsigned long long)in.steps_compact, in.seconds_compact,
                (unsigned long long)in.steps_rest, in.seconds_rest,
                (unsigned long long)in.steps_warmup, in.seconds_warmup,
                (unsigned long long)in.rebuilds,
                in.n_discs ? double(s.n_contacts) / in.n_discs : 0.0, s.n_wall_contacts,
                in.n_discs ? double(s.n_pairs) / in.n_discs : 0.0, s.n_sliding,
                s.kinetic_energy, s.max_speed, s.warnings,
                (unsigned long long)s.first_warning_step);
  return buf;
}

}  // namespace dem_bench
