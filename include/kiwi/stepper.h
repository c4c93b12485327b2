/*
 * libkiwidrive: real-time stepping of a discrete LTI system
 *     y[k] = C x[k] + D u[k],   x[k + 1] = A x[k] + B u[k]
 * for controllers and observers that call it at kilohertz rates.
 *
 * kiwi_stepper_create does all the work once: it analyses [A B; C D] and
 * keeps only what a step needs: outputs that merely copy a state (the Kiwi
 * model's first nine) become copies, exactly zero columns are skipped, and
 * the rest is a dense column-major block laid out for SIMD. After that,
 * kiwi_stepper_step performs no allocation, no locking, no I/O and no
 * check: it is safe in a real-time loop, and garbage in (NaN, inf) gives
 * garbage out.
 *
 * kiwi_batch advances many independent copies of one system (a fleet of
 * identical robots) in lock step, the copies side by side in memory
 * ([signal][copy]), so that each step vectorises across them.
 *
 * Ownership: create/free pairs. Thread safety: a stepper or batch belongs to
 * one thread at a time; distinct ones may run concurrently.
 */
#ifndef KIWI_STEPPER_H
#define KIWI_STEPPER_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

typedef struct kiwi_stepper kiwi_stepper;

/* A stepper for the discrete `sys` (ts > 0; KIWI_EARG for a continuous
 * one), its state zero. The system is copied: it may be freed after. */
KIWI_EXPORT int kiwi_stepper_create(kiwi_stepper **out, const kiwi_lti *sys,
                                    kiwi_error *err);

/* Releases a stepper. NULL is a no-op. */
KIWI_EXPORT void kiwi_stepper_free(kiwi_stepper *stepper);

/* Sets the state to x0 (n values; NULL: zero). NULL stepper: no-op. */
KIWI_EXPORT void kiwi_stepper_reset(kiwi_stepper *stepper, const double *x0);

/*
 * One step: y = C x + D u (p values into y; y may be NULL), then
 * x = A x + B u. u holds m values. No allocation, no checks.
 */
KIWI_EXPORT void kiwi_stepper_step(kiwi_stepper *stepper, const double *u,
                                   double *y);

/*
 * The output of the current state, y = C x + D u (p values into y), without
 * a step: what a controller reads before choosing u (with D = 0, u may be
 * NULL, taken as zero). Feeding back kiwi_stepper_step's y instead would
 * be the output of the previous state, a sample late. No allocation, no
 * checks; the y the next kiwi_stepper_step(stepper, u, y) writes, to
 * rounding (the step sums in SIMD order).
 */
KIWI_EXPORT void kiwi_stepper_output(const kiwi_stepper *stepper,
                                     const double *u, double *y);

/* `steps` steps in a row: u holds steps x m values (row k is u[k]), y
 * steps x p (row k is y[k]; y may be NULL). No allocation. */
KIWI_EXPORT void kiwi_stepper_run(kiwi_stepper *stepper, const double *u,
                                  double *y, size_t steps);

/* The current state x[k] (n values), owned by the stepper; the pointer
 * stays valid, and shows the state after each step, until the stepper is
 * freed. NULL for a NULL stepper (and the sizes below 0). */
KIWI_EXPORT const double *kiwi_stepper_state(const kiwi_stepper *stepper);

/* Sizes of the system stepped. */
KIWI_EXPORT size_t kiwi_stepper_state_count(const kiwi_stepper *stepper);
KIWI_EXPORT size_t kiwi_stepper_input_count(const kiwi_stepper *stepper);
KIWI_EXPORT size_t kiwi_stepper_output_count(const kiwi_stepper *stepper);

typedef struct kiwi_batch kiwi_batch;

/* `copies` (>= 1) independent copies of the discrete `sys`, all at x = 0. */
KIWI_EXPORT int kiwi_batch_create(kiwi_batch **out, const kiwi_lti *sys,
                                  size_t copies, kiwi_error *err);

/* Releases a batch. NULL is a no-op. */
KIWI_EXPORT void kiwi_batch_free(kiwi_batch *batch);

/* Sets every state to zero. NULL: no-op. */
KIWI_EXPORT void kiwi_batch_reset(kiwi_batch *batch);

/*
 * One step of every copy. u holds m x copies values, u[j * copies + c]
 * the input j of copy c; y (may be NULL) receives p x copies values laid
 * out the same way. No allocation, no checks.
 */
KIWI_EXPORT void kiwi_batch_step(kiwi_batch *batch, const double *u, double *y);

/* The states, n x copies values: x[i * copies + c] is state i of copy c.
 * The pointer stays valid, and shows the states after each step, until
 * the batch is freed; writes through it set the states. NULL for NULL. */
KIWI_EXPORT double *kiwi_batch_state(kiwi_batch *batch);

/* Number of copies; 0 for NULL. */
KIWI_EXPORT size_t kiwi_batch_copy_count(const kiwi_batch *batch);

/* The state of one copy (n values into x, capacity doubles; x NULL with
 * capacity 0 returns n). */
KIWI_EXPORT int kiwi_batch_get_state(const kiwi_batch *batch, size_t copy,
                                     double *x, size_t capacity,
                                     kiwi_error *err);

/* Sets the state of one copy to x (count >= n values, finite). */
KIWI_EXPORT int kiwi_batch_set_state(kiwi_batch *batch, size_t copy,
                                     const double *x, size_t count,
                                     kiwi_error *err);

/* ---- responses of a discrete system ------------------------------------ */

/*
 * Step responses of the discrete `sys`, one input at a time: for input j,
 * u_j[k] = 1 for k >= 0, the others 0, from x[0] = 0. y receives
 * m x p x steps values indexed [input][output][step]: y[(j * p + i) *
 * steps + k]; capacity is the number of doubles y holds (y NULL with
 * capacity 0 returns m p steps, a size query). An unstable
 * system whose response leaves double precision gives KIWI_ENUMERIC naming
 * the step; the steps before it are written, the rest of y is left.
 */
KIWI_EXPORT int kiwi_lti_dstep(const kiwi_lti *sys, size_t steps, double *y,
                               size_t capacity, kiwi_error *err);

/* Impulse responses, the same way, to the unit pulse u_j[0] = 1, u_j[k] = 0
 * for k > 0 (a Kronecker delta: no 1/T scaling). */
KIWI_EXPORT int kiwi_lti_dimpulse(const kiwi_lti *sys, size_t steps, double *y,
                                  size_t capacity, kiwi_error *err);

/*
 * Response to an input sequence: u holds steps x m values (row k is u[k]),
 * x0 the initial state (NULL: zero); y receives steps x p values (row k is
 * y[k]; y_capacity doubles, y NULL with y_capacity 0 returns steps p, a
 * size query) and x_final (may be NULL; x_capacity >= n doubles) the state
 * x[steps]. Non-finite inputs are refused with KIWI_EARG naming the entry;
 * a response that overflows gives KIWI_ENUMERIC naming the step, with the
 * rows before it written.
 */
KIWI_EXPORT int kiwi_lti_dlsim(const kiwi_lti *sys, const double *x0,
                               const double *u, size_t steps, double *y,
                               size_t y_capacity, double *x_final,
                               size_t x_capacity, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_STEPPER_H */
