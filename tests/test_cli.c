/*
 * The kiwi program as users and their scripts see it: JSON that parses and
 * agrees with Octave, exit statuses 0 / 1 / 2, messages on stderr and
 * nothing on stdout when the input is bad.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <sys/wait.h>

#include "golden_models.h"
#include "test_util.h"

#if !defined(KIWI_SOURCE_DIR) || !defined(KIWI_CLI) || !defined(KIWI_TEST_TMP)
#error "KIWI_SOURCE_DIR, KIWI_CLI and KIWI_TEST_TMP must be defined"
#endif

typedef struct run {
  int status;   /* exit status */
  char *out;    /* stdout, NUL-terminated */
  char *err;    /* stderr */
} run;

static char *slurp(const char *path) {
  FILE *file = fopen(path, "rb");
  assert_non_null(file);
  size_t capacity = 1 << 16, length = 0;
  char *text = malloc(capacity);
  assert_non_null(text);
  size_t got;
  while ((got = fread(text + length, 1, capacity - length - 1, file)) > 0) {
    length += got;
    if (capacity - length - 1 == 0) {
      capacity *= 2;
      text = realloc(text, capacity);
      assert_non_null(text);
    }
  }
  fclose(file);
  text[length] = '\0';
  return text;
}

/* Runs `kiwi ARGS` (ARGS are shell words) from the source directory. */
static run kiwi(const char *args) {
  char command[4096];
  snprintf(command, sizeof command,
           "cd '%s' && '%s' %s >'%s/out' 2>'%s/err' </dev/null",
           KIWI_SOURCE_DIR, KIWI_CLI, args, KIWI_TEST_TMP, KIWI_TEST_TMP);
  int raw = system(command);
  assert_true(raw != -1 && WIFEXITED(raw));
  run r;
  r.status = WEXITSTATUS(raw);
  r.out = slurp(KIWI_TEST_TMP "/out");
  r.err = slurp(KIWI_TEST_TMP "/err");
  return r;
}

static void run_free(run *r) {
  free(r->out);
  free(r->err);
}

/* ---- a small strict JSON checker, independent of the program ---------- */

static const char *json_value(const char *s);

static const char *json_space(const char *s) {
  while (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r') {
    ++s;
  }
  return s;
}

static const char *json_string(const char *s) {
  if (*s != '"') {
    return NULL;
  }
  for (++s; *s != '"'; ++s) {
    if (*s == '\0' || (unsigned char)*s < 0x20) {
      return NULL;
    }
    if (*s == '\\') {
      ++s;
      if (*s == '\0') {
        return NULL;
      }
    }
  }
  return s + 1;
}

static const char *json_number(const char *s) {
  const char *start = s;
  if (*s == '-') {
    ++s;
  }
  if (*s == '0') {
    ++s;
  } else if (*s >= '1' && *s <= '9') {
    while (*s >= '0' && *s <= '9') ++s;
  } else {
    return NULL;
  }
  if (*s == '.') {
    ++s;
    if (!(*s >= '0' && *s <= '9')) return NULL;
    while (*s >= '0' && *s <= '9') ++s;
  }
  if (*s == 'e' || *s == 'E') {
    ++s;
    if (*s == '+' || *s == '-') ++s;
    if (!(*s >= '0' && *s <= '9')) return NULL;
    while (*s >= '0' && *s <= '9') ++s;
  }
  return s > start ? s : NULL;
}

static const char *json_sequence(const char *s, char close, int keyed) {
  s = json_space(s + 1);
  if (*s == close) {
    return s + 1;
  }
  for (;;) {
    if (keyed) {
      s = json_string(s);
      if (s == NULL) return NULL;
      s = json_space(s);
      if (*s != ':') return NULL;
      s = json_space(s + 1);
    }
    s = json_value(s);
    if (s == NULL) return NULL;
    s = json_space(s);
    if (*s == close) return s + 1;
    if (*s != ',') return NULL;
    s = json_space(s + 1);
  }
}

