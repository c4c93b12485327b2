/**
 * @file
 * libkiwidrive: discrete controllers as real-time objects. A controller is
 * a discrete LTI law (kiwi/lti.h) whose first `references` inputs are
 * references r and the rest measurements y, and whose outputs are the
 * plant's inputs u:
 *     x[k+1] = A x[k] + B [r[k]; y[k]],   u[k] = C x[k] + D [r[k]; y[k]].
 * kiwi_controller_create does the work once (kiwi/stepper.h); then
 * kiwi_controller_step, one per sample, allocates nothing, locks nothing
 * and checks nothing: a 1 kHz control thread may call it.
 *
 * Laws ready made to run here are designed in kiwi/control_laws.h.
 *
 * Ownership: create/free pairs. Thread safety: a controller belongs to one
 * thread at a time; distinct controllers may run concurrently.
 */
#ifndef KIWI_CONTROLLER_H
#define KIWI_CONTROLLER_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** A discrete control law ready to step in real time (opaque;
 * kiwi_controller_create / kiwi_controller_free). */
typedef struct kiwi_controller kiwi_controller;

/** The controller of the discrete `law` (ts > 0) with `references` <=
 * inputs reference inputs first, at rest (x = 0). The law is copied.
 * @param[out] out receives the new handle, or NULL on failure
 * @param law the discrete law (ts > 0; copied)
 * @param references how many of its inputs are references (the first ones)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_controller_create(kiwi_controller **out,
                                       const kiwi_lti *law, size_t references,
                                       kiwi_error *err);

/**
 * Releases a controller. NULL is a no-op.
 * @param controller the controller (NULL: nothing)
 */
KIWI_EXPORT void kiwi_controller_free(kiwi_controller *controller);

/**
 * Sizes and the sampling time (s); 0 for NULL.
 * @param c the controller
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_controller_reference_count(const kiwi_controller *c);
/**
 * Number of measurements of the controller.
 * @param c the controller
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_controller_measurement_count(const kiwi_controller *c);
/**
 * Number of outputs of the controller.
 * @param c the controller
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_controller_output_count(const kiwi_controller *c);
/**
 * Number of states of the controller.
 * @param c the controller
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_controller_state_count(const kiwi_controller *c);
/**
 * The controller's sampling time.
 * @param c the controller
 * @return the sampling time, s; 0 for NULL
 */
KIWI_EXPORT double kiwi_controller_ts(const kiwi_controller *c);

/**
 * The state to x0 (n values; NULL: zero). NULL controller: no-op.
 * @param controller the controller
 * @param x0 the law's state to start from (NULL: zero)
 */
KIWI_EXPORT void kiwi_controller_reset(kiwi_controller *controller,
                                       const double *x0);

/** One sample: u (outputs) from the references r (may be NULL: zero) and
 * measurements y. No allocation, no checks.
 * @param controller the controller
 * @param r the references
 * @param y the measurements
 * @param[out] u receives the law's outputs (the plant's inputs)
 */
KIWI_EXPORT void kiwi_controller_step(kiwi_controller *controller,
                                      const double *r, const double *y,
                                      double *u);

/**
 * Limits on the controller's outputs, with anti-windup: from the next
 * step on, v = C x + D w, u = clamp(v, lower, upper), and the state
 * moves by A x + B w + W (u - v) (the observer form of Astrom and
 * Rundqwist; the same arithmetic as kiwi_core_law_step). All three are
 * copied; all NULL removes the limits.
 * @param controller the controller
 * @param lower the outputs' lower limits (plant input units), or NULL
 * @param upper the outputs' upper limits, or NULL; each >= its lower limit
 * @param W the anti-windup gain, states x outputs row-major (from
 * kiwi_lti_antiwindup), or NULL: limits without anti-windup
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, KIWI_EARG for a NaN or crossed limit or a W that is not
 * finite, or KIWI_ENOMEM
 */
KIWI_EXPORT int kiwi_controller_set_limits(kiwi_controller *controller,
                                           const double *lower,
                                           const double *upper, const double *W,
                                           kiwi_error *err);

/**
 * How many steps since the controller was made had an output limited.
 * @param controller the controller (NULL: 0)
 * @return the count
 */
KIWI_EXPORT unsigned long
kiwi_controller_saturated_count(const kiwi_controller *controller);

KIWI_END_DECLS

#endif /* KIWI_CONTROLLER_H */
