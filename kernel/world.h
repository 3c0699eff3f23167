// world.h - the complete state of a world, in caller memory (private to the kernel).
//
// A world is a header (the World struct) followed, in the same block, by its arrays,
// sized by the capacities chosen at init (dem_capacities). Everything a step reads or
// writes is there, nothing is global, and nothing points into itself: an array is
// reached through an Arr, which holds its distance from the Arr itself, so a world is
// plain data that can be hashed field by field, snapshotted, or copied with memcpy to
// another address.
//
// Hot data is laid out for the passes of a step: what a contact reads of a disc, and
// the inverse mass and inertia the finishing reads, in one 64-byte Body; the force
// accumulator (then the acceleration) and the angle, which integrate updates together,
// in one 32-byte Vec3. Each pass over the discs streams two arrays, not six.
#ifndef DEM_WORLD_H
#define DEM_WORLD_H

#include <stddef.h>
#include <stdint.h>

#include "dem.h"
#include "fixed.h"
#include "num.h"
#include "rng.h"

// DEM_TINY: the build for a microcontroller's flash (port/cortex_m; docs/replay.md, "Other ISAs"):
// fixed-point worlds only, the paper's laws only (linear normal force, radius lever,
// coulomb friction on discs and walls), no dem_step_parallel. Everything else is
// refused by name at dem_params_check, so the code of the other template instances is
// never reached and the linker drops it. The same bits as every other build.
#ifndef DEM_TINY
#define DEM_TINY 0
#endif

namespace dem {

constexpr uint64_t kWorldMagic = 0x444953434B524E32ull;  // "DISCKRN2"
constexpr int kWalls = DEM_WALL_COUNT;
// Capacities are below 2^31 (indices and counts are uint32, differences int64).
constexpr uint32_t kCapLimit = 0x7fffffffu;

// An array of the world's block: T elements at a distance from this member, so it
// moves with the block (memcpy). Indexed like a built-in array; converts to a pointer.
template <class T>
struct Arr {
  static constexpr uint64_t kElem = sizeof(T);
  uint64_t off;  // from this member's own address to element 0
  __attribute__((always_inline)) T* ptr() { return reinterpret_cast<T*>(reinterpret_cast<unsigned char*>(this) + off); }
  __attribute__((always_inline)) const T* ptr() const {
    return reinterpret_cast<const T*>(reinterpret_cast<const unsigned char*>(this) + off);
  }
  __attribute__((always_inline)) T& operator[](size_t i) { return ptr()[i]; }
  __attribute__((always_inline)) const T& operator[](size_t i) const { return ptr()[i]; }
  __attribute__((always_inline)) operator T*() { return ptr(); }
  __attribute__((always_inline)) operator const T*() const { return ptr(); }
};

// The capacities of a world (dem_capacities, checked).
struct Caps {
  uint32_t discs, pairs, cells;
};

template <class R>
struct Body {        // 64 bytes: one cache line, and indexing by a shift
  R x, y;            // centre
  R vx, vy, omega;   // velocity (half step for central difference), angular velocity
  R r;               // radius
  R inv_mass, inv_inertia;
};

template <class R>
struct Vec3 {        // 32 bytes
  R x, y, z;         // (x, y, rotation): forces during the force pass, then accelerations
  R theta;           // the disc's angle
};

struct PairIJ {      // a near pair, i < j; the list is sorted by (i, j)
  uint32_t i, j;
};

enum : uint8_t { kTouching = 1, kSliding = 2 };

template <class R>
struct Wall {
  R pos;             // x of a vertical wall, y of a horizontal one
  R ux, uy;          // velocity: normal part moves the line, tangential part is a belt
  R target;          // compaction target position (when has_target)
  R fx, fy;          // force the discs exert on the wall, last force pass
  R moved;           // normal displacement of the last step's move
  uint8_t has_target;
  uint8_t present;
};

template <class R>
struct Material {    // dem_material converted to R, plus derived constants
  R cn, cs, ck, ck_kinetic, v0;
  R inv_cs;          // 1 / cs (0 when cs = 0: frictionless, never sliding)
  R rate_c;          // ck cs / v0: the rate law's dashpot per unit overlap
  R inv_v0;          // 1 / v0
  int friction;      // dem_friction_law
};

template <class R>
struct Params {      // dem_params converted to R, plus derived constants
  R dt, cv, cv_rot;
  Material<R> disc;  // disc-disc contacts
  Material<R> wall;  // disc-wall contacts (the disc material when the walls follow it)
  R skin, cell_size;
  R period;          // box_right - box_left when periodic
  int integrator, normal_law, lever, periodic_x, number;
  uint64_t seed;
};

// Vector levels of the disc-disc pass (dem_simd without auto).
enum : uint8_t { kSimdScalar = 1, kSimdSse2 = 2, kSimdAvx2 = 3, kSimdAvx512 = 4 };

template <class R>
struct Halt {        // dem_halt (the DEM_ERR_TIMESTEP fields)
  uint64_t step;
  uint8_t wall;      // 1: a disc-wall contact (j is the wall)
  uint32_t i, j;
  R overlap, ratio, dt_max, dt_max_radius;
};

template <class R>
struct Protocol {    // dem_protocol_def converted to R (the enums as ints)
  R target_width, target_height, compact_speed, rest_speed, rest_max_time, shear_speed;
  int drive;         // dem_drive
  R k_drive, c_drive, wall_mass;
  int confine;       // dem_confine
  R p_normal, c_normal;
  int wall_rough;    // dem_wall_rough
};

// The top wall as a body (spring drive, stress confinement) and the glued discs, during
// the shear phase (protocol.cpp).
template <class R>
struct Drive {
  R x_belt;          // spring: the top belt's travel since the shear started
  R x_point;         // spring: the far end of the spring, -U t
  R a_belt;          // spring: the belt's acceleration at the last force pass
  R f_spring;        // spring: its force on the belt at the last force pass
  R a_normal;        // stress: the top wall's normal acceleration at the last force pass
  R mass;            // the top wall's mass, the discs glued to it included
  uint32_t n_glued[2];  // discs glued to the bottom and to the top belt
  uint32_t n_released;  // glued discs released at a side wall
};

template <class R>
struct Ledger {      // energy bookkeeping (dem_ledger); cumulative since start_step
  using Acc = typename Num<R>::Acc;  // cumulative sums outgrow R's range in long runs
  uint8_t started;   // 0: starts (e_initial measured) at the next step
  uint64_t start_step;
  R e_initial;
  Acc w_walls, d_dd, d_dw, d_visc;
  R step_w_walls, step_d_dd, step_d_dw, step_d_visc;
};

template <class R>
struct alignas(8) World {  // alignas: 8 on 32-bit x86 too, where double members align to 4
  uint64_t magic;               // kWorldMagic once initialised
  int32_t number;              // dem_number: first fields, same offset for every R
  Caps cap;                    // the capacities the arrays were laid out for
  uint64_t bytes;              // the block's size: this header and the arrays

