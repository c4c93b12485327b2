/*
 * kiwi_lti_lqg: the observer-based controller of a state feedback and an
 * estimator gain, as a system from the plant's outputs to its inputs.
 */
#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "design/design_internal.h"
#include "numeric/dense.h"

/* Names: states "x_hat" of the plant's states, inputs the plant's outputs,
 * outputs the plant's inputs, with their units. */
static int kiwi__lqg_names(kiwi_lti *ctrl, const kiwi_lti *sys,
                           kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  int status = KIWI_OK;
  for (size_t i = 0; status == KIWI_OK && i < n; ++i) {
    char name[KIWI_LTI_MAX_NAME + 1];
    const char *base = kiwi_lti_name(sys, KIWI_LTI_STATE, i);
    int room = (int)KIWI_LTI_MAX_NAME - 4;
    (void)snprintf(name, sizeof name, "%.*s_hat", room, base);
    status = kiwi_lti_set_name(ctrl, KIWI_LTI_STATE, i, name,
                               kiwi_lti_unit(sys, KIWI_LTI_STATE, i), err);
  }
  for (size_t i = 0; status == KIWI_OK && i < p; ++i) {
    status = kiwi_lti_set_name(ctrl, KIWI_LTI_INPUT, i,
                               kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i),
                               kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, i), err);
  }
  for (size_t i = 0; status == KIWI_OK && i < m; ++i) {
    status = kiwi_lti_set_name(ctrl, KIWI_LTI_OUTPUT, i,
                               kiwi_lti_name(sys, KIWI_LTI_INPUT, i),
                               kiwi_lti_unit(sys, KIWI_LTI_INPUT, i), err);
  }
  return status;
}

/* The current estimator (filter form) of a discrete plant, into Ac, Bc,
 * Cc, Dc (see kiwi/design.h). work holds 3 n n + 2 n p + 2 m m + m n +
 * m p + n m doubles. */
/* Cc and Dc (m x n, m x p, holding the right-hand sides) times W^-1
 * (m x m, overwritten by its LU): one factorisation for both. */
static int kiwi__solve_two(size_t m, size_t n, size_t p, double *W, double *Cc,
                           double *Dc, const char *who, kiwi_error *err) {
  lapack_int *piv = malloc((m + 1) * sizeof(lapack_int));
  if (piv == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  /* one LU of W for both right-hand sides */
  lapack_int info = LAPACKE_dgetrf(LAPACK_ROW_MAJOR, (lapack_int)m,
                                   (lapack_int)m, W, (lapack_int)m, piv);
  if (info == 0) {
    info = LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)m, (lapack_int)n,
                          W, (lapack_int)m, piv, Cc, (lapack_int)n);
  }
  if (info == 0) {
    info = LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)m, (lapack_int)p,
                          W, (lapack_int)m, piv, Dc, (lapack_int)p);
  }
  free(piv);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "%s: I - K L D is singular: the current estimator has "
                      "an algebraic loop with no solution",
                      who);
  }
  return KIWI_OK;
}

