/*
 * Private: what the library's own routines may do to a kiwi_lti beyond
 * the public API.
 */
#ifndef KIWI_SRC_LTI_INTERNAL_H
#define KIWI_SRC_LTI_INTERNAL_H

#include "kiwi/lti.h"

/* Copies the names and units of one signal kind from src to dst, which
 * must have as many signals of that kind (otherwise nothing is copied). */
void kiwi__lti_copy_names(kiwi_lti *dst, const kiwi_lti *src,
                          kiwi_lti_signal kind);

#endif /* KIWI_SRC_LTI_INTERNAL_H */
