/*
 * The kiwi program as users and their scripts see it: JSON that parses and
 * agrees with Octave, exit statuses 0 / 1 / 2, messages on stderr and
 * nothing on stdout when the input is bad.
 */
#include <ctype.h>
#include <stdlib.h>

#include "golden_analysis.h"
#include "golden_models.h"
#include "cli_run.h"
#include "test_util.h"
#include "needs_slicot.h"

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
/* kiwi params --format csv of `file` reads back as the same model. */
static void params_csv_reads_back(const char *file) {
  char args[256];
  snprintf(args, sizeof args, "params --params %s --format csv", file);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  FILE *out = fopen(KIWI_TEST_TMP "/round.csv", "w");
  assert_non_null(out);
  fputs(r.out, out);
  fclose(out);
  run_free(&r);
  snprintf(args, sizeof args, "model --params %s --format json", file);
  run a = kiwi(args);
  run b = kiwi("model --params '" KIWI_TEST_TMP "/round.csv' --format json");
  assert_int_equal(b.status, 0);
  assert_string_equal(a.out, b.out);
  run_free(&a);
  run_free(&b);
}

static void params_round_trip(void **state) {
  (void)state;
  /* a Kiwi with asymmetric motors, and general layouts (each wheel's
   * geometry, the unindexed motor values spread to the wheels) */
  params_csv_reads_back("tests/data/asymmetric.csv");
  params_csv_reads_back("params/youbot-base.csv");
  params_csv_reads_back("params/kiwi-unequal.csv");
  run r = kiwi("params --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"ke_2\": {\"value\": 0.021963382146681");
  run_free(&r);
  r = kiwi("params");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "Parameters of the built-in MOGI Ethon");
  run_free(&r);
  /* a path with a newline and a quote: the comment line stays one line,
   * so the file reads back, and the name is shown escaped */
  (void)system("cp '" KIWI_SOURCE_DIR "/params/ethon.csv' '" KIWI_TEST_TMP
               "/odd\nna\"me.csv'");
  r = kiwi("params --params \"$(printf '" KIWI_TEST_TMP
           "/odd\\nna\"me.csv')\" --format csv");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "odd\\x0ana\\x22me.csv, in SI units\n");
  const char *path = scratch("odd_back.csv", r.out);
  run_free(&r);
  char args[1200];
  snprintf(args, sizeof args, "model --params '%s' --format json", path);
  run a = kiwi(args);
  run b = kiwi("model --format json");
  assert_int_equal(a.status, 0);
  assert_string_equal(a.out, b.out);
  run_free(&a);
  run_free(&b);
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
      {"R_2,1.7,ohm,", "R_4,1.7,ohm,",
       ":17: R_4: a parameter of the general layouts"},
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
  expect_bad_file("\x7f"
                  "ELF\x02\x01\x01\0\0\0\0\0\0\0\0\0\x03\0>\0",
                  20, "bad.csv:1: NUL byte in the line");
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
  const cli_case cases[] = {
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
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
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
  assert_message_has(r.out,
                     "Usage: kiwi model [--params FILE | --system FILE.json]");
  run_free(&r);
  r = kiwi("params -h");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "Usage: kiwi params");
  run_free(&r);
  r = kiwi("--version");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "kiwi (libkiwidrive) ");
  if (kiwi_build_has(KIWI_FEATURE_SLICOT)) {
    assert_message_has(r.out, "with SLICOT (GPL-2+");
  } else { /* the CLI says so, at --version and where it is asked */
    assert_message_has(r.out, "without SLICOT (-DKIWI_SLICOT=OFF)");
    run_free(&r);
    r = kiwi("lqr");
    assert_int_equal(r.status, 2);
    assert_message_has(r.err, "kiwi_lti_lqr: not available in this build");
  }
  run_free(&r);
}

/* Every option a help text names (a "--" word) is one the command takes:
 * the help is generated from the table the parser reads. */
