/**
 * @file
 * libkiwidrive: control laws ready made, as discrete kiwi_lti laws for
 * kiwi_controller_create (kiwi/controller.h) or for analysis: a PI per
 * channel, and the body-velocity controller of a Kiwi robot (references
 * xi', eta', omega in the robot frame, m/s and rad/s; measurements the
 * model's 12 outputs; outputs the three motor voltages), by inverse
 * kinematics and a PI per wheel, by LQI on the coupled model, or by LQG
 * from the wheel speeds alone. Designing allocates; the laws are freed
 * with kiwi_lti_free.
 */
#ifndef KIWI_CONTROL_LAWS_H
#define KIWI_CONTROL_LAWS_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/params.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/**
 * A PI law per channel: for channel k, e = r_k - y[measured[k]] and
 *   u_k[j] = kp[k] e[j] + ki[k] T sum_{i<j} e[i]   (forward Euler),
 * with `channels` references, `measurements` inputs after them (measured[k]
 * < measurements), sampling time ts (s). Gains in output units per
 * measurement unit (V / (rad/s) for wheel speeds) and per unit second.
 * @param[out] out receives the law as a discrete system
 * @param channels number of PI channels
 * @param kp proportional gains, one a channel (output units per measurement
 * unit)
 * @param ki integral gains, one a channel (output units per measurement unit
 * second)
 * @param measured for each channel, the measurement it feeds back (<
 * measurements)
 * @param measurements number of measurement inputs after the references
 * @param ts sampling time, s (> 0)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_controller_pi_law(kiwi_lti **out, size_t channels,
                                       const double *kp, const double *ki,
                                       const size_t *measured,
                                       size_t measurements, double ts,
                                       kiwi_error *err);

/** Which design kiwi_body_law makes. */
typedef enum kiwi_body_design {
  /** inverse kinematics to wheel-speed references, a PI per wheel on its
   * speed (kp, ki of the options, or tuned from the model) */
  KIWI_BODY_PI = 0,
  /** LQI on the coupled model's speeds and currents, integral action on
   * the three body velocities (weights of the options), designed on the
   * zero-order-hold model at ts */
  KIWI_BODY_LQI = 1,
  /** the LQI gains on a Kalman estimate (current-estimator, filter form) of
   * the speeds and currents from the three wheel speeds alone, for a robot
   * whose only sensors are its encoders (noise levels of the options) */
  KIWI_BODY_LQG = 2
} kiwi_body_design;

/** The design of kiwi_body_law and its weights (KIWI_BODY_OPTIONS_INIT). */
typedef struct kiwi_body_options {
  unsigned version;        /**< KIWI_BODY_OPTIONS_VERSION */
  kiwi_body_design design; /**< default KIWI_BODY_LQI */
  double kp;               /**< PI: V / (rad/s); see ki */
  double ki;               /**< PI: V / rad; kp and ki 0 (the default):
                              tuned from the model: ki / kp cancels the
                              slowest mechanical pole p, kp puts the loop's
                              crossover at `bandwidth` */
  double bandwidth;        /**< PI: rad/s; 0 (default): 5 p */
  /** LQI weights, by Bryson's rule 1 / (the largest acceptable value)^2 */
  double q_speed;    /**< each wheel speed, 1/(rad/s)^2; default 1 */
  double q_current;  /**< each current, 1/A^2; default 1/25 */
  double q_integral; /**< each velocity integral (m, m, rad), default
                        1e8 (0.1 mm of accumulated error) */
  double r_voltage;  /**< each voltage, 1/V^2; default 1/576 (24 V) */
  /** LQG noise, as standard deviations per sample: the process noise enters
   * with the voltages, the measurement noise on each wheel speed (for an
   * encoder differenced every ts: its quantum / sqrt(12)) */
  double voltage_noise; /**< V; default 0.5 */
  double speed_noise;   /**< rad/s; default 0.05 */
} kiwi_body_options;

/** The current version of kiwi_body_options (its `version` field). */
#define KIWI_BODY_OPTIONS_VERSION 1u
/** Initialiser of kiwi_body_options: the current version and its defaults. */
#define KIWI_BODY_OPTIONS_INIT                                                 \
  {                                                                            \
    KIWI_BODY_OPTIONS_VERSION, KIWI_BODY_LQI, 0.0, 0.0, 0.0, 1.0, 0.04, 1e8,   \
        1.0 / 576.0, 0.5, 0.05                                                 \
  }

/** Fills *options with the defaults of that version (1 to
 * KIWI_BODY_OPTIONS_VERSION). KIWI_EARG for NULL or an unknown version.
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_body_options_init(kiwi_body_options *options,
                                       unsigned version);

/**
 * The body-velocity law of the robot of `params` at sampling time ts (s):
 * 3 references (xi', eta' in m/s, omega in rad/s; named r_v_xi, r_v_eta,
 * r_omega), 12 measurements (the model's outputs, kiwi/model.h, named as
 * there; KIWI_BODY_PI and _LQG read only the wheel speeds), 3 outputs
 * (u_1..u_3, V). options NULL: the defaults. A kiwi_lti for
 * kiwi_controller_create(..., 3, ...) or for analysis.
 * @param[out] out receives the law: 3 references, 12 measurements, 3 voltages
 * @param params the robot's parameters (not modified)
 * @param ts sampling time, s (> 0)
 * @param options the design and its weights (NULL: LQI with the defaults)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_body_law(kiwi_lti **out, const kiwi_params *params,
                              double ts, const kiwi_body_options *options,
                              kiwi_error *err);

/**
 * An anti-windup gain W for a discrete law with limited outputs, for
 * kiwi_controller_set_limits and kiwi_core_law_init: W = C^+ (n x p, the
 * least-squares pseudo-inverse of the law's C, by LAPACK's DGELSD), which
 * moves the state so that C x changes by what the limits took off the
 * output (the conditioning of Hanus for the integrators of PI and LQI
 * laws). While an output is limited the state follows A - W C, so
 * *radius receives its spectral radius; a W whose radius is >= 1 would
 * itself be unstable, and is refused.
 * @param law the discrete law (ts > 0, n >= 1 states)
 * @param[out] W receives W, n x p row-major (p the law's outputs)
 * @param capacity doubles W holds (n p)
 * @param[out] radius receives the spectral radius of A - W C (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (W NULL, capacity 0) the capacity
 * needed; KIWI_ENUMERIC when A - W C is not stable (the law's state cannot
 * be pulled back through its outputs alone: give a W of your own); or
 * another negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_antiwindup(const kiwi_lti *law, double *W,
                                    size_t capacity, double *radius,
                                    kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_CONTROL_LAWS_H */
