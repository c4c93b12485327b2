/*
 * The floor of a general layout (src/sim/floor.c, src/sim/layout_plant.c;
 * docs/model.md section 9): its normal loads against Cramer's rule on
 * the three equilibrium equations (three wheels) and against symmetry
 * and equilibrium (four); its rolling resistance, crr N_i r_i at wheel i,
 * against the same torque given as each wheel's own Coulomb friction;
 * nothing at all when the robot is lifted; and the refusals: contact
 * points on one line, a centre of mass outside the wheels, and the Kiwi's
 * roller terms. Linked to the static library, which holds the private
 * floor code.
 */
#include <stdlib.h>
#include <string.h>

#include "kiwi/layout.h"
#include "sim/floor.h"
#include "test_util.h"

static double det3(double a[3][3]) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

/* The three wheels' loads from [1 1 1; x; y] N = W [1; xc; yc]. */
static void cramer(const kiwi_params *p, double W, double xc, double yc,
                   double N[3]) {
  double a[3][3], rhs[3] = {W, W * xc, W * yc};
  for (size_t i = 0; i < 3; ++i) {
    kiwi_wheel w;
    assert_int_equal(kiwi_layout_wheel(p, i, &w, NULL), KIWI_OK);
    a[0][i] = 1.0;
    a[1][i] = w.x;
    a[2][i] = w.y;
  }
  double d = det3(a);
  for (int i = 0; i < 3; ++i) {
    double b[3][3];
    memcpy(b, a, sizeof b);
    for (int k = 0; k < 3; ++k) {
      b[k][i] = rhs[k];
    }
    N[i] = det3(b) / d;
  }
}

static double get(const kiwi_params *p, const char *name) {
  double v = 0.0;
  assert_int_equal(kiwi_params_get(p, name, &v, NULL), KIWI_OK);
  return v;
}

static void three_wheels_carry_the_weight_by_cramer(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/kiwi-unequal.csv");
  kiwi_test_set(p, "x_com", 0.021);
  kiwi_test_set(p, "y_com", -0.013);
  double W = get(p, "m_r") * get(p, "g"), expected[3], N[3];
  cramer(p, W, 0.021, -0.013, expected);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi__layout_normal_loads(p, N, "test", &err), KIWI_OK);
  assert_array_close(N, expected, 3, 1e-12);
  kiwi_params_free(p);
}

/* The youBot's four wheels: W / 4 each with the centre in the middle; off
 * the middle, the loads still carry W and its moment. */
static void four_wheels_are_even_and_in_equilibrium(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/youbot-base.csv");
  double W = get(p, "m_r") * get(p, "g"), N[4];
  assert_int_equal(kiwi__layout_normal_loads(p, N, "test", NULL), KIWI_OK);
  for (int i = 0; i < 4; ++i) {
    assert_close(N[i], W / 4.0, 1e-13);
  }
  kiwi_test_set(p, "x_com", 0.03);
  kiwi_test_set(p, "y_com", 0.01);
  assert_int_equal(kiwi__layout_normal_loads(p, N, "test", NULL), KIWI_OK);
  double sum = 0.0, mx = 0.0, my = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    kiwi_wheel w;
    assert_int_equal(kiwi_layout_wheel(p, i, &w, NULL), KIWI_OK);
    sum += N[i];
    mx += N[i] * w.x;
    my += N[i] * w.y;
  }
  assert_close(sum, W, 1e-13);
  assert_close(mx, W * 0.03, 1e-12);
  assert_close(my, W * 0.01, 1e-12);
  kiwi_params_free(p);
}

enum { STEPS = 21, OUT = 3 * 3 + 6 }; /* three wheels: 3 N + 6 outputs */

/* The extended model of a three-wheel layout from rest over 2 s. */
static int drive(const kiwi_params *p, int floor_on, double *y,
                 kiwi_error *err) {
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.friction = 1;
  ext.floor = floor_on;
  double t[STEPS];
  for (int k = 0; k < STEPS; ++k) {
    t[k] = 0.1 * k;
  }
  const double u[3] = {6.0, -2.0, 3.0}; /* V */
  kiwi_input input = kiwi_input_constant(u);
  return kiwi_extended_simulate(p, &ext, NULL, &input, t, STEPS, NULL, y,
                                STEPS * OUT, NULL, 0, err);
}

