// api.cpp - the C ABI (dem.h): argument checks, then dispatch to World<R>.
//
// Rule: every function validates everything before it changes anything, so a call
// that returns an error has left the world exactly as it was.
#include "contact_law.h"
#include "cpu.h"
#include "dem.h"
#include "measure.h"
#include "neighbor.h"
#include "params.h"
#include "prepare.h"
#include "protocol.h"
#include "snapshot.h"
#include "step.h"
#include "world.h"

using namespace dem;

namespace {

using WorldD = World<double>;
using WorldF = World<Fixed>;

// A DEM_TINY build (world.h) has fixed-point worlds only: no double code is reached, so
// the linker drops it.
#if DEM_TINY
#define DEM_IF_DOUBLE(...)
#else
#define DEM_IF_DOUBLE(...) __VA_ARGS__
#endif

// ---- Dispatch on the number type ------------------------------------------------------
// Every World<R> starts with magic and number at the same offsets (static_asserts in
// world.h), so a handle is told apart before its type is known. Each C function is one
// generic lambda run on the world as its own type: one body for every number type.

// The number type behind a handle: DEM_NUMBER_* or -1 when the memory holds no world.
inline int world_number(const dem_world* h) {
  uint64_t magic;
  int32_t number;
  __builtin_memcpy(&magic, h, sizeof magic);
  __builtin_memcpy(&number, reinterpret_cast<const unsigned char*>(h) + offsetof(WorldD, number), sizeof number);
  if (magic != kWorldMagic) return -1;
  return (number == DEM_NUMBER_DOUBLE || number == DEM_NUMBER_FIXED) ? number : -1;
}

template <class F>
inline dem_status with_world(dem_world* h, F&& f) {
  if (!h) return DEM_ERR_NULL;
  switch (world_number(h)) {
    DEM_IF_DOUBLE(case DEM_NUMBER_DOUBLE: return f(*reinterpret_cast<WorldD*>(h));)
    case DEM_NUMBER_FIXED: return f(*reinterpret_cast<WorldF*>(h));
    default: return DEM_ERR_NOT_WORLD;
  }
}
template <class F>
inline dem_status with_world(const dem_world* h, F&& f) {
  if (!h) return DEM_ERR_NULL;
  switch (world_number(h)) {
    DEM_IF_DOUBLE(case DEM_NUMBER_DOUBLE: return f(*reinterpret_cast<const WorldD*>(h));)
    case DEM_NUMBER_FIXED: return f(*reinterpret_cast<const WorldF*>(h));
    default: return DEM_ERR_NOT_WORLD;
  }
}
// For the calls that return a value instead of a status: `none` for a non-world.
template <class T, class F>
inline T with_world_or(const dem_world* h, T none, F&& f) {
  if (!h) return none;
  switch (world_number(h)) {
    DEM_IF_DOUBLE(case DEM_NUMBER_DOUBLE: return f(*reinterpret_cast<const WorldD*>(h));)
    case DEM_NUMBER_FIXED: return f(*reinterpret_cast<const WorldF*>(h));
    default: return none;
  }
}

// ---- Conversions at the boundary -------------------------------------------------------
// Inputs: false when the double does not fit R (fixed point: |v| rounds to 2^31 or more).
inline bool to_r(double v, double* out) {
  *out = v;
  return true;
}
inline bool to_r(double v, Fixed* out) { return Fixed::from_double_checked(v, out); }
template <class R>
inline double to_d(R v) {
  return Num<R>::to_double(v);
}
inline double to_d(FixedWide v) { return v.to_double(); }  // a fixed-point ledger sum

inline bool fin(double v) { return is_finite(v); }

// A checked input in R: DEM_OK, or DEM_ERR_RANGE when it does not fit, or when it had to
// be > 0 (positive) and rounded to 0. The first error wins.
template <class R>
struct Inputs {
  dem_status status = DEM_OK;
  R get(double v, bool positive = false) {
    R r = R(0);
    if (!to_r(v, &r) || (positive && !(r > R(0)))) status = status == DEM_OK ? DEM_ERR_RANGE : status;
    return r;
  }
};

// The integer in an enum field written by a C caller: reading it as the C++ enum type
// would be undefined for values outside the enumerators, so copy its bytes.
template <class E>
inline int enum_int(const E& e) {
  static_assert(sizeof(E) == sizeof(int), "C enums are int-sized");
  int v;
  __builtin_memcpy(&v, &e, sizeof v);
  return v;
}

// The vector level a world of this definition runs on (kSimd*), or 0 when the processor
// (or the number type) lacks the level asked for. Results are the same on every level.
// A fixed-point world has two: scalar, and AVX-512 (its disc-disc pass eight pairs at a
// time, fixed_lanes.h); SSE2 and AVX2 have no fixed-point lanes.
inline uint8_t simd_level(const dem_params& d) {
  const bool floating = enum_int(d.number) == DEM_NUMBER_DOUBLE;
  uint8_t best = kSimdScalar;
  if (floating && DEM_PAIR_SIMD) best = kSimdSse2;
  if (floating && DEM_PAIR_AVX2 && cpu_has_avx2()) best = kSimdAvx2;
  if (DEM_PAIR_AVX512 && cpu_has_avx512()) best = kSimdAvx512;
  switch (enum_int(d.simd)) {
    case DEM_SIMD_SCALAR: return kSimdScalar;
    case DEM_SIMD_SSE2: return floating && best >= kSimdSse2 ? kSimdSse2 : 0;
    case DEM_SIMD_AVX2: return floating && best >= kSimdAvx2 ? kSimdAvx2 : 0;
    case DEM_SIMD_AVX512: return best >= kSimdAvx512 ? kSimdAvx512 : 0;
    default: return best;
  }
}

// The minimum image is unique for pairs of discs up to radius rmax.
template <class R>
inline bool period_fits(const World<R>& w, R rmax) {
  const R two = Num<R>::from_int(2);
  return two * (two * rmax + w.p.skin) < w.p.period;
}

// Disc constants in R, with the resolved inertia (0: uniform disc, m r^2 / 2).
template <class R>
struct DiscConstants {
  R r, m, inertia;
};
// A refused input: the status, with the field and rule in *why.
inline dem_status fail(dem_refusal* why, dem_status s, const char* field, const char* rule) {
  refuse(why, field, rule);
  return s;
}

template <class R>
dem_status disc_constants_in(double r, double m, double inertia, DiscConstants<R>* out, dem_refusal* why,
                             const char* rf = "dem_disc_def.r", const char* mf = "dem_disc_def.m",
                             const char* inf = "dem_disc_def.inertia") {
  if (!fin(r)) return fail(why, DEM_ERR_NOT_FINITE, rf, "must be finite");
  if (!fin(m)) return fail(why, DEM_ERR_NOT_FINITE, mf, "must be finite");
  if (!fin(inertia)) return fail(why, DEM_ERR_NOT_FINITE, inf, "must be finite");
  if (!(r > 0.0)) return fail(why, DEM_ERR_RANGE, rf, "must be > 0");
  if (!(m > 0.0)) return fail(why, DEM_ERR_RANGE, mf, "must be > 0");
  if (inertia < 0.0) return fail(why, DEM_ERR_RANGE, inf, "must be >= 0 (0: a uniform disc)");
  Inputs<R> in;
  DiscConstants<R> c;
  c.r = in.get(r, true);
  if (in.status != DEM_OK) return fail(why, in.status, rf, "does not fit the fixed-point type, or rounds to 0");
  c.m = in.get(m, true);
  if (in.status != DEM_OK) return fail(why, in.status, mf, "does not fit the fixed-point type, or rounds to 0");
  c.inertia = inertia == 0.0 ? R(0) : in.get(inertia, true);
  if (in.status != DEM_OK) return fail(why, in.status, inf, "does not fit the fixed-point type, or rounds to 0");
  if (inertia == 0.0) c.inertia = Num<R>::from_ratio(1, 2) * c.m * c.r * c.r;
  const R one = Num<R>::from_int(1);
  // Underflow/overflow of m r^2 / 2, and reciprocals that do not fit R.
  if (!(c.inertia > R(0)) || !is_finite(c.inertia) || !is_finite(one / c.m) || !is_finite(one / c.inertia))
    return fail(why, DEM_ERR_RANGE, inf, "the inertia or a reciprocal (1/m, 1/I) does not fit the number type");
  *out = c;
  return DEM_OK;
}

template <class R>
struct DiscIn {
  DiscConstants<R> c;
  R x, y, theta, vx, vy, omega;
};

// A disc definition against world w, converted to R.
template <class R>
dem_status disc_in(const World<R>& w, const dem_disc_def* d, DiscIn<R>* out, dem_refusal* why) {
  const double v[] = {d->x, d->y, d->theta, d->vx, d->vy, d->omega};
  const char* names[] = {"dem_disc_def.x", "dem_disc_def.y", "dem_disc_def.theta",
                         "dem_disc_def.vx", "dem_disc_def.vy", "dem_disc_def.omega"};
  for (int k = 0; k < 6; ++k)
    if (!fin(v[k])) return fail(why, DEM_ERR_NOT_FINITE, names[k], "must be finite");
  DiscIn<R> q;
  dem_status s = disc_constants_in(d->r, d->m, d->inertia, &q.c, why);
  if (s != DEM_OK) return s;
  R* dst[] = {&q.x, &q.y, &q.theta, &q.vx, &q.vy, &q.omega};
  const R huge = Num<R>::huge();
  for (int k = 0; k < 6; ++k) {
    Inputs<R> in;
    *dst[k] = in.get(v[k]);
    if (in.status != DEM_OK || !(*dst[k] < huge && *dst[k] > -huge))
      return fail(why, DEM_ERR_RANGE, names[k], "must be of magnitude below 1e150 (fixed point: the state bound)");
  }
  const Wall<R>* wl = w.walls;
  if (w.p.periodic_x) {
    if (!(q.x >= wl[DEM_WALL_LEFT].pos && q.x < wl[DEM_WALL_RIGHT].pos))
      return fail(why, DEM_ERR_GEOMETRY, "dem_disc_def.x", "must be in [left, right) of the periodic box");
    // Minimum image must be unique for the largest pair cut-off (r_bound bounds the
    // other radii in O(1); it may exceed them after a disc shrank, which only errs on
    // the side of refusing).
    if (!period_fits(w, num_max(q.c.r, w.r_bound)))
      return fail(why, DEM_ERR_GEOMETRY, "dem_disc_def.r", "too large for the period: 2 (2 r_max + skin) < period");
  } else if (!(q.x >= wl[DEM_WALL_LEFT].pos && q.x <= wl[DEM_WALL_RIGHT].pos)) {
    return fail(why, DEM_ERR_GEOMETRY, "dem_disc_def.x", "must lie between the left and right walls");
  }
  if (!(q.y >= wl[DEM_WALL_BOTTOM].pos && q.y <= wl[DEM_WALL_TOP].pos))
    return fail(why, DEM_ERR_GEOMETRY, "dem_disc_def.y", "must lie between the bottom and top walls");
  *out = q;
  return DEM_OK;
}

// The near-pair list is a cache of the positions, not state: a reader rebuilds it when a
// change (or the absence of any step yet) left it stale, so it sees every contact.
// Results never depend on when the list was built.
template <class R>
dem_status ensure_list(const World<R>& w) {
  if (w.list_valid) return DEM_OK;
  return rebuild_pairs(const_cast<World<R>&>(w));
}

template <class R>
void write_disc(World<R>& w, uint32_t id, const DiscIn<R>& d) {
  const uint8_t keep_mask = w.wall_mask[id];
  const R keep_fs[kWalls] = {w.wall_fs[id][0], w.wall_fs[id][1], w.wall_fs[id][2], w.wall_fs[id][3]};
  const bool existing = id < w.n;
  disc_init(w, id, d.x, d.y, d.c.r, d.c.m, d.c.inertia);
  if (existing) {  // dem_set_disc keeps the wall histories (see dem.h)
    for (int k = 0; k < kWalls; ++k) w.wall_fs[id][k] = keep_fs[k];
    w.wall_mask[id] = keep_mask;
  }
  w.r_bound = num_max(w.r_bound, d.c.r);
  w.acc[id].theta = d.theta;
  w.body[id].vx = d.vx;
  w.body[id].vy = d.vy;
  w.body[id].omega = d.omega;
  w.list_valid = 0;
  w.ledger.started = 0;
  ++w.epoch;
}

// The geometry and forces of a contact of disc a, as dem_contact reports them.
template <class R>
void write_contact(const Body<R>& a, const ContactGeom<R>& g, dem_contact* out) {
  out->cx = to_d(a.x + g.a * g.nx);
  out->cy = to_d(a.y + g.a * g.ny);
  out->nx = to_d(g.nx);
  out->ny = to_d(g.ny);
  out->overlap = to_d(g.h);
  out->fn = to_d(g.fn);
  out->fs = to_d(g.fs);
}

// Caches and bookkeeping that are not state, as after init (list rebuilt next step).
template <class R>
void reset_caches(World<R>& w) {
  w.epoch = 1;
  w.list_valid = 0;
  w.skin_used = w.p.skin;
  w.rebuild_limit = R(0);
  w.travel = R(0);
  w.next_move = R(0);
  w.n_rebuilds = 0;
  w.n_rechecks = 0;
  w.recheck_kept = w.recheck_backoff = w.recheck_skip = 0;
  w.finish_pending = 0;
  w.max_speed2 = R(0);
  // The level asked for, or (a snapshot from a processor with more) the best this one
  // has: the results are the same on every level.
  const uint8_t level = simd_level(w.def);
  if (level) {
    w.simd = level;
  } else {
    dem_params best = w.def;
    best.simd = DEM_SIMD_AUTO;
    w.simd = simd_level(best);
  }
}

// Capacities in range, and the block they need (the same for every number type: the
// element sizes do not depend on R, so a caller need not know the type to provide the
// memory). 0 when out of range.
inline bool caps_in(const dem_capacities* c, Caps* out) {
  if (!c) return false;
  if (c->max_discs < 1 || c->max_discs > kCapLimit || c->max_pairs < 1 || c->max_pairs > kCapLimit ||
      c->max_cells < 1 || c->max_cells > kCapLimit)
    return false;
  *out = Caps{c->max_discs, c->max_pairs, c->max_cells};
  return true;
}
inline uint64_t caps_bytes(const Caps& c) {
  return DEM_WORLD_BYTES(uint64_t(c.discs), uint64_t(c.pairs), uint64_t(c.cells));
}
inline dem_capacities default_caps() {
  dem_capacities c;
  c.max_discs = DEM_MAX_DISCS;
  c.max_pairs = DEM_MAX_PAIRS;
  c.max_cells = DEM_MAX_CELLS;
  return c;
}
static_assert(uint64_t(DEM_MAX_DISCS) >= 1 && uint64_t(DEM_MAX_DISCS) <= kCapLimit && uint64_t(DEM_MAX_PAIRS) >= 1 &&
                  uint64_t(DEM_MAX_PAIRS) <= kCapLimit && uint64_t(DEM_MAX_CELLS) >= 1 &&
                  uint64_t(DEM_MAX_CELLS) <= kCapLimit,
              "default capacities (dem_config.h) out of range");
inline bool memory_fits(const void* mem, size_t bytes, const Caps& c) {
  const uint64_t need = caps_bytes(c);
  return need <= SIZE_MAX && bytes >= need && reinterpret_cast<uintptr_t>(mem) % alignof(WorldD) == 0;
}

// MXCSR's flush-to-zero (bit 15), denormals-are-zero (bit 6) and rounding control
// (bits 13-14, 0 = to nearest): any of them makes results differ from a standard IEEE
// machine. (Other targets: no known flag to read.)
bool fp_env_standard() {
#if defined(__x86_64__) || (defined(__i386__) && defined(__SSE2__))
  uint32_t csr = 0;
  __asm__ volatile("stmxcsr %0" : "=m"(csr));
  return (csr & ((1u << 15) | (1u << 6) | (3u << 13))) == 0;
#else
  return true;
#endif
}

template <class R>
void world_init(World<R>& w, const dem_params& def, const Params<R>& p) {
  w.magic = 0;  // not a world until fully written
  w.number = enum_int(def.number);
  w.def = def;
  w.p = p;
  w.n = 0;
  w.any_unforced = 0;
  w.r_bound = R(0);
  w.step = 0;
  rng_seed(&w.rng, def.seed);
  Inputs<R> in;  // the positions were checked by params_in
  const R pos[kWalls] = {in.get(def.box_left), in.get(def.box_right), in.get(def.box_bottom), in.get(def.box_top)};
  for (int k = 0; k < kWalls; ++k) {
    Wall<R>& wall = w.walls[k];
    wall.pos = pos[k];
    wall.ux = wall.uy = wall.target = wall.fx = wall.fy = wall.moved = R(0);
    wall.has_target = 0;
    wall.present = !(def.periodic_x && (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT));
  }
  w.proto = Protocol<R>{R(0), R(0), R(0), R(0), R(0), R(0), 0, R(0), R(0), R(0), 0, R(0), R(0), 0};
  w.phase = DEM_PHASE_IDLE;
  w.phase_start = 0;
  w.np = 0;
  w.n_near_wall = 0;
  w.cur = 0;
  reset_caches(w);
  w.n_contacts = w.n_wall_contacts = w.n_sliding = 0;
  w.warnings = 0;
  w.first_warning_step = 0;
  w.warning_step[0] = w.warning_step[1] = 0;
  w.halted = DEM_OK;
  w.halt = Halt<R>{0, 0, 0, 0, R(0), R(0), R(0), R(0)};
  w.drive = Drive<R>{R(0), R(0), R(0), R(0), R(0), R(0), {0, 0}, 0};
  w.refusal = no_refusal();
  using Acc = typename Num<R>::Acc;
  w.ledger = Ledger<R>{0, 0, R(0), Acc(0), Acc(0), Acc(0), Acc(0), R(0), R(0), R(0), R(0)};
  // Raised at step 0; not for a fixed-point world, which computes in integers only.
  if (Num<R>::kFloatingPoint && !fp_env_standard()) w.warnings = DEM_WARN_FP_ENV;
  w.magic = kWorldMagic;
}

template <class R>
dem_status init_as(void* mem, size_t bytes, const dem_params& def, const Caps& caps, dem_world** out,
                   dem_refusal* why) {
  if (!memory_fits(mem, bytes, caps)) return DEM_ERR_BUFFER;
  Params<R> p;
  const dem_status s = params_convert(def, &p, why);
  if (s != DEM_OK) return s;
  if (def.periodic_x && !(Num<R>::from_int(2) * p.skin < p.period)) {
    refuse(why, "box_right", "periodic: the period must exceed 2 skin");
    return DEM_ERR_GEOMETRY;
  }
  if (!simd_level(def)) {
    refuse(why, "simd", "this processor lacks that vector level");
    return DEM_ERR_RANGE;
  }
  World<R>& w = *static_cast<World<R>*>(mem);
  w.magic = 0;  // not a world until fully written
  w.cap = caps;
  w.bytes = world_layout(w, caps);
  world_init(w, def, p);
  *out = reinterpret_cast<dem_world*>(&w);
  return DEM_OK;
}

template <class R>
dem_status load_as(void* mem, size_t bytes, const uint8_t* in, size_t len, const dem_params& def, const Caps* want,
                   dem_world** out) {
  Params<R> p;
  if (params_convert(def, &p, nullptr) != DEM_OK) return DEM_ERR_CORRUPT;  // checksummed, but not a definition of R
  // Every check first, on a header of our own laid out for the capacities (the caller's
  // memory is not touched): the snapshot's own capacities unless others were asked for.
  World<R> scratch;
  SnapshotCaps sc;
  dem_status s = snapshot_caps_of<R>(in, len, &sc);
  if (s != DEM_OK) return s;
  const Caps caps = want ? *want : sc.saved;
  if (sc.needed.discs > caps.discs || sc.needed.pairs > caps.pairs) return DEM_ERR_CAPACITY;
  if (!memory_fits(mem, bytes, caps)) return DEM_ERR_BUFFER;
  scratch.cap = caps;
  world_layout(scratch, caps);
  s = snapshot_read(scratch, in, len, false);  // checks everything, writes nothing
  if (s != DEM_OK) return s;
  World<R>& w = *static_cast<World<R>*>(mem);
  w.magic = 0;
  w.number = enum_int(def.number);
  w.cap = caps;
  w.bytes = world_layout(w, caps);
  s = snapshot_read(w, in, len, true);
  if (s != DEM_OK) return s;  // cannot happen after the same pass succeeded
  w.p = p;
  w.cur = 0;
  reset_caches(w);
  w.refusal = no_refusal();
  w.magic = kWorldMagic;
  *out = reinterpret_cast<dem_world*>(&w);
  return DEM_OK;
}

// The checks of a snapshot before its payload is read: header, definition, number type.
dem_status snapshot_definition(const uint8_t* in, size_t len, dem_params* def) {
  dem_status s = snapshot_header(in, len);
  if (s != DEM_OK) return s;
  s = snapshot_params(in, len, def);
  if (s != DEM_OK) return s;
  if (params_check(def, nullptr) != DEM_OK) return DEM_ERR_CORRUPT;  // a checksummed snapshot with a bad definition
  if (static_cast<uint32_t>(enum_int(def->number)) != snapshot_number(in)) return DEM_ERR_CORRUPT;  // header and payload disagree
  return DEM_OK;
}

dem_status snapshot_load_any(void* mem, size_t bytes, const Caps* want, const void* snap, size_t len,
                             dem_world** out) {
  if (!mem || !snap || !out) return DEM_ERR_NULL;
  const uint8_t* in = static_cast<const uint8_t*>(snap);
  dem_params def;
  const dem_status s = snapshot_definition(in, len, &def);
  if (s != DEM_OK) return s;
  if (enum_int(def.number) == DEM_NUMBER_FIXED) return load_as<Fixed>(mem, bytes, in, len, def, want, out);
  DEM_IF_DOUBLE(return load_as<double>(mem, bytes, in, len, def, want, out);)
  return DEM_ERR_VERSION;  // DEM_TINY: a double snapshot is another number type
}

// A dem_rsa_def checked and converted (every size it can draw a valid disc).
template <class R>
dem_status rsa_sizes_in(const dem_rsa_def& def, RsaSizes<R>* out, dem_refusal* why) {
  if (def.max_failures == 0) return fail(why, DEM_ERR_RANGE, "dem_rsa_def.max_failures", "must be >= 1");
  if (!fin(def.density)) return fail(why, DEM_ERR_NOT_FINITE, "dem_rsa_def.density", "must be finite");
  if (def.density < 0.0) return fail(why, DEM_ERR_RANGE, "dem_rsa_def.density", "must be >= 0");
  // A table, or a density, fixes the inertia (uniform discs): a given one is refused.
  if ((def.radii || def.density > 0.0) && def.inertia != 0.0)
    return fail(why, DEM_ERR_RANGE, "dem_rsa_def.inertia", "must be 0 with a radius table or a density (uniform discs)");
  if (def.radii && def.n_radii == 0) return fail(why, DEM_ERR_RANGE, "dem_rsa_def.n_radii", "must be >= 1 with a table");
  RsaSizes<R> sz;
  Inputs<R> in;
  sz.density = in.get(def.density, def.density > 0.0);
  if (in.status != DEM_OK)
    return fail(why, in.status, "dem_rsa_def.density", "does not fit the fixed-point type, or rounds to 0");
  DiscConstants<R> c;
  // The one size, or the mass shared by every size of the table.
  const dem_status s = disc_constants_in(def.radii ? 1.0 : def.r, def.m, def.radii ? 0.0 : def.inertia, &c, why,
                                         "dem_rsa_def.r", "dem_rsa_def.m", "dem_rsa_def.inertia");
  if (s != DEM_OK) return s;
  sz.r = sz.r_max = c.r;
  sz.m = c.m;
  sz.inertia = c.inertia;
  if (def.radii) {
    sz.table = def.radii;
    sz.n_table = def.n_radii;
    sz.r_max = R(0);
  }
  // Every size the call can draw must make a valid disc (mass from the density too).
  for (uint32_t k = 0; k < (def.radii ? def.n_radii : 1u); ++k) {
    R r = sz.r;
    if (def.radii) {
      const double rk = def.radii[k];
      if (!fin(rk)) return fail(why, DEM_ERR_NOT_FINITE, "dem_rsa_def.radii", "every entry must be finite");
      if (!(rk > 0.0)) return fail(why, DEM_ERR_RANGE, "dem_rsa_def.radii", "every entry must be > 0");
      r = in.get(rk, true);
      if (in.status != DEM_OK)
        return fail(why, in.status, "dem_rsa_def.radii", "an entry does not fit the fixed-point type, or rounds to 0");
    }
    if (!rsa_disc_valid(sz, r))
      return fail(why, DEM_ERR_RANGE, def.radii ? "dem_rsa_def.radii" : "dem_rsa_def.r",
                  "gives a disc whose mass, inertia or their reciprocals do not fit the number type");
    sz.r_max = num_max(sz.r_max, r);
  }
  *out = sz;
  return DEM_OK;
}

// n steps of one_step(w, more) (dem_step's, dem_step_joined's and dem_step_parallel's
// loop; more: another step follows in this call); *out_done the steps taken. A step is
// taken when it advanced the step count (world_step_t): so is one that halts the world
// after its move (its result not finite, beyond a stability limit, or for
// dem_step_joined a list that did not fit), not a refused one, nor dem_step_joined's
// joined sweep that finds the last step's state not finite.
template <class W, class F>
dem_status step_n(W& w, uint32_t n, uint32_t* out_done, F&& one_step) {
  if (w.halted != DEM_OK) return w.halted;  // nothing done
  const uint64_t start = w.step;
  dem_status s = DEM_OK;
  for (uint32_t k = 0; k < n && s == DEM_OK; ++k) s = one_step(w, k + 1 < n);
  if (out_done) *out_done = static_cast<uint32_t>(w.step - start);
  return s;
}

}  // namespace

