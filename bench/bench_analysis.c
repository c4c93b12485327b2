/*
 * Benchmark of the analyses on the Kiwi model: a 1000-point frequency
 * response of all 36 pairs, controllability and observability, zeros,
 * stability, and the 36 transfer functions. Median time per call over
 * batches.
 *
 *   ./build/bench/bench_analysis [params/ethon.csv]
 */
#define _POSIX_C_SOURCE 200809L

#include <kiwi.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

enum { BATCHES = 21, POINTS = 1000 };

typedef struct context {
  kiwi_lti *sys;
  double w[POINTS];
  double *re, *im;
  double sink;
} context;

typedef int (*task)(context *c);

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median_seconds(task run, context *c, int calls) {
  double per_call[BATCHES];
  for (int b = 0; b < BATCHES; ++b) {
    double start = now();
    for (int k = 0; k < calls; ++k) {
      if (run(c) != KIWI_OK) {
        fprintf(stderr, "bench_analysis: a call failed\n");
        exit(1);
      }
    }
    per_call[b] = (now() - start) / calls;
  }
  qsort(per_call, BATCHES, sizeof per_call[0], by_value);
  return per_call[BATCHES / 2];
}

static int freqresp(context *c) {
  int status = kiwi_freqresp(c->sys, c->w, POINTS, c->re, c->im, 36 * POINTS,
                             NULL);
  c->sink += c->re[POINTS];
  return status;
}

static int bode(context *c) {
  return kiwi_bode(c->sys, c->w, POINTS, c->re, c->im, 36 * POINTS, NULL);
}

static int structure(context *c) {
  kiwi_structure s;
  int status = kiwi_lti_structure(c->sys, NULL, &s, NULL);
  c->sink += (double)s.ctrb_rank;
  return status;
}

static int zeros(context *c) {
  double z[18];
  size_t count = 0;
  return kiwi_lti_zeros(c->sys, NULL, z, 9, &count, NULL, NULL);
}

static int stability(context *c) {
  kiwi_stability s;
  return kiwi_lti_stability(c->sys, NULL, &s, NULL, NULL);
}

static int transfer(context *c) {
  kiwi_transfer *t = NULL;
  int status = kiwi_transfer_create(&t, c->sys, NULL, NULL);
  kiwi_transfer_free(t);
  return status;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "params/ethon.csv";
  static context c;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  c.re = malloc(2 * 36 * POINTS * sizeof(double));
  if (c.re == NULL || kiwi_params_load(&p, path, &err) != KIWI_OK ||
      kiwi_model_create(&c.sys, p, &err) != KIWI_OK ||
      kiwi_logspace(c.w, POINTS, 0.1, 1e5, &err) != KIWI_OK) {
    fprintf(stderr, "bench_analysis: %s\n", err.message);
    return 2;
  }
  c.im = c.re + 36 * POINTS;
  printf("libkiwidrive %s, %s (9 states, 3 inputs, 12 outputs)\n",
         kiwi_version_string(), path);
  printf("%-44s %10.1f us\n", "frequency response, 1000 points x 36 pairs",
         1e6 * median_seconds(freqresp, &c, 20));
  printf("%-44s %10.1f us\n", "Bode (the same, in dB and unwrapped deg)",
         1e6 * median_seconds(bode, &c, 20));
  printf("%-44s %10.1f us\n", "controllability + observability (staircase)",
         1e6 * median_seconds(structure, &c, 200));
  printf("%-44s %10.1f us\n", "invariant zeros (AB08ND + dggev)",
         1e6 * median_seconds(zeros, &c, 200));
  printf("%-44s %10.1f us\n", "stability (poles + boundary SVDs)",
         1e6 * median_seconds(stability, &c, 200));
  printf("%-44s %10.1f us\n", "36 transfer functions (TB04CD + cancel)",
         1e6 * median_seconds(transfer, &c, 50));
  kiwi_lti_free(c.sys);
  kiwi_params_free(p);
  free(c.re);
  return c.sink == 12345.678 ? 3 : 0; /* keep the results alive */
}
