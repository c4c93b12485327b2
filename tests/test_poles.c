/*
 * Poles, stability and damping, on systems whose answers are known in
 * closed form, and on the Kiwi model (docs/model.md section 7).
 */
#include "kiwi.h"
#include "test_util.h"

static kiwi_lti *system_of(size_t n, const double *A, double ts) {
  double B[16] = {0}, C[16] = {0};
  B[0] = 1.0;
  C[0] = 1.0;
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, n, 1, 1, ts, A, B, C, NULL, NULL),
                   KIWI_OK);
  return sys;
}

static kiwi_stability stability_of(const kiwi_lti *sys, size_t *boundary) {
  kiwi_stability s = KIWI_UNSTABLE;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_stability(sys, NULL, &s, boundary, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return s;
}

static void kiwi_model_is_marginal(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  size_t boundary = 0;
  assert_int_equal(stability_of(sys, &boundary), KIWI_MARGINAL);
  assert_int_equal(boundary, 3); /* the three wheel angles */
  double poles[18];
  assert_int_equal(kiwi_lti_poles(sys, poles, 9, NULL), KIWI_OK);
  assert_close(poles[0], -8457.64, 1e-6);
  assert_close(poles[2 * 3], -38.7615, 2e-6);
  assert_close(poles[2 * 4], -30.5488, 2e-6);
  double wn[9], zeta[9];
  assert_int_equal(kiwi_lti_damping(sys, wn, zeta, 9, NULL), KIWI_OK);
  for (int k = 0; k < 6; ++k) { /* real, negative poles: critically damped */
    assert_close(zeta[k], 1.0, 1e-12);
    assert_close(wn[k], -poles[2 * k], 1e-12);
  }
  for (int k = 6; k < 9; ++k) { /* poles at 0 */
    assert_close(wn[k], 0.0, 1e-9);
  }
  kiwi_lti_free(sys);
}

static void continuous_cases(void **state) {
  (void)state;
  /* stable: a damped oscillator, poles -1 +- 2i */
  const double osc[4] = {0, 1, -5, -2};
  kiwi_lti *sys = system_of(2, osc, 0.0);
  assert_int_equal(stability_of(sys, NULL), KIWI_STABLE);
  double poles[4], wn[2], zeta[2];
  assert_int_equal(kiwi_lti_poles(sys, poles, 2, NULL), KIWI_OK);
  assert_close(poles[0], -1.0, 1e-14);
  assert_close(poles[1], -2.0, 1e-14); /* sorted: -2i first */
  assert_close(poles[3], 2.0, 1e-14);
  assert_int_equal(kiwi_lti_damping(sys, wn, zeta, 2, NULL), KIWI_OK);
  assert_close(wn[0], sqrt(5.0), 1e-14);
  assert_close(zeta[0], 1.0 / sqrt(5.0), 1e-14);
  kiwi_lti_free(sys);

  /* marginal: an undamped oscillator, poles +- i, semisimple */
  const double undamped[4] = {0, 1, -1, 0};
  sys = system_of(2, undamped, 0.0);
  size_t boundary = 0;
  assert_int_equal(stability_of(sys, &boundary), KIWI_MARGINAL);
  assert_int_equal(boundary, 2);
  assert_int_equal(kiwi_lti_damping(sys, wn, zeta, 2, NULL), KIWI_OK);
  assert_close(zeta[0], 0.0, 1e-15);
  assert_close(wn[0], 1.0, 1e-15);
  kiwi_lti_free(sys);

  /* unstable: the double integrator, a Jordan block at 0 */
  const double jordan[4] = {0, 1, 0, 0};
  sys = system_of(2, jordan, 0.0);
  assert_int_equal(stability_of(sys, &boundary), KIWI_UNSTABLE);
  assert_int_equal(boundary, 2);
  kiwi_lti_free(sys);

  /* marginal again: two integrators side by side, A = 0 */
  const double zero[4] = {0, 0, 0, 0};
  sys = system_of(2, zero, 0.0);
  assert_int_equal(stability_of(sys, NULL), KIWI_MARGINAL);
  assert_int_equal(kiwi_lti_damping(sys, wn, zeta, 2, NULL), KIWI_OK);
  assert_close(zeta[0], -1.0, 0); /* the MATLAB convention at s = 0 */
  kiwi_lti_free(sys);

  /* unstable: a pole at +0.5 */
  const double right[4] = {-1, 0, 0, 0.5};
  sys = system_of(2, right, 0.0);
  assert_int_equal(stability_of(sys, NULL), KIWI_UNSTABLE);
  kiwi_lti_free(sys);

  /* unstable: an undamped oscillator repeated with coupling (Jordan pair) */
  const double resonance[16] = {0, 1, 1, 0, -1, 0, 0,  1,
                                0, 0, 0, 1, 0,  0, -1, 0};
  sys = system_of(4, resonance, 0.0);
  assert_int_equal(stability_of(sys, &boundary), KIWI_UNSTABLE);
  assert_int_equal(boundary, 4);
  kiwi_lti_free(sys);
}

static void discrete_cases(void **state) {
  (void)state;
  const double stable[4] = {0.5, 0, 0, -0.2};
  kiwi_lti *sys = system_of(2, stable, 0.1);
  assert_int_equal(stability_of(sys, NULL), KIWI_STABLE);
  double wn[2], zeta[2];
  assert_int_equal(kiwi_lti_damping(sys, wn, zeta, 2, NULL), KIWI_OK);
  /* z = 0.5: s = ln(0.5) / 0.1 */
  assert_close(wn[1], -log(0.5) / 0.1, 1e-14);
  assert_close(zeta[1], 1.0, 1e-14);
  /* z = -0.2: s = (ln 0.2 + i pi) / 0.1 */
  assert_close(wn[0], hypot(log(0.2), M_PI) / 0.1, 1e-14);
  assert_close(zeta[0], -log(0.2) / hypot(log(0.2), M_PI), 1e-14);
  kiwi_lti_free(sys);

  const double rotation[4] = {cos(0.3), -sin(0.3), sin(0.3), cos(0.3)};
  sys = system_of(2, rotation, 0.1);
  size_t boundary = 0;
  assert_int_equal(stability_of(sys, &boundary), KIWI_MARGINAL);
  assert_int_equal(boundary, 2);
  kiwi_lti_free(sys);

  const double jordan[4] = {1, 1, 0, 1};
  sys = system_of(2, jordan, 0.1);
  assert_int_equal(stability_of(sys, NULL), KIWI_UNSTABLE);
  kiwi_lti_free(sys);

  const double outside[4] = {1.01, 0, 0, 0};
  sys = system_of(2, outside, 0.1);
  assert_int_equal(stability_of(sys, NULL), KIWI_UNSTABLE);
  assert_int_equal(kiwi_lti_damping(sys, wn, zeta, 2, NULL), KIWI_OK);
  assert_true(isinf(wn[0]) && zeta[0] == 1.0); /* z = 0 */
  kiwi_lti_free(sys);
}

static void bad_arguments(void **state) {
  (void)state;
  const double A[1] = {-1};
  kiwi_lti *sys = system_of(1, A, 0.0);
  double poles[2], wn[1], zeta[1];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_poles(sys, poles, 0, &err), KIWI_ESIZE);
  assert_message_has(err.message,
                     "kiwi_lti_poles: poles holds 0 complex values, 1 needed");
  assert_int_equal(kiwi_lti_poles(sys, NULL, 0, &err), 1); /* size query */
  assert_int_equal(kiwi_lti_damping(sys, NULL, NULL, 0, &err), 1);
  assert_int_equal(kiwi_lti_poles(NULL, poles, 1, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_poles(sys, NULL, 1, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_damping(sys, NULL, zeta, 1, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_damping(sys, wn, zeta, 0, &err), KIWI_ESIZE);
  assert_int_equal(kiwi_lti_stability(sys, NULL, NULL, NULL, &err), KIWI_EARG);
  assert_string_equal(kiwi_stability_name(KIWI_MARGINAL), "marginal");
  assert_string_equal(kiwi_stability_name((kiwi_stability)7), "unknown");
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(kiwi_model_is_marginal),
      cmocka_unit_test(continuous_cases),
      cmocka_unit_test(discrete_cases),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
