/*
 * Grey-box identification (kiwi_fit, kiwi/fit.h): parameters of the
 * measured-run model fitted by MINPACK's Levenberg-Marquardt (lmdif, a
 * forward-difference Jacobian) through cminpack, from several starts, with
 * standard errors and correlations from the Jacobian at the optimum
 * (covar1). The problem and its residuals: fit_problem.h.
 */
#include <cminpack.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "base/parallel.h"
#include "ident/fit_problem.h"
#include "ident/run_internal.h"
#include "kiwi/fit.h"
#include "kiwi/layout.h"
#include "kiwi/run.h"
#include "params/params_internal.h"

#define KIWI__EPSFCN 1e-8 /* a step of 1e-4 x0 = 0.1 % of each value */

int kiwi_fit_options_init(kiwi_fit_options *options, unsigned version) {
  static const kiwi_fit_options defaults = KIWI_FIT_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_FIT_OPTIONS_VERSION, "kiwi_fit_options",
                              "kiwi_fit_options_init");
}

static double kiwi__sum_squares(const double *f, size_t m) {
  double s = 0.0;
  for (size_t i = 0; i < m; ++i) {
    s += f[i] * f[i];
  }
  return s;
}

/* Free name k ("NAME", "NAME_*" or either with "@GROUP") into the
 * problem: its parameters, group, start and mapping. */
static int kiwi__free_name(kiwi__fit_problem *pb, size_t k, const char *name,
                           const char *who, kiwi_error *err) {
  size_t total = name != NULL ? strlen(name) : 0;
  const char *at = name != NULL ? strchr(name, '@') : NULL;
  size_t length = at != NULL ? (size_t)(at - name) : total;
  size_t group = at != NULL ? total - length - 1 : 0;
  if (length == 0 || length > 12 || (at != NULL && group == 0) ||
      group >= sizeof pb->group[k]) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: free name %zu '%.40s': a name of 1 to 12 bytes, "
                      "then optionally @GROUP of 1 to 31",
                      who, k + 1, name != NULL ? name : "(null)");
  }
  (void)snprintf(pb->group[k], sizeof pb->group[k], "%s",
                 at != NULL ? at + 1 : "");
  int tied = length > 2 && name[length - 2] == '_' && name[length - 1] == '*';
  pb->copies[k] = tied ? pb->motors : 1;
  for (size_t c = 0; c < pb->copies[k]; ++c) {
    if (tied) {
      (void)snprintf(pb->names[k][c], sizeof pb->names[k][c], "%.*s_%c",
                     (int)(length - 2), name, (char)('1' + c));
    } else {
      (void)snprintf(pb->names[k][c], sizeof pb->names[k][c], "%.*s",
                     (int)length, name);
    }
    double value = 0.0;
    kiwi_error e = KIWI_ERROR_INIT;
    if (kiwi_params_get(pb->start, pb->names[k][c], &value, &e) != KIWI_OK) {
      return kiwi__fail(err, KIWI_EARG, "%s: free parameter '%s': %s", who,
                        name, e.message);
    }
    int index = kiwi__param_find(pb->names[k][c], strlen(pb->names[k][c]));
    kiwi__bound bound =
        index >= 0 ? kiwi__param_table[index].bound : KIWI__BOUND_POSITIVE;
    int linear = bound == KIWI__BOUND_ANY;
    int fraction = bound == KIWI__BOUND_FRACTION;
    if (c == 0) {
      pb->start_value[k] = value;
      pb->linear[k] = linear;
      pb->fraction[k] = fraction;
      pb->span[k] = fabs(value) > 0.0 ? fabs(value) : 0.01;
    }
    if (fraction && !(value > 0.0 && value < 1.0)) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: free parameter '%s' starts at %g: a fraction is "
                        "fitted from a start in (0, 1)",
                        who, pb->names[k][c], value);
    }
    if (!linear && !(value > 0.0)) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: free parameter '%s' starts at %g: a fit starts "
                        "from a value > 0 (give one in the parameters)",
                        who, pb->names[k][c], value);
    }
  }
  return KIWI_OK;
}

