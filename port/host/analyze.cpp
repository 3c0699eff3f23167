// analyze.cpp - `demsim analyze`: its keys, the order of the analysis, its CSV output.
#include "analyze.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

#include "analyze_events.h"
#include "analyze_input.h"
#include "analyze_rate.h"
#include "analyze_regime.h"
#include "analyze_stats.h"
#include "analyze_zones.h"
#include "errors.h"
#include "numfmt.h"

namespace demsim {

const char* const kAnalyzeSummaryHeader =
    "n_rows,t_start,t_end,duration,energy,mean_rate,median_rate,cv_rate,ref_rate,"
    "quiet_threshold,quiet_fraction,on_rate,off_rate,n_events,n_complete,"
    "event_time_fraction,event_energy_fraction,emin,n_b,b_value,b_error,b_error_shi_bolt,"
    "beta,n_waits,mean_wait,std_wait,cv_wait,n_multizone,mean_hot_share,"
    "window_cv,n_quiet,mean_quiet,longest_quiet,wall_share,jam_time,"
    "n_drops,mean_drop,max_drop,drop_beta,mean_recurrence,cv_recurrence";

const char* const kAnalyzeDropsHeader = "drop,start,end,duration,mu_before,mu_after,size,recurrence";

const char* const kAnalyzeEventsHeader =
    "event,start,end,duration,energy,excess,peak_rate,t_peak,truncated,n_blocks,"
    "contact_energy,hot_i,hot_j,hot_wall,hot_x,hot_y,hot_share,n_hot,n_zones";

namespace {

using namespace analyze;

struct Options {
  std::string series;
  std::string contacts;     // "" : no contacts analysis
  std::string events_file;  // "" : no catalogue file
  bool print_events = false;  // output=events: the catalogue on stdout instead of the summary
  bool print_drops = false;   // output=drops: the catalogue of mu drops
  double window = 0.5;        // window_cv's windows
  double drop_min = 0.005;    // smallest mu drop catalogued
  double jam_speed = 0.01;    // jammed: max_speed below jam_speed x |U| ...
  double jam_min = 2.0;       // ... to the end of the window, for at least jam_min
  RowSelection rows;
  RefRule ref = RefRule::Mean;
  double ref_fixed = 0.0;
  double quiet = 0.1;
  double event_on = 2.0;
  double event_off = 1.0;
  double merge_gap = 0.0;
  double min_duration = 0.0;
  bool size_excess = false;  // size=excess: the b-value of excess instead of energy
  bool emin_given = false;
  double emin = 0.0;
  ZoneRules zones;
  bool period_given = false;
};

// ---- keys ---------------------------------------------------------------------------------

// Parses v into o; returns "" or the reason it is bad.
using KeyParser = std::string (*)(Options& o, std::string_view v);

struct AnalyzeKey {
  const char* name;
  const char* def;  // as shown by help
  const char* meaning;
  KeyParser parse;
};

std::string real_at_least(std::string_view v, double min, bool open, double& out) {
  double x = 0.0;
  if (const char* why = parse_real(v, x)) return why;
  if (open ? !(x > min) : !(x >= min)) {
    return std::string(open ? "must be > " : "must be >= ") + format_double(min);
  }
  out = x;
  return "";
}

// A finite time, or the defaults as help shows them (-inf, inf: no bound).
std::string time_bound(std::string_view v, double& out) {
  if (v == "-inf" || v == "inf") {
    out = v == "inf" ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    return "";
  }
  const char* why = parse_real(v, out);
  return why ? why : "";
}

std::string path_value(std::string_view v, std::string& out) {
  if (v.empty()) return "empty file name";
  out.assign(v);
  return "";
}

const std::vector<AnalyzeKey>& analyze_keys() {
  static const std::vector<AnalyzeKey> keys = {
      {"contacts", "FILE", "contacts file of the same run: where each event dissipates",
       [](Options& o, std::string_view v) { return path_value(v, o.contacts); }},
      {"output", "summary", "summary|events|drops: one summary row, one row per event, or per mu drop",
       [](Options& o, std::string_view v) -> std::string {
         if (v != "summary" && v != "events" && v != "drops") return "not summary, events or drops";
         o.print_events = v == "events";
         o.print_drops = v == "drops";
         return "";
       }},
      {"signal", "friction_rate", "friction_rate|kinetic_energy|mu|mu_top: the column of the quiet and event statistics",
       [](Options& o, std::string_view v) -> std::string {
         if (v != "friction_rate" && v != "kinetic_energy" && v != "mu" && v != "mu_top")
           return "not friction_rate, kinetic_energy, mu or mu_top";
         o.rows.signal = std::string(v);
         return "";
       }},
      {"drop_signal", "mu", "mu|mu_top: the macroscopic friction whose drops are catalogued",
       [](Options& o, std::string_view v) -> std::string {
         if (v != "mu" && v != "mu_top") return "not mu or mu_top";
         o.rows.drop_signal = std::string(v);
         return "";
       }},
      {"drop_min", "0.005", "smallest drop of mu catalogued (from a peak to the lowest value before a rise of drop_min/2)",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, false, o.drop_min); }},
      {"window", "0.5", "window_cv: coefficient of variation of the signal over windows this long",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, true, o.window); }},
      {"jam_speed", "0.01", "jammed: max_speed below jam_speed x |U| (the sidecar's) to the end ...",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, true, o.jam_speed); }},
      {"jam_min", "2", "... for at least jam_min (jam_time: the start of that stretch)",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, false, o.jam_min); }},
      {"events", "FILE", "also write the event catalogue (output=events columns) to FILE",
       [](Options& o, std::string_view v) { return path_value(v, o.events_file); }},
      {"phase", "shear", "shear|all: the rows of the shear phase only, or every row",
       [](Options& o, std::string_view v) -> std::string {
         if (v != "shear" && v != "all") return "not shear or all";
         o.rows.shear_only = v == "shear";
         return "";
       }},
      {"t_from", "-inf", "use rows with t >= t_from only (e.g. to skip the start of shear)",
       [](Options& o, std::string_view v) { return time_bound(v, o.rows.t_from); }},
      {"t_to", "inf", "use rows with t <= t_to only",
       [](Options& o, std::string_view v) { return time_bound(v, o.rows.t_to); }},
      {"ref", "mean", "reference rate of every threshold: mean|median (time-weighted) or a rate",
       [](Options& o, std::string_view v) -> std::string {
         if (v == "mean") o.ref = RefRule::Mean;
         if (v == "median") o.ref = RefRule::Median;
         if (v == "mean" || v == "median") return "";
         o.ref = RefRule::Fixed;
         const std::string why = real_at_least(v, 0.0, true, o.ref_fixed);
         return why.empty() ? "" : "not mean or median, and as a rate: " + why;
       }},
      {"quiet", "0.1", "quiet: friction_rate <= quiet x ref",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, false, o.quiet); }},
      {"event_on", "2", "an event exceeds event_on x ref somewhere",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, true, o.event_on); }},
      {"event_off", "1", "and lasts while above event_off x ref (<= event_on)",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, false, o.event_off); }},
      {"merge_gap", "0", "events less than this time apart merge into one",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, false, o.merge_gap); }},
      {"min_duration", "0", "events shorter than this (after merging) are dropped",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, false, o.min_duration); }},
      {"size", "energy", "energy|excess: the event size of the b-value",
       [](Options& o, std::string_view v) -> std::string {
         if (v != "energy" && v != "excess") return "not energy or excess";
         o.size_excess = v == "excess";
         return "";
       }},
      {"emin", "min", "completeness: b-value of sizes >= emin (default: the smallest size)",
       [](Options& o, std::string_view v) {
         o.emin_given = true;
         return real_at_least(v, 0.0, true, o.emin);
       }},
      {"zone_share", "0.05", "a hot contact dissipated > zone_share of the event (contacts=)",
       [](Options& o, std::string_view v) -> std::string {
         std::string why = real_at_least(v, 0.0, true, o.zones.share);
         if (why.empty() && !(o.zones.share < 1.0)) why = "must be < 1";
         return why;
       }},
      {"zone_dist", "4", "hot contacts at most this far apart share a zone (single linkage)",
       [](Options& o, std::string_view v) { return real_at_least(v, 0.0, false, o.zones.distance); }},
      {"period_x", "sidecar", "x period for zone distances (default: box1 if FILE.csv.run says periodic_x=1, else 0)",
       [](Options& o, std::string_view v) {
         o.period_given = true;
         return real_at_least(v, 0.0, false, o.zones.period_x);
       }},
  };
  return keys;
}

