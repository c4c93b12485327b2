/*
 * `kiwi codegen`: the generated C99 of the plant and of each body-velocity
 * law compiles warning-free (host cc, -std=c99 -Wall -Wextra -Wpedantic
 * -Werror; arm-none-eabi-gcc for a Cortex-M4F when installed), and its
 * NAME_step, compiled and run, gives the library's system bit for bit:
 * the test computes out = C x + D in, x = A x + B in from the library's
 * own matrices in the generated order. float stays near double. Bad
 * requests say what is wrong.
 */
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "kiwi/control_laws.h"
#include "test_util.h"
#include "needs_slicot.h"

enum { STEPS = 300 };

#define FLAGS "-std=c99 -Wall -Wextra -Wpedantic -Werror -O2"

/* in[j] at step k: every input moving, none large. */
static double input_at(size_t k, size_t j) {
  return sin(0.05 * (double)k + (double)j) * (j < 3 ? 0.2 : 1.0);
}

/* Generates PREFIX for `law` (and --float when single) into the scratch
 * folder, compiles it with a driver that prints every output of STEPS
 * steps, and returns the printed numbers (malloc'd, count in *count). */
static double *generated_run(const char *law, const char *prefix, int single,
                             const char *extra, size_t inputs, size_t outputs) {
  char dir[1024], args[2048];
  snprintf(dir, sizeof dir, "%s/gen", KIWI_TEST_TMP);
  snprintf(args, sizeof args,
           "codegen --law %s --ts 0.01 --out %s --prefix %s%s %s", law, dir,
           prefix, single ? " --float" : "", extra);
  run r = kiwi(args);
  if (r.status != 0) {
    print_error("kiwi %s: %s\n", args, r.err);
  }
  assert_int_equal(r.status, 0);
  run_free(&r);
  const char *type = single ? "float" : "double";
  char driver[4096];
  snprintf(driver, sizeof driver,
           "#include <math.h>\n#include <stdio.h>\n#include \"%s.h\"\n"
           "int main(void) {\n  %s_state s;\n  %s in[%zu], out[%zu];\n"
           "  size_t k, j;\n  %s_init(&s);\n"
           "  for (k = 0; k < %d; ++k) {\n"
           "    for (j = 0; j < %zu; ++j) {\n"
           "      in[j] = (%s)(sin(0.05 * (double)k + (double)j) * "
           "(j < 3 ? 0.2 : 1.0));\n    }\n"
           "    %s_step(&s, in, out);\n"
           "    for (j = 0; j < %zu; ++j) {\n"
           "      printf(\"%%.17g\\n\", (double)out[j]);\n    }\n  }\n"
           "  return 0;\n}\n",
           prefix, prefix, type, inputs, outputs, prefix, STEPS, inputs, type,
           prefix, outputs);
  char name[128];
  snprintf(name, sizeof name, "gen/%s_main.c", prefix);
  const char *main_path = scratch(name, driver);
  char command[16384];
  snprintf(command, sizeof command,
           "cc " FLAGS " -I%s -o %s/%s_run %s %s/%s.c -lm && %s/%s_run > "
           "%s/%s.out",
           dir, dir, prefix, main_path, dir, prefix, dir, prefix, dir, prefix);
  assert_int_equal(system(command), 0);
  char out_path[1200];
  snprintf(out_path, sizeof out_path, "%s/%s.out", dir, prefix);
  char *text = slurp(out_path);
  assert_non_null(text);
  double *values = malloc(STEPS * outputs * sizeof(double));
  assert_non_null(values);
  char *at = text;
  for (size_t k = 0; k < STEPS * outputs; ++k) {
    values[k] = strtod(at, &at);
  }
  free(text);
  return values;
}

/* The library's system stepped as the generated code does. */
static void reference_run(const kiwi_lti *sys, double *out) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  size_t p = kiwi_lti_output_count(sys);
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  double x[64] = {0}, next[64], in[64];
  for (size_t k = 0; k < STEPS; ++k) {
    for (size_t j = 0; j < m; ++j) {
      in[j] = input_at(k, j);
    }
    for (size_t i = 0; i < p; ++i) {
      double sum = 0.0;
      for (size_t j = 0; j < n; ++j) {
        sum += C[i * n + j] * x[j];
      }
      for (size_t j = 0; j < m; ++j) {
        sum += D[i * m + j] * in[j];
      }
      out[k * p + i] = sum;
    }
    for (size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (size_t j = 0; j < n; ++j) {
        sum += A[i * n + j] * x[j];
      }
      for (size_t j = 0; j < m; ++j) {
        sum += B[i * m + j] * in[j];
      }
      next[i] = sum;
    }
    memcpy(x, next, n * sizeof(double));
  }
}

