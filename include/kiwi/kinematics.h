/**
 * @file
 * libkiwidrive: kinematics of the three-wheel omnidirectional drive
 * (docs/model.md section 2).
 *
 * Frames: F4 = robot frame {S; xi, eta, zeta}, origin at the centre of mass,
 * zeta up; F5 = global frame {O; x, y, z}; phi_z (rad) is the angle from x
 * to xi. Wheel i sits at angle theta_i in F4 (theta_1 = +beta,
 * theta_2 = pi, theta_3 = -beta) at distance l from S. A positive wheel speed
 * phi_ni' (rad/s, right-hand rule about the outward shaft axis) moves the
 * wheel centre clockwise about S.
 *
 * Vectors:
 *   wheel speeds  w = (phi_n1', phi_n2', phi_n3')         rad/s
 *   body velocity b = (xi', eta', omega)                   m/s, m/s, rad/s
 *   global velocity g = (x', y', phi_z')                   m/s, m/s, rad/s
 *
 * Matrices are 3x3, row-major, in caller-owned arrays of 9 doubles:
 *   J        w = J b          (wheel speeds from body velocity)
 *   T4       b = T4 w         (T4 = J^-1, the body-frame kinematics)
 *   T_robot  g = T_robot w    (T_robot = blkdiag(R_G(phi_z), 1) T4)
 *
 * The geometry (l, beta, r) comes from a kiwi_params handle, whose values
 * are always valid, so for a valid handle these functions only fail on
 * NULL arguments (KIWI_EARG).
 *
 * Thread safety: pure functions of their arguments.
 */
#ifndef KIWI_KINEMATICS_H
#define KIWI_KINEMATICS_H

#include "kiwi/export.h"
#include "kiwi/params.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/**
 * J (1/m in columns 1-2, dimensionless in column 3): w = J b.
 * @param params the robot's parameters (not modified)
 * @param[out] J receives the 3 x 3 wheel-speed-to-body-velocity Jacobian,
 * row-major
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_kinematics_jacobian(const kiwi_params *params, double J[9],
                                         kiwi_error *err);

/**
 * T4 = J^-1 in closed form (m in rows 1-2, dimensionless in row 3).
 * @param params the robot's parameters (not modified)
 * @param[out] T4 receives the 3 x 3 body-velocity-to-wheel-speed matrix,
 * row-major
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_kinematics_body(const kiwi_params *params, double T4[9],
                                     kiwi_error *err);

/**
 * T_robot(phi_z) of paper eq. 16; phi_z in rad.
 * @param params the robot's parameters (not modified)
 * @param phi_z heading of the robot in the world frame, rad
 * @param[out] T receives the 3 x 3 body-to-world rotation, row-major
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_kinematics_global(const kiwi_params *params, double phi_z,
                                       double T[9], kiwi_error *err);

/**
 * b = T4 w: body velocity (m/s, m/s, rad/s) from wheel speeds (rad/s).
 * @param params the robot's parameters (not modified)
 * @param wheels the wheel speeds, rad/s
 * @param[out] body receives the body velocity (xi', eta' m/s, omega rad/s)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_kinematics_wheels_to_body(const kiwi_params *params,
                                               const double wheels[3],
                                               double body[3], kiwi_error *err);

/**
 * w = J b: wheel speeds (rad/s) from body velocity (m/s, m/s, rad/s).
 * @param params the robot's parameters (not modified)
 * @param body the body velocity (xi', eta' m/s, omega rad/s)
 * @param[out] wheels receives the wheel speeds, rad/s
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_kinematics_body_to_wheels(const kiwi_params *params,
                                               const double body[3],
                                               double wheels[3],
                                               kiwi_error *err);

/**
 * g = blkdiag(R_G(phi_z), 1) b: global velocity from body velocity, phi_z
 * in rad. `body` and `global` may be the same array.
 * @param phi_z heading of the robot in the world frame, rad
 * @param body the body velocity (xi', eta' m/s, omega rad/s)
 * @param[out] global receives the world-frame velocity (x', y' m/s, phi' rad/s)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_kinematics_body_to_global(double phi_z,
                                               const double body[3],
                                               double global[3],
                                               kiwi_error *err);

/**
 * The inverse of kiwi_kinematics_body_to_global. The arrays may be the same.
 * @param phi_z heading of the robot in the world frame, rad
 * @param global the world-frame velocity (x', y' m/s, phi' rad/s)
 * @param[out] body receives the body velocity (xi', eta' m/s, omega rad/s)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_kinematics_global_to_body(double phi_z,
                                               const double global[3],
                                               double body[3], kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_KINEMATICS_H */
