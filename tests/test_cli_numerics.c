/*
 * The numerical cases of tests/concern/test_numerics.c through the kiwi
 * program: what a user of `kiwi analyze`, `tf`, `zpk`, `c2d` and `d2c` sees,
 * with the JSON spelling of infinite DC gains and the exit statuses.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "test_util.h"
#include "needs_slicot.h"

/* `kiwi ARGS --system FILE` for a system given as JSON text. */
static run on_system(const char *args, const char *json) {
  const char *path = scratch("system.json", json);
  char line[1600];
  snprintf(line, sizeof line, "%s --system '%s'", args, path);
  return kiwi(line);
}

static void integrators_are_infinite(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  /* (0.5 s + 1) / s^2: "inf", with its sign; and the negative */
  run r = on_system("analyze --format json",
                    "{\"A\": [[0, 1], [0, 0]], \"B\": [[0], [1]], "
                    "\"C\": [[1, 0.5]]}");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"dc_gain\": [\n    [\"inf\"]\n  ]");
  run_free(&r);
  r = on_system("analyze --format json",
                "{\"A\": [[0, 1], [0, 0]], \"B\": [[0], [1]], "
                "\"C\": [[-1, -0.5]]}");
  assert_message_has(r.out, "\"dc_gain\": [\n    [\"-inf\"]\n  ]");
  run_free(&r);
  /* zoh of 1/s^3 at T = 1, through c2d and back into analyze */
  r = on_system("c2d --ts 1 --format json",
                "{\"A\": [[0, 1, 0], [0, 0, 1], [0, 0, 0]], "
                "\"B\": [[0], [0], [1]], \"C\": [[1, 0, 0]]}");
  assert_int_equal(r.status, 0);
  run a = on_system("analyze --format json", r.out);
  assert_message_has(a.out, "\"dc_gain\": [\n    [\"inf\"]\n  ]");
  run_free(&a);
  run_free(&r);
  /* the Ethon: each wheel angle from its own motor */
  r = kiwi("analyze --format json");
  assert_message_has(r.out, "[\"inf\", ");
  run_free(&r);
}

static void duplicated_system_rank(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = on_system("analyze --format json",
                    "{\"A\": [[1, -2, 0, 0], [3, -4, 0, 0], [0, 0, 1, -2], "
                    "[0, 0, 3, -4]], \"B\": [[5], [7], [5], [7]], "
                    "\"C\": [[6, 8, 6, 8]], \"D\": [[9]]}");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"ctrb_rank\": 2");
  assert_message_has(r.out, "\"obsv_rank\": 2");
  assert_message_has(r.out, "\"controllable\": false");
  run_free(&r);
}

static void static_gain_everywhere(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const char *gain = "{\"D\": [[3]]}";
  const char *commands[9] = {"model --format json",
                             "analyze",
                             "tf",
                             "zpk",
                             "bode --points 3",
                             "nyquist --points 3",
                             "c2d --ts 0.1",
                             "step --t-end 1",
                             "impulse --t-end 1"};
  for (int k = 0; k < 9; ++k) {
    run r = on_system(commands[k], gain);
    if (r.status != 0) {
      print_error("kiwi %s: %s\n", commands[k], r.err);
    }
    assert_int_equal(r.status, 0);
    run_free(&r);
  }
  run r = on_system("analyze --format json", gain);
  assert_message_has(r.out, "\"order\": 0");
  assert_message_has(r.out, "\"dc_gain\": [\n    [3]\n  ]");
  assert_message_has(r.out, "\"normal_rank\": 1");
  run_free(&r);
  r = on_system("tf --format json", gain);
  assert_message_has(r.out, "{\"num\": [3], \"den\": [1]}");
  run_free(&r);
  /* what model prints reads back */
  r = on_system("model --format json", gain);
  run back = on_system("model --format json", r.out);
  assert_int_equal(back.status, 0);
  assert_string_equal(back.out, r.out);
  run_free(&back);
  run_free(&r);
  r = on_system("step --t-end 1 --dt 0.5", gain);
  assert_message_has(r.out, "u1,1,3\n");
  run_free(&r);
}

/* The first entry of "dc_gain" in kiwi analyze's JSON (a finite one). */
static double first_dc_gain(const char *out) {
  double gain[1];
  assert_int_equal(json_numbers(out, "dc_gain", gain, 1), 1);
  return gain[0];
}

static void badly_scaled(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = on_system("tf --format json",
                    "{\"A\": [[-1e16]], \"B\": [[1]], \"C\": [[1]]}");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "{\"num\": [1], \"den\": [1, 10000000000000000]}");
  run_free(&r);
  r = on_system("analyze --format json",
                "{\"A\": [[-1e16]], \"B\": [[1]], \"C\": [[1]]}");
  assert_message_has(r.out, "\"zeros\": []");
  assert_message_has(r.out, "\"normal_rank\": 1");
  assert_close(first_dc_gain(r.out) * 1e16, 1.0, 1e-12);
  run_free(&r);
  r = on_system("zpk --format json",
                "{\"A\": [[-1]], \"B\": [[1e-20]], \"C\": [[1e-20]]}");
  const char *at = strstr(r.out, "\"gain\": ");
  assert_non_null(at);
  assert_close(strtod(at + strlen("\"gain\": "), NULL) * 1e40, 1.0, 1e-12);
  assert_message_has(r.out, "\"poles\": [[-1, 0]]");
  run_free(&r);
  r = on_system("analyze --format json",
                "{\"A\": [[-1e300]], \"B\": [[1e300]], \"C\": [[1]]}");
  assert_close(first_dc_gain(r.out), 1.0, 1e-12);
  run_free(&r);
  /* the DC gain is a double, the numerator is not */
  const char *huge = "{\"A\": [[1e308]], \"B\": [[1e308]], \"C\": [[1e308]]}";
  r = on_system("analyze --format json", huge);
  assert_int_equal(r.status, 0);
  assert_close(first_dc_gain(r.out) / 1e308, -1.0, 1e-12);
  run_free(&r);
  r = on_system("tf", huge);
  assert_int_equal(r.status, 1);
  assert_string_equal(r.out, "");
  assert_message_has(r.err, "not representable in double precision");
  run_free(&r);
  r = on_system("analyze",
                "{\"A\": [[0.5]], \"B\": [[1]], \"C\": [[1]], \"ts\": 1e-320}");
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "\"ts\": expected the sampling time in s");
  run_free(&r);
}

