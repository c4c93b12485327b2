/*
 * libkiwidrive: grey-box identification: parameters of the model of a
 * measured run (kiwi/run.h) fitted to one or more runs by nonlinear least
 * squares, with standard errors, correlations and an identifiability
 * report (docs/validation.md).
 *
 * Thread safety: every call creates and frees its own workspace and
 * simulations.
 */
#ifndef KIWI_FIT_H
#define KIWI_FIT_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/measurement.h"
#include "kiwi/params.h"
#include "kiwi/run.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/* One measured run of a fit, with the parameters it alone sets (the
 * identification run "without integral" has ki_speed = 0). */
typedef struct kiwi_fit_run {
  const kiwi_measurement *data;
  size_t fixed_count;
  const char *const *fixed_names;
  const double *fixed_values; /* SI */
} kiwi_fit_run;

typedef struct kiwi_fit_options {
  unsigned version;       /* KIWI_FIT_OPTIONS_VERSION */
  size_t starts;          /* 1 to 9 starts: the given values, then all of
                             them x 0.5, x 2, x 0.25, x 4, ...; default 3 */
  size_t max_evaluations; /* per start; 0 (default): 60 (free + 1) */
  double tolerance;       /* relative, on the cost and the parameters;
                             default 1e-6 */
  double current_weight;  /* weight of the currents' residuals beside the
                             speeds' (each relative to its channel's RMS);
                             default 1 */
  const kiwi_run_columns *columns; /* NULL: the Robotino 2 names */
} kiwi_fit_options;

#define KIWI_FIT_OPTIONS_VERSION 1u
#define KIWI_FIT_OPTIONS_INIT                                                  \
  { KIWI_FIT_OPTIONS_VERSION, 3, 0, 1e-6, 1.0, NULL }

KIWI_EXPORT int kiwi_fit_options_init(kiwi_fit_options *options,
                                      unsigned version);

/* What a fit found, per free parameter k < free_count (KIWI_FIT_MAX_FREE). */
#define KIWI_FIT_MAX_FREE 16u
typedef struct kiwi_fit_report {
  unsigned version;  /* KIWI_FIT_REPORT_VERSION */
  double cost;       /* sum of the squared weighted residuals, each run's
                        channels relative to their RMS over the run */
  double start_cost; /* the same at the given values */
  size_t iterations, evaluations;    /* of the best start; all starts' sims */
  size_t best_start;                 /* 0-based */
  int info;                          /* MINPACK's lmdif info of that start */
  double value[KIWI_FIT_MAX_FREE];   /* SI */
  double stderr_[KIWI_FIT_MAX_FREE]; /* SI, from the Jacobian at the optimum
                                        (sigma^2 (J'J)^-1, the residuals
                                        taken as independent: optimistic
                                        for correlated errors) */
  double correlation[KIWI_FIT_MAX_FREE * KIWI_FIT_MAX_FREE]; /* row-major */
  int identifiable[KIWI_FIT_MAX_FREE]; /* 0: J is rank deficient in it, its
                                          |correlation| with another
                                          exceeds 0.99, or its stderr
                                          exceeds its value */
  size_t rank;                         /* of J at the optimum */
} kiwi_fit_report;

#define KIWI_FIT_REPORT_VERSION 1u

/*
 * Grey-box identification: the parameters named in free_names (free_count
 * of them, at most KIWI_FIT_MAX_FREE; "Tc_*" ties Tc_1..Tc_3 to one
 * value, likewise any per-wheel name) fitted to the runs by nonlinear
 * least squares (MINPACK's Levenberg-Marquardt, lmdif, through cminpack),
 * each as log(value) so that it stays positive (its start must be > 0).
 * *fitted (may be NULL) receives `start` with the best values. report is
 * required. KIWI_EARG for an unknown or duplicated name, a start <= 0 or
 * a run without the columns; KIWI_ENUMERIC when no start gets anywhere.
 */
KIWI_EXPORT int kiwi_fit(const kiwi_params *start, const kiwi_fit_run *runs,
                         size_t run_count, const char *const *free_names,
                         size_t free_count, const kiwi_fit_options *options,
                         kiwi_params **fitted, kiwi_fit_report *report,
                         kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_FIT_H */
