/*
 * `kiwi live` as a user drives it: commands through a pipe while it runs.
 * The timings leave wide margins (commands 0.5 s apart, checks on which
 * side of a change a row falls, not on when), so a busy machine does not
 * make them fail.
 */
#include <stdlib.h>

#include "cli_run.h"
#include "test_util.h"

/* Parses the CSV rows of `kiwi live` into t and the 12 outputs. */
static size_t rows(const char *text, double *t, double (*y)[12],
                   size_t capacity) {
  const char *line = strchr(text, '\n');
  assert_non_null(line);
  size_t count = 0;
  for (++line; *line != '\0' && count < capacity; ++count) {
    char *end = NULL;
    t[count] = strtod(line, &end);
    for (size_t i = 0; i < 12; ++i) {
      assert_true(*end == ',');
      y[count][i] = strtod(end + 1, &end);
    }
    assert_true(*end == '\n');
    line = end + 1;
  }
  return count;
}

/* Straight along xi, then a bad line, then a turn on the spot: the course
 * changes, the run goes on through the bad lines, and quit ends it. */
static void changes_course(void **state) {
  (void)state;
  const double s = kiwi_slowdown();
  char producer[256], args[64];
  snprintf(producer, sizeof producer,
           "echo 'u 12 0 -12'; sleep %g; echo 'steer left'; echo 'u 1 x 3'; "
           "echo 'u 12 12 12'; sleep %g; echo quit",
           0.6 * s, 0.6 * s);
  snprintf(args, sizeof args, "live --rate 20 --t-end %g", 5.0 * s);
  run r = kiwi_fed(producer, args);
  assert_int_equal(r.status, 0);
  assert_true(strncmp(r.out, "t,phi_1,", 8) == 0);
  static double t[2000], y[2000][12];
  size_t count = rows(r.out, t, y, 2000);
  assert_true(count >= 5);
  assert_true(t[count - 1] < 4.0 * s); /* quit ended it, not --t-end */
  int straight = 0, turning = 0;
  for (size_t k = 0; k < count; ++k) {
    if (y[k][9] > 1e-3 && fabs(y[k][11]) < 1e-12) {
      ++straight; /* v_xi, no omega */
    }
    if (fabs(y[k][11]) > 1e-2 && fabs(y[k][9]) < 1e-3) {
      ++turning;
    }
    assert_true(k == 0 || t[k] >= t[k - 1]);
  }
  assert_true(straight > 0 && turning > 0);
  assert_message_has(r.err, "stdin line 2: unknown command 'steer'");
  assert_message_has(r.err, "stdin line 3: not a finite number: 'x'");
  run_free(&r);
}

/* A closed stdin: the run goes on to --t-end, which it lands on. */
static void survives_closed_stdin(void **state) {
  (void)state;
  run r = kiwi("live --rate 50 --speed 4 --t-end 0.4");
  assert_int_equal(r.status, 0);
  static double t[200], y[200][12];
  size_t count = rows(r.out, t, y, 200);
  assert_true(count >= 2);
  assert_close(t[count - 1], 0.4, 1e-12);
  assert_message_has(r.err, "standard input closed; running on");
  run_free(&r);
}

/* pause stops the simulated clock, reset goes back to rest at t = 0. */
static void pause_and_reset(void **state) {
  (void)state;
  const double s = kiwi_slowdown();
  char producer[256], args[64];
  snprintf(producer, sizeof producer,
           "echo 'u 6 6 6'; sleep %g; echo pause; sleep %g; echo reset; "
           "echo resume; sleep %g; echo quit",
           0.3 * s, 0.5 * s, 0.3 * s);
  snprintf(args, sizeof args, "live --rate 20 --t-end %g", 5.0 * s);
  run r = kiwi_fed(producer, args);
  assert_int_equal(r.status, 0);
  static double t[2000], y[2000][12];
  size_t count = rows(r.out, t, y, 2000);
  size_t repeats = 0, back = 0;
  for (size_t k = 1; k < count; ++k) {
    repeats += t[k] == t[k - 1] && t[k] > 0.0; /* paused */
    back += t[k] < t[k - 1];                   /* reset */
  }
  assert_true(repeats >= 2);
  assert_int_equal(back, 1);
  /* after the reset the inputs are zero: at rest */
  assert_true(y[count - 1][11] == 0.0 && y[count - 1][3] == 0.0);
  run_free(&r);
}

/* x sets the state: at rest with the wheels turned to 1, 2, 3 rad, the
 * rows after it show those angles; a short x line is reported. */
