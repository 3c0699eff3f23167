// prepare.h - preparation protocols of MODEL.md "The experiments": random sequential
// addition, and the consolidation -> rest -> shear protocol.
#ifndef DEM_PREPARE_H
#define DEM_PREPARE_H

#include "world.h"

namespace dem {

// Fill the current box by random sequential addition (arguments already validated:
// r, m, I finite and positive). Nothing changes on failure.
template <class R>
dem_status fill_rsa(World<R>& w, R r, R m, R inertia, uint32_t max_failures, uint32_t max_discs,
                    uint32_t* out_added);

// Start the protocol (def validated and converted). Nothing changes on failure.
template <class R>
dem_status protocol_start(World<R>& w, const Protocol<R>& def);

// Initialise disc i's constants and zero its dynamic state and histories.
template <class R>
void disc_init(World<R>& w, uint32_t i, R x, R y, R r, R m, R inertia);

}  // namespace dem
#endif
