// keys.cpp - the table of run keys and the parsing of key=value arguments.
#include "keys.h"

#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include "errors.h"
#include "numfmt.h"

namespace demsim {
namespace {

constexpr uint64_t kU32 = 0xffffffffu;
constexpr uint64_t kU64 = ~uint64_t{0};

}  // namespace

KeySpec real_key(const char* name, const char* def, double min, bool min_open,
                 const char* meaning, const char* default_from) {
  KeySpec k{name, KeyKind::Real, def, meaning};
  k.min = min;
  k.min_open = min_open;
  k.default_from = default_from;
  return k;
}

KeySpec whole_key(const char* name, const char* def, uint64_t min, uint64_t max,
                  const char* meaning) {
  KeySpec k{name, KeyKind::Whole, def, meaning};
  k.min = static_cast<double>(min);
  k.max = max;
  return k;
}

KeySpec choice_key(const char* name, const char* def, const char* choices,
                   const char* meaning) {
  KeySpec k{name, KeyKind::Choice, def, meaning};
  k.choices = choices;
  return k;
}

KeySpec path_key(const char* name, const char* meaning) {
  return KeySpec{name, KeyKind::Path, nullptr, meaning};
}

namespace {

// Texts the generated rows point to (the table lives for the whole process).
const char* keep(std::string text) {
  static std::vector<std::unique_ptr<std::string>> store;
  store.push_back(std::make_unique<std::string>(std::move(text)));
  return store.back()->c_str();
}

// The row of a kernel field (dem_param_info) as a key.
KeySpec kernel_key(const dem_param_info& f) {
  KeySpec k{f.key, KeyKind::Real, nullptr, f.help};
  k.kernel = &f;
  k.default_from = f.follows;
  switch (f.type) {
    case DEM_PARAM_REAL:
      k.kind = KeyKind::Real;
      k.min = f.min;
      k.min_open = f.min_open != 0;
      if (!k.default_from) k.def = keep(format_double(f.def));
      break;
    case DEM_PARAM_ENUM: {
      k.kind = KeyKind::Choice;
      k.choices = f.choices;
      std::string_view all(f.choices);
      size_t start = 0;
      for (int i = 0; i < static_cast<int>(f.def); ++i) start = all.find('|', start) + 1;
      const size_t bar = all.find('|', start);
      if (!k.default_from) k.def = keep(std::string(all.substr(start, bar == std::string_view::npos ? bar : bar - start)));
      break;
    }
    case DEM_PARAM_INT:
    case DEM_PARAM_U64: {
      k.kind = KeyKind::Whole;
      k.min = f.type == DEM_PARAM_INT ? f.min : 0.0;
      k.max = f.type == DEM_PARAM_INT ? static_cast<uint64_t>(f.max) : kU64;
      std::string d;
      append_u64(d, static_cast<uint64_t>(f.def));
      if (!k.default_from) k.def = keep(d);
      break;
    }
  }
  return k;
}

std::vector<KeySpec> make_table() {
  const bool open = true, closed = false;
  (void)open;
  std::vector<KeySpec> t = {
      path_key("exp",
               "keys of a named experiment (below) or a .exp file, read first; given keys win"),
  };
  // The model: every field of dem_params and dem_protocol_def a front end sets.
  for (uint32_t i = 0, n = dem_param_count(); i < n; ++i) {
    const dem_param_info* f = dem_param_get(i);
    if (f->front_end) t.push_back(kernel_key(*f));
  }
  const std::vector<KeySpec> own = {
      real_key("box0", "20", 0, open,
               "initial box side: walls at [0,box0]x[0,box0] (periodic: [0,box1]x[0,box0^2/box1])"),
      real_key("box1", "14", 0, open,
               "box side after consolidation (periodic: also the period); <= box0"),
      real_key("radius", "1", 0, open, "disc radius (RSA; lognormal: the median radius)"),
      real_key("mass", "1", 0, open, "disc mass (RSA; init discs without an m column)"),
      real_key("inertia", "0", 0, closed,
               "disc moment of inertia, 0 = uniform disc m r^2/2 (RSA; init without I)"),
      choice_key("radius_dist", "mono", "mono|uniform|lognormal|powerlaw",
                 "RSA radii: one radius, or drawn from a distribution (needs inertia 0)"),
      real_key("r_min", "0.5", 0, open, "uniform, powerlaw: smallest radius"),
      real_key("r_max", "1.5", 0, open, "uniform, powerlaw: largest radius"),
      real_key("r_sigma", "0.25", 0, open, "lognormal: standard deviation of ln r"),
      real_key("r_exponent", "2.5", 0, closed, "powerlaw: density of radii ~ r^-r_exponent"),
      real_key("density", "0", 0, closed,
               "> 0: RSA disc mass = density pi r^2 (instead of mass)"),
      whole_key("rsa_failures", "1000", 1, kU32,
                "RSA stops after this many consecutive failed throws"),
      real_key("shear_time", "3", 0, closed, "duration of the shear phase; the run then stops"),
      whole_key("output_every", "10", 1, kU32, "steps between output rows (stdout and discs=)"),
      whole_key("stress_every", "10", 1, kU32,
                "steps between stress= blocks (at step 0 and multiples of it)"),
      whole_key("contacts_every", "10", 1, kU32,
                "steps between contacts= blocks (at step 0 and multiples of it)"),
      path_key("init", "read discs from this CSV (header: x,y,r[,m,I,theta,vx,vy,omega]) instead of RSA"),
      path_key("discs", "write the discs' state to this CSV at every output row (columns below)"),
      path_key("stress", "write every disc's stress to this CSV every stress_every steps"),
      path_key("contacts", "write every contact to this CSV every contacts_every steps"),
      path_key("vtk", "write a ParaView series into this directory: run.pvd, discs and contacts .vtp per output row"),
      path_key("dump", "write a LAMMPS text dump (OVITO reads it) to this file at every output row"),
      path_key("series",
               "write the time series to this CSV instead of stdout (replay sidecar: FILE.run)"),
      path_key("checkpoint",
               "write a checkpoint here every checkpoint_every steps and at the end (demsim resume)"),
      whole_key("checkpoint_every", "0", 0, kU64 >> 1,
                "steps between checkpoints, 0 = only at the end (needs checkpoint=FILE)"),
      whole_key("threads", "1", 1, 64,
                "threads that step the kernel (dem_step_parallel): the same bits for any number, a speed choice only (not recorded in the sidecar or checkpoint); no more than the machine's cores, or it slows down"),
      whole_key("max_steps", "10000000", 1, kU64 >> 1,
                "safety cap on the steps of a run; reaching it is an error (refused at once if the shear alone needs more)"),
      choice_key("on_deep_overlap", "stop", "stop|warn",
                 "an overlap beyond a disc radius (no longer the model): stop (exit 1, outputs kept) or warn and go on"),
  };
  t.insert(t.end(), own.begin(), own.end());
  return t;
}

// Parses text for key k into v; returns a reason on failure.
std::string parse_value(const KeySpec& k, std::string_view text, KeyValue& v) {
  switch (k.kind) {
    case KeyKind::Real: {
      double x = 0.0;
      v.choice = -1;
      if (k.choices && *k.choices) {  // a word instead of a number
        std::string_view all(k.choices);
        int i = 0;
        for (size_t start = 0;; ++i) {
          const size_t bar = all.find('|', start);
          const std::string_view word = all.substr(start, bar == std::string_view::npos ? bar : bar - start);
          if (word == text) {
            v.choice = i;
            v.real = 0.0;
            v.text = std::string(word);
            return "";
          }
          if (bar == std::string_view::npos) break;
          start = bar + 1;
        }
      }
      if (k.infinite && (text == "inf" || text == "-inf")) {
        v.real = text == "inf" ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
        v.text = std::string(text);
        return "";
      }
      if (const char* why = parse_real(text, x)) {
        if (k.choices && *k.choices) return std::string("not one of ") + k.choices + ", and as a number: " + why;
        return why;
      }
      if (k.min_open ? !(x > k.min) : !(x >= k.min)) {
        return std::string("must be ") + (k.min_open ? "> " : ">= ") + format_double(k.min);
      }
      v.real = x;
      v.text = format_double(x);
      return "";
    }
    case KeyKind::Whole: {
      uint64_t u = 0;
      if (const char* why = parse_whole(text, k.max, u)) {
        if (std::strcmp(why, "too large") == 0) {
          std::string s = "must be <= ";
          append_u64(s, k.max);
          return s;
        }
        return why;
      }
      if (static_cast<double>(u) < k.min) {
        std::string s = "must be >= ";
        append_u64(s, static_cast<uint64_t>(k.min));
        return s;
      }
      v.whole = u;
      v.text.clear();
      append_u64(v.text, u);
      return "";
    }
    case KeyKind::Choice: {
      std::string_view all(k.choices);
      int i = 0;
      for (size_t start = 0;; ++i) {
        size_t bar = all.find('|', start);
        std::string_view word = all.substr(start, bar == std::string_view::npos ? bar : bar - start);
        if (word == text) {
          v.choice = i;
          v.text = std::string(word);
          return "";
        }
        if (bar == std::string_view::npos) break;
        start = bar + 1;
      }
      return std::string("must be one of ") + k.choices;
    }
    case KeyKind::Path:
      if (text.empty()) return "empty file name";
      // Sidecars and checkpoints hold one key=value per line.
      if (text.find_first_of("\n\r") != std::string_view::npos) return "a line break in a file name";
      v.path = std::string(text);
      v.text = v.path;
      return "";
  }
  return "unknown key kind";
}

[[noreturn]] void bad_lookup(const char* key) {
  std::fprintf(stderr, "demsim: internal error: no key '%s' of that type\n", key);
  std::abort();
}

}  // namespace

const std::vector<KeySpec>& key_table() {
  static const std::vector<KeySpec> table = make_table();
  return table;
}

void print_key_help(std::FILE* out, const std::vector<KeySpec>& table) {
  for (const KeySpec& k : table) {
    std::string lhs = k.name;
    lhs += '=';
    if (k.def) {
      lhs += k.def;
    } else if (k.default_from) {
      lhs += k.default_from;
    } else if (k.shown) {
      lhs += k.shown;
    } else {
      lhs += std::strcmp(k.name, "exp") == 0 ? "NAME|FILE" : "FILE";
    }
    std::string rhs = k.meaning;
    if (k.kind == KeyKind::Choice) rhs = std::string(k.choices) + ": " + rhs;
    std::fprintf(out, "  %-22s %s\n", lhs.c_str(), rhs.c_str());
  }
}

Settings::Settings(const std::vector<KeySpec>& table) : table_(&table), values_(table.size()) {
  const std::vector<KeySpec>& t = *table_;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!t[i].def) continue;
    std::string why = parse_value(t[i], t[i].def, values_[i]);
    if (!why.empty()) {
      std::fprintf(stderr, "demsim: internal error: default of %s: %s\n", t[i].name, why.c_str());
      std::abort();
    }
  }
}

