/*
 * Runs driven by their logged voltages (kiwi/run.h, version 3 columns):
 * a lifted robot's wheel against the first-order closed form of its motor
 * (and its other wheels standing still: no body couples them); the wheel
 * angles of kiwi_run_compare against a closed form; parameters fitted back
 * by their angles from speeds with spikes and steps like the udea-kiwi
 * logs'; a track's clock offset and heading recovered; repeated time
 * stamps dropped when asked; and every bad input.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"

enum { ROWS = 400 };

/* The udea-kiwi robot of params/udea-kiwi.csv with round motor values:
 * no friction, a short electrical time constant. */
static kiwi_params *udea(double lifted) {
  kiwi_params *p = kiwi_test_load("params/udea-kiwi.csv");
  kiwi_test_set(p, "lifted", lifted);
  for (size_t i = 0; i < 3; ++i) {
    kiwi_test_set_wheel(p, "Tc_", i, 0.0);
    kiwi_test_set_wheel(p, "L_", i, 1e-5);
    kiwi_test_set_wheel(p, "kt_", i, 0.45);
    kiwi_test_set_wheel(p, "ke_", i, 0.45);
    kiwi_test_set_wheel(p, "R_", i, 5.0);
    kiwi_test_set_wheel(p, "Theta_", i, 0.002);
  }
  return p;
}

static kiwi_run_columns drive_columns(void) {
  kiwi_run_columns c = KIWI_RUN_COLUMNS_INIT;
  static const char *const u[3] = {"u1", "u2", "u3"};
  static const char *const w[3] = {"w1", "w2", "w3"};
  for (int j = 0; j < 3; ++j) {
    c.voltage[j] = u[j];
    c.speed[j] = w[j];
    c.current[j] = NULL;
  }
  c.speed_sign = 1.0;
  c.speed_quantum = 0.0;
  return c;
}

/* A run every 10 ms from t = 0.01 s of duties u(t) (%) and speeds w (rad/s;
 * NULL: zeros). */
static kiwi_measurement *drive_run(double duty[][3], const double *w) {
  static const char *const names[6] = {"u1", "u2", "u3", "w1", "w2", "w3"};
  double t[ROWS], *v = calloc(6 * ROWS, sizeof(double));
  assert_non_null(v);
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.01 * (double)(i + 1);
    for (size_t j = 0; j < 3; ++j) {
      v[j * ROWS + i] = duty[i][j];
      v[(3 + j) * ROWS + i] = w != NULL ? w[3 * i + j] : 0.0;
    }
  }
  kiwi_measurement *m = NULL;
  assert_int_equal(
      kiwi_measurement_create(&m, ROWS, 6, t, v, names, NULL, NULL), KIWI_OK);
  free(v);
  return m;
}

/* Lifted, 40 % on wheel 1 from its first row: w1 = w (1 - exp(-t' / tau))
 * with w = kt V / (kt ke + B R) and tau = Theta R / (kt ke) (L / R = 2 us
 * is far below); wheels 2 and 3 stay still. */
static void lifted_wheel_closed_form(void **state) {
  (void)state;
  kiwi_params *p = udea(1.0);
  double(*duty)[3] = calloc(ROWS, sizeof *duty);
  assert_non_null(duty);
  for (size_t i = 0; i < ROWS; ++i) {
    duty[i][0] = 40.0;
  }
  kiwi_measurement *run = drive_run(duty, NULL);
  kiwi_run_columns c = drive_columns();
  double speed[3 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_run_simulate(p, run, &c, speed, 3 * ROWS, NULL, 0, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  const double V = 0.4 * 22.2, w_end = V / 0.45,
               tau = 0.002 * 5.0 / (0.45 * 0.45);
  for (size_t i = 0; i < ROWS; ++i) {
    double since = 0.01 * (double)i; /* held from the first row, t = 0.01 */
    double want = w_end * (1.0 - exp(-since / tau));
    if (!(fabs(speed[3 * i] - want) <= 2e-4 * w_end)) {
      print_error("row %zu: %.9g rad/s, the closed form %.9g\n", i,
                  speed[3 * i], want);
      fail();
    }
    assert_true(fabs(speed[3 * i + 1]) < 1e-9 && fabs(speed[3 * i + 2]) < 1e-9);
  }
  /* on the floor wheel 1 also carries the body: it speeds up slower */
  double floor[3 * ROWS];
  kiwi_test_set(p, "lifted", 0.0);
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, floor, 3 * ROWS, NULL, 0, NULL), KIWI_OK);
  assert_true(floor[3 * 5] < 0.9 * speed[3 * 5]);
  kiwi_measurement_free(run);
  free(duty);
  kiwi_params_free(p);
}

/* Measured 1 rad/s on every wheel, the model 1.1: the angle error is 0.1
 * of the angle at every row, 10 % pooled. */