  // ---- State: what the hash and the snapshots enumerate (state.h) --------------------
  Params<R> p;
  dem_params def;              // the definition as given, returned by get_params
  uint32_t n;                  // discs
  R r_bound;                   // >= every radius (raised on add/set, never lowered)
  uint64_t step;               // steps taken
  Rng rng;
  Wall<R> walls[kWalls];
  Protocol<R> proto;           // the protocol state machine
  int phase;                   // dem_phase
  uint64_t phase_start;        // step at which the phase began
  uint8_t any_unforced;        // some disc has unforced[i] = 1
  uint32_t n_contacts, n_wall_contacts, n_sliding;  // results of the last force pass
  uint32_t warnings;
  uint64_t first_warning_step;
  uint64_t warning_step[2];    // step each DEM_WARN_* bit (1 << k) was first raised
  dem_status halted;           // DEM_OK, or the error that stopped the world
  Halt<R> halt;                // where it stopped (DEM_ERR_TIMESTEP)
  Ledger<R> ledger;
  Drive<R> drive;
  // Per disc: the hot data of every pass (what a contact reads of a disc, the inverse
  // mass and inertia the finishing pass reads) in one 64-byte Body; the force
  // accumulator (then the acceleration) and the angle, which integrate updates together,
  // in one 32-byte Vec3: each pass over the discs streams two arrays.
  Arr<Body<R>> body;
  Arr<Vec3<R>> acc;
  Arr<R> mass, inertia;
  Arr<R[kWalls]> wall_fs;      // tangential history of disc-wall contacts
  Arr<R[kWalls]> wall_diss;    // their plastic work (dem_contact.dissipation; not hashed)
  Arr<uint8_t> wall_mask;      // bit k: touching wall k; bit 4+k: sliding on it
  Arr<uint8_t> unforced;       // 1: a was set by add/set (0), not by a force pass
  Arr<uint8_t> glued;          // 0 free; 1, 2: glued to the bottom, top belt
  // Per near pair (double-buffered for the history merge at rebuild): the state is the
  // pairs that touch or carry history; the rest of the list is a cache.
  uint32_t np;
  uint8_t cur;                 // the active buffer; a rebuild writes the other one and
                               // swaps it in only when it succeeds
  Arr<PairIJ> pairs[2];
  Arr<R> pair_fs[2];           // tangential force on i along t, with memory
  Arr<R> pair_diss[2];         // plastic work of the contact (dem_contact.dissipation)
  Arr<uint8_t> pair_flags[2];  // kTouching | kSliding at the last force pass

