/*
 * Step, impulse and sequence responses of discrete systems, on the
 * real-time stepper.
 */
#include <math.h>
#include <stdlib.h>

#include "error.h"
#include "kiwi/stepper.h"

/* unit step (pulse = 0) or pulse (pulse = 1) on each input in turn */
static int kiwi__unit_responses(const kiwi_lti *sys, size_t steps, double *y,
                                size_t capacity, int pulse, const char *who,
                                kiwi_error *err) {
  if (sys == NULL || y == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      sys == NULL ? "sys" : "y");
  }
  size_t m = kiwi_lti_inputs(sys), p = kiwi_lti_outputs(sys);
  if (steps == 0 || steps > ((size_t)1 << 40) / (m * p)) {
    return kiwi__fail(err, KIWI_EARG, "%s: steps = %zu: need 1 to 2^40/(m p)",
                      who, steps);
  }
  if (capacity < m * p * steps) {
    return kiwi__fail(err, KIWI_ESIZE, "%s: capacity %zu < m p steps = %zu",
                      who, capacity, m * p * steps);
  }
  kiwi_stepper *st = NULL;
  double *u = calloc(m + p, sizeof(double));
  int status = u == NULL ? kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who)
                         : kiwi_stepper_create(&st, sys, err);
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    double *out = u + m;
    kiwi_stepper_reset(st, NULL);
    for (size_t k = 0; k < steps; ++k) {
      u[j] = (!pulse || k == 0) ? 1.0 : 0.0;
      kiwi_stepper_step(st, u, out);
      for (size_t i = 0; i < p; ++i) {
        y[(j * p + i) * steps + k] = out[i];
      }
    }
    u[j] = 0.0;
  }
  kiwi_stepper_free(st);
  free(u);
  return status;
}

int kiwi_dstep(const kiwi_lti *sys, size_t steps, double *y, size_t capacity,
               kiwi_error *err) {
  return kiwi__unit_responses(sys, steps, y, capacity, 0, "kiwi_dstep", err);
}

int kiwi_dimpulse(const kiwi_lti *sys, size_t steps, double *y,
                  size_t capacity, kiwi_error *err) {
  return kiwi__unit_responses(sys, steps, y, capacity, 1, "kiwi_dimpulse",
                              err);
}

int kiwi_dlsim(const kiwi_lti *sys, const double *x0, const double *u,
               size_t steps, double *y, double *x_final, kiwi_error *err) {
  const char *who = "kiwi_dlsim";
  if (sys == NULL || u == NULL || y == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      sys == NULL ? "sys" : (u == NULL ? "u" : "y"));
  }
  size_t m = kiwi_lti_inputs(sys), n = kiwi_lti_states(sys);
  for (size_t k = 0; k < steps * m; ++k) {
    if (!isfinite(u[k])) {
      return kiwi__fail(err, KIWI_EARG, "%s: u[%zu][%zu] is not finite", who,
                        k / m, k % m);
    }
  }
  for (size_t i = 0; x0 != NULL && i < n; ++i) {
    if (!isfinite(x0[i])) {
      return kiwi__fail(err, KIWI_EARG, "%s: x0[%zu] is not finite", who, i);
    }
  }
  kiwi_stepper *st = NULL;
  int status = kiwi_stepper_create(&st, sys, err);
  if (status == KIWI_OK) {
    kiwi_stepper_reset(st, x0);
    kiwi_stepper_run(st, u, y, steps);
    for (size_t i = 0; x_final != NULL && i < n; ++i) {
      x_final[i] = kiwi_stepper_state(st)[i];
    }
  }
  kiwi_stepper_free(st);
  return status;
}