void Settings::apply(std::string_view arg) {
  size_t eq = arg.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw UsageError("malformed argument " + quoted(arg) + ": expected key=value");
  }
  std::string_view name = arg.substr(0, eq), text = arg.substr(eq + 1);
  const std::vector<KeySpec>& t = *table_;
  for (size_t i = 0; i < t.size(); ++i) {
    if (name != t[i].name) continue;
    if (values_[i].given) {
      throw UsageError("key " + quoted(name) + " given twice");
    }
    KeyValue v;
    std::string why = parse_value(t[i], text, v);
    if (!why.empty()) {
      throw UsageError("bad value for key '" + std::string(name) + "': " + quoted(text) + ": " + why);
    }
    v.given = true;
    values_[i] = v;
    return;
  }
  throw UsageError("unknown key " + quoted(name) + unknown_hint_ + " (demsim help lists the keys)");
}

void Settings::apply_all(const std::vector<std::string>& args) {
  for (const std::string& a : args) apply(a);
  resolve_derived();
}

bool Settings::has(std::string_view name) const {
  for (const KeySpec& k : *table_)
    if (name == k.name) return true;
  return false;
}

void Settings::resolve_derived() {
  const std::vector<KeySpec>& t = *table_;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!t[i].default_from || values_[i].given) continue;
    size_t from = index(t[i].default_from, t[i].kind);
    KeyValue v = values_[from];
    v.given = false;
    values_[i] = v;
  }
}

