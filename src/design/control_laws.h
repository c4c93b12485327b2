/*
 * Pieces the ready-made laws share (discrete/control_laws.c,
 * discrete/body_law.c).
 */
#ifndef KIWI_DISCRETE_CONTROL_LAWS_H
#define KIWI_DISCRETE_CONTROL_LAWS_H

#include <stddef.h>

#include "kiwi/lti.h"

/* Names "r_1".., "y_1".. and "u_1".. (inputs, outputs; the outputs in V),
 * the first `references` inputs being the r_k. */
int kiwi__law_names(kiwi_lti *law, size_t references, kiwi_error *err);

/* The law x[k+1] = x + T (F r - S y), u = diag(ki) x + diag(kp) (F r - S
 * y) of c channels with references nr (F: c x nr, row-major) and
 * measurements ny (S: c x ny), named by kiwi__law_names. */
int kiwi__pi_block(kiwi_lti **out, size_t c, size_t nr, size_t ny,
                   const double *F, const double *S, const double *kp,
                   const double *ki, double ts, kiwi_error *err);

#endif /* KIWI_DISCRETE_CONTROL_LAWS_H */
