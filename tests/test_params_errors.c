#define _POSIX_C_SOURCE 200809L
/*
 * Every malformed parameter file is refused with a status and a message
 * that names the file, the line and the parameter; none crashes.
 */
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "kiwi.h"
#include "test_util.h"

#ifndef KIWI_SOURCE_DIR
#error "KIWI_SOURCE_DIR must name the source tree"
#endif

/* A valid file: header on line 1, parameter k (0-based) on line k + 2. */
static const char *const rows[] = {"l,0.294,m,",
                                   "beta,60,deg,",
                                   "r,0.051,m,",
                                   "m_r,40,kg,",
                                   "R_r,0.270,m,",
                                   "L_1,0.000201,H,",
                                   "L_2,0.000201,H,",
                                   "L_3,0.000201,H,",
                                   "R_1,1.7,ohm,",
                                   "R_2,1.7,ohm,",
                                   "R_3,1.7,ohm,",
                                   "kt_1,0.0222,N*m/A,",
                                   "kt_2,0.0222,N*m/A,",
                                   "kt_3,0.0222,N*m/A,",
                                   "ke_1,0.0023,V/rpm,",
                                   "ke_2,0.0023,V/rpm,",
                                   "ke_3,0.0023,V/rpm,",
                                   "n_1,0.127,1,",
                                   "Theta_1,0.024,kg*m^2,",
                                   "Theta_2,0.024,kg*m^2,",
                                   "Theta_3,0.024,kg*m^2,",
                                   "B_1,1,N*m*s/rad,",
                                   "B_2,1,N*m*s/rad,",
                                   "B_3,1,N*m*s/rad,"};
enum { ROWS = sizeof rows / sizeof rows[0], R_2_LINE = 11 };

/* The valid file with row `replace` (0-based) replaced by `with` (NULL:
 * removed) and `extra` appended (NULL: nothing). Caller frees. */
static char *file_with(int replace, const char *with, const char *extra) {
  size_t size = 64 + (with ? strlen(with) : 0) + (extra ? strlen(extra) : 0);
  for (int k = 0; k < ROWS; ++k) {
    size += strlen(rows[k]) + 1;
  }
  char *text = malloc(size);
  assert_non_null(text);
  strcpy(text, "name,value,unit,description\n");
  for (int k = 0; k < ROWS; ++k) {
    const char *row = k == replace ? with : rows[k];
    if (row != NULL) {
      strcat(text, row);
      strcat(text, "\n");
    }
  }
  if (extra != NULL) {
    strcat(text, extra);
  }
  return text;
}

static void expect(const char *text, size_t length, int status,
                   const char *needle) {
  kiwi_params *p = (kiwi_params *)&p; /* must be reset to NULL */
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_parse(&p, text, length, "x.csv", &err), status);
  assert_null(p);
  assert_int_equal(err.status, status);
  assert_message_has(err.message, needle);
}

static void expect_str(const char *text, int status, const char *needle) {
  expect(text, strlen(text), status, needle);
}

static void expect_row(int replace, const char *with, const char *extra,
                       int status, const char *needle) {
  char *text = file_with(replace, with, extra);
  expect(text, strlen(text), status, needle);
  free(text);
}

static void valid_base_file(void **state) {
  (void)state;
  char *text = file_with(-1, NULL, NULL);
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_parse(&p, text, strlen(text), "x.csv", &err),
                   KIWI_OK);
  kiwi_params_free(p);
  free(text);
}

static void missing_name(void **state) {
  (void)state;
  /* the file then has 25 lines: the message points at its end */
  expect_row(9, NULL, NULL, KIWI_EPARAM,
             "x.csv:24: R_2: required parameter is missing");
  expect_row(9, "# R_2 commented out", NULL, KIWI_EPARAM,
             "x.csv:25: R_2: required parameter is missing");
}

static void several_missing(void **state) {
  (void)state;
  const char *text = "name,value,unit,description\nl,0.3,m,\n";
  expect(text, strlen(text), KIWI_EPARAM,
         "x.csv:2: beta, r, m_r, R_r, L_1, L_2, L_3, R_1, R_2, R_3, kt_1, "
         "kt_2, kt_3, ke_1, ke_2, ke_3, n_1, Theta_1, Theta_2, Theta_3, B_1, "
         "B_2, B_3: required parameters are missing");
}

static void duplicated_name(void **state) {
  (void)state;
  expect_row(-1, NULL, "R_2,1.8,ohm,again\n", KIWI_EPARAM,
             "x.csv:26: R_2: given twice (first on line 11)");
}

