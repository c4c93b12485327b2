/*
 * `kiwi plot --kind slip`: the slip of each driving run (kiwi slip)
 * against its direction of travel, a series per speed: where on the
 * circle of directions rolling without slip holds.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

int cli_plot_slip(const cli_options *options) {
  cli_runs runs;
  int exit_status = cli_load_runs(options, &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  cli_slip_row *rows = malloc((runs.count + 1) * sizeof *rows);
  double *speeds = malloc((runs.count + 1) * sizeof *speeds);
  int status = rows != NULL && speeds != NULL
                   ? cli_slip_rows(options, &runs, rows, &err)
                   : cli_error(&err, KIWI_ENOMEM, "out of memory");
  /* the speeds, each to the cm/s, slowest first */
  size_t speed_count = 0;
  for (size_t r = 0; status == KIWI_OK && r < runs.count; ++r) {
    double v = round(100.0 * rows[r].speed) / 100.0;
    size_t k = 0;
    while (k < speed_count && speeds[k] != v) {
      ++k;
    }
    if (k == speed_count) {
      for (k = speed_count++; k > 0 && speeds[k - 1] > v; --k) {
        speeds[k] = speeds[k - 1];
      }
      speeds[k] = v;
    }
  }
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, &err);
  if (status == KIWI_OK) {
    for (size_t k = 0; k < speed_count; ++k) {
      fprintf(gp, "$speed%zu << EOD\n", k);
      for (size_t r = 0; r < runs.count; ++r) {
        if (round(100.0 * rows[r].speed) / 100.0 == speeds[k]) {
          fprintf(gp, "%.10g %.10g\n", rows[r].direction,
                  100.0 * cli_slip_ratio(&rows[r]));
        }
      }
      fputs("EOD\n", gp);
    }
    fprintf(gp,
            "set title 'Slip of the driving runs against the direction "
            "of travel (%zu runs)'\nset xlabel 'direction of travel in "
            "the robot frame (deg)'\nset ylabel 'slip 1 - camera / "
            "wheels (%%)'\nset xrange [-10:370]\nset yrange [0:*]\n"
            "set offsets 0, 0, 5, 0\nset xtics 45\nset grid\n"
            "set key outside right\nplot ",
            runs.count);
    for (size_t k = 0; k < speed_count; ++k) {
      fprintf(gp,
              "%s$speed%zu using 1:2 with points pt 7 ps 1.2 lc %zu title "
              "'%.2f m/s'",
              k ? ", " : "", k, k + 1, speeds[k]);
    }
    fputc('\n', gp);
    status = cli_gnuplot_close(&plot, &err);
  }
  free(rows);
  free(speeds);
  cli_runs_free(&runs);
  if (status == KIWI_OK) {
    cli_plot_wrote(options);
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}
