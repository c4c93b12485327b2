/*
 * `kiwi step`, `kiwi impulse` and `kiwi sim` against exact solutions: at
 * the samples t_k = k dt the response of a continuous system to inputs held
 * between the samples is the zero-order-hold sampled model's (x[k+1] =
 * e^(A dt) x[k] + ...), and to inputs linear between the samples the
 * first-order-hold one's; both come from the library's c2d and dlsim,
 * checked against Octave in test_sampling.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "test_util.h"
#include "kiwi/discrete_response.h"

enum { KIWI_N = 9, KIWI_M = 3, KIWI_P = 12 };

/* The Ethon's zoh or foh model sampled every dt seconds. */
static kiwi_lti *sampled_ethon(double dt, kiwi_c2d_method method) {
  kiwi_lti *sys = kiwi_test_model(NULL), *sampled = NULL;
  kiwi_c2d_options options = KIWI_C2D_OPTIONS_INIT;
  options.method = method;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_c2d(&sampled, sys, dt, &options, &err), KIWI_OK);
  kiwi_lti_free(sys);
  return sampled;
}

static void step_json_matches_exact(void **state) {
  (void)state;
  enum { STEPS = 101 };
  run r = kiwi("step --t-end 0.1 --dt 0.001 --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  static double t[STEPS + 1], y[KIWI_M * KIWI_P * STEPS + 1],
      exact[KIWI_M * KIWI_P * STEPS];
  assert_int_equal(json_numbers(r.out, "t", t, STEPS + 1), STEPS);
  assert_close(t[STEPS - 1], 0.1, 1e-15);
  assert_int_equal(json_numbers(r.out, "y", y, KIWI_M * KIWI_P * STEPS + 1),
                   KIWI_M * KIWI_P * STEPS);
  assert_message_has(r.out, "\"inputs\": [\"u_1\", \"u_2\", \"u_3\"]");
  assert_message_has(r.out, "\"outputs\": [\"phi_1\"");
  kiwi_lti *zoh = sampled_ethon(0.001, KIWI_C2D_ZOH);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_dstep(zoh, STEPS, exact, sizeof exact / sizeof *exact, &err),
      KIWI_OK);
  /* the default path is exact; a tolerance selects CVODE, and says so */
  assert_message_has(r.out, "\"solver\": \"exact\"");
  assert_true(kiwi_test_response_error(y, exact, KIWI_M, KIWI_P, STEPS) <
              1e-13);
  run_free(&r);
  r = kiwi("step --t-end 0.1 --dt 0.001 --rtol 1e-6 --format json");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"solver\": \"cvode\"");
  assert_int_equal(json_numbers(r.out, "y", y, KIWI_M * KIWI_P * STEPS + 1),
                   KIWI_M * KIWI_P * STEPS);
  double cvode = kiwi_test_response_error(y, exact, KIWI_M, KIWI_P, STEPS);
  assert_true(cvode > 1e-13 && cvode < 1e-4);
  kiwi_lti_free(zoh);
  run_free(&r);
}

/* Reads `input,t,outputs...` CSV rows into y[input][output][time]. */
static size_t read_response_csv(const char *text, double *y, size_t steps) {
  const char *line = strchr(text, '\n');
  assert_non_null(line);
  size_t rows = 0;
  for (++line; *line != '\0'; ++rows) {
    assert_true(line[0] == 'u' && line[1] == '_');
    size_t input = (size_t)(line[2] - '1');
    size_t k = rows % steps;
    assert_int_equal(input, rows / steps);
    char *end = NULL;
    const char *s = strchr(line, ',') + 1;
    strtod(s, &end); /* the time */
    for (size_t i = 0; i < KIWI_P; ++i) {
      assert_true(*end == ',');
      y[(input * KIWI_P + i) * steps + k] = strtod(end + 1, &end);
    }
    assert_true(*end == '\n');
    line = end + 1;
  }
  return rows;
}