static void unknown_name(void **state) {
  (void)state;
  expect_row(-1, NULL, "R_4,1.7,ohm,\n", KIWI_EPARAM,
             "x.csv:26: R_4: a parameter of the general layouts");
  expect_row(
      -1, NULL, "kT_2,1.7,N*m/A,\n", KIWI_EPARAM,
      "x.csv:26: kT_2: unknown parameter"); /* names are case-sensitive */
  expect_row(9, ",1.7,ohm,", NULL, KIWI_EPARSE,
             "x.csv:11: empty parameter name");
}

static void bad_unit(void **state) {
  (void)state;
  expect_row(9, "R_2,1.7,kohm,", NULL, KIWI_EPARAM,
             "x.csv:11: R_2: unit 'kohm' not accepted (use ohm)");
  expect_row(9, "R_2,1.7,,", NULL, KIWI_EPARAM,
             "x.csv:11: R_2: unit '' not accepted (use ohm)");
  expect_row(1, "beta,60,degree,", NULL, KIWI_EPARAM,
             "x.csv:3: beta: unit 'degree' not accepted (use rad or deg)");
  expect_row(
      14, "ke_1,0.0023,V/RPM,", NULL, KIWI_EPARAM,
      "x.csv:16: ke_1: unit 'V/RPM' not accepted (use V*s/rad or V/rpm)");
}

static void empty_value(void **state) {
  (void)state;
  expect_row(9, "R_2,,ohm,", NULL, KIWI_EPARSE, "x.csv:11: R_2: empty value");
  expect_row(9, "R_2,   ,ohm,", NULL, KIWI_EPARSE,
             "x.csv:11: R_2: empty value");
}

static void too_few_fields(void **state) {
  (void)state;
  expect_row(9, "R_2,1.7", NULL, KIWI_EPARSE,
             "x.csv:11: expected 'name,value,unit,description' (found 2 "
             "fields)");
  expect_row(9, "R_2", NULL, KIWI_EPARSE, "(found 1 field)");
}

static void not_a_number(void **state) {
  (void)state;
  static const char *const values[] = {
      "nan",  "NaN",   "inf", "-inf", "infinity", "1e999", "-1e400", "0x1p3",
      "1.7x", "1.7 2", "1,7", "abc",  "+",        "-",     ".",      "e5",
      "1e",   "1e+",   "--1", "1..7", "\"1.7\"",  "1.7\t#"};
  for (size_t k = 0; k < sizeof values / sizeof values[0]; ++k) {
    char row[64];
    snprintf(row, sizeof row, "R_2,%s,ohm,", values[k]);
    if (strchr(values[k], ',') != NULL) {
      /* "1,7" splits: the value is "1" and the unit "7" */
      expect_row(9, row, NULL, KIWI_EPARAM, "R_2: unit '7' not accepted");
      continue;
    }
    expect_row(9, row, NULL, KIWI_EPARSE, "x.csv:11: R_2: value '");
    expect_row(9, row, NULL, KIWI_EPARSE, "' is not a finite decimal number");
  }
  expect_row(9, "R_2,nan,ohm,", NULL, KIWI_EPARSE,
             "x.csv:11: R_2: value 'nan' is not a finite decimal number");
  expect_row(9, "R_2,1e999,ohm,", NULL, KIWI_EPARSE,
             "R_2: value '1e999' is not a finite decimal number");
}

static void out_of_bounds(void **state) {
  (void)state;
  expect_row(9, "R_2,-1.7,ohm,", NULL, KIWI_EPARAM,
             "x.csv:11: R_2: must be > 0 (got -1.7 ohm)");
  expect_row(5, "L_1,0,H,", NULL, KIWI_EPARAM,
             "x.csv:7: L_1: must be > 0 (got 0 H)");
  expect_row(5, "L_1,-0.0,H,", NULL, KIWI_EPARAM, "L_1: must be > 0");
  expect_row(0, "l,0,m,", NULL, KIWI_EPARAM, "x.csv:2: l: must be > 0");
  expect_row(2, "r,-0.051,m,", NULL, KIWI_EPARAM, "x.csv:4: r: must be > 0");
  expect_row(17, "n_1,0,1,", NULL, KIWI_EPARAM, "x.csv:19: n_1: must be > 0");
  expect_row(21, "B_1,-1,N*m*s/rad,", NULL, KIWI_EPARAM,
             "x.csv:23: B_1: must be >= 0 (got -1 N*m*s/rad)");
  expect_row(-1, NULL, "n_2,-1,1,\n", KIWI_EPARAM,
             "x.csv:26: n_2: must be > 0");
  expect_row(-1, NULL, "h_r,-0.5,m,\n", KIWI_EPARAM,
             "x.csv:26: h_r: must be >= 0");
  /* a tiny value in deg underflows to 0 rad: refused, not zero */
  expect_row(1, "beta,4.9e-324,deg,", NULL, KIWI_EPARAM,
             "x.csv:3: beta: out of the range of double");
  expect_row(14, "ke_1,1e308,V/rpm,", NULL, KIWI_EPARAM,
             "ke_1: out of the range of double");
}

