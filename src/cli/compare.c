/*
 * Measured runs against a model, shared by kiwi validate, fit, crossval
 * and plot --kind validate: one run loaded, the model of the options, a
 * run against the grey or the black box (cli.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_crossval.h"

int cli_load_one_run(const cli_options *options, const char *what,
                     cli_runs *runs) {
  int exit_status = cli_load_runs(options, runs);
  if (exit_status == KIWI_EXIT_OK && runs->count != 1) {
    fprintf(stderr, "%s: one --data FILE at a time\n", what);
    cli_runs_free(runs);
    exit_status = KIWI_EXIT_USAGE;
  }
  return exit_status;
}

/* The model of the options: the parameters of --params, or the black box
 * of --system (*sys). */
int cli_validate_load(const cli_options *options, kiwi_params **p,
                      kiwi_lti **sys, kiwi_error *err) {
  *p = NULL;
  *sys = NULL;
  return options->system_path != NULL
             ? kiwi_lti_load_json(sys, options->system_path, err)
             : cli_load_params(options, p, err);
}

/* Run r against the model: fit, and the series when asked (one run). */
int cli_validate_one(const kiwi_params *p, const kiwi_lti *sys,
                     const cli_runs *runs, size_t r, kiwi_run_fit *fit,
                     double **series, kiwi_error *err) {
  return sys != NULL ? cli_compare_system(sys, runs, r, fit, series, err)
                     : cli_compare_run(p, runs, r, fit, series, err);
}

int cli_validate_model(const cli_options *options, const cli_runs *runs,
                       kiwi_run_fit *fit, double **series, kiwi_error *err) {
  kiwi_params *p = NULL;
  kiwi_lti *sys = NULL;
  int status = cli_validate_load(options, &p, &sys, err);
  if (status == KIWI_OK) {
    status = cli_validate_one(p, sys, runs, 0, fit, series, err);
  }
  kiwi_params_free(p);
  kiwi_lti_free(sys);
  return status;
}

int cli_compare_run(const kiwi_params *p, const cli_runs *runs, size_t r,
                    kiwi_run_fit *fit, double **series, kiwi_error *err) {
  size_t rows = kiwi_measurement_row_count(runs->data[r]);
  kiwi_run_columns c = cli_columns_for(runs, kiwi_layout_wheel_count(p));
  size_t m = kiwi_layout_wheel_count(p);
  double *speed = malloc((2 * m * rows + 1) * sizeof(double));
  if (speed == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  kiwi_params *own = NULL;
  int status = cli_run_params(p, runs, r, &own, err);
  if (status == KIWI_OK) {
    status = kiwi_run_simulate(own, runs->data[r], &c, speed, m * rows,
                               speed + m * rows, m * rows, err);
  }
  kiwi_params_free(own);
  if (status == KIWI_OK) {
    *fit = (kiwi_run_fit)KIWI_RUN_FIT_INIT;
    status =
        kiwi_run_compare(runs->data[r], &c, speed, speed + m * rows, fit, err);
  }
  if (status != KIWI_OK || series == NULL) {
    free(speed);
  } else {
    *series = speed;
  }
  return status;
}

/* Run r against the black box: the speeds' measures. */
int cli_compare_system(const kiwi_lti *sys, const cli_runs *runs, size_t r,
                       kiwi_run_fit *fit, double **series, kiwi_error *err) {
  size_t rows = kiwi_measurement_row_count(runs->data[r]);
  size_t inputs = kiwi_lti_input_count(sys);
  kiwi_run_columns c =
      cli_columns_for(runs, inputs <= KIWI_RUN_MAX_MOTORS ? inputs : 0);
  size_t m = c.motors; /* 3 to 8: the lists', the inputs' or the default */
  double *speed = malloc((2 * m * rows + 1) * sizeof(double));
  if (speed == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  int status =
      kiwi_run_simulate_system(sys, runs->data[r], &c, speed, m * rows, err);
  if (status == KIWI_OK) {
    for (size_t k = m * rows; k < 2 * m * rows; ++k) {
      speed[k] = (double)NAN; /* no currents */
    }
    *fit = (kiwi_run_fit)KIWI_RUN_FIT_INIT;
    status = kiwi_run_compare(runs->data[r], &c, speed, NULL, fit, err);
  }
  if (status != KIWI_OK || series == NULL) {
    free(speed);
  } else {
    *series = speed;
  }
  return status;
}