extern "C" {

const char* dem_status_str(dem_status s) {
  switch (s) {
    case DEM_OK: return "ok";
    case DEM_END: return "no more items";
    case DEM_ERR_NULL: return "a required pointer is null";
    case DEM_ERR_NOT_FINITE: return "a number is NaN or infinite";
    case DEM_ERR_RANGE: return "a value is outside its allowed range";
    case DEM_ERR_CAPACITY: return "a capacity of the world (dem_capacities: discs, near pairs) would be exceeded";
    case DEM_ERR_BUFFER: return "the memory given is too small or misaligned";
    case DEM_ERR_NOT_WORLD: return "the pointer does not hold an initialised world";
    case DEM_ERR_INDEX: return "disc or wall index out of range";
    case DEM_ERR_STATE: return "the call is not valid in the world's current state";
    case DEM_ERR_GEOMETRY: return "a disc lies outside the box, or the periodic box is too narrow";
    case DEM_ERR_UNSTABLE: return "the state became non-finite (unstable run): the world is halted";
    case DEM_ERR_CORRUPT: return "the snapshot is truncated, padded or fails its checksum";
    case DEM_ERR_VERSION: return "the snapshot has another format version or number type";
    case DEM_ERR_TIMESTEP:
      return "dt is beyond a contact's stability limit (friction_law rate): the world is halted (dem_get_halt)";
    case DEM_STATUS_COUNT: break;
  }
  return "unknown status";
}

const char* dem_phase_str(dem_phase ph) {
  switch (ph) {
    case DEM_PHASE_IDLE: return "idle";
    case DEM_PHASE_COMPACT: return "compact";
    case DEM_PHASE_REST: return "rest";
    case DEM_PHASE_SHEAR: return "shear";
  }
  return "unknown";
}

dem_params dem_default_params(void) { return params_default(); }

dem_status dem_params_check(const dem_params* params, dem_refusal* out) {
  dem_refusal why = no_refusal();
  dem_status s = params_check(params, &why);
  if (s == DEM_OK) {
    const bool fixed = enum_int(params->number) == DEM_NUMBER_FIXED;
    uint8_t scratch[sizeof(Params<double>) > sizeof(Params<Fixed>) ? sizeof(Params<double>) : sizeof(Params<Fixed>)];
#if DEM_TINY
    (void)fixed;  // params_check refused the double type
    s = params_convert(*params, reinterpret_cast<Params<Fixed>*>(scratch), &why);
#else
    s = fixed ? params_convert(*params, reinterpret_cast<Params<Fixed>*>(scratch), &why)
              : params_convert(*params, reinterpret_cast<Params<double>*>(scratch), &why);
#endif
    if (s == DEM_OK && !simd_level(*params)) {
      refuse(&why, "simd", "this processor lacks that vector level");
      s = DEM_ERR_RANGE;
    }
  }
  if (out) *out = why;
  return s;
}

uint32_t dem_param_count(void) {
  uint32_t n = 0;
  param_rows(&n);
  return n;
}

const dem_param_info* dem_param_get(uint32_t k) {
  uint32_t n = 0;
  const ParamRow* rows = param_rows(&n);
  return k < n ? &rows[k].info : nullptr;
}

dem_capacities dem_default_capacities(uint32_t max_discs) {
  dem_capacities c;
  c.max_discs = max_discs < 1 ? 1 : max_discs > kCapLimit ? kCapLimit : max_discs;
  const uint64_t pairs = 6ull * c.max_discs, cells = 4ull * c.max_discs;
  c.max_pairs = static_cast<uint32_t>(pairs > kCapLimit ? kCapLimit : pairs);
  c.max_cells = static_cast<uint32_t>(cells < 64 ? 64 : cells > kCapLimit ? kCapLimit : cells);
  return c;
}

size_t dem_world_bytes(const dem_capacities* caps) {
  Caps c;
  if (!caps_in(caps, &c)) return 0;
  const uint64_t b = caps_bytes(c);
  return b <= SIZE_MAX ? static_cast<size_t>(b) : 0;
}

size_t dem_world_size(void) {
  const dem_capacities c = default_caps();
  return dem_world_bytes(&c);
}
// Memory aligned to 8 (alignof the world) is accepted; 64 puts every Body on one cache line.
size_t dem_world_align(void) { return 64; }

dem_status dem_world_init_caps(void* mem, size_t bytes, const dem_params* params, const dem_capacities* caps,
                               dem_world** out) {
  if (!mem || !out || !caps) return DEM_ERR_NULL;
  Caps c;
  if (!caps_in(caps, &c)) return DEM_ERR_RANGE;
  const dem_status s = params_check(params, nullptr);
  if (s != DEM_OK) return s;
  if (DEM_TINY || enum_int(params->number) == DEM_NUMBER_FIXED) return init_as<Fixed>(mem, bytes, *params, c, out, nullptr);
  DEM_IF_DOUBLE(return init_as<double>(mem, bytes, *params, c, out, nullptr);)
  return DEM_ERR_RANGE;  // not reached: params_check refused the number
}

dem_status dem_world_init(void* mem, size_t bytes, const dem_params* params, dem_world** out) {
  const dem_capacities c = default_caps();
  return dem_world_init_caps(mem, bytes, params, &c, out);
}

dem_status dem_world_get_capacities(const dem_world* h, dem_capacities* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    *out = dem_capacities{w.cap.discs, w.cap.pairs, w.cap.cells};
    return DEM_OK;
  });
}

