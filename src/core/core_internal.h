/*
 * Private to the core (and to kiwi_controller, which limits its outputs
 * with kiwi__core_limit): the refusal of a bad argument (its static reason in
 * *why) and the finiteness test, without <math.h>'s classification macros
 * so that a float build needs nothing of the C library for them.
 */
#ifndef KIWI_SRC_CORE_INTERNAL_H
#define KIWI_SRC_CORE_INTERNAL_H

#include "kiwi/core.h"

static inline int kiwi__core_refuse(const char **why, const char *reason) {
  if (why != NULL) {
    *why = reason;
  }
  return KIWI_CORE_EARG;
}

/* x is finite: NaN fails x == x, +-inf fails x - x == 0 */
static inline int kiwi__core_finite(kiwi_core_real x) {
  return x == x && x - x == 0;
}

/* The arguments of kiwi_core_lti_init after s and memory: KIWI_CORE_OK,
 * or KIWI_CORE_EARG with the reason in *why. */
int kiwi__core_lti_check(size_t n, size_t m, size_t p, const kiwi_core_real *a,
                         const kiwi_core_real *b, const kiwi_core_real *c,
                         const kiwi_core_real *d, const char **why);

/* The limits of kiwi_core_law_step (and of kiwi_controller_step): u =
 * clamp(raw, lower, upper) (either may be NULL), then, when an output was
 * limited, x += W (u - raw) (W n x p row-major, may be NULL). Returns 1
 * when an output was limited, else 0. */
int kiwi__core_limit(const kiwi_core_real *lower, const kiwi_core_real *upper,
                     const kiwi_core_real *w, size_t n, size_t p,
                     const kiwi_core_real *raw, kiwi_core_real *u,
                     kiwi_core_real *x);

#endif /* KIWI_SRC_CORE_INTERNAL_H */
