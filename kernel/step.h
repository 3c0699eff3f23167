// step.h - one cycle of docs/model.md: move (eqs 1-3), then forces (eqs 4-14), then the
// protocol's phase transitions.
#ifndef DEM_STEP_H
#define DEM_STEP_H

#include "world.h"

namespace dem {

// One step. Returns DEM_OK; DEM_ERR_CAPACITY or DEM_ERR_GEOMETRY when the near-pair
// rebuild this step needs cannot be done (nothing changed); DEM_ERR_UNSTABLE when the
// state became non-finite (the world is halted).
template <class R>
dem_status world_step(World<R>& w);

// dem_step_joined's step (dem.h): the same bits as world_step's. more: another step
// follows in this call, so this one may leave its finishing to that one's kick.
template <class R>
dem_status world_step_joined(World<R>& w, bool more);

// The same step with its independent parts run as chunks on ex (dem_step_parallel): the
// same bits. scratch: step_scratch_bytes(w) bytes, 8-aligned (checked by the caller).
template <class R>
dem_status world_step_parallel(World<R>& w, const dem_executor& ex, void* scratch);

template <class R>
uint64_t step_scratch_bytes(const World<R>& w);

}  // namespace dem
#endif
