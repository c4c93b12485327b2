/*
 * Sweeps (kiwi/sweep.h): the counter-based generator against Random123's
 * published vectors; the built-in metrics against Octave
 * (tests/reference/sweep_reference.m, its own model and a step 100 times
 * finer); a run's rows equal to the samples computed one by one, bit for
 * bit, on 1, 2 and 3 threads and from any first sample; the draws'
 * distributions; a caller's metric; and every bad specification with the
 * line and key it is about.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"
#include "sweep/counter_rng.h"
#include "test_util.h"
#include "needs_slicot.h"

/* Random123's known-answer vectors of Philox4x32-10 (kat_vectors). */
static void philox_known_answers(void **state) {
  (void)state;
  static const uint32_t ctr[3][4] = {
      {0, 0, 0, 0},
      {0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu},
      {0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}};
  static const uint32_t key[3][2] = {
      {0, 0}, {0xffffffffu, 0xffffffffu}, {0xa4093822u, 0x299f31d0u}};
  static const uint32_t want[3][4] = {
      {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u},
      {0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu},
      {0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}};
  for (int v = 0; v < 3; ++v) {
    uint32_t out[4];
    kiwi__philox4x32(ctr[v], key[v], out);
    for (int k = 0; k < 4; ++k) {
      assert_int_equal(out[k], want[v][k]);
    }
  }
}

