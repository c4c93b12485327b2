/*
 * Private: the response of a discrete system to each input in turn (the
 * step, the pulse, or the free response from a state per input), shared by
 * kiwi_lti_dstep / kiwi_lti_dimpulse and by the exact path of the
 * continuous step and impulse responses (sim/responses.c), which run it on
 * the zero-order-hold model.
 */
#ifndef KIWI_SRC_UNIT_RESPONSES_H
#define KIWI_SRC_UNIT_RESPONSES_H

#include <stddef.h>

#include "kiwi/discrete_response.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

typedef enum kiwi__unit_kind {
  KIWI__UNIT_STEP = 0,  /* u_j[k] = 1, x[0] = 0 */
  KIWI__UNIT_PULSE = 1, /* u_j[0] = 1, u_j[k > 0] = 0, x[0] = 0 */
  KIWI__UNIT_FREE = 2   /* u = 0, x[0] = column j of x0 (n x m row-major) */
} kiwi__unit_kind;

/* y[(j p + i) steps + k] = output i at step k of the response to input j.
 * The arguments are the caller's to check (sys discrete, steps >= 1, y
 * holds m p steps). KIWI_ENUMERIC names the first step that overflows; the
 * steps before it are written. */
int kiwi__unit_responses(const kiwi_lti *sys, size_t steps, double *y,
                         kiwi__unit_kind kind, const double *x0,
                         const char *who, kiwi_error *err);

#endif /* KIWI_SRC_UNIT_RESPONSES_H */
