// contact_law.h - the contact law of MODEL.md, eqs (4)-(9), for one contact.
//
// Used by the force pass (pair_pass.h, wall_pass.h) for disc-disc and disc-wall contacts and by the
// contact iterator (api.cpp), so both compute exactly the same numbers.
//
//   normal      Fn = cn h            (linear, the paper's)  or cn h^1.5 (Hertz)
//   slip        dd = dt [ (v_i - v_j) . t + omega_i a_i + omega_j a_j ],  t = (-n_y, n_x)
//   tangential  Fs* = Fs_old - cs dd  (memory since the contact began)
//   Coulomb     |Fs*| <= ck Fn: stick, Fs = Fs*;  else slide, Fs = sign(Fs*) ck Fn
//   on disc i   force -Fn n + Fs t, torque a_i Fs;  on disc j the opposite force and
//               torque a_j Fs (same sign).
// a_i is the lever arm: r_i (DEM_LEVER_RADIUS) or r_i - h/2 (DEM_LEVER_CONTACT).
#ifndef DEM_CONTACT_LAW_H
#define DEM_CONTACT_LAW_H

#include "dem.h"
#include "num.h"

namespace dem {

template <class R, int kLaw>
inline R normal_force(R cn, R h) {
  if constexpr (kLaw == DEM_NORMAL_HERTZ) {
    return cn * h * Num<R>::sqrt(h);
  } else {
    return cn * h;
  }
}

template <class R, int kLever>
inline R lever_arm(R r, R h) {
  if constexpr (kLever == DEM_LEVER_CONTACT) {
    return r - h * Num<R>::from_ratio(1, 2);
  } else {
    (void)h;
    return r;
  }
}

// Incremental tangential force with the Coulomb cap. vt is the tangential slip rate
// (v_i - v_j).t + omega_i a_i + omega_j a_j; returns Fs, sets *sliding and, when
// sliding, sets *plastic to the exact plastic work of the step, cap (|Fs*| - cap) / cs
// (the slip beyond the elastic part, at the force cap; MODEL.md "Energy"), computed with
// inv_cs = 1/cs for double (a measurement: a multiplication is cheaper than a division
// per sliding contact, and the dynamics never read it).
template <class R>
inline R tangential_force(R fs_old, R vt, R dt, R cs, R inv_cs, R cap, bool* sliding, R* plastic) {
  const R dd = dt * vt;
  const R trial = fs_old - cs * dd;
  const R mag = Num<R>::abs(trial);
  if (mag <= cap) {
    *sliding = false;
    return trial;
  }
  *sliding = true;
  // Sliding needs cs > 0: with cs = 0, |Fs*| = 0. A fixed-point 1/cs is too coarse
  // for the ledger (a bias of 6e-7), so that type divides (exactly rounded).
  if constexpr (Num<R>::kReciprocalOk) {
    *plastic = cap * (mag - cap) * inv_cs;
  } else {
    (void)inv_cs;
    *plastic = cap * (mag - cap) / cs;
  }
  return trial < R(0) ? -cap : cap;
}

// Elastic energy of a contact: normal cn h^2/2 (Hertz: 2 cn h^2.5/5) + Fs^2/(2 cs).
template <class R>
inline R contact_energy(int law, R cn, R cs, R h, R fs) {
  const R half = Num<R>::from_ratio(1, 2);
  R e = law == DEM_NORMAL_HERTZ ? Num<R>::from_ratio(2, 5) * cn * h * h * Num<R>::sqrt(h) : half * cn * h * h;
  if (cs > R(0)) e = e + half * fs * fs / cs;
  return e;
}

}  // namespace dem
#endif
