// analyze_input.h - the files `demsim analyze` reads: a time series of demsim run, its
// contacts file, and the periodic width from the series' sidecar.
#ifndef DEMSIM_ANALYZE_INPUT_H
#define DEMSIM_ANALYZE_INPUT_H

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "analyze_rate.h"
#include "analyze_zones.h"

namespace demsim {
namespace analyze {

struct RowSelection {
  std::string signal = "friction_rate";  // the column analysed (intervals' rate)
  std::string drop_signal = "mu";        // the column whose drops are catalogued
  bool shear_only = true;  // rows whose phase column is "shear"; else every row
  double t_from = -std::numeric_limits<double>::infinity();  // and t_from <= t <= t_to
  double t_to = std::numeric_limits<double>::infinity();
};

struct SeriesInput {
  std::vector<Interval> intervals;  // between consecutive selected rows
  size_t n_rows = 0;                // selected rows (intervals + 1)
  // Per selected row, when the file has the column (series of older demsim versions may
  // lack mu): t, max_speed, the drop signal; the friction energies of the first and the
  // last selected row.
  std::vector<double> t, max_speed, drop_signal;
  bool have_friction = false;
  double dd0 = 0.0, dw0 = 0.0, dd1 = 0.0, dw1 = 0.0;
};

// Reads the columns t, the signal (friction_rate unless sel.signal says otherwise), phase
// when shear_only, and max_speed, d_friction_dd, d_friction_dw and the drop signal when
// present, by name; other columns are not looked at. Throws UsageError "path:line: ..." for a file that cannot be read,
// a missing column, a row with another field count than the header, a value that is not
// a finite number, t not increasing, selected rows that are not contiguous, or fewer
// than 2 selected rows.
SeriesInput read_series(const std::string& path, const RowSelection& sel);

// Streams the rows of a contacts file (columns t, i, j, kind, cx, cy, dissipation, by
// name) into acc. Every row's values are checked (UsageError "path:line: ..."), also
// those outside any event. Returns the number of rows.
size_t read_contacts(const std::string& path, ZoneAccumulator& acc);

// The x period of the run that wrote series_path, from its sidecar series_path.run:
// box1 when it says periodic_x=1, else 0 (also when there is no sidecar).
double sidecar_period_x(const std::string& series_path);

// The shear speed U of the run that wrote series_path (its sidecar's U=), or nan.
double sidecar_shear_speed(const std::string& series_path);

}  // namespace analyze
}  // namespace demsim

#endif
