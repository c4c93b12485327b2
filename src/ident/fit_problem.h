/*
 * Private: the least-squares problem of kiwi_fit (fit.c): the free values
 * and how x maps to them, the runs with their scales and buffers, and the
 * residuals of all runs at x, simulated on several threads
 * (fit_residuals.c).
 *
 * Each free parameter is x = X0 + log(value / start): positive by
 * construction, and with |x| near X0 the forward-difference step
 * sqrt(epsfcn) |x| is about the same relative change of every value
 * (MINPACK scales the step by |x|, which near x = 0 would be no step). A
 * parameter that may take either sign is x = X0 + (value - start) / span
 * instead, span its start's size (or 1 cm, the scale of the only such
 * parameters, x_com and y_com, when it starts at 0), and a fraction
 * (slip_*) x = X0 + logit(value) - logit(start).
 */
#ifndef KIWI_SRC_IDENT_FIT_PROBLEM_H
#define KIWI_SRC_IDENT_FIT_PROBLEM_H

#include <stddef.h>

#include "kiwi/fit.h"

#define KIWI__X0 10.0
#define KIWI__FAILED_RESIDUAL 1e3

/* One run's data, scales and buffers. */
typedef struct kiwi__fit_data {
  size_t rows, offset; /* its residuals start at fvec[offset] */
  const double *measured[2 * KIWI_RUN_MAX_MOTORS]; /* speeds, currents */
  double scale[2];         /* 1 / (pooled RMS x sqrt(M rows)): speeds,
                              currents */
  double *speed, *current; /* the simulation, rows x M each */
  double *camera, *path;   /* the camera's pose and the model's, rows x 3
                              (NULL: no pose residuals for this run) */
  double pose_scale;       /* weight / (camera distance x sqrt(2 rows)) */
  double *angle;           /* the measured wheel angles, rows x M, then the
                              model's (NULL: no angle residuals) */
  double *model_angle;
  double angle_scale; /* angle_weight / (pooled RMS x sqrt(M rows)) */
  kiwi_params *work;  /* the run's parameters, set anew each time */
  int status;         /* of its last simulation */
  kiwi_error error;
} kiwi__fit_data;

typedef struct kiwi__fit_problem {
  const kiwi_params *start;
  const kiwi_fit_run *runs;
  size_t run_count, n, m;
  size_t motors; /* M: the robot's wheels */
  /* each free value's parameters */
  char names[KIWI_FIT_MAX_FREE][KIWI_RUN_MAX_MOTORS][16];
  size_t copies[KIWI_FIT_MAX_FREE]; /* 1, or M for a tied "NAME_*" */
  double start_value[KIWI_FIT_MAX_FREE];
  char group[KIWI_FIT_MAX_FREE][32]; /* "": every run's; else one group's */
  int linear[KIWI_FIT_MAX_FREE];     /* either sign: x maps linearly */
  int fraction[KIWI_FIT_MAX_FREE];   /* in (0, 1): x maps by its logit */
  double span[KIWI_FIT_MAX_FREE];
  const kiwi_run_columns *columns;
  double current_weight, pose_weight, pixel, speed_weight, angle_weight;
  kiwi__fit_data *data;
  size_t threads;
  size_t iterations, evaluations;
  int failed;
  kiwi_error first_error; /* of the lowest run that failed */
  const double *x;        /* the point being evaluated */
  double *fvec;
  kiwi_fit_progress progress;
  kiwi_fit_progress_fn on_progress;
  void *progress_user;
} kiwi__fit_problem;

/* Free value k at x. */
double kiwi__fit_value(const kiwi__fit_problem *pb, size_t k, double x);

/* x of the multi-start factor f (1, 0.5, 2, ...) for free value k. */
double kiwi__fit_start_x(const kiwi__fit_problem *pb, size_t k, double f);

/* Whether free value k applies to run r (r = run_count: the values of
 * every run only). */
int kiwi__fit_applies(const kiwi__fit_problem *pb, size_t k, size_t r);

/* The free values at x that apply to run r into p (a copy of start), then
 * run r's own fixed ones (r = run_count: the shared free values only). */
int kiwi__fit_params_into(const kiwi__fit_problem *pb, const double *x,
                          size_t r, kiwi_params *p, kiwi_error *err);

/* MINPACK's callback: the weighted residuals of all runs at x into fvec
 * (iflag 0: an iteration's report, counted). */
int kiwi__fit_residuals(void *context, int m, int n, const double *x,
                        double *fvec, int iflag);

#endif /* KIWI_SRC_IDENT_FIT_PROBLEM_H */
