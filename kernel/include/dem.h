/* dem.h - C ABI of the disc kernel (Pisarenko, Primakov & Shnirman 1988 model).
 *
 * Valid C99 and C++. This is the only header a program includes. The world lives in
 * memory the caller owns (dem_world_size() bytes, aligned to dem_world_align());
 * the kernel never allocates (memory aligned to 8 is accepted). Every call checks its arguments and returns a
 * dem_status; a call that returns an error has changed nothing.
 *
 * Conventions (see docs/model.md): angles and angular velocities are
 * counter-clockwise positive; walls are half-planes; forces reported for a wall are
 * the forces the discs exert ON the wall (a load cell's reading).
 *
 * Typical use:
 *   dem_params p = dem_default_params();          // paper constants (15)
 *   static dem_world_storage mem;                 // or any dem_world_size() buffer
 *   dem_world* w;
 *   dem_world_init(&mem, sizeof mem, &p, &w);
 *   dem_rsa_def r = dem_default_rsa_def();        // random sequential addition
 *   dem_fill_rsa(w, &r, NULL);
 *   dem_protocol_def q = dem_default_protocol_def(); // consolidate, rest, shear
 *   dem_protocol_start(w, &q);
 *   dem_step(w, 10000, NULL);
 */
#ifndef DEM_H
#define DEM_H

#include <stddef.h>
#include <stdint.h>

#include "dem_config.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Status ------------------------------------------------------------------- */
typedef enum dem_status {
  DEM_OK = 0,
  DEM_END,              /* not an error: an iteration has no more items */
  DEM_ERR_NULL,         /* a required pointer is null */
  DEM_ERR_NOT_FINITE,   /* a number is NaN or infinite */
  DEM_ERR_RANGE,        /* a number or enum value is outside its allowed range */
  DEM_ERR_CAPACITY,     /* a capacity of the world (dem_capacities) would be exceeded */
  DEM_ERR_BUFFER,       /* caller memory too small or misaligned */
  DEM_ERR_NOT_WORLD,    /* the pointer does not hold an initialised world */
  DEM_ERR_INDEX,        /* disc or wall index out of range */
  DEM_ERR_STATE,        /* the call is not valid in the world's current state */
  DEM_ERR_GEOMETRY,     /* a disc outside the box, or a periodic box too narrow */
  DEM_ERR_UNSTABLE,     /* the run became non-finite: the world is halted */
  DEM_ERR_CORRUPT,      /* a snapshot is truncated, padded or fails its checksum */
  DEM_ERR_VERSION,      /* a snapshot of another format version or number type */
  DEM_ERR_TIMESTEP,     /* dt is beyond a contact's stability limit (friction_law rate):
                           the world is halted before it blows up; dem_get_halt says where */
  DEM_STATUS_COUNT
} dem_status;

/* A constant English message for a status (never null). */
const char* dem_status_str(dem_status status);

/* ---- Enumerations ---------------------------------------------------------------- */
typedef enum dem_wall {
  DEM_WALL_LEFT = 0,   /* x = left,   inward normal +x */
  DEM_WALL_RIGHT = 1,  /* x = right,  inward normal -x */
  DEM_WALL_BOTTOM = 2, /* y = bottom, inward normal +y */
  DEM_WALL_TOP = 3,    /* y = top,    inward normal -y */
  DEM_WALL_COUNT = 4
} dem_wall;

typedef enum dem_integrator {
  DEM_INTEGRATOR_CENTRAL = 0, /* v += a dt; x += v_new dt (Cundall; default) */
  DEM_INTEGRATOR_EULER = 1    /* x += v_old dt; v += a dt (eq 2 as printed; unstable) */
} dem_integrator;

typedef enum dem_normal_law {
  DEM_NORMAL_LINEAR = 0, /* Fn = cn h (the paper's) */
  DEM_NORMAL_HERTZ = 1   /* Fn = cn h^1.5 */
} dem_normal_law;

/* Lever arm of the tangential force, used both for the torque and for the rotational
 * part of the slip increment (so that the contact's work is consistent). */
typedef enum dem_lever {
  DEM_LEVER_RADIUS = 0, /* r_i (docs/model.md, eq 7; LAMMPS gran/hooke/history) */
  DEM_LEVER_CONTACT = 1 /* r_i - h/2: both discs use one contact point, so the pair
                           conserves angular momentum */
} dem_lever;

/* The number type a world computes in, chosen at dem_world_init. Every call of this
 * header takes and returns doubles whatever it is; a fixed-point world converts them at
 * the boundary (inputs rounded to nearest; one that does not fit, or a value that must
 * be > 0 and rounds to 0, is refused with DEM_ERR_RANGE). */
typedef enum dem_number {
  DEM_NUMBER_DOUBLE = 0, /* IEEE-754 binary64 */
  DEM_NUMBER_FIXED = 1   /* Q32.32 in an int64: resolution 2^-32 (2.3e-10), range
                            +-2^31; integer-only steps, so bit-exact on any platform.
                            An overflow halts the world with DEM_ERR_UNSTABLE. RSA draws
                            32 random bits per coordinate (double: 53), so a seed gives
                            nearly, not exactly, the double packing. README "Fixed point". */
} dem_number;

