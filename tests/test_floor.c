/*
 * The floor's loads (src/sim/floor.c, docs/model.md section 8) against
 * closed forms and invariants: the normal loads carry the weight and its
 * moment; the rollers, sliding at s_i = n_i . v, dissipate b sum s_i^2 =
 * 3/2 b |v|^2 (viscous) and sum mu N_i |s_i| (Coulomb); turning on the
 * spot slides no roller; every load dissipates; the Jacobian matches
 * central differences. Through the public API: a centre of mass outside
 * the wheels' triangle is refused by name, a floor with every term at zero
 * is the extended model without it, and the slip scales the pose. Linked
 * to the static library, which holds the private floor code.
 */
#include <stdlib.h>

#include "sim/floor.h"
#include "test_util.h"

static kiwi_params *robot(double crr, double mu, double b, double xc,
                          double yc) {
  kiwi_params *p = NULL;
  assert_int_equal(
      kiwi_params_load(&p, KIWI_SOURCE_DIR "/params/robotino2-start.csv", NULL),
      KIWI_OK);
  /* no slip (the start file's is a fit's start, 0.3) */
  const char *names[8] = {"crr",   "mu_roller", "b_roller", "x_com",
                          "y_com", "slip_xi",   "slip_eta", "slip_omega"};
  const double values[8] = {crr, mu, b, xc, yc, 0.0, 0.0, 0.0};
  for (int k = 0; k < 8; ++k) {
    assert_int_equal(kiwi_params_set(p, names[k], values[k], NULL), KIWI_OK);
  }
  return p;
}

