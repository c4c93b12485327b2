/*
 * Subspace identification (kiwi/subspace.h): noise-free data of known
 * systems give back their order and their Markov parameters D, C A^k B
 * (which do not depend on the state basis) to rounding, by N4SID and
 * MOESP, from one experiment or from several unconnected ones; two
 * threads identifying at once get the same answers; a measured run's
 * motors are identified and played back (kiwi/run_system.h); bad data and
 * requests say what is wrong.
 */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

enum { SAMPLES = 1200, MARKOV = 25 };

/* A deterministic input: +-1 steps held for 1 to 4 samples (LCG), rich
 * enough for any order below the block rows. */
static void random_input(double *u, size_t samples, size_t m, unsigned seed) {
  unsigned state = seed;
  for (size_t j = 0; j < m; ++j) {
    double level = 1.0;
    size_t hold = 0;
    for (size_t k = 0; k < samples; ++k) {
      if (hold == 0) {
        state = state * 1103515245u + 12345u;
        level = (state >> 16) & 1u ? 1.0 : -1.0;
        hold = 1 + ((state >> 20) & 3u);
      }
      --hold;
      u[k * m + j] = level;
    }
  }
}

/* y of the discrete (A, B, C, D) from rest (row-major matrices). */
static void simulate(const double *A, const double *B, const double *C,
                     const double *D, size_t n, size_t m, size_t p,
                     const double *u, double *y, size_t samples) {
  double x[8] = {0}, next[8];
  for (size_t k = 0; k < samples; ++k) {
    for (size_t i = 0; i < p; ++i) {
      double v = 0.0;
      for (size_t j = 0; j < n; ++j) {
        v += C[i * n + j] * x[j];
      }
      for (size_t j = 0; j < m; ++j) {
        v += D[i * m + j] * u[k * m + j];
      }
      y[k * p + i] = v;
    }
    for (size_t i = 0; i < n; ++i) {
      double v = 0.0;
      for (size_t j = 0; j < n; ++j) {
        v += A[i * n + j] * x[j];
      }
      for (size_t j = 0; j < m; ++j) {
        v += B[i * m + j] * u[k * m + j];
      }
      next[i] = v;
    }
    memcpy(x, next, n * sizeof(double));
  }
}

/* Markov parameters h[0] = D, h[k] = C A^(k-1) B (p x m each). */
static void markov(const double *A, const double *B, const double *C,
                   const double *D, size_t n, size_t m, size_t p, double *h) {
  double AkB[64], tmp[64];
  memcpy(h, D, p * m * sizeof(double));
  memcpy(AkB, B, n * m * sizeof(double));
  for (size_t k = 1; k < MARKOV; ++k) {
    for (size_t i = 0; i < p; ++i) {
      for (size_t j = 0; j < m; ++j) {
        double v = 0.0;
        for (size_t l = 0; l < n; ++l) {
          v += C[i * n + l] * AkB[l * m + j];
        }
        h[k * p * m + i * m + j] = v;
      }
    }
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < m; ++j) {
        double v = 0.0;
        for (size_t l = 0; l < n; ++l) {
          v += A[i * n + l] * AkB[l * m + j];
        }
        tmp[i * m + j] = v;
      }
    }
    memcpy(AkB, tmp, n * m * sizeof(double));
  }
}

static void markov_of(const kiwi_lti *sys, double *h) {
  markov(kiwi_lti_data(sys, KIWI_LTI_A), kiwi_lti_data(sys, KIWI_LTI_B),
         kiwi_lti_data(sys, KIWI_LTI_C), kiwi_lti_data(sys, KIWI_LTI_D),
         kiwi_lti_state_count(sys), kiwi_lti_input_count(sys),
         kiwi_lti_output_count(sys), h);
}

/* Markov parameters agree to tol relative to the largest of them (zero
 * ones have only rounding to show). */
static void assert_markov_close(const double *got, const double *want,
                                size_t count, double tol) {
  double size = 0.0, worst = 0.0;
  for (size_t k = 0; k < count; ++k) {
    size = fmax(size, fabs(want[k]));
    worst = fmax(worst, fabs(got[k] - want[k]));
  }
  if (!(worst <= tol * size)) {
    print_error("Markov parameters differ by %.3g (of %.3g)\n", worst, size);
  }
  assert_true(worst <= tol * size);
}

