/*
 * kiwi_lti_place: SLICOT SB01BD assigns the eigenvalues of A + B F one
 * real value or conjugate pair at a time on the real Schur form (Varga);
 * K = -F. The placement is checked by the eigenvalues it gives.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "design/design_internal.h"
#include "numeric/dense.h"
#include "numeric/slicot.h"

/* KIWI_EARG unless the requested values are finite and every complex one
 * is followed by its conjugate; their largest modulus into *size. */
static int kiwi__check_requested(const double *poles, size_t count,
                                 int discrete, double *size, const char *who,
                                 kiwi_error *err) {
  *size = 0.0;
  for (size_t k = 0; k < count; ++k) {
    double re = poles[2 * k], im = poles[2 * k + 1];
    if (!isfinite(re) || !isfinite(im)) {
      return kiwi__fail(err, KIWI_EARG, "%s: pole %zu is not finite", who,
                        k + 1);
    }
    if (im != 0.0) {
      if (k + 1 >= count || poles[2 * k + 2] != re || poles[2 * k + 3] != -im) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: pole %zu (%g%+gi) is complex: its conjugate "
                          "must follow it",
                          who, k + 1, re, im);
      }
      ++k;
    }
    *size = fmax(*size, hypot(re, im));
  }
  (void)discrete;
  return KIWI_OK;
}

/* KIWI_EARG when a requested value appears more often than rank B allows
 * (a pole of multiplicity r needs r independent inputs). */
static int kiwi__check_multiplicity(const double *poles, size_t count,
                                    size_t rank, const char *who,
                                    kiwi_error *err) {
  for (size_t k = 0; k < count; ++k) {
    size_t same = 0;
    for (size_t l = 0; l < count; ++l) {
      same +=
          poles[2 * l] == poles[2 * k] && poles[2 * l + 1] == poles[2 * k + 1];
    }
    if (same > rank && rank > 1) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: the pole %g%+gi is requested %zu times, more "
                        "than rank B = %zu allows",
                        who, poles[2 * k], poles[2 * k + 1], same, rank);
    }
  }
  return KIWI_OK;
}

int kiwi_lti_place(const kiwi_lti *sys, const double *poles, size_t count,
                   double *K, size_t k_capacity, double *placed,
                   size_t placed_capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_place";
  KIWI__REQUIRE(sys, who, err);
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  if (KIWI__IS_SIZE_QUERY(K, k_capacity)) {
    return kiwi__size_answer(m * n, 0, who, err);
  }
  KIWI__REQUIRE(poles, who, err);
  if (count != n) {
    return kiwi__fail(err, KIWI_ECOUNT, "%s: %zu poles for %zu states", who,
                      count, n);
  }
  int discrete = kiwi_lti_ts(sys) > 0.0;
  double size = 0.0;
  int status =
      kiwi__check_design_outputs(m, n, n, K, k_capacity, "K", NULL, 0, "",
                                 placed, placed_capacity, who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_requested(poles, count, discrete, &size, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  size_t ldwork = 5 * m > 5 * n ? 5 * m : 5 * n;
  ldwork = ldwork > 2 * n + 4 * m ? ldwork : 2 * n + 4 * m;
  ldwork = 4 * ldwork + 64;
  size_t doubles = 2 * n * n + n * m + 2 * n + m * n + ldwork + 2 * n + 1;
  double *a = malloc(doubles * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *b = a + n * n, *wr = b + n * m, *wi = wr + n, *f = wi + n;
  double *z = f + m * n, *dwork = z + n * n, *got = dwork + ldwork;
  kiwi__to_colmajor(A, n, n, a, n);
  kiwi__to_colmajor(B, n, m, b, n);
  /* rank B, for the multiplicity rule: the singular values of B */
  size_t rank = 0;
  {
    double *bs = malloc((n * m + n + m + 1) * sizeof(double));
    if (bs != NULL) {
      double *sv = bs + n * m, largest = 0.0;
      memcpy(bs, b, n * m * sizeof(double));
      size_t k = n < m ? n : m;
      if (LAPACKE_dgesdd(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)m,
                         bs, (lapack_int)(n > 1 ? n : 1), sv, NULL, 1, NULL,
                         1) == 0) {
        largest = k > 0 ? sv[0] : 0.0;
        for (size_t l = 0; l < k; ++l) {
          rank += sv[l] > 1e-10 * largest;
        }
      }
      free(bs);
    }
  }
  status = kiwi__check_multiplicity(poles, count, rank, who, err);
  for (size_t k = 0; k < n; ++k) {
    wr[k] = poles[2 * k];
    wi[k] = poles[2 * k + 1];
  }
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, np = fn;
  kiwi__fint ld = fn > 1 ? fn : 1, ldf = fm > 1 ? fm : 1;
  kiwi__fint nfp = 0, nap = 0, nup = 0, iwarn = 0, info = 0;
  kiwi__fint ldw = (kiwi__fint)ldwork;
  /* alpha: no eigenvalue of A is kept as it is */
  double alpha = discrete ? 0.0 : -DBL_MAX, tol = 0.0;
  if (status == KIWI_OK) {
    sb01bd_(discrete ? "D" : "C", &fn, &fm, &np, &alpha, a, &ld, b, &ld, wr, wi,
            &nfp, &nap, &nup, f, &ldf, z, &ld, &tol, dwork, &ldw, &iwarn, &info,
            1);
    if (info != 0 || nup > 0 || nap != fn) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: %d of %zu poles placed (%d uncontrollable "
                          "modes; SLICOT SB01BD info = %d)",
                          who, (int)nap, n, (int)nup, (int)info);
    }
  }
  if (status == KIWI_OK) { /* K = -F, row-major */
    for (size_t i = 0; i < m; ++i) {
      for (size_t j = 0; j < n; ++j) {
        K[i * n + j] = -f[j * m + i];
      }
    }
    status = kiwi__closed_loop_poles(n, m, A, B, K, got, who, err);
  }
  /* every requested pole met by one of the closed loop's, to 1e-6 of the
   * poles' size (a looser match means an ill-conditioned placement) */
  if (status == KIWI_OK) {
    double *want = malloc((2 * n + 1) * sizeof(double));
    if (want == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
    } else {
      memcpy(want, poles, 2 * n * sizeof(double));
      kiwi__sort_complex(want, n);
      double worst = 0.0;
      for (size_t k = 0; k < n; ++k) {
        worst = fmax(worst, hypot(want[2 * k] - got[2 * k],
                                  want[2 * k + 1] - got[2 * k + 1]));
      }
      free(want);
      if (worst > 1e-6 * fmax(size, 1e-300)) {
        status = kiwi__fail(err, KIWI_ENUMERIC,
                            "%s: the placement is ill-conditioned: a pole is "
                            "off by %g (%g of the poles' size)",
                            who, worst, worst / fmax(size, 1e-300));
      }
    }
  }
  if (status == KIWI_OK && placed != NULL) {
    memcpy(placed, got, 2 * n * sizeof(double));
  }
  free(a);
  return status;
}
