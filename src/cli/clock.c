/*
 * The CLI's clock: monotonic seconds, for rates and pacing (kiwi live,
 * kiwi sweep's progress).
 */
#define _POSIX_C_SOURCE 200809L

#include <time.h>

#include "cli.h"

double cli_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
