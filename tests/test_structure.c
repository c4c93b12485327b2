/*
 * Controllability, observability, stabilizability, detectability: the
 * Kiwi model (rank 9 although the naive rank says otherwise), Octave's
 * decisions on the same systems, and systems built to be deficient.
 */
#include <lapacke.h>
#include <stdlib.h>

#include "golden_analysis.h"
#include "kiwi.h"
#include "test_util.h"

#ifndef KIWI_SOURCE_DIR
#error "KIWI_SOURCE_DIR must name the source tree"
#endif

static kiwi_structure structure_of(const kiwi_lti *sys) {
  kiwi_structure s = KIWI_STRUCTURE_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_structure(sys, NULL, &s, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return s;
}

/* The Kiwi models are controllable and observable with rank 9, as Octave's
 * isctrb and isobsv also say. */
static void kiwi_is_controllable_and_observable(void **state) {
  (void)state;
  for (size_t k = 0; k < sizeof golden_kiwi / sizeof golden_kiwi[0]; ++k) {
    kiwi_lti *sys = kiwi_test_model(golden_kiwi[k].file);
    kiwi_structure s = structure_of(sys);
    assert_int_equal(s.ctrb_rank, 9);
    assert_int_equal(s.obsv_rank, 9);
    assert_true(s.controllable && s.observable);
    assert_true(s.stabilizable && s.detectable);
    assert_int_equal(s.controllable, golden_kiwi[k].octave_isctrb);
    assert_int_equal(s.observable, golden_kiwi[k].octave_isobsv);
    kiwi_lti_free(sys);
  }
}

/* Why the staircase is needed: the singular values of [B AB ... A^8 B]
 * span more than 1/eps, so its numerical rank (MATLAB's rule: sigma >
 * max(size) eps sigma_max) falls short of 9. */
static void naive_rank_is_wrong(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model("params/ethon.csv");
  double *Q = malloc(9 * 27 * sizeof(double));
  double sigma[9], superb[9];
  assert_non_null(Q);
  assert_int_equal(kiwi_lti_ctrb_matrix(sys, Q, 9 * 27, NULL), KIWI_OK);
  /* block 0 is B, block 1 is AB: spot-check the layout */
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  assert_close(Q[6 * 27 + 0], B[6 * 3 + 0], 0);
  double ab = 0.0;
  for (int l = 0; l < 9; ++l) {
    ab += A[3 * 9 + l] * B[l * 3 + 0];
  }
  assert_close(Q[3 * 27 + 3 + 0], ab, 1e-15);
  assert_int_equal(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', 9, 27, Q, 27,
                                  sigma, NULL, 1, NULL, 1, superb),
                   0);
  size_t rank = 0;
  for (int k = 0; k < 9; ++k) {
    rank += sigma[k] > 27 * 2.220446049250313e-16 * sigma[0];
  }
  assert_true(rank < 9);
  free(Q);
  kiwi_lti_free(sys);
}

/* The observability matrix of a 2-state system, by hand. */
static void obsv_matrix_layout(void **state) {
  (void)state;
  const double A[4] = {1, 2, 3, 4}, B[2] = {1, 0}, C[2] = {1, 1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  double O[4], Q[4];
  assert_int_equal(kiwi_lti_obsv_matrix(sys, O, 4, NULL), KIWI_OK);
  const double expected_O[4] = {1, 1, 4, 6}; /* [C; CA] */
  assert_memory_equal(O, expected_O, sizeof O);
  assert_int_equal(kiwi_lti_ctrb_matrix(sys, Q, 4, NULL), KIWI_OK);
  const double expected_Q[4] = {1, 1, 0, 3}; /* [B AB] */
  assert_memory_equal(Q, expected_Q, sizeof Q);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_ctrb_matrix(sys, Q, 3, &err), KIWI_ESIZE);
  assert_message_has(err.message,
                     "kiwi_lti_ctrb_matrix: dst holds 3 doubles, 4 needed");
  assert_int_equal(kiwi_lti_ctrb_matrix(sys, NULL, 0, &err), 4);
  assert_int_equal(kiwi_lti_obsv_matrix(sys, NULL, 0, &err), 4);
  kiwi_lti_free(sys);
}

