/**
 * @file
 * libkiwidrive: general omnidirectional layouts: N = 3 to 8 omni or
 * mecanum wheels at any place and angle (docs/model.md section 9).
 *
 * A parameter set describes one of two things. The paper's Kiwi (a file
 * without `wheels`): three omni wheels at l from the centre, wheel 1 at
 * +beta, wheel 2 at 180 deg, wheel 3 at -beta, each driving clockwise.
 * Or a general layout (`wheels` = N): wheel i's contact point (x_i, y_i)
 * in the body frame (m), the direction drive_i in which it pushes the body
 * when its motor turns forward (rad, counter-clockwise from x), its roller
 * angle gamma_i (rad: 0 for an omni wheel, +-pi/4 for mecanum), its radius
 * r_i (m), gear gear_i and motor. Every function here takes both; the Kiwi
 * is the three-wheel case with x_i, y_i, drive_i from l and beta.
 *
 * Vectors: wheel speeds w (N values, rad/s, positive when the motor turns
 * forward); body velocity b = (v_xi, v_eta, omega) in the body frame
 * (m/s, m/s, rad/s). The wheel-speed matrix H (N x 3, row-major) gives
 * w = H b: row i is (1 / r_i) (d_i + tan(gamma_i) d_i^perp) . (v + omega
 * k x p_i) written out, with d_i the driving direction and p_i the contact
 * point (Lynch and Park, Modern Robotics, eq. 13.10). For the Kiwi, H is
 * kiwi_kinematics_jacobian's J.
 *
 * Thread safety: pure functions of their arguments.
 */
#ifndef KIWI_LAYOUT_H
#define KIWI_LAYOUT_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/params.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** The most wheels a layout has. */
#define KIWI_LAYOUT_MAX_WHEELS 8

/** One wheel of a layout, in the body frame. */
typedef struct kiwi_wheel {
  double x;     /**< contact point along the body's x axis, m */
  double y;     /**< contact point along the body's y axis, m */
  double drive; /**< driving direction, rad, counter-clockwise from x */
  double gamma; /**< roller angle, rad (0: omni wheel) */
  double r;     /**< radius, m */
  double gear;  /**< wheel speed / motor speed (n_1 n_2 unless gear_i) */
} kiwi_wheel;

/**
 * The number of wheels: 3 for the Kiwi, N for a layout.
 * @param params the robot's parameters
 * @return 3 to KIWI_LAYOUT_MAX_WHEELS, or 0 when params is NULL
 */
KIWI_EXPORT size_t kiwi_layout_wheel_count(const kiwi_params *params);

/**
 * Wheel `index` (0-based) of the layout.
 * @param params the robot's parameters
 * @param index the wheel, < kiwi_layout_wheel_count(params)
 * @param[out] wheel receives its geometry and gear
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or KIWI_EARG (NULL, index out of range)
 */
KIWI_EXPORT int kiwi_layout_wheel(const kiwi_params *params, size_t index,
                                  kiwi_wheel *wheel, kiwi_error *err);

/**
 * The wheel-speed matrix H, w = H b (N x 3, row-major; 1/m in columns 1-2,
 * dimensionless in column 3). Entries that are exactly zero for a
 * symmetric layout (angles that are multiples of 45 deg) are exactly zero.
 * @param params the robot's parameters
 * @param[out] H receives N x 3 values
 * @param capacity room in H, values (>= 3 N)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; KIWI_EARG (NULL, too little room); KIWI_EPARAM for a
 * layout that cannot drive the body in every direction (H of rank < 3),
 * naming the body velocity it cannot produce
 */
KIWI_EXPORT int kiwi_layout_jacobian(const kiwi_params *params, double *H,
                                     size_t capacity, kiwi_error *err);

/**
 * Wheel speeds for a body velocity: w = H b.
 * @param params the robot's parameters
 * @param body b = (v_xi, v_eta, omega), m/s, m/s, rad/s
 * @param[out] wheels receives N wheel speeds, rad/s
 * @param count room in wheels (>= N)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or as kiwi_layout_jacobian
 */
KIWI_EXPORT int kiwi_layout_body_to_wheels(const kiwi_params *params,
                                           const double body[3], double *wheels,
                                           size_t count, kiwi_error *err);

/**
 * The body velocity that best explains N measured wheel speeds, in the
 * least-squares sense (LAPACK dgels on H; exact for N = 3 and for speeds
 * that a rigid body gives), as ros2_controllers' omni_wheel_drive_controller
 * computes its odometry.
 * @param params the robot's parameters
 * @param wheels N wheel speeds, rad/s
 * @param count N, the number of wheel speeds (must equal the layout's)
 * @param[out] body receives (v_xi, v_eta, omega), m/s, m/s, rad/s
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; KIWI_EARG (NULL, a count that is not the layout's, a
 * speed that is not finite); or as kiwi_layout_jacobian
 */
KIWI_EXPORT int kiwi_layout_wheels_to_body(const kiwi_params *params,
                                           const double *wheels, size_t count,
                                           double body[3], kiwi_error *err);

/**
 * The linear model of any layout (docs/model.md section 9): 6 + N states
 * (the body displacement q_xi, q_eta (m), q_phi (rad), its velocity v_xi,
 * v_eta (m/s), omega (rad/s), the motor currents i_1..i_N (A)), N inputs
 * (motor voltages u_i, V) and 3 N + 3 outputs (wheel angles phi_i, rad,
 * wheel speeds dphi_i, rad/s, currents i_i, A, then v_xi, v_eta, omega).
 * From Lagrange's equations with the body's kinetic energy
 * M_b = diag(m_r, m_r, m_r R_r^2 / 2) and each wheel's driving block:
 *     (M_b + H^T diag(Theta_i / n_i) H) b' = H^T diag(kt_i / n_i) i
 *                                           - H^T diag(B_i / n_i) H b
 *     L_i i_i' = u_i - R_i i_i - (ke_i / n_i) (H b)_i.
 * For the Kiwi this is the same input-output system as kiwi_model_create's
 * 9-state model, whose state is T x with T = blkdiag(H, H, I).
 * @param[out] out receives the model, or NULL on failure
 * @param params the robot's parameters
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; KIWI_EPARAM (a wheel without a motor value, a layout of
 * rank < 3); KIWI_ESINGULAR (an inertia too ill-conditioned); KIWI_ENOMEM
 */
KIWI_EXPORT int kiwi_layout_model(kiwi_lti **out, const kiwi_params *params,
                                  kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_LAYOUT_H */
