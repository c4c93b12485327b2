/*
 * `kiwi validate`: measured runs against the model: per channel of one
 * run, or a line per run and the table per group and speed for several;
 * and, for a run with the camera's pose, where the model's path from the
 * set-points ends against the camera's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_crossval.h"

/* Channel k of m motors: the speeds m1vel.., then the currents m1cur..
 * (the model's names, whatever the run's columns are called). */
static void cli_channel_name(char name[32], size_t k, size_t m) {
  (void)snprintf(name, 32, "m%zu%s", k % m + 1, k < m ? "vel" : "cur");
}

/* "three" .. "eight": the text that has always said "the three motors". */
static const char *cli_motor_count_word(size_t m) {
  static const char *const words[9] = {"",     "",    "",      "three", "four",
                                       "five", "six", "seven", "eight"};
  return m < 9 ? words[m] : "";
}

/* Channel k's slot in the version 2 arrays of kiwi_run_fit. */
static size_t cli_channel_slot(size_t k, size_t m) {
  return k < m ? k : KIWI_RUN_MAX_MOTORS + k - m;
}

/* Whether the runs logged currents (the udea-kiwi logs did not). */
static int cli_runs_have_currents(const cli_runs *runs) {
  return runs->columns.current[0] != NULL;
}

/* A run without currents: its speed channels under the run's own names
 * (w1, w2, w3), speeds only. */
static void cli_own_name(char name[32], const cli_runs *runs, size_t k,
                         size_t m) {
  if (cli_runs_have_currents(runs)) {
    cli_channel_name(name, k, m);
  } else {
    (void)snprintf(name, 32, "%s", cli_run_column(runs, 1, k));
  }
}

/* --output-csv: t, then the simulated speeds and currents of m motors (a
 * run that logged no currents: t and the speeds, under the run's own
 * names). */
static int cli_write_series(const char *path, const cli_runs *runs,
                            size_t motors, const double *series,
                            kiwi_error *err) {
  const kiwi_measurement *m = runs->data[0];
  size_t channels = cli_runs_have_currents(runs) ? 2 * motors : motors;
  FILE *out = fopen(path, "w");
  if (out == NULL) {
    return cli_error(err, CLI_EWRITE, "--output-csv %s: cannot write it", path);
  }
  size_t rows = kiwi_measurement_row_count(m);
  const double *t = kiwi_measurement_time(m);
  fputc('t', out);
  for (size_t k = 0; k < channels; ++k) {
    char name[32];
    cli_own_name(name, runs, k, motors);
    fprintf(out, ",%s", name);
  }
  fputc('\n', out);
  for (size_t i = 0; i < rows; ++i) {
    fprintf(out, "%.17g", t[i]);
    for (size_t k = 0; k < channels; ++k) {
      fprintf(
          out, ",%.10g",
          series[(k < motors ? 0 : motors * rows) + motors * i + k % motors]);
    }
    fputc('\n', out);
  }
  int bad = ferror(out);
  bad |= fclose(out) != 0;
  return bad ? cli_error(err, CLI_EWRITE, "--output-csv %s: write failed", path)
             : KIWI_OK;
}

/* How the speeds were cleaned: the JSON's last keys (and its closing
 * brace), or a line of text when they were. */
static void cli_print_despike(const cli_runs *runs, int json) {
  if (json) {
    fputs(",\n  \"speed_despike\": ", stdout);
    cli_json_number(stdout, runs->despike);
    printf(",\n  \"speed_spikes\": %zu\n}\n", runs->spikes);
  } else if (runs->despike > 0.0) {
    printf("  the measured speeds cleaned of %zu spikes first (--despike "
           "%g)\n",
           runs->spikes, runs->despike);
  }
}

/* One run's channels, pooled errors and pose, as JSON or text; video
 * NULL for a run without a video's pose log. */
