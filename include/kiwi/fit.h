/**
 * @file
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

/** One measured run of a fit, with the parameters it alone sets (the
 * identification run "without integral" has ki_speed = 0) and the group
 * it belongs to (a floor surface, say: "gray"), for free values of one
 * group alone ("mu_roller@gray"). */
typedef struct kiwi_fit_run {
  const kiwi_measurement *data;   /**< the run (not owned) */
  size_t fixed_count;             /**< parameters this run alone sets */
  const char *const *fixed_names; /**< their names, fixed_count of them */
  const double *fixed_values;     /**< their values, SI */
  const char *group;              /**< NULL or "": none; at most 31 bytes */
} kiwi_fit_run;

/** What kiwi_fit has done so far, for a progress display. */
typedef struct kiwi_fit_progress {
  size_t start;       /**< the start running (0-based) */
  size_t starts;      /**< how many starts there are */
  size_t evaluations; /**< simulations of all runs so far (all starts) */
  double cost;        /**< of the last evaluation */
  double best_cost;   /**< the least so far (INFINITY before one) */
} kiwi_fit_progress;

/** Called after every evaluation of all runs, from the calling thread. */
typedef void (*kiwi_fit_progress_fn)(const kiwi_fit_progress *progress,
                                     void *user);

/** How kiwi_fit runs (KIWI_FIT_OPTIONS_INIT). */
typedef struct kiwi_fit_options {
  unsigned version;       /**< KIWI_FIT_OPTIONS_VERSION */
  size_t starts;          /**< 1 to 9 starts: the given values, then all of
                             them x 0.5, x 2, x 0.25, x 4, ...; default 3 */
  size_t max_evaluations; /**< per start; 0 (default): 60 (free + 1) */
  double tolerance;       /**< relative, on the cost and the parameters;
                             default 1e-6 */
  double current_weight;  /**< weight of the currents' residuals beside the
                             speeds' (each run's speeds and currents
                             relative to their pooled RMS); default 1 */
  const kiwi_run_columns *columns; /**< NULL: the Robotino 2 names of as
                                      many motors as the robot's wheels */
  /** version 2 */
  size_t threads;                /**< runs simulated at once; 0 (default):
                                    one per core. The result does not
                                    depend on it. */
  kiwi_fit_progress_fn progress; /**< NULL: none */
  void *progress_user;           /**< passed to progress unchanged */
  double pose_weight; /**< > 0: the path from the set-points (kiwi_run_path)
                         against the camera's (kiwi_run_camera) of every run
                         that has one, relative to the camera's distance from
                         its start, weighs this beside the speeds; 0
                         (default): no pose */
  double pixel;       /**< the camera's m per pixel; 0 (default): 0.00184 */
  /* version 3 */
  double speed_weight; /**< weight of the speeds' residuals; default 1 */
  double angle_weight; /**< > 0: the wheel angles (the speeds integrated over
                          the run's times, as kiwi_run_fit's angle_*),
                          relative to their pooled RMS, weigh this beside
                          the speeds: for logs whose speeds are too noisy to
                          fit (data/udea-kiwi); 0 (default): none */
} kiwi_fit_options;

/** The current version of kiwi_fit_options (its `version` field). */
#define KIWI_FIT_OPTIONS_VERSION 3u
/** Initialiser of kiwi_fit_options: the current version and its defaults. */
#define KIWI_FIT_OPTIONS_INIT                                                  \
  {                                                                            \
    KIWI_FIT_OPTIONS_VERSION, 3, 0, 1e-6, 1.0, NULL, 0, NULL, NULL, 0.0, 0.0,  \
        1.0, 0.0                                                               \
  }

/**
 * Fills *options with the defaults of that version (1 to
 * KIWI_FIT_OPTIONS_VERSION).
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_fit_options_init(kiwi_fit_options *options,
                                      unsigned version);

/** Most free parameters of one fit (its report holds this many). */
#define KIWI_FIT_MAX_FREE 16u
/** Most starts of one fit (kiwi_fit_options.starts). */
#define KIWI_FIT_MAX_STARTS 9
/** Most threads a fit runs on; more asked are this many. */
#define KIWI_FIT_MAX_THREADS 256
/** What kiwi_fit found, per free parameter k < free_count (KIWI_FIT_MAX_FREE).
 */
