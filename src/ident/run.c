/*
 * The model of a measured run (kiwi/run.h): the robot's speed loop per
 * motor around the extended drivetrain (run_loop.c), read at the run's own
 * time stamps; the comparison with the logs, and the wheel odometry.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "params/params_internal.h"
#include "ident/run_internal.h"
#include "ident/run_loop.h"
#include "kiwi/extended.h"
#include "kiwi/run.h"
#include "kiwi/kinematics.h"
#include "kiwi/layout.h"
#include "kiwi/model.h"
#include "kiwi/simulate.h"

int kiwi_run_columns_init(kiwi_run_columns *columns, unsigned version) {
  static const kiwi_run_columns defaults = KIWI_RUN_COLUMNS_INIT;
  return kiwi__init_versioned(columns, &defaults, sizeof defaults, version,
                              KIWI_RUN_COLUMNS_VERSION, "kiwi_run_columns",
                              "kiwi_run_columns_init");
}

size_t kiwi__run_motors(const kiwi_run_columns *c) {
  return c->version >= 2u ? c->motors : 3;
}

const kiwi_run_columns *kiwi__run_columns_or(const kiwi_run_columns *given,
                                             const kiwi_params *params,
                                             kiwi_run_columns *defaults) {
  if (given != NULL) {
    return given;
  }
  static const kiwi_run_columns names = KIWI_RUN_COLUMNS_INIT;
  *defaults = names;
  size_t wheels = kiwi_layout_wheel_count(params);
  defaults->motors = wheels > 0 ? wheels : 3;
  return defaults;
}

int kiwi__run_voltage_driven(const kiwi_run_columns *c) {
  return c->version >= 3u && c->voltage[0] != NULL;
}

const char *kiwi__run_column_name(const kiwi_run_columns *c, int k, size_t j) {
  if (k == 0 && kiwi__run_voltage_driven(c)) {
    return c->voltage[j];
  }
  const char *const *first[3] = {c->setpoint, c->speed, c->current};
  const char *const *more[3] = {c->more_setpoint, c->more_speed,
                                c->more_current};
  return j < 3 ? first[k][j] : more[k][j - 3];
}

int kiwi__run_check_motors(const kiwi_params *params, size_t motors,
                           const char *who, kiwi_error *err) {
  if (motors < 3 || motors > KIWI_RUN_MAX_MOTORS) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: columns->motors = %zu: 3 to %u (the robot's "
                      "wheels)",
                      who, motors, KIWI_RUN_MAX_MOTORS);
  }
  size_t wheels = kiwi_layout_wheel_count(params);
  if (params != NULL && wheels != motors) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the run's columns name %zu motors "
                      "(kiwi_run_columns.motors), the robot of params has %zu "
                      "wheels",
                      who, motors, wheels);
  }
  return KIWI_OK;
}

int kiwi__run_columns(const kiwi_measurement *run, const kiwi_run_columns *c,
                      const kiwi_params *params,
                      const double *col[3 * KIWI_RUN_MAX_MOTORS],
                      size_t *motors, const char *who, kiwi_error *err) {
  int status = kiwi__check_version(c->version, KIWI_RUN_COLUMNS_VERSION,
                                   "kiwi_run_columns", who, err);
  if (status == KIWI_OK && c->speed_sign != 1.0 && c->speed_sign != -1.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: speed_sign = %g: +1 or -1 (the logged speed's "
                      "sense against the model's wheel speed)",
                      who, c->speed_sign);
  }
  if (status == KIWI_OK && c->version >= 3u &&
      !(c->voltage_scale >= 0.0 && isfinite(c->voltage_scale))) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: voltage_scale = %g: a finite V per logged unit "
                      ">= 0 (0: V_supply / 100)",
                      who, c->voltage_scale);
  }
  size_t m = status == KIWI_OK ? kiwi__run_motors(c) : 0;
  if (status == KIWI_OK) {
    status = kiwi__run_check_motors(params, m, who, err);
  }
  int driven = status == KIWI_OK && kiwi__run_voltage_driven(c);
  const char *kinds[3] = {driven ? "voltage" : "set-point", "speed", "current"};
  for (int k = 0; status == KIWI_OK && k < 3; ++k) {
    for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
      size_t index = 0;
      const char *name = kiwi__run_column_name(c, k, j);
      if (name == NULL && k == 2) {
        continue; /* no current logged: col[] keeps NULL */
      }
      if (name == NULL) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: the %s column of motor %zu of the run is NULL",
                          who, kinds[k], j + 1);
      }
      status = kiwi_measurement_find(run, name, &index, err);
      if (status == KIWI_OK) {
        col[(size_t)k * KIWI_RUN_MAX_MOTORS + j] =
            kiwi_measurement_values(run, index);
      }
    }
  }
  *motors = m;
  return status;
}

