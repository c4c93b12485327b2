/*
 * `kiwi plot`: each kind writes a valid PNG (its signature and a plausible
 * size) or SVG, bad requests exit 2 with a clear message, a machine
 * without gnuplot gets told how to install it, and a picture that cannot
 * be written whole is not reported as written.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_run.h"
#include "test_util.h"
#include "needs_slicot.h"

/* The first bytes and the size of a file. */
static long file_head(const char *path, unsigned char *head, size_t count) {
  FILE *file = fopen(path, "rb");
  assert_non_null(file);
  assert_int_equal(fread(head, 1, count, file), count);
  fseek(file, 0, SEEK_END);
  long size = ftell(file);
  fclose(file);
  return size;
}

static void each_kind_writes_a_png(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static const char *const kinds[8] = {
      "--kind path --input docs/figures/drive.csv --t-end 8 --dt 0.05",
      "--kind step --inputs u_1 --outputs i_1,i_2,i_3",
      "--kind impulse --outputs dphi_1,dphi_2,dphi_3 --t-end 0.2",
      "--kind pzmap",
      "--kind bode --inputs u_1 --outputs dphi_1,dphi_2 --points 200",
      "--kind nyquist --inputs u_2 --outputs v_eta,omega",
      "--kind layout --params params/youbot-base.csv",
      "--kind layout"};
  static const unsigned char png[8] = {0x89, 'P',  'N',  'G',
                                       '\r', '\n', 0x1a, '\n'};
  for (int k = 0; k < 8; ++k) {
    char args[512];
    snprintf(args, sizeof args, "plot %s --output '%s/plot.png'", kinds[k],
             KIWI_TEST_TMP);
    remove(KIWI_TEST_TMP "/plot.png");
    run r = kiwi(args);
    if (r.status != 0) {
      print_error("kiwi %s: %d: %s\n", args, r.status, r.err);
      fail();
    }
    assert_message_has(r.err, "kiwi plot: wrote");
    run_free(&r);
    unsigned char head[8];
    long size = file_head(KIWI_TEST_TMP "/plot.png", head, 8);
    assert_memory_equal(head, png, 8);
    assert_true(size > 5000); /* axes, labels and lines, not an empty frame */
  }
}

/* --kind sigma (of a block) and --kind loop (a body law from kiwi body-law
 * against the Robotino's extended model) write pictures too, and show
 * what they draw. */
