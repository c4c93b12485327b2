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
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.saturation = lp->saturation;
  ext.friction = lp->friction;
  ext.floor = lp->floor;
  kiwi__plant plant;
  void *storage = NULL;
  int status = kiwi__drive_plant(&plant, &storage, p, &ext, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi_sim_options tol = KIWI_SIM_OPTIONS_INIT; /* as kiwi__run_loop's */
  tol.rtol = 1e-7;
  tol.atol = 1e-9;
  double u[KIWI_RUN_MAX_MOTORS] = {0.0}, y[2 * KIWI_RUN_MAX_MOTORS];
  kiwi__plant_binding binding = {&plant, u, NULL, NULL};
  kiwi__cvode cvode;
  memset(&cvode, 0, sizeof cvode);
  status = kiwi__cvode_open(&cvode, plant.n, 0, kiwi__plant_rhs,
                            kiwi__plant_jacobian, &binding, &tol, 0.0, NULL,
                            who, err);
  const double *x = status == KIWI_OK ? N_VGetArrayPointer(cvode.state) : NULL;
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
      (void)CVodeSetStopTime(cvode.mem, target);
      int flag = kiwi__cvode_advance(&cvode, target, &reached);
      if (flag < 0) {
        status = kiwi__cvode_error(&cvode, flag, reached, who, err);
        break;
      }
      now = target;
    }
    if (at_row <= at_switch) {
      plant.output(plant.model, x, u, y); /* wheel speeds, then currents */
      kiwi__drive_row(lp, y, next++, speed, current);
      continue;
    }
    kiwi__drive_voltages(lp, scale, voltage, k++, u);
    /* the voltages jump: CVODE starts again there */
    if (CVodeReInit(cvode.mem, now, cvode.state) != CV_SUCCESS) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: CVodeReInit failed at t = %g s", who, now);
    }
  }
  kiwi__cvode_close(&cvode);
  free(storage);
  return status;
}
