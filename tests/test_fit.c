/*
 * Identification (kiwi/run.h, kiwi/fit.h): a run the library simulates itself,
 * on jittered time stamps with the logs' quantisation (2.83 rad/s, 1/39 A), is
 * fitted back from a start 30 % off: the known loop gains, dead time and
 * Coulomb torque come back within three standard errors; the comparison
 * measures hold their closed forms; bad requests say what is wrong.
 */
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"

enum { ROWS = 200 };

static const char *const kNames[9] = {"m1setvel", "m2setvel", "m3setvel",
                                      "m1vel",    "m2vel",    "m3vel",
                                      "m1cur",    "m2cur",    "m3cur"};

static kiwi_params *robotino(void) {
  kiwi_params *p = NULL;
  assert_int_equal(
      kiwi_params_load(&p, KIWI_SOURCE_DIR "/params/robotino.csv", NULL),
      KIWI_OK);
  return p;
}

static void set_loop(kiwi_params *p, double kp, double ki, double dead,
                     double tc) {
  assert_int_equal(kiwi_params_set(p, "kp_speed", kp, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "ki_speed", ki, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "t_dead", dead, NULL), KIWI_OK);
  for (int i = 1; i <= 3; ++i) {
    char name[8];
    snprintf(name, sizeof name, "Tc_%d", i);
    assert_int_equal(kiwi_params_set(p, name, tc, NULL), KIWI_OK);
  }
}

/* A deterministic standard normal deviate (Box-Muller on an LCG). */
static double normal(unsigned *seed) {
  *seed = *seed * 1103515245u + 12345u;
  double u1 = ((double)((*seed >> 8) & 0xffffu) + 0.5) / 65536.0;
  *seed = *seed * 1103515245u + 12345u;
  double u2 = ((double)((*seed >> 8) & 0xffffu) + 0.5) / 65536.0;
  return sqrt(-2.0 * log(u1)) * cos(2.0 * 3.14159265358979323846 * u2);
}

/* The synthetic run: steps of the three set-points together (the robot
 * turns), sampled every 30 ms with a deterministic jitter of -9..+30 ms,
 * simulated with `truth`, given a sensor noise of half a quantum (the
 * logs' counts over a jittering window scatter by about that much, which
 * also dithers the rounding) and quantised as the Robotino logs are. */
static kiwi_measurement *synthetic_run(const kiwi_params *truth) {
  static double t[ROWS], values[9 * ROWS];
  unsigned seed = 12345u;
  for (size_t i = 0; i < ROWS; ++i) {
    seed = seed * 1103515245u + 12345u;
    double jitter = ((double)((seed >> 16) & 1023u) / 1023.0) * 0.039 - 0.009;
    t[i] = i == 0 ? 0.0 : t[i - 1] + 0.03 + jitter;
    double s = t[i] < 1.0   ? 40.0
               : t[i] < 2.0 ? 0.0
               : t[i] < 3.5 ? -80.0
               : t[i] < 4.5 ? 0.0
                            : 120.0;
    for (size_t j = 0; j < 3; ++j) {
      values[j * ROWS + i] = s;
    }
  }
  kiwi_measurement *setpoints = NULL;
  assert_int_equal(kiwi_measurement_create(&setpoints, ROWS, 9, t, values,
                                           kNames, NULL, NULL),
                   KIWI_OK);
  static double speed[3 * ROWS], current[3 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_run_simulate(truth, setpoints, NULL, speed, 3 * ROWS,
                                 current, 3 * ROWS, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  kiwi_measurement_free(setpoints);
  const double q = 2.8274333882308138, qi = 1.0 / 39.0;
  for (size_t i = 0; i < ROWS; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      double w = speed[3 * i + j] + 0.5 * q * normal(&seed);
      double a = current[3 * i + j] + 0.5 * qi * normal(&seed);
      values[(3 + j) * ROWS + i] = q * round(w / q);
      values[(6 + j) * ROWS + i] = qi * round(a / qi);
    }
  }
  kiwi_measurement *run = NULL;
  assert_int_equal(
      kiwi_measurement_create(&run, ROWS, 9, t, values, kNames, NULL, NULL),
      KIWI_OK);
  return run;
}

/* A parameter the run cannot see (an integral limit far above anything
 * the loop reaches) is reported not identifiable, and it alone: kp beside
 * it stays identifiable. */
static void flags_what_the_data_do_not_see(void **state) {
  (void)state;
  kiwi_params *truth = robotino();
  set_loop(truth, 0.35, 1.5, 0.09, 0.12);
  kiwi_measurement *run = synthetic_run(truth);
  kiwi_params *start = robotino();
  set_loop(start, 0.4, 1.5, 0.09, 0.12);
  assert_int_equal(kiwi_params_set(start, "imax_speed", 1000.0, NULL), KIWI_OK);
  const char *const free_names[2] = {"kp_speed", "imax_speed"};
  kiwi_fit_run runs[1] = {{run, 0, NULL, NULL, NULL}};
  kiwi_fit_options o = KIWI_FIT_OPTIONS_INIT;
  o.starts = 1;
  o.max_evaluations = 12;
  kiwi_fit_report report = KIWI_FIT_REPORT_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_fit(NULL, start, runs, 1, free_names, 2, &o, &report, &err),
      KIWI_OK);
  assert_int_equal(report.rank, 1);
  assert_true(report.identifiable[0]);
  assert_false(report.identifiable[1]);
  assert_close(report.value[1], 1000.0, 1e-12); /* never moved */
  kiwi_measurement_free(run);
  kiwi_params_free(start);
  kiwi_params_free(truth);
}