/* The free names into the problem: "NAME_*" ties NAME_1..NAME_M (M the
 * robot's wheels), "@GROUP"
 * makes a value of that group's runs. A parameter free twice for the same
 * runs (twice in one group, or shared and in a group) is refused. */
static int kiwi__free_names(kiwi__fit_problem *pb,
                            const char *const *free_names, size_t free_count,
                            const char *who, kiwi_error *err) {
  if (free_count == 0 || free_count > KIWI_FIT_MAX_FREE) {
    return kiwi__fail(err, KIWI_EARG, "%s: %zu free parameters: 1 to %u", who,
                      free_count, KIWI_FIT_MAX_FREE);
  }
  pb->n = free_count;
  for (size_t k = 0; k < free_count; ++k) {
    int status = kiwi__free_name(pb, k, free_names[k], who, err);
    for (size_t j = 0; status == KIWI_OK && j < k; ++j) {
      int overlap = pb->group[j][0] == '\0' || pb->group[k][0] == '\0' ||
                    strcmp(pb->group[j], pb->group[k]) == 0;
      for (size_t c = 0; overlap && c < pb->copies[j]; ++c) {
        for (size_t d = 0; d < pb->copies[k]; ++d) {
          if (strcmp(pb->names[j][c], pb->names[k][d]) == 0) {
            return kiwi__fail(err, KIWI_EARG,
                              "%s: '%s' is free twice (as '%s' and '%s')", who,
                              pb->names[k][d], free_names[j], free_names[k]);
          }
        }
      }
    }
    if (status != KIWI_OK) {
      return status;
    }
  }
  return KIWI_OK;
}

/* Run r's own values (kiwi_fit_run.fixed_*): present when counted, each
 * a parameter of the start with a finite value, and none of them a free
 * parameter (fixing what is being fitted leaves it unidentifiable). */
static int kiwi__check_fixed(const kiwi__fit_problem *pb, size_t r,
                             const char *who, kiwi_error *err) {
  const kiwi_fit_run *run = &pb->runs[r];
  if (run->fixed_count > 0 &&
      (run->fixed_names == NULL || run->fixed_values == NULL)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: run %zu: fixed_count is %zu but fixed_%s is NULL",
                      who, r + 1, run->fixed_count,
                      run->fixed_names == NULL ? "names" : "values");
  }
  for (size_t k = 0; k < run->fixed_count; ++k) {
    const char *name = run->fixed_names[k];
    double value = 0.0;
    if (name == NULL ||
        kiwi_params_get(pb->start, name, &value, NULL) != KIWI_OK) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: run %zu: fixed_names[%zu] '%.64s' is not a "
                        "parameter",
                        who, r + 1, k, name != NULL ? name : "(null)");
    }
    if (!isfinite(run->fixed_values[k])) {
      return kiwi__fail(err, KIWI_EARG, "%s: run %zu: %s = %g is not finite",
                        who, r + 1, name, run->fixed_values[k]);
    }
    for (size_t f = 0; f < pb->n; ++f) {
      for (size_t c = 0; kiwi__fit_applies(pb, f, r) && c < pb->copies[f];
           ++c) {
        if (strcmp(pb->names[f][c], name) == 0) {
          return kiwi__fail(err, KIWI_EARG,
                            "%s: run %zu fixes %s, which is free: a "
                            "parameter is either fitted or fixed",
                            who, r + 1, name);
        }
      }
    }
  }
  return KIWI_OK;
}

/* A run's measured wheel angles for the angle residuals (rows x M, the
 * speeds integrated by the trapezoidal rule from 0, as kiwi_run_compare's
 * angle_*), and their scale: angle_weight over their pooled RMS, over
 * sqrt(M rows). */
