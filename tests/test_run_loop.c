/*
 * The robot's own speed loop (kiwi_run_simulate, src/ident/run_loop.c)
 * against closed forms, the robot turning on the spot so that the three
 * motors see the same (the floor and the friction off, so that the
 * drivetrain is linear with a steady gain g from volts to logged rad/s,
 * itself measured with the feedforward alone):
 *   - leaky PI with feedforward and deadband d: at the steady state the
 *     zoh integral is e / leak, so w = g ((kff + K) r - d) / (1 + g K),
 *     K = kp + ki / leak;
 *   - a full integral held at imax: w = g ((kff + kp) r + imax - d) /
 *     (1 + g kp); a full integral within its limit: w = r;
 *   - below the deadband nothing moves;
 *   - a dead time of ten loop periods is the run without it, ten periods
 *     later.
 */
#include <stdlib.h>

#include "test_util.h"

enum { ROWS = 1001 }; /* 10 ms rows over 10 s */

static const char *const kNames[9] = {"m1setvel", "m2setvel", "m3setvel",
                                      "m1vel",    "m2vel",    "m3vel",
                                      "m1cur",    "m2cur",    "m3cur"};

typedef struct loop {
  double kp, ki, kff, leak, imax, deadband, dead; /* SI */
} loop;

static kiwi_params *turning_robot(const loop *c) {
  kiwi_params *p = NULL;
  assert_int_equal(
      kiwi_params_load(&p, KIWI_SOURCE_DIR "/params/robotino2-start.csv", NULL),
      KIWI_OK);
  const char *names[] = {"kp_speed",   "ki_speed",   "kff_speed", "leak_speed",
                         "imax_speed", "v_deadband", "t_dead",    "T_speed",
                         "V_supply",   "Tc_1",       "Tc_2",      "Tc_3",
                         "crr",        "mu_roller",  "b_roller"};
  const double values[] = {c->kp,       c->ki,   c->kff, c->leak, c->imax,
                           c->deadband, c->dead, 0.01,   0.0,     0.0,
                           0.0,         0.0,     0.0,    0.0,     0.0};
  for (size_t k = 0; k < sizeof values / sizeof values[0]; ++k) {
    assert_int_equal(kiwi_params_set(p, names[k], values[k], NULL), KIWI_OK);
  }
  return p;
}

/* The speeds (ROWS x 3, logged rad/s) of the loop `c` with every
 * set-point r (rad/s at the motor) from t = 0.5 s on, rows every 10 ms. */
static void run_loop(const loop *c, double r, double *speed, double *current) {
  static double t[ROWS], values[9 * ROWS];
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.01 * (double)i;
    for (size_t j = 0; j < 3; ++j) {
      values[j * ROWS + i] = t[i] >= 0.5 - 1e-9 ? r : 0.0;
      values[(3 + j) * ROWS + i] = values[(6 + j) * ROWS + i] = 0.0;
    }
  }
  kiwi_measurement *run = NULL;
  assert_int_equal(
      kiwi_measurement_create(&run, ROWS, 9, t, values, kNames, NULL, NULL),
      KIWI_OK);
  kiwi_params *p = turning_robot(c);
  kiwi_error err = KIWI_ERROR_INIT;
  int status =
      kiwi_run_simulate(p, run, NULL, speed, 3 * ROWS, current, 3 * ROWS, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  kiwi_params_free(p);
  kiwi_measurement_free(run);
}

static double speed_[3 * ROWS], current_[3 * ROWS];

/* The steady logged speed of motor 1 (the others equal it: turning). */
static double steady(const loop *c, double r) {
  run_loop(c, r, speed_, current_);
  size_t last = 3 * (ROWS - 1);
  assert_close(speed_[last + 1], speed_[last], 1e-9);
  assert_close(speed_[last + 2], speed_[last], 1e-9);
  assert_close(speed_[last], speed_[last - 3], 1e-9); /* settled */
  return speed_[last];
}

/* The drivetrain's gain: logged rad/s per volt, from the feedforward. */
static double gain(void) {
  const loop ff = {0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0};
  return steady(&ff, 100.0) / (0.05 * 100.0);
}

static void leaky_pi_with_feedforward_and_deadband(void **state) {
  (void)state;
  double g = gain();
  assert_true(g > 10.0); /* about 1/ke = 19 rad/s per volt */
  const loop c = {0.25, 5.0, 0.045, 10.0, 0.0, 1.3, 0.0};
  const double r = 150.0, K = c.kp + c.ki / c.leak;
  double expected = g * ((c.kff + K) * r - c.deadband) / (1.0 + g * K);
  assert_close(steady(&c, r), expected, 1e-7);
  assert_true(r - expected > 3.0); /* the steady offset the logs show */
  /* the sign of the set-point carries through the deadband */
  assert_close(steady(&c, -r), -expected, 1e-7);
}

static void integral_limit_and_full_integral(void **state) {
  (void)state;
  double g = gain();
  const double r = 150.0;
  /* feedforward and P reach 60 % of r's voltage; imax holds the rest */
  const loop held = {0.1, 4.0, 0.4 / g, 0.0, 0.2 * r / g, 0.9, 0.0};
  double expected = g * ((held.kff + held.kp) * r + held.imax - held.deadband) /
                    (1.0 + g * held.kp);
  assert_true(expected < r - 1.0); /* the limit is what holds it */
  assert_close(steady(&held, r), expected, 1e-7);
  const loop full = {0.3, 4.0, 0.04, 0.0, 0.0, 0.9, 0.0};
  assert_close(steady(&full, r), r, 1e-7);
}

static void nothing_moves_below_the_deadband(void **state) {
  (void)state;
  const loop c = {0.002, 0.0, 0.01, 0.0, 0.0, 1.5, 0.0}; /* 1.2 V < 1.5 V */
  run_loop(&c, 100.0, speed_, current_);
  for (size_t k = 0; k < 3 * ROWS; ++k) {
    assert_true(speed_[k] == 0.0);
    assert_true(current_[k] == 0.0);
  }
}

static void dead_time_delays_the_run(void **state) {
  (void)state;
  const loop prompt = {0.25, 5.0, 0.045, 10.0, 0.0, 1.3, 0.0};
  loop late = prompt;
  late.dead = 0.1; /* ten loop periods, ten rows */
  static double s0[3 * ROWS], c0[3 * ROWS], s1[3 * ROWS], c1[3 * ROWS];
  run_loop(&prompt, 120.0, s0, c0);
  run_loop(&late, 120.0, s1, c1);
  assert_true(fabs(s0[3 * 60]) > 10.0); /* moving 0.1 s after the start */
  for (size_t i = 0; i + 10 < ROWS; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      assert_close(s1[3 * (i + 10) + j], s0[3 * i + j], 1e-6);
      assert_close(c1[3 * (i + 10) + j], c0[3 * i + j], 1e-6);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(leaky_pi_with_feedforward_and_deadband),
      cmocka_unit_test(integral_limit_and_full_integral),
      cmocka_unit_test(nothing_moves_below_the_deadband),
      cmocka_unit_test(dead_time_delays_the_run),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
