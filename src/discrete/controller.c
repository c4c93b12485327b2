/*
 * The real-time controller object (kiwi/controller.h): a stepper of the
 * law and the input vector [r; y] it reads, assembled in place.
 */
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/controller.h"
#include "kiwi/stepper.h"

struct kiwi_controller {
  kiwi_stepper *stepper;
  size_t nr, ny, m, n;
  double ts;
  double *w; /* nr + ny: the stepper's input */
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
  kiwi_stepper_step(c->stepper, c->w, u);
}