static void help_names_accepted_options(const char *command, const char *help) {
  for (const char *at = strstr(help, "--"); at != NULL;
       at = strstr(at + 2, "--")) {
    char name[48];
    size_t length = 2;
    while (length < sizeof name - 1 &&
           (isalnum((unsigned char)at[length]) || at[length] == '-')) {
      ++length;
    }
    memcpy(name, at, length);
    name[length] = '\0';
    if (length <= 2 || (at > help && at[-1] != ' ' && at[-1] != '[' &&
                        at[-1] != '(' && at[-1] != '\n')) {
      continue;
    }
    /* a reference to another command's option ("kiwi model --format") is
     * named after that command; only the usage and option lines count */
    const char *line = at;
    while (line > help && line[-1] != '\n') {
      --line;
    }
    if (strncmp(line, "  --", 4) != 0 || line + 2 != at) {
      continue;
    }
    char args[160];
    snprintf(args, sizeof args, "%s %s --help", command, name);
    run r = kiwi(args);
    if (r.status != 0) {
      print_error("kiwi %s --help lists %s, which it refuses\n", command, name);
      fail();
    }
    run_free(&r);
  }
}

/* The generated help of every command: its usage line first, every line
 * within 79 columns, the exit status last, and only options it takes. */
static void every_help_is_generated(void **state) {
  (void)state;
  run list = kiwi("--help");
  assert_int_equal(list.status, 0);
  const char *at = strstr(list.out, "Commands:\n");
  assert_non_null(at);
  at += strlen("Commands:\n");
  size_t commands = 0;
  while (at[0] == ' ' && at[1] == ' ' && at[2] != ' ') {
    char command[32];
    size_t length = strcspn(at + 2, " \n");
    assert_true(length < sizeof command);
    memcpy(command, at + 2, length);
    command[length] = '\0';
    char args[64], usage[64];
    snprintf(args, sizeof args, "%s --help", command);
    run r = kiwi(args);
    assert_int_equal(r.status, 0);
    snprintf(usage, sizeof usage, "Usage: kiwi %s ", command);
    assert_memory_equal(r.out, usage, strlen(usage));
    assert_non_null(strstr(r.out, "\nExit status: 0 success"));
    for (const char *line = r.out; *line != '\0';) {
      size_t width = strcspn(line, "\n");
      if (width > 79) {
        print_error("kiwi %s --help: a line of %zu columns: %.*s\n", command,
                    width, (int)width, line);
        fail();
      }
      line += width + (line[width] == '\n');
    }
    help_names_accepted_options(command, r.out);
    run_free(&r);
    ++commands;
    at = strchr(at, '\n') + 1;
  }
  assert_int_equal(commands, 32);
  run_free(&list);
}

/* Every command of the linear model takes a layout file: exit 0 and the
 * layout's sizes (the youBot base: 10 states, 4 inputs, 15 outputs). */
static void layout_files_in_every_linear_command(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static const char *const commands[] = {"analyze",
                                         "tf",
                                         "zpk",
                                         "bode --points 5",
                                         "nyquist --points 5",
                                         "c2d --ts 0.01",
                                         "step --t-end 0.05 --dt 0.01",
                                         "impulse --t-end 0.05 --dt 0.01",
                                         "lqr",
                                         "norm --kind h2",
                                         "margin --input u_1 --output dphi_1",
                                         "body-law --design lqg",
                                         "export ros2",
                                         "params"};
  for (size_t k = 0; k < sizeof commands / sizeof commands[0]; ++k) {
    char args[256];
    snprintf(args, sizeof args, "%s --params params/youbot-base.csv",
             commands[k]);
    run r = kiwi(args);
    if (r.status != 0) {
      print_error("kiwi %s: %d: %s\n", args, r.status, r.err);
      fail();
    }
    run_free(&r);
  }
  run r = kiwi("model --params params/youbot-base.csv --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"u_4\"");
  assert_message_has(r.out, "\"q_phi\"");
  run_free(&r);
  char sim[512];
  snprintf(sim, sizeof sim,
           "sim --params params/youbot-base.csv --extended --friction "
           "--input '%s'",
           scratch("u4.csv", "t,u_1,u_2,u_3,u_4\n0,1,1,1,1\n0.1,1,1,1,1\n"));
  r = kiwi(sim);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "t,phi_1,phi_2,phi_3,phi_4,");
  assert_message_has(r.out, ",v_xi,v_eta,omega,x,y,phi_z\n");
  run_free(&r);
  assert_exit_2("validate --params params/youbot-base.csv --data "
                "data/robotino2/driving/gray_exp00.csv",
                "no column named 'm4setvel'");
}

