/*
 * Transfer matrix by the pole-zero method (Varga and Sima, 1981): SLICOT
 * TB04CD gives every channel's poles, zeros and gain on its own minimal
 * realisation; near pole-zero pairs are then cancelled, and the polynomials
 * are expanded from the remaining roots in complex arithmetic (their
 * imaginary parts cancel because the roots come in conjugate pairs).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dense.h"
#include "error.h"
#include "kiwi/transfer.h"
#include "slicot.h"

struct kiwi_transfer {
  size_t n, p, m; /* channel (i, j) has index i * m + j */
  double ts;
  size_t *zero_count, *pole_count;
  double *gain;
  double *zeros, *poles; /* 2 n doubles a channel */
  double *num, *den;     /* n + 1 doubles a channel */
  double *block;
};

void kiwi_transfer_free(kiwi_transfer *t) {
  if (t != NULL) {
    free(t->zero_count);
    free(t->block);
    free(t);
  }
}

size_t kiwi_transfer_outputs(const kiwi_transfer *t) { return t ? t->p : 0; }
size_t kiwi_transfer_inputs(const kiwi_transfer *t) { return t ? t->m : 0; }
double kiwi_transfer_ts(const kiwi_transfer *t) { return t ? t->ts : 0.0; }

static int kiwi__transfer_alloc(kiwi_transfer **out, size_t n, size_t p,
                                size_t m, const char *who, kiwi_error *err) {
  kiwi_transfer *t = calloc(1, sizeof *t);
  size_t channels = p * m;
  if (t != NULL) {
    t->zero_count = malloc(2 * channels * sizeof(size_t));
    t->block = malloc(channels * (1 + 4 * n + 2 * (n + 1)) * sizeof(double));
  }
  if (t == NULL || t->zero_count == NULL || t->block == NULL) {
    kiwi_transfer_free(t);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu channels",
                      who, channels);
  }
  t->n = n;
  t->p = p;
  t->m = m;
  t->pole_count = t->zero_count + channels;
  t->gain = t->block;
  t->zeros = t->gain + channels;
  t->poles = t->zeros + channels * 2 * n;
  t->num = t->poles + channels * 2 * n;
  t->den = t->num + channels * (n + 1);
  *out = t;
  return KIWI_OK;
}

/*
 * Zeros at infinity. Where a channel's leading Markov parameter is rounding
 * noise, TB04CD returns a zero of enormous magnitude (5e13 for the Ethon's
 * i_1 / u_2) with a tiny gain. A zero beyond KIWI__INFINITE_ZERO (1e8) times the
 * channel's largest pole acts only far beyond every mode: it counts as a
 * zero at infinity, its factor (s - z), constant over any band of interest,
 * folded into the gain (-z for a real zero, |z|^2 for a conjugate pair).
 */
#define KIWI__INFINITE_ZERO 1e8

static void kiwi__drop_infinite_zeros(double *zeros, size_t *nz,
                                      const double *poles, size_t np,
                                      double *gain) {
  double scale = 1.0;
  for (size_t k = 0; k < np; ++k) {
    scale = fmax(scale, hypot(poles[2 * k], poles[2 * k + 1]));
  }
  size_t kept = 0;
  for (size_t k = 0; k < *nz; ++k) {
    double re = zeros[2 * k], im = zeros[2 * k + 1];
    if (hypot(re, im) > KIWI__INFINITE_ZERO * scale) {
      /* a pair folds as |z|^2: both members fold as -z each, and
       * (-z)(-conj z) = |z|^2 is real */
      *gain *= im == 0.0 ? -re : (im > 0.0 ? re * re + im * im : 1.0);
      continue;
    }
    zeros[2 * kept] = re;
    zeros[2 * kept + 1] = im;
    ++kept;
  }
  *nz = kept;
}

/* Removes pole-zero pairs with |p - z| <= tol * max(1, |p|), nearest
 * first: a simple root is accurate to that relative precision. */
static void kiwi__cancel_pairs(double *zeros, size_t *nz, double *poles,
                               size_t *np, double tol) {
  size_t k = 0;
  while (k < *nz) {
    size_t best = *np;
    double best_distance = (double)INFINITY;
    for (size_t l = 0; l < *np; ++l) {
      double d = hypot(zeros[2 * k] - poles[2 * l],
                       zeros[2 * k + 1] - poles[2 * l + 1]);
      if (d < best_distance) {
        best_distance = d;
        best = l;
      }
    }
    if (best < *np &&
        best_distance <=
            tol * fmax(1.0, hypot(poles[2 * best], poles[2 * best + 1]))) {
      memmove(zeros + 2 * k, zeros + 2 * k + 2,
              2 * (*nz - k - 1) * sizeof(double));
      memmove(poles + 2 * best, poles + 2 * best + 2,
              2 * (*np - best - 1) * sizeof(double));
      --*nz;
      --*np;
    } else {
      ++k;
    }
  }
}

