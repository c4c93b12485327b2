/*
 * kiwi/layout.h: general layouts of N omni or mecanum wheels. The Kiwi
 * described as a layout reproduces the paper's 9-state model (similarity
 * and transfer functions to 1e-12); the wheel-speed matrix against the
 * ros2 mecanum_drive_controller's formulas and against closed forms of
 * pure translation and rotation; the energy balance of random layouts;
 * exact zeros of symmetric layouts; least squares; refusals.
 */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include "needs_slicot.h"

#include "kiwi.h"
#include "test_util.h"

static kiwi_lti *model_of(const kiwi_params *p) {
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_model_create(&sys, p, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return sys;
}

/* Row-major product C = A B (n x k times k x m). */
static void mul(const double *A, const double *B, double *C, size_t n, size_t k,
                size_t m) {
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < m; ++j) {
      double sum = 0.0;
      for (size_t l = 0; l < k; ++l) {
        sum += A[k * i + l] * B[m * l + j];
      }
      C[m * i + j] = sum;
    }
  }
}

/* The old state is T x_new with T = blkdiag(H, H, I): A_old T = T A_new,
 * B_old = T B_new, C_old T = C_new, to 1e-12 of each matrix. */
static void check_similarity(const kiwi_lti *old, const kiwi_lti *new_,
                             const double H[9]) {
  enum { N = 9 };
  double T[N * N] = {0};
  for (size_t i = 0; i < 3; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      T[N * i + j] = H[3 * i + j];
      T[N * (3 + i) + 3 + j] = H[3 * i + j];
    }
    T[N * (6 + i) + 6 + i] = 1.0;
  }
  double left[N * N], right[N * N], tb[N * 3], ct[12 * N];
  mul(kiwi_lti_data(old, KIWI_LTI_A), T, left, N, N, N);
  mul(T, kiwi_lti_data(new_, KIWI_LTI_A), right, N, N, N);
  assert_array_close(left, right, N * N, 1e-12);
  mul(T, kiwi_lti_data(new_, KIWI_LTI_B), tb, N, N, 3);
  assert_array_close(tb, kiwi_lti_data(old, KIWI_LTI_B), N * 3, 1e-12);
  mul(kiwi_lti_data(old, KIWI_LTI_C), T, ct, 12, N, N);
  assert_array_close(ct, kiwi_lti_data(new_, KIWI_LTI_C), 12 * N, 1e-12);
}

/* Every channel's frequency response to 1e-12 of its output's largest
 * magnitude, on 40 frequencies from 0.01 to 1e4 rad/s; and its num and den
 * to 1e-10 (the polynomial coefficients of a minimal realisation carry the
 * rounding of its reduction, which differs between two bases of the state
 * space by some 1e-11 here). */
