/*
 * Private: what the library's own routines may do to a kiwi_lti beyond
 * the public API.
 */
#ifndef KIWI_SRC_LTI_INTERNAL_H
#define KIWI_SRC_LTI_INTERNAL_H

#include "kiwi/lti.h"
#include "kiwi/status.h"

/* Copies the names and units of one signal kind from src to dst, which
 * must have as many signals of that kind (otherwise nothing is copied). */
void kiwi__lti_copy_names(kiwi_lti *dst, const kiwi_lti *src,
                          kiwi_lti_signal kind);

/* kiwi_lti_create for a system derived from `from` (its inputs and
 * outputs, n states): the names of its inputs and outputs, and of its
 * states when keep_states (else x1, x2, ...), copied without writing the
 * default names first. Errors as kiwi_lti_create's, under `who`. */
int kiwi__lti_create_like(kiwi_lti **out, const kiwi_lti *from, size_t n,
                          double ts, const double *A, const double *B,
                          const double *C, const double *D, int keep_states,
                          const char *who, kiwi_error *err);

#endif /* KIWI_SRC_LTI_INTERNAL_H */
