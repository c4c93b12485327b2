/*
 * Private: what the analysis entry points share: their options, the checks
 * they open with, the column-major (and balanced) copy of a system, and
 * the margin that puts a pole on the stability boundary.
 */
#ifndef KIWI_SRC_ANALYSIS_COMMON_H
#define KIWI_SRC_ANALYSIS_COMMON_H

#include <stddef.h>

#include "kiwi/analysis.h"
#include "kiwi/lti.h"

/* The options to use: *given, or the defaults when NULL; with the defaults
 * of unset (<= 0) tolerances filled in. Returns KIWI_EARG for an unknown
 * version. */
int kiwi__resolve_options(const kiwi_analysis_options *given,
                          kiwi_analysis_options *resolved, const char *who,
                          kiwi_error *err);

/* The common start of an analysis entry point: sys and out (the caller's
 * result pointer, named `what` in the message) must not be NULL, and the
 * options are resolved into *opt. */
int kiwi__analysis_begin(const kiwi_lti *sys, const void *out, const char *what,
                         const kiwi_analysis_options *given,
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

/*
 * The distance from the stability boundary within which a pole counts as
 * on it (see kiwi_analysis_options.boundary_tol): boundary_tol *
 * max(1, rho(A)) for a continuous system, boundary_tol for a discrete one.
 * `poles` (may be NULL) receives the n sorted poles, `radius` (may be NULL)
 * rho(A).
 */
int kiwi__boundary_margin(const kiwi_lti *sys, const kiwi_analysis_options *opt,
                          double *poles, double *margin, double *radius,
                          const char *who, kiwi_error *err);

#endif /* KIWI_SRC_ANALYSIS_COMMON_H */
