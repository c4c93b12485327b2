/*
 * kiwi_fit's residuals (fit_problem.h): the free values at x, every run
 * simulated with them on the problem's threads (each run writes only its
 * own rows of fvec, so the numbers do not depend on the thread count),
 * and the errors scaled as kiwi_run_compare pools them.
 */
#include <math.h>
#include <string.h>

#include "base/error.h"
#include "base/parallel.h"
#include "ident/fit_problem.h"
#include "ident/run_internal.h"
#include "kiwi/run.h"

double kiwi__fit_value(const kiwi__fit_problem *pb, size_t k, double x) {
  if (pb->fraction[k]) {
    double s = pb->start_value[k], z = log(s / (1.0 - s)) + x - KIWI__X0;
    return 1.0 / (1.0 + exp(-z));
  }
  return pb->linear[k] ? pb->start_value[k] + pb->span[k] * (x - KIWI__X0)
                       : pb->start_value[k] * exp(x - KIWI__X0);
}

double kiwi__fit_start_x(const kiwi__fit_problem *pb, size_t k, double f) {
  return pb->linear[k] || pb->fraction[k] ? KIWI__X0 + (f - 1.0)
                                          : KIWI__X0 + log(f);
}

int kiwi__fit_applies(const kiwi__fit_problem *pb, size_t k, size_t r) {
  if (pb->group[k][0] == '\0') {
    return 1;
  }
  const char *group = r < pb->run_count ? pb->runs[r].group : NULL;
  return group != NULL && strcmp(group, pb->group[k]) == 0;
}

int kiwi__fit_params_into(const kiwi__fit_problem *pb, const double *x,
                          size_t r, kiwi_params *p, kiwi_error *err) {
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < pb->n; ++k) {
    if (!kiwi__fit_applies(pb, k, r)) {
      continue;
    }
    double value = kiwi__fit_value(pb, k, x[k]);
    for (size_t c = 0; status == KIWI_OK && c < pb->copies[k]; ++c) {
      status = kiwi_params_set(p, pb->names[k][c], value, err);
    }
  }
  const kiwi_fit_run *run = r < pb->run_count ? &pb->runs[r] : NULL;
  for (size_t k = 0; status == KIWI_OK && run != NULL && k < run->fixed_count;
       ++k) {
    status = kiwi_params_set(p, run->fixed_names[k], run->fixed_values[k], err);
  }
  return status;
}

/* Run r at pb->x: its simulation and its block of pb->fvec. */
static void kiwi__fit_one_run(size_t r, void *context) {
  kiwi__fit_problem *pb = context;
  kiwi__fit_data *d = &pb->data[r];
  d->error = (kiwi_error)KIWI_ERROR_INIT;
  d->status = kiwi__fit_params_into(pb, pb->x, r, d->work, &d->error);
  if (d->status == KIWI_OK) {
    size_t cells = pb->motors * d->rows;
    d->status =
        kiwi_run_simulate(d->work, pb->runs[r].data, pb->columns, d->speed,
                          cells, d->current, cells, &d->error);
  }
  if (d->status == KIWI_OK && d->camera != NULL) { /* from the camera's
                                                      start */
    d->status = kiwi__run_path_of(d->work, pb->runs[r].data, pb->columns,
                                  d->speed, d->camera, d->path, &d->error);
  }
  double *f = pb->fvec + d->offset, failed = KIWI__FAILED_RESIDUAL;
  failed /= sqrt((double)pb->m);
  size_t m = pb->motors;
  for (size_t i = 0; i < d->rows; ++i) {
    for (size_t k = 0; k < 2 * m; ++k) {
      const double *model = k < m ? d->speed : d->current;
      double weight = k < m ? pb->speed_weight * d->scale[0]
                            : pb->current_weight * d->scale[1];
      *f++ = d->measured[k] == NULL ? 0.0 /* a current not logged */
             : d->status == KIWI_OK
                 ? weight * (model[m * i + k % m] - d->measured[k][i])
                 : failed;
    }
  }
  if (d->angle != NULL && d->status == KIWI_OK) { /* the model's angles */
    const double *t = kiwi_measurement_time(pb->runs[r].data);
    for (size_t j = 0; j < m; ++j) {
      double a = 0.0;
      for (size_t i = 0; i < d->rows; ++i) {
        a += i > 0 ? 0.5 * (t[i] - t[i - 1]) *
                         (d->speed[m * i + j] + d->speed[m * (i - 1) + j])
                   : 0.0;
        d->model_angle[m * i + j] = a;
      }
    }
  }
  for (size_t i = 0; d->angle != NULL && i < m * d->rows; ++i) {
    *f++ = d->status == KIWI_OK
               ? d->angle_scale * (d->model_angle[i] - d->angle[i])
               : failed;
  }
  for (size_t i = 0; d->camera != NULL && i < d->rows; ++i) {
    for (size_t k = 0; k < 2; ++k) {
      *f++ = d->status == KIWI_OK
                 ? d->pose_scale * (d->path[3 * i + k] - d->camera[3 * i + k])
                 : failed;
    }
  }
}

int kiwi__fit_residuals(void *context, int m, int n, const double *x,
                        double *fvec, int iflag) {
  kiwi__fit_problem *pb = context;
  (void)m;
  (void)n;
  if (iflag == 0) {
    ++pb->iterations;
    return 0;
  }
  pb->x = x;
  pb->fvec = fvec;
  kiwi__parallel_for(pb->run_count, pb->threads, kiwi__fit_one_run, pb);
  pb->evaluations += pb->run_count;
  for (size_t r = 0; !pb->failed && r < pb->run_count; ++r) {
    if (pb->data[r].status != KIWI_OK) { /* the lowest run that failed */
      pb->failed = 1;
      pb->first_error = pb->data[r].error;
    }
  }
  double cost = 0.0;
  for (size_t i = 0; i < pb->m; ++i) {
    cost += fvec[i] * fvec[i];
  }
  pb->progress.evaluations = pb->evaluations;
  pb->progress.cost = cost;
  pb->progress.best_cost = fmin(pb->progress.best_cost, cost);
  if (pb->on_progress != NULL) {
    pb->on_progress(&pb->progress, pb->progress_user);
  }
  return 0;
}