Options parse_options(const std::vector<std::string>& args) {
  if (args.empty() || args[0].find('=') != std::string::npos) {
    throw UsageError("usage: demsim analyze FILE.csv [contacts=FILE] [key=value ...]");
  }
  Options o;
  o.series = args[0];
  std::vector<bool> given(analyze_keys().size(), false);
  for (size_t a = 1; a < args.size(); ++a) {
    const std::string_view arg = args[a];
    const size_t eq = arg.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      throw UsageError("malformed argument '" + std::string(arg) + "': expected key=value");
    }
    const std::string_view name = arg.substr(0, eq), value = arg.substr(eq + 1);
    size_t k = 0;
    while (k < analyze_keys().size() && name != analyze_keys()[k].name) ++k;
    if (k == analyze_keys().size()) {
      throw UsageError("unknown key '" + std::string(name) + "' for analyze (demsim help lists the keys)");
    }
    if (given[k]) throw UsageError("key '" + std::string(name) + "' given twice");
    given[k] = true;
    const std::string why = analyze_keys()[k].parse(o, value);
    if (!why.empty()) {
      throw UsageError("bad value for key '" + std::string(name) + "': '" + std::string(value) +
                       "': " + why);
    }
  }
  if (o.event_off > o.event_on) {
    throw UsageError("event_off (" + format_double(o.event_off) + ") must be <= event_on (" +
                     format_double(o.event_on) + ")");
  }
  if (o.rows.t_from > o.rows.t_to) throw UsageError("t_from must be <= t_to");
  return o;
}