static kiwi_sweep *parse(const char *text) {
  kiwi_sweep *s = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_sweep_parse(&s, text, strlen(text), "spec", &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return s;
}

/* sweep_reference.m: R_1, n_2, then the metrics' 17 columns. */
static const struct {
  double r1, n2, m[17];
} kOctave[4] = {
    {5,
     0.0625,
     {-8.9174375921141191, -660.03750537904591, 1, 1.1673498161310485,
      0.17970559211416121, 0.33874881669490392, 0, 0.18705508107359867,
      1.1673498161310485, 0, 0, 0.026958789223268841, -0.01556466421508065,
      -0.11791412284152003}},
    {5,
     0.03125,
     {-31.795619064946834, -637.4766329298875, 1, 0.59557798410061702,
      0.050002982899971578, 0.09465528151591189, 0, 0.17181553433049293,
      0.59557798410061702, -6.1904539520728803e-19, -1.0767820028235131e-18,
      0.013754284377756236, -0.0079410397880082285, -0.06015939233339565}},
    {7,
     0.0625,
     {-7.9561041973848425, -777.46265265276634, 1, 1.1489792414769882,
      0.25108807062012756, 0.46168602867438246, 0, 0.13711805344530226,
      1.1489792414769882, 2.6895077385748977e-18, -4.6308960089687873e-19,
      0.026534538974401247, -0.015319723219693179, -0.11605850924009979}},
    {7,
     0.03125,
     {-28.012279697047457, -755.23945917659125, 1, 0.59075896666372441,
      0.072299317262144183, 0.13313809207632374, 0, 0.1295519898694861,
      0.59075896666372441, -2.7987991560112788e-19, -7.3761652321735296e-19,
      0.013642993937179458, -0.0078767862221829944, -0.05967262289532569}},
};

static const char kGridSpec[] =
    "{\"params\": \"" KIWI_SOURCE_DIR "/params/robotino.csv\",\n"
    " \"vary\": {\"R_1\": {\"grid\": [5, 7]},\n"
    "          \"n_2\": {\"grid\": [0.0625, 0.03125]}},\n"
    " \"metrics\": [\"poles\", \"dc_gain\", \"step\"]}";

static void metrics_against_octave(void **state) {
  (void)state;
  kiwi_sweep *s = parse(kGridSpec);
  assert_int_equal(kiwi_sweep_sample_count(s), 4);
  assert_int_equal(kiwi_sweep_column_count(s), 16);
  assert_int_equal(kiwi_sweep_varied_count(s), 2);
  assert_string_equal(kiwi_sweep_column_name(s, 2), "pole_slowest");
  assert_string_equal(kiwi_sweep_column_name(s, 9), "step_peak_current");
  assert_string_equal(kiwi_sweep_column_name(s, 15), "step_omega");
  assert_null(kiwi_sweep_column_name(s, 16));
  for (uint64_t i = 0; i < 4; ++i) {
    double row[16];
    int st = -99;
    assert_int_equal(kiwi_sweep_sample(s, i, row, 16, &st, NULL), KIWI_OK);
    assert_int_equal(st, KIWI_OK);
    assert_close(row[0], kOctave[i].r1, 0.0); /* the last grid fastest */
    assert_close(row[1], kOctave[i].n2, 0.0);
    const double *want = kOctave[i].m;
    for (int k = 0; k < 4; ++k) { /* poles, damping, DC gain */
      assert_close(row[2 + k], want[k], 1e-9);
    }
    for (int k = 4; k < 8; ++k) { /* timed on a 100 times coarser grid */
      if (want[k] == 0.0) {
        assert_close(row[2 + k], 0.0, 0.0);
      } else {
        assert_close(row[2 + k], want[k], 2e-3);
      }
    }
    for (int k = 8; k < 14; ++k) { /* steady state; zeros to rounding */
      assert_true(fabs(row[2 + k] - want[k]) <= 1e-9 * fabs(want[8]));
    }
  }
  kiwi_sweep_free(s);
}

typedef struct collected {
  size_t count, cols;
  uint64_t first;
  double *rows;
  int *status;
} collected;

static int collect(uint64_t sample, int st, const double *values, size_t count,
                   void *user) {
  collected *c = user;
  assert_int_equal(sample, c->first + c->count); /* in sample order */
  memcpy(c->rows + c->count * c->cols, values, count * sizeof(double));
  c->status[c->count++] = st;
  return 0;
}

static const char kMonteCarlo[] =
    "{\"params\": \"" KIWI_SOURCE_DIR "/params/robotino.csv\", \"samples\": 40,"
    " \"seed\": 7,\n \"vary\": {\"R_1\": {\"normal_rel\": 0.05},"
    " \"kt_1\": {\"uniform\": [0.045, 0.055]},\n"
    " \"B_2\": {\"normal\": [0.000352, 0.0003]},"
    " \"n_2\": {\"grid\": [0.0625, 0.03125, 0.05]}},\n"
    " \"metrics\": [\"step\", \"poles\"]}";

/* Rows of kiwi_sweep_run equal to kiwi_sweep_sample's, bit for bit, on 1,
 * 2 and 3 threads, with small chunks, and from a first sample on. */
static void runs_equal_samples(void **state) {
  (void)state;
  kiwi_sweep *s = parse(kMonteCarlo);
  uint64_t total = kiwi_sweep_sample_count(s);
  size_t cols = kiwi_sweep_column_count(s);
  assert_int_equal(total, 120);
  double *alone = malloc(total * cols * sizeof(double));
  int *alone_status = malloc(total * sizeof(int));
  size_t bad = 0;
  for (uint64_t i = 0; i < total; ++i) {
    assert_int_equal(
        kiwi_sweep_sample(s, i, alone + i * cols, cols, &alone_status[i], NULL),
        KIWI_OK);
    bad += alone_status[i] != KIWI_OK;
  }
  /* B_2 ~ N(0.000352, 0.0003) leaves its bounds (>= 0) about one time in
   * nine: those samples say so and have no metrics */
  assert_true(bad > 0 && bad < 40);
  for (uint64_t i = 0; i < total; ++i) {
    if (alone_status[i] != KIWI_OK) {
      assert_int_equal(alone_status[i], KIWI_EPARAM);
      assert_true(alone[i * cols + 2] < 0.0); /* B_2, the third varied */
      assert_true(isnan(alone[i * cols + 4]));
    }
  }
  for (size_t threads = 1; threads <= 3; ++threads) {
    for (uint64_t first = 0; first <= 50; first += 50) {
      collected c = {0, cols, first, malloc(total * cols * sizeof(double)),
                     malloc(total * sizeof(int))};
      kiwi_sweep_options o = KIWI_SWEEP_OPTIONS_INIT;
      o.threads = threads;
      o.chunk = 7;
      o.first = first;
      assert_int_equal(kiwi_sweep_run(s, &o, collect, &c, NULL), KIWI_OK);
      assert_int_equal(c.count, total - first);
      assert_memory_equal(c.rows, alone + first * cols,
                          c.count * cols * sizeof(double));
      assert_memory_equal(c.status, alone_status + first,
                          c.count * sizeof(int));
      free(c.rows);
      free(c.status);
    }
  }
  free(alone);
  free(alone_status);
  kiwi_sweep_free(s);
}

/* The draws: uniform within its bounds with its mean, normal_rel with its
 * relative deviation, the grid's values in turn. */
static void draws_follow_their_laws(void **state) {
  (void)state;
  kiwi_sweep *s =
      parse("{\"samples\": 3000, \"seed\": 3, \"vary\": {\"R_1\": {\"uniform\":"
            " [1, 3]}, \"R_2\": {\"normal_rel\": 0.1}}}");
  double r2 = 0.0;
  kiwi_params *ethon = NULL;
  assert_int_equal(kiwi_params_create_ethon(&ethon, NULL), KIWI_OK);
  assert_int_equal(kiwi_params_get(ethon, "R_2", &r2, NULL), KIWI_OK);
  kiwi_params_free(ethon);
  double sum[2] = {0, 0}, sq[2] = {0, 0}, lo = (double)INFINITY,
         hi = -(double)INFINITY;
  for (uint64_t i = 0; i < 3000; ++i) {
    double row[2];
    int st = 0;
    assert_int_equal(kiwi_sweep_sample(s, i, row, 2, &st, NULL), KIWI_OK);
    lo = fmin(lo, row[0]);
    hi = fmax(hi, row[0]);
    for (int k = 0; k < 2; ++k) {
      sum[k] += row[k];
      sq[k] += row[k] * row[k];
    }
  }
  assert_true(lo >= 1.0 && hi < 3.0 && lo < 1.01 && hi > 2.99);
  /* means within 4 standard errors; the deviation within 10 % */
  assert_true(fabs(sum[0] / 3000 - 2.0) < 4 * (2 / sqrt(12.0)) / sqrt(3000.0));
  double mean = sum[1] / 3000, sd = sqrt(sq[1] / 3000 - mean * mean);
  assert_true(fabs(mean / r2 - 1.0) < 4 * 0.1 / sqrt(3000.0));
  assert_true(fabs(sd / (0.1 * r2) - 1.0) < 0.1);
  kiwi_sweep_free(s);
}

/* Issue 23, items 11 and 18: a uniform draw over [-1e308, 1e308] is
 * finite (a + (b - a) u overflowed to inf in every row); a chunk of 2^62
 * samples is no larger than the run (its buffer's size overflowed, and
 * the run wrote past it); kiwi_sweep_draw gives a row's varied columns. */
static void extreme_draws_and_chunks(void **state) {
  (void)state;
  kiwi_sweep *s = parse("{\"samples\": 50, \"vary\": {\"R_1\": "
                        "{\"uniform\": [-1e308, 1e308]}, \"R_2\": "
                        "{\"uniform\": [1, 3]}}}");
  double row[2], drawn[2], mean = 0.0;
  for (uint64_t i = 0; i < 50; ++i) {
    int st = 0;
    assert_int_equal(kiwi_sweep_sample(s, i, row, 2, &st, NULL), KIWI_OK);
    assert_true(isfinite(row[0]) && fabs(row[0]) <= 1e308);
    assert_true(row[1] >= 1.0 && row[1] < 3.0);
    mean += row[0] / 50.0;
    assert_int_equal(kiwi_sweep_draw(s, i, drawn, 2, NULL), KIWI_OK);
    assert_memory_equal(drawn, row, sizeof row);
  }
  assert_true(fabs(mean) < 0.5e308); /* spread over the range, not at one end */
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_sweep_draw(s, 50, drawn, 2, &err), KIWI_EARG);
  assert_message_has(err.message, "sample 50: the sweep has 50");
  assert_int_equal(kiwi_sweep_draw(s, 0, drawn, 1, &err), KIWI_ESIZE);
  kiwi_sweep_options o = KIWI_SWEEP_OPTIONS_INIT;
  o.chunk = (size_t)1 << 62;
  o.threads = 2;
  collected c = {0, 2, 0, malloc(50 * 2 * sizeof(double)),
                 malloc(50 * sizeof(int))};
  assert_int_equal(kiwi_sweep_run(s, &o, collect, &c, NULL), KIWI_OK);
  assert_int_equal(c.count, 50);
  free(c.rows);
  free(c.status);
  kiwi_sweep_free(s);
}

