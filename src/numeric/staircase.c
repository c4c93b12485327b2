/*
 * Orthogonal staircase reductions with scale-relative rank decisions (see
 * staircase.h), and the multiplicity of an eigenvalue by deflation.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "numeric/slicot.h"
#include "numeric/staircase.h"

double kiwi__frobenius(const double *a, size_t rows, size_t cols, size_t ld) {
  if (rows == 0 || cols == 0) {
    return 0.0;
  }
  return LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', (lapack_int)rows,
                        (lapack_int)cols, a, (lapack_int)ld);
}

/* Singular values of the rows x cols block at `block` (leading dimension
 * ld) into s, and the leading left singular vectors into u (rows x
 * min(rows, cols), leading dimension rows); `copy` holds rows * cols. */
static int kiwi__block_svd(const double *block, size_t rows, size_t cols,
                           size_t ld, double *copy, double *s, double *u,
                           double *superb, const char *who, kiwi_error *err) {
  for (size_t j = 0; j < cols; ++j) {
    memcpy(copy + j * rows, block + j * ld, rows * sizeof(double));
  }
  lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'S', 'N', (lapack_int)rows,
                                   (lapack_int)cols, copy, (lapack_int)rows, s,
                                   u, (lapack_int)rows, NULL, 1, superb);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the SVD of a staircase block (LAPACK dgesvd) did "
                      "not converge (info = %d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

int kiwi__staircase(size_t n, size_t m, size_t p, double *a, size_t lda,
                    double *b, size_t ldb, double *c, size_t ldc,
                    const kiwi__rank_scale *scale, size_t *ncont,
                    const char *who, kiwi_error *err) {
  *ncont = 0;
  if (n == 0 || m == 0) {
    return KIWI_OK;
  }
  size_t widest = m > n ? m : n;
  double *work =
      malloc((n * widest + n * widest + 2 * widest + n) * sizeof(double));
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *copy = work, *u = copy + n * widest, *s = u + n * widest,
         *superb = s + widest, *tau = superb + widest;
  int status = KIWI_OK;
  size_t k = 0, first_col = 0, cols = m;
  while (status == KIWI_OK && k < n) {
    size_t rows = n - k;
    double *block = k == 0 ? b : a + first_col * lda + k;
    size_t ld = k == 0 ? ldb : lda;
    status =
        kiwi__block_svd(block, rows, cols, ld, copy, s, u, superb, who, err);
    if (status != KIWI_OK) {
      break;
    }
    double threshold = scale->tol * (k == 0 ? scale->first : scale->later);
    size_t rank = 0, count = rows < cols ? rows : cols;
    while (rank < count && s[rank] > threshold) {
      ++rank;
    }
    if (rank > 0) {
      /* Q: Householder reflections whose first `rank` columns span the
       * leading left singular vectors; applied as Q^T (.) Q */
      lapack_int fr = (lapack_int)rows, fk = (lapack_int)rank;
      lapack_int info = LAPACKE_dgeqrf(LAPACK_COL_MAJOR, fr, fk, u, fr, tau);
      if (info == 0) {
        info = LAPACKE_dormqr(LAPACK_COL_MAJOR, 'L', 'T', fr,
                              (lapack_int)(n - first_col), fk, u, fr, tau,
                              a + first_col * lda + k, (lapack_int)lda);
      }
      if (info == 0 && k == 0) {
        info = LAPACKE_dormqr(LAPACK_COL_MAJOR, 'L', 'T', fr, (lapack_int)m, fk,
                              u, fr, tau, b, (lapack_int)ldb);
      }
      if (info == 0) {
        info = LAPACKE_dormqr(LAPACK_COL_MAJOR, 'R', 'N', (lapack_int)n, fr, fk,
                              u, fr, tau, a + k * lda, (lapack_int)lda);
      }
      if (info == 0 && p > 0) {
        info = LAPACKE_dormqr(LAPACK_COL_MAJOR, 'R', 'N', (lapack_int)p, fr, fk,
                              u, fr, tau, c + k * ldc, (lapack_int)ldc);
      }
      if (info != 0) {
        status =
            kiwi__fail(err, KIWI_ENUMERIC, "%s: LAPACK dgeqrf/dormqr info = %d",
                       who, (int)info);
        break;
      }
    }
    /* what the rank decision called noise becomes an exact zero */
    for (size_t j = 0; j < cols; ++j) {
      for (size_t i = rank; i < rows; ++i) {
        block[j * ld + i] = 0.0;
      }
    }
    if (rank == 0) {
      break;
    }
    first_col = k;
    cols = rank;
    k += rank;
  }
  free(work);
  *ncont = k;
  return status;
}