static void cli_validate_print(const cli_options *options, const cli_runs *runs,
                               const kiwi_run_fit *fit, double final_mm,
                               double rms_mm, const cli_video_result *video) {
  size_t m = fit->motors;
  const char *file = runs->files[0];
  size_t channels = cli_runs_have_currents(runs) ? 2 * m : m;
  if (options->format == KIWI_FORMAT_JSON) {
    fputs("{\n  \"file\": ", stdout);
    cli_json_string(stdout, file);
    fputs(",\n  \"channels\": [", stdout);
    for (size_t k = 0; k < channels; ++k) {
      char name[32];
      cli_own_name(name, runs, k, m);
      size_t at = cli_channel_slot(k, m);
      printf("%s\n    {\"name\": \"%s\"", k ? "," : "", name);
      const char *keys[4] = {"rms", "relative", "beyond_quantisation",
                             "fit_percent"};
      const double values[4] = {fit->motor_rms[at], fit->motor_relative[at],
                                fit->motor_floor_removed[at],
                                fit->motor_fit[at]};
      for (int v = 0; v < 4; ++v) {
        printf(", \"%s\": ", keys[v]);
        cli_json_number(stdout, values[v]);
      }
      fputc('}', stdout);
    }
    const char *keys[7] = {"speed_pooled",   "current_pooled", "pose_final_mm",
                           "pose_rms_mm",    "angle_pooled",   "pose_offset_s",
                           "odometry_rms_mm"};
    const double values[7] = {fit->pooled[0],
                              fit->pooled[1],
                              final_mm,
                              rms_mm,
                              fit->angle_pooled,
                              video != NULL ? video->offset : (double)NAN,
                              video != NULL ? video->odometry_rms_mm
                                            : (double)NAN};
    fputs("\n  ]", stdout);
    for (int v = 0; v < (video != NULL ? 7 : 5); ++v) {
      printf(",\n  \"%s\": ", keys[v]);
      cli_json_number(stdout, values[v]);
    }
    cli_print_despike(runs, 1);
    return;
  }
  printf("Validation of %s on %s\n  channel       RMS error   of RMS   "
         "beyond quantisation   fit (%%)\n",
         cli_source(options), file);
  for (size_t k = 0; k < channels; ++k) {
    char name[32];
    cli_own_name(name, runs, k, m);
    size_t at = cli_channel_slot(k, m);
    printf("  %-8s %12.4g %s %7.2f %%   %7.2f %%            %7.2f\n", name,
           fit->motor_rms[at], k < m ? "rad/s" : "A    ",
           100 * fit->motor_relative[at], 100 * fit->motor_floor_removed[at],
           fit->motor_fit[at]);
  }
  printf("  the %s motors pooled, beyond quantisation: speeds %.2f %%, "
         "currents %.1f %%\n",
         cli_motor_count_word(m), 100 * fit->pooled[0], 100 * fit->pooled[1]);
  printf("  wheel angles (the speeds integrated), the %s motors pooled: "
         "%.2f %% of their RMS\n",
         cli_motor_count_word(m), 100 * fit->angle_pooled);
  cli_print_despike(runs, 0);
  if (video != NULL) {
    printf("  the video's clock at the run's t = 0: %.3f s (the odometry "
           "then %.0f mm RMS from the video's path)\n"
           "  path from the voltages against the video's: %.0f mm apart at "
           "the end, %.0f mm RMS\n",
           video->offset, video->odometry_rms_mm, final_mm, rms_mm);
  } else if (!isnan(final_mm)) {
    printf("  path from the set-points against the camera's: %.0f mm apart "
           "at the end, %.0f mm RMS\n",
           final_mm, rms_mm);
  }
}