static int user_metric(const kiwi_params *params, const kiwi_lti *model,
                       uint64_t sample, double *values, size_t count,
                       void *user) {
  (void)count;
  double r = 0.0;
  kiwi_params_get(params, "R_1", &r, NULL);
  values[0] = r * *(const double *)user;
  values[1] = (double)kiwi_lti_state_count(model) + (double)sample;
  return sample == 2 ? KIWI_ENUMERIC : KIWI_OK;
}

static void caller_metric(void **state) {
  (void)state;
  kiwi_sweep *s =
      parse("{\"samples\": 4, \"vary\": {\"R_1\": {\"uniform\": [1, 2]}}}");
  static const char *const names[2] = {"twice_r", "n_plus_sample"};
  static double two = 2.0;
  assert_int_equal(kiwi_sweep_add_metric(s, names, 2, user_metric, &two, NULL),
                   KIWI_OK);
  assert_int_equal(kiwi_sweep_column_count(s), 3);
  assert_string_equal(kiwi_sweep_column_name(s, 2), "n_plus_sample");
  for (uint64_t i = 0; i < 4; ++i) {
    double row[3];
    int st = 0;
    assert_int_equal(kiwi_sweep_sample(s, i, row, 3, &st, NULL), KIWI_OK);
    if (i == 2) {
      assert_int_equal(st, KIWI_ENUMERIC); /* its own failure, its row */
      assert_true(isnan(row[1]) && isnan(row[2]));
    } else {
      assert_int_equal(st, KIWI_OK);
      assert_close(row[1], 2.0 * row[0], 1e-15);
      assert_close(row[2], 9.0 + (double)i, 0.0);
    }
  }
  kiwi_error err = KIWI_ERROR_INIT;
  static const char *const bad[1] = {"no spaces"};
  assert_int_equal(kiwi_sweep_add_metric(s, bad, 1, user_metric, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "names[0]: 1 to 63 characters");
  assert_int_equal(kiwi_sweep_column_count(s), 3);
  /* issue 23: a name a column has already (a varied parameter's, or one
   * of this metric's own) would repeat a header field */
  static const char *const clash[2] = {"fine", "R_1"};
  assert_int_equal(kiwi_sweep_add_metric(s, clash, 2, user_metric, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "a column named 'R_1' exists already");
  static const char *const repeat[2] = {"same", "same"};
  assert_int_equal(kiwi_sweep_add_metric(s, repeat, 2, user_metric, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "a column named 'same' exists already");
  assert_int_equal(kiwi_sweep_column_count(s), 3);
  kiwi_sweep_free(s);
}

/* validate: a measured run with each sample's parameters, as kiwi
 * validate measures it (the fitted Robotino 2 on the straight run). */
static void validate_metric(void **state) {
  (void)state;
  kiwi_sweep *s = parse(
      "{\"params\": \"" KIWI_SOURCE_DIR "/params/robotino2-fitted.csv\",\n"
      " \"samples\": 2, \"vary\": {\"t_dead\": {\"grid\": [0.11121]}},\n"
      " \"data\": \"" KIWI_SOURCE_DIR
      "/data/robotino2/green_gray_validation_data.csv\",\n"
      " \"metrics\": [\"validate\"]}");
  assert_int_equal(kiwi_sweep_column_count(s), 3);
  assert_string_equal(kiwi_sweep_column_name(s, 1), "validate_speed");
  double row[3];
  int st = 0;
  assert_int_equal(kiwi_sweep_sample(s, 1, row, 3, &st, NULL), KIWI_OK);
  assert_int_equal(st, KIWI_OK);
  /* the same run and parameters through kiwi/run.h directly */
  kiwi_params *p = NULL;
  kiwi_measurement *m = NULL;
  kiwi_measurement_format robotino = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
  assert_int_equal(
      kiwi_params_load(&p, KIWI_SOURCE_DIR "/params/robotino2-fitted.csv",
                       NULL),
      KIWI_OK);
  assert_int_equal(kiwi_params_set(p, "t_dead", 0.11121, NULL), KIWI_OK);
  assert_int_equal(
      kiwi_measurement_load(
          &m, KIWI_SOURCE_DIR "/data/robotino2/green_gray_validation_data.csv",
          &robotino, NULL),
      KIWI_OK);
  size_t rows = kiwi_measurement_row_count(m);
  double *series = malloc(6 * rows * sizeof(double));
  assert_int_equal(kiwi_run_simulate(p, m, NULL, series, 3 * rows,
                                     series + 3 * rows, 3 * rows, NULL),
                   KIWI_OK);
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  assert_int_equal(
      kiwi_run_compare(m, NULL, series, series + 3 * rows, &fit, NULL),
      KIWI_OK);
  assert_close(row[1], fit.pooled[0], 1e-12);
  assert_close(row[2], fit.pooled[1], 1e-12);
  /* docs/sweeps.md: the straight run 5.4 % off at the fitted values */
  assert_true(row[1] > 0.03 && row[1] < 0.08);
  free(series);
  kiwi_measurement_free(m);
  kiwi_params_free(p);
  kiwi_sweep_free(s);
}

/* margin: the robot's speed loop around the model, loop 1 with the other
 * two closed, against Octave's feedback and margin
 * (tests/reference/sweep_margin.m). */
static void margin_metric(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_sweep *s =
      parse("{\"params\": \"" KIWI_SOURCE_DIR "/params/robotino.csv\",\n"
            " \"vary\": {\"kp_speed\": {\"grid\": [0.5]}, \"ki_speed\": "
            "{\"grid\": [0.4]}},\n \"metrics\": [\"margin\"]}");
  assert_string_equal(kiwi_sweep_column_name(s, 2), "margin_gain_db");
  assert_string_equal(kiwi_sweep_column_name(s, 5), "margin_delay");
  double row[6];
  int st = 0;
  assert_int_equal(kiwi_sweep_sample(s, 0, row, 6, &st, NULL), KIWI_OK);
  assert_int_equal(st, KIWI_OK);
  assert_true(isinf(row[2]) && row[2] > 0.0); /* no phase crossover */
  assert_close(row[3], 89.753893416717872, 1e-6);
  assert_close(row[4], 97.454330090556127, 1e-6);
  assert_close(row[5], 0.016074205785932466, 1e-6);
  kiwi_sweep_free(s);
  /* without a speed loop the sample says so */
  s = parse("{\"metrics\": [\"margin\"]}");
  assert_int_equal(kiwi_sweep_sample(s, 0, row, 6, &st, NULL), KIWI_OK);
  assert_int_equal(st, KIWI_EARG);
  assert_true(isnan(row[0]));
  kiwi_sweep_free(s);
}

/* Every built-in metric of a layout: the Robotino written as a three-wheel
 * layout (tests/data/robotino-layout.csv, its wheels those of the Kiwi
 * file) gives the Kiwi file's rows; a four-wheel mecanum base swept over
 * a wheel's place gives finite rows of every metric. */
static void layout_sweeps(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_params *kiwi = NULL, *layout = NULL;
  assert_int_equal(
      kiwi_params_load(&kiwi, KIWI_SOURCE_DIR "/params/robotino.csv", NULL),
      KIWI_OK);
  assert_int_equal(
      kiwi_params_load(&layout,
                       KIWI_SOURCE_DIR "/tests/data/robotino-layout.csv", NULL),
      KIWI_OK);
  for (size_t i = 0; i < 3; ++i) { /* the fixture is the Kiwi's layout */
    kiwi_wheel a, b;
    assert_int_equal(kiwi_layout_wheel(kiwi, i, &a, NULL), KIWI_OK);
    assert_int_equal(kiwi_layout_wheel(layout, i, &b, NULL), KIWI_OK);
    assert_close(b.x, a.x, 1e-15);
    assert_close(b.y, a.y, 1e-15);
    assert_close(b.drive, a.drive, 1e-15);
    assert_close(b.gear, a.gear, 0);
  }
  kiwi_params_free(layout);
  kiwi_params_free(kiwi);
  static const char *const files[2] = {"params/robotino.csv",
                                       "tests/data/robotino-layout.csv"};
  double rows[2][20];
  for (int f = 0; f < 2; ++f) {
    char spec[1024];
    snprintf(spec, sizeof spec,
             "{\"params\": \"%s/%s\",\n \"vary\": {\"kp_speed\": "
             "{\"grid\": [0.5]}, \"ki_speed\": {\"grid\": [0.4]}},\n"
             " \"metrics\": [\"poles\", \"dc_gain\", \"step\", "
             "\"margin\"]}",
             KIWI_SOURCE_DIR, files[f]);
    kiwi_sweep *s = parse(spec);
    assert_int_equal(kiwi_sweep_column_count(s), 20);
    int st = 0;
    assert_int_equal(kiwi_sweep_sample(s, 0, rows[f], 20, &st, NULL), KIWI_OK);
    assert_int_equal(st, KIWI_OK);
    kiwi_sweep_free(s);
  }
  for (size_t k = 2; k < 20; ++k) {
    if (isinf(rows[0][k])) { /* the gain margin of a loop that never
                                crosses -180 deg */
      assert_true(isinf(rows[1][k]) && rows[1][k] == rows[0][k]);
    } else {
      assert_close(rows[1][k], rows[0][k], 1e-8);
    }
  }
  kiwi_sweep *s = parse(
      "{\"params\": \"" KIWI_SOURCE_DIR "/params/youbot-base.csv\",\n"
      " \"samples\": 3, \"vary\": {\"x_1\": {\"uniform\": [0.2, 0.3]},"
      " \"kp_speed\": {\"grid\": [0.5]}, \"ki_speed\": {\"grid\": [0.4]}},\n"
      " \"metrics\": [\"poles\", \"dc_gain\", \"step\", \"margin\"]}");
  assert_int_equal(kiwi_sweep_column_count(s), 21);
  double row[21];
  for (uint64_t k = 0; k < kiwi_sweep_sample_count(s); ++k) {
    int st = 0;
    assert_int_equal(kiwi_sweep_sample(s, k, row, 21, &st, NULL), KIWI_OK);
    assert_int_equal(st, KIWI_OK);
    for (size_t c = 3; c < 21; ++c) {
      assert_true(row[c] == row[c]); /* not NaN */
    }
    assert_true(row[6] > 0.0);  /* wheel 1 turns forward for +1 V */
    assert_true(row[19] > 0.0); /* a crossover, and its phase margin */
  }
  kiwi_sweep_free(s);
}

static void bad_specifications(void **state) {
  (void)state;
  static const struct {
    const char *text, *message;
  } cases[] = {
      {"[1]", "spec:1: sweep: a JSON object"},
      {"{\"sample\": 3}", "spec:1: sweep: unknown key"},
      {"{\"samples\": 0}", "spec:1: samples: a whole number from 1"},
      {"{\"samples\": 2.5}", "spec:1: samples: a whole number"},
      {"{\"seed\": -1}", "spec:1: seed: a whole number from 0"},
      {"{\n\"vary\": {\"R_9\": {\"grid\": [1]}}}",
       "spec:2: vary.R_9: not a parameter"},
      {"{\"vary\": {\"R_1\": {\"uniform\": [3, 1]}}}",
       "vary.R_1: uniform needs [low, high], low <= high"},
      {"{\"vary\": {\"R_1\": {\"normal\": [3]}}}",
       "vary.R_1: normal needs [mean, deviation]"},
      {"{\"vary\": {\"R_1\": {\"normal_rel\": -0.1}}}",
       "vary.R_1: normal_rel needs a relative deviation >= 0"},
      {"{\"vary\": {\"R_1\": {\"grid\": []}}}",
       "vary.R_1: grid needs a list of numbers"},
      {"{\"vary\": {\"R_1\": {\"lognormal\": 1}}}",
       "vary.R_1: the distributions are uniform, normal"},
      {"{\"vary\": {\"R_1\": {\"grid\": [1], \"uniform\": [1, 2]}}}",
       "vary.R_1: one of"},
      /* issue 23, item 16: a key twice, in any object, decoded */
      {"{\"vary\": {\"R_1\": {\"grid\": [1]}, \"R_1\": {\"grid\": [2]}}}",
       "spec:1: member \"R_1\" given twice (first on line 1)"},
      {"{\"samples\": 3,\n \"samples\": 5}",
       "spec:2: member \"samples\" given twice (first on line 1)"},
      {"{\"params\": \"a.csv\", \"params\": \"b.csv\"}",
       "member \"params\" given twice"},
      {"{\"metrics\": [\"step\"], \"metrics\": [\"poles\"]}",
       "member \"metrics\" given twice"},
      {"{\"vary\": {\"R_1\": {\"grid\": [1]}, \"R\\u005f1\": {\"grid\": [2]}}}",
       "member \"R_1\" given twice"},
      {"{\"metrics\": [\"poles\", \"bode\"]}",
       "metrics: the metrics are poles, dc_gain, step, validate and margin"},
      {"{\"metrics\": [\"step\", \"step\"]}", "metrics: a metric named twice"},
      {"{\"metrics\": \"step\"}", "metrics: a list of names"},
      {"{\"params\": 3}", "params: a file name"},
      {"{\"params\": \"/nonexistent.csv\"}", "/nonexistent.csv"},
      {"{\"samples\": 1000000000, \"vary\": {\"R_1\": {\"grid\": [1, 2]}}}",
       "samples: more than 10^9 samples"},
      {"{\"samples\": 1,", "spec:1:"},
      {"{\"metrics\": [\"validate\"]}",
       "metrics: validate needs \"data\": a measured run"},
      {"{\"data\": \"x.csv\", \"metrics\": [\"step\"]}",
       "data: only the validate metric reads a measured run"},
      {"{\"data\": \"/nonexistent.csv\", \"metrics\": [\"validate\"]}",
       "/nonexistent.csv"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    static int marker;
    kiwi_sweep *s = (kiwi_sweep *)(void *)&marker; /* must come back NULL */
    kiwi_error err = KIWI_ERROR_INIT;
    int status = kiwi_sweep_parse(&s, cases[k].text, strlen(cases[k].text),
                                  "spec", &err);
    if (status == KIWI_OK || strstr(err.message, cases[k].message) == NULL) {
      print_error("case %zu: status %d, message '%s', want '%s'\n", k, status,
                  err.message, cases[k].message);
      fail();
    }
    assert_null(s);
  }
  kiwi_sweep *s = parse("{\"samples\": 2}");
  double row[1];
  int st = 0;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_sweep_sample(s, 2, row, 1, &st, &err), KIWI_EARG);
  assert_message_has(err.message, "sample 2: the sweep has 2");
  kiwi_sweep_options o = KIWI_SWEEP_OPTIONS_INIT;
  o.first = 3;
  assert_int_equal(kiwi_sweep_run(s, &o, collect, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "first 3: the sweep has 2");
  o.version = 9;
  assert_int_equal(kiwi_sweep_run(s, &o, collect, NULL, &err), KIWI_EARG);
  kiwi_sweep_free(s);
  assert_int_equal(kiwi_sweep_load(&s, "/nonexistent.json", &err), KIWI_EIO);
  assert_null(s);
  assert_int_equal(kiwi_sweep_options_init(&o, 99), KIWI_EARG);
}

/* Every built-in metric column of a sweep has its unit (docs/sweeps.md),
 * a parameter column the parameter's; a caller's own column none. */
static void column_units(void **state) {
  (void)state;
  kiwi_sweep *sweep = NULL;
  const char *spec = "{\"vary\": {\"r\": {\"grid\": [0.04, 0.05]}}, "
                     "\"metrics\": [\"poles\", \"dc_gain\", \"step\", "
                     "\"margin\"]}";
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_sweep_parse(&sweep, spec, strlen(spec), "test", &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  for (size_t k = 0; k < kiwi_sweep_column_count(sweep); ++k) {
    const char *unit = kiwi_sweep_column_unit(kiwi_sweep_column_name(sweep, k));
    if (unit == NULL) {
      print_error("%s: no unit\n", kiwi_sweep_column_name(sweep, k));
    }
    assert_non_null(unit);
  }
  kiwi_sweep_free(sweep);
  assert_string_equal(kiwi_sweep_column_unit("r"), "m");
  assert_string_equal(kiwi_sweep_column_unit("step_settling"), "s");
  assert_string_equal(kiwi_sweep_column_unit("dc_gain"), "rad/s/V");
  assert_null(kiwi_sweep_column_unit("my_metric"));
  assert_null(kiwi_sweep_column_unit(NULL));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(column_units),
      cmocka_unit_test(philox_known_answers),
      cmocka_unit_test(metrics_against_octave),
      cmocka_unit_test(runs_equal_samples),
      cmocka_unit_test(draws_follow_their_laws),
      cmocka_unit_test(extreme_draws_and_chunks),
      cmocka_unit_test(caller_metric),
      cmocka_unit_test(validate_metric),
      cmocka_unit_test(margin_metric),
      cmocka_unit_test(layout_sweeps),
      cmocka_unit_test(bad_specifications),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
