/**
 * @file
 * libkiwidrive: a measured run (kiwi/measurement.h, its columns as
 * kiwi/run.h names them) and a black-box discrete system: the run on a
 * uniform time grid, a model of each motor's set-point to its speed by
 * subspace identification (kiwi/subspace.h), and such a system simulated
 * on a run's own time stamps, for kiwi_run_compare.
 *
 * Thread safety: every call works on its own data.
 */
#ifndef KIWI_RUN_SYSTEM_H
#define KIWI_RUN_SYSTEM_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/measurement.h"
#include "kiwi/run.h"
#include "kiwi/status.h"
#include "kiwi/subspace.h"

KIWI_BEGIN_DECLS

/**
 * The run on the grid t0 + k ts (s; k = 0 .. samples - 1, t0 the first
 * time stamp, the last grid time at or before the last stamp): each
 * motor's set-point held from its row on (a logged value applies from its
 * time stamp), each measured speed linear between rows, in the log's
 * units (motor-shaft rad/s). setpoint and speed receive samples x M, M
 * the columns' motors (kiwi_run_columns.motors; row-major; capacity in
 * doubles each); setpoint NULL with capacity 0 returns samples x M (a size
 * query). *samples (may be NULL) gets the count. columns NULL: the
 * Robotino 2 names of three motors.
 * @param run the measured run
 * @param columns which columns of the run hold what (NULL: the Robotino 2 logs'
 * layout)
 * @param ts the grid's step, s
 * @param[out] setpoint receives the set-points on the grid, samples x M, rad/s
 * @param[out] speed receives the speeds on the grid, samples x M, rad/s
 * @param capacity doubles setpoint and speed each hold
 * @param[out] samples receives the number of grid samples
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_resample(const kiwi_measurement *run,
                                  const kiwi_run_columns *columns, double ts,
                                  double *setpoint, double *speed,
                                  size_t capacity, size_t *samples,
                                  kiwi_error *err);

/**
 * A discrete model (sampling time ts, s) of the runs' drive, motor by
 * motor: each motor's set-point to its measured speed identified from all
 * runs (resampled as kiwi_run_resample does, each run one experiment)
 * by kiwi_subspace_identify with `options` (NULL: its defaults), the
 * columns->motors M models (columns NULL: three) joined side by side
 * (kiwi_lti_append): inputs the set-point columns, outputs the speed
 * columns, motor-shaft rad/s. reports (M of them, may be NULL) receive
 * each motor's report. A motor whose set-point is zero
 * in every run cannot be identified (KIWI_EARG naming it).
 * @param[out] model receives the identified discrete system (NULL on failure;
 * free with kiwi_lti_free)
 * @param runs the measured runs
 * @param count number of runs
 * @param columns which columns of the run hold what (NULL: the Robotino 2 logs'
 * layout)
 * @param ts the model's sampling time, s
 * @param options order, method, horizon (NULL: the defaults)
 * @param[out] reports receives one report a motor (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int
kiwi_run_identify(kiwi_lti **model, const kiwi_measurement *const *runs,
                  size_t count, const kiwi_run_columns *columns, double ts,
                  const kiwi_subspace_options *options,
                  kiwi_subspace_report *reports, kiwi_error *err);

/**
 * The discrete `sys` (M inputs, M the columns' motors (columns NULL:
 * three): the motors' set-points; its first M
 * outputs: their speeds, motor-shaft rad/s; as kiwi_run_identify makes
 * it) driven from rest by the run's set-points on the grid t0 + k ts of
 * its sampling time, its speeds linear between grid times at the run's
 * time stamps into speed (rows x M, row-major; capacity in doubles; NULL
 * with 0: a size query). The black box has no currents: pass NULL
 * currents to kiwi_run_compare.
 * @param sys the discrete black box (M inputs, speeds its first M outputs)
 * @param run the measured run
 * @param columns which columns of the run hold what (NULL: the Robotino 2 logs'
 * layout)
 * @param[out] speed receives the speeds at each row, rad/s, rows x M
 * @param capacity doubles speed holds (speed NULL with 0: a size query)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_simulate_system(const kiwi_lti *sys,
                                         const kiwi_measurement *run,
                                         const kiwi_run_columns *columns,
                                         double *speed, size_t capacity,
                                         kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_RUN_SYSTEM_H */
