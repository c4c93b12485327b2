/*
 * `kiwi sweep`: the same file, byte for byte, on 1, 2 and 3 threads; a file
 * cut anywhere (as a kill leaves it) and --resume'd ends as the whole run;
 * a run killed with SIGKILL while it writes and resumed, the same; and the
 * bad requests with their messages and exit status 2.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_run.h"
#include "test_util.h"

static const char kSpec[] =
    "{\"params\": \"params/robotino.csv\", \"samples\": 60, \"seed\": 11,\n"
    " \"vary\": {\"R_1\": {\"normal_rel\": 0.05},\n"
    "          \"kt_1\": {\"uniform\": [0.045, 0.055]},\n"
    "          \"n_2\": {\"grid\": [0.0625, 0.03125]}},\n"
    " \"metrics\": [\"poles\", \"dc_gain\", \"step\"]}\n";

static char *sweep_file(const char *spec, const char *name, const char *extra) {
  static char args[2048];
  snprintf(args, sizeof args, "sweep %s --out %s/%s %s", spec, KIWI_TEST_TMP,
           name, extra);
  run r = kiwi(args);
  if (r.status != 0) {
    print_error("kiwi %s: %d\n%s\n", args, r.status, r.err);
  }
  assert_int_equal(r.status, 0);
  run_free(&r);
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", KIWI_TEST_TMP, name);
  char *text = slurp(path);
  assert_non_null(text);
  return text;
}

static void threads_give_one_file(void **state) {
  (void)state;
  char spec[1024];
  snprintf(spec, sizeof spec, "%s", scratch("spec.json", kSpec));
  char *one = sweep_file(spec, "t1.csv", "--threads 1");
  assert_true(strncmp(one,
                      "sample,status,R_1,kt_1,n_2,pole_slowest,pole_fastest,"
                      "damping_min,dc_gain,step_rise,",
                      80) == 0);
  size_t lines = 0;
  for (const char *c = one; *c != '\0'; ++c) {
    lines += *c == '\n';
  }
  assert_int_equal(lines, 121); /* the header and 2 x 60 samples */
  assert_non_null(strstr(one, "\n119,ok,"));
  for (int t = 2; t <= 3; ++t) {
    char name[16], extra[32];
    snprintf(name, sizeof name, "t%d.csv", t);
    snprintf(extra, sizeof extra, "--threads %d", t);
    char *other = sweep_file(spec, name, extra);
    assert_string_equal(other, one);
    free(other);
  }
  /* standard output gets the same */
  static char args[1100];
  snprintf(args, sizeof args, "sweep %s", spec);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_string_equal(r.out, one);
  run_free(&r);
  free(one);
}

/* A kill leaves the file cut anywhere after its last checkpoint: at every
 * such cut --resume ends with the whole run's file. */
static void resume_from_any_cut(void **state) {
  (void)state;
  char spec[1024];
  snprintf(spec, sizeof spec, "%s", scratch("spec.json", kSpec));
  char *whole = sweep_file(spec, "whole.csv", "");
  size_t length = strlen(whole);
  const size_t cuts[] = {0,          5,     200, length / 3, length / 2 + 7,
                         length - 1, length};
  for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; ++k) {
    char path[1024];
    snprintf(path, sizeof path, "%s/cut.csv", KIWI_TEST_TMP);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(whole, 1, cuts[k], f);
    fclose(f);
    char *resumed = sweep_file(spec, "cut.csv", "--resume --threads 2");
    if (strcmp(resumed, whole) != 0) {
      print_error("cut at %zu of %zu bytes: the resumed file differs\n",
                  cuts[k], length);
      fail();
    }
    free(resumed);
  }
  free(whole);
}

/* SIGKILL while it writes, then --resume: the uninterrupted file. */
static void killed_and_resumed(void **state) {
  (void)state;
  char spec[1024];
  snprintf(spec, sizeof spec, "%s",
           scratch("long.json",
                   "{\"params\": \"params/robotino.csv\", \"samples\": 8000,"
                   " \"vary\": {\"R_1\": {\"normal_rel\": 0.05}},"
                   " \"metrics\": [\"poles\"]}"));
  char *whole = sweep_file(spec, "long_whole.csv", "--threads 2");
  size_t length = strlen(whole);
  char path[1024];
  snprintf(path, sizeof path, "%s/long_killed.csv", KIWI_TEST_TMP);
  remove(path);
  char command[4096];
  /* started in the background; killed once a third of it is on disk */
  snprintf(command, sizeof command,
           "cd '%s' && { %s '%s' sweep '%s' --out '%s' --threads 2 & pid=$!; "
           "while [ \"$(stat -c %%s '%s' 2>/dev/null || echo 0)\" -lt %zu ] "
           "&& kill -0 $pid 2>/dev/null; do sleep 0.005; done; "
           "kill -9 $pid 2>/dev/null; wait $pid; } >/dev/null 2>&1",
           KIWI_SOURCE_DIR, KIWI_CLI_LAUNCHER, KIWI_CLI, spec, path, path,
           length / 3);
  (void)system(command);
  struct stat st;
  assert_int_equal(stat(path, &st), 0);
  if ((size_t)st.st_size >= length) {
    print_message("the run ended before the kill (%zu bytes): resuming a "
                  "finished file\n",
                  (size_t)st.st_size);
  }
  char *resumed = sweep_file(spec, "long_killed.csv", "--resume --threads 1");
  assert_true(strcmp(resumed, whole) == 0);
  free(resumed);
  free(whole);
}

static void bad_requests(void **state) {
  (void)state;
  static char bad[1100], other_args[2300], wrong[1100];
  snprintf(bad, sizeof bad, "sweep %s",
           scratch("bad.json", "{\"samples\": 2,\n \"vary\": "
                               "{\"R_7\": {\"grid\": [1]}}}"));
  snprintf(wrong, sizeof wrong, "%s", scratch("wrong.csv", "a,b\n0,ok\n"));
  snprintf(other_args, sizeof other_args, "sweep %s --out %s --resume",
           scratch("other.json", "{\"samples\": 3}"), wrong);
  const cli_case cases[] = {
      {"sweep", "SPEC.json is required"},
      {"sweep /nonexistent.json", "/nonexistent.json"},
      {bad, ":2: vary.R_7: not a parameter"},
      {"sweep x.json --threads 0", "--threads needs a whole number from 1"},
      {"sweep x.json --resume", "--resume needs --out FILE.csv"},
      {"sweep x.json y.json", "unexpected argument"},
      {other_args, "its header is not this sweep's"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(threads_give_one_file),
      cmocka_unit_test(resume_from_any_cut),
      cmocka_unit_test(killed_and_resumed),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
