/*
 * kiwi/core.h, the freestanding core, on the host: its kinematics against
 * the library's (the same bits for the Kiwi), its odometry against closed
 * forms, its state-space step against kiwi_stepper, its law's limits and
 * anti-windup against a windup that a plain PI shows, kiwi_lti_antiwindup
 * against the PI's closed form, kiwi_controller_set_limits against the
 * core, and every bad argument. tests/firmware runs the same core on an
 * emulated Cortex-M4.
 */
#include <math.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

/* The core's Kiwi kinematics are the library's, bit for bit, and J T = I. */
static void kiwi_kinematics_are_the_library_s(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/robotino.csv");
  kiwi_core_kinematics k;
  const char *why = NULL;
  assert_int_equal(kiwi_core_kinematics_kiwi(&k, kiwi_test_get(p, "r"),
                                             kiwi_test_get(p, "l"),
                                             kiwi_test_get(p, "beta"), &why),
                   KIWI_CORE_OK);
  double J[9], T[9];
  assert_int_equal(kiwi_kinematics_jacobian(p, J, NULL), KIWI_OK);
  assert_int_equal(kiwi_kinematics_body(p, T, NULL), KIWI_OK);
  assert_int_equal(k.wheels, 3);
  assert_memory_equal(k.to_wheels, J, sizeof J);
  assert_memory_equal(k.to_body, T, sizeof T);
  const double body[3] = {0.3, -0.1, 0.7};
  double w[3], back[3], lib[3];
  kiwi_core_body_to_wheels(&k, body, w);
  assert_int_equal(kiwi_kinematics_body_to_wheels(p, body, lib, NULL), KIWI_OK);
  assert_array_close(w, lib, 3, 1e-15);
  kiwi_core_wheels_to_body(&k, w, back);
  assert_array_close(back, body, 3, 1e-14);
  kiwi_params_free(p);
}

/* A four-wheel layout from the host's matrices: T J = I (T is J's least
 * squares inverse), and the products are the library's. */
static void layout_kinematics_from_the_host(void **state) {
  (void)state;
  kiwi_params *p = kiwi_test_load("params/omni4-x.csv");
  double J[4 * 3], T[3 * 4];
  assert_int_equal(kiwi_layout_jacobian(p, J, 12, NULL), KIWI_OK);
  for (size_t j = 0; j < 4; ++j) {
    double unit[4] = {0.0}, body[3];
    unit[j] = 1.0;
    assert_int_equal(kiwi_layout_wheels_to_body(p, unit, 4, body, NULL),
                     KIWI_OK);
    for (size_t r = 0; r < 3; ++r) {
      T[r * 4 + j] = body[r];
    }
  }
  kiwi_core_kinematics k;
  assert_int_equal(kiwi_core_kinematics_set(&k, 4, J, T, NULL), KIWI_CORE_OK);
  const double body[3] = {-0.2, 0.25, 1.5};
  double w[4], back[3], lib[4];
  kiwi_core_body_to_wheels(&k, body, w);
  assert_int_equal(kiwi_layout_body_to_wheels(p, body, lib, 4, NULL), KIWI_OK);
  assert_array_close(w, lib, 4, 1e-14);
  kiwi_core_wheels_to_body(&k, w, back);
  assert_array_close(back, body, 3, 1e-13);
  kiwi_params_free(p);
}

/* Straight lines and turns on the spot are exact; a circle at constant
 * body velocity (v, 0, w) closes after 2 pi / w with the second-order
 * error of the midpoint heading. */
