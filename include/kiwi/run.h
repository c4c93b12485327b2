/**
 * @file
 * libkiwidrive: the model of a measured run (kiwi/measurement.h) and the
 * measures of how well it matches; kiwi/fit.h fits its parameters.
 *
 * A measured run of a Kiwi robot (the Robotino 2 logs of data/robotino2)
 * is the drivetrain inside the robot's own speed loop: each motor has a PI
 * on its shaft speed (forward Euler), sampled every T_speed and holding
 * its voltage between samples, clipped to V_supply with the integral held
 * while clipped, and switched off (0 V, integral cleared) while its
 * set-point is 0; it is fed the logged set-point t_dead late (linear
 * between the logged rows: a logged change happened since the previous
 * row; 0 before the first). The drivetrain is the extended model
 * (kiwi/extended.h) with the supply limit V_supply and Coulomb friction
 * Tc_i when the parameters give them. The loop's parameters are the
 * optional kp_speed, ki_speed, T_speed and t_dead of kiwi/params.h
 * (docs/model.md, docs/validation.md).
 *
 * A run can instead be driven by its logged voltages (kiwi_run_columns
 * version 3, `voltage`: the udea-kiwi logs of data/udea-kiwi, whose PWM duty
 * cycles are the motors' own input): each motor gets voltage_scale times
 * its logged value (0: V_supply / 100, a duty cycle in % of the supply),
 * held from its row's time plus t_dead to the next row's, clipped to
 * V_supply when that is given; no speed loop, no set-points. A robot that
 * stood off the floor for the run (its wheels spinning free) has
 * lifted = 1 (kiwi/params.h): no body mass, inertia or floor.
 *
 * Speeds are at the motor shaft (the wheel speed / n_1 n_2, rad/s), as the
 * logs give them; currents are compared without sign (the logs have none):
 * the model's |i|. A NULL current column is a run that logged none.
 *
 * Thread safety: every call creates and frees its own CVODE context.
 */
#ifndef KIWI_RUN_H
#define KIWI_RUN_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/measurement.h"
#include "kiwi/params.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** Most motors of a measured run: a robot of up to this many wheels
 * (KIWI_LAYOUT_MAX_WHEELS of kiwi/layout.h). */
#define KIWI_RUN_MAX_MOTORS 8u

/** The columns of a run: each motor's set-point, speed and current. Motors
 * 1 to 3 are named in the first arrays (version 1), motors 4 to `motors`
 * in the `more_*` ones (version 2). */
typedef struct kiwi_run_columns {
  unsigned version;        /**< KIWI_RUN_COLUMNS_VERSION */
  const char *setpoint[3]; /**< motors 1 to 3: motor-shaft rad/s */
  const char *speed[3];    /**< motors 1 to 3: motor-shaft rad/s */
  const char *current[3];  /**< motors 1 to 3: A, without sign */
  double speed_quantum;    /**< rad/s of the logged speeds (0: none) */
  double current_quantum;  /**< A of the logged currents (0: none) */
  double speed_sign;       /**< a logged motor speed per model wheel speed /
                              (n_1 n_2): +1 or -1 (the Robotino 2 logs
                              turn the other way: -1) */
  /* version 2: robots of more than three wheels (kiwi/layout.h) */
  size_t motors; /**< 3 to KIWI_RUN_MAX_MOTORS: the robot's wheel count, which
                    a call with the robot's parameters checks; default 3 */
  const char *more_setpoint[KIWI_RUN_MAX_MOTORS - 3]; /**< motors 4 to 8 */
  const char *more_speed[KIWI_RUN_MAX_MOTORS - 3];    /**< motors 4 to 8 */
  const char *more_current[KIWI_RUN_MAX_MOTORS - 3];  /**< motors 4 to 8 */
  /* version 3: runs driven by their logged voltages */
  /** each motor's logged drive (motors 1 to `motors`); voltage[0] NULL
   * (default): the run goes through the speed loop from its set-points;
   * otherwise the set-point columns are not read */
  const char *voltage[KIWI_RUN_MAX_MOTORS];
  double voltage_scale; /**< V per logged unit of `voltage`, logged sense
                           (speed_sign turns it into the model's); 0
                           (default): V_supply / 100, a duty cycle in % */
} kiwi_run_columns;

