/*
 * The run commands on a four-wheel mecanum base (kiwi validate, fit, ident,
 * timing, crossval): a run of its own, simulated here by the library inside
 * the base's speed loop and written as a CSV with four motors' columns; the
 * CLI's numbers against the library's, every motor in the output, and the
 * column lists that do not fit the robot refused.
 */
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "test_util.h"
#include "needs_slicot.h"

enum { ROWS = 100 };

static const char kLoop[] =
    "ki_speed,0.4,V/rad,stated\n"
    "kff_speed,0.037,V*s/rad,stated\nT_speed,0.01,s,stated\n"
    "t_dead,0.05,s,stated\nV_supply,24,V,stated\nTc_1,0.08,N*m,stated\n"
    "Tc_2,0.08,N*m,stated\nTc_3,0.08,N*m,stated\nTc_4,0.08,N*m,stated\n";

/* The youBot base file with its speed loop, under the scratch folder as
 * `name`, with kp_speed `kp` (0: the truth's 0.02). */
static const char *base_file(const char *name, double kp) {
  char *base = slurp(KIWI_SOURCE_DIR "/params/youbot-base.csv");
  assert_non_null(base);
  size_t length = strlen(base);
  char *text = malloc(length + sizeof kLoop + 64);
  assert_non_null(text);
  memcpy(text, base, length);
  strcpy(text + length, kLoop);
  snprintf(text + strlen(text), 64, "kp_speed,%.17g,V*s/rad,stated\n",
           kp > 0.0 ? kp : 0.02);
  static char path[2][1024];
  char *into = path[kp > 0.0];
  snprintf(into, 1024, "%s", scratch(name, text));
  free(text);
  free(base);
  return into;
}

/* A run of the base of the file `truth`: forward, sideways, turning, in
 * the logs' sense (speed_sign -1, the default), as a CSV of t and 12
 * columns. */
static const char *four_motor_run(const char *truth) {
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_load(&p, truth, NULL), KIWI_OK);
  static const char *names[12] = {
      "m1setvel", "m2setvel", "m3setvel", "m4setvel", "m1vel", "m2vel",
      "m3vel",    "m4vel",    "m1cur",    "m2cur",    "m3cur", "m4cur"};
  static double t[ROWS], values[12 * ROWS];
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.03 * (double)i;
    double b[3] = {t[i] < 1.0 ? 0.2 : 0.0, t[i] < 1.0 ? 0.0 : -0.15,
                   t[i] < 2.0 ? 0.0 : 0.8};
    double w[4];
    assert_int_equal(kiwi_layout_body_to_wheels(p, b, w, 4, NULL), KIWI_OK);
    for (size_t j = 0; j < 4; ++j) {
      kiwi_wheel wheel;
      assert_int_equal(kiwi_layout_wheel(p, j, &wheel, NULL), KIWI_OK);
      values[j * ROWS + i] = -w[j] / wheel.gear; /* the logs' sense */
    }
  }
  kiwi_measurement *m = NULL;
  assert_int_equal(
      kiwi_measurement_create(&m, ROWS, 12, t, values, names, NULL, NULL),
      KIWI_OK);
  double speed[4 * ROWS], current[4 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_run_simulate(p, m, NULL, speed, 4 * ROWS, current, 4 * ROWS, &err),
      KIWI_OK);
  kiwi_measurement_free(m);
  kiwi_params_free(p);
  size_t size = 64 + ROWS * 13 * 26;
  char *text = malloc(size), *at = text;
  assert_non_null(text);
  at += sprintf(at, "t");
  for (size_t k = 0; k < 12; ++k) {
    at += sprintf(at, ",%s", names[k]);
  }
  for (size_t i = 0; i < ROWS; ++i) {
    at += sprintf(at, "\n%.17g", t[i]);
    for (size_t j = 0; j < 4; ++j) {
      at += sprintf(at, ",%.17g", values[j * ROWS + i]);
    }
    for (size_t k = 0; k < 8; ++k) {
      at += sprintf(at, ",%.17g",
                    k < 4 ? speed[4 * i + k] : current[4 * i + k - 4]);
    }
  }
  strcpy(at, "\n");
  static char path[1024];
  snprintf(path, sizeof path, "%s", scratch("four.csv", text));
  free(text);
  return path;
}

/* The number after `key` in `text`. */
static double number_after(const char *text, const char *key) {
  const char *at = strstr(text, key);
  assert_non_null(at);
  return strtod(at + strlen(key), NULL);
}

/* kiwi validate of a model with another kp against the run: its pooled
 * error is the library's, every motor is a channel, and the text pools
 * "the four motors". */
