/*
 * Measured runs of any layout (kiwi/run.h, kiwi/fit.h, kiwi/run_system.h on
 * N motors): the Kiwi written as a layout drives the Robotino 2's logged run
 * as the Kiwi model does; a four-wheel mecanum base inside its speed loop is
 * simulated on a run of its own, and its parameters fitted back from a
 * start 40 % off; odometry of pure translation and rotation against closed
 * forms; symmetric bases of 3 to 8 wheels turn with equal wheels; the black
 * box takes N motors; bad column sets say what is wrong.
 */
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

enum { ROWS = 120, MAXM = KIWI_RUN_MAX_MOTORS };

/* The youBot base inside a speed loop like the Robotino's (stated values:
 * kff at the back-EMF constant, a 10 ms PI, 50 ms dead time) with Coulomb
 * friction at its wheels and the 24 V limit. */
static kiwi_params *youbot_in_its_loop(void) {
  kiwi_params *p = kiwi_test_load("params/youbot-base.csv");
  kiwi_test_set(p, "kp_speed", 0.02);
  kiwi_test_set(p, "ki_speed", 0.4);
  kiwi_test_set(p, "kff_speed", 0.037);
  kiwi_test_set(p, "T_speed", 0.01);
  kiwi_test_set(p, "t_dead", 0.05);
  kiwi_test_set(p, "V_supply", 24.0);
  for (size_t i = 0; i < 4; ++i) {
    kiwi_test_set_wheel(p, "Tc_", i, 0.08);
  }
  return p;
}

/* Columns m1setvel.., m1vel.., m1cur.. of m motors, in the model's sense
 * (speed_sign +1) and without quantisation. */
static kiwi_run_columns columns_of(size_t m) {
  kiwi_run_columns c = KIWI_RUN_COLUMNS_INIT;
  c.motors = m;
  c.speed_sign = 1.0;
  c.speed_quantum = c.current_quantum = 0.0;
  return c;
}

/* The names of m motors' columns, set-points, speeds, currents. */
static void names_of(size_t m, const char *names[3 * MAXM]) {
  kiwi_run_columns c = KIWI_RUN_COLUMNS_INIT;
  for (size_t j = 0; j < m; ++j) {
    names[j] = j < 3 ? c.setpoint[j] : c.more_setpoint[j - 3];
    names[m + j] = j < 3 ? c.speed[j] : c.more_speed[j - 3];
    names[2 * m + j] = j < 3 ? c.current[j] : c.more_current[j - 3];
  }
}

/* A run every 30 ms of p's motors following body velocity `body(t)`
 * (set-points at the motor shaft from kiwi_layout_body_to_wheels), its
 * measured columns the loop simulated by the library itself. */
typedef void body_fn(double t, double body[3]);