typedef enum dem_phase {
  DEM_PHASE_IDLE = 0,    /* no protocol: walls move as the caller set them */
  DEM_PHASE_COMPACT = 1, /* walls move inward to the target box */
  DEM_PHASE_REST = 2,    /* walls hold until the packing is at rest */
  DEM_PHASE_SHEAR = 3    /* top wall belt -U, bottom +U, vertical walls fixed */
} dem_phase;

const char* dem_phase_str(dem_phase phase); /* "idle", "compact", "rest", "shear" */

/* Friction law of a material: what eq (9) does once a contact slides. The onset is
 * always Coulomb's, |Fs*| > ck Fn (Fs* the trial force Fs_old - cs dd). docs/model.md
 * "Friction laws" has the readings, their plastic work and their stability. */
typedef enum dem_friction_law {
  DEM_FRICTION_COULOMB = 0,       /* Fs = sign(Fs*) ck Fn: static = kinetic = ck (the
                                     sign reading of eq 9; the default) */
  DEM_FRICTION_RATE = 1,          /* eq (9) as printed: Fs = -(ck cs / v0) h vt, vt the slip
                                     rate: a tangential dashpot, stable only while
                                     (ck cs h / v0) dt / m_eff <= 2 (else DEM_ERR_TIMESTEP) */
  DEM_FRICTION_RATE_CAPPED = 2,   /* Fs = -sign(vt) ck Fn min(1, |vt| / v0): the printed
                                     law capped at the Coulomb limit */
  DEM_FRICTION_STATIC_KINETIC = 3 /* slides at Fs = sign(Fs*) ck_kinetic Fn; a sliding
                                     contact re-sticks when |Fs*| <= ck_kinetic Fn or its
                                     slip reverses */
} dem_friction_law;

/* The contact constants of one kind of contact (disc-disc, or disc-wall). */
typedef struct dem_material {
  double cn;       /* normal stiffness (1e4)                               [> 0] */
  double cs;       /* tangential stiffness (1e4); 0: frictionless          [>= 0] */
  double ck;       /* friction coefficient (0.5): static, and the sliding limit [>= 0] */
  dem_friction_law friction_law; /* DEM_FRICTION_COULOMB */
  double ck_kinetic; /* static_kinetic: the coefficient while sliding (0.3) [0, ck] */
  double v0;       /* rate laws: the slip rate at which the force is ck Fn (1) [> 0] */
} dem_material;

/* Vector level of the disc-disc pass. Results are the same bits on every level; only
 * the speed differs. */
typedef enum dem_simd {
  DEM_SIMD_AUTO = 0,   /* the best this processor has (default) */
  DEM_SIMD_SCALAR = 1, /* one contact at a time (every target) */
  DEM_SIMD_SSE2 = 2,   /* two contacts per SSE2 vector (x86-64) */
  DEM_SIMD_AVX2 = 3,   /* four per AVX2 vector (x86-64 processors with AVX2) */
  DEM_SIMD_AVX512 = 4  /* eight per AVX-512 vector (x86-64 with AVX-512 F, DQ, BW, VL);
                          with scalar, the levels of fixed point */
} dem_simd;

/* ---- World definition ------------------------------------------------------------ */
/* Allowed ranges are given as [..]; every double must be finite (else
 * DEM_ERR_NOT_FINITE), a value outside its range gives DEM_ERR_RANGE, and
 * dem_params_check names the field. dem_param_count / dem_param_get list every field
 * with its name, default, range and meaning. */
typedef struct dem_params {
  double dt;       /* time step (paper: 1e-3)                              [> 0] */
  dem_material disc; /* disc-disc contacts (the paper's set (15)) */
  double cv;       /* viscous force coefficient, f = -cv v (10)            [>= 0] */
  double cv_rot;   /* viscous torque coefficient, torque = -cv_rot omega (10) [>= 0];
                      set it with cv: it does not follow cv by itself */
  dem_integrator integrator;
  dem_normal_law normal_law;
  dem_lever lever;
  int periodic_x;  /* 1: no left/right walls, x periodic over [box_left, box_right) [0 or 1] */
  double box_left, box_right, box_bottom, box_top; /* initial wall positions
                      [box_right > box_left, box_top > box_bottom] */
  double skin;      /* near-pair margin beyond r_i + r_j (0.2); results do not depend on it
                      [>= 0; periodic: 2 (2 r_max + skin) < period] */
  double cell_size; /* grid cell size, 0 = automatic; results do not depend on it [>= 0] */
  uint64_t seed;    /* seed of the world's PRNG (used by dem_fill_rsa) */
  dem_number number;
  int wall_follows_disc; /* 1 (default): disc-wall contacts use `disc` and `wall` is
                      ignored; 0: they use `wall` (LAMMPS fix wall/gran's own constants) */
  dem_material wall; /* disc-wall contacts when wall_follows_disc is 0 */
  dem_simd simd;    /* DEM_SIMD_AUTO; a level the processor (or the number type) lacks is
                      refused with DEM_ERR_RANGE */
} dem_params;

