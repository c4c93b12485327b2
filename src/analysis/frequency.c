/*
 * Frequency response. After TB01ID scaling, A is brought once to complex
 * Schur form A = Z T Z^H (LAPACK zgees, backward stable): T is upper
 * triangular, a Hessenberg matrix with nothing below the diagonal, so for
 * every frequency (sI - T) differs from -T only on its diagonal and
 *     H(s) = (C Z) (sI - T)^-1 (Z^H B) + D
 * costs one triangular solve with m right-hand sides (BLAS ztrsm) and one
 * product (BLAS zgemm): O(n^2 m + p n m), with no factorisation at all.
 * This is Laub's Hessenberg method (1986) with the triangular special case
 * of the Hessenberg form; it keeps the per-frequency work to two BLAS calls.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/channel.h"
#include "analysis/analysis_common.h"
#include "numeric/dense.h"
#include "base/buffer.h"
#include "base/constants.h"
#include "base/error.h"
#include "kiwi/frequency.h"
#include "numeric/slicot.h"

int kiwi_grid_logspace(double *w, size_t count, double w_min, double w_max,
                       kiwi_error *err) {
  if (w == NULL || count == 0) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_grid_logspace: %s",
                      w == NULL ? "w is NULL" : "count is 0");
  }
  if (!(isfinite(w_min) && isfinite(w_max) && w_min > 0.0 && w_max >= w_min)) {
    return kiwi__fail(
        err, KIWI_EARG,
        "kiwi_grid_logspace: need 0 < w_min <= w_max, finite (got "
        "%g and %g rad/s)",
        w_min, w_max);
  }
  double a = log10(w_min), b = log10(w_max);
  for (size_t k = 0; k < count; ++k) {
    w[k] = count == 1
               ? w_min
               : pow(10.0, a + (b - a) * (double)k / (double)(count - 1));
  }
  w[0] = w_min;
  if (count > 1) {
    w[count - 1] = w_max;
  }
  return KIWI_OK;
}

static int kiwi__check_grid(const double *w, size_t count, const char *who,
                            kiwi_error *err) {
  if (w == NULL || count == 0) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s", who,
                      w == NULL ? "w is NULL" : "no frequencies (count 0)");
  }
  for (size_t k = 0; k < count; ++k) {
    if (!isfinite(w[k]) || w[k] < 0.0) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: w[%zu] = %g: frequencies must be finite and >= 0 "
                        "rad/s",
                        who, k, w[k]);
    }
  }
  return KIWI_OK;
}

/* The complex Schur form of the scaled system: A = Z T Z^H with T upper
 * triangular, Bt = Z^H B, Ct = C Z. Complex values as (re, im) pairs,
 * column-major, except Ct and G: a plane of real parts, then one of
 * imaginary parts (G column by column). */
typedef struct kiwi__schur {
  size_t n, m, p;
  double *t, *bt, *ct, *x, *g; /* n x n, n x m, p x n, n x m, p x m */
  double *diagonal;            /* the n eigenvalues t_ii */
  double *block;
} kiwi__schur;