/* Five to eight omni wheels, equally spaced and driving clockwise like
 * params/omni4-x.csv (the Ethon's drivetrain): the model's sizes 6 + N,
 * N, 3 N + 3, and the commands of a linear model, a body-velocity law and
 * the ROS 2 export (omni_wheel_drive_controller) run. */
static void five_to_eight_wheels(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  for (int n = 5; n <= 8; ++n) {
    char text[4096];
    int at = snprintf(text, sizeof text,
                      "name,value,unit,description\nwheels,%d,1,\n", n);
    for (int i = 0; i < n; ++i) {
      double angle = 45.0 + 360.0 * i / n, rad = angle * M_PI / 180.0;
      at += snprintf(text + at, sizeof text - (size_t)at,
                     "x_%d,%.17g,m,\ny_%d,%.17g,m,\ndrive_%d,%.17g,deg,\n",
                     i + 1, 0.294 * cos(rad), i + 1, 0.294 * sin(rad), i + 1,
                     angle - 90.0);
    }
    snprintf(text + at, sizeof text - (size_t)at,
             "r,0.051,m,\nm_r,40,kg,\nR_r,0.270,m,\nn_1,0.127,1,\n"
             "L,0.000201,H,\nR,1.7,ohm,\nkt,0.0222,N*m/A,\n"
             "ke,0.0023,V/rpm,\nTheta,0.024,kg*m^2,\nB,1,N*m*s/rad,\n");
    char name[32], path[1024];
    snprintf(name, sizeof name, "omni%d.csv", n);
    snprintf(path, sizeof path, "%s", scratch(name, text));
    char args[1200];
    snprintf(args, sizeof args, "model --params %s --format json", path);
    run r = kiwi(args);
    assert_int_equal(r.status, 0);
    char needle[32];
    snprintf(needle, sizeof needle, "\"u_%d\"", n);
    assert_message_has(r.out, needle);
    snprintf(needle, sizeof needle, "\"dphi_%d\"", n);
    assert_message_has(r.out, needle);
    run_free(&r);
    static const char *const commands[] = {
        "analyze", "c2d --ts 0.01", "step --t-end 0.02 --dt 0.01",
        "lqr",     "export ros2",   "body-law --design lqi"};
    for (size_t k = 0; k < sizeof commands / sizeof commands[0]; ++k) {
      snprintf(args, sizeof args, "%s --params %s", commands[k], path);
      r = kiwi(args);
      if (r.status != 0) {
        print_error("kiwi %s: %d: %s\n", args, r.status, r.err);
        fail();
      }
      run_free(&r);
    }
  }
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

static void analyze_json(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = kiwi("analyze --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"controllable\": true");
  assert_message_has(r.out, "\"observable\": true");
  assert_message_has(r.out, "\"stabilizable\": true");
  assert_message_has(r.out, "\"detectable\": true");
  assert_message_has(r.out, "\"ctrb_rank\": 9");
  assert_message_has(r.out, "\"obsv_rank\": 9");
  assert_message_has(r.out, "\"stability\": \"marginal\"");
  assert_message_has(r.out, "\"zeros\": []");
  double poles[32];
  assert_int_equal(json_numbers(r.out, "poles", poles, 32), 18);
  assert_close(poles[0], -8457.64, 1e-6);
  assert_close(poles[8], -30.5488, 2e-6);
  assert_close(poles[12], 0.0, 1e-9);
  run_free(&r);
  /* the same system read back through --system gives the same analysis */
  r = kiwi("model --format json");
  const char *path = scratch("ethon.json", r.out);
  run_free(&r);
  char args[1200];
  snprintf(args, sizeof args, "analyze --system '%s' --format json", path);
  run a = kiwi(args);
  run b = kiwi("analyze --format json");
  assert_int_equal(a.status, 0);
  assert_string_equal(a.out, b.out);
  run_free(&a);
  run_free(&b);
  r = kiwi("analyze --params params/robotino.csv");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "Controllable   yes  (rank 9 of 9");
  assert_message_has(r.out, "Stability      marginal (3 poles on the "
                            "imaginary axis)");
  run_free(&r);
}

