/*
 * The robot inside its own speed loop, on a measured run's set-points
 * (run_loop.h): the controller every T_speed, the drivetrain between its
 * samples by CVODE (the extended model's drive plant: wheel speeds and
 * currents), and the run's rows read off as the loop passes them.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "ident/run_loop.h"
#include "kiwi/extended.h"
#include "kiwi/run.h"
#include "sim/cvode_session.h"
#include "sim/extended_plant.h"
#include "sim/plant.h"

double kiwi__loop_voltage(const kiwi__loop_params *lp, double r, double e,
                          double *I) {
  if (r == 0.0) { /* the motor switched off */
    *I = 0.0;
    return 0.0;
  }
  double u = lp->kff * r + lp->kp * e + lp->ki * *I;
  if (lp->saturation && fabs(u) > lp->supply) {
    u = copysign(lp->supply, u); /* the integral held while clipped */
  } else if (lp->leak > 0.0) {   /* the zoh of I' = e - leak I */
    double a = exp(-lp->leak * lp->period);
    *I = a * *I + (1.0 - a) / lp->leak * e;
  } else {
    *I += lp->period * e;
  }
  if (lp->imax > 0.0 && lp->ki > 0.0 && fabs(lp->ki * *I) > lp->imax) {
    *I = copysign(lp->imax / lp->ki, *I);
  }
  /* the drive loses v_deadband: nothing below it, u less it above */
  return fabs(u) > lp->deadband ? u - copysign(lp->deadband, u) : 0.0;
}

/* The logged set-point of motor j at time t (s), t_dead late: linear
 * between the logged rows (a logged change happened since the previous
 * row, and the ramp makes the run a continuous function of t_dead), 0
 * before the first row (nothing was commanded yet), the last row after. */
static double kiwi__setpoint_at(const double *t, const double *const *sp,
                                size_t rows, size_t j, double at, size_t *row) {
  if (at < t[0] - 1e-9) { /* 1 ns: the clock's rounding is not a delay */
    return 0.0;
  }
  while (*row + 1 < rows && t[*row + 1] <= at) {
    ++*row;
  }
  size_t k = *row;
  if (k + 1 >= rows) {
    return sp[j][k];
  }
  double f = (at - t[k]) / (t[k + 1] - t[k]);
  return sp[j][k] + f * (sp[j][k + 1] - sp[j][k]);
}

/* The run's rows that lie in [t0, t1] (from *next on; all the rest when
 * `last`) read off linearly between the loop's samples ya at t0 and yb at
 * t1 (the drive plant's outputs: wheel speeds, then currents): speeds in
 * the logs' sense at the motor shaft (rad/s), currents unsigned (A). */
static void kiwi__rows_between(const kiwi__loop_params *lp, const double *t,
                               size_t rows, size_t *next, double t0, double t1,
                               int last, const double *ya, const double *yb,
                               double *speed, double *current) {
  size_t m = lp->motors;
  for (; *next < rows && (last || t[*next] <= t1); ++*next) {
    double f = (t[*next] - t0) / (t1 - t0);
    for (size_t j = 0; j < m; ++j) {
      double w = ya[j] + f * (yb[j] - ya[j]);
      double i = ya[m + j] + f * (yb[m + j] - ya[m + j]);
      speed[m * *next + j] = lp->sign * w / lp->gear[j];
      if (current != NULL) {
        current[m * *next + j] = fabs(i);
      }
    }
  }
}

/* The loop's k-th sample time, s: 0, then `phase` + (k - 1) period. */
static double kiwi__sample_time(const kiwi__loop_params *lp, double phase,
                                size_t k) {
  return k == 0 ? 0.0 : phase + (double)(k - 1) * lp->period;
}

