/*
 * Controllers and the sampled-data loop: the controller object equals its
 * law's recursion; the PI law its closed form; the loop, at the sample
 * instants, equals the discrete closed loop of the zero-order-hold plant
 * and the controller (exact for an LTI plant, to CVODE's tolerance), with
 * and without delay; the Ethon's body-velocity laws track a reference on
 * the nominal and the extended model; every bad input.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

/* The PI law: u[j] = kp e[j] + ki T sum_{i<j} e[i] for a constant error. */
static void pi_law_closed_form(void **state) {
  (void)state;
  const double kp[2] = {2.0, 3.0}, ki[2] = {10.0, 20.0};
  const size_t measured[2] = {1, 0};
  kiwi_lti *law = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_controller_pi_law(&law, 2, kp, ki, measured, 3, 0.01, &err),
      KIWI_OK);
  assert_string_equal(kiwi_lti_name(law, KIWI_LTI_INPUT, 2), "y_1");
  kiwi_controller *c = NULL;
  assert_int_equal(kiwi_controller_create(&c, law, 2, &err), KIWI_OK);
  assert_int_equal(kiwi_controller_reference_count(c), 2);
  assert_int_equal(kiwi_controller_measurement_count(c), 3);
  assert_int_equal(kiwi_controller_output_count(c), 2);
  assert_close(kiwi_controller_ts(c), 0.01, 0);
  const double r[2] = {1.0, 2.0}, y[3] = {0.5, 0.25, 7.0};
  const double e[2] = {1.0 - 0.25, 2.0 - 0.5};
  for (int j = 0; j < 5; ++j) {
    double u[2];
    kiwi_controller_step(c, r, y, u);
    for (int k = 0; k < 2; ++k) {
      assert_close(u[k], kp[k] * e[k] + ki[k] * 0.01 * j * e[k], 1e-14);
    }
  }
  kiwi_controller_reset(c, NULL);
  double u0[2];
  kiwi_controller_step(c, NULL, y, u0); /* r NULL: zero references */
  assert_close(u0[0], -kp[0] * 0.25, 1e-15);
  kiwi_controller_free(c);
  const size_t far[2] = {0, 3};
  kiwi_lti *bad = NULL;
  assert_int_equal(kiwi_controller_pi_law(&bad, 2, kp, ki, far, 3, 0.01, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "measured[1] = 3 of 3 measurements");
  assert_int_equal(kiwi_controller_create(&c, law, 6, &err), KIWI_EARG);
  assert_message_has(err.message, "6 references, but the law has 5 inputs");
  kiwi_lti_free(law);
}

/* The discrete closed loop of the zoh plant P_d (x[k+1] = Ad x + Bd u, y
 * = C x + D u) and the law, stepped by hand with the same delay rule as
 * the loop: outputs y[k] under the voltage held from sample k - 1. */
static void discrete_reference(const kiwi_lti *pd, const kiwi_lti *law,
                               size_t references, const double *r, size_t delay,
                               size_t samples, double *y, double *u) {
  size_t n = kiwi_lti_state_count(pd), m = kiwi_lti_input_count(pd),
         p = kiwi_lti_output_count(pd);
  const double *A = kiwi_lti_data(pd, KIWI_LTI_A),
               *B = kiwi_lti_data(pd, KIWI_LTI_B);
  const double *C = kiwi_lti_data(pd, KIWI_LTI_C),
               *D = kiwi_lti_data(pd, KIWI_LTI_D);
  kiwi_controller *c = NULL;
  assert_int_equal(kiwi_controller_create(&c, law, references, NULL), KIWI_OK);
  double x[16] = {0}, next[16], applied[4] = {0}, queue[64] = {0};
  size_t rows = delay + 1;
  for (size_t k = 0; k < samples; ++k) {
    for (size_t i = 0; i < p; ++i) {
      double sum = 0.0;
      for (size_t j = 0; j < n; ++j)
        sum += C[i * n + j] * x[j];
      for (size_t j = 0; j < m; ++j)
        sum += D[i * m + j] * applied[j];
      y[k * p + i] = sum;
    }
    kiwi_controller_step(c, r, y + k * p, queue + (k % rows) * m);
    if (k >= delay) {
      memcpy(applied, queue + ((k - delay) % rows) * m, m * sizeof(double));
    }
    memcpy(u + k * m, applied, m * sizeof(double));
    for (size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (size_t j = 0; j < n; ++j)
        sum += A[i * n + j] * x[j];
      for (size_t j = 0; j < m; ++j)
        sum += B[i * m + j] * applied[j];
      next[i] = sum;
    }
    memcpy(x, next, n * sizeof(double));
  }
  kiwi_controller_free(c);
}

