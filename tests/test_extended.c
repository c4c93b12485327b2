/*
 * The extended simulator: with every effect off it is the linear one, its
 * pose is the integral of the body velocities, and its nonlinear effects
 * agree with closed forms (saturation as a clipped input, the friction
 * steady state from a scalar balance solved here by bisection).
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

enum { STEPS = 201 };

static kiwi_params *ethon(void) {
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  return p;
}

static void grid(double *t, double t_end) {
  for (size_t k = 0; k < STEPS; ++k) {
    t[k] = t_end * (double)k / (STEPS - 1);
  }
}

/* A drive with jumps in every input: held rows every 0.1 s. */
static const double drive_times[4] = {0.0, 0.1, 0.2, 0.3};
static const double drive_values[12] = {12, 0, -12, 5, 5, 5, -3, 8, 1, 0, 0, 0};

static void off_is_linear(void **state) {
  (void)state;
  kiwi_params *p = ethon();
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_model_create(&sys, p, NULL), KIWI_OK);
  kiwi_input in =
      kiwi_input_table(KIWI_INPUT_HOLD, drive_times, drive_values, 4);
  static double t[STEPS], y[STEPS * 15], linear[STEPS * 12], ext[STEPS * 12],
      x[STEPS * 12];
  grid(t, 0.5);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, t, STEPS, NULL, linear,
                                     sizeof linear / sizeof *linear, NULL, 0,
                                     &err),
                   KIWI_OK);
  assert_int_equal(kiwi_extended_simulate(p, NULL, NULL, &in, t, STEPS, NULL, y,
                                          sizeof y / sizeof *y, x,
                                          sizeof x / sizeof *x, &err),
                   KIWI_OK);
  for (size_t k = 0; k < STEPS; ++k) {
    memcpy(ext + 12 * k, y + 15 * k, 12 * sizeof(double));
  }
  assert_true(kiwi_test_response_error(ext, linear, 1, 12, STEPS) < 1e-7);
  /* phi_z' = omega = T4 row 3 . phi' with phi(0) = 0: phi_z = T4_3 . phi
   * exactly, whatever the input */
  double T4[9];
  assert_int_equal(kiwi_kinematics_body(p, T4, NULL), KIWI_OK);
  double scale = 0.0, worst = 0.0;
  for (size_t k = 0; k < STEPS; ++k) {
    const double *xk = x + 12 * k;
    double heading = T4[6] * xk[0] + T4[7] * xk[1] + T4[8] * xk[2];
    scale = fmax(scale, fabs(heading));
    worst = fmax(worst, fabs(xk[11] - heading));
    assert_true(y[15 * k + 14] == xk[11]);
  }
  assert_true(scale > 1e-4 && worst < 1e-7 * scale);
  kiwi_lti_free(sys);
  kiwi_params_free(p);
}

/* u = (V, 0, -V) drives straight along xi; equal voltages turn the robot
 * on the spot. In both the pose is T4 phi (no heading change to rotate
 * it, or no translation). */
static void straight_line_and_rotation(void **state) {
  (void)state;
  kiwi_params *p = ethon();
  double T4[9];
  assert_int_equal(kiwi_kinematics_body(p, T4, NULL), KIWI_OK);
  static double t[STEPS], y[STEPS * 15], x[STEPS * 12];
  grid(t, 1.0);
  const double straight[3] = {12, 0, -12}, spin[3] = {12, 12, 12};
  for (int c = 0; c < 2; ++c) {
    kiwi_input in = kiwi_input_constant(c == 0 ? straight : spin);
    assert_int_equal(kiwi_extended_simulate(p, NULL, NULL, &in, t, STEPS, NULL,
                                            y, sizeof y / sizeof *y, x,
                                            sizeof x / sizeof *x, NULL),
                     KIWI_OK);
    const double *end = y + 15 * (STEPS - 1), *xe = x + 12 * (STEPS - 1);
    double along = T4[0] * xe[0] + T4[1] * xe[1] + T4[2] * xe[2];
    double turn = T4[6] * xe[0] + T4[7] * xe[1] + T4[8] * xe[2];
    if (c == 0) {
      assert_true(end[12] > 5e-3); /* metres along xi */
      assert_close(end[12], along, 1e-7);
      assert_true(fabs(end[13]) < 1e-12 && fabs(end[14]) < 1e-12);
    } else {
      assert_true(fabs(end[14]) > 1e-2); /* rad */
      assert_close(end[14], turn, 1e-7);
      assert_true(fabs(end[12]) < 1e-12 && fabs(end[13]) < 1e-12);
    }
  }
  kiwi_params_free(p);
}

