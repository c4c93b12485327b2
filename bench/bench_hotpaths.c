/*
 * The hot paths alone, for instruction counts under callgrind
 * (bench/callgrind):
 *   bench_hotpaths step N      N discrete steps of the Ethon's zoh model
 *                              (T = 1 ms) with a varying input
 *   bench_hotpaths c2d N       N zoh discretisations (T = 1 ms)
 *   bench_hotpaths tustin N    N Tustin discretisations (T = 1 ms)
 *   bench_hotpaths freqresp N  N frequency responses, 1000 w x 36 pairs
 *   bench_hotpaths bode N      N Bode forms of the same
 *   bench_hotpaths batch N     N batched steps of 1024 robots
 *   bench_hotpaths response N  N step responses, 1 s on a 0.1 ms grid
 * Everything else the program does (setup, the checks) is outside the
 * functions callgrind collects.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"

enum { FREQS = 1000, ROBOTS = 1024, RESPONSE_POINTS = 10001 };

static int fail(const kiwi_error *err) {
  fprintf(stderr, "bench_hotpaths: %s\n", err->message);
  return 1;
}

static const char *const kModes[7] = {"step", "c2d",   "tustin",  "freqresp",
                                      "bode", "batch", "response"};

static int mode_of(const char *name) {
  for (int k = 0; k < 7; ++k) {
    if (strcmp(name, kModes[k]) == 0) {
      return k;
    }
  }
  return -1;
}

int main(int argc, char **argv) {
  int mode = argc == 3 ? mode_of(argv[1]) : -1;
  if (mode < 0 || atol(argv[2]) < 1) {
    fprintf(stderr, "usage: bench_hotpaths "
                    "step|c2d|tustin|freqresp|bode|batch|response COUNT\n");
    return 2;
  }
  long count = atol(argv[2]);
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *p = NULL;
  kiwi_lti *sys = NULL, *d = NULL;
  if (kiwi_params_create_ethon(&p, &err) || kiwi_model_create(&sys, p, &err) ||
      kiwi_lti_c2d(&d, sys, 1e-3, NULL, &err)) {
    return fail(&err);
  }
  double check = 0.0;
  static double w[FREQS], re[36 * FREQS], im[36 * FREQS];
  static double u[3 * ROBOTS], y[12 * ROBOTS], response[36 * RESPONSE_POINTS];
  kiwi_grid_logspace(w, FREQS, 0.1, 1e5, NULL);
  if (mode == 1 || mode == 2) { /* c2d, tustin */
    kiwi_c2d_options o = KIWI_C2D_OPTIONS_INIT;
    o.method = mode == 1 ? KIWI_C2D_ZOH : KIWI_C2D_TUSTIN;
    for (long k = 0; k < count; ++k) {
      kiwi_lti_free(d);
      d = NULL;
      if (kiwi_lti_c2d(&d, sys, 1e-3, &o, &err) != KIWI_OK) {
        return fail(&err);
      }
    }
    check = kiwi_lti_data(d, KIWI_LTI_A)[30];
  } else if (mode == 3 || mode == 4) { /* freqresp, bode */
    for (long k = 0; k < count; ++k) {
      int status =
          mode == 3 ? kiwi_lti_freqresp(sys, w, FREQS, re, im, 36 * FREQS, &err)
                    : kiwi_lti_bode(sys, w, FREQS, re, im, 36 * FREQS, &err);
      if (status != KIWI_OK) {
        return fail(&err);
      }
    }
    check = re[500] + im[500];
  } else if (mode == 5) { /* batch */
    kiwi_batch *b = NULL;
    if (kiwi_batch_create(&b, d, ROBOTS, &err) != KIWI_OK) {
      return fail(&err);
    }
    for (long k = 0; k < count; ++k) {
      for (size_t c = 0; c < 3 * ROBOTS; ++c) { /* varying, no libm */
        u[c] = (double)((c + (size_t)k) % 24) - 12.0;
      }
      kiwi_batch_step(b, u, y);
      check += y[9 * ROBOTS];
    }
    kiwi_batch_free(b);
  } else if (mode == 6) { /* response */
    for (long k = 0; k < count; ++k) {
      if (kiwi_lti_step_response(sys, 1.0, 1e-4, NULL, response,
                                 36 * RESPONSE_POINTS, NULL, &err) != KIWI_OK) {
        return fail(&err);
      }
    }
    check = response[3 * RESPONSE_POINTS + RESPONSE_POINTS - 1];
  } else { /* step */
    kiwi_stepper *st = NULL;
    if (kiwi_stepper_create(&st, d, &err)) {
      return fail(&err);
    }
    double us[3], ys[12];
    for (long k = 0; k < count; ++k) {
      us[0] =
          (double)(k % 24) - 12.0; /* a varying input, no libm in the loop */
      us[1] = 6.0;
      us[2] = -us[0];
      kiwi_stepper_step(st, us, ys);
      check += ys[9];
    }
    kiwi_stepper_free(st);
  }
  printf("%s x %ld: check %.6g\n", argv[1], count, check);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
  kiwi_params_free(p);
  return isfinite(check) ? 0 : 1;
}