static void check_transfer_functions(const kiwi_lti *a, const kiwi_lti *b) {
  enum { W = 40 };
  size_t p = kiwi_lti_output_count(a), m = kiwi_lti_input_count(a);
  double w[W];
  for (size_t k = 0; k < W; ++k) {
    w[k] = pow(10.0, -2.0 + 6.0 * (double)k / (W - 1));
  }
  size_t size = p * m * W;
  double *re = malloc(4 * size * sizeof(double));
  assert_non_null(re);
  double *im = re + size, *re2 = im + size, *im2 = re2 + size;
  assert_int_equal(kiwi_lti_freqresp(a, w, W, re, im, size, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_freqresp(b, w, W, re2, im2, size, NULL), KIWI_OK);
  for (size_t i = 0; i < p; ++i) { /* per output, over its inputs */
    double largest = 0.0, error = 0.0;
    for (size_t at = i * m * W; at < (i + 1) * m * W; ++at) {
      largest = fmax(largest, hypot(re[at], im[at]));
      error = fmax(error, hypot(re[at] - re2[at], im[at] - im2[at]));
    }
    if (!(error <= 1e-12 * largest)) {
      print_error("output %zu: error %.3g of %.3g\n", i, error, largest);
      fail();
    }
  }
  free(re);
  kiwi_transfer *ta = kiwi_test_transfer(a), *tb = kiwi_test_transfer(b);
  size_t cancelled = 0;
  for (size_t i = 0; i < p; ++i) {
    for (size_t j = 0; j < m; ++j) {
      kiwi_tf_view va, vb;
      assert_int_equal(kiwi_transfer_tf(ta, i, j, &va, NULL), KIWI_OK);
      assert_int_equal(kiwi_transfer_tf(tb, i, j, &vb, NULL), KIWI_OK);
      if (va.num_degree != vb.num_degree || va.den_degree != vb.den_degree) {
        /* one basis's staircase cancels a pole at 0 against a zero at 0
         * (phi_1 / u_2 of the Kiwi: dphi_1 has no DC gain from u_2) that
         * the other keeps at 1e-13; the responses agree (above) */
        assert_int_equal(va.num_degree + 1, vb.num_degree);
        assert_int_equal(va.den_degree + 1, vb.den_degree);
        assert_true(fabs(vb.den[vb.den_degree]) <= 1e-12 * fabs(vb.den[0]) ||
                    vb.den[vb.den_degree] == 0.0);
        ++cancelled;
        continue;
      }
      assert_array_close(vb.num, va.num, va.num_degree + 1, 1e-10);
      assert_array_close(vb.den, va.den, va.den_degree + 1, 1e-10);
    }
  }
  assert_true(cancelled <= 6); /* the wheel angles from the other motors */
  kiwi_transfer_free(ta);
  kiwi_transfer_free(tb);
}

/* The paper's Kiwi and the same robot described as a layout. */
static void kiwi_as_layout_is_the_paper_model(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const char *files[] = {NULL, "params/robotino.csv"};
  for (size_t f = 0; f < 2; ++f) {
    kiwi_params *kiwi = NULL;
    if (files[f] == NULL) {
      assert_int_equal(kiwi_params_create_ethon(&kiwi, NULL), KIWI_OK);
    } else {
      kiwi = kiwi_test_load(files[f]);
    }
    kiwi_params *layout = kiwi_test_as_layout(kiwi);
    double J[9], H[9];
    assert_int_equal(kiwi_kinematics_jacobian(kiwi, J, NULL), KIWI_OK);
    assert_int_equal(kiwi_layout_jacobian(layout, H, 9, NULL), KIWI_OK);
    assert_array_close(H, J, 9, 1e-14);
    kiwi_lti *old = model_of(kiwi), *general = model_of(layout);
    assert_int_equal(kiwi_lti_state_count(general), 9);
    assert_int_equal(kiwi_lti_output_count(general), 12);
    check_similarity(old, general, J);
    check_transfer_functions(old, general);
    for (size_t i = 0; i < 12; ++i) {
      assert_string_equal(kiwi_lti_name(old, KIWI_LTI_OUTPUT, i),
                          kiwi_lti_name(general, KIWI_LTI_OUTPUT, i));
    }
    kiwi_lti_free(old);
    kiwi_lti_free(general);
    kiwi_params_free(layout);
    kiwi_params_free(kiwi);
  }
}

/* ros2_controllers' mecanum_drive_controller (its inverse kinematics):
 *   fl = (vx - vy - k w) / r, fr = (vx + vy + k w) / r,
 *   rl = (vx + vy - k w) / r, rr = (vx - vy + k w) / r, k = lx + ly,
 * for wheels at (lx, ly), (lx, -ly), (-lx, ly), (-lx, -ly) driving along
 * x with rollers at -45, +45, +45, -45 deg. */
static void mecanum_matches_ros2_formula(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/youbot-base.csv");
  assert_int_equal(kiwi_layout_wheel_count(p), 4);
  kiwi_wheel fl;
  assert_int_equal(kiwi_layout_wheel(p, 0, &fl, NULL), KIWI_OK);
  double lx = fl.x, ly = fl.y, r = fl.r, k = lx + ly;
  const double bodies[3][3] = {{0.3, 0, 0}, {0, -0.2, 0}, {0.1, 0.25, 0.7}};
  for (size_t b = 0; b < 3; ++b) {
    double vx = bodies[b][0], vy = bodies[b][1], w = bodies[b][2];
    const double want[4] = {(vx - vy - k * w) / r, (vx + vy + k * w) / r,
                            (vx + vy - k * w) / r, (vx - vy + k * w) / r};
    double got[4];
    assert_int_equal(kiwi_layout_body_to_wheels(p, bodies[b], got, 4, NULL),
                     KIWI_OK);
    assert_array_close(got, want, 4, 1e-14);
    double back[3];
    assert_int_equal(kiwi_layout_wheels_to_body(p, got, 4, back, NULL),
                     KIWI_OK);
    assert_array_close(back, bodies[b], 3, 1e-13);
  }
  kiwi_params_free(p);
}

/* A symmetric mecanum base driven by equal voltages goes straight ahead
 * at the closed-form speed, with exactly no sideways or turning part:
 *   v = kt U r / (R B + kt ke / n)     (steady state of one wheel). */
static void mecanum_straight_closed_form(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_params *p = kiwi_test_load("params/youbot-base.csv");
  kiwi_lti *sys = model_of(p);
  size_t n = 4, ny = 3 * n + 3;
  double G[15 * 4];
  assert_int_equal(
      kiwi_lti_dc_gain(sys, NULL, G, sizeof G / sizeof G[0], NULL, NULL),
      KIWI_OK);
  double v[3] = {0, 0, 0};
  for (size_t j = 0; j < n; ++j) {
    for (size_t k = 0; k < 3; ++k) {
      v[k] += G[n * (ny - 3 + k) + j]; /* U = 1 V on every motor */
    }
  }
  kiwi_wheel w;
  assert_int_equal(kiwi_layout_wheel(p, 0, &w, NULL), KIWI_OK);
  double kt = kiwi_test_get(p, "kt_1"), ke = kiwi_test_get(p, "ke_1"),
         R = kiwi_test_get(p, "R_1");
  double B = kiwi_test_get(p, "B_1");
  assert_close(v[0], kt * w.r / (R * B + kt * ke / w.gear), 1e-12);
  assert_true(fabs(v[1]) <= 1e-12 * fabs(v[0]));
  assert_true(fabs(v[2]) <= 1e-12 * fabs(v[0]));
  kiwi_lti_free(sys);
  kiwi_params_free(p);
}

/* The steady body velocity of `file` under the voltages U * pattern, by
 * the model's DC gain. */
static void steady_body(const char *file, const double pattern[4],
                        double body[3]) {
  kiwi_params *p = kiwi_test_load(file);
  kiwi_lti *sys = model_of(p);
  double G[15 * 4];
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, G, 60, NULL, NULL), KIWI_OK);
  for (size_t k = 0; k < 3; ++k) {
    body[k] = 0.0;
    for (size_t j = 0; j < 4; ++j) {
      body[k] += G[4 * (12 + k) + j] * pattern[j];
    }
  }
  kiwi_lti_free(sys);
  kiwi_params_free(p);
}

