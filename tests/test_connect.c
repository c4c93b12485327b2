/*
 * kiwi/connect.h: series, parallel, append and feedback against closed
 * forms of first-order systems (their DC gains, poles and D), the names
 * they keep, and every bad input.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

/* a / (s + a) with D = d: x' = -a x + u, y = a x + d u */
static kiwi_lti *lag(double a, double d, double ts) {
  const double A = -a, B = 1.0, C = a;
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 1, 1, 1, ts, &A, &B, &C, &d, NULL),
                   KIWI_OK);
  return sys;
}

static double dc_gain(const kiwi_lti *sys, size_t i, size_t j) {
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  double gain[16];
  assert_true(p * m <= 16);
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, gain, p * m, NULL, NULL),
                   KIWI_OK);
  return gain[i * m + j];
}

/* The poles' real parts, sorted increasing, into re (n of them). */
static void real_poles(const kiwi_lti *sys, double *re) {
  size_t n = kiwi_lti_state_count(sys);
  double poles[8];
  assert_true(n <= 4);
  assert_int_equal(kiwi_lti_poles(sys, poles, 2 * n, NULL), KIWI_OK);
  for (size_t k = 0; k < n; ++k) {
    re[k] = poles[2 * k];
  }
  for (size_t k = 1; k < n; ++k) { /* insertion sort */
    for (size_t l = k; l > 0 && re[l] < re[l - 1]; --l) {
      double t = re[l];
      re[l] = re[l - 1];
      re[l - 1] = t;
    }
  }
}

/* series: gains multiply, poles are both; parallel: gains add; append:
 * block-diagonal, the channels apart. */
static void series_parallel_append(void **state) {
  (void)state;
  kiwi_lti *g1 = lag(2.0, 0.0, 0.0), *g2 = lag(5.0, 0.5, 0.0);
  kiwi_lti *s = NULL, *par = NULL, *app = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_series(&s, g1, g2, &err), KIWI_OK);
  assert_int_equal(kiwi_lti_state_count(s), 2);
  assert_close(dc_gain(s, 0, 0), 1.0 * 1.5, 1e-14);
  double re[4];
  real_poles(s, re);
  assert_close(re[0], -5.0, 1e-14);
  assert_close(re[1], -2.0, 1e-14);
  assert_close(kiwi_lti_data(s, KIWI_LTI_D)[0], 0.0, 0.0);
  assert_int_equal(kiwi_lti_parallel(&par, g1, g2, &err), KIWI_OK);
  assert_close(dc_gain(par, 0, 0), 1.0 + 1.5, 1e-14);
  assert_close(kiwi_lti_data(par, KIWI_LTI_D)[0], 0.5, 0.0);
  assert_int_equal(kiwi_lti_append(&app, g1, g2, &err), KIWI_OK);
  assert_int_equal(kiwi_lti_input_count(app), 2);
  assert_int_equal(kiwi_lti_output_count(app), 2);
  assert_close(dc_gain(app, 0, 0), 1.0, 1e-14);
  assert_close(dc_gain(app, 1, 1), 1.5, 1e-14);
  assert_close(dc_gain(app, 0, 1), 0.0, 0.0);
  assert_close(dc_gain(app, 1, 0), 0.0, 0.0);
  kiwi_lti_free(s);
  kiwi_lti_free(par);
  kiwi_lti_free(app);
  kiwi_lti_free(g1);
  kiwi_lti_free(g2);
}

/* Unit negative feedback of a / (s + a) around k: the loop k a / (s + a +
 * k a) has DC gain k / (1 + k) and its pole at -a (1 + k); positive
 * feedback with a static gain through D: the algebraic loop solved. */