// ---- output -------------------------------------------------------------------------------

void put(std::string& out, double v) {
  if (!out.empty() && out.back() != '\n') out += ',';
  append_double(out, v);  // nan prints as "nan": pandas and gnuplot read it as missing
}

void put(std::string& out, size_t v) {
  if (!out.empty() && out.back() != '\n') out += ',';
  append_u64(out, v);
}

std::string events_csv(const std::vector<Event>& events, const std::vector<EventZones>* zones) {
  std::string out = std::string(kAnalyzeEventsHeader) + "\n";
  for (size_t k = 0; k < events.size(); ++k) {
    const Event& e = events[k];
    put(out, k);
    put(out, e.start);
    put(out, e.end);
    put(out, e.duration());
    put(out, e.energy);
    put(out, e.excess);
    put(out, e.peak_rate);
    put(out, e.t_peak);
    put(out, size_t{e.truncated ? 1u : 0u});
    if (!zones) {
      for (int c = 0; c < 10; ++c) put(out, nan());
    } else {
      const EventZones& z = (*zones)[k];
      put(out, z.n_blocks);
      put(out, z.contact_energy);
      if (z.have_hot) {
        put(out, size_t{z.hot_i});
        put(out, size_t{z.hot_j});
        put(out, size_t{z.hot_wall ? 1u : 0u});
        put(out, z.hot_x);
        put(out, z.hot_y);
        put(out, z.hot_share);
      } else {
        for (int c = 0; c < 6; ++c) put(out, nan());
      }
      put(out, z.n_hot);
      put(out, z.n_zones);
    }
    out += '\n';
  }
  return out;
}

