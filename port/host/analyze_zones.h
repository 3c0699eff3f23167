// analyze_zones.h - where an event dissipates, from the contacts file of the same run:
// the hottest contact and the number of separate dissipating zones.
//
// Header-only (pure functions on in-memory data) so that host_tests can use it without
// linking demsim's objects.
#ifndef DEMSIM_ANALYZE_ZONES_H
#define DEMSIM_ANALYZE_ZONES_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <numeric>
#include <vector>

#include "analyze_events.h"
#include "analyze_rate.h"

namespace demsim {
namespace analyze {

// One row of the contacts file: dissipation is the plastic work of the contact over the
// interval since the previous block of the file (demsim run resets it after each block).
struct ContactSample {
  double t = 0.0;
  uint32_t i = 0, j = 0;
  bool wall = false;  // j is a wall index, not a disc
  double cx = 0.0, cy = 0.0;
  double dissipation = 0.0;
};

struct ZoneRules {
  double share = 0.05;    // a contact is "hot" when it dissipated > share x the event's total
  double distance = 4.0;  // hot contacts closer than this (<=) are in one zone (single linkage)
  double period_x = 0.0;  // > 0: x is periodic with this period (minimum image)
};

struct EventZones {
  size_t n_blocks = 0;         // contacts blocks inside the event
  double contact_energy = 0.0; // sum of the dissipation of its contacts over those blocks
  bool have_hot = false;       // false: no block, or no dissipation (the hot_* are then nan)
  uint32_t hot_i = 0, hot_j = 0;
  bool hot_wall = false;
  double hot_x = 0.0, hot_y = 0.0;  // where it dissipated most (its block of largest share)
  double hot_share = 0.0;           // its dissipation / contact_energy
  size_t n_hot = 0;                 // contacts above the share
  size_t n_zones = 0;               // single-linkage clusters of those
};

// Single-linkage clusters of points: the connected components of the graph "distance <=
// d". Few points (each hot contact holds more than `share` of the energy, so fewer than
// 1/share of them), so the quadratic pass is fine.
inline size_t count_clusters(const std::vector<double>& x, const std::vector<double>& y, double d,
                             double period_x) {
  const size_t n = x.size();
  std::vector<size_t> parent(n);
  std::iota(parent.begin(), parent.end(), size_t{0});
  auto root = [&](size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  size_t clusters = n;
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 1; b < n; ++b) {
      double dx = x[b] - x[a];
      if (period_x > 0.0) dx -= period_x * std::round(dx / period_x);
      const double dy = y[b] - y[a];
      if (std::sqrt(dx * dx + dy * dy) > d) continue;
      const size_t ra = root(a), rb = root(b);
      if (ra != rb) {
        parent[rb] = ra;
        --clusters;
      }
    }
  }
  return clusters;
}

// Collects, per event, each contact's dissipation over the contacts blocks whose time
// lies in (start, end] (a block at time t covers the interval that ends at t). Contacts
// are told apart by (i, j, kind): a pair that opens and closes again within an event
// counts as one contact. Rows may come one by one (a contacts file is large).
class ZoneAccumulator {
 public:
  explicit ZoneAccumulator(const std::vector<Event>& events) : events_(events), acc_(events.size()),
                                                               blocks_(events.size(), 0),
                                                               last_t_(events.size(), nan()) {}

  void add(const ContactSample& c) {
    // Events are sorted and disjoint: the last one starting before c.t is the only candidate.
    auto it = std::lower_bound(events_.begin(), events_.end(), c.t,
                               [](const Event& e, double t) { return e.start < t; });
    if (it == events_.begin()) return;
    const size_t k = static_cast<size_t>(it - events_.begin()) - 1;
    if (!(c.t > events_[k].start && c.t <= events_[k].end)) return;
    if (!(c.t == last_t_[k])) {
      ++blocks_[k];
      last_t_[k] = c.t;
    }
    const uint64_t key = (uint64_t{c.i} << 33) | (uint64_t{c.j} << 1) | (c.wall ? 1u : 0u);
    PerContact& p = acc_[k][key];
    p.total += c.dissipation;
    if (c.dissipation > p.best) {
      p.best = c.dissipation;
      p.x = c.cx;
      p.y = c.cy;
    }
  }

  std::vector<EventZones> finish(const ZoneRules& rules) const {
    std::vector<EventZones> out(events_.size());
    for (size_t k = 0; k < events_.size(); ++k) {
      EventZones& z = out[k];
      z.n_blocks = blocks_[k];
      for (const auto& kv : acc_[k]) z.contact_energy += kv.second.total;
      if (!(z.contact_energy > 0.0)) continue;
      const PerContact* hot = nullptr;
      uint64_t hot_key = 0;
      std::vector<double> xs, ys;
      for (const auto& kv : acc_[k]) {  // key order: ties go to the smallest (i, j, kind)
        const PerContact& p = kv.second;
        if (!hot || p.total > hot->total) {
          hot = &p;
          hot_key = kv.first;
        }
        if (p.total > rules.share * z.contact_energy) {
          xs.push_back(p.x);
          ys.push_back(p.y);
        }
      }
      z.have_hot = true;
      z.hot_i = static_cast<uint32_t>(hot_key >> 33);
      z.hot_j = static_cast<uint32_t>((hot_key >> 1) & 0xffffffffu);
      z.hot_wall = (hot_key & 1u) != 0;
      z.hot_x = hot->x;
      z.hot_y = hot->y;
      z.hot_share = hot->total / z.contact_energy;
      z.n_hot = xs.size();
      z.n_zones = count_clusters(xs, ys, rules.distance, rules.period_x);
    }
    return out;
  }

 private:
  struct PerContact {
    double total = 0.0;
    double best = -1.0;  // largest single-block dissipation so far (its place is x, y)
    double x = 0.0, y = 0.0;
  };
  std::vector<Event> events_;
  std::vector<std::map<uint64_t, PerContact>> acc_;
  std::vector<size_t> blocks_;
  std::vector<double> last_t_;
};

}  // namespace analyze
}  // namespace demsim

#endif