dem_status dem_world_get_params(const dem_world* h, dem_params* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    *out = w.def;
    return DEM_OK;
  });
}

dem_disc_def dem_default_disc_def(void) {
  dem_disc_def d;
  d.x = d.y = 0.0;
  d.r = 1.0;
  d.m = 1.0;
  d.inertia = 0.0;
  d.theta = d.vx = d.vy = d.omega = 0.0;
  return d;
}

dem_status dem_add_disc(dem_world* h, const dem_disc_def* def, uint32_t* out_id) {
  return with_world(h, [&](auto& w) {
    using R = decltype(w.r_bound);
    if (!def) return DEM_ERR_NULL;
    if (w.halted != DEM_OK) return DEM_ERR_STATE;
    DiscIn<R> d;
    dem_refusal why = no_refusal();
    const dem_status s = disc_in(w, def, &d, &why);
    if (s != DEM_OK) {
      w.refusal = why;
      return s;
    }
    if (w.n >= w.cap.discs) return DEM_ERR_CAPACITY;
    const uint32_t id = w.n;
    write_disc(w, id, d);
    w.n = id + 1;
    if (out_id) *out_id = id;
    return DEM_OK;
  });
}

dem_status dem_set_disc(dem_world* h, uint32_t id, const dem_disc_def* def) {
  return with_world(h, [&](auto& w) {
    using R = decltype(w.r_bound);
    if (!def) return DEM_ERR_NULL;
    if (id >= w.n) return DEM_ERR_INDEX;
    if (w.halted != DEM_OK) return DEM_ERR_STATE;
    DiscIn<R> d;
    dem_refusal why = no_refusal();
    const dem_status s = disc_in(w, def, &d, &why);
    if (s != DEM_OK) {
      w.refusal = why;
      return s;
    }
    write_disc(w, id, d);
    return DEM_OK;
  });
}

