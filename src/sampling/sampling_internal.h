/*
 * Private: pieces shared by the sampling routines.
 */
#ifndef KIWI_SRC_SAMPLING_INTERNAL_H
#define KIWI_SRC_SAMPLING_INTERNAL_H

#include <stddef.h>

#include "kiwi/lti.h"
#include "kiwi/sampling.h"
#include "kiwi/status.h"

/* D <- D + s X Z (row-major, r x k by k x c), entries below the rounding
 * bound of their own sum set to an exact 0. */
void kiwi__add_product(double *D, double s, const double *X, const double *Z,
                       size_t r, size_t k, size_t c);

/* The system (Ad, Bd, Cd, Dd) of order n at sampling time ts (0 for a
 * continuous result), with the input and output names of `from`, and its
 * state names when keep_states. */
int kiwi__c2d_finish(kiwi_lti **out, const kiwi_lti *from, size_t n, double ts,
                     const double *Ad, const double *Bd, const double *Cd,
                     const double *Dd, int keep_states, const char *who,
                     kiwi_error *err);

/* KIWI_OK, or KIWI_EARG naming what is wrong with the options (version,
 * method, a prewarp frequency outside (0, pi/ts)). */
int kiwi__check_c2d_options(const kiwi_c2d_options *opt, double ts,
                            const char *who, kiwi_error *err);

/* One state-space sampling: the continuous matrices, the discrete ones to
 * fill (Cd and Dd start as C and D) and whether the states keep their
 * meaning (and names). */
typedef struct kiwi__c2d_job {
  const double *A, *B, *C, *D;
  size_t n, m, p;
  double ts, prewarp; /* s, rad/s */
  kiwi_c2d_method method;
  double *Ad, *Bd, *Cd, *Dd;
  int keep_states;
  const char *who;
  kiwi_error *err;
} kiwi__c2d_job;

typedef int kiwi__c2d_method_fn(kiwi__c2d_job *job);

/* The methods of c2d_methods.c, indexed by kiwi_c2d_method (NULL: the
 * matched method, below). */
extern kiwi__c2d_method_fn *const kiwi__c2d_method_table[8];

/* Matched pole-zero discretisation (c2d_matched.c). */
int kiwi__c2d_matched(kiwi_lti **out, const kiwi_lti *sys, double ts,
                      const char *who, kiwi_error *err);

#endif /* KIWI_SRC_SAMPLING_INTERNAL_H */