/* A lightly damped pair (poles 0.75 +- 0.37i) and a direct feed-through. */
static const double kA2[4] = {1.5, -0.7, 1.0, 0.0};
static const double kB2[2] = {1.0, 0.0};
static const double kC2[2] = {1.0, 0.5};
static const double kD2[1] = {0.25};

static void identify_siso(int method) {
  double *u = malloc(SAMPLES * sizeof(double));
  double *y = malloc(SAMPLES * sizeof(double));
  random_input(u, SAMPLES, 1, 7u);
  simulate(kA2, kB2, kC2, kD2, 2, 1, 1, u, y, SAMPLES);
  kiwi_subspace_experiment ex = {SAMPLES, u, y};
  kiwi_subspace_options o = KIWI_SUBSPACE_OPTIONS_INIT;
  o.method = method;
  kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
  double sv[64];
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_subspace_identify(&sys, &ex, 1, 1, 1, 0.01, &o, sv, 64,
                                          &report, &err),
                   KIWI_OK);
  assert_int_equal(report.order, 2);
  assert_int_equal(report.suggested_order, 2);
  assert_int_equal(report.block_rows, 15);
  assert_int_equal(report.singular_value_count, 15);
  assert_int_equal(report.samples, SAMPLES);
  /* the order is where the singular values fall off a cliff */
  assert_true(sv[1] > 1e6 * sv[2]);
  assert_close(kiwi_lti_ts(sys), 0.01, 0.0);
  double want[MARKOV], got[MARKOV];
  markov(kA2, kB2, kC2, kD2, 2, 1, 1, want);
  markov_of(sys, got);
  assert_markov_close(got, want, MARKOV, 1e-8);
  kiwi_lti_free(sys);
  free(u);
  free(y);
}

static void test_siso_n4sid(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  identify_siso(KIWI_SUBSPACE_N4SID);
}

static void test_siso_moesp(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  identify_siso(KIWI_SUBSPACE_MOESP);
}

/* Two inputs, two outputs, three states; the data cut into three
 * unconnected experiments (each from rest). */
static const double kA3[9] = {0.9, 0.2, 0.0, -0.2, 0.9, 0.0, 0.0, 0.0, 0.5};
static const double kB3[6] = {1.0, 0.0, 0.0, 1.0, 1.0, -1.0};
static const double kC3[6] = {1.0, 0.0, 1.0, 0.0, 1.0, -0.5};
static const double kD3[4] = {0.0, 0.0, 0.0, 0.0};

static void test_mimo_experiments(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  enum { PART = 700 };
  double *u = malloc(3 * PART * 2 * sizeof(double));
  double *y = malloc(3 * PART * 2 * sizeof(double));
  kiwi_subspace_experiment ex[3];
  for (size_t e = 0; e < 3; ++e) {
    random_input(u + e * PART * 2, PART, 2, 11u + (unsigned)e);
    simulate(kA3, kB3, kC3, kD3, 3, 2, 2, u + e * PART * 2, y + e * PART * 2,
             PART);
    ex[e] =
        (kiwi_subspace_experiment){PART, u + e * PART * 2, y + e * PART * 2};
  }
  for (int method = 0; method < 2; ++method) {
    kiwi_subspace_options o = KIWI_SUBSPACE_OPTIONS_INIT;
    o.method = method;
    o.block_rows = 8;
    kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
    kiwi_lti *sys = NULL;
    assert_int_equal(kiwi_subspace_identify(&sys, ex, 3, 2, 2, 0.5, &o, NULL, 0,
                                            &report, NULL),
                     KIWI_OK);
    assert_int_equal(report.order, 3);
    assert_int_equal(report.samples, 3 * PART);
    double want[MARKOV * 4], got[MARKOV * 4];
    markov(kA3, kB3, kC3, kD3, 3, 2, 2, want);
    markov_of(sys, got);
    assert_markov_close(got, want, MARKOV * 4, 1e-8);
    kiwi_lti_free(sys);
  }
  free(u);
  free(y);
}

/* The order given instead of found: a first-order model of the
 * second-order data is what was asked for. */
