/*
 * The mass matrix: symmetric positive definite, circulant at 60 deg, and
 * the body's kinetic energy in any heading (so independent of phi_z).
 */
#include <lapacke.h>

#include "kiwi.h"
#include "test_util.h"

static kiwi_params *robot(double beta_deg) {
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set_with_unit(p, "beta", beta_deg, "deg", NULL),
                   KIWI_OK);
  return p;
}

static void symmetric_positive_definite(void **state) {
  (void)state;
  const double betas[] = {10.0, 45.0, 60.0, 85.0};
  for (size_t k = 0; k < 4; ++k) {
    kiwi_params *p = robot(betas[k]);
    double M[9];
    assert_int_equal(kiwi_model_mass_matrix(p, M, NULL), KIWI_OK);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        assert_close(M[3 * i + j], M[3 * j + i], 1e-15);
      }
    }
    /* Cholesky succeeds exactly for positive definite matrices */
    double factor[9];
    memcpy(factor, M, sizeof factor);
    assert_int_equal(LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', 3, factor, 3), 0);
    double eig[3];
    double work[9];
    memcpy(work, M, sizeof work);
    assert_int_equal(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 3, work, 3, eig),
                     0);
    assert_true(eig[0] > 0.0);
    kiwi_params_free(p);
  }
}

/* At 120 deg spacing the wheels are interchangeable by rotation: M is
 * circulant, with the closed form from T4 at beta = 60 deg. */
static void circulant_at_60_deg(void **state) {
  (void)state;
  kiwi_params *p = robot(60.0);
  double M[9];
  assert_int_equal(kiwi_model_mass_matrix(p, M, NULL), KIWI_OK);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      assert_close(M[3 * i + j], M[3 * ((i + 1) % 3) + (j + 1) % 3], 1e-14);
    }
  }
  /* diagonal: m r^2 (1/3 + 1/3 * ... ) from T4 rows (r/sqrt3, -r/3, -r/3l) */
  double m = 40.0, r = 0.051, l = 0.294, R = 0.270;
  double a = r / sqrt(3.0), b = r / 3.0, c = r / (3.0 * l);
  double diagonal = m * a * a + m * b * b + 0.5 * m * R * R * c * c;
  double off = -m * a * a + m * b * b + 0.5 * m * R * R * c * c; /* M13 */
  assert_close(M[0], diagonal, 1e-14);
  assert_close(M[2], off, 1e-14);
  kiwi_params_free(p);
}

/* 1/2 w^T M w is the body's kinetic energy computed in the global frame,
 * whatever the heading phi_z. */
static void energy_in_any_heading(void **state) {
  (void)state;
  kiwi_params *p = robot(52.0);
  double M[9];
  assert_int_equal(kiwi_model_mass_matrix(p, M, NULL), KIWI_OK);
  const double w[3] = {3.0, -1.0, 0.5};
  double quadratic = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      quadratic += 0.5 * w[i] * M[3 * i + j] * w[j];
    }
  }
  const double headings[] = {0.0, 0.7, 2.0, -3.0};
  for (size_t k = 0; k < 4; ++k) {
    double T[9], g[3];
    assert_int_equal(kiwi_kinematics_global(p, headings[k], T, NULL), KIWI_OK);
    for (int i = 0; i < 3; ++i) {
      g[i] = T[3 * i] * w[0] + T[3 * i + 1] * w[1] + T[3 * i + 2] * w[2];
    }
    double m = 40.0, R = 0.270;
    double kinetic =
        0.5 * m * (g[0] * g[0] + g[1] * g[1]) + 0.25 * m * R * R * g[2] * g[2];
    assert_close(quadratic, kinetic, 1e-14);
  }
  kiwi_params_free(p);
}

static void bad_arguments(void **state) {
  (void)state;
  double M[9];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_model_mass_matrix(NULL, M, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_model_mass_matrix: params is NULL");
  kiwi_params *p = robot(60.0);
  assert_int_equal(kiwi_model_mass_matrix(p, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "M is NULL");
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(symmetric_positive_definite),
      cmocka_unit_test(circulant_at_60_deg),
      cmocka_unit_test(energy_in_any_heading),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
