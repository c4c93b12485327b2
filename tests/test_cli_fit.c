/*
 * `kiwi fit`, `kiwi validate` and `kiwi ident` on the shipped Robotino 2
 * runs: the JSON
 * keys the issue names, a fitted file that --params reads back, the
 * simulated series of --output-csv, and every bad request with its
 * message and exit status 2.
 */
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "test_util.h"
#include "needs_slicot.h"

#define RUN "data/robotino2/green_gray_validation_data.csv"
#define START "params/robotino2-start.csv"

/* The Robotino with a speed loop to start from. */
static const char *loop_params(void) {
  static char path[1024];
  char *base = slurp(KIWI_SOURCE_DIR "/params/robotino.csv");
  assert_non_null(base);
  size_t length = strlen(base);
  char *text = malloc(length + 256);
  memcpy(text, base, length);
  strcpy(text + length, "kp_speed,0.5,V*s/rad,start\nki_speed,0.4,V/rad,"
                        "start\nt_dead,0.11,s,start\nTc_1,0.1,N*m,start\n"
                        "Tc_2,0.1,N*m,start\nTc_3,0.1,N*m,start\n");
  snprintf(path, sizeof path, "%s", scratch("loop.csv", text));
  free(text);
  free(base);
  return path;
}

static void validate_run(void **state) {
  (void)state;
  const char *params = loop_params();
  static char args[2048];
  snprintf(args, sizeof args,
           "validate --data " RUN " --params %s --format json --output-csv "
           "%s/sim.csv",
           params, KIWI_TEST_TMP);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"name\": \"m1vel\", \"rms\": ");
  assert_message_has(r.out, "\"beyond_quantisation\": ");
  assert_message_has(r.out, "\"fit_percent\": ");
  run_free(&r);
  char *csv = slurp(KIWI_TEST_TMP "/sim.csv");
  assert_non_null(csv);
  assert_true(strncmp(csv, "t,m1vel,m2vel,m3vel,m1cur,m2cur,m3cur\n", 38) == 0);
  size_t lines = 0;
  for (const char *c = csv; *c != '\0'; ++c) {
    lines += *c == '\n';
  }
  assert_int_equal(lines, 662); /* the header and the run's 661 rows */
  free(csv);
}

static void fit_run(void **state) {
  (void)state;
  const char *params = loop_params();
  static char args[2048];
  snprintf(args, sizeof args,
           "fit --data " RUN " --params %s --free Tc_* --starts 1 --format "
           "json --out %s/fitted.csv",
           params, KIWI_TEST_TMP);
  run r = kiwi(args);
  if (r.status != 0) {
    print_error("%s\n", r.err);
  }
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"params\": {\n    \"Tc_*\": {\"value\": ");
  assert_message_has(r.out, "\"stderr\": ");
  assert_message_has(r.out, "\"cost\": ");
  assert_message_has(r.out, "\"iterations\": ");
  assert_message_has(r.out, "\"fit\": [");
  run_free(&r);
  r = kiwi("params --params " KIWI_TEST_TMP "/fitted.csv");
  assert_int_equal(r.status, 0); /* reads back */
  run_free(&r);
  char *fitted = slurp(KIWI_TEST_TMP "/fitted.csv");
  assert_message_has(fitted, "(wheel 3); fitted by kiwi fit: ");
  free(fitted);
}

/* The number after "key": in text. */
static double json_scalar(const char *text, const char *key) {
  char quoted[64];
  snprintf(quoted, sizeof quoted, "\"%s\": ", key);
  const char *at = strstr(text, quoted);
  assert_non_null(at);
  return strtod(at + strlen(quoted), NULL);
}

/* kiwi slip against tests/reference/slip_reference.py (NumPy, its own
 * kinematics): the no-slip and the camera's displacement of a driving
 * run, and the slip between them. */
