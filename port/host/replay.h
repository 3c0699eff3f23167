// replay.h - the files of bit-exact replay: the time series' sidecar (FILE.run), the
// checkpoint container, and reading a time series' state_hash column back.
#ifndef DEMSIM_REPLAY_H
#define DEMSIM_REPLAY_H

#include <cstdint>
#include <string>
#include <vector>

#include "csv_out.h"
#include "files.h"

// The version named in sidecars and checkpoints: e.g. make EXTRA='-DDEMSIM_VERSION=\"abc\"'.
#ifndef DEMSIM_VERSION
#define DEMSIM_VERSION "unknown"
#endif

namespace demsim {

// ---- Sidecar <series>.run ------------------------------------------------------------
// A comment line naming the demsim version, then one key=value per line: every effective
// setting of the run, defaults included (Settings::assignments()).
std::string sidecar_text(const std::vector<std::string>& assignments);
// The key=value lines of a sidecar (comments and blank lines skipped), with line numbers.
// Throws UsageError "path: ..." when it cannot be read.
struct SidecarLine {
  std::string text;
  size_t line;
};
std::vector<SidecarLine> read_sidecar(const std::string& path);

// ---- Time series read back (demsim verify) --------------------------------------------
struct SeriesHash {
  uint64_t step;
  uint64_t hash;
  size_t line;
};
// Every row's step and state_hash. Throws UsageError "path:line: ..." when the file
// cannot be read, has no header with step and state_hash, or a row is malformed (field
// count, step not a whole number, hash not 16 hex digits).
std::vector<SeriesHash> read_series_hashes(const std::string& path);

// ---- Checkpoint container ----------------------------------------------------------------
// One file: a text header (checksummed), then the kernel's snapshot to the end of the
// file. See README "Checkpoints" for the layout.
struct CheckpointOutput {
  std::string key;   // series, discs, stress or contacts
  uint64_t length;   // bytes of the file at the checkpoint
  uint64_t fnv;      // FNV-1a of those bytes
};

struct Checkpoint {
  uint64_t step = 0;          // the world's step (its outputs written, the next not taken)
  uint64_t state_hash = 0;    // dem_state_hash at that point
  uint64_t last_row = 0;      // step of the last time-series row before the point
  std::string last_row_text;  // that row (a resumed stdout series starts with it)
  SeriesMemory memory;        // the same row, for friction_rate
  std::vector<CheckpointOutput> outputs;  // the file outputs (not stdout) at the point
  std::vector<std::string> settings;      // key=value, every effective setting
  std::string snapshot;                   // dem_snapshot_save's bytes
};

std::string encode_checkpoint(const Checkpoint& c);
// Parses the header and splits off the snapshot (not checked here: dem_snapshot_load
// does). Throws UsageError "path: ..." for a header that is truncated, of another format
// version, malformed or fails its checksum.
Checkpoint decode_checkpoint(const std::string& bytes, const std::string& path);

// Parses exactly 16 hex digits.
bool parse_hex16(const std::string& s, uint64_t& out);

}  // namespace demsim

#endif
