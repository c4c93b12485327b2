/*
 * Measured data (kiwi/measurement.h): the Robotino 2 layout (semicolons,
 * three header rows, ms, a delimiter at the end of every row), a plain
 * CSV, a layout of one's own, the shipped data files, and every malformed
 * text refused with its line and column.
 */
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"
#include "test_util.h"

static kiwi_measurement *parse(const char *text,
                               const kiwi_measurement_format *f) {
  kiwi_measurement *m = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_measurement_parse(&m, text, strlen(text), "mem", f, &err) !=
      KIWI_OK) {
    print_error("%s\n", err.message);
    fail();
  }
  return m;
}

static void robotino_layout(void **state) {
  (void)state;
  const char text[] = "Time;1st motor set speed;1st motor velocity;\r\n"
                      "ms;rad/s;rad/s;\r\n"
                      "t;m1setvel;m1vel;\r\n"
                      "0.0003;25;0;\r\n"
                      "30.5114;25;19.792;\r\n"
                      "61.286;-25;-2.82743;\r\n";
  kiwi_measurement_format f = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
  kiwi_measurement *m = parse(text, &f);
  assert_int_equal(kiwi_measurement_row_count(m), 3);
  assert_int_equal(kiwi_measurement_column_count(m), 2);
  assert_close(kiwi_measurement_time(m)[1], 0.0305114, 1e-15);
  assert_string_equal(kiwi_measurement_name(m, 1), "m1vel");
  assert_string_equal(kiwi_measurement_unit(m, 1), "rad/s");
  size_t k = 9;
  assert_int_equal(kiwi_measurement_find(m, "m1vel", &k, NULL), KIWI_OK);
  assert_int_equal(k, 1);
  assert_true(kiwi_measurement_values(m, 1)[2] == -2.82743);
  kiwi_measurement_free(m);
}

static void plain_and_own_layouts(void **state) {
  (void)state;
  kiwi_measurement *m = parse("t,a,b\n0,1,2\n0.5,3,4\n\n", NULL);
  assert_int_equal(kiwi_measurement_row_count(m), 2);
  assert_true(kiwi_measurement_time(m)[1] == 0.5);
  assert_string_equal(kiwi_measurement_unit(m, 0), "");
  kiwi_measurement_free(m);
  kiwi_measurement_format f = KIWI_MEASUREMENT_FORMAT_INIT;
  f.header_rows = 2;
  f.name_row = 1;
  f.unit_row = 2;
  f.time_column = "time";
  f.delimiter = '\t';
  m = parse("a\ttime\nV\tus\n1\t10\n2\t20\n", &f);
  assert_close(kiwi_measurement_time(m)[1], 20e-6, 1e-15);
  assert_string_equal(kiwi_measurement_name(m, 0), "a");
  assert_true(kiwi_measurement_values(m, 0)[1] == 2.0);
  kiwi_measurement_free(m);
}

/* The shipped copies of the measured Robotino 2 runs read whole. */
static void shipped_runs(void **state) {
  (void)state;
  static const struct {
    const char *file;
    size_t rows, columns;
  } runs[3] = {{"data_for_identification_with_integral.csv", 2294, 12},
               {"data_for_identification_without_integral.csv", 2291, 12},
               {"green_gray_validation_data.csv", 661, 18}};
  kiwi_measurement_format f = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
  for (int k = 0; k < 3; ++k) {
    char path[1024];
    snprintf(path, sizeof path, "%s/data/robotino2/%s", KIWI_SOURCE_DIR,
             runs[k].file);
    kiwi_measurement *m = NULL;
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_measurement_load(&m, path, &f, &err), KIWI_OK);
    assert_int_equal(kiwi_measurement_row_count(m), runs[k].rows);
    assert_int_equal(kiwi_measurement_column_count(m), runs[k].columns);
    size_t index = 0;
    assert_int_equal(kiwi_measurement_find(m, "m3cur", &index, &err), KIWI_OK);
    kiwi_measurement_free(m);
  }
}

