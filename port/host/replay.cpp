// replay.cpp - sidecar, checkpoint container and the state_hash column read back.
#include "replay.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>

#include <fcntl.h>
#include <unistd.h>

#include "errors.h"
#include "files.h"
#include "numfmt.h"

namespace demsim {
namespace {

constexpr const char* kCheckpointMagic = "demsim-checkpoint";
constexpr uint64_t kCheckpointVersion = 1;

// Splits "word rest": the first word and what follows the single space after it.
bool split_word(std::string_view line, std::string_view& word, std::string_view& rest) {
  const size_t sp = line.find(' ');
  if (sp == std::string_view::npos) {
    word = line;
    rest = std::string_view();
    return false;
  }
  word = line.substr(0, sp);
  rest = line.substr(sp + 1);
  return true;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (size_t start = 0;;) {
    const size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at == std::string_view::npos ? at : at - start));
    if (at == std::string_view::npos) return out;
    start = at + 1;
  }
}

bool whole(std::string_view s, uint64_t& out) {
  if (s.empty() || s.front() < '0' || s.front() > '9') return false;  // no '+', no "1e3"
  return parse_whole(s, ~uint64_t{0}, out) == nullptr;
}

}  // namespace

bool parse_hex16(const std::string& s, uint64_t& out) {
  if (s.size() != 16) return false;
  uint64_t v = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') {
      d = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      d = c - 'a' + 10;
    } else {
      return false;
    }
    v = (v << 4) | static_cast<uint64_t>(d);
  }
  out = v;
  return true;
}

// ---- Sidecar --------------------------------------------------------------------------

std::string sidecar_text(const std::vector<std::string>& assignments) {
  std::string s = "# demsim " DEMSIM_VERSION
                  ": settings of the run that wrote the time series (demsim verify re-runs them)\n";
  for (const std::string& a : assignments) s += a + "\n";
  return s;
}

std::vector<SidecarLine> read_sidecar(const std::string& path) {
  std::string text;
  const std::string why = read_input(path, text, InputKind::Text);
  if (!why.empty()) throw UsageError(path + ": cannot read the replay sidecar: " + why);
  std::vector<SidecarLine> out;
  size_t n = 0;
  for (std::string_view line : split(text, '\n')) {
    ++n;
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    out.push_back({std::string(line), n});
  }
  if (out.empty()) throw UsageError(path + ": the replay sidecar holds no settings");
  return out;
}

// ---- Time series ----------------------------------------------------------------------

std::vector<SeriesHash> read_series_hashes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw UsageError(path + ": cannot read: " + std::strerror(errno));
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};
  // One line at a time: a long run's series need not fit in memory.
  std::string line;
  auto next_line = [&]() {
    line.clear();
    int c;
    while ((c = std::getc(f)) != EOF && c != '\n') line += static_cast<char>(c);
    if (c == EOF && line.empty()) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line()) {
    if (std::ferror(f)) throw UsageError(path + ": read error");
    throw UsageError(path + ": empty file, not a time series");
  }
  const std::string header_line = line;
  const std::vector<std::string_view> header = split(header_line, ',');
  size_t step_col = header.size(), hash_col = header.size();
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "step") step_col = i;
    if (header[i] == "state_hash") hash_col = i;
  }
  if (step_col == header.size() || hash_col == header.size()) {
    throw UsageError(path + ":1: not a time series with step and state_hash columns");
  }
  std::vector<SeriesHash> rows;
  for (size_t n = 2; next_line(); ++n) {
    const std::string where = path + ":" + std::to_string(n) + ": ";
    const std::vector<std::string_view> fields = split(line, ',');
    if (fields.size() != header.size()) {
      throw UsageError(where + std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(header.size()));
    }
    SeriesHash r{0, 0, n};
    if (!whole(fields[step_col], r.step)) {
      throw UsageError(where + "step " + quoted(fields[step_col]) + " is not a whole number");
    }
    if (!parse_hex16(std::string(fields[hash_col]), r.hash)) {
      throw UsageError(where + "state_hash " + quoted(fields[hash_col]) +
                       " is not 16 lowercase hex digits");
    }
    rows.push_back(r);
  }
  if (std::ferror(f)) throw UsageError(path + ": read error");
  return rows;
}

// ---- Checkpoint -------------------------------------------------------------------------
// Layout (every header line ends in '\n'):
//   demsim-checkpoint 1
//   # demsim <version>; continue with: demsim resume FILE
//   step <S>                     the world's step: its outputs written, S+1 not taken
//                                (the final checkpoint: the point before the last row)
//   state_hash <16 hex>          dem_state_hash there (checked after loading)
//   last_row <step>              step of the last time-series row before the point
//   last_row_text <row>          that row as written (without '\n')
//   prev_row <0|1> <t> <friction>   friction_rate's memory of that row
//   output <key> <bytes> <fnv>   per output file: its length at the point, FNV-1a of it
//   set <key>=<value>            every effective setting
//   header_check <16 hex>        FNV-1a of every byte before this line
//   snapshot
//   <dem_snapshot_save bytes, to the end of the file>

