// analyze.cpp - `demsim analyze`: its keys, the order of the analysis, its CSV output.
#include "analyze.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>

#include <unistd.h>

#include "analyze_events.h"
#include "analyze_input.h"
#include "analyze_rate.h"
#include "analyze_regime.h"
#include "analyze_stats.h"
#include "analyze_zones.h"
#include "errors.h"
#include "files.h"
#include "keys.h"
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
  int format = 0;             // 0 auto, 1 csv, 2 table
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
// The same key system as demsim run (keys.h): one table, parsed by Settings.

const std::vector<KeySpec>& analyze_keys() {
  static const std::vector<KeySpec> keys = [] {
    const double inf = std::numeric_limits<double>::infinity();
    auto no_default = [](KeySpec k, const char* shown) {
      k.def = nullptr;
      k.shown = shown;
      return k;
    };
    auto window = [inf](const char* name, const char* def, const char* meaning) {
      KeySpec k = real_key(name, def, -inf, false, meaning);
      k.infinite = true;
      return k;
    };
    KeySpec ref = real_key("ref", "mean", 0.0, true, "reference rate of every threshold: mean|median (time-weighted) or a rate");
    ref.choices = "mean|median";
    return std::vector<KeySpec>{
        path_key("contacts", "contacts file of the same run: where each event dissipates"),
        choice_key("output", "summary", "summary|events|drops", "one summary row, one row per event, or per mu drop"),
        choice_key("format", "auto", "auto|csv|table",
                   "csv, or a table for a person (one figure a line for the summary); auto: a table on a terminal"),
        path_key("events", "also write the event catalogue (output=events columns) to FILE"),
        choice_key("signal", "friction_rate", "friction_rate|kinetic_energy|mu|mu_top",
                   "the column of the quiet and event statistics"),
        choice_key("drop_signal", "mu", "mu|mu_top", "the macroscopic friction whose drops are catalogued"),
        real_key("drop_min", "0.005", 0.0, false,
                 "smallest drop of mu catalogued (from a peak to the lowest value before a rise of drop_min/2)"),
        real_key("window", "0.5", 0.0, true, "window_cv: coefficient of variation of the signal over windows this long"),
        real_key("jam_speed", "0.01", 0.0, true, "jammed: max_speed below jam_speed x |U| (the sidecar's) to the end ..."),
        real_key("jam_min", "2", 0.0, false, "... for at least jam_min (jam_time: the start of that stretch)"),
        choice_key("phase", "shear", "shear|all", "the rows of the shear phase only, or every row"),
        window("t_from", "-inf", "use rows with t >= t_from only (e.g. to skip the start of shear)"),
        window("t_to", "inf", "use rows with t <= t_to only"),
        ref,
        real_key("quiet", "0.1", 0.0, false, "quiet: friction_rate <= quiet x ref"),
        real_key("event_on", "2", 0.0, true, "an event exceeds event_on x ref somewhere"),
        real_key("event_off", "1", 0.0, false, "and lasts while above event_off x ref (<= event_on)"),
        real_key("merge_gap", "0", 0.0, false, "events less than this time apart merge into one"),
        real_key("min_duration", "0", 0.0, false, "events shorter than this (after merging) are dropped"),
        choice_key("size", "energy", "energy|excess", "the event size of the b-value"),
        no_default(real_key("emin", "0", 0.0, true, "completeness: b-value of sizes >= emin (default: the smallest size)"), "min"),
        real_key("zone_share", "0.05", 0.0, true, "a hot contact dissipated > zone_share of the event (contacts=)"),
        real_key("zone_dist", "4", 0.0, false, "hot contacts at most this far apart share a zone (single linkage)"),
        no_default(real_key("period_x", "0", 0.0, false,
                            "x period for zone distances (default: box1 if FILE.csv.run says periodic_x=1, else 0)"),
                   "sidecar"),
    };
  }();
  return keys;
}