static void matched_gain_like_matlab(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  /* c2d(tf(11, [1 1 0]), 0.1, 'matched'): 0.052339 (z + 1) / ((z - 1)(z -
   * 0.9048)) in MATLAB's documentation */
  run r = on_system("c2d --ts 0.1 --method matched --format json",
                    "{\"A\": [[0, 1], [0, -1]], \"B\": [[0], [1]], "
                    "\"C\": [[11, 0]]}");
  assert_int_equal(r.status, 0);
  run z = on_system("zpk --format json", r.out);
  const char *at = strstr(z.out, "\"gain\": ");
  assert_non_null(at);
  double gain = strtod(at + strlen("\"gain\": "), NULL);
  assert_true(fabs(gain - 0.052339) <= 5e-7);
  run_free(&z);
  run_free(&r);
  /* a huge T ends */
  r = kiwi("c2d --method matched --ts 1e20 --format json");
  assert_int_equal(r.status, 0);
  run_free(&r);
}

static void d2c_command(void **state) {
  (void)state;
  run r = kiwi("c2d --ts 0.01 --method prewarp --prewarp 100 --format json");
  const char *path = scratch("prewarp.json", r.out);
  char args[1200];
  snprintf(args, sizeof args,
           "d2c --system '%s' --method prewarp --prewarp 100 --format json",
           path);
  run back = kiwi(args);
  assert_int_equal(back.status, 0);
  assert_json(back.out);
  assert_message_has(back.out, "\"ts\": 0");
  double A[81];
  assert_int_equal(json_numbers(back.out, "A", A, 81), 81);
  assert_close(A[3 * 9 + 3], -33.211059472532845, 1e-9); /* A(4,4), 1/s */
  run_free(&back);
  run_free(&r);
  const cli_case bad[] = {
      {"d2c", "kiwi_lti_d2c: the system is continuous already"},
      {"d2c --ts 0.1", "kiwi d2c: unknown option '--ts'"},
      {"d2c --method foh --system tests/data/none.json", "none.json"},
      {"d2c --method prewarp", "--method prewarp needs"},
  };
  assert_cases_exit_2(bad, sizeof bad / sizeof bad[0]);
  snprintf(args, sizeof args, "d2c --system '%s' --method foh", path);
  assert_exit_2(args, "only zoh, tustin and prewarp have an inverse");
}

/* The dense O(n^3) commands refuse more than 1000 states up front (a
 * 3000-state system took five minutes for bode --points 10); printing the
 * model has no such limit. */
static void size_limits(void **state) {
  (void)state;
  size_t n = 1001, size = 64 + n * (2 * n + 16); /* rows, B, C */
  char *json = malloc(size), *at = json;
  assert_non_null(json);
  at += sprintf(at, "{\"A\": [");
  for (size_t i = 0; i < n; ++i) {
    *at++ = i ? ',' : '[';
    if (i) {
      *at++ = '[';
    }
    for (size_t k = 0; k < n; ++k) {
      at += sprintf(at, k == 0 ? "%d" : ",%d", k == i ? -1 : 0);
    }
    *at++ = ']';
  }
  at += sprintf(at, "], \"B\": [");
  for (size_t i = 0; i < n; ++i) {
    at += sprintf(at, i ? ",[1]" : "[1]");
  }
  at += sprintf(at, "], \"C\": [[");
  for (size_t i = 0; i < n; ++i) {
    at += sprintf(at, i ? ",1" : "1");
  }
  sprintf(at, "]]}");
  const char *path = scratch("large.json", json);
  free(json);
  static const char *const heavy[6] = {
      "analyze", "bode", "tf", "step", "c2d --ts 0.1", "sim --input x.csv"};
  for (int k = 0; k < 6; ++k) {
    char args[1200];
    snprintf(args, sizeof args, "%s --system '%s'", heavy[k], path);
    assert_exit_2(args, "1001 states: this command does a dense O(n^3) "
                        "reduction and takes up to 1000 states");
  }
  char args[1200];
  snprintf(args, sizeof args, "model --system '%s' --format csv", path);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  run_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(integrators_are_infinite),
      cmocka_unit_test(duplicated_system_rank),
      cmocka_unit_test(static_gain_everywhere),
      cmocka_unit_test(badly_scaled),
      cmocka_unit_test(matched_gain_like_matlab),
      cmocka_unit_test(d2c_command),
      cmocka_unit_test(size_limits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
