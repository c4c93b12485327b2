/**
 * @file
 * libkiwidrive: the extended (nonlinear) simulation of a Kiwi robot, with
 * what the paper leaves for later work:
 *
 *   - the global pose (x, y, phi_z), integrated through T_robot(phi_z):
 *         [x' y' phi_z']^T = blkdiag(R_G(phi_z), 1) T4 phi',
 *     always on: it is where the robot actually goes;
 *   - saturation: every motor voltage clipped to [-V_supply, V_supply];
 *   - Coulomb friction at each wheel, smoothed so that CVODE stays
 *     efficient, with an optional Stribeck peak:
 *         tau_i(w) = (Tc_i + (Ts_i - Tc_i) exp(-(w / w_stribeck)^2))
 *                    tanh(w / w_coulomb),
 *     opposing the wheel speed w = phi_i' beside the viscous B_i phi_i'
 *     (Ts_i = 0: no Stribeck term, tau_i = Tc_i tanh(w / w_coulomb));
 *   - the floor (options version 2): rolling resistance crr N_i r
 *     tanh(w_i / w_coulomb) at each wheel, and the passive rollers'
 *     friction as the wheel is dragged along its shaft at s_i = n_i . v,
 *     mu_roller N_i tanh(s_i / v_roller) + b_roller s_i along -n_i, N_i
 *     the normal loads from the mass and the centre of mass (x_com,
 *     y_com); the pose then moves (1 - slip_xi, 1 - slip_eta, 1 -
 *     slip_omega) of the kinematic body velocity (docs/model.md section 8).
 *
 * The values come from the optional parameters V_supply, Tc_i, Ts_i,
 * w_stribeck, w_coulomb and the floor's crr, mu_roller, v_roller,
 * b_roller, x_com, y_com and slip_* (kiwi/params.h); each effect is
 * switched on by the caller. With every effect off the states and outputs
 * are those of kiwi_lti_simulate on kiwi_model_create's model.
 *
 * States: the 9 of the linear model, then x (m), y (m), phi_z (rad).
 * Outputs: the 12 of the linear model, then x, y, phi_z.
 *
 * A general layout of N wheels (kiwi/layout.h) has the same effects but
 * the floor's (whose normal loads are the Kiwi's three): states the 6 + N
 * of kiwi_layout_model, then x, y, phi_z (9 + N in all); outputs its 3 N +
 * 3, then x, y, phi_z (3 N + 6); a wheel's friction torque enters as
 * -Mt^-1 H^T tau (docs/model.md section 9). The constants below and the
 * index enum are the Kiwi's.
 *
 * Thread safety: every call creates and frees its own CVODE context.
 */
#ifndef KIWI_EXTENDED_H
#define KIWI_EXTENDED_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/params.h"
#include "kiwi/simulate.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** States of the extended model: the 9 linear ones, then x, y (m) and phi_z
 * (rad). */
#define KIWI_EXTENDED_STATES 12u
/** Outputs of the extended model: the 12 of the linear one, then x, y (m) and
 * phi_z (rad). */
#define KIWI_EXTENDED_OUTPUTS 15u

/** The pose after the model's states and outputs (kiwi/model.h names the
 * first 9 and 12). */
typedef enum kiwi_extended_index {
  KIWI_EXTENDED_STATE_X = 9,      /**< global x, m */
  KIWI_EXTENDED_STATE_Y = 10,     /**< global y, m */
  KIWI_EXTENDED_STATE_PHI_Z = 11, /**< heading, rad */
  KIWI_EXTENDED_OUTPUT_X = 12,
  KIWI_EXTENDED_OUTPUT_Y = 13,
  KIWI_EXTENDED_OUTPUT_PHI_Z = 14
} kiwi_extended_index;

/** The effects of the extended (nonlinear) model, each off by default
 * (KIWI_EXTENDED_OPTIONS_INIT). */
typedef struct kiwi_extended_options {
  unsigned version; /**< KIWI_EXTENDED_OPTIONS_VERSION */
  int saturation;   /**< nonzero: clip |u_i| to V_supply (which must be > 0) */
  int friction;     /**< nonzero: Coulomb (and Stribeck) friction */
  int floor;        /**< version 2: nonzero: the floor's loads and slip */
} kiwi_extended_options;

/** The current version of kiwi_extended_options (its `version` field). */
#define KIWI_EXTENDED_OPTIONS_VERSION 2u
/** Initialiser of kiwi_extended_options: the current version and its defaults.
 */
#define KIWI_EXTENDED_OPTIONS_INIT                                             \
  { KIWI_EXTENDED_OPTIONS_VERSION, 0, 0, 0 }

/** Fills *options with the defaults, every effect off, of that version of
 * the struct (1 to KIWI_EXTENDED_OPTIONS_VERSION). KIWI_EARG for NULL or
 * an unknown version.
 * @param[out] options filled with the defaults (every effect off)
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_extended_options_init(kiwi_extended_options *options,
                                           unsigned version);

/**
 * Simulates the robot of `params` from x(t[0]) = x0 (12 values: the 9
 * linear states, then the pose x, y in m and phi_z in rad; NULL: at rest
 * at the origin) with the input of kiwi/simulate.h, and writes y(t[k])
 * (row k of y, 15 values) for the `count` times t, and the states into x
 * (count x 12, may be NULL); y_capacity and x_capacity count doubles, y
 * NULL with y_capacity 0 returns count x 15 (a size query). ext NULL: every
 * effect off; sim NULL: the default tolerances. Saturation asked for with
 * V_supply = 0 is KIWI_EARG.
 * @param params the robot's parameters (not modified)
 * @param ext the extended model's effects (NULL: every one off)
 * @param x0 initial state, 12 values (NULL: rest at the origin)
 * @param input the input signal (NULL: zero)
 * @param t the output times, s, count of them, non-decreasing
 * @param count number of output times
 * @param sim integrator options (NULL: the defaults)
 * @param[out] y receives the outputs at each time, count x 15 row-major
 * @param y_capacity doubles y holds (y NULL with 0: a size query)
 * @param[out] x receives the states at each time, count x 12 (may be NULL)
 * @param x_capacity doubles x holds (0 with x NULL: no states wanted)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_extended_simulate(
    const kiwi_params *params, const kiwi_extended_options *ext,
    const double *x0, const kiwi_input *input, const double *t, size_t count,
    const kiwi_sim_options *sim, double *y, size_t y_capacity, double *x,
    size_t x_capacity, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_EXTENDED_H */
