// csv_out.h - the CSV writers: time series (stdout), discs=FILE, stress=FILE, contacts=FILE.
#ifndef DEMSIM_CSV_OUT_H
#define DEMSIM_CSV_OUT_H

#include <cstdio>
#include <string>
#include <vector>

#include "dem.h"

namespace demsim {

extern const char* const kSeriesHeader;    // "step,t,phase,...,fy_top,sxx_box,...,friction_rate"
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
void append_series_row(std::string& out, const dem_world* w, SeriesMemory& mem);
// Appends one row per disc (with '\n') for the world's current state.
void append_disc_rows(std::string& out, const dem_world* w);
// Appends one stress row per disc; scratch holds at least dem_disc_count(w) entries.
void append_stress_rows(std::string& out, const dem_world* w, std::vector<dem_stress>& scratch);
// Appends one row per contact of the last force evaluation (disc pairs, then walls).
void append_contact_rows(std::string& out, const dem_world* w);

// compression_angle of a dem_stress: atan2(dir_y, dir_x) in [0, pi).
double compression_angle(const dem_stress& s);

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
  bool active() const { return f_ != nullptr; }

  void write(const std::string& text);
  void finish();   // flush (and close a file); throws RunError on a write error
  void discard();  // close and remove a file opened by open() (nothing was written)

 private:
  std::FILE* f_ = nullptr;
  bool own_ = false;
  std::string name_;
};

}  // namespace demsim

#endif
