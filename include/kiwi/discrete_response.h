/**
 * @file
 * libkiwidrive: whole responses of a discrete LTI system in one call:
 * step and impulse responses, and the response to a given input
 * sequence (MATLAB's dstep, dimpulse and dlsim). The caller owns every
 * buffer and says its size; a NULL buffer with capacity 0 asks for it.
 */
#ifndef KIWI_DISCRETE_RESPONSE_H
#define KIWI_DISCRETE_RESPONSE_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/**
 * Step responses of the discrete `sys`, one input at a time: for input j,
 * u_j[k] = 1 for k >= 0, the others 0, from x[0] = 0. y receives
 * m x p x steps values indexed [input][output][step]: y[(j * p + i) *
 * steps + k]; capacity is the number of doubles y holds (y NULL with
 * capacity 0 returns m p steps, a size query). An unstable
 * system whose response leaves double precision gives KIWI_ENUMERIC naming
 * the step; the steps before it are written, the rest of y is left.
 * @param sys the discrete system
 * @param steps number of samples per response
 * @param[out] y receives m x p x steps values, y[(j p + i) steps + k]
 * @param capacity doubles y holds (y NULL with 0: a size query)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_dstep(const kiwi_lti *sys, size_t steps, double *y,
                               size_t capacity, kiwi_error *err);

/** Impulse responses, the same way, to the unit pulse u_j[0] = 1, u_j[k] = 0
 * for k > 0 (a Kronecker delta: no 1/T scaling).
 * @param sys the discrete system
 * @param steps number of samples per response
 * @param[out] y receives m x p x steps values, y[(j p + i) steps + k]
 * @param capacity doubles y holds (y NULL with 0: a size query)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_dimpulse(const kiwi_lti *sys, size_t steps, double *y,
                                  size_t capacity, kiwi_error *err);

/**
 * Response to an input sequence: u holds steps x m values (row k is u[k]),
 * x0 the initial state (NULL: zero); y receives steps x p values (row k is
 * y[k]; y_capacity doubles, y NULL with y_capacity 0 returns steps p, a
 * size query) and x_final (may be NULL; x_capacity >= n doubles) the state
 * x[steps]. Non-finite inputs are refused with KIWI_EARG naming the entry;
 * a response that overflows gives KIWI_ENUMERIC naming the step, with the
 * rows before it written.
 * @param sys the discrete system
 * @param x0 initial state, n values (NULL: zero)
 * @param u the inputs, steps x m row-major
 * @param steps number of samples
 * @param[out] y receives the outputs, steps x p row-major
 * @param y_capacity doubles y holds (y NULL with 0: a size query)
 * @param[out] x_final receives the state after the last step (may be NULL)
 * @param x_capacity doubles x_final holds (>= n)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_dlsim(const kiwi_lti *sys, const double *x0,
                               const double *u, size_t steps, double *y,
                               size_t y_capacity, double *x_final,
                               size_t x_capacity, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_DISCRETE_RESPONSE_H */
