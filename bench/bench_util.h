/*
 * Timing for the benchmarks: the median over KIWI_BENCH_BATCHES batches,
 * which a noisy machine disturbs less than the mean.
 */
#ifndef KIWI_BENCH_UTIL_H
#define KIWI_BENCH_UTIL_H

#include <kiwi.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define KIWI_BENCH_BATCHES 21

static inline double kiwi_bench_now(void) { /* s */
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static inline int kiwi_bench_by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The median of KIWI_BENCH_BATCHES values (sorted in place). */
static inline double kiwi_bench_median(double *values) {
  qsort(values, KIWI_BENCH_BATCHES, sizeof values[0], kiwi_bench_by_value);
  return values[KIWI_BENCH_BATCHES / 2];
}

/* Median seconds per call of run(context), over batches of `calls` calls;
 * exits if a call fails (run returns non-zero). */
static inline double kiwi_bench_seconds(int (*run)(void *), void *context,
                                        int calls) {
  double per_call[KIWI_BENCH_BATCHES];
  for (int b = 0; b < KIWI_BENCH_BATCHES; ++b) {
    double start = kiwi_bench_now();
    for (int k = 0; k < calls; ++k) {
      if (run(context) != 0) {
        fprintf(stderr, "benchmark: a call failed\n");
        exit(1);
      }
    }
    per_call[b] = (kiwi_bench_now() - start) / calls;
  }
  return kiwi_bench_median(per_call);
}

/* The robot of argv[1] (default params/ethon.csv), its model, and the
 * model sampled by zoh at argv[2] s (default 1 ms), with the header line;
 * 0, or 2 after printing why (`who` names the program). */
static inline int kiwi_bench_sampled_model(int argc, char **argv,
                                           const char *who, kiwi_params **p,
                                           kiwi_lti **sys, kiwi_lti **d,
                                           double *ts) {
  const char *path = argc > 1 ? argv[1] : "params/ethon.csv";
  *ts = argc > 2 ? atof(argv[2]) : 1e-3;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_params_load(p, path, &err) != KIWI_OK ||
      kiwi_model_create(sys, *p, &err) != KIWI_OK ||
      kiwi_lti_c2d(d, *sys, *ts, NULL, &err) != KIWI_OK) {
    fprintf(stderr, "%s: %s\n", who, err.message);
    return 2;
  }
  printf("libkiwidrive %s, %s, ts = %g s\n", kiwi_version_string(), path, *ts);
  return 0;
}

#endif /* KIWI_BENCH_UTIL_H */
