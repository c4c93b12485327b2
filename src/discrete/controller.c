/*
 * The real-time controller object (kiwi/controller.h): a stepper of the
 * law and the input vector [r; y] it reads, assembled in place.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "core/core_internal.h"
#include "kiwi/controller.h"
#include "kiwi/stepper.h"

struct kiwi_controller {
  kiwi_stepper *stepper;
  size_t nr, ny, m, n;
  double ts;
  double *w; /* nr + ny: the stepper's input */
  /* the limits (kiwi_controller_set_limits), NULL when none: one block of
   * lower (m), upper (m), W (n x m), the unlimited output v (m) and the
   * state (n) */
  double *limits, *lower, *upper, *gain, *raw, *x;
  unsigned long saturated;
};

int kiwi_controller_create(kiwi_controller **out, const kiwi_lti *law,
                           size_t references, kiwi_error *err) {
  const char *who = "kiwi_controller_create";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(law, who, err);
  if (!(kiwi_lti_ts(law) > 0.0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the law is continuous: sample it first "
                      "(kiwi_lti_c2d)",
                      who);
  }
  size_t inputs = kiwi_lti_input_count(law);
  if (references > inputs) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: %zu references, but the law has %zu inputs", who,
                      references, inputs);
  }
  kiwi_controller *c = calloc(1, sizeof *c);
  if (c == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate", who);
  }
  c->w = calloc(inputs + 1, sizeof(double));
  int status = c->w == NULL
                   ? kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate", who)
                   : kiwi_stepper_create(&c->stepper, law, err);
  if (status != KIWI_OK) {
    kiwi_controller_free(c);
    return status;
  }
  c->nr = references;
  c->ny = inputs - references;
  c->m = kiwi_lti_output_count(law);
  c->n = kiwi_lti_state_count(law);
  c->ts = kiwi_lti_ts(law);
  *out = c;
  return KIWI_OK;
}

void kiwi_controller_free(kiwi_controller *c) {
  if (c != NULL) {
    kiwi_stepper_free(c->stepper);
    free(c->w);
    free(c->limits);
    free(c);
  }
}

size_t kiwi_controller_reference_count(const kiwi_controller *c) {
  return c != NULL ? c->nr : 0;
}
size_t kiwi_controller_measurement_count(const kiwi_controller *c) {
  return c != NULL ? c->ny : 0;
}
size_t kiwi_controller_output_count(const kiwi_controller *c) {
  return c != NULL ? c->m : 0;
}
size_t kiwi_controller_state_count(const kiwi_controller *c) {
  return c != NULL ? c->n : 0;
}
double kiwi_controller_ts(const kiwi_controller *c) {
  return c != NULL ? c->ts : 0.0;
}

void kiwi_controller_reset(kiwi_controller *c, const double *x0) {
  if (c != NULL) {
    kiwi_stepper_reset(c->stepper, x0);
  }
}

void kiwi_controller_step(kiwi_controller *c, const double *r, const double *y,
                          double *u) {
  for (size_t k = 0; k < c->nr; ++k) {
    c->w[k] = r != NULL ? r[k] : 0.0;
  }
  memcpy(c->w + c->nr, y, c->ny * sizeof(double));
  if (c->limits == NULL) {
    kiwi_stepper_step(c->stepper, c->w, u);
    return;
  }
  kiwi_stepper_step(c->stepper, c->w, c->raw);
  memcpy(c->x, kiwi_stepper_state(c->stepper), c->n * sizeof(double));
  if (kiwi__core_limit(c->lower, c->upper, c->gain, c->n, c->m, c->raw, u,
                       c->x)) {
    c->saturated += 1;
    kiwi_stepper_reset(c->stepper, c->x);
  }
}

unsigned long kiwi_controller_saturated_count(const kiwi_controller *c) {
  return c != NULL ? c->saturated : 0;
}

/* KIWI_EARG unless each of `count` values is finite (or, for a limit,
 * not NaN: an infinite limit is none). */
static int kiwi__check_values(const double *v, size_t count, int limit,
                              const char *what, const char *who,
                              kiwi_error *err) {
  for (size_t k = 0; v != NULL && k < count; ++k) {
    if (limit ? isnan(v[k]) : !isfinite(v[k])) {
      return kiwi__fail(err, KIWI_EARG, "%s: %s[%zu] is %g", who, what, k,
                        v[k]);
    }
  }
  return KIWI_OK;
}

int kiwi_controller_set_limits(kiwi_controller *c, const double *lower,
                               const double *upper, const double *W,
                               kiwi_error *err) {
  const char *who = "kiwi_controller_set_limits";
  KIWI__REQUIRE(c, who, err);
  size_t m = c->m, n = c->n;
  int status = kiwi__check_values(lower, m, 1, "lower", who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_values(upper, m, 1, "upper", who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_values(W, n * m, 0, "W", who, err);
  }
  for (size_t k = 0; status == KIWI_OK && lower && upper && k < m; ++k) {
    if (lower[k] > upper[k]) {
      status = kiwi__fail(err, KIWI_EARG,
                          "%s: lower[%zu] = %g is above upper[%zu] = %g", who,
                          k, lower[k], k, upper[k]);
    }
  }
  if (status != KIWI_OK) {
    return status;
  }
  free(c->limits);
  c->limits = NULL;
  if (lower == NULL && upper == NULL && W == NULL) {
    return KIWI_OK;
  }
  c->limits = malloc((4 * m + n * m + n + 1) * sizeof(double));
  if (c->limits == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate the limits", who);
  }
  c->lower = lower != NULL ? c->limits : NULL;
  c->upper = upper != NULL ? c->limits + m : NULL;
  c->gain = W != NULL ? c->limits + 2 * m : NULL;
  c->raw = c->limits + 2 * m + n * m;
  c->x = c->raw + m;
  if (lower != NULL) {
    memcpy(c->limits, lower, m * sizeof(double));
  }
  if (upper != NULL) {
    memcpy(c->limits + m, upper, m * sizeof(double));
  }
  if (W != NULL) {
    memcpy(c->limits + 2 * m, W, n * m * sizeof(double));
  }
  return KIWI_OK;
}