static const char *json_value(const char *s) {
  s = json_space(s);
  switch (*s) {
  case '{': return json_sequence(s, '}', 1);
  case '[': return json_sequence(s, ']', 0);
  case '"': return json_string(s);
  case 't': return strncmp(s, "true", 4) == 0 ? s + 4 : NULL;
  case 'f': return strncmp(s, "false", 5) == 0 ? s + 5 : NULL;
  case 'n': return strncmp(s, "null", 4) == 0 ? s + 4 : NULL;
  default: return json_number(s);
  }
}

static void assert_json(const char *text) {
  const char *end = json_value(text);
  if (end == NULL || *json_space(end) != '\0') {
    print_error("not one JSON value:\n%s\n", text);
    fail();
  }
}

/* The numbers of the array under "key", in order. Returns their count. */
static size_t json_numbers(const char *text, const char *key, double *out,
                           size_t capacity) {
  char quoted[64];
  snprintf(quoted, sizeof quoted, "\"%s\":", key);
  const char *s = strstr(text, quoted);
  assert_non_null(s);
  s = json_space(s + strlen(quoted));
  assert_true(*s == '[');
  size_t count = 0;
  int depth = 0;
  do {
    if (*s == '[') {
      ++depth;
      ++s;
    } else if (*s == ']') {
      --depth;
      ++s;
    } else if (*s == ',' || *s == ' ' || *s == '\n') {
      ++s;
    } else {
      char *end = NULL;
      double v = strtod(s, &end);
      assert_true(end > s);
      assert_true(count < capacity);
      out[count++] = v;
      s = end;
    }
  } while (depth > 0);
  return count;
}

/* ---- the tests ------------------------------------------------------- */

static void check_model_json(const char *text, const golden_model *g) {
  assert_json(text);
  double values[128];
  assert_int_equal(json_numbers(text, "A", values, 128), 81);
  assert_array_close(values, g->A, 81, 1e-12);
  assert_int_equal(json_numbers(text, "B", values, 128), 27);
  assert_array_close(values, g->B, 27, 1e-12);
  assert_int_equal(json_numbers(text, "C", values, 128), 108);
  assert_array_close(values, g->C, 108, 1e-12);
  assert_int_equal(json_numbers(text, "D", values, 128), 36);
  assert_array_close(values, g->D, 36, 1e-12);
  assert_message_has(text, "\"ts\": 0,");
  assert_message_has(text, "\"states\": [\"phi_1\", \"phi_2\", \"phi_3\", "
                           "\"dphi_1\", \"dphi_2\", \"dphi_3\", \"i_1\", "
                           "\"i_2\", \"i_3\"]");
  assert_message_has(text, "\"inputs\": [\"u_1\", \"u_2\", \"u_3\"]");
  assert_message_has(text, "\"v_xi\", \"v_eta\", \"omega\"]");
}

static void model_json_matches_octave(void **state) {
  (void)state;
  run r = kiwi("model --format json");
  assert_int_equal(r.status, 0);
  assert_string_equal(r.err, "");
  check_model_json(r.out, &golden_models[0]);
  run_free(&r);
  for (size_t k = 0; k < sizeof golden_models / sizeof golden_models[0]; ++k) {
    char args[512];
    snprintf(args, sizeof args, "model --params '%s' --format=json",
             golden_models[k].file);
    r = kiwi(args);
    assert_int_equal(r.status, 0);
    check_model_json(r.out, &golden_models[k]);
    run_free(&r);
  }
}

static void model_text_and_csv(void **state) {
  (void)state;
  run r = kiwi("model");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "continuous, 9 states, 3 inputs, 12 outputs");
  assert_message_has(r.out, "A (9 x 9):");
  assert_message_has(r.out, "omega");
  run_free(&r);
  r = kiwi("model --format csv");
  assert_int_equal(r.status, 0);
  size_t lines = 0;
  for (const char *c = r.out; *c; ++c) {
    lines += *c == '\n';
  }
  assert_int_equal(lines, 1 + 81 + 27 + 108 + 36);
  assert_message_has(r.out, "matrix,row,col,row_name,col_name,value\n");
  assert_message_has(r.out, "B,7,1,i_1,u_1,4975.1243781094527\n");
  run_free(&r);
}

