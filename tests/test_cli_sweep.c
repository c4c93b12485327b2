/*
 * `kiwi sweep`: the same file, byte for byte, on 1, 2 and 3 threads; a file
 * cut anywhere (as a kill leaves it) and --resume'd ends as the whole run;
 * a run killed with SIGKILL while it writes and resumed, the same; and the
 * bad requests with their messages and exit status 2.
 */
#define _POSIX_C_SOURCE 200809L

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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
           KIWI_SOURCE_DIR, CLI_LAUNCHER, KIWI_CLI, spec, path, path,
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

/* Issue 23, items 8 to 10: a second run on a file another run holds is
 * refused (the lock held here, as the first run would); --resume refuses
 * a file from another sweep with the same columns (another seed, another
 * parameter file with the same absolute draws) and a row of the wrong
 * shape; /dev/null is written, not synced (fsync's EINVAL had stopped the
 * run after its first checkpoint), and not resumed. */
static void foreign_and_shared_files(void **state) {
  (void)state;
  char spec[1024], seeded[1024], ethon[1024];
  snprintf(spec, sizeof spec, "%s", scratch("spec.json", kSpec));
  char *mine = sweep_file(spec, "mine.csv", "");
  char path[1024];
  snprintf(path, sizeof path, "%s/mine.csv", KIWI_TEST_TMP);
  /* another seed: the same header, other draws */
  char text[1024];
  snprintf(text, sizeof text, "%s", kSpec);
  char *seed = strstr(text, "\"seed\": 11");
  assert_non_null(seed);
  seed[9] = '2';
  snprintf(seeded, sizeof seeded, "%s", scratch("seeded.json", text));
  static char args[3000];
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  fwrite(mine, 1, strlen(mine) / 2, f);
  fclose(f);
  snprintf(args, sizeof args, "sweep %s --out %s --resume", seeded, path);
  assert_exit_2(args, "the file comes from another specification or seed");
  /* another parameter file, the uniform draws alone: the same draws */
  snprintf(ethon, sizeof ethon, "%s",
           scratch("ethon.json",
                   "{\"params\": \"params/ethon.csv\", \"samples\": 5,"
                   " \"vary\": {\"kt_1\": {\"uniform\": [0.045, 0.055]}},"
                   " \"metrics\": [\"dc_gain\"]}"));
  char *ethon_rows = sweep_file(ethon, "ethon.csv", "");
  const char *robotino = scratch(
      "robotino.json", "{\"params\": \"params/robotino.csv\", \"samples\": 5,"
                       " \"vary\": {\"kt_1\": {\"uniform\": [0.045, 0.055]}},"
                       " \"metrics\": [\"dc_gain\"]}");
  char robotino_path[1024];
  snprintf(robotino_path, sizeof robotino_path, "%s", robotino);
  snprintf(path, sizeof path, "%s/ethon.csv", KIWI_TEST_TMP);
  f = fopen(path, "wb");
  assert_non_null(f);
  fwrite(ethon_rows, 1, strlen(ethon_rows) - 10, f);
  fclose(f);
  snprintf(args, sizeof args, "sweep %s --out %s --resume", robotino_path,
           path);
  assert_exit_2(args, "the file comes from another parameter file");
  /* a row of the wrong shape */
  char header[512];
  const char *newline = strchr(mine, '\n');
  snprintf(header, sizeof header, "%.*s", (int)(newline - mine + 1), mine);
  snprintf(text, sizeof text, "%s0,ok,short row\n", header);
  snprintf(args, sizeof args, "sweep %s --out %s --resume", spec,
           scratch("short.csv", text));
  assert_exit_2(args, "is not what this sweep writes there");
  /* the lock */
  snprintf(path, sizeof path, "%s/mine.csv", KIWI_TEST_TMP);
  int fd = open(path, O_RDWR);
  assert_true(fd >= 0);
  struct flock lock;
  memset(&lock, 0, sizeof lock);
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  assert_int_equal(fcntl(fd, F_SETLK, &lock), 0);
  snprintf(args, sizeof args, "sweep %s --out %s", spec, path);
  assert_exit_2(args, "another kiwi sweep is writing this file");
  snprintf(args, sizeof args, "sweep %s --out %s --resume", spec, path);
  assert_exit_2(args, "another kiwi sweep is writing this file");
  close(fd);
  char *after = slurp(path); /* the refused runs left it alone */
  assert_non_null(after);
  assert_int_equal(strlen(after), strlen(mine) / 2);
  free(after);
  /* /dev/null: written to the end; nothing to resume from it */
  snprintf(args, sizeof args, "sweep %s --out /dev/null", spec);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  run_free(&r);
  snprintf(args, sizeof args, "sweep %s --out /dev/null --resume", spec);
  assert_exit_2(args, "/dev/null is not a regular file");
  (void)system("rm -f '" KIWI_TEST_TMP "/outfifo' && mkfifo '" KIWI_TEST_TMP
               "/outfifo'");
  snprintf(args, sizeof args, "sweep %s --out '%s/outfifo' --resume", spec,
           KIWI_TEST_TMP);
  assert_exit_2(args, "outfifo is not a regular file");
  free(ethon_rows);
  free(mine);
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
      {bad, ":2: vary.R_7: not a parameter of this robot"},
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
      cmocka_unit_test(foreign_and_shared_files),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
