/*
 * The optional parts of a build (kiwi/version.h): kiwi_build_has answers
 * for SLICOT, and in a build without it (-DKIWI_SLICOT=OFF) every function
 * that needs SLICOT refuses with KIWI_EUNAVAILABLE, naming itself and the
 * SLICOT routine, while the rest answers (the rest of the suite runs in that
 * build too, its SLICOT tests skipped).
 */
#include <math.h>
#include <string.h>

#include "../test_util.h"
#include "kiwi.h"

static void feature_query(void **state) {
  (void)state;
  int has = kiwi_build_has(KIWI_FEATURE_SLICOT);
  assert_true(has == 0 || has == 1);
  assert_int_equal(kiwi_build_has(0), 0);
  assert_int_equal(kiwi_build_has(12345), 0);
  assert_string_equal(kiwi_status_name(KIWI_EUNAVAILABLE), "KIWI_EUNAVAILABLE");
  assert_string_equal(kiwi_status_text(KIWI_EUNAVAILABLE),
                      "not available in this build");
}

/* status KIWI_OK with SLICOT; without, KIWI_EUNAVAILABLE naming both */
static void expect(int status, const kiwi_error *err, const char *who,
                   const char *routine) {
  if (kiwi_build_has(KIWI_FEATURE_SLICOT)) {
    if (status != KIWI_OK) {
      fail_msg("%s: %s", who, err->message);
    }
    return;
  }
  assert_int_equal(status, KIWI_EUNAVAILABLE);
  assert_int_equal(err->status, KIWI_EUNAVAILABLE);
  assert_message_has(err->message, who);
  assert_message_has(err->message, routine);
  assert_message_has(err->message, "-DKIWI_SLICOT=OFF");
}

/* Each SLICOT-backed entry on the Ethon's model (or a stable part of it). */
static void slicot_functions(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  kiwi_error err = KIWI_ERROR_INIT;
  double zeros[2 * 9], K[3 * 9], S[9 * 9], poles[2 * 9];
  size_t count = 0, rank = 0;
  expect(kiwi_lti_zeros(sys, NULL, zeros, 9, &count, &rank, &err), &err,
         "kiwi_lti_zeros", "AB08ND");
  kiwi_transfer *tf = NULL;
  err = (kiwi_error)KIWI_ERROR_INIT;
  expect(kiwi_transfer_create(&tf, sys, NULL, &err), &err,
         "kiwi_transfer_create", "AB08ND");
  kiwi_transfer_free(tf);
  double Q[9 * 9] = {0}, R[3 * 3] = {0};
  for (size_t k = 0; k < n; ++k) {
    Q[k * n + k] = 1.0;
  }
  for (size_t k = 0; k < m; ++k) {
    R[k * m + k] = 1.0;
  }
  err = (kiwi_error)KIWI_ERROR_INIT;
  expect(kiwi_lti_lqr(sys, Q, R, NULL, K, m * n, S, n * n, poles, 2 * n, NULL,
                      &err),
         &err, "kiwi_lti_lqr", "SB02OD");
  kiwi_lti_free(sys);
}

/* The rest on a first-order lag 1 / (s + 1) (and its samples). */
static void slicot_functions_on_a_lag(void **state) {
  (void)state;
  const double a = -1.0, one = 1.0;
  kiwi_lti *lag = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_create(&lag, 1, 1, 1, 0.0, &a, &one, &one, NULL, &err), KIWI_OK);
  double L = 0, P = 0, poles[2] = {0}, value = 0, peak = 0, K = 0;
  expect(kiwi_lti_kalman(lag, &one, &one, NULL, NULL, &L, 1, &P, 1, poles, 2,
                         NULL, &err),
         &err, "kiwi_lti_kalman", "SB02OD");
  const double wanted[2] = {-2.0, 0.0};
  err = (kiwi_error)KIWI_ERROR_INIT;
  expect(kiwi_lti_place(lag, wanted, 1, &K, 1, NULL, 0, &err), &err,
         "kiwi_lti_place", "SB01BD");
  err = (kiwi_error)KIWI_ERROR_INIT;
  expect(kiwi_lti_norm_h2(lag, &value, &err), &err, "kiwi_lti_norm_h2",
         "AB13BD");
  err = (kiwi_error)KIWI_ERROR_INIT;
  expect(kiwi_lti_norm_hinf(lag, &value, &peak, &err), &err,
         "kiwi_lti_norm_hinf", "AB13DD");
  /* a sampled lag driven by a square wave: enough for an order-1 model */
  enum { samples = 400 };
  double u[samples], y[samples], x = 0.0;
  for (size_t k = 0; k < samples; ++k) {
    u[k] = ((k / 7) % 2 == 0 ? 1.0 : -1.0) + 0.3 * (double)((k * 37) % 11 - 5);
    y[k] = x;
    x = 0.9 * x + 0.1 * u[k];
  }
  kiwi_subspace_experiment ex = {samples, u, y};
  kiwi_subspace_options so = KIWI_SUBSPACE_OPTIONS_INIT;
  so.order = 1;
  kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
  kiwi_lti *model = NULL;
  err = (kiwi_error)KIWI_ERROR_INIT;
  expect(kiwi_subspace_identify(&model, &ex, 1, 1, 1, 0.01, &so, NULL, 0,
                                &report, &err),
         &err, "kiwi_subspace_identify", "IB01AD");
  kiwi_lti_free(model);
  kiwi_lti_free(lag);
}

/* What a build without SLICOT still answers: c2d by the zero-order hold,
 * the frequency response, the poles and the DC gain of a stable system. */
static void the_rest_answers(void **state) {
  (void)state;
  const double a = -1.0, one = 1.0;
  kiwi_lti *lag = NULL, *sampled = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_create(&lag, 1, 1, 1, 0.0, &a, &one, &one, NULL, &err), KIWI_OK);
  assert_int_equal(kiwi_lti_c2d(&sampled, lag, 0.1, NULL, &err), KIWI_OK);
  assert_close(kiwi_lti_data(sampled, KIWI_LTI_A)[0], exp(-0.1), 1e-15);
  double w = 1.0, re = 0, im = 0, w_min = 0, w_max = 0;
  assert_int_equal(kiwi_lti_freqresp(lag, &w, 1, &re, &im, 1, &err), KIWI_OK);
  assert_close(re, 0.5, 1e-15); /* 1 / (1 + j) */
  assert_close(im, -0.5, 1e-15);
  assert_int_equal(kiwi_lti_frequency_range(lag, &w_min, &w_max, &err),
                   KIWI_OK);
  assert_true(w_min < 1.0 && w_max > 1.0); /* around the corner at 1 rad/s */
  double gain = 0;
  size_t infinite = 0;
  assert_int_equal(kiwi_lti_dc_gain(lag, NULL, &gain, 1, &infinite, &err),
                   KIWI_OK);
  assert_close(gain, 1.0, 1e-15);
  kiwi_lti_free(sampled);
  kiwi_lti_free(lag);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(feature_query),
      cmocka_unit_test(slicot_functions),
      cmocka_unit_test(slicot_functions_on_a_lag),
      cmocka_unit_test(the_rest_answers),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
