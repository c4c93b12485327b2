/*
 * Matrix logarithm by inverse scaling and squaring (see logm.h). Every
 * solve and inverse is LAPACK's; the Gauss-Legendre nodes and weights come
 * from the symmetric tridiagonal eigenproblem of Golub and Welsch (LAPACK
 * dstev).
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "numeric/dense.h"
#include "base/error.h"
#include "numeric/logm.h"

#define KIWI__LOG_NODES 8 /* Pade degree: error ~ 1e-17 for |X| <= 0.25 */

static double kiwi__norm1_minus_identity(const double *X, size_t n) {
  double best = 0.0;
  for (size_t j = 0; j < n; ++j) {
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      sum += fabs(X[i * n + j] - (i == j ? 1.0 : 0.0));
    }
    best = fmax(best, sum);
  }
  return best;
}

/* X^-1 into Y (row-major; X preserved) */
static int kiwi__inverse(const double *X, size_t n, double *Y, double *work,
                         lapack_int *piv) {
  memcpy(work, X, n * n * sizeof(double));
  for (size_t k = 0; k < n * n; ++k) {
    Y[k] = (k % (n + 1) == 0) ? 1.0 : 0.0;
  }
  return (int)LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)n,
                            work, (lapack_int)n, piv, Y, (lapack_int)n);
}

int kiwi__logm(const double *M, size_t n, double *L, const char *who,
               kiwi_error *err) {
  size_t nn = n * n;
  double *block =
      malloc((7 * nn + 4 * n + 2 * KIWI__LOG_NODES * KIWI__LOG_NODES) *
             sizeof(double));
  lapack_int *piv = malloc(n * sizeof(lapack_int));
  if (block == NULL || piv == NULL) {
    free(block);
    free(piv);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *X = block, *Y = X + nn, *Z = Y + nn, *T = Z + nn, *W = T + nn,
         *S = W + nn, *acc = S + nn, *wr = acc + nn, *wi = wr + n;
  int status = KIWI_OK;
  /* no real logarithm with an eigenvalue on (-inf, 0] */
  memcpy(X, M, nn * sizeof(double));
  if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)n, X, (lapack_int)n,
                    wr, wi, NULL, 1, NULL, 1) != 0) {
    status = kiwi__fail(err, KIWI_ENUMERIC, "%s: LAPACK dgeev failed", who);
  }
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    if (wr[k] <= 0.0 &&
        fabs(wi[k]) <= 64.0 * DBL_EPSILON * fmax(1.0, fabs(wr[k]))) {
      status = kiwi__fail(err, KIWI_ESINGULAR,
                          "%s: the matrix has the eigenvalue %g on the "
                          "non-positive real axis: it has no real logarithm",
                          who, wr[k]);
    }
  }
  /* square roots: M_0 = Y_0 = X; M <- (I + (M + M^-1)/2)/2,
   * Y <- Y (I + M^-1)/2; Y -> X^(1/2), M -> I */
  memcpy(X, M, nn * sizeof(double));
  int roots = 0;
  while (status == KIWI_OK && kiwi__norm1_minus_identity(X, n) > 0.25) {
    if (++roots > 60) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: the square roots did not approach I", who);
      break;
    }
    memcpy(Y, X, nn * sizeof(double)); /* Y: the iterate towards the root */
    memcpy(Z, X, nn * sizeof(double)); /* Z: the product M_k -> I */
    for (int it = 0; status == KIWI_OK && it < 100; ++it) {
      if (kiwi__inverse(Z, n, T, W, piv) != 0) {
        status = kiwi__fail(err, KIWI_ENUMERIC,
                            "%s: a square-root iterate is singular", who);
        break;
      }
      for (size_t k = 0; k < nn; ++k) { /* S = (I + Z^-1)/2 */
        S[k] = 0.5 * (T[k] + ((k % (n + 1) == 0) ? 1.0 : 0.0));
      }
      kiwi__matmul(Y, S, W, n, n, n);
      memcpy(Y, W, nn * sizeof(double));
      for (size_t k = 0; k < nn; ++k) {
        Z[k] = 0.5 * (0.5 * (Z[k] + T[k]) + ((k % (n + 1) == 0) ? 1.0 : 0.0));
      }
      if (kiwi__norm1_minus_identity(Z, n) <= 16.0 * (double)n * DBL_EPSILON) {
        break;
      }
    }
    memcpy(X, Y, nn * sizeof(double));
  }
  /* log(I + E), E = X - I: sum_j w_j E (I + x_j E)^-1 over Gauss-Legendre
   * nodes x_j and weights w_j on [0, 1] */
  double d[KIWI__LOG_NODES], e[KIWI__LOG_NODES],
      v[KIWI__LOG_NODES * KIWI__LOG_NODES];
  if (status == KIWI_OK) {
    for (int k = 0; k < KIWI__LOG_NODES; ++k) {
      d[k] = 0.0;
      double j = k + 1;
      e[k] = j / sqrt(4.0 * j * j - 1.0);
    }
    if (LAPACKE_dstev(LAPACK_ROW_MAJOR, 'V', KIWI__LOG_NODES, d, e, v,
                      KIWI__LOG_NODES) != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC, "%s: LAPACK dstev failed", who);
    }
  }
  for (size_t k = 0; status == KIWI_OK && k < nn; ++k) {
    acc[k] = 0.0;
    X[k] -= (k % (n + 1) == 0) ? 1.0 : 0.0; /* X = E */
  }
  for (int j = 0; status == KIWI_OK && j < KIWI__LOG_NODES; ++j) {
    double node = 0.5 * (d[j] + 1.0);
    double weight = v[j] * v[j]; /* 2 v_0j^2 on [-1, 1], halved */
    /* (I + x E) Q = E, so Q = (I + x E)^-1 E = E (I + x E)^-1 */
    for (size_t k = 0; k < nn; ++k) {
      W[k] = node * X[k] + ((k % (n + 1) == 0) ? 1.0 : 0.0);
      T[k] = X[k];
    }
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)n, W,
                      (lapack_int)n, piv, T, (lapack_int)n) != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: a logarithm term is singular", who);
      break;
    }
    for (size_t k = 0; k < nn; ++k) {
      acc[k] += weight * T[k];
    }
  }
  if (status == KIWI_OK) {
    double scale = ldexp(1.0, roots);
    for (size_t k = 0; k < nn; ++k) {
      L[k] = scale * acc[k];
    }
  }
  free(block);
  free(piv);
  return status;
}
