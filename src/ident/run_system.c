/*
 * A measured run and a black-box discrete system (kiwi/run_system.h): the
 * run resampled on a uniform grid, one subspace model per motor, and a
 * discrete system simulated on the run's time stamps.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "ident/run_internal.h"
#include "kiwi/connect.h"
#include "kiwi/run.h"
#include "kiwi/run_system.h"
#include "kiwi/stepper.h"

#define KIWI__MAX_GRID 100000000u /* samples of one resampled run */

/* Grid samples of a run at ts: t0 + k ts <= t_end. */
static int kiwi__grid_samples(const kiwi_measurement *run, double ts,
                              size_t *samples, const char *who,
                              kiwi_error *err) {
  size_t rows = kiwi_measurement_row_count(run);
  const double *t = kiwi_measurement_time(run);
  if (!(ts > 0.0) || !isfinite(ts)) {
    return kiwi__fail(err, KIWI_EARG, "%s: ts %g: a sampling time > 0 s", who,
                      ts);
  }
  double span = rows > 0 ? t[rows - 1] - t[0] : 0.0;
  if (!(span <= KIWI_RUN_MAX_SPAN)) {
    return kiwi__fail(
        err, KIWI_EARG,
        "%s: the run spans %g s: at most %g s (KIWI_RUN_MAX_SPAN); "
        "cut it into runs",
        who, span, KIWI_RUN_MAX_SPAN);
  }
  double count = floor(span / ts * (1.0 + 1e-12)) + 1.0;
  if (!(count <= (double)KIWI__MAX_GRID)) {
    return kiwi__fail(err, KIWI_ESIZE,
                      "%s: ts %g s over %g s of run: more than %u samples", who,
                      ts, span, KIWI__MAX_GRID);
  }
  *samples = (size_t)count;
  return KIWI_OK;
}