static void odometry_closed_forms(void **state) {
  (void)state;
  kiwi_core_odometry o;
  const double start[3] = {1.0, -2.0, 0.5};
  kiwi_core_odometry_init(&o, start);
  const double ahead[3] = {0.2, 0.1, 0.0};
  for (int k = 0; k <= 100; ++k) {
    kiwi_core_odometry_step(&o, ahead, 0.01);
  }
  /* 1 s at (0.2, 0.1) m/s in the body, turned by 0.5 rad */
  assert_close(o.pose[0], 1.0 + 0.2 * cos(0.5) - 0.1 * sin(0.5), 1e-14);
  assert_close(o.pose[1], -2.0 + 0.2 * sin(0.5) + 0.1 * cos(0.5), 1e-14);
  assert_close(o.pose[2], 0.5, 0.0);
  kiwi_core_odometry_init(&o, NULL);
  const double spin[3] = {0.0, 0.0, 2.0};
  for (int k = 0; k <= 50; ++k) {
    kiwi_core_odometry_step(&o, spin, 0.02);
  }
  assert_close(o.pose[2], 2.0, 1e-14);
  assert_close(o.pose[0], 0.0, 0.0);
  const double w = 1.0, v = 0.5, dt = 1e-3;
  int steps = (int)lround(2.0 * M_PI / w / dt);
  const double turn[3] = {v, 0.0, w};
  kiwi_core_odometry_init(&o, NULL);
  for (int k = 0; k <= steps; ++k) {
    kiwi_core_odometry_step(&o, turn, 2.0 * M_PI / w / steps);
  }
  /* the chord of each step is 2 (v / w) sin(w dt / 2) long, not v dt: the
   * radius is off by O(dt^2), the circle still closes */
  assert_true(hypot(o.pose[0], o.pose[1]) < 1e-9);
}

/* The core's step is the library's stepper on the Ethon's ZOH model. */
static void lti_step_is_the_stepper(void **state) {
  (void)state;
  kiwi_lti *plant = kiwi_test_model(NULL), *d = NULL;
  assert_int_equal(kiwi_lti_c2d(&d, plant, 0.01, NULL, NULL), KIWI_OK);
  size_t n = kiwi_lti_state_count(d), m = kiwi_lti_input_count(d),
         p = kiwi_lti_output_count(d);
  kiwi_core_lti core;
  double memory[64];
  assert_true(kiwi_core_lti_memory(n) <= 64);
  assert_int_equal(
      kiwi_core_lti_init(&core, n, m, p, kiwi_lti_data(d, KIWI_LTI_A),
                         kiwi_lti_data(d, KIWI_LTI_B),
                         kiwi_lti_data(d, KIWI_LTI_C),
                         kiwi_lti_data(d, KIWI_LTI_D), memory, 64, NULL),
      KIWI_CORE_OK);
  kiwi_stepper *st = NULL;
  assert_int_equal(kiwi_stepper_create(&st, d, NULL), KIWI_OK);
  double y1[16], y2[16], scale = 0.0, worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    double u[3] = {12.0 * sin(0.01 * k), -6.0, 3.0 * cos(0.03 * k)};
    kiwi_core_lti_step(&core, u, y1);
    kiwi_stepper_step(st, u, y2);
    for (size_t i = 0; i < p; ++i) {
      scale = fmax(scale, fabs(y2[i]));
      worst = fmax(worst, fabs(y1[i] - y2[i]));
    }
  }
  assert_true(worst <= 1e-12 * scale);
  kiwi_core_lti_reset(&core);
  for (size_t i = 0; i < n; ++i) {
    assert_true(core.x[i] == 0.0);
  }
  kiwi_stepper_free(st);
  kiwi_lti_free(d);
  kiwi_lti_free(plant);
}

/* A PI law (kp 2, ki 5 at T = 0.1 s) on y+ = 0.9 y + 0.1 u, u limited to
 * [-1.5, 1.5], a unit step: returns the overshoot of y above 1 and checks
 * the limits held. */
