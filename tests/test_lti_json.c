/*
 * Reading systems from JSON (--system files): valid shapes, and every kind
 * of malformed input refused with the line and what is wrong.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"

static kiwi_lti *read_ok(const char *text) {
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_parse_json(&sys, text, strlen(text), "s.json", &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return sys;
}

static void expect(const char *text, size_t length, const char *needle) {
  kiwi_lti *sys = (kiwi_lti *)&sys;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_parse_json(&sys, text, length, "s.json", &err),
                   KIWI_EPARSE);
  assert_null(sys);
  assert_message_has(err.message, needle);
}

static void expect_str(const char *text, const char *needle) {
  expect(text, strlen(text), needle);
}

static void minimal_and_full(void **state) {
  (void)state;
  kiwi_lti *sys = read_ok("{\"A\": [[-1]], \"B\": [[2]], \"C\": [[3]]}");
  assert_int_equal(kiwi_lti_state_count(sys), 1);
  assert_true(kiwi_lti_data(sys, KIWI_LTI_D)[0] == 0.0);
  assert_true(kiwi_lti_ts(sys) == 0.0);
  kiwi_lti_free(sys);
  sys = read_ok("{\n"
                "  \"A\": [[0, 1], [-2, -3]],\n"
                "  \"B\": [[0], [1]],\n"
                "  \"C\": [[1, 0], [0, 1], [1, 1]],\n"
                "  \"D\": [[0], [0], [0.5]],\n"
                "  \"ts\": 0.01,\n"
                "  \"states\": [\"x\", \"v\"], \"inputs\": [\"force\"],\n"
                "  \"outputs\": [\"x\", \"v\", \"sum\"],\n"
                "  \"state_units\": [\"m\", \"m/s\"],\n"
                "  \"method\": \"zoh\", \"extra\": {\"nested\": [true, null]}\n"
                "}\n");
  assert_int_equal(kiwi_lti_state_count(sys), 2);
  assert_int_equal(kiwi_lti_input_count(sys), 1);
  assert_int_equal(kiwi_lti_output_count(sys), 3);
  assert_true(kiwi_lti_ts(sys) == 0.01);
  assert_true(kiwi_lti_data(sys, KIWI_LTI_A)[2] == -2.0);
  assert_true(kiwi_lti_data(sys, KIWI_LTI_D)[2] == 0.5);
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_STATE, 1), "v");
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_STATE, 1), "m/s");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_INPUT, 0), "force");
  assert_string_equal(kiwi_lti_unit(sys, KIWI_LTI_INPUT, 0), "");
  assert_string_equal(kiwi_lti_name(sys, KIWI_LTI_OUTPUT, 2), "sum");
  kiwi_lti_free(sys);
  /* numbers in every JSON form, read exactly */
  sys = read_ok("{\"A\":[[1]],\"B\":[[1,1,1,1,1]],\"C\":[[1]],"
                "\"D\":[[-0.5e1,1E-3,0,-0,12.25]]}");
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  assert_true(D[0] == -5.0 && D[1] == 0.001 && D[2] == 0.0 && D[4] == 12.25);
  kiwi_lti_free(sys);
  sys = read_ok("{\"A\":[[1,2],[3,4]],\"B\":[[1],[0]],\"C\":[[0,1]]}");
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  assert_true(A[0] == 1 && A[1] == 2 && A[2] == 3 && A[3] == 4);
  kiwi_lti_free(sys);
}

static void malformed_json(void **state) {
  (void)state;
  expect_str("", "s.json:1: invalid JSON: a value expected");
  expect(NULL, 0, "invalid JSON");
  expect_str("{", "s.json:1: invalid JSON: a member name (a string) expected");
  expect_str("{\"A\": [[1, 2]", "',' or ']' expected");
  expect_str("{\"A\": [[1,]]}", "invalid JSON: unexpected value");
  expect_str("{\"A\": 1} x", "text after the value");
  expect_str("{\"A\": [[NaN]]}", "unexpected value (near 'NaN]]}')");
  expect_str("{\"A\": [[Infinity]]}", "unexpected value");
  expect_str("{\"A\": [[1e999]]}", "number out of the range of double");
  expect_str("{\"A\": [[01]]}", "',' or ']' expected");
  expect_str("{\"A\": [[.5]]}", "unexpected value");
  expect_str("{\"A\": [[1.]]}", "digits expected after '.'");
  expect_str("{\"A\": [[1e+]]}", "digits expected in the exponent");
  expect_str("{'A': 1}", "a member name (a string) expected");
  expect_str("{\"A\" 1}", "':' expected after a member name");
  expect_str("{\"A\n\": 1}", "control character in a string");
  expect_str("{\"\\q\": 1}", "bad escape in a string");
  expect_str("{\"\\u12G4\": 1}", "bad \\u escape");
  expect_str("{\"A\": \"open", "unterminated string");
  expect_str("{\"A\": tru}", "unexpected value");
  expect_str("\n\n  {\"A\": [[1]],\n \"B\": [[1]] \"C\": 1}",
             "s.json:4: invalid JSON: ',' or '}' expected");
  const char with_nul[] = "{\"A\": [[1]]}\0";
  expect(with_nul, sizeof with_nul - 1, "s.json:1: NUL byte");
  /* hostile nesting does not exhaust the stack */
  char deep[2001];
  memset(deep, '[', 2000);
  deep[2000] = '\0';
  expect_str(deep, "nested too deeply");
}

