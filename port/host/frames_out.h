// frames_out.h - frames for the viewers DEM users open: a ParaView series (vtk=DIR:
// DIR/run.pvd and per output row DIR/discs_STEP.vtp and DIR/contacts_STEP.vtp, VTK XML
// PolyData) and a LAMMPS text dump (dump=FILE: one ITEM block per output row, which OVITO
// reads). Columns and arrays: docs/output.md "Frames".
#ifndef DEMSIM_FRAMES_OUT_H
#define DEMSIM_FRAMES_OUT_H

#include <cstdint>
#include <string>
#include <vector>

#include "dem.h"

namespace demsim {

// Appends one LAMMPS dump block (ITEM: TIMESTEP ... ITEM: ATOMS id type x y z radius
// mass vx vy vz omegaz theta) for the world's current state.
void append_dump_frame(std::string& out, const dem_world* w, std::vector<dem_stress>& scratch);

// The discs' and the contacts' PolyData of the world's current state.
std::string vtp_discs(const dem_world* w, std::vector<dem_stress>& scratch);
std::string vtp_contacts(const dem_world* w);

// A ParaView series in a directory. open() creates the directory (a path that exists
// must be one: UsageError otherwise); write_frame() writes the two files of a step;
// finish() writes run.pvd listing every frame in the directory (its file names carry
// the steps, so a resumed run lists the frames written before it too).
class VtkSeries {
 public:
  void open(const std::string& dir);  // UsageError naming vtk=DIR
  bool active() const { return !dir_.empty(); }
  void write_frame(const dem_world* w, uint64_t step, std::vector<dem_stress>& scratch);  // RunError
  void finish(double dt);                                                                 // RunError
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

}  // namespace demsim

#endif