static kiwi__floor floor_of(const kiwi_params *p) {
  kiwi__floor f;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi__floor_setup(&f, p, "test", &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return f;
}

static double param(const kiwi_params *p, const char *name) {
  double v = 0.0;
  assert_int_equal(kiwi_params_get(p, name, &v, NULL), KIWI_OK);
  return v;
}

/* A deterministic uniform deviate in [-1, 1). */
static double uniform(unsigned *seed) {
  *seed = *seed * 1103515245u + 12345u;
  return (double)((*seed >> 8) & 0xffffu) / 32768.0 - 1.0;
}

/* Rolling resistance alone, every wheel far above w_coulomb: the torque is
 * crr N_i r, and the N_i carry m g with its moment about the centre. */
static void normal_loads_carry_the_weight(void **state) {
  (void)state;
  const double xc = -0.021, yc = 0.013;
  kiwi_params *p = robot(1.0, 0.0, 0.0, xc, yc);
  kiwi__floor f = floor_of(p);
  const double w[3] = {1e3, 1e3, 1e3}; /* tanh = 1 to the last bit */
  double tau[3];
  kiwi__floor_torques(&f, w, tau, NULL);
  double r = param(p, "r"), l = param(p, "l");
  double weight = param(p, "m_r") * param(p, "g");
  double sum = 0.0, mx = 0.0, my = 0.0;
  for (int i = 0; i < 3; ++i) {
    double normal = tau[i] / r;
    assert_true(normal > 0.0);
    sum += normal;
    mx += normal * l * f.axis[i][0];
    my += normal * l * f.axis[i][1];
  }
  assert_close(sum, weight, 1e-14);
  assert_close(mx / weight, xc, 1e-14);
  assert_close(my / weight, yc, 1e-14);
  kiwi_params_free(p);
  /* at the centre: a third each */
  p = robot(1.0, 0.0, 0.0, 0.0, 0.0);
  f = floor_of(p);
  kiwi__floor_torques(&f, w, tau, NULL);
  for (int i = 0; i < 3; ++i) {
    assert_close(tau[i] / r, weight / 3.0, 1e-14);
  }
  kiwi_params_free(p);
}

/* The body velocity (xi', eta') of wheel speeds w. */
static void planar_velocity(const kiwi__floor *f, const double w[3],
                            double v[2]) {
  for (int k = 0; k < 2; ++k) {
    v[k] =
        f->T4[3 * k] * w[0] + f->T4[3 * k + 1] * w[1] + f->T4[3 * k + 2] * w[2];
  }
}

/* The power the loads take, sum tau_i w_i (W), against the rollers' own:
 * viscous b sum (n_i . v)^2 = 3/2 b |v|^2 for three shafts 120 deg apart,
 * Coulomb (v_roller far below the slides) sum mu N_i |n_i . v|. */
static void rollers_dissipate_their_closed_form(void **state) {
  (void)state;
  kiwi_params *p = robot(0.0, 0.0, 7.5, 0.0, 0.0);
  kiwi__floor viscous = floor_of(p);
  kiwi_params_free(p);
  p = robot(0.0, 0.4, 0.0, -0.015, 0.004);
  assert_int_equal(kiwi_params_set(p, "v_roller", 1e-9, NULL), KIWI_OK);
  kiwi__floor coulomb = floor_of(p);
  double weight = param(p, "m_r") * param(p, "g");
  kiwi_params_free(p);
  unsigned seed = 7u;
  for (int trial = 0; trial < 200; ++trial) {
    double w[3], tau[3], v[2];
    for (int i = 0; i < 3; ++i) {
      w[i] = 60.0 * uniform(&seed); /* rad/s at the wheel */
    }
    planar_velocity(&viscous, w, v);
    kiwi__floor_torques(&viscous, w, tau, NULL);
    double power = tau[0] * w[0] + tau[1] * w[1] + tau[2] * w[2];
    assert_close(power, 1.5 * 7.5 * (v[0] * v[0] + v[1] * v[1]), 1e-12);
    kiwi__floor_torques(&coulomb, w, tau, NULL);
    power = tau[0] * w[0] + tau[1] * w[1] + tau[2] * w[2];
    double expected = 0.0;
    for (int i = 0; i < 3; ++i) {
      double s = coulomb.axis[i][0] * v[0] + coulomb.axis[i][1] * v[1];
      expected += coulomb.coulomb[i] * fabs(s);
    }
    assert_close(power, expected, 1e-12);
    assert_true(coulomb.coulomb[0] + coulomb.coulomb[1] + coulomb.coulomb[2] <
                0.4 * weight * (1.0 + 1e-15));
  }
}

/* Equal wheel speeds turn the robot on the spot: no roller slides, and
 * with no rolling resistance there is no load at all. */
static void turning_slides_no_roller(void **state) {
  (void)state;
  kiwi_params *p = robot(0.0, 0.45, 2.0, -0.014, 0.003);
  kiwi__floor f = floor_of(p);
  for (double a = -40.0; a <= 40.0; a += 7.3) {
    const double w[3] = {a, a, a};
    double tau[3];
    kiwi__floor_torques(&f, w, tau, NULL);
    for (int i = 0; i < 3; ++i) {
      assert_true(fabs(tau[i]) < 1e-12);
    }
  }
  kiwi_params_free(p);
}

/* Every load opposes the motion, at any speeds; the Jacobian is that of
 * the torques, by central differences. */
static void loads_dissipate_and_jacobian_matches(void **state) {
  (void)state;
  kiwi_params *p = robot(0.08, 0.4, 1.5, -0.014, 0.003);
  assert_int_equal(kiwi_params_set(p, "w_coulomb", 0.5, NULL), KIWI_OK);
  kiwi__floor f = floor_of(p);
  unsigned seed = 11u;
  for (int trial = 0; trial < 300; ++trial) {
    double w[3], tau[3], jac[9];
    double scale = trial % 3 == 0 ? 0.5 : 30.0; /* near and far from 0 */
    for (int i = 0; i < 3; ++i) {
      w[i] = scale * uniform(&seed);
    }
    kiwi__floor_torques(&f, w, tau, jac);
    assert_true(tau[0] * w[0] + tau[1] * w[1] + tau[2] * w[2] >= 0.0);
    for (int j = 0; j < 3; ++j) {
      double h = 1e-6, up[3] = {w[0], w[1], w[2]}, down[3] = {w[0], w[1], w[2]},
             tu[3], td[3];
      up[j] += h;
      down[j] -= h;
      kiwi__floor_torques(&f, up, tu, NULL);
      kiwi__floor_torques(&f, down, td, NULL);
      for (int i = 0; i < 3; ++i) {
        double fd = (tu[i] - td[i]) / (2.0 * h);
        if (!(fabs(jac[3 * i + j] - fd) <= 1e-6 * (1.0 + fabs(fd)))) {
          print_error("d tau_%d / d w_%d = %.12g, differences %.12g at w = "
                      "(%g, %g, %g)\n",
                      i + 1, j + 1, jac[3 * i + j], fd, w[0], w[1], w[2]);
          fail();
        }
      }
    }
  }
  kiwi_params_free(p);
}

static void centre_outside_the_wheels_is_refused(void **state) {
  (void)state;
  kiwi_params *p = robot(0.05, 0.4, 0.0, 0.2, 0.0); /* l = 0.132 m */
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.floor = 1;
  const double u[3] = {1.0, 0.0, -1.0}, t[2] = {0.0, 0.1};
  kiwi_input input = kiwi_input_constant(u);
  double y[2 * KIWI_EXTENDED_OUTPUTS];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_extended_simulate(p, &ext, NULL, &input, t, 2, NULL, y,
                                          sizeof y / sizeof y[0], NULL, 0,
                                          &err),
                   KIWI_EARG);
  assert_message_has(err.message, "x_com = 0.2 m");
  assert_message_has(err.message, "outside the wheels' triangle");
  kiwi_params_free(p);
}