static void wrong_shapes(void **state) {
  (void)state;
  expect_str("[1, 2]", "s.json:1: expected an object");
  expect_str("{\"B\": [[1]], \"C\": [[1]]}", "s.json: member \"A\" is missing");
  expect_str("{\"A\": [[1]], \"C\": [[1]]}", "member \"B\" is missing");
  expect_str("{\"A\": [[1]], \"B\": [[1]]}", "member \"C\" is missing");
  /* no states: only D counts, and B and C must be empty */
  expect_str("{\"A\": [], \"B\": [[1]], \"C\": [[1]]}",
             "member \"D\" is missing: a system without states is its D");
  expect_str("{\"A\": [], \"B\": [[1]], \"C\": [[1]], \"D\": [[1]]}",
             "\"B\" has 1 rows, expected none (A is empty: no states)");
  expect_str("{\"A\": [], \"C\": [[1]], \"D\": [[1]]}",
             "\"C\" is 1 x 1, expected 1 x 0 or [] (no states)");
  expect_str("{\"C\": [[], []], \"D\": [[1]]}",
             "\"C\" is 2 x 0, expected 1 x 0 or [] (no states)");
  expect_str("{\"D\": []}", "\"D\": expected a non-empty array of rows");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"ts\": 1e-320}",
             "\"ts\": expected the sampling time in s, 0 (continuous) or >= "
             "1e-300");
  expect_str("{\"A\": 5, \"B\": [[1]], \"C\": [[1]]}",
             "\"A\": expected a non-empty array of rows (got a number)");
  expect_str("{\"A\": [[1, 2],\n [3]], \"B\": [[1], [1]], \"C\": [[1, 1]]}",
             "s.json:2: \"A\": row 2 has 1 entries, row 1 has 2 (ragged "
             "matrix)");
  expect_str("{\"A\": [[1, 2]], \"B\": [[1]], \"C\": [[1, 1]]}",
             "\"A\" is 1 x 2, expected 1 x 1 (A must be square)");
  expect_str("{\"A\": [[1]], \"B\": [[1], [2]], \"C\": [[1]]}",
             "\"B\" is 2 x 1, expected 1 x 1 (one row per state)");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1, 2]]}",
             "\"C\" is 1 x 2, expected 1 x 1 (one column per state)");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"D\": [[1, 2]]}",
             "\"D\" is 1 x 2, expected 1 x 1 (outputs of C by inputs of B)");
  expect_str(
      "{\"A\": [[1, \"x\"], [0, 1]], \"B\": [[1], [1]], \"C\": [[1, 1]]}",
      "\"A\"(1,2): expected a finite number (got a string)");
  expect_str("{\"A\": [[null]], \"B\": [[1]], \"C\": [[1]]}",
             "\"A\"(1,1): expected a finite number (got null)");
  expect_str("{\"A\": [[1]], \"B\": [1], \"C\": [[1]]}",
             "\"B\": row 1: expected a non-empty array of numbers (got a "
             "number)");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"ts\": -1}",
             "\"ts\": expected the sampling time in s");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"ts\": \"0.1\"}",
             "\"ts\": expected the sampling time");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]],\n\"A\": [[2]]}",
             "s.json:2: member \"A\" given twice (first on line 1)");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"states\": [\"a\", "
             "\"b\"]}",
             "\"states\": expected an array of 1 strings");
  expect_str(
      "{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"inputs\": [\"a b\"]}",
      "\"inputs\"[1]: kiwi_lti_set_name: name must be");
  /* an escape is decoded, then judged as a name: a newline is none */
  expect_str(
      "{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"inputs\": [\"a\\n\"]}",
      "\"inputs\"[1]: kiwi_lti_set_name: name must be");
  /* issue 23, item 16: a key twice is refused in any object, decoded
   * ("D" and "\u0044" are one key) */
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"D\": [[1]],\n"
             " \"\\u0044\": [[2]]}",
             "s.json:2: member \"D\" given twice (first on line 1)");
  expect_str("{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"inputs\": "
             "[\"a\\u0000\"]}",
             "\\u0000 (a NUL) in a string");
}

