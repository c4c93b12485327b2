/*
 * The frequency response evaluator (analysis/response.h). After TB01ID
 * scaling, A is brought once to complex Schur form A = Z T Z^H (LAPACK
 * zgees, backward stable): T is upper triangular, a Hessenberg matrix with
 * nothing below the diagonal, so for every point (sI - T) differs from -T
 * only on its diagonal and
 *     H(s) = (C Z) (sI - T)^-1 (Z^H B) + D
 * costs one triangular solve with m right-hand sides (BLAS ztrsm) and one
 * small product: O(n^2 m + p n m), with no factorisation at all. This is
 * Laub's Hessenberg method (1986) with the triangular special case of the
 * Hessenberg form.
 *
 * Layout inside: complex values as (re, im) pairs, column-major, except Ct
 * and G: a plane of real parts, then one of imaginary parts (G column by
 * column).
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analysis_common.h"
#include "analysis/response.h"
#include "base/error.h"
#include "numeric/slicot.h"

static int kiwi__schur_init(kiwi__response *s, const kiwi_lti *sys,
                            const char *who, kiwi_error *err) {
  kiwi__colsys cs;
  int status = kiwi__system_colmajor(sys, 1, &cs, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = cs.n, m = cs.m, p = cs.p;
  lapack_int fn = (lapack_int)n, lwork = (lapack_int)(66 * n), sdim = 0,
             info = 0;
  lapack_logical bwork = 0;
  s->n = n;
  s->m = m;
  s->p = p;
  s->block = malloc(2 * (2 * n * n + 2 * n * m + p * n + p * m + n + 66 * n) *
                        sizeof(double) +
                    n * sizeof(double));
  if (s->block == NULL) {
    kiwi__system_free(&cs);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  s->t = s->block;
  double *z = s->t + 2 * n * n;
  s->bt = z + 2 * n * n;
  s->x = s->bt + 2 * n * m;
  s->ct = s->x + 2 * n * m;
  s->g = s->ct + 2 * p * n;
  s->diagonal = s->g + 2 * p * m;
  double *work = s->diagonal + 2 * n, *rwork = work + 2 * 66 * n;
  for (size_t k = 0; k < n * n; ++k) {
    s->t[2 * k] = cs.a[k];
    s->t[2 * k + 1] = 0.0;
  }
  /* (re, im) pairs of doubles have the layout of LAPACK's complex type */
  info = LAPACKE_zgees_work(
      LAPACK_COL_MAJOR, 'V', 'N', NULL, fn, (lapack_complex_double *)s->t, fn,
      &sdim, (lapack_complex_double *)s->diagonal, (lapack_complex_double *)z,
      fn, (lapack_complex_double *)work, lwork, rwork, &bwork);
  if (info != 0) {
    kiwi__system_free(&cs);
    free(s->block);
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the Schur form (LAPACK zgees) failed (info = %d)",
                      who, info);
  }
  for (size_t i = 0; i < n; ++i) { /* Bt = Z^H B */
    for (size_t j = 0; j < m; ++j) {
      double re = 0.0, im = 0.0;
      for (size_t k = 0; k < n; ++k) {
        re += z[2 * (i * n + k)] * cs.b[j * n + k];
        im -= z[2 * (i * n + k) + 1] * cs.b[j * n + k];
      }
      s->bt[2 * (j * n + i)] = re;
      s->bt[2 * (j * n + i) + 1] = im;
    }
  }
  for (size_t i = 0; i < p; ++i) { /* Ct = C Z */
    for (size_t j = 0; j < n; ++j) {
      double re = 0.0, im = 0.0;
      for (size_t k = 0; k < n; ++k) {
        re += cs.c[k * p + i] * z[2 * (j * n + k)];
        im += cs.c[k * p + i] * z[2 * (j * n + k) + 1];
      }
      s->ct[j * p + i] = re; /* real plane, then imaginary plane */
      s->ct[p * n + j * p + i] = im;
    }
  }
  for (size_t k = 0; k < 2 * n * n; ++k) { /* keep -T; the diagonal varies */
    s->t[k] = -s->t[k];
  }
  kiwi__system_free(&cs);
  return KIWI_OK;
}

/* G = Ct (sI - T)^-1 Bt at the complex point (sr, si); KIWI_ESINGULAR when
 * it is (numerically) an eigenvalue. */