static void angles_closed_form(void **state) {
  (void)state;
  double(*duty)[3] = calloc(ROWS, sizeof *duty);
  double *w = malloc(3 * ROWS * sizeof(double));
  double *model = malloc(3 * ROWS * sizeof(double));
  assert_true(duty != NULL && w != NULL && model != NULL);
  for (size_t i = 0; i < 3 * ROWS; ++i) {
    w[i] = 1.0;
    model[i] = 1.1;
  }
  kiwi_measurement *run = drive_run(duty, w);
  kiwi_run_columns c = drive_columns();
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(run, &c, model, NULL, &fit, NULL), KIWI_OK);
  assert_close(fit.angle_pooled, 0.1, 1e-12);
  for (size_t j = 0; j < 3; ++j) {
    assert_close(fit.angle_relative[j], 0.1, 1e-12);
  }
  assert_true(isnan(fit.pooled[1])); /* no currents logged */
  /* a version 2 caller gets its fields and no more */
  kiwi_run_fit v2;
  memset(&v2, 0x5a, sizeof v2);
  v2.version = 2;
  assert_int_equal(kiwi_run_compare(run, &c, model, NULL, &v2, NULL), KIWI_OK);
  assert_int_equal(v2.version, 2);
  assert_close(v2.pooled[0], fit.pooled[0], 0.0);
  unsigned char tail[sizeof v2.angle_rms];
  memset(tail, 0x5a, sizeof tail);
  assert_memory_equal(v2.angle_rms, tail, sizeof tail);
  kiwi_measurement_free(run);
  free(model);
  free(w);
  free(duty);
}

/* Stepped duties on a lifted robot of known per-wheel ke; the "measured"
 * speeds are the simulation quantised to 2.38 rad/s with a spike of +-60
 * rad/s every 37th row, as the logs have them: fitted by the angles from
 * a start 30 % off, ke comes back within 5 % (measured: within 3.4 %; the
 * spikes that do not cancel in a wheel's angle bias it), and within 3 %
 * (2.5 %) once kiwi_measurement_hampel has taken the spikes out. */
static void fit_back_by_angles(void **state) {
  (void)state;
  kiwi_params *truth = udea(1.0);
  const double ke[3] = {0.40, 0.45, 0.50};
  for (size_t i = 0; i < 3; ++i) {
    kiwi_test_set_wheel(truth, "ke_", i, ke[i]);
  }
  double(*duty)[3] = calloc(ROWS, sizeof *duty);
  double *w = malloc(3 * ROWS * sizeof(double));
  assert_true(duty != NULL && w != NULL);
  for (size_t i = 0; i < ROWS; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      duty[i][j] = 10.0 + 10.0 * (double)(i / 100) + 2.0 * (double)j;
    }
  }
  kiwi_measurement *clean = drive_run(duty, NULL);
  kiwi_run_columns c = drive_columns();
  assert_int_equal(
      kiwi_run_simulate(truth, clean, &c, w, 3 * ROWS, NULL, 0, NULL), KIWI_OK);
  for (size_t i = 0; i < 3 * ROWS; ++i) {
    w[i] = 2.38 * round(w[i] / 2.38) + (i % 37 == 0 ? (i % 2 ? 60 : -60) : 0);
  }
  kiwi_measurement *run = drive_run(duty, w);
  kiwi_params *start = NULL;
  assert_int_equal(kiwi_params_copy(&start, truth, NULL), KIWI_OK);
  for (size_t i = 0; i < 3; ++i) {
    kiwi_test_set_wheel(start, "ke_", i, 0.7 * ke[i]);
  }
  kiwi_fit_run one = {run, 0, NULL, NULL, NULL};
  const char *free_names[3] = {"ke_1", "ke_2", "ke_3"};
  kiwi_fit_options o = KIWI_FIT_OPTIONS_INIT;
  o.columns = &c;
  o.starts = 1;
  o.speed_weight = 0.0;
  o.angle_weight = 1.0;
  o.current_weight = 0.0;
  kiwi_fit_report report = KIWI_FIT_REPORT_INIT;
  kiwi_params *fitted = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  double raw_worst = 0.0, worst = 0.0;
  int status =
      kiwi_fit(&fitted, start, &one, 1, free_names, 3, &o, &report, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  for (size_t i = 0; i < 3; ++i) {
    assert_close(report.value[i], ke[i], 0.05);
    raw_worst = fmax(raw_worst, fabs(report.value[i] / ke[i] - 1.0));
  }
  kiwi_params_free(fitted);
  /* the spikes out first (the Hampel identifier, one quantum least): ke
   * comes back within 3 %, closer than from the raw speeds (measured:
   * 2.5 % at worst against 3.4 %) */
  const char *speeds[3] = {"w1", "w2", "w3"};
  kiwi_hampel_options hampel = KIWI_HAMPEL_OPTIONS_INIT;
  hampel.min_deviation = 2.38;
  kiwi_measurement *despiked = NULL;
  size_t replaced = 0;
  assert_int_equal(kiwi_measurement_hampel(&despiked, run, speeds, 3, &hampel,
                                           &replaced, NULL),
                   KIWI_OK);
  assert_true(replaced >= 3 * ROWS / 37 && replaced <= 3 * ROWS / 37 + 12);
  one.data = despiked;
  fitted = NULL;
  assert_int_equal(
      kiwi_fit(&fitted, start, &one, 1, free_names, 3, &o, &report, &err),
      KIWI_OK);
  for (size_t i = 0; i < 3; ++i) {
    assert_close(report.value[i], ke[i], 0.03);
    worst = fmax(worst, fabs(report.value[i] / ke[i] - 1.0));
  }
  assert_true(worst < raw_worst);
  kiwi_params_free(fitted);
  kiwi_measurement_free(despiked);
  kiwi_params_free(start);
  kiwi_measurement_free(run);
  kiwi_measurement_free(clean);
  free(w);
  free(duty);
  kiwi_params_free(truth);
}

