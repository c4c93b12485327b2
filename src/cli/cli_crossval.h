/*
 * The tables of runs of kiwi crossval and kiwi validate (cmd_crossval.c,
 * crossval_print.c, cmd_validate.c).
 */
#ifndef KIWI_SRC_CLI_CROSSVAL_H
#define KIWI_SRC_CLI_CROSSVAL_H

#include <stddef.h>

#include "cli.h"

/* What crossval knows of a run. */
typedef struct cli_cv_run {
  char group[32];
  double speed, direction; /* m/s (to the cm/s), deg in [0, 360) */
  size_t fold;
  double error[3]; /* pooled speeds, currents (the grey box), and speeds of
                      the black box (NAN without one), as fractions */
} cli_cv_run;

/* A run's group (its @group=NAME, else its file name up to the first '_'
 * or '.'), speed (m/s, to the cm/s) and direction of travel (deg, to half
 * a degree) from its set-points through the kinematics of p. */
int cli_run_describe(const kiwi_params *p, const cli_runs *runs, size_t r,
                     cli_cv_run *out, kiwi_error *err);

/* Run r's line (kiwi validate of several runs): its group, speed,
 * direction, errors and pose errors (NAN: none); first: the first one. */
void cli_run_line(const cli_options *options, const cli_runs *runs, size_t r,
                  const cli_cv_run *c, double final_mm, double rms_mm,
                  int first);

/* Fold `fold`'s record: its fit and its held-out runs. */
void cli_cv_print_fold(const cli_options *options, const cli_runs *runs,
                       const cli_cv_run *cv, size_t fold, size_t train,
                       const char *const *names, size_t n,
                       const kiwi_fit_report *report);

/* The pooled table per group and speed under `title` (and the JSON
 * document's end). */
void cli_cv_print_pooled(const cli_options *options, const cli_cv_run *cv,
                         size_t count, const char *title);

#endif /* KIWI_SRC_CLI_CROSSVAL_H */