static kiwi_measurement *run_of(const kiwi_params *p, body_fn *body) {
  size_t m = kiwi_layout_wheel_count(p);
  static double t[ROWS], values[3 * MAXM * ROWS];
  memset(values, 0, sizeof values);
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.03 * (double)i;
    double b[3], w[MAXM];
    body(t[i], b);
    assert_int_equal(kiwi_layout_body_to_wheels(p, b, w, MAXM, NULL), KIWI_OK);
    for (size_t j = 0; j < m; ++j) {
      kiwi_wheel wheel;
      assert_int_equal(kiwi_layout_wheel(p, j, &wheel, NULL), KIWI_OK);
      values[j * ROWS + i] = w[j] / wheel.gear;
    }
  }
  const char *names[3 * MAXM];
  names_of(m, names);
  kiwi_measurement *setpoints = NULL;
  assert_int_equal(kiwi_measurement_create(&setpoints, ROWS, 3 * m, t, values,
                                           names, NULL, NULL),
                   KIWI_OK);
  kiwi_run_columns c = columns_of(m);
  static double speed[MAXM * ROWS], current[MAXM * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_run_simulate(p, setpoints, &c, speed, m * ROWS, current,
                                 m * ROWS, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  kiwi_measurement_free(setpoints);
  for (size_t i = 0; i < ROWS; ++i) {
    for (size_t j = 0; j < m; ++j) {
      values[(m + j) * ROWS + i] = speed[m * i + j];
      values[(2 * m + j) * ROWS + i] = current[m * i + j];
    }
  }
  kiwi_measurement *run = NULL;
  assert_int_equal(
      kiwi_measurement_create(&run, ROWS, 3 * m, t, values, names, NULL, NULL),
      KIWI_OK);
  return run;
}

/* Forward, sideways, turning, then all at once (m/s, m/s, rad/s). */
static void steps(double t, double body[3]) {
  body[0] = t < 0.9 ? 0.2 : t < 1.8 ? 0.0 : t < 2.7 ? 0.0 : 0.1;
  body[1] = t < 0.9 ? 0.0 : t < 1.8 ? -0.2 : t < 2.7 ? 0.0 : 0.15;
  body[2] = t < 0.9 ? 0.0 : t < 1.8 ? 0.0 : t < 2.7 ? 1.0 : -0.5;
}

static void forward_and_left(double t, double body[3]) {
  (void)t;
  body[0] = 0.1;
  body[1] = 0.2;
  body[2] = 0.0;
}

static void turning(double t, double body[3]) {
  body[0] = body[1] = 0.0;
  body[2] = t < 0.5 ? 0.0 : 0.8;
}

/* The Robotino 2 (floor loads off: a layout has none) and the same robot
 * written as a three-wheel layout drive the logged identification run
 * alike: speeds and currents to the integrator's tolerance, and the
 * odometry of the logged speeds (least squares on an exact 3 x 3 system)
 * to rounding. */
static void kiwi_as_layout_drives_the_logged_run(void **state) {
  (void)state;
  kiwi_params *kiwi = kiwi_test_load("params/robotino2-fitted.csv");
  kiwi_test_set(kiwi, "crr", 0.0);
  kiwi_test_set(kiwi, "mu_roller", 0.0);
  kiwi_params *layout = kiwi_test_as_layout(kiwi);
  kiwi_measurement *run = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_measurement_load(
          &run,
          KIWI_SOURCE_DIR
          "/data/robotino2/data_for_identification_with_integral.csv",
          &(kiwi_measurement_format)KIWI_MEASUREMENT_FORMAT_ROBOTINO2, &err),
      KIWI_OK);
  size_t rows = kiwi_measurement_row_count(run);
  double *a = malloc(12 * rows * sizeof(double)), *b = a + 6 * rows;
  assert_non_null(a);
  assert_int_equal(kiwi_run_simulate(kiwi, run, NULL, a, 3 * rows, a + 3 * rows,
                                     3 * rows, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_run_simulate(layout, run, NULL, b, 3 * rows,
                                     b + 3 * rows, 3 * rows, &err),
                   KIWI_OK);
  double largest[2] = {0.0, 0.0}, worst[2] = {0.0, 0.0};
  for (size_t k = 0; k < 6 * rows; ++k) {
    size_t g = k >= 3 * rows;
    largest[g] = fmax(largest[g], fabs(a[k]));
    worst[g] = fmax(worst[g], fabs(a[k] - b[k]));
  }
  assert_true(largest[0] > 100.0); /* the run moves: rad/s at the shaft */
  assert_true(worst[0] <= 1e-5 * largest[0]);
  assert_true(worst[1] <= 1e-5 * largest[1]);
  assert_int_equal(kiwi_run_odometry(kiwi, run, NULL, NULL, a, 3 * rows, &err),
                   KIWI_OK);
  assert_int_equal(
      kiwi_run_odometry(layout, run, NULL, NULL, b, 3 * rows, &err), KIWI_OK);
  assert_array_close(b, a, 3 * rows, 1e-9);
  free(a);
  kiwi_measurement_free(run);
  kiwi_params_free(layout);
  kiwi_params_free(kiwi);
}

/* The simulation of a run against itself: every motor's error exactly 0,
 * version 2 of kiwi_run_fit with all four motors, version 1 with the
 * first three; the fit of kp_speed and the tied Coulomb torques from 40 %
 * off comes back to the truth. */
static void four_motor_run_compares_and_fits_back(void **state) {
  (void)state;
  kiwi_params *truth = youbot_in_its_loop();
  kiwi_measurement *run = run_of(truth, steps);
  kiwi_run_columns c = columns_of(4);
  double speed[4 * ROWS], current[4 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_run_simulate(truth, run, &c, NULL, 0, NULL, 0, &err),
                   4 * ROWS);
  assert_int_equal(kiwi_run_simulate(truth, run, &c, speed, 4 * ROWS, current,
                                     4 * ROWS, &err),
                   KIWI_OK);
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(run, &c, speed, current, &fit, &err),
                   KIWI_OK);
  assert_int_equal(fit.motors, 4);
  for (size_t j = 0; j < 4; ++j) {
    assert_true(fit.motor_rms[j] == 0.0);
    assert_true(fit.motor_rms[MAXM + j] == 0.0);
    assert_close(fit.motor_fit[j], 100.0, 1e-12);
  }
  assert_true(fit.pooled[0] == 0.0 && fit.pooled[1] == 0.0);
  /* a version 1 caller: the first three motors, the pool of all four */
  speed[4 * 7 + 3] += 1.0; /* motor 4 off by 1 rad/s on one row */
  kiwi_run_fit v1 = KIWI_RUN_FIT_INIT;
  v1.version = 1;
  v1.motors = 99; /* not a version 1 field: left alone */
  assert_int_equal(kiwi_run_compare(run, &c, speed, current, &v1, &err),
                   KIWI_OK);
  assert_int_equal(v1.motors, 99);
  assert_true(v1.rms[0] == 0.0 && v1.rms[2] == 0.0);
  assert_true(v1.pooled[0] > 0.0);
  kiwi_params *start = youbot_in_its_loop();
  kiwi_test_set(start, "kp_speed", 0.028);
  for (size_t i = 0; i < 4; ++i) {
    kiwi_test_set_wheel(start, "Tc_", i, 0.048);
  }
  const char *const names[2] = {"kp_speed", "Tc_*"};
  kiwi_fit_run runs[1] = {{run, 0, NULL, NULL, NULL}};
  kiwi_fit_options o = KIWI_FIT_OPTIONS_INIT;
  o.starts = 1;
  o.columns = &c;
  kiwi_fit_report report = KIWI_FIT_REPORT_INIT;
  kiwi_params *fitted = NULL;
  int status = kiwi_fit(&fitted, start, runs, 1, names, 2, &o, &report, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_close(report.value[0], 0.02, 1e-4);
  assert_close(report.value[1], 0.08, 1e-4);
  assert_true(report.cost < 1e-8 * report.start_cost);
  for (size_t i = 0; i < 4; ++i) { /* the tie set every wheel's */
    char name[8];
    snprintf(name, sizeof name, "Tc_%zu", i + 1);
    assert_close(kiwi_test_get(fitted, name), report.value[1], 1e-15);
  }
  kiwi_params_free(fitted);
  kiwi_params_free(start);
  kiwi_measurement_free(run);
  kiwi_params_free(truth);
}

/* The odometry of logged speeds that a rigid body gives: pure translation
 * ends at v T, pure rotation turns omega T, on the least squares of four
 * mecanum wheels. */
static void mecanum_odometry_closed_forms(void **state) {
  (void)state;
  kiwi_params *p = youbot_in_its_loop();
  kiwi_run_columns c = columns_of(4);
  kiwi_error err = KIWI_ERROR_INIT;
  body_fn *bodies[2] = {forward_and_left, turning};
  for (int k = 0; k < 2; ++k) {
    kiwi_measurement *run = run_of(p, bodies[k]);
    /* the set-point columns as the measured speeds: the ideal wheels */
    const char *names[3 * MAXM];
    names_of(4, names);
    static double values[12 * ROWS];
    for (size_t j = 0; j < 12; ++j) {
      size_t from = j < 8 ? j % 4 : j; /* speeds: the set-points */
      memcpy(values + j * ROWS, kiwi_measurement_values(run, from),
             ROWS * sizeof(double));
    }
    kiwi_measurement *ideal = NULL;
    assert_int_equal(kiwi_measurement_create(&ideal, ROWS, 12,
                                             kiwi_measurement_time(run), values,
                                             names, NULL, NULL),
                     KIWI_OK);
    double pose[3 * ROWS];
    assert_int_equal(
        kiwi_run_odometry(p, ideal, &c, NULL, pose, 3 * ROWS, &err), KIWI_OK);
    double T = 0.03 * (ROWS - 1), *end = pose + 3 * (ROWS - 1);
    if (k == 0) {
      assert_close(end[0], 0.1 * T, 1e-12);
      assert_close(end[1], 0.2 * T, 1e-12);
      assert_close(end[2], 0.0, 1e-12);
    } else { /* 0.8 rad/s from the row after 0.5 s: trapezoid over a step */
      assert_close(end[0], 0.0, 1e-12);
      assert_close(end[1], 0.0, 1e-12);
      assert_close(end[2], 0.8 * (T - 0.51) + 0.5 * 0.03 * 0.8, 1e-12);
    }
    kiwi_measurement_free(ideal);
    kiwi_measurement_free(run);
  }
  kiwi_params_free(p);
}

/* A symmetric omni base of m wheels at 0.2 m, driving tangentially: the
 * loop of the youBot's motors on each wheel. */
static kiwi_params *symmetric_base(size_t m) {
  kiwi_params *p = youbot_in_its_loop();
  kiwi_test_set(p, "wheels", (double)m);
  for (size_t i = 0; i < m; ++i) {
    double angle = 2.0 * M_PI * (double)i / (double)m; /* rad: SI */
    kiwi_test_set_wheel(p, "x_", i, 0.2 * cos(angle));
    kiwi_test_set_wheel(p, "y_", i, 0.2 * sin(angle));
    kiwi_test_set_wheel(p, "drive_", i, angle + 0.5 * M_PI);
    kiwi_test_set_wheel(p, "gamma_", i, 0.0);
    kiwi_test_set_wheel(p, "Tc_", i, 0.08);
  }
  return p;
}

/* Symmetric bases of 3 to 8 wheels turning on the spot: every motor's
 * speed and current the same at every row, and the run's size query says
 * rows x m. */
static void symmetric_bases_turn_with_equal_wheels(void **state) {
  (void)state;
  for (size_t m = 3; m <= MAXM; ++m) {
    kiwi_params *p = symmetric_base(m);
    kiwi_measurement *run = run_of(p, turning);
    kiwi_run_columns c = columns_of(m);
    static double speed[MAXM * ROWS], current[MAXM * ROWS];
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_run_simulate(p, run, &c, NULL, 0, NULL, 0, &err),
                     (int)(m * ROWS));
    assert_int_equal(
        kiwi_run_simulate(p, run, &c, speed, m * ROWS, current, m * ROWS, &err),
        KIWI_OK);
    double top = 0.0;
    for (size_t i = 0; i < ROWS; ++i) {
      top = fmax(top, fabs(speed[m * i]));
      for (size_t j = 1; j < m; ++j) {
        assert_close(speed[m * i + j], speed[m * i], 1e-6);
        assert_close(current[m * i + j], current[m * i], 1e-6);
      }
    }
    assert_true(top > 10.0); /* it turns: rad/s at the motor shaft */
    kiwi_measurement_free(run);
    kiwi_params_free(p);
  }
}

