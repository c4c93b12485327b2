/*
 * `kiwi sim --input FILE.csv`: the outputs of a continuous system driven
 * by a table of inputs, through CVODE, with the table's times as the
 * integrator's stopping points.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/grid.h"

static const char cli_sim_usage[] =
    "Usage: kiwi sim --input FILE.csv [--hold zoh|linear] [--t-end T]\n"
    "                [--dt DT] [--rtol R] [--atol A]\n"
    "                [--extended] [--saturation] [--friction]\n"
    "                [--params FILE | --system FILE.json]\n"
    "\n"
    "Simulates the Kiwi model of FILE (default: the built-in MOGI Ethon), or\n"
    "any continuous system given as JSON, from x = 0 at the table's first\n"
    "time, driven by the inputs in FILE.csv: a header row t,u_1,u_2,u_3 (t\n"
    "and one column per input; the names are free) and one row per time in\n"
    "s, strictly increasing. Blank lines and lines starting with # are\n"
    "skipped.\n"
    "\n"
    "  --input F   the input table, required\n"
    "  --hold H    zoh (default): each row holds until the next time;\n"
    "              linear: straight lines between the rows\n"
    "  --t-end T   the last time in s (default: the table's last time); the\n"
    "              last row holds after it\n"
    "  --dt DT     the output grid in s from the first time (default: the\n"
    "              table's own times, and T when it is later)\n"
    "  --rtol R    CVODE's relative tolerance (default 1e-9)\n"
    "  --atol A    CVODE's absolute tolerance on every state (default 1e-12)\n"
    "  --extended  the extended model of the robot (not of a --system): adds\n"
    "              the global pose x, y (m) and phi_z (rad) to the outputs\n"
    "  --saturation  (implies --extended) clip every motor voltage to\n"
    "              +-V_supply of the parameter file\n"
    "  --friction  (implies --extended) Coulomb friction Tc_i, with a\n"
    "              Stribeck peak where Ts_i > 0 (see docs/simulation.md)\n"
    "\n"
    "Prints CSV: a header row t, then the output names, and a row per time.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage (a bad\n"
    "table names its line).\n";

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

static void cli_sim_print(const kiwi_lti *sys, int extended, const double *t,
                          const double *y, size_t count) {
  size_t p = cli_signal_header(stdout, sys, extended);
  for (size_t k = 0; k < count; ++k) {
    cli_signal_row(stdout, t[k], y + k * p, p);
  }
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

static int cli_sim_run(const cli_options *options) {
  cli_run run;
  if (options->input_path == NULL) {
    fputs("kiwi sim: --input FILE.csv is required\nTry 'kiwi sim --help'.\n",
          stderr);
    return KIWI_EXIT_USAGE;
  }
  int exit_status = cli_simulate_table(options, &run);
  if (exit_status == KIWI_EXIT_OK) {
    cli_sim_print(run.sys, options->extended, run.t, run.y, run.count);
    exit_status = cli_finish();
  }
  cli_run_free(&run);
  return exit_status;
}

const cli_command cli_sim = {"sim",
                             "simulation driven by a table of inputs (CVODE)",
                             cli_sim_usage,
                             KIWI_FORMAT_CSV,
                             KIWI_FORMAT_CSV,
                             KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM | KIWI_OPT_SIM |
                                 KIWI_OPT_TABLE | KIWI_OPT_EXTENDED,
                             cli_sim_run,
                             CLI_MAX_STATES};
