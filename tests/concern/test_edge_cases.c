/*
 * Numerical edge cases: every one either gives a finite, accurate answer
 * or a documented status with a message, never a NaN passed on.
 *   - layouts near the singular beta = 0 (refused) and near 90 deg (not
 *     singular: well conditioned, accepted);
 *   - extreme but valid parameters: L = 1e-9 H, a stiffness ratio ~1e8,
 *     Coulomb friction smoothed over only 1e-12 rad/s;
 *   - sampling times from 1e-9 s to 1e3 s, by every method;
 *   - NaN or infinity from an input callback;
 *   - CVODE giving up (too much work, a corrector that fails at every
 *     step size), and a CVODE that stalls without saying so;
 *   - matrix exponentials whose argument or result overflows.
 */
#include <stdint.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"
#include "../needs_slicot.h"

static kiwi_params *ethon_with(const char *name, double value) {
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_create_ethon(&p, &err), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, name, value, &err), KIWI_OK);
  return p;
}

static void assert_all_finite(const kiwi_lti *sys) {
  static const kiwi_lti_matrix which[4] = {KIWI_LTI_A, KIWI_LTI_B, KIWI_LTI_C,
                                           KIWI_LTI_D};
  for (size_t w = 0; w < 4; ++w) {
    const double *m = kiwi_lti_data(sys, which[w]);
    size_t count = kiwi_lti_rows(sys, which[w]) * kiwi_lti_cols(sys, which[w]);
    for (size_t k = 0; k < count; ++k) {
      if (!isfinite(m[k])) {
        print_error("matrix %zu entry %zu = %g\n", w, k, m[k]);
        fail();
      }
    }
  }
}

/* beta -> 0 puts wheels 1 and 3 on one axis: det J = 2 l sin(beta)
 * (1 + cos(beta)) / r^3 vanishes and Theta + n M grows like 1/beta^2. From
 * reciprocal condition number 1e-10 (beta below about 1.6e-5 rad) the
 * model would lose more than 6 digits: refused, however close. */
static void layout_near_zero_is_refused(void **state) {
  (void)state;
  const double offsets[] = {1e-6, 1e-7, 1e-9, 1e-12, 1e-15, 1e-300};
  for (size_t k = 0; k < sizeof offsets / sizeof offsets[0]; ++k) {
    kiwi_params *p = ethon_with("beta", offsets[k]);
    kiwi_lti *sys = (kiwi_lti *)(uintptr_t)1;
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_model_create(&sys, p, &err), KIWI_ESINGULAR);
    assert_null(sys);
    assert_message_has(err.message, "nearly singular");
    assert_message_has(err.message, "beta = ");
    kiwi_params_free(p);
  }
  /* a small but usable angle still builds */
  kiwi_params *p = ethon_with("beta", 1e-3);
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_model_create(&sys, p, NULL), KIWI_OK);
  assert_all_finite(sys);
  kiwi_lti_free(sys);
  kiwi_params_free(p);
}

/* max |a - b| over the entries of one matrix, relative to max |b| */
static double max_difference(const kiwi_lti *a, const kiwi_lti *b,
                             kiwi_lti_matrix which) {
  const double *x = kiwi_lti_data(a, which), *y = kiwi_lti_data(b, which);
  size_t count = kiwi_lti_rows(a, which) * kiwi_lti_cols(a, which);
  double difference = 0.0, largest = 0.0;
  for (size_t k = 0; k < count; ++k) {
    difference = fmax(difference, fabs(x[k] - y[k]));
    largest = fmax(largest, fabs(y[k]));
  }
  return difference / largest;
}

/* beta -> 90 deg is not singular (det J = 2 l / r^3 there); docs/model.md still
 * keeps beta < 90 deg. Up to 1e-15 rad from it the model is finite and
 * continuous: it differs from the one at 1e-6 rad by O(1e-6). */
