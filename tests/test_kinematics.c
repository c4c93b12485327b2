/*
 * Kinematics: J T4 = I, the closed forms of docs/model.md section 2, the
 * paper's qualitative checks, and the global frame.
 */
#include "kiwi.h"
#include "test_util.h"

static kiwi_params *with_beta(double beta_deg) {
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set_with_unit(p, "beta", beta_deg, "deg", NULL),
                   KIWI_OK);
  return p;
}

static void product(const double X[9], const double Y[9], double Z[9]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Z[3 * i + j] = 0.0;
      for (int k = 0; k < 3; ++k) {
        Z[3 * i + j] += X[3 * i + k] * Y[3 * k + j];
      }
    }
  }
}

/* J T4 = T4 J = I for layouts from nearly closed to nearly flat. */
static void jacobian_inverts_body(void **state) {
  (void)state;
  const double betas[] = {1.0, 15.0, 30.0, 45.0, 60.0, 72.5, 89.0};
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (size_t k = 0; k < sizeof betas / sizeof betas[0]; ++k) {
    kiwi_params *p = with_beta(betas[k]);
    double J[9], T4[9], Z[9];
    assert_int_equal(kiwi_kinematics_jacobian(p, J, NULL), KIWI_OK);
    assert_int_equal(kiwi_kinematics_body(p, T4, NULL), KIWI_OK);
    product(J, T4, Z);
    for (int e = 0; e < 9; ++e) {
      assert_close(Z[e], I[e], 1e-13);
    }
    product(T4, J, Z);
    for (int e = 0; e < 9; ++e) {
      assert_close(Z[e], I[e], 1e-13);
    }
    kiwi_params_free(p);
  }
}

/* The rolling constraint itself: wheel i's speed is minus the velocity of
 * its centre along t_i, over r. Checked row by row against J. */
static void jacobian_is_rolling_constraint(void **state) {
  (void)state;
  kiwi_params *p = with_beta(50.0);
  double J[9];
  assert_int_equal(kiwi_kinematics_jacobian(p, J, NULL), KIWI_OK);
  double beta = 50.0 * M_PI / 180.0, l = 0.294, r = 0.051;
  const double theta[3] = {beta, M_PI, -beta};
  const double b[3] = {0.3, -0.2, 0.7}; /* xi', eta' (m/s), omega (rad/s) */
  for (int i = 0; i < 3; ++i) {
    /* centre velocity v + omega x (l n_i), projected on t_i */
    double tx = -sin(theta[i]), ty = cos(theta[i]);
    double vx = b[0] - b[2] * l * sin(theta[i]);
    double vy = b[1] + b[2] * l * cos(theta[i]);
    double expected = -(tx * vx + ty * vy) / r;
    double actual = J[3 * i] * b[0] + J[3 * i + 1] * b[1] + J[3 * i + 2] * b[2];
    assert_close(actual, expected, 1e-14);
  }
  kiwi_params_free(p);
}

/* The closed forms of docs/model.md section 2 at beta = 60 deg (Ethon). */
static void closed_forms(void **state) {
  (void)state;
  kiwi_params *p = with_beta(60.0);
  double T4[9];
  assert_int_equal(kiwi_kinematics_body(p, T4, NULL), KIWI_OK);
  double r = 0.051, l = 0.294, s = sqrt(3.0) / 2.0, c = 0.5;
  const double expected[9] = {r / (2 * s),
                              0.0,
                              -r / (2 * s),
                              -r / (2 * (1 + c)),
                              r / (1 + c),
                              -r / (2 * (1 + c)),
                              -r / (2 * l * (1 + c)),
                              -r * c / (l * (1 + c)),
                              -r / (2 * l * (1 + c))};
  for (int e = 0; e < 9; ++e) {
    assert_close(T4[e], expected[e], 1e-15);
  }
  kiwi_params_free(p);
}

/* Paper section 3.1: wheel 2 has no effect on xi' (any beta); at 60 deg all
 * wheels produce omega equally, -(r / 3 l) each. */
static void paper_checks(void **state) {
  (void)state;
  const double betas[] = {20.0, 60.0, 80.0};
  for (size_t k = 0; k < 3; ++k) {
    kiwi_params *p = with_beta(betas[k]);
    double T4[9];
    assert_int_equal(kiwi_kinematics_body(p, T4, NULL), KIWI_OK);
    assert_true(T4[1] == 0.0);
    kiwi_params_free(p);
  }
  kiwi_params *p = with_beta(60.0);
  double T4[9];
  assert_int_equal(kiwi_kinematics_body(p, T4, NULL), KIWI_OK);
  double w = -0.051 / (3.0 * 0.294);
  assert_close(T4[6], w, 1e-15);
  assert_close(T4[7], w, 1e-15);
  assert_close(T4[8], w, 1e-15);
  /* equal speeds on all wheels: pure rotation */
  const double same[3] = {2.0, 2.0, 2.0};
  double body[3];
  assert_int_equal(kiwi_kinematics_wheels_to_body(p, same, body, NULL),
                   KIWI_OK);
  assert_close(body[0], 0.0, 1e-16);
  assert_close(body[1], 0.0, 1e-16);
  assert_close(body[2], 3.0 * 2.0 * w, 1e-15);
  /* (w, 0, -w): straight along xi */
  const double straight[3] = {1.0, 0.0, -1.0};
  assert_int_equal(kiwi_kinematics_wheels_to_body(p, straight, body, NULL),
                   KIWI_OK);
  assert_close(body[0], 0.051 / sqrt(3.0) * 2.0 / 1.0, 1e-15);
  assert_close(body[1], 0.0, 1e-16);
  assert_close(body[2], 0.0, 1e-16);
  kiwi_params_free(p);
}