/* A second-order plant under a discrete PI: the loop at the samples is
 * the zoh closed loop, delays 0 and 2. */
static void loop_equals_discrete_closed_loop(void **state) {
  (void)state;
  const double A[4] = {0, 1, -4, -0.8}, B[2] = {0, 4}, C[2] = {1, 0};
  kiwi_lti *plant = NULL, *pd = NULL, *law = NULL;
  assert_int_equal(kiwi_lti_create(&plant, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  const double ts = 0.05, kp = 1.5, ki = 2.0;
  assert_int_equal(kiwi_lti_c2d(&pd, plant, ts, NULL, NULL), KIWI_OK);
  const size_t measured[1] = {0};
  assert_int_equal(
      kiwi_controller_pi_law(&law, 1, &kp, &ki, measured, 1, ts, NULL),
      KIWI_OK);
  const double r[1] = {1.0};
  kiwi_input ref = kiwi_input_constant(r);
  enum { SAMPLES = 200 };
  static double y[SAMPLES], u[SAMPLES], ye[SAMPLES], ue[SAMPLES];
  for (size_t delay = 0; delay <= 2; delay += 2) {
    kiwi_loop_options o = KIWI_LOOP_OPTIONS_INIT;
    o.delay = delay;
    o.sim.rtol = 1e-11;
    o.sim.atol = 1e-13;
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, law, 1, &ref,
                                        SAMPLES, &o, y, SAMPLES, u, SAMPLES,
                                        &err),
                     KIWI_OK);
    discrete_reference(pd, law, 1, r, delay, SAMPLES, ye, ue);
    assert_true(kiwi_test_response_error(y, ye, 1, 1, SAMPLES) < 1e-8);
    assert_true(kiwi_test_response_error(u, ue, 1, 1, SAMPLES) < 1e-8);
    if (delay == 2) {
      assert_true(u[0] == 0.0 && u[1] == 0.0 && u[2] != 0.0);
    }
  }
  /* the size query, and a short buffer */
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, law, 1, &ref, SAMPLES,
                                      NULL, NULL, 0, NULL, 0, &err),
                   SAMPLES);
  assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, law, 1, &ref, SAMPLES,
                                      NULL, y, 10, NULL, 0, &err),
                   KIWI_ESIZE);
  assert_message_has(err.message, "y holds 10 doubles, 200 needed");
  kiwi_lti_free(law);
  kiwi_lti_free(pd);
  kiwi_lti_free(plant);
}

/* The Ethon's body-velocity laws at 1 kHz: a step of xi' = 0.01 m/s (its
 * viscous loss B = 1 N m s/rad allows 0.016 m/s at 24 V) is
 * tracked (eta' and omega stay near 0) by the PI per wheel, the LQI and the
 * LQG (which reads the wheel speeds alone), on the nominal model; the extended
 * model with every effect off gives the nominal loop; saturation at 24 V and
 * friction still track. */