/* The paper's set (15): dt 1e-3, cn 1e4, cs 1e4, ck 0.5 (coulomb), cv 10, cv_rot 10;
 * central difference, linear law, radius lever, box [0,20]x[0,20], skin 0.2, seed 1;
 * walls of the disc material; simd auto. */
dem_params dem_default_params(void);

/* Why a definition is refused: the field ("disc.ck", "dem_disc_def.r") and the rule it
 * breaks ("must be >= 0"), static strings. */
typedef struct dem_refusal {
  const char* field;
  const char* rule;
} dem_refusal;

/* The check dem_world_init makes, with the field named: DEM_OK, or the status
 * dem_world_init would return and *out (may be null) the first refused field. */
dem_status dem_params_check(const dem_params* params, dem_refusal* out);

/* The fields of dem_params (group 0) and dem_protocol_def (group 1), in state order. */
typedef enum dem_param_type {
  DEM_PARAM_REAL = 0, /* double */
  DEM_PARAM_ENUM = 1, /* an enum: values 0 .. max, named by the words of `choices` */
  DEM_PARAM_INT = 2,  /* int in [min, max] */
  DEM_PARAM_U64 = 3   /* uint64_t */
} dem_param_type;

typedef struct dem_param_info {
  const char* key;      /* its name for front ends: "cn_wall" */
  const char* field;    /* the member: "wall.cn" */
  int group;            /* 0: dem_params, 1: dem_protocol_def */
  dem_param_type type;
  size_t offset;        /* offsetof the member in its struct */
  double def;           /* default (dem_default_params / dem_default_protocol_def) */
  double min, max;      /* REAL: range (min excluded when min_open); INT, ENUM: [min, max] */
  int min_open;
  const char* choices;  /* ENUM: "word0|word1|..." (word k is value k); else "" */
  const char* follows;  /* a front end's default is this key's value ("cv"), or NULL */
  int front_end;        /* 0: a front end sets it from keys of its own (box_left ...) */
  int affects_results;  /* 0: results do not depend on it (skin, cell_size, simd) */
  const char* help;     /* one line */
} dem_param_info;

uint32_t dem_param_count(void);
/* Entry k < dem_param_count() (static data), else NULL. */
const dem_param_info* dem_param_get(uint32_t k);

/* ---- World memory ------------------------------------------------------------------ */
typedef struct dem_world dem_world; /* opaque; lives in caller memory */

/* What a world can hold; its arrays are sized by it, and a full one refuses (nothing
 * changed) with DEM_ERR_CAPACITY. None of them changes the results. */
typedef struct dem_capacities {
  uint32_t max_discs;  /* discs                                           [1, 2^31) */
  uint32_t max_pairs;  /* near pairs (contacts and pairs within the skin)   [1, 2^31) */
  uint32_t max_cells;  /* cells of the search grid (larger cells when short) [1, 2^31) */
} dem_capacities;

/* max_discs, 6 near pairs per disc (a dense packing uses about 3), 4 cells per disc (at
 * least 64). */
dem_capacities dem_default_capacities(uint32_t max_discs);

/* Bytes a world of these capacities needs (DEM_WORLD_BYTES gives the same at compile
 * time); 0 for capacities out of range (or a size that does not fit size_t). */
size_t dem_world_bytes(const dem_capacities* caps);

size_t dem_world_size(void);  /* dem_world_bytes of the default capacities (dem_config.h) */
/* The alignment to allocate world memory with (64: each disc's hot data then sits in one
 * cache line). Memory aligned to 8 is accepted too, at some cost in speed. */
size_t dem_world_align(void);

#if defined(__GNUC__) || defined(__clang__)
#define DEM_ALIGN_64 __attribute__((aligned(64)))
#else
#define DEM_ALIGN_64
#endif

/* A static buffer type that fits a world of the default capacities, aligned to 64:
 * `static dem_world_storage mem;`. For other capacities, a buffer of
 * DEM_WORLD_BYTES(discs, pairs, cells) bytes: `static unsigned char mem[DEM_WORLD_BYTES(64,
 * 384, 256)] DEM_ALIGN_64;`. */
typedef union DEM_ALIGN_64 dem_world_storage {
  unsigned char bytes[DEM_WORLD_BYTES_DEFAULT];
  double align_double;
  uint64_t align_u64;
} dem_world_storage;

/* Initialise a world of the default capacities in mem (bytes long). On success *out
 * points into mem. */
dem_status dem_world_init(void* mem, size_t bytes, const dem_params* params, dem_world** out);
/* The same with the capacities given (bytes >= dem_world_bytes(caps), else
 * DEM_ERR_BUFFER; capacities out of range: DEM_ERR_RANGE). */
dem_status dem_world_init_caps(void* mem, size_t bytes, const dem_params* params, const dem_capacities* caps,
                               dem_world** out);