/* beta = 0 and 90 deg are singular layouts; outside (0, 90) deg invalid. */
static void singular_beta(void **state) {
  (void)state;
  expect_row(1, "beta,0,deg,", NULL, KIWI_EPARAM,
             "x.csv:3: beta: must be > 0 and < 90 deg (a right angle; got 0 "
             "deg)");
  expect_row(1, "beta,90,deg,", NULL, KIWI_EPARAM,
             "x.csv:3: beta: must be > 0 and < 90 deg (a right angle; got 90 "
             "deg)");
  expect_row(1, "beta,120,deg,", NULL, KIWI_EPARAM, "beta: must be > 0");
  expect_row(1, "beta,-60,deg,", NULL, KIWI_EPARAM, "beta: must be > 0");
  expect_row(1, "beta,1.5707963267948966,rad,", NULL, KIWI_EPARAM,
             "x.csv:3: beta: must be > 0 and < 1.5707963267949 rad");
  expect_row(1, "beta,0,rad,", NULL, KIWI_EPARAM, "beta: must be > 0");
}

static void empty_file(void **state) {
  (void)state;
  expect_str("", KIWI_EPARSE,
             "x.csv: empty file: expected the header row "
             "'name,value,unit,description'");
  expect(NULL, 0, KIWI_EPARSE, "x.csv: empty file");
  expect_str("\n\n# only a comment\n", KIWI_EPARSE,
             "x.csv:3: end of file before the header row");
  expect_str("name,value,unit,description\n", KIWI_EPARAM,
             "required parameters are missing");
}

static void missing_header(void **state) {
  (void)state;
  char *text = file_with(-1, NULL, NULL);
  const char *body = strchr(text, '\n') + 1; /* drop the header */
  expect(body, strlen(body), KIWI_EPARSE,
         "x.csv:1: expected the header row 'name,value,unit,description' "
         "(got 'l,0.294,m,')");
  free(text);
  expect_str("name,value,unit\n", KIWI_EPARSE, "x.csv:1: expected the header");
  expect_str("name,value,unit,description,extra\n", KIWI_EPARSE,
             "x.csv:1: expected the header");
  expect_str("value,name,unit,description\n", KIWI_EPARSE,
             "x.csv:1: expected the header");
}

static void binary_garbage(void **state) {
  (void)state;
  /* every byte value, NUL included: refused on the first line */
  char bytes[512];
  for (int k = 0; k < 512; ++k) {
    bytes[k] = (char)((k * 37 + 11) & 0xff);
  }
  expect(bytes, sizeof bytes, KIWI_EPARSE, "x.csv:");
  /* a NUL inside an otherwise good row */
  char *text = file_with(9, "R_2,1.7,ohm,x", NULL);
  char *nul = strstr(text, "ohm,x") + 4;
  *nul = '\0';
  expect(text, strlen(text) + 1 + strlen(nul + 1), KIWI_EPARSE,
         "x.csv:11: NUL byte in the line (not a text file?)");
  free(text);
  /* no NUL: control bytes and high bytes are quoted printably, as \xNN
   * (base/quote.h, the one policy of the library and the program) */
  expect_str("\x01\x02\xff\xfe garbage,\x7f\n", KIWI_EPARSE,
             "expected the header row 'name,value,unit,description' (got "
             "'\\x01\\x02\\xff\\xfe garbage,\\x7f')");
  expect_row(9, "\x80\x81\x82,1,ohm,", NULL, KIWI_EPARAM,
             "x.csv:11: \\x80\\x81\\x82: unknown parameter");
}

static void overlong_line(void **state) {
  (void)state;
  size_t length = 70 * 1024;
  char *row = malloc(length + 1);
  assert_non_null(row);
  memcpy(row, "R_2,1.7,ohm,", 12);
  memset(row + 12, 'x', length - 12);
  row[length] = '\0';
  expect_row(9, row, NULL, KIWI_EPARSE,
             "x.csv:11: line longer than 65536 bytes");
  /* exactly the limit is still a line */
  row[KIWI_PARAMS_MAX_LINE] = '\0';
  char *text = file_with(9, row, NULL);
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_parse(&p, text, strlen(text), "x.csv", NULL),
                   KIWI_OK);
  kiwi_params_free(p);
  free(text);
  free(row);
}

