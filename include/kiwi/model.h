/**
 * @file
 * libkiwidrive: the drivetrain model of Raj & Czmerk (docs/model.md
 * sections 3-5): the Lagrangian mass matrix, the DC-motor driving blocks
 * and the 9-state, 3-input, 12-output state-space model.
 *
 *   x = (phi_1 phi_2 phi_3 | phi_1' phi_2' phi_3' | i_1 i_2 i_3)
 *        rad                  rad/s                  A
 *   u = (u_1 u_2 u_3)                                V
 *   y = (x | xi' eta' omega)                         ..., m/s, m/s, rad/s
 *
 * Thread safety: pure functions of a const kiwi_params.
 */
#ifndef KIWI_MODEL_H
#define KIWI_MODEL_H

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/params.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** Sizes of the Kiwi model. */
#define KIWI_MODEL_STATES 9
/** Inputs of the Kiwi model: the three motor voltages. */
#define KIWI_MODEL_INPUTS 3
/** Outputs of the Kiwi model: its 9 states, then the body velocity. */
#define KIWI_MODEL_OUTPUTS 12

/** Indices of the model's states (into x) and outputs (into y), so that
 * code says y[KIWI_MODEL_OUTPUT_V_XI] instead of y[9]. kiwi_lti_index
 * finds the same by name ("v_xi") on any system. */
typedef enum kiwi_model_state {
  KIWI_MODEL_STATE_PHI_1 = 0, /**< wheel angles, rad */
  KIWI_MODEL_STATE_PHI_2 = 1,
  KIWI_MODEL_STATE_PHI_3 = 2,
  KIWI_MODEL_STATE_DPHI_1 = 3, /**< wheel speeds, rad/s */
  KIWI_MODEL_STATE_DPHI_2 = 4,
  KIWI_MODEL_STATE_DPHI_3 = 5,
  KIWI_MODEL_STATE_I_1 = 6, /**< motor currents, A */
  KIWI_MODEL_STATE_I_2 = 7,
  KIWI_MODEL_STATE_I_3 = 8
} kiwi_model_state;

/** Indices of the Kiwi model's inputs (the motor voltages, V). */
typedef enum kiwi_model_input {
  KIWI_MODEL_INPUT_U_1 = 0, /**< motor voltages, V */
  KIWI_MODEL_INPUT_U_2 = 1,
  KIWI_MODEL_INPUT_U_3 = 2
} kiwi_model_input;

/** Indices of the Kiwi model's outputs. */
typedef enum kiwi_model_output {
  KIWI_MODEL_OUTPUT_PHI_1 = 0, /**< the nine states, in their order */
  KIWI_MODEL_OUTPUT_PHI_2 = 1,
  KIWI_MODEL_OUTPUT_PHI_3 = 2,
  KIWI_MODEL_OUTPUT_DPHI_1 = 3,
  KIWI_MODEL_OUTPUT_DPHI_2 = 4,
  KIWI_MODEL_OUTPUT_DPHI_3 = 5,
  KIWI_MODEL_OUTPUT_I_1 = 6,
  KIWI_MODEL_OUTPUT_I_2 = 7,
  KIWI_MODEL_OUTPUT_I_3 = 8,
  KIWI_MODEL_OUTPUT_V_XI = 9,   /**< body-frame velocity along xi, m/s */
  KIWI_MODEL_OUTPUT_V_ETA = 10, /**< body-frame velocity along eta, m/s */
  KIWI_MODEL_OUTPUT_OMEGA = 11  /**< yaw rate, rad/s */
} kiwi_model_output;

/**
 * Mass matrix M = T4^T diag(m_r, m_r, m_r R_r^2 / 2) T4 (kg*m^2, 3x3,
 * row-major): the body's kinetic energy is 1/2 w^T M w for wheel speeds w.
 * Symmetric positive definite; independent of phi_z.
 * @param params the robot's parameters (not modified)
 * @param[out] M receives the 3 x 3 mass matrix, row-major (kg, kg m, kg m^2)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_model_mass_matrix(const kiwi_params *params, double M[9],
                                       kiwi_error *err);

/**
 * The continuous state-space model (ts = 0) with named states, inputs and
 * outputs (and their units). The caller frees *out with kiwi_model_free()
 * (or kiwi_lti_free(): the model is a kiwi_lti like any other).
 * Fails with KIWI_ENOMEM; KIWI_ESINGULAR for a nearly singular layout:
 * the driving-block inertia Theta + n M grows like 1/beta^2 as beta -> 0,
 * and once its reciprocal condition number is below 1e-10 (beta below
 * about 1.6e-5 rad for the Ethon) A could not keep 6 digits, so no model
 * is made; KIWI_ENUMERIC when an entry overflows (L_i near the smallest
 * double, say). beta near 90 deg is well conditioned and accepted.
 * For a general layout (a parameter set with `wheels`) this is
 * kiwi_layout_model's (6 + N)-state model (kiwi/layout.h).
 * @param[out] out receives the 9-state model, or a layout's (NULL on
 * failure); free it with kiwi_model_free
 * @param params the robot's parameters (not modified)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_model_create(kiwi_lti **out, const kiwi_params *params,
                                  kiwi_error *err);

/**
 * Frees a model from kiwi_model_create; NULL is a no-op.
 * @param model the model (NULL: nothing)
 */
KIWI_EXPORT void kiwi_model_free(kiwi_lti *model);

KIWI_END_DECLS

#endif /* KIWI_MODEL_H */
