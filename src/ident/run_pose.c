/*
 * Paths of a measured run (kiwi/run.h): the one the measured wheel speeds
 * give without slip (kiwi_run_odometry), the one the model drives from the
 * set-points alone with the floor's slip (kiwi_run_path), and the
 * overhead camera's (kiwi_run_camera).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "ident/run_internal.h"
#include "kiwi/core.h"
#include "kiwi/kinematics.h"
#include "kiwi/layout.h"
#include "params/params_internal.h"
#include "kiwi/run.h"

#define KIWI__PI 3.14159265358979323846

/* A layout's least-squares map from its m wheel speeds to the body
 * velocity, P (3 x m, row-major): the problem is linear, so its column j is
 * the least squares of the unit speed of wheel j (one dgels a wheel, not
 * one a row of the run). */
static int kiwi__layout_body_map(const kiwi_params *params, size_t m,
                                 double P[3 * KIWI_RUN_MAX_MOTORS],
                                 kiwi_error *err) {
  int status = KIWI_OK;
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    double unit[KIWI_RUN_MAX_MOTORS] = {0.0}, body[3];
    unit[j] = 1.0;
    status = kiwi_layout_wheels_to_body(params, unit, m, body, err);
    for (size_t k = 0; k < 3; ++k) {
      P[k * m + j] = body[k];
    }
  }
  return status;
}

/* The path of motor speeds `speed` (rows x M, M the robot's wheels; the
 * logs' sense at the motor shaft, rad/s) at the run's times t: the body
 * velocity through T4 (a layout's least squares) times
 * keep (1 - slip of xi', eta', omega), turned into the global frame at the
 * mean heading of each step and integrated by the trapezoidal rule from
 * pose0 (NULL: 0) into pose (rows x 3), by kiwi_core_odometry_step. */
static int kiwi__path(const kiwi_params *params, const double *t, size_t rows,
                      const double *speed, double sign, const double keep[3],
                      const double pose0[3], double *pose, kiwi_error *err) {
  if (rows == 0) {
    return KIWI_OK;
  }
  size_t m = kiwi_layout_wheel_count(params);
  double gear[KIWI_RUN_MAX_MOTORS]; /* wheel speed per motor speed */
  int status = KIWI_OK;
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    kiwi_wheel wheel;
    status = kiwi_layout_wheel(params, j, &wheel, err);
    gear[j] = wheel.gear;
  }
  kiwi_core_odometry odometry;
  kiwi_core_odometry_init(&odometry, pose0);
  int layout = kiwi__params_wheels(params) != 0;
  double P[3 * KIWI_RUN_MAX_MOTORS];
  if (status == KIWI_OK && layout) {
    status = kiwi__layout_body_map(params, m, P, err);
  }
  for (size_t i = 0; status == KIWI_OK && i < rows; ++i) {
    double wheels[KIWI_RUN_MAX_MOTORS], body[3] = {0.0, 0.0, 0.0};
    for (size_t j = 0; j < m; ++j) {
      wheels[j] = sign * speed[m * i + j] * gear[j];
    }
    if (layout) {
      for (size_t k = 0; k < 3; ++k) {
        for (size_t j = 0; j < m; ++j) {
          body[k] += P[k * m + j] * wheels[j];
        }
      }
    } else {
      status = kiwi_kinematics_wheels_to_body(params, wheels, body, err);
    }
    for (int k = 0; k < 3; ++k) {
      body[k] *= keep[k];
    }
    /* the core's dead reckoning, as on the robot (kiwi/core.h) */
    kiwi_core_odometry_step(&odometry, body, i > 0 ? t[i] - t[i - 1] : 0.0);
    memcpy(pose + 3 * i, odometry.pose, sizeof odometry.pose);
  }
  return status;
}

/* A pose output of `rows` rows (x 3 doubles): a size query's answer
 * (*query set, the return value the size) or the buffer's check. */
static int kiwi__pose_output(size_t rows, double *pose, size_t capacity,
                             const char *who, kiwi_error *err, int *query) {
  *query = KIWI__IS_SIZE_QUERY(pose, capacity);
  return *query ? kiwi__size_answer(rows * 3, 0, who, err)
                : kiwi__check_buffer(pose, capacity, rows * 3, "pose",
                                     "doubles", who, err);
}

/* The start both paths share: the pose output (kiwi__pose_output), then
 * room for rows x M motor speeds (M the robot's wheels) malloc'd into
 * *speed, for the caller to free. */
static int kiwi__path_begin(const kiwi_params *params, size_t rows,
                            double *pose, size_t capacity, double **speed,
                            const char *who, kiwi_error *err, int *query) {
  *speed = NULL;
  int status = kiwi__pose_output(rows, pose, capacity, who, err, query);
  if (*query || status != KIWI_OK) {
    return status;
  }
  size_t m = kiwi_layout_wheel_count(params);
  *speed = malloc((m * rows + 1) * sizeof(double));
  return *speed != NULL ? KIWI_OK
                        : kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
}