/* One wheel's steady speed per volt when no wheel loads another (a
 * symmetric pattern): kt / (R B + kt ke / n). */
static double wheel_per_volt(const char *file) {
  kiwi_params *p = kiwi_test_load(file);
  kiwi_wheel w;
  assert_int_equal(kiwi_layout_wheel(p, 0, &w, NULL), KIWI_OK);
  double kt = kiwi_test_get(p, "kt_1"), ke = kiwi_test_get(p, "ke_1"),
         R = kiwi_test_get(p, "R_1");
  double B = kiwi_test_get(p, "B_1");
  kiwi_params_free(p);
  return kt / (R * B + kt * ke / w.gear);
}

/* Pure rotation of the mecanum base (FL, FR, RL, RR at -1, +1, -1, +1 V)
 * turns at r w / (l_x + l_y); pure translation of the omni X (wheels at
 * 45, 135, 225, 315 deg at +1, +1, -1, -1 V) moves along x at r w sqrt(2),
 * each with exactly nothing in the other directions. */
static void pure_rotation_and_translation(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double spin[4] = {-1, 1, -1, 1}, ahead[4] = {1, 1, -1, -1};
  double body[3];
  steady_body("params/youbot-base.csv", spin, body);
  double w = wheel_per_volt("params/youbot-base.csv");
  assert_close(body[2], 0.0475 * w / (0.235 + 0.15), 1e-12);
  assert_true(fabs(body[0]) <= 1e-12 * fabs(body[2]));
  assert_true(fabs(body[1]) <= 1e-12 * fabs(body[2]));
  steady_body("params/omni4-x.csv", ahead, body);
  w = wheel_per_volt("params/omni4-x.csv");
  assert_close(body[0], 0.051 * w * sqrt(2.0), 1e-12);
  assert_true(fabs(body[1]) <= 1e-12 * fabs(body[0]));
  assert_true(fabs(body[2]) <= 1e-12 * fabs(body[0]));
}

/* A four-wheel omni base in X: pure rotation gives every wheel
 * -omega rho / r (each drives clockwise); the channel from a wheel to the
 * velocity it cannot produce is exactly zero in the + layout. */