dem_status dem_world_get_params(const dem_world* w, dem_params* out);
dem_status dem_world_get_capacities(const dem_world* w, dem_capacities* out);

/* ---- Discs ------------------------------------------------------------------------- */
/* Every number must be finite and of magnitude below 1e150 (DEM_ERR_RANGE beyond). */
typedef struct dem_disc_def {
  double x, y;       /* centre, inside the box (x in [left, right) when periodic) */
  double r;          /* radius                                        [> 0] */
  double m;          /* mass                                          [> 0] */
  double inertia;    /* moment of inertia; 0 means a uniform disc, m r^2 / 2 [>= 0] */
  double theta;      /* rotation angle */
  double vx, vy;     /* velocity */
  double omega;      /* angular velocity, counter-clockwise positive */
} dem_disc_def;

dem_disc_def dem_default_disc_def(void); /* r 1, m 1, inertia 0 (uniform), all else 0 */

/* Append a disc; its id is the previous count. out_id may be null. */
dem_status dem_add_disc(dem_world* w, const dem_disc_def* def, uint32_t* out_id);
/* Replace disc id's state (position, velocity, constants). Its contact histories are
 * kept (a moved disc whose contacts open loses them at the next step). */
dem_status dem_set_disc(dem_world* w, uint32_t id, const dem_disc_def* def);
/* Move disc id by (dx, dy), and change nothing else: its velocities, accelerations and
 * contact histories are kept (dem_set_disc instead restarts the disc: its accelerations
 * are dropped, a kick of a dt). The next step kicks it with the acceleration of its old
 * position, as for any perturbation of the state between two steps. For perturbation
 * experiments (demsim lyapunov). Refused like dem_set_disc
 * when the new centre lies outside the box (DEM_ERR_GEOMETRY) or does not fit the number
 * type (DEM_ERR_RANGE). A move by (0, 0) changes nothing at all; any other restarts the
 * energy ledger (the elastic energy jumps). */
dem_status dem_move_disc(dem_world* w, uint32_t id, double dx, double dy);
uint32_t dem_disc_count(const dem_world* w); /* 0 for an invalid world */

typedef struct dem_disc_state {
  double x, y, theta;     /* position and rotation angle */
  double vx, vy, omega;   /* velocity (central difference: at the last half step) */
  double ax, ay, alpha;   /* acceleration from the last force evaluation */
  double r, m, inertia;
} dem_disc_state;

dem_status dem_get_disc(const dem_world* w, uint32_t id, dem_disc_state* out);

/* ---- Walls ------------------------------------------------------------------------- */
typedef struct dem_wall_state {
  double position;  /* x of a vertical wall, y of a horizontal one */
  double ux, uy;    /* velocity: the normal part moves the wall, the tangential part is
                       a belt speed (the surface slides, the line stays) */
  double fx, fy;    /* force the discs exert on the wall at the last force evaluation */
  int present;      /* 0 for left/right walls of a periodic world */
} dem_wall_state;

dem_status dem_get_wall(const dem_world* w, dem_wall wall, dem_wall_state* out);
/* Refused (DEM_ERR_STATE) for absent walls and while a protocol phase drives walls. */
dem_status dem_set_wall_velocity(dem_world* w, dem_wall wall, double ux, double uy);

/* ---- Preparation ------------------------------------------------------------------- */
/* Random sequential addition (docs/model.md, experiment 1): centres uniform in the current
 * box; a throw is accepted when the disc overlaps no disc and no wall; stop after
 * max_failures consecutive failures or when max_discs discs were added. The accepted
 * discs are then numbered in space order (bands of height 2r from the bottom, left to
 * right within a band) and appended with zero velocity.
 *
 * Polydisperse discs: with radii != NULL each throw first draws its radius, one of the
 * n_radii entries of the caller's table with equal probability (so a table of the
 * quantiles of a distribution samples that distribution); the table is read during the
 * call only. With density > 0 a disc's mass is density pi r^2 (m is ignored). Either
 * way, with a table the inertia must be 0 (uniform discs, m r^2 / 2). The RSA then
 * favours small discs late in the fill (only they still fit): the accepted sizes are
 * not the table's distribution. */
typedef struct dem_rsa_def {
  double r, m, inertia;   /* as in dem_disc_def (inertia 0: uniform disc); r unused
                             with a radius table */
  uint32_t max_failures;  /* 1000 (the paper)                    [>= 1] */
  uint32_t max_discs;     /* stop after this many accepted discs (default: no limit but
                             the world's capacity; a fill beyond it is refused) */
  const double* radii;    /* NULL (one radius r), or a table of n_radii radii [> 0] */
  uint32_t n_radii;       /* entries of radii                    [>= 1 with a table] */
  double density;         /* 0: every disc has mass m; > 0: mass density pi r^2 [>= 0] */
} dem_rsa_def;

dem_rsa_def dem_default_rsa_def(void);
/* Refused with DEM_ERR_CAPACITY (nothing added) if the discs would not fit. */
dem_status dem_fill_rsa(dem_world* w, const dem_rsa_def* def, uint32_t* out_added);