/* The system of --law for the Ethon at 10 ms, as the CLI makes it. */
static kiwi_lti *library_system(const char *law) {
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  kiwi_lti *sys = NULL;
  if (strcmp(law, "plant") == 0) {
    kiwi_lti *model = NULL;
    assert_int_equal(kiwi_model_create(&model, p, NULL), KIWI_OK);
    assert_int_equal(kiwi_lti_c2d(&sys, model, 0.01, NULL, NULL), KIWI_OK);
    kiwi_lti_free(model);
  } else {
    kiwi_body_options o = KIWI_BODY_OPTIONS_INIT;
    o.design = strcmp(law, "pi") == 0    ? KIWI_BODY_PI
               : strcmp(law, "lqg") == 0 ? KIWI_BODY_LQG
                                         : KIWI_BODY_LQI;
    assert_int_equal(kiwi_body_law(&sys, p, 0.01, &o, NULL), KIWI_OK);
  }
  kiwi_params_free(p);
  return sys;
}

/* double: the generated step is the library's system, bit for bit; float:
 * within 1e-4 of the largest output over 300 steps. */
static void generated_steps_equal_the_library(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static const char *const laws[4] = {"plant", "pi", "lqi", "lqg"};
  for (int k = 0; k < 4; ++k) {
    kiwi_lti *sys = library_system(laws[k]);
    size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
    double *want = malloc(STEPS * p * sizeof(double));
    assert_non_null(want);
    reference_run(sys, want);
    char prefix[32];
    snprintf(prefix, sizeof prefix, "ethon_%s", laws[k]);
    double *got = generated_run(laws[k], prefix, 0, "", m, p);
    double largest = 0.0;
    for (size_t i = 0; i < STEPS * p; ++i) {
      if (got[i] != want[i]) {
        print_error("%s: output %zu of step %zu: %.17g, the library %.17g\n",
                    laws[k], i % p, i / p, got[i], want[i]);
        fail();
      }
      largest = fmax(largest, fabs(want[i]));
    }
    free(got);
    snprintf(prefix, sizeof prefix, "ethonf_%s", laws[k]);
    got = generated_run(laws[k], prefix, 1, "", m, p);
    for (size_t i = 0; i < STEPS * p; ++i) {
      if (!(fabs(got[i] - want[i]) <= 1e-4 * largest)) {
        print_error("%s float: output %zu of step %zu: %.9g, double %.9g\n",
                    laws[k], i % p, i / p, got[i], want[i]);
        fail();
      }
    }
    free(got);
    free(want);
    kiwi_lti_free(sys);
  }
}

/* --limit 3: the generated step clips the voltages and pulls the state
 * back exactly as kiwi_core_law_step does with W of kiwi_lti_antiwindup,
 * bit for bit, for each law; and the clipping happens. */
static void limited_laws_are_the_core_law(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static const char *const laws[3] = {"pi", "lqi", "lqg"};
  for (int k = 0; k < 3; ++k) {
    kiwi_lti *sys = library_system(laws[k]);
    size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
           p = kiwi_lti_output_count(sys);
    double W[64 * 3], lower[3] = {-3, -3, -3}, upper[3] = {3, 3, 3};
    assert_int_equal(
        kiwi_lti_antiwindup(sys, W, sizeof W / sizeof W[0], NULL, NULL),
        KIWI_OK);
    kiwi_core_law law;
    double memory[256];
    assert_int_equal(
        kiwi_core_law_init(
            &law, n, m, p, kiwi_lti_data(sys, KIWI_LTI_A),
            kiwi_lti_data(sys, KIWI_LTI_B), kiwi_lti_data(sys, KIWI_LTI_C),
            kiwi_lti_data(sys, KIWI_LTI_D), lower, upper, W, memory, 256, NULL),
        KIWI_CORE_OK);
    char prefix[32];
    snprintf(prefix, sizeof prefix, "limited_%s", laws[k]);
    double *got = generated_run(laws[k], prefix, 0, "--limit 3", m, p);
    for (size_t step = 0; step < STEPS; ++step) {
      double in[64], u[3];
      for (size_t j = 0; j < m; ++j) {
        in[j] = input_at(step, j);
      }
      kiwi_core_law_step(&law, in, u);
      for (size_t i = 0; i < p; ++i) {
        if (got[step * p + i] != u[i]) {
          print_error("%s --limit 3: output %zu of step %zu: %.17g, the "
                      "core %.17g\n",
                      laws[k], i, step, got[step * p + i], u[i]);
          fail();
        }
      }
    }
    assert_true(law.saturated > 0);
    free(got);
    kiwi_lti_free(sys);
  }
}

/* The header's sizes, its provenance comment, and a Cortex-M4F compile
 * with Debian's arm-none-eabi-gcc when it is installed. */