static int kiwi__loop_params_of(const kiwi_params *p, kiwi__loop_params *lp,
                                int driven, const char *who, kiwi_error *err) {
  double supply = 0, crr = 0, mu = 0, b_roller = 0;
  static const char *const names[12] = {
      "kp_speed",  "ki_speed",   "T_speed",    "t_dead",
      "kff_speed", "imax_speed", "leak_speed", "v_deadband",
      "V_supply",  "crr",        "mu_roller",  "b_roller"};
  double *into[12] = {&lp->kp,  &lp->ki,   &lp->period, &lp->dead,
                      &lp->kff, &lp->imax, &lp->leak,   &lp->deadband,
                      &supply,  &crr,      &mu,         &b_roller};
  int status = KIWI_OK;
  for (int k = 0; status == KIWI_OK && k < 12; ++k) {
    status = kiwi_params_get(p, names[k], into[k], err);
  }
  double friction = 0.0; /* every wheel's Tc_i and Ts_i */
  for (size_t j = 0; status == KIWI_OK && j < kiwi_layout_wheel_count(p); ++j) {
    kiwi_wheel wheel;
    status = kiwi_layout_wheel(p, j, &wheel, err);
    lp->gear[j] = wheel.gear;
    char name[24];
    for (int k = 0; status == KIWI_OK && k < 2; ++k) {
      double value = 0.0;
      (void)snprintf(name, sizeof name, "%s_%zu", k == 0 ? "Tc" : "Ts", j + 1);
      status = kiwi_params_get(p, name, &value, err);
      friction += value;
    }
  }
  if (status != KIWI_OK) {
    return status;
  }
  if (!driven && !(lp->kp > 0.0) && !(lp->kff > 0.0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: kp_speed and kff_speed are 0: a measured run needs "
                      "the robot's speed loop (kp_speed, ki_speed, kff_speed, "
                      "T_speed, t_dead; docs/validation.md)",
                      who);
  }
  lp->saturation = supply > 0.0;
  lp->supply = supply;
  lp->friction = friction > 0.0;
  lp->floor = crr + mu + b_roller > 0.0;
  return KIWI_OK;
}

int kiwi_run_simulate(const kiwi_params *params, const kiwi_measurement *run,
                      const kiwi_run_columns *columns, double *speed,
                      size_t speed_capacity, double *current,
                      size_t current_capacity, kiwi_error *err) {
  const char *who = "kiwi_run_simulate";
  KIWI__REQUIRE(params, who, err);
  KIWI__REQUIRE(run, who, err);
  kiwi_run_columns defaults;
  const kiwi_run_columns *c = kiwi__run_columns_or(columns, params, &defaults);
  size_t rows = kiwi_measurement_row_count(run);
  size_t m = kiwi_layout_wheel_count(params);
  if (KIWI__IS_SIZE_QUERY(speed, speed_capacity)) {
    return kiwi__size_answer(rows * m, 0, who, err);
  }
  int status = kiwi__check_buffer(speed, speed_capacity, rows * m, "speed",
                                  "doubles", who, err);
  if (status == KIWI_OK && (current != NULL || current_capacity != 0)) {
    status = kiwi__check_buffer(current, current_capacity, rows * m, "current",
                                "doubles", who, err);
  }
  const double *col[3 * KIWI_RUN_MAX_MOTORS] = {NULL};
  if (status == KIWI_OK) {
    status = kiwi__run_columns(run, c, params, col, &m, who, err);
  }
  kiwi__loop_params lp;
  if (status == KIWI_OK) {
    status = kiwi__loop_params_of(params, &lp, kiwi__run_voltage_driven(c), who,
                                  err);
    lp.sign = c->speed_sign;
    lp.motors = m;
  }
  double scale = 0.0; /* V per logged unit of a voltage-driven run */
  if (status == KIWI_OK && kiwi__run_voltage_driven(c)) {
    scale = c->voltage_scale > 0.0 ? c->voltage_scale : lp.supply / 100.0;
    if (!(scale > 0.0)) {
      status = kiwi__fail(err, KIWI_EARG,
                          "%s: the run is driven by its logged duty cycles "
                          "(voltage_scale 0: V_supply / 100), but V_supply is "
                          "0: give the supply voltage",
                          who);
    }
  }
  const double *t = kiwi_measurement_time(run);
  if (status == KIWI_OK && t[0] < 0.0) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: the run starts at t = %g s: its times must be "
                        ">= 0 (the loop starts at rest at 0)",
                        who, t[0]);
  }
  if (status == KIWI_OK && !(t[rows - 1] <= KIWI_RUN_MAX_SPAN)) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: the run ends at t = %g s: a run may span at most "
                        "%g s (KIWI_RUN_MAX_SPAN); cut it into runs",
                        who, t[rows - 1], KIWI_RUN_MAX_SPAN);
  }
  if (status == KIWI_OK && scale > 0.0) {
    status = kiwi__run_drive(params, &lp, scale, t, col, rows, speed, current,
                             who, err);
  } else if (status == KIWI_OK) {
    status =
        kiwi__run_loop(params, &lp, t, col, rows, speed, current, who, err);
  }
  return status;
}

