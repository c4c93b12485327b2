/*
 * The model of a measured run (kiwi/run.h): the robot's speed loop per
 * motor around the extended drivetrain (run_loop.c), read at the run's own
 * time stamps; the comparison with the logs, and the wheel odometry.
 */
#include <math.h>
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
#include "kiwi/model.h"
#include "kiwi/simulate.h"

int kiwi_run_columns_init(kiwi_run_columns *columns, unsigned version) {
  static const kiwi_run_columns defaults = KIWI_RUN_COLUMNS_INIT;
  return kiwi__init_versioned(columns, &defaults, sizeof defaults, version,
                              KIWI_RUN_COLUMNS_VERSION, "kiwi_run_columns",
                              "kiwi_run_columns_init");
}

int kiwi__run_columns(const kiwi_measurement *run, const kiwi_run_columns *c,
                      const double *col[9], const char *who, kiwi_error *err) {
  int status = kiwi__check_version(c->version, KIWI_RUN_COLUMNS_VERSION,
                                   "kiwi_run_columns", who, err);
  if (status == KIWI_OK && c->speed_sign != 1.0 && c->speed_sign != -1.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: speed_sign = %g: +1 or -1 (the logged speed's "
                      "sense against the model's wheel speed)",
                      who, c->speed_sign);
  }
  const char *const *names[3] = {c->setpoint, c->speed, c->current};
  for (int k = 0; status == KIWI_OK && k < 9; ++k) {
    size_t index = 0;
    const char *name = names[k / 3][k % 3];
    if (name == NULL) {
      return kiwi__fail(err, KIWI_EARG, "%s: column %d of the run is NULL", who,
                        k + 1);
    }
    status = kiwi_measurement_find(run, name, &index, err);
    if (status == KIWI_OK) {
      col[k] = kiwi_measurement_values(run, index);
    }
  }
  return status;
}

static int kiwi__loop_params_of(const kiwi_params *p, kiwi__loop_params *lp,
                                const char *who, kiwi_error *err) {
  double n1 = 0, n2 = 0, supply = 0, tc[3] = {0}, ts[3] = {0};
  double crr = 0, mu = 0, b_roller = 0;
  static const char *const names[20] = {
      "kp_speed",   "ki_speed",   "T_speed",    "t_dead",    "kff_speed",
      "imax_speed", "leak_speed", "v_deadband", "n_1",       "n_2",
      "V_supply",   "Tc_1",       "Tc_2",       "Tc_3",      "Ts_1",
      "Ts_2",       "Ts_3",       "crr",        "mu_roller", "b_roller"};
  double *into[20] = {&lp->kp,  &lp->ki,   &lp->period, &lp->dead,
                      &lp->kff, &lp->imax, &lp->leak,   &lp->deadband,
                      &n1,      &n2,       &supply,     &tc[0],
                      &tc[1],   &tc[2],    &ts[0],      &ts[1],
                      &ts[2],   &crr,      &mu,         &b_roller};
  int status = KIWI_OK;
  for (int k = 0; status == KIWI_OK && k < 20; ++k) {
    status = kiwi_params_get(p, names[k], into[k], err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  if (!(lp->kp > 0.0) && !(lp->kff > 0.0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: kp_speed and kff_speed are 0: a measured run needs "
                      "the robot's speed loop (kp_speed, ki_speed, kff_speed, "
                      "T_speed, t_dead; docs/validation.md)",
                      who);
  }
  lp->n = n1 * n2;
  lp->saturation = supply > 0.0;
  lp->supply = supply;
  lp->friction = tc[0] + tc[1] + tc[2] + ts[0] + ts[1] + ts[2] > 0.0;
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
  if (kiwi__params_need_kiwi(params, who, err) != KIWI_OK) {
    return KIWI_EPARAM;
  }
  kiwi_run_columns defaults = KIWI_RUN_COLUMNS_INIT;
  const kiwi_run_columns *c = columns != NULL ? columns : &defaults;
  size_t rows = kiwi_measurement_row_count(run);
  if (KIWI__IS_SIZE_QUERY(speed, speed_capacity)) {
    return kiwi__size_answer(rows * 3, 0, who, err);
  }
  int status = kiwi__check_buffer(speed, speed_capacity, rows * 3, "speed",
                                  "doubles", who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_buffer(current, current_capacity, rows * 3, "current",
                                "doubles", who, err);
  }
  const double *col[9] = {NULL};
  if (status == KIWI_OK) {
    status = kiwi__run_columns(run, c, col, who, err);
  }
  kiwi__loop_params lp;
  if (status == KIWI_OK) {
    status = kiwi__loop_params_of(params, &lp, who, err);
    lp.sign = c->speed_sign;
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
  if (status == KIWI_OK) {
    status =
        kiwi__run_loop(params, &lp, t, col, rows, speed, current, who, err);
  }
  return status;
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
  kiwi_run_columns defaults = KIWI_RUN_COLUMNS_INIT;
  const kiwi_run_columns *c = columns != NULL ? columns : &defaults;
  const double *col[9] = {NULL};
  if (status == KIWI_OK) {
    status = kiwi__run_columns(run, c, col, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t rows = kiwi_measurement_row_count(run);
  for (size_t i = 0; i < 3 * rows; ++i) { /* NaN errors are no comparison */
    if (!isfinite(speed[i]) || (current != NULL && !isfinite(current[i]))) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: %s[%zu] (row %zu, motor %zu) is not finite: "
                        "the model's run must be",
                        who, isfinite(speed[i]) ? "current" : "speed", i,
                        i / 3 + 1, i % 3 + 1);
    }
  }
  double beyond[2] = {0.0, 0.0}, size2[2] = {0.0, 0.0};
  for (int k = 0; k < 6; ++k) {
    const double *measured = col[3 + k];
    const double *model = k < 3 ? speed : current;
    if (model == NULL) { /* a model without currents: nothing to measure */
      fit->rms[k] = fit->relative[k] = fit->floor_removed[k] = (double)NAN;
      fit->fit[k] = (double)NAN;
      beyond[1] = size2[1] = (double)NAN;
      continue;
    }
    double e2 = 0.0, y2 = 0.0, mean = 0.0;
    for (size_t i = 0; i < rows; ++i) {
      mean += measured[i] / (double)rows;
    }
    double dev2 = 0.0;
    for (size_t i = 0; i < rows; ++i) {
      double e = model[3 * i + (size_t)(k % 3)] - measured[i];
      e2 += e * e;
      y2 += measured[i] * measured[i];
      dev2 += (measured[i] - mean) * (measured[i] - mean);
    }
    double q = (k < 3 ? c->speed_quantum : c->current_quantum) / sqrt(12.0);
    double rms = sqrt(e2 / (double)rows), size = sqrt(y2 / (double)rows);
    fit->rms[k] = rms;
    fit->relative[k] = size > 0.0 ? rms / size : (double)INFINITY;
    fit->floor_removed[k] = size > 0.0
                                ? sqrt(fmax(0.0, rms * rms - q * q)) / size
                                : (double)INFINITY;
    fit->fit[k] = dev2 > 0.0 ? 100.0 * (1.0 - sqrt(e2 / dev2)) : (double)NAN;
    beyond[k / 3] += fmax(0.0, rms * rms - q * q);
    size2[k / 3] += size * size;
  }
  for (int g = 0; g < 2; ++g) {
    fit->pooled[g] = isnan(size2[g])  ? (double)NAN
                     : size2[g] > 0.0 ? sqrt(beyond[g] / size2[g])
                                      : (double)INFINITY;
  }
  return KIWI_OK;
}
