/*
 * fw_io.h on the host: lines to stdout, no instruction count or stack.
 */
#include <stdio.h>
#include <stdlib.h>

#include "fw_io.h"

void fw_line(const char *text) { puts(text); }

void fw_target_line(const char *text) { (void)text; }

unsigned long fw_instructions(void) { return 0; }

unsigned long fw_stack_used(void) { return 0; }

void fw_exit(int status) {
  fflush(stdout);
  exit(status == 0 ? EXIT_SUCCESS : EXIT_FAILURE);
}
