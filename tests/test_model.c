/*
 * The 9-state model against GNU Octave (tests/reference/kiwi_reference.m),
 * against the figures of docs/model.md section 7, and its structure.
 */
#include <lapacke.h>
#include <stdlib.h>

#include "golden_models.h"
#include "kiwi.h"
#include "test_util.h"

#ifndef KIWI_SOURCE_DIR
#error "KIWI_SOURCE_DIR must name the source tree"
#endif

static void check_against(const kiwi_lti *sys, const golden_model *g) {
  assert_array_close(kiwi_lti_data(sys, KIWI_LTI_A), g->A, 81, 1e-12);
  assert_array_close(kiwi_lti_data(sys, KIWI_LTI_B), g->B, 27, 1e-12);
  assert_array_close(kiwi_lti_data(sys, KIWI_LTI_C), g->C, 108, 1e-12);
  assert_array_close(kiwi_lti_data(sys, KIWI_LTI_D), g->D, 36, 1e-12);
}

/* Every parameter file Octave read, and the built-in model (= ethon.csv). */
static void matches_octave(void **state) {
  (void)state;
  for (size_t k = 0; k < sizeof golden_models / sizeof golden_models[0]; ++k) {
    kiwi_lti *sys = kiwi_test_model(golden_models[k].file);
    check_against(sys, &golden_models[k]);
    kiwi_lti_free(sys);
  }
  kiwi_lti *builtin = kiwi_test_model(NULL);
  check_against(builtin, &golden_models[0]);
  kiwi_lti_free(builtin);
}

static int by_real_then_imag(const void *a, const void *b) {
  const double *x = a, *y = b;
  if (x[0] != y[0]) {
    return x[0] < y[0] ? -1 : 1;
  }
  return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Poles (eigenvalues of A by LAPACK dgeev), sorted like the golden file. */
static void poles(const kiwi_lti *sys, double out[9][2]) {
  double A[81], re[9], im[9];
  memcpy(A, kiwi_lti_data(sys, KIWI_LTI_A), sizeof A);
  assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 9, A, 9, re, im,
                                 NULL, 1, NULL, 1),
                   0);
  for (int k = 0; k < 9; ++k) {
    out[k][0] = re[k];
    out[k][1] = im[k];
  }
  qsort(out, 9, sizeof out[0], by_real_then_imag);
}

/* docs/model.md section 7: 0 (x3), -30.5488 (x2), -38.7615, -8457.64 (x2),
 * -8457.62 (1/s); and every file's poles as Octave's eig gives them. */
static void poles_match(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  double p[9][2];
  poles(sys, p);
  const double figures[9] = {-8457.64, -8457.64, -8457.62, -38.7615, -30.5488,
                             -30.5488, 0.0,      0.0,      0.0};
  const double digits[9] = {0.005, 0.005, 0.005, 5e-5, 5e-5,
                            5e-5,  1e-9,  1e-9,  1e-9};
  for (int k = 0; k < 9; ++k) {
    if (!(fabs(p[k][0] - figures[k]) <= digits[k])) {
      print_error("pole %d = %.10g, docs/model.md says %g\n", k, p[k][0],
                  figures[k]);
      fail();
    }
    assert_close(p[k][1], 0.0, 1e-9);
  }
  kiwi_lti_free(sys);
  for (size_t g = 0; g < sizeof golden_models / sizeof golden_models[0]; ++g) {
    sys = kiwi_test_model(golden_models[g].file);
    poles(sys, p);
    for (int k = 0; k < 9; ++k) {
      /* 1e-8 relative to the largest pole: the triple pole at 0 is only
       * determined to ~1e-13 absolute by either tool */
      double scale = fabs(golden_models[g].pole_re[0]);
      assert_close(p[k][0] / scale, golden_models[g].pole_re[k] / scale, 1e-8);
      assert_close(p[k][1] / scale, golden_models[g].pole_im[k] / scale, 1e-8);
    }
    kiwi_lti_free(sys);
  }
}

/* Time constants: electrical 0.118 ms, mechanical 25.8 and 32.7 ms. */
static void time_constants(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  double p[9][2];
  poles(sys, p);
  assert_close(-1.0 / p[0][0], 0.118e-3, 0.01);
  assert_close(-1.0 / p[3][0], 25.8e-3, 0.002);
  assert_close(-1.0 / p[4][0], 32.7e-3, 0.002);
  assert_true(p[3][0] / p[0][0] < 0.01); /* "two orders of magnitude" */
  kiwi_lti_free(sys);
}

/* Steady wheel speed per volt, from A x + B u = 0 restricted to the speed
 * and current states: 0.013029 rad/s/V (docs/model.md section 7), and the
 * closed form kt / (R B + kt ke / n) of one decoupled wheel. */
static void steady_speed_per_volt(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  double K[36], rhs[6];
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      K[6 * i + j] = A[9 * (3 + i) + 3 + j];
    }
    rhs[i] = -B[3 * (3 + i) + 0]; /* 1 V on motor 1 */
  }
  lapack_int pivots[6];
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, K, 6, pivots, rhs, 1),
                   0);
  double ke = 0.0023 * 60.0 / (2.0 * M_PI);
  double expected = 0.0222 / (1.7 * 1.0 + 0.0222 * ke / 0.127);
  assert_close(rhs[0], expected, 1e-12);
  assert_close(rhs[0], 0.013029, 1e-4);
  assert_close(rhs[1], 0.0, 1e-15); /* no cross effect at steady state */
  assert_close(rhs[2], 0.0, 1e-15);
  kiwi_lti_free(sys);
}

