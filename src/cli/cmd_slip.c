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

/* `kiwi slip`: the options. */
static const cli_option cli_slip_options[] = {
    CLI_OPT_DATA(CLI_REQUIRED),
    CLI_OPT_PARAMS(0, "the robot's parameter file for its kinematics "
                      "(default: the built-in MOGI Ethon; give "
                      "params/robotino.csv)"),
    CLI_OPT_PIXEL("the camera's m per pixel (default 0.00184, the source's "
                  "calibration)"),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_FORMAT("text (default), or json: {\"runs\": [{\"file\", "
                   "\"direction_deg\", \"speed\", \"wheel_distance\", "
                   "\"camera_distance\", \"slip\", "
                   "\"heading_wheels_deg\", \"heading_camera_deg\"}, "
                   "..]}"),
};

const cli_command cli_slip = {
    .name = "slip",
    .summary =
        "wheel odometry against the camera's pose: where rolling without slip "
        "holds",
    .intro = "For each driving run (data/robotino2/driving: the camera's pose "
             "in columns xpos, ypos (pixels) and ang (deg)), the displacement "
             "the measured wheel speeds give by the kinematics of FILE without "
             "slip, the camera's displacement, the slip 1 - camera / wheels, "
             "and the heading change by each. The direction of travel is that "
             "of the set-point (xsetspeed, ysetspeed) in the robot frame.",
    .options = cli_slip_options,
    .option_count = CLI_LENGTH(cli_slip_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_slip_run,
};