/* Valid numbers of any length: 1 and 200 zeros is 1e200. */
static void long_numbers(void **state) {
  (void)state;
  char text[512], digits[202];
  memset(digits, '0', 201);
  digits[0] = '1';
  digits[201] = '\0';
  snprintf(text, sizeof text, "{\"A\": [[-%s]], \"B\": [[1]], \"C\": [[1]]}",
           digits);
  kiwi_lti *sys = read_ok(text);
  assert_close(kiwi_lti_data(sys, KIWI_LTI_A)[0] / -1e200, 1.0, 1e-15);
  kiwi_lti_free(sys);
}

/* A static gain (no states) in every spelling: D alone, or empty A and B
 * with C empty or p empty rows, as kiwi model --format json writes it. */
static void static_gains(void **state) {
  (void)state;
  const char *texts[3] = {
      "{\"D\": [[1, 2], [3, 4]]}",
      "{\"A\": [], \"B\": [], \"C\": [], \"D\": [[1, 2], [3, 4]]}",
      ("{\"A\": [], \"B\": [], \"C\": [[], []], \"D\": [[1, 2], [3, 4]], "
       "\"ts\": 0.5, \"states\": [], \"inputs\": [\"a\", \"b\"]}")};
  for (int k = 0; k < 3; ++k) {
    kiwi_lti *sys = NULL;
    kiwi_error err = KIWI_ERROR_INIT;
    int status =
        kiwi_lti_parse_json(&sys, texts[k], strlen(texts[k]), "s.json", &err);
    if (status != KIWI_OK) {
      print_error("%s: %s\n", texts[k], err.message);
    }
    assert_int_equal(status, KIWI_OK);
    assert_int_equal(kiwi_lti_state_count(sys), 0);
    assert_int_equal(kiwi_lti_input_count(sys), 2);
    assert_int_equal(kiwi_lti_output_count(sys), 2);
    assert_true(kiwi_lti_data(sys, KIWI_LTI_D)[2] == 3.0);
    assert_true(kiwi_lti_ts(sys) == (k == 2 ? 0.5 : 0.0));
    kiwi_lti_free(sys);
  }
}

static void too_large(void **state) {
  (void)state;
  /* a 4097-column row is refused before anything is allocated for it */
  size_t size = 64 + 4097 * 2;
  char *text = malloc(size);
  assert_non_null(text);
  strcpy(text, "{\"A\": [[");
  for (int k = 0; k < 4097; ++k) {
    strcat(text, k ? ",0" : "0");
  }
  strcat(text, "]], \"B\": [[1]], \"C\": [[1]]}");
  expect_str(text, "s.json:1: an array of more than 4096 entries");
  free(text);
}

/* 2 million one-element rows (8 MB): refused at the 4097th row while
 * parsing, not after building a tree of 1.3 GB; and a text whose tree
 * would take more than 16 times its size is refused by the budget. */
static void memory_is_bounded(void **state) {
  (void)state;
  size_t rows = 2000000, size = 64 + rows * 4;
  char *text = malloc(size);
  assert_non_null(text);
  char *at = text + sprintf(text, "{\"A\": [");
  for (size_t k = 0; k < rows; ++k) {
    memcpy(at, k ? ",[1]" : "[1] ", 4);
    at += 4;
  }
  strcpy(at, "], \"B\": [[1]], \"C\": [[1]]}");
  expect(text, strlen(text), "an array of more than 4096 entries");
  /* nested empty arrays: 4096 x 300 nodes in 3.7 MB of text */
  size_t outer = 300, inner = 4096;
  char *deep = malloc(16 + outer * (inner * 3 + 4));
  assert_non_null(deep);
  at = deep;
  *at++ = '[';
  for (size_t i = 0; i < outer; ++i) {
    *at++ = i ? ',' : '[';
    if (i) {
      *at++ = '[';
    }
    for (size_t k = 0; k < inner; ++k) {
      memcpy(at, k ? ",[]" : "[] ", 3);
      at += 3;
    }
    *at++ = ']';
  }
  *at++ = ']';
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_parse_json(&sys, deep, (size_t)(at - deep), "d.json", &err),
      KIWI_EPARSE);
  assert_message_has(err.message, "times the text's size");
  free(deep);
  free(text);
}

