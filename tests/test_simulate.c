/*
 * Continuous simulation with CVODE against exact solutions: zoh sampling
 * is exact for held inputs, foh for inputs linear between samples, and the
 * impulse response is C e^(At) B.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

/* the largest |a - b| over the largest |b| of the same output (rows of p
 * values, `count` rows); an output that is zero but for rounding (below
 * 1e-9 of the largest of all) is measured against that largest instead */
static double row_error(const double *a, const double *b, size_t count,
                        size_t p) {
  double worst = 0.0, global = 0.0;
  for (size_t k = 0; k < count * p; ++k) {
    global = fmax(global, fabs(b[k]));
  }
  for (size_t i = 0; i < p; ++i) {
    double scale = 0.0, error = 0.0;
    for (size_t k = 0; k < count; ++k) {
      scale = fmax(scale, fabs(b[k * p + i]));
      error = fmax(error, fabs(a[k * p + i] - b[k * p + i]));
    }
    scale = fmax(scale, 1e-9 * global);
    if (scale > 0.0) {
      worst = fmax(worst, error / scale);
    }
  }
  return worst;
}

/* Step responses: exact at the samples is the zoh model's discrete step.
 * Within 1e-6 at the default tolerances, and closer as they shrink. */
static void step_is_exact(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL), *d = NULL;
  size_t count = 501, size = 3 * 12 * count;
  double *y = malloc(2 * size * sizeof(double)), *exact = y + size;
  assert_non_null(y);
  assert_int_equal(kiwi_lti_c2d(&d, sys, 1e-3, NULL, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_dstep(d, count, exact, size, NULL), KIWI_OK);
  size_t steps = 0;
  assert_int_equal(
      kiwi_lti_step_response(sys, 0.5, 1e-3, NULL, y, size, &steps, NULL),
      KIWI_OK);
  assert_int_equal(steps, count);
  /* the default (no options) is the exact recursion of the zoh model */
  double default_error = kiwi_test_response_error(y, exact, 3, 12, count);
  assert_true(default_error < 1e-13);
  double errors[3];
  const double rtols[3] = {1e-5, 1e-7, 1e-10};
  for (int k = 0; k < 3; ++k) {
    kiwi_sim_options o = KIWI_SIM_OPTIONS_INIT;
    o.rtol = rtols[k];
    o.atol = rtols[k] * 1e-3;
    assert_int_equal(
        kiwi_lti_step_response(sys, 0.5, 1e-3, &o, y, size, NULL, NULL),
        KIWI_OK);
    errors[k] = kiwi_test_response_error(y, exact, 3, 12, count);
  }
  /* options select CVODE, which converges to the exact samples */
  assert_true(errors[0] > 1e-9);
  assert_true(errors[1] < errors[0] && errors[2] < errors[1]);
  assert_true(errors[2] < 1e-8);
  /* the steady wheel speed, 0.013029 rad/s per V */
  assert_close(exact[(0 * 12 + 3) * count + count - 1], 0.0130293, 1e-5);
  free(y);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
}

/* Impulse responses: y(t) = C e^(At) B e_j, by the matrix exponential. */
static void impulse_is_exact(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model("params/robotino.csv");
  size_t count = 201, size = 3 * 12 * count;
  double *y = malloc(2 * size * sizeof(double)), *exact = y + size;
  assert_non_null(y);
  assert_int_equal(
      kiwi_lti_impulse_response(sys, 0.4, 2e-3, NULL, y, size, NULL, NULL),
      KIWI_OK);
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A),
               *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  double E[81], EB[27];
  for (size_t k = 0; k < count; ++k) {
    assert_int_equal(kiwi_matrix_expm(A, 9, 2e-3 * (double)k, E, NULL),
                     KIWI_OK);
    for (int i = 0; i < 9; ++i) {
      for (int j = 0; j < 3; ++j) {
        EB[i * 3 + j] = 0.0;
        for (int l = 0; l < 9; ++l) {
          EB[i * 3 + j] += E[i * 9 + l] * B[l * 3 + j];
        }
      }
    }
    for (size_t j = 0; j < 3; ++j) {
      for (size_t i = 0; i < 12; ++i) {
        double v = 0.0;
        for (size_t l = 0; l < 9; ++l) {
          v += C[i * 9 + l] * EB[l * 3 + j];
        }
        exact[(j * 12 + i) * count + k] = v;
      }
    }
  }
  /* the default: the exact recursion, to rounding of e^(At) */
  assert_true(kiwi_test_response_error(y, exact, 3, 12, count) < 1e-12);
  kiwi_sim_options o = KIWI_SIM_OPTIONS_INIT; /* CVODE at its defaults */
  assert_int_equal(
      kiwi_lti_impulse_response(sys, 0.4, 2e-3, &o, y, size, NULL, NULL),
      KIWI_OK);
  double cvode_error = kiwi_test_response_error(y, exact, 3, 12, count);
  assert_true(cvode_error > 1e-12 && cvode_error < 1e-6);
  free(y);
  kiwi_lti_free(sys);
}