static void impulse_csv_matches_exact(void **state) {
  (void)state;
  enum { STEPS = 51 };
  run r = kiwi("impulse --t-end 0.05 --dt 0.001");
  assert_int_equal(r.status, 0);
  assert_true(strncmp(r.out, "input,t,phi_1,phi_2,phi_3,dphi_1", 32) == 0);
  static double y[KIWI_M * KIWI_P * STEPS], exact[KIWI_M * KIWI_P * STEPS],
      zeros[STEPS * KIWI_M], out[STEPS * KIWI_P];
  assert_int_equal(read_response_csv(r.out, y, STEPS), KIWI_M * STEPS);
  /* the free response from x0 = B e_j: y[k] = C e^(A k dt) B e_j */
  kiwi_lti *zoh = sampled_ethon(0.001, KIWI_C2D_ZOH);
  kiwi_lti *sys = kiwi_test_model(NULL);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  kiwi_error err = KIWI_ERROR_INIT;
  for (size_t j = 0; j < KIWI_M; ++j) {
    double x0[KIWI_N];
    for (size_t i = 0; i < KIWI_N; ++i) {
      x0[i] = B[i * KIWI_M + j];
    }
    assert_int_equal(kiwi_lti_dlsim(zoh, x0, zeros, STEPS, out,
                                    sizeof out / sizeof *out, NULL, 0, &err),
                     KIWI_OK);
    for (size_t k = 0; k < STEPS; ++k) {
      for (size_t i = 0; i < KIWI_P; ++i) {
        exact[(j * KIWI_P + i) * STEPS + k] = out[k * KIWI_P + i];
      }
    }
  }
  assert_true(kiwi_test_response_error(y, exact, KIWI_M, KIWI_P, STEPS) < 1e-6);
  kiwi_lti_free(sys);
  kiwi_lti_free(zoh);
  run_free(&r);
}

/* A user's first-order system y' = -2 y + u: step 1/2 (1 - e^(-2t)); its
 * default horizon is 5 time constants (2.5 s) on 1001 samples. */
static void step_of_a_users_system(void **state) {
  (void)state;
  const char *path = scratch(
      "lag.json", "{\"A\": [[-2]], \"B\": [[1]], \"C\": [[1]], \"D\": [[0]]}");
  char args[1200];
  snprintf(args, sizeof args, "step --system '%s' --format json", path);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  static double t[1002], y[1002];
  assert_int_equal(json_numbers(r.out, "t", t, 1002), 1001);
  assert_int_equal(json_numbers(r.out, "y", y, 1002), 1001);
  assert_close(t[1000], 2.5, 1e-14);
  for (size_t k = 0; k < 1001; ++k) {
    assert_close(y[k], 0.5 * -expm1(-2.0 * t[k]), 1e-7);
  }
  run_free(&r);
  /* its impulse response: e^(-2t) */
  snprintf(args, sizeof args, "impulse --system '%s' --format json", path);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_int_equal(json_numbers(r.out, "t", t, 1002), 1001);
  assert_int_equal(json_numbers(r.out, "y", y, 1002), 1001);
  for (size_t k = 0; k < 1001; ++k) {
    assert_close(y[k], exp(-2.0 * t[k]), 1e-7);
  }
  run_free(&r);
  /* sampled: x[k+1] = x[k]/2 + u, y = x: step 2 (1 - 2^-k) on k ts */
  path = scratch("half.json", "{\"A\": [[0.5]], \"B\": [[1]], \"C\": [[1]], "
                              "\"D\": [[0]], \"ts\": 0.1}");
  snprintf(args, sizeof args, "step --system '%s' --t-end 1 --format json",
           path);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_int_equal(json_numbers(r.out, "t", t, 1002), 11);
  assert_int_equal(json_numbers(r.out, "y", y, 1002), 11);
  for (size_t k = 0; k < 11; ++k) {
    assert_close(t[k], 0.1 * (double)k, 1e-15);
    assert_close(y[k], 2.0 * (1.0 - ldexp(1.0, -(int)k)), 1e-15);
  }
  run_free(&r);
  snprintf(args, sizeof args, "step --system '%s' --dt 0.01", path);
  r = kiwi(args);
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "this one is sampled every 0.1 s");
  run_free(&r);
}

/* Reads `t,outputs...` CSV rows into y[output][time]; returns the rows. */
static size_t read_sim_csv(const char *text, double *t, double *y,
                           size_t capacity) {
  assert_true(strncmp(text, "t,phi_1,phi_2,phi_3,", 20) == 0);
  const char *line = strchr(text, '\n') + 1;
  size_t rows = 0;
  for (; *line != '\0'; ++rows) {
    assert_true(rows < capacity);
    char *end = NULL;
    t[rows] = strtod(line, &end);
    for (size_t i = 0; i < KIWI_P; ++i) {
      assert_true(*end == ',');
      y[i * capacity + rows] = strtod(end + 1, &end);
    }
    assert_true(*end == '\n');
    line = end + 1;
  }
  return rows;
}

/* A table of 40 rows every 5 ms, simulated to 0.3 s (held after 0.195 s)
 * and printed every 5 ms, against the sampled model driven by the same
 * samples. */
