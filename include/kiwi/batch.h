/**
 * @file
 * libkiwidrive: many independent copies of one discrete LTI system (a
 * fleet of identical robots) stepped in lock step, the copies side by
 * side in memory ([signal][copy]) so that each step vectorises across
 * them. As with kiwi/stepper.h, the work is done once at creation and
 * kiwi_batch_step allocates, locks and checks nothing.
 *
 * Ownership: create/free pairs. Thread safety: a batch belongs to one
 * thread at a time; distinct ones may run concurrently.
 */
#ifndef KIWI_BATCH_H
#define KIWI_BATCH_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** Many copies of one discrete system stepped together (opaque;
 * kiwi_batch_create / kiwi_batch_free). */
typedef struct kiwi_batch kiwi_batch;

/**
 * `copies` (>= 1) independent copies of the discrete `sys`, all at x = 0.
 * @param[out] out receives the new handle, or NULL on failure
 * @param sys the discrete system (copied)
 * @param copies number of copies, >= 1
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_batch_create(kiwi_batch **out, const kiwi_lti *sys,
                                  size_t copies, kiwi_error *err);

/**
 * Releases a batch. NULL is a no-op.
 * @param batch the batch (NULL: nothing)
 */
KIWI_EXPORT void kiwi_batch_free(kiwi_batch *batch);

/**
 * Sets every state to zero. NULL: no-op.
 * @param batch the batch
 */
KIWI_EXPORT void kiwi_batch_reset(kiwi_batch *batch);

/**
 * One step of every copy. u holds m x copies values, u[j * copies + c]
 * the input j of copy c; y (may be NULL) receives p x copies values laid
 * out the same way. No allocation, no checks.
 * @param batch the batch
 * @param u inputs, m x copies, u[j * copies + c] input j of copy c
 * @param[out] y receives the outputs, p x copies laid out the same way (may be
 * NULL)
 */
KIWI_EXPORT void kiwi_batch_step(kiwi_batch *batch, const double *u, double *y);

/** The states, n x copies values: x[i * copies + c] is state i of copy c.
 * The pointer stays valid, and shows the states after each step, until
 * the batch is freed; writes through it set the states. NULL for NULL.
 * @param batch the batch
 * @return the states, n x copies (x[i * copies + c]); NULL for NULL
 */
KIWI_EXPORT double *kiwi_batch_states(kiwi_batch *batch);

/**
 * Number of copies; 0 for NULL.
 * @param batch the batch
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_batch_copy_count(const kiwi_batch *batch);

/** The state of one copy (n values into x, capacity doubles; x NULL with
 * capacity 0 returns n).
 * @param batch the batch
 * @param copy which copy (0-based)
 * @param[out] x receives the copy's n states
 * @param capacity doubles x holds (x NULL with 0: returns n)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_batch_get_state(const kiwi_batch *batch, size_t copy,
                                     double *x, size_t capacity,
                                     kiwi_error *err);

/**
 * Sets the state of one copy to x (count >= n values, finite).
 * @param batch the batch
 * @param copy which copy (0-based)
 * @param x the new state, n finite values
 * @param count values in x (>= n)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_batch_set_state(kiwi_batch *batch, size_t copy,
                                     const double *x, size_t count,
                                     kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_BATCH_H */
