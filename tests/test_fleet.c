/*
 * Fleets: N robots with their own parameters and inputs in one CVODE
 * system give, robot by robot, what kiwi_lti_simulate gives each alone, with
 * KLU and with the dense solver alike; Kiwis and layouts of any wheel count
 * mixed.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

enum { ROBOTS = 3, STEPS = 101 };

/* Each robot of the fleet, at the offsets kiwi_fleet_offsets gives, with
 * its own jumping inputs: what kiwi_lti_simulate gives it alone (to 1e-7),
 * with KLU and with the dense solver. */
static void assert_robots_alone(const kiwi_fleet *fleet,
                                kiwi_params *const *params) {
  size_t robots = kiwi_fleet_robot_count(fleet), totals[3];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_fleet_offsets(fleet, robots, totals, &err), KIWI_OK);
  size_t inputs = totals[1], outputs = totals[2];
  /* a table for the whole fleet: robot r's inputs from its input offset */
  const double times[2] = {0.0, 0.2};
  double *values = malloc(2 * inputs * sizeof(double));
  double *y = malloc(STEPS * outputs * sizeof(double));
  assert_true(values != NULL && y != NULL);
  for (size_t k = 0; k < 2 * inputs; ++k) {
    values[k] = 12.0 * sin(1.0 + (double)k);
  }
  static double t[STEPS], alone[STEPS * 27], mine[STEPS * 27];
  for (size_t k = 0; k < STEPS; ++k) {
    t[k] = 0.005 * (double)k;
  }
  for (int solver = 0; solver < 2; ++solver) {
    kiwi_input in = kiwi_input_table(KIWI_INPUT_HOLD, times, values, 2);
    assert_int_equal(
        kiwi_fleet_simulate(fleet,
                            &(kiwi_fleet_options){KIWI_FLEET_OPTIONS_VERSION,
                                                  (kiwi_fleet_solver)solver},
                            NULL, &in, t, STEPS, NULL, y, STEPS * outputs, NULL,
                            0, &err),
        KIWI_OK);
    for (size_t r = 0; r < robots; ++r) {
      size_t at[3];
      assert_int_equal(kiwi_fleet_offsets(fleet, r, at, &err), KIWI_OK);
      kiwi_lti *sys = NULL;
      assert_int_equal(kiwi_model_create(&sys, params[r], NULL), KIWI_OK);
      size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
      double u[16];
      memcpy(u, values + at[1], m * sizeof(double));
      memcpy(u + m, values + inputs + at[1], m * sizeof(double));
      kiwi_input own = kiwi_input_table(KIWI_INPUT_HOLD, times, u, 2);
      assert_int_equal(kiwi_lti_simulate(sys, NULL, &own, t, STEPS, NULL, alone,
                                         sizeof alone / sizeof *alone, NULL, 0,
                                         &err),
                       KIWI_OK);
      for (size_t k = 0; k < STEPS; ++k) {
        memcpy(mine + p * k, y + k * outputs + at[2], p * sizeof(double));
      }
      assert_true(kiwi_test_response_error(mine, alone, 1, p, STEPS) < 1e-7);
      kiwi_lti_free(sys);
    }
  }
  free(values);
  free(y);
}

/* Three different Kiwis (Ethon, Robotino, an asymmetric one); the sparse
 * pattern holds every nonzero of each A and the diagonal. */
static void fleet_equals_robots_alone(void **state) {
  (void)state;
  kiwi_params *params[ROBOTS] = {kiwi_test_load("params/ethon.csv"),
                                 kiwi_test_load("params/robotino.csv"),
                                 kiwi_test_load("tests/data/asymmetric.csv")};
  kiwi_fleet *fleet = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_fleet_create(&fleet, (const kiwi_params *const *)params,
                                     ROBOTS, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_fleet_robot_count(fleet), ROBOTS);
  assert_robots_alone(fleet, params);
  size_t nonzeros = 0;
  for (size_t r = 0; r < ROBOTS; ++r) {
    kiwi_lti *sys = NULL;
    assert_int_equal(kiwi_model_create(&sys, params[r], NULL), KIWI_OK);
    const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
    for (size_t k = 0; k < 81; ++k) {
      nonzeros += A[k] != 0.0 || k % 10 == 0; /* and the diagonal */
    }
    kiwi_lti_free(sys);
  }
  assert_int_equal(kiwi_fleet_nonzero_count(fleet), nonzeros);
  kiwi_fleet_free(fleet);
  for (size_t r = 0; r < ROBOTS; ++r) {
    kiwi_params_free(params[r]);
  }
}