size_t Settings::index(const char* key, KeyKind kind) const {
  const std::vector<KeySpec>& t = *table_;
  for (size_t i = 0; i < t.size(); ++i) {
    if (std::strcmp(t[i].name, key) == 0) {
      if (t[i].kind != kind) bad_lookup(key);
      return i;
    }
  }
  bad_lookup(key);
}

bool Settings::given(const char* key) const {
  const std::vector<KeySpec>& t = *table_;
  for (size_t i = 0; i < t.size(); ++i) {
    if (std::strcmp(t[i].name, key) == 0) return values_[i].given;
  }
  bad_lookup(key);
}

double Settings::real(const char* key) const { return values_[index(key, KeyKind::Real)].real; }
uint64_t Settings::whole(const char* key) const {
  return values_[index(key, KeyKind::Whole)].whole;
}
int Settings::choice(const char* key) const {
  return values_[index(key, KeyKind::Choice)].choice;
}
int Settings::word(const char* key) const { return values_[index(key, KeyKind::Real)].choice; }
const std::string& Settings::path(const char* key) const {
  return values_[index(key, KeyKind::Path)].path;
}

std::vector<std::string> Settings::assignments() const {
  std::vector<std::string> out;
  const std::vector<KeySpec>& t = *table_;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i].kind == KeyKind::Path && !values_[i].given) continue;
    if (!std::strcmp(t[i].name, "threads")) continue;  // how fast, not what: never changes a result
    out.push_back(std::string(t[i].name) + "=" + values_[i].text);
  }
  return out;
}

const char* const kOutputKeys[7] = {"series", "discs", "stress", "contacts", "checkpoint", "vtk", "dump"};

const char* output_key_of(const std::string& arg) {
  for (const char* k : kOutputKeys) {
    const size_t n = std::strlen(k);
    if (arg.compare(0, n, k) == 0 && arg.size() > n && arg[n] == '=') return k;
  }
  return nullptr;
}

std::string key_of_field(const char* field) {
  for (const KeySpec& k : key_table()) {
    if (k.kernel && std::strcmp(k.kernel->field, field) == 0) return k.name;
  }
  return field;
}

}  // namespace demsim