/* Consolidation, rest and shear (docs/model.md, "The experiments"). Compaction moves
 * every present wall toward the box centre at compact_speed until the box is
 * target_width x target_height, no larger than the current box (periodic: only bottom
 * and top move; target_width must equal the period). Rest holds the walls until every
 * disc has |v| < rest_speed and |omega| r < rest_speed, or rest_max_time has passed (then
 * a warning is raised); rest_max_time = 0 skips it (the shear starts when consolidation
 * ends, or at once when the box is already the target: belts act from the first step's
 * forces). Shear then slides the bottom wall at +shear_speed and the top at
 * -shear_speed along x: the paper's velocity drive and fixed box (the defaults), or, as
 * granular stick-slip studies drive it, the top belt pulled through a spring, the top
 * wall under a constant normal stress, and rough belts (docs/model.md "Drives"). */
typedef enum dem_drive {
  DEM_DRIVE_VELOCITY = 0, /* both belts at +-shear_speed (the paper) */
  DEM_DRIVE_SPRING = 1    /* the top belt is a body of mass wall_mass pulled through a
                             spring k_drive (and a dashpot c_drive) from a point moving
                             at -shear_speed; the bottom belt moves at +shear_speed */
} dem_drive;

typedef enum dem_confine {
  DEM_CONFINE_VOLUME = 0, /* walls fixed in their normal direction (the paper) */
  DEM_CONFINE_STRESS = 1  /* the top wall is a body of mass wall_mass under the normal load
                             p_normal x its width (and a dashpot c_normal on its motion) */
} dem_confine;

typedef enum dem_wall_rough {
  DEM_WALL_SMOOTH = 0, /* the belts' surfaces are flat half-planes (the paper) */
  DEM_WALL_GLUED = 1   /* the discs touching a belt when shear starts are glued to it:
                          they move rigidly with it and their forces load it; in a box
                          with side walls a glued disc that reaches one is released */
} dem_wall_rough;

typedef struct dem_protocol_def {
  double target_width, target_height; /* 14 x 14                     [> 0] */
  double compact_speed;               /* 1.0 per wall                [> 0] */
  double rest_speed;                  /* 1e-3                        [>= 0] */
  double rest_max_time;               /* 20                          [>= 0] */
  double shear_speed;                 /* U, 5; negative reverses the shear [any] */
  dem_drive drive;                    /* DEM_DRIVE_VELOCITY */
  double k_drive;                     /* spring: stiffness, force per length (1e3) [> 0] */
  double c_drive;                     /* spring: dashpot, force per speed (0) [>= 0] */
  double wall_mass;                   /* spring, stress: the top wall's mass (58) [> 0] */
  dem_confine confine;                /* DEM_CONFINE_VOLUME */
  double p_normal;                    /* stress: normal load per unit width (500) [> 0] */
  double c_normal;                    /* stress: dashpot on the wall's normal motion (0) [>= 0] */
  dem_wall_rough wall_rough;          /* DEM_WALL_SMOOTH */
} dem_protocol_def;

dem_protocol_def dem_default_protocol_def(void);
/* The checks of dem_protocol_start that need no world, with the field named. */
dem_status dem_protocol_check(const dem_protocol_def* def, dem_refusal* out);
dem_status dem_protocol_start(dem_world* w, const dem_protocol_def* def);
/* Leave the protocol: phase becomes idle, walls keep their current velocities. */
dem_status dem_protocol_stop(dem_world* w);
/* The shear phase's drive: the top wall as a body, the glued discs. */
typedef struct dem_drive_state {
  double belt_travel;     /* spring: the top belt's travel since the shear started */
  double spring_end;      /* spring: the far end of the spring, -U t */
  double spring_stretch;  /* spring: spring_end - belt_travel (negative: pulling -x) */
  double spring_force;    /* spring: its force on the belt along x, last force pass */
  double belt_velocity;   /* the top belt's velocity along x */
  double wall_velocity;   /* the top wall's normal velocity (stress confinement) */
  double normal_load;     /* stress: the applied load, -p_normal x width (along y) */
  double wall_mass;       /* the top wall's mass, its glued discs included */
  uint32_t n_glued_bottom, n_glued_top, n_released;
} dem_drive_state;

dem_status dem_get_drive(const dem_world* w, dem_drive_state* out);

dem_phase dem_world_phase(const dem_world* w);
/* Step at which the current phase began. */
uint64_t dem_phase_start_step(const dem_world* w);
/* The step count and the DEM_WARN_* bits raised so far (0 for a pointer that is no
 * world): cheap, for a loop that checks them every step (dem_get_stats sums energies). */
uint64_t dem_world_step(const dem_world* w);
uint32_t dem_world_warnings(const dem_world* w);

/* ---- Stepping ------------------------------------------------------------------------ */
/* Advance n steps. *out_done (may be null) receives the steps completed. A step that
 * would overflow the world's near pairs (dem_capacities) is not taken (DEM_ERR_CAPACITY, world as after the
 * previous step). A step whose state becomes non-finite halts the world
 * (DEM_ERR_UNSTABLE, kept for every later dem_step). */
