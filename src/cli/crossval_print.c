/*
 * kiwi crossval's output (cmd_crossval.c): each fold's fit and its
 * held-out runs, then the pooled table per group and speed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/constants.h"
#include "cli.h"
#include "cli_crossval.h"

/* A run's group, speed and direction from its set-points (their median
 * over the rows where they are not all zero, through the kinematics). */
/* The mean body set-point (xsetspeed, ysetspeed: m/s in the robot frame,
 * as the Robotino 2 driving runs log it) into body[0..1]; 0 when the run
 * has no such columns. */
static int cli_logged_body(const kiwi_measurement *m, double body[3]) {
  static const char *const names[2] = {"xsetspeed", "ysetspeed"};
  size_t rows = kiwi_measurement_row_count(m);
  for (int k = 0; k < 2; ++k) {
    size_t index = 0;
    if (kiwi_measurement_find(m, names[k], &index, NULL) != KIWI_OK) {
      return 0;
    }
    const double *v = kiwi_measurement_values(m, index);
    double sum = 0.0;
    for (size_t i = 0; i < rows; ++i) {
      sum += v[i];
    }
    body[k] = sum / (double)rows;
  }
  return 1;
}

int cli_run_describe(const kiwi_params *p, const cli_runs *runs, size_t r,
                     cli_cv_run *out, kiwi_error *err) {
  const char *file = strrchr(runs->files[r], '/');
  file = file != NULL ? file + 1 : runs->files[r];
  const char *group = runs->runs[r].group;
  if (group != NULL) {
    (void)snprintf(out->group, sizeof out->group, "%s", group);
  } else {
    size_t length = strcspn(file, "_.");
    (void)snprintf(out->group, sizeof out->group, "%.*s", (int)length, file);
  }
  double wheels[KIWI_RUN_MAX_MOTORS] = {0}, body[3] = {0, 0, 0};
  if (cli_logged_body(runs->data[r], body)) {
    /* the run's own body set-points: the table does not depend on the
     * model's geometry (a black box has none) */
    out->speed = round(100.0 * hypot(body[0], body[1])) / 100.0;
    double angle = atan2(body[1], body[0]) * 180.0 / KIWI__PI;
    out->direction = out->speed > 0.0 ? fmod(angle + 360.0, 360.0) : 0.0;
    out->direction = round(2.0 * out->direction) / 2.0; /* to 0.5 deg */
    return KIWI_OK;
  }
  const kiwi_measurement *m = runs->data[r];
  size_t rows = kiwi_measurement_row_count(m), moving = 0;
  size_t motors = kiwi_layout_wheel_count(p);
  kiwi_run_columns c = cli_columns_for(runs, motors);
  int status = c.motors == motors
                   ? KIWI_OK
                   : cli_error(err, KIWI_EARG,
                               "the run's columns name %zu motors, the "
                               "robot has %zu wheels",
                               c.motors, motors);
  for (size_t j = 0; status == KIWI_OK && j < motors; ++j) {
    size_t index = 0;
    kiwi_wheel wheel;
    status = kiwi_layout_wheel(p, j, &wheel, err);
    if (status == KIWI_OK) {
      status =
          kiwi_measurement_find(m, cli_run_column(runs, 0, j), &index, err);
    }
    const double *sp =
        status == KIWI_OK ? kiwi_measurement_values(m, index) : NULL;
    double sum = 0.0;
    for (size_t i = 0; sp != NULL && i < rows; ++i) {
      sum += sp[i]; /* a driving run's set-points are constant */
    }
    wheels[j] = c.speed_sign * sum / (double)rows * wheel.gear;
    moving += sum != 0.0;
  }
  double layout = 0.0; /* a Kiwi file keeps its closed-form T4 */
  if (status == KIWI_OK) {
    status = kiwi_params_get(p, "wheels", &layout, err);
  }
  if (status == KIWI_OK) {
    status = layout > 0.0
                 ? kiwi_layout_wheels_to_body(p, wheels, motors, body, err)
                 : kiwi_kinematics_wheels_to_body(p, wheels, body, err);
  }
  out->speed = round(100.0 * hypot(body[0], body[1])) / 100.0;
  double angle = atan2(body[1], body[0]) * 180.0 / KIWI__PI;
  out->direction = moving > 0 ? fmod(angle + 360.0, 360.0) : 0.0;
  out->direction = round(2.0 * out->direction) / 2.0; /* to 0.5 deg */
  return status;
}

