// keys.h - the table of run keys (name, type, default, meaning) and the parsed values.
//
// The model's keys come from the kernel's own table (dem_param_get: every field of
// dem_params and dem_protocol_def with its name, default, range and help), so a kernel
// parameter is a demsim key the day it is added; plan_run copies them into the
// definitions by their offsets. demsim's own keys (box0, radius, outputs ...) are rows
// of keys.cpp. Read any key with settings.real("name") / whole() / choice() / path() /
// given(). Help text and the replay listing (Settings::assignments) follow from the
// table.
#ifndef DEMSIM_KEYS_H
#define DEMSIM_KEYS_H

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "dem.h"

namespace demsim {

enum class KeyKind {
  Real,    // finite double, range [min, inf) or (min, inf)
  Whole,   // whole number in [min, max]
  Choice,  // one word of `choices` ("a|b|c"); its value is the word's index
  Path     // a file name (no default: the output or input is off unless given)
};

struct KeySpec {
  const char* name;
  KeyKind kind;
  const char* def;           // default as it would be typed; nullptr for none (Path)
  const char* meaning;       // one line, for `demsim help`
  double min = 0.0;          // Real, Whole: smallest allowed value
  bool min_open = false;     // Real: the value must be > min
  uint64_t max = 0;          // Whole: largest allowed value
  const char* choices = "";  // Choice: "word0|word1|..."
  const char* default_from = nullptr;  // key whose value is the default (cv_rot <- cv)
  const dem_param_info* kernel = nullptr;  // the kernel's field behind the key, or null
};

// Every key demsim run accepts, in help order.
const std::vector<KeySpec>& key_table();

// Writes "  key=default  meaning" for every key.
void print_key_help(std::FILE* out);

// The key of a kernel field ("disc.ck" -> "ck"), or the field itself when no key has it.
std::string key_of_field(const char* field);

struct KeyValue {
  bool given = false;   // set on the command line
  std::string text;     // canonical text of the effective value
  double real = 0.0;    // Real
  uint64_t whole = 0;   // Whole
  int choice = 0;       // Choice
  std::string path;     // Path ("" when not given)
};

class Settings {
 public:
  Settings();  // every key at its default

  // Applies one "key=value" argument. Throws UsageError naming the key.
  void apply(std::string_view arg);
  // Applies every argument, then resolves defaults taken from other keys.
  void apply_all(const std::vector<std::string>& args);

  bool given(const char* key) const;
  double real(const char* key) const;
  uint64_t whole(const char* key) const;
  int choice(const char* key) const;
  const std::string& path(const char* key) const;

  // "key=value" for every key with a value (effective values, defaults included),
  // in table order: enough to replay the run bit for bit.
  std::vector<std::string> assignments() const;

 private:
  size_t index(const char* key, KeyKind kind) const;  // aborts on a programming error
  void resolve_derived();

  std::vector<KeyValue> values_;  // parallel to key_table()
};

}  // namespace demsim

#endif
