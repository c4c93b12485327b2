/*
 * What the designs of kiwi/design.h share (design_internal.h): the checks
 * of weights and covariances, the conditions for a stabilising solution,
 * the names of the Kalman forms.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "design/design_internal.h"
#include "kiwi/analysis.h"
#include "kiwi/design.h"

const char *kiwi_kalman_form_name(kiwi_kalman_form form) {
  switch (form) {
  case KIWI_KALMAN_PREDICTOR:
    return "predictor";
  case KIWI_KALMAN_FILTER:
    return "filter";
  }
  return "unknown";
}

int kiwi__check_finite_matrix(const double *M, size_t rows, size_t cols,
                              const char *name, const char *who,
                              kiwi_error *err) {
  for (size_t k = 0; M != NULL && k < rows * cols; ++k) {
    if (!isfinite(M[k])) {
      return kiwi__fail(err, KIWI_EARG, "%s: %s[%zu][%zu] = %g is not finite",
                        who, name, k / cols, k % cols, M[k]);
    }
  }
  return KIWI_OK;
}

/* KIWI_EARG when the square M is not symmetric to rounding. */
static int kiwi__check_symmetric(const double *M, size_t n, const char *name,
                                 const char *who, kiwi_error *err) {
  double largest = 0.0;
  for (size_t k = 0; k < n * n; ++k) {
    largest = fmax(largest, fabs(M[k]));
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (fabs(M[i * n + j] - M[j * n + i]) > 64.0 * DBL_EPSILON * largest) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: %s is not symmetric: %s[%zu][%zu] = %.17g, "
                          "%s[%zu][%zu] = %.17g",
                          who, name, name, i, j, M[i * n + j], name, j, i,
                          M[j * n + i]);
      }
    }
  }
  return KIWI_OK;
}

/* The smallest eigenvalue of the symmetric n x n M, and the largest
 * magnitude, by LAPACK dsyev. */
static int kiwi__symmetric_range(const double *M, size_t n, double *lowest,
                                 double *largest, const char *who,
                                 kiwi_error *err) {
  double *a = malloc((n * n + n + 1) * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *w = a + n * n;
  memcpy(a, M, n * n * sizeof(double));
  lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', (lapack_int)n, a,
                                  (lapack_int)n, w);
  *lowest = n > 0 ? w[0] : 0.0;
  *largest = n > 0 ? fmax(fabs(w[0]), fabs(w[n - 1])) : 0.0;
  free(a);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the symmetric eigensolver (LAPACK dsyev) did not "
                      "converge (info = %d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

int kiwi__check_weights(size_t n, size_t m, const double *Q, const double *R,
                        const double *N, const char *const names[3],
                        const char *who, kiwi_error *err) {
  if (Q == NULL || R == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      Q == NULL ? names[0] : names[1]);
  }
  int status = kiwi__check_finite_matrix(Q, n, n, names[0], who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_finite_matrix(R, m, m, names[1], who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_finite_matrix(N, n, m, names[2], who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_symmetric(Q, n, names[0], who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_symmetric(R, m, names[1], who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  /* R positive definite: its Cholesky factor exists */
  double *r = malloc((m * m + 1) * sizeof(double));
  if (r == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  memcpy(r, R, m * m * sizeof(double));
  lapack_int info =
      LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', (lapack_int)m, r, (lapack_int)m);
  free(r);
  if (info != 0) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is not positive definite", who,
                      names[1]);
  }
  /* Q, then [Q N; N' R], positive semidefinite to rounding */
  double lowest = 0.0, largest = 0.0;
  status = kiwi__symmetric_range(Q, n, &lowest, &largest, who, err);
  if (status == KIWI_OK && lowest < -64.0 * (double)n * DBL_EPSILON * largest) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: %s is not positive semidefinite (eigenvalue %g)",
                      who, names[0], lowest);
  }
  if (status != KIWI_OK || N == NULL) {
    return status;
  }
  size_t k = n + m;
  double *block = malloc((k * k + 1) * sizeof(double));
  if (block == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  for (size_t i = 0; i < k; ++i) {
    for (size_t j = 0; j < k; ++j) {
      block[i * k + j] = i < n && j < n ? Q[i * n + j]
                         : i < n        ? N[i * m + (j - n)]
                         : j < n        ? N[j * m + (i - n)]
                                        : R[(i - n) * m + (j - n)];
    }
  }
  status = kiwi__symmetric_range(block, k, &lowest, &largest, who, err);
  free(block);
  if (status == KIWI_OK && lowest < -64.0 * (double)k * DBL_EPSILON * largest) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: [%s %s; %s' %s] is not positive semidefinite "
                      "(eigenvalue %g)",
                      who, names[0], names[2], names[2], names[1], lowest);
  }
  return status;
}

/* With a cross weight N: A~ = A - B R^-1 N' into At and Q~ = Q - N R^-1
 * N' into Qt (both holding A and Q on entry); X (m x n) and r (m x m)
 * workspace. */
static int kiwi__remove_cross_weight(size_t n, size_t m, const double *B,
                                     const double *R, const double *N,
                                     double *At, double *Qt, double *X,
                                     double *r, const char *who,
                                     kiwi_error *err) {
  memcpy(r, R, m * m * sizeof(double));
  for (size_t i = 0; i < m; ++i) {
    for (size_t j = 0; j < n; ++j) {
      X[i * n + j] = N[j * m + i];
    }
  }
  lapack_int info =
      LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', (lapack_int)m, (lapack_int)n, r,
                    (lapack_int)m, X, (lapack_int)n);
  if (info != 0) {
    return kiwi__fail(err, KIWI_EARG, "%s: R is not positive definite", who);
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double bx = 0.0, nx = 0.0;
      for (size_t l = 0; l < m; ++l) {
        bx += B[i * m + l] * X[l * n + j];
        nx += N[i * m + l] * X[l * n + j];
      }
      At[i * n + j] -= bx;
      Qt[i * n + j] -= nx;
    }
  }
  return KIWI_OK;
}