dem_status dem_step(dem_world* w, uint32_t n, uint32_t* out_done);

/* The same n steps with the same bits, 4-7% faster up to 1e5 discs and 12-17% at 1e6
 * on an AVX-512 machine (docs/performance.md): within the call, a step's finishing (its
 * summed forces made accelerations) is done in one sweep of the discs with the next
 * step's kick and drift, and each step tests its near-pair list after its kick, on the
 * moved discs (as LAMMPS does), except a world's first step.
 * Between calls the world is as dem_step leaves it. What differs from dem_step:
 *  - the list's rebuilds and rechecks (dem_stats), which come at other steps;
 *  - a failure is found after the next kick. A step whose state becomes non-finite
 *    halts the world (DEM_ERR_UNSTABLE, dem_halt.step that step, counted in *out_done)
 *    with its discs moved by one more kick and drift (the accelerations read zero); a
 *    rebuild that does not fit (DEM_ERR_CAPACITY, DEM_ERR_GEOMETRY) halts the world after
 *    its step's kick, instead of refusing the step.
 * The joined sweep runs on double worlds on the AVX2 and AVX-512 levels in the shear and
 * idle phases; other steps take dem_step's two sweeps, with the list test and failures
 * as above. docs/performance.md "dem_step_joined". */
dem_status dem_step_joined(dem_world* w, uint32_t n, uint32_t* out_done);

/* ---- Stepping on several threads, with the same bits --------------------------------
 * The kernel has no threads. dem_step_parallel takes the same steps as dem_step, with
 * the parts of a step that are independent per disc or per near pair (the kick and
 * drift, the contact law, the finishing) cut into chunks that the caller's executor
 * runs on its threads; everything that sums across discs or pairs (the forces on a
 * disc, the ledger) is added afterwards in dem_step's order. So the results are
 * bit-identical to dem_step's for any number of threads and any chunking.
 *
 * The executor: run(fn, task, n_chunks, user) must call fn(task, c) once for every c in
 * [0, n_chunks), in any order and on any threads (distinct chunks write distinct
 * memory), and return when all calls have returned. threads and min_items only size
 * the chunks (a stage of one chunk runs without the executor). Every stage of a step
 * cuts the discs alike: chunk c is the same consecutive discs in each, so an executor
 * that runs chunk c on the same thread every time keeps each thread's discs in its
 * cache. The scratch is caller memory of dem_step_scratch_bytes(w) bytes, 8-aligned;
 * it holds nothing between calls. */
typedef void dem_chunk_fn(void* task, uint32_t chunk);
typedef struct dem_executor {
  void (*run)(dem_chunk_fn* fn, void* task, uint32_t n_chunks, void* user);
  void* user;
  uint32_t threads;    /* threads run() runs at once (>= 1) */
  uint32_t min_items;  /* smallest chunk, in discs (0: 256) */
} dem_executor;

/* Scratch bytes dem_step_parallel needs for this world (0 for a pointer that is no
 * world): 44 per near pair and 17 per disc of its capacities, plus about 8 KiB. */
size_t dem_step_scratch_bytes(const dem_world* w);

/* dem_step's n steps and results; DEM_ERR_NULL for a null executor, run or scratch,
 * DEM_ERR_RANGE for threads 0, DEM_ERR_BUFFER for scratch too small or misaligned,
 * DEM_ERR_STATE in a kernel built with DEM_TINY (it has no parallel step); then nothing
 * is done. */
dem_status dem_step_parallel(dem_world* w, uint32_t n, uint32_t* out_done, const dem_executor* ex, void* scratch,
                             size_t scratch_bytes);

/* ---- Diagnostics --------------------------------------------------------------------- */
enum {
  DEM_WARN_DEEP_OVERLAP = 1u, /* an overlap exceeded a disc radius: the run is unstable */
  DEM_WARN_REST_TIMEOUT = 2u, /* the rest phase ended on rest_max_time, not at rest */
  DEM_WARN_FP_ENV = 4u        /* at init, the floating-point unit flushed subnormals
                                 (FTZ/DAZ) or did not round to nearest: results will not
                                 match other machines (double worlds only: a fixed-point
                                 world does not depend on it) */
};