void write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw UsageError("events=" + path + ": cannot open for writing: " + std::strerror(errno));
  const bool bad = std::fwrite(text.data(), 1, text.size(), f) != text.size();
  if ((std::fclose(f) != 0) || bad) throw RunError("error writing " + path);
}

}  // namespace

int execute_analyze(const std::vector<std::string>& args) {
  Options o = parse_options(args);
  const SeriesInput in = read_series(o.series, o.rows);
  const std::vector<Interval>& iv = in.intervals;

  const RateStats rs = rate_stats(iv, o.ref, o.ref_fixed, o.quiet);
  EventRules rules;
  rules.on_rate = o.event_on * rs.ref_rate;
  rules.off_rate = o.event_off * rs.ref_rate;
  rules.merge_gap = o.merge_gap;
  rules.min_duration = o.min_duration;
  const std::vector<Event> events = detect_events(iv, rules);

  // Sizes and waiting times of complete events only: a truncated event's energy and
  // start are those of the window, not of the event.
  std::vector<double> sizes, starts;
  double event_time = 0.0, event_energy = 0.0;
  for (const Event& e : events) {
    event_time += e.duration();
    event_energy += e.energy;
    if (e.truncated) continue;
    sizes.push_back(o.size_excess ? e.excess : e.energy);
    starts.push_back(e.start);
  }
  double emin = o.emin;
  if (!o.emin_given) {
    emin = nan();
    for (double s : sizes) {
      if (s > 0.0 && !(s >= emin)) emin = s;
    }
  }
  const BValue bv = gr_bvalue(sizes, emin);
  const WaitStats ws = wait_stats(starts);

  std::vector<EventZones> zones;
  if (!o.contacts.empty()) {
    if (!o.period_given) o.zones.period_x = sidecar_period_x(o.series);
    ZoneAccumulator acc(events);
    read_contacts(o.contacts, acc);
    zones = acc.finish(o.zones);
  }
  double n_multizone = nan(), mean_hot_share = nan();
  if (!o.contacts.empty()) {
    size_t multi = 0, hot = 0;
    double share_sum = 0.0;
    for (const EventZones& z : zones) {
      if (z.n_zones >= 2) ++multi;
      if (!z.have_hot) continue;
      ++hot;
      share_sum += z.hot_share;
    }
    n_multizone = static_cast<double>(multi);
    if (hot) mean_hot_share = share_sum / static_cast<double>(hot);
  }

  // The regime statistics: windows, quiet stretches, the walls' share, a jam, mu drops.
  const QuietStretches qs = quiet_stretches(iv, rs.quiet_threshold);
  const double friction = (in.dd1 - in.dd0) + (in.dw1 - in.dw0);
  const double wall_share = in.have_friction && friction > 0.0 ? (in.dw1 - in.dw0) / friction : nan();
  const double u = sidecar_shear_speed(o.series);
  const double jam = in.max_speed.size() == in.t.size() && std::isfinite(u) && u != 0.0
                         ? jam_time(in.t, in.max_speed, o.jam_speed * std::fabs(u), o.jam_min)
                         : nan();
  std::vector<Drop> drops;
  if (in.drop_signal.size() == in.t.size()) drops = mu_drops(in.t, in.drop_signal, o.drop_min, 0.5 * o.drop_min);
  std::vector<double> drop_sizes, drop_starts;
  double drop_sum = 0.0, drop_max = nan();
  for (const Drop& d : drops) {
    drop_sizes.push_back(d.size());
    drop_starts.push_back(d.start);
    drop_sum += d.size();
    if (!(d.size() <= drop_max)) drop_max = d.size();
  }
  const BValue db = gr_bvalue(drop_sizes, o.drop_min > 0.0 ? o.drop_min : drop_sizes.empty() ? nan() : *std::min_element(drop_sizes.begin(), drop_sizes.end()));
  const WaitStats dw = wait_stats(drop_starts);

  std::string summary = std::string(kAnalyzeSummaryHeader) + "\n";
  put(summary, in.n_rows);
  put(summary, rs.t_start);
  put(summary, rs.t_end);
  put(summary, rs.duration);
  put(summary, rs.energy);
  put(summary, rs.mean_rate);
  put(summary, rs.median_rate);
  put(summary, rs.cv_rate);
  put(summary, rs.ref_rate);
  put(summary, rs.quiet_threshold);
  put(summary, rs.quiet_fraction);
  put(summary, rules.on_rate);
  put(summary, rules.off_rate);
  put(summary, events.size());
  put(summary, sizes.size());
  put(summary, event_time / rs.duration);
  put(summary, rs.energy > 0.0 ? event_energy / rs.energy : nan());
  put(summary, bv.emin);
  put(summary, bv.n);
  put(summary, bv.b);
  put(summary, bv.b_error);
  put(summary, bv.b_error_shi_bolt);
  put(summary, bv.beta);
  put(summary, ws.n);
  put(summary, ws.mean);
  put(summary, ws.std_dev);
  put(summary, ws.cv);
  put(summary, n_multizone);
  put(summary, mean_hot_share);
  put(summary, window_cv(iv, o.window));
  put(summary, qs.n);
  put(summary, qs.mean);
  put(summary, qs.longest);
  put(summary, wall_share);
  put(summary, jam);
  put(summary, drops.size());
  put(summary, drops.empty() ? nan() : drop_sum / static_cast<double>(drops.size()));
  put(summary, drop_max);
  put(summary, db.beta);
  put(summary, dw.mean);
  put(summary, dw.cv);
  summary += '\n';
  std::string drop_rows = std::string(kAnalyzeDropsHeader) + "\n";
  for (size_t k = 0; k < drops.size(); ++k) {
    const Drop& d = drops[k];
    put(drop_rows, k);
    put(drop_rows, d.start);
    put(drop_rows, d.end);
    put(drop_rows, d.duration());
    put(drop_rows, d.mu_before);
    put(drop_rows, d.mu_after);
    put(drop_rows, d.size());
    put(drop_rows, k ? d.start - drops[k - 1].start : nan());
    drop_rows += '\n';
  }
  const std::string catalogue = events_csv(events, o.contacts.empty() ? nullptr : &zones);

  if (!o.events_file.empty()) write_file(o.events_file, catalogue);
  const std::string& text = o.print_events ? catalogue : o.print_drops ? drop_rows : summary;
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0) {
    throw RunError(std::string("error writing stdout: ") + std::strerror(errno));
  }
  return 0;
}