/* A fleet of a Kiwi, a four-wheel mecanum base, a three-wheel base at
 * unequal angles and a four-wheel omni base: the totals are the sums of
 * 6 + N states, N inputs and 3 N + 3 outputs, each robot's signals follow
 * those before it, and each robot is itself. */
static void mixed_layouts_equal_robots_alone(void **state) {
  (void)state;
  enum { MIXED = 4 };
  kiwi_params *params[MIXED] = {kiwi_test_load("params/robotino.csv"),
                                kiwi_test_load("params/youbot-base.csv"),
                                kiwi_test_load("params/kiwi-unequal.csv"),
                                kiwi_test_load("params/omni4-x.csv")};
  kiwi_fleet *fleet = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_fleet_create(&fleet, (const kiwi_params *const *)params,
                                     MIXED, &err),
                   KIWI_OK);
  size_t totals[3], at[3];
  assert_int_equal(kiwi_fleet_offsets(fleet, MIXED, totals, &err), KIWI_OK);
  assert_int_equal(totals[0], 9 + 10 + 9 + 10);
  assert_int_equal(totals[1], 3 + 4 + 3 + 4);
  assert_int_equal(totals[2], 12 + 15 + 12 + 15);
  assert_int_equal(kiwi_fleet_offsets(fleet, 2, at, &err), KIWI_OK);
  assert_int_equal(at[0], 19);
  assert_int_equal(at[1], 7);
  assert_int_equal(at[2], 27);
  assert_robots_alone(fleet, params);
  assert_int_equal(kiwi_fleet_offsets(fleet, MIXED + 1, totals, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "robot 5: the fleet has 4");
  assert_int_equal(kiwi_fleet_offsets(NULL, 0, totals, &err), KIWI_EARG);
  assert_message_has(err.message, "fleet is NULL");
  kiwi_fleet_free(fleet);
  for (size_t r = 0; r < MIXED; ++r) {
    kiwi_params_free(params[r]);
  }
}

static void bad_arguments(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  const kiwi_params *two[2] = {p, NULL};
  kiwi_fleet *fleet = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_fleet_create(&fleet, two, 2, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_fleet_create: params[1] is NULL");
  assert_null(fleet);
  assert_int_equal(kiwi_fleet_create(&fleet, two, 0, &err), KIWI_EARG);
  assert_message_has(err.message, "robots = 0");
  assert_int_equal(kiwi_fleet_create(NULL, two, 1, &err), KIWI_EARG);
  assert_message_has(err.message, "out is NULL");
  enum { MANY = 2001 };
  const kiwi_params **many = malloc(MANY * sizeof *many);
  assert_non_null(many);
  for (size_t r = 0; r < MANY; ++r) {
    many[r] = p;
  }
  assert_int_equal(kiwi_fleet_create(&fleet, many, MANY, &err), KIWI_OK);
  free(many);
  double t[2] = {0, 1}, u[3 * MANY] = {0}, y[2 * 12];
  kiwi_input in = kiwi_input_constant(u);
  assert_int_equal(
      kiwi_fleet_simulate(
          fleet,
          &(kiwi_fleet_options){KIWI_FLEET_OPTIONS_VERSION, KIWI_FLEET_DENSE},
          NULL, &in, t, 2, NULL, y, sizeof y / sizeof *y, NULL, 0, &err),
      KIWI_EARG);
  assert_message_has(err.message, "18009 states are too many for the dense");
  assert_int_equal(
      kiwi_fleet_simulate(fleet,
                          &(kiwi_fleet_options){KIWI_FLEET_OPTIONS_VERSION,
                                                (kiwi_fleet_solver)5},
                          NULL, &in, t, 2, NULL, y, sizeof y / sizeof *y, NULL,
                          0, &err),
      KIWI_EARG);
  assert_message_has(err.message, "solver = 5");
  assert_int_equal(kiwi_fleet_simulate(NULL, NULL, NULL, &in, t, 2, NULL, y,
                                       sizeof y / sizeof *y, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "fleet is NULL");
  kiwi_fleet_free(fleet);
  kiwi_fleet_free(NULL);
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fleet_equals_robots_alone),
      cmocka_unit_test(mixed_layouts_equal_robots_alone),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
