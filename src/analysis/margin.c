/*
 * Gain, phase and delay margins (kiwi/margin.h): crossings found on a
 * logarithmic grid that reaches the loop's asymptotes, refined by
 * bisection on the exact response.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analysis_common.h"
#include "analysis/channel.h"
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
  kiwi__response r;
  status = kiwi__response_open(&r, loop, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  double re = 0.0, im = 0.0, re2 = 0.0, im2 = 0.0;
  /* grow the grid to the asymptotes */
  for (int k = 0; status == KIWI_OK && k < KIWI__MAX_EXTENSION; ++k) {
    if (kiwi__at(&r, lo, &re, &im) != KIWI_OK ||
        kiwi__at(&r, lo / 10.0, &re2, &im2) != KIWI_OK) {
      status = KIWI_ESINGULAR;
    } else if (kiwi__settled(re, im, re2, im2) || lo < 1e-280) {
      break;
    } else {
      lo /= 10.0;
    }
  }
  for (int k = 0; status == KIWI_OK && ts == 0.0 && k < KIWI__MAX_EXTENSION;
       ++k) {
    if (kiwi__at(&r, hi, &re, &im) != KIWI_OK ||
        kiwi__at(&r, hi * 10.0, &re2, &im2) != KIWI_OK) {
      status = KIWI_ESINGULAR;
    } else if (kiwi__settled(re, im, re2, im2) || hi > 1e280) {
      break;
    } else {
      hi *= 10.0;
    }
  }
  /* the scan */
  size_t points = (size_t)ceil(log10(hi / lo) * KIWI__PER_DECADE) + 1;
  double prev_w = 0.0, prev_re = 0.0, prev_im = 0.0;
  for (size_t k = 0; status == KIWI_OK && k < points; ++k) {
    double w =
        k + 1 == points ? hi : lo * pow(10.0, (double)k / KIWI__PER_DECADE);
    if (kiwi__at(&r, w, &re, &im) != KIWI_OK) {
      status = KIWI_ESINGULAR;
      break;
    }
    if (k > 0) {
      double g0 = prev_re * prev_re + prev_im * prev_im - 1.0;
      double g1 = re * re + im * im - 1.0;
      double root = 0.0, cr = 0.0, ci = 0.0;
      if ((g0 < 0.0) != (g1 < 0.0)) {
        status = kiwi__refine(&r, 1, prev_w, w, &root);
        if (status == KIWI_OK && kiwi__at(&r, root, &cr, &ci) == KIWI_OK) {
          kiwi__gain_crossing(b, cr, ci, root);
        }
      }
      if (status == KIWI_OK && (prev_im < 0.0) != (im < 0.0) &&
          prev_im != 0.0 && im != 0.0) {
        status = kiwi__refine(&r, 0, prev_w, w, &root);
        if (status == KIWI_OK && kiwi__at(&r, root, &cr, &ci) == KIWI_OK &&
            cr < 0.0) {
          kiwi__phase_crossing(b, cr, ci, root);
        }
      }
    }
    prev_w = w;
    prev_re = re;
    prev_im = im;
  }
  /* w = 0 and the Nyquist frequency, where L is real */
  if (status == KIWI_OK && kiwi__at(&r, 0.0, &re, &im) == KIWI_OK && re < 0.0) {
    kiwi__phase_crossing(b, re, 0.0, 0.0);
  }
  if (status == KIWI_OK && ts > 0.0 &&
      kiwi__at(&r, nyquist, &re, &im) == KIWI_OK && re < 0.0) {
    kiwi__phase_crossing(b, re, 0.0, nyquist);
  }
  kiwi__response_close(&r);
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
