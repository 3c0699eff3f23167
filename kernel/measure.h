// measure.h - what is measured from the state, not needed to advance it: contact
// geometry for readers, energies, disc and box stresses (docs/model.md eqs 16-23).
//
// Everything here is recomputed from the stored state (positions, velocities, the
// tangential histories and the touching flags of the last force pass), with the same
// arithmetic as the force pass, so it agrees with the forces that were applied.
#ifndef DEM_MEASURE_H
#define DEM_MEASURE_H

#include "world.h"

namespace dem {

template <class R>
struct ContactGeom {
  R nx, ny;  // unit normal from the disc toward the other disc or the wall
  R h;       // overlap
  R a;       // lever arm on the disc (r, or r - h/2)
  R fn, fs;  // normal force magnitude, tangential force on the disc along (-ny, nx)
};

// Geometry and forces of the disc-disc contact in slot k of the near-pair list (as seen
// from disc i, *aj the lever arm on j); false when the pair does not touch. Computed
// from positions, so it agrees with the touching flags of the last force pass (same
// positions, same arithmetic) and also holds right after a rebuild.
template <class R>
bool pair_contact(const World<R>& w, uint32_t k, ContactGeom<R>* g, R* aj);

// The same for disc i against wall k (0..3); false for absent walls.
template <class R>
bool wall_contact_geom(const World<R>& w, uint32_t i, int k, ContactGeom<R>* g);

template <class R>
R kinetic_energy(const World<R>& w);

// Elastic energy stored in all contacts (see contact_energy in contact_law.h).
template <class R>
R elastic_energy(const World<R>& w);

// Restart the ledger at the current state (called at the first step after a change).
template <class R>
void ledger_start(World<R>& w);

template <class R>
void disc_stresses(const World<R>& w, dem_stress* out);

template <class R>
void box_stress(const World<R>& w, double out[4]);

}  // namespace dem
#endif