  // ---- Caches: derived from the state, rebuilt when stale; results never depend on them
  uint64_t epoch;              // bumped by every change (contact cursors check it)
  uint8_t list_valid;          // 0: rebuild the near-pair list before the next step
  uint8_t simd;                // vector level of the disc-disc pass (kSimd*, cpu.h)
  R skin_used;                 // skin of the current list (>= p.skin)
  R rebuild_limit;             // rebuild before travel + next_move reaches this
  R travel;                    // >= every disc's displacement since the last rebuild: the
                               // sum over the steps since of each step's largest move,
                               // from the last list_recheck's measured largest on
  R next_move;                 // largest move of any disc in the coming step
  R wall_at_build[kWalls];     // wall positions at the last rebuild
  uint32_t check_ncx, check_ncy;  // list_recheck's grid (0: none), its cells in cell_of
  R check_far;                 // least gap of two discs two of its cells apart, at rebuild
  uint32_t n_near_wall;        // discs that may touch a wall before the next rebuild:
  Arr<uint32_t> near_wall;     // their ids, increasing
  uint64_t n_rebuilds;
  uint64_t n_rechecks;         // list_recheck's measurements (dem_stats)
  uint8_t recheck_kept;        // a recheck has kept the current list
  uint8_t recheck_backoff;     // first rechecks that failed in a row (at most 6)
  uint8_t recheck_skip;        // first rechecks still to skip (rebuild at once)
  R max_speed2;                // max over discs of disc_speed2, last step of the rest phase
  dem_refusal refusal;         // the field the last refused call named

  // ---- Scratch: written and read within one call ------------------------------------
  uint8_t finish_pending;      // dem_step_joined: the last force pass's finishing is left
                               // to the next step's joined sweep (never between calls)
  Arr<R> rsa_x, rsa_y;         // dem_fill_rsa's centres not yet added (beyond n); below n,
                               // the positions of the last rebuild (list_recheck; only
                               // while check_ncx is not 0)
  Arr<uint32_t> cell_start;    // the uniform grid (cells + 1), rebuilt from positions,
  Arr<uint32_t> cell_disc;     // also used by dem_fill_rsa
  Arr<uint32_t> cell_of;       // and, between rebuilds, list_recheck's cells (the same)
};

// The arrays of a world of capacities c, in order, each at a 64-byte boundary of the
// block (the block itself 64-aligned: dem_world_align()). The element sizes do not
// depend on R (8-byte reals). World_arrays calls f(arr, count) for each.
template <class R, class F>
inline void world_arrays(World<R>& w, const Caps& c, F&& f) {
  f(w.body, c.discs);
  f(w.acc, c.discs);
  f(w.mass, c.discs);
  f(w.inertia, c.discs);
  f(w.wall_fs, c.discs);
  f(w.wall_diss, c.discs);
  f(w.wall_mask, c.discs);
  f(w.unforced, c.discs);
  f(w.glued, c.discs);
  for (int b = 0; b < 2; ++b) {
    f(w.pairs[b], c.pairs);
    f(w.pair_fs[b], c.pairs);
    f(w.pair_diss[b], c.pairs);
    f(w.pair_flags[b], c.pairs);
  }
  f(w.near_wall, c.discs);
  f(w.rsa_x, c.discs);
  f(w.rsa_y, c.discs);
  f(w.cell_start, c.cells + 1);
  f(w.cell_disc, c.discs);
  f(w.cell_of, c.discs);
}

constexpr uint64_t round64(uint64_t v) { return (v + 63u) & ~uint64_t(63u); }

// Lays the arrays of capacities c out after the header of w (their offsets into the Arr
// members) and returns the block's size: the arithmetic of DEM_WORLD_BYTES.
template <class R>
inline uint64_t world_layout(World<R>& w, const Caps& c) {
  uint64_t at = DEM_WORLD_HEADER_BYTES;
  world_arrays(w, c, [&](auto& arr, uint64_t count) {
    arr.off = at - static_cast<uint64_t>(reinterpret_cast<unsigned char*>(&arr) - reinterpret_cast<unsigned char*>(&w));
    at = round64(at + count * arr.kElem);
  });
  return at;
}

// max(|v|^2, (omega r)^2): the rest criterion's measure of a disc's motion.
template <class R>
inline R disc_speed2(const Body<R>& b) {
  const R rw = b.omega * b.r;
  return num_max(b.vx * b.vx + b.vy * b.vy, rw * rw);
}

static_assert(sizeof(World<double>) <= DEM_WORLD_HEADER_BYTES && sizeof(World<Fixed>) <= DEM_WORLD_HEADER_BYTES,
              "DEM_WORLD_HEADER_BYTES (dem_config.h) too small for the world's header");
static_assert(alignof(World<Fixed>) == alignof(World<double>), "one alignment for every number type");
static_assert(sizeof(Body<double>) == 64 && sizeof(Vec3<double>) == 32, "a Body per cache line");
static_assert(offsetof(World<Fixed>, number) == offsetof(World<double>, number),
              "magic and number at the same offsets: the ABI reads them before the type is known");

}  // namespace dem
#endif