/* `kiwi params --format csv` writes a parameter file that reads back to the
 * same model, bit for bit. */
static void params_round_trip(void **state) {
  (void)state;
  run r = kiwi("params --params tests/data/asymmetric.csv --format csv");
  assert_int_equal(r.status, 0);
  FILE *file = fopen(KIWI_TEST_TMP "/round.csv", "w");
  assert_non_null(file);
  fputs(r.out, file);
  fclose(file);
  run_free(&r);
  run a = kiwi("model --params tests/data/asymmetric.csv --format json");
  run b = kiwi("model --params '" KIWI_TEST_TMP "/round.csv' --format json");
  assert_int_equal(b.status, 0);
  assert_string_equal(a.out, b.out);
  run_free(&a);
  run_free(&b);
  r = kiwi("params --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"ke_2\": {\"value\": 0.021963382146681");
  run_free(&r);
  r = kiwi("params");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "Parameters of the built-in MOGI Ethon");
  run_free(&r);
}

/* A bad file: exit 2, a message naming file, line and parameter, no stdout. */
static void expect_bad_file(const char *content, size_t length,
                            const char *needle) {
  FILE *file = fopen(KIWI_TEST_TMP "/bad.csv", "wb");
  assert_non_null(file);
  fwrite(content, 1, length, file);
  fclose(file);
  const char *commands[2] = {"model", "params"};
  for (int k = 0; k < 2; ++k) {
    char args[512];
    snprintf(args, sizeof args, "%s --params '%s/bad.csv'", commands[k],
             KIWI_TEST_TMP);
    run r = kiwi(args);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.out, "");
    assert_message_has(r.err, "kiwi: ");
    assert_message_has(r.err, "/bad.csv");
    assert_message_has(r.err, needle);
    run_free(&r);
  }
}

static void bad_files_exit_2(void **state) {
  (void)state;
  char *good = slurp(KIWI_SOURCE_DIR "/params/ethon.csv");
  size_t length = strlen(good);
  char *text = malloc(length + 128 * 1024);
  assert_non_null(text);
  struct {
    const char *from, *to, *needle;
  } edits[] = {
      {"R_2,1.7,ohm,", "#", "R_2: required parameter is missing"},
      {"R_2,1.7,ohm,", "R_1,1.7,ohm,", "R_1: given twice (first on line"},
      {"R_2,1.7,ohm,", "R_4,1.7,ohm,", ":17: R_4: unknown parameter"},
      {"R_2,1.7,ohm,", "R_2,1.7,Ohm,", ":17: R_2: unit 'Ohm' not accepted"},
      {"R_2,1.7,ohm,", "R_2,,ohm,", ":17: R_2: empty value"},
      {"R_2,1.7,ohm,", "R_2,NaN,ohm,", ":17: R_2: value 'NaN' is not a"},
      {"R_2,1.7,ohm,", "R_2,inf,ohm,", ":17: R_2: value 'inf' is not a"},
      {"R_2,1.7,ohm,", "R_2,-1.7,ohm,", ":17: R_2: must be > 0 (got -1.7 ohm)"},
      {"R_2,1.7,ohm,", "R_2,0,ohm,", ":17: R_2: must be > 0 (got 0 ohm)"},
      {"beta,60,deg,", "beta,0,deg,", ":6: beta: must be > 0 and < 90 deg"},
      {"beta,60,deg,", "beta,90,deg,", ":6: beta: must be > 0 and < 90 deg"},
      {"name,value,unit,description", "", ":5: expected the header row"},
  };
  for (size_t k = 0; k < sizeof edits / sizeof edits[0]; ++k) {
    const char *at = strstr(good, edits[k].from);
    assert_non_null(at);
    size_t before = (size_t)(at - good);
    memcpy(text, good, before);
    strcpy(text + before, edits[k].to);
    strcat(text, at + strlen(edits[k].from));
    expect_bad_file(text, strlen(text), edits[k].needle);
  }
  expect_bad_file("", 0, "bad.csv: empty file");
  expect_bad_file("\x7f" "ELF\x02\x01\x01\0\0\0\0\0\0\0\0\0\x03\0>\0", 20,
                  "bad.csv:1: NUL byte in the line");
  /* a line longer than 64 KiB */
  memcpy(text, "name,value,unit,description\nl,0.294,m,", 39);
  memset(text + 39, 'x', 70000);
  text[39 + 70000] = '\n';
  expect_bad_file(text, 39 + 70001, "bad.csv:2: line longer than 65536 bytes");
  free(text);
  free(good);

  run r = kiwi("model --params /nonexistent/robot.csv");
  assert_int_equal(r.status, 2);
  assert_string_equal(r.out, "");
  assert_message_has(r.err, "kiwi: /nonexistent/robot.csv: cannot open");
  run_free(&r);
}