/* A track of the robot's own path (the model's, noise-free) on a clock
 * 1.234 s ahead, the robot starting at (0.3, -0.2) m turned 0.7 rad: the
 * offset comes back within 1 ms and the heading within 1e-3 rad. */
static void clock_offset_recovered(void **state) {
  (void)state;
  kiwi_params *p = udea(0.0);
  double(*duty)[3] = calloc(ROWS, sizeof *duty);
  double *w = malloc(3 * ROWS * sizeof(double));
  assert_true(duty != NULL && w != NULL);
  for (size_t i = 0; i < ROWS; ++i) { /* ahead, then a turn, then aside */
    int phase = (int)(i / 100);
    const double pattern[4][3] = {
        {-20, 40, -20}, {20, 20, 20}, {35, 0, -35}, {-10, -25, 35}};
    for (size_t j = 0; j < 3; ++j) {
      duty[i][j] = i < 20 ? 0.0 : pattern[phase][j];
    }
  }
  kiwi_measurement *clean = drive_run(duty, NULL);
  kiwi_run_columns c = drive_columns();
  assert_int_equal(kiwi_run_simulate(p, clean, &c, w, 3 * ROWS, NULL, 0, NULL),
                   KIWI_OK);
  kiwi_measurement *run = drive_run(duty, w);
  const double pose0[3] = {0.3, -0.2, 0.7}, ahead = 1.234;
  double path[3 * ROWS];
  assert_int_equal(kiwi_run_odometry(p, run, &c, pose0, path, 3 * ROWS, NULL),
                   KIWI_OK);
  /* the track: every row of the run on its own clock, and 3 s more either
   * side standing where the run starts and ends */
  enum { EXTRA = 300, TRACK = ROWS + 2 * EXTRA };
  double tt[TRACK], xy[2 * TRACK];
  for (size_t k = 0; k < TRACK; ++k) {
    size_t i = k < EXTRA ? 0 : k - EXTRA < ROWS ? k - EXTRA : ROWS - 1;
    tt[k] = 0.01 * (double)k - 3.0 + 0.01 + ahead;
    xy[k] = path[3 * i];
    xy[TRACK + k] = path[3 * i + 1];
  }
  static const char *const names[2] = {"x_m", "y_m"};
  kiwi_measurement *track = NULL;
  assert_int_equal(
      kiwi_measurement_create(&track, TRACK, 2, tt, xy, names, NULL, NULL),
      KIWI_OK);
  double offset = 0.0, heading = 0.0, rms = 1.0;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_run_clock_offset(p, run, &c, track, NULL, 0.0, 5.0, &offset,
                                     &heading, &rms, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_true(fabs(offset - ahead) < 1e-3);
  assert_true(fabs(heading - 0.7) < 1e-3);
  assert_true(rms < 1e-3);
  /* the resampled track at that offset is the path */
  double at[2 * ROWS];
  size_t inside = 0;
  assert_int_equal(kiwi_run_track_resample(track, NULL, ahead,
                                           kiwi_measurement_time(run), ROWS, at,
                                           2 * ROWS, &inside, NULL),
                   KIWI_OK);
  assert_int_equal(inside, ROWS);
  assert_close(at[2 * (ROWS - 1)], path[3 * (ROWS - 1)], 1e-9);
  /* bad inputs */
  assert_int_equal(kiwi_run_clock_offset(p, run, &c, track, NULL, 0.0, 0.0,
                                         &offset, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "max_offset > 0");
  assert_int_equal(kiwi_run_clock_offset(p, run, &c, track, NULL, 100.0, 1.0,
                                         &offset, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "puts half the run's rows inside the track");
  assert_int_equal(kiwi_run_track_resample(track, NULL, (double)NAN, tt, 1, at,
                                           2, NULL, &err),
                   KIWI_EARG);
  assert_int_equal(
      kiwi_run_track_resample(track, NULL, 0.0, tt, 2, NULL, 0, NULL, NULL),
      4); /* a size query */
  static const char *const wrong[2] = {"x", "y_m"};
  assert_int_equal(
      kiwi_run_track_resample(track, wrong, 0.0, tt, 1, at, 2, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "'x'");
  kiwi_measurement *still = drive_run(duty, NULL); /* a robot that stands */
  assert_int_equal(kiwi_run_clock_offset(p, still, &c, track, NULL, 0.0, 1.0,
                                         &offset, NULL, NULL, &err),
                   KIWI_ENUMERIC);
  assert_message_has(err.message, "too little to match");
  kiwi_measurement_free(still);
  kiwi_measurement_free(track);
  kiwi_measurement_free(run);
  kiwi_measurement_free(clean);
  free(w);
  free(duty);
  kiwi_params_free(p);
}

/* A repeated time stamp: refused by default, dropped (the first row kept)
 * when the format asks. */
static void repeated_time_stamps(void **state) {
  (void)state;
  const char *text = "t, a\n0.01, 1\n0.02, 2\n0.02, 3\n0.03, 4\n";
  kiwi_measurement *m = NULL;
  kiwi_measurement_format f = KIWI_MEASUREMENT_FORMAT_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_measurement_parse(&m, text, strlen(text), "r", &f, &err),
      KIWI_EPARSE);
  assert_message_has(err.message, "r:4: time 0.02 is not after");
  kiwi_measurement_format udea_format = KIWI_MEASUREMENT_FORMAT_UDEA;
  assert_int_equal(
      kiwi_measurement_parse(&m, text, strlen(text), "r", &udea_format, &err),
      KIWI_OK);
  assert_int_equal(kiwi_measurement_row_count(m), 3);
  assert_close(kiwi_measurement_values(m, 0)[1], 2.0, 0.0);
  assert_close(kiwi_measurement_values(m, 0)[2], 4.0, 0.0);
  kiwi_measurement_free(m);
  /* a version 1 format knows no drop: refused as before */
  f.version = 1;
  assert_int_equal(
      kiwi_measurement_parse(&m, text, strlen(text), "r", &f, NULL),
      KIWI_EPARSE);
}

/* lifted: 0 or 1; the mass matrix of a lifted Kiwi is zero. */
static void lifted_parameter(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_set(p, "lifted", 0.5, &err), KIWI_EPARAM);
  assert_message_has(err.message, "must be 0 or 1");
  double M[9];
  kiwi_test_set(p, "lifted", 1.0);
  assert_int_equal(kiwi_model_mass_matrix(p, M, NULL), KIWI_OK);
  for (int i = 0; i < 9; ++i) {
    assert_true(M[i] == 0.0);
  }
  kiwi_params_free(p);
}

/* Bad voltage-driven runs say what is wrong. */
static void bad_voltage_runs(void **state) {
  (void)state;
  kiwi_params *p = udea(1.0);
  double(*duty)[3] = calloc(ROWS, sizeof *duty);
  assert_non_null(duty);
  kiwi_measurement *run = drive_run(duty, NULL);
  kiwi_run_columns c = drive_columns();
  double speed[3 * ROWS];
  kiwi_error err = KIWI_ERROR_INIT;
  c.voltage_scale = -1.0;
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, speed, 3 * ROWS, NULL, 0, &err), KIWI_EARG);
  assert_message_has(err.message, "voltage_scale = -1");
  c.voltage_scale = 0.0;
  kiwi_test_set(p, "V_supply", 0.0);
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, speed, 3 * ROWS, NULL, 0, &err), KIWI_EARG);
  assert_message_has(err.message, "but V_supply is 0");
  c.voltage_scale = 0.2; /* V per logged unit: runs without V_supply */
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, speed, 3 * ROWS, NULL, 0, &err), KIWI_OK);
  c.voltage[1] = "nonesuch";
  assert_int_equal(
      kiwi_run_simulate(p, run, &c, speed, 3 * ROWS, NULL, 0, &err), KIWI_EARG);
  assert_message_has(err.message, "nonesuch");
  kiwi_measurement_free(run);
  free(duty);
  kiwi_params_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lifted_wheel_closed_form),
      cmocka_unit_test(angles_closed_form),
      cmocka_unit_test(fit_back_by_angles),
      cmocka_unit_test(clock_offset_recovered),
      cmocka_unit_test(repeated_time_stamps),
      cmocka_unit_test(lifted_parameter),
      cmocka_unit_test(bad_voltage_runs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
