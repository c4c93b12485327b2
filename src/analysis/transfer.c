/*
 * Transfer matrix by the pole-zero method: every channel on its own
 * minimal realisation (channel.h: structure first, then orthogonal
 * staircases), its poles, zeros and gain read off that realisation, and the
 * polynomials expanded from those roots in complex arithmetic (their
 * imaginary parts cancel because the roots come in conjugate pairs).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/channel.h"
#include "analysis/analysis_common.h"
#include "numeric/dense.h"
#include "base/error.h"
#include "kiwi/transfer.h"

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

size_t kiwi_transfer_output_count(const kiwi_transfer *t) {
  return t ? t->p : 0;
}
size_t kiwi_transfer_input_count(const kiwi_transfer *t) {
  return t ? t->m : 0;
}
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
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu channels", who,
                      channels);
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

int kiwi_transfer_create(kiwi_transfer **out, const kiwi_lti *sys,
                         const kiwi_analysis_options *options,
                         kiwi_error *err) {
  const char *who = "kiwi_transfer_create";
  KIWI__BEGIN_CREATE(out, who, err);
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  kiwi_analysis_options opt;
  int status = kiwi__resolve_options(options, &opt, who, err);
  kiwi_transfer *t = NULL;
  size_t n = kiwi_lti_state_count(sys), p = kiwi_lti_output_count(sys),
         m = kiwi_lti_input_count(sys);
  if (status == KIWI_OK) {
    status = kiwi__transfer_alloc(&t, n, p, m, who, err);
  }
  kiwi__paths paths = {0, 0, 0, NULL, NULL};
  if (status == KIWI_OK) {
    t->ts = kiwi_lti_ts(sys);
    status = kiwi__paths_create(&paths, sys, who, err);
  }
  double *work =
      status == KIWI_OK ? malloc(2 * (n + 1) * sizeof(double)) : NULL;
  if (status == KIWI_OK && work == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  for (size_t c = 0; status == KIWI_OK && c < p * m; ++c) {
    kiwi__channel ch;
    status = kiwi__channel_create(&ch, sys, &paths, c / m, c % m, opt.rank_tol,
                                  who, err);
    if (status == KIWI_OK) {
      status = kiwi__channel_zpk(&ch, t->zeros + 2 * n * c, &t->zero_count[c],
                                 t->poles + 2 * n * c, &t->gain[c], NULL, NULL,
                                 who, err);
    }
    t->pole_count[c] = ch.order;
    kiwi__channel_free(&ch);
    if (status == KIWI_OK && t->gain[c] == 0.0) { /* the zero channel */
      t->zero_count[c] = 0;
      t->pole_count[c] = 0;
    }
    if (status == KIWI_OK) {
      kiwi__poly_from_roots(t->zeros + 2 * n * c, t->zero_count[c], t->gain[c],
                            t->num + (n + 1) * c, work);
      kiwi__poly_from_roots(t->poles + 2 * n * c, t->pole_count[c], 1.0,
                            t->den + (n + 1) * c, work);
      for (size_t k = 0; k <= t->zero_count[c]; ++k) {
        if (!isfinite(t->num[(n + 1) * c + k])) {
          status = kiwi__fail(err, KIWI_ENUMERIC,
                              "%s: the numerator of channel (%zu,%zu) "
                              "overflows double precision",
                              who, c / m + 1, c % m + 1);
        }
      }
      for (size_t k = 0; k <= t->pole_count[c]; ++k) {
        if (!isfinite(t->den[(n + 1) * c + k])) {
          status = kiwi__fail(err, KIWI_ENUMERIC,
                              "%s: the denominator of channel (%zu,%zu) "
                              "overflows double precision",
                              who, c / m + 1, c % m + 1);
        }
      }
    }
  }
  kiwi__paths_free(&paths);
  free(work);
  if (status != KIWI_OK) {
    kiwi_transfer_free(t);
    return status;
  }
  *out = t;
  return KIWI_OK;
}

static int kiwi__check_channel(const kiwi_transfer *t, size_t output,
                               size_t input, const void *view, const char *who,
                               kiwi_error *err) {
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
  int status =
      kiwi__check_channel(t, output, input, view, "kiwi_transfer_zpk", err);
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
  int status =
      kiwi__check_channel(t, output, input, view, "kiwi_transfer_tf", err);
  if (status == KIWI_OK) {
    size_t c = output * t->m + input;
    view->num_degree = t->zero_count[c];
    view->den_degree = t->pole_count[c];
    view->num = t->num + (t->n + 1) * c;
    view->den = t->den + (t->n + 1) * c;
  }
  return status;
}