/* diag(-1, -2, lambda) with the third state unreachable and unseen. */
static void deficient_systems(void **state) {
  (void)state;
  const double lambdas[2] = {3.0, -3.0};
  for (int k = 0; k < 2; ++k) {
    const double A[9] = {-1, 0, 0, 0, -2, 0, 0, 0, lambdas[k]};
    const double B[3] = {1, 1, 0};
    const double C[3] = {1, 1, 0};
    kiwi_lti *sys = NULL;
    assert_int_equal(kiwi_lti_create(&sys, 3, 1, 1, 0.0, A, B, C, NULL, NULL),
                     KIWI_OK);
    kiwi_structure s = structure_of(sys);
    assert_int_equal(s.ctrb_rank, 2);
    assert_int_equal(s.obsv_rank, 2);
    assert_false(s.controllable);
    assert_false(s.observable);
    assert_int_equal(s.stabilizable, lambdas[k] < 0.0);
    assert_int_equal(s.detectable, lambdas[k] < 0.0);
    kiwi_lti_free(sys);
  }
  /* the same for a discrete system: the unreachable mode at 0.5 is stable,
   * at 1 (an uncontrollable integrator) it is not */
  const double modes[2] = {0.5, 1.0};
  for (int k = 0; k < 2; ++k) {
    const double A[4] = {0.2, 0, 0, modes[k]}, B[2] = {1, 0}, C[2] = {1, 0};
    kiwi_lti *sys = NULL;
    assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.1, A, B, C, NULL, NULL),
                     KIWI_OK);
    kiwi_structure s = structure_of(sys);
    assert_int_equal(s.ctrb_rank, 1);
    assert_int_equal(s.stabilizable, k == 0);
    assert_int_equal(s.detectable, k == 0);
    kiwi_lti_free(sys);
  }
}

/* SLICOT's AB08ND example: Octave's isctrb and isobsv agree with ours. */
static void ab08nd_example_matches_octave(void **state) {
  (void)state;
  const double A[36] = {1, 0, 0, 0,  0, 0, 0, 1, 0, 0, 0,  0, 0, 0, 3, 0, 0, 0,
                        0, 0, 0, -4, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 3};
  const double B[12] = {0, -1, -1, 0, 1, -1, 0, 0, 0, 1, -1, -1};
  const double C[18] = {1, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 0, 0, 1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 6, 2, 3, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_structure s = structure_of(sys);
  assert_int_equal(s.controllable, octave_ab08nd_isctrb);
  assert_int_equal(s.observable, octave_ab08nd_isobsv);
  /* the mode at -4 has b = 0: uncontrollable, stable; the unstable modes
   * are all reachable, so the pair is still stabilizable */
  assert_true(s.ctrb_rank < 6);
  kiwi_lti_free(sys);
}

static void tolerance_is_settable(void **state) {
  (void)state;
  /* a nearly uncontrollable mode: b = (1, 1e-10) */
  const double A[4] = {-1, 0, 0, -2}, B[2] = {1, 1e-10}, C[2] = {1, 1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_analysis_options loose = KIWI_ANALYSIS_OPTIONS_INIT;
  loose.rank_tol = 1e-6;
  loose.balance = 0;
  kiwi_structure s = KIWI_STRUCTURE_INIT;
  assert_int_equal(kiwi_lti_structure(sys, &loose, &s, NULL), KIWI_OK);
  assert_int_equal(s.ctrb_rank, 1);
  /* the default (1e-10 of ||A||) cannot tell the second mode's 1e-10
   * from zero; a stricter tolerance can */
  kiwi_analysis_options strict;
  kiwi_analysis_options_init(&strict, KIWI_ANALYSIS_OPTIONS_VERSION);
  strict.balance = 0;
  assert_int_equal(kiwi_lti_structure(sys, &strict, &s, NULL), KIWI_OK);
  assert_int_equal(s.ctrb_rank, 1);
  strict.rank_tol = 1e-14;
  assert_int_equal(kiwi_lti_structure(sys, &strict, &s, NULL), KIWI_OK);
  assert_int_equal(s.ctrb_rank, 2);
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_analysis_options bad = KIWI_ANALYSIS_OPTIONS_INIT;
  bad.version = 99;
  assert_int_equal(kiwi_lti_structure(sys, &bad, &s, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_analysis_options version 99");
  bad = strict;
  bad.rank_tol = (double)NAN;
  assert_int_equal(kiwi_lti_structure(sys, &bad, &s, &err), KIWI_EARG);
  assert_message_has(err.message, "options->rank_tol = nan");
  assert_int_equal(kiwi_lti_structure(NULL, NULL, &s, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_structure(sys, NULL, NULL, &err), KIWI_EARG);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(kiwi_is_controllable_and_observable),
      cmocka_unit_test(naive_rank_is_wrong),
      cmocka_unit_test(obsv_matrix_layout),
      cmocka_unit_test(deficient_systems),
      cmocka_unit_test(ab08nd_example_matches_octave),
      cmocka_unit_test(tolerance_is_settable),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
