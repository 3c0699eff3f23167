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
// so in any order. The friction work is summed apart, in list order.
template <class R>
inline void pass_counts_merge(PassCounts<R>* pc, const PassCounts<R>& p) {
  pc->contacts += p.contacts;
  pc->sliding += p.sliding;
  pc->deep |= p.deep;
  pc->stiff |= p.stiff;
}

// What a deferred pass (the parallel step's) leaves for touching pair k instead of
// adding it to the accumulators: f[k], the force on j (gx, gy) and the torques on i and
// j (32 bytes: the traffic of the deferral is most of its cost), and work[k], the
// friction work, written and read only when the pair slides. pair_scatter_j and
// pair_scatter_i (pair_pass.h) add them in the fused pass's order.
template <class R>
struct PairOut {
  R gx, gy, ti, tj;
};

template <class R>
struct PairOuts {
  PairOut<R>* f;
  R* work;
};

template <class R>
inline void pass_counts_zero(PassCounts<R>* pc) {
  pc->contacts = pc->wall_contacts = pc->sliding = 0;
  pc->deep = pc->stiff = false;
  pc->plastic_dd = pc->plastic_dw = pc->released_ke = R(0);
}

}  // namespace dem
#endif
