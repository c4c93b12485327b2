/*
 * System norms (kiwi/norm.h): H2 by SLICOT AB13BD, H-infinity by AB13DD,
 * both on the column-major system; the singular values of the response on
 * the shared evaluator (analysis/response.c) by LAPACK zgesvd.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analysis_common.h"
#include "analysis/response.h"
#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/analysis.h"
#include "kiwi/norm.h"
#include "numeric/slicot.h"

/* 1 when every pole is strictly inside the stability region. */
static int kiwi__stable(const kiwi_lti *sys, int *stable, const char *who,
                        kiwi_error *err) {
  kiwi_stability s = KIWI_STABLE;
  int status = kiwi_lti_stability(sys, NULL, &s, NULL, err);
  *stable = status == KIWI_OK && s == KIWI_STABLE;
  (void)who;
  return status;
}

int kiwi_lti_norm_h2(const kiwi_lti *sys, double *value, kiwi_error *err) {
  const char *who = "kiwi_lti_norm_h2";
  KIWI__REQUIRE(sys, who, err);
  KIWI__REQUIRE(value, who, err);
  int slicot = kiwi__slicot_required("AB13BD", who, err);
  if (slicot != KIWI_OK) {
    return slicot;
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  double ts = kiwi_lti_ts(sys);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  double d2 = 0.0;
  for (size_t k = 0; k < p * m; ++k) {
    d2 += D[k] * D[k];
  }
  if (ts == 0.0 && d2 > 0.0) { /* G(jw) -> D: the integral diverges */
    *value = (double)INFINITY;
    return KIWI_OK;
  }
  int stable = 0;
  int status = kiwi__stable(sys, &stable, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (!stable) {
    *value = (double)INFINITY;
    return KIWI_OK;
  }
  if (n == 0) {
    *value = sqrt(d2);
    return KIWI_OK;
  }
  kiwi__colsys cs;
  status = kiwi__system_colmajor(sys, 0, &cs, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t big = n > p ? n : p;
  size_t ldwork = m * (n + m) +
                  (n * (n + 5) > m * (m + 2) ? n * (n + 5) : m * (m + 2)) +
                  4 * p + n * (big + 4) + n + 64;
  double *dwork = malloc(ldwork * sizeof(double));
  if (dwork == NULL) {
    kiwi__system_free(&cs);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = (kiwi__fint)p;
  kiwi__fint ldn = fn > 1 ? fn : 1, ldp = fp > 1 ? fp : 1, nq = 0;
  kiwi__fint ldw = (kiwi__fint)ldwork, iwarn = 0, info = 0;
  double tol = 0.0;
  double h2 = ab13bd_(ts > 0.0 ? "D" : "C", "H", &fn, &fm, &fp, cs.a, &ldn,
                      cs.b, &ldn, cs.c, &ldp, cs.d, &ldp, &nq, &tol, dwork,
                      &ldw, &iwarn, &info, 1, 1);
  free(dwork);
  kiwi__system_free(&cs);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: SLICOT AB13BD failed (info = %d)", who, (int)info);
  }
  *value = h2;
  return KIWI_OK;
}

int kiwi_lti_norm_hinf(const kiwi_lti *sys, double *value, double *w_peak,
                       kiwi_error *err) {
  const char *who = "kiwi_lti_norm_hinf";
  KIWI__REQUIRE(sys, who, err);
  KIWI__REQUIRE(value, who, err);
  int slicot = kiwi__slicot_required("AB13DD", who, err);
  if (slicot != KIWI_OK) {
    return slicot;
  }
  int stable = 0;
  int status = kiwi__stable(sys, &stable, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (!stable) {
    *value = (double)INFINITY;
    if (w_peak != NULL) {
      *w_peak = (double)NAN;
    }
    return KIWI_OK;
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  double ts = kiwi_lti_ts(sys);
  kiwi__colsys cs;
  status = kiwi__system_colmajor(sys, 0, &cs, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t pm = p + m, mn = p < m ? p : m;
  size_t ldwork = 15 * n * n + p * p + m * m + (6 * n + 3) * pm + 4 * p * m +
                  n * m + 22 * n + 7 * mn + 64;
  size_t lcwork = (n + m) * (n + p) + 2 * mn + (p > m ? p : m) + 64;
  double *dwork = malloc((ldwork + 2 * lcwork) * sizeof(double));
  kiwi__fint *iwork = malloc((n + 1) * sizeof(kiwi__fint));
  if (dwork == NULL || iwork == NULL) {
    free(dwork);
    free(iwork);
    kiwi__system_free(&cs);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = (kiwi__fint)p;
  kiwi__fint ldn = fn > 1 ? fn : 1, ldp = fp > 1 ? fp : 1, one = 1;
  kiwi__fint ldw = (kiwi__fint)ldwork, lcw = (kiwi__fint)lcwork, info = 0;
  double fpeak[2] = {0.0, 1.0}, gpeak[2] = {0.0, 1.0}, tol = 1e-12;
  ab13dd_(ts > 0.0 ? "D" : "C", "I", "S", "D", &fn, &fm, &fp, fpeak, cs.a, &ldn,
          NULL, &one, cs.b, &ldn, cs.c, &ldp, cs.d, &ldp, gpeak, &tol, iwork,
          dwork, &ldw, dwork + ldwork, &lcw, &info, 1, 1, 1, 1);
  free(dwork);
  free(iwork);
  kiwi__system_free(&cs);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: SLICOT AB13DD failed (info = %d)", who, (int)info);
  }
  *value = gpeak[1] > 0.0 ? gpeak[0] / gpeak[1] : (double)INFINITY;
  if (w_peak != NULL) {
    *w_peak = fpeak[1] > 0.0 ? fpeak[0] / fpeak[1] : (double)INFINITY;
  }
  return KIWI_OK;
}

int kiwi_lti_sigma(const kiwi_lti *sys, const double *w, size_t count,
                   double *sv, size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_sigma";
  KIWI__REQUIRE(sys, who, err);
  KIWI__REQUIRE(w, who, err);
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  size_t k = p < m ? p : m;
  int overflow = 0;
  size_t needed = kiwi__size_mul(k, count, &overflow);
  if (KIWI__IS_SIZE_QUERY(sv, capacity)) {
    return kiwi__size_answer(needed, overflow, who, err);
  }
  int status =
      kiwi__check_buffer(sv, capacity, needed, "sv", "doubles", who, err);
  for (size_t f = 0; status == KIWI_OK && f < count; ++f) {
    if (!isfinite(w[f]) || w[f] < 0.0) {
      status = kiwi__fail(err, KIWI_EARG,
                          "%s: w[%zu] = %g: frequencies must be finite and "
                          ">= 0 rad/s",
                          who, f, w[f]);
    }
  }
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__response r;
  status = kiwi__response_open(&r, sys, who, err);
  double *h = malloc((2 * p * m + 2 * k + 5 * k + 1) * sizeof(double));
  if (status == KIWI_OK && h == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  double *s = h + 2 * p * m, *superb = s + k;
  for (size_t f = 0; status == KIWI_OK && f < count; ++f) {
    if (kiwi__response_at(&r, w[f]) != KIWI_OK) {
      status = kiwi__fail(err, KIWI_ESINGULAR,
                          "%s: w = %.17g rad/s is (numerically) a pole: the "
                          "response is unbounded there",
                          who, w[f]);
      break;
    }
    for (size_t c = 0; c < p * m; ++c) { /* row-major complex p x m */
      h[2 * c] = r.re[c];
      h[2 * c + 1] = r.im[c];
    }
    lapack_int info = LAPACKE_zgesvd(
        LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)p, (lapack_int)m,
        (lapack_complex_double *)h, (lapack_int)m, s, NULL, 1, NULL, 1, superb);
    if (info != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: LAPACK zgesvd did not converge (info = %d)", who,
                          (int)info);
    }
    for (size_t i = 0; status == KIWI_OK && i < k; ++i) {
      sv[i * count + f] = s[i];
    }
  }
  free(h);
  kiwi__response_close(&r);
  return status;
}