/** The current version of kiwi_run_columns (its `version` field). */
#define KIWI_RUN_COLUMNS_VERSION 3u
/** the Robotino 2 logs: 2.83 rad/s and 1/39 A steps (data/robotino2), three
 * motors; motors 4 to 8 named likewise ("m4setvel", "m4vel", "m4cur") */
#define KIWI_RUN_COLUMNS_INIT                                                  \
  {                                                                            \
    KIWI_RUN_COLUMNS_VERSION, {"m1setvel", "m2setvel", "m3setvel"},            \
        {"m1vel", "m2vel", "m3vel"}, {"m1cur", "m2cur", "m3cur"},              \
        2.8274333882308138, 1.0 / 39.0, -1.0, 3,                               \
        {"m4setvel", "m5setvel", "m6setvel", "m7setvel", "m8setvel"},          \
        {"m4vel", "m5vel", "m6vel", "m7vel", "m8vel"},                         \
        {"m4cur", "m5cur", "m6cur", "m7cur", "m8cur"}, {NULL}, 0.0             \
  }

/**
 * Fills *columns with the defaults of that version (1 to
 * KIWI_RUN_COLUMNS_VERSION).
 * @param[out] columns filled with the defaults (the Robotino 2 logs' column
 * names)
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_run_columns_init(kiwi_run_columns *columns,
                                      unsigned version);

/** The longest run simulated, s from t = 0 to its last row: an hour of
 * the robot's loop (360,000 periods at 10 ms, minutes of CVODE). */
#define KIWI_RUN_MAX_SPAN 3600.0

/**
 * Simulates the measured run `run` (its set-points) with the robot of
 * `params`, a Kiwi or any layout of M wheels (kiwi/layout.h; M = 3 for a
 * Kiwi): speeds and currents at the run's times into speed and current
 * (rows x M each, row-major: [row * M + motor]; capacities in doubles;
 * speed NULL with capacity 0 returns rows x M). columns NULL: the
 * Robotino 2 names of M motors. KIWI_EARG when kp_speed and kff_speed are
 * 0 (no loop given), columns->motors is not M, a column is missing or the
 * run ends after KIWI_RUN_MAX_SPAN; KIWI_EPARAM for floor loads (crr,
 * mu_roller, b_roller) on a layout, which has none;
 * KIWI_ENUMERIC when CVODE fails. Memory does not grow with the run's span:
 * each row is read off as the loop passes it.
 * @param params the robot's parameters (not modified)
 * @param run the measured run
 * @param columns which columns of the run hold what (NULL: the Robotino 2 logs'
 * names, as many motors as the robot has wheels)
 * @param[out] speed receives the motor speeds at each row, rad/s, rows x M
 * @param speed_capacity doubles speed holds (speed NULL with 0: a size query)
 * @param[out] current receives the motor currents, A, rows x M (may be NULL)
 * @param current_capacity doubles current holds
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_simulate(const kiwi_params *params,
                                  const kiwi_measurement *run,
                                  const kiwi_run_columns *columns,
                                  double *speed, size_t speed_capacity,
                                  double *current, size_t current_capacity,
                                  kiwi_error *err);

/**
 * The path the robot would drive without slip: the body velocity from the
 * run's measured motor speeds (kinematics T4, kiwi/kinematics.h; for a
 * layout, by least squares: kiwi_layout_wheels_to_body), turned
 * into the global frame and integrated by the trapezoidal rule from pose0
 * (x, y in m, phi_z in rad; NULL: 0). pose receives rows x 3 (row-major);
 * capacity in doubles.
 * @param params the robot's parameters (not modified)
 * @param run the measured run
 * @param columns which columns of the run hold what (NULL: the Robotino 2 logs'
 * layout)
 * @param pose0 the starting pose (x m, y m, phi rad; NULL: zero)
 * @param[out] pose receives the pose at each row: x, y (m), phi (rad), rows x 3
 * @param capacity doubles pose holds (rows x 3)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_odometry(const kiwi_params *params,
                                  const kiwi_measurement *run,
                                  const kiwi_run_columns *columns,
                                  const double pose0[3], double *pose,
                                  size_t capacity, kiwi_error *err);

/**
 * The path the robot of `params` drives from the run's set-points alone:
 * its loop and drivetrain simulated (kiwi_run_simulate), the simulated
 * wheel speeds through the kinematics T4 (a layout's least squares), the
 * floor's slip taken off (the
 * body velocity times 1 - slip_xi, 1 - slip_eta, 1 - slip_omega), turned
 * into the global frame and integrated as kiwi_run_odometry does, from
 * pose0 (x, y in m, phi_z in rad; NULL: 0) into pose (rows x 3).
 * @param params the robot's parameters (not modified)
 * @param run the measured run
 * @param columns which columns of the run hold what (NULL: the Robotino 2 logs'
 * layout)
 * @param pose0 the starting pose (x m, y m, phi rad; NULL: zero)
 * @param[out] pose receives the pose at each row: x, y (m), phi (rad), rows x 3
 * @param capacity doubles pose holds (rows x 3)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_path(const kiwi_params *params,
                              const kiwi_measurement *run,
                              const kiwi_run_columns *columns,
                              const double pose0[3], double *pose,
                              size_t capacity, kiwi_error *err);

/**
 * The overhead camera's pose of a run, in SI and the model's frame
 * conventions: the columns names[0..2] (NULL: "xpos", "ypos" in pixels and
 * "ang" in deg, the Robotino 2 driving runs') with `pixel` m per pixel
 * (the source's calibration: 0.00184), the image's downward y turned up,
 * and the heading phi_z = ang + 90 deg unwrapped (the image's angle is of
 * the robot's eta), into pose (rows x 3: x, y in m, phi_z in rad).
 * @param run the measured run
 * @param names the columns of the camera's x, y (pixels) and heading
 * @param pixel metres a pixel
 * @param[out] pose receives the pose at each row: x, y (m), phi (rad), rows x 3
 * @param capacity doubles pose holds (rows x 3)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_camera(const kiwi_measurement *run,
                                const char *const names[3], double pixel,
                                double *pose, size_t capacity, kiwi_error *err);

/** The column names of a track on its own clock (a video's: the
 * udea-kiwi traj_vid_N.csv of data/udea-kiwi): the position of the
 * robot's centre, x and y in m. A heading column is not read: the
 * udea-kiwi videos' phi_rad stays within [0, pi] and does not follow the
 * turns the wheels show, so kiwi_run_clock_offset finds the heading too. */
