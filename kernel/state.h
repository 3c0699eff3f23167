// state.h - the complete state of a world, enumerated field by field in one fixed
// order. The state hash, the snapshot size, snapshot save and snapshot load all walk
// this one list, so they cannot disagree about what the state is.
//
// In the state: the definition (dem_params), step, PRNG, walls, protocol and phase,
// warnings, the ledger, every disc variable and constant, the wall-contact histories,
// and every disc-disc contact with history (pairs touching at the last force pass, or
// with a non-zero tangential force or dissipation), in (i, j) order.
// Not in the state: the near-pair list beyond those contacts, the skin actually used,
// the travel bound since the last rebuild, the cell grid (all caches: results never
// depend on them), and the cursor epoch.
// Per-contact dissipation counters are saved in snapshots but not hashed: a caller may
// reset them (dem_reset_contact_dissipation) without changing the physics.
#ifndef DEM_STATE_H
#define DEM_STATE_H

#include "param_table.h"
#include "params.h"
#include "world.h"

namespace dem {

// A visitor V provides:
//   static constexpr bool kLoads;       // true: values flow from V (a snapshot reader)
//   static constexpr bool kHashOnly;    // true: the state hash (leaves unused
//                                       // extension blocks out)
//   bool store() const;                 // true: write them into the world (a loader's
//                                       // first pass only validates, writing nothing)
//   void u64(uint64_t&), u32(uint32_t&), u8(uint8_t&), i32(int32_t&), f64(double&);
//   void real(R&);                      // a number of the world's type
//                                       // (ledger sums: visit_acc)
//   void measure(R&);                   // a measurement counter (not hashed)
//   void cache_param(double&);          // a setting of the caches only (not hashed)
//   void cache_i32(int32_t&);           // the same, an enum
//   void count(uint32_t& n, int what);  // loaders check n against their target's
//                                       // capacity (what 0: discs, 1: near pairs) and
//                                       // the count announced at the payload's start
//   void cache_u32(uint32_t&);          // a capacity or a count ahead (not hashed)
//   void contact(uint32_t& i, uint32_t& j, uint32_t n);  // loaders check i < j < n, order
//   bool ok() const;                    // false once the input was found invalid
//   void local(bool on);                // loaders: while on, values go to the caller's
//                                       // locals even in the checking pass (keep_value)
//   void check(bool valid);             // loaders: a value read is not one a world can
//                                       // hold (DEM_ERR_CORRUPT); others ignore it

template <class E>
inline int32_t enum_bits(const E& e) {
  static_assert(sizeof(E) == sizeof(int32_t), "C enums are int-sized");
  int32_t v;
  __builtin_memcpy(&v, &e, sizeof v);
  return v;
}

// Both return the value visited (a loader's, read even in its checking pass).
template <class V, class E>
inline int32_t visit_enum(V& v, E& e) {
  int32_t x = V::kLoads ? 0 : enum_bits(e);
  v.i32(x);
  if (v.store()) __builtin_memcpy(&e, &x, sizeof x);
  return x;
}

// An int32 field through a local (the world's field has another type).
template <class V, class T>
inline int32_t visit_int(V& v, T& field) {
  int32_t x = V::kLoads ? 0 : static_cast<int32_t>(field);
  v.i32(x);
  if (v.store()) field = static_cast<T>(x);
  return x;
}

// A field visited through a local, whose value is returned: a loader's checking pass
// writes nothing into the world, yet its checks need the values it read. visit is the
// visitor's method for the type (e.g. [&](R& x) { v.real(x); }).
template <class V, class T, class F>
inline T keep_value(V& v, T& field, F visit) {
  T x = V::kLoads ? T() : field;
  v.local(true);
  visit(x);
  v.local(false);
  if (V::kLoads && v.store() && v.ok()) field = x;
  return x;
}

template <class V, class R>
inline R visit_wall(V& v, Wall<R>& wl) {
  const R pos = keep_value(v, wl.pos, [&](R& x) { v.real(x); });
  v.real(wl.ux);
  v.real(wl.uy);
  v.real(wl.target);
  v.real(wl.fx);
  v.real(wl.fy);
  v.real(wl.moved);
  v.check(keep_value(v, wl.has_target, [&](uint8_t& x) { v.u8(x); }) <= 1);
  v.check(keep_value(v, wl.present, [&](uint8_t& x) { v.u8(x); }) <= 1);
  return pos;
}

// A ledger accumulator: as a real when it is R itself (double), else (FixedWide) as its
// two 64-bit words, low then high.
template <class V, class R>
inline void visit_acc(V& v, R& a) {
  v.real(a);
}
template <class V>
inline void visit_acc(V& v, FixedWide& a) {
  const fixed_detail::i128 raw = V::kLoads ? 0 : a.raw();
  uint64_t lo = static_cast<uint64_t>(raw), hi = static_cast<uint64_t>(raw >> 64);
  v.u64(lo);
  v.u64(hi);
  if (v.store() && v.ok())
    a = FixedWide::from_raw(static_cast<fixed_detail::i128>((static_cast<fixed_detail::u128>(hi) << 64) | lo));
}

// Whether near-pair slot k carries state (see the file comment).
template <class R>
inline bool pair_has_state(const World<R>& w, uint32_t k) {
  return w.pair_flags[w.cur][k] != 0 || !(w.pair_fs[w.cur][k] == R(0)) || !(w.pair_diss[w.cur][k] == R(0));
}

// The definition, first in the payload (a loader reads it alone to check it first), row
// by row of param_table.h. The rows flagged kExt (the friction laws, the wall material,
// the vector level) are the extension block: saved always, hashed only when the
// definition uses them (params_legacy false), so a world of the paper's model hashes as
// it did before they existed.
#define DEM_VISIT_REAL(fld, flags)             \
  if constexpr (((flags) & kCache) != 0) {     \
    v.cache_param(d.fld);                      \
  } else {                                     \
    v.f64(d.fld);                              \
  }
#define DEM_VISIT_ENUM(fld, flags)             \
  if constexpr (((flags) & kCache) != 0) {     \
    visit_cache_enum(v, d.fld);                \
  } else {                                     \
    visit_enum(v, d.fld);                      \
  }
#define DEM_VISIT_INT(fld, flags) visit_int(v, d.fld);
#define DEM_VISIT_U64(fld, flags) v.u64(d.fld);
#define DEM_VISIT_ROW(kind, fld, key, def, mn, mo, mx, flags, ch, fol, help) \
  if constexpr (((flags) & kExt) == 0) {                                      \
    if (!ext) { DEM_VISIT_##kind(fld, flags) }                                \
  } else {                                                                    \
    if (ext) { DEM_VISIT_##kind(fld, flags) }                                 \
  }

template <class V, class E>
inline void visit_cache_enum(V& v, E& e) {
  int32_t x = V::kLoads ? 0 : enum_bits(e);
  v.cache_i32(x);
  if (v.store()) __builtin_memcpy(&e, &x, sizeof x);
}

template <class V>
void visit_params(dem_params& d, V& v) {
  bool ext = false;
  DEM_PARAMS_TABLE(DEM_VISIT_ROW)
  if (V::kHashOnly && params_legacy(d)) return;
  ext = true;
  DEM_PARAMS_TABLE(DEM_VISIT_ROW)
}

// The near pairs with state (see the file comment).
template <class R>
inline uint32_t pairs_with_state(const World<R>& w) {
  uint32_t m = 0;
  for (uint32_t k = 0; k < w.np; ++k) m += pair_has_state(w, k);
  return m;
}

// The payload's start: the capacities of the world that saved it and the discs and
// near pairs its state holds (a loader reads them before anything else: what memory
// it needs). Not hashed: the hash does not depend on the capacities.
template <class R, class V>
void visit_caps(World<R>& w, V& v) {
  uint32_t c[5] = {0, 0, 0, 0, 0};
  if (!V::kLoads) {
    c[0] = w.cap.discs;
    c[1] = w.cap.pairs;
    c[2] = w.cap.cells;
    c[3] = w.n;
    c[4] = pairs_with_state(w);
  }
  for (uint32_t& x : c) v.cache_u32(x);
}

template <class R, class V>
void visit_state(World<R>& w, V& v) {
  visit_caps(w, v);
  visit_params(w.def, v);

  // A loader checks every enum, flag, count and index against what a world can hold
  // (v.check): a checksum guards against accidents, not against a crafted or buggy
  // writer, and the kernel's loops trust these.
  uint32_t n = V::kLoads ? 0 : w.n;
  v.count(n, 0);
  const uint64_t step = keep_value(v, w.step, [&](uint64_t& x) { v.u64(x); });
  for (int k = 0; k < 4; ++k) v.u64(w.rng.s[k]);
  const R r_bound = keep_value(v, w.r_bound, [&](R& x) { v.real(x); });
  v.check(r_bound > R(0));
  R wall_pos[kWalls];
  for (int k = 0; k < kWalls; ++k) wall_pos[k] = visit_wall(v, w.walls[k]);
  v.check(wall_pos[DEM_WALL_LEFT] < wall_pos[DEM_WALL_RIGHT] && wall_pos[DEM_WALL_BOTTOM] < wall_pos[DEM_WALL_TOP]);

  Protocol<R>& q = w.proto;
  v.real(q.target_width);
  v.real(q.target_height);
  v.real(q.compact_speed);
  v.real(q.rest_speed);
  v.real(q.rest_max_time);
  v.real(q.shear_speed);
  const int32_t phase = visit_int(v, w.phase);
  v.check(phase >= DEM_PHASE_IDLE && phase <= DEM_PHASE_SHEAR);
  v.check(keep_value(v, w.phase_start, [&](uint64_t& x) { v.u64(x); }) <= step);
  // The drives beyond the paper's (extension block: hashed when the protocol uses them).
  const bool drives = !V::kHashOnly || q.drive != DEM_DRIVE_VELOCITY || q.confine != DEM_CONFINE_VOLUME ||
                      q.wall_rough != DEM_WALL_SMOOTH;
  uint32_t n_glued[2] = {0, 0};
  if (drives) {
    const int32_t drive = visit_int(v, q.drive);
    v.check(drive == DEM_DRIVE_VELOCITY || drive == DEM_DRIVE_SPRING);
    v.real(q.k_drive);
    v.real(q.c_drive);
    v.real(q.wall_mass);
    const int32_t confine = visit_int(v, q.confine);
    v.check(confine == DEM_CONFINE_VOLUME || confine == DEM_CONFINE_STRESS);
    v.real(q.p_normal);
    v.real(q.c_normal);
    const int32_t rough = visit_int(v, q.wall_rough);
    v.check(rough == DEM_WALL_SMOOTH || rough == DEM_WALL_GLUED);
    Drive<R>& d = w.drive;
    v.real(d.x_belt);
    v.real(d.x_point);
    v.real(d.a_belt);
    v.real(d.f_spring);
    v.real(d.a_normal);
    v.real(d.mass);
    for (int k = 0; k < 2; ++k) n_glued[k] = keep_value(v, d.n_glued[k], [&](uint32_t& x) { v.u32(x); });
    v.u32(d.n_released);
  }

  const uint32_t warnings = keep_value(v, w.warnings, [&](uint32_t& x) { v.u32(x); });
  v.check((warnings & ~uint32_t(DEM_WARN_DEEP_OVERLAP | DEM_WARN_REST_TIMEOUT | DEM_WARN_FP_ENV)) == 0);
  v.u64(w.first_warning_step);
  v.u64(w.warning_step[0]);
  v.u64(w.warning_step[1]);
  const int32_t halted = visit_enum(v, w.halted);
  // dem_step_joined halts a world whose rebuild after the kick fails (dem.h).
  v.check(halted == DEM_OK || halted == DEM_ERR_UNSTABLE || halted == DEM_ERR_TIMESTEP ||
          halted == DEM_ERR_CAPACITY || halted == DEM_ERR_GEOMETRY);
  // Where it halted: saved always, hashed for DEM_ERR_TIMESTEP (the paper's goldens
  // predate it and never halt so).
  if (!V::kHashOnly || w.halted == DEM_ERR_TIMESTEP) {
    Halt<R>& hl = w.halt;
    v.u64(hl.step);
    const uint8_t on_wall = keep_value(v, hl.wall, [&](uint8_t& x) { v.u8(x); });
    const uint32_t hi = keep_value(v, hl.i, [&](uint32_t& x) { v.u32(x); });
    const uint32_t hj = keep_value(v, hl.j, [&](uint32_t& x) { v.u32(x); });
    v.check(on_wall <= 1);
    // The contact that halted the world is one of its own.
    if (halted == DEM_ERR_TIMESTEP) v.check(hi < n && hj < (on_wall ? uint32_t(kWalls) : n));
    v.real(hl.overlap);
    v.real(hl.ratio);
    v.real(hl.dt_max);
    v.real(hl.dt_max_radius);
  }
  const uint64_t n_contacts = keep_value(v, w.n_contacts, [&](uint32_t& x) { v.u32(x); });
  const uint64_t n_wall_contacts = keep_value(v, w.n_wall_contacts, [&](uint32_t& x) { v.u32(x); });
  const uint64_t n_sliding = keep_value(v, w.n_sliding, [&](uint32_t& x) { v.u32(x); });
  v.check(n_wall_contacts <= uint64_t{kWalls} * n && n_sliding <= n_contacts + n_wall_contacts);
  v.check(keep_value(v, w.any_unforced, [&](uint8_t& x) { v.u8(x); }) <= 1);

  Ledger<R>& L = w.ledger;
  v.check(keep_value(v, L.started, [&](uint8_t& x) { v.u8(x); }) <= 1);
  v.check(keep_value(v, L.start_step, [&](uint64_t& x) { v.u64(x); }) <= step);
  v.real(L.e_initial);
  visit_acc(v, L.w_walls);
  visit_acc(v, L.d_dd);
  visit_acc(v, L.d_dw);
  visit_acc(v, L.d_visc);
  v.real(L.step_w_walls);
  v.real(L.step_d_dd);
  v.real(L.step_d_dw);
  v.real(L.step_d_visc);

  // Every disc has a positive size, mass and inertia, within the world's radius bound;
  // the glued discs are those the belts count.
  uint32_t glued_seen[2] = {0, 0};
  auto positive = [&](R& f) { v.check(keep_value(v, f, [&](R& x) { v.real(x); }) > R(0)); };
  for (uint32_t i = 0; i < n && v.ok(); ++i) {
    Body<R>& b = w.body[i];
    v.real(b.x);
    v.real(b.y);
    v.real(b.vx);
    v.real(b.vy);
    v.real(b.omega);
    const R r = keep_value(v, b.r, [&](R& x) { v.real(x); });
    v.check(r > R(0) && !(r_bound < r));
    v.real(w.acc[i].x);
    v.real(w.acc[i].y);
    v.real(w.acc[i].z);
    v.real(w.acc[i].theta);
    positive(w.mass[i]);
    positive(w.inertia[i]);
    positive(b.inv_mass);
    positive(b.inv_inertia);
    for (int k = 0; k < kWalls; ++k) v.real(w.wall_fs[i][k]);
    for (int k = 0; k < kWalls; ++k) v.measure(w.wall_diss[i][k]);
    v.u8(w.wall_mask[i]);  // any byte: touching bits 0-3, sliding bits 4-7
    v.check(keep_value(v, w.unforced[i], [&](uint8_t& x) { v.u8(x); }) <= 1);
    if (drives) {
      const uint8_t g = keep_value(v, w.glued[i], [&](uint8_t& x) { v.u8(x); });
      v.check(g <= 2);  // 0 free, 1 the bottom belt's, 2 the top's
      if (g == 1 || g == 2) ++glued_seen[g - 1];
    }
  }
  if (drives && V::kLoads) v.check(glued_seen[0] == n_glued[0] && glued_seen[1] == n_glued[1]);

  // Contacts with history, in (i, j) order. A loader puts them in the current buffer
  // as the whole list (np = m); the next step's rebuild carries their history over.
  uint32_t m = V::kLoads ? 0 : pairs_with_state(w);
  v.count(m, 1);
  const uint8_t buf = V::kLoads ? 0 : w.cur;  // a loader fills buffer 0
  uint32_t q_out = 0;
  for (uint32_t k = 0; (V::kLoads ? q_out < m : k < w.np) && v.ok(); ++k) {
    const uint32_t slot = V::kLoads ? q_out : k;
    if (!V::kLoads && !pair_has_state(w, slot)) continue;
    PairIJ& pr = w.pairs[buf][slot];
    v.contact(pr.i, pr.j, n);
    v.real(w.pair_fs[buf][slot]);
    v.measure(w.pair_diss[buf][slot]);
    v.check(keep_value(v, w.pair_flags[buf][slot], [&](uint8_t& x) { v.u8(x); }) <= (kTouching | kSliding));
    ++q_out;
  }
  if (v.store() && v.ok()) {
    w.n = n;
    w.np = m;
  }
}

}  // namespace dem
#endif