static int kiwi__current_estimator(size_t n, size_t m, size_t p,
                                   const double *A, const double *B,
                                   const double *C, const double *D,
                                   const double *K, const double *M, double *Ac,
                                   double *Bc, double *Cc, double *Dc,
                                   double *work, const char *who,
                                   kiwi_error *err) {
  double *W = work, *KM = W + m * m, *IMC = KM + m * p, *KIMC = IMC + n * n;
  double *MD = KIMC + m * n, *X = MD + n * m, *Y = X + n * n;
  /* W = I - K M D, then the right-hand sides -K (I - M C) | -K M */
  kiwi__matmul(K, M, KM, m, n, p);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double sum = i == j ? 1.0 : 0.0;
      for (size_t l = 0; l < p; ++l) {
        sum -= M[i * p + l] * C[l * n + j];
      }
      IMC[i * n + j] = sum;
    }
  }
  kiwi__matmul(K, IMC, KIMC, m, n, n);
  kiwi__matmul(KM, D, W, m, p, m);
  for (size_t i = 0; i < m; ++i) {
    for (size_t j = 0; j < m; ++j) {
      W[i * m + j] = (i == j ? 1.0 : 0.0) - W[i * m + j];
    }
  }
  for (size_t k = 0; k < m * n; ++k) {
    Cc[k] = -KIMC[k];
  }
  for (size_t k = 0; k < m * p; ++k) {
    Dc[k] = -KM[k];
  }
  int status = kiwi__solve_two(m, n, p, W, Cc, Dc, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  /* x_hat = X x_bar + Y y with X = (I - M C) - M D Cc, Y = M - M D Dc */
  kiwi__matmul(M, D, MD, n, p, m);
  kiwi__matmul(MD, Cc, X, n, m, n);
  for (size_t k = 0; k < n * n; ++k) {
    X[k] = IMC[k] - X[k];
  }
  kiwi__matmul(MD, Dc, Y, n, m, p);
  for (size_t k = 0; k < n * p; ++k) {
    Y[k] = M[k] - Y[k];
  }
  /* Ac = A X + B Cc, Bc = A Y + B Dc */
  kiwi__matmul(A, X, Ac, n, n, n);
  kiwi__matmul(A, Y, Bc, n, n, p);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double sum = 0.0;
      for (size_t l = 0; l < m; ++l) {
        sum += B[i * m + l] * Cc[l * n + j];
      }
      Ac[i * n + j] += sum;
    }
    for (size_t j = 0; j < p; ++j) {
      double sum = 0.0;
      for (size_t l = 0; l < m; ++l) {
        sum += B[i * m + l] * Dc[l * p + j];
      }
      Bc[i * p + j] += sum;
    }
  }
  return KIWI_OK;
}

int kiwi_lti_lqg(kiwi_lti **out, const kiwi_lti *sys, const double *K,
                 const double *L, kiwi_kalman_form form, kiwi_error *err) {
  const char *who = "kiwi_lti_lqg";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(sys, who, err);
  KIWI__REQUIRE(K, who, err);
  KIWI__REQUIRE(L, who, err);
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  double ts = kiwi_lti_ts(sys);
  if (form != KIWI_KALMAN_PREDICTOR && form != KIWI_KALMAN_FILTER) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: form = %d: KIWI_KALMAN_PREDICTOR or "
                      "KIWI_KALMAN_FILTER",
                      who, (int)form);
  }
  int status = kiwi__check_finite_matrix(K, m, n, "K", who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_finite_matrix(L, n, p, "L", who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  size_t doubles = n * n + n * p + m * n + m * p + 3 * n * n + 2 * n * p +
                   2 * m * m + 2 * m * n + m * p + n * m + 1;
  double *Ac = calloc(doubles, sizeof(double));
  if (Ac == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *Bc = Ac + n * n, *Cc = Bc + n * p, *Dc = Cc + m * n;
  double *work = Dc + m * p;
  if (form == KIWI_KALMAN_FILTER && ts > 0.0) {
    status = kiwi__current_estimator(n, m, p, A, B, C, D, K, L, Ac, Bc, Cc, Dc,
                                     work, who, err);
  } else { /* x_hat' = (A - B K - L C + L D K) x_hat + L y, u = -K x_hat */
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        double sum = A[i * n + j];
        for (size_t l = 0; l < m; ++l) {
          sum -= B[i * m + l] * K[l * n + j];
        }
        for (size_t l = 0; l < p; ++l) {
          double dk = 0.0;
          for (size_t r = 0; r < m; ++r) {
            dk += D[l * m + r] * K[r * n + j];
          }
          sum -= L[i * p + l] * (C[l * n + j] - dk);
        }
        Ac[i * n + j] = sum;
      }
    }
    memcpy(Bc, L, n * p * sizeof(double));
    for (size_t k = 0; k < m * n; ++k) {
      Cc[k] = -K[k];
    }
  }
  kiwi_lti *ctrl = NULL;
  if (status == KIWI_OK) {
    status = kiwi_lti_create(&ctrl, n, p, m, ts, Ac, Bc, Cc, Dc, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__lqg_names(ctrl, sys, err);
  }
  free(Ac);
  if (status != KIWI_OK) {
    kiwi_lti_free(ctrl);
    return status;
  }
  *out = ctrl;
  return KIWI_OK;
}