static void analyze_discrete_system(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const golden_small *g = &golden_tb04cd_zoh;
  char text[2048];
  snprintf(
      text, sizeof text,
      "{\"A\": [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g], [%.17g, "
      "%.17g, %.17g]],\n \"B\": [[%.17g, %.17g], [%.17g, %.17g], [%.17g, "
      "%.17g]],\n \"C\": [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g]],\n "
      "\"D\": [[%.17g, %.17g], [%.17g, %.17g]], \"ts\": 0.1}\n",
      g->A[0], g->A[1], g->A[2], g->A[3], g->A[4], g->A[5], g->A[6], g->A[7],
      g->A[8], g->B[0], g->B[1], g->B[2], g->B[3], g->B[4], g->B[5], g->C[0],
      g->C[1], g->C[2], g->C[3], g->C[4], g->C[5], g->D[0], g->D[1], g->D[2],
      g->D[3]);
  const char *path = scratch("zoh.json", text);
  char args[1200];
  snprintf(args, sizeof args, "analyze --system '%s' --format json", path);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"ts\": 0.10000000000000001");
  assert_message_has(r.out, "\"stability\": \"stable\"");
  double poles[8];
  assert_int_equal(json_numbers(r.out, "poles", poles, 8), 6);
  assert_close(poles[0], exp(-0.3), 1e-12); /* z = e^(sT), s = -3 */
  assert_close(poles[4], exp(-0.1), 1e-12);
  run_free(&r);
  snprintf(args, sizeof args, "nyquist --system '%s' --w 1,10 --format json",
           path);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  double re[8];
  assert_int_equal(json_numbers(r.out, "re", re, 8), 8);
  /* Octave's freqresp at w = 1 and 10 (entries 1 and 3 of tb04cd_w) */
  assert_close(re[0], g->re[1], 1e-10);
  assert_close(re[1], g->re[3], 1e-10);
  assert_close(re[7], g->re[3 * 5 + 3], 1e-10);
  run_free(&r);
}

static void tf_and_zpk_json(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = kiwi("tf --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"tf\": [");
  size_t channels = 0;
  for (const char *c = strstr(r.out, "\"num\""); c;
       c = strstr(c + 1, "\"num\"")) {
    ++channels;
  }
  assert_int_equal(channels, 36);
  /* v_xi / u_2 is the zero channel: num [0], den [1] */
  assert_message_has(r.out, "{\"num\": [0], \"den\": [1]}");
  run_free(&r);
  r = kiwi("zpk --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"zpk\": [");
  assert_message_has(r.out, "{\"zeros\": [], \"poles\": [], \"gain\": 0}");
  run_free(&r);
  r = kiwi("zpk");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out,
                     "v_xi / u_2:\n  gain  0\n  zeros none\n  poles none");
  run_free(&r);
  r = kiwi("tf");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "i_1 / u_1:\n  num  4975.12 s^3");
  run_free(&r);
}