static void control_kinds(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run law = kiwi("body-law --design lqg --params params/robotino.csv "
                 "--format json");
  assert_int_equal(law.status, 0);
  static char law_path[1024], args[4096];
  snprintf(law_path, sizeof law_path, "%s", scratch("law.json", law.out));
  run_free(&law);
  const char *ref =
      scratch("ref.csv", "t,r_v_xi,r_v_eta,r_omega\n0,0.2,0,0\n0.3,0,0,1\n");
  snprintf(args, sizeof args,
           "plot --kind loop --controller %s --reference %s --t-end 0.6 "
           "--params params/robotino.csv --extended --saturation --friction "
           "--quantum 0.19 --quantised dphi_1,dphi_2,dphi_3 --output "
           "'%s/loop.svg'",
           law_path, ref, KIWI_TEST_TMP);
  remove(KIWI_TEST_TMP "/loop.svg");
  run r = kiwi(args);
  if (r.status != 0) {
    print_error("kiwi %s: %d: %s\n", args, r.status, r.err);
    fail();
  }
  run_free(&r);
  char *text = slurp(KIWI_TEST_TMP "/loop.svg");
  assert_non_null(strstr(text, "r_v_xi"));
  assert_non_null(strstr(text, "omega"));
  assert_non_null(strstr(text, "u_3"));
  assert_null(strstr(text, "dphi_1")); /* only outputs with a reference */
  free(text);
  r = kiwi("plot --kind sigma --outputs dphi_1,dphi_2,dphi_3 --output "
           "'" KIWI_TEST_TMP "/sigma.svg'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  text = slurp(KIWI_TEST_TMP "/sigma.svg");
  assert_non_null(strstr(text, "sigma_1 (largest)"));
  assert_non_null(strstr(text, "sigma_3 (smallest)"));
  assert_null(strstr(text, "sigma_4"));
  free(text);
}

/* --kind validate: a measured run against the fitted model. */
static void validate_kind(void **state) {
  (void)state;
  remove(KIWI_TEST_TMP "/validate.svg");
  run r = kiwi("plot --kind validate --data "
               "data/robotino2/green_gray_validation_data.csv --params "
               "params/robotino2-fitted.csv --output '" KIWI_TEST_TMP
               "/validate.svg'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  char *text = slurp(KIWI_TEST_TMP "/validate.svg");
  assert_non_null(strstr(text, "m1vel measured"));
  assert_non_null(strstr(text, "m3cur model"));
  assert_non_null(strstr(text, "green_gray_validation_data.csv against"));
  free(text);
}

/* The slip over the directions: a series per speed, and the black box of
 * kiwi ident drawn as kiwi validate --system measures it. */
static void slip_and_black_box_kinds(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  remove(KIWI_TEST_TMP "/slip.svg");
  run r = kiwi("plot --kind slip --params params/robotino.csv --data "
               "data/robotino2/driving/gray_exp00.csv,data/robotino2/driving/"
               "gray_exp18.csv,data/robotino2/driving/gray_exp72.csv "
               "--output '" KIWI_TEST_TMP "/slip.svg'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  char *text = slurp(KIWI_TEST_TMP "/slip.svg");
  assert_non_null(strstr(text, "0.10 m/s"));
  assert_non_null(strstr(text, "0.20 m/s"));
  assert_non_null(strstr(text, "against the direction of travel (3 runs)"));
  free(text);
  r = kiwi("ident --data data/robotino2/data_for_identification_with_integral"
           ".csv --out '" KIWI_TEST_TMP "/box.json'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  r = kiwi(
      "plot --kind validate --data "
      "data/robotino2/green_gray_validation_data.csv --system '" KIWI_TEST_TMP
      "/box.json' --output '" KIWI_TEST_TMP "/box.svg'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  text = slurp(KIWI_TEST_TMP "/box.svg");
  assert_non_null(strstr(text, "m1vel model"));
  free(text);
}

/* A sweep's metric as a heat map over its grid. */
static void sweep_kind(void **state) {
  (void)state;
  run r = kiwi("sweep examples/sweeps/gear_radius.json --out '" KIWI_TEST_TMP
               "/grid.csv'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  r = kiwi("plot --kind sweep --input '" KIWI_TEST_TMP
           "/grid.csv' --outputs n_2,r,step_settling --output '" KIWI_TEST_TMP
           "/grid.svg'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  char *text = slurp(KIWI_TEST_TMP "/grid.svg");
  assert_non_null(strstr(text, "step_settling over n_2 and r"));
  free(text);
  assert_exit_2("plot --kind sweep --output x.png --input '" KIWI_TEST_TMP
                "/grid.csv' --outputs n_2,r,nothing",
                "the sweep file has no column 'nothing'");
  assert_exit_2("plot --kind sweep --output x.png --input '" KIWI_TEST_TMP
                "/grid.csv' --outputs n_2,r",
                "--outputs X,Y,Z: three column names");
  assert_exit_2("plot --kind sweep --output x.png",
                "--kind sweep needs --input SWEEP.csv and --outputs X,Y,Z");
}

static void svg_too(void **state) {
  (void)state;
  run r = kiwi(
      "plot --kind step --outputs v_xi,v_eta,omega --output '" KIWI_TEST_TMP
      "/plot.svg'");
  assert_int_equal(r.status, 0);
  run_free(&r);
  char *text = slurp(KIWI_TEST_TMP "/plot.svg");
  assert_non_null(strstr(text, "<svg"));
  assert_non_null(strstr(text, "u_3 -> omega"));
  assert_non_null(strstr(text, "t (s)"));
  free(text);
  /* issue 23: a plot gets the mode the umask gives a new file (0644 under
   * 022), as the CSV and JSON outputs do, not mkstemp's 0600 */
  struct stat info;
  assert_int_equal(stat(KIWI_TEST_TMP "/plot.svg", &info), 0);
  mode_t mask = umask(0);
  umask(mask);
  assert_int_equal(info.st_mode & 0777, 0666 & ~mask);
}

static void bad_requests_exit_2(void **state) {
  (void)state;
  static const cli_case cases[] = {
      {"plot --output x.png", "kiwi plot: --kind K is required"},
      {"plot --kind layout --system docs/validation/black_box.json --output "
       "x.png",
       "--kind layout draws a robot: give --params, not --system"},
      {"plot --kind layout --params params/kiwi-unequal.csv --output x.png "
       "--params x",
       "option given twice"},
      {"plot --kind step", "--output FILE.png|FILE.svg is required"},
      {"plot --kind spectrum --output x.png",
       "--kind 'spectrum': the kinds are step, impulse, pzmap, bode, nyquist, "
       "sigma, path, loop, validate, slip, layout and sweep"},
      {"plot --kind path --output x.png", "--input FILE.csv is required"},
      {"plot --kind loop --output x.png", "--controller C.json is required"},
      {"plot --kind sigma --inputs u_7 --output x.png",
       "--inputs 'u_7': no input"},
      {"plot --kind path --system x.json --output x.png",
       "give --params, not --system"},
      {"plot --kind bode --w 1,x --output x.png", "--w: entry 2 is not a "
                                                  "frequency"},
      {"plot --kind step --output x.jpg", "--output x.jpg: the name must "
                                          "end in .png or .svg"},
      {"plot --kind step --outputs v_xi,speed --output x.png",
       "--outputs: no signal named 'speed'"},
      {"plot --kind step --inputs u_4 --output x.png",
       "--inputs: no signal named 'u_4'"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

/* Without gnuplot on PATH: exit 2 and how to install it. */
static void gnuplot_missing(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  char command[2048];
  snprintf(command, sizeof command,
           "PATH=/nonexistent '%s' plot --kind pzmap --output '%s/x.png' "
           "2>'%s/err'",
           KIWI_CLI, KIWI_TEST_TMP, KIWI_TEST_TMP);
  int raw = system(command);
  assert_true(WIFEXITED(raw));
  assert_int_equal(WEXITSTATUS(raw), 2);
  char *err = slurp(KIWI_TEST_TMP "/err");
  assert_message_has(err, "gnuplot is not installed (or not on PATH)");
  assert_message_has(err, "apt-get install gnuplot-nox");
  free(err);
}

/* 1 when `name` (a file name) is in the scratch folder: the target or a
 * temporary file beside it left behind. */
static int left_in_scratch(const char *prefix) {
  char command[1024];
  snprintf(command, sizeof command, "ls -a '%s' | grep -q '%s'", KIWI_TEST_TMP,
           prefix);
  int raw = system(command);
  return WIFEXITED(raw) && WEXITSTATUS(raw) == 0;
}

/* A disk that fills up: gnuplot runs with a file size limit (and the
 * signal it would get ignored, so that its writes just fail, as on a full
 * disk, and it exits 0). kiwi plot exits 1, says so, and leaves neither the
 * truncated picture nor a temporary file. */
static void full_disk_writes_nothing(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const char *targets[2] = {"full.png", "full.svg"};
  const char *limits[2] = {"20", "10"}; /* KiB, below either picture */
  for (int k = 0; k < 2; ++k) {
    char command[2048];
    snprintf(command, sizeof command,
             "cd '%s' && sh -c \"trap '' XFSZ; ulimit -f %s; exec '%s' plot "
             "--kind bode --output '%s/%s'\" >'%s/out' 2>'%s/err'",
             KIWI_SOURCE_DIR, limits[k], KIWI_CLI, KIWI_TEST_TMP, targets[k],
             KIWI_TEST_TMP, KIWI_TEST_TMP);
    int raw = system(command);
    assert_true(WIFEXITED(raw));
    assert_int_equal(WEXITSTATUS(raw), 1);
    char *err = slurp(KIWI_TEST_TMP "/err");
    assert_message_has(err, "could not write");
    assert_message_has(err, "whole (is the disk full?); nothing written");
    free(err);
    assert_false(left_in_scratch(targets[k]));
  }
}

/* A target that cannot be written is refused before gnuplot starts: exit
 * 2, stdout empty (gnuplot falls back to stdout when it cannot open a
 * file: 60 KB of PNG there before). */
static void unwritable_targets_exit_2(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  (void)system("mkdir -p '" KIWI_TEST_TMP "/folder.png'");
  static const cli_case cases[] = {
      {"plot --kind bode --output /nonexistent/x.png",
       "--output /nonexistent/x.png: the folder /nonexistent does not exist"},
      {"plot --kind bode --output README.md/x.png",
       "the folder README.md does not exist (or is not a folder)"},
      {"plot --kind bode --output '" KIWI_TEST_TMP "/folder.png'",
       "folder.png: is a folder, not a file"},
      {"plot --kind bode --output '" KIWI_TEST_TMP "/x.png/'",
       "the name must end in .png or .svg"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
  /* issue 23: a zero system has no singular value in dB (gnuplot failed
   * on a plot of NaN alone); said before gnuplot starts */
  static char zero[1200];
  snprintf(zero, sizeof zero,
           "plot --kind sigma --system %s --output '" KIWI_TEST_TMP
           "/zero.png'",
           scratch("zero.json", "{\"A\": [[-1]], \"B\": [[0]], \"C\": [[0]]}"));
  assert_exit_2(zero, "is 0 at every frequency (a zero system)");
  if (geteuid() != 0) { /* root writes anywhere */
    (void)system("mkdir -p '" KIWI_TEST_TMP
                 "/locked' && chmod 555 '" KIWI_TEST_TMP "/locked'");
    assert_exit_2("plot --kind bode --output '" KIWI_TEST_TMP "/locked/x.png'",
                  "cannot write in the folder");
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(each_kind_writes_a_png),
      cmocka_unit_test(svg_too),
      cmocka_unit_test(control_kinds),
      cmocka_unit_test(validate_kind),
      cmocka_unit_test(slip_and_black_box_kinds),
      cmocka_unit_test(sweep_kind),
      cmocka_unit_test(bad_requests_exit_2),
      cmocka_unit_test(gnuplot_missing),
      cmocka_unit_test(full_disk_writes_nothing),
      cmocka_unit_test(unwritable_targets_exit_2),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
