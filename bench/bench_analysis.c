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

#include "bench_util.h"

enum { POINTS = 1000 };

typedef struct context {
  kiwi_lti *sys;
  double w[POINTS];
  double *re, *im;
  double sink;
} context;

static int freqresp(void *v) {
  context *c = v;
  int status =
      kiwi_lti_freqresp(c->sys, c->w, POINTS, c->re, c->im, 36 * POINTS, NULL);
  c->sink += c->re[POINTS];
  return status;
}

static int bode(void *v) {
  context *c = v;
  return kiwi_lti_bode(c->sys, c->w, POINTS, c->re, c->im, 36 * POINTS, NULL);
}

static int structure(void *v) {
  context *c = v;
  kiwi_structure s = KIWI_STRUCTURE_INIT;
  int status = kiwi_lti_structure(c->sys, NULL, &s, NULL);
  c->sink += (double)s.ctrb_rank;
  return status;
}

static int zeros(void *v) {
  context *c = v;
  double z[18];
  size_t count = 0;
  return kiwi_lti_zeros(c->sys, NULL, z, 9, &count, NULL, NULL);
}

static int stability(void *v) {
  context *c = v;
  kiwi_stability s;
  return kiwi_lti_stability(c->sys, NULL, &s, NULL, NULL);
}

static int transfer(void *v) {
  context *c = v;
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
      kiwi_grid_logspace(c.w, POINTS, 0.1, 1e5, &err) != KIWI_OK) {
    fprintf(stderr, "bench_analysis: %s\n", err.message);
    return 2;
  }
  c.im = c.re + 36 * POINTS;
  printf("libkiwidrive %s, %s (9 states, 3 inputs, 12 outputs)\n",
         kiwi_version_string(), path);
  printf("%-44s %10.1f us\n", "frequency response, 1000 points x 36 pairs",
         1e6 * kiwi_bench_seconds(freqresp, &c, 20));
  printf("%-44s %10.1f us\n", "Bode (the same, in dB and unwrapped deg)",
         1e6 * kiwi_bench_seconds(bode, &c, 20));
  printf("%-44s %10.1f us\n", "controllability + observability (staircase)",
         1e6 * kiwi_bench_seconds(structure, &c, 200));
  printf("%-44s %10.1f us\n", "invariant zeros (AB08ND + dggev)",
         1e6 * kiwi_bench_seconds(zeros, &c, 200));
  printf("%-44s %10.1f us\n", "stability (poles + boundary SVDs)",
         1e6 * kiwi_bench_seconds(stability, &c, 200));
  printf("%-44s %10.1f us\n", "36 transfer functions (TB04CD + cancel)",
         1e6 * kiwi_bench_seconds(transfer, &c, 50));
  kiwi_lti_free(c.sys);
  kiwi_params_free(p);
  free(c.re);
  return c.sink == 12345.678 ? 3 : 0; /* keep the results alive */
}