static void validate_four_motors(void **state) {
  (void)state;
  const char *truth = base_file("truth.csv", 0.0);
  const char *data = four_motor_run(truth);
  const char *other = base_file("other.csv", 0.03);
  kiwi_params *q = NULL;
  assert_int_equal(kiwi_params_load(&q, other, NULL), KIWI_OK);
  kiwi_measurement *m = NULL;
  assert_int_equal(kiwi_measurement_load(&m, data, NULL, NULL), KIWI_OK);
  double speed[4 * ROWS], current[4 * ROWS];
  assert_int_equal(
      kiwi_run_simulate(q, m, NULL, speed, 4 * ROWS, current, 4 * ROWS, NULL),
      KIWI_OK);
  kiwi_run_columns c = KIWI_RUN_COLUMNS_INIT;
  c.motors = 4;
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(m, &c, speed, current, &fit, NULL),
                   KIWI_OK);
  assert_true(fit.pooled[0] > 1e-3); /* the other kp shows */
  char args[4096];
  snprintf(args, sizeof args, "validate --params %s --data %s --format json",
           other, data);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_close(number_after(r.out, "\"speed_pooled\": "), fit.pooled[0], 1e-15);
  assert_close(number_after(r.out, "\"current_pooled\": "), fit.pooled[1],
               1e-15);
  assert_message_has(r.out, "{\"name\": \"m4vel\"");
  assert_message_has(r.out, "{\"name\": \"m4cur\"");
  run_free(&r);
  char series_path[1024];
  snprintf(series_path, sizeof series_path, "%s", scratch("series.csv", ""));
  snprintf(args, sizeof args, "validate --params %s --data %s --output-csv %s",
           other, data, series_path);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "the four motors pooled");
  assert_message_has(r.out, "  m4vel ");
  run_free(&r);
  char *series = slurp(series_path);
  assert_non_null(series);
  assert_message_has(series, "t,m1vel,m2vel,m3vel,m4vel,m1cur,m2cur,m3cur,"
                             "m4cur\n");
  free(series);
  kiwi_measurement_free(m);
  kiwi_params_free(q);
}

/* kiwi fit of kp_speed from the other file's 0.03 comes back to 0.02;
 * every motor's errors per run. */
static void fit_four_motors(void **state) {
  (void)state;
  const char *truth = base_file("truth.csv", 0.0);
  const char *data = four_motor_run(truth);
  const char *other = base_file("other.csv", 0.03);
  char args[4096];
  snprintf(args, sizeof args,
           "fit --params %s --data %s --free kp_speed,Tc_* --starts 1 "
           "--format json",
           other, data);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_close(number_after(r.out, "\"kp_speed\": {\"value\": "), 0.02, 1e-4);
  assert_close(number_after(r.out, "\"Tc_*\": {\"value\": "), 0.08, 1e-4);
  const char *rel = strstr(r.out, "\"speed_relative\": [");
  assert_non_null(rel);
  const char *end = strchr(rel, ']');
  size_t commas = 0;
  for (const char *at = rel; at < end; ++at) {
    commas += *at == ',';
  }
  assert_int_equal(commas, 3); /* four motors */
  run_free(&r);
}

/* kiwi ident takes four motors from the column lists; timing reads them
 * too; lists that do not fit are refused. */
static void ident_timing_and_bad_lists(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const char *truth = base_file("truth.csv", 0.0);
  const char *data = four_motor_run(truth);
  const char *lists = "--setpoints m1setvel,m2setvel,m3setvel,m4setvel "
                      "--speeds m1vel,m2vel,m3vel,m4vel";
  char args[4096];
  snprintf(args, sizeof args, "ident --data %s %s --order 2", data, lists);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "motor 4: order 2");
  run_free(&r);
  snprintf(args, sizeof args, "timing --data %s %s --format json", data, lists);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"rows\": [");
  run_free(&r);
  snprintf(args, sizeof args,
           "validate --params %s --data %s --speeds m1vel,m2vel,m3vel", truth,
           data);
  assert_exit_2(args, "the run's columns name 3 motors");
  snprintf(args, sizeof args,
           "validate --params %s --data %s --speeds m1vel,m2vel,m3vel,m4vel "
           "--currents m1cur,m2cur,m3cur",
           truth, data);
  assert_exit_2(args, "--currents names 3 motors, an earlier list 4");
  snprintf(args, sizeof args,
           "validate --params %s --data %s --speeds a,b,c,d,e,f,g,h,i", truth,
           data);
  assert_exit_2(args, "3 to 8 names");
  snprintf(args, sizeof args,
           "validate --params params/youbot-base.csv "
           "--data %s",
           data);
  assert_exit_2(args, "kp_speed and kff_speed are 0"); /* no loop given */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(validate_four_motors),
      cmocka_unit_test(fit_four_motors),
      cmocka_unit_test(ident_timing_and_bad_lists),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