typedef struct dem_stats {
  uint64_t step;            /* steps taken since init */
  double time;              /* step * dt */
  dem_phase phase;
  uint32_t n_discs;
  uint32_t n_contacts;      /* disc-disc contacts (overlap > 0) */
  uint32_t n_wall_contacts; /* disc-wall contacts */
  uint32_t n_sliding;       /* contacts (both kinds) at the Coulomb limit */
  uint32_t n_pairs;         /* near pairs held (capacity: dem_capacities.max_pairs) */
  uint64_t n_rebuilds;      /* near-pair list rebuilds so far */
  double kinetic_energy;    /* sum m v^2/2 + I omega^2/2 with the stored velocities */
  double max_speed;         /* max over discs of max(|v|, |omega| r) */
  uint32_t warnings;        /* DEM_WARN_* bits raised so far */
  uint64_t first_warning_step; /* step at which the first of them was raised */
  uint64_t deep_overlap_step;  /* step of the first DEM_WARN_DEEP_OVERLAP (0: none) */
  uint64_t rest_timeout_step;  /* step of DEM_WARN_REST_TIMEOUT (0: none) */
  uint64_t n_rechecks;      /* measurements of the discs' displacements since the list's
                               rebuild, each made instead of a rebuild when the travel
                               bound ran out (a rebuild follows the ones that find too
                               much); docs/model.md "Finding the contacts" */
} dem_stats;

dem_status dem_get_stats(const dem_world* w, dem_stats* out);

typedef enum dem_contact_kind { DEM_CONTACT_DISC = 0, DEM_CONTACT_WALL = 1 } dem_contact_kind;

/* Why the world halted, for a world whose dem_step returns an error that halts it
 * (DEM_ERR_UNSTABLE, DEM_ERR_TIMESTEP); status DEM_OK while it runs. */
typedef struct dem_halt {
  dem_status status;   /* DEM_OK, DEM_ERR_UNSTABLE or DEM_ERR_TIMESTEP */
  uint64_t step;       /* the step at which it halted */
  /* DEM_ERR_TIMESTEP: the first contact (disc pairs in (i, j) order, then walls) whose
   * rate-law dashpot c = (ck cs / v0) h is beyond the explicit limit c dt / m_eff <= 2,
   * m_eff = 1 / (1/m_i + 1/m_j + a_i^2/I_i + a_j^2/I_j) its effective tangential mass. */
  dem_contact_kind kind;
  uint32_t i, j;       /* discs, or disc and dem_wall */
  double overlap;      /* h */
  double ratio;        /* c dt / m_eff, > 2 */
  double dt_max;       /* the largest stable dt for this contact at this overlap */
  double dt_max_radius; /* ... at any overlap up to the smaller radius (a deeper overlap
                           is an unstable run anyway): a dt that keeps it stable */
} dem_halt;

dem_status dem_get_halt(const dem_world* w, dem_halt* out);

/* The field a call on w refused last (DEM_ERR_RANGE, DEM_ERR_NOT_FINITE ...), or
 * {"", ""} when no call has been refused for a field. Not part of the state. */
dem_status dem_last_refusal(const dem_world* w, dem_refusal* out);

/* ---- Contacts ------------------------------------------------------------------------ */

typedef struct dem_contact {
  dem_contact_kind kind;
  uint32_t i;        /* disc */
  uint32_t j;        /* other disc (j > i), or the dem_wall for a wall contact */
  double cx, cy;     /* contact point on disc i: x_i + lever * n */
  double nx, ny;     /* unit normal from i toward j (or toward the wall) */
  double overlap;    /* h > 0 */
  double fn;         /* normal force magnitude (repulsive, >= 0) */
  double fs;         /* tangential force on i along t = (-ny, nx) */
  int sliding;       /* 1 when at the Coulomb limit in the last step */
  double dissipation; /* plastic work of this contact since it began or since the last
                         dem_reset_contact_dissipation, whichever is later */
} dem_contact;

/* Iterate the contacts of the current positions (those of the last force evaluation,
 * or of the initial state before any step, when tangential forces are still 0):
 * disc-disc pairs in (i, j) order, then disc-wall contacts in (disc, wall) order. Start with a zeroed cursor; each call
 * returns DEM_OK and fills *out, or DEM_END. Stepping the world during an iteration
 * makes the next call return DEM_ERR_STATE. */
typedef struct dem_contact_cursor {
  uint64_t stamp;
  uint32_t stage, index;
} dem_contact_cursor;

dem_status dem_contact_next(const dem_world* w, dem_contact_cursor* cursor, dem_contact* out);

/* Zero every contact's dissipation counter (e.g. after writing them out). */
dem_status dem_reset_contact_dissipation(dem_world* w);

/* ---- Stress (docs/model.md eqs 16-22) ------------------------------------------------------ */
/* Mean stress over a disc, tension positive:
 *   sigma_ik = (1/V) [ sum_c F_i^c (x_k^c - x_k) - M_ik ],   V = pi r^2,
 * with F^c the contact forces on the disc at its contact points x^c = x + lever n, and
 * M = (I/2) [[-omega^2, -alpha], [alpha, -omega^2]] the inertial term. Not symmetric when
 * a viscous torque acts: sigma_12 - sigma_21 = -cv_rot omega / V. */
typedef struct dem_stress {
  double s11, s12, s21, s22;
  double p1, p2;       /* principal values of the symmetric part, p1 >= p2 */
  double dir_x, dir_y; /* unit direction of p2 (the principal compression when p2 < 0),
                          dir_y >= 0 (and dir_x > 0 when dir_y == 0): angle in [0, pi) */
} dem_stress;

