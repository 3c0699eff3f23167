// export_lammps.h - `demsim export-lammps DIR`: the experiment as a LAMMPS deck that
// continues it from its current state, for runs beyond one machine (mpirun lmp).
//
//   demsim export-lammps DIR [run keys ...] [at=shear|now] [steps=N]
//   demsim export-lammps DIR from=CHECKPOINT [steps=N]
//
// The world is built as demsim run builds it and stepped to the start of the shear phase
// (at=shear, the default: after consolidation and rest) or taken as built (at=now), or
// loaded from a checkpoint. DIR gets in.demsim, data.demsim and state.csv (the exported
// discs as demsim saw them). docs/lammps.md has the mapping and what cannot be carried.
#ifndef DEMSIM_EXPORT_LAMMPS_H
#define DEMSIM_EXPORT_LAMMPS_H

#include <string>
#include <vector>

namespace demsim {

int execute_export_lammps(const std::vector<std::string>& args);

}  // namespace demsim

#endif
