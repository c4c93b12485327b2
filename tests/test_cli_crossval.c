/*
 * `kiwi crossval`, the few-shot `kiwi fit` of a new floor and `kiwi timing`
 * on synthetic driving runs with known parameters (the library simulates
 * them: the robot's loop, the floor's roller friction, the logs'
 * quantisation and a half-quantum noise), then a short real case on four
 * shipped Robotino 2 runs, and the bad requests.
 */
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "test_util.h"
#include "needs_slicot.h"

#define START KIWI_SOURCE_DIR "/params/robotino2-start.csv"
enum { ROWS = 100, DIRECTIONS = 8 }; /* 3 s at 30 ms; 45 deg apart */

/* The truth: the start file with these loop and floor values. */
static const char *const kNames[] = {"kp_speed", "ki_speed",   "kff_speed",
                                     "t_dead",   "v_deadband", "mu_roller",
                                     "crr",      "x_com"};
static const double kTruth[] = {0.25, 5.0, 0.045, 0.1, 0.8, 0.4, 0.06, -0.012};
#define TRUTHS (sizeof kTruth / sizeof kTruth[0])

static kiwi_params *robot(const double *values) {
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_load(&p, START, NULL), KIWI_OK);
  for (size_t k = 0; k < TRUTHS; ++k) {
    assert_int_equal(kiwi_params_set(p, kNames[k], values[k], NULL), KIWI_OK);
  }
  return p;
}

/* A deterministic standard normal deviate (Box-Muller on an LCG). */
static double normal(unsigned *seed) {
  *seed = *seed * 1103515245u + 12345u;
  double u1 = ((double)((*seed >> 8) & 0xffffu) + 0.5) / 65536.0;
  *seed = *seed * 1103515245u + 12345u;
  double u2 = ((double)((*seed >> 8) & 0xffffu) + 0.5) / 65536.0;
  return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

/* Writes the run of `truth` driving at `speed` m/s in direction `deg`
 * (robot frame) as syn_DEG.csv: t in s, the Robotino 2 column names and
 * sign (a logged motor speed is -16 times the model's wheel speed). */
static void write_run(const kiwi_params *truth, double speed, int deg,
                      unsigned seed) {
  static double t[ROWS], values[9 * ROWS], s[3 * ROWS], c[3 * ROWS];
  const double body[3] = {speed * cos(deg * M_PI / 180.0),
                          speed * sin(deg * M_PI / 180.0), 0.0};
  double wheels[3];
  assert_int_equal(kiwi_kinematics_body_to_wheels(truth, body, wheels, NULL),
                   KIWI_OK);
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.03 * (double)i + 0.001 * (double)(i % 7); /* a jitter */
    for (size_t j = 0; j < 3; ++j) {
      values[j * ROWS + i] = -16.0 * wheels[j];
    }
  }
  static const char *const names[9] = {"m1setvel", "m2setvel", "m3setvel",
                                       "m1vel",    "m2vel",    "m3vel",
                                       "m1cur",    "m2cur",    "m3cur"};
  kiwi_measurement *setpoints = NULL;
  assert_int_equal(kiwi_measurement_create(&setpoints, ROWS, 9, t, values,
                                           names, NULL, NULL),
                   KIWI_OK);
  assert_int_equal(
      kiwi_run_simulate(truth, setpoints, NULL, s, 3 * ROWS, c, 3 * ROWS, NULL),
      KIWI_OK);
  kiwi_measurement_free(setpoints);
  char name[1024];
  snprintf(name, sizeof name, "%s/syn_%03d.csv", KIWI_TEST_TMP, deg);
  FILE *file = fopen(name, "wb");
  assert_non_null(file);
  fputs("t,m1setvel,m2setvel,m3setvel,m1vel,m2vel,m3vel,m1cur,m2cur,m3cur\n",
        file);
  const double q = 2.8274333882308138, qi = 1.0 / 39.0;
  for (size_t i = 0; i < ROWS; ++i) {
    fprintf(file, "%.6f", t[i]);
    for (size_t j = 0; j < 3; ++j) {
      fprintf(file, ",%.17g", values[j * ROWS + i]);
    }
    for (size_t j = 0; j < 3; ++j) {
      fprintf(file, ",%.17g",
              q * round((s[3 * i + j] + 0.5 * q * normal(&seed)) / q));
    }
    for (size_t j = 0; j < 3; ++j) {
      fprintf(file, ",%.17g",
              qi * round((c[3 * i + j] + 0.5 * qi * normal(&seed)) / qi));
    }
    fputc('\n', file);
  }
  fclose(file);
}

