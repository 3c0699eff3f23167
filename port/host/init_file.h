// init_file.h - reading the initial discs (init=FILE) from a CSV file.
//
// The first non-blank line is a header naming the columns, in any order: x, y, r are
// required; m, I, vx, vy, omega are optional. Every other line is one disc.
#ifndef DEMSIM_INIT_FILE_H
#define DEMSIM_INIT_FILE_H

#include <cstddef>
#include <string>
#include <vector>

#include "dem.h"

namespace demsim {

struct InitDisc {
  dem_disc_def def;
  size_t line;  // line in the file, for error messages
};

// Reads path. Discs without an m (I) column get default_m (default_inertia). Throws
// UsageError "path:line: reason" on an unreadable file, an unknown, duplicate or
// missing column, a wrong field count, or a value that is not a finite number or is
// out of range (r, m > 0, I >= 0).
std::vector<InitDisc> read_init_csv(const std::string& path, double default_m,
                                    double default_inertia);
// The same for a file's text already read (path names it in errors).
std::vector<InitDisc> parse_init_csv(const std::string& text, const std::string& path, double default_m,
                                     double default_inertia);

}  // namespace demsim

#endif