dem_status dem_move_disc(dem_world* h, uint32_t id, double dx, double dy) {
  return with_world(h, [&](auto& w) {
    using R = decltype(w.r_bound);
    if (id >= w.n) return DEM_ERR_INDEX;
    if (w.halted != DEM_OK) return DEM_ERR_STATE;
    if (!fin(dx) || !fin(dy)) return DEM_ERR_NOT_FINITE;
    if (dx == 0.0 && dy == 0.0) return DEM_OK;
    Inputs<R> in;
    const R mx = in.get(dx), my = in.get(dy);
    if (in.status != DEM_OK) return in.status;
    Body<R>& b = w.body[id];
    const R x = b.x + mx, y = b.y + my;
    if (!is_finite(x) || !is_finite(y)) return DEM_ERR_RANGE;
    const Wall<R>* wl = w.walls;
    const bool inside_x = w.p.periodic_x ? (x >= wl[DEM_WALL_LEFT].pos && x < wl[DEM_WALL_RIGHT].pos)
                                         : (x >= wl[DEM_WALL_LEFT].pos && x <= wl[DEM_WALL_RIGHT].pos);
    if (!inside_x || !(y >= wl[DEM_WALL_BOTTOM].pos && y <= wl[DEM_WALL_TOP].pos)) return DEM_ERR_GEOMETRY;
    b.x = x;
    b.y = y;
    w.list_valid = 0;  // the near pairs and near-wall discs are rebuilt from the new position
    w.ledger.started = 0;
    ++w.epoch;
    return DEM_OK;
  });
}