static void feedback_closed_forms(void **state) {
  (void)state;
  const double a = 3.0, k = 4.0;
  kiwi_lti *plant = lag(a, 0.0, 0.0), *gain = NULL, *forward = NULL;
  assert_int_equal(
      kiwi_lti_create(&gain, 0, 1, 1, 0.0, NULL, NULL, NULL, &k, NULL),
      KIWI_OK);
  assert_int_equal(kiwi_lti_series(&forward, gain, plant, NULL), KIWI_OK);
  const double one = 1.0;
  kiwi_lti *unit = NULL, *loop = NULL;
  assert_int_equal(
      kiwi_lti_create(&unit, 0, 1, 1, 0.0, NULL, NULL, NULL, &one, NULL),
      KIWI_OK);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_feedback(&loop, forward, unit, -1, NULL, 0, NULL, 0, &err),
      KIWI_OK);
  assert_close(dc_gain(loop, 0, 0), k / (1.0 + k), 1e-14);
  double re[1];
  real_poles(loop, re);
  assert_close(re[0], -a * (1.0 + k), 1e-13);
  kiwi_lti_free(loop);
  /* y = d u + 0.5 y (positive, static): y = d / (1 - 0.5 d) u */
  const double d = 1.0, half = 0.5;
  kiwi_lti *through = NULL, *back = NULL, *closed = NULL;
  assert_int_equal(
      kiwi_lti_create(&through, 0, 1, 1, 0.0, NULL, NULL, NULL, &d, NULL),
      KIWI_OK);
  assert_int_equal(
      kiwi_lti_create(&back, 0, 1, 1, 0.0, NULL, NULL, NULL, &half, NULL),
      KIWI_OK);
  assert_int_equal(
      kiwi_lti_feedback(&closed, through, back, 1, NULL, 0, NULL, 0, &err),
      KIWI_OK);
  assert_close(kiwi_lti_data(closed, KIWI_LTI_D)[0], 2.0, 1e-15);
  kiwi_lti_free(closed);
  /* d = 2: 1 - 0.5 d = 0, no solution */
  const double two = 2.0;
  kiwi_lti *singular = NULL;
  assert_int_equal(
      kiwi_lti_create(&singular, 0, 1, 1, 0.0, NULL, NULL, NULL, &two, NULL),
      KIWI_OK);
  assert_int_equal(
      kiwi_lti_feedback(&closed, singular, back, 1, NULL, 0, NULL, 0, &err),
      KIWI_ESINGULAR);
  assert_message_has(err.message, "algebraic loop");
  assert_null(closed);
  kiwi_lti_free(singular);
  kiwi_lti_free(through);
  kiwi_lti_free(back);
  kiwi_lti_free(unit);
  kiwi_lti_free(forward);
  kiwi_lti_free(gain);
  kiwi_lti_free(plant);
}

/* Feedback on chosen signals: the second output of a two-channel system
 * fed back onto its first input leaves the other channel open. */
static void feedback_on_chosen_signals(void **state) {
  (void)state;
  kiwi_lti *g1 = lag(1.0, 0.0, 0.0), *g2 = lag(2.0, 0.0, 0.0);
  kiwi_lti *both = NULL, *cross = NULL, *loop = NULL;
  assert_int_equal(kiwi_lti_append(&both, g1, g2, NULL), KIWI_OK);
  const double one = 1.0;
  assert_int_equal(
      kiwi_lti_create(&cross, 0, 1, 1, 0.0, NULL, NULL, NULL, &one, NULL),
      KIWI_OK);
  const size_t into[1] = {1}, from[1] = {1};
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_feedback(&loop, both, cross, -1, into, 1, from, 1, &err),
      KIWI_OK);
  assert_close(dc_gain(loop, 0, 0), 1.0, 1e-14); /* channel 1 untouched */
  assert_close(dc_gain(loop, 1, 1), 0.5, 1e-14); /* 1 / (1 + 1) */
  kiwi_lti_free(loop);
  kiwi_lti_free(cross);
  kiwi_lti_free(both);
  kiwi_lti_free(g1);
  kiwi_lti_free(g2);
}

static void bad_inputs(void **state) {
  (void)state;
  kiwi_lti *c = lag(1.0, 0.0, 0.0), *d = lag(1.0, 0.0, 0.1);
  kiwi_lti *out = (kiwi_lti *)&out;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_series(&out, c, d, &err), KIWI_EARG);
  assert_null(out);
  assert_message_has(err.message, "kiwi_lti_series");
  assert_int_equal(kiwi_lti_series(&out, NULL, c, &err), KIWI_EARG);
  assert_message_has(err.message, "first is NULL");
  assert_int_equal(kiwi_lti_parallel(NULL, c, c, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_feedback(&out, c, c, 0, NULL, 0, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "sign = 0: -1 or +1");
  const size_t far[1] = {3};
  assert_int_equal(kiwi_lti_feedback(&out, c, c, -1, far, 1, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "inputs");
  assert_int_equal(kiwi_lti_feedback(&out, c, c, -1, far, 0, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "an index list and its length disagree");
  kiwi_lti *wide = NULL;
  assert_int_equal(kiwi_lti_append(&wide, c, c, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_feedback(&out, c, wide, -1, NULL, 0, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the feedback system is 2 x 2");
  kiwi_lti_free(wide);
  kiwi_lti_free(c);
  kiwi_lti_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(series_parallel_append),
      cmocka_unit_test(feedback_closed_forms),
      cmocka_unit_test(feedback_on_chosen_signals),
      cmocka_unit_test(bad_inputs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