static void files(void **state) {
  (void)state;
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_load_json(&sys, "/nonexistent/sys.json", &err),
                   KIWI_EIO);
  assert_message_has(err.message, "/nonexistent/sys.json: cannot open");
  assert_int_equal(kiwi_lti_load_json(NULL, "x", &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_load_json(&sys, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_parse_json(&sys, NULL, 3, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_parse_json(&sys, "[", 1, NULL, &err), KIWI_EPARSE);
  assert_message_has(err.message, "<memory>:1:");
}

/* kiwi_lti_write_json: the model and a static gain read back bit for bit
 * with their names; the size query, a short buffer. */
static void write_json_round_trip(void **state) {
  (void)state;
  kiwi_lti *model = kiwi_test_model(NULL), *gain = NULL;
  const double D[2] = {0.1, -3e-300};
  assert_int_equal(
      kiwi_lti_create(&gain, 0, 2, 1, 0.5, NULL, NULL, NULL, D, NULL), KIWI_OK);
  kiwi_lti *systems[2] = {model, gain};
  for (int which = 0; which < 2; ++which) {
    kiwi_lti *sys = systems[which];
    kiwi_error err = KIWI_ERROR_INIT;
    int needed = kiwi_lti_write_json(sys, NULL, 0, NULL, &err);
    assert_true(needed > 10);
    char *text = malloc((size_t)needed);
    assert_non_null(text);
    size_t length = 0;
    assert_int_equal(
        kiwi_lti_write_json(sys, text, (size_t)needed, &length, &err), KIWI_OK);
    assert_int_equal(length + 1, (size_t)needed);
    assert_int_equal(strlen(text), length);
    kiwi_lti *back = NULL;
    assert_int_equal(kiwi_lti_parse_json(&back, text, length, "w.json", &err),
                     KIWI_OK);
    for (int k = 0; k < 4; ++k) {
      kiwi_lti_matrix m = (kiwi_lti_matrix)k;
      size_t count = kiwi_lti_rows(sys, m) * kiwi_lti_cols(sys, m);
      assert_int_equal(kiwi_lti_rows(back, m), kiwi_lti_rows(sys, m));
      assert_int_equal(kiwi_lti_cols(back, m), kiwi_lti_cols(sys, m));
      if (count > 0) {
        assert_memory_equal(kiwi_lti_data(back, m), kiwi_lti_data(sys, m),
                            count * sizeof(double));
      }
    }
    assert_true(kiwi_lti_ts(back) == kiwi_lti_ts(sys));
    size_t p = kiwi_lti_output_count(sys);
    assert_string_equal(kiwi_lti_name(back, KIWI_LTI_OUTPUT, p - 1),
                        kiwi_lti_name(sys, KIWI_LTI_OUTPUT, p - 1));
    assert_string_equal(kiwi_lti_unit(back, KIWI_LTI_OUTPUT, p - 1),
                        kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, p - 1));
    /* too small: KIWI_ESIZE with the need, what fits terminated */
    assert_int_equal(kiwi_lti_write_json(sys, text, 8, NULL, &err), KIWI_ESIZE);
    assert_int_equal(strlen(text), 7);
    char expected[96];
    snprintf(expected, sizeof expected,
             "kiwi_lti_write_json: text holds 8 bytes, %d needed", needed);
    assert_message_has(err.message, expected);
    assert_int_equal(kiwi_lti_write_json(sys, NULL, 5, NULL, &err), KIWI_EARG);
    kiwi_lti_free(back);
    free(text);
  }
  assert_int_equal(kiwi_lti_write_json(NULL, NULL, 0, NULL, NULL), KIWI_EARG);
  kiwi_lti_free(gain);
  kiwi_lti_free(model);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(minimal_and_full),
      cmocka_unit_test(malformed_json),
      cmocka_unit_test(wrong_shapes),
      cmocka_unit_test(long_numbers),
      cmocka_unit_test(static_gains),
      cmocka_unit_test(write_json_round_trip),
      cmocka_unit_test(too_large),
      cmocka_unit_test(memory_is_bounded),
      cmocka_unit_test(files),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