static double pi_overshoot(const double *w, unsigned long *saturated) {
  const double kp = 2.0, ki = 5.0, ts = 0.1;
  const size_t measured = 0;
  kiwi_lti *pi = NULL;
  assert_int_equal(
      kiwi_controller_pi_law(&pi, 1, &kp, &ki, &measured, 1, ts, NULL),
      KIWI_OK);
  kiwi_core_law law;
  double memory[8];
  const double lower = -1.5, upper = 1.5;
  assert_int_equal(
      kiwi_core_law_init(
          &law, kiwi_lti_state_count(pi), 2, 1, kiwi_lti_data(pi, KIWI_LTI_A),
          kiwi_lti_data(pi, KIWI_LTI_B), kiwi_lti_data(pi, KIWI_LTI_C),
          kiwi_lti_data(pi, KIWI_LTI_D), &lower, &upper, w, memory, 8, NULL),
      KIWI_CORE_OK);
  double y = 0.0, peak = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double e[2] = {1.0, y};
    double u = 0.0;
    kiwi_core_law_step(&law, e, &u);
    assert_true(u >= lower && u <= upper);
    y = 0.9 * y + 0.1 * u;
    peak = fmax(peak, y);
  }
  assert_close(y, 1.0, 1e-6); /* the integral action settles either way */
  *saturated = law.saturated;
  kiwi_lti_free(pi);
  return peak - 1.0;
}

/* The PI's anti-windup gain has a closed form, W = 1 / C (its one state
 * then follows A - W C = 0), and it cuts the overshoot that windup makes. */
static void antiwindup_of_a_pi(void **state) {
  (void)state;
  const double kp = 2.0, ki = 5.0, ts = 0.1;
  const size_t measured = 0;
  kiwi_lti *pi = NULL;
  assert_int_equal(
      kiwi_controller_pi_law(&pi, 1, &kp, &ki, &measured, 1, ts, NULL),
      KIWI_OK);
  double W = 0.0, radius = 1.0;
  assert_int_equal(kiwi_lti_antiwindup(pi, NULL, 0, NULL, NULL), 1);
  assert_int_equal(kiwi_lti_antiwindup(pi, &W, 1, &radius, NULL), KIWI_OK);
  assert_close(W, 1.0 / kiwi_lti_data(pi, KIWI_LTI_C)[0], 1e-15);
  assert_true(radius <= 1e-15);
  unsigned long plain_limited = 0, aw_limited = 0;
  double plain = pi_overshoot(NULL, &plain_limited);
  double conditioned = pi_overshoot(&W, &aw_limited);
  assert_true(plain_limited > 0 && aw_limited > 0);
  /* windup: the plain PI overshoots by far more */
  assert_true(plain > 0.2);
  assert_true(conditioned < 0.5 * plain);
  kiwi_lti_free(pi);
}

/* Without limits the core law is the plain step, and kiwi_controller with
 * limits takes the core's arithmetic: both on the Ethon's LQI law. */
static void controller_limits_are_the_core_s(void **state) {
  KIWI_TEST_NEEDS_SLICOT(); /* the LQI law */
  (void)state;
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  kiwi_lti *law = NULL;
  assert_int_equal(kiwi_body_law(&law, p, 0.01, NULL, NULL), KIWI_OK);
  size_t n = kiwi_lti_state_count(law), m = kiwi_lti_input_count(law),
         out = kiwi_lti_output_count(law);
  double W[64], radius = 0.0;
  assert_int_equal(kiwi_lti_antiwindup(law, W, 64, &radius, NULL), KIWI_OK);
  assert_true(radius < 1.0);
  const double lower[3] = {-6.0, -6.0, -6.0}, upper[3] = {6.0, 6.0, 6.0};
  kiwi_controller *c = NULL;
  assert_int_equal(kiwi_controller_create(&c, law, 3, NULL), KIWI_OK);
  assert_int_equal(kiwi_controller_set_limits(c, lower, upper, W, NULL),
                   KIWI_OK);
  kiwi_core_law core;
  double memory[128];
  assert_int_equal(
      kiwi_core_law_init(
          &core, n, m, out, kiwi_lti_data(law, KIWI_LTI_A),
          kiwi_lti_data(law, KIWI_LTI_B), kiwi_lti_data(law, KIWI_LTI_C),
          kiwi_lti_data(law, KIWI_LTI_D), lower, upper, W, memory, 128, NULL),
      KIWI_CORE_OK);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    double e[15] = {0.3, -0.2, 1.0};
    for (size_t i = 3; i < m; ++i) {
      e[i] = 0.5 * sin(0.05 * k + (double)i);
    }
    double u1[3], u2[3];
    kiwi_core_law_step(&core, e, u1);
    kiwi_controller_step(c, e, e + 3, u2);
    for (size_t i = 0; i < out; ++i) {
      assert_true(u1[i] >= -6.0 && u1[i] <= 6.0);
      worst = fmax(worst, fabs(u1[i] - u2[i]));
    }
  }
  assert_true(worst <= 1e-11);
  assert_true(core.saturated > 0);
  assert_int_equal(kiwi_controller_saturated_count(c), core.saturated);
  /* all NULL: the limits are gone */
  assert_int_equal(kiwi_controller_set_limits(c, NULL, NULL, NULL, NULL),
                   KIWI_OK);
  kiwi_controller_free(c);
  kiwi_lti_free(law);
  kiwi_params_free(p);
}

