// pass_counts.h - what one force pass counts (contacts, sliding, friction work) on its
// way through the disc-disc and the wall contacts. Private to the force pass.
//
// A plain aggregate with no member functions, not even an implicit constructor with
// initialisers: pair_pass_avx2.cpp, compiled for AVX2, shares it with the baseline
// translation units, and must emit no function the linker could pick for them.
#ifndef DEM_PASS_COUNTS_H
#define DEM_PASS_COUNTS_H

#include <stdint.h>

namespace dem {

template <class R>
struct PassCounts {
  uint32_t contacts, wall_contacts, sliding;
  bool deep;   // an overlap beyond a disc radius
  bool stiff;  // a rate-law contact beyond its stability limit (DEM_ERR_TIMESTEP)
  R plastic_dd, plastic_dw;  // friction dissipation of this step
  R released_ke;             // kinetic energy of the glued discs released this step
};

// Adds the disc-disc counts and flags of a chunk's pass (p) to *pc: integer sums and ors,
// so in any order. The friction work is summed apart, in list order (pair_fixup).
template <class R>
inline void pass_counts_merge(PassCounts<R>* pc, const PassCounts<R>& p) {
  pc->contacts += p.contacts;
  pc->sliding += p.sliding;
  pc->deep |= p.deep;
  pc->stiff |= p.stiff;
}

// The parallel step's disc-disc pass is owner-computes: the discs are cut into chunks of
// consecutive indices, and a chunk runs the law on the pairs (i, j) of its discs i (a
// segment of the list, which is sorted by (i, j), i < j) and adds their forces to the
// accumulators at once, in list order, as the serial pass does. A disc is dirty when a
// pair of another chunk touches it (its j lies in a later chunk than its i). A dirty
// disc's forces cannot be added by any chunk in order, so every pair with a dirty disc
// leaves its force in f[k] and its index in its chunk's list, and pair_fixup (pair_pass.h)
// adds them to the dirty discs afterwards, in list order: every disc receives the serial
// pass's additions in the serial pass's order. The friction work of the sliding pairs is
// summed in list order the same way. PairOut is the force on j (gx, gy) and the torques
// on i and j.
template <class R>
struct PairOut {
  R gx, gy, ti, tj;
};

// One chunk's part of the pass: f is the whole list's (indexed by pair), work and list
// the chunk's own, filled from their start (n_work and n_list, set by the pass).
template <class R>
struct PairOuts {
  PairOut<R>* f;
  R* work;               // the sliding pairs' friction work, in list order
  uint32_t* list;        // the touching pairs with a dirty disc, in list order
  const uint8_t* dirty;  // per disc, 1 when dirty
  uint32_t n_work, n_list;
};

template <class R>
inline void pass_counts_zero(PassCounts<R>* pc) {
  pc->contacts = pc->wall_contacts = pc->sliding = 0;
  pc->deep = pc->stiff = false;
  pc->plastic_dd = pc->plastic_dw = pc->released_ke = R(0);
}

}  // namespace dem
#endif
