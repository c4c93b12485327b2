/*
 * Invariant zeros of square and non-square systems against published and
 * closed-form values.
 */
#include <lapacke.h>

#include "golden_analysis.h"
#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

static size_t zeros_of(const kiwi_lti *sys, double *zeros, size_t *rank) {
  size_t count = 99;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_zeros(sys, NULL, zeros, kiwi_lti_state_count(sys),
                              &count, rank, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return count;
}

/* SLICOT's AB08ND documentation example (6 states, 2 inputs, 3 outputs):
 * the finite invariant zeros are 2 and -1 (SLICOT AB08ND.html, results
 * section); Octave's zero() gives the same. Its dual (2 outputs, 3 inputs)
 * has the same zeros. */
static void slicot_ab08nd_example(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double A[36] = {1, 0, 0, 0,  0, 0, 0, 1, 0, 0, 0,  0, 0, 0, 3, 0, 0, 0,
                        0, 0, 0, -4, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 3};
  const double B[12] = {0, -1, -1, 0, 1, -1, 0, 0, 0, 1, -1, -1};
  const double C[18] = {1, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 0, 0, 1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 6, 2, 3, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  double z[12];
  size_t rank = 0;
  assert_int_equal(zeros_of(sys, z, &rank), 2);
  assert_close(z[0], -1.0, 1e-8);
  assert_close(z[2], 2.0, 1e-8);
  assert_close(z[1], 0.0, 1e-8);
  assert_close(z[0], octave_ab08nd_zeros[0], 1e-8);
  assert_close(z[2], octave_ab08nd_zeros[1], 1e-8);
  assert_int_equal(rank, 2);
  kiwi_lti_free(sys);
  /* the dual system (A^T, C^T, B^T) */
  double At[36], Bt[18], Ct[12];
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      At[6 * i + j] = A[6 * j + i];
    }
    for (int k = 0; k < 3; ++k) {
      Bt[3 * i + k] = C[6 * k + i];
    }
    for (int k = 0; k < 2; ++k) {
      Ct[6 * k + i] = B[2 * i + k];
    }
  }
  assert_int_equal(kiwi_lti_create(&sys, 6, 3, 2, 0.0, At, Bt, Ct, NULL, NULL),
                   KIWI_OK);
  assert_int_equal(zeros_of(sys, z, NULL), 2);
  assert_close(z[0], -1.0, 1e-8);
  assert_close(z[2], 2.0, 1e-8);
  kiwi_lti_free(sys);
}

/* With D square and invertible the zeros are the eigenvalues of
 * A - B D^-1 C; SLICOT's TB04CD example has D = I. */
static void square_with_invertible_d(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const golden_small *g = &golden_tb04cd_continuous;
  kiwi_lti *sys = NULL;
  assert_int_equal(
      kiwi_lti_create(&sys, 3, 2, 2, 0.0, g->A, g->B, g->C, g->D, NULL),
      KIWI_OK);
  double z[6];
  assert_int_equal(zeros_of(sys, z, NULL), 3);
  double M[9], wr[3], wi[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      M[3 * i + j] = g->A[3 * i + j] -
                     (g->B[2 * i] * g->C[j] + g->B[2 * i + 1] * g->C[3 + j]);
    }
  }
  assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 3, M, 3, wr, wi,
                                 NULL, 1, NULL, 1),
                   0);
  for (int k = 0; k < 3; ++k) { /* every eigenvalue is one of the zeros */
    int found = 0;
    for (int l = 0; l < 3; ++l) {
      found |= fabs(z[2 * l] - wr[k]) <= 1e-8 * fmax(1, fabs(wr[k])) &&
               fabs(z[2 * l + 1] - wi[k]) <= 1e-8 * fmax(1, fabs(wi[k]));
    }
    assert_true(found);
  }
  kiwi_lti_free(sys);
}

/* G(s) = (s + 1)(s - 2) / ((s + 3)(s + 4)(s + 5)) in companion form: zeros
 * -1 and 2 (a non-minimum-phase zero); and (s^2 + 2s + 5) / (s + 1)^3:
 * zeros -1 +- 2i. */
static void siso_companion_forms(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double A[9] = {0, 1, 0, 0, 0, 1, -60, -47, -12};
  const double B[3] = {0, 0, 1};
  const double C1[3] = {-2, -1, 1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 3, 1, 1, 0.0, A, B, C1, NULL, NULL),
                   KIWI_OK);
  double z[6];
  assert_int_equal(zeros_of(sys, z, NULL), 2);
  assert_close(z[0], -1.0, 1e-10);
  assert_close(z[2], 2.0, 1e-10);
  kiwi_lti_free(sys);
  const double A2[9] = {0, 1, 0, 0, 0, 1, -1, -3, -3};
  const double C2[3] = {5, 2, 1};
  assert_int_equal(kiwi_lti_create(&sys, 3, 1, 1, 0.0, A2, B, C2, NULL, NULL),
                   KIWI_OK);
  assert_int_equal(zeros_of(sys, z, NULL), 2);
  assert_close(z[0], -1.0, 1e-10);
  assert_close(z[1], -2.0, 1e-10);
  assert_close(z[2], -1.0, 1e-10);
  assert_close(z[3], 2.0, 1e-10);
  kiwi_lti_free(sys);
}

/* The Kiwi model has no finite invariant zeros; its transfer matrix has
 * normal rank 3 (three independent inputs). */
static void kiwi_has_no_zeros(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  double z[18];
  size_t rank = 0;
  assert_int_equal(zeros_of(sys, z, &rank), 0);
  assert_int_equal(rank, 3);
  kiwi_lti_free(sys);
}

static void bad_arguments(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double A[9] = {0, 1, 0, 0, 0, 1, -60, -47, -12};
  const double B[3] = {0, 0, 1}, C[3] = {-2, -1, 1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 3, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  double z[2];
  size_t count = 0;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_zeros(sys, NULL, z, 1, &count, NULL, &err),
                   KIWI_ESIZE);
  assert_message_has(err.message,
                     "kiwi_lti_zeros: zeros holds 1 complex values, 2 needed");
  assert_int_equal(kiwi_lti_zeros(sys, NULL, NULL, 1, &count, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "zeros is NULL with capacity 1");
  /* the size query computes them and returns their number */
  count = 0;
  assert_int_equal(kiwi_lti_zeros(sys, NULL, NULL, 0, &count, NULL, &err), 2);
  assert_int_equal(count, 2);
  assert_int_equal(kiwi_lti_zeros(sys, NULL, NULL, 0, NULL, NULL, &err), 2);
  assert_int_equal(kiwi_lti_zeros(NULL, NULL, z, 1, &count, NULL, &err),
                   KIWI_EARG);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(slicot_ab08nd_example),
      cmocka_unit_test(square_with_invertible_d),
      cmocka_unit_test(siso_companion_forms),
      cmocka_unit_test(kiwi_has_no_zeros),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
