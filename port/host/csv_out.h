// csv_out.h - the time-series CSV (stdout) and the per-disc CSV (discs=FILE).
#ifndef DEMSIM_CSV_OUT_H
#define DEMSIM_CSV_OUT_H

#include <cstdio>
#include <string>

#include "dem.h"

namespace demsim {

extern const char* const kSeriesHeader;  // "step,t,phase,...,fy_top"
extern const char* const kDiscsHeader;   // "step,t,id,x,y,theta,vx,vy,omega,r"

// Appends one time-series row (with '\n') for the world's current state.
void append_series_row(std::string& out, const dem_world* w);
// Appends one row per disc (with '\n') for the world's current state.
void append_disc_rows(std::string& out, const dem_world* w);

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
  void finish();  // flush (and close a file); throws RunError on a write error

 private:
  std::FILE* f_ = nullptr;
  bool own_ = false;
  std::string name_;
};

}  // namespace demsim

#endif