#define KIWI_TRACK_NAMES                                                       \
  { "x_m", "y_m" }

/**
 * A track on its own clock resampled at the run's times: the position at
 * t[i] + offset (s), linear between the track's rows, into xy (rows x 2);
 * rows outside the track's span get NaN, and *inside (may be NULL) how
 * many are within it.
 * @param track the track (its time column in s, increasing)
 * @param names its x and y columns, m (NULL: KIWI_TRACK_NAMES)
 * @param offset the track's clock at the run's t = 0, s
 * (kiwi_run_clock_offset)
 * @param t the run's times, s (rows of them)
 * @param rows how many
 * @param[out] xy receives x, y (m) at each t + offset, rows x 2
 * @param capacity doubles xy holds (rows x 2)
 * @param[out] inside receives the rows within the track's span (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (xy NULL, capacity 0) the capacity
 * needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_track_resample(const kiwi_measurement *track,
                                        const char *const names[2],
                                        double offset, const double *t,
                                        size_t rows, double *xy,
                                        size_t capacity, size_t *inside,
                                        kiwi_error *err);

/**
 * The clock offset between a track of its own clock (a video's) and a
 * run, and the robot's heading at the run's start in the track's frame,
 * found without the model: the run's odometry (kiwi_run_odometry: its
 * measured wheel speeds) started at the track's position at t[0] +
 * offset, turned about that point by the heading that brings it closest
 * (the least-squares rotation, in closed form), and the offset at which
 * the RMS of their distance over the rows within the track is least,
 * searched on a grid of 5 ms over guess +- max_offset with at least
 * half the rows within the track, then refined by a parabola through the
 * best point and its neighbours. A robot that moves is needed:
 * KIWI_ENUMERIC when the run's odometry moves less than 1 cm.
 * @param params the robot's parameters (its kinematics)
 * @param run the measured run
 * @param columns which columns of the run hold what (NULL: the Robotino 2
 * names)
 * @param track the track
 * @param names its x and y columns (NULL: KIWI_TRACK_NAMES)
 * @param guess the middle of the offsets tried, s (0: none known)
 * @param max_offset how far from guess the offsets tried go, s (> 0)
 * @param[out] offset receives the track's time at the run's t = 0, s
 * @param[out] heading receives the heading of the body's x axis at the run's
 * first row in the track's frame, rad (may be NULL)
 * @param[out] rms receives the RMS distance at that offset, m (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int
kiwi_run_clock_offset(const kiwi_params *params, const kiwi_measurement *run,
                      const kiwi_run_columns *columns,
                      const kiwi_measurement *track, const char *const names[2],
                      double guess, double max_offset, double *offset,
                      double *heading, double *rms, kiwi_error *err);

/** How well a simulation matches a run, per motor (speeds, then currents). */
typedef struct kiwi_run_fit {
  unsigned version;        /**< KIWI_RUN_FIT_VERSION */
  double rms[6];           /**< motors 1 to 3: RMS error, rad/s or A */
  double relative[6];      /**< rms / RMS of the measurement */
  double floor_removed[6]; /**< sqrt(max(0, rms^2 - q^2)) / RMS of the
                              measurement, q = quantum / sqrt(12): the
                              error beyond the logs' own rounding */
  double fit[6];           /**< MATLAB compare's 100 (1 - ||y - y_hat|| /
                              ||y - mean(y)||), % */
  /** every motor pooled, beyond the rounding: sqrt(sum_k max(0,
   * rms_k^2 - q^2)) / sqrt(sum_k RMS_k^2), speeds then currents (a motor
   * that stands still counts with its small share, not as a ratio of two
   * small numbers) */
  double pooled[2];
  /* version 2: every motor of a robot of more than three wheels; motor j's
   * speed at [j], its current at [KIWI_RUN_MAX_MOTORS + j] (0-based j) */
  size_t motors; /**< how many were compared (kiwi_run_columns.motors) */
  double motor_rms[2 * KIWI_RUN_MAX_MOTORS];           /**< as rms */
  double motor_relative[2 * KIWI_RUN_MAX_MOTORS];      /**< as relative */
  double motor_floor_removed[2 * KIWI_RUN_MAX_MOTORS]; /**< as floor_removed */
  double motor_fit[2 * KIWI_RUN_MAX_MOTORS];           /**< as fit, % */
  /* version 3: the wheel angles, the speeds integrated over the run's
   * time stamps by the trapezoidal rule from 0 (model and measurement
   * alike), which average the logged speeds' noise and spikes away */
  double angle_rms[KIWI_RUN_MAX_MOTORS];      /**< RMS error, rad (motor) */
  double angle_relative[KIWI_RUN_MAX_MOTORS]; /**< angle_rms / RMS of the
                                                 measured angle */
  double angle_pooled; /**< sqrt(sum_j angle_rms_j^2) / sqrt(sum_j RMS_j^2)
                          of the measured angles, every motor pooled */
} kiwi_run_fit;

/** The current version of kiwi_run_fit (its `version` field). */
#define KIWI_RUN_FIT_VERSION 3u
/** Initialiser of kiwi_run_fit: the current version and its defaults. */
#define KIWI_RUN_FIT_INIT                                                      \
  { .version = KIWI_RUN_FIT_VERSION }

/** The measures of the simulated speed and current (as kiwi_run_simulate
 * gives them) against the run, for the columns->motors motors M (columns
 * NULL: the Robotino 2 names of three). current may be NULL (a model
 * without currents, kiwi/run_system.h): the current measures are then NaN.
 * The version 1 fields measure motors 1 to 3; a version 2 fit also gets
 * every motor's. pooled pools all M.
 * @param run the measured run
 * @param columns which columns of the run hold what (NULL: the Robotino 2 logs'
 * layout)
 * @param speed the model's motor speeds, rad/s, rows x M
 * @param current the model's currents, A, rows x M (NULL: speeds alone)
 * @param[out] fit receives the fit measures
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_run_compare(const kiwi_measurement *run,
                                 const kiwi_run_columns *columns,
                                 const double *speed, const double *current,
                                 kiwi_run_fit *fit, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_RUN_H */
