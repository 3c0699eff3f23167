// param_table.h - every field of dem_params and dem_protocol_def, once: its name, type,
// default, range, how it converts to the world's number type, where it sits in the state
// enumeration (hash and snapshot) and its help text.
//
// The defaults functions, the argument checks (with the refused field named), the
// conversion to the number type, the state enumeration (state.h) and the parameter
// listing of the C ABI (dem_param_count / dem_param_get, from which demsim builds its
// keys and help) are all generated from these rows. Adding a parameter: a field in
// dem.h, a row here, its use in the physics, its tests.
//
// Columns: X(kind, field, key, default, min, min_open, max, flags, choices, follows, help)
//   kind     REAL (double), ENUM (an enum, values 0 .. max), INT (an int in [min, max]),
//            U64 (uint64_t, any value)
//   field    the member of the struct (a path: disc.cn)
//   key      its name for front ends (demsim key=value, the help listing)
//   min      REAL: smallest value (> min when min_open), or -1e308 for none;
//   max      REAL: largest value (1e308 for none); INT and ENUM: the largest value
//   flags    kPos      must be > 0 and stay > 0 in the number type
//            kNz       a value > 0 must stay > 0 in the number type (a fixed-point
//                      constant must not round to 0)
//            kConv     converted to the number type (Params<R> / Protocol<R>)
//            kCache    not hashed (results do not depend on it), saved in snapshots
//            kExt      in the extension block of the state: hashed only when the world
//                      uses something beyond the paper's model (state.h), so that the
//                      paper's golden hashes stay as they were
//            kWall     checked and used only when walls have their own material
//            kNoKey    set by a front end from its own keys (demsim: box0, box1, U)
//   choices  ENUM: its words in value order, "a|b|c"
//   follows  a front end's default for it is this key's value ("cv" for cv_rot), or null
//
// The order of the rows is the order of the state enumeration: the rows before the
// first kExt row are the definition as the paper's golden hashes enumerate it.
#ifndef DEM_PARAM_TABLE_H
#define DEM_PARAM_TABLE_H

namespace dem {

enum : unsigned {
  kPos = 1u,
  kNz = 2u,
  kConv = 4u,
  kCache = 8u,
  kExt = 16u,
  kWall = 32u,
  kNoKey = 64u,
};

constexpr double kNoMin = -1e308, kNoMax = 1e308;

}  // namespace dem

// clang-format off
#define DEM_PARAMS_TABLE(X) \
  X(REAL, dt, "dt", 1e-3, 0, 1, dem::kNoMax, dem::kPos | dem::kConv, "", nullptr, \
    "time step") \
  X(REAL, disc.cn, "cn", 1e4, 0, 1, dem::kNoMax, dem::kPos | dem::kConv, "", nullptr, \
    "normal stiffness Cn of disc-disc contacts") \
  X(REAL, disc.cs, "cs", 1e4, 0, 0, dem::kNoMax, dem::kNz | dem::kConv, "", nullptr, \
    "tangential stiffness Cs of disc-disc contacts (0: frictionless)") \
  X(REAL, disc.ck, "ck", 0.5, 0, 0, dem::kNoMax, dem::kNz | dem::kConv, "", nullptr, \
    "friction coefficient Ck of disc-disc contacts (static, and the sliding limit)") \
  X(REAL, cv, "cv", 10, 0, 0, dem::kNoMax, dem::kNz | dem::kConv, "", nullptr, \
    "viscous force coefficient: f = -cv v") \
  X(REAL, cv_rot, "cv_rot", 10, 0, 0, dem::kNoMax, dem::kNz | dem::kConv, "", "cv", \
    "viscous torque coefficient: torque = -cv_rot omega") \
  X(ENUM, integrator, "integrator", 0, 0, 0, 1, 0u, "central|euler", nullptr, \
    "central: central difference (Cundall); euler: eq 2 as printed") \
  X(ENUM, normal_law, "normal_law", 0, 0, 0, 1, 0u, "linear|hertz", nullptr, \
    "normal force: cn h (linear) or cn h^1.5 (hertz)") \
  X(ENUM, lever, "lever", 0, 0, 0, 1, 0u, "radius|contact", nullptr, \
    "lever arm of the tangential force: r_i, or r_i - h/2 (contact point)") \
  X(INT, periodic_x, "periodic_x", 0, 0, 0, 1, 0u, "", nullptr, \
    "1: x periodic over [box_left, box_right) (no left/right walls)") \
  X(REAL, box_left, "box_left", 0, dem::kNoMin, 0, dem::kNoMax, dem::kNoKey, "", nullptr, \
    "initial x of the left wall") \
  X(REAL, box_right, "box_right", 20, dem::kNoMin, 0, dem::kNoMax, dem::kNoKey, "", nullptr, \
    "initial x of the right wall (> box_left)") \
  X(REAL, box_bottom, "box_bottom", 0, dem::kNoMin, 0, dem::kNoMax, dem::kNoKey, "", nullptr, \
    "initial y of the bottom wall") \
  X(REAL, box_top, "box_top", 20, dem::kNoMin, 0, dem::kNoMax, dem::kNoKey, "", nullptr, \
    "initial y of the top wall (> box_bottom)") \
  X(REAL, skin, "skin", 0.2, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kCache, "", nullptr, \
    "near-pair margin (results do not depend on it)") \
  X(REAL, cell_size, "cell_size", 0, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kCache, "", nullptr, \
    "grid cell size, 0 = automatic (results do not depend on it)") \
  X(U64, seed, "seed", 1, 0, 0, 0, 0u, "", nullptr, \
    "seed of the world's PRNG (random sequential addition)") \
  X(ENUM, number, "number", 0, 0, 0, 1, 0u, "double|fixed", nullptr, \
    "number type: double, or fixed (Q32.32 integers: bit-exact on any platform)") \
  X(ENUM, simd, "simd", 0, 0, 0, 4, dem::kExt | dem::kCache, "auto|scalar|sse2|avx2|avx512", nullptr, \
    "vector level of the disc-disc pass (results do not depend on it); auto: the best the processor has") \
  X(ENUM, disc.friction_law, "friction_law", 0, 0, 0, 3, dem::kExt, "coulomb|rate|rate_capped|static_kinetic", nullptr, \
    "friction law of disc-disc contacts (eq 9): coulomb (static = kinetic = ck), rate (as printed), rate_capped, static_kinetic") \
  X(REAL, disc.ck_kinetic, "ck_kinetic", 0.3, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kExt, "", nullptr, \
    "static_kinetic: friction coefficient while sliding (<= ck)") \
  X(REAL, disc.v0, "v0", 1, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kExt, "", nullptr, \
    "rate, rate_capped: slip rate at which the sliding force reaches ck Fn") \
  X(INT, wall_follows_disc, "wall_follows_disc", 1, 0, 0, 1, dem::kExt | dem::kNoKey, "", nullptr, \
    "1: disc-wall contacts use the disc material; 0: the wall material") \
  X(REAL, wall.cn, "cn_wall", 1e4, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kExt | dem::kWall, "", "cn", \
    "normal stiffness of disc-wall contacts") \
  X(REAL, wall.cs, "cs_wall", 1e4, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kExt | dem::kWall, "", "cs", \
    "tangential stiffness of disc-wall contacts") \
  X(REAL, wall.ck, "ck_wall", 0.5, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kExt | dem::kWall, "", "ck", \
    "friction coefficient of disc-wall contacts") \
  X(ENUM, wall.friction_law, "friction_law_wall", 0, 0, 0, 3, dem::kExt | dem::kWall, "coulomb|rate|rate_capped|static_kinetic", "friction_law", \
    "friction law of disc-wall contacts") \
  X(REAL, wall.ck_kinetic, "ck_kinetic_wall", 0.3, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kExt | dem::kWall, "", "ck_kinetic", \
    "static_kinetic walls: friction coefficient while sliding (<= ck_wall)") \
  X(REAL, wall.v0, "v0_wall", 1, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kExt | dem::kWall, "", "v0", \
    "rate laws at walls: slip rate at which the sliding force reaches ck_wall Fn")