static void sim_table_matches_sampled_model(kiwi_c2d_method method,
                                            const char *hold) {
  enum { ROWS = 40, STEPS = 61 };
  const double dt = 0.005;
  static double u[STEPS * KIWI_M], t[STEPS], y[KIWI_P * STEPS],
      out[STEPS * KIWI_P], exact[KIWI_P * STEPS];
  char *table = malloc(ROWS * 128);
  assert_non_null(table);
  size_t length = (size_t)sprintf(table, "# a test drive\nt,u_1,u_2,u_3\n");
  for (size_t k = 0; k < STEPS; ++k) {
    size_t row = k < ROWS ? k : ROWS - 1;
    double s = (double)row * dt;
    u[k * KIWI_M + 0] = 12.0 * sin(40.0 * s);
    /* zero at t = 0: the foh model's state is x - Bd1 u, so from x(0) = 0
     * with u(0) = 0 both start at zero */
    u[k * KIWI_M + 1] = row == 0 ? 0.0 : (row / 8) % 2 == 0 ? 6.0 : -3.0;
    u[k * KIWI_M + 2] = row == 0 ? 0.0 : -5.0 + 100.0 * s;
    if (k < ROWS) {
      length +=
          (size_t)sprintf(table + length, "%.17g,%.17g,%.17g,%.17g\r\n", s,
                          u[k * KIWI_M], u[k * KIWI_M + 1], u[k * KIWI_M + 2]);
    }
  }
  const char *path = scratch("drive.csv", table);
  free(table);
  char args[1200];
  snprintf(args, sizeof args, "sim --input '%s' --hold %s --t-end 0.3 --dt %g",
           path, hold, dt);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_int_equal(read_sim_csv(r.out, t, y, STEPS), STEPS);
  assert_close(t[STEPS - 1], 0.3, 1e-15);
  kiwi_lti *sampled = sampled_ethon(dt, method);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_dlsim(sampled, NULL, u, STEPS, out,
                                  sizeof out / sizeof *out, NULL, 0, &err),
                   KIWI_OK);
  for (size_t k = 0; k < STEPS; ++k) {
    for (size_t i = 0; i < KIWI_P; ++i) {
      exact[i * STEPS + k] = out[k * KIWI_P + i];
    }
  }
  assert_true(kiwi_test_response_error(y, exact, 1, KIWI_P, STEPS) < 1e-6);
  kiwi_lti_free(sampled);
  run_free(&r);
}

static void sim_zoh_table(void **state) {
  (void)state;
  sim_table_matches_sampled_model(KIWI_C2D_ZOH, "zoh");
}

static void sim_linear_table(void **state) {
  (void)state;
  sim_table_matches_sampled_model(KIWI_C2D_FOH, "linear");
}

/* Without --dt the outputs come at the table's times, then at --t-end. */
static void sim_default_grid(void **state) {
  (void)state;
  const char *path = scratch("few.csv", "t,a,b,c\n0.5,1,0,-1\n0.75,2,2,2\n");
  char args[1200];
  snprintf(args, sizeof args, "sim --input '%s'", path);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  double t[4], y[KIWI_P * 4];
  assert_int_equal(read_sim_csv(r.out, t, y, 4), 2);
  assert_close(t[0], 0.5, 0);
  assert_close(t[1], 0.75, 0);
  assert_close(y[0], 0.0, 0); /* phi_1 from rest at the first time */
  /* u = (V, 0, -V) drives straight along xi: no v_eta, no omega */
  assert_true(y[9 * 4 + 1] > 1e-4);
  assert_true(fabs(y[10 * 4 + 1]) < 1e-12 && fabs(y[11 * 4 + 1]) < 1e-12);
  run_free(&r);
  snprintf(args, sizeof args, "sim --input '%s' --t-end 1", path);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_int_equal(read_sim_csv(r.out, t, y, 4), 3);
  assert_close(t[2], 1.0, 0);
  /* equal voltages from 0.75 s turn the robot on the spot */
  assert_true(fabs(y[11 * 4 + 2]) > 1e-3);
  run_free(&r);
}