typedef struct kiwi_fit_report {
  unsigned version;   /**< KIWI_FIT_REPORT_VERSION */
  double cost;        /**< sum of the squared weighted residuals, each run's
                         channels relative to their RMS over the run */
  double start_cost;  /**< the same at the given values */
  size_t iterations;  /**< Levenberg-Marquardt iterations of the best start */
  size_t evaluations; /**< simulations of all runs, all starts */
  size_t best_start;  /**< 0-based */
  int info;           /**< MINPACK's lmdif info of that start */
  double value[KIWI_FIT_MAX_FREE];   /**< SI */
  double stderr_[KIWI_FIT_MAX_FREE]; /**< SI, from the Jacobian at the optimum
                                        (sigma^2 (J'J)^-1, the residuals
                                        taken as independent: optimistic
                                        for correlated errors) */
  double correlation[KIWI_FIT_MAX_FREE * KIWI_FIT_MAX_FREE]; /**< row-major */
  int identifiable[KIWI_FIT_MAX_FREE]; /**< 0: J is rank deficient in it, its
                                          |correlation| with another
                                          exceeds 0.99, or its stderr
                                          exceeds its value */
  size_t rank;                         /**< of J at the optimum */
} kiwi_fit_report;

/** The current version of kiwi_fit_report (its `version` field). */
#define KIWI_FIT_REPORT_VERSION 1u
/** A report ready to pass: its version set, every result zero. */
#define KIWI_FIT_REPORT_INIT                                                   \
  { .version = KIWI_FIT_REPORT_VERSION }

/**
 * Grey-box identification: the parameters named in free_names (free_count
 * of them, at most KIWI_FIT_MAX_FREE; "Tc_*" ties Tc_1..Tc_M to one
 * value, M the robot's wheels (3 for a Kiwi, N for a layout of
 * kiwi/layout.h), likewise any per-wheel name) fitted to the runs by
 * nonlinear
 * least squares (MINPACK's Levenberg-Marquardt, lmdif, through cminpack),
 * each as log(value) so that it stays positive (its start must be > 0),
 * but for a parameter that may take either sign (x_com, y_com), which is
 * fitted as itself, and a fraction (slip_*: 0 < start < 1), fitted as its
 * logit so that it stays in (0, 1). Each run's residuals are its speeds' errors
 * relative to their pooled RMS over the M motors and the run, and the same
 * for the currents times current_weight, as kiwi_run_compare pools them. The
 * runs of one evaluation are simulated on options->threads threads. A free
 * name "NAME@GROUP" is a value of the runs of that group alone (one value
 * per floor surface, the robot's own values shared): report->value[k]
 * gives it, and *fitted carries only the values free for every run.
 * *fitted (may be NULL) receives `start` with the best values. report is
 * required. KIWI_EARG for an unknown or duplicated name, a start <= 0 or
 * a run without the columns; KIWI_ENUMERIC when no start gets anywhere.
 * @param[out] fitted receives a copy of start with the fitted values (may be
 * NULL: the report alone)
 * @param start the parameters to start from (free ones > 0 but signed or
 * fractional ones)
 * @param runs the measured runs, with their fixed values and groups
 * @param run_count number of runs
 * @param free_names names of the parameters to fit ("Tc_*" ties per-wheel ones,
 * "NAME@GROUP" one group's)
 * @param free_count number of free names (<= KIWI_FIT_MAX_FREE)
 * @param options options (NULL: the defaults of the current version)
 * @param[out] report receives values, errors, correlations and identifiability
 * (may be NULL; version set)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_fit(kiwi_params **fitted, const kiwi_params *start,
                         const kiwi_fit_run *runs, size_t run_count,
                         const char *const *free_names, size_t free_count,
                         const kiwi_fit_options *options,
                         kiwi_fit_report *report, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_FIT_H */
