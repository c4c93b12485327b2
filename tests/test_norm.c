/*
 * kiwi/norm.h: the H2 and H-infinity norms and the singular values
 * against closed forms, and their bad inputs.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

/* H2 and H-infinity norms against closed forms: the resonance w0^2 / (s^2
 * + 2 zeta w0 s + w0^2) (H2 = sqrt(w0 / (4 zeta)), Hinf = 1 / (2 zeta
 * sqrt(1 - zeta^2)) at w0 sqrt(1 - 2 zeta^2)), 1 / (z - 0.5) (H2 =
 * sqrt(4 / 3), Hinf = 2 at w = 0), D != 0 and unstable systems (inf), the
 * singular values of a diagonal response. */
static void norms(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double w0 = 10.0, zeta = 0.1;
  const double den[3] = {1, 2 * zeta * w0, w0 * w0}, num[1] = {w0 * w0};
  kiwi_lti *res = kiwi_test_companion(num, 1, den, 2, 0.0);
  double h2 = 0, hinf = 0, peak = 0;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_norm_h2(res, &h2, &err), KIWI_OK);
  assert_close(h2, sqrt(w0 / (4.0 * zeta)), 1e-12);
  assert_int_equal(kiwi_lti_norm_hinf(res, &hinf, &peak, &err), KIWI_OK);
  assert_close(hinf, 1.0 / (2.0 * zeta * sqrt(1.0 - zeta * zeta)), 1e-10);
  assert_close(peak, w0 * sqrt(1.0 - 2.0 * zeta * zeta), 1e-6);
  kiwi_lti_free(res);
  const double a = 0.5, one = 1.0, d = 1.0;
  kiwi_lti *lag = NULL;
  assert_int_equal(
      kiwi_lti_create(&lag, 1, 1, 1, 1.0, &a, &one, &one, NULL, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_norm_h2(lag, &h2, &err), KIWI_OK);
  assert_close(h2, sqrt(4.0 / 3.0), 1e-12);
  assert_int_equal(kiwi_lti_norm_hinf(lag, &hinf, &peak, &err), KIWI_OK);
  assert_close(hinf, 2.0, 1e-10);
  assert_close(peak, 0.0, 1e-8);
  kiwi_lti_free(lag);
  const double minus = -1.0;
  kiwi_lti *feed = NULL;
  assert_int_equal(
      kiwi_lti_create(&feed, 1, 1, 1, 0.0, &minus, &one, &one, &d, NULL),
      KIWI_OK);
  assert_int_equal(kiwi_lti_norm_h2(feed, &h2, &err), KIWI_OK);
  assert_true(isinf(h2)); /* D != 0 in continuous time */
  kiwi_lti_free(feed);
  kiwi_lti *ethon = kiwi_test_model(NULL); /* integrators: not stable */
  assert_int_equal(kiwi_lti_norm_hinf(ethon, &hinf, &peak, &err), KIWI_OK);
  assert_true(isinf(hinf) && isnan(peak));
  assert_int_equal(kiwi_lti_norm_h2(ethon, &h2, &err), KIWI_OK);
  assert_true(isinf(h2));
  kiwi_lti_free(ethon);
  /* singular values of diag(1 / (s + 1), 2 / (s + 2)) */
  const double A[4] = {-1, 0, 0, -2}, B[4] = {1, 0, 0, 2}, C[4] = {1, 0, 0, 1};
  kiwi_lti *diag = NULL;
  assert_int_equal(kiwi_lti_create(&diag, 2, 2, 2, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  const double w[3] = {0.0, 1.0, 10.0};
  double sv[6];
  assert_int_equal(kiwi_lti_sigma(diag, w, 3, NULL, 0, &err), 6);
  assert_int_equal(kiwi_lti_sigma(diag, w, 3, sv, 6, &err), KIWI_OK);
  for (int f = 0; f < 3; ++f) {
    double g1 = 1.0 / hypot(1.0, w[f]), g2 = 2.0 / hypot(2.0, w[f]);
    assert_close(sv[f], fmax(g1, g2), 1e-14);
    assert_close(sv[3 + f], fmin(g1, g2), 1e-14);
  }
  const double bad[1] = {-1.0};
  assert_int_equal(kiwi_lti_sigma(diag, bad, 1, sv, 6, &err), KIWI_EARG);
  assert_message_has(err.message, "w[0] = -1");
  assert_int_equal(kiwi_lti_sigma(diag, w, 3, sv, 5, &err), KIWI_ESIZE);
  assert_int_equal(kiwi_lti_norm_h2(NULL, &h2, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_lti_norm_h2: sys is NULL");
  kiwi_lti_free(diag);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(norms),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
