/*
 * The slip of driving runs, row by row, shared by kiwi slip and plot --kind
 * slip (cli.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/constants.h"
#include "cli.h"

/* A named column's values, or NULL (with the error set). */
static const double *cli_column(const kiwi_measurement *m, const char *name,
                                kiwi_error *err) {
  size_t index = 0;
  return kiwi_measurement_find(m, name, &index, err) == KIWI_OK
             ? kiwi_measurement_values(m, index)
             : NULL;
}

double cli_slip_ratio(const cli_slip_row *row) {
  return row->wheels > 0.0 ? 1.0 - row->camera / row->wheels : (double)NAN;
}

static int cli_slip_of(const kiwi_params *p, const cli_runs *runs, size_t r,
                       double pixel, cli_slip_row *row, kiwi_error *err) {
  const kiwi_measurement *m = runs->data[r];
  size_t rows = kiwi_measurement_row_count(m);
  const double *x = cli_column(m, "xpos", err);
  const double *y = x != NULL ? cli_column(m, "ypos", err) : NULL;
  const double *a = y != NULL ? cli_column(m, "ang", err) : NULL;
  const double *sx = a != NULL ? cli_column(m, "xsetspeed", err) : NULL;
  const double *sy = sx != NULL ? cli_column(m, "ysetspeed", err) : NULL;
  if (sy == NULL) {
    return KIWI_EARG;
  }
  double *pose = malloc((3 * rows + 1) * sizeof(double));
  if (pose == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  kiwi_run_columns c = cli_columns_for(runs, kiwi_layout_wheel_count(p));
  int status = kiwi_run_odometry(p, m, &c, NULL, pose, 3 * rows, err);
  if (status == KIWI_OK) {
    size_t last = rows - 1;
    row->direction =
        fmod(atan2(sy[last], sx[last]) * 180.0 / KIWI__PI + 360.0, 360.0);
    row->speed = hypot(sx[last], sy[last]);
    row->wheels = hypot(pose[3 * last], pose[3 * last + 1]);
    row->camera = pixel * hypot(x[last] - x[0], y[last] - y[0]);
    row->heading_wheels = pose[3 * last + 2] * 180.0 / KIWI__PI;
    /* the camera's angle unwrapped: no step of more than 180 deg */
    double turn = 0.0;
    for (size_t i = 1; i < rows; ++i) {
      double d = a[i] - a[i - 1];
      turn += d - 360.0 * round(d / 360.0);
    }
    row->heading_camera = turn;
  }
  free(pose);
  return status;
}

int cli_slip_rows(const cli_options *options, const cli_runs *runs,
                  cli_slip_row *rows, kiwi_error *err) {
  kiwi_params *p = NULL;
  int status = cli_load_params(options, &p, err);
  double pixel = options->has_pixel ? options->pixel : CLI_PIXEL;
  for (size_t r = 0; status == KIWI_OK && r < runs->count; ++r) {
    status = cli_slip_of(p, runs, r, pixel, &rows[r], err);
  }
  kiwi_params_free(p);
  return status;
}