/* The black box of a four-motor base: four motors identified, the model
 * four in, four out, named by the columns; its speeds on the run. */
static void black_box_of_four_motors(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_params *truth = youbot_in_its_loop();
  kiwi_measurement *run = run_of(truth, steps);
  kiwi_run_columns c = columns_of(4);
  kiwi_subspace_report reports[4];
  for (size_t j = 0; j < 4; ++j) {
    reports[j] = (kiwi_subspace_report)KIWI_SUBSPACE_REPORT_INIT;
  }
  kiwi_subspace_options so = KIWI_SUBSPACE_OPTIONS_INIT;
  so.order = 2;
  kiwi_lti *box = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  const kiwi_measurement *runs[1] = {run};
  int status = kiwi_run_identify(&box, runs, 1, &c, 0.03, &so, reports, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_int_equal(kiwi_lti_input_count(box), 4);
  assert_int_equal(kiwi_lti_output_count(box), 4);
  assert_string_equal(kiwi_lti_name(box, KIWI_LTI_INPUT, 3), "m4setvel");
  assert_string_equal(kiwi_lti_name(box, KIWI_LTI_OUTPUT, 3), "m4vel");
  assert_int_equal(reports[3].order, 2);
  double speed[4 * ROWS];
  assert_int_equal(
      kiwi_run_simulate_system(box, run, &c, speed, 4 * ROWS, &err), KIWI_OK);
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(run, &c, speed, NULL, &fit, &err), KIWI_OK);
  assert_true(fit.pooled[0] < 0.2);
  assert_true(isnan(fit.pooled[1]) && isnan(fit.motor_rms[MAXM + 3]));
  kiwi_run_columns three = columns_of(3); /* 4 inputs, 3 motors named */
  assert_int_equal(
      kiwi_run_simulate_system(box, run, &three, speed, 4 * ROWS, &err),
      KIWI_EARG);
  assert_message_has(err.message, "a discrete system with 3 inputs");
  kiwi_lti_free(box);
  kiwi_measurement_free(run);
  kiwi_params_free(truth);
}