uint32_t dem_disc_count(const dem_world* h) {
  return with_world_or(h, uint32_t(0), [](const auto& w) { return w.n; });
}

dem_status dem_get_disc(const dem_world* h, uint32_t id, dem_disc_state* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    if (id >= w.n) return DEM_ERR_INDEX;
    const auto& b = w.body[id];
    out->x = to_d(b.x);
    out->y = to_d(b.y);
    out->theta = to_d(w.acc[id].theta);
    out->vx = to_d(b.vx);
    out->vy = to_d(b.vy);
    out->omega = to_d(b.omega);
    out->ax = to_d(w.acc[id].x);
    out->ay = to_d(w.acc[id].y);
    out->alpha = to_d(w.acc[id].z);
    out->r = to_d(b.r);
    out->m = to_d(w.mass[id]);
    out->inertia = to_d(w.inertia[id]);
    return DEM_OK;
  });
}

dem_status dem_get_wall(const dem_world* h, dem_wall wall, dem_wall_state* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    if (static_cast<unsigned>(wall) >= static_cast<unsigned>(kWalls)) return DEM_ERR_INDEX;
    const auto& x = w.walls[wall];
    out->position = to_d(x.pos);
    out->ux = to_d(x.ux);
    out->uy = to_d(x.uy);
    out->fx = to_d(x.fx);
    out->fy = to_d(x.fy);
    out->present = x.present;
    return DEM_OK;
  });
}

