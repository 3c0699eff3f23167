/* tiny_check - what a DEM_TINY kernel (kernel/world.h: fixed point and the paper's laws
 * only, for a microcontroller's flash) refuses, by name, and that it still steps the
 * paper's case. Built on the host against a DEM_TINY libdem.a by port/cortex_m/tiny.sh;
 * exits 0 when every refusal names its field and the allowed world runs.
 */
#include <stdio.h>
#include <string.h>

#include "dem.h"

static int failures;

static void expect_refused(const char* what, const dem_params* p, const char* field) {
  dem_refusal why;
  const dem_status s = dem_params_check(p, &why);
  if (s != DEM_ERR_RANGE || strcmp(why.field, field) != 0) {
    printf("FAIL %s: status %s, field '%s' (expected '%s')\n", what, dem_status_str(s), why.field, field);
    ++failures;
  } else {
    printf("ok   %s: refused, field %s: %s\n", what, why.field, why.rule);
  }
}

static void chunk(dem_chunk_fn* fn, void* task, uint32_t n, void* user) {
  (void)user;
  for (uint32_t c = 0; c < n; ++c) fn(task, c);
}

static unsigned char mem[DEM_WORLD_BYTES(64, 384, 256)] DEM_ALIGN_64;

int main(void) {
  dem_params p = dem_default_params();
  expect_refused("number=double", &p, "number");
  p.number = DEM_NUMBER_FIXED;
  dem_params q = p;
  q.normal_law = DEM_NORMAL_HERTZ;
  expect_refused("normal_law=hertz", &q, "normal_law");
  q = p;
  q.lever = DEM_LEVER_CONTACT;
  expect_refused("lever=contact", &q, "lever");
  q = p;
  q.disc.friction_law = DEM_FRICTION_RATE_CAPPED;
  expect_refused("friction_law=rate_capped", &q, "disc.friction_law");
  q = p;
  q.wall_follows_disc = 0;
  q.wall = q.disc;
  q.wall.friction_law = DEM_FRICTION_STATIC_KINETIC;
  expect_refused("friction_law_wall=static_kinetic", &q, "wall.friction_law");

  dem_capacities caps = {64, 384, 256};
  dem_world* w = NULL;
  dem_status s = dem_world_init_caps(&mem, sizeof mem, &p, &caps, &w);
  dem_rsa_def rsa = dem_default_rsa_def();
  dem_protocol_def proto = dem_default_protocol_def();
  if (s == DEM_OK) s = dem_fill_rsa(w, &rsa, NULL);
  if (s == DEM_OK) s = dem_protocol_start(w, &proto);
  if (s == DEM_OK) s = dem_step(w, 1000, NULL);
  if (s != DEM_OK || dem_world_step(w) != 1000) {
    printf("FAIL the paper's case in fixed point: %s\n", dem_status_str(s));
    ++failures;
  } else {
    printf("ok   the paper's case in fixed point: 1000 steps\n");
  }
  /* No parallel step: refused, nothing done. */
  uint64_t scratch[1024];
  dem_executor ex = {chunk, NULL, 1, 0};
  uint32_t done = 7;
  s = dem_step_parallel(w, 10, &done, &ex, scratch, sizeof scratch);
  if (s != DEM_ERR_STATE || done != 0 || dem_world_step(w) != 1000) {
    printf("FAIL dem_step_parallel: %s, done %u\n", dem_status_str(s), (unsigned)done);
    ++failures;
  } else {
    printf("ok   dem_step_parallel: %s, nothing done\n", dem_status_str(s));
  }
  printf("tiny_check: %d failures\n", failures);
  return failures ? 1 : 0;
}
