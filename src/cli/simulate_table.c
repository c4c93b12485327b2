/*
 * A simulation driven by the --input table, on its grid, shared by kiwi sim
 * and plot --kind path (cli.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/grid.h"

/* The output grid: *grid (malloc'd, *count times) from t0 to t_end. */
static int cli_sim_grid(const cli_options *options, const double *times,
                        size_t rows, double t_end, double **grid, size_t *count,
                        kiwi_error *err) {
  double t0 = times[0];
  size_t size = 0;
  if (options->has_dt) {
    size = kiwi_grid_count(t0, t_end, options->dt);
    if (size == 0 || size > 10000001u) {
      return cli_error(err, KIWI_EARG,
                       "--dt %g s from %g s to %g s is more than 1e7 "
                       "samples",
                       options->dt, t0, t_end);
    }
  } else {
    while (size < rows && times[size] <= t_end) {
      ++size;
    }
    size += times[size - 1] < t_end;
  }
  double *out = malloc(size * sizeof(double));
  if (out == NULL) {
    return cli_error(err, KIWI_ENOMEM, "cannot allocate %zu times", size);
  }
  for (size_t k = 0; k < size; ++k) {
    out[k] = options->has_dt ? kiwi_grid_time(t0, t_end, options->dt, k)
             : k < rows      ? times[k]
                             : t_end;
  }
  if (!options->has_dt && out[size - 1] > t_end) {
    out[size - 1] = t_end;
  }
  *grid = out;
  *count = size;
  return KIWI_OK;
}

int cli_simulate_table(const cli_options *options, cli_run *run) {
  kiwi_error *err = &run->err;
  double *times = NULL, *values = NULL;
  size_t rows = 0;
  memset(run, 0, sizeof *run);
  if (options->input_path == NULL) {
    fprintf(stderr, "kiwi: --input FILE.csv is required\n");
    return KIWI_EXIT_USAGE;
  }
  int status = cli_load_simulated(options, &run->sys, &run->params, err);
  if (status == KIWI_OK && kiwi_lti_ts(run->sys) != 0.0) {
    status = cli_error(err, KIWI_EARG,
                       "the system is sampled every %g s: kiwi sim "
                       "integrates continuous systems",
                       kiwi_lti_ts(run->sys));
  }
  if (status != KIWI_OK) {
    return cli_fail(err, status);
  }
  size_t m = kiwi_lti_input_count(run->sys);
  run->p = kiwi_lti_output_count(run->sys) + (options->extended ? 3 : 0);
  int exit_status =
      cli_read_table(options->input_path, m + 1, &times, &values, &rows);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  double t_end = options->has_t_end ? options->t_end : times[rows - 1];
  if (t_end < times[0]) {
    status = cli_error(err, KIWI_EARG,
                       "--t-end %g s is before the table's first time "
                       "%g s",
                       t_end, times[0]);
  }
  if (status == KIWI_OK) {
    status =
        cli_sim_grid(options, times, rows, t_end, &run->t, &run->count, err);
  }
  if (status == KIWI_OK) {
    size_t size = run->count * run->p;
    run->y = malloc((size > 0 ? size : 1) * sizeof(double));
    if (run->y == NULL) {
      status = cli_error(err, KIWI_ENOMEM, "cannot allocate %zu outputs", size);
    }
  }
  if (status == KIWI_OK) {
    kiwi_input input =
        kiwi_input_table(options->linear ? KIWI_INPUT_LINEAR : KIWI_INPUT_HOLD,
                         times, values, rows);
    kiwi_sim_options sim = KIWI_SIM_OPTIONS_INIT;
    sim.rtol = options->has_rtol ? options->rtol : sim.rtol;
    sim.atol = options->has_atol ? options->atol : sim.atol;
    kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
    ext.saturation = options->saturation;
    ext.friction = options->friction;
    status = options->extended
                 ? kiwi_extended_simulate(run->params, &ext, NULL, &input,
                                          run->t, run->count, &sim, run->y,
                                          run->count * run->p, NULL, 0, err)
                 : kiwi_lti_simulate(run->sys, NULL, &input, run->t, run->count,
                                     &sim, run->y, run->count * run->p, NULL, 0,
                                     err);
  }
  free(times);
  free(values);
  return status == KIWI_OK ? KIWI_EXIT_OK : cli_fail(err, status);
}

void cli_run_free(cli_run *run) {
  free(run->t);
  free(run->y);
  kiwi_lti_free(run->sys);
  kiwi_params_free(run->params);
  memset(run, 0, sizeof *run);
}