static void test_given_order(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  double u[400], y[400];
  random_input(u, 400, 1, 3u);
  simulate(kA2, kB2, kC2, kD2, 2, 1, 1, u, y, 400);
  kiwi_subspace_experiment ex = {400, u, y};
  kiwi_subspace_options o = KIWI_SUBSPACE_OPTIONS_INIT;
  o.order = 1;
  kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_subspace_identify(&sys, &ex, 1, 1, 1, 1.0, &o, NULL, 0,
                                          &report, NULL),
                   KIWI_OK);
  assert_int_equal(report.order, 1);
  assert_int_equal(report.suggested_order, 2);
  assert_int_equal(kiwi_lti_state_count(sys), 1);
  kiwi_lti_free(sys);
}

typedef struct job {
  const kiwi_subspace_experiment *ex;
  double h[MARKOV];
  int status;
} job;

static void *identify_job(void *arg) {
  job *j = arg;
  for (int round = 0; round < 20 && j->status == KIWI_OK; ++round) {
    kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
    kiwi_lti *sys = NULL;
    j->status = kiwi_subspace_identify(&sys, j->ex, 1, 1, 1, 0.01, NULL, NULL,
                                       0, &report, NULL);
    if (j->status == KIWI_OK) {
      markov_of(sys, j->h);
    }
    kiwi_lti_free(sys);
  }
  return NULL;
}

/* SLICOT's IB01AD keeps counters between calls: the library's lock keeps
 * two threads from mixing them. */
static void test_threads(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  if (!kiwi_blas_thread_safe()) { /* kiwi/blas.h */
    print_message("skipped: the loaded BLAS (%s) is not thread-safe\n",
                  kiwi_blas_name());
    skip();
  }
  double u[SAMPLES], y[SAMPLES];
  random_input(u, SAMPLES, 1, 5u);
  simulate(kA2, kB2, kC2, kD2, 2, 1, 1, u, y, SAMPLES);
  kiwi_subspace_experiment ex = {SAMPLES, u, y};
  job jobs[2] = {{&ex, {0}, KIWI_OK}, {&ex, {0}, KIWI_OK}};
  pthread_t t[2];
  for (int i = 0; i < 2; ++i) {
    assert_int_equal(pthread_create(&t[i], NULL, identify_job, &jobs[i]), 0);
  }
  for (int i = 0; i < 2; ++i) {
    assert_int_equal(pthread_join(t[i], NULL), 0);
    assert_int_equal(jobs[i].status, KIWI_OK);
  }
  double want[MARKOV];
  markov(kA2, kB2, kC2, kD2, 2, 1, 1, want);
  assert_markov_close(jobs[0].h, want, MARKOV, 1e-8);
  assert_array_close(jobs[1].h, jobs[0].h, MARKOV, 0.0);
}

static void expect_error(const kiwi_subspace_experiment *ex, size_t count,
                         size_t m, size_t p, double ts,
                         const kiwi_subspace_options *o, int status,
                         const char *needle) {
  kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
  kiwi_lti *sys = (kiwi_lti *)&report; /* must come back NULL */
  kiwi_error err = KIWI_ERROR_INIT;
  int got = kiwi_subspace_identify(&sys, ex, count, m, p, ts, o, NULL, 0,
                                   &report, &err);
  if (got != status) {
    print_error("expected status %d for \"%s\", got %d (%s)\n", status, needle,
                got, err.message);
  }
  assert_int_equal(got, status);
  assert_null(sys);
  assert_message_has(err.message, needle);
}