dem_status dem_set_wall_velocity(dem_world* h, dem_wall wall, double ux, double uy) {
  return with_world(h, [&](auto& w) {
    using R = decltype(w.r_bound);
    if (static_cast<unsigned>(wall) >= static_cast<unsigned>(kWalls)) return DEM_ERR_INDEX;
    if (!fin(ux) || !fin(uy)) return DEM_ERR_NOT_FINITE;
    Inputs<R> in;
    const R u = in.get(ux), v = in.get(uy);
    if (in.status != DEM_OK) return in.status;
    if (!w.walls[wall].present || w.phase != DEM_PHASE_IDLE) return DEM_ERR_STATE;
    w.walls[wall].ux = u;
    w.walls[wall].uy = v;
    ++w.epoch;
    return DEM_OK;
  });
}

dem_rsa_def dem_default_rsa_def(void) {
  dem_rsa_def d;
  d.r = 1.0;
  d.m = 1.0;
  d.inertia = 0.0;
  d.max_failures = 1000;
  d.max_discs = 0xffffffffu;  // no limit but the world's capacity
  d.radii = nullptr;
  d.n_radii = 0;
  d.density = 0.0;
  return d;
}

dem_status dem_fill_rsa(dem_world* h, const dem_rsa_def* def, uint32_t* out_added) {
  return with_world(h, [&](auto& w) {
    using R = decltype(w.r_bound);
    if (!def) return DEM_ERR_NULL;
    if (w.halted != DEM_OK) return DEM_ERR_STATE;
    dem_refusal why = no_refusal();
    RsaSizes<R> sz;
    const dem_status s = rsa_sizes_in(*def, &sz, &why);
    if (s != DEM_OK) {
      w.refusal = why;
      return s;
    }
    return fill_rsa(w, sz, def->max_failures, def->max_discs, out_added);
  });
}

dem_protocol_def dem_default_protocol_def(void) { return protocol_default(); }

dem_status dem_protocol_check(const dem_protocol_def* def, dem_refusal* out) {
  dem_refusal why = no_refusal();
  const dem_status s = protocol_check(def, &why);
  if (out) *out = why;
  return s;
}

dem_status dem_protocol_start(dem_world* h, const dem_protocol_def* def) {
  return with_world(h, [&](auto& w) {
    using R = decltype(w.r_bound);
    if (!def) return DEM_ERR_NULL;
    if (w.halted != DEM_OK) return DEM_ERR_STATE;
    dem_refusal why = no_refusal();
    dem_status s = protocol_check(def, &why);
    Protocol<R> q;
    if (s == DEM_OK) s = protocol_convert(*def, &q, &why);
    if (s == DEM_OK) {
      s = protocol_start(w, q);
      if (s != DEM_OK) refuse(&why, "target_width", "the target box must fit the current box (periodic: target_width = the period)");
    }
    if (s != DEM_OK) w.refusal = why;
    return s;
  });
}