static void conversions_round_trip(void **state) {
  (void)state;
  kiwi_params *p = with_beta(37.0);
  const double body[3] = {0.4, -0.25, 1.3};
  double wheels[3], back[3];
  assert_int_equal(kiwi_kinematics_body_to_wheels(p, body, wheels, NULL),
                   KIWI_OK);
  assert_int_equal(kiwi_kinematics_wheels_to_body(p, wheels, back, NULL),
                   KIWI_OK);
  for (int i = 0; i < 3; ++i) {
    assert_close(back[i], body[i], 1e-14);
  }
  /* in place */
  double v[3] = {body[0], body[1], body[2]};
  assert_int_equal(kiwi_kinematics_body_to_wheels(p, v, v, NULL), KIWI_OK);
  for (int i = 0; i < 3; ++i) {
    assert_close(v[i], wheels[i], 1e-15);
  }
  kiwi_params_free(p);
}

/* T_robot(phi_z) = blkdiag(R_G(phi_z), 1) T4, and body <-> global. */
static void global_frame(void **state) {
  (void)state;
  kiwi_params *p = with_beta(60.0);
  double T4[9], T[9];
  assert_int_equal(kiwi_kinematics_body(p, T4, NULL), KIWI_OK);
  const double angles[] = {0.0, 0.3, M_PI / 2.0, -2.0, 7.0};
  for (size_t k = 0; k < sizeof angles / sizeof angles[0]; ++k) {
    double a = angles[k];
    assert_int_equal(kiwi_kinematics_global(p, a, T, NULL), KIWI_OK);
    const double RG[9] = {cos(a), -sin(a), 0, sin(a), cos(a), 0, 0, 0, 1};
    double expected[9];
    product(RG, T4, expected);
    for (int e = 0; e < 9; ++e) {
      assert_close(T[e], expected[e], 1e-15);
    }
    const double wheels[3] = {1.0, -2.0, 0.5};
    double body[3], global[3], via_T[3], back[3];
    assert_int_equal(kiwi_kinematics_wheels_to_body(p, wheels, body, NULL),
                     KIWI_OK);
    assert_int_equal(kiwi_kinematics_body_to_global(a, body, global, NULL),
                     KIWI_OK);
    for (int i = 0; i < 3; ++i) {
      via_T[i] = T[3 * i] * wheels[0] + T[3 * i + 1] * wheels[1] +
                 T[3 * i + 2] * wheels[2];
      assert_close(global[i], via_T[i], 1e-15);
    }
    assert_int_equal(kiwi_kinematics_global_to_body(a, global, back, NULL),
                     KIWI_OK);
    for (int i = 0; i < 3; ++i) {
      assert_close(back[i], body[i], 1e-15);
    }
  }
  /* a quarter turn maps xi onto y */
  const double xi[3] = {1.0, 0.0, 0.5};
  double g[3];
  assert_int_equal(kiwi_kinematics_body_to_global(M_PI / 2.0, xi, g, NULL),
                   KIWI_OK);
  assert_close(g[0], 0.0, 1e-16);
  assert_close(g[1], 1.0, 1e-16);
  assert_close(g[2], 0.5, 0);
  kiwi_params_free(p);
}

static void bad_arguments(void **state) {
  (void)state;
  kiwi_params *p = with_beta(60.0);
  double M[9], v[3] = {0, 0, 0};
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_kinematics_jacobian(NULL, M, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_kinematics_jacobian: params is NULL");
  assert_int_equal(kiwi_kinematics_body(p, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_kinematics_body: T4 is NULL");
  assert_int_equal(kiwi_kinematics_global(p, 0.0, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_kinematics_global(p, (double)NAN, M, &err), KIWI_EARG);
  assert_message_has(err.message, "phi_z is not finite");
  assert_int_equal(kiwi_kinematics_wheels_to_body(p, NULL, v, &err), KIWI_EARG);
  assert_int_equal(kiwi_kinematics_body_to_wheels(p, v, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_kinematics_body_to_global((double)INFINITY, v, v, &err),
                   KIWI_EARG);
  assert_int_equal(kiwi_kinematics_global_to_body(0.0, NULL, v, &err),
                   KIWI_EARG);
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(jacobian_inverts_body),
      cmocka_unit_test(jacobian_is_rolling_constraint),
      cmocka_unit_test(closed_forms),
      cmocka_unit_test(paper_checks),
      cmocka_unit_test(conversions_round_trip),
      cmocka_unit_test(global_frame),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