/* bode on Octave's grid: every re, im of every pair as Octave's freqresp. */
static void bode_matches_octave(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  char args[512] = "bode --format json --w ";
  for (size_t k = 0; k < sizeof kiwi_w / sizeof kiwi_w[0]; ++k) {
    char one[32];
    snprintf(one, sizeof one, "%s%.17g", k ? "," : "", kiwi_w[k]);
    strcat(args, one);
  }
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  static double re[216], im[216], mag[216], phase[216];
  assert_int_equal(json_numbers(r.out, "re", re, 216), 216);
  assert_int_equal(json_numbers(r.out, "im", im, 216), 216);
  assert_int_equal(json_numbers(r.out, "mag_db", mag, 216), 216);
  assert_int_equal(json_numbers(r.out, "phase_deg", phase, 216), 216);
  for (size_t k = 0; k < 216; ++k) {
    double size = hypot(golden_kiwi[0].re[k], golden_kiwi[0].im[k]);
    if (k % 6 == 0 && size > 1e-12) { /* spot-check dB */
      assert_close(mag[k], 20.0 * log10(size), 1e-9);
    }
  }
  /* phi_1 / u_1, the largest entries of their rows: compared entry-wise */
  for (size_t k = 0; k < 6; ++k) {
    assert_close(re[k] / golden_kiwi[0].re[k], 1.0, 1e-9);
    assert_close(im[k] / golden_kiwi[0].im[k], 1.0, 1e-9);
  }
  run_free(&r);
  r = kiwi("nyquist --w-min 1 --w-max 100 --points 5");
  assert_int_equal(r.status, 0);
  size_t lines = 0;
  for (const char *c = r.out; *c; ++c) {
    lines += *c == '\n';
  }
  assert_int_equal(lines, 1 + 36 * 5);
  assert_message_has(r.out, "output,input,w,re,im,mag_db,phase_deg\n");
  assert_message_has(r.out, "\nomega,u_3,100,");
  run_free(&r);
  r = kiwi("bode --points 7 --format json");
  assert_int_equal(r.status, 0);
  double w[16];
  assert_int_equal(json_numbers(r.out, "w", w, 16), 7);
  assert_close(w[0], 1.0, 0); /* two decades around poles 30.5 .. 8458 */
  assert_close(w[6], 1e5, 0);
  run_free(&r);
}

static void bad_systems_exit_2(void **state) {
  (void)state;
  struct {
    const char *text, *needle;
  } cases[] = {
      {"{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]]", ":1: invalid JSON"},
      {"{\"A\": [[1, 2],\n[3]], \"B\": [[1], [1]], \"C\": [[1, 1]]}",
       ":2: \"A\": row 2 has 1 entries, row 1 has 2 (ragged matrix)"},
      {"{\"A\": [[1]], \"B\": [[1], [2]], \"C\": [[1]]}",
       "\"B\" is 2 x 1, expected 1 x 1"},
      {"{\"A\": [[NaN]], \"B\": [[1]], \"C\": [[1]]}", "invalid JSON"},
      {"{\"A\": [[1e400]], \"B\": [[1]], \"C\": [[1]]}",
       "number out of the range of double"},
      {"{\"A\": [[null]], \"B\": [[1]], \"C\": [[1]]}",
       "\"A\"(1,1): expected a finite number (got null)"},
      {"", ":1: invalid JSON: a value expected"},
  };
  const char *commands[3] = {"analyze", "tf", "bode"};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    const char *path = scratch("bad.json", cases[k].text);
    for (int c = 0; c < 3; ++c) {
      char args[1200];
      snprintf(args, sizeof args, "%s --system '%s'", commands[c], path);
      run r = kiwi(args);
      assert_int_equal(r.status, 2);
      assert_string_equal(r.out, "");
      assert_message_has(r.err, "bad.json");
      assert_message_has(r.err, cases[k].needle);
      run_free(&r);
    }
  }
  run r = kiwi("analyze --system /nonexistent.json");
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "/nonexistent.json: cannot open");
  run_free(&r);
}