/* dst (cols x rows, leading dimension ldd) = src^T for the column-major
 * rows x cols block src (leading dimension lds). */
static void kiwi__transpose_block(const double *src, size_t lds, size_t rows,
                                  size_t cols, double *dst, size_t ldd) {
  for (size_t j = 0; j < cols; ++j) {
    for (size_t i = 0; i < rows; ++i) {
      dst[i * ldd + j] = src[j * lds + i];
    }
  }
}

int kiwi__minimal_realisation(size_t n, size_t m, size_t p, double *a,
                              double *b, double *c, double tol, size_t *order,
                              const char *who, kiwi_error *err) {
  kiwi__rank_scale ctrb = {tol, kiwi__frobenius(b, n, m, n),
                           kiwi__frobenius(a, n, n, n)};
  kiwi__rank_scale obsv = {tol, kiwi__frobenius(c, p, n, p), ctrb.later};
  size_t nc = 0, no = 0;
  *order = 0;
  int status = kiwi__staircase(n, m, p, a, n, b, n, c, p, &ctrb, &nc, who, err);
  if (status != KIWI_OK || nc == 0) {
    return status;
  }
  /* the dual of the controllable part: (Ac^T, Cc^T, Bc^T) */
  double *dual = malloc((nc * nc + nc * p + m * nc) * sizeof(double));
  if (dual == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *at = dual, *ct = at + nc * nc, *bt = ct + nc * p;
  kiwi__transpose_block(a, n, nc, nc, at, nc);
  kiwi__transpose_block(c, p, p, nc, ct, nc);
  kiwi__transpose_block(b, n, nc, m, bt, m);
  status =
      kiwi__staircase(nc, p, m, at, nc, ct, nc, bt, m, &obsv, &no, who, err);
  if (status == KIWI_OK) { /* back from the dual, its leading part */
    kiwi__transpose_block(at, nc, no, no, a, n);
    kiwi__transpose_block(bt, m, m, no, b, n);
    kiwi__transpose_block(ct, nc, no, p, c, p);
    *order = no;
  }
  free(dual);
  return status;
}

/* out (r x r) = v^T mat v, column-major, with
 * v the n x r leading columns of `basis` (leading dimension n). */
static void kiwi__project(const double *mat, size_t n, const double *basis,
                          size_t r, double *tmp, double *out) {
  const char none = 'N', trans = 'T';
  const double one = 1.0, zero = 0.0;
  kiwi__fint fn = (kiwi__fint)n, fr = (kiwi__fint)r;
  dgemm_(&none, &none, &fn, &fr, &fn, &one, mat, &fn, basis, &fn, &zero, tmp,
         &fn, 1, 1);
  dgemm_(&trans, &none, &fr, &fr, &fn, &one, basis, &fn, tmp, &fn, &zero, out,
         &fr, 1, 1);
}

int kiwi__eigen_multiplicity(double *a, size_t n, double shift,
                             double threshold, size_t *multiplicity,
                             const char *who, kiwi_error *err) {
  *multiplicity = 0;
  if (n == 0) {
    return KIWI_OK;
  }
  double *work = malloc((4 * n * n + 2 * n) * sizeof(double));
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *copy = work, *vt = copy + n * n, *v = vt + n * n, *tmp = v + n * n,
         *s = tmp + n * n, *superb = s + n;
  for (size_t k = 0; k < n; ++k) {
    a[k * n + k] -= shift;
  }
  int status = KIWI_OK;
  size_t size = n, found = 0;
  while (size > 0) {
    memcpy(copy, a, size * size * sizeof(double));
    lapack_int info = LAPACKE_dgesvd(
        LAPACK_COL_MAJOR, 'N', 'A', (lapack_int)size, (lapack_int)size, copy,
        (lapack_int)size, s, NULL, 1, vt, (lapack_int)size, superb);
    if (info != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: the SVD (LAPACK dgesvd) did not converge "
                          "(info = %d)",
                          who, (int)info);
      break;
    }
    size_t rank = 0;
    while (rank < size && s[rank] > threshold) {
      ++rank;
    }
    if (rank == size) {
      break;
    }
    found += size - rank;
    /* the range directions: the first `rank` right singular vectors; the
     * null ones, deflated, carry size - rank eigenvalues at the shift */
    for (size_t j = 0; j < rank; ++j) {
      for (size_t i = 0; i < size; ++i) {
        v[j * size + i] = vt[i * size + j];
      }
    }
    if (rank > 0) {
      kiwi__project(a, size, v, rank, tmp, copy);
      memcpy(a, copy, rank * rank * sizeof(double));
    }
    size = rank;
  }
  free(work);
  *multiplicity = found;
  return status;
}