void cli_run_line(const cli_options *options, const cli_runs *runs, size_t r,
                  const cli_cv_run *c, double final_mm, double rms_mm,
                  int first) {
  if (options->format == KIWI_FORMAT_JSON) {
    fputs(first ? "\n    {\"file\": " : ",\n    {\"file\": ", stdout);
    cli_json_string(stdout, runs->files[r]);
    fputs(", \"group\": ", stdout);
    cli_json_string(stdout, c->group);
    static const char *const keys[6] = {"speed",         "direction_deg",
                                        "speed_pooled",  "current_pooled",
                                        "pose_final_mm", "pose_rms_mm"};
    const double values[6] = {c->speed,    c->direction, c->error[0],
                              c->error[1], final_mm,     rms_mm};
    for (int k = 0; k < 6; ++k) {
      printf(", \"%s\": ", keys[k]);
      cli_json_number(stdout, values[k]);
    }
    fputc('}', stdout);
    return;
  }
  const char *file = strrchr(runs->files[r], '/');
  printf("  %-24s %-6s %.2f m/s %5.1f deg: speeds %5.2f %%, currents %5.1f %%",
         file != NULL ? file + 1 : runs->files[r], c->group, c->speed,
         c->direction, 100.0 * c->error[0], 100.0 * c->error[1]);
  if (!isnan(final_mm)) {
    printf(", path %4.0f mm at the end, %4.0f mm RMS", final_mm, rms_mm);
  }
  fputc('\n', stdout);
}

void cli_cv_print_fold(const cli_options *options, const cli_runs *runs,
                       const cli_cv_run *cv, size_t fold, size_t train,
                       const char *const *names, size_t n,
                       const kiwi_fit_report *report) {
  int json = options->format == KIWI_FORMAT_JSON;
  size_t test = 0;
  for (size_t r = 0; r < runs->count; ++r) {
    test += cv[r].fold == fold;
  }
  if (json) {
    printf("%s\n    {\"fold\": %zu, \"train\": %zu, \"test\": %zu, "
           "\"params\": {",
           fold ? "," : "", fold + 1, train, test);
    for (size_t k = 0; k < n; ++k) {
      fputs(k ? ", " : "", stdout);
      cli_json_string(stdout, names[k]);
      fputs(": ", stdout);
      cli_json_number(stdout, report->value[k]);
    }
    fputs("},\n     \"runs\": [", stdout);
  } else {
    printf("Fold %zu: fitted on %zu runs (cost %.6g), %zu held out:", fold + 1,
           train, report->cost, test);
    for (size_t k = 0; k < n; ++k) {
      printf(" %s = %.6g", names[k], report->value[k]);
    }
    fputc('\n', stdout);
  }
  size_t shown = 0;
  for (size_t r = 0; r < runs->count; ++r) {
    const cli_cv_run *c = &cv[r];
    if (c->fold != fold) {
      continue;
    }
    if (json) {
      fputs(shown++ ? ",\n       {\"file\": " : "\n       {\"file\": ", stdout);
      cli_json_string(stdout, runs->files[r]);
      fputs(", \"group\": ", stdout);
      cli_json_string(stdout, c->group);
      const char *keys[6] = {
          "speed",          "direction_deg",          "speed_pooled",
          "current_pooled", "black_box_speed_pooled", NULL};
      const double values[5] = {c->speed, c->direction, c->error[0],
                                c->error[1], c->error[2]};
      for (int k = 0; keys[k] != NULL; ++k) {
        printf(", \"%s\": ", keys[k]);
        cli_json_number(stdout, values[k]);
      }
      fputc('}', stdout);
    } else {
      const char *file = strrchr(runs->files[r], '/');
      printf("  %-24s %-6s %.2f m/s %5.1f deg: speeds %5.2f %%, currents "
             "%5.1f %%",
             file != NULL ? file + 1 : runs->files[r], c->group, c->speed,
             c->direction, 100.0 * c->error[0], 100.0 * c->error[1]);
      if (!isnan(c->error[2])) {
        printf(", black box %5.2f %%", 100.0 * c->error[2]);
      }
      fputc('\n', stdout);
    }
  }
  fputs(json ? "]}" : "", stdout);
}

