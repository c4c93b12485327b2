/*
 * The general LTI container: a user's own system, names, copies, and every
 * refused argument.
 */
#include "kiwi.h"
#include "test_util.h"

/* A mass-spring-damper: x = (position m, velocity m/s), u = force N. */
static const double A[4] = {0.0, 1.0, -4.0, -0.4};
static const double B[2] = {0.0, 1.0};
static const double C[2] = {1.0, 0.0};

static void user_system(void **state) {
  (void)state;
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.0, A, B, C, NULL, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_lti_state_count(sys), 2);
  assert_int_equal(kiwi_lti_input_count(sys), 1);
  assert_int_equal(kiwi_lti_output_count(sys), 1);
  assert_int_equal(kiwi_lti_rows(sys, KIWI_LTI_C), 1);
  assert_int_equal(kiwi_lti_cols(sys, KIWI_LTI_C), 2);
  assert_int_equal(kiwi_lti_rows(sys, KIWI_LTI_B), 2);
  assert_int_equal(kiwi_lti_cols(sys, KIWI_LTI_D), 1);
  assert_true(kiwi_lti_data(sys, KIWI_LTI_D)[0] == 0.0); /* NULL D is zero */
  double out[4] = {9, 9, 9, 9};
  assert_int_equal(kiwi_lti_get(sys, KIWI_LTI_A, out, 4, &err), KIWI_OK);
  assert_memory_equal(out, A, sizeof A);
  assert_int_equal(kiwi_lti_get(sys, KIWI_LTI_A, out, 3, &err), KIWI_ESIZE);
  assert_message_has(err.message,
                     "kiwi_lti_get: dst holds 3 doubles, 4 needed");
  assert_int_equal(kiwi_lti_get(sys, KIWI_LTI_A, NULL, 0, &err), 4); /* size */
  assert_int_equal(kiwi_lti_get(sys, KIWI_LTI_A, NULL, 4, &err), KIWI_EARG);
  assert_message_has(err.message, "dst is NULL with capacity 4");
  assert_int_equal(kiwi_lti_get(sys, (kiwi_lti_matrix)7, out, 4, &err),
                   KIWI_EARG);
  assert_null(kiwi_lti_data(sys, (kiwi_lti_matrix)7));
  assert_int_equal(kiwi_lti_rows(sys, (kiwi_lti_matrix)-1), 0);
  /* default names */
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_STATE, 1), "x2");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_INPUT, 0), "u1");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_OUTPUT, 0), "y1");
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_STATE, 0), "");
  assert_null(kiwi_lti_name(sys, KIWI_LTI_STATE, 2));
  assert_null(kiwi_lti_name(sys, (kiwi_lti_signal)3, 0));
  kiwi_lti_free(sys);
}

static void discrete_and_copies(void **state) {
  (void)state;
  kiwi_lti *sys = NULL, *copy = NULL;
  const double D[1] = {0.5};
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.01, A, B, C, D, NULL),
                   KIWI_OK);
  assert_int_equal(
      kiwi_lti_set_name(sys, KIWI_LTI_STATE, 0, "position", "m", NULL),
      KIWI_OK);
  assert_int_equal(kiwi_lti_copy(&copy, sys, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_set_name(sys, KIWI_LTI_STATE, 0, "x", NULL, NULL),
                   KIWI_OK);
  assert_true(kiwi_lti_ts(copy) == 0.01);
  assert_true(kiwi_lti_data(copy, KIWI_LTI_D)[0] == 0.5);
  assert_string_equal(kiwi_lti_name(copy, KIWI_LTI_STATE, 0), "position");
  assert_string_equal(kiwi_lti_unit(copy, KIWI_LTI_STATE, 0), "m");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_STATE, 0), "x");
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_STATE, 0), "");
  kiwi_lti_free(sys);
  kiwi_lti_free(copy);
  kiwi_lti_free(NULL);
  assert_int_equal(kiwi_lti_state_count(NULL), 0);
  assert_true(kiwi_lti_ts(NULL) == 0.0);
  assert_null(kiwi_lti_data(NULL, KIWI_LTI_A));
  assert_int_equal(kiwi_lti_copy(&copy, NULL, NULL), KIWI_EARG);
  assert_null(copy);
}