static void omni_rotation_and_exact_zeros(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/omni4-x.csv");
  kiwi_wheel w;
  assert_int_equal(kiwi_layout_wheel(p, 0, &w, NULL), KIWI_OK);
  double rho = hypot(w.x, w.y), wheels[4];
  const double spin[3] = {0, 0, 1.5};
  assert_int_equal(kiwi_layout_body_to_wheels(p, spin, wheels, 4, NULL),
                   KIWI_OK);
  for (size_t i = 0; i < 4; ++i) {
    assert_close(wheels[i], -1.5 * rho / w.r, 1e-14); /* clockwise drives */
  }
  kiwi_params_free(p);
  /* the + layout: wheel 1 at (d, 0) drives along y only */
  p = kiwi_test_load("params/omni4-x.csv");
  const double plus[4][3] = {
      {0.2, 0, 90}, {0, 0.2, 180}, {-0.2, 0, 270}, {0, -0.2, 0}};
  for (size_t i = 0; i < 4; ++i) {
    kiwi_test_set_wheel(p, "x_", i, plus[i][0]);
    kiwi_test_set_wheel(p, "y_", i, plus[i][1]);
    char name[16];
    snprintf(name, sizeof name, "drive_%zu", i + 1);
    assert_int_equal(
        kiwi_params_set_with_unit(p, name, plus[i][2], "deg", NULL), KIWI_OK);
  }
  double H[12];
  assert_int_equal(kiwi_layout_jacobian(p, H, 12, NULL), KIWI_OK);
  assert_true(H[0] == 0.0 && H[3 * 1 + 1] == 0.0); /* exact, not 6e-17 */
  kiwi_lti *sys = model_of(p);
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  size_t nx = 10;
  /* v_xi' (row 3) does not depend on i_1 (column 6), nor v_eta' on i_2 */
  assert_true(A[nx * 3 + 6] == 0.0);
  assert_true(A[nx * 4 + 7] == 0.0);
  kiwi_lti_free(sys);
  kiwi_params_free(p);
}

/* A uniform number in [0, 1) from a 32-bit LCG (Numerical Recipes'). */
static double uniform(unsigned *seed) {
  *seed = *seed * 1664525u + 1013904223u;
  return (double)(*seed >> 8) / 16777216.0;
}

/* A random layout of n wheels (kt = ke, so that the motors convert power
 * without loss). */
static kiwi_params *random_layout(size_t n, unsigned *seed) {
  kiwi_params *p = kiwi_test_load("params/omni4-x.csv");
  kiwi_test_set(p, "wheels", (double)n);
  for (size_t i = 0; i < n; ++i) {
    double angle = 2.0 * M_PI * ((double)i + 0.3 * uniform(seed)) / (double)n;
    double dist = 0.1 + 0.2 * uniform(seed);
    kiwi_test_set_wheel(p, "x_", i, dist * cos(angle));
    kiwi_test_set_wheel(p, "y_", i, dist * sin(angle));
    kiwi_test_set_wheel(p, "drive_", i, angle + M_PI / 2 + 0.4 * uniform(seed));
    kiwi_test_set_wheel(p, "gamma_", i, 0.6 * uniform(seed) - 0.3);
    kiwi_test_set_wheel(p, "r_", i, 0.03 + 0.03 * uniform(seed));
    kiwi_test_set_wheel(p, "gear_", i, 0.05 + 0.1 * uniform(seed));
    double k = 0.01 + 0.03 * uniform(seed);
    kiwi_test_set_wheel(p, "kt_", i, k);
    kiwi_test_set_wheel(p, "ke_", i, k);
    kiwi_test_set_wheel(p, "L_", i, 1e-4 + 1e-3 * uniform(seed));
    kiwi_test_set_wheel(p, "R_", i, 0.5 + 2.0 * uniform(seed));
    kiwi_test_set_wheel(p, "Theta_", i, 0.001 + 0.02 * uniform(seed));
    kiwi_test_set_wheel(p, "B_", i, 0.01 + 0.5 * uniform(seed));
  }
  return p;
}

/* Power in = copper and viscous losses + the rate of change of the
 * kinetic and magnetic energy, at random states and inputs:
 *   sum u_i i_i = sum R_i i_i^2 + sum (B_i / n_i) w_i^2
 *                 + b . Mt b' + sum L_i i_i i_i',
 * Mt = M_b + H^T diag(Theta_i / n_i) H computed here from H. */
