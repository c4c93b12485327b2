/*
 * `kiwi fit` (grey-box identification of a robot from measured runs,
 * kiwi_fit) and `kiwi validate` (a measured run against the model).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

/* One JSON array of a run's measures: `values` of motors 0..m-1 at
 * [offset + j] of the version 2 arrays. */
static void cli_motor_array(const char *key, const double *values,
                            size_t offset, size_t m) {
  printf(", \"%s\": [", key);
  for (size_t j = 0; j < m; ++j) {
    printf(j ? ", " : "");
    cli_json_number(stdout, values[offset + j]);
  }
  fputs("]", stdout);
}

/* The text of a run's measures of motors 0..m-1 after `label`, % (scale
 * 100) or as they are (scale 1), with `digits` decimals. */
static void cli_motor_text(const char *label, const double *values,
                           size_t offset, size_t m, double scale, int digits) {
  fputs(label, stdout);
  for (size_t j = 0; j < m; ++j) {
    printf("%s%.*f", j ? " " : "", digits, scale * values[offset + j]);
  }
}

static void cli_print_fit_runs(const cli_options *options, const cli_runs *runs,
                               const kiwi_run_fit *fits) {
  int json = options->format == KIWI_FORMAT_JSON;
  fputs(json ? ",\n  \"fit\": ["
             : "\nRun            speed error (% of RMS, beyond "
               "quantisation)   current error   fit (%)\n",
        stdout);
  size_t c = KIWI_RUN_MAX_MOTORS; /* where the currents start */
  for (size_t r = 0; r < runs->count; ++r) {
    const kiwi_run_fit *f = &fits[r];
    size_t m = f->motors;
    if (json) {
      fputs(r ? ",\n    {\"file\": " : "\n    {\"file\": ", stdout);
      cli_json_string(stdout, runs->files[r]);
      cli_motor_array("speed_relative", f->motor_relative, 0, m);
      cli_motor_array("speed_beyond_quantisation", f->motor_floor_removed, 0,
                      m);
      cli_motor_array("current_relative", f->motor_relative, c, m);
      fputs(", \"fit_percent\": [", stdout);
      for (size_t k = 0; k < 2 * m; ++k) {
        printf(k ? ", " : "");
        cli_json_number(stdout, f->motor_fit[k < m ? k : c + k - m]);
      }
      fputs("], \"speed_pooled\": ", stdout);
      cli_json_number(stdout, f->pooled[0]);
      fputs(", \"current_pooled\": ", stdout);
      cli_json_number(stdout, f->pooled[1]);
      fputs("}", stdout);
    } else {
      printf("  %s\n    pooled beyond quantisation: speeds %.2f %%, currents "
             "%.1f %%\n",
             runs->files[r], 100 * f->pooled[0], 100 * f->pooled[1]);
      cli_motor_text("    speeds ", f->motor_relative, 0, m, 100, 1);
      cli_motor_text(" % (", f->motor_floor_removed, 0, m, 100, 1);
      cli_motor_text(" %), currents ", f->motor_relative, c, m, 100, 0);
      cli_motor_text(" %, fit ", f->motor_fit, 0, m, 1, 1);
      cli_motor_text(" / ", f->motor_fit, c, m, 1, 1);
      fputc('\n', stdout);
    }
  }
  if (json) {
    fputs("\n  ]", stdout);
  }
}

static void cli_print_report(const cli_options *options,
                             const kiwi_fit_report *report,
                             const char *const *names, size_t n) {
  if (options->format == KIWI_FORMAT_JSON) {
    fputs("{\n  \"params\": {", stdout);
    for (size_t k = 0; k < n; ++k) {
      fputs(k ? ",\n    " : "\n    ", stdout);
      cli_json_string(stdout, names[k]);
      fputs(": {\"value\": ", stdout);
      cli_json_number(stdout, report->value[k]);
      fputs(", \"stderr\": ", stdout);
      cli_json_number(stdout, report->stderr_[k]);
      printf(", \"identifiable\": %s}",
             report->identifiable[k] ? "true" : "false");
    }
    printf("\n  },\n  \"cost\": %.17g,\n  \"start_cost\": %.17g,\n"
           "  \"iterations\": %zu,\n  \"evaluations\": %zu,\n"
           "  \"correlation\": [",
           report->cost, report->start_cost, report->iterations,
           report->evaluations);
    for (size_t i = 0; i < n; ++i) {
      fputs(i ? ", [" : "[", stdout);
      for (size_t j = 0; j < n; ++j) {
        printf(j ? ", " : "");
        cli_json_number(stdout, report->correlation[i * n + j]);
      }
      fputs("]", stdout);
    }
    fputs("]", stdout);
    return;
  }
  printf("Fitted (cost %.6g from %.6g; %zu iterations, %zu simulations; "
         "rank %zu of %zu):\n",
         report->cost, report->start_cost, report->iterations,
         report->evaluations, report->rank, n);
  for (size_t k = 0; k < n; ++k) {
    printf("  %-10s %14.6g +- %-10.3g%s\n", names[k], report->value[k],
           report->stderr_[k],
           report->identifiable[k] ? "" : "  NOT IDENTIFIABLE from these data");
  }
  fputs("Correlation:\n", stdout);
  for (size_t i = 0; i < n; ++i) {
    printf("  %-10s", names[i]);
    for (size_t j = 0; j < n; ++j) {
      printf(" %6.3f", report->correlation[i * n + j]);
    }
    fputc('\n', stdout);
  }
}