static void body_velocity_tracking(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_create_ethon(&p, &err), KIWI_OK);
  kiwi_lti *model = NULL;
  assert_int_equal(kiwi_model_create(&model, p, &err), KIWI_OK);
  const double body[3] = {0.01, 0.0, 0.0}; /* 13 V at steady state */
  kiwi_input ref = kiwi_input_constant(body);
  enum { SAMPLES = 2001 };
  static double y[SAMPLES * 12], ye[SAMPLES * 15], u[SAMPLES * 3];
  for (int design = 0; design < 3; ++design) {
    kiwi_body_options o = KIWI_BODY_OPTIONS_INIT;
    o.design = (kiwi_body_design)design; /* PI, LQI, LQG */
    kiwi_lti *law = NULL;
    assert_int_equal(kiwi_body_law(&law, p, 0.001, &o, &err), KIWI_OK);
    assert_string_equal(kiwi_lti_name(law, KIWI_LTI_INPUT, 0), "r_v_xi");
    assert_string_equal(kiwi_lti_name(law, KIWI_LTI_INPUT, 2), "r_omega");
    assert_string_equal(kiwi_lti_name(law, KIWI_LTI_INPUT, 3), "phi_1");
    assert_string_equal(kiwi_lti_name(law, KIWI_LTI_INPUT, 14), "omega");
    /* the PI and the LQG read nothing but the wheel speeds */
    const double *B = kiwi_lti_data(law, KIWI_LTI_B);
    const double *D = kiwi_lti_data(law, KIWI_LTI_D);
    size_t n = kiwi_lti_state_count(law);
    for (size_t j = 3; design != KIWI_BODY_LQI && j < 15; ++j) {
      int wheel = j - 3 >= KIWI_MODEL_OUTPUT_DPHI_1 &&
                  j - 3 <= KIWI_MODEL_OUTPUT_DPHI_3;
      for (size_t i = 0; !wheel && i < n; ++i) {
        assert_true(B[i * 15 + j] == 0.0);
      }
      for (size_t i = 0; !wheel && i < 3; ++i) {
        assert_true(D[i * 15 + j] == 0.0);
      }
    }
    assert_int_equal(kiwi_loop_simulate(model, NULL, NULL, law, 3, &ref,
                                        SAMPLES, NULL, y, SAMPLES * 12, u,
                                        SAMPLES * 3, &err),
                     KIWI_OK);
    const double *last = y + (SAMPLES - 1) * 12;
    /* within 0.1 % of the reference after 2 s, no cross motion */
    assert_true(fabs(last[KIWI_MODEL_OUTPUT_V_XI] - 0.01) < 1e-5);
    assert_true(fabs(last[KIWI_MODEL_OUTPUT_V_ETA]) < 1e-7);
    assert_true(fabs(last[KIWI_MODEL_OUTPUT_OMEGA]) < 1e-7);
    /* the extended model, every effect off: the same loop */
    assert_int_equal(kiwi_loop_simulate(NULL, p, NULL, law, 3, &ref, SAMPLES,
                                        NULL, ye, SAMPLES * 15, NULL, 0, &err),
                     KIWI_OK);
    double worst = 0.0;
    for (size_t k = 0; k < SAMPLES; ++k) {
      for (size_t i = 0; i < 12; ++i) {
        worst = fmax(worst, fabs(ye[k * 15 + i] - y[k * 12 + i]));
      }
    }
    assert_true(worst < 1e-6);
    /* 24 V and Coulomb friction of 0.01 N m per wheel: still tracked */
    kiwi_params *limited = NULL;
    assert_int_equal(kiwi_params_copy(&limited, p, &err), KIWI_OK);
    assert_int_equal(kiwi_params_set(limited, "V_supply", 24.0, &err), KIWI_OK);
    for (int i = 1; i <= 3; ++i) {
      char name[8];
      snprintf(name, sizeof name, "Tc_%d", i);
      assert_int_equal(kiwi_params_set(limited, name, 0.01, &err), KIWI_OK);
    }
    kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
    ext.saturation = 1;
    ext.friction = 1;
    assert_int_equal(kiwi_loop_simulate(NULL, limited, &ext, law, 3, &ref,
                                        SAMPLES, NULL, ye, SAMPLES * 15, u,
                                        SAMPLES * 3, &err),
                     KIWI_OK);
    assert_true(fabs(ye[(SAMPLES - 1) * 15 + KIWI_MODEL_OUTPUT_V_XI] - 0.01) <
                1e-4);
    kiwi_params_free(limited);
    kiwi_lti_free(law);
  }
  kiwi_lti_free(model);
  kiwi_params_free(p);
}