static void test_bad_input(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  double u[2 * 300], y[300];
  random_input(u, 300, 2, 9u);
  for (size_t k = 0; k < 300; ++k) {
    u[2 * k + 1] = u[2 * k]; /* the second input a copy of the first */
    y[k] = u[2 * k];
  }
  kiwi_subspace_experiment ex = {300, u, y};
  expect_error(&ex, 1, 2, 1, 0.1, NULL, KIWI_EARG, "linearly dependent");
  double zero[300] = {0};
  kiwi_subspace_experiment silent = {300, zero, zero};
  expect_error(&silent, 1, 1, 1, 0.1, NULL, KIWI_EARG, "linearly dependent");
  /* issue 23: a constant set-point of 10 and a constant speed of 5
   * excite nothing (IB01AD took order 1 from singular values of 1e-167
   * and IB01BD returned A = 0, C = 0, D = 0.30); inputs that are
   * constant in each of two experiments but differ between them vary */
  double ten[300], five[300];
  for (size_t k = 0; k < 300; ++k) {
    ten[k] = 10.0;
    five[k] = 5.0;
  }
  kiwi_subspace_experiment flat = {300, ten, five};
  expect_error(&flat, 1, 1, 1, 0.1, NULL, KIWI_EARG,
               "the data do not excite the system: the input is constant");
  double two_inputs[600];
  for (size_t k = 0; k < 300; ++k) {
    two_inputs[2 * k] = u[2 * k];
    two_inputs[2 * k + 1] = 3.0;
  }
  kiwi_subspace_experiment half = {300, two_inputs, y};
  expect_error(&half, 1, 2, 1, 0.1, NULL, KIWI_EARG,
               "an input is constant, or changes only as others do");
  double bad[300];
  memcpy(bad, y, sizeof bad);
  bad[4] = (double)NAN;
  kiwi_subspace_experiment nan = {300, u, bad};
  expect_error(&nan, 1, 2, 1, 0.1, NULL, KIWI_EARG,
               "experiment 1, sample 5: y1 is not finite");
  kiwi_subspace_experiment few = {8, u, y};
  /* too few samples: said of the data, not of a block_rows never given */
  expect_error(&few, 1, 1, 1, 0.1, NULL, KIWI_ESIZE,
               "8 samples in all, the shortest experiment 8: too few for even "
               "2 block rows");
  kiwi_subspace_options o = KIWI_SUBSPACE_OPTIONS_INIT;
  o.order = 15;
  o.block_rows = 15;
  kiwi_subspace_experiment good = {300, u, y};
  expect_error(&good, 1, 1, 1, 0.1, &o, KIWI_EARG,
               "order 15: must be below block_rows 15");
  o = (kiwi_subspace_options)KIWI_SUBSPACE_OPTIONS_INIT;
  o.method = 7;
  expect_error(&good, 1, 1, 1, 0.1, &o, KIWI_EARG, "method 7");
  o.method = KIWI_SUBSPACE_N4SID;
  o.block_rows = 1;
  expect_error(&good, 1, 1, 1, 0.1, &o, KIWI_EARG, "block_rows 1");
  expect_error(&good, 1, 1, 1, 0.0, NULL, KIWI_EARG, "ts 0");
  expect_error(&good, 0, 1, 1, 0.1, NULL, KIWI_EARG, "count 0");
  expect_error(&good, 1, 0, 1, 0.1, NULL, KIWI_EARG, "m 0");
  expect_error(NULL, 1, 1, 1, 0.1, NULL, KIWI_EARG, "experiments is NULL");
  kiwi_subspace_experiment hole = {300, NULL, y};
  expect_error(&hole, 1, 1, 1, 0.1, NULL, KIWI_EARG,
               "experiment 1 has no samples or a NULL u or y");
  /* a singular-value buffer too small is said before any work */
  kiwi_subspace_report report = KIWI_SUBSPACE_REPORT_INIT;
  kiwi_lti *sys = NULL;
  double sv[3];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_subspace_identify(&sys, &good, 1, 1, 1, 0.1, NULL, sv,
                                          3, &report, &err),
                   KIWI_ESIZE);
  assert_message_has(err.message, "capacity 3: the singular values need 15");
  assert_int_equal(kiwi_subspace_identify(NULL, &good, 1, 1, 1, 0.1, NULL, sv,
                                          3, &report, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "out is NULL");
  kiwi_subspace_options init;
  assert_int_equal(kiwi_subspace_options_init(&init, 99), KIWI_EARG);
  assert_int_equal(
      kiwi_subspace_options_init(&init, KIWI_SUBSPACE_OPTIONS_VERSION),
      KIWI_OK);
  assert_int_equal(init.method, KIWI_SUBSPACE_N4SID);
}

/* A measured run of the kind kiwi ident reads: three motors, each the
 * second-order system above from its own set-point steps, logged every
 * 30 ms (motor 2 standing still in the second run). */