static void layout_near_quarter_turn_is_accepted(void **state) {
  (void)state;
  const double quarter = M_PI / 2.0;
  kiwi_params *p = ethon_with("beta", quarter - 1e-6);
  kiwi_lti *reference = NULL;
  assert_int_equal(kiwi_model_create(&reference, p, NULL), KIWI_OK);
  kiwi_params_free(p);
  const double offsets[] = {1e-7, 1e-9, 1e-12, 1e-15};
  for (size_t k = 0; k < sizeof offsets / sizeof offsets[0]; ++k) {
    p = ethon_with("beta", quarter - offsets[k]);
    kiwi_lti *sys = NULL;
    assert_int_equal(kiwi_model_create(&sys, p, NULL), KIWI_OK);
    assert_all_finite(sys);
    assert_true(max_difference(sys, reference, KIWI_LTI_A) <= 1e-5);
    assert_true(max_difference(sys, reference, KIWI_LTI_C) <= 1e-5);
    kiwi_lti_free(sys);
    kiwi_params_free(p);
  }
  kiwi_lti_free(reference);
  /* exactly 90 deg is outside the documented range */
  kiwi_params *q = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_create_ethon(&q, &err), KIWI_OK);
  assert_int_equal(kiwi_params_set(q, "beta", quarter, &err), KIWI_EPARAM);
  assert_message_has(err.message, "beta");
  kiwi_params_free(q);
}

/* L = 1e-9 H on every motor: an electrical pole near -R/L = -1.7e9 1/s
 * against mechanical ones near -22 1/s, a stiffness ratio ~1e8. The model,
 * its poles, its zoh sample and its CVODE step response stay finite, and
 * the settled wheel speed does not depend on L (the physics: in steady
 * state L i' = 0), so it equals the nominal model's. */
static void tiny_inductance(void **state) {
  (void)state;
  kiwi_params *p = ethon_with("L_1", 1e-9);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_set(p, "L_2", 1e-9, &err), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "L_3", 1e-9, &err), KIWI_OK);
  kiwi_lti *stiff = NULL;
  assert_int_equal(kiwi_model_create(&stiff, p, &err), KIWI_OK);
  assert_all_finite(stiff);
  double poles[18];
  assert_int_equal(kiwi_lti_poles(stiff, poles, 9, &err), KIWI_OK);
  double fastest = 0.0, slowest = (double)INFINITY;
  for (size_t k = 0; k < 9; ++k) {
    assert_true(isfinite(poles[2 * k]) && isfinite(poles[2 * k + 1]));
    double speed = hypot(poles[2 * k], poles[2 * k + 1]);
    fastest = fmax(fastest, speed);
    if (speed > 1e-6) {
      slowest = fmin(slowest, speed);
    }
  }
  assert_close(fastest, 1.7 / 1e-9, 1e-3);
  assert_true(fastest / slowest > 5e7);

  kiwi_lti *sampled = NULL;
  assert_int_equal(kiwi_lti_c2d(&sampled, stiff, 1e-3, NULL, &err), KIWI_OK);
  assert_all_finite(sampled);
  kiwi_lti_free(sampled);

  /* 2 s of steps on a 0.1 s grid: 21 samples x 12 outputs x 3 inputs */
  static double y_stiff[3 * 12 * 21], y_nominal[3 * 12 * 21];
  size_t steps = 0;
  assert_int_equal(kiwi_lti_step_response(stiff, 2.0, 0.1, NULL, y_stiff,
                                          sizeof y_stiff / sizeof y_stiff[0],
                                          &steps, &err),
                   KIWI_OK);
  assert_int_equal(steps, 21);
  kiwi_lti *nominal = kiwi_test_model(NULL);
  assert_int_equal(kiwi_lti_step_response(
                       nominal, 2.0, 0.1, NULL, y_nominal,
                       sizeof y_nominal / sizeof y_nominal[0], NULL, &err),
                   KIWI_OK);
  for (size_t j = 0; j < 3; ++j) {
    for (size_t i = 3; i < 6; ++i) { /* dphi: settled by t = 2 s */
      double a = y_stiff[(j * 12 + i) * 21 + 20];
      double b = y_nominal[(j * 12 + i) * 21 + 20];
      assert_close(a, b, 1e-6);
    }
  }
  kiwi_lti_free(nominal);
  kiwi_lti_free(stiff);
  kiwi_params_free(p);
}

/* Coulomb friction smoothed over w_coulomb: 0.01 rad/s by default, down
 * to 1e-12 rad/s (a nearly discontinuous torque, a stiff problem near
 * w = 0). The run stays finite and fast, the wheel the input does not
 * drive stays held (|dphi_2| tiny), and the driven speed converges as
 * w_coulomb -> 0. */
