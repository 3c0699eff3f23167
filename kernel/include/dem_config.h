/* dem_config.h - the capacities of a world and the memory they take.
 *
 * A world's arrays are sized by its capacities (dem_capacities: discs, near pairs, grid
 * cells), chosen by the caller at dem_world_init_caps; nothing is allocated at run time.
 * dem_world_init gives the default capacities below (override them with -D for a build
 * whose callers all use dem_world_init). DEM_WORLD_BYTES gives the memory of a world
 * of any capacities at compile time, for a static buffer: the same number as
 * dem_world_bytes().
 */
#ifndef DEM_CONFIG_H
#define DEM_CONFIG_H

/* The capacities dem_world_init gives a world (the host build holds 1e5 discs). */
#ifndef DEM_MAX_DISCS
#define DEM_MAX_DISCS 100000
#endif

/* Near pairs: every disc pair closer than r_i + r_j + skin (contacts and near-contacts,
 * each with its tangential history). A dense packing with the default skin uses about 3
 * per disc; the default leaves room for twice that. */
#ifndef DEM_MAX_PAIRS
#define DEM_MAX_PAIRS (6 * DEM_MAX_DISCS)
#endif

/* Cells of the uniform grid used to find near pairs. When the box needs more, the
 * cells are made larger (results do not depend on the cell size). */
#ifndef DEM_MAX_CELLS
#define DEM_MAX_CELLS 262144
#endif

/* The world's header (its scalars), before the arrays; the kernel checks that it fits. */
#define DEM_WORLD_HEADER_BYTES 4096ull
#define DEM_ROUND64_(v) ((((unsigned long long)(v)) + 63ull) & ~63ull)

/* Bytes of a world of max_discs discs, max_pairs near pairs and max_cells grid cells:
 * the header, then every array rounded up to a 64-byte line (per disc 207 bytes, per
 * pair 50, per cell 4). Equal to dem_world_bytes() of the same capacities. */
#define DEM_WORLD_BYTES(max_discs, max_pairs, max_cells)                                        \
  (DEM_WORLD_HEADER_BYTES + DEM_ROUND64_(64ull * (max_discs)) + DEM_ROUND64_(32ull * (max_discs)) + \
   2ull * DEM_ROUND64_(8ull * (max_discs)) + 2ull * DEM_ROUND64_(32ull * (max_discs)) +          \
   3ull * DEM_ROUND64_(1ull * (max_discs)) +                                                     \
   2ull * (3ull * DEM_ROUND64_(8ull * (max_pairs)) + DEM_ROUND64_(1ull * (max_pairs))) +         \
   DEM_ROUND64_(4ull * (max_discs)) + 2ull * DEM_ROUND64_(8ull * (max_discs)) +                  \
   DEM_ROUND64_(4ull * ((unsigned long long)(max_cells) + 1ull)) + 2ull * DEM_ROUND64_(4ull * (max_discs)))

/* The bytes of a world with the default capacities (dem_world_size()). */
#define DEM_WORLD_BYTES_DEFAULT DEM_WORLD_BYTES(DEM_MAX_DISCS, DEM_MAX_PAIRS, DEM_MAX_CELLS)

#endif
