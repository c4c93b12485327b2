/*
 * The frequency response in the real modal form (analysis/modal_response.h).
 * After TB01ID scaling, LAPACK dgeev gives A = V L V^-1 with L block
 * diagonal: 1 x 1 blocks (real eigenvalues) and 2 x 2 blocks [a b; -b a]
 * (pairs a +- jb), V real. With Ct = C V and Bt = V^-1 B,
 *     H(s) = D + sum over blocks of Ct_blk (sI - L_blk)^-1 Bt_blk,
 * and every block is a closed form in s: a real eigenvalue l adds
 * R / (s - l), R = ct bt^T; a pair adds (P (s - a) + Q) / ((s - a)^2 + b^2),
 * P = c1 b1^T + c2 b2^T, Q = b (c1 b2^T - c2 b1^T). So a point costs two
 * real multiply-adds per channel and eigenvalue, over contiguous arrays of
 * channels, which vectorise: no solve at all.
 *
 * The form is only as accurate as V is well conditioned (the residues
 * cancel in the sum when V is nearly singular), so kiwi__modal_open
 * refuses a V whose 1-norm condition exceeds KIWI__MODAL_MAX_COND (a
 * defective or nearly defective A, such as a chain of equal lags) and the
 * caller keeps the Schur form.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analysis_common.h"
#include "analysis/modal_response.h"
#include "base/clones.h"
#include "base/error.h"

/* 1-norm condition of V above which the modal sum is not used: rounding
 * in H then stays below about 100 times that of the Schur form */
#define KIWI__MODAL_MAX_COND 100.0
/* how much larger than an output's largest channel the sum of its terms
 * may be: rounding in H stays below about 1e3 n eps of that channel */
#define KIWI__MODAL_MAX_CANCEL 1e3

static double kiwi__norm1_colmajor(const double *a, size_t n) {
  double best = 0.0;
  for (size_t j = 0; j < n; ++j) {
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      sum += fabs(a[j * n + i]);
    }
    best = fmax(best, sum);
  }
  return best;
}

/* The eigen-decomposition of the balanced system, V^-1 and the check of
 * its condition. KIWI__MODAL_UNFIT when the modal form is not to be used. */
static int kiwi__modal_decompose(kiwi__modal *md, const kiwi__colsys *cs,
                                 double *vr, double *winv, const char *who,
                                 kiwi_error *err) {
  size_t n = cs->n;
  lapack_int fn = (lapack_int)n;
  double *a = malloc((n * n + 1) * sizeof(double));
  lapack_int *piv = malloc((n + 1) * sizeof(lapack_int));
  if (a == NULL || piv == NULL) {
    free(a);
    free(piv);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  memcpy(a, cs->a, n * n * sizeof(double));
  lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', fn, a, fn, md->wr,
                                  md->wi, NULL, 1, vr, fn);
  if (info == 0) {
    double norm_v = kiwi__norm1_colmajor(vr, n);
    memcpy(a, vr, n * n * sizeof(double));
    for (size_t k = 0; k < n * n; ++k) {
      winv[k] = k % (n + 1) == 0 ? 1.0 : 0.0;
    }
    info = LAPACKE_dgesv(LAPACK_COL_MAJOR, fn, fn, a, fn, piv, winv, fn);
    if (info == 0 &&
        !(norm_v * kiwi__norm1_colmajor(winv, n) <= KIWI__MODAL_MAX_COND)) {
      info = -1; /* ill-conditioned (or not finite): not usable */
    }
  }
  free(a);
  free(piv);
  return info == 0 ? KIWI_OK : KIWI__MODAL_UNFIT;
}