/* --extended adds the pose: (V, 0, -V) goes straight along x. */
static void sim_extended_pose(void **state) {
  (void)state;
  const char *path = scratch("line.csv", "t,u_1,u_2,u_3\n0,12,0,-12\n");
  char args[1200];
  snprintf(args, sizeof args, "sim --input '%s' --extended --t-end 1 --dt 0.5",
           path);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, ",v_xi,v_eta,omega,x,y,phi_z\n");
  char *last = strrchr(r.out, '\n');
  while (last > r.out && last[-1] != '\n') {
    --last;
  }
  double row[16];
  char *end = last;
  for (size_t i = 0; i < 16; ++i) {
    row[i] = strtod(end + (i > 0), &end);
  }
  assert_close(row[0], 1.0, 0);
  assert_true(row[13] > 5e-3);                                 /* x, m */
  assert_true(fabs(row[14]) < 1e-12 && fabs(row[15]) < 1e-12); /* y, phi_z */
  run_free(&r);
  snprintf(args, sizeof args, "sim --input '%s' --saturation", path);
  r = kiwi(args);
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "saturation needs the parameter V_supply > 0");
  assert_string_equal(r.out, "");
  run_free(&r);
  snprintf(args, sizeof args,
           "sim --input '%s' --friction --system tests/data/none.json", path);
  r = kiwi(args);
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "the extended model is the Kiwi robot's");
  run_free(&r);
  snprintf(args, sizeof args, "sim --input '%s' --extended=1", path);
  r = kiwi(args);
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "takes no value: '--extended=1'");
  run_free(&r);
}

static void bad_tables_exit_2(void **state) {
  (void)state;
  static const struct {
    const char *text, *needle;
  } cases[] = {
      {"t,u_1,u_2\n0,1,2\n", "bad.csv:1: header has 3 columns; the system "
                             "needs 4"},
      {"time,u_1,u_2,u_3\n", "bad.csv:1: the header row starts with t"},
      {"t,u_1,u_2,u_3\n", "bad.csv:1: no data rows"},
      {"", "bad.csv:0: no data rows"},
      {"t,u_1,u_2,u_3\n0,1,2,3\n\n0.1,1,x,3\n",
       "bad.csv:4: column 3: not a finite number: 'x'"},
      {"t,u_1,u_2,u_3\n0,1,2,3\n0.1,1,2\n",
       "bad.csv:3: expected 4 columns (t and 3 inputs), got 3"},
      {"t,u_1,u_2,u_3\n0,1,2,3\n0.2,1,2,3\n0.1,1,2,3\n",
       "bad.csv:4: times must increase: t = 0.1 s is not after t = 0.2 s "
       "on line 3"},
      {"t,u_1,u_2,u_3\n0,1,2,3\n0,1,2,3\n", "bad.csv:3: times must increase"},
      {"t,u_1,u_2,u_3\n0,1,2,inf\n", "bad.csv:2: column 4: not a finite"},
      {"t,u_1,u_2,u_3\n0,1,2,\n", "bad.csv:2: column 4: not a finite "
                                  "number: ''"},
  };
  char args[1200];
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    const char *path = scratch("bad.csv", cases[k].text);
    snprintf(args, sizeof args, "sim --input '%s'", path);
    assert_exit_2(args, cases[k].needle);
  }
}

static void usage_errors_exit_2(void **state) {
  (void)state;
  const char *path = scratch("ok.csv", "t,u_1,u_2,u_3\n0.5,1,2,3\n1,0,0,0\n");
  char sim_before[1200], sim_cubic[1200];
  snprintf(sim_before, sizeof sim_before, "sim --input '%s' --t-end 0.1", path);
  snprintf(sim_cubic, sizeof sim_cubic, "sim --input '%s' --hold cubic", path);
  const cli_case bad[] = {
      {"sim", "kiwi sim: --input FILE.csv is required"},
      {"sim --input /nonexistent.csv", "/nonexistent.csv: cannot open"},
      {sim_cubic, "--hold is zoh or linear, not 'cubic'"},
      {sim_before, "--t-end 0.1 s is before the table's first time 0.5 s"},
      {"step --dt 0", "--dt needs a time > 0 in s, not '0'"},
      {"step --t-end -1", "--t-end needs a time > 0 in s, not '-1'"},
      {"impulse --rtol nan", "--rtol needs a tolerance > 0, not 'nan'"},
      {"impulse --atol x", "--atol needs a tolerance > 0, not 'x'"},
      {"step --dt 1 --t-end 0.5", "--dt 1 s is longer than --t-end 0.5 s"},
      {"step --dt 1e-9 --t-end 1", "more than 1e7 samples"},
      {"step --format text", "unsupported --format 'text'"},
      {"step --hold zoh", "kiwi step: unknown option '--hold'"},
      {"sim --format json --input x.csv", "unsupported --format 'json'"},
  };
  assert_cases_exit_2(bad, sizeof bad / sizeof bad[0]);
}

/* The last time printed by a CSV of `kiwi sim` / `kiwi step` (its first
 * column, or the second for step). */