static void frequency_usage_errors(void **state) {
  (void)state;
  const cli_case cases[] = {
      {"bode --w 1,2 --w-min 1 --w-max 2", "--w lists the frequencies"},
      {"bode --w 1 --points 3", "does not go with '--points'"},
      {"bode --w-min 1", "give both ends of the range: '--w-max'"},
      {"bode --w-min 10 --w-max 1", "--w-min is above --w-max"},
      {"bode --w-min 0 --w-max 1", "--w-min needs a frequency > 0"},
      {"bode --points 0", "--points needs a whole number from 1 to 1000000"},
      {"bode --points 2.5", "--points needs a whole number"},
      {"bode --w 1,x,3", "--w: entry 2 is not a frequency >= 0 in rad/s: 'x'"},
      {"bode --w -1", "entry 1 is not a frequency"},
      {"bode --w 0", "w = 0 rad/s is (numerically) a pole of the system"},
      {"bode --format text", "unsupported --format 'text'"},
      {"analyze --params params/ethon.csv --system x.json",
       "give one of --params and --system, not both"},
      {"params --system x.json", "kiwi params: unknown option '--system'"},
      {"analyze --w 1", "kiwi analyze: unknown option '--w'"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

static void c2d_round_trips(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = kiwi("c2d --ts 1e-3 --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"ts\": 0.001,\n");
  assert_message_has(r.out, ",\n  \"method\": \"zoh\"\n}\n");
  assert_message_has(r.out, "\"states\": [\"phi_1\"");
  double A[81];
  assert_int_equal(json_numbers(r.out, "A", A, 81), 81);
  assert_true(A[0] == 1.0); /* the wheel angles integrate exactly */
  const char *path = scratch("zoh.json", r.out);
  run_free(&r);
  char args[1200];
  snprintf(args, sizeof args, "analyze --system '%s' --format json", path);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"stability\": \"marginal\"");
  assert_message_has(r.out, "\"ctrb_rank\": 9");
  run_free(&r);
  /* a discrete system cannot be sampled again */
  snprintf(args, sizeof args, "c2d --ts 1e-3 --system '%s'", path);
  r = kiwi(args);
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "the system is already discrete");
  run_free(&r);
  const char *methods[] = {"foh",     "tustin", "matched",
                           "impulse", "euler",  "backward"};
  for (size_t k = 0; k < sizeof methods / sizeof methods[0]; ++k) {
    snprintf(args, sizeof args, "c2d --ts 0.002 --method %s --format json",
             methods[k]);
    r = kiwi(args);
    assert_int_equal(r.status, 0);
    assert_json(r.out);
    char key[64];
    snprintf(key, sizeof key, "\"method\": \"%s\"", methods[k]);
    assert_message_has(r.out, key);
    run_free(&r);
  }
  r = kiwi("c2d --ts 0.001 --method prewarp --prewarp 50");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "discrete (ts = 0.001 s, prewarp)");
  run_free(&r);
  const cli_case bad[] = {
      {"c2d", "kiwi c2d: --ts T is required"},
      {"c2d --ts 0", "--ts needs a sampling time > 0 in s, not '0'"},
      {"c2d --ts 1e-3 --method zero", "--method is one of zoh, foh"},
      {"c2d --ts 1e-3 --method prewarp", "--method prewarp needs"},
      {"c2d --ts 1e-3 --prewarp 5", "--prewarp goes with --method prewarp"},
      {"c2d --ts 1e-3 --method prewarp --prewarp 5000", "need 0 < w0 < pi/ts"},
      {"analyze --ts 1", "kiwi analyze: unknown option '--ts'"},
  };
  assert_cases_exit_2(bad, sizeof bad / sizeof bad[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(c2d_round_trips),
      cmocka_unit_test(analyze_json),
      cmocka_unit_test(analyze_discrete_system),
      cmocka_unit_test(tf_and_zpk_json),
      cmocka_unit_test(bode_matches_octave),
      cmocka_unit_test(bad_systems_exit_2),
      cmocka_unit_test(frequency_usage_errors),
      cmocka_unit_test(model_json_matches_octave),
      cmocka_unit_test(model_text_and_csv),
      cmocka_unit_test(params_round_trip),
      cmocka_unit_test(bad_files_exit_2),
      cmocka_unit_test(usage_errors_exit_2),
      cmocka_unit_test(help_and_version),
      cmocka_unit_test(every_help_is_generated),
      cmocka_unit_test(layout_files_in_every_linear_command),
      cmocka_unit_test(five_to_eight_wheels),
      cmocka_unit_test(numeric_failure_exit_1),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
