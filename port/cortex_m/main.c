/* cortex_m - the paper's case on a bare-metal Cortex-M3, in fixed point, in a static
 * world of DEM_WORLD_BYTES(64, 384, 256) bytes; checked against a golden file.
 *
 * Built by port/cortex_m/build.sh with arm-none-eabi-gcc for QEMU's mps2-an385 board
 * (Cortex-M3, no FPU) and run with semihosting (make cortex-m):
 *   qemu-system-arm -M mps2-an385 -nographic -semihosting -kernel cortex_m.elf
 * Random sequential addition, consolidation, rest and shear at U = 5, number = fixed;
 * dem_state_hash at every step of golden.h (made from host_tests/golden/paper_fixed_u5.txt
 * by build.sh). Prints each hash and exits through semihosting: 0 when all match. The
 * harness uses newlib (printf, exit); the kernel uses nothing of it but memcpy/memset.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "dem.h"
#include "golden.h" /* GOLDEN_U, GOLDEN_N, golden_step[], golden_hash[] */

#define M_DISCS 64
#define M_PAIRS 384
#define M_CELLS 256

static unsigned char mem[DEM_WORLD_BYTES(M_DISCS, M_PAIRS, M_CELLS)] DEM_ALIGN_64;

#if defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__) /* the Cortex-M3 (not the host: make tiny-check) */
/* SysTick, the Cortex-M's 24-bit down counter, on the processor clock, no interrupt. Under
 * qemu-system-arm -icount shift=0 the clock is virtual: it advances with the instructions
 * executed, so ticks over a loop of known length convert ticks to instructions. */
#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)

static inline uint32_t ticks_since(uint32_t t0) { return (t0 - SYST_CVR) & 0xFFFFFFu; }

/* 2 n instructions (subs, bne) and the ticks they took. */
static inline uint32_t calibrate(uint32_t n) {
  const uint32_t t0 = SYST_CVR;
  __asm__ volatile("1: subs %0, %0, #1\n bne 1b\n" : "+r"(n) : : "cc");
  return ticks_since(t0);
}
#endif

static int ok(dem_status s, const char* what) {
  if (s == DEM_OK) return 1;
  printf("cortex_m: %s: %s\n", what, dem_status_str(s));
  return 0;
}

int main(void) {
  dem_capacities caps;
  dem_params params = dem_default_params();
  dem_rsa_def rsa = dem_default_rsa_def();
  dem_protocol_def proto = dem_default_protocol_def();
  dem_world* w = NULL;
  uint64_t at = 0;
  int k, matched = 0;
  params.number = DEM_NUMBER_FIXED;
  proto.shear_speed = GOLDEN_U;
  caps.max_discs = M_DISCS;
  caps.max_pairs = M_PAIRS;
  caps.max_cells = M_CELLS;
  printf("cortex_m: world %u bytes (64 discs, 384 pairs, 256 cells), number fixed, U = %d\n",
         (unsigned)sizeof mem, (int)GOLDEN_U);
  if (!ok(dem_world_init_caps(mem, sizeof mem, &params, &caps, &w), "dem_world_init_caps")) exit(1);
  if (!ok(dem_fill_rsa(w, &rsa, NULL), "dem_fill_rsa")) exit(1);
  if (!ok(dem_protocol_start(w, &proto), "dem_protocol_start")) exit(1);
  for (k = 0; k < GOLDEN_N; ++k) {
    uint64_t h = 0;
    while (at < golden_step[k]) {
      uint32_t done = 0;
      if (!ok(dem_step(w, (uint32_t)(golden_step[k] - at), &done), "dem_step")) exit(1);
      at += done;
    }
    if (!ok(dem_state_hash(w, &h), "dem_state_hash")) exit(1);
    printf("step %5lu  hash %08lx%08lx  %s\n", (unsigned long)at, (unsigned long)(h >> 32),
           (unsigned long)(h & 0xffffffffu), h == golden_hash[k] ? "golden" : "DIFFERS");
    if (h != golden_hash[k]) exit(1);
    ++matched;
  }
  printf("cortex_m: %d state hashes of the fixed golden file reproduced (%u discs)\n", matched,
         (unsigned)dem_disc_count(w));
#if defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__)
  {  /* Instructions per step of the shear that follows (meaningful under -icount only). */
    const uint32_t n_cal = 1u << 20, n_steps = 200;
    uint64_t ticks = 0;
    uint32_t cal, s, most = 0;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    cal = calibrate(n_cal);
    for (s = 0; s < n_steps; ++s) {
      const uint32_t t0 = SYST_CVR;
      uint32_t done = 0, dt;
      if (!ok(dem_step(w, 1, &done), "dem_step")) exit(1);
      dt = ticks_since(t0);
      ticks += dt;
      if (dt > most) most = dt;
    }
    if (cal > 0) {
      const double per_tick = 2.0 * n_cal / cal;
      dem_stats st;
      if (!ok(dem_get_stats(w, &st), "dem_get_stats")) exit(1);
      printf("cortex_m: instructions per shear step (qemu -icount, %u steps from step %lu): mean %.0f, max %.0f; "
             "%u contacts at the end (calibration: %lu ticks for %lu instructions)\n",
             (unsigned)n_steps, (unsigned long)at, (double)ticks / n_steps * per_tick, most * per_tick,
             (unsigned)(st.n_contacts + st.n_wall_contacts), (unsigned long)cal, (unsigned long)(2u * n_cal));
    }
  }
#endif
  return 0;
}
