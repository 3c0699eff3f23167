// exp_file.cpp - experiment files (exp=NAME or exp=FILE) and their embedded table.
#include "exp_file.h"

#include <cstring>
#include <string_view>

#include "errors.h"
#include "replay.h"

namespace demsim {
namespace {

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r";
  const size_t a = s.find_first_not_of(ws);
  if (a == std::string_view::npos) return {};
  const size_t b = s.find_last_not_of(ws);
  return s.substr(a, b - a + 1);
}

// The line without its comment: '#' at the start or after a blank or tab.
std::string_view strip_comment(std::string_view line) {
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      return line.substr(0, i);
    }
  }
  return line;
}

const EmbeddedExperiment* find_embedded(const std::string& name) {
  for (const EmbeddedExperiment* e = kEmbeddedExperiments; e->name; ++e) {
    if (name == e->name) return e;
  }
  return nullptr;
}

std::string embedded_names() {
  std::string s;
  for (const EmbeddedExperiment* e = kEmbeddedExperiments; e->name; ++e) {
    if (!s.empty()) s += ", ";
    s += e->name;
  }
  return s.empty() ? "none" : s;
}

bool is_path(const std::string& ref) {
  return ref.find('/') != std::string::npos ||
         (ref.size() >= 4 && ref.compare(ref.size() - 4, 4, ".exp") == 0);
}

// key=value lines of text; `label` names the file in messages.
std::vector<ExpLine> parse_lines(const std::string& text, const std::string& label) {
  std::vector<ExpLine> out;
  size_t n = 0;
  for (size_t start = 0; start <= text.size();) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    std::string_view line(text.data() + start, nl - start);
    start = nl + 1;
    ++n;
    line = trim(strip_comment(line));
    if (line.empty()) continue;
    const std::string where = label + ":" + std::to_string(n);
    const size_t eq = line.find('=');
    if (eq == std::string_view::npos) {
      throw UsageError(where + ": expected key=value, not " + quoted(line));
    }
    const std::string_view key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key.empty()) throw UsageError(where + ": no key before '='");
    if (key == "exp") throw UsageError(where + ": exp= cannot be used inside an experiment file");
    out.push_back({std::string(key) + "=" + std::string(value), where});
  }
  return out;
}

std::string key_of(const std::string& assignment) { return assignment.substr(0, assignment.find('=')); }

}  // namespace

std::vector<ExpLine> parse_experiment(const std::string& text, const std::string& label) {
  return parse_lines(text, label);
}

std::vector<ExpLine> read_experiment(const std::string& ref) {
  if (ref.empty()) throw UsageError("bad value for key 'exp': empty");
  if (!is_path(ref)) {
    const EmbeddedExperiment* e = find_embedded(ref);
    if (!e) {
      throw UsageError("exp=" + ref + ": no such named experiment (named: " + embedded_names() +
                       "; a file needs a '/' or the extension .exp)");
    }
    return parse_lines(e->text, std::string("exp=") + e->name + " (" + e->source + ")");
  }
  std::string text;
  const std::string why = read_input(ref, text, InputKind::Text);
  if (!why.empty()) throw UsageError("exp=" + ref + ": cannot read the experiment file: " + why);
  return parse_lines(text, ref);
}

Settings run_settings(const std::vector<std::string>& args) {
  std::string ref;
  bool have_exp = false;
  for (const std::string& a : args) {
    if (a.compare(0, 4, "exp=") != 0) continue;  // (a bare "exp" is a malformed argument, below)
    if (have_exp) throw UsageError("key 'exp' given twice");
    have_exp = true;
    ref = a.substr(4);
  }
  Settings st;
  if (have_exp) {
    const std::vector<ExpLine> lines = read_experiment(ref);
    // Every line of the file is checked, also those the command line overrides.
    Settings check;
    for (const ExpLine& l : lines) {
      try {
        check.apply(l.text);
      } catch (const UsageError& e) {
        throw UsageError(l.where + ": " + e.what());
      }
    }
    for (const ExpLine& l : lines) {
      const std::string key = key_of(l.text);
      bool overridden = false;
      for (const std::string& a : args) overridden = overridden || key_of(a) == key;
      if (!overridden) st.apply(l.text);
    }
  }
  st.apply_all(args);
  return st;
}

void print_experiment_help(std::FILE* out) {
  for (const EmbeddedExperiment* e = kEmbeddedExperiments; e->name; ++e) {
    // The description: the first comment line of the file.
    std::string desc;
    for (std::string_view text(e->text); !text.empty();) {
      const size_t nl = text.find('\n');
      std::string_view line = trim(text.substr(0, nl));
      text = nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1);
      if (!line.empty() && line.front() == '#') {
        desc = std::string(trim(line.substr(1)));
        break;
      }
    }
    std::fprintf(out, "  %-22s %s\n", e->name, desc.c_str());
  }
}

}  // namespace demsim
