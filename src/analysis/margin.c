/*
 * Gain, phase and delay margins (kiwi/margin.h): crossings found on a
 * logarithmic grid that reaches the loop's asymptotes, merged with the
 * frequencies where crossings were computed as zeros and fine grids over
 * the resonances (crossings.h), each sign change refined by bisection on
 * the exact response.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analysis_common.h"
#include "analysis/channel.h"
#include "analysis/crossings.h"
#include "analysis/response.h"
#include "base/buffer.h"
#include "base/constants.h"
#include "base/error.h"
#include "kiwi/connect.h"
#include "kiwi/frequency.h"
#include "kiwi/margin.h"

/* Grid density, points per decade, and the most decades the grid grows
 * by at either end while looking for the asymptotes. */
#define KIWI__PER_DECADE 100
#define KIWI__MAX_EXTENSION 30

/* L(w) of the SISO loop into *re, *im. */
static int kiwi__at(kiwi__response *r, double w, double *re, double *im) {
  int status = kiwi__response_at(r, w);
  *re = r->re[0];
  *im = r->im[0];
  return status;
}

/* The bisection of one bracketed sign change of f(w) = |L|^2 - 1 (gain)
 * or Im L / |L| (phase) on [lo, hi] (lo > 0), in log w, to rounding. */
static int kiwi__refine(kiwi__response *r, int gain, double lo, double hi,
                        double *w) {
  double re = 0.0, im = 0.0;
  if (kiwi__at(r, lo, &re, &im) != KIWI_OK) {
    return KIWI_ESINGULAR;
  }
  double f_lo = gain ? re * re + im * im - 1.0 : im / hypot(re, im);
  for (int k = 0; k < 200 && hi - lo > 2.0 * DBL_EPSILON * hi; ++k) {
    double mid = lo > 0.0 ? sqrt(lo * hi) : 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) {
      mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) {
        break;
      }
    }
    if (kiwi__at(r, mid, &re, &im) != KIWI_OK) {
      return KIWI_ESINGULAR;
    }
    double f = gain ? re * re + im * im - 1.0 : im / hypot(re, im);
    if ((f < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f;
    } else {
      hi = mid;
    }
  }
  *w = 0.5 * (lo + hi);
  return KIWI_OK;
}

/* Whether the loop is on its asymptote between w and w2 (a decade away):
 * the phase settled and |L| moving away from 1, so that no crossing lies
 * beyond. */
static int kiwi__settled(double re1, double im1, double re2, double im2) {
  double m1 = hypot(re1, im1), m2 = hypot(re2, im2);
  double turn = fabs(atan2(re1 * im2 - im1 * re2, re1 * re2 + im1 * im2));
  if (!(turn < 0.5 * KIWI__PI / 180.0)) {
    return 0;
  }
  if (m1 > 1.0 && m2 >= m1) {
    return 1;
  }
  return m1 < 1.0 && m2 <= m1;
}

/* The crossings' candidates, kept while scanning. */
typedef struct kiwi__best {
  double gain_margin, w_gain;   /* the gain margin closest to 0 dB */
  double phase_margin, w_phase; /* the smallest |phase margin| */
  double delay_margin;          /* the least delay margin */
} kiwi__best;

static void kiwi__phase_crossing(kiwi__best *b, double re, double im,
                                 double w) {
  double gm = 1.0 / hypot(re, im);
  if (!isfinite(b->gain_margin) || fabs(log(gm)) < fabs(log(b->gain_margin))) {
    b->gain_margin = gm;
    b->w_gain = w;
  }
}

static void kiwi__gain_crossing(kiwi__best *b, double re, double im, double w) {
  double pm = 180.0 + atan2(im, re) * (180.0 / KIWI__PI);
  if (pm > 180.0) {
    pm -= 360.0;
  }
  if (!isfinite(b->phase_margin) || fabs(pm) < fabs(b->phase_margin)) {
    b->phase_margin = pm;
    b->w_phase = w;
  }
  double lag = pm < 0.0 ? pm + 360.0 : pm; /* deg in [0, 360) */
  double dm = (lag * KIWI__PI / 180.0) / w;
  if (w > 0.0 && dm < b->delay_margin) {
    b->delay_margin = dm;
  }
}

/* Rounding noise of |L|^2 - 1 and of Im L, relative to |L|^2 + 1 and
 * |L|: a value within it has no sign. 1/(1 + s) has |L|^2 - 1 = -w^2,
 * rounding to 0 or to +-eps below w = 1e-8, and the scan must not see a
 * gain crossover there (python-control reports none). */
#define KIWI__SIGN_NOISE (64.0 * DBL_EPSILON)

/* The sign of a value with that noise: -1, 0 (no sign) or +1. */
static int kiwi__sign(double value, double scale) {
  if (fabs(value) <= KIWI__SIGN_NOISE * scale) {
    return 0;
  }
  return value < 0.0 ? -1 : 1;
}

