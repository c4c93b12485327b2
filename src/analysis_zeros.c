/*
 * Invariant zeros of (A, B, C, D), square or not: SLICOT AB08ND reduces the
 * system pencil [A - sI, B; C, D] by orthogonal transformations to a
 * regular pencil s BF - AF of order NU that has exactly the finite invariant
 * zeros as generalized eigenvalues (Emami-Naeini and Van Dooren, 1982);
 * LAPACK dggev computes those.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "dense.h"
#include "error.h"
#include "kiwi/analysis.h"
#include "slicot.h"

int kiwi_lti_zeros(const kiwi_lti *sys, const kiwi_analysis_options *options,
                   double *zeros, size_t capacity, size_t *count,
                   size_t *normal_rank, kiwi_error *err) {
  const char *who = "kiwi_lti_zeros";
  kiwi_analysis_options opt;
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  if (zeros == NULL || count == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      zeros == NULL ? "zeros" : "count");
  }
  int status = kiwi__resolve_options(options, &opt, who, err);
  kiwi__colsys cs;
  if (status == KIWI_OK) {
    /* AB08ND balances the compound matrix itself (EQUIL = 'S') */
    status = kiwi__system_colmajor(sys, 0, &cs, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = cs.n, m = cs.m, p = cs.p, s = m > p ? m : p;
  size_t ldaf = n + s, ldbf = n + p, wide = n + m + p;
  kiwi__fint ldwork = (kiwi__fint)((s + 1 > n ? s + 1 : n) +
                                   (3 * (s + 1) > n + s ? 3 * (s + 1) : n + s) +
                                   64 * (n + s));
  double *af = malloc((ldaf * wide + ldbf * wide + (size_t)ldwork + 3 * n) *
                      sizeof(double));
  kiwi__fint *ints = malloc((4 * n + s + 4) * sizeof(kiwi__fint));
  if (af == NULL || ints == NULL) {
    free(af);
    free(ints);
    kiwi__system_free(&cs);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *bf = af + ldaf * wide, *dwork = bf + ldbf * wide;
  double *alphar = dwork + ldwork, *alphai = alphar + n, *beta = alphai + n;
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = (kiwi__fint)p;
  kiwi__fint fldaf = (kiwi__fint)ldaf, fldbf = (kiwi__fint)ldbf;
  kiwi__fint nu = 0, rank = 0, dinfz = 0, nkror = 0, nkrol = 0, info = 0;
  kiwi__fint *infz = ints, *kronr = infz + n, *kronl = kronr + n + 1,
             *iwork = kronl + n + 1;
  ab08nd_(opt.balance ? "S" : "N", &fn, &fm, &fp, cs.a, &fn, cs.b, &fn, cs.c,
          &fp, cs.d, &fp, &nu, &rank, &dinfz, &nkror, &nkrol, infz, kronr,
          kronl, af, &fldaf, bf, &fldbf, &opt.rank_tol, iwork, dwork, &ldwork,
          &info, 1);
  if (info != 0) {
    status = kiwi__fail(err, KIWI_ENUMERIC, "%s: SLICOT AB08ND info = %d",
                        who, info);
  } else if ((size_t)nu > capacity) {
    status = kiwi__fail(err, KIWI_ESIZE, "%s: %d zeros, capacity %zu", who,
                        nu, capacity);
  } else if (nu > 0) {
    lapack_int linfo = LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', nu, af,
                                     fldaf, bf, fldbf, alphar, alphai, beta,
                                     NULL, 1, NULL, 1);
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
    if (beta[k] != 0.0 && isfinite(alphar[k] / beta[k]) &&
        isfinite(alphai[k] / beta[k])) {
      zeros[2 * finite] = alphar[k] / beta[k];
      zeros[2 * finite + 1] = alphai[k] / beta[k];
      ++finite;
    }
  }
  if (status == KIWI_OK) {
    kiwi__sort_complex(zeros, finite);
    *count = finite;
    if (normal_rank != NULL) {
      *normal_rank = (size_t)rank;
    }
  }
  free(af);
  free(ints);
  kiwi__system_free(&cs);
  return status;
}