/* The progress line of a fit on a terminal. */
static void cli_fit_progress(const kiwi_fit_progress *p, void *user) {
  (void)user;
  fprintf(stderr,
          "\rkiwi fit: start %zu of %zu, %zu simulations, cost %.6g (best "
          "%.6g) ",
          p->start + 1, p->starts, p->evaluations, p->cost, p->best_cost);
}

static int cli_fit_run(const cli_options *options) {
  cli_runs runs;
  int exit_status = cli_load_runs(options, &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *start = NULL, *fitted = NULL;
  const char *names[KIWI_FIT_MAX_FREE];
  size_t n = 0;
  char *copy = NULL;
  int status = cli_free_list(options->free_list, names, &n, &copy, &err);
  if (status == KIWI_OK) {
    status = cli_load_params(options, &start, &err);
  }
  kiwi_fit_report report = KIWI_FIT_REPORT_INIT;
  kiwi_run_columns columns;
  if (status == KIWI_OK) {
    kiwi_fit_options o = KIWI_FIT_OPTIONS_INIT;
    o.starts = options->has_starts ? options->starts : o.starts;
    o.current_weight = options->has_current_weight ? options->current_weight
                                                   : o.current_weight;
    columns = cli_columns_for(&runs, kiwi_layout_wheel_count(start));
    o.columns = &columns;
    o.threads = options->has_threads ? options->threads : 0;
    o.pose_weight = options->has_pose_weight ? options->pose_weight : 0.0;
    o.speed_weight = options->has_speed_weight ? options->speed_weight : 1.0;
    o.angle_weight = options->has_angle_weight ? options->angle_weight : 0.0;
    o.speed_weight = options->has_speed_weight ? options->speed_weight : 1.0;
    o.angle_weight = options->has_angle_weight ? options->angle_weight : 0.0;
    o.pixel = options->has_pixel ? options->pixel : 0.0;
    int terminal = isatty(STDERR_FILENO);
    o.progress = terminal ? cli_fit_progress : NULL;
    status = kiwi_fit(&fitted, start, runs.runs, runs.count, names, n, &o,
                      &report, &err);
    if (terminal) {
      fputc('\n', stderr);
    }
  }
  kiwi_run_fit *fits = malloc((runs.count + 1) * sizeof *fits);
  if (status == KIWI_OK && fits == NULL) {
    status = cli_error(&err, KIWI_ENOMEM, "out of memory");
  }
  for (size_t r = 0; status == KIWI_OK && r < runs.count; ++r) {
    kiwi_params *own = NULL; /* the shared values and the run's group's */
    status = cli_fitted_for(fitted, &report, names, n, runs.runs[r].group, &own,
                            &err);
    if (status == KIWI_OK) {
      status = cli_compare_run(own, &runs, r, &fits[r], NULL, &err);
    }
    kiwi_params_free(own);
  }
  if (status == KIWI_OK && options->out_path != NULL) {
    status = cli_write_fitted(options, fitted, &report, names, n, &err);
  }
  if (status == KIWI_OK) {
    cli_print_report(options, &report, names, n);
    cli_print_fit_runs(options, &runs, fits);
    fputs(options->format == KIWI_FORMAT_JSON ? "\n}\n" : "", stdout);
  }
  free(fits);
  free(copy);
  kiwi_params_free(start);
  kiwi_params_free(fitted);
  cli_runs_free(&runs);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi fit`: the options. */
static const cli_option cli_fit_options[] = {
    CLI_OPT_DATA(CLI_REQUIRED),
    CLI_OPT_FREE("the parameters fitted, by name (kiwi params)"),
    CLI_OPT_PARAMS(0, "the robot's parameter file, the start (default: the "
                      "built-in MOGI Ethon)"),
    CLI_TEXT("--out", "FITTED.csv", out_path, "empty file name for", 0,
             "write the fitted parameter file"),
    CLI_OPT_STARTS("Levenberg-Marquardt starts (default 3): the given "
                   "values, then x 0.5, x 2, .."),
    CLI_OPT_CURRENT_WEIGHT,
    CLI_OPT_POSE_WEIGHT,
    CLI_OPT_ANGLE_WEIGHTS,
    CLI_OPT_PIXEL("the camera's m per pixel for --pose-weight (default "
                  "0.00184)"),
    CLI_OPT_THREADS("runs simulated at once (default: every core)"),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_FORMAT("text (default) or json (below)"),
};

const cli_command cli_fit = {
    .name = "fit",
    .summary =
        "grey-box identification from measured runs (Levenberg-Marquardt)",
    .intro =
        "Fits the parameters --free (names of kiwi params; NAME_* ties the "
        "three wheels' NAME_1..NAME_3 to one value; NAME@GROUP one value "
        "per group of runs) of the robot of FILE (default the built-in "
        "Ethon) inside its measured speed loop (kp_speed, ki_speed, "
        "T_speed, t_dead; docs/validation.md) to the runs' motor speeds "
        "and currents, by MINPACK's Levenberg-Marquardt, each value kept > "
        "0 (x_com and y_com may take either sign), the runs simulated on "
        "--threads threads (the result is the same for any number), with a "
        "progress line on a terminal. Prints the values with standard "
        "errors and correlations, flags what the data do not identify, and "
        "--out writes the parameter file (each fitted value's standard "
        "error in its description).",
    .outro =
        "JSON: {\"params\": {NAME: {\"value\", \"stderr\", "
        "\"identifiable\"}}, \"cost\", \"start_cost\", \"iterations\", "
        "\"evaluations\", \"fit\": [per run: {\"file\", "
        "\"speed_relative\", \"speed_beyond_quantisation\", "
        "\"current_relative\", \"fit_percent\"}], \"correlation\": [[..]]}.",
    .options = cli_fit_options,
    .option_count = CLI_LENGTH(cli_fit_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_fit_run,
};
