/**
 * @file
 * libkiwidrive: a live simulation, the paper's "continuous simulation on
 * which the user changes the inputs while it runs": one object that a
 * producer thread feeds with inputs and commands while a consumer thread
 * advances it and reads its state.
 *
 * Concurrency: every function below may be called from any thread at any
 * time, including while another thread is inside kiwi_live_advance, except
 * kiwi_live_free, which must come after every other call has returned.
 * Two kiwi_live_advance calls at once are safe but run one after the
 * other. Inputs, pause, resume and reset take effect at the start of the
 * next advance (or of the one under way, if it has not started
 * integrating); kiwi_live_read returns the state at the end of the last
 * finished advance, never a half-updated one.
 *
 * Internally: CVODE (BDF, dense) integrates continuously across advances;
 * a new input or a reset restarts it (CVodeReInit) at the current time, so
 * an input jump is never smeared over a step.
 */
#ifndef KIWI_LIVE_H
#define KIWI_LIVE_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/extended.h"
#include "kiwi/lti.h"
#include "kiwi/simulate.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** A live simulation on its own thread (opaque; kiwi_live_create /
 * kiwi_live_free). */
typedef struct kiwi_live kiwi_live;

/** A live simulation of the continuous `sys` (copied), at rest at t = 0 s
 * with zero inputs. sim NULL: the default tolerances.
 * @param[out] out receives the new handle, or NULL on failure
 * @param sys the continuous system (copied)
 * @param sim integrator options (NULL: the defaults)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_live_create(kiwi_live **out, const kiwi_lti *sys,
                                 const kiwi_sim_options *sim, kiwi_error *err);

/** The same for the extended model of a robot (kiwi/extended.h): 12
 * states, 3 inputs, 15 outputs (the last three the pose). ext NULL: every
 * effect off.
 * @param[out] out receives the new handle, or NULL on failure
 * @param params the robot's parameters (not modified)
 * @param ext the extended model's effects (NULL: every one off)
 * @param sim integrator options (NULL: the defaults)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_live_create_extended(kiwi_live **out,
                                          const kiwi_params *params,
                                          const kiwi_extended_options *ext,
                                          const kiwi_sim_options *sim,
                                          kiwi_error *err);

/**
 * Stops the simulation and releases it. NULL is a no-op.
 * @param live the live simulation (NULL: nothing)
 */
KIWI_EXPORT void kiwi_live_free(kiwi_live *live);

/**
 * Sizes: states n, inputs m, outputs p.
 * @param live the live simulation
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_live_state_count(const kiwi_live *live);
/**
 * Number of inputs of the live.
 * @param live the live simulation
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_live_input_count(const kiwi_live *live);
/**
 * Number of outputs of the live.
 * @param live the live simulation
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_live_output_count(const kiwi_live *live);

/** The input from now on: m finite values (V for the Kiwi model).
 * KIWI_ECOUNT when m is not the system's number of inputs.
 * @param live the live simulation
 * @param u the new inputs, held from now on
 * @param m values in u (the system's inputs)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_live_set_input(kiwi_live *live, const double *u, size_t m,
                                    kiwi_error *err);

/** Advances the simulated time by dt >= 0 s (finite). While paused it
 * returns at once and the time stays. An advance below the clock's
 * resolution (a few ulps of t) or below KIWI_LTI_MIN_TS moves the time and
 * leaves the state, which could not change by more than rounding. CVODE
 * failures (an input the model cannot integrate, 1e308 V say): KIWI_ENUMERIC
 * with CVODE's flag name; the simulation then goes back to its last good state
 * and to the last input that integrated (unless a newer one was set meanwhile),
 * and the next advance goes on from there.
 * @param live the live simulation
 * @param dt how far to advance, s (>= 0)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_live_advance(kiwi_live *live, double dt, kiwi_error *err);

/**
 * The time (s) and, where the pointers are not NULL, the states (x, at
 * least n values) and outputs (y, at least p values) at the end of the
 * last advance. Capacities are in doubles.
 * @param live the live simulation
 * @param[out] t receives the simulated time, s (may be NULL)
 * @param[out] x receives the state (may be NULL)
 * @param x_capacity doubles x holds (n)
 * @param[out] y receives the outputs (may be NULL)
 * @param y_capacity doubles y holds (p)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_live_read(kiwi_live *live, double *t, double *x,
                               size_t x_capacity, double *y, size_t y_capacity,
                               kiwi_error *err);

/**
 * Stops the simulated clock: advances do nothing until resumed.
 * @param live the live simulation
 */
KIWI_EXPORT void kiwi_live_pause(kiwi_live *live);
/**
 * Resumes a paused simulation: simulated time advances again.
 * @param live the live simulation
 */
KIWI_EXPORT void kiwi_live_resume(kiwi_live *live);
/**
 * Nonzero while paused.
 * @param live the live simulation
 * @return 1 if paused, 0 if running (or live is NULL)
 */
KIWI_EXPORT int kiwi_live_paused(kiwi_live *live);

/**
 * The state from now on, at the current time: n finite values (for the
 * extended model the 9 drivetrain states, then the pose x, y in m and
 * phi_z in rad: a start anywhere on the floor). Readers see it, and the
 * outputs it gives, at once; the next advance integrates from it.
 * KIWI_ECOUNT when n is not the number of states.
 * @param live the live simulation
 * @param x the new state, n finite values
 * @param n values in x
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_live_set_state(kiwi_live *live, const double *x, size_t n,
                                    kiwi_error *err);

/**
 * Back to rest at t = 0 with zero inputs (the pause state is kept).
 * @param live the live simulation
 */
KIWI_EXPORT void kiwi_live_reset(kiwi_live *live);

KIWI_END_DECLS

#endif /* KIWI_LIVE_H */