enum { STEPS = 21 };

/* The extended model from rest over 2 s at constant voltages u. */
static void drive(const kiwi_params *p, int floor_on, const double u[3],
                  double y[STEPS * KIWI_EXTENDED_OUTPUTS]) {
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.friction = 1;
  ext.floor = floor_on;
  double t[STEPS];
  for (int k = 0; k < STEPS; ++k) {
    t[k] = 0.1 * k;
  }
  kiwi_input input = kiwi_input_constant(u);
  kiwi_error err = KIWI_ERROR_INIT;
  int status =
      kiwi_extended_simulate(p, &ext, NULL, &input, t, STEPS, NULL, y,
                             STEPS * KIWI_EXTENDED_OUTPUTS, NULL, 0, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
}

/* A floor whose terms are all zero is no floor; slip scales the pose's
 * body velocity: the same slip along xi and eta on a path without turning
 * shrinks it by (1 - slip), slip_omega the heading of a turn. */
static void zero_floor_and_slip(void **state) {
  (void)state;
  static double off[STEPS * KIWI_EXTENDED_OUTPUTS],
      on[STEPS * KIWI_EXTENDED_OUTPUTS];
  kiwi_params *p = robot(0.0, 0.0, 0.0, -0.01, 0.0);
  const double straight[3] = {6.0, 0.0, -6.0}; /* no turning: w1 = -w3 */
  drive(p, 0, straight, off);
  drive(p, 1, straight, on);
  assert_array_close(on, off, STEPS * KIWI_EXTENDED_OUTPUTS, 1e-9);
  assert_int_equal(kiwi_params_set(p, "slip_xi", 0.3, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "slip_eta", 0.3, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "slip_omega", 0.6, NULL), KIWI_OK);
  drive(p, 1, straight, on);
  size_t last = (STEPS - 1) * KIWI_EXTENDED_OUTPUTS;
  double travelled = hypot(off[last + KIWI_EXTENDED_OUTPUT_X],
                           off[last + KIWI_EXTENDED_OUTPUT_Y]);
  assert_true(travelled > 0.1); /* it drove */
  assert_close(on[last + KIWI_EXTENDED_OUTPUT_X],
               0.7 * off[last + KIWI_EXTENDED_OUTPUT_X], 1e-8);
  assert_close(on[last + KIWI_EXTENDED_OUTPUT_Y],
               0.7 * off[last + KIWI_EXTENDED_OUTPUT_Y], 1e-8);
  const double turn[3] = {4.0, 4.0, 4.0};
  drive(p, 0, turn, off);
  drive(p, 1, turn, on);
  assert_true(fabs(off[last + KIWI_EXTENDED_OUTPUT_PHI_Z]) > 1.0);
  assert_close(on[last + KIWI_EXTENDED_OUTPUT_PHI_Z],
               0.4 * off[last + KIWI_EXTENDED_OUTPUT_PHI_Z], 1e-8);
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(normal_loads_carry_the_weight),
      cmocka_unit_test(rollers_dissipate_their_closed_form),
      cmocka_unit_test(turning_slides_no_roller),
      cmocka_unit_test(loads_dissipate_and_jacobian_matches),
      cmocka_unit_test(centre_outside_the_wheels_is_refused),
      cmocka_unit_test(zero_floor_and_slip),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