dem_status dem_protocol_stop(dem_world* h) {
  return with_world(h, [&](auto& w) {
    protocol_stop(w);
    return DEM_OK;
  });
}

dem_phase dem_world_phase(const dem_world* h) {
  return with_world_or(h, DEM_PHASE_IDLE, [](const auto& w) { return static_cast<dem_phase>(w.phase); });
}

uint64_t dem_phase_start_step(const dem_world* h) {
  return with_world_or(h, uint64_t(0), [](const auto& w) { return w.phase_start; });
}

uint64_t dem_world_step(const dem_world* h) {
  return with_world_or(h, uint64_t(0), [](const auto& w) { return w.step; });
}

uint32_t dem_world_warnings(const dem_world* h) {
  return with_world_or(h, uint32_t(0), [](const auto& w) { return w.warnings; });
}

dem_status dem_step(dem_world* h, uint32_t n, uint32_t* out_done) {
  if (out_done) *out_done = 0;
  return with_world(h, [&](auto& w) { return step_n(w, n, out_done, [](auto& x, bool) { return world_step(x); }); });
}

dem_status dem_step_joined(dem_world* h, uint32_t n, uint32_t* out_done) {
  if (out_done) *out_done = 0;
  return with_world(h, [&](auto& w) {
    return step_n(w, n, out_done, [](auto& x, bool more) { return world_step_joined(x, more); });
  });
}

size_t dem_step_scratch_bytes(const dem_world* h) {
  return with_world_or(h, size_t(0), [](const auto& w) {
    const uint64_t b = step_scratch_bytes(w);
    return b <= SIZE_MAX ? static_cast<size_t>(b) : SIZE_MAX;
  });
}

dem_status dem_step_parallel(dem_world* h, uint32_t n, uint32_t* out_done, const dem_executor* ex, void* scratch,
                             size_t scratch_bytes) {
  if (out_done) *out_done = 0;
  return with_world(h, [&](auto& w) {
    if (!ex || !ex->run || !scratch) return DEM_ERR_NULL;
    if (ex->threads == 0) return DEM_ERR_RANGE;
    if (DEM_TINY) return DEM_ERR_STATE;  // a build without the parallel step (world.h)
    if (scratch_bytes < step_scratch_bytes(w) || reinterpret_cast<uintptr_t>(scratch) % 8 != 0) return DEM_ERR_BUFFER;
    return step_n(w, n, out_done, [&](auto& x, bool) { return world_step_parallel(x, *ex, scratch); });
  });
}

dem_status dem_get_stats(const dem_world* h, dem_stats* out) {
  return with_world(h, [&](const auto& w) {
    using R = decltype(w.r_bound);
    if (!out) return DEM_ERR_NULL;
    out->step = w.step;
    out->time = static_cast<double>(w.step) * to_d(w.p.dt);
    out->phase = static_cast<dem_phase>(w.phase);
    out->n_discs = w.n;
    out->n_contacts = w.n_contacts;
    out->n_wall_contacts = w.n_wall_contacts;
    out->n_sliding = w.n_sliding;
    out->n_pairs = w.np;
    out->n_rebuilds = w.n_rebuilds;
    out->n_rechecks = w.n_rechecks;
    R s2 = R(0);
    for (uint32_t i = 0; i < w.n; ++i)
      if (!w.glued[i]) s2 = num_max(s2, disc_speed2(w.body[i]));  // glued discs: part of a belt
    out->kinetic_energy = to_d(kinetic_energy(w));
    out->max_speed = to_d(Num<R>::sqrt(s2));
    out->warnings = w.warnings;
    out->first_warning_step = w.first_warning_step;
    out->deep_overlap_step = w.warning_step[0];
    out->rest_timeout_step = w.warning_step[1];
    return DEM_OK;
  });
}

dem_status dem_contact_next(const dem_world* h, dem_contact_cursor* cur, dem_contact* out) {
  return with_world(h, [&](const auto& w) {
    using R = decltype(w.r_bound);
    if (!cur || !out) return DEM_ERR_NULL;
    if (cur->stamp == 0) {
      cur->stamp = w.epoch;
      cur->stage = 0;
      cur->index = 0;
    } else if (cur->stamp != w.epoch) {
      return DEM_ERR_STATE;
    }
    const dem_status ls = ensure_list(w);
    if (ls != DEM_OK) return ls;
    ContactGeom<R> g;
    if (cur->stage == 0) {
      while (cur->index < w.np) {
        const uint32_t k = cur->index++;
        R aj;
        if (!pair_contact(w, k, &g, &aj)) continue;
        const PairIJ pr = w.pairs[w.cur][k];
        write_contact(w.body[pr.i], g, out);
        out->kind = DEM_CONTACT_DISC;
        out->i = pr.i;
        out->j = pr.j;
        out->sliding = (w.pair_flags[w.cur][k] & kSliding) ? 1 : 0;
        out->dissipation = to_d(w.pair_diss[w.cur][k]);
        return DEM_OK;
      }
      cur->stage = 1;
      cur->index = 0;
    }
    // Disc-wall contacts: stage 1 + wall, index the disc (disc x wall would overflow a
    // 32-bit counter in a world of more than 2^30 discs).
    while (cur->stage >= 1 && cur->stage <= static_cast<uint32_t>(kWalls)) {
      if (cur->index >= w.n) {
        cur->stage = kWalls + 1;
        break;
      }
      const uint32_t i = cur->index;
      const int k = static_cast<int>(cur->stage - 1);
      if (++cur->stage > static_cast<uint32_t>(kWalls)) {
        cur->stage = 1;
        ++cur->index;
      }
      if (!wall_contact_geom(w, i, k, &g)) continue;
      write_contact(w.body[i], g, out);
      out->kind = DEM_CONTACT_WALL;
      out->i = i;
      out->j = static_cast<uint32_t>(k);
      out->sliding = (w.wall_mask[i] & (16u << k)) ? 1 : 0;
      out->dissipation = to_d(w.wall_diss[i][k]);
      return DEM_OK;
    }
    return DEM_END;
  });
}

dem_status dem_reset_contact_dissipation(dem_world* h) {
  return with_world(h, [&](auto& w) {
    using R = decltype(w.r_bound);
    for (uint32_t k = 0; k < w.np; ++k) w.pair_diss[w.cur][k] = R(0);
    for (uint32_t i = 0; i < w.n; ++i)
      for (int k = 0; k < kWalls; ++k) w.wall_diss[i][k] = R(0);
    ++w.epoch;
    return DEM_OK;
  });
}

