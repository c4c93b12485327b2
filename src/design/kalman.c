/*
 * kiwi_lti_kalman: the estimator Riccati equation is the regulator one of
 * the dual system (A', C', G Qn G', Rn, G Nn): its solution is P and its
 * gain the transpose of the predictor gain.
 */
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "design/design_internal.h"
#include "numeric/dense.h"

/* The filter gain P C' (C P C' + Rn)^-1 (n x p) into L. */
static int kiwi__filter_gain(size_t n, size_t p, const double *C,
                             const double *P, const double *Rn, double *L,
                             const char *who, kiwi_error *err) {
  double *CP = malloc((2 * p * n + p * p + 1) * sizeof(double));
  if (CP == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  double *Ct = CP + p * n, *H = Ct + n * p;
  kiwi__matmul(C, P, CP, p, n, n); /* C P (= (P C')') */
  kiwi__transpose(C, p, n, Ct);
  kiwi__matmul(CP, Ct, H, p, n, p);
  for (size_t k = 0; k < p * p; ++k) {
    H[k] += Rn[k];
  }
  /* H L' = C P */
  lapack_int info =
      LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', (lapack_int)p, (lapack_int)n, H,
                    (lapack_int)p, CP, (lapack_int)n);
  if (info == 0) {
    kiwi__transpose(CP, p, n, L);
  }
  free(CP);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: C P C' + Rn is not positive definite (LAPACK "
                      "dposv info = %d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

/* The options of kiwi_lti_kalman (NULL: the defaults), checked: G and g
 * (G NULL: B with g = m) and the form. */
static int kiwi__kalman_options(const kiwi_lti *sys,
                                const kiwi_kalman_options *options,
                                const double **G, size_t *g,
                                kiwi_kalman_form *form, const char *who,
                                kiwi_error *err) {
  static const kiwi_kalman_options defaults = KIWI_KALMAN_OPTIONS_INIT;
  if (options == NULL) {
    options = &defaults;
  } else {
    int checked =
        kiwi__check_version(options->version, KIWI_KALMAN_OPTIONS_VERSION,
                            "kiwi_kalman_options", who, err);
    if (checked != KIWI_OK) {
      return checked;
    }
  }
  *G = options->G;
  *g = options->g;
  *form = options->form;
  if (*form != KIWI_KALMAN_PREDICTOR && *form != KIWI_KALMAN_FILTER) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: options->form = %d: KIWI_KALMAN_PREDICTOR or "
                      "KIWI_KALMAN_FILTER",
                      who, (int)*form);
  }
  if (*G == NULL) {
    *G = kiwi_lti_data(sys, KIWI_LTI_B);
    *g = kiwi_lti_input_count(sys);
  }
  if (*g == 0) {
    return kiwi__fail(err, KIWI_EARG, "%s: options->g = 0: no process noise",
                      who);
  }
  return KIWI_OK;
}

/* The rest of kiwi_lti_kalman's arguments: the report's version, the
 * output buffers, G and the covariances. */
static int kiwi__kalman_check(const kiwi_lti *sys, const double *G, size_t g,
                              const double *Qn, const double *Rn,
                              const double *Nn, const double *L,
                              size_t l_capacity, const double *P,
                              size_t p_capacity, const double *poles,
                              size_t poles_capacity,
                              const kiwi_riccati_report *report,
                              const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), p = kiwi_lti_output_count(sys);
  if (report != NULL) {
    int status =
        kiwi__check_version(report->version, KIWI_RICCATI_REPORT_VERSION,
                            "kiwi_riccati_report", who, err);
    if (status != KIWI_OK) {
      return status;
    }
  }
  static const char *const covariances[3] = {"Qn", "Rn", "Nn"};
  int status =
      kiwi__check_design_outputs(n, p, n, L, l_capacity, "L", P, p_capacity,
                                 "P", poles, poles_capacity, who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_finite_matrix(G, n, g, "G", who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_weights(g, p, Qn, Rn, Nn, covariances, who, err);
  }
  return status;
}

/* The dual regulator problem's weights: G Qn G' (n x n) into GQG, and G Nn
 * (n x p) into GN when Nn is given; GQ (n x g) is workspace. */
static void kiwi__kalman_weights(const double *G, size_t n, size_t g, size_t p,
                                 const double *Qn, const double *Nn, double *GQ,
                                 double *GQG, double *GN) {
  kiwi__matmul(G, Qn, GQ, n, g, g);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double sum = 0.0;
      for (size_t l = 0; l < g; ++l) {
        sum += GQ[i * g + l] * G[j * g + l];
      }
      GQG[i * n + j] = sum;
    }
  }
  if (Nn != NULL) {
    kiwi__matmul(G, Nn, GN, n, g, p);
  }
}

int kiwi_lti_kalman(const kiwi_lti *sys, const double *Qn, const double *Rn,
                    const double *Nn, const kiwi_kalman_options *options,
                    double *L, size_t l_capacity, double *P, size_t p_capacity,
                    double *poles, size_t poles_capacity,
                    kiwi_riccati_report *report, kiwi_error *err) {
  const char *who = "kiwi_lti_kalman";
  KIWI__REQUIRE(sys, who, err);
  const double *G = NULL;
  size_t g = 0;
  kiwi_kalman_form form = KIWI_KALMAN_PREDICTOR;
  int status = kiwi__kalman_options(sys, options, &G, &g, &form, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = kiwi_lti_state_count(sys), p = kiwi_lti_output_count(sys);
  if (KIWI__IS_SIZE_QUERY(L, l_capacity)) {
    return kiwi__size_answer(n * p, 0, who, err);
  }
  if (n == 0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system has no states: nothing to estimate", who);
  }
  status =
      kiwi__kalman_check(sys, G, g, Qn, Rn, Nn, L, l_capacity, P, p_capacity,
                         poles, poles_capacity, report, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  /* the dual regulator problem */
  size_t doubles = 4 * n * n + 2 * n * p + g * n + p * n + 1;
  double *At = malloc(doubles * sizeof(double));
  if (At == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *Ct = At + n * n, *GQG = Ct + n * p, *GN = GQG + n * n;
  double *X = GN + n * p, *Kd = X + n * n, *GQ = Kd + p * n;
  kiwi__transpose(kiwi_lti_data(sys, KIWI_LTI_A), n, n, At);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  kiwi__transpose(C, p, n, Ct);
  kiwi__kalman_weights(G, n, g, p, Qn, Nn, GQ, GQG, GN);
  static const char *conditions[2] = {
      "(C, A) is not detectable: a mode no output sees is unstable",
      "a mode the process noise does not excite (A, G Qn^1/2) is unstable "
      "or on the stability boundary"};
  status = kiwi__lqr_matrices(n, p, kiwi_lti_ts(sys), At, Ct, GQG, Rn,
                              Nn != NULL ? GN : NULL, conditions, Kd, X, poles,
                              report, who, err);
  if (status == KIWI_OK && form == KIWI_KALMAN_FILTER &&
      kiwi_lti_ts(sys) > 0.0) {
    status = kiwi__filter_gain(n, p, C, X, Rn, L, who, err);
  } else if (status == KIWI_OK) {
    kiwi__transpose(Kd, p, n, L);
  }
  if (status == KIWI_OK && P != NULL) {
    memcpy(P, X, n * n * sizeof(double));
  }
  free(At);
  return status;
}
