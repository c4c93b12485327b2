/*
 * Invariant zeros of (A, B, C, D), square or not: SLICOT AB08ND reduces the
 * system pencil [A - sI, B; C, D] by orthogonal transformations to a
 * regular pencil s BF - AF of order NU that has exactly the finite invariant
 * zeros as generalized eigenvalues (Emami-Naeini and Van Dooren, 1982);
 * LAPACK dggev computes those.
 *
 * AB08ND decides ranks relative to the norm of the whole system matrix, so
 * a block far smaller than the others (C = 1e-20 beside A = -1, or B = 1
 * beside A = -1e16) would count as zero. The system is therefore rescaled
 * first in ways that move no zero: time by alpha = ||A||_F (the zeros of
 * (A / alpha, B / alpha, C, D) are those of (A, B, C, D) divided by alpha),
 * and every input and output to a unit column of [B; D] and a unit row of
 * [C D] (input and output scalings do not change the rank of the pencil).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/channel.h"
#include "analysis/analysis_common.h"
#include "numeric/dense.h"
#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/analysis.h"
#include "numeric/slicot.h"
#include "numeric/staircase.h"

/* The multiplicity of the eigenvalue `shift` of the pencil s BF - AF
 * (nu x nu, leading dimensions ldaf and ldbf; both kept): that of
 * BF^-1 AF, BF being nonsingular when every zero is finite. */
static int kiwi__pencil_multiplicity(const double *af, size_t ldaf,
                                     const double *bf, size_t ldbf, size_t nu,
                                     double shift, double tol, size_t *at,
                                     const char *who, kiwi_error *err) {
  double *x = malloc(2 * nu * nu * sizeof(double));
  lapack_int *pivots = malloc(nu * sizeof(lapack_int));
  if (x == NULL || pivots == NULL) {
    free(x);
    free(pivots);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *lu = x + nu * nu;
  for (size_t q = 0; q < nu; ++q) {
    memcpy(x + q * nu, af + q * ldaf, nu * sizeof(double));
    memcpy(lu + q * nu, bf + q * ldbf, nu * sizeof(double));
  }
  lapack_int info =
      LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)nu, (lapack_int)nu, lu,
                    (lapack_int)nu, pivots, x, (lapack_int)nu);
  int status = KIWI_OK;
  *at = 0;
  if (info == 0) { /* the pencil comes from a system of unit scale */
    double threshold = tol * fmax(1.0, kiwi__frobenius(x, nu, nu, nu));
    status = kiwi__eigen_multiplicity(x, nu, shift, threshold, at, who, err);
  }
  free(x);
  free(pivots);
  return status;
}

