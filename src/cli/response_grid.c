/*
 * Step and impulse responses on the grid of --t-end and --dt, shared by
 * kiwi step, impulse and their plots (cli.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "kiwi/discrete_response.h"
#include "kiwi/grid.h"

/* 5 time constants of the slowest decaying mode, in s; 10 s when no mode
 * decays or grows. */
static int cli_default_t_end(const kiwi_lti *sys, double *t_end,
                             kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys);
  double ts = kiwi_lti_ts(sys);
  *t_end = ts > 0.0 ? 100.0 * ts : 10.0;
  if (n == 0) {
    return KIWI_OK;
  }
  double *poles = malloc(2 * n * sizeof(double));
  if (poles == NULL) {
    return cli_error(err, KIWI_ENOMEM, "cannot allocate %zu poles", n);
  }
  int status = kiwi_lti_poles(sys, poles, 2 * n, err);
  double fastest = 0.0, slowest = (double)INFINITY;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    double re = poles[2 * k], im = poles[2 * k + 1];
    /* the rate of the mode in 1/s: -Re s, or -ln|z| / ts */
    double rate = ts > 0.0 ? fabs(log(hypot(re, im))) / ts : fabs(re);
    fastest = rate > fastest ? rate : fastest;
    poles[2 * k] = rate;
  }
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    double rate = poles[2 * k];
    if (isfinite(rate) && rate > 1e-9 * fastest && rate < slowest) {
      slowest = rate;
    }
  }
  free(poles);
  if (status == KIWI_OK && isfinite(slowest) && slowest > 0.0) {
    *t_end = 5.0 / slowest;
  }
  return status;
}

/* The sizes of a run: t_end, dt and the number of samples. */
static int cli_response_grid(const cli_options *options, const kiwi_lti *sys,
                             double *t_end, double *dt, size_t *steps,
                             kiwi_error *err) {
  double ts = kiwi_lti_ts(sys);
  if (ts > 0.0 && (options->has_dt || options->has_rtol || options->has_atol)) {
    return cli_error(err, KIWI_EARG,
                     "--dt, --rtol and --atol are for continuous "
                     "systems; this one is sampled every %g s",
                     ts);
  }
  int status = KIWI_OK;
  if (options->has_t_end) {
    *t_end = options->t_end;
  } else {
    status = cli_default_t_end(sys, t_end, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  *dt = ts > 0.0 ? ts : (options->has_dt ? options->dt : *t_end / 1000.0);
  if (*dt > *t_end) {
    return cli_error(err, KIWI_EARG, "--dt %g s is longer than --t-end %g s",
                     *dt, *t_end);
  }
  if (*t_end / *dt > 1e7) {
    return cli_error(err, KIWI_EARG, "%g s every %g s is more than 1e7 samples",
                     *t_end, *dt);
  }
  *steps = kiwi_grid_count(0.0, *t_end, *dt); /* the one grid rule */
  return KIWI_OK;
}

int cli_responses(const cli_options *options, const kiwi_lti *sys, int impulse,
                  double **out, size_t *steps, const double **times,
                  kiwi_error *err) {
  double t_end = 0.0, dt = 0.0, *y = NULL;
  *out = NULL;
  int status = cli_response_grid(options, sys, &t_end, &dt, steps, err);
  size_t capacity =
      kiwi_lti_input_count(sys) * kiwi_lti_output_count(sys) * *steps;
  if (status == KIWI_OK) { /* the responses, then the times */
    y = malloc((capacity + *steps + 1) * sizeof(double));
    if (y == NULL) {
      status =
          cli_error(err, KIWI_ENOMEM, "cannot allocate %zu samples", capacity);
    }
  }
  for (size_t k = 0; status == KIWI_OK && k < *steps; ++k) {
    y[capacity + k] = kiwi_grid_time(0.0, t_end, dt, k);
  }
  if (status == KIWI_OK && capacity > 0) {
    if (kiwi_lti_ts(sys) > 0.0) {
      status = impulse ? kiwi_lti_dimpulse(sys, *steps, y, capacity, err)
                       : kiwi_lti_dstep(sys, *steps, y, capacity, err);
    } else {
      /* exact (the zoh recursion) unless a tolerance asks for CVODE */
      kiwi_sim_options sim = KIWI_SIM_OPTIONS_INIT;
      sim.rtol = options->has_rtol ? options->rtol : sim.rtol;
      sim.atol = options->has_atol ? options->atol : sim.atol;
      const kiwi_sim_options *use =
          cli_response_solver(options)[0] == 'c' ? &sim : NULL;
      status = impulse ? kiwi_lti_impulse_response(sys, t_end, dt, use, y,
                                                   capacity, NULL, err)
                       : kiwi_lti_step_response(sys, t_end, dt, use, y,
                                                capacity, NULL, err);
    }
  }
  if (status != KIWI_OK) {
    free(y);
    return status;
  }
  *out = y;
  *times = y + capacity;
  return KIWI_OK;
}
