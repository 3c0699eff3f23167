/* startup.c - the vector table of the Cortex-M3 program (port/cortex_m): the initial
 * stack pointer and the reset vector, newlib's _start (rdimon: semihosting), which
 * zeroes .bss, calls main and exits through semihosting. A fault prints the fault
 * status registers and the faulting pc, and exits with 3. */
#include <stdint.h>
#include <stdio.h>

extern void _start(void);
extern void _exit(int);
extern char __stack_top[];

void fault_report(const uint32_t* frame) {
  const volatile uint32_t* scb = (const volatile uint32_t*)0xE000ED28u;  // CFSR, HFSR, DFSR, MMFAR, BFAR
  printf("cortex_m: fault: CFSR %08lx HFSR %08lx MMFAR %08lx BFAR %08lx pc %08lx lr %08lx\n", (unsigned long)scb[0],
         (unsigned long)scb[1], (unsigned long)scb[3], (unsigned long)scb[4], (unsigned long)frame[6],
         (unsigned long)frame[5]);
  _exit(3);
}

__attribute__((naked)) static void fault(void) {
  __asm__ volatile("tst lr, #4\n ite eq\n mrseq r0, msp\n mrsne r0, psp\n b fault_report\n");
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)__stack_top, _start, fault, fault, fault, fault, fault, 0, 0, 0, 0,
    fault, fault, 0, fault, fault};