/* Driving along xi from a heading of 90 degrees goes along global y. */
static void pose_rotates_with_heading(void **state) {
  (void)state;
  kiwi_params *p = ethon();
  static double t[STEPS], y[STEPS * 15], x0[12] = {0};
  x0[11] = 2.0 * atan(1.0); /* pi/2 */
  x0[9] = 1.0;              /* start at (1, 0) */
  grid(t, 1.0);
  const double straight[3] = {12, 0, -12};
  kiwi_input in = kiwi_input_constant(straight);
  assert_int_equal(kiwi_extended_simulate(p, NULL, x0, &in, t, STEPS, NULL, y,
                                          sizeof y / sizeof *y, NULL, 0, NULL),
                   KIWI_OK);
  const double *end = y + 15 * (STEPS - 1);
  assert_true(end[13] > 5e-3);
  assert_close(end[12], 1.0, 1e-10);
  assert_close(end[14], x0[11], 1e-12);
  kiwi_params_free(p);
}

static void saturation_clips(void **state) {
  (void)state;
  kiwi_params *p = ethon();
  assert_int_equal(kiwi_params_set(p, "V_supply", 6.0, NULL), KIWI_OK);
  static double t[STEPS], y[STEPS * 15], clipped[STEPS * 15];
  grid(t, 0.3);
  const double high[3] = {24, -3, -100}, low[3] = {6, -3, -6};
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.saturation = 1;
  kiwi_input in = kiwi_input_constant(high);
  assert_int_equal(kiwi_extended_simulate(p, &ext, NULL, &in, t, STEPS, NULL, y,
                                          sizeof y / sizeof *y, NULL, 0, NULL),
                   KIWI_OK);
  in.values = low;
  ext.saturation = 0;
  assert_int_equal(
      kiwi_extended_simulate(p, &ext, NULL, &in, t, STEPS, NULL, clipped,
                             sizeof clipped / sizeof *clipped, NULL, 0, NULL),
      KIWI_OK);
  assert_true(kiwi_test_response_error(y, clipped, 1, 15, STEPS) < 1e-12);
  kiwi_params_free(p);
}

/* Steady rotation with equal voltages V on identical wheels: every wheel at
 * the speed w with kt (V - ke w / n) / R = B w + n tau(w), the motor
 * side's balance (tau at the wheel, n = n_1 n_2 the gear). */
static double friction_torque(double w, double tc, double ts, double ws,
                              double wc) {
  double g = tc + (ts > 0.0 ? (ts - tc) * exp(-(w / ws) * (w / ws)) : 0.0);
  return g * tanh(w / wc);
}

static double steady_speed(const kiwi_params *p, double V, double tc,
                           double ts) {
  double kt, ke, R, B, n1, n2, ws, wc;
  kiwi_params_get(p, "kt_1", &kt, NULL);
  kiwi_params_get(p, "ke_1", &ke, NULL);
  kiwi_params_get(p, "R_1", &R, NULL);
  kiwi_params_get(p, "B_1", &B, NULL);
  kiwi_params_get(p, "n_1", &n1, NULL);
  kiwi_params_get(p, "n_2", &n2, NULL);
  kiwi_params_get(p, "w_stribeck", &ws, NULL);
  kiwi_params_get(p, "w_coulomb", &wc, NULL);
  double lo = 0.0, hi = kt * V / (R * B); /* the speed without back EMF */
  for (int k = 0; k < 200; ++k) {
    double w = 0.5 * (lo + hi);
    double excess = kt * (V - ke * w / (n1 * n2)) / R - B * w -
                    n1 * n2 * friction_torque(w, tc, ts, ws, wc);
    if (excess > 0.0) {
      lo = w;
    } else {
      hi = w;
    }
  }
  return 0.5 * (lo + hi);
}