static int cli_cv_compare(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The median of count values (sorted in place); NAN for none. */
static double cli_cv_median(double *v, size_t count) {
  if (count == 0) {
    return (double)NAN;
  }
  qsort(v, count, sizeof *v, cli_cv_compare);
  return count % 2 ? v[count / 2] : 0.5 * (v[count / 2 - 1] + v[count / 2]);
}

/* The pooled row of the runs in (group, speed). */
static void cli_cv_row(const cli_options *options, const cli_cv_run *cv,
                       size_t count, const char *group, double speed, int first,
                       double *scratch) {
  double *grey = scratch, *current = grey + count, *black = current + count;
  size_t runs = 0, better = 0;
  double worst = 0.0;
  for (size_t r = 0; r < count; ++r) {
    if (strcmp(cv[r].group, group) != 0 || cv[r].speed != speed) {
      continue;
    }
    grey[runs] = cv[r].error[0];
    current[runs] = cv[r].error[1];
    black[runs] = cv[r].error[2];
    better += cv[r].error[0] < cv[r].error[2];
    worst = fmax(worst, cv[r].error[0]);
    ++runs;
  }
  int boxed = runs > 0 && !isnan(black[0]);
  double values[5] = {cli_cv_median(grey, runs), worst,
                      cli_cv_median(current, runs),
                      boxed ? cli_cv_median(black, runs) : (double)NAN,
                      boxed ? (double)better / (double)runs : (double)NAN};
  if (options->format == KIWI_FORMAT_JSON) {
    fputs(first ? "\n    {\"group\": " : ",\n    {\"group\": ", stdout);
    cli_json_string(stdout, group);
    printf(", \"speed\": %.17g, \"runs\": %zu", speed, runs);
    static const char *const keys[5] = {
        "speed_median", "speed_max", "current_median", "black_box_speed_median",
        "better_than_black_box"};
    for (int k = 0; k < 5; ++k) {
      printf(", \"%s\": ", keys[k]);
      cli_json_number(stdout, values[k]);
    }
    fputc('}', stdout);
    return;
  }
  printf("  %-8s %4.2f %4zu   %6.2f %%  %6.2f %%", group, speed, runs,
         100.0 * values[0], 100.0 * values[1]);
  if (isnan(values[2])) { /* a black box has no currents */
    fputs("        -", stdout);
  } else {
    printf("  %6.1f %%", 100.0 * values[2]);
  }
  if (boxed) {
    printf("   %6.2f %%   %5.1f %%", 100.0 * values[3], 100.0 * values[4]);
  }
  fputc('\n', stdout);
}

void cli_cv_print_pooled(const cli_options *options, const cli_cv_run *cv,
                         size_t count, const char *title) {
  int json = options->format == KIWI_FORMAT_JSON;
  if (json) {
    fputs("\n  ],\n  \"pooled\": [", stdout);
  } else {
    printf("\n%s: speed error beyond quantisation\n  group    m/s  runs   "
           "median    largest   current     black box  grey better\n",
           title);
  }
  double *scratch = malloc((3 * count + 1) * sizeof *scratch);
  int first = 1;
  for (size_t r = 0; scratch != NULL && r < count; ++r) {
    int seen = 0; /* each (group, speed) once, in the runs' order */
    for (size_t s = 0; !seen && s < r; ++s) {
      seen =
          strcmp(cv[s].group, cv[r].group) == 0 && cv[s].speed == cv[r].speed;
    }
    if (!seen) {
      cli_cv_row(options, cv, count, cv[r].group, cv[r].speed, first, scratch);
      first = 0;
    }
  }
  free(scratch);
  fputs(json ? "\n  ]\n}\n" : "", stdout);
}