static int kiwi__compare_doubles(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Offsets (relative) at which a computed crossing is bracketed: a root
 * a few ulps or, for a poorly conditioned zero, a few per mille away. */
static const double kiwi__around[4] = {1e-9, 1e-6, 1e-4, 1e-2};
/* Points per damping width around a resonance, and the widths covered. */
#define KIWI__PER_WIDTH 4
#define KIWI__WIDTHS 4

/* The frequencies to scan, ascending and distinct, in (floor, hi] (and
 * w >= lo except for hints): the logarithmic grid from lo to hi, every
 * hint with its brackets, and a fine grid across every resonance. floor
 * is the loop's resolution at s = 0 (kiwi__response's `tiny`): below it
 * a frequency is w = 0 to rounding, and a hint there is the noise of a
 * pole or zero at the origin (an integrator the loop's rounding moved a
 * little off it; which way differs from one BLAS to another). *out is
 * malloc'd. */
static int kiwi__scan_points(const kiwi__hint *hints, size_t hint_count,
                             double lo, double hi, double floor, double **out,
                             size_t *count) {
  size_t grid = (size_t)ceil(log10(hi / lo) * KIWI__PER_DECADE) + 1;
  size_t per_hint = 2 * KIWI__PER_WIDTH * KIWI__WIDTHS + 1;
  if (hint_count > (SIZE_MAX / sizeof(double) - grid) / per_hint) {
    return KIWI_ENOMEM;
  }
  double *w = malloc((grid + hint_count * per_hint) * sizeof(double));
  if (w == NULL) {
    return KIWI_ENOMEM;
  }
  size_t at = 0;
  for (size_t k = 0; k < grid; ++k) {
    w[at++] = k + 1 == grid ? hi : lo * pow(10.0, (double)k / KIWI__PER_DECADE);
  }
  for (size_t h = 0; h < hint_count; ++h) {
    double c = hints[h].w, width = hints[h].width;
    w[at++] = c;
    if (width == 0.0) {
      for (size_t k = 0; k < 4; ++k) {
        w[at++] = c * (1.0 - kiwi__around[k]);
        w[at++] = c * (1.0 + kiwi__around[k]);
      }
    } else {
      double step = fmax(width, 1e-12) / KIWI__PER_WIDTH;
      for (int k = 1; k <= KIWI__PER_WIDTH * KIWI__WIDTHS; ++k) {
        w[at++] = c * (1.0 - k * step);
        w[at++] = c * (1.0 + k * step);
      }
    }
  }
  qsort(w, at, sizeof(double), kiwi__compare_doubles);
  size_t kept = 0;
  for (size_t k = 0; k < at; ++k) {
    if (w[k] > floor && w[k] <= hi && (kept == 0 || w[k] > w[kept - 1])) {
      w[kept++] = w[k];
    }
  }
  *out = w;
  *count = kept;
  return KIWI_OK;
}

/* The scan of the points w: every sign change of |L|^2 - 1 and of Im L
 * between two points where it has a sign (kiwi__sign) is bisected, and
 * the crossings are recorded in *b. */
static int kiwi__scan(kiwi__response *r, const double *w, size_t count,
                      kiwi__best *b) {
  double gain_w = 0.0, phase_w = 0.0;
  int gain_sign = 0, phase_sign = 0;
  for (size_t k = 0; k < count; ++k) {
    double re = 0.0, im = 0.0, root = 0.0, cr = 0.0, ci = 0.0;
    if (kiwi__at(r, w[k], &re, &im) != KIWI_OK) {
      return KIWI_ESINGULAR;
    }
    double size2 = re * re + im * im;
    int g = kiwi__sign(size2 - 1.0, size2 + 1.0);
    int ph = kiwi__sign(im, sqrt(size2));
    if (g != 0 && gain_sign != 0 && g != gain_sign) {
      if (kiwi__refine(r, 1, gain_w, w[k], &root) != KIWI_OK ||
          kiwi__at(r, root, &cr, &ci) != KIWI_OK) {
        return KIWI_ESINGULAR;
      }
      kiwi__gain_crossing(b, cr, ci, root);
    }
    if (ph != 0 && phase_sign != 0 && ph != phase_sign) {
      if (kiwi__refine(r, 0, phase_w, w[k], &root) != KIWI_OK ||
          kiwi__at(r, root, &cr, &ci) != KIWI_OK) {
        return KIWI_ESINGULAR;
      }
      if (cr < 0.0) {
        kiwi__phase_crossing(b, cr, ci, root);
      }
    }
    if (g != 0) {
      gain_sign = g;
      gain_w = w[k];
    }
    if (ph != 0) {
      phase_sign = ph;
      phase_w = w[k];
    }
  }
  return KIWI_OK;
}

/* The scan's range [lo, hi]: the loop's frequency range grown a decade at
 * a time until the loop is on its asymptotes (kiwi__settled) at both
 * ends; hi is the Nyquist frequency of a discrete loop. */
static int kiwi__scan_range(kiwi__response *r, double ts, double *lo,
                            double *hi) {
  double re = 0.0, im = 0.0, re2 = 0.0, im2 = 0.0;
  for (int k = 0; k < KIWI__MAX_EXTENSION; ++k) {
    if (kiwi__at(r, *lo, &re, &im) != KIWI_OK ||
        kiwi__at(r, *lo / 10.0, &re2, &im2) != KIWI_OK) {
      return KIWI_ESINGULAR;
    }
    if (kiwi__settled(re, im, re2, im2) || *lo < 1e-280) {
      break;
    }
    *lo /= 10.0;
  }
  for (int k = 0; ts == 0.0 && k < KIWI__MAX_EXTENSION; ++k) {
    if (kiwi__at(r, *hi, &re, &im) != KIWI_OK ||
        kiwi__at(r, *hi * 10.0, &re2, &im2) != KIWI_OK) {
      return KIWI_ESINGULAR;
    }
    if (kiwi__settled(re, im, re2, im2) || *hi > 1e280) {
      break;
    }
    *hi *= 10.0;
  }
  return KIWI_OK;
}

/* The margins of the SISO system `loop`. */
static int kiwi__siso_margins(const kiwi_lti *loop, kiwi__best *b,
                              const char *who, kiwi_error *err) {
  b->gain_margin = (double)INFINITY;
  b->w_gain = (double)NAN;
  b->phase_margin = (double)INFINITY;
  b->w_phase = (double)NAN;
  b->delay_margin = (double)INFINITY;
  double ts = kiwi_lti_ts(loop);
  double lo = 0.0, hi = 0.0;
  int status = kiwi_lti_frequency_range(loop, &lo, &hi, err);
  if (status != KIWI_OK) {
    return status;
  }
  double nyquist = ts > 0.0 ? KIWI__PI / ts : (double)INFINITY;
  lo /= 100.0;
  hi = ts > 0.0 ? nyquist : hi * 100.0;
  kiwi__hint *hints = NULL;
  size_t hint_count = 0;
  status = kiwi__crossing_hints(loop, &hints, &hint_count, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__response r;
  status = kiwi__response_open(&r, loop, who, err);
  if (status != KIWI_OK) {
    free(hints);
    return status;
  }
  status = kiwi__scan_range(&r, ts, &lo, &hi);
  double *w = NULL;
  size_t count = 0;
  if (status == KIWI_OK && kiwi__scan_points(hints, hint_count, lo, hi, r.tiny,
                                             &w, &count) != KIWI_OK) {
    status = KIWI_ENOMEM;
  }
  if (status == KIWI_OK) {
    status = kiwi__scan(&r, w, count, b);
  }
  free(w);
  free(hints);
  double re = 0.0, im = 0.0;
  /* w = 0 and the Nyquist frequency, where L is real */
  if (status == KIWI_OK && kiwi__at(&r, 0.0, &re, &im) == KIWI_OK && re < 0.0) {
    kiwi__phase_crossing(b, re, 0.0, 0.0);
  }
  if (status == KIWI_OK && ts > 0.0 &&
      kiwi__at(&r, nyquist, &re, &im) == KIWI_OK && re < 0.0) {
    kiwi__phase_crossing(b, re, 0.0, nyquist);
  }
  kiwi__response_close(&r);
  if (status == KIWI_ENOMEM) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory for the scan", who);
  }
  if (status == KIWI_ESINGULAR) {
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "%s: the loop has a pole on the stability boundary "
                      "away from w = 0: its response is unbounded",
                      who);
  }
  return status;
}

