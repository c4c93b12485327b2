/*
 * `kiwi plot --kind validate`: a measured run against the model, as kiwi
 * validate measures it: each motor's measured and simulated speed over
 * time, and the currents below.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_plot_validate(const cli_options *options) {
  cli_runs runs;
  int exit_status =
      cli_load_one_run(options, "kiwi plot --kind validate", &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  double *series = NULL;
  kiwi_run_fit fit;
  int status = cli_validate_model(options, &runs, &fit, &series, &err);
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, &err);
  if (status == KIWI_OK) {
    const kiwi_measurement *m = runs.data[0];
    size_t rows = kiwi_measurement_row_count(m);
    size_t motors = fit.motors, channels = 2 * motors;
    const double *t = kiwi_measurement_time(m);
    const double *col[2 * KIWI_RUN_MAX_MOTORS];
    const char *names[2 * KIWI_RUN_MAX_MOTORS];
    for (size_t k = 0; k < channels; ++k) {
      size_t index = 0;
      names[k] = cli_run_column(&runs, k < motors ? 1 : 2, k % motors);
      (void)kiwi_measurement_find(m, names[k], &index, NULL);
      col[k] = kiwi_measurement_values(m, index);
    }
    fputs("$data << EOD\n", gp);
    for (size_t i = 0; i < rows; ++i) {
      fprintf(gp, "%.10g", t[i]);
      for (size_t k = 0; k < channels; ++k) {
        fprintf(
            gp, " %.10g %.10g", col[k][i],
            series[(k < motors ? 0 : motors * rows) + motors * i + k % motors]);
      }
      fputc('\n', gp);
    }
    const char *file = strrchr(runs.files[0], '/');
    fprintf(gp,
            "EOD\nset multiplot layout 2,1 title '%s against the model: "
            "errors beyond quantisation %.1f %% (speeds), %.0f %% "
            "(currents)'\nset ylabel 'motor speed (rad/s)'\nplot ",
            file != NULL ? file + 1 : runs.files[0], 100.0 * fit.pooled[0],
            100.0 * fit.pooled[1]);
    for (size_t k = 0; k < channels; ++k) {
      if (k == motors) {
        fputs("\nset ylabel 'motor current (A)'\nset xlabel 't (s)'\nplot ",
              gp);
      }
      fprintf(gp,
              "%s$data using 1:%zu with points pt 7 ps 0.3 lc %zu title '%s "
              "measured', $data using 1:%zu with lines lw 2 lc %zu title "
              "'%s model'",
              k % motors ? ", " : "", 2 + 2 * k, k % motors + 1, names[k],
              3 + 2 * k, k % motors + 1, names[k]);
    }
    fputs("\nunset multiplot\n", gp);
    status = cli_gnuplot_close(&plot, &err);
  }
  free(series);
  cli_runs_free(&runs);
  if (status == KIWI_OK) {
    cli_plot_wrote(options);
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}
