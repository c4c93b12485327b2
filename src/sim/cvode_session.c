/*
 * Opening and closing a CVODE integrator (see cvode_session.h).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/cvode_session.h"
#include "base/error.h"

static void kiwi__cvode_message(int code, const char *module,
                                const char *function, char *message,
                                void *data) {
  (void)code, (void)module, (void)function;
  kiwi__cvode *c = data;
  (void)snprintf(c->message, sizeof c->message, "%s", message);
}

void kiwi__cvode_close(kiwi__cvode *c) {
  CVodeFree(&c->mem);
  SUNLinSolFree(c->solver);
  SUNMatDestroy(c->J);
  N_VDestroy(c->state);
  SUNContext_Free(&c->ctx);
  memset(c, 0, sizeof *c);
}

int kiwi__cvode_open(kiwi__cvode *c, size_t n, size_t nnz, CVRhsFn rhs,
                     CVLsJacFn jacobian, void *user_data,
                     const kiwi_sim_options *options, double t0,
                     const double *x0, const char *who, kiwi_error *err) {
  memset(c, 0, sizeof *c);
  sunindextype size = (sunindextype)n;
  if (SUNContext_Create(NULL, &c->ctx) != 0 ||
      (c->state = N_VNew_Serial(size, c->ctx)) == NULL ||
      (c->J = nnz > 0 ? SUNSparseMatrix(size, size, (sunindextype)nnz, CSR_MAT,
                                        c->ctx)
                      : SUNDenseMatrix(size, size, c->ctx)) == NULL ||
      (c->solver = nnz > 0 ? SUNLinSol_KLU(c->state, c->J, c->ctx)
                           : SUNLinSol_Dense(c->state, c->J, c->ctx)) == NULL ||
      (c->mem = CVodeCreate(CV_BDF, c->ctx)) == NULL) {
    kiwi__cvode_close(c);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot set up CVODE", who);
  }
  double *x = N_VGetArrayPointer(c->state);
  for (size_t i = 0; i < n; ++i) {
    x[i] = x0 != NULL ? x0[i] : 0.0;
    if (!isfinite(x[i])) {
      kiwi__cvode_close(c);
      return kiwi__fail(err, KIWI_EARG, "%s: x0[%zu] is not finite", who, i);
    }
  }
  if (CVodeInit(c->mem, rhs, t0, c->state) != CV_SUCCESS ||
      CVodeSStolerances(c->mem, options->rtol, options->atol) != CV_SUCCESS ||
      CVodeSetUserData(c->mem, user_data) != CV_SUCCESS ||
      CVodeSetErrHandlerFn(c->mem, kiwi__cvode_message, c) != CV_SUCCESS ||
      CVodeSetLinearSolver(c->mem, c->solver, c->J) != CV_SUCCESS ||
      CVodeSetJacFn(c->mem, jacobian) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(c->mem, options->max_steps) != CV_SUCCESS) {
    int status = kiwi__fail(err, KIWI_ENUMERIC, "%s: CVODE set-up failed: %s",
                            who, c->message);
    kiwi__cvode_close(c);
    return status;
  }
  return KIWI_OK;
}

int kiwi__cvode_advance(kiwi__cvode *c, double tout, double *reached) {
  sunrealtype t = *reached;
  int flag = CVode(c->mem, tout, c->state, &t, CV_NORMAL);
  *reached = t;
  if (flag < 0) {
    return flag;
  }
  sunrealtype current = t;
  (void)CVodeGetCurrentTime(c->mem, &current);
  /* in CV_NORMAL mode the integrator's own time passes tout (or stops on
   * it); anything short of that by more than rounding is a stall */
  if (current < tout - 64.0 * DBL_EPSILON * fmax(fabs(tout), 1.0)) {
    (void)snprintf(c->message, sizeof c->message,
                   "the integrator did not advance (step size 0 at t = %.17g "
                   "s): the derivative, weighted by 1/(rtol |x| + atol), "
                   "overflows; scale the system or its input, or loosen atol",
                   (double)current);
    *reached = current;
    return KIWI__CV_STALLED;
  }
  const double *x = N_VGetArrayPointer(c->state);
  for (sunindextype k = 0; k < N_VGetLength(c->state); ++k) {
    if (!isfinite(x[k])) {
      (void)snprintf(c->message, sizeof c->message,
                     "state %ld is not finite: the solution overflows",
                     (long)k + 1);
      return KIWI__CV_NONFINITE;
    }
  }
  return flag;
}

int kiwi__cvode_error(const kiwi__cvode *c, long flag, double t,
                      const char *who, kiwi_error *err) {
  if (flag == KIWI__CV_STALLED || flag == KIWI__CV_NONFINITE) {
    return kiwi__fail(err, KIWI_ENUMERIC, "%s: CVODE %s at t = %.17g s: %s",
                      who, flag == KIWI__CV_STALLED ? "stalled" : "overflow", t,
                      c->message);
  }
  char *name = CVodeGetReturnFlagName(flag);
  int status = kiwi__fail(err, KIWI_ENUMERIC, "%s: CVODE %s at t = %.17g s: %s",
                          who, name != NULL ? name : "failure", t, c->message);
  free(name);
  return status;
}