static void energy_balance_of_random_layouts(void **state) {
  (void)state;
  unsigned seed = 7;
  for (size_t n = 3; n <= 8; ++n) {
    kiwi_params *p = random_layout(n, &seed);
    kiwi_lti *sys = model_of(p);
    size_t nx = 6 + n;
    double H[24], Mt[9] = {0};
    assert_int_equal(kiwi_layout_jacobian(p, H, 24, NULL), KIWI_OK);
    double m = kiwi_test_get(p, "m_r"), rr = kiwi_test_get(p, "R_r");
    Mt[0] = Mt[4] = m;
    Mt[8] = 0.5 * m * rr * rr;
    for (size_t i = 0; i < n; ++i) {
      kiwi_wheel w;
      assert_int_equal(kiwi_layout_wheel(p, i, &w, NULL), KIWI_OK);
      char name[16];
      snprintf(name, sizeof name, "Theta_%zu", i + 1);
      double t = kiwi_test_get(p, name) / w.gear;
      for (size_t a = 0; a < 3; ++a) {
        for (size_t b = 0; b < 3; ++b) {
          Mt[3 * a + b] += H[3 * i + a] * t * H[3 * i + b];
        }
      }
    }
    double x[14], u[8], dx[14];
    for (size_t k = 0; k < nx; ++k) {
      x[k] = 2.0 * uniform(&seed) - 1.0;
    }
    for (size_t k = 0; k < n; ++k) {
      u[k] = 24.0 * uniform(&seed) - 12.0;
    }
    const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
    const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
    for (size_t r = 0; r < nx; ++r) {
      dx[r] = 0.0;
      for (size_t c = 0; c < nx; ++c) {
        dx[r] += A[nx * r + c] * x[c];
      }
      for (size_t c = 0; c < n; ++c) {
        dx[r] += B[n * r + c] * u[c];
      }
    }
    double in = 0.0, loss = 0.0, stored = 0.0, scale = 0.0;
    for (size_t a = 0; a < 3; ++a) {
      for (size_t b = 0; b < 3; ++b) {
        stored += x[3 + a] * Mt[3 * a + b] * dx[3 + b];
      }
    }
    for (size_t i = 0; i < n; ++i) {
      kiwi_wheel w;
      assert_int_equal(kiwi_layout_wheel(p, i, &w, NULL), KIWI_OK);
      char name[16];
      double wheel =
          H[3 * i] * x[3] + H[3 * i + 1] * x[4] + H[3 * i + 2] * x[5];
      double cur = x[6 + i];
      snprintf(name, sizeof name, "R_%zu", i + 1);
      double copper = kiwi_test_get(p, name) * cur * cur;
      snprintf(name, sizeof name, "B_%zu", i + 1);
      double viscous = kiwi_test_get(p, name) / w.gear * wheel * wheel;
      snprintf(name, sizeof name, "L_%zu", i + 1);
      double magnetic = kiwi_test_get(p, name) * cur * dx[6 + i];
      in += u[i] * cur;
      loss += copper + viscous;
      stored += magnetic;
      scale += fabs(u[i] * cur) + copper + viscous;
    }
    assert_true(fabs(in - loss - stored) <= 1e-9 * scale);
    kiwi_lti_free(sys);
    kiwi_params_free(p);
  }
}

/* Four omni wheels that all drive along x cannot move the body sideways:
 * refused, naming v_eta. */
static void rank_deficient_layout_refused(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/omni4-x.csv");
  for (size_t i = 0; i < 4; ++i) {
    kiwi_test_set_wheel(p, "drive_", i, 0.0);
  }
  kiwi_error err = KIWI_ERROR_INIT;
  double H[12];
  assert_int_equal(kiwi_layout_jacobian(p, H, 12, &err), KIWI_EPARAM);
  assert_message_has(err.message, "cannot drive the body velocity");
  assert_message_has(err.message, "(v_xi, v_eta, omega) = (0 m/s, ");
  assert_message_has(err.message, "1 m/s, 0 rad/s)");
  kiwi_lti *sys = (kiwi_lti *)&sys;
  assert_int_equal(kiwi_model_create(&sys, p, &err), KIWI_EPARAM);
  assert_null(sys);
  kiwi_params_free(p);
}

/* Least squares: speeds a rigid body cannot give are fitted as
 * (H^T H)^-1 H^T w, solved here by Cramer's rule. */
