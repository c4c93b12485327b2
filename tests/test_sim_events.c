/*
 * Output times and input breakpoints that coincide within rounding are one
 * event: decimal tables on decimal output grids (9 x 0.001 is one ulp above
 * 0.009) simulate, and match the exact zero-order-hold solution.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

/* xorshift: the same tables on every machine */
static unsigned long long next_random(unsigned long long *s) {
  *s ^= *s << 13;
  *s ^= *s >> 7;
  *s ^= *s << 17;
  return *s;
}

/* The exact solution on the 1 ms grid for an input held over whole
 * milliseconds: the zoh model at T = 1 ms, stepped (kiwi_lti_c2d's zoh is the
 * matrix exponential, accurate to 1e-12 here). */
typedef struct exact {
  size_t n, m, p;
  double *ad, *bd, *c, *x, *next;
} exact;

static exact exact_of(const kiwi_lti *sys) {
  kiwi_lti *d = NULL;
  assert_int_equal(kiwi_lti_c2d(&d, sys, 1e-3, NULL, NULL), KIWI_OK);
  exact e = {kiwi_lti_state_count(d),
             kiwi_lti_input_count(d),
             kiwi_lti_output_count(d),
             NULL,
             NULL,
             NULL,
             NULL,
             NULL};
  size_t n = e.n, m = e.m, p = e.p;
  e.ad = malloc((n * n + n * m + p * n + 2 * n) * sizeof(double));
  assert_non_null(e.ad);
  e.bd = e.ad + n * n;
  e.c = e.bd + n * m;
  e.x = e.c + p * n;
  e.next = e.x + n;
  memcpy(e.ad, kiwi_lti_data(d, KIWI_LTI_A), n * n * sizeof(double));
  memcpy(e.bd, kiwi_lti_data(d, KIWI_LTI_B), n * m * sizeof(double));
  memcpy(e.c, kiwi_lti_data(d, KIWI_LTI_C), p * n * sizeof(double));
  kiwi_lti_free(d);
  return e;
}

static void exact_step(exact *e, const double *u) {
  for (size_t i = 0; i < e->n; ++i) {
    double sum = 0.0;
    for (size_t j = 0; j < e->n; ++j) {
      sum += e->ad[i * e->n + j] * e->x[j];
    }
    for (size_t j = 0; j < e->m; ++j) {
      sum += e->bd[i * e->m + j] * u[j];
    }
    e->next[i] = sum;
  }
  memcpy(e->x, e->next, e->n * sizeof(double));
}

/* 1000 random held tables: rows at whole milliseconds k / 1000 s (the
 * doubles nearest to those decimals, as a file would give them), voltages
 * in -12..12 V; outputs every millisecond, t_j = j 0.001 (one ulp off the
 * table times for many j). Every run succeeds and matches the zoh recursion
 * to 1e-6 of each output's scale. */
static void random_decimal_tables(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  size_t m = 3, p = 12;
  exact e = exact_of(sys);
  unsigned long long seed = 0x9E3779B97F4A7C15ULL;
  enum { ROWS = 6, SPAN = 60 }; /* ms */
  double times[ROWS], values[ROWS * 3], t[SPAN + 1], y[(SPAN + 1) * 12];
  double scale[12] = {1e-3, 1e-3, 1e-3, 0.2,  0.2,  0.2,
                      3,    3,    3,    5e-3, 5e-3, 5e-3};
  for (int trial = 0; trial < 1000; ++trial) {
    int ms[ROWS];
    ms[0] = 0;
    for (int r = 1; r < ROWS; ++r) { /* strictly increasing, up to SPAN */
      ms[r] = ms[r - 1] + 1 + (int)(next_random(&seed) % 12);
      if (ms[r] > SPAN) {
        ms[r] = SPAN;
      }
    }
    size_t rows = 1; /* drop the repeats that the cap at SPAN made */
    for (int r = 1; r < ROWS; ++r) {
      if (ms[r] > ms[rows - 1]) {
        ms[rows++] = ms[r];
      }
    }
    for (size_t r = 0; r < rows; ++r) {
      times[r] = (double)ms[r] / 1000.0;
      for (size_t j = 0; j < m; ++j) {
        values[r * m + j] = (double)(next_random(&seed) % 2401) / 100.0 - 12.0;
      }
    }
    for (int k = 0; k <= SPAN; ++k) {
      t[k] = kiwi_grid_time(0.0, 0.06, 0.001, (size_t)k);
    }
    kiwi_input in = kiwi_input_table(KIWI_INPUT_HOLD, times, values, rows);
    kiwi_error err = KIWI_ERROR_INIT;
    int status = kiwi_lti_simulate(sys, NULL, &in, t, SPAN + 1, NULL, y,
                                   sizeof y / sizeof *y, NULL, 0, &err);
    if (status != KIWI_OK) {
      print_error("trial %d: %s\n", trial, err.message);
    }
    assert_int_equal(status, KIWI_OK);
    memset(e.x, 0, e.n * sizeof(double));
    size_t row = 0;
    for (int k = 0; k <= SPAN; ++k) {
      for (size_t i = 0; i < p; ++i) { /* y = C x at t_k */
        double sum = 0.0;
        for (size_t j = 0; j < e.n; ++j) {
          sum += e.c[i * e.n + j] * e.x[j];
        }
        if (!(fabs(y[k * (int)p + (int)i] - sum) <= 1e-6 * scale[i])) {
          print_error("trial %d: output %zu at %d ms: %.17g, exact %.17g\n",
                      trial, i, k, y[k * (int)p + (int)i], sum);
          fail();
        }
      }
      while (row + 1 < rows && ms[row + 1] <= k) {
        ++row;
      }
      exact_step(&e, values + row * m); /* held over [k, k + 1) ms */
    }
  }
  free(e.ad);
  kiwi_lti_free(sys);
}

