/*
 * Private: small dense-matrix helpers shared by the analysis routines:
 * layout conversion for Fortran, sorting of complex values, options.
 */
#ifndef KIWI_SRC_DENSE_H
#define KIWI_SRC_DENSE_H

#include <stddef.h>

#include "kiwi/analysis.h"
#include "kiwi/lti.h"

/* Copies a rows x cols row-major matrix into column-major storage with
 * leading dimension ld >= rows. */
void kiwi__to_colmajor(const double *row_major, size_t rows, size_t cols,
                       double *col_major, size_t ld);

/* Sorts `count` complex values stored as (re, im) pairs: by real part, then
 * imaginary part. */
void kiwi__sort_complex(double *pairs, size_t count);

/* The options to use: *given, or the defaults when NULL; with the defaults
 * of unset (<= 0) tolerances filled in. Returns KIWI_EARG for an unknown
 * version. */
int kiwi__resolve_options(const kiwi_analysis_options *given,
                          kiwi_analysis_options *resolved, const char *who,
                          kiwi_error *err);

/* The common start of an analysis entry point: sys and out (the caller's
 * result pointer, named `what` in the message) must not be NULL, and the
 * options are resolved into *opt. */
int kiwi__analysis_begin(const kiwi_lti *sys, const void *out,
                         const char *what, const kiwi_analysis_options *given,
                         kiwi_analysis_options *opt, const char *who,
                         kiwi_error *err);

/* Checks sys != NULL, for the analysis entry points. */
int kiwi__need_system(const kiwi_lti *sys, const char *who, kiwi_error *err);

/* Column-major copies of A, B, C, D of a system, scaled together with SLICOT
 * TB01ID when `balance`; one allocation (freed with kiwi__system_free). */
typedef struct kiwi__colsys {
  size_t n, m, p;
  double *a, *b, *c, *d; /* leading dimensions n, n, max(1,p), max(1,p) */
  double *block;
} kiwi__colsys;

int kiwi__system_colmajor(const kiwi_lti *sys, int balance, kiwi__colsys *out,
                          const char *who, kiwi_error *err);
void kiwi__system_free(kiwi__colsys *sys);

/* Eigenvalues of the leading `order` x `order` block of a column-major
 * matrix with leading dimension ld (destroyed), by LAPACK dgeev, as sorted
 * (re, im) pairs. */
int kiwi__eigenvalues(double *a, size_t order, size_t ld, double *pairs,
                      const char *who, kiwi_error *err);

/*
 * The distance from the stability boundary within which a pole counts as
 * on it (see kiwi_analysis_options.boundary_tol): boundary_tol *
 * max(1, rho(A)) for a continuous system, boundary_tol for a discrete one.
 * `poles` (may be NULL) receives the n sorted poles, `radius` (may be NULL)
 * rho(A).
 */
int kiwi__boundary_margin(const kiwi_lti *sys,
                          const kiwi_analysis_options *opt, double *poles,
                          double *margin, double *radius, const char *who,
                          kiwi_error *err);

/* The coefficients of scale * prod (s - r_k) over `count` complex roots
 * given as (re, im) pairs, highest power first, into count + 1 doubles;
 * work holds 2 (count + 1) doubles. The roots must come in conjugate pairs:
 * only the real parts of the coefficients are kept. */
void kiwi__poly_from_roots(const double *roots, size_t count, double scale,
                           double *coefficients, double *work);

#endif /* KIWI_SRC_DENSE_H */