static void least_squares_body_velocity(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/omni4-x.csv");
  double H[12], w[4] = {3.0, -1.0, 2.5, 0.5}, b[3];
  assert_int_equal(kiwi_layout_jacobian(p, H, 12, NULL), KIWI_OK);
  assert_int_equal(kiwi_layout_wheels_to_body(p, w, 4, b, NULL), KIWI_OK);
  double N[9] = {0}, y[3] = {0};
  for (size_t i = 0; i < 4; ++i) {
    for (size_t a = 0; a < 3; ++a) {
      y[a] += H[3 * i + a] * w[i];
      for (size_t c = 0; c < 3; ++c) {
        N[3 * a + c] += H[3 * i + a] * H[3 * i + c];
      }
    }
  }
  double det = N[0] * (N[4] * N[8] - N[5] * N[7]) -
               N[1] * (N[3] * N[8] - N[5] * N[6]) +
               N[2] * (N[3] * N[7] - N[4] * N[6]);
  for (size_t c = 0; c < 3; ++c) {
    double M[9];
    memcpy(M, N, sizeof M);
    for (size_t a = 0; a < 3; ++a) {
      M[3 * a + c] = y[a];
    }
    double dc = M[0] * (M[4] * M[8] - M[5] * M[7]) -
                M[1] * (M[3] * M[8] - M[5] * M[6]) +
                M[2] * (M[3] * M[7] - M[4] * M[6]);
    assert_close(b[c], dc / det, 1e-12);
  }
  kiwi_params_free(p);
}

/* The shipped layout files and the CLI's model of one. */
static void shipped_layouts(void **state) {
  (void)state;
  const char *files[] = {"params/youbot-base.csv", "params/omni4-x.csv",
                         "params/kiwi-unequal.csv", "params/robotino4.csv"};
  const size_t wheels[] = {4, 4, 3, 3};
  for (size_t f = 0; f < 4; ++f) {
    kiwi_params *p = kiwi_test_load(files[f]);
    assert_int_equal(kiwi_layout_wheel_count(p), wheels[f]);
    kiwi_lti *sys = model_of(p);
    assert_int_equal(kiwi_lti_state_count(sys), 6 + wheels[f]);
    assert_int_equal(kiwi_lti_input_count(sys), wheels[f]);
    assert_int_equal(kiwi_lti_output_count(sys), 3 * wheels[f] + 3);
    kiwi_lti_free(sys);
    kiwi_params_free(p);
  }
}

/* What a layout file may not say, and the Kiwi-only functions refusing a
 * layout. */
static void bad_layouts(void **state) {
  (void)state;
  static const struct {
    const char *text, *needle;
  } cases[] = {
      {"wheels,4,1,\nm_r,1,kg,\nR_r,0.1,m,\nn_1,0.1,1,\nx_1,0.1,m,\n",
       "y_1: required parameter is missing for "
       "wheel 1 of 4"},
      {"wheels,2,1,\n", "wheels: must be a whole number from 3 to 8"},
      {"wheels,3.5,1,\n", "wheels: must be a whole number from 3 to 8"},
      {"x_1,0.1,m,\n", "x_1: a parameter of the general layouts"},
      {"L,0.001,H,\n", "L: a parameter of the general layouts"},
      {"gamma_1,90,deg,\n", "gamma_1: must be strictly between"},

  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    char text[512];
    snprintf(text, sizeof text, "name,value,unit,description\n%s",
             cases[k].text);
    kiwi_params *p = NULL;
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_params_parse(&p, text, strlen(text), "x.csv", &err),
                     KIWI_EPARAM);
    assert_null(p);
    assert_message_has(err.message, cases[k].needle);
  }
  /* a wheel so far out that its row of H overflows: refused, not NaN */
  kiwi_params *far = kiwi_test_load("params/kiwi-unequal.csv");
  kiwi_test_set(far, "x_1", 1e308);
  kiwi_test_set(far, "r_1", 1e-10);
  kiwi_error err = KIWI_ERROR_INIT;
  double H[9], body[3] = {0, 0, (double)NAN}, speeds[3];
  assert_int_equal(kiwi_layout_jacobian(far, H, 9, &err), KIWI_EPARAM);
  assert_message_has(err.message, "wheel 1: its row of H overflows");
  kiwi_lti *nothing = NULL;
  assert_int_equal(kiwi_model_create(&nothing, far, &err), KIWI_EPARAM);
  kiwi_params_free(far);
  far = kiwi_test_load("params/kiwi-unequal.csv");
  assert_int_equal(kiwi_layout_body_to_wheels(far, body, speeds, 3, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "body[2] is not finite");
  kiwi_params_free(far);
  kiwi_params *p = kiwi_test_load("params/youbot-base.csv");
  double J[9];
  assert_int_equal(kiwi_kinematics_jacobian(p, J, &err), KIWI_EPARAM);
  assert_message_has(err.message, "a general layout of 4 wheels");
  kiwi_extended_options floor = KIWI_EXTENDED_OPTIONS_INIT;
  floor.floor = 1;
  kiwi_test_set(p, "b_roller", 2.0); /* the Kiwi's rollers alone */
  double t[2] = {0.0, 0.1}, y[2 * 18];
  double u[4] = {1, 1, 1, 1};
  kiwi_input in = kiwi_input_constant(u);
  assert_int_equal(kiwi_extended_simulate(p, &floor, NULL, &in, t, 2, NULL, y,
                                          36, NULL, 0, &err),
                   KIWI_EPARAM);
  assert_message_has(err.message, "b_roller = 2: the roller friction");
  kiwi_test_set(p, "b_roller", 0.0);
  assert_int_equal(kiwi_params_set(p, "l", 0.3, &err), KIWI_EPARAM);
  assert_message_has(err.message, "l: not a parameter of this robot");
  assert_int_equal(kiwi_layout_wheel(p, 4, &(kiwi_wheel){0}, &err), KIWI_EARG);
  double w[3] = {0};
  assert_int_equal(kiwi_layout_wheels_to_body(p, w, 3, w, &err), KIWI_EARG);
  assert_message_has(err.message, "count 3: the layout has 4 wheels");
  kiwi_params_free(p);
}

