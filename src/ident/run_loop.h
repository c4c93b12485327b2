/*
 * Private: the robot's own speed loop around the drivetrain, for measured
 * runs (kiwi_run_simulate, run.c; the loop's structure and its evidence:
 * docs/validation.md).
 *
 * Per motor, every T_speed s: e = r - w (set-point r, t_dead late, and the
 * measured motor-shaft speed w, rad/s), u = kff r + kp e + ki I, I the
 * integral of e (T e a sample; with leak_speed > 0 the zero-order hold of
 * I' = e - leak I, so that ki I settles at ki e / leak: a steady offset a
 * full integral would not leave), ki I held within +-imax (imax > 0),
 * u clipped to +-V_supply with the integral held while clipped, and the
 * motor given u less the drive's deadband v_deadband (0 V below it). A
 * set-point of 0 switches the motor off (0 V, integral cleared), as the
 * Robotino's controller does: its current reads 0 at rest.
 */
#ifndef KIWI_SRC_IDENT_RUN_LOOP_H
#define KIWI_SRC_IDENT_RUN_LOOP_H

#include <stddef.h>

#include "kiwi/params.h"
#include "kiwi/run.h"
#include "kiwi/status.h"
#include "sim/cvode_session.h"
#include "sim/plant.h"

typedef struct kiwi__loop_params {
  double kp, ki, period, dead, supply; /* V s/rad, V/rad, s, s, V */
  double kff, imax;                    /* V s/rad, V (0: no limit) */
  double leak, deadband;               /* 1/s, V (0: none) */
  double sign;    /* logged motor speed per model wheel speed / n */
  size_t motors;  /* the robot's wheels, 3 to KIWI_RUN_MAX_MOTORS */
  double gear[8]; /* each wheel's speed per motor speed (n_1 n_2, gear_i) */
  int saturation, friction, floor;
} kiwi__loop_params;

/* The drivetrain of a measured run at rest at 0 s, both drives share it
 * (kiwi__run_loop, kiwi__run_drive): the extended model's drive plant
 * (wheel speeds, then currents) with lp's saturation, friction and floor,
 * its voltages u (0 V), and CVODE open on it with the runs' tolerances. */
typedef struct kiwi__run_session {
  kiwi__plant plant;
  void *storage;
  double u[KIWI_RUN_MAX_MOTORS];
  kiwi__plant_binding binding;
  kiwi__cvode cvode;
  const double *x; /* the state, CVODE's own */
} kiwi__run_session;

/* Opens *s (close it with kiwi__run_session_close, whatever the status). */
int kiwi__run_session_open(kiwi__run_session *s, const kiwi_params *p,
                           const kiwi__loop_params *lp, const char *who,
                           kiwi_error *err);
void kiwi__run_session_close(kiwi__run_session *s);

/* One sample of motor j's controller: its voltage for set-point r and
 * error e (rad/s), the integral *I updated. */
double kiwi__loop_voltage(const kiwi__loop_params *lp, double r, double e,
                          double *I);

/* The loop from rest on the run's times t (rows, s, t >= 0) and
 * set-points (lp->motors columns, motor-shaft rad/s): each row's speeds
 * (the logs' sense, rad/s) and unsigned currents (A) into speed and
 * current (rows x motors; current may be NULL), read off as the loop
 * passes the row, so that memory does not grow with the run's span.
 * KIWI_ENUMERIC when CVODE fails. */
int kiwi__run_loop(const kiwi_params *p, const kiwi__loop_params *lp,
                   const double *t, const double *const *setpoint, size_t rows,
                   double *speed, double *current, const char *who,
                   kiwi_error *err);

/* The drivetrain driven by the run's logged voltages (run_drive.c), from
 * rest at 0 s: row k's voltages, lp->sign x scale x voltage[j][k] V
 * (clipped to lp->supply when lp->saturation), held from t[k] + lp->dead
 * to t[k + 1] + lp->dead; each row's speeds and currents as
 * kiwi__run_loop gives them, at the row's own time. KIWI_ENUMERIC when
 * CVODE fails. */
int kiwi__run_drive(const kiwi_params *p, const kiwi__loop_params *lp,
                    double scale, const double *t, const double *const *voltage,
                    size_t rows, double *speed, double *current,
                    const char *who, kiwi_error *err);

#endif /* KIWI_SRC_IDENT_RUN_LOOP_H */