Options parse_options(const std::vector<std::string>& args) {
  if (args.empty() || args[0].find('=') != std::string::npos) {
    throw UsageError("usage: demsim analyze FILE.csv [contacts=FILE] [key=value ...]");
  }
  Settings k(analyze_keys());
  k.set_context(" for analyze");
  k.apply_all(std::vector<std::string>(args.begin() + 1, args.end()));
  Options o;
  o.series = args[0];
  o.contacts = k.path("contacts");
  o.events_file = k.path("events");
  o.print_events = k.choice("output") == 1;
  o.print_drops = k.choice("output") == 2;
  o.format = k.choice("format");
  const char* signals[] = {"friction_rate", "kinetic_energy", "mu", "mu_top"};
  o.rows.signal = signals[k.choice("signal")];
  o.rows.drop_signal = k.choice("drop_signal") == 1 ? "mu_top" : "mu";
  o.drop_min = k.real("drop_min");
  o.window = k.real("window");
  o.jam_speed = k.real("jam_speed");
  o.jam_min = k.real("jam_min");
  o.rows.shear_only = k.choice("phase") == 0;
  o.rows.t_from = k.real("t_from");
  o.rows.t_to = k.real("t_to");
  const int ref = k.word("ref");
  o.ref = ref == 0 ? RefRule::Mean : ref == 1 ? RefRule::Median : RefRule::Fixed;
  o.ref_fixed = ref < 0 ? k.real("ref") : 0.0;
  o.quiet = k.real("quiet");
  o.event_on = k.real("event_on");
  o.event_off = k.real("event_off");
  o.merge_gap = k.real("merge_gap");
  o.min_duration = k.real("min_duration");
  o.size_excess = k.choice("size") == 1;
  o.emin_given = k.given("emin");
  o.emin = k.real("emin");
  o.zones.share = k.real("zone_share");
  if (!(o.zones.share < 1.0)) {
    throw UsageError("bad value for key 'zone_share': '" + format_double(o.zones.share) + "': must be < 1");
  }
  o.zones.distance = k.real("zone_dist");
  o.period_given = k.given("period_x");
  if (o.period_given) o.zones.period_x = k.real("period_x");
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

// A CSV for a person at a terminal: a single row as "column  value" lines, more rows as
// columns padded to their widest field; numbers to 6 significant digits.
std::string csv_as_table(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  size_t start = 0;
  while (start < csv.size()) {
    size_t nl = csv.find('\n', start);
    if (nl == std::string::npos) nl = csv.size();
    std::vector<std::string> f;
    size_t a = start;
    for (;;) {
      const size_t comma = csv.find(',', a);
      if (comma == std::string::npos || comma > nl) {
        f.push_back(csv.substr(a, nl - a));
        break;
      }
      f.push_back(csv.substr(a, comma - a));
      a = comma + 1;
    }
    if (!rows.empty()) {  // numbers to 6 significant digits (the CSV keeps them all)
      for (std::string& x : f) {
        char* end = nullptr;
        const double v = std::strtod(x.c_str(), &end);
        if (!x.empty() && end && *end == '\0') {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.6g", v);
          x = buf;
        }
      }
    }
    rows.push_back(f);
    start = nl + 1;
  }
  std::string out;
  if (rows.size() == 2) {  // the summary
    size_t width = 0;
    for (const std::string& h : rows[0]) width = std::max(width, h.size());
    for (size_t c = 0; c < rows[0].size(); ++c) {
      out += rows[0][c] + std::string(width + 2 - rows[0][c].size(), ' ') + (c < rows[1].size() ? rows[1][c] : "") + "\n";
    }
    return out;
  }
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t c = 0; c < r.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], r[c].size());
    }
  for (const auto& r : rows) {
    for (size_t c = 0; c < r.size(); ++c) {
      out += std::string(width[c] - r[c].size(), ' ') + r[c];
      out += c + 1 < r.size() ? "  " : "\n";
    }
  }
  if (rows.size() == 1) out += "(none)\n";
  return out;
}

void write_file(const std::string& path, const std::string& text) {
  const std::string problem = stream_output_problem(path);
  if (!problem.empty()) throw UsageError("events=" + path + ": cannot write: " + problem);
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
  const std::string& csv = o.print_events ? catalogue : o.print_drops ? drop_rows : summary;
  const bool table = o.format == 2 || (o.format == 0 && isatty(fileno(stdout)));
  const std::string text = table ? csv_as_table(csv) : csv;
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
  print_key_help(out, analyze_keys());
}

}  // namespace demsim