std::string encode_checkpoint(const Checkpoint& c) {
  std::string h = std::string(kCheckpointMagic) + " ";
  append_u64(h, kCheckpointVersion);
  h += "\n# demsim " DEMSIM_VERSION "; continue with: demsim resume FILE\nstep ";
  append_u64(h, c.step);
  h += "\nstate_hash ";
  append_hex16(h, c.state_hash);
  h += "\nlast_row ";
  append_u64(h, c.last_row);
  h += "\nlast_row_text " + c.last_row_text;
  h += "\nprev_row ";
  h += c.memory.have_prev ? "1 " : "0 ";
  append_double(h, c.memory.t);
  h += ' ';
  append_double(h, c.memory.friction);
  h += '\n';
  for (const CheckpointOutput& o : c.outputs) {
    h += "output " + o.key + " ";
    append_u64(h, o.length);
    h += ' ';
    append_hex16(h, o.fnv);
    h += '\n';
  }
  for (const std::string& s : c.settings) h += "set " + s + "\n";
  const uint64_t check = fnv1a(kFnvInit, h.data(), h.size());
  h += "header_check ";
  append_hex16(h, check);
  h += "\nsnapshot\n";
  h += c.snapshot;
  return h;
}

Checkpoint decode_checkpoint(const std::string& bytes, const std::string& path) {
  auto fail = [&](const std::string& why) -> UsageError {
    return UsageError("checkpoint " + path + ": " + why);
  };
  Checkpoint c;
  bool have_step = false, have_hash = false, have_last = false, have_prev = false;
  std::string error;  // the first malformed line; reported once the checksum holds
  auto bad = [&](const std::string& why) {
    if (error.empty()) error = why;
  };
  size_t pos = 0;
  for (size_t n = 1;; ++n) {
    const size_t nl = bytes.find('\n', pos);
    if (nl == std::string::npos || nl - pos > 100000) {
      throw fail(n == 1 ? "not a demsim checkpoint" : "truncated or corrupt header (no header_check line)");
    }
    const std::string_view line(bytes.data() + pos, nl - pos);
    const size_t line_start = pos;
    pos = nl + 1;
    const std::string where = "header line " + std::to_string(n) + ": ";
    std::string_view word, rest;
    split_word(line, word, rest);
    if (n == 1) {
      uint64_t v = 0;
      if (word != kCheckpointMagic || !whole(rest, v)) throw fail("not a demsim checkpoint");
      if (v != kCheckpointVersion) {
        throw fail("format version " + std::string(rest) + "; this demsim reads version " +
                   std::to_string(kCheckpointVersion));
      }
      continue;
    }
    if (!line.empty() && line.front() == '#') continue;
    if (word == "header_check") {
      uint64_t want = 0;
      if (!parse_hex16(std::string(rest), want) ||
          fnv1a(kFnvInit, bytes.data(), line_start) != want) {
        throw fail("header fails its checksum (corrupt)");
      }
      if (!error.empty()) throw fail(error);
      const size_t nl2 = bytes.find('\n', pos);
      if (nl2 == std::string::npos || std::string_view(bytes.data() + pos, nl2 - pos) != "snapshot") {
        throw fail("corrupt (no snapshot line after the header)");
      }
      c.snapshot = bytes.substr(nl2 + 1);
      break;
    }
    if (word == "step") {
      have_step = whole(rest, c.step);
      if (!have_step) bad(where + "bad step");
    } else if (word == "state_hash") {
      have_hash = parse_hex16(std::string(rest), c.state_hash);
      if (!have_hash) bad(where + "bad state_hash");
    } else if (word == "last_row") {
      have_last = whole(rest, c.last_row);
      if (!have_last) bad(where + "bad last_row");
    } else if (word == "last_row_text") {
      c.last_row_text = std::string(rest);
    } else if (word == "prev_row") {
      const std::vector<std::string_view> f = split(rest, ' ');
      if (f.size() != 3 || (f[0] != "0" && f[0] != "1") || parse_real(f[1], c.memory.t) ||
          parse_real(f[2], c.memory.friction)) {
        bad(where + "bad prev_row");
      } else {
        c.memory.have_prev = f[0] == "1";
        have_prev = true;
      }
    } else if (word == "output") {
      const std::vector<std::string_view> f = split(rest, ' ');
      CheckpointOutput o;
      if (f.size() != 3 || f[0].empty() || !whole(f[1], o.length) ||
          !parse_hex16(std::string(f[2]), o.fnv)) {
        bad(where + "bad output line");
      } else {
        o.key = std::string(f[0]);
        c.outputs.push_back(o);
      }
    } else if (word == "set") {
      if (rest.find('=') == std::string_view::npos) bad(where + "bad set line");
      c.settings.emplace_back(rest);
    } else {
      bad(where + "unknown line " + quoted(line));
    }
  }
  if (!have_step || !have_hash || !have_last || !have_prev || c.settings.empty()) {
    throw fail("incomplete header");
  }
  return c;
}

}  // namespace demsim