static int kiwi__schur_eval(kiwi__response *s, double sr, double si,
                            double tiny) {
  size_t n = s->n;
  for (size_t i = 0; i < n; ++i) {
    double dr = sr - s->diagonal[2 * i], di = si - s->diagonal[2 * i + 1];
    if (dr * dr + di * di <= tiny * tiny) {
      return KIWI_ESINGULAR;
    }
    s->t[2 * (i * n + i)] = dr;
    s->t[2 * (i * n + i) + 1] = di;
  }
  memcpy(s->x, s->bt, 2 * n * s->m * sizeof(double));
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)s->m;
  const double one[2] = {1.0, 0.0};
  ztrsm_("L", "U", "N", "N", &fn, &fm, one, s->t, &fn, s->x, &fn, 1, 1, 1, 1);
  /* G = Ct X: p x n by n x m, too small for a BLAS call to pay its way.
   * Ct is kept as separate real and imaginary planes so that this loop
   * vectorises. */
  size_t p = s->p;
  const double *ct_re = s->ct, *ct_im = s->ct + p * n;
  for (size_t j = 0; j < s->m; ++j) {
    double *g_re = s->g + 2 * j * p, *g_im = g_re + p;
    for (size_t i = 0; i < p; ++i) {
      g_re[i] = 0.0;
      g_im[i] = 0.0;
    }
    for (size_t k = 0; k < n; ++k) {
      double xr = s->x[2 * (j * n + k)], xi = s->x[2 * (j * n + k) + 1];
      const double *cr = ct_re + k * p, *ci = ct_im + k * p;
      for (size_t i = 0; i < p; ++i) {
        g_re[i] += cr[i] * xr - ci[i] * xi;
        g_im[i] += cr[i] * xi + ci[i] * xr;
      }
    }
  }
  return KIWI_OK;
}

int kiwi__response_open(kiwi__response *r, const kiwi_lti *sys, const char *who,
                        kiwi_error *err) {
  memset(r, 0, sizeof *r);
  r->n = kiwi_lti_state_count(sys);
  r->m = kiwi_lti_input_count(sys);
  r->p = kiwi_lti_output_count(sys);
  r->ts = kiwi_lti_ts(sys);
  r->D = kiwi_lti_data(sys, KIWI_LTI_D);
  r->re = malloc((2 * r->p * r->m + 1) * sizeof(double));
  if (r->re == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  r->im = r->re + r->p * r->m;
  if (r->n == 0) {
    return KIWI_OK;
  }
  int status = kiwi__schur_init(r, sys, who, err);
  if (status != KIWI_OK) {
    free(r->re);
    r->re = NULL;
    return status;
  }
  double largest = 1.0;
  for (size_t i = 0; i < r->n; ++i) {
    largest = fmax(largest, hypot(r->diagonal[2 * i], r->diagonal[2 * i + 1]));
  }
  /* (s - lambda) this small is rounding noise of a pole: the response
   * there is unbounded, and not a number worth passing on */
  r->tiny = 100.0 * (double)r->n * DBL_EPSILON * largest;
  return KIWI_OK;
}

int kiwi__response_at_point(kiwi__response *r, double sr, double si) {
  size_t m = r->m, p = r->p;
  if (r->n > 0 && kiwi__schur_eval(r, sr, si, r->tiny) != KIWI_OK) {
    return KIWI_ESINGULAR;
  }
  for (size_t i = 0; i < p; ++i) {
    for (size_t j = 0; j < m; ++j) {
      const double *g = r->g + 2 * j * p; /* column j: real, imaginary */
      r->re[i * m + j] = (r->n > 0 ? g[i] : 0.0) + r->D[i * m + j];
      r->im[i * m + j] = r->n > 0 ? g[p + i] : 0.0;
    }
  }
  return KIWI_OK;
}

int kiwi__response_at(kiwi__response *r, double w) {
  /* s = jw, or z = e^(jwT) */
  double sr = r->ts > 0.0 ? cos(w * r->ts) : 0.0;
  double si = r->ts > 0.0 ? sin(w * r->ts) : w;
  return kiwi__response_at_point(r, sr, si);
}

void kiwi__response_close(kiwi__response *r) {
  free(r->block);
  free(r->re);
  r->block = NULL;
  r->re = NULL;
}