static void sets_the_state(void **state) {
  (void)state;
  const double s = kiwi_slowdown();
  char producer[256], args[64];
  snprintf(producer, sizeof producer,
           "echo 'x 1 2'; echo 'x 1 2 3 0 0 0 0 0 0'; sleep %g; echo quit",
           0.5 * s);
  snprintf(args, sizeof args, "live --rate 20 --t-end %g", 5.0 * s);
  run r = kiwi_fed(producer, args);
  assert_int_equal(r.status, 0);
  static double t[2000], y[2000][12];
  size_t count = rows(r.out, t, y, 2000);
  assert_true(count >= 2);
  assert_true(y[count - 1][0] == 1.0 && y[count - 1][1] == 2.0 &&
              y[count - 1][2] == 3.0 && y[count - 1][3] == 0.0);
  assert_message_has(r.err, "stdin line 1: kiwi_live_set_state: 2 values "
                            "for 9 states");
  run_free(&r);
}

/* An input the model cannot integrate (1e308 V) is reported with its line
 * and the run goes on from the state and input before it; NUL bytes,
 * escape sequences and endless lines are reported, quoted, with their
 * line numbers, which count newlines only. */
static void survives_bad_lines(void **state) {
  (void)state;
  const double s = kiwi_slowdown();
  char producer[512], args[64];
  snprintf(producer, sizeof producer,
           "echo 'u 1 0 0'; sleep %g; echo 'u 1e308 0 0'; sleep %g; "
           "printf 'u 1 0 0\\000garbage\\n'; printf 'go\\033[31m\\r\\n'; "
           "head -c 1100000 /dev/zero | tr '\\000' ' '; echo; "
           "echo 'u 2 0 0'; sleep %g; echo quit",
           0.3 * s, 0.3 * s, 0.3 * s);
  snprintf(args, sizeof args, "live --rate 20 --t-end %g", 5.0 * s);
  run r = kiwi_fed(producer, args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.err, "stdin line 2: the model cannot integrate this "
                            "input");
  assert_message_has(r.err, "back to the input before it");
  assert_message_has(r.err, "stdin line 3: a NUL byte (ignored)");
  assert_message_has(r.err, "stdin line 4: unknown command 'go\\x1b[31m'");
  assert_message_has(r.err, "stdin line 5: longer than 1048576 bytes");
  static double t[2000], y[2000][12];
  size_t count = rows(r.out, t, y, 2000);
  for (size_t k = 0; k < count; ++k) {
    for (size_t i = 0; i < 12; ++i) {
      assert_true(isfinite(y[k][i]));
    }
  }
  assert_true(y[count - 1][3] > 0.02); /* 2 V at the end: dphi_1 */
  run_free(&r);
}

/* More inputs than the three of the Kiwi model: 100, through --system. */
static void many_inputs(void **state) {
  (void)state;
  char json[4096] = "{\"A\": [[-1]], \"B\": [[", *at = json + strlen(json);
  for (int k = 0; k < 100; ++k) {
    at += sprintf(at, k ? ", 1" : "1");
  }
  strcpy(at, "]], \"C\": [[1]]}");
  const char *path = scratch("many.json", json);
  char producer[1024] = "printf 'u", args[1400];
  at = producer + strlen(producer);
  for (int k = 0; k < 100; ++k) {
    at += sprintf(at, " 1");
  }
  strcpy(at, "\\n'");
  snprintf(args, sizeof args,
           "live --system '%s' --rate 20 --speed 2 --t-end 0.6", path);
  run r = kiwi_fed(producer, args);
  assert_int_equal(r.status, 0);
  const char *last = strrchr(r.out, '\n');
  assert_non_null(last);
  while (last > r.out && last[-1] != '\n') {
    --last;
  }
  double t = 0.0, y = 0.0;
  assert_int_equal(sscanf(last, "%lf,%lf", &t, &y), 2);
  assert_close(t, 0.6, 1e-12);
  assert_true(y > 10.0); /* 100 (1 - e^-(t - t_u)) */
  run_free(&r);
}

static void usage_errors(void **state) {
  (void)state;
  static const cli_case bad[] = {
      {"live --rate 0", "--rate needs a rate in Hz, > 0 and <= 1000, not '0'"},
      {"live --speed -1", "--speed needs a factor from 1e-6 to 1e6, not '-1'"},
      {"live --speed 1e-300", "--speed needs a factor from 1e-6 to 1e6"},
      {"live --speed 1e7", "--speed needs a factor from 1e-6 to 1e6"},
      {"live --dt 0.1", "unknown option '--dt'"},
      {"live --input x.csv", "kiwi live: unknown option '--input'"},
      {"live --saturation", "saturation needs the parameter V_supply > 0"},
  };
  assert_cases_exit_2(bad, sizeof bad / sizeof bad[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(changes_course),
      cmocka_unit_test(survives_closed_stdin),
      cmocka_unit_test(pause_and_reset),
      cmocka_unit_test(sets_the_state),
      cmocka_unit_test(survives_bad_lines),
      cmocka_unit_test(many_inputs),
      cmocka_unit_test(usage_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
