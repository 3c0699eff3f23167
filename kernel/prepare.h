// prepare.h - preparation of the packing: random sequential addition, disc set-up (the
// consolidation -> rest -> shear protocol is protocol.h).
#ifndef DEM_PREPARE_H
#define DEM_PREPARE_H

#include "world.h"

namespace dem {

// The sizes an RSA call draws (dem_rsa_def, converted): one radius, or a table of radii
// drawn with equal probability; the mass given, or density pi r^2.
template <class R>
struct RsaSizes {
  R r = R(0), m = R(0), inertia = R(0);  // the one radius (no table); m: mass when density is 0
  const double* table = nullptr;          // radii (the caller's doubles), or null
  uint32_t n_table = 0;
  R density = R(0);                       // > 0: mass density pi r^2
  R r_max = R(0);                         // largest radius it can draw
};

// Mass and moment of inertia of an RSA disc of radius r. One radius without a density:
// the definition's m and inertia (inertia 0 resolved to m r^2 / 2 by the caller).
template <class R>
inline void rsa_disc_constants(const RsaSizes<R>& sz, R r, R* m, R* inertia) {
  const R half = Num<R>::from_ratio(1, 2);
  if (sz.density > R(0)) {
    *m = sz.density * Num<R>::from_ratio(3141592653589793, 1000000000000000) * r * r;
    *inertia = half * *m * r * r;
  } else if (sz.table) {
    *m = sz.m;
    *inertia = half * sz.m * r * r;
  } else {
    *m = sz.m;
    *inertia = sz.inertia;
  }
}

// Whether radius r gives a disc the kernel can hold (positive mass and inertia, finite
// reciprocals: a fixed-point m r^2 / 2 can round to 0 or overflow).
template <class R>
inline bool rsa_disc_valid(const RsaSizes<R>& sz, R r) {
  R m, in;
  rsa_disc_constants(sz, r, &m, &in);
  const R one = Num<R>::from_int(1);
  return r > R(0) && m > R(0) && in > R(0) && is_finite(m) && is_finite(in) && is_finite(one / m) &&
         is_finite(one / in) && m < Num<R>::huge() && in < Num<R>::huge();
}

// Fill the current box by random sequential addition (sizes already validated: every
// radius they can draw passes rsa_disc_valid). Nothing changes on failure.
template <class R>
dem_status fill_rsa(World<R>& w, const RsaSizes<R>& sizes, uint32_t max_failures, uint32_t max_discs,
                    uint32_t* out_added);

// Initialise disc i's constants and zero its dynamic state and histories.
template <class R>
void disc_init(World<R>& w, uint32_t i, R x, R y, R r, R m, R inertia);

}  // namespace dem
#endif
