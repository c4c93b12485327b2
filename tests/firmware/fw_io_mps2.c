/*
 * fw_io.h on QEMU's mps2-an386 (Cortex-M4F): output and exit by ARM
 * semihosting (BKPT 0xAB; QEMU's -semihosting-config enable=on), an
 * instruction count from SysTick under QEMU's -icount shift=0 (every
 * instruction advances virtual time by 1 ns, SysTick counts the 25 MHz
 * processor clock: 40 instructions a tick), and the stack depth from a
 * pattern painted at reset (startup_mps2.c).
 */
#include <stdint.h>

#include "fw_io.h"

enum { SYS_WRITE0 = 0x04, SYS_EXIT = 0x18 };
/* the exit reasons of SYS_EXIT: QEMU exits 0 for the first, 1 otherwise */
enum { ADP_APPLICATION_EXIT = 0x20026, ADP_RUNTIME_ERROR = 0x20023 };

static int fw_semihost(int operation, const void *argument) {
  register int r0 __asm__("r0") = operation;
  register const void *r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void fw_line(const char *text) {
  fw_semihost(SYS_WRITE0, text);
  fw_semihost(SYS_WRITE0, "\n");
}

void fw_target_line(const char *text) { fw_line(text); }

/* SysTick (ARMv7-M system control space) */
#define FW_SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define FW_SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define FW_SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define FW_SYST_RELOAD 0x00FFFFFFu

static unsigned long fw_ticks_high; /* wraps seen, by fw_instructions */
static uint32_t fw_last;

unsigned long fw_instructions(void) {
  if ((FW_SYST_CSR & 1u) == 0) { /* start it: processor clock, no IRQ */
    FW_SYST_RVR = FW_SYST_RELOAD;
    FW_SYST_CVR = 0;
    FW_SYST_CSR = 5u;
    fw_last = FW_SYST_RELOAD;
  }
  uint32_t now = FW_SYST_CVR; /* counts down */
  if (now > fw_last) {
    fw_ticks_high += FW_SYST_RELOAD + 1ul;
  }
  fw_last = now;
  unsigned long ticks = fw_ticks_high + (FW_SYST_RELOAD - now);
  return ticks * 40ul;
}

extern uint32_t fw_stack_bottom[]; /* the linker script's */
extern uint32_t fw_stack_top[];

unsigned long fw_stack_used(void) {
  const uint32_t *word = fw_stack_bottom;
  while (word < fw_stack_top && *word == 0xDEADBEEFu) {
    ++word;
  }
  return (unsigned long)((const char *)fw_stack_top - (const char *)word);
}

void fw_exit(int status) {
  fw_semihost(SYS_EXIT,
              (const void *)(uintptr_t)(status == 0 ? ADP_APPLICATION_EXIT
                                                    : ADP_RUNTIME_ERROR));
  for (;;) {
  }
}