int kiwi_run_odometry(const kiwi_params *params, const kiwi_measurement *run,
                      const kiwi_run_columns *columns, const double pose0[3],
                      double *pose, size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_run_odometry";
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(run, who, err);
  kiwi_run_columns defaults;
  const kiwi_run_columns *c = kiwi__run_columns_or(columns, params, &defaults);
  size_t rows = kiwi_measurement_row_count(run);
  double *speed = NULL;
  int query = 0, status = kiwi__path_begin(params, rows, pose, capacity, &speed,
                                           who, err, &query);
  if (query) {
    return status;
  }
  const double *col[3 * KIWI_RUN_MAX_MOTORS] = {NULL};
  size_t m = 0;
  if (status == KIWI_OK) {
    status = kiwi__run_columns(run, c, params, col, &m, who, err);
  }
  for (size_t i = 0; status == KIWI_OK && i < rows; ++i) {
    for (size_t j = 0; j < m; ++j) {
      speed[m * i + j] = col[KIWI__COL_SPEED(j)][i];
    }
  }
  const double none[3] = {1.0, 1.0, 1.0};
  if (status == KIWI_OK) {
    status = kiwi__path(params, kiwi_measurement_time(run), rows, speed,
                        c->speed_sign, none, pose0, pose, err);
  }
  free(speed);
  return status;
}

int kiwi__run_path_of(const kiwi_params *params, const kiwi_measurement *run,
                      const kiwi_run_columns *c, const double *speed,
                      const double pose0[3], double *pose, kiwi_error *err) {
  static const char *const slips[3] = {"slip_xi", "slip_eta", "slip_omega"};
  double keep[3] = {1.0, 1.0, 1.0};
  int status = KIWI_OK;
  for (int k = 0; status == KIWI_OK && k < 3; ++k) {
    double slip = 0.0;
    status = kiwi_params_get(params, slips[k], &slip, err);
    keep[k] = 1.0 - slip;
  }
  if (status == KIWI_OK) {
    status = kiwi__path(params, kiwi_measurement_time(run),
                        kiwi_measurement_row_count(run), speed, c->speed_sign,
                        keep, pose0, pose, err);
  }
  return status;
}

int kiwi_run_path(const kiwi_params *params, const kiwi_measurement *run,
                  const kiwi_run_columns *columns, const double pose0[3],
                  double *pose, size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_run_path";
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(run, who, err);
  kiwi_run_columns defaults;
  const kiwi_run_columns *c = kiwi__run_columns_or(columns, params, &defaults);
  size_t rows = kiwi_measurement_row_count(run);
  double *speed = NULL;
  int query = 0, status = kiwi__path_begin(params, rows, pose, capacity, &speed,
                                           who, err, &query);
  if (query) {
    return status;
  }
  if (status == KIWI_OK) {
    size_t cells = kiwi_layout_wheel_count(params) * rows;
    status = kiwi_run_simulate(params, run, c, speed, cells, NULL, 0, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__run_path_of(params, run, c, speed, pose0, pose, err);
  }
  free(speed);
  return status;
}

int kiwi_run_camera(const kiwi_measurement *run, const char *const names[3],
                    double pixel, double *pose, size_t capacity,
                    kiwi_error *err) {
  const char *who = "kiwi_run_camera";
  KIWI__REQUIRE(run, who, err);
  static const char *const defaults[3] = {"xpos", "ypos", "ang"};
  const char *const *n = names != NULL ? names : defaults;
  size_t rows = kiwi_measurement_row_count(run);
  int query = 0,
      status = kiwi__pose_output(rows, pose, capacity, who, err, &query);
  if (query) {
    return status;
  }
  if (status == KIWI_OK && (!(pixel > 0.0) || !isfinite(pixel))) {
    status =
        kiwi__fail(err, KIWI_EARG, "%s: pixel = %g m: a size > 0", who, pixel);
  }
  const double *col[3] = {NULL, NULL, NULL};
  for (int k = 0; status == KIWI_OK && k < 3; ++k) {
    size_t index = 0;
    status = kiwi_measurement_find(run, n[k], &index, err);
    col[k] = status == KIWI_OK ? kiwi_measurement_values(run, index) : NULL;
  }
  /* the image's y points down and its angle turns with it: y up, and the
   * robot's xi at ang + 90 deg (the runs' travel, which their set-points
   * give in the robot frame, fits ang + direction + 90 to 15 deg rms) */
  double turn = 0.0;
  for (size_t i = 0; status == KIWI_OK && i < rows; ++i) {
    if (i > 0) { /* unwrapped: no step of more than 180 deg */
      double d = col[2][i] - col[2][i - 1];
      turn += d - 360.0 * round(d / 360.0);
    }
    pose[3 * i] = pixel * col[0][i];
    pose[3 * i + 1] = -pixel * col[1][i];
    pose[3 * i + 2] = (col[2][0] + turn + 90.0) * (KIWI__PI / 180.0);
  }
  return status;
}
