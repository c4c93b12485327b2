/*
 * The paths of a measured run (kiwi/run.h): kiwi_run_odometry of a logged
 * straight drive against v t in the pose's own heading; kiwi_run_path's
 * slip as the (1 - slip) scale of a path that does not turn; the
 * camera's pixels and degrees in metres and the model's heading; the size
 * queries and bad requests with their messages.
 */
#include <stdlib.h>

#include "test_util.h"

enum { ROWS = 61 }; /* 1.8 s at 30 ms */

static const char *const kNames[12] = {
    "m1setvel", "m2setvel", "m3setvel", "m1vel", "m2vel", "m3vel",
    "m1cur",    "m2cur",    "m3cur",    "xpos",  "ypos",  "ang"};

static kiwi_params *robot(void) {
  kiwi_params *p = NULL;
  assert_int_equal(
      kiwi_params_load(&p, KIWI_SOURCE_DIR "/params/robotino2-start.csv", NULL),
      KIWI_OK);
  /* no slip (the start file's is a fit's start, 0.3) */
  static const char *const slips[3] = {"slip_xi", "slip_eta", "slip_omega"};
  for (int k = 0; k < 3; ++k) {
    assert_int_equal(kiwi_params_set(p, slips[k], 0.0, NULL), KIWI_OK);
  }
  return p;
}

/* A run that logs the motor speeds of driving at (vx, vy) m/s in the
 * robot frame (set-points and speeds alike; the logs' sign: -16 times the
 * model's wheel speed) and a camera pose of pixel columns. */
static kiwi_measurement *straight_run(const kiwi_params *p, double vx,
                                      double vy) {
  static double t[ROWS], values[12 * ROWS];
  const double body[3] = {vx, vy, 0.0};
  double wheels[3];
  assert_int_equal(kiwi_kinematics_body_to_wheels(p, body, wheels, NULL),
                   KIWI_OK);
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.03 * (double)i;
    for (size_t j = 0; j < 3; ++j) {
      values[j * ROWS + i] = values[(3 + j) * ROWS + i] = -16.0 * wheels[j];
      values[(6 + j) * ROWS + i] = 0.5;
    }
    values[9 * ROWS + i] = 100.0 + (double)i;        /* xpos, pixels */
    values[10 * ROWS + i] = 50.0 - (double)i;        /* ypos, pixels (down) */
    values[11 * ROWS + i] = -90.0 + 0.5 * (double)i; /* ang, deg */
  }
  kiwi_measurement *m = NULL;
  assert_int_equal(
      kiwi_measurement_create(&m, ROWS, 12, t, values, kNames, NULL, NULL),
      KIWI_OK);
  return m;
}

static void odometry_of_a_straight_drive(void **state) {
  (void)state;
  kiwi_params *p = robot();
  kiwi_measurement *run = straight_run(p, 0.2, -0.1);
  static double pose[3 * ROWS];
  assert_int_equal(kiwi_run_odometry(p, run, NULL, NULL, pose, 3 * ROWS, NULL),
                   KIWI_OK);
  const double *t = kiwi_measurement_time(run);
  for (size_t i = 0; i < ROWS; ++i) {
    assert_close(pose[3 * i], 0.2 * t[i], 1e-12);
    assert_close(pose[3 * i + 1], -0.1 * t[i], 1e-12);
    assert_close(pose[3 * i + 2], 0.0, 1e-12);
  }
  /* started facing +y (phi_z = pi/2): the robot's xi is the world's y */
  const double pose0[3] = {1.0, 2.0, M_PI / 2.0};
  assert_int_equal(kiwi_run_odometry(p, run, NULL, pose0, pose, 3 * ROWS, NULL),
                   KIWI_OK);
  size_t last = 3 * (ROWS - 1);
  assert_close(pose[last], 1.0 + 0.1 * t[ROWS - 1], 1e-12);
  assert_close(pose[last + 1], 2.0 + 0.2 * t[ROWS - 1], 1e-12);
  assert_close(pose[last + 2], M_PI / 2.0, 1e-12);
  kiwi_measurement_free(run);
  kiwi_params_free(p);
}

