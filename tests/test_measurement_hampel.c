/*
 * kiwi_measurement_hampel (kiwi/measurement.h): single-row spikes on a
 * smooth quantised signal are found and replaced by their window's median,
 * and nothing else changes (other rows, other columns, times, names,
 * units, bit for bit); a window's median and MAD by hand; the least
 * departure; every bad argument refused by name.
 */
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

enum { ROWS = 400 };

/* t = 0.01 i s; "w" a sine in 2.38 rad/s steps with spikes at the rows in
 * spikes[] (+-120 rad/s); "u" the same sine unquantised, never cleaned. */
static kiwi_measurement *signal(const size_t *spikes, size_t count,
                                double *clean) {
  static double t[ROWS], values[2 * ROWS];
  for (size_t i = 0; i < ROWS; ++i) {
    t[i] = 0.01 * (double)i;
    double s = 20.0 * sin(2.0 * M_PI * 0.5 * t[i]);
    values[i] = 2.38 * round(s / 2.38);
    values[ROWS + i] = s;
    clean[i] = values[i];
  }
  for (size_t k = 0; k < count; ++k) {
    values[spikes[k]] += k % 2 ? -120.0 : 120.0;
  }
  const char *names[2] = {"w", "u"}, *units[2] = {"rad/s", "%"};
  kiwi_measurement *m = NULL;
  assert_int_equal(
      kiwi_measurement_create(&m, ROWS, 2, t, values, names, units, NULL),
      KIWI_OK);
  return m;
}

/* With a least departure of one quantum: a flat stretch has MAD 0, where
 * a single step of one quantum would otherwise count as a spike. */
static void spikes_are_replaced_and_nothing_else(void **state) {
  (void)state;
  kiwi_hampel_options o = KIWI_HAMPEL_OPTIONS_INIT;
  o.min_deviation = 2.38;
  const size_t spikes[5] = {0, 57, 58 + 40, 250, ROWS - 1};
  double clean[ROWS];
  kiwi_measurement *m = signal(spikes, 5, clean);
  const char *names[1] = {"w"};
  kiwi_measurement *out = NULL;
  size_t replaced = 0;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_measurement_hampel(&out, m, names, 1, &o, &replaced, &err), KIWI_OK);
  assert_int_equal(replaced, 5);
  const double *w = kiwi_measurement_values(out, 0);
  const double *w0 = kiwi_measurement_values(m, 0);
  size_t spike = 0;
  for (size_t i = 0; i < ROWS; ++i) {
    if (spike < 5 && i == spikes[spike]) {
      /* the window's median is a neighbour's quantised value */
      assert_true(fabs(w[i] - clean[i]) <= 2.38 + 1e-12);
      ++spike;
    } else {
      assert_true(w[i] == w0[i]); /* bit for bit */
    }
  }
  assert_memory_equal(kiwi_measurement_values(out, 1),
                      kiwi_measurement_values(m, 1), ROWS * sizeof(double));
  assert_memory_equal(kiwi_measurement_time(out), kiwi_measurement_time(m),
                      ROWS * sizeof(double));
  assert_string_equal(kiwi_measurement_name(out, 1), "u");
  assert_string_equal(kiwi_measurement_unit(out, 0), "rad/s");
  kiwi_measurement_free(out);
  kiwi_measurement_free(m);
}

/* One window by hand: 1 2 3 40 5 6 7 has median 5 and absolute deviations
 * 4 3 2 35 0 1 2, MAD 2: the 40 departs by 35 > 3 * 1.4826 * 2 = 8.9 and
 * becomes 5; a least departure of 40 keeps it. */
static void one_window_by_hand(void **state) {
  (void)state;
  const double t[7] = {0, 1, 2, 3, 4, 5, 6};
  const double v[7] = {1, 2, 3, 40, 5, 6, 7};
  const char *names[1] = {"x"};
  kiwi_measurement *m = NULL, *out = NULL;
  assert_int_equal(kiwi_measurement_create(&m, 7, 1, t, v, names, NULL, NULL),
                   KIWI_OK);
  size_t replaced = 0;
  assert_int_equal(
      kiwi_measurement_hampel(&out, m, names, 1, NULL, &replaced, NULL),
      KIWI_OK);
  assert_int_equal(replaced, 1);
  assert_true(kiwi_measurement_values(out, 0)[3] == 5.0);
  kiwi_measurement_free(out);
  kiwi_hampel_options o;
  assert_int_equal(kiwi_hampel_options_init(&o, KIWI_HAMPEL_OPTIONS_VERSION),
                   KIWI_OK);
  assert_int_equal(o.half_width, 3);
  o.min_deviation = 40.0;
  assert_int_equal(
      kiwi_measurement_hampel(&out, m, names, 1, &o, &replaced, NULL), KIWI_OK);
  assert_int_equal(replaced, 0);
  kiwi_measurement_free(out);
  kiwi_measurement_free(m);
}

static void bad_arguments_are_refused_by_name(void **state) {
  (void)state;
  double clean[ROWS];
  kiwi_measurement *m = signal(NULL, 0, clean), *out = NULL;
  const char *names[2] = {"w", "nope"}, *none[1] = {NULL};
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_measurement_hampel(NULL, m, names, 1, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "out is NULL");
  assert_int_equal(
      kiwi_measurement_hampel(&out, NULL, names, 1, NULL, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "m is NULL");
  assert_int_equal(kiwi_measurement_hampel(&out, m, NULL, 1, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "columns is NULL");
  assert_int_equal(kiwi_measurement_hampel(&out, m, names, 0, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "count = 0");
  assert_int_equal(kiwi_measurement_hampel(&out, m, names, 2, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "nope");
  assert_null(out);
  assert_int_equal(kiwi_measurement_hampel(&out, m, none, 1, NULL, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "columns[0] is NULL");
  kiwi_hampel_options o = KIWI_HAMPEL_OPTIONS_INIT;
  o.half_width = 0;
  assert_int_equal(kiwi_measurement_hampel(&out, m, names, 1, &o, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "half_width = 0");
  o = (kiwi_hampel_options)KIWI_HAMPEL_OPTIONS_INIT;
  o.k = (double)NAN;
  assert_int_equal(kiwi_measurement_hampel(&out, m, names, 1, &o, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "options->k = nan");
  o = (kiwi_hampel_options)KIWI_HAMPEL_OPTIONS_INIT;
  o.min_deviation = -1.0;
  assert_int_equal(kiwi_measurement_hampel(&out, m, names, 1, &o, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "min_deviation = -1");
  o = (kiwi_hampel_options)KIWI_HAMPEL_OPTIONS_INIT;
  o.version = 99;
  assert_int_equal(kiwi_measurement_hampel(&out, m, names, 1, &o, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_hampel_options");
  assert_int_equal(kiwi_hampel_options_init(NULL, 1), KIWI_EARG);
  assert_int_equal(kiwi_hampel_options_init(&o, 99), KIWI_EARG);
  assert_null(out);
  kiwi_measurement_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(spikes_are_replaced_and_nothing_else),
      cmocka_unit_test(one_window_by_hand),
      cmocka_unit_test(bad_arguments_are_refused_by_name),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