static void slip_run(void **state) {
  (void)state;
  run r = kiwi("slip --params params/robotino.csv --data "
               "data/robotino2/driving/gray_exp18.csv --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_close(json_scalar(r.out, "wheel_distance"), 1.4018271501085338, 1e-12);
  assert_close(json_scalar(r.out, "camera_distance"), 1.0985269933175528,
               1e-12);
  assert_close(json_scalar(r.out, "slip"), 0.21636059536120311, 1e-12);
  assert_close(json_scalar(r.out, "heading_wheels_deg"), -4.6070930225184918,
               1e-10);
  assert_close(json_scalar(r.out, "direction_deg"), 90.0, 1e-6);
  run_free(&r);
  /* issue 23, item 15: distances that overflow are the strings "inf",
   * not a bare inf that no JSON reader takes */
  static char args[1200];
  snprintf(args, sizeof args, "slip --format json --data %s",
           scratch("huge.csv",
                   "a;b;c;d;e;f;g;h;i;j;k;l;m;n;o;p;q;r;s;t;u;v;w;x;y;\n"
                   "ms;m/s;m/s;rad/s;rad/s;rad/s;rad/s;ticks;ticks;ticks;"
                   "rad/s;rad/s;rad/s;A;A;A;A;A;A;pix;pix;deg;mm;mm;deg;\n"
                   "t;xsetspeed;ysetspeed;setvel;m1setvel;m2setvel;m3setvel;"
                   "m1pos;m2pos;m3pos;m1vel;m2vel;m3vel;m1cur;m2cur;m3cur;"
                   "xcur;ycur;rotcur;xpos;ypos;ang;dx;dy;dang;\n"
                   "0;0.1;0;0;-34;0;34;0;0;0;1e308;1e308;-1e308;0;0;0;0;0;0;"
                   "0;0;359;0;0;0;\n"
                   "100;0.1;0;0;-34;0;34;0;0;0;1e308;1e308;-1e308;0;0;0;0;0;"
                   "0;4e307;-4e307;359;0;0;0;\n"
                   "200;0.1;0;0;-34;0;34;0;0;0;1e308;1e308;-1e308;0;0;0;0;0;"
                   "0;1.5e308;-1.5e308;359;0;0;0;\n"));
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_non_null(strstr(r.out, "\"camera_distance\": \"inf\""));
  run_free(&r);
}

/* kiwi ident on the two identification runs: one model per motor, its
 * order where the singular values drop most; the system it writes reads
 * back into kiwi validate --system (speeds measured, currents not). */
static void ident_run(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static char args[2048];
  snprintf(args, sizeof args,
           "ident --data data/robotino2/data_for_identification_with_integral"
           ".csv,data/robotino2/data_for_identification_without_integral.csv"
           " --out %s/black_box.json --format json",
           KIWI_TEST_TMP);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  size_t first_order = 0;
  for (const char *c = r.out; (c = strstr(c, "{\"order\": 1, ")) != NULL; ++c) {
    ++first_order; /* every motor */
  }
  assert_int_equal(first_order, 3);
  double pooled = json_scalar(r.out, "speed_pooled");
  assert_true(pooled > 0.1 && pooled < 0.25);
  run_free(&r);
  snprintf(args, sizeof args,
           "validate --system %s/black_box.json --data " RUN " --format json",
           KIWI_TEST_TMP);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  double speed = json_scalar(r.out, "speed_pooled");
  assert_true(speed > 0.0 && speed < 0.2);
  assert_message_has(r.out, "\"current_pooled\": null");
  run_free(&r);
}

/* Issue 23, item 12: a FIFO given as a run or a sweep file is refused at
 * once by the eight commands that hung on it (the run layout's sniffing
 * and the sweep plot's reader opened it before the library's check). */
static void fifos_refused(void **state) {
  (void)state;
  (void)system("rm -f '" KIWI_TEST_TMP "/runfifo' && mkfifo '" KIWI_TEST_TMP
               "/runfifo'");
#define FIFO "'" KIWI_TEST_TMP "/runfifo'"
  const cli_case cases[] = {
      {"validate --data " FIFO, "runfifo: not a regular file"},
      {"fit --data " FIFO " --free kp_speed", "runfifo: not a regular file"},
      {"ident --data " FIFO, "runfifo: not a regular file"},
      {"slip --data " FIFO, "runfifo: not a regular file"},
      {"plot --kind validate --data " FIFO " --output " KIWI_TEST_TMP "/v.png",
       "runfifo: not a regular file"},
      {"plot --kind slip --data " FIFO " --output " KIWI_TEST_TMP "/s.png",
       "runfifo: not a regular file"},
      {"plot --kind sweep --input " FIFO
       " --outputs a,b,c --output " KIWI_TEST_TMP "/w.png",
       "runfifo: not a regular file"},
  };
#undef FIFO
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

static void bad_requests(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const cli_case cases[] = {
      {"fit --data " RUN, "--free NAME,.. is required"},
      {"fit --free kp_speed", "--data FILE[,FILE..] is required"},
      {"fit --free kp_speed --data " RUN "@ki_speed",
       "'@ki_speed' is not NAME=VALUE"},
      {"fit --free kp_speed --data /nonexistent.csv", "/nonexistent.csv"},
      {"fit --free kp_speed --starts 10 --data " RUN,
       "--starts needs a whole number from 1 to 9"},
      {"fit --free kp_speed --data " RUN " --time-unit min",
       "--time-unit is s, ms or us"},
      {"fit --free kp_speed --data " RUN " --speeds a,b",
       "--speeds needs one column name per motor"},
      {"fit --free kp_speed --data " RUN " --params params/robotino.csv",
       "free parameter 'kp_speed' starts at 0"},
      {"validate --data " RUN "," RUN " --output-csv /tmp/x.csv",
       "--output-csv: one --data FILE at a time"},
      {"slip --data data/robotino2/data_for_identification_with_integral.csv",
       "no column named 'xpos'"},
      {"slip --pixel 0 --data " RUN, "--pixel needs a length > 0"},
      {"validate --data " RUN " --params params/robotino.csv",
       "kp_speed and kff_speed are 0: a measured run needs the robot"},
      {"ident --data " RUN " --order 0", "--order needs a whole number from 1"},
      {"ident --data " RUN " --method arx", "--method is n4sid or moesp"},
      {"ident --data " RUN " --block-rows 1",
       "--block-rows needs a whole number from 2"},
      {"ident --data data/robotino2/data_for_identification_with_integral.csv"
       " --order 20 --block-rows 10",
       "order 20: must be below block_rows 10"},
      {"ident --data " RUN, "motor 2: its set-point is zero in every run"},
      {"ident --data tests/data/flat.csv",
       "motor 1: kiwi_subspace_identify: the data do not excite the system"},
      {"ident --data " RUN " --ts 0", "--ts needs a sampling time > 0"},
      {"ident --data tests/data/one_row.csv",
       "1 samples in all, the shortest experiment 1: too few for even 2 "
       "block rows"},
      {"fit --data " RUN "@nope=1 --free kp_speed --params " START,
       "fixed_names[0] 'nope' is not a parameter"},
      {"fit --data " RUN "@kp_speed=1 --free kp_speed --params " START,
       "run 1 fixes kp_speed, which is free"},
      {"validate --data " RUN " --system /nonexistent.json",
       "/nonexistent.json"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

/* kiwi validate of driving runs with the camera's pose: the path errors of
 * each run, a pixel twice as large moving them, the table of many runs;
 * a run without a camera has none (null). */
static void validate_pose(void **state) {
  (void)state;
  run r = kiwi("validate --data data/robotino2/driving/gray_exp18.csv "
               "--params " START " --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  double final_mm = json_scalar(r.out, "pose_final_mm");
  double rms_mm = json_scalar(r.out, "pose_rms_mm");
  assert_true(final_mm > 0.0 && final_mm < 2000.0);
  assert_true(rms_mm > 0.0 && rms_mm <= final_mm);
  run_free(&r);
  r = kiwi("validate --data data/robotino2/driving/gray_exp18.csv "
           "--params " START " --pixel 0.00368 --format json");
  assert_int_equal(r.status, 0);
  assert_true(json_scalar(r.out, "pose_final_mm") != final_mm);
  run_free(&r);
  r = kiwi("validate --data data/robotino2/driving/gray_exp18.csv "
           "--params " START);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "path from the set-points against the camera's: ");
  assert_message_has(r.out, " mm apart at the end, ");
  run_free(&r);
  r = kiwi("validate --data " RUN " --params " START " --format json");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"pose_final_mm\": null");
  run_free(&r);
  r = kiwi("validate --data 'data/robotino2/driving/gray_exp1[0-2].csv' "
           "--params " START " --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"pooled\": [\n    {\"group\": \"gray\", "
                            "\"speed\": 0.10000000000000001, \"runs\": 3");
  run_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(validate_run), cmocka_unit_test(validate_pose),
      cmocka_unit_test(fit_run),      cmocka_unit_test(slip_run),
      cmocka_unit_test(ident_run),    cmocka_unit_test(fifos_refused),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
