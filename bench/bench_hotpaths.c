/*
 * The hot paths alone, for instruction counts under callgrind
 * (bench/callgrind): `bench_hotpaths step N` makes N discrete steps of the
 * Ethon's zoh model (T = 1 ms) with a varying input; `bench_hotpaths c2d N`
 * makes N zoh discretisations. Everything else the program does (setup,
 * the checks) is outside the functions callgrind collects.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"

static int fail(const kiwi_error *err) {
  fprintf(stderr, "bench_hotpaths: %s\n", err->message);
  return 1;
}

int main(int argc, char **argv) {
  if (argc != 3 || (strcmp(argv[1], "step") && strcmp(argv[1], "c2d")) ||
      atol(argv[2]) < 1) {
    fprintf(stderr, "usage: bench_hotpaths step|c2d COUNT\n");
    return 2;
  }
  long count = atol(argv[2]);
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *p = NULL;
  kiwi_lti *sys = NULL, *d = NULL;
  if (kiwi_params_create_ethon(&p, &err) || kiwi_model_create(&sys, p, &err)) {
    return fail(&err);
  }
  double check = 0.0;
  if (strcmp(argv[1], "c2d") == 0) {
    for (long k = 0; k < count; ++k) {
      kiwi_lti_free(d);
      d = NULL;
      if (kiwi_lti_c2d(&d, sys, 1e-3, NULL, &err) != KIWI_OK) {
        return fail(&err);
      }
    }
    check = kiwi_lti_data(d, KIWI_LTI_A)[30];
  } else {
    kiwi_stepper *st = NULL;
    if (kiwi_lti_c2d(&d, sys, 1e-3, NULL, &err) ||
        kiwi_stepper_create(&st, d, &err)) {
      return fail(&err);
    }
    double u[3], y[12];
    for (long k = 0; k < count; ++k) {
      u[0] = (double)(k % 24) - 12.0; /* a varying input, no libm in the loop */
      u[1] = 6.0;
      u[2] = -u[0];
      kiwi_stepper_step(st, u, y);
      check += y[9];
    }
    kiwi_stepper_free(st);
  }
  printf("%s x %ld: check %.6g\n", argv[1], count, check);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
  kiwi_params_free(p);
  return isfinite(check) ? 0 : 1;
}