static kiwi_measurement *synthetic_run(int second, double *truth) {
  enum { ROWS = 600 };
  static const char *const names[9] = {"m1setvel", "m2setvel", "m3setvel",
                                       "m1vel",    "m2vel",    "m3vel",
                                       "m1cur",    "m2cur",    "m3cur"};
  double *t = malloc(ROWS * sizeof(double));
  double *values = calloc(9 * ROWS, sizeof(double));
  double u[ROWS], y[ROWS];
  for (size_t j = 0; j < 3; ++j) {
    random_input(u, ROWS, 1, 21u + (unsigned)j + 3u * (unsigned)second);
    for (size_t i = 0; i < ROWS; ++i) {
      u[i] *= (second && j == 1) ? 0.0 : 50.0 * (double)(j + 1);
    }
    simulate(kA2, kB2, kC2, kD2, 2, 1, 1, u, y, ROWS);
    for (size_t i = 0; i < ROWS; ++i) {
      values[j * ROWS + i] = u[i];
      values[(3 + j) * ROWS + i] = y[i];
      if (truth != NULL) {
        truth[3 * i + j] = y[i];
      }
    }
  }
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.03 * (double)i;
  }
  kiwi_measurement *m = NULL;
  assert_int_equal(
      kiwi_measurement_create(&m, ROWS, 9, t, values, names, NULL, NULL),
      KIWI_OK);
  free(t);
  free(values);
  return m;
}

/* kiwi_run_identify finds each motor's system from two runs;
 * kiwi_run_simulate_system plays it back on the run's stamps, and
 * kiwi_run_compare measures no error and no currents. */
static void test_run_identify(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  double truth[600 * 3];
  kiwi_measurement *runs[2] = {synthetic_run(0, truth), synthetic_run(1, NULL)};
  kiwi_subspace_report reports[3] = {KIWI_SUBSPACE_REPORT_INIT,
                                     KIWI_SUBSPACE_REPORT_INIT,
                                     KIWI_SUBSPACE_REPORT_INIT};
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_run_identify(&sys,
                                     (const kiwi_measurement *const *)runs, 2,
                                     NULL, 0.03, NULL, reports, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_lti_state_count(sys), 6);
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_INPUT, 2), "m3setvel");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_OUTPUT, 0), "m1vel");
  /* no run's first row is at rest (the system has feed-through): no rest
   * before them */
  assert_int_equal(reports[0].samples, 1200);
  assert_int_equal(reports[1].samples, 600); /* its still run left out */
  for (int j = 0; j < 3; ++j) {
    assert_int_equal(reports[j].order, 2);
  }
  double speed[600 * 3];
  assert_int_equal(kiwi_run_simulate_system(sys, runs[0], NULL, NULL, 0, NULL),
                   1800);
  assert_int_equal(
      kiwi_run_simulate_system(sys, runs[0], NULL, speed, 1800, &err), KIWI_OK);
  assert_markov_close(speed, truth, 1800, 1e-8);
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(kiwi_run_compare(runs[0], NULL, speed, NULL, &fit, &err),
                   KIWI_OK);
  assert_true(fit.pooled[0] < 1e-8);
  assert_true(isnan(fit.pooled[1]) && isnan(fit.rms[3]));
  /* the resampled run on its own grid is the run */
  double sp[1800], sv[1800];
  size_t samples = 0;
  assert_int_equal(
      kiwi_run_resample(runs[0], NULL, 0.03, sp, sv, 1800, &samples, &err),
      KIWI_OK);
  assert_int_equal(samples, 600);
  assert_markov_close(sv, truth, 1800, 1e-12);
  /* refusals */
  assert_int_equal(
      kiwi_run_resample(runs[0], NULL, 0.03, sp, sv, 10, NULL, &err),
      KIWI_ESIZE);
  assert_int_equal(
      kiwi_run_resample(runs[0], NULL, 0.0, sp, sv, 1800, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "ts 0: a sampling time > 0 s");
  kiwi_lti *other = NULL;
  assert_int_equal(kiwi_run_identify(&other,
                                     (const kiwi_measurement *const *)&runs[1],
                                     1, NULL, 0.03, NULL, NULL, &err),
                   KIWI_EARG);
  assert_null(other);
  assert_message_has(err.message,
                     "motor 2: its set-point is zero in every run");
  kiwi_lti *model = kiwi_test_model(NULL);
  assert_int_equal(
      kiwi_run_simulate_system(model, runs[0], NULL, speed, 1800, &err),
      KIWI_EARG);
  assert_message_has(err.message, "a discrete system with 3 inputs");
  kiwi_lti_free(model);
  kiwi_lti_free(sys);
  kiwi_measurement_free(runs[0]);
  kiwi_measurement_free(runs[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_siso_n4sid),
      cmocka_unit_test(test_siso_moesp),
      cmocka_unit_test(test_mimo_experiments),
      cmocka_unit_test(test_given_order),
      cmocka_unit_test(test_threads),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_run_identify),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