static void recovers_known_parameters(void **state) {
  (void)state;
  const double truth_values[4] = {0.35, 1.5, 0.09, 0.12};
  kiwi_params *truth = robotino();
  set_loop(truth, truth_values[0], truth_values[1], truth_values[2],
           truth_values[3]);
  kiwi_measurement *run = synthetic_run(truth);
  kiwi_params *start = robotino();
  set_loop(start, 1.3 * truth_values[0], 0.7 * truth_values[1],
           1.3 * truth_values[2], 0.7 * truth_values[3]);
  const char *const free_names[4] = {"kp_speed", "ki_speed", "t_dead", "Tc_*"};
  kiwi_fit_run runs[1] = {{run, 0, NULL, NULL, NULL}};
  kiwi_fit_options o = KIWI_FIT_OPTIONS_INIT;
  o.starts = 1;
  kiwi_fit_report report = KIWI_FIT_REPORT_INIT;
  kiwi_params *fitted = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status =
      kiwi_fit(&fitted, start, runs, 1, free_names, 4, &o, &report, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_true(report.cost < report.start_cost);
  for (int k = 0; k < 4; ++k) {
    double off = fabs(report.value[k] - truth_values[k]);
    if (!(off <= 3.0 * report.stderr_[k] + 1e-3 * truth_values[k])) {
      print_error("%s: %g, truth %g, stderr %g\n", free_names[k],
                  report.value[k], truth_values[k], report.stderr_[k]);
      fail();
    }
    assert_true(report.identifiable[k]);
    assert_true(report.correlation[k * 4 + k] == 1.0);
  }
  double tc = 0.0;
  assert_int_equal(kiwi_params_get(fitted, "Tc_3", &tc, NULL), KIWI_OK);
  assert_true(tc == report.value[3]); /* tied: all three wheels */
  /* the fitted model against the run: errors at the quantisation floor */
  static double speed[3 * ROWS], current[3 * ROWS];
  assert_int_equal(kiwi_run_simulate(fitted, run, NULL, speed, 3 * ROWS,
                                     current, 3 * ROWS, NULL),
                   KIWI_OK);
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(run, NULL, speed, current, &fit, NULL),
                   KIWI_OK);
  for (int j = 0; j < 3; ++j) {
    /* the rounding and the half-quantum noise: sqrt(1/12 + 1/4) q */
    assert_true(fit.rms[j] < 1.1 * 2.8274333882308138 * sqrt(1.0 / 3.0));
    assert_true(fit.fit[j] > 95.0);
  }
  kiwi_params_free(fitted);
  kiwi_params_free(start);
  kiwi_params_free(truth);
  kiwi_measurement_free(run);
}

/* RMS, relative, floor and fit against their definitions. */
static void compare_closed_forms(void **state) {
  (void)state;
  const double t[4] = {0, 1, 2, 3};
  double values[9 * 4] = {0};
  for (int i = 0; i < 4; ++i) {
    values[3 * 4 + i] = (double)(i + 1); /* m1vel = 1, 2, 3, 4 */
    values[6 * 4 + i] = 1.0;             /* m1cur = 1 */
  }
  kiwi_measurement *run = NULL;
  assert_int_equal(
      kiwi_measurement_create(&run, 4, 9, t, values, kNames, NULL, NULL),
      KIWI_OK);
  double speed[12] = {0}, current[12] = {0};
  for (int i = 0; i < 4; ++i) {
    speed[3 * i] = (double)(i + 1) + (i % 2 ? 1.0 : -1.0); /* error +-1 */
    current[3 * i] = 1.0;
  }
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(run, NULL, speed, current, &fit, NULL),
                   KIWI_OK);
  assert_close(fit.rms[0], 1.0, 1e-15);
  assert_close(fit.relative[0], 1.0 / sqrt(7.5), 1e-15); /* RMS of 1..4 */
  double q = 2.8274333882308138 / sqrt(12.0);
  assert_close(fit.floor_removed[0], sqrt(1.0 - q * q) / sqrt(7.5), 1e-14);
  assert_close(fit.fit[0], 100.0 * (1.0 - 2.0 / sqrt(5.0)), 1e-12);
  assert_true(fit.rms[3] == 0.0 && isnan(fit.fit[3])); /* constant current */
  kiwi_measurement_free(run);
}