static int kiwi__fit_angles(kiwi__fit_problem *pb, kiwi__fit_data *d,
                            const kiwi_measurement *run, const char *who,
                            kiwi_error *err) {
  size_t m = pb->motors, rows = d->rows;
  d->angle = malloc((2 * m * rows + 1) * sizeof(double));
  if (d->angle == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  d->model_angle = d->angle + m * rows;
  const double *t = kiwi_measurement_time(run);
  double s2 = 0.0;
  for (size_t j = 0; j < m; ++j) {
    const double *w = d->measured[j];
    double a = 0.0;
    for (size_t i = 0; i < rows; ++i) {
      a += i > 0 ? 0.5 * (t[i] - t[i - 1]) * (w[i] + w[i - 1]) : 0.0;
      d->angle[m * i + j] = a;
      s2 += a * a;
    }
  }
  d->angle_scale = s2 > 0.0 ? pb->angle_weight / sqrt(s2) : 0.0;
  pb->m += m * rows;
  return KIWI_OK;
}

/* A run's camera pose for the pose residuals, when it has the camera's
 * columns (a run without them has none): the pose at its rows, the path's
 * buffer, and the scale: pose_weight over the camera's RMS distance from
 * its start point, over sqrt(2 rows). */
static int kiwi__fit_camera(kiwi__fit_problem *pb, kiwi__fit_data *d,
                            const kiwi_measurement *run, const char *who,
                            kiwi_error *err) {
  size_t index = 0;
  if (kiwi_measurement_find(run, "xpos", &index, NULL) != KIWI_OK) {
    return KIWI_OK;
  }
  d->camera = malloc((6 * d->rows + 1) * sizeof(double));
  if (d->camera == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  d->path = d->camera + 3 * d->rows;
  int status =
      kiwi_run_camera(run, NULL, pb->pixel, d->camera, 3 * d->rows, err);
  double s2 = 0.0;
  for (size_t i = 0; status == KIWI_OK && i < d->rows; ++i) {
    double dx = d->camera[3 * i] - d->camera[0];
    double dy = d->camera[3 * i + 1] - d->camera[1];
    s2 += dx * dx + dy * dy;
  }
  d->pose_scale = s2 > 0.0 ? pb->pose_weight / sqrt(s2) : 0.0;
  pb->m += 2 * d->rows;
  return status;
}

/* Each run's columns, its pooled scales (as kiwi_run_compare pools its
 * errors: the M motors' squared speeds summed, and the currents'),
 * its place in fvec and its simulation buffers. */
static int kiwi__fit_data_setup(kiwi__fit_problem *pb, const char *who,
                                kiwi_error *err) {
  kiwi_run_columns defaults;
  const kiwi_run_columns *c =
      kiwi__run_columns_or(pb->columns, pb->start, &defaults);
  size_t motors = pb->motors;
  pb->m = 0;
  for (size_t r = 0; r < pb->run_count; ++r) {
    kiwi__fit_data *d = &pb->data[r];
    const kiwi_measurement *run = pb->runs[r].data;
    if (run == NULL) {
      return kiwi__fail(err, KIWI_EARG, "%s: run %zu has no data", who, r + 1);
    }
    int fixed = kiwi__check_fixed(pb, r, who, err);
    if (fixed != KIWI_OK) {
      return fixed;
    }
    d->rows = kiwi_measurement_row_count(run);
    d->offset = pb->m;
    const double *col[3 * KIWI_RUN_MAX_MOTORS] = {NULL};
    int status = kiwi__run_columns(run, c, pb->start, col, &motors, who, err);
    if (status != KIWI_OK) {
      return status;
    }
    double s2[2] = {0.0, 0.0};
    for (size_t k = 0; k < 2 * motors; ++k) {
      size_t j = k % motors;
      d->measured[k] = /* a current not logged: NULL, no residual */
          col[k < motors ? KIWI__COL_SPEED(j) : KIWI__COL_CURRENT(j)];
      for (size_t i = 0; d->measured[k] != NULL && i < d->rows; ++i) {
        s2[k / motors] += d->measured[k][i] * d->measured[k][i];
      }
    }
    for (int g = 0; g < 2; ++g) { /* sqrt(s2) = RMS x sqrt(M rows) */
      d->scale[g] = s2[g] > 0.0 ? 1.0 / sqrt(s2[g]) : 0.0;
    }
    d->speed = malloc((2 * motors * d->rows + 1) * sizeof(double));
    if (d->speed == NULL) {
      return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
    }
    d->current = d->speed + motors * d->rows;
    pb->m += 2 * motors * d->rows;
    int camera = pb->pose_weight > 0.0 ? kiwi__fit_camera(pb, d, run, who, err)
                                       : KIWI_OK;
    if (camera == KIWI_OK && pb->angle_weight > 0.0) {
      camera = kiwi__fit_angles(pb, d, run, who, err);
    }
    if (camera != KIWI_OK) {
      return camera;
    }
    status = kiwi_params_copy(&d->work, pb->start, err);
    if (status != KIWI_OK) {
      return status;
    }
  }
  return KIWI_OK;
}

/* The report's standard errors, correlations and identifiability from
 * MINPACK's R (fjac) at the optimum. */
static void kiwi__uncertainty(kiwi__fit_problem *pb, int m, double *fjac,
                              const int *ipvt, double fsumsq, const double *x,
                              kiwi_fit_report *report) {
  int n = (int)pb->n;
  double wa[KIWI_FIT_MAX_FREE];
  int rank = covar1(m, n, fsumsq, fjac, m, ipvt, 1e-12, wa);
  report->rank = rank == 0 ? pb->n : (size_t)rank;
  for (size_t k = 0; k < pb->n; ++k) {
    report->value[k] = kiwi__fit_value(pb, k, x[k]);
    double var = fjac[k * (size_t)m + k];
    /* d value / d x: value itself (log), span (linear), v (1 - v) (logit) */
    double v = report->value[k];
    double slope = pb->linear[k]     ? pb->span[k]
                   : pb->fraction[k] ? v * (1.0 - v)
                                     : v;
    report->stderr_[k] = slope * sqrt(fmax(var, 0.0));
    /* covar1 gives a parameter J is rank deficient in a zero variance; the
     * others keep theirs; a signed value is judged against its span */
    report->identifiable[k] =
        var > 0.0 && report->stderr_[k] < (pb->linear[k]     ? pb->span[k]
                                           : pb->fraction[k] ? fmin(v, 1.0 - v)
                                                             : v);
  }
  for (size_t i = 0; i < pb->n; ++i) {
    for (size_t j = 0; j < pb->n; ++j) {
      double vi = fjac[i * (size_t)m + i], vj = fjac[j * (size_t)m + j];
      double c = vi > 0.0 && vj > 0.0 ? fjac[j * (size_t)m + i] / sqrt(vi * vj)
                                      : (double)NAN;
      report->correlation[i * pb->n + j] = i == j ? 1.0 : c;
      if (i != j && isfinite(c) && fabs(c) > 0.99) {
        report->identifiable[i] = 0;
      }
    }
  }
}

/* One start from x (n values, overwritten with its optimum). */
static int kiwi__one_start(kiwi__fit_problem *pb, int m, double *x,
                           double *fvec, double *fjac, int *ipvt, double *work,
                           size_t max_evaluations, double tolerance,
                           int *nfev) {
  int n = (int)pb->n;
  /* diag, qtf, wa1..wa3: n each; wa4: m (MINPACK's layout) */
  double *diag = work, *qtf = diag + n, *wa1 = qtf + n, *wa2 = wa1 + n,
         *wa3 = wa2 + n, *wa4 = wa3 + n;
  return lmdif(kiwi__fit_residuals, pb, m, n, x, fvec, tolerance, tolerance,
               0.0, (int)max_evaluations, KIWI__EPSFCN, diag, 1, 100.0, 1, nfev,
               fjac, m, ipvt, qtf, wa1, wa2, wa3, wa4);
}

/* The options checked, into *o with the defaults of the fields their
 * version lacks. */
static int kiwi__fit_check(const kiwi_fit_options *given, size_t run_count,
                           const kiwi_fit_report *report, kiwi_fit_options *o,
                           const char *who, kiwi_error *err) {
  kiwi_fit_options defaults = KIWI_FIT_OPTIONS_INIT;
  *o = defaults;
  int status =
      given == NULL
          ? KIWI_OK
          : kiwi__check_version(given->version, KIWI_FIT_OPTIONS_VERSION,
                                "kiwi_fit_options", who, err);
  if (status == KIWI_OK && given != NULL) { /* version 1 ends at columns */
    size_t size = given->version >= 3u ? sizeof *o
                  : given->version == 2u
                      ? offsetof(kiwi_fit_options, speed_weight)
                      : offsetof(kiwi_fit_options, threads);
    memcpy(o, given, size);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_version(report->version, KIWI_FIT_REPORT_VERSION,
                                 "kiwi_fit_report", who, err);
  }
  if (status == KIWI_OK &&
      (run_count == 0 || o->starts == 0 || o->starts > KIWI_FIT_MAX_STARTS ||
       !(o->tolerance > 0.0 && o->tolerance < 1.0) ||
       !(o->current_weight >= 0.0) || !isfinite(o->current_weight) ||
       !(o->pose_weight >= 0.0) || !isfinite(o->pose_weight) ||
       !(o->speed_weight >= 0.0) || !isfinite(o->speed_weight) ||
       !(o->angle_weight >= 0.0) || !isfinite(o->angle_weight) ||
       !(o->pixel >= 0.0) || !isfinite(o->pixel))) {
    status =
        kiwi__fail(err, KIWI_EARG,
                   "%s: need a run, 1 to %d starts, a tolerance in (0, 1), "
                   "finite weights (current, pose, speed, angle) >= 0 and "
                   "a pixel >= 0",
                   who, KIWI_FIT_MAX_STARTS);
  }
  return status;
}

/* The problem of the runs, the free names and the options. */
static int kiwi__fit_setup(kiwi__fit_problem *pb, const kiwi_params *start,
                           const kiwi_fit_run *runs, size_t run_count,
                           const char *const *free_names, size_t free_count,
                           const kiwi_fit_options *o, const char *who,
                           kiwi_error *err) {
  pb->start = start;
  pb->motors = kiwi_layout_wheel_count(start);
  pb->runs = runs;
  pb->run_count = run_count;
  pb->columns = o->columns;
  pb->current_weight = o->current_weight;
  pb->pose_weight = o->pose_weight;
  pb->speed_weight = o->speed_weight;
  pb->angle_weight = o->angle_weight;
  pb->pixel = o->pixel > 0.0 ? o->pixel : 0.00184;
  pb->threads = kiwi__thread_count(o->threads, KIWI_FIT_MAX_THREADS);
  pb->on_progress = o->progress;
  pb->progress_user = o->progress_user;
  pb->progress.starts = o->starts;
  pb->progress.best_cost = (double)INFINITY;
  pb->data = calloc(run_count, sizeof *pb->data);
  int status = pb->data == NULL
                   ? kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who)
                   : kiwi__free_names(pb, free_names, free_count, who, err);
  if (status == KIWI_OK) {
    status = kiwi__fit_data_setup(pb, who, err);
  }
  if (status == KIWI_OK && pb->m <= pb->n) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: %zu residuals for %zu free parameters: too few "
                        "data",
                        who, pb->m, pb->n);
  }
  return status;
}