/* The exact path on systems that are not laid out like the Kiwi model
 * (the general loop: outputs that are not states, two inputs, a skipped
 * column): two lags, y = [x1 + x2; 2 x1] (x3 read by nothing),
 * against closed forms, and an unstable system's overflow, named by step. */
static void exact_responses_general(void **state) {
  (void)state;
  /* x1' = -x1 + u1 (lag), x2' = -2 x2 + u2, x3 unused by anything */
  const double A[9] = {-1, 0, 0, 0, -2, 0, 0, 0, 0};
  const double B[6] = {1, 0, 0, 1, 0, 0};
  const double C[6] = {1, 1, 0, 2, 0, 0};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 3, 2, 2, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  enum { COUNT = 301 };
  static double y[2 * 2 * COUNT];
  size_t steps = 0;
  assert_int_equal(kiwi_lti_step_response(sys, 3.0, 0.01, NULL, y,
                                          sizeof y / sizeof *y, &steps, NULL),
                   KIWI_OK);
  assert_int_equal(steps, COUNT);
  for (size_t k = 0; k < COUNT; ++k) {
    double t = 0.01 * (double)k, x1 = 1.0 - exp(-t),
           x2 = (1.0 - exp(-2.0 * t)) / 2.0;
    assert_close(y[(0 * 2 + 0) * COUNT + k], x1, 1e-13);       /* u1 -> y1 */
    assert_close(y[(0 * 2 + 1) * COUNT + k], 2.0 * x1, 1e-13); /* u1 -> y2 */
    assert_close(y[(1 * 2 + 0) * COUNT + k], x2, 1e-13);       /* u2 -> y1 */
    assert_true(y[(1 * 2 + 1) * COUNT + k] == 0.0);            /* u2 -> y2 */
  }
  assert_int_equal(kiwi_lti_impulse_response(sys, 3.0, 0.01, NULL, y,
                                             sizeof y / sizeof *y, NULL, NULL),
                   KIWI_OK);
  for (size_t k = 0; k < COUNT; ++k) {
    double t = 0.01 * (double)k;
    assert_close(y[(0 * 2 + 0) * COUNT + k], exp(-t), 1e-13);
    assert_close(y[(1 * 2 + 0) * COUNT + k], exp(-2.0 * t), 1e-13);
  }
  kiwi_lti_free(sys);

  /* x' = 700 x + u overflows a double after about 1.01 s (e^709) */
  const double a = 700.0, b = 1.0, c = 1.0;
  kiwi_lti *unstable = NULL;
  assert_int_equal(
      kiwi_lti_create(&unstable, 1, 1, 1, 0.0, &a, &b, &c, NULL, NULL),
      KIWI_OK);
  static double big[2001];
  for (size_t k = 0; k < 2001; ++k) {
    big[k] = -1.0; /* left as it was after the failure */
  }
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_step_response(unstable, 2.0, 1e-3, NULL, big, 2001, NULL, &err),
      KIWI_ENUMERIC);
  assert_message_has(err.message,
                     "kiwi_lti_step_response: the response overflows at step");
  size_t first = 0;
  while (first < 2001 && isfinite(big[first]) && big[first] != -1.0) {
    ++first;
  }
  /* e^(700 t) / 700 passes DBL_MAX at t = ln(700 DBL_MAX) / 700 = 1.0233 s */
  assert_true(first >= 1020 && first <= 1025);
  assert_true(big[first] == -1.0);
  kiwi_lti_free(unstable);
}

/* Tables: held values against the zoh model, linear ones against the foh
 * model, both driven by the same samples: exact at the samples. */
static void tables_are_exact(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model("tests/data/asymmetric.csv");
  enum { ROWS = 300 };
  double T = 2e-3, times[ROWS], values[3 * ROWS], y[12 * ROWS], yd[12 * ROWS];
  unsigned seed = 5;
  for (int k = 0; k < ROWS; ++k) {
    times[k] = k * T;
    for (int j = 0; j < 3; ++j) {
      seed = seed * 1103515245u + 12345u;
      /* u[0] = 0: the foh model's state is x - G2 u, which then starts at
       * the continuous x(0) = 0 too */
      values[3 * k + j] =
          k == 0 ? 0.0 : 24.0 * (((seed >> 8) & 0xffff) / 65536.0 - 0.5);
    }
  }
  const kiwi_input_kind kinds[2] = {KIWI_INPUT_HOLD, KIWI_INPUT_LINEAR};
  const kiwi_c2d_method methods[2] = {KIWI_C2D_ZOH, KIWI_C2D_FOH};
  for (int c = 0; c < 2; ++c) {
    kiwi_input in = kiwi_input_table(kinds[c], times, values, ROWS);
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, times, ROWS, NULL, y,
                                       sizeof y / sizeof *y, NULL, 0, &err),
                     KIWI_OK);
    kiwi_c2d_options o = KIWI_C2D_OPTIONS_INIT;
    o.method = methods[c];
    kiwi_lti *d = NULL;
    assert_int_equal(kiwi_lti_c2d(&d, sys, T, &o, NULL), KIWI_OK);
    assert_int_equal(kiwi_lti_dlsim(d, NULL, values, ROWS, yd,
                                    sizeof yd / sizeof *yd, NULL, 0, NULL),
                     KIWI_OK);
    double error = row_error(y, yd, ROWS, 12);
    if (!(error < 1e-6)) {
      print_error("%s table: error %g\n", c ? "linear" : "held", error);
      fail();
    }
    kiwi_lti_free(d);
  }
  kiwi_lti_free(sys);
}

