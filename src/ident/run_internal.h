/*
 * Private: what the measured-run files of src/ident share.
 */
#ifndef KIWI_SRC_RUN_INTERNAL_H
#define KIWI_SRC_RUN_INTERNAL_H

#include "kiwi/measurement.h"
#include "kiwi/run.h"
#include "kiwi/status.h"

/* The nine columns' values of the run: set-points, speeds, currents
 * (col[0..8]); KIWI_EARG naming a column the run lacks or a bad
 * speed_sign. */
int kiwi__run_columns(const kiwi_measurement *run, const kiwi_run_columns *c,
                      const double *col[9], const char *who, kiwi_error *err);

/* kiwi_run_path from the run's simulated motor speeds (rows x 3, the logs'
 * sense, as kiwi_run_simulate gives them), without simulating again. */
int kiwi__run_path_of(const kiwi_params *params, const kiwi_measurement *run,
                      const kiwi_run_columns *c, const double *speed,
                      const double pose0[3], double *pose, kiwi_error *err);

#endif /* KIWI_SRC_RUN_INTERNAL_H */
