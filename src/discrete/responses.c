/*
 * Step, impulse and sequence responses of discrete systems, on the
 * real-time stepper.
 */
#include <math.h>
#include <stdlib.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/stepper.h"

/* KIWI_ENUMERIC when an output or the state of step k (input j) is not
 * finite: an unstable system's response has left double precision. */
static int kiwi__check_finite(const double *y, size_t p, const double *x,
                              size_t n, size_t k, size_t j, const char *who,
                              kiwi_error *err) {
  for (size_t i = 0; i < p + n; ++i) {
    if (!isfinite(i < p ? y[i] : x[i - p])) {
      return kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: the response to input %zu overflows at step %zu "
                        "(the system is unstable)",
                        who, j + 1, k);
    }
  }
  return KIWI_OK;
}

/* unit step (pulse = 0) or pulse (pulse = 1) on each input in turn */
static int kiwi__unit_responses(const kiwi_lti *sys, size_t steps, double *y,
                                size_t capacity, int pulse, const char *who,
                                kiwi_error *err) {
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  if (steps == 0 || (m * p > 0 && steps > ((size_t)1 << 40) / (m * p))) {
    return kiwi__fail(err, KIWI_EARG, "%s: steps = %zu: need 1 to 2^40/(m p)",
                      who, steps);
  }
  if (KIWI__IS_SIZE_QUERY(y, capacity)) {
    return kiwi__size_answer(m * p * steps, 0, who, err);
  }
  int checked =
      kiwi__check_buffer(y, capacity, m * p * steps, "y", "doubles", who, err);
  if (checked != KIWI_OK) {
    return checked;
  }
  kiwi_stepper *st = NULL;
  double *u = calloc(m + p, sizeof(double));
  int status = u == NULL ? kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who)
                         : kiwi_stepper_create(&st, sys, err);
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    double *out = u + m;
    kiwi_stepper_reset(st, NULL);
    for (size_t k = 0; status == KIWI_OK && k < steps; ++k) {
      u[j] = (!pulse || k == 0) ? 1.0 : 0.0;
      kiwi_stepper_step(st, u, out);
      status = kiwi__check_finite(out, p, kiwi_stepper_state(st),
                                  kiwi_lti_state_count(sys), k, j, who, err);
      for (size_t i = 0; status == KIWI_OK && i < p; ++i) {
        y[(j * p + i) * steps + k] = out[i];
      }
    }
    u[j] = 0.0;
  }
  kiwi_stepper_free(st);
  free(u);
  return status;
}

int kiwi_lti_dstep(const kiwi_lti *sys, size_t steps, double *y,
                   size_t capacity, kiwi_error *err) {
  return kiwi__unit_responses(sys, steps, y, capacity, 0, "kiwi_lti_dstep",
                              err);
}

int kiwi_lti_dimpulse(const kiwi_lti *sys, size_t steps, double *y,
                      size_t capacity, kiwi_error *err) {
  return kiwi__unit_responses(sys, steps, y, capacity, 1, "kiwi_lti_dimpulse",
                              err);
}

int kiwi_lti_dlsim(const kiwi_lti *sys, const double *x0, const double *u,
                   size_t steps, double *y, size_t y_capacity, double *x_final,
                   size_t x_capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_dlsim";
  if (sys == NULL || u == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      sys == NULL ? "sys" : "u");
  }
  if (kiwi_lti_ts(sys) == 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is continuous: use kiwi_lti_simulate",
                      who);
  }
  size_t m = kiwi_lti_input_count(sys), n = kiwi_lti_state_count(sys);
  int overflow = 0;
  size_t y_needed =
      kiwi__size_mul(steps, kiwi_lti_output_count(sys), &overflow);
  kiwi__size_mul(steps, m, &overflow);
  if (KIWI__IS_SIZE_QUERY(y, y_capacity)) {
    return kiwi__size_answer(y_needed, overflow, who, err);
  }
  if (overflow) {
    return kiwi__fail(err, KIWI_ESIZE, "%s: %zu steps overflow a size", who,
                      steps);
  }
  int checked =
      kiwi__check_buffer(y, y_capacity, y_needed, "y", "doubles", who, err);
  if (checked == KIWI_OK && x_final != NULL) {
    checked = kiwi__check_buffer(x_final, x_capacity, n, "x_final", "doubles",
                                 who, err);
  }
  if (checked != KIWI_OK) {
    return checked;
  }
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
  size_t p = kiwi_lti_output_count(sys);
  if (status == KIWI_OK) {
    kiwi_stepper_reset(st, x0);
    for (size_t k = 0; status == KIWI_OK && k < steps; ++k) {
      kiwi_stepper_step(st, u + k * m, y + k * p);
      status = kiwi__check_finite(y + k * p, p, kiwi_stepper_state(st), n, k, 0,
                                  who, err);
    }
    for (size_t i = 0; status == KIWI_OK && x_final != NULL && i < n; ++i) {
      x_final[i] = kiwi_stepper_state(st)[i];
    }
  }
  kiwi_stepper_free(st);
  return status;
}