/* Motor j's measures of one kind (k 0: speeds, 1: currents) against its
 * logged column, into slot `at` of the version 2 arrays; the share of the
 * pooled measure into beyond and size2. */
static void kiwi__compare_channel(const kiwi_run_columns *c,
                                  const double *measured, const double *model,
                                  size_t stride, size_t rows, int k, size_t at,
                                  kiwi_run_fit *v2, double *beyond,
                                  double *size2) {
  double e2 = 0.0, y2 = 0.0, mean = 0.0, dev2 = 0.0;
  for (size_t i = 0; i < rows; ++i) {
    mean += measured[i] / (double)rows;
  }
  for (size_t i = 0; i < rows; ++i) {
    double e = model[stride * i] - measured[i];
    e2 += e * e;
    y2 += measured[i] * measured[i];
    dev2 += (measured[i] - mean) * (measured[i] - mean);
  }
  double q = (k == 0 ? c->speed_quantum : c->current_quantum) / sqrt(12.0);
  double rms = sqrt(e2 / (double)rows), size = sqrt(y2 / (double)rows);
  v2->motor_rms[at] = rms;
  v2->motor_relative[at] = size > 0.0 ? rms / size : (double)INFINITY;
  v2->motor_floor_removed[at] =
      size > 0.0 ? sqrt(fmax(0.0, rms * rms - q * q)) / size : (double)INFINITY;
  v2->motor_fit[at] =
      dev2 > 0.0 ? 100.0 * (1.0 - sqrt(e2 / dev2)) : (double)NAN;
  *beyond += fmax(0.0, rms * rms - q * q);
  *size2 += size * size;
}

/* Motor j's wheel-angle measures (version 3): the model's and the
 * measured speeds integrated over the run's times by the trapezoidal rule
 * from 0; the pooled sums into e2 and y2. */
static void kiwi__compare_angle(const double *t, const double *measured,
                                const double *model, size_t stride, size_t rows,
                                size_t j, kiwi_run_fit *fit, double *e2_all,
                                double *y2_all) {
  double a_model = 0.0, a_measured = 0.0, e2 = 0.0, y2 = 0.0;
  for (size_t i = 1; i < rows; ++i) {
    double dt = t[i] - t[i - 1];
    a_model += 0.5 * dt * (model[stride * i] + model[stride * (i - 1)]);
    a_measured += 0.5 * dt * (measured[i] + measured[i - 1]);
    double e = a_model - a_measured;
    e2 += e * e;
    y2 += a_measured * a_measured;
  }
  double n = (double)rows;
  fit->angle_rms[j] = sqrt(e2 / n);
  fit->angle_relative[j] = y2 > 0.0 ? sqrt(e2 / y2) : (double)INFINITY;
  *e2_all += e2;
  *y2_all += y2;
}

