/*
 * Private: one CVODE integrator (BDF, Newton, a dense or a sparse (KLU)
 * direct solver with a caller's Jacobian) and its SUNDIALS objects, opened and
 * closed together. CVODE's own messages are kept for the error record instead
 * of going to stderr.
 */
#ifndef KIWI_SRC_CVODE_SESSION_H
#define KIWI_SRC_CVODE_SESSION_H

#include <stddef.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "kiwi/simulate.h"

typedef struct kiwi__cvode {
  SUNContext ctx;
  N_Vector state;
  SUNMatrix J;
  SUNLinearSolver solver;
  void *mem;
  char message[256]; /* CVODE's last message */
} kiwi__cvode;

/*
 * Opens an integrator of n states from x(t0) = x0 (n values, NULL: zero)
 * with the options' tolerances and step limit; rhs and jacobian get
 * user_data. nnz = 0: a dense Jacobian and LU; nnz > 0: a CSR Jacobian of
 * nnz entries and SuiteSparse KLU. On failure everything is closed again
 * and *c is zeroed.
 */
int kiwi__cvode_open(kiwi__cvode *c, size_t n, size_t nnz, CVRhsFn rhs,
                     CVLsJacFn jacobian, void *user_data,
                     const kiwi_sim_options *options, double t0,
                     const double *x0, const char *who, kiwi_error *err);

/* Closes what kiwi__cvode_open opened; a zeroed *c is fine. */
void kiwi__cvode_close(kiwi__cvode *c);

/* Flags of kiwi__cvode_advance beyond CVODE's own (all < 0). */
enum {
  KIWI__CV_STALLED = -1000,  /* CVODE said success but did not advance */
  KIWI__CV_NONFINITE = -1001 /* the state it reached is not finite */
};

/*
 * CVode(tout, CV_NORMAL) into c->state, with the checks CVODE 6.4 leaves
 * out: when the weighted derivative overflows (a derivative near 1e300, or
 * 1/atol near it) its initial step estimate is 0, and it reports success
 * at tout without having moved (KIWI__CV_STALLED); a solution that
 * overflows gives KIWI__CV_NONFINITE. *reached gets CVODE's time.
 */
int kiwi__cvode_advance(kiwi__cvode *c, double tout, double *reached);

/* KIWI_ENUMERIC with CVODE's flag name, the time and CVODE's message. */
int kiwi__cvode_error(const kiwi__cvode *c, long flag, double t,
                      const char *who, kiwi_error *err);

#endif /* KIWI_SRC_CVODE_SESSION_H */