/* Stress of every disc into out[0 .. n_discs-1]; count is the array's length. Refused
 * (DEM_ERR_BUFFER) when count < n_discs. Computed from the state after the last step. */
dem_status dem_get_stresses(const dem_world* w, dem_stress* out, uint32_t count);

/* Box stress from the walls: (1/A) sum over disc-wall contacts of F (x) x^c, with F the
 * force of the wall on the disc and A the box area; out = {s11, s12, s21, s22}. In a
 * periodic world only bottom and top walls contribute (s11 then lacks the side walls). */
dem_status dem_get_box_stress(const dem_world* w, double out[4]);

/* ---- Energy ledger (docs/model.md eq 23 and "Energy") ------------------------------------ */
/* Cumulative since the ledger started: at the first step, and again whenever discs are
 * added or changed (dem_add_disc, dem_set_disc, dem_move_disc, dem_fill_rsa), when it
 * restarts at zero.
 *   e_residual = w_walls - (e_kinetic + e_elastic - e_initial)
 *                - d_friction_dd - d_friction_dw - d_viscous
 * is the integrator's error. Discrete bookkeeping (central difference, v at half steps):
 *   e_kinetic  = sum m v^2/2 + I omega^2/2 with the stored velocities v(n-1/2);
 *   e_elastic  = sum over contacts cn h^2/2 (Hertz: 2 cn h^2.5/5) + Fs^2/(2 cs);
 *   d_friction = sum over sliding steps of ck Fn (|Fs*| - ck Fn) / cs (exact plastic work);
 *   d_viscous  = sum over steps of dt (cv v_old.(v_old + v_new)/2 + cv_rot likewise), the
 *                work of the viscous force of step n over the kick around it (not booked
 *                for a disc on its first kick after dem_add_disc / dem_set_disc, whose
 *                a = 0 holds no viscous force);
 *   w_walls    = sum over steps of sum_walls F_w . (normal move of the step + belt speed
 *                x dt), F_w the force of wall w on the discs at the force pass (the normal
 *                move is u_n dt, or less on the step a compaction reaches its target). */
typedef struct dem_ledger {
  uint64_t start_step;  /* step at which the ledger started */
  double w_walls, e_kinetic, e_elastic, e_initial;
  double d_friction_dd, d_friction_dw, d_viscous, e_residual;
  /* the last step's increments */
  double step_w_walls, step_d_friction_dd, step_d_friction_dw, step_d_viscous;
} dem_ledger;

dem_status dem_get_ledger(const dem_world* w, dem_ledger* out);

/* ---- Bit-exact replay: state hash and snapshots -------------------------------------- */
/* A 64-bit hash of the complete state, field by field in a defined order (not raw
 * memory): the definition, step, PRNG, walls, protocol, warnings, ledger, every disc
 * variable and constant, wall-contact histories, and every disc-disc contact with
 * history in (i, j) order. Caches (near-pair list, skin in use, cell grid) are not part
 * of the state, so the hash does not depend on the cell size, skin or capacities; nor
 * are the per-contact dissipation counters, which a caller may reset. */
dem_status dem_state_hash(const dem_world* w, uint64_t* out);

/* Snapshots: the complete state (the hash's fields plus the dissipation counters) in a
 * versioned, checksummed, little-endian byte format. dem_snapshot_size gives the bytes
 * needed now (it grows with discs and contacts). */
dem_status dem_snapshot_size(const dem_world* w, size_t* out_bytes);
/* Refused with DEM_ERR_BUFFER (nothing written) when cap < the size. */
dem_status dem_snapshot_save(const dem_world* w, void* buf, size_t cap, size_t* out_written);
/* A world in mem (as dem_world_init_caps, with the capacities of the world that saved
 * it: dem_snapshot_capacities; mem too small for them is DEM_ERR_BUFFER) from a snapshot
 * of len bytes. Continuing from it gives exactly the steps, hashes and outputs of the
 * uninterrupted run. A truncated, corrupted or wrong-version snapshot is refused
 * (DEM_ERR_CORRUPT, DEM_ERR_VERSION; its definition is checked like dem_world_init's) and
 * mem is not written. */
dem_status dem_snapshot_load(void* mem, size_t bytes, const void* snap, size_t len, dem_world** out);
/* The same into a world of other capacities: any that hold the snapshot's discs and
 * near pairs with history (else DEM_ERR_CAPACITY, nothing written). */
dem_status dem_snapshot_load_caps(void* mem, size_t bytes, const dem_capacities* caps, const void* snap, size_t len,
                                  dem_world** out);
/* The capacities of the world that saved the snapshot, and the least it needs (its discs
 * and near pairs with history; cells 1): either may be null. */
dem_status dem_snapshot_capacities(const void* snap, size_t len, dem_capacities* saved, dem_capacities* needed);

/* DEM_WARN_FP_ENV's test, for the caller: 1 when the floating-point environment is the
 * one the determinism contract needs (no flush-to-zero, no denormals-are-zero,
 * round to nearest). */
int dem_fp_env_ok(void);

#ifdef __cplusplus
}
#endif
#endif