/* Several runs: a line each, then the table per group and speed. */
static int cli_validate_many(const cli_options *options, const kiwi_params *p,
                             const kiwi_lti *sys, const cli_runs *runs,
                             double pixel, kiwi_error *err) {
  kiwi_params *kinematics = NULL; /* the direction: the params, or Ethon's */
  int status = p != NULL ? kiwi_params_copy(&kinematics, p, err)
                         : kiwi_params_create_ethon(&kinematics, err);
  cli_cv_run *cv = calloc(runs->count + 1, sizeof *cv);
  if (status == KIWI_OK && cv == NULL) {
    status = cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  int json = options->format == KIWI_FORMAT_JSON;
  fputs(json && status == KIWI_OK ? "{\n  \"runs\": [" : "", stdout);
  for (size_t r = 0; status == KIWI_OK && r < runs->count; ++r) {
    kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
    double final_mm = (double)NAN, rms_mm = (double)NAN;
    status = cli_run_describe(kinematics, runs, r, &cv[r], err);
    if (status == KIWI_OK) {
      status = cli_validate_one(p, sys, runs, r, &fit, NULL, err);
    }
    if (status == KIWI_OK && p != NULL) {
      status = cli_pose_errors(p, runs, r, pixel, &final_mm, &rms_mm, err);
    }
    cv[r].error[0] = fit.pooled[0];
    cv[r].error[1] = fit.pooled[1];
    cv[r].error[2] = (double)NAN;
    if (status == KIWI_OK) {
      cli_run_line(options, runs, r, &cv[r], final_mm, rms_mm, r == 0);
    }
  }
  if (status == KIWI_OK) {
    cli_cv_print_pooled(options, cv, runs->count, "Pooled over the runs");
  }
  free(cv);
  kiwi_params_free(kinematics);
  return status;
}

static int cli_validate_run(const cli_options *options) {
  cli_runs runs;
  int exit_status = cli_load_runs(options, &runs);
  if (exit_status != KIWI_EXIT_OK) {
    return exit_status;
  }
  kiwi_error err = KIWI_ERROR_INIT;
  double pixel = options->has_pixel ? options->pixel : CLI_PIXEL;
  kiwi_params *p = NULL;
  kiwi_lti *sys = NULL;
  int status =
      runs.count > 1 &&
              (options->output_csv != NULL || options->pose_path != NULL)
          ? cli_error(&err, KIWI_EARG, "%s: one --data FILE at a time",
                      options->output_csv != NULL ? "--output-csv" : "--pose")
          : cli_validate_load(options, &p, &sys, &err);
  if (status == KIWI_OK && runs.count > 1) {
    status = cli_validate_many(options, p, sys, &runs, pixel, &err);
  } else if (status == KIWI_OK) {
    double *series = NULL, final_mm = (double)NAN, rms_mm = (double)NAN;
    kiwi_run_fit fit;
    cli_video_result video;
    status = cli_validate_one(p, sys, &runs, 0, &fit, &series, &err);
    if (status == KIWI_OK && options->pose_path != NULL) {
      status = p != NULL ? cli_video_errors(p, &runs, 0, options,
                                            options->pose_path, &video, &err)
                         : cli_error(&err, KIWI_EARG,
                                     "--pose needs the robot's --params (a "
                                     "black box has no path)");
      final_mm = video.final_mm;
      rms_mm = video.rms_mm;
    } else if (status == KIWI_OK && p != NULL) {
      status = cli_pose_errors(p, &runs, 0, pixel, &final_mm, &rms_mm, &err);
    }
    if (status == KIWI_OK && options->output_csv != NULL) {
      status = cli_write_series(options->output_csv, &runs, fit.motors, series,
                                &err);
    }
    if (status == KIWI_OK) {
      cli_validate_print(options, &runs, &fit, final_mm, rms_mm,
                         options->pose_path != NULL ? &video : NULL);
    }
    free(series);
  }
  kiwi_params_free(p);
  kiwi_lti_free(sys);
  cli_runs_free(&runs);
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi validate`: the options. */
static const cli_option cli_validate_options[] = {
    CLI_OPT_DATA(CLI_REQUIRED),
    CLI_OPT_PARAMS(CLI_OR_NEXT, "the robot's parameter file, e.g. "
                                "params/robotino2-fitted.csv (default: the "
                                "built-in MOGI Ethon)"),
    CLI_OPT_SYSTEM(0, "a black box of kiwi ident, in place of the robot"),
    CLI_TEXT("--output-csv", "SIM.csv", output_csv, "empty file name for", 0,
             "write the simulated series at the measured times: t, then "
             "m1vel,m2vel,m3vel,m1cur,m2cur,m3cur in the data's units (one "
             "run only)"),
    CLI_OPT_PIXEL("the camera's m per pixel (default 0.00184)"),
    CLI_TEXT("--pose", "VIDEO.csv", pose_path, "empty file name for", 0,
             "a pose log on its own clock (time_s, x_m, y_m, phi_rad: the "
             "udea-kiwi videos, traj_vid_N.csv): its clock offset found "
             "from the run's odometry, then the path from the voltages "
             "started where the video saw the robot start, against it "
             "(one run only)"),
    CLI_NUMBER("--pose-offset", "S", pose_offset, -3600.0, 3600.0, 0,
               "--pose-offset needs seconds within +-3600, not", CLI_DETAIL,
               "the video's clock at the run's t = 0, s, instead of "
               "searching +-max-offset for it (refined within +-5 ms; the "
               "heading is always fitted)"),
    CLI_NUMBER("--max-offset", "S", max_offset, 0.0, 3600.0, 1,
               "--max-offset needs seconds in (0, 3600], not", CLI_DETAIL,
               "the largest clock offset searched, s (default 10)"),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_FORMAT("text (default) or json (below)"),
};

const cli_command cli_validate = {
    .name = "validate",
    .summary =
        "measured runs against the model: errors per channel, path against the "
        "camera",
    .intro =
        "Simulates the measured runs with the robot of FITTED.csv (its "
        "speed loop included) and prints, per motor speed and current, the "
        "RMS error, the error relative to the RMS of the measurement, the "
        "same with the logs' quantisation taken out (sqrt(e^2 - q^2), q = "
        "step / sqrt(12)) and MATLAB compare's fit 100 (1 - ||y - y_hat|| "
        "/ ||y - mean(y)||). For a run with the camera's pose (columns "
        "xpos, ypos, ang: the driving runs), the path the model drives "
        "from the set-points alone (kiwi_run_path: its loop, its wheels, "
        "the floor's slip) started where and as the camera saw the robot "
        "start, against the camera's path: the distance between their end "
        "points and their RMS distance, mm. --system SYS.json (of kiwi "
        "ident) validates the black box instead: speeds only (its currents "
        "are NaN). Several runs (or a glob pattern) give a line per run "
        "and the median and largest errors per group (the file name up to "
        "its first '_', or @group=NAME) and speed, as kiwi crossval prints "
        "them.",
    .outro = "JSON, one run: {\"file\", \"channels\": [{\"name\", \"rms\", "
             "\"relative\", \"beyond_quantisation\", \"fit_percent\"}, ..], "
             "\"speed_pooled\", \"current_pooled\", \"pose_final_mm\", "
             "\"pose_rms_mm\"} (pooled: the three motors' errors beyond "
             "quantisation over their RMS together; the pose null without a "
             "camera); several: {\"runs\": [{\"file\", \"group\", \"speed\", "
             "\"direction_deg\", \"speed_pooled\", \"current_pooled\", "
             "\"pose_final_mm\", \"pose_rms_mm\"}], \"pooled\": [as kiwi "
             "crossval]}.",
    .options = cli_validate_options,
    .option_count = CLI_LENGTH(cli_validate_options),
    .formats = KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_validate_run,
};