static void header_and_cross_compile(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  char dir[1024], args[2048];
  snprintf(dir, sizeof dir, "%s/gen", KIWI_TEST_TMP);
  snprintf(args, sizeof args,
           "codegen --law lqi --ts 0.001 --out %s --prefix arm_lqi --float",
           dir);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  run_free(&r);
  char path[1200];
  snprintf(path, sizeof path, "%s/arm_lqi.h", dir);
  char *h = slurp(path);
  assert_non_null(h);
  assert_message_has(h, "#define arm_lqi_STATES 3\n");
  assert_message_has(h, "#define arm_lqi_INPUTS 15\n");
  assert_message_has(h, "#define arm_lqi_OUTPUTS 3\n");
  assert_message_has(h, "the lqi body-velocity law");
  assert_message_has(h, "in[0]: r_v_xi (m/s)");
  assert_message_has(h, "void arm_lqi_step(arm_lqi_state *s, const float *in, "
                        "float *out);");
  free(h);
  if (system("command -v arm-none-eabi-gcc > /dev/null 2>&1") != 0) {
    print_message("arm-none-eabi-gcc not installed: no Cortex-M4F "
                  "compile\n");
    return;
  }
  /* every law and the plant, in both precisions, with and without
   * limits, for a Cortex-M4F */
  static const char *const laws[4] = {"plant", "pi", "lqi", "lqg"};
  for (int k = 0; k < 4; ++k) {
    for (int variant = 0; variant < 4; ++variant) {
      int single = variant & 1, limit = (variant & 2) && k > 0;
      if ((variant & 2) && k == 0) {
        continue; /* the plant takes no --limit */
      }
      snprintf(args, sizeof args,
               "codegen --law %s --ts 0.01 --out %s --prefix arm_%d_%d%s%s",
               laws[k], dir, k, variant, single ? " --float" : "",
               limit ? " --limit 12" : "");
      r = kiwi(args);
      assert_int_equal(r.status, 0);
      run_free(&r);
      char command[4096];
      snprintf(command, sizeof command,
               "arm-none-eabi-gcc -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 "
               "-mfloat-abi=hard -mthumb " FLAGS
               " -c %s/arm_%d_%d.c -o %s/arm.o",
               dir, k, variant, dir);
      if (system(command) != 0) {
        print_error("kiwi %s: the code does not compile for a Cortex-M4F\n",
                    args);
        fail();
      }
    }
  }
}

static void bad_requests(void **state) {
  (void)state;
  static const cli_case cases[] = {
      {"codegen --law lqi --ts 0.01 --out /tmp --prefix 9x",
       "--prefix '9x': a C identifier"},
      {"codegen --law lqi --ts 0.01 --out /tmp --prefix a-b", "a C identifier"},
      {"codegen --law mpc --ts 0.01 --out /tmp --prefix p",
       "--law is plant, pi, lqi or lqg"},
      {"codegen --law lqi --out /tmp --prefix p", "--ts"},
      {"codegen --law lqi --ts 0.01 --prefix p", "--out"},
      {"codegen --law lqi --ts 0.01 --out /tmp", "--prefix"},
      {"codegen --law lqi --ts 0 --out /tmp --prefix p",
       "--ts needs a sampling time > 0"},
      {"codegen --law lqi --ts 0.01 --out /tmp --prefix p --limit 0",
       "--limit needs a voltage > 0 in V"},
      {"codegen --law plant --ts 0.01 --out /tmp --prefix p --limit 12",
       "--limit clips a law's voltages: it needs --law pi, lqi or lqg"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
  char args[2048];
  const char *json = scratch("d.json", "{\"A\": [[0.5]], \"B\": [[1]], \"C\": "
                                       "[[1]], \"D\": [[0]], \"ts\": 0.1}");
  snprintf(args, sizeof args,
           "codegen --law lqi --ts 0.1 --out %s/gen --prefix q --system %s",
           KIWI_TEST_TMP, json);
  assert_exit_2(args, "designs from a robot's --params");
  snprintf(args, sizeof args,
           "codegen --law plant --ts 0.2 --out %s/gen --prefix q --system %s",
           KIWI_TEST_TMP, json);
  assert_exit_2(args, "sampled every 0.10000000000000001 s, not --ts 0.2");
  snprintf(args, sizeof args,
           "codegen --law plant --ts 0.1 --out %s --prefix q --system %s", json,
           json); /* the folder is a file */
  run r = kiwi(args);
  assert_int_equal(r.status, 1);
  assert_message_has(r.err, "cannot");
  run_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(generated_steps_equal_the_library),
      cmocka_unit_test(limited_laws_are_the_core_law),
      cmocka_unit_test(header_and_cross_compile),
      cmocka_unit_test(bad_requests),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