static void nearly_discontinuous_friction(void **state) {
  (void)state;
  const double widths[3] = {1e-6, 1e-9, 1e-12}; /* rad/s */
  double speed[3];
  for (size_t k = 0; k < 3; ++k) {
    kiwi_params *p = ethon_with("w_coulomb", widths[k]);
    kiwi_error err = KIWI_ERROR_INIT;
    for (int i = 1; i <= 3; ++i) {
      char name[8];
      snprintf(name, sizeof name, "Tc_%d", i);
      assert_int_equal(kiwi_params_set(p, name, 0.1, &err), KIWI_OK);
    }
    kiwi_extended_options ext;
    kiwi_extended_options_init(&ext, KIWI_EXTENDED_OPTIONS_VERSION);
    ext.friction = 1;
    const double volts[3] = {12.0, 0.0, -12.0};
    kiwi_input input = kiwi_input_constant(volts);
    const double times[3] = {0.0, 0.5, 1.0};
    double y[3 * 15];
    assert_int_equal(kiwi_extended_simulate(p, &ext, NULL, &input, times, 3,
                                            NULL, y, sizeof y / sizeof *y, NULL,
                                            0, &err),
                     KIWI_OK);
    for (size_t i = 0; i < 45; ++i) {
      assert_true(isfinite(y[i]));
    }
    assert_true(fabs(y[30 + 4]) < 1e-12); /* dphi_2 at 1 s: held */
    speed[k] = y[30 + 3];                 /* dphi_1 at 1 s, rad/s */
    assert_true(speed[k] > 0.05);
    kiwi_params_free(p);
  }
  assert_close(speed[2], speed[1], 1e-6);
  assert_close(speed[1], speed[0], 1e-3);
}

/* Every method, ts from 1e-9 s to 1e3 s: a finite sampled model that a
 * stepper runs, or (matched at the longest times) a clear status. At
 * ts = 1e-9 s the zoh sample is I + A ts + O(ts^2) to 1e-6. */
static void sampling_times_across_twelve_decades(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  const double ts[] = {1e-9, 1e-6, 1e-3, 1.0, 1e3};
  for (int method = KIWI_C2D_ZOH; method <= KIWI_C2D_BACKWARD; ++method) {
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; ++k) {
      kiwi_c2d_options options;
      kiwi_c2d_options_init(&options, KIWI_C2D_OPTIONS_VERSION);
      options.method = (kiwi_c2d_method)method;
      options.prewarp = 0.1 / ts[k]; /* below Nyquist at every ts */
      kiwi_lti *d = NULL;
      kiwi_error err = KIWI_ERROR_INIT;
      int status = kiwi_lti_c2d(&d, sys, ts[k], &options, &err);
      if (status != KIWI_OK) {
        print_error("%s at ts = %g: %s\n",
                    kiwi_c2d_method_name((kiwi_c2d_method)method), ts[k],
                    err.message);
        fail();
      }
      assert_all_finite(d);
      kiwi_stepper *st = NULL;
      assert_int_equal(kiwi_stepper_create(&st, d, &err), KIWI_OK);
      const double u[3] = {1.0, -1.0, 0.5};
      double y[12];
      for (int step = 0; step < 10; ++step) {
        kiwi_stepper_step(st, u, y);
      }
      /* euler is unstable for ts beyond 2 / 8458 s: it grows, but the
       * first ten steps stay far from overflow */
      for (size_t i = 0; i < 12; ++i) {
        assert_true(isfinite(y[i]));
      }
      kiwi_stepper_free(st);
      if (method == KIWI_C2D_ZOH && ts[k] == 1e-9) {
        /* |exp(A ts) - I - A ts| <= (ts |A|)^2 for ts |A| < 1 (inf-norm) */
        const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
        const double *Ad = kiwi_lti_data(d, KIWI_LTI_A);
        double norm = 0.0;
        for (size_t i = 0; i < 9; ++i) {
          double row = 0.0;
          for (size_t j = 0; j < 9; ++j) {
            row += fabs(A[9 * i + j]);
          }
          norm = fmax(norm, row);
        }
        double bound = (ts[k] * norm) * (ts[k] * norm);
        for (size_t e = 0; e < 81; ++e) {
          double first_order = (e % 10 == 0 ? 1.0 : 0.0) + A[e] * ts[k];
          assert_true(fabs(Ad[e] - first_order) <= bound);
        }
      }
      kiwi_lti_free(d);
    }
  }
  kiwi_lti_free(sys);
}

