// contact_law.h - the contact law, eqs (4)-(9) of the model (docs/model.md), written
// once over a lane type L (lanes.h: double, the fixed-point type, two, four or eight
// doubles per vector, eight Fixed per vector: fixed_lanes.h).
//
// Every disc-disc contact (pair_pass.h, on every vector level), every disc-wall contact
// (wall_pass.h) and every reader (measure.cpp: the contact iterator, stresses,
// energies) computes through these functions, so all of them give the same numbers.
//
//   normal      Fn = cn h            (linear, the paper's)  or cn h^1.5 (Hertz)
//   slip rate   vt = (v_i - v_j) . t + omega_i a_i + omega_j a_j,  t = (-n_y, n_x)
//   tangential  Fs* = Fs_old - cs dt vt  (memory since the contact began)
//   friction    the material's law (dem_friction_law):
//     coulomb         |Fs*| <= ck Fn: stick, Fs = Fs*; else slide, Fs = sign(Fs*) ck Fn
//     rate            eq (9) as printed: slide when |Fs*| > ck Fn, then Fs = -(ck cs/v0) h vt
//     rate_capped     slide when |Fs*| > ck Fn, then Fs = -sign(vt) ck Fn min(1, |vt|/v0)
//     static_kinetic  a stuck contact slides when |Fs*| > ck Fn, a sliding one goes on
//                     sliding while |Fs*| > ck_kinetic Fn and its slip keeps its
//                     direction; sliding, Fs = sign(Fs*) ck_kinetic Fn
//   on disc i   force -Fn n + Fs t, torque a_i Fs;  on disc j the opposite force and
//               torque a_j Fs (same sign).
// a_i is the lever arm: r_i (DEM_LEVER_RADIUS) or r_i - h/2 (DEM_LEVER_CONTACT).
//
// Plastic work of a sliding step (the energy ledger): coulomb, at the cap on both ends of
// the step, cap (|Fs*| - cap) / cs exactly; the other laws, whose sliding force is not
// the cap, the work of the step's mean force over its plastic slip,
// (Fs_old + Fs) (Fs* - Fs) / (2 cs) (docs/model.md "Energy").
#ifndef DEM_CONTACT_LAW_H
#define DEM_CONTACT_LAW_H

#include "dem.h"
#include "lanes.h"
#include "num.h"
#include "world.h"

