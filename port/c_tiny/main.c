/* c_tiny - the paper's case in a 64-disc world in a static buffer, from dem.h alone.
 *
 * The memory an embedded program would keep: DEM_WORLD_BYTES(64, 384, 256) bytes, sized
 * at compile time for 64 discs, 384 near pairs and 256 grid cells (about 40 KB), no
 * allocation anywhere. It runs random sequential addition, consolidation, rest and shear
 * and compares dem_state_hash with a golden file (the hash does not depend on the
 * capacities):
 *
 *   c_tiny GOLDEN_FILE U [double|fixed [joined]]
 *
 * e.g. c_tiny host_tests/golden/paper_u5.txt 5. joined: steps with dem_step_joined (the
 * same hashes). Prints the world's bytes and exits 0 when every hash matches. C99.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

#define TINY_DISCS 64
#define TINY_PAIRS 384
#define TINY_CELLS 256

static unsigned char mem[DEM_WORLD_BYTES(TINY_DISCS, TINY_PAIRS, TINY_CELLS)] DEM_ALIGN_64;

static int check(dem_status s, const char* what) {
  if (s == DEM_OK) return 1;
  fprintf(stderr, "c_tiny: %s: %s\n", what, dem_status_str(s));
  return 0;
}

int main(int argc, char** argv) {
  dem_capacities caps;
  dem_params params = dem_default_params();
  dem_rsa_def rsa = dem_default_rsa_def();
  dem_protocol_def proto = dem_default_protocol_def();
  dem_world* w = NULL;
  char line[256];
  unsigned long long at = 0;
  int matched = 0;
  int joined = 0;
  FILE* f;
  if (argc < 3 || argc > 5 || (argc == 5 && strcmp(argv[4], "joined") != 0)) {
    fprintf(stderr, "usage: c_tiny GOLDEN_FILE U [double|fixed [joined]]\n");
    return 2;
  }
  if (argc >= 4 && strcmp(argv[3], "fixed") == 0) params.number = DEM_NUMBER_FIXED;
  joined = argc == 5;
  proto.shear_speed = strtod(argv[2], NULL);
  caps.max_discs = TINY_DISCS;
  caps.max_pairs = TINY_PAIRS;
  caps.max_cells = TINY_CELLS;
  if (dem_world_bytes(&caps) != sizeof mem) {
    fprintf(stderr, "c_tiny: DEM_WORLD_BYTES gives %zu bytes, dem_world_bytes %zu\n", sizeof mem,
            dem_world_bytes(&caps));
    return 1;
  }
  if (!check(dem_world_init_caps(mem, sizeof mem, &params, &caps, &w), "dem_world_init_caps")) return 1;
  if (!check(dem_fill_rsa(w, &rsa, NULL), "dem_fill_rsa")) return 1;
  if (!check(dem_protocol_start(w, &proto), "dem_protocol_start")) return 1;
  f = fopen(argv[1], "r");
  if (!f) {
    fprintf(stderr, "c_tiny: cannot open %s\n", argv[1]);
    return 1;
  }
  while (fgets(line, sizeof line, f)) {
    unsigned long long step = 0, want = 0;
    uint64_t h = 0;
    if (line[0] == '#' || sscanf(line, "%llu %llx", &step, &want) != 2) continue;
    while (at < step) {
      uint32_t done = 0;
      const uint32_t n = (uint32_t)(step - at);
      const dem_status s = joined ? dem_step_joined(w, n, &done) : dem_step(w, n, &done);
      if (!check(s, joined ? "dem_step_joined" : "dem_step")) return 1;
      at += done;
    }
    if (!check(dem_state_hash(w, &h), "dem_state_hash")) return 1;
    if ((unsigned long long)h != want) {
      fprintf(stderr, "c_tiny: %s: the state hash differs at step %llu: expected %016llx, actual %016llx\n", argv[1],
              step, want, (unsigned long long)h);
      return 1;
    }
    ++matched;
  }
  fclose(f);
  if (matched == 0) {
    fprintf(stderr, "c_tiny: %s: no \"step hash\" lines\n", argv[1]);
    return 1;
  }
  printf("c_tiny           %d state hashes of %s reproduced in a static %zu-byte world (%u discs of %u)%s\n", matched,
         argv[1], sizeof mem, dem_disc_count(w), TINY_DISCS, joined ? ", dem_step_joined" : "");
  return 0;
}
