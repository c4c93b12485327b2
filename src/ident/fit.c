/*
 * Grey-box identification (kiwi_fit, kiwi/fit.h): parameters of the
 * measured-run model fitted by MINPACK's Levenberg-Marquardt (lmdif, a
 * forward-difference Jacobian) through cminpack, with standard errors and
 * correlations from the Jacobian at the optimum (covar1).
 *
 * Each free parameter is x = X0 + log(value / start): positive by
 * construction, and with |x| near X0 the forward-difference step
 * sqrt(epsfcn) |x| is about the same relative change of every value
 * (MINPACK scales the step by |x|, which near x = 0 would be no step).
 */
#include <cminpack.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/fit.h"

#define KIWI__X0 10.0
#define KIWI__EPSFCN 1e-8 /* a step of 1e-4 x0 = 0.1 % of each value */
#define KIWI__FAILED_RESIDUAL 1e3

int kiwi_fit_options_init(kiwi_fit_options *options, unsigned version) {
  static const kiwi_fit_options defaults = KIWI_FIT_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_FIT_OPTIONS_VERSION, "kiwi_fit_options",
                              "kiwi_fit_options_init");
}

/* One run's data and scales. */
typedef struct kiwi__fit_data {
  size_t rows;
  const double *measured[6]; /* speeds, currents */
  double scale[6];           /* 1 / (RMS of the channel x sqrt(rows)) */
  double *speed, *current;   /* the simulation, rows x 3 each */
  kiwi_params *work;         /* the run's parameters, set anew each time */
} kiwi__fit_data;

typedef struct kiwi__fit_problem {
  const kiwi_params *start;
  const kiwi_fit_run *runs;
  size_t run_count, n;
  char names[KIWI_FIT_MAX_FREE][3][16]; /* each free value's parameters */
  size_t copies[KIWI_FIT_MAX_FREE];     /* 1, or 3 for a tied "NAME_*" */
  double start_value[KIWI_FIT_MAX_FREE];
  const kiwi_run_columns *columns;
  double current_weight;
  kiwi__fit_data *data;
  size_t iterations, evaluations;
  int failed;
  kiwi_error first_error;
} kiwi__fit_problem;

/* The free values at x into p (a copy of start), then the run's own
 * (run: an index into the runs, or run_count for none). */
static int kiwi__params_into(const kiwi__fit_problem *pb, const double *x,
                             size_t run, kiwi_params *p, kiwi_error *err) {
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < pb->n; ++k) {
    double value = pb->start_value[k] * exp(x[k] - KIWI__X0);
    for (size_t c = 0; status == KIWI_OK && c < pb->copies[k]; ++c) {
      status = kiwi_params_set(p, pb->names[k][c], value, err);
    }
  }
  const kiwi_fit_run *r = run < pb->run_count ? &pb->runs[run] : NULL;
  for (size_t k = 0; status == KIWI_OK && r != NULL && k < r->fixed_count;
       ++k) {
    status = kiwi_params_set(p, r->fixed_names[k], r->fixed_values[k], err);
  }
  return status;
}

/* MINPACK's callback: the weighted residuals at x. */
static int kiwi__residuals(void *context, int m, int n, const double *x,
                           double *fvec, int iflag) {
  kiwi__fit_problem *pb = context;
  (void)n;
  if (iflag == 0) {
    ++pb->iterations;
    return 0;
  }
  size_t at = 0;
  for (size_t r = 0; r < pb->run_count; ++r) {
    kiwi__fit_data *d = &pb->data[r];
    kiwi_error err = KIWI_ERROR_INIT;
    int status = kiwi__params_into(pb, x, r, d->work, &err);
    if (status == KIWI_OK) {
      status =
          kiwi_run_simulate(d->work, pb->runs[r].data, pb->columns, d->speed,
                            3 * d->rows, d->current, 3 * d->rows, &err);
    }
    ++pb->evaluations;
    for (size_t i = 0; i < d->rows; ++i) {
      for (size_t k = 0; k < 6; ++k) {
        const double *model = k < 3 ? d->speed : d->current;
        double weight = k < 3 ? 1.0 : pb->current_weight;
        fvec[at++] = status == KIWI_OK
                         ? weight * d->scale[k] *
                               (model[3 * i + k % 3] - d->measured[k][i])
                         : KIWI__FAILED_RESIDUAL / sqrt((double)m);
      }
    }
    if (status != KIWI_OK && !pb->failed) {
      pb->failed = 1;
      pb->first_error = err;
    }
  }
  return 0;
}

static double kiwi__sum_squares(const double *f, size_t m) {
  double s = 0.0;
  for (size_t i = 0; i < m; ++i) {
    s += f[i] * f[i];
  }
  return s;
}