/* call's status is KIWI_CORE_EARG and the reason it set names needle; a
 * macro, so that the call has set why before why is read */
#define expect_refusal(call, why, needle)                                      \
  do {                                                                         \
    (why) = NULL;                                                              \
    int status_ = (call);                                                      \
    assert_int_equal(status_, KIWI_CORE_EARG);                                 \
    assert_non_null(why);                                                      \
    assert_message_has((why), (needle));                                       \
  } while (0)

static void bad_arguments(void **state) {
  (void)state;
  kiwi_core_kinematics k;
  const char *why = NULL;
  expect_refusal(kiwi_core_kinematics_kiwi(NULL, 0.1, 0.2, 0.5, &why), why,
                 "k is NULL");
  expect_refusal(kiwi_core_kinematics_kiwi(&k, 0.0, 0.2, 0.5, &why), why,
                 "radius");
  expect_refusal(kiwi_core_kinematics_kiwi(&k, (double)NAN, 0.2, 0.5, &why),
                 why, "radius");
  expect_refusal(
      kiwi_core_kinematics_kiwi(&k, 0.1, (double)INFINITY, 0.5, &why), why,
      "l must");
  expect_refusal(kiwi_core_kinematics_kiwi(&k, 0.1, 0.2, 1.6, &why), why,
                 "beta");
  assert_int_equal(kiwi_core_kinematics_kiwi(&k, 0.1, 0.2, -1.0, NULL),
                   KIWI_CORE_EARG); /* why may be NULL */
  double J[27] = {0}, T[27] = {0};
  expect_refusal(kiwi_core_kinematics_set(&k, 9, J, T, &why), why,
                 "wheels must be 1 to");
  expect_refusal(kiwi_core_kinematics_set(&k, 3, NULL, T, &why), why, "NULL");
  J[4] = (double)NAN;
  expect_refusal(kiwi_core_kinematics_set(&k, 3, J, T, &why), why,
                 "not finite");
  kiwi_core_lti s;
  double a = 0.5, b = 1.0, c = 1.0, d = 0.0, memory[4];
  expect_refusal(
      kiwi_core_lti_init(&s, 1, 1, 1, &a, &b, &c, &d, memory, 1, &why), why,
      "memory_size");
  expect_refusal(
      kiwi_core_lti_init(&s, 1, 0, 1, &a, &b, &c, &d, memory, 4, &why), why,
      "m and p");
  expect_refusal(
      kiwi_core_lti_init(&s, 1, 1, 1, NULL, &b, &c, &d, memory, 4, &why), why,
      "a, b or c is NULL");
  expect_refusal(kiwi_core_lti_init(&s, 1, 1, 1, &a, &b, &c, &d, NULL, 4, &why),
                 why, "memory is NULL");
  double inf = (double)INFINITY;
  expect_refusal(
      kiwi_core_lti_init(&s, 1, 1, 1, &a, &b, &inf, &d, memory, 4, &why), why,
      "b or c is not finite");
  /* n = 0: a static gain needs no matrices but D */
  assert_int_equal(
      kiwi_core_lti_init(&s, 0, 1, 1, NULL, NULL, NULL, &d, memory, 1, &why),
      KIWI_CORE_OK);
  kiwi_core_law law;
  double lo = 1.0, hi = -1.0, nan = (double)NAN;
  expect_refusal(kiwi_core_law_init(&law, 1, 1, 1, &a, &b, &c, &d, &lo, &hi,
                                    NULL, memory, 4, &why),
                 why, "lower limit is above");
  expect_refusal(kiwi_core_law_init(&law, 1, 1, 1, &a, &b, &c, &d, &nan, NULL,
                                    NULL, memory, 4, &why),
                 why, "NaN");
  expect_refusal(kiwi_core_law_init(&law, 1, 1, 1, &a, &b, &c, &d, NULL, NULL,
                                    &nan, memory, 4, &why),
                 why, "w is not finite");
  expect_refusal(kiwi_core_law_init(&law, 1, 1, 1, &a, &b, &c, &d, NULL, NULL,
                                    NULL, memory, 2, &why),
                 why, "kiwi_core_law_memory");
  /* the host's functions */
  kiwi_error err = KIWI_ERROR_INIT;
  const double one = 1.0;
  kiwi_lti *cont = NULL;
  assert_int_equal(
      kiwi_lti_create(&cont, 1, 1, 1, 0.0, &one, &one, &one, NULL, NULL),
      KIWI_OK);
  double W = 0.0;
  assert_int_equal(kiwi_lti_antiwindup(cont, &W, 1, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_lti_antiwindup: the law must be");
  assert_int_equal(kiwi_lti_antiwindup(NULL, &W, 1, NULL, &err), KIWI_EARG);
  /* x+ = 2 x + e, u = 0.001 x: W = 1000 leaves 2 - 1 = 1, not stable */
  const double two = 2.0, tiny = 1e-3;
  kiwi_lti *unstable = NULL;
  assert_int_equal(
      kiwi_lti_create(&unstable, 1, 1, 1, 0.1, &two, &one, &tiny, NULL, NULL),
      KIWI_OK);
  double radius = 0.0;
  assert_int_equal(kiwi_lti_antiwindup(unstable, &W, 1, &radius, &err),
                   KIWI_ENUMERIC);
  assert_close(radius, 1.0, 1e-12);
  assert_message_has(err.message, "give a W of your own");
  assert_int_equal(kiwi_lti_antiwindup(unstable, &W, 0, NULL, &err),
                   KIWI_ESIZE); /* W given, no room */
  assert_message_has(err.message, "W");
  kiwi_controller *ctl = NULL;
  assert_int_equal(kiwi_controller_create(&ctl, unstable, 0, NULL), KIWI_OK);
  assert_int_equal(kiwi_controller_set_limits(ctl, &lo, &hi, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "lower[0] = 1 is above upper[0] = -1");
  assert_int_equal(kiwi_controller_set_limits(ctl, NULL, NULL, &nan, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "W[0] is nan");
  assert_int_equal(kiwi_controller_set_limits(NULL, NULL, NULL, NULL, &err),
                   KIWI_EARG);
  assert_int_equal(kiwi_controller_saturated_count(NULL), 0);
  kiwi_controller_free(ctl);
  kiwi_lti_free(unstable);
  kiwi_lti_free(cont);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(kiwi_kinematics_are_the_library_s),
      cmocka_unit_test(layout_kinematics_from_the_host),
      cmocka_unit_test(odometry_closed_forms),
      cmocka_unit_test(lti_step_is_the_stepper),
      cmocka_unit_test(antiwindup_of_a_pi),
      cmocka_unit_test(controller_limits_are_the_core_s),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
