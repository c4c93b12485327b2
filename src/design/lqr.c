/*
 * kiwi_lti_lqr: the weights checked, the conditions for a stabilising
 * solution checked on the weighted system, then the Riccati equation of
 * the system's kind (design/riccati.c).
 */
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "design/design_internal.h"

int kiwi__lqr_matrices(size_t n, size_t m, double ts, const double *A,
                       const double *B, const double *Q, const double *R,
                       const double *N, const char *conditions[2], double *K,
                       double *S, double *poles, kiwi_riccati_report *report,
                       const char *who, kiwi_error *err) {
  static const char *const weights[3] = {"Q", "R", "N"};
  int status = kiwi__check_weights(n, m, Q, R, N, weights, who, err);
  if (status == KIWI_OK) {
    status =
        kiwi__check_stabilisable(n, m, ts, A, B, Q, R, N, conditions, who, err);
  }
  double *X = S;
  if (status == KIWI_OK && X == NULL) {
    X = malloc((n * n + 1) * sizeof(double));
    if (X == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
    }
  }
  if (status == KIWI_OK) {
    status =
        kiwi__riccati(ts > 0.0, n, m, A, B, Q, R, N, X, K, report, who, err);
  }
  if (status == KIWI_OK && poles != NULL) {
    status = kiwi__closed_loop_poles(n, m, A, B, K, poles, who, err);
  }
  if (X != S) {
    free(X);
  }
  return status;
}

int kiwi_lti_lqr(const kiwi_lti *sys, const double *Q, const double *R,
                 const double *N, double *K, size_t k_capacity, double *S,
                 size_t s_capacity, double *poles, size_t poles_capacity,
                 kiwi_riccati_report *report, kiwi_error *err) {
  const char *who = "kiwi_lti_lqr";
  KIWI__REQUIRE(sys, who, err);
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  if (KIWI__IS_SIZE_QUERY(K, k_capacity)) {
    return kiwi__size_answer(m * n, 0, who, err);
  }
  if (n == 0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system has no states: nothing to regulate", who);
  }
  if (report != NULL) {
    int status =
        kiwi__check_version(report->version, KIWI_RICCATI_REPORT_VERSION,
                            "kiwi_riccati_report", who, err);
    if (status != KIWI_OK) {
      return status;
    }
  }
  int status =
      kiwi__check_design_outputs(m, n, n, K, k_capacity, "K", S, s_capacity,
                                 "S", poles, poles_capacity, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  static const char *conditions[2] = {
      "(A, B) is not stabilisable: a mode no input reaches is unstable",
      "a mode the weights leave out (Q - N R^-1 N' on A - B R^-1 N') is "
      "unstable or on the stability boundary"};
  return kiwi__lqr_matrices(n, m, kiwi_lti_ts(sys),
                            kiwi_lti_data(sys, KIWI_LTI_A),
                            kiwi_lti_data(sys, KIWI_LTI_B), Q, R, N, conditions,
                            K, S, poles, report, who, err);
}