/* The Kiwi with friction written as a layout: its extended model (wheel
 * speeds, currents, pose) is the Kiwi's extended model, over 1 s of
 * uneven voltages. */
static void extended_kiwi_as_layout(void **state) {
  (void)state;
  kiwi_params *kiwi = kiwi_test_load("params/robotino.csv");
  const char *names[3] = {"Tc_1", "Tc_2", "Tc_3"};
  for (size_t i = 0; i < 3; ++i) {
    kiwi_test_set(kiwi, names[i], 0.02 + 0.01 * (double)i);
  }
  kiwi_test_set(kiwi, "Ts_2", 0.05);
  kiwi_params *layout = kiwi_test_as_layout(kiwi);
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.friction = 1;
  enum { STEPS = 21 };
  double t[STEPS], a[STEPS * 15], b[STEPS * 15];
  for (size_t k = 0; k < STEPS; ++k) {
    t[k] = 0.05 * (double)k;
  }
  const double u[3] = {6.0, -3.0, 4.5};
  kiwi_input in = kiwi_input_constant(u);
  kiwi_sim_options sim = KIWI_SIM_OPTIONS_INIT;
  sim.rtol = 1e-10;
  sim.atol = 1e-12;
  assert_int_equal(kiwi_extended_simulate(kiwi, &ext, NULL, &in, t, STEPS, &sim,
                                          a, STEPS * 15, NULL, 0, NULL),
                   KIWI_OK);
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_extended_simulate(layout, &ext, NULL, &in, t, STEPS, &sim,
                                      b, STEPS * 15, NULL, 0, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  /* the same outputs: wheel angles, speeds, currents, body velocity, pose */
  double worst = 0.0, scale = 0.0;
  for (size_t k = 0; k < STEPS * 15; ++k) {
    worst = fmax(worst, fabs(a[k] - b[k]));
    scale = fmax(scale, fabs(a[k]));
  }
  assert_true(worst <= 1e-6 * scale);
  kiwi_params_free(layout);
  kiwi_params_free(kiwi);
}

/* A symmetric mecanum base on equal voltages with Coulomb friction Tc at
 * every wheel reaches the closed-form speed of one wheel,
 *   w = (kt U / (n R) - Tc) / (B / n + kt ke / (n^2 R)),
 * straight ahead, the pose x = its integral and y = phi_z = 0. */
static void extended_mecanum_closed_form(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/youbot-base.csv");
  for (size_t i = 0; i < 4; ++i) {
    kiwi_test_set_wheel(p, "Tc_", i, 0.05);
  }
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.friction = 1;
  double t[2] = {0.0, 3.0}, y[2 * 18];
  const double u[4] = {12, 12, 12, 12};
  kiwi_input in = kiwi_input_constant(u);
  assert_int_equal(kiwi_extended_simulate(p, &ext, NULL, &in, t, 2, NULL, y, 36,
                                          NULL, 0, NULL),
                   KIWI_OK);
  kiwi_wheel w;
  assert_int_equal(kiwi_layout_wheel(p, 0, &w, NULL), KIWI_OK);
  double kt = kiwi_test_get(p, "kt_1"), ke = kiwi_test_get(p, "ke_1"),
         R = kiwi_test_get(p, "R_1");
  double B = kiwi_test_get(p, "B_1"), n = w.gear;
  double speed = (kt * 12.0 / (n * R) - 0.05) / (B / n + kt * ke / (n * n * R));
  const double *end = y + 18;
  assert_close(end[4], speed, 1e-6);        /* dphi_1 */
  assert_close(end[12], speed * w.r, 1e-6); /* v_xi */
  assert_true(fabs(end[13]) < 1e-12 && fabs(end[14]) < 1e-12);
  assert_true(end[15] > 0.0 && fabs(end[16]) < 1e-12 && fabs(end[17]) < 1e-12);
  kiwi_params_free(p);
}

/* The body-velocity laws of layouts of 3 and 4 wheels at 1 kHz (PI per
 * wheel after the inverse kinematics H, LQI, LQG from the wheel speeds
 * alone with the least-squares body velocity): a step of the body
 * velocity is tracked within 0.1 % after 2 s, on the linear model and on
 * the extended one with Coulomb friction. */
static void body_laws_of_layouts(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const char *files[] = {"params/youbot-base.csv", "params/kiwi-unequal.csv"};
  const double body[3] = {0.02, -0.01, 0.05};
  kiwi_input ref = kiwi_input_constant(body);
  enum { SAMPLES = 2001 };
  static double y[SAMPLES * 18], u[SAMPLES * 4];
  for (size_t f = 0; f < 2; ++f) {
    kiwi_params *p = kiwi_test_load(files[f]);
    kiwi_lti *model = model_of(p);
    size_t n = kiwi_layout_wheel_count(p), ny = 3 * n + 3;
    for (int design = 0; design < 3; ++design) {
      kiwi_body_options o = KIWI_BODY_OPTIONS_INIT;
      o.design = (kiwi_body_design)design;
      kiwi_lti *law = NULL;
      kiwi_error err = KIWI_ERROR_INIT;
      int status = kiwi_body_law(&law, p, 0.001, &o, &err);
      if (status != KIWI_OK) {
        print_error("%s %d: %s\n", files[f], design, err.message);
      }
      assert_int_equal(status, KIWI_OK);
      assert_int_equal(kiwi_lti_input_count(law), 3 + ny);
      assert_int_equal(kiwi_lti_output_count(law), n);
      assert_string_equal(kiwi_lti_name(law, KIWI_LTI_INPUT, 3 + ny - 1),
                          "omega");
      assert_int_equal(kiwi_loop_simulate(model, NULL, NULL, law, 3, &ref,
                                          SAMPLES, NULL, y, SAMPLES * ny, u,
                                          SAMPLES * n, &err),
                       KIWI_OK);
      const double *last = y + (SAMPLES - 1) * ny + 3 * n;
      for (size_t k = 0; k < 3; ++k) {
        assert_true(fabs(last[k] - body[k]) < 1e-3 * fabs(body[k]));
      }
      /* the extended model with 0.01 N m of Coulomb friction per wheel */
      kiwi_params *rough = NULL;
      assert_int_equal(kiwi_params_copy(&rough, p, NULL), KIWI_OK);
      for (size_t i = 0; i < n; ++i) {
        kiwi_test_set_wheel(rough, "Tc_", i, 0.01);
      }
      kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
      ext.friction = 1;
      assert_int_equal(kiwi_loop_simulate(NULL, rough, &ext, law, 3, &ref,
                                          SAMPLES, NULL, y, SAMPLES * (ny + 3),
                                          NULL, 0, &err),
                       KIWI_OK);
      last = y + (SAMPLES - 1) * (ny + 3) + 3 * n;
      for (size_t k = 0; k < 3; ++k) {
        assert_true(fabs(last[k] - body[k]) < 1e-2 * fabs(body[k]));
      }
      kiwi_params_free(rough);
      kiwi_lti_free(law);
    }
    kiwi_lti_free(model);
    kiwi_params_free(p);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(kiwi_as_layout_is_the_paper_model),
      cmocka_unit_test(mecanum_matches_ros2_formula),
      cmocka_unit_test(mecanum_straight_closed_form),
      cmocka_unit_test(omni_rotation_and_exact_zeros),
      cmocka_unit_test(pure_rotation_and_translation),
      cmocka_unit_test(energy_balance_of_random_layouts),
      cmocka_unit_test(rank_deficient_layout_refused),
      cmocka_unit_test(least_squares_body_velocity),
      cmocka_unit_test(shipped_layouts),
      cmocka_unit_test(bad_layouts),
      cmocka_unit_test(extended_kiwi_as_layout),
      cmocka_unit_test(extended_mecanum_closed_form),
      cmocka_unit_test(body_laws_of_layouts),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
