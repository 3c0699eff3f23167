// protocol.h - the consolidation -> rest -> shear protocol (docs/model.md "The
// experiments", "Drives"): its start, the phases it enters, the transitions checked
// after each step, its stop, and in the shear phase the top wall as a body (spring
// drive, stress confinement) and the discs glued to the belts.
#ifndef DEM_PROTOCOL_H
#define DEM_PROTOCOL_H

#include "world.h"

namespace dem {

// Start the protocol (def validated and converted). Nothing changes on failure
// (DEM_ERR_RANGE: the target box does not fit).
template <class R>
dem_status protocol_start(World<R>& w, const Protocol<R>& def);

// Leave the protocol: phase idle, walls keep their velocities, glued discs are released.
template <class R>
void protocol_stop(World<R>& w);

// Enter a phase at the current step: the wall velocities it drives; at the shear, the
// drive's state and the glued discs.
template <class R>
void protocol_enter(World<R>& w, int phase);

// Phase transitions, checked after the forces of a step.
template <class R>
void protocol_update(World<R>& w);

// Step 1 of the top wall as a body (before the discs move): the kick of its velocity with
// the acceleration of the last force pass, its travel and the spring's far end.
template <class R>
void drive_kick(World<R>& w);

// End of step 2 for the top wall as a body: its acceleration from the force of the discs
// (the glued ones' included), the spring and the normal load.
template <class R>
void drive_forces(World<R>& w);

// Whether the shear phase moves the top wall as a body or has glued discs.
template <class R>
inline bool drive_active(const World<R>& w) {
  return w.phase == DEM_PHASE_SHEAR &&
         (w.proto.drive == DEM_DRIVE_SPRING || w.proto.confine == DEM_CONFINE_STRESS);
}

template <class R>
inline bool any_glued(const World<R>& w) {
  return (w.drive.n_glued[0] | w.drive.n_glued[1]) != 0;
}

template <class R>
inline void raise_warning(World<R>& w, uint32_t bit) {
  if (w.warnings & bit) return;
  if (!w.warnings) w.first_warning_step = w.step;
  w.warning_step[bit == DEM_WARN_DEEP_OVERLAP ? 0 : 1] = w.step;
  w.warnings |= bit;
}

}  // namespace dem
#endif
