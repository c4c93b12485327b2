/*
 * Matched pole-zero discretisation, channel by channel on each channel's
 * minimal zero-pole-gain form (channel.h): poles and zeros map by
 * z = e^(sT); all but one of the zeros at infinity map to z = -1 (the
 * result stays strictly proper when the channel is); the gain follows
 * MATLAB's rule: with k = (poles at s = 0) - (zeros at s = 0), counted as
 * multiplicities with the rank tolerance,
 *     lim s->0 s^k H(s) = lim z->1 ((z - 1) / T)^k H_d(z),
 * i.e. the DC gain with the integrators (or differentiators) removed. Each
 * factor 1 - e^(rT) is formed with expm1, so a tiny T loses no digits, and
 * nothing iterates. Each channel is realised in controllable canonical
 * form and the realisations are stacked side by side. The result is not
 * minimal (its order is the sum of the channel orders) but keeps every
 * channel exactly as computed: a minimal realisation mixes the channels'
 * modes, and the rounding then couples the wheel-angle integrators at
 * z = 1 weakly into the speed channels, whose response near DC it spoils.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sampling/sampling_internal.h"
#include "analysis/channel.h"
#include "kiwi/analysis.h"
#include "numeric/complex_value.h"
#include "numeric/dense.h"
#include "base/error.h"

/* 1 - e^(rT) for the complex root r = (re, im), without cancellation */
static double complex kiwi__one_minus_exp(double re, double im, double ts) {
  double a = re * ts, b = im * ts, half = sin(b / 2.0);
  return kiwi__complex(-(expm1(a) * cos(b) - 2.0 * half * half),
                       -exp(a) * sin(b));
}

typedef struct kiwi__stack {
  size_t order, m, p; /* order: states stacked so far */
  double *a, *b, *c;  /* column-major, leading dimensions cap, cap, lc */
  double *d;          /* p x m row-major */
  size_t cap, lc;
} kiwi__stack;

/* One discrete channel (i, j) of `order` poles: num (degree <= order) over
 * the monic den, in controllable canonical form at the end of the stack. */
static void kiwi__stack_channel(kiwi__stack *s, size_t i, size_t j,
                                const double *num, size_t num_degree,
                                const double *den, size_t order) {
  /* num padded to degree `order`: b_0 z^order + ... */
  double b0 = num_degree == order ? num[0] : 0.0;
  size_t at = s->order;
  for (size_t r = 0; r < order; ++r) {
    if (r + 1 < order) {
      s->a[(at + r + 1) * s->cap + at + r] = 1.0; /* superdiagonal */
    }
    /* last row: -a_order ... -a_1 */
    s->a[(at + r) * s->cap + at + order - 1] = -den[order - r];
    /* C: b_(order-r) - a_(order-r) b_0, where num is padded */
    size_t power = order - r; /* coefficient index in the padded num */
    size_t offset = order - num_degree;
    double bk = power >= offset ? num[power - offset] : 0.0;
    s->c[(at + r) * s->lc + i] = bk - den[power] * b0;
  }
  if (order > 0) {
    s->b[j * s->cap + at + order - 1] = 1.0;
  }
  s->d[i * s->m + j] += b0;
  s->order += order;
}

/* One channel (i, j): its discrete zeros, poles and gain; *order receives
 * its pole count (0 for a zero channel). */