/* One step at k ms for every k = 1 .. 999 on a 1 ms grid, held and linear:
 * 144 of them failed with CV_TOO_CLOSE before. */
static void every_millisecond(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  double t[1001], y[1001 * 12];
  for (size_t k = 0; k <= 1000; ++k) {
    t[k] = kiwi_grid_time(0.0, 1.0, 0.001, k);
  }
  for (int k = 1; k < 1000; ++k) {
    const double times[3] = {0.0, (double)k / 1000.0, 1.0};
    const double values[9] = {0, 0, 0, 12, 0, -12, 0, 0, 0};
    for (int linear = 0; linear < 2; ++linear) {
      kiwi_input in = kiwi_input_table(
          linear ? KIWI_INPUT_LINEAR : KIWI_INPUT_HOLD, times, values, 3);
      kiwi_error err = KIWI_ERROR_INIT;
      int status = kiwi_lti_simulate(sys, NULL, &in, t, 1001, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, &err);
      if (status != KIWI_OK) {
        print_error("step at %d ms: %s\n", k, err.message);
      }
      assert_int_equal(status, KIWI_OK);
    }
  }
  /* output times one ulp apart, around a break */
  const double close[3] = {1.0, nextafter(1.0, 2.0), 2.0};
  const double times[2] = {0.0, 1.0}, values[6] = {0, 0, 0, 1, 1, 1};
  kiwi_input in = kiwi_input_table(KIWI_INPUT_HOLD, times, values, 2);
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, close, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, NULL),
                   KIWI_OK);
  const double after[3] = {0.0, 0.5, nextafter(1.0, 2.0)};
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, after, 3, NULL, y,
                                     sizeof y / sizeof *y, NULL, 0, NULL),
                   KIWI_OK);
  kiwi_lti_free(sys);
}

/* The grid rule: the last sample not after t_end, and t_end itself when a
 * whole number of steps within rounding. */
static void grid_rule(void **state) {
  (void)state;
  assert_int_equal(kiwi_grid_count(0.0, 0.0025, 0.001), 3); /* 0 .. 0.002 */
  assert_int_equal(kiwi_grid_count(0.0, 0.0014, 0.001), 2);
  assert_int_equal(kiwi_grid_count(0.0, 0.3, 0.1), 4); /* 0.3 / 0.1 < 3 */
  assert_true(kiwi_grid_time(0.0, 0.3, 0.1, 3) == 0.3);
  assert_true(kiwi_grid_time(0.0, 0.3, 0.1, 2) == 2 * 0.1);
  assert_int_equal(kiwi_grid_count(1.0, 1.0, 0.5), 1);
  assert_int_equal(kiwi_grid_count(0.0, 1.0, 0.001), 1001);
  assert_int_equal(kiwi_grid_count(0.0, 0.009, 0.001), 10);
  assert_int_equal(kiwi_grid_count(1.0, 0.5, 0.1), 0);
  assert_int_equal(kiwi_grid_count(0.0, 1.0, 0.0), 0);
  assert_int_equal(kiwi_grid_count(0.0, 1.0, (double)NAN), 0);
  assert_int_equal(kiwi_grid_count(0.0, 1e300, 1e-300), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(grid_rule),
      cmocka_unit_test(every_millisecond),
      cmocka_unit_test(random_decimal_tables),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
