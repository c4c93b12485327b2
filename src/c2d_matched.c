/*
 * Matched pole-zero discretisation, channel by channel, with the rules of
 * GNU Octave's control package so that results compare: poles and zeros
 * map by z = e^(sT); all but one of the zeros at infinity map to z = -1
 * (the result stays strictly proper when the channel is); the gain is
 * matched at s = 0, z = 1, or, when a pole or zero lies within sqrt(eps) of
 * it, at the first real s = 0.1 k / T (k = 1, 2, ...) clear of them. Each
 * channel is realised in controllable canonical form and the realisations
 * are stacked side by side. The result is not minimal (its order is the sum
 * of the channel orders) but keeps every channel exactly as computed: a
 * minimal realisation (SLICOT TB01PD) mixes the channels' modes, and the
 * rounding then couples the wheel-angle integrators at z = 1 weakly into
 * the speed channels, whose response near DC it spoils.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "c2d_internal.h"
#include "dense.h"
#include "error.h"
#include "kiwi/transfer.h"

/* prod (x - r_k) over complex roots, x real, as (re, im) */
static void kiwi__prod(const double *roots, size_t count, double x, double *re,
                       double *im) {
  double pr = 1.0, pi = 0.0;
  for (size_t k = 0; k < count; ++k) {
    double fr = x - roots[2 * k], fi = -roots[2 * k + 1];
    double r = pr * fr - pi * fi;
    pi = pr * fi + pi * fr;
    pr = r;
  }
  *re = pr;
  *im = pi;
}

typedef struct kiwi__stack {
  size_t order, m, p;   /* order: states stacked so far */
  double *a, *b, *c;    /* column-major, leading dimensions cap, cap, lc */
  double *d;            /* p x m row-major */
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

int kiwi__c2d_matched(kiwi_lti **out, const kiwi_lti *sys, double ts,
                      const char *who, kiwi_error *err) {
  kiwi_transfer *t = NULL;
  int status = kiwi_transfer_create(&t, sys, NULL, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = kiwi_lti_states(sys), m = kiwi_lti_inputs(sys),
         p = kiwi_lti_outputs(sys);
  size_t cap = p * m * n + 1, lc = (m > p ? m : p);
  kiwi__stack s = {0, m, p, NULL, NULL, NULL, NULL, cap, lc};
  double *block = calloc(cap * cap + cap * lc + lc * cap + p * m +
                             6 * (n + 2) + (n + 1) * 2,
                         sizeof(double));
  if (block == NULL) {
    kiwi_transfer_free(t);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  s.a = block;
  s.b = s.a + cap * cap;
  s.c = s.b + cap * lc;
  s.d = s.c + lc * cap;
  double *zd = s.d + p * m, *pd = zd + 2 * (n + 2), *poly_work = pd + 2 * (n + 2);
  double *num = poly_work + 2 * (n + 2), *den = num + (n + 1);
  double tol = sqrt(DBL_EPSILON);
  for (size_t i = 0; status == KIWI_OK && i < p; ++i) {
    for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
      kiwi_zpk_view v;
      (void)kiwi_transfer_zpk(t, i, j, &v, NULL);
      if (v.gain == 0.0) {
        continue;
      }
      size_t np = v.pole_count, nz = v.zero_count;
      for (size_t k = 0; k < np + nz; ++k) {
        const double *r = k < np ? v.poles + 2 * k : v.zeros + 2 * (k - np);
        double *d = k < np ? pd + 2 * k : zd + 2 * (k - np);
        double magnitude = exp(r[0] * ts);
        d[0] = magnitude * cos(r[1] * ts);
        d[1] = magnitude * sin(r[1] * ts);
        if (!isfinite(d[0]) || !isfinite(d[1])) {
          status = kiwi__fail(err, KIWI_ENUMERIC,
                              "%s: matched: e^(sT) overflows for the %s %g%+gi "
                              "of channel (%zu,%zu)",
                              who, k < np ? "pole" : "zero", r[0], r[1], i + 1,
                              j + 1);
          break;
        }
      }
      if (status != KIWI_OK) {
        break;
      }
      size_t nzd = nz;
      for (; np > nz && nzd < np - 1; ++nzd) { /* zeros at infinity -> -1 */
        zd[2 * nzd] = -1.0;
        zd[2 * nzd + 1] = 0.0;
      }
      double wc = 0.0;
      for (int moved = 1; moved;) { /* clear of poles and zeros */
        moved = 0;
        for (size_t k = 0; k < np + nz; ++k) {
          const double *r = k < np ? v.poles + 2 * k : v.zeros + 2 * (k - np);
          /* in the s-plane (Octave's rule) and in the z-plane, where at
           * tiny T a root near s = 0 maps to z = 1 within rounding */
          double zr = exp(r[0] * ts) * cos(r[1] * ts) - exp(wc * ts);
          double zi = exp(r[0] * ts) * sin(r[1] * ts);
          if (hypot(r[0] - wc, r[1]) < tol || hypot(zr, zi) < tol) {
            wc += 0.1 / ts;
            moved = 1;
            break;
          }
        }
      }
      double wd = exp(wc * ts);
      double zr, zi, pr, pi, dzr, dzi, dpr, dpi;
      kiwi__prod(v.zeros, nz, wc, &zr, &zi);
      kiwi__prod(v.poles, np, wc, &pr, &pi);
      kiwi__prod(pd, np, wd, &dpr, &dpi);
      kiwi__prod(zd, nzd, wd, &dzr, &dzi);
      /* k_d = k (zc / pc) (dp / dz), real by conjugate symmetry */
      double ratio_r = zr * dpr - zi * dpi, ratio_i = zr * dpi + zi * dpr;
      double denom_r = pr * dzr - pi * dzi, denom_i = pr * dzi + pi * dzr;
      double gain = v.gain * (ratio_r * denom_r + ratio_i * denom_i) /
                    (denom_r * denom_r + denom_i * denom_i);
      if (!isfinite(gain)) {
        status = kiwi__fail(err, KIWI_ENUMERIC,
                            "%s: matched: the gain of channel (%zu,%zu) is "
                            "not finite at T = %g s",
                            who, i + 1, j + 1, ts);
        break;
      }
      kiwi__poly_from_roots(pd, np, 1.0, den, poly_work);
      kiwi__poly_from_roots(zd, nzd, gain, num, poly_work);
      kiwi__stack_channel(&s, i, j, num, nzd, den, np);
    }
  }
  size_t nr = s.order;
  if (status == KIWI_OK) {
    /* the stacked realisation, row-major; order 0 becomes one unreachable
     * state at z = 0 so that the system still has a state */
    size_t order = nr > 0 ? nr : 1;
    double *rm = calloc(order * order + order * m + p * order, sizeof(double));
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
      status = kiwi__c2d_finish(out, sys, order, ts, rm, rm + order * order,
                                rm + order * order + order * m, s.d, 0, who,
                                err);
      free(rm);
    }
  }
  free(block);
  kiwi_transfer_free(t);
  return status;
}