#define DEM_PROTOCOL_TABLE(X) \
  X(REAL, target_width, "target_width", 14, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kNoKey, "", nullptr, \
    "box width after consolidation (periodic: the period)") \
  X(REAL, target_height, "target_height", 14, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kNoKey, "", nullptr, \
    "box height after consolidation") \
  X(REAL, compact_speed, "compact_speed", 1, 0, 1, dem::kNoMax, dem::kPos | dem::kConv, "", nullptr, \
    "speed of each wall during consolidation") \
  X(REAL, rest_speed, "rest_speed", 1e-3, 0, 0, dem::kNoMax, dem::kConv, "", nullptr, \
    "at rest when every disc has |v| and |omega| r below this") \
  X(REAL, rest_max_time, "rest_max_time", 20, 0, 0, dem::kNoMax, dem::kConv, "", nullptr, \
    "longest rest phase; shear then starts anyway, with a warning (0: no rest phase)") \
  X(REAL, shear_speed, "U", 5, dem::kNoMin, 0, dem::kNoMax, dem::kConv, "", nullptr, \
    "shear speed: bottom wall belt +U, top wall -U (negative reverses the shear)") \
  X(ENUM, drive, "drive", 0, 0, 0, 1, dem::kExt, "velocity|spring", nullptr, \
    "velocity: belts at +-U (the paper); spring: the top belt pulled through a spring from a point moving at -U") \
  X(REAL, k_drive, "k_drive", 1e3, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kExt, "", nullptr, \
    "spring drive: stiffness of the spring (force per length)") \
  X(REAL, c_drive, "c_drive", 0, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kExt, "", nullptr, \
    "spring drive: dashpot beside the spring (force per speed)") \
  X(REAL, wall_mass, "wall_mass", 58, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kExt, "", nullptr, \
    "spring drive, stress confinement: mass of the top wall (the paper's discs weigh 58)") \
  X(ENUM, confine, "confine", 0, 0, 0, 1, dem::kExt, "volume|stress", nullptr, \
    "volume: walls fixed in their normal direction (the paper); stress: the top wall carries the load p_normal") \
  X(REAL, p_normal, "p_normal", 500, 0, 1, dem::kNoMax, dem::kPos | dem::kConv | dem::kExt, "", nullptr, \
    "stress confinement: normal load on the top wall per unit width (a 2D stress)") \
  X(REAL, c_normal, "c_normal", 0, 0, 0, dem::kNoMax, dem::kNz | dem::kConv | dem::kExt, "", nullptr, \
    "stress confinement: dashpot on the top wall's normal motion (force per speed)") \
  X(ENUM, wall_rough, "wall_rough", 0, 0, 0, 1, dem::kExt, "smooth|glued", nullptr, \
    "smooth: flat belts (the paper); glued: the discs touching a belt at the start of shear move with it")
// clang-format on

#endif
