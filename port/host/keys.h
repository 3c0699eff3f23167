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
  KeyKind kind;  // (Real: `choices`, if any, are words accepted besides numbers: "mean|median")
  const char* def;           // default as it would be typed; nullptr for none (Path)
  const char* meaning;       // one line, for `demsim help`
  double min = 0.0;          // Real, Whole: smallest allowed value
  bool min_open = false;     // Real: the value must be > min
  uint64_t max = 0;          // Whole: largest allowed value
  const char* choices = "";  // Choice: "word0|word1|..."
  const char* default_from = nullptr;  // key whose value is the default (cv_rot <- cv)
  const dem_param_info* kernel = nullptr;  // the kernel's field behind the key, or null
  bool infinite = false;     // Real: "-inf" and "inf" accepted (an open time window)
  const char* shown = nullptr;  // what help shows for a key without a default ("min")
};

// Row builders, for the tables of demsim's subcommands too.
KeySpec real_key(const char* name, const char* def, double min, bool min_open, const char* meaning,
                 const char* default_from = nullptr);
KeySpec whole_key(const char* name, const char* def, uint64_t min, uint64_t max, const char* meaning);
KeySpec choice_key(const char* name, const char* def, const char* choices, const char* meaning);
KeySpec path_key(const char* name, const char* meaning);

// Every key demsim run accepts, in help order.
const std::vector<KeySpec>& key_table();

// Writes "  key=default  meaning" for every key of the table.
void print_key_help(std::FILE* out, const std::vector<KeySpec>& table = key_table());

// The key of a kernel field ("disc.ck" -> "ck"), or the field itself when no key has it.
std::string key_of_field(const char* field);

// The run keys that name output files: refused by the commands that write their own
// outputs (demsim lyapunov, sweep, export-lammps), since a user giving one expects a file.
extern const char* const kOutputKeys[7];
// The output key "key=value" sets, or nullptr when it sets another key.
const char* output_key_of(const std::string& arg);

struct KeyValue {
  bool given = false;   // set on the command line
  std::string text;     // canonical text of the effective value
  double real = 0.0;    // Real
  uint64_t whole = 0;   // Whole
  int choice = 0;       // Choice; Real: the index of the word given, -1 for a number
  std::string path;     // Path ("" when not given)
};

class Settings {
 public:
  // Every key of the table at its default (the table lives as long as the Settings).
  explicit Settings(const std::vector<KeySpec>& table = key_table());

  // Applies one "key=value" argument. Throws UsageError naming the key.
  void apply(std::string_view arg);
  // Whether the table has a key of this name (a subcommand's own keys from the run's).
  bool has(std::string_view name) const;
  // Words after "unknown key 'K'" in the error (" for analyze").
  void set_context(std::string hint) { unknown_hint_ = std::move(hint); }
  // Applies every argument, then resolves defaults taken from other keys.
  void apply_all(const std::vector<std::string>& args);

  bool given(const char* key) const;
  double real(const char* key) const;
  uint64_t whole(const char* key) const;
  int choice(const char* key) const;
  int word(const char* key) const;  // a Real key's word index (its choices), -1: a number
  const std::string& path(const char* key) const;

  // "key=value" for every key with a value (effective values, defaults included),
  // in table order: enough to replay the run bit for bit.
  std::vector<std::string> assignments() const;

 private:
  size_t index(const char* key, KeyKind kind) const;  // aborts on a programming error
  void resolve_derived();

  const std::vector<KeySpec>* table_;
  std::vector<KeyValue> values_;  // parallel to *table_
  std::string unknown_hint_;
};

}  // namespace demsim

#endif