/* The start file with `values` as a parameter file at path. */
static void write_params(const char *path, const double *values) {
  kiwi_params *p = robot(values);
  FILE *file = fopen(path, "wb");
  assert_non_null(file);
  fputs("name,value,unit,description\n", file);
  for (size_t k = 0; k < kiwi_params_name_count(); ++k) {
    if (!kiwi_params_applies(p, k)) {
      continue; /* the general layouts' */
    }
    double v = 0.0;
    assert_int_equal(kiwi_params_get(p, kiwi_params_name(k), &v, NULL),
                     KIWI_OK);
    fprintf(file, "%s,%.17g,%s,\n", kiwi_params_name(k), v,
            kiwi_params_unit(k));
  }
  fclose(file);
  kiwi_params_free(p);
}

static int setup_runs(void **state) {
  (void)state;
  kiwi_params *truth = robot(kTruth);
  for (int d = 0; d < DIRECTIONS; ++d) {
    write_run(truth, 0.2, 45 * d, 1000u + (unsigned)d);
  }
  kiwi_params_free(truth);
  /* the start: t_dead and mu_roller 30 % off, the rest true (kp_speed and
   * kff_speed trade places on runs at one speed: not these) */
  double off[TRUTHS];
  memcpy(off, kTruth, sizeof off);
  off[5] *= 0.7;
  write_params(KIWI_TEST_TMP "/floor.csv", off); /* a robot on another floor */
  off[3] *= 1.3;
  write_params(KIWI_TEST_TMP "/start.csv", off);
  return 0;
}

/* The numbers of every "key": in text, in order; their count. */
static size_t json_all(const char *text, const char *key, double *out,
                       size_t capacity) {
  char quoted[64];
  snprintf(quoted, sizeof quoted, "\"%s\": ", key);
  size_t count = 0;
  for (const char *at = strstr(text, quoted); at != NULL && count < capacity;
       at = strstr(at + 1, quoted)) {
    out[count++] = strtod(at + strlen(quoted), NULL);
  }
  return count;
}

#define SYN KIWI_TEST_TMP "/syn_*.csv"

/* Two folds of four directions: each fit finds the truth again, and the
 * held-out runs are predicted to the noise (half a quantum, about 2 % of
 * the RMS at 0.2 m/s, and the start's rows). */
static void crossval_recovers_known_parameters(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = kiwi("crossval --data '" SYN "' --params " KIWI_TEST_TMP
               "/start.csv --free t_dead,mu_roller --folds 2 --starts 1 "
               "--black-box 1 --format json");
  if (r.status != 0) {
    print_error("%s\n", r.err);
  }
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  double dead[4], mu[4], train[4], test[4], error[16];
  assert_int_equal(json_all(r.out, "t_dead", dead, 4), 2);
  assert_int_equal(json_all(r.out, "mu_roller", mu, 4), 2);
  assert_int_equal(json_all(r.out, "train", train, 4), 2);
  assert_int_equal(json_all(r.out, "test", test, 4), 2);
  for (int f = 0; f < 2; ++f) {
    assert_close(dead[f], kTruth[3], 0.02);
    assert_close(mu[f], kTruth[5], 0.02);
    assert_true(train[f] == 4.0 && test[f] == 4.0);
  }
  assert_int_equal(json_all(r.out, "speed_pooled", error, 16), DIRECTIONS);
  for (int k = 0; k < DIRECTIONS; ++k) {
    assert_true(error[k] > 0.0 && error[k] < 0.045);
  }
  assert_message_has(r.out, "\"pooled\": [\n    {\"group\": \"syn\", "
                            "\"speed\": 0.20000000000000001, \"runs\": 8");
  assert_message_has(r.out, "\"better_than_black_box\": 1");
  run_free(&r);
}

/* A new floor from one run: only mu_roller free, from a file whose floor
 * is 30 % off; the fitted file predicts the other runs to the noise. */
