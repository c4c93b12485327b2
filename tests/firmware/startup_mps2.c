/*
 * Reset for QEMU's mps2-an386: the vector table at 0 (initial stack
 * pointer, reset handler, faults), .bss zeroed, the stack painted for
 * fw_stack_used, the FPU switched on (CPACR: full access to CP10 and
 * CP11, which a hard-float build needs before its first float
 * instruction), then main. QEMU loads .data straight into RAM from the
 * ELF file, so there is nothing to copy.
 */
#include <stdint.h>

#include "fw_io.h"

int main(void);

extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t fw_stack_bottom[], fw_stack_top[];

static void fw_fault(void) {
  fw_line("fault: the firmware stopped on a processor exception");
  fw_exit(1);
}

void fw_reset(void);

void fw_reset(void) {
  for (uint32_t *w = __bss_start__; w < __bss_end__; ++w) {
    *w = 0;
  }
  /* paint up to 64 bytes below the current stack pointer */
  uintptr_t sp = 0;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t *w = fw_stack_bottom; (uintptr_t)w < sp - 64; ++w) {
    *w = 0xDEADBEEFu;
  }
  *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20; /* CPACR */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  fw_exit(main());
}

typedef void (*fw_vector)(void);

__attribute__((section(".vectors"),
               used)) static const fw_vector fw_vectors[16] = {
    (fw_vector)(uintptr_t)fw_stack_top, /* initial SP */
    fw_reset,
    fw_fault,
    fw_fault,
    fw_fault,
    fw_fault,
    fw_fault,
    0,
    0,
    0,
    0,
    fw_fault,
    fw_fault,
    0,
    fw_fault,
    fw_fault};