/* crr N_i r at wheel i is, to the model, a Coulomb friction Tc_i of that
 * size (both tanh(w / w_coulomb)); lifted, it is no load at all. */
static void rolling_resistance_is_a_coulomb_torque(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/kiwi-unequal.csv");
  const double crr = 0.02, xc = 0.021, yc = -0.013;
  kiwi_test_set(p, "x_com", xc);
  kiwi_test_set(p, "y_com", yc);
  double W = get(p, "m_r") * get(p, "g"), N[3];
  cramer(p, W, xc, yc, N);
  static double floor[STEPS * OUT], coulomb[STEPS * OUT], none[STEPS * OUT];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(drive(p, 0, none, &err), KIWI_OK);
  kiwi_test_set(p, "crr", crr);
  assert_int_equal(drive(p, 1, floor, &err), KIWI_OK);
  kiwi_params *q = NULL;
  assert_int_equal(kiwi_params_copy(&q, p, NULL), KIWI_OK);
  kiwi_test_set(q, "crr", 0.0);
  for (size_t i = 0; i < 3; ++i) {
    kiwi_test_set_wheel(q, "Tc_", i, crr * N[i] * get(p, "r"));
  }
  assert_int_equal(drive(q, 0, coulomb, &err), KIWI_OK);
  assert_array_close(floor, coulomb, STEPS * OUT, 1e-8);
  double moved = 0.0;
  for (int k = 0; k < STEPS * OUT; ++k) {
    moved = fmax(moved, fabs(floor[k] - none[k]));
  }
  assert_true(moved > 1e-3); /* the load is felt */
  kiwi_test_set(p, "lifted", 1.0);
  kiwi_test_set(q, "lifted", 1.0);
  kiwi_test_set(q, "Tc_1", 0.0);
  kiwi_test_set(q, "Tc_2", 0.0);
  kiwi_test_set(q, "Tc_3", 0.0);
  assert_int_equal(drive(p, 1, floor, &err), KIWI_OK);
  assert_int_equal(drive(q, 0, none, &err), KIWI_OK);
  assert_array_close(floor, none, STEPS * OUT, 1e-9);
  kiwi_params_free(q);
  kiwi_params_free(p);
}

static void bad_floors_are_refused_by_name(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/kiwi-unequal.csv");
  static double y[STEPS * OUT];
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_test_set(p, "mu_roller", 0.1);
  assert_int_equal(drive(p, 1, y, &err), KIWI_EPARAM);
  assert_message_has(err.message, "mu_roller = 0.1");
  assert_message_has(err.message, "rolling resistance, crr");
  kiwi_test_set(p, "mu_roller", 0.0);
  kiwi_test_set(p, "slip_omega", 0.2);
  assert_int_equal(drive(p, 1, y, &err), KIWI_EPARAM);
  assert_message_has(err.message, "slip_omega = 0.2");
  kiwi_test_set(p, "slip_omega", 0.0);
  kiwi_test_set(p, "x_com", 0.5); /* beyond wheel 1 at 0.294 m */
  assert_int_equal(drive(p, 1, y, &err), KIWI_EARG);
  assert_message_has(err.message, "x_com = 0.5 m");
  assert_message_has(err.message, "outside the wheels' support");
  kiwi_test_set(p, "x_com", 0.0);
  for (size_t i = 0; i < 3; ++i) { /* every wheel on the x axis */
    kiwi_test_set_wheel(p, "y_", i, 0.0);
  }
  kiwi_test_set_wheel(p, "x_", 1, -0.2);
  kiwi_test_set_wheel(p, "x_", 2, 0.1);
  assert_int_equal(kiwi__layout_normal_loads(p, (double[3]){0}, "test", &err),
                   KIWI_ESINGULAR);
  assert_message_has(err.message, "on one line");
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(three_wheels_carry_the_weight_by_cramer),
      cmocka_unit_test(four_wheels_are_even_and_in_equilibrium),
      cmocka_unit_test(rolling_resistance_is_a_coulomb_torque),
      cmocka_unit_test(bad_floors_are_refused_by_name),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