/* Tc (and with the Stribeck peak Ts) N*m at every wheel, 12 V on each. */
static void friction_case(kiwi_params *p, double tc, double ts) {
  for (int i = 1; i <= 3; ++i) {
    char name[8];
    snprintf(name, sizeof name, "Tc_%d", i);
    assert_int_equal(kiwi_params_set(p, name, tc, NULL), KIWI_OK);
  }
  static double t[STEPS], y[STEPS * 15], x[STEPS * 12];
  grid(t, 3.0);
  const double V[3] = {12, 12, 12};
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.friction = 1;
  kiwi_input in = kiwi_input_constant(V);
  for (int stribeck = 0; stribeck < 2; ++stribeck) {
    for (int i = 1; stribeck && i <= 3; ++i) {
      char name[8];
      snprintf(name, sizeof name, "Ts_%d", i);
      assert_int_equal(kiwi_params_set(p, name, ts, NULL), KIWI_OK);
    }
    assert_int_equal(kiwi_extended_simulate(p, &ext, NULL, &in, t, STEPS, NULL,
                                            y, sizeof y / sizeof *y, x,
                                            sizeof x / sizeof *x, NULL),
                     KIWI_OK);
    double w = steady_speed(p, 12.0, tc, stribeck ? ts : 0.0);
    const double *xe = x + 12 * (STEPS - 1);
    for (int i = 0; i < 3; ++i) {
      assert_close(xe[3 + i], w, 1e-6);
    }
    /* slower than without friction */
    assert_true(w < steady_speed(p, 12.0, 0.0, 0.0));
  }
}

static void friction_steady_state(void **state) {
  (void)state;
  for (int robot = 0; robot < 2; ++robot) {
    kiwi_params *p = ethon();
    if (robot == 1) { /* n_2 = 1/16: the gear's factor is n_1 n_2 */
      kiwi_params_free(p);
      p = NULL;
      assert_int_equal(
          kiwi_params_load(&p, KIWI_SOURCE_DIR "/params/robotino.csv", NULL),
          KIWI_OK);
    }
    friction_case(p, robot == 0 ? 0.02 : 0.08, robot == 0 ? 0.05 : 0.12);
    kiwi_params_free(p);
  }
}

static void bad_arguments(void **state) {
  (void)state;
  kiwi_params *p = ethon();
  double t[2] = {0, 1}, y[30], u[3] = {1, 2, 3};
  kiwi_input in = kiwi_input_constant(u);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_extended_simulate(NULL, NULL, NULL, &in, t, 2, NULL, y,
                                          sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_extended_simulate: params is NULL");
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.saturation = 1;
  assert_int_equal(kiwi_extended_simulate(p, &ext, NULL, &in, t, 2, NULL, y,
                                          sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "saturation needs the parameter V_supply");
  ext.version = 7;
  assert_int_equal(kiwi_extended_simulate(p, &ext, NULL, &in, t, 2, NULL, y,
                                          sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(
      err.message,
      "kiwi_extended_options version 7: this library knows versions 1 to");
  double x0[12] = {0};
  x0[10] = (double)NAN;
  assert_int_equal(kiwi_extended_simulate(p, NULL, x0, &in, t, 2, NULL, y,
                                          sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "x0[10] is not finite");
  /* y NULL with capacity 0 asks for the size: 2 times x 15 outputs */
  assert_int_equal(kiwi_extended_simulate(p, NULL, NULL, &in, t, 2, NULL, NULL,
                                          0, NULL, 0, &err),
                   30);
  assert_int_equal(kiwi_extended_simulate(p, NULL, NULL, &in, t, 2, NULL, NULL,
                                          30, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message,
                     "kiwi_extended_simulate: y is NULL with capacity 30");
  assert_int_equal(kiwi_extended_simulate(p, NULL, NULL, &in, t, 2, NULL, y, 29,
                                          NULL, 0, &err),
                   KIWI_ESIZE);
  assert_message_has(err.message, "y holds 29 doubles, 30 needed");
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(off_is_linear),
      cmocka_unit_test(straight_line_and_rotation),
      cmocka_unit_test(pose_rotates_with_heading),
      cmocka_unit_test(saturation_clips),
      cmocka_unit_test(friction_steady_state),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