void print_analyze_help(std::FILE* out) {
  std::fputs(
      "\n"
      "demsim analyze FILE.csv [key=value ...] reads a time series of demsim run and prints\n"
      "stick-slip statistics of friction_rate as CSV (README.md, \"Stick-slip statistics\").\n"
      "Each row's friction_rate is the mean rate over the interval since the previous row;\n"
      "the intervals between consecutive selected rows are the signal, weighted by length.\n"
      "ref is the time-weighted mean rate (energy / duration) unless ref= says otherwise.\n"
      "An event is a maximal run of intervals above event_off x ref that somewhere exceeds\n"
      "event_on x ref; its energy is the integral of friction_rate over it (excess: above\n"
      "event_off x ref). Events touching the window's ends are truncated and left out of the\n"
      "b-value and waiting times. b-value: Aki's estimate with M = (2/3) log10(size),\n"
      "b = log10(e) / (mean M - Mmin), error b / sqrt(n); beta = b / 1.5 is the exponent of\n"
      "N(>E) ~ E^-beta. With contacts=FILE: per event the contact that dissipated most and the\n"
      "number of zones (single-linkage clusters of contacts holding > zone_share of it).\n"
      "\n"
      "analyze keys (key=default  meaning):\n",
      out);
  for (const AnalyzeKey& k : analyze_keys()) {
    const std::string lhs = std::string(k.name) + "=" + k.def;
    std::fprintf(out, "  %-22s %s\n", lhs.c_str(), k.meaning);
  }
}

}  // namespace demsim
