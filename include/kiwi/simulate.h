/**
 * @file
 * libkiwidrive: continuous simulation of an LTI system with SUNDIALS CVODE
 * (BDF, Newton iteration, dense linear solver with the exact Jacobian A):
 *     x' = A x + B u(t),  y = C x + D u(t),
 * with inputs given as constants, tables (held or linearly interpolated
 * between samples) or a C callback, and output on the caller's time grid.
 * Input discontinuities (table times, and the jump times a callback
 * declares) are stopping points: CVODE is stopped and restarted there, so
 * a jump is never smeared over a step. No SUNDIALS type appears here.
 *
 * Thread safety: every call creates and frees its own CVODE context.
 */
#ifndef KIWI_SIMULATE_H
#define KIWI_SIMULATE_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/grid.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** The input u(t) (m values) at time t (s) into u. Returns 0 on success,
 * > 0 for a recoverable failure (CVODE retries with a smaller step), < 0
 * to stop the simulation (KIWI_ESTOPPED, "the input callback asked to
 * stop"). A value that is not finite gives KIWI_EARG. */
typedef int (*kiwi_input_fn)(double t, double *u, void *user_data);

/** What kind of input signal a kiwi_input describes. */
typedef enum kiwi_input_kind {
  KIWI_INPUT_CONSTANT = 0, /**< values: m values, for all t */
  KIWI_INPUT_HOLD = 1,     /**< table held from each time to the next */
  KIWI_INPUT_LINEAR = 2,   /**< table interpolated linearly between times */
  KIWI_INPUT_CALLBACK = 3  /**< callback(t, u, user_data) */
} kiwi_input_kind;

/**
 * An input signal. A table is `count` rows: times[k] (s, strictly
 * increasing) and values[k * m .. k * m + m). Before times[0] the first
 * row applies, after the last time the last row (held). A held table jumps
 * at each time and takes the new value there (right-continuous). For a
 * callback, `breaks` lists the `break_count` times (increasing) where the
 * input jumps, so that the integrator stops there.
 */
typedef struct kiwi_input {
  unsigned version;       /**< KIWI_INPUT_VERSION */
  kiwi_input_kind kind;   /**< constant, table or callback */
  const double *values;   /**< constant: m values; table: count x m */
  const double *times;    /**< table: count times in s */
  size_t count;           /**< table rows */
  kiwi_input_fn callback; /**< callback: u(t) */
  void *user_data;        /**< callback: passed to it unchanged */
  const double *breaks;   /**< callback: jump times in s, may be NULL */
  size_t break_count;     /**< callback: entries of breaks */
} kiwi_input;

/** The current version of kiwi_input (its `version` field). */
#define KIWI_INPUT_VERSION 1u
/** An empty input (constant, no values): set kind and the fields it uses. */
#define KIWI_INPUT_INIT                                                        \
  {                                                                            \
    KIWI_INPUT_VERSION, KIWI_INPUT_CONSTANT, NULL, NULL, 0, NULL, NULL, NULL,  \
        0                                                                      \
  }

/**
 * The three kinds of input, filled in one expression (static inline, so
 * that they build the struct of the caller's header version):
 *   kiwi_input_constant(u)                  u for all t (m values)
 *   kiwi_input_table(KIWI_INPUT_HOLD, times, values, count)  a table
 *   kiwi_input_callback(fn, user_data, breaks, break_count)
 */
static inline kiwi_input kiwi_input_constant(const double *values) {
  kiwi_input input = KIWI_INPUT_INIT;
  input.values = values;
  return input;
}

static inline kiwi_input kiwi_input_table(kiwi_input_kind kind,
                                          const double *times,
                                          const double *values, size_t count) {
  kiwi_input input = KIWI_INPUT_INIT;
  input.kind = kind;
  input.times = times;
  input.values = values;
  input.count = count;
  return input;
}

static inline kiwi_input kiwi_input_callback(kiwi_input_fn callback,
                                             void *user_data,
                                             const double *breaks,
                                             size_t break_count) {
  kiwi_input input = KIWI_INPUT_INIT;
  input.kind = KIWI_INPUT_CALLBACK;
  input.callback = callback;
  input.user_data = user_data;
  input.breaks = breaks;
  input.break_count = break_count;
  return input;
}

/** Fills *input with KIWI_INPUT_INIT for that version of the struct (1 to
 * KIWI_INPUT_VERSION). KIWI_EARG for NULL or an unknown version.
 * @param[out] input filled with the defaults (zero input)
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_input_init(kiwi_input *input, unsigned version);

/** CVODE's tolerances and limits (KIWI_SIM_OPTIONS_INIT). */
typedef struct kiwi_sim_options {
  unsigned version; /**< KIWI_SIM_OPTIONS_VERSION */
  double rtol;      /**< relative tolerance, > 0; default 1e-9 */
  double atol;    /**< absolute tolerance on every state, > 0; default 1e-12 */
  long max_steps; /**< CVODE steps between two outputs; default 100000 */
} kiwi_sim_options;

/** The current version of kiwi_sim_options (its `version` field). */
#define KIWI_SIM_OPTIONS_VERSION 1u
/** Initialiser of kiwi_sim_options: the current version and its defaults. */
#define KIWI_SIM_OPTIONS_INIT                                                  \
  { KIWI_SIM_OPTIONS_VERSION, 1e-9, 1e-12, 100000 }

/** Fills *options with the defaults of that version of the struct (1 to
 * KIWI_SIM_OPTIONS_VERSION). KIWI_EARG for NULL or an unknown version.
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_sim_options_init(kiwi_sim_options *options,
                                      unsigned version);

/**
 * Simulates the continuous `sys` from x(t[0]) = x0 (n values; NULL: zero)
 * and writes y(t[k]) (row k of y, p values) for the `count` times t
 * (strictly increasing, finite), and the states x(t[k]) into x (count x n,
 * may be NULL). y_capacity and x_capacity count doubles: at least count p
 * and count n; y NULL with y_capacity 0 returns count p (a size query).
 * options NULL: the defaults. CVODE failures give
 * KIWI_ENUMERIC with CVODE's flag name ("CV_TOO_MUCH_WORK at t = ..."),
 * and so do a solution that overflows ("overflow") and an integrator that
 * cannot take a step because the derivative weighted by the tolerances
 * overflows ("stalled"). On failure the rows for the times before the
 * failure are written and the rest of y and x are left as they were.
 * @param sys the continuous system
 * @param x0 initial state, n values (NULL: zero)
 * @param input the input signal (NULL: zero)
 * @param t the output times, s, count of them, non-decreasing
 * @param count number of output times
 * @param options tolerances and limits (NULL: the defaults)
 * @param[out] y receives the outputs at each time, count x p row-major
 * @param y_capacity doubles y holds (y NULL with 0: a size query)
 * @param[out] x receives the states at each time, count x n (may be NULL)
 * @param x_capacity doubles x holds (0 with x NULL: no states wanted)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_simulate(const kiwi_lti *sys, const double *x0,
                                  const kiwi_input *input, const double *t,
                                  size_t count, const kiwi_sim_options *options,
                                  double *y, size_t y_capacity, double *x,
                                  size_t x_capacity, kiwi_error *err);

/**
 * Step responses, one input at a time: u_j = 1 from t = 0, the other
 * inputs 0, x(0) = 0, on the grid of kiwi_grid_count(0, t_end, dt).
 * y receives m x p x steps values indexed [input][output][time]; capacity
 * is its size in doubles; *steps (may be NULL) the number of times, also
 * when y is too small. y NULL with capacity 0 returns m p steps (a size
 * query).
 *
 * Which solver runs: options NULL gives the exact samples, from the
 * zero-order-hold model at dt (kiwi_lti_c2d) run as a recursion: the
 * input is constant over every interval of the grid, so that model is
 * exact there, to rounding (1e-13 relative over 1e5 steps of the Kiwi
 * model). Options given select CVODE (kiwi_lti_simulate) with their
 * tolerances, for a cross-check of the integrator. A response that leaves
 * double precision gives KIWI_ENUMERIC naming the step.
 * @param sys the continuous system
 * @param t_end last time, s (> 0)
 * @param dt output step, s (> 0)
 * @param options tolerances (NULL: the defaults)
 * @param[out] y receives m x p x steps values, [input][output][time]
 * @param capacity doubles y holds (y NULL with 0: a size query)
 * @param[out] steps receives the number of time samples
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_step_response(const kiwi_lti *sys, double t_end,
                                       double dt,
                                       const kiwi_sim_options *options,
                                       double *y, size_t capacity,
                                       size_t *steps, kiwi_error *err);

/**
 * Impulse responses, the same way: for input j, the free response from
 * x(0) = B e_j with u = 0, which is the response to u_j = delta(t) exactly
 * when D = 0 (a D term would add D e_j delta(t) at t = 0, which no sample
 * can hold: it is left out). Options NULL: exact, x(t_k) = e^(A k dt) B
 * e_j by the same recursion; given: CVODE.
 * @param sys the continuous system
 * @param t_end last time, s (> 0)
 * @param dt output step, s (> 0)
 * @param options tolerances (NULL: the defaults)
 * @param[out] y receives m x p x steps values, [input][output][time]
 * @param capacity doubles y holds (y NULL with 0: a size query)
 * @param[out] steps receives the number of time samples
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_impulse_response(const kiwi_lti *sys, double t_end,
                                          double dt,
                                          const kiwi_sim_options *options,
                                          double *y, size_t capacity,
                                          size_t *steps, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_SIMULATE_H */