int kiwi__zeros_scaled(size_t n, size_t m, size_t p, const double *a,
                       const double *b, const double *c, const double *d,
                       double tol, int balance, double *zeros, size_t *count,
                       size_t *rank, double shift, size_t *at, const char *who,
                       kiwi_error *err) {
  *count = 0;
  if (at != NULL) {
    *at = 0;
  }
  int slicot = kiwi__slicot_required("AB08ND", who, err);
  if (slicot != KIWI_OK) {
    return slicot;
  }
  size_t s = m > p ? m : p;
  size_t ldaf = n + s, ldbf = n + p, wide = n + m + p;
  kiwi__fint ldwork = (kiwi__fint)((s + 1 > n ? s + 1 : n) +
                                   (3 * (s + 1) > n + s ? 3 * (s + 1) : n + s) +
                                   64 * (n + s) + 1);
  size_t doubles = n * n + n * m + p * n + p * m + ldaf * wide + ldbf * wide +
                   (size_t)ldwork + 3 * n + 1;
  double *work = malloc(doubles * sizeof(double));
  kiwi__fint *ints = malloc((4 * n + s + 4) * sizeof(kiwi__fint));
  if (work == NULL || ints == NULL) {
    free(work);
    free(ints);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *as = work, *bs = as + n * n, *cs = bs + n * m, *ds = cs + p * n;
  double *af = ds + p * m, *bf = af + ldaf * wide, *dwork = bf + ldbf * wide;
  double *alphar = dwork + ldwork, *alphai = alphar + n, *beta = alphai + n;
  double alpha = kiwi__frobenius(a, n, n, n);
  if (!(alpha > 0.0)) {
    alpha = 1.0;
  }
  for (size_t k = 0; k < n * n; ++k) {
    as[k] = a[k] / alpha;
  }
  for (size_t k = 0; k < n * m; ++k) {
    bs[k] = b[k] / alpha;
  }
  memcpy(cs, c, p * n * sizeof(double));
  memcpy(ds, d, p * m * sizeof(double));
  for (size_t j = 0; j < m; ++j) { /* unit columns of [B; D] */
    double norm = hypot(kiwi__frobenius(bs + j * n, n, 1, n),
                        kiwi__frobenius(ds + j * p, p, 1, p));
    for (size_t k = 0; norm > 0.0 && k < n; ++k) {
      bs[j * n + k] /= norm;
    }
    for (size_t k = 0; norm > 0.0 && k < p; ++k) {
      ds[j * p + k] /= norm;
    }
  }
  for (size_t i = 0; i < p; ++i) { /* unit rows of [C D] */
    double norm = hypot(kiwi__frobenius(cs + i, 1, n, p),
                        kiwi__frobenius(ds + i, 1, m, p));
    for (size_t k = 0; norm > 0.0 && k < n; ++k) {
      cs[k * p + i] /= norm;
    }
    for (size_t k = 0; norm > 0.0 && k < m; ++k) {
      ds[k * p + i] /= norm;
    }
  }
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = (kiwi__fint)p;
  kiwi__fint lda = fn > 1 ? fn : 1, ldc = fp > 1 ? fp : 1;
  kiwi__fint fldaf = (kiwi__fint)ldaf, fldbf = (kiwi__fint)ldbf;
  kiwi__fint nu = 0, frank = 0, dinfz = 0, nkror = 0, nkrol = 0, info = 0;
  kiwi__fint *infz = ints, *kronr = infz + n, *kronl = kronr + n + 1,
             *iwork = kronl + n + 1;
  ab08nd_(balance ? "S" : "N", &fn, &fm, &fp, as, &lda, bs, &lda, cs, &ldc, ds,
          &ldc, &nu, &frank, &dinfz, &nkror, &nkrol, infz, kronr, kronl, af,
          &fldaf, bf, &fldbf, &tol, iwork, dwork, &ldwork, &info, 1);
  int status = KIWI_OK;
  if (info != 0) {
    status = kiwi__fail(err, KIWI_ENUMERIC, "%s: SLICOT AB08ND info = %d", who,
                        info);
  } else if (nu > 0 && at != NULL) {
    status = kiwi__pencil_multiplicity(af, ldaf, bf, ldbf, (size_t)nu,
                                       shift / alpha, tol, at, who, err);
  }
  if (status == KIWI_OK && nu > 0) {
    lapack_int linfo =
        LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', nu, af, fldaf, bf, fldbf,
                      alphar, alphai, beta, NULL, 1, NULL, 1);
    if (linfo != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: the QZ algorithm (LAPACK dggev) did not "
                          "converge (info = %d)",
                          who, (int)linfo);
    }
  }
  size_t finite = 0;
  for (kiwi__fint k = 0; status == KIWI_OK && k < nu; ++k) {
    /* BF is invertible in exact arithmetic; skip what rounding made
     * infinite rather than pass on an inf or a NaN */
    double re = alphar[k] / beta[k] * alpha, im = alphai[k] / beta[k] * alpha;
    int pair = alphai[k] > 0.0 && k + 1 < nu; /* the next one: its conjugate */
    if (beta[k] != 0.0 && isfinite(re) && isfinite(im)) {
      zeros[2 * finite] = re;
      zeros[2 * finite + 1] = im;
      ++finite;
      if (pair) { /* exactly conjugate, so that sorting keeps them paired */
        zeros[2 * finite] = re;
        zeros[2 * finite + 1] = -im;
        ++finite;
      }
    }
    k += pair;
  }
  if (status == KIWI_OK) {
    kiwi__sort_complex(zeros, finite);
    *count = finite;
    if (rank != NULL) {
      *rank = (size_t)frank;
    }
  }
  free(work);
  free(ints);
  return status;
}

int kiwi_lti_zeros(const kiwi_lti *sys, const kiwi_analysis_options *options,
                   double *zeros, size_t capacity, size_t *count,
                   size_t *normal_rank, kiwi_error *err) {
  const char *who = "kiwi_lti_zeros";
  kiwi_analysis_options opt;
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  if (zeros == NULL && capacity > 0) {
    return kiwi__check_buffer(zeros, capacity, 0, "zeros", "complex values",
                              who, err);
  }
  int status = kiwi__resolve_options(options, &opt, who, err);
  kiwi__colsys cs;
  if (status == KIWI_OK) {
    status = kiwi__system_colmajor(sys, 0, &cs, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  double *found = malloc((2 * cs.n + 1) * sizeof(double));
  size_t finite = 0, rank = 0;
  if (found == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  } else {
    status = kiwi__zeros_scaled(cs.n, cs.m, cs.p, cs.a, cs.b, cs.c, cs.d,
                                opt.rank_tol, opt.balance, found, &finite,
                                &rank, 0.0, NULL, who, err);
  }
  int query = KIWI__IS_SIZE_QUERY(zeros, capacity);
  if (status == KIWI_OK && !query && finite > capacity) {
    status = kiwi__fail(err, KIWI_ESIZE,
                        "%s: zeros holds %zu complex values, %zu needed", who,
                        capacity, finite);
  }
  if (status == KIWI_OK) {
    if (finite > 0 && !query) {
      memcpy(zeros, found, 2 * finite * sizeof(double));
    }
    if (count != NULL) {
      *count = finite;
    }
    if (normal_rank != NULL) {
      *normal_rank = rank;
    }
  }
  free(found);
  kiwi__system_free(&cs);
  return status == KIWI_OK && query ? kiwi__size_answer(finite, 0, who, err)
                                    : status;
}
