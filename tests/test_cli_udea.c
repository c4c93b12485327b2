/*
 * `kiwi validate` on the udea-kiwi logs (data/udea-kiwi), a short real
 * case: the logs recognised (voltage-driven, speeds w1..w3, no currents,
 * a repeated time stamp dropped), the JSON keys of the contract, the
 * video's clock found and the path compared, the speeds' spikes taken
 * out by default (--despike), --output-csv's t,w1,w2,w3, and the bad
 * requests.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "test_util.h"

#define FITTED "--params params/udea-kiwi-fitted.csv"

static double json_value(const char *text, const char *key) {
  char needle[64];
  snprintf(needle, sizeof needle, "\"%s\": ", key);
  const char *at = strstr(text, needle);
  assert_non_null(at);
  return strtod(at + strlen(needle), NULL);
}

static void validate_with_the_video(void **state) {
  (void)state;
  run r = kiwi("validate --data data/udea-kiwi/exp2.txt --pose "
               "data/udea-kiwi/traj_vid_2.csv " FITTED " --format json");
  if (r.status != 0) {
    print_error("%s\n", r.err);
  }
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"name\": \"w1\"");
  assert_true(strstr(r.out, "m1cur") == NULL); /* no currents logged */
  double angle = json_value(r.out, "angle_pooled");
  double speed = json_value(r.out, "speed_pooled");
  double final_mm = json_value(r.out, "pose_final_mm");
  double rms_mm = json_value(r.out, "pose_rms_mm");
  double offset = json_value(r.out, "pose_offset_s");
  /* the numbers of docs/validation.md, part 2 (the shipped file on a run
   * it was fitted to: 15.27 %, 160 mm) */
  assert_close(angle, 0.1527, 0.005);
  assert_close(rms_mm, 160.0, 0.03);
  assert_true(speed > 0.5 && speed < 1.0); /* the speeds' noise */
  assert_true(final_mm > 0.0 && final_mm < 2000.0);
  assert_true(rms_mm > 0.0 && rms_mm < 2000.0);
  assert_true(fabs(offset) < 10.0);
  /* the speeds cleaned of spikes first, by default for these logs */
  assert_close(json_value(r.out, "speed_despike"), 3.0, 0.0);
  double spikes = json_value(r.out, "speed_spikes");
  assert_true(spikes > 10.0 && spikes < 0.1 * 3 * 1200);
  run_free(&r);
  r = kiwi("validate --data data/udea-kiwi/exp2.txt " FITTED
           " --despike 0 --format json");
  assert_int_equal(r.status, 0);
  assert_close(json_value(r.out, "speed_spikes"), 0.0, 0.0);
  assert_true(fabs(json_value(r.out, "angle_pooled") - angle) > 1e-3);
  run_free(&r);
  /* the offset given instead of found: the same path */
  char args[512];
  snprintf(args, sizeof args,
           "validate --data data/udea-kiwi/exp2.txt --pose "
           "data/udea-kiwi/traj_vid_2.csv " FITTED
           " --pose-offset %.17g --format json",
           offset);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_close(json_value(r.out, "pose_rms_mm"), rms_mm, 1e-3);
  run_free(&r);
  /* text */
  r = kiwi("validate --data data/udea-kiwi/exp2.txt --pose "
           "data/udea-kiwi/traj_vid_2.csv " FITTED);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "wheel angles (the speeds integrated)");
  assert_message_has(r.out, "path from the voltages against the video's");
  run_free(&r);
}

static void output_csv_and_repeated_stamps(void **state) {
  (void)state;
  char args[2048], path[1024];
  snprintf(path, sizeof path, "%s/sim.csv", KIWI_TEST_TMP);
  /* exp5.txt repeats the stamp 10.59 s: that row is dropped */
  snprintf(args, sizeof args,
           "validate --data data/udea-kiwi/exp5.txt " FITTED " --output-csv %s",
           path);
  run r = kiwi(args);
  if (r.status != 0) {
    print_error("%s\n", r.err);
  }
  assert_int_equal(r.status, 0);
  run_free(&r);
  char *csv = slurp(path);
  assert_non_null(csv);
  assert_true(strncmp(csv, "t,w1,w2,w3\n", 11) == 0);
  size_t lines = 0;
  for (const char *at = csv; *at != '\0'; ++at) {
    lines += *at == '\n';
  }
  assert_int_equal(lines, 1 + 1199); /* 1200 rows in the file, one dropped */
  free(csv);
  /* the lifted stage-1 run, by its wheel angles: 37 %, the floor's loss
   * (B, fitted on the driving runs) slowing the free wheels too
   * (docs/validation.md, section 14) */
  r = kiwi("validate --data data/udea-kiwi/stage1_1.txt@lifted=1 " FITTED
           " --format json");
  assert_int_equal(r.status, 0);
  double lifted = json_value(r.out, "angle_pooled");
  assert_true(lifted > 0.2 && lifted < 0.5);
  run_free(&r);
}

static void bad_requests(void **state) {
  (void)state;
  static const cli_case cases[] = {
      {"validate --data data/udea-kiwi/exp2.txt --pose nonesuch.csv " FITTED,
       "nonesuch.csv"},
      {"validate --data data/udea-kiwi/exp2.txt --pose "
       "data/udea-kiwi/exp2.txt " FITTED,
       "time_s"},
      {"validate --data data/udea-kiwi/exp2.txt,data/udea-kiwi/exp3.txt "
       "--pose data/udea-kiwi/traj_vid_2.csv " FITTED,
       "--pose: one --data FILE at a time"},
      {"validate --data data/udea-kiwi/exp2.txt --pose "
       "data/udea-kiwi/traj_vid_2.csv " FITTED " --max-offset 0",
       "--max-offset needs seconds in (0, 3600]"},
      {"validate --data data/udea-kiwi/exp2.txt --voltage-scale -1 " FITTED,
       "--voltage-scale needs volts per logged unit >= 0"},
      {"validate --data data/udea-kiwi/exp2.txt --despike -1 " FITTED,
       "--despike needs a threshold >= 0"},
      {"validate --data data/udea-kiwi/exp2.txt --voltages u1,u2,nope " FITTED
       " --speeds w1,w2,w3",
       "nope"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(validate_with_the_video),
      cmocka_unit_test(output_csv_and_repeated_stamps),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