static void missing_file(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_load(&p, "/nonexistent/robot.csv", &err),
                   KIWI_EIO);
  assert_null(p);
  assert_message_has(err.message,
                     "/nonexistent/robot.csv: cannot open: No such file");
  /* a folder, a FIFO (which would block an open until a writer came) or a
   * device is not a parameter file */
  assert_int_equal(kiwi_params_load(&p, KIWI_SOURCE_DIR "/params", &err),
                   KIWI_EIO);
  assert_message_has(err.message, "/params: not a regular file");
  char fifo[] = "/tmp/kiwi-fifo-XXXXXX";
  int fd = mkstemp(fifo);
  assert_true(fd >= 0);
  close(fd);
  remove(fifo);
  assert_int_equal(mkfifo(fifo, 0600), 0);
  assert_int_equal(kiwi_params_load(&p, fifo, &err), KIWI_EIO);
  assert_message_has(err.message, "not a regular file (a folder, a FIFO or a "
                                  "device)");
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_load_json(&sys, fifo, &err), KIWI_EIO);
  assert_message_has(err.message, "not a regular file");
  remove(fifo);
  assert_int_equal(kiwi_params_load(&p, "/dev/zero", &err), KIWI_EIO);
  assert_message_has(err.message, "/dev/zero: not a regular file");
}

static void oversized_file(void **state) {
  (void)state;
  char path[] = "/tmp/kiwi-test-XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *file = fdopen(fd, "w");
  assert_non_null(file);
  fputs("name,value,unit,description\n", file);
  for (int k = 0; k < 40000; ++k) {
    fputs("# a long comment line to make the file larger than a mebibyte\n",
          file);
  }
  fclose(file);
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_load(&p, path, &err), KIWI_EPARSE);
  assert_message_has(err.message, "larger than 1048576 bytes");
  unlink(path);
}

/* A file name of 2000 bytes (and one with a newline): the message keeps
 * ":LINE: NAME: reason" whole, shortening the name in the middle, and
 * shows no control byte. */
static void long_names_keep_the_reason(void **state) {
  (void)state;
  char name[2001];
  memset(name, 'd', 2000);
  memcpy(name, "/start/", 7);
  memcpy(name + 2000 - 10, "/robot.csv", 10);
  name[2000] = '\0';
  const char *text = "name,value,unit,description\nl,0.294,m,\nbeta,60,deg,\n"
                     "r,0.051,m,\nm_r,40,kg,\nR_r,0.27,m,\nL_1,-1,H,\n";
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_parse(&p, text, strlen(text), name, &err),
                   KIWI_EPARAM);
  assert_message_has(err.message, "/start/ddd");
  assert_message_has(err.message, "ddd...ddd");
  assert_message_has(err.message, "/robot.csv:7: L_1: must be > 0");
  assert_true(strlen(err.message) < 400);
  assert_int_equal(
      kiwi_params_parse(&p, text, strlen(text), "two\nlines.csv", &err),
      KIWI_EPARAM);
  assert_message_has(err.message, "two\\x0alines.csv:7: L_1");
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_parse_json(&sys, "[1]", 3, name, &err),
                   KIWI_EPARSE);
  assert_message_has(err.message, "/robot.csv:1: expected an object");
}

static void bad_arguments(void **state) {
  (void)state;
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_params_parse(NULL, "x", 1, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_params_parse(&p, NULL, 5, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_params_parse: text is NULL");
  assert_int_equal(kiwi_params_load(&p, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_params_load(NULL, "x", &err), KIWI_EARG);
  /* no source name: messages say <memory> */
  assert_int_equal(kiwi_params_parse(&p, "x", 1, NULL, &err), KIWI_EPARSE);
  assert_message_has(err.message, "<memory>:1:");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(valid_base_file),
      cmocka_unit_test(missing_name),
      cmocka_unit_test(several_missing),
      cmocka_unit_test(duplicated_name),
      cmocka_unit_test(unknown_name),
      cmocka_unit_test(bad_unit),
      cmocka_unit_test(empty_value),
      cmocka_unit_test(too_few_fields),
      cmocka_unit_test(not_a_number),
      cmocka_unit_test(out_of_bounds),
      cmocka_unit_test(singular_beta),
      cmocka_unit_test(empty_file),
      cmocka_unit_test(missing_header),
      cmocka_unit_test(binary_garbage),
      cmocka_unit_test(overlong_line),
      cmocka_unit_test(missing_file),
      cmocka_unit_test(oversized_file),
      cmocka_unit_test(bad_arguments),
      cmocka_unit_test(long_names_keep_the_reason),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
