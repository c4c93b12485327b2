/*
 * kiwi crossval's own parts (cmd_crossval.c, crossval_print.c).
 */
#ifndef KIWI_SRC_CLI_CROSSVAL_H
#define KIWI_SRC_CLI_CROSSVAL_H

#include <stddef.h>

#include "cli.h"

/* What crossval knows of a run. */
typedef struct kiwi_cli_cv_run {
  char group[32];
  double speed, direction; /* m/s (to the cm/s), deg in [0, 360) */
  size_t fold;
  double error[3]; /* pooled speeds, currents (the grey box), and speeds of
                      the black box (NAN without one), as fractions */
} kiwi_cli_cv_run;

/* Fold `fold`'s record: its fit and its held-out runs. */
void kiwi_cli_cv_print_fold(const kiwi_cli_options *options,
                            const kiwi_cli_runs *runs,
                            const kiwi_cli_cv_run *cv, size_t fold,
                            size_t train, const char *const *names, size_t n,
                            const kiwi_fit_report *report);

/* The pooled table per group and speed (and the JSON document's end). */
void kiwi_cli_cv_print_pooled(const kiwi_cli_options *options,
                              const kiwi_cli_cv_run *cv, size_t count);

#endif /* KIWI_SRC_CLI_CROSSVAL_H */