/* The SISO system of channel (output, input) of sys on its minimal
 * realisation (channel.h): modes the channel cannot see (the Kiwi model's
 * wheel angles behind a speed output) would otherwise leak, through the
 * rounding of the Schur basis, as spurious poles on the boundary (z = 1)
 * into the response near w = 0. */
static int kiwi__channel_system(kiwi_lti **out, const kiwi_lti *sys,
                                const kiwi__paths *paths, size_t input,
                                size_t output, const char *who,
                                kiwi_error *err) {
  kiwi_analysis_options opt;
  int status = kiwi__resolve_options(NULL, &opt, who, err);
  kiwi__channel ch;
  if (status == KIWI_OK) {
    status = kiwi__channel_create(&ch, sys, paths, output, input, opt.rank_tol,
                                  who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = ch.order;
  double *a = malloc((n * n + 1) * sizeof(double));
  if (a == NULL) {
    kiwi__channel_free(&ch);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  for (size_t i = 0; i < n; ++i) { /* column-major to row-major */
    for (size_t j = 0; j < n; ++j) {
      a[i * n + j] = ch.a[j * n + i];
    }
  }
  status = kiwi_lti_create(out, n, 1, 1, ch.ts, a, ch.b, ch.c, &ch.d, err);
  free(a);
  kiwi__channel_free(&ch);
  return status;
}

static int kiwi__margin(const kiwi_lti *sys, size_t input, size_t output,
                        kiwi_margins *out, const char *who, kiwi_error *err) {
  int status = kiwi__check_version(out->version, KIWI_MARGINS_VERSION,
                                   "kiwi_margins", who, err);
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  if (status == KIWI_OK && (input >= m || output >= p)) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: input %zu, output %zu: the system has %zu "
                        "inputs and %zu outputs",
                        who, input, output, m, p);
  }
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__best b;
  kiwi__paths paths = {0, 0, 0, NULL, NULL};
  status = kiwi__paths_create(&paths, sys, who, err);
  int connected =
      status == KIWI_OK && kiwi__paths_connect(&paths, output, input);
  if (status != KIWI_OK) {
    kiwi__paths_free(&paths);
    return status;
  }
  if (!connected) { /* L = D, a constant: a crossing only at w = 0 */
    double d = kiwi_lti_data(sys, KIWI_LTI_D)[output * m + input];
    b.gain_margin = d < 0.0 ? -1.0 / d : (double)INFINITY;
    b.w_gain = d < 0.0 ? 0.0 : (double)NAN;
    b.phase_margin = (double)INFINITY;
    b.w_phase = (double)NAN;
    b.delay_margin = (double)INFINITY;
  } else {
    kiwi_lti *loop = NULL;
    status = kiwi__channel_system(&loop, sys, &paths, input, output, who, err);
    if (status == KIWI_OK) {
      status = kiwi__siso_margins(loop, &b, who, err);
    }
    kiwi_lti_free(loop);
  }
  kiwi__paths_free(&paths);
  if (status == KIWI_OK) {
    out->gain_margin = b.gain_margin;
    out->gain_margin_db = 20.0 * log10(b.gain_margin);
    out->w_gain = b.w_gain;
    out->phase_margin = b.phase_margin;
    out->w_phase = b.w_phase;
    out->delay_margin = b.delay_margin;
  }
  return status;
}

int kiwi_lti_margin(const kiwi_lti *sys, size_t input, size_t output,
                    kiwi_margins *out, kiwi_error *err) {
  const char *who = "kiwi_lti_margin";
  KIWI__REQUIRE(sys, who, err);
  KIWI__REQUIRE(out, who, err);
  return kiwi__margin(sys, input, output, out, who, err);
}

int kiwi_lti_loop_margins(const kiwi_lti *sys, kiwi_margins *out,
                          size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_loop_margins";
  KIWI__REQUIRE(sys, who, err);
  size_t m = kiwi_lti_input_count(sys);
  if (kiwi_lti_output_count(sys) != m) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: %zu outputs and %zu inputs: loop-at-a-time margins "
                      "need a square loop",
                      who, kiwi_lti_output_count(sys), m);
  }
  if (KIWI__IS_SIZE_QUERY(out, capacity)) {
    return kiwi__size_answer(m, 0, who, err);
  }
  int status = kiwi__check_buffer(out, capacity, m, "out", "records", who, err);
  if (status != KIWI_OK || m == 1) {
    return status == KIWI_OK ? kiwi__margin(sys, 0, 0, out, who, err) : status;
  }
  /* the other loops closed by an identity */
  size_t *others = malloc(m * sizeof(size_t));
  double *eye = calloc((m - 1) * (m - 1) + 1, sizeof(double));
  if (others == NULL || eye == NULL) {
    free(others);
    free(eye);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  for (size_t k = 0; k + 1 < m; ++k) {
    eye[k * m] = 1.0;
  }
  kiwi_lti *unity = NULL;
  status =
      kiwi_lti_create(&unity, 0, m - 1, m - 1, 0.0, NULL, NULL, NULL, eye, err);
  for (size_t k = 0; status == KIWI_OK && k < m; ++k) {
    for (size_t l = 0, at = 0; l < m; ++l) {
      if (l != k) {
        others[at++] = l;
      }
    }
    kiwi_lti *closed = NULL;
    status = kiwi_lti_feedback(&closed, sys, unity, -1, others, m - 1, others,
                               m - 1, err);
    if (status == KIWI_OK) {
      status = kiwi__margin(closed, k, k, &out[k], who, err);
    }
    kiwi_lti_free(closed);
  }
  kiwi_lti_free(unity);
  free(others);
  free(eye);
  return status;
}
