/*
 * Private: what the measured-run files of src/ident share.
 */
#ifndef KIWI_SRC_RUN_INTERNAL_H
#define KIWI_SRC_RUN_INTERNAL_H

#include "kiwi/measurement.h"
#include "kiwi/params.h"
#include "kiwi/run.h"
#include "kiwi/status.h"

/* Where motor j's columns are in col[] of kiwi__run_columns: set-point,
 * speed, current. */
#define KIWI__COL_SETPOINT(j) (j)
#define KIWI__COL_SPEED(j) (KIWI_RUN_MAX_MOTORS + (j))
#define KIWI__COL_CURRENT(j) (2 * KIWI_RUN_MAX_MOTORS + (j))

/* How many motors c names: its `motors` (version 2), else 3. */
size_t kiwi__run_motors(const kiwi_run_columns *c);

/* Whether the run is driven by its logged voltages (version 3, voltage[0]
 * set) rather than through the speed loop from its set-points. */
int kiwi__run_voltage_driven(const kiwi_run_columns *c);

/* Motor j's column of kind k (0 set-point, or the voltage of a
 * voltage-driven run; 1 speed; 2 current, NULL when none was logged). */
const char *kiwi__run_column_name(const kiwi_run_columns *c, int k, size_t j);

/* KIWI_EARG unless 3 <= motors <= KIWI_RUN_MAX_MOTORS and (params not
 * NULL) motors is the robot's wheel count. */
int kiwi__run_check_motors(const kiwi_params *params, size_t motors,
                           const char *who, kiwi_error *err);

/* The columns a call takes: `given`, or (NULL) the Robotino 2 names into
 * *defaults for as many motors as `params` has wheels (NULL: three). */
const kiwi_run_columns *kiwi__run_columns_or(const kiwi_run_columns *given,
                                             const kiwi_params *params,
                                             kiwi_run_columns *defaults);

/* The values of the run's columns of each motor j < M (M its motors) at
 * col[KIWI__COL_*(j)] (a voltage-driven run's voltages in the set-point
 * slots; NULL currents where none were logged), *motors = M; KIWI_EARG
 * naming a column the run lacks, a bad speed_sign or voltage_scale, or M
 * outside 3..KIWI_RUN_MAX_MOTORS or (params not NULL) other than the
 * robot's wheel count. */
int kiwi__run_columns(const kiwi_measurement *run, const kiwi_run_columns *c,
                      const kiwi_params *params,
                      const double *col[3 * KIWI_RUN_MAX_MOTORS],
                      size_t *motors, const char *who, kiwi_error *err);

/* kiwi_run_path from the run's simulated motor speeds (rows x M, the logs'
 * sense, as kiwi_run_simulate gives them), without simulating again. */
int kiwi__run_path_of(const kiwi_params *params, const kiwi_measurement *run,
                      const kiwi_run_columns *c, const double *speed,
                      const double pose0[3], double *pose, kiwi_error *err);

#endif /* KIWI_SRC_RUN_INTERNAL_H */
