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
 * Far above the poles (|s| > the spectral radius) the residues of a channel
 * of relative degree d cancel to H ~ C A^(d-1) B / s^d, and the sum loses
 * digits as (|s| / |lambda|)^(d-1). There the first q Markov parameters
 * M_i = C A^i B are taken out, exactly:
 *     H(s) = D + sum_(i<q) M_i / s^(i+1) + s^-q sum_k R_k lambda_k^q / (s -
 * lambda_k), the weighted residues coming from Ct L^q. Each evaluation also
 * sums the sizes of its terms, and a point where an output's terms exceed its
 * largest channel by KIWI__MODAL_MAX_CANCEL goes to the Schur form.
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
/* the Markov parameters taken out of the sum above the poles: enough for
 * the Kiwi models' relative degree of 3 (voltage to wheel angle) */
#define KIWI__MODAL_DEFLATE 3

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

/* out = C X, row-major p x k, for C column-major p x n and X column-major
 * n x k */
static void kiwi__c_times(const double *c, size_t p, size_t n, const double *x,
                          size_t k, double *out) {
  for (size_t i = 0; i < p; ++i) {
    for (size_t j = 0; j < k; ++j) {
      double sum = 0.0;
      for (size_t l = 0; l < n; ++l) {
        sum += c[l * p + i] * x[j * n + l];
      }
      out[i * k + j] = sum;
    }
  }
}

/* The per-eigenvalue coefficients of the modal sum from Ct (p x n) and Bt
 * (n x m): R = ct bt for a real eigenvalue, P and Q for a pair. */
