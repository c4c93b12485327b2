/*
 * A measured run driven by its logged voltages (run_loop.h,
 * kiwi__run_drive): no speed loop; each row's voltage held from the row's
 * time plus t_dead to the next row's, the drivetrain between the switches
 * by CVODE (the extended model's drive plant), and the outputs read at the
 * rows' own times, exactly: no interpolation between samples.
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

/* Row k's voltages: scale times the logged values in the model's sense,
 * clipped to the supply when the parameters give one. */
static void kiwi__drive_voltages(const kiwi__loop_params *lp, double scale,
                                 const double *const *voltage, size_t k,
                                 double *u) {
  for (size_t j = 0; j < lp->motors; ++j) {
    double v = lp->sign * scale * voltage[j][k];
    u[j] = lp->saturation && fabs(v) > lp->supply ? copysign(lp->supply, v) : v;
  }
}

/* The outputs of the plant at x into row i: speeds in the logs' sense at
 * the motor shaft, currents unsigned. */
static void kiwi__drive_row(const kiwi__loop_params *lp, const double *y,
                            size_t i, double *speed, double *current) {
  size_t m = lp->motors;
  for (size_t j = 0; j < m; ++j) {
    speed[m * i + j] = lp->sign * y[j] / lp->gear[j];
    if (current != NULL) {
      current[m * i + j] = fabs(y[m + j]);
    }
  }
}

int kiwi__run_drive(const kiwi_params *p, const kiwi__loop_params *lp,
                    double scale, const double *t, const double *const *voltage,
                    size_t rows, double *speed, double *current,
                    const char *who, kiwi_error *err) {
  kiwi__run_session session;
  int status = kiwi__run_session_open(&session, p, lp, who, err);
  kiwi__plant *plant = &session.plant;
  kiwi__cvode *cvode = &session.cvode;
  double *u = session.u, y[2 * KIWI_RUN_MAX_MOTORS];
  const double *x = session.x;
  /* from rest at 0 s with 0 V; then, in time order, each row's output at
   * t[i] (before a switch at the same time: the speed was measured as the
   * row's voltage was set) and each switch at t[k] + t_dead */
  double now = 0.0;
  size_t next = 0, k = 0;
  while (status == KIWI_OK && next < rows) {
    double at_row = t[next];
    double at_switch = k < rows ? t[k] + lp->dead : (double)INFINITY;
    double target = fmin(at_row, at_switch);
    if (target > now) {
      double reached = now;
      (void)CVodeSetStopTime(cvode->mem, target);
      int flag = kiwi__cvode_advance(cvode, target, &reached);
      if (flag < 0) {
        status = kiwi__cvode_error(cvode, flag, reached, who, err);
        break;
      }
      now = target;
    }
    if (at_row <= at_switch) {
      plant->output(plant->model, x, u, y); /* wheel speeds, then currents */
      kiwi__drive_row(lp, y, next++, speed, current);
      continue;
    }
    kiwi__drive_voltages(lp, scale, voltage, k++, u);
    /* the voltages jump: CVODE starts again there */
    if (CVodeReInit(cvode->mem, now, cvode->state) != CV_SUCCESS) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: CVodeReInit failed at t = %g s", who, now);
    }
  }
  kiwi__run_session_close(&session);
  return status;
}