/* The version 1 fields (motors 1 to 3) from the version 2 arrays. */
static void kiwi__compare_first_three(kiwi_run_fit *fit) {
  for (size_t k = 0; k < 6; ++k) {
    size_t at = (k / 3) * KIWI_RUN_MAX_MOTORS + k % 3;
    fit->rms[k] = fit->motor_rms[at];
    fit->relative[k] = fit->motor_relative[at];
    fit->floor_removed[k] = fit->motor_floor_removed[at];
    fit->fit[k] = fit->motor_fit[at];
  }
}

int kiwi_run_compare(const kiwi_measurement *run,
                     const kiwi_run_columns *columns, const double *speed,
                     const double *current, kiwi_run_fit *fit,
                     kiwi_error *err) {
  const char *who = "kiwi_run_compare";
  KIWI__REQUIRE(run, who, err);
  KIWI__REQUIRE(speed, who, err);
  KIWI__REQUIRE(fit, who, err);
  int status = kiwi__check_version(fit->version, KIWI_RUN_FIT_VERSION,
                                   "kiwi_run_fit", who, err);
  kiwi_run_columns defaults;
  const kiwi_run_columns *c = kiwi__run_columns_or(columns, NULL, &defaults);
  const double *col[3 * KIWI_RUN_MAX_MOTORS] = {NULL};
  size_t m = 0;
  if (status == KIWI_OK) {
    status = kiwi__run_columns(run, c, NULL, col, &m, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t rows = kiwi_measurement_row_count(run);
  for (size_t i = 0; i < m * rows; ++i) { /* NaN errors are no comparison */
    if (!isfinite(speed[i]) || (current != NULL && !isfinite(current[i]))) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: %s[%zu] (row %zu, motor %zu) is not finite: "
                        "the model's run must be",
                        who, isfinite(speed[i]) ? "current" : "speed", i,
                        i / m + 1, i % m + 1);
    }
  }
  kiwi_run_fit all = KIWI_RUN_FIT_INIT;
  double beyond[2] = {0.0, 0.0}, size2[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    for (size_t j = 0; j < m; ++j) {
      size_t at = (size_t)k * KIWI_RUN_MAX_MOTORS + j;
      if (k == 1 && (current == NULL || col[KIWI__COL_CURRENT(j)] == NULL)) {
        /* a model without currents, or a run that logged none */
        all.motor_rms[at] = all.motor_relative[at] = (double)NAN;
        all.motor_floor_removed[at] = all.motor_fit[at] = (double)NAN;
        beyond[1] = size2[1] = (double)NAN;
        continue;
      }
      kiwi__compare_channel(
          c, col[KIWI__COL_SPEED(j) + (size_t)k * KIWI_RUN_MAX_MOTORS],
          (k == 0 ? speed : current) + j, m, rows, k, at, &all, &beyond[k],
          &size2[k]);
    }
  }
  for (int g = 0; g < 2; ++g) {
    all.pooled[g] = isnan(size2[g])  ? (double)NAN
                    : size2[g] > 0.0 ? sqrt(beyond[g] / size2[g])
                                     : (double)INFINITY;
  }
  all.motors = m;
  kiwi__compare_first_three(&all);
  double angle_e2 = 0.0, angle_y2 = 0.0;
  for (size_t j = 0; j < m; ++j) {
    kiwi__compare_angle(kiwi_measurement_time(run), col[KIWI__COL_SPEED(j)],
                        speed + j, m, rows, j, &all, &angle_e2, &angle_y2);
  }
  all.angle_pooled =
      angle_y2 > 0.0 ? sqrt(angle_e2 / angle_y2) : (double)INFINITY;
  if (fit->version >= 3u) {
    *fit = all;
  } else if (fit->version == 2u) { /* the fields a version 2 caller has */
    memcpy(fit, &all, offsetof(kiwi_run_fit, angle_rms));
    fit->version = 2u;
  } else { /* the fields a version 1 caller has */
    memcpy(fit->rms, all.rms, sizeof all.rms);
    memcpy(fit->relative, all.relative, sizeof all.relative);
    memcpy(fit->floor_removed, all.floor_removed, sizeof all.floor_removed);
    memcpy(fit->fit, all.fit, sizeof all.fit);
    memcpy(fit->pooled, all.pooled, sizeof all.pooled);
  }
  return KIWI_OK;
}