/* Every start from the given values x 1, 0.5, 2, ...: the best x into
 * best, its cost (INFINITY if none converged) returned; the report
 * filled. fvec has m, fjac m n, x n, work 6 n + m doubles. */
static double kiwi__fit_starts(kiwi__fit_problem *pb, const kiwi_fit_options *o,
                               double *fvec, double *fjac, double *x,
                               double *best, double *work, int *ipvt,
                               kiwi_fit_report *report) {
  static const double factors[9] = {1, 0.5, 2, 0.25, 4, 0.125, 8, 0.0625, 16};
  size_t n = pb->n, m = pb->m;
  size_t max_evaluations =
      o->max_evaluations > 0 ? o->max_evaluations : 60 * (n + 1);
  for (size_t k = 0; k < n; ++k) {
    x[k] = KIWI__X0;
  }
  (void)kiwi__fit_residuals(pb, (int)m, (int)n, x, fvec, 1);
  report->start_cost = kiwi__sum_squares(fvec, m);
  double best_cost = (double)INFINITY;
  for (size_t s = 0; s < o->starts; ++s) {
    pb->progress.start = s;
    for (size_t k = 0; k < n; ++k) {
      x[k] = kiwi__fit_start_x(pb, k, factors[s]);
    }
    size_t iterations = pb->iterations;
    int nfev = 0;
    int info = kiwi__one_start(pb, (int)m, x, fvec, fjac, ipvt, work,
                               max_evaluations, o->tolerance, &nfev);
    double cost = kiwi__sum_squares(fvec, m);
    if (info >= 1 && cost < best_cost) {
      best_cost = cost;
      memcpy(best, x, n * sizeof(double));
      report->best_start = s;
      report->info = info;
      report->iterations = pb->iterations - iterations;
      report->cost = cost;
      kiwi__uncertainty(pb, (int)m, fjac, ipvt, cost, x, report);
    }
  }
  report->evaluations = pb->evaluations;
  return best_cost;
}

