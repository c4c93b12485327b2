/**
 * @file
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
 * Many copies of one system in lock step: kiwi/batch.h. Whole responses
 * of a discrete system in one call: kiwi/discrete_response.h.
 *
 * Ownership: create/free pairs. Thread safety: a stepper belongs to one
 * thread at a time; distinct ones may run concurrently.
 */
#ifndef KIWI_STEPPER_H
#define KIWI_STEPPER_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** The real-time step of a discrete system (opaque; kiwi_stepper_create /
 * kiwi_stepper_free). */
typedef struct kiwi_stepper kiwi_stepper;

/** A stepper for the discrete `sys` (ts > 0; KIWI_EARG for a continuous
 * one), its state zero. The system is copied: it may be freed after.
 * @param[out] out receives the new handle, or NULL on failure
 * @param sys the discrete system (copied)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_stepper_create(kiwi_stepper **out, const kiwi_lti *sys,
                                    kiwi_error *err);

/**
 * Releases a stepper. NULL is a no-op.
 * @param stepper the stepper (NULL: nothing)
 */
KIWI_EXPORT void kiwi_stepper_free(kiwi_stepper *stepper);

/**
 * Sets the state to x0 (n values; NULL: zero). NULL stepper: no-op.
 * @param stepper the stepper
 * @param x0 the state to start from, n values (NULL: zero)
 */
KIWI_EXPORT void kiwi_stepper_reset(kiwi_stepper *stepper, const double *x0);

/**
 * One step: y = C x + D u (p values into y; y may be NULL), then
 * x = A x + B u. u holds m values. No allocation, no checks.
 * @param stepper the stepper
 * @param u the inputs, m values
 * @param[out] y receives the outputs y[k], p values (may be NULL)
 */
KIWI_EXPORT void kiwi_stepper_step(kiwi_stepper *stepper, const double *u,
                                   double *y);

/**
 * The output of the current state, y = C x + D u (p values into y), without
 * a step: what a controller reads before choosing u (with D = 0, u may be
 * NULL, taken as zero). Feeding back kiwi_stepper_step's y instead would
 * be the output of the previous state, a sample late. No allocation, no
 * checks; the y the next kiwi_stepper_step(stepper, u, y) writes, to
 * rounding (the step sums in SIMD order).
 * @param stepper the stepper
 * @param u the inputs, m values
 * @param[out] y receives the outputs, p values
 */
KIWI_EXPORT void kiwi_stepper_output(const kiwi_stepper *stepper,
                                     const double *u, double *y);

/** `steps` steps in a row: u holds steps x m values (row k is u[k]), y
 * steps x p (row k is y[k]; y may be NULL). No allocation.
 * @param stepper the stepper
 * @param u the inputs, steps x m row-major
 * @param[out] y receives the outputs, steps x p row-major
 * @param steps number of steps
 */
KIWI_EXPORT void kiwi_stepper_run(kiwi_stepper *stepper, const double *u,
                                  double *y, size_t steps);

/** The current state x[k] (n values), owned by the stepper; the pointer
 * stays valid, and shows the state after each step, until the stepper is
 * freed. NULL for a NULL stepper (and the sizes below 0).
 * @param stepper the stepper
 * @return the current state, n values, owned by the stepper
 */
KIWI_EXPORT const double *kiwi_stepper_state(const kiwi_stepper *stepper);

/**
 * Sizes of the system stepped.
 * @param stepper the stepper
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_stepper_state_count(const kiwi_stepper *stepper);
/**
 * Number of inputs of the stepper.
 * @param stepper the stepper
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_stepper_input_count(const kiwi_stepper *stepper);
/**
 * Number of outputs of the stepper.
 * @param stepper the stepper
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_stepper_output_count(const kiwi_stepper *stepper);

KIWI_END_DECLS

#endif /* KIWI_STEPPER_H */