int kiwi__check_stabilisable(size_t n, size_t m, double ts, const double *A,
                             const double *B, const double *Q, const double *R,
                             const double *N, const char *names[2],
                             const char *who, kiwi_error *err) {
  /* A~ = A - B R^-1 N', Q~ = Q - N R^-1 N' = V diag(lambda) V', and the
   * weighted outputs C~ = diag(sqrt(lambda)) V' of the positive lambda */
  size_t doubles = 4 * n * n + 2 * n * m + m * m + n + 1;
  double *At = malloc(doubles * sizeof(double));
  if (At == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *Qt = At + n * n, *Ct = Qt + n * n, *X = Ct + n * n; /* X: R^-1 N' */
  double *r = X + m * n, *w = r + m * m, *V = w + n;
  memcpy(At, A, n * n * sizeof(double));
  memcpy(Qt, Q, n * n * sizeof(double));
  int status = N != NULL ? kiwi__remove_cross_weight(n, m, B, R, N, At, Qt, X,
                                                     r, who, err)
                         : KIWI_OK;
  size_t rows = 0;
  if (status == KIWI_OK) {
    memcpy(V, Qt, n * n * sizeof(double));
    lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', (lapack_int)n,
                                    V, (lapack_int)n, w);
    if (info != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: LAPACK dsyev did not converge (info = %d)", who,
                          (int)info);
    }
    /* an eigenvalue is dropped only when it is within dsyev's error bound
     * (n eps ||Q~||) of zero: a tiny positive weight is a weight
     * (diag(1e-14, 1) on an unstable mode makes it detectable; CAREX 2.6
     * with eps = 1e7 weights its unstable mode by 1e-7 of ||Q|| = 1e7) */
    double largest = n > 0 ? fmax(fabs(w[0]), fabs(w[n - 1])) : 0.0;
    for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
      if (w[k] > (double)n * DBL_EPSILON * largest && w[k] > 0.0) {
        for (size_t j = 0; j < n; ++j) { /* column k of V, scaled */
          Ct[rows * n + j] = sqrt(w[k]) * V[j * n + k];
        }
        ++rows;
      }
    }
  }
  if (status == KIWI_OK && rows == 0) { /* nothing weighted: one zero row */
    memset(Ct, 0, n * sizeof(double));
    rows = 1;
  }
  kiwi_lti *weighted = NULL;
  if (status == KIWI_OK) {
    status = kiwi_lti_create(&weighted, n, m, rows, ts, At, B, Ct, NULL, err);
  }
  kiwi_structure structure = KIWI_STRUCTURE_INIT;
  if (status == KIWI_OK) {
    status = kiwi_lti_structure(weighted, NULL, &structure, err);
  }
  kiwi_lti_free(weighted);
  free(At);
  if (status == KIWI_OK && !structure.stabilizable) {
    status = kiwi__fail(err, KIWI_EARG, "%s: no stabilising solution: %s", who,
                        names[0]);
  } else if (status == KIWI_OK && !structure.detectable) {
    status = kiwi__fail(err, KIWI_EARG, "%s: no stabilising solution: %s", who,
                        names[1]);
  }
  return status;
}

/* The outputs' capacities checked (K required, S and poles optional). */
int kiwi__check_design_outputs(size_t rows, size_t cols, size_t n,
                               const double *K, size_t k_capacity,
                               const char *k_name, const double *S,
                               size_t s_capacity, const char *s_name,
                               const double *poles, size_t poles_capacity,
                               const char *who, kiwi_error *err) {
  int status = kiwi__check_buffer(K, k_capacity, rows * cols, k_name, "doubles",
                                  who, err);
  if (status == KIWI_OK && S != NULL) {
    status =
        kiwi__check_buffer(S, s_capacity, n * n, s_name, "doubles", who, err);
  }
  if (status == KIWI_OK && poles != NULL) {
    status = kiwi__check_buffer(poles, poles_capacity, n, "poles",
                                "complex values", who, err);
  }
  return status;
}