int kiwi__run_session_open(kiwi__run_session *s, const kiwi_params *p,
                           const kiwi__loop_params *lp, const char *who,
                           kiwi_error *err) {
  memset(s, 0, sizeof *s);
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.saturation = lp->saturation;
  ext.friction = lp->friction;
  ext.floor = lp->floor;
  int status = kiwi__drive_plant(&s->plant, &s->storage, p, &ext, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  /* tolerances far below the logs' resolution (speeds in 2.8 rad/s
   * steps) and below the changes of a fit's finite differences (1e-4 of a
   * value), not the library's default 1e-9 */
  kiwi_sim_options tol = KIWI_SIM_OPTIONS_INIT;
  tol.rtol = 1e-7;
  tol.atol = 1e-9;
  s->binding = (kiwi__plant_binding){&s->plant, s->u, NULL, NULL};
  status = kiwi__cvode_open(&s->cvode, s->plant.n, 0, kiwi__plant_rhs,
                            kiwi__plant_jacobian, &s->binding, &tol, 0.0, NULL,
                            who, err);
  s->x = status == KIWI_OK ? N_VGetArrayPointer(s->cvode.state) : NULL;
  return status;
}

void kiwi__run_session_close(kiwi__run_session *s) {
  kiwi__cvode_close(&s->cvode);
  free(s->storage);
  s->storage = NULL;
}

int kiwi__run_loop(const kiwi_params *p, const kiwi__loop_params *lp,
                   const double *t, const double *const *setpoint, size_t rows,
                   double *speed, double *current, const char *who,
                   kiwi_error *err) {
  kiwi__run_session session;
  int status = kiwi__run_session_open(&session, p, lp, who, err);
  kiwi__plant *plant = &session.plant;
  kiwi__cvode *cvode = &session.cvode;
  double *u = session.u;
  const double *x = session.x;
  /* The controller's clock runs on its own: its phase against the log is
   * not logged. It is taken to sample as the first set-point arrives (at
   * t[0] + t_dead), so that the run is a continuous function of t_dead,
   * which a fit can then find; any phase lag is part of the fitted t_dead.
   * phase in (0, period]. */
  double phase = fmod(t[0] + lp->dead, lp->period);
  if (!(phase > 0.0)) {
    phase = lp->period;
  }
  size_t samples =
      (size_t)floor(fmax(t[rows - 1] - phase, 0.0) / lp->period) + 3;
  double y[2][2 * KIWI_RUN_MAX_MOTORS], integral[KIWI_RUN_MAX_MOTORS] = {0.0};
  size_t m = lp->motors;
  size_t row = 0, next = 0;
  for (size_t k = 0; status == KIWI_OK && k < samples; ++k) {
    double *yk = y[k % 2], now = kiwi__sample_time(lp, phase, k);
    plant->output(plant->model, x, u, yk); /* wheel speeds, then currents */
    if (k > 0) {
      kiwi__rows_between(lp, t, rows, &next,
                         kiwi__sample_time(lp, phase, k - 1), now,
                         k + 1 == samples, y[(k - 1) % 2], yk, speed, current);
    }
    size_t first = row;
    for (size_t j = 0; j < m; ++j) {
      row = first;
      double r = kiwi__setpoint_at(t, setpoint, rows, j, now - lp->dead, &row);
      double e = r - lp->sign * yk[j] / lp->gear[j];
      u[j] = lp->sign * kiwi__loop_voltage(lp, r, e, &integral[j]);
    }
    if (k + 1 == samples) {
      break;
    }
    /* the voltages jump at every sample: CVODE starts again there */
    double end = kiwi__sample_time(lp, phase, k + 1), reached = now;
    if (CVodeReInit(cvode->mem, now, cvode->state) != CV_SUCCESS) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: CVodeReInit failed at t = %g s", who, now);
      break;
    }
    (void)CVodeSetStopTime(cvode->mem, end);
    int flag = kiwi__cvode_advance(cvode, end, &reached);
    if (flag < 0) {
      status = kiwi__cvode_error(cvode, flag, reached, who, err);
    }
  }
  kiwi__run_session_close(&session);
  return status;
}