/*
 * Multiple roots. A root of multiplicity k is perturbed by about
 * (eps ||A||)^(1/k): a double zero at 0 next to a double pole there comes
 * out as +-3e-6i and two poles near 1e-14 for the Kiwi model. Roots closer
 * than tol * max(1, largest pole magnitude), tol = sqrt(eps), are grouped (single linkage;
 * the poles set the scale, since a zero can be spuriously huge where the
 * leading Markov parameter is rounding noise); a group of three or more
 * roots that holds both kinds is a multiple root: as many pairs as possible
 * cancel and the surplus stays, at the mean of its kind. Groups of one pole
 * and one zero are left to kiwi__cancel_pairs, which is strict. Groups are
 * symmetric about the real axis because the roots are, so conjugate pairs
 * stay together.
 */
static void kiwi__cancel_multiple(double *zeros, size_t *nz, double *poles,
                                  size_t *np, double tol, double *work,
                                  size_t *group) {
  size_t total = *nz + *np;
  size_t *queue = group + total;
  double scale = 1.0;
  for (size_t k = 0; k < *np; ++k) {
    scale = fmax(scale, hypot(poles[2 * k], poles[2 * k + 1]));
  }
  double limit = tol * scale;
  for (size_t k = 0; k < total; ++k) { /* roots side by side in work */
    const double *r = k < *nz ? zeros + 2 * k : poles + 2 * (k - *nz);
    work[2 * k] = r[0];
    work[2 * k + 1] = r[1];
    group[k] = total; /* unassigned */
  }
  size_t kept_zeros = 0, kept_poles = 0;
  for (size_t seed = 0; seed < total; ++seed) {
    if (group[seed] != total) {
      continue;
    }
    group[seed] = seed;
    size_t head = 0, tail = 0;
    queue[tail++] = seed; /* single linkage, breadth first: O(total^2) */
    while (head < tail) {
      size_t a = queue[head++];
      for (size_t b = 0; b < total; ++b) {
        if (group[b] == total &&
            hypot(work[2 * a] - work[2 * b], work[2 * a + 1] - work[2 * b + 1]) <=
                limit) {
          group[b] = seed;
          queue[tail++] = b;
        }
      }
    }
    size_t count[2] = {0, 0};
    double mean[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    for (size_t k = 0; k < total; ++k) {
      if (group[k] == seed) {
        int pole = k >= *nz;
        ++count[pole];
        mean[pole][0] += work[2 * k];
        mean[pole][1] += work[2 * k + 1];
      }
    }
    int merge = count[0] > 0 && count[1] > 0 && count[0] + count[1] >= 3;
    for (int pole = 0; pole < 2; ++pole) {
      size_t keep = merge ? (count[pole] > count[1 - pole]
                                 ? count[pole] - count[1 - pole]
                                 : 0)
                          : count[pole];
      double *out = pole ? poles : zeros;
      size_t *kept = pole ? &kept_poles : &kept_zeros;
      size_t seen = 0;
      for (size_t k = 0; k < total && seen < keep; ++k) {
        if (group[k] == seed && (k >= *nz) == pole) {
          out[2 * *kept] = merge ? mean[pole][0] / (double)count[pole] : work[2 * k];
          out[2 * *kept + 1] =
              merge ? mean[pole][1] / (double)count[pole] : work[2 * k + 1];
          ++*kept;
          ++seen;
        }
      }
    }
  }
  *nz = kept_zeros;
  *np = kept_poles;
}

static int kiwi__tb04cd(kiwi_transfer *t, const kiwi_lti *sys,
                        const kiwi_analysis_options *opt, const char *who,
                        kiwi_error *err) {
  kiwi__colsys cs;
  int status = kiwi__system_colmajor(sys, 0, &cs, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = cs.n, m = cs.m, p = cs.p, channels = p * m;
  size_t big = n + (n > p ? n : p) > n * (2 * n + 3) ? n + (n > p ? n : p)
                                                     : n * (2 * n + 3);
  kiwi__fint ldwork = (kiwi__fint)(n * (n + p) + big + 64 * n + 1);
  double *work = malloc(((size_t)ldwork + 4 * channels * n) * sizeof(double));
  kiwi__fint *ints = malloc((2 * channels + n + 1) * sizeof(kiwi__fint));
  if (work == NULL || ints == NULL) {
    free(work);
    free(ints);
    kiwi__system_free(&cs);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *zr = work + ldwork, *zi = zr + channels * n, *pr = zi + channels * n,
         *pi = pr + channels * n;
  double *gains = t->gain; /* column-major p x m, reordered below */
  double *gains_cm = malloc(channels * sizeof(double));
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = (kiwi__fint)p;
  kiwi__fint info = 0, *nz = ints, *np = ints + channels, *iwork = np + channels;
  if (gains_cm == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  } else {
    tb04cd_("D", opt->balance ? "S" : "N", &fn, &fm, &fp, &fn, cs.a, &fn, cs.b,
            &fn, cs.c, &fp, cs.d, &fp, nz, &fp, np, &fp, zr, zi, pr, pi,
            gains_cm, &fp, &opt->rank_tol, iwork, work, &ldwork, &info, 1, 1);
    if (info != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: SLICOT TB04CD info = %d (the QR algorithm did "
                          "not converge)",
                          who, info);
    }
  }
  for (size_t i = 0; status == KIWI_OK && i < p; ++i) {
    for (size_t j = 0; j < m; ++j) {
      size_t c = i * m + j, f = j * p + i; /* ours, Fortran's */
      /* TB04CD leaves GAINS(i,j) unset for a channel of minimal order 0:
       * such a channel is the static gain D(i,j) */
      gains[c] = np[f] > 0 ? gains_cm[f] : cs.d[f];
      t->zero_count[c] = (size_t)nz[f];
      t->pole_count[c] = (size_t)np[f];
      for (size_t k = 0; k < n; ++k) {
        t->zeros[2 * n * c + 2 * k] = k < t->zero_count[c] ? zr[f * n + k] : 0.0;
        t->zeros[2 * n * c + 2 * k + 1] = k < t->zero_count[c] ? zi[f * n + k] : 0.0;
        t->poles[2 * n * c + 2 * k] = k < t->pole_count[c] ? pr[f * n + k] : 0.0;
        t->poles[2 * n * c + 2 * k + 1] = k < t->pole_count[c] ? pi[f * n + k] : 0.0;
      }
    }
  }
  free(gains_cm);
  free(work);
  free(ints);
  kiwi__system_free(&cs);
  return status;
}

static void kiwi__drop_negligible(kiwi_transfer *t, const double *poles,
                                  size_t n);

int kiwi_transfer_create(kiwi_transfer **out, const kiwi_lti *sys,
                         const kiwi_analysis_options *options,
                         kiwi_error *err) {
  const char *who = "kiwi_transfer_create";
  if (out == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: out is NULL", who);
  }
  *out = NULL;
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  kiwi_analysis_options opt;
  int status = kiwi__resolve_options(options, &opt, who, err);
  kiwi_transfer *t = NULL;
  size_t n = kiwi_lti_states(sys);
  if (status == KIWI_OK) {
    status = kiwi__transfer_alloc(&t, n, kiwi_lti_outputs(sys),
                                  kiwi_lti_inputs(sys), who, err);
  }
  if (status == KIWI_OK) {
    t->ts = kiwi_lti_ts(sys);
    status = kiwi__tb04cd(t, sys, &opt, who, err);
  }
  double *work =
      status == KIWI_OK ? malloc(4 * (n + 1) * sizeof(double) + 4 * n * sizeof(size_t))
                        : NULL;
  double *system_poles = status == KIWI_OK ? malloc(2 * n * sizeof(double)) : NULL;
  if (status == KIWI_OK && system_poles != NULL) {
    status = kiwi_lti_poles(sys, system_poles, n, err);
  }
  if (status == KIWI_OK && (work == NULL || system_poles == NULL)) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  for (size_t c = 0; status == KIWI_OK && c < t->p * t->m; ++c) {
    double *zeros = t->zeros + 2 * n * c, *poles = t->poles + 2 * n * c;
    if (t->gain[c] == 0.0) { /* the zero channel: no roots at all */
      t->zero_count[c] = 0;
      t->pole_count[c] = 0;
    }
    kiwi__drop_infinite_zeros(zeros, &t->zero_count[c], poles,
                              t->pole_count[c], &t->gain[c]);
    kiwi__cancel_pairs(zeros, &t->zero_count[c], poles, &t->pole_count[c],
                       opt.cancel_tol);
    if (opt.cancel_tol > 0.0) { /* 0: exact cancellations only */
      kiwi__cancel_multiple(zeros, &t->zero_count[c], poles,
                            &t->pole_count[c], sqrt(DBL_EPSILON), work,
                            (size_t *)(work + 4 * (n + 1)));
    }
    kiwi__sort_complex(zeros, t->zero_count[c]);
    kiwi__sort_complex(poles, t->pole_count[c]);
  }
  if (status == KIWI_OK) {
    kiwi__drop_negligible(t, system_poles, n);
  }
  for (size_t c = 0; status == KIWI_OK && c < t->p * t->m; ++c) {
    kiwi__poly_from_roots(t->zeros + 2 * n * c, t->zero_count[c], t->gain[c],
                          t->num + (n + 1) * c, work);
    kiwi__poly_from_roots(t->poles + 2 * n * c, t->pole_count[c], 1.0,
                          t->den + (n + 1) * c, work);
  }
  free(system_poles);
  free(work);
  if (status != KIWI_OK) {
    kiwi_transfer_free(t);
    return status;
  }
  *out = t;
  return KIWI_OK;
}

/* |k prod(s - z) / prod(s - p)| at the complex point s */
static double kiwi__zpk_magnitude(const kiwi_transfer *t, size_t c, double sr,
                                  double si) {
  double value = fabs(t->gain[c]);
  const double *z = t->zeros + 2 * t->n * c, *p = t->poles + 2 * t->n * c;
  for (size_t k = 0; k < t->zero_count[c]; ++k) {
    value *= hypot(sr - z[2 * k], si - z[2 * k + 1]);
  }
  for (size_t k = 0; k < t->pole_count[c]; ++k) {
    value /= hypot(sr - p[2 * k], si - p[2 * k + 1]);
  }
  return value;
}

/*
 * Negligible channels. A channel that is zero by structure (the Kiwi
 * model's v_xi / u_2) stops being exactly zero once sampling has rounded
 * its symmetric paths differently; TB04CD then keeps it as noise, with
 * poles, an integrator among them. A channel whose response on the
 * system's band (eight points from 1e-3 to 10 times the largest pole
 * magnitude on the imaginary axis, or from pi/1000 to pi around the unit
 * circle: away from the integrators, where noise poles and zeros fail to
 * cancel) stays below 1e-13 of the largest response of its output row is
 * set to zero.
 */
static void kiwi__drop_negligible(kiwi_transfer *t, const double *poles,
                                  size_t n) {
  double rho = 1.0;
  for (size_t k = 0; k < n; ++k) {
    rho = fmax(rho, hypot(poles[2 * k], poles[2 * k + 1]));
  }
  enum { POINTS = 8 };
  double pr[POINTS], pi[POINTS];
  for (int k = 0; k < POINTS; ++k) {
    double f = pow(10.0, -3.0 + 4.0 * k / (POINTS - 1.0)); /* 1e-3 .. 10 */
    if (t->ts > 0.0) {
      double angle = 3.14159265358979323846 * fmin(1.0, f); /* pi/1000 .. pi */
      pr[k] = cos(angle);
      pi[k] = sin(angle);
    } else {
      pr[k] = 0.0;
      pi[k] = f * rho;
    }
  }
  for (size_t i = 0; i < t->p; ++i) {
    double row = 0.0;
    for (size_t j = 0; j < t->m; ++j) {
      for (int k = 0; k < POINTS; ++k) {
        row = fmax(row, kiwi__zpk_magnitude(t, i * t->m + j, pr[k], pi[k]));
      }
    }
    for (size_t j = 0; row > 0.0 && j < t->m; ++j) {
      size_t c = i * t->m + j;
      double size = 0.0;
      for (int k = 0; k < POINTS; ++k) {
        size = fmax(size, kiwi__zpk_magnitude(t, c, pr[k], pi[k]));
      }
      if (size <= 1e-13 * row) {
        t->gain[c] = 0.0;
        t->zero_count[c] = 0;
        t->pole_count[c] = 0;
      }
    }
  }
}

static int kiwi__channel(const kiwi_transfer *t, size_t output, size_t input,
                         const void *view, const char *who, kiwi_error *err) {
  if (t == NULL || view == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      t == NULL ? "transfer" : "view");
  }
  if (output >= t->p || input >= t->m) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: channel (output %zu, input %zu) outside %zu x %zu",
                      who, output, input, t->p, t->m);
  }
  return KIWI_OK;
}

int kiwi_transfer_zpk(const kiwi_transfer *t, size_t output, size_t input,
                      kiwi_zpk_view *view, kiwi_error *err) {
  int status = kiwi__channel(t, output, input, view, "kiwi_transfer_zpk", err);
  if (status == KIWI_OK) {
    size_t c = output * t->m + input;
    view->zero_count = t->zero_count[c];
    view->pole_count = t->pole_count[c];
    view->zeros = t->zeros + 2 * t->n * c;
    view->poles = t->poles + 2 * t->n * c;
    view->gain = t->gain[c];
  }
  return status;
}

int kiwi_transfer_tf(const kiwi_transfer *t, size_t output, size_t input,
                     kiwi_tf_view *view, kiwi_error *err) {
  int status = kiwi__channel(t, output, input, view, "kiwi_transfer_tf", err);
  if (status == KIWI_OK) {
    size_t c = output * t->m + input;
    view->num_degree = t->zero_count[c];
    view->den_degree = t->pole_count[c];
    view->num = t->num + (t->n + 1) * c;
    view->den = t->den + (t->n + 1) * c;
  }
  return status;
}
