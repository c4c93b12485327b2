/*
 * The test firmware's few needs of its platform, so that fw_main.c runs
 * unchanged on the host (fw_io_host.c: stdio) and on QEMU's mps2-an386
 * (fw_io_mps2.c: semihosting, SysTick, a painted stack).
 */
#ifndef KIWI_FW_IO_H
#define KIWI_FW_IO_H

/* One line of output (the newline is added). */
void fw_line(const char *text);

/* A line that only the target prints (instruction counts, stack depth):
 * the comparison with the host skips lines that start with '#'. */
void fw_target_line(const char *text);

/* A running count of executed instructions where the platform has one
 * (the target under -icount: SysTick ticks times the instructions a tick
 * lasts), else 0. */
unsigned long fw_instructions(void);

/* The deepest the stack has been, in bytes (the target paints it at
 * reset), or 0 where it is not measured. */
unsigned long fw_stack_used(void);

/* Ends the program: status 0 passes. */
void fw_exit(int status);

#endif /* KIWI_FW_IO_H */
