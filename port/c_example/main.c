/* c_example - the kernel's C ABI used from plain C99.
 *
 * A short version of the paper's experiment: the paper's constants, random sequential
 * addition in the 20 x 20 box, consolidation to 14 x 14 (faster than the default, and
 * with a short rest limit, to keep the run to a fraction of a second), then a few
 * hundred steps of shear at U = 5. Prints a summary; exits non-zero if any call fails
 * or the numbers make no sense.
 *
 * Build and run: make c-example
 */
#include <math.h>
#include <stdio.h>

#include "dem.h"

static dem_world_storage mem; /* about 44 MB with the host capacities: static, not stack */

#define SHEAR_STEPS 300u
#define STEP_CHUNK 100u
#define MAX_STEPS 100000u /* safety net: the protocol below needs about 3000 steps */

static int check(dem_status st, const char* what) {
  if (st != DEM_OK) {
    fprintf(stderr, "c_example: %s failed: %s\n", what, dem_status_str(st));
    return 0;
  }
  return 1;
}

static int fail(const char* why) {
  fprintf(stderr, "c_example: %s\n", why);
  return 1;
}

int main(void) {
  dem_params params = dem_default_params();
  dem_rsa_def rsa = dem_default_rsa_def();
  dem_protocol_def proto = dem_default_protocol_def();
  dem_world* w = NULL;
  dem_stats stats;
  dem_wall_state top;
  dem_contact_cursor cursor = {0, 0, 0};
  dem_contact c;
  dem_status st;
  uint32_t added = 0, done = 0, n_discs, disc_contacts = 0, wall_contacts = 0;
  uint64_t steps = 0, shear_start;
  double fn_sum = 0.0;

  if (sizeof mem < dem_world_size()) return fail("dem_world_storage smaller than dem_world_size()");
  if (!check(dem_world_init(&mem, sizeof mem, &params, &w), "dem_world_init")) return 1;

  if (!check(dem_fill_rsa(w, &rsa, &added), "dem_fill_rsa")) return 1;
  n_discs = dem_disc_count(w);
  if (added == 0 || n_discs != added) return fail("random sequential addition placed no discs");

  proto.compact_speed = 5.0; /* 0.6 s of compaction instead of 3 s */
  proto.rest_max_time = 2.0; /* at most 2 s of rest */
  if (!check(dem_protocol_start(w, &proto), "dem_protocol_start")) return 1;

  /* Step in chunks until SHEAR_STEPS steps into the shear phase. */
  for (;;) {
    if (dem_world_phase(w) == DEM_PHASE_SHEAR &&
        steps - dem_phase_start_step(w) >= SHEAR_STEPS)
      break;
    if (steps >= MAX_STEPS) return fail("the shear phase was not reached");
    st = dem_step(w, STEP_CHUNK, &done);
    steps += done;
    if (!check(st, "dem_step")) return 1;
  }
  shear_start = dem_phase_start_step(w);

  if (!check(dem_get_stats(w, &stats), "dem_get_stats")) return 1;
  if (!check(dem_get_wall(w, DEM_WALL_TOP, &top), "dem_get_wall")) return 1;

  /* Count the contacts of the last force evaluation. */
  while ((st = dem_contact_next(w, &cursor, &c)) == DEM_OK) {
    if (c.kind == DEM_CONTACT_DISC)
      ++disc_contacts;
    else
      ++wall_contacts;
    if (!(c.overlap > 0.0) || !(c.fn >= 0.0) || !isfinite(c.fs)) return fail("a contact with nonsense values");
    fn_sum += c.fn;
  }
  if (st != DEM_END) {
    check(st, "dem_contact_next");
    return 1;
  }

  printf("discs            %u (random sequential addition, seed %llu)\n", (unsigned)n_discs,
         (unsigned long long)params.seed);
  printf("phase            %s (shear began at step %llu; now step %llu, t = %.3f)\n",
         dem_phase_str(stats.phase), (unsigned long long)shear_start,
         (unsigned long long)stats.step, stats.time);
  printf("top wall force   fx = %.6g  fy = %.6g\n", top.fx, top.fy);
  printf("kinetic energy   %.6g\n", stats.kinetic_energy);
  printf("contacts         %u disc-disc, %u disc-wall (sum of normal forces %.6g)\n",
         (unsigned)disc_contacts, (unsigned)wall_contacts, fn_sum);
  if (stats.warnings != 0u)
    printf("warnings         0x%x since step %llu\n", (unsigned)stats.warnings,
           (unsigned long long)stats.first_warning_step);

  /* Sanity checks. */
  if (stats.n_discs != n_discs) return fail("disc count changed");
  if (stats.phase != DEM_PHASE_SHEAR) return fail("not in the shear phase");
  if (!isfinite(top.fx) || !isfinite(top.fy) || !isfinite(stats.kinetic_energy) ||
      !isfinite(stats.max_speed))
    return fail("non-finite values");
  if (!(stats.kinetic_energy > 0.0)) return fail("no kinetic energy while shearing");
  if (!(top.fy > 0.0)) return fail("the packing does not press on the top wall");
  if (disc_contacts == 0u || wall_contacts == 0u) return fail("no contacts in a compressed packing");
  if (disc_contacts != stats.n_contacts || wall_contacts != stats.n_wall_contacts)
    return fail("contact iteration disagrees with dem_get_stats");
  if (stats.warnings & DEM_WARN_DEEP_OVERLAP) return fail("deep overlap: the run is unstable");
  return 0;
}