/* The free names into the problem: "NAME_*" ties NAME_1..NAME_3. */
static int kiwi__free_names(kiwi__fit_problem *pb,
                            const char *const *free_names, size_t free_count,
                            const char *who, kiwi_error *err) {
  if (free_count == 0 || free_count > KIWI_FIT_MAX_FREE) {
    return kiwi__fail(err, KIWI_EARG, "%s: %zu free parameters: 1 to %u", who,
                      free_count, KIWI_FIT_MAX_FREE);
  }
  pb->n = free_count;
  for (size_t k = 0; k < free_count; ++k) {
    const char *name = free_names[k];
    size_t length = name != NULL ? strlen(name) : 0;
    if (length == 0 || length > 12) {
      return kiwi__fail(err, KIWI_EARG, "%s: free name %zu is empty or long",
                        who, k + 1);
    }
    int tied = length > 2 && strcmp(name + length - 2, "_*") == 0;
    pb->copies[k] = tied ? 3 : 1;
    for (size_t c = 0; c < pb->copies[k]; ++c) {
      if (tied) {
        (void)snprintf(pb->names[k][c], sizeof pb->names[k][c], "%.*s_%c",
                       (int)(length - 2), name, (char)('1' + c));
      } else {
        (void)snprintf(pb->names[k][c], sizeof pb->names[k][c], "%s", name);
      }
      double value = 0.0;
      kiwi_error e = KIWI_ERROR_INIT;
      if (kiwi_params_get(pb->start, pb->names[k][c], &value, &e) != KIWI_OK) {
        return kiwi__fail(err, KIWI_EARG, "%s: free parameter '%s': %s", who,
                          name, e.message);
      }
      if (c == 0) {
        pb->start_value[k] = value;
      }
      if (!(value > 0.0)) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: free parameter '%s' starts at %g: a fit starts "
                          "from a value > 0 (give one in the parameters)",
                          who, pb->names[k][c], value);
      }
    }
    for (size_t j = 0; j < k; ++j) {
      for (size_t c = 0; c < pb->copies[j]; ++c) {
        for (size_t d = 0; d < pb->copies[k]; ++d) {
          if (strcmp(pb->names[j][c], pb->names[k][d]) == 0) {
            return kiwi__fail(err, KIWI_EARG,
                              "%s: '%s' is free twice (as '%s' and '%s')", who,
                              pb->names[k][d], free_names[j], name);
          }
        }
      }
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
      for (size_t c = 0; c < pb->copies[f]; ++c) {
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

/* Each run's columns and the RMS scales; the simulation buffers. */
static int kiwi__fit_data_setup(kiwi__fit_problem *pb, size_t *m,
                                const char *who, kiwi_error *err) {
  kiwi_run_columns defaults = KIWI_RUN_COLUMNS_INIT;
  const kiwi_run_columns *c = pb->columns != NULL ? pb->columns : &defaults;
  *m = 0;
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
    d->rows = kiwi_measurement_rows(run);
    const char *const *names[2] = {c->speed, c->current};
    for (size_t k = 0; k < 6; ++k) {
      size_t index = 0;
      int status = kiwi_measurement_find(run, names[k / 3][k % 3], &index, err);
      if (status != KIWI_OK) {
        return status;
      }
      d->measured[k] = kiwi_measurement_values(run, index);
      double s2 = 0.0;
      for (size_t i = 0; i < d->rows; ++i) {
        s2 += d->measured[k][i] * d->measured[k][i];
      }
      double rms = sqrt(s2 / (double)d->rows);
      d->scale[k] = rms > 0.0 ? 1.0 / (rms * sqrt((double)d->rows)) : 0.0;
    }
    d->speed = malloc((6 * d->rows + 1) * sizeof(double));
    if (d->speed == NULL) {
      return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
    }
    d->current = d->speed + 3 * d->rows;
    *m += 6 * d->rows;
    int status = kiwi_params_copy(&d->work, pb->start, err);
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
    report->value[k] = pb->start_value[k] * exp(x[k] - KIWI__X0);
    double var = fjac[k * (size_t)m + k];
    report->stderr_[k] = report->value[k] * sqrt(fmax(var, 0.0));
    /* covar1 gives a parameter J is rank deficient in a zero variance; the
     * others keep theirs */
    report->identifiable[k] =
        var > 0.0 && report->stderr_[k] < report->value[k];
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
  return lmdif(kiwi__residuals, pb, m, n, x, fvec, tolerance, tolerance, 0.0,
               (int)max_evaluations, KIWI__EPSFCN, diag, 1, 100.0, 1, nfev,
               fjac, m, ipvt, qtf, wa1, wa2, wa3, wa4);
}

int kiwi_fit(const kiwi_params *start, const kiwi_fit_run *runs,
             size_t run_count, const char *const *free_names, size_t free_count,
             const kiwi_fit_options *options, kiwi_params **fitted,
             kiwi_fit_report *report, kiwi_error *err) {
  const char *who = "kiwi_fit";
  if (fitted != NULL) {
    *fitted = NULL;
  }
  KIWI__REQUIRE(start, who, err);
  KIWI__REQUIRE(runs, who, err);
  KIWI__REQUIRE(free_names, who, err);
  KIWI__REQUIRE(report, who, err);
  kiwi_fit_options defaults = KIWI_FIT_OPTIONS_INIT;
  const kiwi_fit_options *o = options != NULL ? options : &defaults;
  int status = kiwi__check_version(o->version, KIWI_FIT_OPTIONS_VERSION,
                                   "kiwi_fit_options", who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_version(report->version, KIWI_FIT_REPORT_VERSION,
                                 "kiwi_fit_report", who, err);
  }
  if (status == KIWI_OK &&
      (run_count == 0 || o->starts == 0 || o->starts > 9 ||
       !(o->tolerance > 0.0 && o->tolerance < 1.0) ||
       !(o->current_weight >= 0.0) || !isfinite(o->current_weight))) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: need a run, 1 to 9 starts, a tolerance in (0, 1) "
                        "and a current_weight >= 0",
                        who);
  }
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__fit_problem *pb = calloc(1, sizeof *pb);
  if (pb == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  pb->start = start;
  pb->runs = runs;
  pb->run_count = run_count;
  pb->columns = o->columns;
  pb->current_weight = o->current_weight;
  pb->data = calloc(run_count, sizeof *pb->data);
  size_t m = 0;
  status = pb->data == NULL
               ? kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who)
               : kiwi__free_names(pb, free_names, free_count, who, err);
  if (status == KIWI_OK) {
    status = kiwi__fit_data_setup(pb, &m, who, err);
  }
  size_t n = pb->n;
  double *fvec = NULL;
  int *ipvt = NULL;
  if (status == KIWI_OK && m <= n) {
    status = kiwi__fail(err, KIWI_EARG,
                        "%s: %zu residuals for %zu free parameters: too few "
                        "data",
                        who, m, n);
  }
  if (status == KIWI_OK) {
    fvec = malloc((2 * m + m * n + 9 * n + 1) * sizeof(double));
    ipvt = malloc((n + 1) * sizeof(int));
    if (fvec == NULL || ipvt == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory for %zu residuals",
                          who, m);
    }
  }
  if (status == KIWI_OK) {
    double *fjac = fvec + m, *x = fjac + m * n, *best = x + n, *work = best + n;
    static const double factors[9] = {1, 0.5, 2, 0.25, 4, 0.125, 8, 0.0625, 16};
    size_t max_evaluations =
        o->max_evaluations > 0 ? o->max_evaluations : 60 * (n + 1);
    for (size_t k = 0; k < n; ++k) {
      x[k] = KIWI__X0;
    }
    (void)kiwi__residuals(pb, (int)m, (int)n, x, fvec, 1);
    report->start_cost = kiwi__sum_squares(fvec, m);
    double best_cost = (double)INFINITY;
    for (size_t s = 0; s < o->starts; ++s) {
      for (size_t k = 0; k < n; ++k) {
        x[k] = KIWI__X0 + log(factors[s]);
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
    if (!isfinite(best_cost) || best_cost >= KIWI__FAILED_RESIDUAL) {
      status =
          pb->failed
              ? kiwi__fail(err, KIWI_ENUMERIC,
                           "%s: no start converged; a simulation failed: "
                           "%s",
                           who, pb->first_error.message)
              : kiwi__fail(err, KIWI_ENUMERIC, "%s: no start converged", who);
    } else if (fitted != NULL) { /* the fitted values, no run's own */
      status = kiwi_params_copy(fitted, start, err);
      if (status == KIWI_OK) {
        status = kiwi__params_into(pb, best, run_count, *fitted, err);
      }
      if (status != KIWI_OK) {
        kiwi_params_free(*fitted);
        *fitted = NULL;
      }
    }
  }
  for (size_t r = 0; pb->data != NULL && r < run_count; ++r) {
    free(pb->data[r].speed);
    kiwi_params_free(pb->data[r].work);
  }
  free(pb->data);
  free(pb);
  free(fvec);
  free(ipvt);
  return status;
}