static int kiwi__schur_init(kiwi__schur *s, const kiwi_lti *sys,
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
static int kiwi__schur_eval(kiwi__schur *s, double sr, double si, double tiny) {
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

/* kiwi_lti_freqresp, with the function and buffers named as the caller's
 * caller knows them (kiwi_lti_bode's mag_db and phase_deg) */
static int kiwi__freqresp(const kiwi_lti *sys, const double *w, size_t count,
                          double *re, double *im, size_t capacity,
                          const char *re_name, const char *im_name,
                          const char *who, kiwi_error *err) {
  if (kiwi__need_system(sys, who, err) != KIWI_OK ||
      kiwi__check_grid(w, count, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  int overflow = 0;
  size_t needed = kiwi__size_mul(p * m, count, &overflow);
  if (re == NULL && KIWI__IS_SIZE_QUERY(im, capacity)) {
    return kiwi__size_answer(needed, overflow, who, err);
  }
  int checked =
      kiwi__check_buffer(re, capacity, needed, re_name, "doubles", who, err);
  if (checked == KIWI_OK) {
    checked =
        kiwi__check_buffer(im, capacity, needed, im_name, "doubles", who, err);
  }
  if (checked != KIWI_OK) {
    return checked;
  }
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  if (kiwi_lti_state_count(sys) == 0) { /* a static gain */
    for (size_t c = 0; c < p * m; ++c) {
      for (size_t k = 0; k < count; ++k) {
        re[c * count + k] = D[c];
        im[c * count + k] = 0.0;
      }
    }
    return KIWI_OK;
  }
  kiwi__schur s = {0, 0, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL};
  int status = kiwi__schur_init(&s, sys, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  double largest = 1.0;
  for (size_t i = 0; i < s.n; ++i) {
    largest = fmax(largest, hypot(s.diagonal[2 * i], s.diagonal[2 * i + 1]));
  }
  /* (jw - lambda) this small is rounding noise of a pole: the response
   * there is unbounded, and not a number worth passing on */
  double tiny = 100.0 * (double)s.n * DBL_EPSILON * largest;
  double ts = kiwi_lti_ts(sys);
  for (size_t k = 0; status == KIWI_OK && k < count; ++k) {
    /* s = jw, or z = e^(jwT) */
    double sr = ts > 0.0 ? cos(w[k] * ts) : 0.0;
    double si = ts > 0.0 ? sin(w[k] * ts) : w[k];
    if (kiwi__schur_eval(&s, sr, si, tiny) != KIWI_OK) {
      status = kiwi__fail(err, KIWI_ESINGULAR,
                          "%s: w = %.17g rad/s is (numerically) a pole of the "
                          "system: the response is unbounded there",
                          who, w[k]);
      break;
    }
    for (size_t i = 0; i < p; ++i) {
      for (size_t j = 0; j < m; ++j) {
        const double *g = s.g + 2 * j * p; /* column j: real, imaginary */
        re[(i * m + j) * count + k] = g[i] + D[i * m + j];
        im[(i * m + j) * count + k] = g[p + i];
      }
    }
  }
  free(s.block);
  /* a channel with no path from its input to its output is D exactly */
  kiwi__paths paths = {0, 0, 0, NULL, NULL};
  if (status == KIWI_OK) {
    status = kiwi__paths_create(&paths, sys, who, err);
  }
  for (size_t c = 0; status == KIWI_OK && c < p * m; ++c) {
    if (!kiwi__paths_connect(&paths, c / m, c % m)) {
      for (size_t k = 0; k < count; ++k) {
        re[c * count + k] = D[c];
        im[c * count + k] = 0.0;
      }
    }
  }
  kiwi__paths_free(&paths);
  return status;
}

int kiwi_lti_freqresp(const kiwi_lti *sys, const double *w, size_t count,
                      double *re, double *im, size_t capacity,
                      kiwi_error *err) {
  return kiwi__freqresp(sys, w, count, re, im, capacity, "re", "im",
                        "kiwi_lti_freqresp", err);
}

int kiwi_freqresp_bode(const double *re, const double *im, size_t pairs,
                       size_t count, double *mag_db, double *phase_deg,
                       size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_freqresp_bode";
  int overflow = 0;
  size_t needed = kiwi__size_mul(pairs, count, &overflow);
  if (mag_db == NULL && KIWI__IS_SIZE_QUERY(phase_deg, capacity)) {
    return kiwi__size_answer(needed, overflow, who, err);
  }
  if (re == NULL || im == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      re == NULL ? "re" : "im");
  }
  int checked = kiwi__check_buffer(mag_db, capacity, needed, "mag_db",
                                   "doubles", who, err);
  if (checked == KIWI_OK) {
    checked = kiwi__check_buffer(phase_deg, capacity, needed, "phase_deg",
                                 "doubles", who, err);
  }
  if (checked != KIWI_OK) {
    return checked;
  }
  for (size_t c = 0; c < pairs; ++c) {
    double previous_raw = 0.0;
    for (size_t k = 0; k < count; ++k) {
      size_t at = c * count + k;
      double x = re[at], y = im[at]; /* read first: the output may alias */
      double power = x * x + y * y;
      double raw = atan2(y, x) * (180.0 / KIWI__PI);
      if (power > 1e-300 && power < 1e300) { /* no overflow or underflow */
        mag_db[at] = 10.0 * log10(power);
      } else {
        double magnitude = hypot(x, y);
        mag_db[at] =
            magnitude > 0.0 ? 20.0 * log10(magnitude) : -(double)INFINITY;
      }
      if (k == 0) {
        phase_deg[at] = raw == -180.0 ? 180.0 : raw;
      } else {
        double step = raw - previous_raw;
        step -= 360.0 * round(step / 360.0);
        phase_deg[at] = phase_deg[at - 1] + step;
      }
      previous_raw = raw;
    }
  }
  return KIWI_OK;
}

int kiwi_lti_bode(const kiwi_lti *sys, const double *w, size_t count,
                  double *mag_db, double *phase_deg, size_t capacity,
                  kiwi_error *err) {
  /* the response goes straight into the output arrays, then is converted in
   * place, pair by pair, point by point */
  int status = kiwi__freqresp(sys, w, count, mag_db, phase_deg, capacity,
                              "mag_db", "phase_deg", "kiwi_lti_bode", err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t pairs = kiwi_lti_output_count(sys) * kiwi_lti_input_count(sys);
  return kiwi_freqresp_bode(mag_db, phase_deg, pairs, count, mag_db, phase_deg,
                            capacity, err);
}