static void bad_requests(void **state) {
  (void)state;
  kiwi_params *p = robotino();
  const double t[2] = {0, 1}, values[18] = {0};
  kiwi_measurement *run = NULL;
  assert_int_equal(
      kiwi_measurement_create(&run, 2, 9, t, values, kNames, NULL, NULL),
      KIWI_OK);
  double s[6], c[6];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_run_simulate(p, run, NULL, s, 6, c, 6, &err),
                   KIWI_EARG);
  assert_message_has(err.message,
                     "kp_speed and kff_speed are 0: a measured run needs");
  assert_int_equal(kiwi_run_simulate(p, run, NULL, NULL, 0, NULL, 0, &err), 6);
  assert_int_equal(kiwi_run_simulate(p, run, NULL, s, 5, c, 6, &err),
                   KIWI_ESIZE);
  kiwi_run_columns columns = KIWI_RUN_COLUMNS_INIT;
  columns.speed[1] = "m2speed";
  set_loop(p, 0.3, 1.0, 0.1, 0.1);
  assert_int_equal(kiwi_run_simulate(p, run, &columns, s, 6, c, 6, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "no column named 'm2speed'");
  kiwi_fit_run runs[1] = {{run, 0, NULL, NULL, NULL}};
  kiwi_fit_report report = KIWI_FIT_REPORT_INIT;
  const char *bad_name[1] = {"kp_sped"};
  assert_int_equal(kiwi_fit(NULL, p, runs, 1, bad_name, 1, NULL, &report, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "free parameter 'kp_sped'");
  const char *twice[2] = {"Tc_*", "Tc_2"};
  assert_int_equal(kiwi_fit(NULL, p, runs, 1, twice, 2, NULL, &report, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "'Tc_2' is free twice");
  const char *zero[1] = {"Ts_1"};
  assert_int_equal(kiwi_fit(NULL, p, runs, 1, zero, 1, NULL, &report, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "free parameter 'Ts_1' starts at 0");
  kiwi_fit_options o = KIWI_FIT_OPTIONS_INIT;
  o.starts = 10;
  const char *kp[1] = {"kp_speed"};
  assert_int_equal(kiwi_fit(NULL, p, runs, 1, kp, 1, &o, &report, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "1 to 9 starts");
  /* issue 23, items 19 and 20: a run's fixed values without names (a
   * crash), an unknown name, and a fixed value of the parameter fitted */
  kiwi_fit_run unnamed[1] = {{run, 1, NULL, NULL, NULL}};
  assert_int_equal(kiwi_fit(NULL, p, unnamed, 1, kp, 1, NULL, &report, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "run 1: fixed_count is 1 but fixed_names "
                                  "is NULL");
  const double one[1] = {1.0};
  const char *nope[1] = {"nope"};
  kiwi_fit_run unknown[1] = {{run, 1, nope, one, NULL}};
  assert_int_equal(kiwi_fit(NULL, p, unknown, 1, kp, 1, NULL, &report, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "fixed_names[0] 'nope' is not a parameter");
  kiwi_fit_run contradiction[1] = {{run, 1, kp, one, NULL}};
  assert_int_equal(
      kiwi_fit(NULL, p, contradiction, 1, kp, 1, NULL, &report, &err),
      KIWI_EARG);
  assert_message_has(err.message, "run 1 fixes kp_speed, which is free");
  /* items 13 and 17: a span beyond KIWI_RUN_MAX_SPAN is refused at once
   * (two rows 10^5 s apart took 1.2 GB and 80 s), and a model run with a
   * NaN in it is no comparison */
  const double far[2] = {0, 1e5};
  kiwi_measurement *long_run = NULL;
  assert_int_equal(
      kiwi_measurement_create(&long_run, 2, 9, far, values, kNames, NULL, NULL),
      KIWI_OK);
  assert_int_equal(kiwi_run_simulate(p, long_run, NULL, s, 6, c, 6, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the run ends at t = 100000 s: a run may "
                                  "span at most 3600 s");
  kiwi_measurement_free(long_run);
  double nan_speed[6] = {0, 0, 0, (double)NAN, 0, 0}, zeros[6] = {0};
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(run, NULL, nan_speed, zeros, &fit, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "speed[3] (row 2, motor 1) is not finite");
  kiwi_params_free(p);
  kiwi_measurement_free(run);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(recovers_known_parameters),
      cmocka_unit_test(flags_what_the_data_do_not_see),
      cmocka_unit_test(compare_closed_forms),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