static void kiwi__fit_problem_free(kiwi__fit_problem *pb) {
  for (size_t r = 0; pb->data != NULL && r < pb->run_count; ++r) {
    free(pb->data[r].speed);
    free(pb->data[r].camera);
    free(pb->data[r].angle);
    kiwi_params_free(pb->data[r].work);
  }
  free(pb->data);
  free(pb);
}

int kiwi_fit(kiwi_params **fitted, const kiwi_params *start,
             const kiwi_fit_run *runs, size_t run_count,
             const char *const *free_names, size_t free_count,
             const kiwi_fit_options *options, kiwi_fit_report *report,
             kiwi_error *err) {
  const char *who = "kiwi_fit";
  if (fitted != NULL) {
    *fitted = NULL;
  }
  KIWI__REQUIRE(start, who, err);
  KIWI__REQUIRE(runs, who, err);
  KIWI__REQUIRE(free_names, who, err);
  KIWI__REQUIRE(report, who, err);
  kiwi_fit_options o;
  int status = kiwi__fit_check(options, run_count, report, &o, who, err);
  kiwi__fit_problem *pb = status == KIWI_OK ? calloc(1, sizeof *pb) : NULL;
  if (status == KIWI_OK && pb == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  if (status == KIWI_OK) {
    status = kiwi__fit_setup(pb, start, runs, run_count, free_names, free_count,
                             &o, who, err);
  }
  size_t n = pb != NULL ? pb->n : 0, m = pb != NULL ? pb->m : 0;
  double *fvec = status == KIWI_OK
                     ? malloc((2 * m + m * n + 9 * n + 1) * sizeof(double))
                     : NULL;
  int *ipvt = status == KIWI_OK ? malloc((n + 1) * sizeof(int)) : NULL;
  if (status == KIWI_OK && (fvec == NULL || ipvt == NULL)) {
    status =
        kiwi__fail(err, KIWI_ENOMEM, "%s: no memory for %zu residuals", who, m);
  }
  if (status == KIWI_OK) {
    double *fjac = fvec + m, *x = fjac + m * n, *best = x + n, *work = best + n;
    double best_cost =
        kiwi__fit_starts(pb, &o, fvec, fjac, x, best, work, ipvt, report);
    if (!isfinite(best_cost) || best_cost >= KIWI__FAILED_RESIDUAL) {
      status =
          pb->failed
              ? kiwi__fail(err, KIWI_ENUMERIC,
                           "%s: no start converged; a simulation failed: %s",
                           who, pb->first_error.message)
              : kiwi__fail(err, KIWI_ENUMERIC, "%s: no start converged", who);
    } else if (fitted != NULL) { /* the fitted values, no run's own */
      status = kiwi_params_copy(fitted, start, err);
      if (status == KIWI_OK) {
        status = kiwi__fit_params_into(pb, best, run_count, *fitted, err);
      }
      if (status != KIWI_OK) {
        kiwi_params_free(*fitted);
        *fitted = NULL;
      }
    }
  }
  if (pb != NULL) {
    kiwi__fit_problem_free(pb);
  }
  free(fvec);
  free(ipvt);
  return status;
}
