/* dem_config.h - compile-time capacities of the kernel.
 *
 * Every array of the world is sized by these macros; nothing is allocated at run time.
 * Override any of them on the compiler command line (-DDEM_MAX_DISCS=64 ...) for a
 * smaller target; the kernel and every program that includes dem.h must then be built
 * with the same values (dem_world_size() reports the size the kernel was built with).
 */
#ifndef DEM_CONFIG_H
#define DEM_CONFIG_H

/* Discs a world can hold. The host build holds 1e5 discs. */
#ifndef DEM_MAX_DISCS
#define DEM_MAX_DISCS 100000
#endif

/* Near pairs a world can hold: every disc pair closer than r_i + r_j + skin (contacts
 * and near-contacts, each with its tangential history). A dense packing with the
 * default skin uses about 3 per disc; the default leaves room for twice that. */
#ifndef DEM_MAX_PAIRS
#define DEM_MAX_PAIRS (6 * DEM_MAX_DISCS)
#endif

/* Cells of the uniform grid used to find near pairs. When the box needs more, the
 * cells are made larger (results do not depend on the cell size). */
#ifndef DEM_MAX_CELLS
#define DEM_MAX_CELLS 262144
#endif

/* Upper bound on the bytes of a world, usable at compile time for a static buffer
 * (see dem_world_storage in dem.h). The kernel checks sizeof(world) <= this. */
#define DEM_WORLD_BYTES \
  (4096u + 224u * (unsigned long long)(DEM_MAX_DISCS) + \
   56u * (unsigned long long)(DEM_MAX_PAIRS) + 4u * ((unsigned long long)(DEM_MAX_CELLS) + 1u))

#endif
