// analyze_events.h - slip events of `demsim analyze`: threshold rule with hysteresis,
// merging of close events, minimum duration.
//
// Header-only (pure functions on in-memory vectors) so that host_tests can use it
// without linking demsim's objects.
#ifndef DEMSIM_ANALYZE_EVENTS_H
#define DEMSIM_ANALYZE_EVENTS_H

#include <cstddef>
#include <vector>

#include "analyze_rate.h"

namespace demsim {
namespace analyze {

struct EventRules {
  double on_rate = 0.0;       // an event must exceed this rate somewhere
  double off_rate = 0.0;      // and lasts while the rate stays above this one (<= on_rate)
  double merge_gap = 0.0;     // events whose gap (next start - end) is < merge_gap merge
  double min_duration = 0.0;  // shorter events (after merging) are dropped
};

struct Event {
  size_t first = 0, last = 0;  // its intervals, first..last inclusive
  double start = 0.0;          // t0 of the first interval
  double end = 0.0;            // t1 of the last interval
  double energy = 0.0;         // integral of the rate over the event (total, baseline included)
  double excess = 0.0;         // integral of (rate - off_rate): the part above the end threshold
  double peak_rate = 0.0;      // largest interval rate
  double t_peak = 0.0;         // t1 of that interval (the row that reports it); first if tied
  bool truncated = false;      // touches the start or the end of the window
  double duration() const { return end - start; }
};

// Fills the derived fields of e from its interval range.
inline void measure_event(const std::vector<Interval>& iv, const EventRules& rules, Event& e) {
  e.start = iv[e.first].t0;
  e.end = iv[e.last].t1;
  e.energy = e.excess = 0.0;
  e.peak_rate = iv[e.first].rate;
  e.t_peak = iv[e.first].t1;
  for (size_t k = e.first; k <= e.last; ++k) {
    e.energy += iv[k].rate * iv[k].dt();
    e.excess += (iv[k].rate - rules.off_rate) * iv[k].dt();
    if (iv[k].rate > e.peak_rate) {
      e.peak_rate = iv[k].rate;
      e.t_peak = iv[k].t1;
    }
  }
  e.truncated = e.first == 0 || e.last + 1 == iv.size();
}

// An event is a maximal run of consecutive intervals with rate > off_rate that holds at
// least one interval with rate > on_rate. Defined on whole runs (not "from the crossing
// of on_rate"), the start and the end are found by the same rule, so the rising and the
// falling flank both belong to the event. Then events closer than merge_gap merge (the
// intervals between them join the event), then events shorter than min_duration go.
inline std::vector<Event> detect_events(const std::vector<Interval>& iv, const EventRules& rules) {
  std::vector<Event> runs;
  for (size_t k = 0; k < iv.size();) {
    if (!(iv[k].rate > rules.off_rate)) {
      ++k;
      continue;
    }
    Event e;
    e.first = k;
    bool fires = false;
    while (k < iv.size() && iv[k].rate > rules.off_rate) {
      fires = fires || iv[k].rate > rules.on_rate;
      ++k;
    }
    e.last = k - 1;
    if (fires) runs.push_back(e);
  }
  std::vector<Event> merged;
  for (const Event& e : runs) {
    if (!merged.empty() && iv[e.first].t0 - iv[merged.back().last].t1 < rules.merge_gap) {
      merged.back().last = e.last;
    } else {
      merged.push_back(e);
    }
  }
  std::vector<Event> out;
  for (Event& e : merged) {
    measure_event(iv, rules, e);
    if (e.duration() >= rules.min_duration) out.push_back(e);
  }
  return out;
}

}  // namespace analyze
}  // namespace demsim

#endif
