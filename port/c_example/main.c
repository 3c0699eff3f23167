/* c_example - the kernel's C ABI used from plain C99.
 *
 * A short version of the paper's experiment: the paper's constants, random sequential
 * addition in the 20 x 20 box, consolidation to 14 x 14 (faster than the default, and
 * with a short rest limit, to keep the run to a fraction of a second), then a few
 * hundred steps of shear at U = 5. Prints a summary; exits non-zero if any call fails
 * or the numbers make no sense.
 *
 * With arguments, it then reproduces golden state hashes from C (README, "Determinism"):
 *   c_example GOLDEN_FILE U [double|fixed [coulomb|rate_capped]]
 * runs the paper's case with shear speed U (dem_default_params, seed 1; the default RSA;
 * dem_default_protocol_def with shear_speed U) in the number type given (default double;
 * fixed: DEM_NUMBER_FIXED) and compares dem_state_hash with every "step hash" line of
 * GOLDEN_FILE (make test does this for host_tests/golden/paper_u5.txt with U = 5, and
 * paper_fixed_u005.txt with U = 0.05 fixed). DEM_GOLDEN_CELL_SIZE and DEM_GOLDEN_SKIN set the cell size and the skin,
 * which must not change the hashes. Exits 1 on the first differing hash.
 *
 * Build and run: make c-example
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* A double from the environment (0 and fallback when unset); -1 when malformed. */
static int env_double(const char* name, double fallback, double* out) {
  const char* v = getenv(name);
  char* end = NULL;
  *out = fallback;
  if (!v || !*v) return 0;
  *out = strtod(v, &end);
  if (end == v || *end != '\0') {
    fprintf(stderr, "c_example: %s=%s is not a number\n", name, v);
    return -1;
  }
  return 0;
}

#define MAX_GOLDEN 1000

/* The golden file's "step hash" lines ('#' lines are comments). Returns the count, or
 * -1 after printing why. */
static int read_golden(const char* path, unsigned long long* steps, unsigned long long* hashes) {
  char line[512];
  int n = 0, lineno = 0;
  FILE* f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "c_example: cannot open %s\n", path);
    return -1;
  }
  while (fgets(line, sizeof line, f)) {
    char *p = line, *end = NULL;
    ++lineno;
    if (line[0] == '#' || line[0] == '\n' || line[0] == '\0') continue;
    if (n == MAX_GOLDEN) {
      fprintf(stderr, "c_example: %s: more than %d hashes\n", path, MAX_GOLDEN);
      n = -1;
      break;
    }
    steps[n] = strtoull(p, &end, 10);
    if (end == p || *end != ' ' || strspn(end + 1, "0123456789abcdef") != 16 ||
        (end[17] != '\n' && end[17] != '\0') || (n > 0 && steps[n] <= steps[n - 1])) {
      fprintf(stderr, "c_example: %s:%d: not \"step hash\" (increasing steps, 16 hex digits)\n", path, lineno);
      n = -1;
      break;
    }
    hashes[n] = strtoull(end + 1, NULL, 16);
    ++n;
  }
  fclose(f);
  if (n == 0) fprintf(stderr, "c_example: %s: no \"step hash\" lines\n", path);
  return n > 0 ? n : -1;
}

/* The paper's case with shear speed U, hashed at the golden file's steps. */
static int golden_check(const char* path, const char* speed, const char* number, const char* law) {
  static unsigned long long steps[MAX_GOLDEN], hashes[MAX_GOLDEN];
  dem_params params = dem_default_params();
  dem_rsa_def rsa = dem_default_rsa_def();
  dem_protocol_def proto = dem_default_protocol_def();
  dem_world* w = NULL;
  unsigned long long at = 0;
  uint64_t h = 0;
  uint32_t done = 0;
  char* end = NULL;
  int n, k;

  if (strcmp(number, "fixed") == 0) params.number = DEM_NUMBER_FIXED;
  else if (strcmp(number, "double") != 0) return fail("the number type must be double or fixed");
  if (strcmp(law, "rate_capped") == 0) params.disc.friction_law = DEM_FRICTION_RATE_CAPPED;
  else if (strcmp(law, "coulomb") != 0) return fail("the friction law must be coulomb or rate_capped");
  proto.shear_speed = strtod(speed, &end);
  if (end == speed || *end != '\0') return fail("the shear speed U is not a number");
  if (env_double("DEM_GOLDEN_CELL_SIZE", 0.0, &params.cell_size) != 0) return 1;
  if (env_double("DEM_GOLDEN_SKIN", params.skin, &params.skin) != 0) return 1;
  n = read_golden(path, steps, hashes);
  if (n < 0) return 1;
  if (!dem_fp_env_ok()) fprintf(stderr, "c_example: FTZ/DAZ set: the golden hashes cannot match\n");

  if (!check(dem_world_init(&mem, sizeof mem, &params, &w), "dem_world_init")) return 1;
  if (!check(dem_fill_rsa(w, &rsa, NULL), "dem_fill_rsa")) return 1;
  if (!check(dem_protocol_start(w, &proto), "dem_protocol_start")) return 1;
  for (k = 0; k < n; ++k) {
    while (at < steps[k]) {
      const unsigned long long left = steps[k] - at;
      const uint32_t chunk = left > 100000u ? 100000u : (uint32_t)left;
      if (!check(dem_step(w, chunk, &done), "dem_step")) return 1;
      at += done;
    }
    if (!check(dem_state_hash(w, &h), "dem_state_hash")) return 1;
    if ((unsigned long long)h != hashes[k]) {
      fprintf(stderr,
              "c_example: %s: the state hash differs first at step %llu: expected %016llx, actual %016llx\n",
              path, steps[k], hashes[k], (unsigned long long)h);
      return 1;
    }
  }
  printf("golden           %d state hashes of %s reproduced (U = %s, %s, steps %llu .. %llu)\n", n, path, speed,
         number, steps[0], steps[n - 1]);
  return 0;
}

static int experiment(void);

int main(int argc, char** argv) {
  int rc;
  if (argc != 1 && argc != 3 && argc != 4 && argc != 5) {
    fprintf(stderr, "usage: c_example [GOLDEN_FILE U [double|fixed [coulomb|rate_capped]]]\n");
    return 2;
  }
  rc = experiment();
  if (rc == 0 && argc >= 3)
    rc = golden_check(argv[1], argv[2], argc >= 4 ? argv[3] : "double", argc == 5 ? argv[4] : "coulomb");
  return rc;
}

static int experiment(void) {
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
