// csv_out.h - the CSV writers: time series (stdout), discs=FILE, stress=FILE, contacts=FILE.
#ifndef DEMSIM_CSV_OUT_H
#define DEMSIM_CSV_OUT_H

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dem.h"

namespace demsim {

extern const char* const kSeriesHeader;    // "step,t,phase,...,e_initial,state_hash"
extern const char* const kDiscsHeader;     // "step,t,id,x,y,theta,vx,vy,omega,r"
extern const char* const kStressHeader;    // "step,t,id,x,y,r,s11,...,compression_angle"
extern const char* const kContactsHeader;  // "step,t,i,j,kind,cx,...,dissipation"

// What a time-series row needs from the previous row (friction_rate).
struct SeriesMemory {
  bool have_prev = false;
  double t = 0.0;         // t of the previous row
  double friction = 0.0;  // d_friction_dd + d_friction_dw of the previous row
};

// Appends one time-series row (with '\n') for the world's current state; updates mem.
// Returns the row's state_hash (dem_state_hash, printed as 16 lowercase hex digits).
uint64_t append_series_row(std::string& out, const dem_world* w, SeriesMemory& mem);
// Appends one row per disc (with '\n') for the world's current state.
void append_disc_rows(std::string& out, const dem_world* w);
// Appends one stress row per disc; scratch holds at least dem_disc_count(w) entries.
void append_stress_rows(std::string& out, const dem_world* w, std::vector<dem_stress>& scratch);
// Appends one row per contact of the last force evaluation (disc pairs, then walls).
void append_contact_rows(std::string& out, const dem_world* w);

// compression_angle of a dem_stress: atan2(dir_y, dir_x) in [0, pi).
double compression_angle(const dem_stress& s);

// FNV-1a (64 bit) of bytes, continuing from h; kFnvInit starts it. Checkpoints use it to
// recognise the output files they continue.
constexpr uint64_t kFnvInit = 0xcbf29ce484222325ull;
uint64_t fnv1a(uint64_t h, const void* data, size_t n);
// Appends v as exactly 16 lowercase hex digits.
void append_hex16(std::string& out, uint64_t v);

// Throws UsageError (naming key=path) unless path exists and its first `length` bytes
// have the FNV-1a hash fnv: the file a checkpoint recorded, possibly grown since.
void check_continuable(const std::string& path, const char* key, uint64_t length, uint64_t fnv);

// A CSV destination: stdout or a file opened for writing. Writes are buffered; any
// write error is reported (RunError) by write() or finish().
class CsvSink {
 public:
  CsvSink() = default;
  ~CsvSink();
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;

  void use_stdout();
  // Opens (truncates) path; throws UsageError naming key on failure.
  void open(const std::string& path, const char* key);
  // Opens path, cuts it to length bytes and writes on from there; fnv is the FNV-1a of
  // those bytes (check_continuable checked them). Throws RunError on failure.
  void open_at(const std::string& path, const char* key, uint64_t length, uint64_t fnv);
  bool active() const { return f_ != nullptr; }
  bool is_file() const { return f_ != nullptr && own_; }
  // A regular file (not a pipe or a device): it may have a sidecar, and a checkpoint may
  // record it.
  bool is_regular() const { return f_ != nullptr && own_ && regular_; }
  // Keep the FNV-1a of a file's bytes (checkpoints need it; off by default: it costs).
  void track_fnv() { track_ = true; }

  void write(const std::string& text);
  void sync();     // flush; a file also to the disk (fsync). Throws RunError on an error
  void finish();   // flush (and close a file); throws RunError on a write error
  void discard();  // close and remove a file opened by open() (nothing was written)

  const std::string& name() const { return name_; }
  uint64_t bytes() const { return bytes_; }  // a file's length so far
  uint64_t fnv() const { return fnv_; }      // a file's FNV-1a so far

 private:
  std::FILE* f_ = nullptr;
  bool own_ = false;
  bool regular_ = false;
  std::string name_;
  uint64_t bytes_ = 0;
  uint64_t fnv_ = kFnvInit;
  bool track_ = false;
};

}  // namespace demsim

#endif