static void bad_texts(void **state) {
  (void)state;
  static const struct {
    const char *text, *message;
  } cases[] = {
      {"t,a\n0,1\n0,2\n", "mem:3: time 0 is not after the previous row's 0"},
      {"t,a\n0,1\n1,x\n", "mem:3: column 'a': 'x' is not a number"},
      {"t,a\n0,1\n1,\n", "mem:3: column 'a': '' is not a number"},
      {"t,a\n0,1,2\n", "mem:2: more fields for 2 columns"},
      {"t,a\n0\n", "mem:2: fewer fields for 2 columns"},
      {"t,a,a\n0,1,2\n", "mem:1: two columns are named 'a'"},
      {"x,a\n0,1\n", "mem:1: no time column named 't'"},
      {"t\n0\n", "the name row needs a time and 1 to"},
      {"t,a\n", "mem: no data rows"},
      {"", "mem: 0 lines, fewer than the 1 header rows"},
      {"t,a\n0,nan\n", "'nan' is not a number"},
      {"t,a\n1e400,1\n", "'1e400' is not a number"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    kiwi_measurement *m = NULL;
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_measurement_parse(&m, cases[k].text,
                                            strlen(cases[k].text), "mem", NULL,
                                            &err),
                     KIWI_EPARSE);
    assert_message_has(err.message, cases[k].message);
    assert_null(m);
  }
  kiwi_measurement_format f = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
  kiwi_measurement *m = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  const char minutes[] = "a;b;\nmin;V;\nt;v;\n1;2;\n";
  assert_int_equal(
      kiwi_measurement_parse(&m, minutes, strlen(minutes), "mem", &f, &err),
      KIWI_EPARSE);
  assert_message_has(err.message, "the time's unit 'min' is not s, ms or us");
  f.header_rows = 0;
  assert_int_equal(kiwi_measurement_parse(&m, "t\n", 2, "mem", &f, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "the format needs 1 to 64 header_rows");
  f.version = 9;
  assert_int_equal(kiwi_measurement_parse(&m, "t\n", 2, "mem", &f, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_measurement_format version 9");
  assert_int_equal(kiwi_measurement_load(&m, "/nonexistent.csv", NULL, &err),
                   KIWI_EIO);
  assert_message_has(err.message, "/nonexistent.csv");
  const double t[2] = {0, 0}, v[2] = {1, 2};
  const char *names[1] = {"a"};
  assert_int_equal(kiwi_measurement_create(&m, 2, 1, t, v, names, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "t[1] = 0: times must be finite and "
                                  "increase strictly");
  size_t index = 0;
  m = parse("t,a\n0,1\n", NULL);
  assert_int_equal(kiwi_measurement_find(m, "b", &index, &err), KIWI_EARG);
  assert_message_has(err.message, "no column named 'b' (the first are a)");
  kiwi_measurement_free(m);
  assert_int_equal(kiwi_measurement_row_count(NULL), 0);
  assert_null(kiwi_measurement_values(NULL, 0));
}

/* Issue 23, items 14 and 17: room for the data rows, not the lines (one
 * row of 4,095 columns under 2 M blank lines asked for 65 GB and failed
 * as "no memory for 2000003 lines"); a time scale that makes t infinite,
 * and NaN values through kiwi_measurement_create (parse refuses them). */
static void blank_lines_and_non_finite(void **state) {
  (void)state;
  size_t columns = 4095, blanks = 2000000;
  size_t room = 8 * columns + 2 * columns + blanks + 64;
  char *text = malloc(room), *at = text;
  at += sprintf(at, "t");
  for (size_t k = 1; k < columns; ++k) {
    at += sprintf(at, ",c%zu", k);
  }
  at += sprintf(at, "\n0");
  for (size_t k = 1; k < columns; ++k) {
    at += sprintf(at, ",1");
  }
  *at++ = '\n';
  memset(at, '\n', blanks);
  at += blanks;
  kiwi_measurement *m = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_measurement_parse(&m, text, (size_t)(at - text),
                                          "blank", NULL, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_measurement_row_count(m), 1);
  assert_int_equal(kiwi_measurement_column_count(m), columns - 1);
  kiwi_measurement_free(m);
  free(text);
  kiwi_measurement_format f = KIWI_MEASUREMENT_FORMAT_INIT;
  f.time_scale = 1e308;
  const char scaled[] = "t,a\n0,1\n10,2\n";
  assert_int_equal(
      kiwi_measurement_parse(&m, scaled, strlen(scaled), "mem", &f, &err),
      KIWI_EPARSE);
  assert_message_has(err.message, "mem:3: time 10 times the time_scale 1e+308 "
                                  "is not a finite number of seconds");
  const double t[2] = {0, 1}, v[2] = {1, (double)NAN};
  const char *names[1] = {"a"};
  assert_int_equal(kiwi_measurement_create(&m, 2, 1, t, v, names, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "values[1] (column 1, row 2) = nan: every "
                                  "value must be finite");
  assert_null(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(robotino_layout),
      cmocka_unit_test(plain_and_own_layouts),
      cmocka_unit_test(shipped_runs),
      cmocka_unit_test(bad_texts),
      cmocka_unit_test(blank_lines_and_non_finite),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