int kiwi__modal_open(kiwi__modal *md, const kiwi_lti *sys, const char *who,
                     kiwi_error *err) {
  memset(md, 0, sizeof *md);
  kiwi__colsys cs;
  int status = kiwi__system_colmajor(sys, 1, &cs, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = cs.n, m = cs.m, p = cs.p, pm = p * m;
  md->n = n;
  md->pairs = pm;
  md->ts = kiwi_lti_ts(sys);
  md->inputs = m;
  md->block = malloc((2 * n + 2 * n * pm + 2 * n * n + n * (m + p) + pm + 1) *
                     sizeof(double));
  if (md->block == NULL) {
    kiwi__system_free(&cs);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  md->wr = md->block;
  md->wi = md->wr + n;
  md->first = md->wi + n;          /* n x pm: R, or P of a pair's first row */
  md->second = md->first + n * pm; /* n x pm: Q of a pair's first row */
  double *vr = md->second + n * pm, *winv = vr + n * n;
  double *ct = winv + n * n, *bt = ct + p * n; /* p x n, n x m row-major */
  md->bound = bt + n * m;
  status = kiwi__modal_decompose(md, &cs, vr, winv, who, err);
  if (status == KIWI_OK) {
    for (size_t i = 0; i < p; ++i) { /* Ct = C V */
      for (size_t k = 0; k < n; ++k) {
        double sum = 0.0;
        for (size_t l = 0; l < n; ++l) {
          sum += cs.c[l * p + i] * vr[k * n + l];
        }
        ct[i * n + k] = sum;
      }
    }
    for (size_t k = 0; k < n; ++k) { /* Bt = V^-1 B */
      for (size_t j = 0; j < m; ++j) {
        double sum = 0.0;
        for (size_t l = 0; l < n; ++l) {
          sum += winv[l * n + k] * cs.b[j * n + l];
        }
        bt[k * m + j] = sum;
      }
    }
    for (size_t k = 0; k < n; ++k) {
      double *first = md->first + k * pm, *second = md->second + k * pm;
      int pair = md->wi[k] > 0.0 && k + 1 < n; /* dgeev: a + jb, then a - jb */
      for (size_t i = 0; i < p; ++i) {
        for (size_t j = 0; j < m; ++j) {
          double c1 = ct[i * n + k], b1 = bt[k * m + j];
          if (!pair) {
            first[i * m + j] = c1 * b1;
            second[i * m + j] = 0.0;
            continue;
          }
          double c2 = ct[i * n + k + 1], b2 = bt[(k + 1) * m + j];
          first[i * m + j] = c1 * b1 + c2 * b2;
          second[i * m + j] = md->wi[k] * (c1 * b2 - c2 * b1);
        }
      }
      k += (size_t)pair; /* the pair's second row holds nothing more */
    }
  }
  kiwi__system_free(&cs);
  if (status != KIWI_OK) {
    free(md->block);
    md->block = NULL;
    return status;
  }
  double largest = 1.0;
  for (size_t k = 0; k < n; ++k) {
    largest = fmax(largest, hypot(md->wr[k], md->wi[k]));
  }
  md->tiny = 100.0 * (double)n * DBL_EPSILON * largest;
  return KIWI_OK;
}

KIWI__CLONES
int kiwi__modal_at(kiwi__modal *md, double sr, double si, double *re,
                   double *im) {
  size_t n = md->n, pm = md->pairs;
  double *bound = md->bound; /* sum of the terms' sizes, per channel */
  for (size_t c = 0; c < pm; ++c) {
    re[c] = 0.0;
    im[c] = 0.0;
    bound[c] = 0.0;
  }
  for (size_t k = 0; k < n; ++k) {
    double a = md->wr[k], b = md->wi[k];
    double dr = sr - a, di = si - b; /* s - lambda */
    double t2 = md->tiny * md->tiny; /* squares: hypot costs more than all */
    if (dr * dr + di * di <= t2 || dr * dr + (si + b) * (si + b) <= t2) {
      return KIWI_ESINGULAR; /* (numerically) on a pole */
    }
    const double *first = md->first + k * pm, *second = md->second + k * pm;
    double e1r, e1i, e2r = 0.0, e2i = 0.0;
    if (b > 0.0 && k + 1 < n) {
      /* d = (s - a)^2 + b^2; e1 = (s - a) / d, e2 = 1 / d */
      double xr = sr - a, xi = si;
      double d_r = xr * xr - xi * xi + b * b, d_i = 2.0 * xr * xi;
      double scale = 1.0 / (d_r * d_r + d_i * d_i);
      e2r = d_r * scale;
      e2i = -d_i * scale;
      e1r = xr * e2r - xi * e2i;
      e1i = xr * e2i + xi * e2r;
      ++k;
    } else {
      double scale = 1.0 / (dr * dr + si * si); /* 1 / (s - l), l real */
      e1r = dr * scale;
      e1i = -si * scale;
    }
    double s1 = fabs(e1r) + fabs(e1i), s2 = fabs(e2r) + fabs(e2i);
    for (size_t c = 0; c < pm; ++c) {
      re[c] += first[c] * e1r + second[c] * e2r;
      im[c] += first[c] * e1i + second[c] * e2i;
      bound[c] += fabs(first[c]) * s1 + fabs(second[c]) * s2;
    }
  }
  /* The sum is only as good as its terms are not much larger than it: far
   * above the poles the residues of a channel of high relative degree
   * cancel to a small H. Each output is measured against its largest
   * channel at this point (outputs have their own units); a cancellation
   * beyond KIWI__MODAL_MAX_CANCEL sends the point to the Schur form. */
  size_t m = md->inputs;
  for (size_t i = 0; i < pm / m; ++i) {
    double largest = 0.0, worst = 0.0;
    for (size_t j = 0; j < m; ++j) {
      size_t c = i * m + j;
      largest = fmax(largest, fabs(re[c]) + fabs(im[c]));
      worst = fmax(worst, bound[c]);
    }
    if (!(worst <= KIWI__MODAL_MAX_CANCEL * largest) && worst > 0.0) {
      return KIWI__MODAL_UNFIT;
    }
  }
  return KIWI_OK;
}

void kiwi__modal_close(kiwi__modal *md) {
  free(md->block);
  md->block = NULL;
}