/* Driving along xi (wheel 2 still, wheels 1 and 3 opposite: no turning),
 * the same slip along xi and eta shrinks the whole path by (1 - slip). */
static void path_from_the_setpoints_with_slip(void **state) {
  (void)state;
  kiwi_params *p = robot();
  kiwi_measurement *run = straight_run(p, 0.2, 0.0);
  static double free_path[3 * ROWS], slipped[3 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_run_path(p, run, NULL, NULL, free_path, 3 * ROWS, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  size_t last = 3 * (ROWS - 1);
  assert_true(free_path[last] > 0.2); /* it drove most of 1.8 s at 0.2 m/s */
  assert_true(free_path[last] < 0.2 * 1.8);
  assert_true(fabs(free_path[last + 1]) < 1e-9 * free_path[last]);
  assert_int_equal(kiwi_params_set(p, "slip_xi", 0.3, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "slip_eta", 0.3, NULL), KIWI_OK);
  assert_int_equal(kiwi_run_path(p, run, NULL, NULL, slipped, 3 * ROWS, NULL),
                   KIWI_OK);
  for (size_t i = 0; i < ROWS; ++i) {
    assert_close(slipped[3 * i], 0.7 * free_path[3 * i], 1e-12);
  }
  kiwi_measurement_free(run);
  kiwi_params_free(p);
}

static void camera_in_metres_and_the_models_heading(void **state) {
  (void)state;
  kiwi_params *p = robot();
  kiwi_measurement *run = straight_run(p, 0.2, 0.0);
  static double pose[3 * ROWS];
  assert_int_equal(kiwi_run_camera(run, NULL, 0.002, pose, 3 * ROWS, NULL),
                   KIWI_OK);
  for (size_t i = 0; i < ROWS; ++i) {
    assert_close(pose[3 * i], 0.002 * (100.0 + (double)i), 1e-14);
    assert_close(pose[3 * i + 1], -0.002 * (50.0 - (double)i), 1e-14);
    assert_close(pose[3 * i + 2], 0.5 * (double)i * M_PI / 180.0, 1e-14);
  }
  kiwi_measurement_free(run);
  kiwi_params_free(p);
}

static void size_queries_and_bad_requests(void **state) {
  (void)state;
  kiwi_params *p = robot();
  kiwi_measurement *run = straight_run(p, 0.2, 0.0);
  assert_int_equal(kiwi_run_odometry(p, run, NULL, NULL, NULL, 0, NULL),
                   3 * ROWS);
  assert_int_equal(kiwi_run_path(p, run, NULL, NULL, NULL, 0, NULL), 3 * ROWS);
  assert_int_equal(kiwi_run_camera(run, NULL, 0.002, NULL, 0, NULL), 3 * ROWS);
  static double pose[3 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_run_odometry(p, run, NULL, NULL, pose, 3 * ROWS - 1, &err),
      KIWI_ESIZE);
  assert_message_has(err.message, "kiwi_run_odometry");
  assert_message_has(err.message, "pose");
  assert_int_equal(kiwi_run_camera(run, NULL, 0.0, pose, 3 * ROWS, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_run_camera: pixel = 0 m");
  assert_int_equal(
      kiwi_run_camera(run, NULL, (double)NAN, pose, 3 * ROWS, &err), KIWI_EARG);
  const char *const missing[3] = {"xpos", "no_such", "ang"};
  assert_int_equal(kiwi_run_camera(run, missing, 0.002, pose, 3 * ROWS, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "no_such");
  assert_int_equal(kiwi_run_path(NULL, run, NULL, NULL, pose, 3 * ROWS, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_run_path");
  assert_int_equal(kiwi_run_camera(NULL, NULL, 0.002, pose, 3 * ROWS, &err),
                   KIWI_EARG);
  kiwi_measurement_free(run);
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(odometry_of_a_straight_drive),
      cmocka_unit_test(path_from_the_setpoints_with_slip),
      cmocka_unit_test(camera_in_metres_and_the_models_heading),
      cmocka_unit_test(size_queries_and_bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
