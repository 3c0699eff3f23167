// world.h - the complete state of a world, in fixed arrays (private to the kernel).
//
// Everything a step reads or writes is here, nothing is global, and nothing points
// into itself (buffers are selected by index), so a world is plain data: it can be
// hashed field by field, snapshotted, or copied with memcpy.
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

namespace dem {

constexpr uint64_t kWorldMagic = 0x444953434B524E31ull;  // "DISCKRN1"
constexpr uint32_t kMaxDiscs = DEM_MAX_DISCS;
constexpr uint32_t kMaxPairs = DEM_MAX_PAIRS;
constexpr uint32_t kMaxCells = DEM_MAX_CELLS;
constexpr int kWalls = DEM_WALL_COUNT;

static_assert(kMaxDiscs >= 1 && kMaxDiscs < 0x7fffffffu, "DEM_MAX_DISCS out of range");
static_assert(kMaxPairs >= 1 && kMaxPairs < 0x7fffffffu, "DEM_MAX_PAIRS out of range");
static_assert(kMaxCells >= 1 && kMaxCells < 0x7fffffffu, "DEM_MAX_CELLS out of range");

template <class R>
struct Body {        // 64 bytes: one cache line, and indexing by a shift
  R x, y;            // centre
  R vx, vy, w;       // velocity (half step for central difference), angular velocity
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
enum : uint8_t { kSimdScalar = 1, kSimdSse2 = 2, kSimdAvx2 = 3 };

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
struct World {
  uint64_t magic;               // kWorldMagic once initialised
  int32_t number;              // dem_number: first fields, same offset for every R
  uint8_t head_pad[52];        // the per-disc arrays start at offset 64: in memory aligned
                               // to dem_world_align() every Body is one cache line
  // Per disc, the hot arrays of every pass (streamed by integrate and the finishing pass,
  // gathered by the contact passes).
  Body<R> body[kMaxDiscs];
  Vec3<R> acc[kMaxDiscs];

  uint64_t epoch;              // bumped by every change (contact cursors check it)
  Params<R> p;
  dem_params def;              // the definition as given, returned by get_params

  uint32_t n;                  // discs
  R r_bound;                   // >= every radius (raised on add/set, never lowered)
  uint64_t step;               // steps taken
  Rng rng;
  Wall<R> walls[kWalls];

  // Protocol state machine.
  Protocol<R> proto;
  int phase;                   // dem_phase
  uint64_t phase_start;        // step at which the phase began

  // Near-pair list. Active buffer is pairs[cur]/pair_fs[cur]; the other one is
  // written by a rebuild and swapped in only when the rebuild succeeds.
  uint32_t np;
  uint8_t cur;
  uint8_t list_valid;          // 0: rebuild before the next step
  uint8_t any_unforced;        // some disc has unforced[i] = 1
  uint8_t simd;                // vector level of the disc-disc pass (kSimd*; a cache,
                               // resolved from def.simd and the processor, cpu.h)
  R skin_used;                 // skin of the current list (>= p.skin)
  R rebuild_limit;             // rebuild before travel + next_move reaches this
  R travel;                    // >= every disc's displacement since the last rebuild: the
                               // sum over the steps since of each step's largest move
  R next_move;                 // largest move of any disc in the coming step
  R wall_at_build[kWalls];     // wall positions at the last rebuild
  uint32_t n_near_wall;        // discs that may touch a wall before the next rebuild:
  uint32_t near_wall[kMaxDiscs];  // their ids, increasing
  uint64_t n_rebuilds;

  // Results of the last force pass.
  uint32_t n_contacts, n_wall_contacts, n_sliding;
  R max_speed2;                // max over discs of disc_speed2, last step of the rest phase
  uint32_t warnings;
  uint64_t first_warning_step;
  uint64_t warning_step[2];    // step each DEM_WARN_* bit (1 << k) was first raised
  dem_status halted;           // DEM_OK, or the error that stopped the world
  Halt<R> halt;                // where it stopped (DEM_ERR_TIMESTEP)
  dem_refusal refusal;         // the field the last refused call named (not state)
  Ledger<R> ledger;
  Drive<R> drive;

  // Per disc (body and acc above).
  R mass[kMaxDiscs], inertia[kMaxDiscs];
  R rsa_x[kMaxDiscs], rsa_y[kMaxDiscs];    // dem_fill_rsa's scratch (centres not yet added)
  R wall_fs[kMaxDiscs][kWalls];            // tangential history of disc-wall contacts
  R wall_diss[kMaxDiscs][kWalls];          // their plastic work (dem_contact.dissipation)
  uint8_t wall_mask[kMaxDiscs];            // bit k: touching wall k; bit 4+k: sliding on it
  uint8_t unforced[kMaxDiscs];             // 1: a was set by add/set (0), not by a force pass
  uint8_t glued[kMaxDiscs];                // 0 free; 1, 2: glued to the bottom, top belt

  // Per near pair (double-buffered for the history merge at rebuild).
  PairIJ pairs[2][kMaxPairs];
  R pair_fs[2][kMaxPairs];     // tangential force on i along t, with memory
  R pair_diss[2][kMaxPairs];   // plastic work of the contact (dem_contact.dissipation)
  uint8_t pair_flags[2][kMaxPairs];  // kTouching | kSliding at the last force pass

  // Uniform grid scratch (rebuilt from positions; also used by dem_fill_rsa).
  uint32_t cell_start[kMaxCells + 1];
  uint32_t cell_disc[kMaxDiscs];
  uint32_t cell_of[kMaxDiscs];
};

// max(|v|^2, (omega r)^2): the rest criterion's measure of a disc's motion.
template <class R>
inline R disc_speed2(const Body<R>& b) {
  const R rw = b.w * b.r;
  return num_max(b.vx * b.vx + b.vy * b.vy, rw * rw);
}

static_assert(sizeof(World<double>) <= DEM_WORLD_BYTES, "DEM_WORLD_BYTES formula too small");
static_assert(sizeof(World<Fixed>) <= DEM_WORLD_BYTES, "DEM_WORLD_BYTES formula too small");
static_assert(alignof(World<Fixed>) == alignof(World<double>), "one alignment for every number type");
static_assert(offsetof(World<double>, body) == 64 && offsetof(World<Fixed>, body) == 64,
              "the Body array starts on a cache line of 64-byte aligned memory");
static_assert(sizeof(Body<double>) == 64 && sizeof(Vec3<double>) == 32, "a Body per cache line");
static_assert(offsetof(World<Fixed>, number) == offsetof(World<double>, number),
              "magic and number at the same offsets: the ABI reads them before the type is known");

}  // namespace dem
#endif
