/*
 * Private: small dense-matrix kernels for every numerical layer: layout
 * conversion for Fortran, products, sorting of complex values, the
 * eigenvalues of a block, polynomials from roots.
 */
#ifndef KIWI_SRC_NUMERIC_DENSE_H
#define KIWI_SRC_NUMERIC_DENSE_H

#include <stddef.h>

#include "kiwi/status.h"

/* Copies a rows x cols row-major matrix into column-major storage with
 * leading dimension ld >= rows. */
void kiwi__to_colmajor(const double *row_major, size_t rows, size_t cols,
                       double *col_major, size_t ld);

/* Sorts `count` complex values stored as (re, im) pairs: by real part, then
 * imaginary part. */
void kiwi__sort_complex(double *pairs, size_t count);

/* Eigenvalues of the leading `order` x `order` block of a column-major
 * matrix with leading dimension ld (destroyed), by LAPACK dgeev, as sorted
 * (re, im) pairs. */
int kiwi__eigenvalues(double *a, size_t order, size_t ld, double *pairs,
                      const char *who, kiwi_error *err);

/* The coefficients of scale * prod (s - r_k) over `count` complex roots
 * given as (re, im) pairs, highest power first, into count + 1 doubles;
 * work holds 2 (count + 1) doubles. The roots must come in conjugate pairs:
 * only the real parts of the coefficients are kept. */
void kiwi__poly_from_roots(const double *roots, size_t count, double scale,
                           double *coefficients, double *work);

/* Y = X' for a row-major X (rows x cols) into Y (cols x rows, row-major;
 * Y distinct from X). */
void kiwi__transpose(const double *X, size_t rows, size_t cols, double *Y);

/* Y = X Z for row-major X (r x k) and Z (k x c); Y distinct from both.
 * Zero entries of X are skipped (for finite Z the same result). */
void kiwi__matmul(const double *X, const double *Z, double *Y, size_t r,
                  size_t k, size_t c);

#endif /* KIWI_SRC_NUMERIC_DENSE_H */
