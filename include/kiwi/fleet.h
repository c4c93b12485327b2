/**
 * @file
 * libkiwidrive: many independent robots, each with its own parameters, in
 * one CVODE system. Each robot is a Kiwi (kiwi_model_create's 9 states, 3
 * inputs, 12 outputs) or any layout of N_r wheels (kiwi/layout.h: 6 + N_r
 * states, N_r inputs, 3 N_r + 3 outputs), in any mix. The Jacobian is block
 * diagonal, so it is given to CVODE as a sparse (CSR) matrix and factored
 * by SuiteSparse KLU: the cost grows linearly with the robots, where a
 * dense solver grows as their cube.
 *
 * Layout: robot r's states, inputs and outputs follow those of robots 0 to
 * r - 1 in the fleet's vectors (kiwi_fleet_offsets gives where they
 * start). A fleet of Kiwis has robot r's 9 states at [9 r, 9 r + 9), its 3
 * inputs at [3 r, 3 r + 3), its 12 outputs at [12 r, 12 r + 12).
 *
 * Thread safety: a fleet is read-only after creation; simulations of one
 * fleet may run on several threads at once.
 */
#ifndef KIWI_FLEET_H
#define KIWI_FLEET_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/params.h"
#include "kiwi/simulate.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** Many robots in one CVODE system (opaque; kiwi_fleet_create /
 * kiwi_fleet_free). */
typedef struct kiwi_fleet kiwi_fleet;

/** The linear solver of the fleet's Newton iterations. */
typedef enum kiwi_fleet_solver {
  KIWI_FLEET_KLU = 0,  /**< sparse CSR Jacobian, SuiteSparse KLU (default) */
  KIWI_FLEET_DENSE = 1 /**< dense Jacobian and LU: for comparison, small N */
} kiwi_fleet_solver;

/** The fleet's effects and solver (KIWI_FLEET_OPTIONS_INIT). */
typedef struct kiwi_fleet_options {
  unsigned version;         /**< KIWI_FLEET_OPTIONS_VERSION */
  kiwi_fleet_solver solver; /**< default KIWI_FLEET_KLU */
} kiwi_fleet_options;

/** The current version of kiwi_fleet_options (its `version` field). */
#define KIWI_FLEET_OPTIONS_VERSION 1u
/** Initialiser of kiwi_fleet_options: the current version and its defaults. */
#define KIWI_FLEET_OPTIONS_INIT                                                \
  { KIWI_FLEET_OPTIONS_VERSION, KIWI_FLEET_KLU }

/** Fills *options with the defaults of that version of the struct (1 to
 * KIWI_FLEET_OPTIONS_VERSION). KIWI_EARG for NULL or an unknown version.
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_fleet_options_init(kiwi_fleet_options *options,
                                        unsigned version);

/** A fleet of `robots` >= 1 robots; params[r] (none NULL) is robot r's: a
 * Kiwi file or any layout (kiwi/layout.h), in any mix. The parameters are
 * read now and not kept.
 * @param[out] out receives the new handle, or NULL on failure
 * @param params one parameter set a robot (copied)
 * @param robots number of robots, >= 1
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_fleet_create(kiwi_fleet **out,
                                  const kiwi_params *const *params,
                                  size_t robots, kiwi_error *err);

/**
 * Releases a fleet. NULL is a no-op.
 * @param fleet the fleet (NULL: nothing)
 */
KIWI_EXPORT void kiwi_fleet_free(kiwi_fleet *fleet);

/**
 * Number of robots of the fleet.
 * @param fleet the fleet
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_fleet_robot_count(const kiwi_fleet *fleet);

/** Entries of the fleet's sparse Jacobian: the nonzeros of every robot's A
 * and the whole diagonal.
 * @param fleet the fleet
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_fleet_nonzero_count(const kiwi_fleet *fleet);

/**
 * Where robot `robot`'s signals start in the fleet's vectors: offsets[0]
 * its first state, offsets[1] its first input, offsets[2] its first
 * output. robot = kiwi_fleet_robot_count(fleet) gives the fleet's totals
 * (states, inputs, outputs).
 * @param fleet the fleet
 * @param robot 0-based, or the robot count for the totals
 * @param[out] offsets receives the state, input and output offsets
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or KIWI_EARG (NULL, robot beyond the count)
 */
KIWI_EXPORT int kiwi_fleet_offsets(const kiwi_fleet *fleet, size_t robot,
                                   size_t offsets[3], kiwi_error *err);

/**
 * Simulates the fleet as kiwi_lti_simulate does one system: from x(t[0]) = x0
 * (the fleet's S states; NULL: all at rest), input of its I values
 * (kiwi/simulate.h), outputs y (count x P) and states x (count x S, may be
 * NULL) at the `count` times t, S, I and P the totals of
 * kiwi_fleet_offsets (9 N, 3 N and 12 N for N Kiwis); y_capacity and
 * x_capacity count doubles, y NULL with y_capacity 0 returns count x P (a
 * size query). options NULL: KLU; sim NULL: the default tolerances.
 * KIWI_FLEET_DENSE refuses more than 18000 states (2000 Kiwis: an 18000 x
 * 18000 matrix is 2.6 GB).
 * @param fleet the fleet
 * @param options the fleet's effects (NULL: the defaults)
 * @param x0 initial states, S of them (NULL: all at rest)
 * @param input the voltages, I of them (NULL: zero)
 * @param t the output times, s, count of them, non-decreasing
 * @param count number of output times
 * @param sim integrator options (NULL: the defaults)
 * @param[out] y receives the outputs, count x P
 * @param y_capacity doubles y holds (y NULL with 0: a size query)
 * @param[out] x receives the states, count x S (may be NULL)
 * @param x_capacity doubles x holds (0 with x NULL: no states wanted)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_fleet_simulate(const kiwi_fleet *fleet,
                                    const kiwi_fleet_options *options,
                                    const double *x0, const kiwi_input *input,
                                    const double *t, size_t count,
                                    const kiwi_sim_options *sim, double *y,
                                    size_t y_capacity, double *x,
                                    size_t x_capacity, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_FLEET_H */
