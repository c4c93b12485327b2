/*
 * Step and impulse responses of continuous systems, one input at a time.
 * With the default options (NULL) they are exact: the inputs are constant
 * over every interval of the grid, so the samples are those of the
 * zero-order-hold model at dt (kiwi_lti_c2d), run as a recursion. Given
 * options (tolerances) select CVODE, through kiwi_lti_simulate.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "discrete/unit_responses.h"
#include "kiwi/discrete_response.h"
#include "kiwi/grid.h"
#include "kiwi/sampling.h"
#include "kiwi/simulate.h"

/* The exact samples: the zoh model at dt from x(0) = 0 under u = e_j, or
 * free from x(0) = B e_j. The grid's last time may be t_end instead of
 * (count - 1) dt, within 8 ulps (kiwi_grid_time): that sample is taken at
 * (count - 1) dt, a difference below the rounding of the time itself. */
static int kiwi__exact_responses(const kiwi_lti *sys, size_t count, double dt,
                                 double *y, int impulse, const char *who,
                                 kiwi_error *err) {
  if (kiwi_lti_ts(sys) != 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is discrete (ts = %g s): use "
                      "kiwi_lti_dstep or kiwi_lti_dimpulse",
                      who, kiwi_lti_ts(sys));
  }
  kiwi_lti *sampled = NULL;
  int status = kiwi_lti_c2d(&sampled, sys, dt, NULL, err);
  if (status == KIWI_OK) {
    status = kiwi__unit_responses(sampled, count, y,
                                  impulse ? KIWI__UNIT_FREE : KIWI__UNIT_STEP,
                                  kiwi_lti_data(sys, KIWI_LTI_B), who, err);
  }
  kiwi_lti_free(sampled);
  return status;
}

static int kiwi__responses(const kiwi_lti *sys, double t_end, double dt,
                           const kiwi_sim_options *options, double *y,
                           size_t capacity, size_t *steps, int impulse,
                           const char *who, kiwi_error *err) {
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  size_t count = kiwi_grid_count(0.0, t_end, dt);
  if (!(isfinite(t_end) && isfinite(dt) && dt > 0.0 && t_end >= dt &&
        count > 0 && count <= 100000001u)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: need 0 < dt <= t_end, finite, at most 1e8 steps "
                      "(got t_end = %g s, dt = %g s)",
                      who, t_end, dt);
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  if (steps != NULL) {
    *steps = count;
  }
  if (KIWI__IS_SIZE_QUERY(y, capacity)) {
    return kiwi__size_answer(m * p * count, 0, who, err);
  }
  int checked =
      kiwi__check_buffer(y, capacity, m * p * count, "y", "doubles", who, err);
  if (checked != KIWI_OK) {
    return checked;
  }
  if (options == NULL) {
    return kiwi__exact_responses(sys, count, dt, y, impulse, who, err);
  }
  double *t = malloc((count + count * p + n + m) * sizeof(double));
  if (t == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu steps", who,
                      count);
  }
  double *out = t + count, *x0 = out + count * p, *u = x0 + n;
  for (size_t k = 0; k < count; ++k) {
    t[k] = kiwi_grid_time(0.0, t_end, dt, k);
  }
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  int status = KIWI_OK;
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    for (size_t i = 0; i < m; ++i) {
      u[i] = (!impulse && i == j) ? 1.0 : 0.0;
    }
    for (size_t i = 0; i < n; ++i) {
      x0[i] = impulse ? B[i * m + j] : 0.0;
    }
    kiwi_input in = kiwi_input_constant(u);
    status = kiwi_lti_simulate(sys, x0, &in, t, count, options, out, count * p,
                               NULL, 0, err);
    for (size_t k = 0; status == KIWI_OK && k < count; ++k) {
      for (size_t i = 0; i < p; ++i) {
        y[(j * p + i) * count + k] = out[k * p + i];
      }
    }
  }
  free(t);
  if (status == KIWI_OK && steps != NULL) {
    *steps = count;
  }
  return status;
}

int kiwi_lti_step_response(const kiwi_lti *sys, double t_end, double dt,
                           const kiwi_sim_options *options, double *y,
                           size_t capacity, size_t *steps, kiwi_error *err) {
  return kiwi__responses(sys, t_end, dt, options, y, capacity, steps, 0,
                         "kiwi_lti_step_response", err);
}

int kiwi_lti_impulse_response(const kiwi_lti *sys, double t_end, double dt,
                              const kiwi_sim_options *options, double *y,
                              size_t capacity, size_t *steps, kiwi_error *err) {
  return kiwi__responses(sys, t_end, dt, options, y, capacity, steps, 1,
                         "kiwi_lti_impulse_response", err);
}