dem_status dem_get_stresses(const dem_world* h, dem_stress* out, uint32_t count) {
  return with_world(h, [&](const auto& w) {
    if (!out && w.n > 0) return DEM_ERR_NULL;
    if (count < w.n) return DEM_ERR_BUFFER;
    const dem_status ls = ensure_list(w);
    if (ls != DEM_OK) return ls;
    disc_stresses(w, out);
    return DEM_OK;
  });
}

dem_status dem_get_box_stress(const dem_world* h, double out[4]) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    box_stress(w, out);
    return DEM_OK;
  });
}

dem_status dem_get_ledger(const dem_world* h, dem_ledger* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    const dem_status ls = ensure_list(w);
    if (ls != DEM_OK) return ls;
    const auto& L = w.ledger;
    const bool on = L.started != 0;
    out->start_step = on ? L.start_step : w.step;
    out->e_kinetic = to_d(kinetic_energy(w));
    out->e_elastic = to_d(elastic_energy(w));
    out->e_initial = on ? to_d(L.e_initial) : out->e_kinetic + out->e_elastic;
    out->w_walls = on ? to_d(L.w_walls) : 0.0;
    out->d_friction_dd = on ? to_d(L.d_dd) : 0.0;
    out->d_friction_dw = on ? to_d(L.d_dw) : 0.0;
    out->d_viscous = on ? to_d(L.d_visc) : 0.0;
    out->step_w_walls = on ? to_d(L.step_w_walls) : 0.0;
    out->step_d_friction_dd = on ? to_d(L.step_d_dd) : 0.0;
    out->step_d_friction_dw = on ? to_d(L.step_d_dw) : 0.0;
    out->step_d_viscous = on ? to_d(L.step_d_visc) : 0.0;
    out->e_residual = out->w_walls - (out->e_kinetic + out->e_elastic - out->e_initial) - out->d_friction_dd -
                      out->d_friction_dw - out->d_viscous;
    return DEM_OK;
  });
}

dem_status dem_state_hash(const dem_world* h, uint64_t* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    *out = state_hash(w);
    return DEM_OK;
  });
}

dem_status dem_snapshot_size(const dem_world* h, size_t* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    *out = static_cast<size_t>(snapshot_size(w));
    return DEM_OK;
  });
}

dem_status dem_snapshot_save(const dem_world* h, void* buf, size_t cap, size_t* out_written) {
  return with_world(h, [&](const auto& w) {
    if (!buf) return DEM_ERR_NULL;
    const uint64_t need = snapshot_size(w);
    if (cap < need) return DEM_ERR_BUFFER;
    snapshot_write(w, static_cast<uint8_t*>(buf), need);
    if (out_written) *out_written = static_cast<size_t>(need);
    return DEM_OK;
  });
}

dem_status dem_snapshot_load(void* mem, size_t bytes, const void* snap, size_t len, dem_world** out) {
  return snapshot_load_any(mem, bytes, nullptr, snap, len, out);
}

dem_status dem_snapshot_load_caps(void* mem, size_t bytes, const dem_capacities* caps, const void* snap, size_t len,
                                  dem_world** out) {
  Caps c;
  if (!caps) return DEM_ERR_NULL;
  if (!caps_in(caps, &c)) return DEM_ERR_RANGE;
  return snapshot_load_any(mem, bytes, &c, snap, len, out);
}

dem_status dem_snapshot_capacities(const void* snap, size_t len, dem_capacities* saved, dem_capacities* needed) {
  if (!snap) return DEM_ERR_NULL;
  const uint8_t* in = static_cast<const uint8_t*>(snap);
  dem_params def;
  dem_status s = snapshot_definition(in, len, &def);
  if (s != DEM_OK) return s;
  SnapshotCaps sc;
  if (enum_int(def.number) == DEM_NUMBER_FIXED) s = snapshot_caps_of<Fixed>(in, len, &sc);
#if DEM_TINY
  else s = DEM_ERR_VERSION;  // a double snapshot: another number type for this build
#else
  else s = snapshot_caps_of<double>(in, len, &sc);
#endif
  if (s != DEM_OK) return s;
  if (saved) *saved = dem_capacities{sc.saved.discs, sc.saved.pairs, sc.saved.cells};
  if (needed) *needed = dem_capacities{sc.needed.discs, sc.needed.pairs, sc.needed.cells};
  return DEM_OK;
}

dem_status dem_get_drive(const dem_world* h, dem_drive_state* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    const auto& d = w.drive;
    const auto& top = w.walls[DEM_WALL_TOP];
    out->belt_travel = to_d(d.x_belt);
    out->spring_end = to_d(d.x_point);
    out->spring_stretch = to_d(d.x_point - d.x_belt);
    out->spring_force = to_d(d.f_spring);
    out->belt_velocity = to_d(top.ux);
    out->wall_velocity = to_d(top.uy);
    const bool stress = w.phase == DEM_PHASE_SHEAR && w.proto.confine == DEM_CONFINE_STRESS;
    const auto width = w.p.periodic_x ? w.p.period : w.walls[DEM_WALL_RIGHT].pos - w.walls[DEM_WALL_LEFT].pos;
    out->normal_load = stress ? -to_d(w.proto.p_normal * width) : 0.0;
    out->wall_mass = to_d(d.mass);
    out->n_glued_bottom = d.n_glued[0];
    out->n_glued_top = d.n_glued[1];
    out->n_released = d.n_released;
    return DEM_OK;
  });
}

dem_status dem_get_halt(const dem_world* h, dem_halt* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    __builtin_memset(out, 0, sizeof *out);
    out->status = w.halted;
    if (w.halted == DEM_OK) return DEM_OK;
    out->step = w.halt.step;
    if (w.halted == DEM_ERR_TIMESTEP) {
      out->kind = w.halt.wall ? DEM_CONTACT_WALL : DEM_CONTACT_DISC;
      out->i = w.halt.i;
      out->j = w.halt.j;
      out->overlap = to_d(w.halt.overlap);
      out->ratio = to_d(w.halt.ratio);
      out->dt_max = to_d(w.halt.dt_max);
      out->dt_max_radius = to_d(w.halt.dt_max_radius);
    }
    return DEM_OK;
  });
}

dem_status dem_last_refusal(const dem_world* h, dem_refusal* out) {
  return with_world(h, [&](const auto& w) {
    if (!out) return DEM_ERR_NULL;
    *out = w.refusal;
    return DEM_OK;
  });
}

int dem_fp_env_ok(void) { return fp_env_standard() ? 1 : 0; }

}  // extern "C"