static int kiwi__matched_channel(const kiwi_lti *sys, const kiwi__paths *paths,
                                 size_t i, size_t j, double ts, double *zd,
                                 size_t *nzd, double *pd, size_t *order,
                                 double *gain_d, double *roots, const char *who,
                                 kiwi_error *err) {
  kiwi__channel ch;
  size_t n = paths->n;
  double *zeros = roots, *poles = roots + 2 * n, gain = 0.0;
  size_t nz = 0;
  *order = 0;
  *nzd = 0;
  int status = kiwi__channel_create(&ch, sys, paths, i, j,
                                    KIWI_RANK_TOL_DEFAULT, who, err);
  if (status == KIWI_OK) {
    size_t zeros_at = 0, poles_at = 0; /* snapped to exactly s = 0 */
    status = kiwi__channel_zpk(&ch, zeros, &nz, poles, &gain, &zeros_at,
                               &poles_at, who, err);
  }
  size_t np = ch.order;
  kiwi__channel_free(&ch);
  *gain_d = gain;
  if (status != KIWI_OK || gain == 0.0 || np == 0) {
    return status;
  }
  /* lim s^k H(s) over the nonzero roots, times lim ((z-1)/T)^-k over the
   * mapped ones: k_d = k prod(-z)/prod(-p) T^k prod(1 - pd)/prod(1 - zd) */
  double complex k = gain;
  double integrators = 0.0; /* poles minus zeros at s = 0 */
  for (size_t q = 0; q < np + nz; ++q) {
    int is_pole = q < np;
    const double *r = is_pole ? poles + 2 * q : zeros + 2 * (q - np);
    double *d = is_pole ? pd + 2 * q : zd + 2 * (q - np);
    double magnitude = exp(r[0] * ts);
    d[0] = magnitude * cos(r[1] * ts);
    d[1] = magnitude * sin(r[1] * ts);
    if (!isfinite(d[0]) || !isfinite(d[1])) {
      return kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: matched: e^(sT) overflows for the %s %g%+gi of "
                        "channel (%zu,%zu)",
                        who, is_pole ? "pole" : "zero", r[0], r[1], i + 1,
                        j + 1);
    }
    if (r[0] == 0.0 && r[1] == 0.0) { /* at s = 0, exactly (snapped) */
      d[0] = 1.0;
      d[1] = 0.0;
      integrators += is_pole ? 1.0 : -1.0;
      continue;
    }
    double complex factor =
        kiwi__one_minus_exp(r[0], r[1], ts) / kiwi__complex(-r[0], -r[1]);
    k = is_pole ? k * factor : k / factor;
  }
  size_t nzm = nz;
  for (; np > nz && nzm < np - 1; ++nzm) { /* zeros at infinity -> -1 */
    zd[2 * nzm] = -1.0;
    zd[2 * nzm + 1] = 0.0;
    k /= 2.0; /* their factor 1 - (-1) */
  }
  k *= pow(ts, integrators);
  if (!isfinite(creal(k))) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: matched: the gain of channel (%zu,%zu) is not "
                      "finite at T = %g s",
                      who, i + 1, j + 1, ts);
  }
  *gain_d = creal(k);
  *nzd = nzm;
  *order = np;
  return KIWI_OK;
}

int kiwi__c2d_matched(kiwi_lti **out, const kiwi_lti *sys, double ts,
                      const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  kiwi__paths paths = {0, 0, 0, NULL, NULL};
  int status = kiwi__paths_create(&paths, sys, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t cap = p * m * n + 1, lc = (m > p ? m : p);
  kiwi__stack s = {0, m, p, NULL, NULL, NULL, NULL, cap, lc};
  double *block = calloc(cap * cap + cap * lc + lc * cap + p * m +
                             10 * (n + 2) + (n + 1) * 2,
                         sizeof(double));
  if (block == NULL) {
    kiwi__paths_free(&paths);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  s.a = block;
  s.b = s.a + cap * cap;
  s.c = s.b + cap * lc;
  s.d = s.c + lc * cap;
  double *zd = s.d + p * m, *pd = zd + 2 * (n + 2),
         *poly_work = pd + 2 * (n + 2);
  double *roots = poly_work + 2 * (n + 2), *num = roots + 4 * (n + 2),
         *den = num + (n + 1);
  for (size_t i = 0; status == KIWI_OK && i < p; ++i) {
    for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
      size_t np = 0, nzd = 0;
      double gain = 0.0;
      status = kiwi__matched_channel(sys, &paths, i, j, ts, zd, &nzd, pd, &np,
                                     &gain, roots, who, err);
      if (status != KIWI_OK || gain == 0.0) {
        continue;
      }
      kiwi__poly_from_roots(pd, np, 1.0, den, poly_work);
      kiwi__poly_from_roots(zd, nzd, gain, num, poly_work);
      kiwi__stack_channel(&s, i, j, num, nzd, den, np);
    }
  }
  kiwi__paths_free(&paths);
  size_t nr = s.order;
  if (status == KIWI_OK) {
    /* the stacked realisation, row-major (order 0: a static gain) */
    size_t order = nr;
    double *rm =
        calloc(order * order + order * m + p * order + 1, sizeof(double));
    if (rm == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
    } else {
      for (size_t r = 0; r < nr; ++r) {
        for (size_t c = 0; c < nr; ++c) {
          rm[r * order + c] = s.a[c * cap + r];
        }
        for (size_t c = 0; c < m; ++c) {
          rm[order * order + r * m + c] = s.b[c * cap + r];
        }
        for (size_t c = 0; c < p; ++c) {
          rm[order * order + order * m + c * order + r] = s.c[r * lc + c];
        }
      }
      status =
          kiwi__c2d_finish(out, sys, order, ts, rm, rm + order * order,
                           rm + order * order + order * m, s.d, 0, who, err);
      free(rm);
    }
  }
  free(block);
  return status;
}