static void few_shot_fit_of_a_floor(void **state) {
  (void)state;
  run r =
      kiwi("fit --data " KIWI_TEST_TMP "/syn_045.csv --params " KIWI_TEST_TMP
           "/floor.csv --free mu_roller --starts 1 --out " KIWI_TEST_TMP
           "/new_floor.csv --format json");
  if (r.status != 0) {
    print_error("%s\n", r.err);
  }
  assert_int_equal(r.status, 0);
  double mu = 0.0;
  assert_int_equal(json_all(r.out, "value", &mu, 1), 1);
  assert_close(mu, kTruth[5], 0.02);
  run_free(&r);
  r = kiwi("validate --data " KIWI_TEST_TMP
           "/syn_180.csv --params " KIWI_TEST_TMP
           "/new_floor.csv --format json");
  assert_int_equal(r.status, 0);
  double pooled[2];
  assert_int_equal(json_all(r.out, "speed_pooled", pooled, 2), 1);
  assert_true(pooled[0] < 0.045);
  run_free(&r);
}

/* The result of a many-run fit does not depend on how many threads run
 * its simulations: the printed fit is the same to the last digit. */
static void threads_do_not_change_the_fit(void **state) {
  (void)state;
  run one = kiwi("fit --data '" SYN "' --params " KIWI_TEST_TMP
                 "/start.csv --free t_dead,mu_roller,crr --starts 1 "
                 "--threads 1 --format json");
  run three = kiwi("fit --data '" SYN "' --params " KIWI_TEST_TMP
                   "/start.csv --free t_dead,mu_roller,crr --starts 1 "
                   "--threads 3 --format json");
  assert_int_equal(one.status, 0);
  assert_int_equal(three.status, 0);
  assert_string_equal(one.out, three.out);
  run_free(&one);
  run_free(&three);
}

/* The runs start moving at t = 0 with a dead time of 0.1 s: the answer
 * shows up after it, within the rows the rise to a quantum takes. */
static void timing_of_the_synthetic_starts(void **state) {
  (void)state;
  run r = kiwi("timing --data '" SYN "' --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  double changes = 0.0, delay = 0.0, explained = 0.0, histogram[10];
  assert_int_equal(json_all(r.out, "changes", &changes, 1), 1);
  assert_true(changes == DIRECTIONS);
  assert_int_equal(json_numbers(r.out, "rows_histogram", histogram, 10), 10);
  double sum = 0.0;
  for (int k = 0; k < 10; ++k) {
    sum += histogram[k];
  }
  assert_true(sum == changes);
  assert_int_equal(json_all(r.out, "delay", &delay, 1), 1);
  assert_true(delay > 0.1 && delay < 0.1 + 0.07);
  assert_int_equal(json_all(r.out, "explained", &explained, 1), 1);
  assert_true(explained > 0.5 && explained <= 1.0);
  run_free(&r);
  r = kiwi("timing --data '" SYN "'");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "8 set-point changes in 8 runs");
  run_free(&r);
}

/* Four real runs at 0.1 m/s, two folds, one free value: the command runs
 * on the shipped logs and prints its table. */
static void short_real_case(void **state) {
  (void)state;
  run r = kiwi("crossval --data "
               "'data/robotino2/driving/gray_exp0[0-3].csv@group=gray' "
               "--params " START " --free kff_speed --folds 2 --starts 1 "
               "--format json");
  if (r.status != 0) {
    print_error("%s\n", r.err);
  }
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  double median = 0.0;
  assert_int_equal(json_all(r.out, "speed_median", &median, 1), 1);
  assert_true(median > 0.03 && median < 0.2);
  assert_message_has(r.out,
                     "{\"group\": \"gray\", \"speed\": 0.10000000000000001, "
                     "\"runs\": 4");
  run_free(&r);
}

static void bad_requests(void **state) {
  (void)state;
  const cli_case cases[] = {
      {"crossval --data '" SYN "' --params " START,
       "--free NAME,.. is required"},
      {"crossval --data '" SYN "' --free kp_speed --folds 1",
       "--folds needs a whole number from 2 to 50"},
      {"crossval --data '" SYN "' --free kp_speed --folds 9 --params " START,
       "--folds 9: more folds than the 8 directions"},
      {"crossval --data '" SYN "' --free kp_speed --black-box 0",
       "--black-box needs an order from 1 to 20"},
      {"crossval --data '" SYN "' --free kp_speed --out x.csv",
       "unknown option '--out'"},
      {"crossval --data '" SYN "' --free no_such --params " START, "no_such"},
      {"timing --data tests/data/no_setpoints.csv",
       "no column named 'm1setvel'"},
      {"timing", "--data"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(crossval_recovers_known_parameters),
      cmocka_unit_test(few_shot_fit_of_a_floor),
      cmocka_unit_test(threads_do_not_change_the_fit),
      cmocka_unit_test(timing_of_the_synthetic_starts),
      cmocka_unit_test(short_real_case),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, setup_runs, NULL);
}
