/*
 * The host's time for the steps the firmware test counts on the emulated
 * Cortex-M4 (bench/firmware.sh): the generated LQI law (clipped) and plant
 * in double and float, 10^6 calls each, best of five runs.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>

#include "ld.h"
#include "lf.h"
#include "pd.h"
#include "pf.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define TIME(label, state_type, init, step, type, inputs, outputs)             \
  do {                                                                         \
    double best = 1e30;                                                        \
    for (int run = 0; run < 5; ++run) {                                        \
      state_type s;                                                            \
      type in[inputs] = {0}, out[outputs];                                     \
      init(&s);                                                                \
      double start = now();                                                    \
      for (long k = 0; k < 1000000; ++k) {                                     \
        in[k % (inputs)] = (type)(k % 7) * (type)0.01;                         \
        step(&s, in, out);                                                     \
      }                                                                        \
      double spent = (now() - start) * 1e3; /* ns a call */                    \
      best = spent < best ? spent : best;                                      \
      if (out[0] != out[0]) {                                                  \
        return 1;                                                              \
      }                                                                        \
    }                                                                          \
    printf("host: %-36s %6.1f ns a call\n", label, best);                      \
  } while (0)

int main(void) {
  TIME("generated law step (LQI, limits), double", ld_state, ld_init, ld_step,
       double, ld_INPUTS, ld_OUTPUTS);
  TIME("generated law step (LQI, limits), float", lf_state, lf_init, lf_step,
       float, lf_INPUTS, lf_OUTPUTS);
  TIME("generated plant step, double", pd_state, pd_init, pd_step, double,
       pd_INPUTS, pd_OUTPUTS);
  TIME("generated plant step, float", pf_state, pf_init, pf_step, float,
       pf_INPUTS, pf_OUTPUTS);
  return 0;
}
