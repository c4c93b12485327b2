/*
 * Benchmark of the sampled model: one zoh c2d of the Kiwi model, and the
 * real-time step of the result, one robot and batched.
 *
 *   ./build/bench/bench_sampling [params/ethon.csv] [ts]
 */
#define _POSIX_C_SOURCE 200809L

#include <kiwi.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_util.h"

int main(int argc, char **argv) {
  kiwi_params *p = NULL;
  kiwi_lti *sys = NULL, *d = NULL;
  double ts = 0.0;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_bench_sampled_model(argc, argv, "bench_sampling", &p, &sys, &d,
                               &ts) != 0) {
    return 2;
  }
  double t[KIWI_BENCH_BATCHES];
  for (int b = 0; b < KIWI_BENCH_BATCHES; ++b) {
    double start = kiwi_bench_now();
    for (int k = 0; k < 2000; ++k) {
      kiwi_lti *x = NULL;
      (void)kiwi_lti_c2d(&x, sys, ts, NULL, NULL);
      kiwi_lti_free(x);
    }
    t[b] = (kiwi_bench_now() - start) / 2000;
  }
  printf("%-40s %10.2f us\n", "zoh c2d of the Kiwi model",
         1e6 * kiwi_bench_median(t));

  kiwi_stepper *st = NULL;
  if (kiwi_stepper_create(&st, d, &err) != KIWI_OK) {
    fprintf(stderr, "bench_sampling: %s\n", err.message);
    return 2;
  }
  double u[3] = {1.0, -0.5, 0.25}, y[12], sink = 0.0;
  const long steps = 2000000;
  for (int b = 0; b < KIWI_BENCH_BATCHES; ++b) {
    double start = kiwi_bench_now();
    for (long k = 0; k < steps; ++k) {
      u[0] = (k & 1023) ? u[0] : -u[0]; /* a varying input */
      kiwi_stepper_step(st, u, y);
      sink += y[11];
    }
    t[b] = (double)steps / (kiwi_bench_now() - start);
  }
  printf("%-40s %10.1f million steps/s\n", "real-time step, one robot",
         1e-6 * kiwi_bench_median(t));

  /* many steps in one call: an input sequence of 1000 steps */
  enum { RUN = 1000 };
  double *useq = malloc(RUN * 3 * sizeof(double));
  double *yseq = malloc(RUN * 12 * sizeof(double));
  if (useq == NULL || yseq == NULL) {
    return 2;
  }
  for (int k = 0; k < RUN * 3; ++k) {
    useq[k] = (k % 11) - 5.0;
  }
  for (int b = 0; b < KIWI_BENCH_BATCHES; ++b) {
    double start = kiwi_bench_now();
    for (int k = 0; k < 2000; ++k) {
      kiwi_stepper_run(st, useq, yseq, RUN);
    }
    t[b] = 2000.0 * RUN / (kiwi_bench_now() - start);
    sink += yseq[5];
  }
  printf("%-40s %10.1f million steps/s\n", "stepper_run, 1000 steps a call",
         1e-6 * kiwi_bench_median(t));
  free(useq);
  free(yseq);

  size_t copies = 1024;
  kiwi_batch *batch = NULL;
  double *ub = calloc(3 * copies, sizeof(double));
  double *yb = malloc(12 * copies * sizeof(double));
  if (ub == NULL || yb == NULL ||
      kiwi_batch_create(&batch, d, copies, &err) != KIWI_OK) {
    fprintf(stderr, "bench_sampling: %s\n", err.message);
    return 2;
  }
  for (size_t c = 0; c < 3 * copies; ++c) {
    ub[c] = (double)(c % 7) - 3.0;
  }
  for (int b = 0; b < KIWI_BENCH_BATCHES; ++b) {
    double start = kiwi_bench_now();
    for (int k = 0; k < 2000; ++k) {
      kiwi_batch_step(batch, ub, yb);
    }
    t[b] = 2000.0 * (double)copies / (kiwi_bench_now() - start);
    sink += yb[5];
  }
  printf("%-40s %10.1f million robot-steps/s\n", "batched step, 1024 robots",
         1e-6 * kiwi_bench_median(t));
  kiwi_batch_free(batch);
  kiwi_stepper_free(st);
  free(ub);
  free(yb);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
  kiwi_params_free(p);
  return sink == 12345.678 ? 3 : 0;
}