static void bad_inputs(void **state) {
  (void)state;
  const double A[1] = {-1}, B[1] = {1}, C[1] = {1}, kp = 1, ki = 1;
  kiwi_lti *plant = NULL, *law = NULL, *cont = NULL;
  assert_int_equal(kiwi_lti_create(&plant, 1, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  const size_t measured[1] = {0};
  assert_int_equal(
      kiwi_controller_pi_law(&law, 1, &kp, &ki, measured, 1, 0.1, NULL),
      KIWI_OK);
  assert_int_equal(
      kiwi_lti_create(&cont, 1, 2, 1, 0.0, A, (double[]){1, 1}, C, NULL, NULL),
      KIWI_OK);
  double y[10];
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_int_equal(kiwi_loop_simulate(plant, p, NULL, law, 1, NULL, 10, NULL, y,
                                      10, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "give the plant or the robot, one of them");
  assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, cont, 1, NULL, 10,
                                      NULL, y, 10, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the law is continuous");
  assert_int_equal(kiwi_loop_simulate(NULL, p, NULL, law, 1, NULL, 10, NULL, y,
                                      10, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "a plant of 15 outputs and 3 inputs");
  kiwi_loop_options o = KIWI_LOOP_OPTIONS_INIT;
  o.delay = 1001;
  assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, law, 1, NULL, 10, &o,
                                      y, 10, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "delay = 1001 samples: at most 1000");
  o.delay = 0;
  o.quantum = -1.0;
  assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, law, 1, NULL, 10, &o,
                                      y, 10, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "quantum = -1");
  o.quantum = 0.5;
  const size_t beyond[1] = {3};
  o.quantised = beyond;
  o.quantised_count = 1;
  assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, law, 1, NULL, 10, &o,
                                      y, 10, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "quantised[0] = 3: the plant has 1 outputs");
  o.version = 2;
  assert_int_equal(kiwi_loop_simulate(plant, NULL, NULL, law, 1, NULL, 10, &o,
                                      y, 10, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_loop_options version 2");
  kiwi_body_options bo = KIWI_BODY_OPTIONS_INIT;
  bo.design = (kiwi_body_design)5;
  kiwi_lti *body = NULL;
  assert_int_equal(kiwi_body_law(&body, p, 0.001, &bo, &err), KIWI_EARG);
  assert_message_has(err.message, "design = 5: KIWI_BODY_PI, KIWI_BODY_LQI or "
                                  "KIWI_BODY_LQG");
  assert_null(body);
  bo.design = KIWI_BODY_LQG;
  bo.speed_noise = 0.0;
  assert_int_equal(kiwi_body_law(&body, p, 0.001, &bo, &err), KIWI_EARG);
  assert_message_has(
      err.message, "kiwi_body_law: voltage_noise = 0.5 V, speed_noise = 0 "
                   "rad/s: the LQG's noise levels must lie in [1e-150, 1e150]");
  assert_int_equal(kiwi_body_law(&body, p, 0.0, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "ts = 0 s");
  kiwi_params_free(p);
  kiwi_lti_free(cont);
  kiwi_lti_free(law);
  kiwi_lti_free(plant);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(pi_law_closed_form),
      cmocka_unit_test(loop_equals_discrete_closed_loop),
      cmocka_unit_test(body_velocity_tracking),
      cmocka_unit_test(bad_inputs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