static double last_time(const char *out, int column) {
  const char *line = out + strlen(out);
  while (line > out && line[-1] == '\n') {
    --line;
  }
  while (line > out && line[-1] != '\n') {
    --line;
  }
  if (column == 1) {
    line = strchr(line, ',') + 1;
  }
  return strtod(line, NULL);
}

/* A step on a decimal table time with outputs on a decimal grid: one ulp
 * apart (9 x 0.001 > 0.009), which is one event, for every way the
 * program integrates it. */
static void decimal_grids(void **state) {
  (void)state;
  const char *path = scratch("u.csv", "t,u_1,u_2,u_3\n0,0,0,0\n0.009,12,0,-12\n"
                                      "0.05,0,0,0\n");
  static const char *const ways[6] = {
      "sim --dt 0.001",
      "sim --dt 0.001 --hold linear",
      "sim --dt 0.0005",
      "sim --dt 0.001 --extended",
      "sim --dt 0.001 --t-end 0.05000000000000001",
      "plot --kind path --dt 0.001 --output '" KIWI_TEST_TMP "/path.png'"};
  for (int k = 0; k < 6; ++k) {
    char args[1200];
    snprintf(args, sizeof args, "%s --input '%s'", ways[k], path);
    run r = kiwi(args);
    if (r.status != 0) {
      print_error("kiwi %s: %s\n", args, r.err);
    }
    assert_int_equal(r.status, 0);
    run_free(&r);
  }
  /* one rule for the end of every grid: the last sample not after t_end,
   * and t_end itself when a whole number of steps */
  run r = kiwi("step --t-end 0.0025 --dt 0.001");
  assert_close(last_time(r.out, 1), 0.002, 0);
  run_free(&r);
  r = kiwi("impulse --t-end 0.0014 --dt 0.001");
  assert_close(last_time(r.out, 1), 0.001, 0);
  run_free(&r);
  r = kiwi("step --t-end 0.3 --dt 0.1");
  assert_true(last_time(r.out, 1) == 0.3);
  run_free(&r);
  char args[1200];
  snprintf(args, sizeof args, "sim --input '%s' --t-end 0.0025 --dt 0.001",
           path);
  r = kiwi(args);
  assert_close(last_time(r.out, 0), 0.002, 0);
  run_free(&r);
}

/* Tables read from standard input; tables that are not regular files, an
 * endless line, escape sequences and CRs in fields, all with their line
 * and quoted. */
static void table_sources_and_limits(void **state) {
  (void)state;
  run r = kiwi_fed("printf 't,u_1,u_2,u_3\\n0,1,0,0\\n'",
                   "sim --input - --t-end 0.002 --dt 0.001");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "0.002,");
  run_free(&r);
  (void)system("rm -f '" KIWI_TEST_TMP "/fifo' && mkfifo '" KIWI_TEST_TMP
               "/fifo'");
  assert_exit_2("sim --input '" KIWI_TEST_TMP "/fifo'",
                "fifo: not a regular file (a folder, a FIFO or a device)");
  assert_exit_2("sim --input tests", "tests: not a regular file");
  assert_exit_2("model --params '" KIWI_TEST_TMP "/fifo'",
                "not a regular file");
  const char *escapes =
      scratch("escapes.csv", "t,u_1,u_2,u_3\n0,\033[31m,0,0\n");
  char args[1200];
  snprintf(args, sizeof args, "sim --input '%s'", escapes);
  assert_exit_2(args, "escapes.csv:2: column 2: not a finite number: "
                      "'\\x1b[31m'");
  const char *cr = scratch("cr.csv", "t,u_1,u_2,u_3\n0,1,\r2,0\n");
  snprintf(args, sizeof args, "sim --input '%s'", cr);
  assert_exit_2(args, "cr.csv:2: column 3: not a finite number: '\\x0d2'");
  assert_exit_2("sim --input - --system -", "standard input can be one file");
  r = kiwi_fed("printf 't,u_1,u_2,u_3\\n0,'; head -c 1100000 /dev/zero | tr "
               "'\\000' 1",
               "sim --input -");
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "standard input:2: longer than 1048576 bytes");
  run_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(step_json_matches_exact),
      cmocka_unit_test(impulse_csv_matches_exact),
      cmocka_unit_test(step_of_a_users_system),
      cmocka_unit_test(sim_zoh_table),
      cmocka_unit_test(sim_linear_table),
      cmocka_unit_test(sim_default_grid),
      cmocka_unit_test(sim_extended_pose),
      cmocka_unit_test(bad_tables_exit_2),
      cmocka_unit_test(usage_errors_exit_2),
      cmocka_unit_test(decimal_grids),
      cmocka_unit_test(table_sources_and_limits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