/* The blocks of docs/model.md section 5, structurally. */
static void structure(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model("tests/data/asymmetric.csv");
  assert_int_equal(kiwi_lti_state_count(sys), 9);
  assert_int_equal(kiwi_lti_input_count(sys), 3);
  assert_int_equal(kiwi_lti_output_count(sys), 12);
  assert_true(kiwi_lti_ts(sys) == 0.0);
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  const double L[3] = {0.00025, 0.0003, 0.00018};
  const double R[3] = {1.5, 2.1, 1.8};
  const double ke[3] = {0.024, 0.031, 0.02};
  double n = 0.2 * 0.5;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 3; ++j) {
      assert_true(A[9 * i + j] == 0.0); /* angles never feed back */
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double eye = i == j ? 1.0 : 0.0;
      assert_true(A[9 * i + 3 + j] == eye);
      assert_close(A[9 * (6 + i) + 3 + j], -eye * ke[i] / (n * L[i]), 1e-15);
      assert_close(A[9 * (6 + i) + 6 + j], -eye * R[i] / L[i], 1e-15);
      assert_close(B[3 * (6 + i) + j], eye / L[i], 1e-15);
    }
  }
  for (int k = 0; k < 36; ++k) {
    assert_true(D[k] == 0.0);
  }
  kiwi_lti_free(sys);
}

static void names_and_units(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  static const char *const states[9] = {"phi_1",  "phi_2",  "phi_3",
                                        "dphi_1", "dphi_2", "dphi_3",
                                        "i_1",    "i_2",    "i_3"};
  static const char *const units[9] = {"rad",   "rad", "rad", "rad/s", "rad/s",
                                       "rad/s", "A",   "A",   "A"};
  for (size_t i = 0; i < 9; ++i) {
    assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_STATE, i), states[i]);
    assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_STATE, i), units[i]);
    assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i), states[i]);
  }
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_INPUT, 2), "u_3");
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_INPUT, 0), "V");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_OUTPUT, 9), "v_xi");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_OUTPUT, 10), "v_eta");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_OUTPUT, 11), "omega");
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, 11), "rad/s");
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, 9), "m/s");
  /* the named indices of kiwi/model.h and the lookup by name agree */
  size_t k = 99;
  kiwi_error err = KIWI_ERROR_INIT;
  for (size_t i = 0; i < 9; ++i) {
    assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_STATE, states[i], &k, &err),
                     KIWI_OK);
    assert_int_equal(k, i);
    assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_OUTPUT, states[i], &k, &err),
                     KIWI_OK);
    assert_int_equal(k, i);
  }
  assert_int_equal(KIWI_MODEL_STATE_I_3, 8);
  assert_int_equal(KIWI_MODEL_OUTPUT_DPHI_2, 4);
  assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_OUTPUT, "v_xi", &k, &err),
                   KIWI_OK);
  assert_int_equal(k, KIWI_MODEL_OUTPUT_V_XI);
  assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_OUTPUT, "v_eta", &k, &err),
                   KIWI_OK);
  assert_int_equal(k, KIWI_MODEL_OUTPUT_V_ETA);
  assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_OUTPUT, "omega", &k, &err),
                   KIWI_OK);
  assert_int_equal(k, KIWI_MODEL_OUTPUT_OMEGA);
  assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_INPUT, "u_2", &k, &err),
                   KIWI_OK);
  assert_int_equal(k, KIWI_MODEL_INPUT_U_2);
  assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_STATE, "v_xi", &k, &err),
                   KIWI_EARG);
  assert_message_has(err.message,
                     "kiwi_lti_index: no state is named \"v_xi\" (of 9)");
  assert_int_equal(kiwi_lti_index(sys, (kiwi_lti_signal)3, "v_xi", &k, &err),
                   KIWI_EARG);
  assert_int_equal(kiwi_lti_index(sys, KIWI_LTI_STATE, NULL, &k, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "name is NULL");
  kiwi_lti_free(sys);
}

/* Valid parameters whose model overflows a double: a numerical failure. */
static void overflow_is_numeric_failure(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "L_2", 1e-310, NULL), KIWI_OK);
  kiwi_lti *sys = (kiwi_lti *)&sys;
  assert_int_equal(kiwi_model_create(&sys, p, &err), KIWI_ENUMERIC);
  assert_null(sys);
  assert_message_has(err.message, "kiwi_model_create: A(8,5) overflows");
  assert_int_equal(kiwi_model_create(&sys, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_model_create(NULL, p, &err), KIWI_EARG);
  kiwi_model_free(NULL); /* the pair of create accepts NULL, as every free */
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(matches_octave),
      cmocka_unit_test(poles_match),
      cmocka_unit_test(time_constants),
      cmocka_unit_test(steady_speed_per_volt),
      cmocka_unit_test(structure),
      cmocka_unit_test(names_and_units),
      cmocka_unit_test(overflow_is_numeric_failure),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
