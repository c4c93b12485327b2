/*
 * Dense kernels (see dense.h).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "numeric/dense.h"

void kiwi__to_colmajor(const double *row_major, size_t rows, size_t cols,
                       double *col_major, size_t ld) {
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      col_major[j * ld + i] = row_major[i * cols + j];
    }
  }
}

static int kiwi__compare_complex(const void *a, const void *b) {
  const double *x = a, *y = b;
  if (x[0] != y[0]) {
    return x[0] < y[0] ? -1 : 1;
  }
  return (x[1] > y[1]) - (x[1] < y[1]);
}

void kiwi__sort_complex(double *pairs, size_t count) {
  qsort(pairs, count, 2 * sizeof(double), kiwi__compare_complex);
}

int kiwi__eigenvalues(double *a, size_t order, size_t ld, double *pairs,
                      const char *who, kiwi_error *err) {
  if (order == 0) {
    return KIWI_OK;
  }
  double *wr = malloc(2 * order * sizeof(double));
  if (wr == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *wi = wr + order;
  lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)order,
                                  a, (lapack_int)ld, wr, wi, NULL, 1, NULL, 1);
  if (info == 0) {
    for (size_t k = 0; k < order; ++k) {
      pairs[2 * k] = wr[k];
      pairs[2 * k + 1] = wi[k];
    }
    kiwi__sort_complex(pairs, order);
  }
  free(wr);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the QR algorithm (LAPACK dgeev) did not converge "
                      "(info = %d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

void kiwi__poly_from_roots(const double *roots, size_t count, double scale,
                           double *coefficients, double *work) {
  work[0] = 1.0;
  work[1] = 0.0;
  for (size_t k = 0; k < count; ++k) { /* multiply by (s - r_k) */
    double rr = roots[2 * k], ri = roots[2 * k + 1];
    work[2 * (k + 1)] = 0.0;
    work[2 * (k + 1) + 1] = 0.0;
    for (size_t c = k + 1; c >= 1; --c) { /* c_new[c] = c[c] - r c[c-1] */
      double pr = work[2 * (c - 1)], pi = work[2 * (c - 1) + 1];
      work[2 * c] -= rr * pr - ri * pi;
      work[2 * c + 1] -= rr * pi + ri * pr;
    }
  }
  for (size_t c = 0; c <= count; ++c) {
    coefficients[c] = scale * work[2 * c];
  }
}

void kiwi__matmul(const double *X, const double *Z, double *Y, size_t r,
                  size_t k, size_t c) {
  for (size_t i = 0; i < r; ++i) {
    for (size_t j = 0; j < c; ++j) {
      Y[i * c + j] = 0.0;
    }
    for (size_t l = 0; l < k; ++l) {
      double x = X[i * k + l];
      if (x == 0.0) { /* the identity rows of the Kiwi C, for one */
        continue;
      }
      for (size_t j = 0; j < c; ++j) {
        Y[i * c + j] += x * Z[l * c + j];
      }
    }
  }
}

void kiwi__transpose(const double *X, size_t rows, size_t cols, double *Y) {
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      Y[j * rows + i] = X[i * cols + j];
    }
  }
}