/* A callback square wave with its jumps declared equals the held table. */
static int square(double t, double *u, void *data) {
  (void)data;
  /* +12 V on [0, 0.05), -12 V on [0.05, 0.1), ...: counted in whole
   * intervals, so that it jumps at the declared breaks and nowhere else */
  long interval = (long)floor(t / 0.05 + 1e-9);
  double v = interval % 2 == 0 ? 12.0 : -12.0;
  u[0] = v;
  u[1] = 0.0;
  u[2] = -v;
  return 0;
}

static void callback_with_breaks(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  double breaks[8], t[81], y[12 * 81], y2[12 * 81];
  for (int k = 0; k < 8; ++k) {
    breaks[k] = 0.05 * (k + 1);
  }
  for (int k = 0; k < 81; ++k) {
    t[k] = 0.005 * k;
  }
  kiwi_input cb = kiwi_input_callback(square, NULL, breaks, 8);
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &cb, t, 81, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, NULL),
                   KIWI_OK);
  double times[9], values[27];
  for (int k = 0; k < 9; ++k) {
    times[k] = 0.05 * k;
    /* the level of each interval, sampled inside it: fmod(0.15, 0.1) rounds
     * below 0.05, so the jump times themselves are not safe samples */
    square(times[k] + 0.025, values + 3 * k, NULL);
  }
  kiwi_input table = kiwi_input_table(KIWI_INPUT_HOLD, times, values, 9);
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &table, t, 81, NULL, y2,
                                     sizeof y2 / sizeof *y2, NULL, 0, NULL),
                   KIWI_OK);
  double difference = row_error(y, y2, 81, 12);
  if (!(difference < 2e-6)) { /* each within 1e-6 of the exact solution */
    print_error("callback and table differ by %g\n", difference);
    fail();
  }
  /* (V, 0, -V) drives straight along xi: eta' and omega stay 0 */
  for (int k = 0; k < 81; ++k) {
    assert_true(fabs(y[12 * k + 10]) < 1e-12 && fabs(y[12 * k + 11]) < 1e-12);
  }
  kiwi_lti_free(sys);
}

static int broken(double t, double *u, void *data) {
  (void)data;
  u[0] = u[1] = u[2] = t > 0.02 ? (double)NAN : 1.0;
  return 0;
}

static int stopping(double t, double *u, void *data) {
  (void)data;
  u[0] = u[1] = u[2] = 1.0;
  return t > 0.05 ? -3 : 0;
}

static void failures(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL), *d = NULL;
  double t[3] = {0.0, 0.1, 0.2}, y[36], u[3] = {1, 1, 1};
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_input in = kiwi_input_constant(u);
  kiwi_sim_options o = KIWI_SIM_OPTIONS_INIT;
  o.max_steps = 3;
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, t, 3, &o, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_ENUMERIC);
  assert_message_has(err.message,
                     "kiwi_lti_simulate: CVODE CV_TOO_MUCH_WORK at t");
  kiwi_input bad = kiwi_input_callback(broken, NULL, NULL, 0);
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &bad, t, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the input callback failed at t = ");
  assert_message_has(err.message, "a value is not finite");
  /* a callback that asks to stop is not a bad argument */
  kiwi_input stop = kiwi_input_callback(stopping, NULL, NULL, 0);
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &stop, t, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_ESTOPPED);
  assert_message_has(err.message, "the input callback asked to stop at t = ");
  assert_message_has(err.message, "(it returned -3)");
  const double unsorted[3] = {0.0, 0.2, 0.1};
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, unsorted, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "t[2] = 0.1: output times must be");
  double times[2] = {0.0, 0.0}, values[6] = {0};
  kiwi_input table = kiwi_input_table(KIWI_INPUT_HOLD, times, values, 2);
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &table, t, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "input row 1: time 0: table times must be");
  values[4] = (double)INFINITY;
  times[1] = 1.0;
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &table, t, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "input row 1: u_2 is not finite");
  assert_int_equal(kiwi_lti_c2d(&d, sys, 1e-3, NULL, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_simulate(d, NULL, &in, t, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the system is discrete");
  assert_int_equal(
      kiwi_lti_step_response(sys, 0.1, 0.0, NULL, y, 36, NULL, &err),
      KIWI_EARG);
  assert_int_equal(
      kiwi_lti_step_response(sys, 0.1, 0.05, NULL, y, 36, NULL, &err),
      KIWI_ESIZE);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(step_is_exact),
      cmocka_unit_test(impulse_is_exact),
      cmocka_unit_test(exact_responses_general),
      cmocka_unit_test(tables_are_exact),
      cmocka_unit_test(callback_with_breaks),
      cmocka_unit_test(failures),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