static void usage_errors_exit_2(void **state) {
  (void)state;
  struct {
    const char *args, *needle;
  } cases[] = {
      {"", "Usage: kiwi COMMAND"},
      {"fly", "kiwi: unknown command 'fly'"},
      {"model --format xml", "kiwi model: unsupported --format 'xml'"},
      {"model --params", "kiwi model: missing value after '--params'"},
      {"model --params a --params b", "option given twice: '--params'"},
      {"model --params=", "empty file name for '--params'"},
      {"model extra", "kiwi model: unexpected argument 'extra'"},
      {"model --speed 2", "kiwi model: unknown option '--speed'"},
      {"params --format text --format json", "option given twice: '--format'"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    run r = kiwi(cases[k].args);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.out, "");
    assert_message_has(r.err, cases[k].needle);
    run_free(&r);
  }
}

static void help_and_version(void **state) {
  (void)state;
  run r = kiwi("--help");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "Usage: kiwi COMMAND [OPTIONS]");
  assert_message_has(r.out, "model ");
  assert_message_has(r.out, "params ");
  run_free(&r);
  r = kiwi("model --help");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "Usage: kiwi model [--params FILE | --system FILE.json]");
  run_free(&r);
  r = kiwi("params -h");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "Usage: kiwi params");
  run_free(&r);
  r = kiwi("--version");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "kiwi (libkiwidrive) ");
  run_free(&r);
}

/* A numerical failure (valid parameters whose model overflows): exit 1. */
static void numeric_failure_exit_1(void **state) {
  (void)state;
  char *good = slurp(KIWI_SOURCE_DIR "/params/ethon.csv");
  char *at = strstr(good, "L_2,0.000201,H,");
  assert_non_null(at);
  FILE *file = fopen(KIWI_TEST_TMP "/tiny.csv", "w");
  assert_non_null(file);
  fwrite(good, 1, (size_t)(at - good), file);
  fputs("L_2,1e-310,H,", file);
  fputs(at + strlen("L_2,0.000201,H,"), file);
  fclose(file);
  free(good);
  run r = kiwi("model --params '" KIWI_TEST_TMP "/tiny.csv'");
  assert_int_equal(r.status, 1);
  assert_string_equal(r.out, "");
  assert_message_has(r.err, "overflows for these parameters");
  run_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(model_json_matches_octave),
      cmocka_unit_test(model_text_and_csv),
      cmocka_unit_test(params_round_trip),
      cmocka_unit_test(bad_files_exit_2),
      cmocka_unit_test(usage_errors_exit_2),
      cmocka_unit_test(help_and_version),
      cmocka_unit_test(numeric_failure_exit_1),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