static void expect_create(size_t n, size_t m, size_t p, double ts,
                          const double *a, const double *b, const double *c,
                          const double *d, const char *needle) {
  kiwi_lti *sys = (kiwi_lti *)&sys;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_create(&sys, n, m, p, ts, a, b, c, d, &err),
                   KIWI_EARG);
  assert_null(sys);
  assert_message_has(err.message, needle);
}

static void refused_systems(void **state) {
  (void)state;
  expect_create(2, 0, 1, 0.0, A, B, C, NULL, "m (inputs) = 0: must be 1 to");
  expect_create(2, 1, 0, 0.0, A, B, C, NULL, "p (outputs) = 0");
  expect_create(5000, 1, 1, 0.0, A, B, C, NULL, "n (states) = 5000");
  expect_create((size_t)-1, 1, 1, 0.0, A, B, C, NULL, "n (states)");
  expect_create(2, 1, 1, -1.0, A, B, C, NULL, "ts = -1: the sampling time");
  expect_create(2, 1, 1, (double)NAN, A, B, C, NULL, "ts = nan");
  expect_create(2, 1, 1, (double)INFINITY, A, B, C, NULL, "ts = inf");
  /* a subnormal sampling time: ln(z) / ts would overflow */
  expect_create(2, 1, 1, 1e-320, A, B, C, NULL, "ts = 9.99989e-321");
  expect_create(2, 1, 1, 1e-301, A, B, C, NULL, ">= 1e-300");
  expect_create(2, 1, 1, 0.0, NULL, B, C, NULL, "kiwi_lti_create: A is NULL");
  expect_create(2, 1, 1, 0.0, A, NULL, C, NULL, "B is NULL");
  expect_create(2, 1, 1, 0.0, A, B, NULL, NULL, "C is NULL");
  const double bad_A[4] = {0.0, 1.0, (double)NAN, 0.0};
  expect_create(2, 1, 1, 0.0, bad_A, B, C, NULL, "A(2,1) is not finite");
  const double bad_D[1] = {-(double)INFINITY};
  expect_create(2, 1, 1, 0.0, A, B, C, bad_D, "D(1,1) is not finite");
  assert_int_equal(kiwi_lti_create(NULL, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_EARG);
}

static void refused_names(void **state) {
  (void)state;
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  const char *bad[] = {
      "",
      "two words",
      "a,b",
      "quo\"te",
      "back\\slash",
      "tab\there",
      "\xc3\xa9t\xc3\xa9",
      ("a_name_that_is_much_longer_than_sixty_three_characters_"
       "in_total_and_then_some")};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
    assert_int_equal(
        kiwi_lti_set_name(sys, KIWI_LTI_STATE, 0, bad[k], "", &err), KIWI_EARG);
    assert_message_has(err.message, "kiwi_lti_set_name: name must be");
  }
  assert_int_equal(kiwi_lti_set_name(sys, KIWI_LTI_STATE, 0, "ok", "m,s", &err),
                   KIWI_EARG);
  assert_message_has(err.message, "unit must be");
  assert_int_equal(kiwi_lti_set_name(sys, KIWI_LTI_STATE, 2, "ok", "", &err),
                   KIWI_EARG);
  assert_message_has(err.message, "no signal 2 of kind 0");
  assert_int_equal(kiwi_lti_set_name(sys, KIWI_LTI_OUTPUT, 0, NULL, "", &err),
                   KIWI_EARG);
  assert_int_equal(kiwi_lti_set_name(NULL, KIWI_LTI_OUTPUT, 0, "y", "", &err),
                   KIWI_EARG);
  /* the names were left as they were */
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_STATE, 0), "x1");
  assert_int_equal(
      kiwi_lti_set_name(sys, KIWI_LTI_OUTPUT, 0, "y", "N*m/s^2", &err),
      KIWI_OK);
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, 0), "N*m/s^2");
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(user_system),
      cmocka_unit_test(discrete_and_copies),
      cmocka_unit_test(refused_systems),
      cmocka_unit_test(refused_names),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