int kiwi_run_resample(const kiwi_measurement *run,
                      const kiwi_run_columns *columns, double ts,
                      double *setpoint, double *speed, size_t capacity,
                      size_t *samples, kiwi_error *err) {
  const char *who = "kiwi_run_resample";
  KIWI__REQUIRE(run, who, err);
  size_t count = 0;
  int status = kiwi__grid_samples(run, ts, &count, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (samples != NULL) {
    *samples = count;
  }
  kiwi_run_columns defaults;
  const kiwi_run_columns *c = kiwi__run_columns_or(columns, NULL, &defaults);
  size_t m = kiwi__run_motors(c);
  if (kiwi__run_check_motors(NULL, m, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  if (KIWI__IS_SIZE_QUERY(setpoint, capacity)) {
    return kiwi__size_answer(count * m, 0, who, err);
  }
  status = kiwi__check_buffer(setpoint, capacity, count * m, "setpoint",
                              "doubles", who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_buffer(speed, capacity, count * m, "speed", "doubles",
                                who, err);
  }
  const double *col[3 * KIWI_RUN_MAX_MOTORS] = {NULL};
  if (status == KIWI_OK) {
    status = kiwi__run_columns(run, c, NULL, col, &m, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  const double *t = kiwi_measurement_time(run);
  size_t rows = kiwi_measurement_row_count(run), row = 0;
  for (size_t k = 0; k < count; ++k) {
    double tk = t[0] + (double)k * ts;
    while (row + 1 < rows && t[row + 1] <= tk) {
      ++row;
    }
    size_t next = row + 1 < rows ? row + 1 : row;
    double span = t[next] - t[row];
    double w = span > 0.0 ? fmin(1.0, (tk - t[row]) / span) : 0.0;
    for (size_t j = 0; j < m; ++j) {
      const double *v = col[KIWI__COL_SPEED(j)];
      setpoint[m * k + j] = col[KIWI__COL_SETPOINT(j)][row];
      speed[m * k + j] = v[row] + w * (v[next] - v[row]);
    }
  }
  return KIWI_OK;
}

/* Motor j's experiments: the runs' resampled set-point j and speed j. */
typedef struct kiwi__motor_data {
  double *u, *y; /* all runs, run after run */
  kiwi_subspace_experiment *ex;
} kiwi__motor_data;

/* Motor j's experiments from the resampled runs (samples[r] rows of m each
 * in setpoint and speed): every run whose set-point for it moves, with
 * `rest` samples of rest before it when the run starts at rest, its
 * signals into u and y. Returns how many experiments ex holds. */
static size_t kiwi__motor_experiments(size_t j, size_t m, size_t count,
                                      const size_t *samples,
                                      const double *setpoint,
                                      const double *speed, size_t rest,
                                      double *u, double *y,
                                      kiwi_subspace_experiment *ex) {
  size_t used = 0, at = 0, into = 0;
  for (size_t r = 0; r < count; ++r) {
    int moves = 0;
    for (size_t k = 0; k < samples[r]; ++k) {
      moves |= setpoint[m * (at + k) + j] != 0.0;
    }
    if (moves) { /* a run where motor j stands still says nothing of it */
      size_t lead = speed[m * at + j] == 0.0 ? rest : 0;
      double *ur = u + into, *yr = y + into;
      memset(ur, 0, lead * sizeof(double));
      memset(yr, 0, lead * sizeof(double));
      for (size_t k = 0; k < samples[r]; ++k) {
        ur[lead + k] = setpoint[m * (at + k) + j];
        yr[lead + k] = speed[m * (at + k) + j];
      }
      ex[used++] = (kiwi_subspace_experiment){lead + samples[r], ur, yr};
      into += lead + samples[r];
    }
    at += samples[r];
  }
  return used;
}

static int kiwi__motor_models(const kiwi_measurement *const *runs, size_t count,
                              const kiwi_run_columns *columns, double ts,
                              const kiwi_subspace_options *options, size_t m,
                              kiwi_lti **motor, kiwi_subspace_report *reports,
                              const char *who, kiwi_error *err) {
  size_t *samples = calloc(count, sizeof(size_t)), total = 0;
  int status = samples ? KIWI_OK
                       : kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", who);
  for (size_t r = 0; status == KIWI_OK && r < count; ++r) {
    status = runs[r] != NULL
                 ? kiwi__grid_samples(runs[r], ts, &samples[r], who, err)
                 : kiwi__fail(err, KIWI_EARG, "%s: runs[%zu] is NULL", who, r);
    total += samples[r];
  }
  /* a run whose first row shows the motor at rest (speed 0) rested before
   * its log began, its set-point 0 (as kiwi_run_simulate takes every run):
   * a second of that rest before it shows the black box the step of a run
   * that logs moving set-points from its first row (a driving run). A run
   * that starts moving gets none: its data alone must excite it. */
  size_t rest = (size_t)ceil(1.0 / ts);
  double *setpoint = NULL, *speed = NULL, *u = NULL, *y = NULL;
  kiwi_subspace_experiment *ex = NULL;
  if (status == KIWI_OK) {
    setpoint = malloc((total * m + 1) * sizeof(double));
    speed = malloc((total * m + 1) * sizeof(double));
    u = calloc(total + count * rest, sizeof(double));
    y = calloc(total + count * rest, sizeof(double));
    ex = calloc(count, sizeof *ex);
    if (!setpoint || !speed || !u || !y || !ex) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", who);
    }
  }
  for (size_t r = 0, at = 0; status == KIWI_OK && r < count; ++r) {
    status = kiwi_run_resample(runs[r], columns, ts, setpoint + m * at,
                               speed + m * at, m * samples[r], NULL, err);
    at += samples[r];
  }
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    size_t used = kiwi__motor_experiments(j, m, count, samples, setpoint, speed,
                                          rest, u, y, ex);
    if (used == 0) {
      status = kiwi__fail(err, KIWI_EARG,
                          "%s: motor %zu: its set-point is zero in every run, "
                          "nothing to identify it from",
                          who, j + 1);
      break;
    }
    kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
    kiwi_error why = KIWI_ERROR_INIT;
    status = kiwi_subspace_identify(&motor[j], ex, used, 1, 1, ts, options,
                                    NULL, 0, &report, &why);
    if (status != KIWI_OK) { /* which motor */
      status =
          kiwi__fail(err, status, "%s: motor %zu: %s", who, j + 1, why.message);
    }
    if (status == KIWI_OK && reports != NULL) {
      reports[j] = report;
    }
  }
  free(samples);
  free(setpoint);
  free(speed);
  free(u);
  free(y);
  free(ex);
  return status;
}

/* The motors' models side by side (kiwi_lti_append), named by the run's
 * columns. */
static int kiwi__motors_joined(kiwi_lti **model, kiwi_lti *const *motor,
                               const kiwi_run_columns *c, size_t m,
                               kiwi_error *err) {
  kiwi_lti *joined = NULL;
  int status = kiwi_lti_copy(&joined, motor[0], err);
  for (size_t j = 1; status == KIWI_OK && j < m; ++j) {
    kiwi_lti *more = NULL;
    status = kiwi_lti_append(&more, joined, motor[j], err);
    kiwi_lti_free(joined);
    joined = more;
  }
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    status = kiwi_lti_set_name(joined, KIWI_LTI_INPUT, j,
                               kiwi__run_column_name(c, 0, j), "rad/s", err);
    if (status == KIWI_OK) {
      status = kiwi_lti_set_name(joined, KIWI_LTI_OUTPUT, j,
                                 kiwi__run_column_name(c, 1, j), "rad/s", err);
    }
  }
  if (status != KIWI_OK) {
    kiwi_lti_free(joined);
    joined = NULL;
  }
  *model = joined;
  return status;
}

int kiwi_run_identify(kiwi_lti **model, const kiwi_measurement *const *runs,
                      size_t count, const kiwi_run_columns *columns, double ts,
                      const kiwi_subspace_options *options,
                      kiwi_subspace_report *reports, kiwi_error *err) {
  const char *who = "kiwi_run_identify";
  KIWI__BEGIN_CREATE(model, who, err);
  KIWI__REQUIRE(runs, who, err);
  if (count == 0 || count > 4096) {
    return kiwi__fail(err, KIWI_EARG, "%s: count %zu: 1 to 4096 runs", who,
                      count);
  }
  kiwi_run_columns defaults;
  const kiwi_run_columns *c = kiwi__run_columns_or(columns, NULL, &defaults);
  size_t m = kiwi__run_motors(c);
  if (kiwi__run_check_motors(NULL, m, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  for (size_t j = 0; reports != NULL && j < m; ++j) {
    int status =
        kiwi__check_version(reports[j].version, KIWI_SUBSPACE_REPORT_VERSION,
                            "kiwi_subspace_report", who, err);
    if (status != KIWI_OK) {
      return status;
    }
  }
  kiwi_lti *motor[KIWI_RUN_MAX_MOTORS] = {NULL};
  int status = kiwi__motor_models(runs, count, c, ts, options, m, motor,
                                  reports, who, err);
  if (status == KIWI_OK) {
    status = kiwi__motors_joined(model, motor, c, m, err);
  }
  for (size_t j = 0; j < m; ++j) {
    kiwi_lti_free(motor[j]);
  }
  return status;
}

int kiwi_run_simulate_system(const kiwi_lti *sys, const kiwi_measurement *run,
                             const kiwi_run_columns *columns, double *speed,
                             size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_run_simulate_system";
  KIWI__REQUIRE(sys, who, err);
  KIWI__REQUIRE(run, who, err);
  size_t rows = kiwi_measurement_row_count(run);
  kiwi_run_columns defaults;
  const kiwi_run_columns *c = kiwi__run_columns_or(columns, NULL, &defaults);
  size_t m = kiwi__run_motors(c);
  if (kiwi__run_check_motors(NULL, m, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  if (KIWI__IS_SIZE_QUERY(speed, capacity)) {
    return kiwi__size_answer(rows * m, 0, who, err);
  }
  int status = kiwi__check_buffer(speed, capacity, rows * m, "speed", "doubles",
                                  who, err);
  double ts = kiwi_lti_ts(sys);
  size_t p = kiwi_lti_output_count(sys);
  if (status == KIWI_OK &&
      (ts == 0.0 || kiwi_lti_input_count(sys) != m || p < m)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: sys: a discrete system with %zu inputs (the "
                      "set-points) and %zu or more outputs (the speeds "
                      "first), not %s with %zu inputs and %zu outputs",
                      who, m, m, ts == 0.0 ? "a continuous one" : "one",
                      kiwi_lti_input_count(sys), p);
  }
  size_t samples = 0;
  if (status == KIWI_OK) {
    status = kiwi__grid_samples(run, ts, &samples, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  double *setpoint = malloc(samples * m * sizeof(double));
  double *grid = malloc(samples * m * sizeof(double));
  double *y = malloc(p * sizeof(double));
  kiwi_stepper *stepper = NULL;
  if (!setpoint || !grid || !y) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", who);
  } else {
    status =
        kiwi_run_resample(run, c, ts, setpoint, grid, samples * m, NULL, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_stepper_create(&stepper, sys, err);
  }
  if (status == KIWI_OK) {
    for (size_t k = 0; k < samples; ++k) {
      kiwi_stepper_step(stepper, setpoint + m * k, y);
      memcpy(grid + m * k, y, m * sizeof(double));
    }
    const double *t = kiwi_measurement_time(run);
    for (size_t i = 0; i < rows; ++i) {
      double at = fmax(0.0, (t[i] - t[0]) / ts);
      size_t k = (size_t)fmin(floor(at), (double)(samples - 1));
      size_t next = k + 1 < samples ? k + 1 : k;
      double w = fmin(1.0, at - (double)k);
      for (size_t j = 0; j < m; ++j) {
        speed[m * i + j] =
            grid[m * k + j] + w * (grid[m * next + j] - grid[m * k + j]);
      }
    }
  }
  kiwi_stepper_free(stepper);
  free(setpoint);
  free(grid);
  free(y);
  return status;
}