/* NaN or infinity from a callback, in any input, at any time: the
 * simulation stops with KIWI_EARG and says when and what. */
typedef struct poisoned {
  double when; /* s */
  size_t which;
  double value;
} poisoned;

static int poisoned_input(double t, double *u, void *user_data) {
  const poisoned *p = user_data;
  u[0] = u[1] = u[2] = 12.0;
  if (t >= p->when) {
    u[p->which] = p->value;
  }
  return 0;
}

static void non_finite_callback_values(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  const double values[3] = {(double)NAN, (double)INFINITY, -(double)INFINITY};
  const double times[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
  static double y[5 * 12];
  for (size_t v = 0; v < 3; ++v) {
    poisoned p = {0.3, v, values[v]};
    kiwi_input input = kiwi_input_callback(poisoned_input, &p, NULL, 0);
    kiwi_error err = KIWI_ERROR_INIT;
    memset(y, 0, sizeof y);
    assert_int_equal(kiwi_lti_simulate(sys, NULL, &input, times, 5, NULL, y,
                                       sizeof y / sizeof *y, NULL, 0, &err),
                     KIWI_EARG);
    assert_message_has(err.message, "the input callback failed at t = ");
    assert_message_has(err.message, "a value is not finite");
  }
  kiwi_lti_free(sys);
}

/* CVODE gives up with too much work: a step budget far too small, and an
 * input that is noise at every time CVODE asks for (no smoothness to
 * exploit). */
static int noise_input(double t, double *u, void *user_data) {
  (void)user_data;
  uint64_t bits;
  memcpy(&bits, &t, sizeof bits);
  for (size_t j = 0; j < 3; ++j) {
    bits = bits * 6364136223846793005u + 1442695040888963407u;
    u[j] = 1e6 * ((double)(bits >> 11) / 9007199254740992.0 - 0.5);
  }
  return 0;
}

static void cvode_gives_up(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  const double times[2] = {0.0, 10.0};
  double y[2 * 12];
  kiwi_sim_options o;
  kiwi_sim_options_init(&o, KIWI_SIM_OPTIONS_VERSION);
  o.max_steps = 5;
  const double volts[3] = {12.0, -12.0, 6.0};
  kiwi_input constant = kiwi_input_constant(volts);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &constant, times, 2, &o, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_ENUMERIC);
  assert_message_has(err.message, "CV_TOO_MUCH_WORK");

  /* noise: the steps shrink without end, until the step budget is spent */
  kiwi_input noise = kiwi_input_callback(noise_input, NULL, NULL, 0);
  err = (kiwi_error)KIWI_ERROR_INIT;
  int status = kiwi_lti_simulate(sys, NULL, &noise, times, 2, NULL, y,
                                 sizeof y / sizeof *y, NULL, 0, &err);
  assert_int_equal(status, KIWI_ENUMERIC);
  assert_message_has(err.message, "CV_TOO_MUCH_WORK");
  kiwi_lti_free(sys);
}

/* A solution that overflows: x' = 1000 x from x(0) = 1 reaches e^500 =
 * 1.4e217 at 0.5 s (written, right), then passes DBL_MAX near 0.71 s,
 * where CVODE's corrector fails at every step size: KIWI_ENUMERIC naming
 * CV_CONV_FAILURE, and the rows before it are the solution. */
static void overflowing_solution(void **state) {
  (void)state;
  const double A[1] = {1000.0}, B[1] = {1.0}, C[1] = {1.0}, zero[1] = {0.0};
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_create(&sys, 1, 1, 1, 0.0, A, B, C, NULL, &err),
                   KIWI_OK);
  const double times[3] = {0.0, 0.5, 10.0}, x0[1] = {1.0};
  double y[3] = {0.0, 0.0, -1.0};
  kiwi_input input = kiwi_input_constant(zero);
  assert_int_equal(kiwi_lti_simulate(sys, x0, &input, times, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_ENUMERIC);
  assert_message_has(err.message, "CV_CONV_FAILURE");
  assert_close(y[0], 1.0, 0.0);
  assert_close(y[1], exp(500.0), 1e-4); /* rtol 1e-9 over 500 e-foldings */
  assert_true(y[2] == -1.0);            /* not reached: left as it was */
  kiwi_lti_free(sys);
}

