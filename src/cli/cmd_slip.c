/*
 * `kiwi slip`: the path the wheels' measured speeds give (rolling without
 * slip, kiwi_run_odometry) beside the camera's pose of a driving run: how
 * far the no-slip assumption of the model holds, per run and against the
 * direction of travel.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define CLI_PI 3.14159265358979323846

static const char cli_slip_usage[] =
    "Usage: kiwi slip --data FILE[,FILE..] [--params FILE] [--pixel M]\n"
    "                 [--format text|json]\n"
    "\n"
    "For each driving run (data/robotino2/driving: the camera's pose in\n"
    "columns xpos, ypos (pixels) and ang (deg)), the displacement the\n"
    "measured wheel speeds give by the kinematics of FILE (default the\n"
    "built-in Ethon; give params/robotino.csv) without slip, the camera's\n"
    "displacement (--pixel m per pixel, default 0.00184, the source's\n"
    "calibration), the slip 1 - camera / wheels, and the heading change\n"
    "by each. The direction of travel is that of the set-point (xsetspeed,\n"
    "ysetspeed) in the robot frame.\n"
    "\n"
    "JSON: {\"runs\": [{\"file\", \"direction_deg\", \"speed\", "
    "\"wheel_distance\",\n"
    "\"camera_distance\", \"slip\", \"heading_wheels_deg\", "
    "\"heading_camera_deg\"}, ..]}.\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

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
  int status =
      kiwi_run_odometry(p, m, &runs->columns, NULL, pose, 3 * rows, err);
  if (status == KIWI_OK) {
    size_t last = rows - 1;
    row->direction =
        fmod(atan2(sy[last], sx[last]) * 180.0 / CLI_PI + 360.0, 360.0);
    row->speed = hypot(sx[last], sy[last]);
    row->wheels = hypot(pose[3 * last], pose[3 * last + 1]);
    row->camera = pixel * hypot(x[last] - x[0], y[last] - y[0]);
    row->heading_wheels = pose[3 * last + 2] * 180.0 / CLI_PI;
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

static int cli_slip_run(const cli_options *options) {
  cli_runs runs;
  int exit_status = cli_load_runs(options, &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  cli_slip_row *rows = malloc((runs.count + 1) * sizeof *rows);
  int status = rows != NULL ? cli_slip_rows(options, &runs, rows, &err)
                            : cli_error(&err, KIWI_ENOMEM, "out of memory");
  int json = options->format == KIWI_FORMAT_JSON;
  if (status == KIWI_OK) {
    fputs(json ? "{\n  \"runs\": ["
               : "run                        dir (deg)  m/s   wheels (m)  "
                 "camera (m)  slip   heading: wheels  camera (deg)\n",
          stdout);
    for (size_t r = 0; r < runs.count; ++r) {
      const cli_slip_row *w = &rows[r];
      double slip = cli_slip_ratio(w);
      if (json) {
        fputs(r ? ",\n    {\"file\": " : "\n    {\"file\": ", stdout);
        cli_json_string(stdout, runs.files[r]);
        /* every value through the one writer of numbers: a run without
         * motion has NaN and infinite ones, which bare %g spelt -nan */
        static const char *const keys[7] = {
            "direction_deg",     "speed", "wheel_distance",
            "camera_distance",   "slip",  "heading_wheels_deg",
            "heading_camera_deg"};
        const double values[7] = {w->direction,     w->speed, w->wheels,
                                  w->camera,        slip,     w->heading_wheels,
                                  w->heading_camera};
        for (int k = 0; k < 7; ++k) {
          printf(", \"%s\": ", keys[k]);
          cli_json_number(stdout, values[k]);
        }
        fputc('}', stdout);
      } else {
        const char *name = strrchr(runs.files[r], '/');
        printf("%-26s %7.1f  %5.2f  %9.3f  %10.3f  %5.1f %%  %8.1f  %8.1f\n",
               name != NULL ? name + 1 : runs.files[r], w->direction, w->speed,
               w->wheels, w->camera, 100.0 * slip, w->heading_wheels,
               w->heading_camera);
      }
    }
    fputs(json ? "\n  ]\n}\n" : "", stdout);
  }
  free(rows);
  cli_runs_free(&runs);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

const cli_command cli_slip = {
    "slip",
    "wheel odometry against the camera's pose: where rolling without slip "
    "holds",
    cli_slip_usage,
    KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    KIWI_FORMAT_TEXT,
    KIWI_OPT_PARAMS | KIWI_OPT_RUN | KIWI_OPT_SLIP,
    cli_slip_run,
    0};