/* Columns that do not fit the robot, or name no column, are refused
 * naming the motor and the count. */
static void bad_column_sets(void **state) {
  (void)state;
  kiwi_params *p = youbot_in_its_loop();
  kiwi_measurement *run = run_of(p, turning);
  double speed[4 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_run_columns c = columns_of(3);
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, speed, 4 * ROWS, NULL, 0, &err), KIWI_EARG);
  assert_message_has(err.message, "the run's columns name 3 motors");
  assert_message_has(err.message, "has 4 wheels");
  c = columns_of(9);
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, speed, 4 * ROWS, NULL, 0, &err), KIWI_EARG);
  assert_message_has(err.message, "columns->motors = 9: 3 to 8");
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(run, &c, speed, NULL, &fit, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "columns->motors = 9");
  c = columns_of(4);
  c.more_speed[0] = NULL;
  assert_int_equal(kiwi_run_odometry(p, run, &c, NULL, speed, 3 * ROWS, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the speed column of motor 4 of the run is "
                                  "NULL");
  kiwi_run_columns v1 = columns_of(4); /* version 1 has three motors */
  v1.version = 1;
  assert_int_equal(
      kiwi_run_simulate(p, run, &v1, speed, 4 * ROWS, NULL, 0, &err),
      KIWI_EARG);
  assert_message_has(err.message, "name 3 motors");
  assert_int_equal(kiwi_run_columns_init(&c, 2), KIWI_OK);
  assert_int_equal(c.motors, 3);
  assert_string_equal(c.more_current[4], "m8cur");
  kiwi_test_set(p, "mu_roller", 0.1); /* roller friction: the Kiwi's alone */
  c = columns_of(4);
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, speed, 4 * ROWS, NULL, 0, &err),
      KIWI_EPARAM);
  assert_message_has(err.message, "mu_roller = 0.1: the roller friction");
  kiwi_measurement_free(run);
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(kiwi_as_layout_drives_the_logged_run),
      cmocka_unit_test(four_motor_run_compares_and_fits_back),
      cmocka_unit_test(mecanum_odometry_closed_forms),
      cmocka_unit_test(symmetric_bases_turn_with_equal_wheels),
      cmocka_unit_test(black_box_of_four_motors),
      cmocka_unit_test(bad_column_sets),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