static void kiwi__modal_terms(const kiwi__modal *md, const double *ct,
                              const double *bt, double *all_first,
                              double *all_second, size_t p, size_t m) {
  size_t n = md->n, pm = md->pairs;
  for (size_t k = 0; k < n; ++k) {
    double *first = all_first + k * pm, *second = all_second + k * pm;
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

/* Per eigenvalue (block) and output, the largest |coefficient| over the
 * output's channels: first the p of `first`, then the p of `second`. */
static void kiwi__modal_sizes(const kiwi__modal *md, const double *first,
                              const double *second, double *size, size_t p,
                              size_t m) {
  size_t pm = md->pairs;
  for (size_t k = 0; k < md->n; ++k) {
    for (size_t i = 0; i < p; ++i) {
      double f = 0.0, g = 0.0;
      for (size_t j = 0; j < m; ++j) {
        f = fmax(f, fabs(first[k * pm + i * m + j]));
        g = fmax(g, fabs(second[k * pm + i * m + j]));
      }
      size[k * 2 * p + i] = f;
      size[k * 2 * p + p + i] = g;
    }
  }
}

/* The workspace of a modal form: one block, carved into md's arrays and
 * the two scratch matrices vr and winv (n x n), ct (p x n) and bt (n x m)
 * returned through the pointers. Zeroed: a pair's second row of
 * coefficients is never written. */
static int kiwi__modal_alloc(kiwi__modal *md, size_t n, size_t m, size_t p,
                             double **vr, double **winv, double **ct,
                             double **bt, const char *who, kiwi_error *err) {
  size_t pm = p * m;
  md->block = calloc((2 * n + 4 * n * pm + 2 * n * n + n * (m + p) + p +
                      KIWI__MODAL_DEFLATE * (pm + p) + 4 * n * p + n + 1),
                     sizeof(double));
  if (md->block == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  md->wr = md->block;
  md->wi = md->wr + n;
  md->first = md->wi + n;          /* n x pm: R, or P of a pair's first row */
  md->second = md->first + n * pm; /* n x pm: Q of a pair's first row */
  *vr = md->second + n * pm;
  *winv = *vr + n * n;
  *ct = *winv + n * n;
  *bt = *ct + p * n; /* p x n, n x m row-major */
  md->bound = *bt + n * m;
  md->high_first = md->bound + p;
  md->high_second = md->high_first + n * pm;
  md->markov = md->high_second + n * pm;
  md->markov_size = md->markov + KIWI__MODAL_DEFLATE * pm;
  md->size = md->markov_size + KIWI__MODAL_DEFLATE * p;
  md->high_size = md->size + 2 * n * p;
  md->merged = md->high_size + 2 * n * p;
  return KIWI_OK;
}

/* The deflated form's output terms: each block of Ct (p x n, the modal
 * output matrix) times L^KIWI__MODAL_DEFLATE, L the block's eigenvalue as
 * a 1 x 1 or 2 x 2 real matrix, in place. */
static void kiwi__modal_deflate_outputs(const kiwi__modal *md, double *ct,
                                        size_t n, size_t p) {
  for (size_t k = 0; k < n; ++k) {
    int pair = md->wi[k] > 0.0 && k + 1 < n;
    for (size_t i = 0; i < p; ++i) {
      double c1 = ct[i * n + k], c2 = pair ? ct[i * n + k + 1] : 0.0;
      for (int q = 0; q < KIWI__MODAL_DEFLATE; ++q) { /* [c1 c2] L */
        double a = md->wr[k], b = pair ? md->wi[k] : 0.0;
        double next1 = c1 * a - c2 * b, next2 = c1 * b + c2 * a;
        c1 = next1;
        c2 = pair ? next2 : 0.0;
      }
      ct[i * n + k] = c1;
      if (pair) {
        ct[i * n + k + 1] = c2;
      }
    }
    k += (size_t)pair;
  }
}

/* The Markov parameters C A^i B, i < KIWI__MODAL_DEFLATE, into md->markov
 * (pm each), from the column-major system. */
static int kiwi__modal_markov(kiwi__modal *md, const kiwi__colsys *cs,
                              const char *who, kiwi_error *err) {
  size_t n = cs->n, m = cs->m, p = cs->p, pm = p * m;
  double *x = malloc(2 * n * m * sizeof(double) + 1);
  if (x == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  for (size_t q = 0; q < KIWI__MODAL_DEFLATE; ++q) {
    double *now = x + (q % 2) * n * m, *next = x + ((q + 1) % 2) * n * m;
    if (q == 0) {
      memcpy(now, cs->b, n * m * sizeof(double)); /* column-major B */
    }
    kiwi__c_times(cs->c, p, n, now, m, md->markov + q * pm);
    for (size_t j = 0; j < m; ++j) { /* next = A now */
      for (size_t i = 0; i < n; ++i) {
        double sum = 0.0;
        for (size_t l = 0; l < n; ++l) {
          sum += cs->a[l * n + i] * now[j * n + l];
        }
        next[j * n + i] = sum;
      }
    }
  }
  free(x);
  return KIWI_OK;
}

/* Equal real eigenvalues (the Kiwi wheel angles' three zeros) as one term,
 * their coefficients summed into the first of them; then the terms' and
 * the Markov parameters' sizes. */
static void kiwi__modal_merge_and_size(kiwi__modal *md, size_t n, size_t m,
                                       size_t p) {
  size_t pm = p * m;
  for (size_t k = 0; k < n; ++k) {
    md->merged[k] = 0.0;
    for (size_t k0 = 0; md->wi[k] == 0.0 && k0 < k; ++k0) {
      if (md->wi[k0] == 0.0 && md->wr[k0] == md->wr[k] &&
          md->merged[k0] == 0.0 && (k0 == 0 || md->wi[k0 - 1] <= 0.0)) {
        for (size_t c = 0; c < pm; ++c) {
          md->first[k0 * pm + c] += md->first[k * pm + c];
          md->high_first[k0 * pm + c] += md->high_first[k * pm + c];
        }
        md->merged[k] = 1.0;
        break;
      }
    }
  }
  kiwi__modal_sizes(md, md->first, md->second, md->size, p, m);
  kiwi__modal_sizes(md, md->high_first, md->high_second, md->high_size, p, m);
  for (size_t q = 0; q < KIWI__MODAL_DEFLATE; ++q) {
    for (size_t i = 0; i < p; ++i) {
      double most = 0.0;
      for (size_t j = 0; j < m; ++j) {
        most = fmax(most, fabs(md->markov[q * pm + i * m + j]));
      }
      md->markov_size[q * p + i] = most;
    }
  }
}

int kiwi__modal_open(kiwi__modal *md, const kiwi_lti *sys, const char *who,
                     kiwi_error *err) {
  memset(md, 0, sizeof *md);
  kiwi__colsys cs;
  int status = kiwi__system_colmajor(sys, 1, &cs, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = cs.n, m = cs.m, p = cs.p;
  md->n = n;
  md->pairs = p * m;
  md->ts = kiwi_lti_ts(sys);
  md->inputs = m;
  double *vr = NULL, *winv = NULL, *ct = NULL, *bt = NULL;
  status = kiwi__modal_alloc(md, n, m, p, &vr, &winv, &ct, &bt, who, err);
  if (status == KIWI_OK) {
    status = kiwi__modal_decompose(md, &cs, vr, winv, who, err);
  }
  if (status == KIWI_OK) {
    kiwi__c_times(cs.c, p, n, vr, n, ct); /* Ct = C V */
    for (size_t k = 0; k < n; ++k) {      /* Bt = V^-1 B */
      for (size_t j = 0; j < m; ++j) {
        double sum = 0.0;
        for (size_t l = 0; l < n; ++l) {
          sum += winv[l * n + k] * cs.b[j * n + l];
        }
        bt[k * m + j] = sum;
      }
    }
    kiwi__modal_terms(md, ct, bt, md->first, md->second, p, m);
    kiwi__modal_deflate_outputs(md, ct, n, p);
    kiwi__modal_terms(md, ct, bt, md->high_first, md->high_second, p, m);
    status = kiwi__modal_markov(md, &cs, who, err);
  }
  if (status == KIWI_OK) {
    kiwi__modal_merge_and_size(md, n, m, p);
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
  md->radius = largest;
  return KIWI_OK;
}

KIWI__CLONES
static int kiwi__modal_at_cloned(kiwi__modal *md, double sr, double si,
                                 double *re, double *im) {
  size_t n = md->n, pm = md->pairs;
  size_t m = md->inputs, p = pm / m;
  double *bound = md->bound; /* sum of the terms' sizes, per output */
  for (size_t c = 0; c < pm; ++c) {
    re[c] = 0.0;
    im[c] = 0.0;
  }
  for (size_t i = 0; i < p; ++i) {
    bound[i] = 0.0;
  }
  /* far above the poles, the deflated form (see the top of the file) */
  int high = sr * sr + si * si > md->radius * md->radius;
  const double *all_first = high ? md->high_first : md->first;
  const double *all_second = high ? md->high_second : md->second;
  for (size_t k = 0; k < n; ++k) {
    if (md->merged[k] != 0.0) {
      continue; /* summed into an equal eigenvalue's term */
    }
    double a = md->wr[k], b = md->wi[k];
    double dr = sr - a, di = si - b; /* s - lambda */
    double t2 = md->tiny * md->tiny; /* squares: hypot costs more than all */
    if (dr * dr + di * di <= t2 || dr * dr + (si + b) * (si + b) <= t2) {
      return KIWI_ESINGULAR; /* (numerically) on a pole */
    }
    const double *first = all_first + k * pm, *second = all_second + k * pm;
    size_t k_first = k; /* the block's first row, before a pair's ++k */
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
    if (k != k_first) { /* a pair */
      for (size_t c = 0; c < pm; ++c) {
        re[c] += first[c] * e1r + second[c] * e2r;
        im[c] += first[c] * e1i + second[c] * e2i;
      }
    } else { /* a real eigenvalue: second is 0 */
      for (size_t c = 0; c < pm; ++c) {
        re[c] += first[c] * e1r;
        im[c] += first[c] * e1i;
      }
    }
    /* the terms' sizes, per output: the largest of its channels */
    double s1 = fabs(e1r) + fabs(e1i), s2 = fabs(e2r) + fabs(e2i);
    const double *size = (high ? md->high_size : md->size) + k_first * 2 * p;
    for (size_t i = 0; i < p; ++i) {
      bound[i] += size[i] * s1 + size[p + i] * s2;
    }
  }
  if (high) { /* H - D = sum_i M_i / s^(i + 1) + (the sum above) / s^q */
    double mag2 = sr * sr + si * si;
    double inv_r = sr / mag2, inv_i = -si / mag2;
    double power_r[KIWI__MODAL_DEFLATE + 1], power_i[KIWI__MODAL_DEFLATE + 1];
    power_r[0] = 1.0; /* 1 / s^i */
    power_i[0] = 0.0;
    for (int q = 1; q <= KIWI__MODAL_DEFLATE; ++q) {
      power_r[q] = power_r[q - 1] * inv_r - power_i[q - 1] * inv_i;
      power_i[q] = power_r[q - 1] * inv_i + power_i[q - 1] * inv_r;
    }
    double tr = power_r[KIWI__MODAL_DEFLATE], ti = power_i[KIWI__MODAL_DEFLATE];
    double tsize = fabs(tr) + fabs(ti);
    for (size_t c = 0; c < pm; ++c) {
      double xr = re[c], xi = im[c];
      re[c] = xr * tr - xi * ti;
      im[c] = xr * ti + xi * tr;
    }
    for (size_t i = 0; i < p; ++i) {
      bound[i] *= tsize;
    }
    for (int q = 0; q < KIWI__MODAL_DEFLATE; ++q) {
      double pr = power_r[q + 1], pi = power_i[q + 1];
      double size = fabs(pr) + fabs(pi);
      const double *mq = md->markov + (size_t)q * pm;
      for (size_t c = 0; c < pm; ++c) {
        re[c] += mq[c] * pr;
        im[c] += mq[c] * pi;
      }
      for (size_t i = 0; i < p; ++i) {
        bound[i] += md->markov_size[(size_t)q * p + i] * size;
      }
    }
  }
  /* The sum is only as good as its terms are not much larger than it: far
   * above the poles the residues of a channel of high relative degree
   * cancel to a small H. Each output is measured against its largest
   * channel at this point (outputs have their own units); a cancellation
   * beyond KIWI__MODAL_MAX_CANCEL sends the point to the Schur form. */
  for (size_t i = 0; i < p; ++i) {
    double largest = 0.0;
    for (size_t j = 0; j < m; ++j) {
      size_t c = i * m + j;
      largest = fmax(largest, fabs(re[c]) + fabs(im[c]));
    }
    if (!(bound[i] <= KIWI__MODAL_MAX_CANCEL * largest) && bound[i] > 0.0) {
      return KIWI__MODAL_UNFIT;
    }
  }
  return KIWI_OK;
}

/* The clones' dispatcher stays local: GCC exports the resolver of a
 * non-static cloned function whatever its visibility. */
int kiwi__modal_at(kiwi__modal *md, double sr, double si, double *re,
                   double *im) {
  return kiwi__modal_at_cloned(md, sr, si, re, im);
}

void kiwi__modal_close(kiwi__modal *md) {
  free(md->block);
  md->block = NULL;
}