/* An input so large (1e300 V) that the weighted derivative overflows:
 * CVODE 6.4 then takes a step of 0 and reports success at the end time
 * with the state untouched. The library catches the stall. The live mode
 * does too, and keeps its last good state. */
static void stalled_integrator(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  const double huge[3] = {1e300, -1e300, 1e300};
  const double times[2] = {0.0, 10.0};
  double y[2 * 12];
  kiwi_input input = kiwi_input_constant(huge);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &input, times, 2, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_ENUMERIC);
  assert_message_has(err.message, "CVODE stalled at t = 0 s");

  kiwi_live *live = NULL;
  assert_int_equal(kiwi_live_create(&live, sys, NULL, &err), KIWI_OK);
  assert_int_equal(kiwi_live_set_input(live, huge, 3, &err), KIWI_OK);
  err = (kiwi_error)KIWI_ERROR_INIT;
  assert_int_equal(kiwi_live_advance(live, 1.0, &err), KIWI_ENUMERIC);
  assert_message_has(err.message, "stalled");
  double t = -1.0, x[9];
  assert_int_equal(kiwi_live_read(live, &t, x, 9, NULL, 0, &err), KIWI_OK);
  assert_true(t == 0.0 && x[6] == 0.0);
  kiwi_live_free(live);
  kiwi_lti_free(sys);
}

/* exp(A t) when A t or its exponential overflows: KIWI_ENUMERIC (or
 * KIWI_EARG for a non-finite argument), and E is not left half written
 * with infinities presented as a result. */
static void expm_overflow(void **state) {
  (void)state;
  double E[4];
  kiwi_error err = KIWI_ERROR_INIT;
  const double growing[1] = {1000.0}; /* e^1000 > DBL_MAX */
  assert_int_equal(kiwi_matrix_expm(growing, 1, 1.0, E, &err), KIWI_ENUMERIC);
  assert_message_has(err.message, "overflow");

  const double huge[4] = {1e300, 0.0, 0.0, -1e300}; /* A t = inf */
  err = (kiwi_error)KIWI_ERROR_INIT;
  assert_int_equal(kiwi_matrix_expm(huge, 2, 1e10, E, &err), KIWI_ENUMERIC);
  assert_message_has(err.message, "overflow");

  const double rotation[4] = {0.0, 1e300, -1e300, 0.0}; /* |exp| = 1, but the
                                                           argument is huge */
  err = (kiwi_error)KIWI_ERROR_INIT;
  int status = kiwi_matrix_expm(rotation, 2, 1e10, E, &err);
  assert_int_equal(status, KIWI_ENUMERIC);

  const double fine[1] = {-1000.0}; /* e^-1000 underflows to 0: fine */
  assert_int_equal(kiwi_matrix_expm(fine, 1, 1.0, E, &err), KIWI_OK);
  assert_true(E[0] == 0.0);

  /* through c2d: an unstable pole at +800 1/s sampled at 1 s */
  const double A[1] = {800.0}, B[1] = {1.0}, C[1] = {1.0};
  kiwi_lti *sys = NULL, *d = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 1, 1, 1, 0.0, A, B, C, NULL, &err),
                   KIWI_OK);
  err = (kiwi_error)KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_c2d(&d, sys, 1.0, NULL, &err), KIWI_ENUMERIC);
  assert_null(d);
  assert_message_has(err.message, "overflow");
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(layout_near_zero_is_refused),
      cmocka_unit_test(layout_near_quarter_turn_is_accepted),
      cmocka_unit_test(tiny_inductance),
      cmocka_unit_test(nearly_discontinuous_friction),
      cmocka_unit_test(sampling_times_across_twelve_decades),
      cmocka_unit_test(non_finite_callback_values),
      cmocka_unit_test(cvode_gives_up),
      cmocka_unit_test(overflowing_solution),
      cmocka_unit_test(stalled_integrator),
      cmocka_unit_test(expm_overflow),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