namespace dem {

namespace {

// The friction laws of the passes: kCoulomb compiles the coulomb law alone (the
// default, and the fastest); kAnyLaw switches on the material's law at run time.
enum : int { kCoulomb = 0, kAnyLaw = 1 };

template <class L, int kLaw>
__attribute__((always_inline)) inline L normal_force(L cn, L h) {
  if constexpr (kLaw == DEM_NORMAL_HERTZ) {
    return cn * h * Lanes<L>::sqrt(h);
  } else {
    return cn * h;
  }
}

template <class L, int kLever>
__attribute__((always_inline)) inline L lever_arm(L r, L h, L half) {
  if constexpr (kLever == DEM_LEVER_CONTACT) {
    return r - h * half;
  } else {
    (void)h;
    (void)half;
    return r;
  }
}

// Eqs (4)-(5) for a pair whose centres are (dx, dy) apart, d2 = dx^2 + dy^2, touching
// (d2 < (r_i + r_j)^2): the unit normal from i toward j and the overlap. Coincident
// centres (d2 = 0) take the normal +x; their 1/d is not finite and is not used.
template <class L>
__attribute__((always_inline)) inline void pair_normal(L dx, L dy, L d2, L rs, L one, L* nx, L* ny, L* h) {
  using T = Lanes<L>;
  const auto apart = d2 > T::zero();
  const L d = T::sqrt(d2);
  const L inv = one / d;
  *nx = T::sel(apart, dx * inv, one);
  *ny = T::sel(apart, dy * inv, T::zero());
  *h = rs - d;
}

// Overlap of disc b with wall k (a half-plane: a centre beyond the line still overlaps,
// h > r), and the wall's outward normal n (from the disc toward the wall).
template <class R>
__attribute__((always_inline)) inline R wall_overlap(const Body<R>& b, int k, R pos) {
  switch (k) {
    case DEM_WALL_LEFT: return b.r - (b.x - pos);
    case DEM_WALL_RIGHT: return b.r - (pos - b.x);
    case DEM_WALL_BOTTOM: return b.r - (b.y - pos);
    default: return b.r - (pos - b.y);
  }
}

// pair_normal for lanes whose touching pairs all have d2 > 0.
template <class L>
__attribute__((always_inline)) inline void pair_normal_nonzero(L dx, L dy, L d2, L rs, L one, L* nx, L* ny, L* h) {
  const L d = Lanes<L>::sqrt(d2);
  const L inv = one / d;
  *nx = dx * inv;
  *ny = dy * inv;
  *h = rs - d;
}

// One material's constants in lanes of L (dem_material, converted and split).
template <class L>
struct LawConst {
  L dt, cn, cs, ck;
  L inv_cs, half_inv_cs;  // 1/cs, 1/(2 cs) (0 when cs = 0); double only (Fixed divides)
  L two_cs;               // 2 cs, the divisor of the mean-force work (Fixed)
  L ck_kinetic;           // static_kinetic: the sliding level
  L rate_c;               // rate: ck cs / v0, the dashpot per unit overlap
  L inv_v0, v0;           // rate_capped: 1/v0 (double) or v0 (Fixed divides)
  L half, one, two;
  int friction;           // dem_friction_law
};

template <class L, class R>
inline LawConst<L> law_const(const Material<R>& m, R dt) {
  using T = Lanes<L>;
  LawConst<L> c;
  c.dt = T::splat(dt);
  c.cn = T::splat(m.cn);
  c.cs = T::splat(m.cs);
  c.ck = T::splat(m.ck);
  c.inv_cs = T::splat(m.inv_cs);
  c.half_inv_cs = T::splat(m.inv_cs * Num<R>::from_ratio(1, 2));
  c.two_cs = T::splat(m.cs + m.cs);
  c.ck_kinetic = T::splat(m.ck_kinetic);
  c.rate_c = T::splat(m.rate_c);
  c.inv_v0 = T::splat(m.inv_v0);
  c.v0 = T::splat(m.v0);
  c.half = T::splat(Num<R>::from_ratio(1, 2));
  c.one = T::splat(Num<R>::from_int(1));
  c.two = T::splat(Num<R>::from_int(2));
  c.friction = m.friction;
  return c;
}

// What the law gives for a touching contact.
template <class L>
struct LawOut {
  using Mask = typename Lanes<L>::Mask;
  L fn;           // normal force magnitude
  L ai, aj;       // lever arms on i and on j (aj unused for a wall)
  L fs;           // tangential force on i along t
  L fs_old, trial, mag, cap;  // for the plastic work
  Mask slide;     // sliding this step
  Mask stiff;     // rate: the contact's dashpot is beyond the explicit stability limit
};

// The law for one contact (or one per lane). vt_lin is the linear part of the slip rate,
// (v_i - v_j).t (for a wall, v_j is the wall's surface velocity); wa, ra and wb, rb are
// the angular velocity and radius of i and of j (kPair false: no j). was_sliding: the
// contact slid at the last step (static_kinetic); inv_m = 1/m_i + 1/m_j (a wall: 1/m_i)
// and inv_ii, inv_ij = 1/I_i, 1/I_j (a wall: 0) give the contact's effective tangential
// mass (rate: its stability limit).
template <class L, int kLaw, int kLever, int kFriction, bool kPair>
__attribute__((always_inline)) inline LawOut<L> contact_law(const LawConst<L>& c, L h, L vt_lin, L wa, L ra, L wb,
                                                            L rb, L fs_old, typename Lanes<L>::Mask was_sliding,
                                                            L inv_m, L inv_ii, L inv_ij) {
  using T = Lanes<L>;
  LawOut<L> o;
  o.fn = normal_force<L, kLaw>(c.cn, h);
  o.ai = lever_arm<L, kLever>(ra, h, c.half);
  L vt;
  if constexpr (kPair) {
    o.aj = lever_arm<L, kLever>(rb, h, c.half);
    vt = vt_lin + wa * o.ai + wb * o.aj;
  } else {
    (void)wb;
    (void)rb;
    o.aj = o.ai;
    vt = vt_lin + wa * o.ai;
  }
  o.cap = c.ck * o.fn;
  const L dd = c.dt * vt;
  o.fs_old = fs_old;
  o.trial = fs_old - c.cs * dd;
  o.mag = T::abs(o.trial);
  o.stiff = T::make_mask([](int) { return false; });
  if constexpr (kFriction == kCoulomb) {
    (void)was_sliding;
    (void)inv_m;
    (void)inv_ii;
    (void)inv_ij;
    const auto stick = o.mag <= o.cap;
    o.fs = T::sel(stick, o.trial, T::neg_if(o.trial < T::zero(), o.cap));
    o.slide = T::not_(stick);
  } else {
    switch (c.friction) {
      case DEM_FRICTION_RATE: {
        o.slide = T::not_(o.mag <= o.cap);
        const L damp = c.rate_c * h;
        o.fs = T::sel(o.slide, -(damp * vt), o.trial);
        // The dashpot's explicit update is stable while damp dt / m_eff <= 2.
        const L inv_meff = inv_m + o.ai * o.ai * inv_ii + o.aj * o.aj * inv_ij;
        o.stiff = damp * c.dt * inv_meff > c.two;
        break;
      }
      case DEM_FRICTION_RATE_CAPPED: {
        o.slide = T::not_(o.mag <= o.cap);
        L rel;
        if constexpr (Lanes<L>::kReciprocalOk) rel = T::abs(vt) * c.inv_v0;
        else rel = T::abs(vt) / c.v0;
        const L k = o.cap * T::min(c.one, rel);
        o.fs = T::sel(o.slide, T::neg_if(vt > T::zero(), k), o.trial);
        break;
      }
      case DEM_FRICTION_STATIC_KINETIC: {
        const L kin = c.ck_kinetic * o.fn;
        const auto reversed = fs_old * vt > T::zero();  // the slip now runs along the old force
        const auto going_on = T::and_(was_sliding, T::not_(reversed));
        o.slide = T::not_(o.mag <= T::sel(going_on, kin, o.cap));
        o.fs = T::sel(o.slide, T::neg_if(o.trial < T::zero(), kin), o.trial);
        break;
      }
      default: {  // DEM_FRICTION_COULOMB
        const auto stick = o.mag <= o.cap;
        o.fs = T::sel(stick, o.trial, T::neg_if(o.trial < T::zero(), o.cap));
        o.slide = T::not_(stick);
        break;
      }
    }
  }
  return o;
}

// Plastic work of a sliding step (read only for the sliding lanes).
template <class L, int kFriction>
__attribute__((always_inline)) inline L plastic_work(const LawConst<L>& c, const LawOut<L>& o) {
  if (kFriction == kCoulomb || c.friction == DEM_FRICTION_COULOMB) {
    // A fixed-point 1/cs is too coarse for the ledger (a bias of 6e-7): Fixed divides.
    if constexpr (Lanes<L>::kReciprocalOk) return o.cap * (o.mag - o.cap) * c.inv_cs;
    else return o.cap * (o.mag - o.cap) / c.cs;
  }
  if constexpr (Lanes<L>::kReciprocalOk) return (o.fs_old + o.fs) * (o.trial - o.fs) * c.half_inv_cs;
  else return (o.fs_old + o.fs) * (o.trial - o.fs) / c.two_cs;
}

// Elastic energy of a contact: normal cn h^2/2 (Hertz: 2 cn h^2.5/5) + Fs^2/(2 cs).
template <class R>
inline R contact_energy(int law, R cn, R cs, R h, R fs) {
  const R half = Num<R>::from_ratio(1, 2);
  R e = law == DEM_NORMAL_HERTZ ? Num<R>::from_ratio(2, 5) * cn * h * h * Num<R>::sqrt(h) : half * cn * h * h;
  if (cs > R(0)) e = e + half * fs * fs / cs;
  return e;
}

}  // namespace

}  // namespace dem
#endif
