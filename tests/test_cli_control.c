/*
 * The control commands as users run them: kiwi lqr, kalman, place,
 * margin, norm, feedback and loop, their JSON against the library's own
 * numbers (and the peers' where test_design.c holds them), and every usage
 * error with exit 2.
 */
#include <stdlib.h>

#include "cli_run.h"
#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

/* kiwi lqr on the built-in Ethon equals kiwi_lti_lqr (Q = I, R = I); a
 * weights file with a cross term; the discrete LQR of a sampled system. */
static void lqr_command(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = kiwi("lqr --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  double K[27], poles[18];
  assert_int_equal(json_numbers(r.out, "K", K, 27), 27);
  assert_int_equal(json_numbers(r.out, "poles", poles, 18), 18);
  kiwi_lti *sys = kiwi_test_model(NULL);
  double Q[81] = {0}, R[9] = {0}, Kl[27];
  for (int k = 0; k < 9; ++k) {
    Q[k * 10] = 1.0;
  }
  for (int k = 0; k < 3; ++k) {
    R[k * 4] = 1.0;
  }
  assert_int_equal(
      kiwi_lti_lqr(sys, Q, R, NULL, Kl, 27, NULL, 0, NULL, 0, NULL, NULL),
      KIWI_OK);
  assert_array_close(K, Kl, 27, 1e-15);
  assert_message_has(r.out, "\"residual\": ");
  run_free(&r);
  /* scratch() reuses its buffer: copies of the paths */
  static char weights[1024], plant[1024], args[4096];
  snprintf(weights, sizeof weights, "%s",
           scratch("w.json", "{\"Q\": [[4, 1], [1, 2]], \"R\": [[1]], "
                             "\"N\": [[0.5], [0.25]]}"));
  snprintf(plant, sizeof plant, "%s",
           scratch("p2.json", "{\"A\": [[0, 1], [-2, -3]], \"B\": [[0], "
                              "[1]], \"C\": [[1, -1]]}"));
  snprintf(args, sizeof args, "lqr --system %s --weights %s --format json",
           plant, weights);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  double K2[2];
  assert_int_equal(json_numbers(r.out, "K", K2, 2), 2);
  kiwi_lti *p2 = NULL;
  assert_int_equal(kiwi_lti_load_json(&p2, plant, NULL), KIWI_OK);
  const double Qw[4] = {4, 1, 1, 2}, Rw = 1, Nw[2] = {0.5, 0.25};
  double K2l[2];
  assert_int_equal(
      kiwi_lti_lqr(p2, Qw, &Rw, Nw, K2l, 2, NULL, 0, NULL, 0, NULL, NULL),
      KIWI_OK);
  assert_array_close(K2, K2l, 2, 1e-15);
  run_free(&r);
  kiwi_lti_free(p2);
  kiwi_lti_free(sys);
}

static void kalman_place_margin_norm(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  run r = kiwi("kalman --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"form\": \"predictor\"");
  double L[108];
  assert_int_equal(json_numbers(r.out, "L", L, 108), 108);
  run_free(&r);
  r = kiwi("place --poles -5,-6,-7,-40,-45,-50,-8000,-8500,-9000 "
           "--format json");
  assert_int_equal(r.status, 0);
  double poles[18];
  assert_int_equal(json_numbers(r.out, "poles", poles, 18), 18);
  assert_close(poles[0], -9000.0, 1e-6);
  run_free(&r);
  /* issue 23: a margin without a crossing says so in the text, not "inf
   * dB at nan rad/s"; 1 / (1 + s) has none (python-control) */
  static char lag[1200];
  snprintf(lag, sizeof lag, "margin --system %s",
           scratch("lag.json", "{\"A\": [[-1]], \"B\": [[1]], \"C\": [[1]]}"));
  r = kiwi(lag);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "gain margin   infinite (no phase crossover)");
  assert_message_has(r.out, "phase margin  infinite (no gain crossover)");
  assert_true(strstr(r.out, "nan") == NULL);
  run_free(&r);
  /* Octave's BIST loop 24 / ((s + 1)(s + 2)(s + 3)) */
  static char octave[1024];
  snprintf(octave, sizeof octave, "%s",
           scratch("o.json", "{\"A\": [[0, 1, 0], [0, 0, 1], [-6, -11, -6]], "
                             "\"B\": [[0], [0], [1]], \"C\": [[24, 0, 0]]}"));
  static char args[4096];
  snprintf(args, sizeof args, "margin --system %s --format json", octave);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  assert_message_has(r.out, "\"gain_margin_db\": 7.9588");
  assert_message_has(r.out, "\"phase_margin_deg\": 35.42541998");
  assert_message_has(r.out, "\"w_gain\": 3.31662479");
  run_free(&r);
  r = kiwi("margin --input u_1 --output dphi_1 --format json");
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"gain_margin_db\": null"); /* no crossing */
  run_free(&r);
  snprintf(args, sizeof args, "norm --system %s --format json", octave);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"hinf\": 4,"); /* G(0) = 24 / 6 */
  run_free(&r);
  snprintf(args, sizeof args, "norm --kind h2 --system %s --format json",
           octave);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, "\"h2\": ");
  run_free(&r);
  r = kiwi("norm --format json");
  assert_message_has(r.out, "\"hinf\": \"inf\""); /* integrators */
  run_free(&r);
}

/* kiwi feedback closes the loop the library closes; kiwi loop runs the
 * Ethon's LQI body law against the model and tracks the reference. */
static void feedback_and_loop(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static char args[4096], plant[1024], gain[1024];
  snprintf(plant, sizeof plant, "%s",
           scratch("p.json", "{\"A\": [[-1]], \"B\": [[1]], \"C\": "
                             "[[1]]}"));
  snprintf(gain, sizeof gain, "%s", scratch("k.json", "{\"D\": [[3]]}"));
  snprintf(args, sizeof args,
           "feedback --system %s --controller %s --format json", plant, gain);
  run r = kiwi(args);
  assert_int_equal(r.status, 0);
  double A[1];
  assert_int_equal(json_numbers(r.out, "A", A, 1), 1);
  assert_close(A[0], -4.0, 1e-15); /* -1 - 3 */
  run_free(&r);
  /* the body law as JSON, then the loop */
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  kiwi_lti *law = NULL;
  assert_int_equal(kiwi_body_law(&law, p, 0.001, NULL, NULL), KIWI_OK);
  int size = kiwi_lti_write_json(law, NULL, 0, NULL, NULL);
  char *text = malloc((size_t)size);
  assert_int_equal(kiwi_lti_write_json(law, text, (size_t)size, NULL, NULL),
                   KIWI_OK);
  const char *law_path = scratch("law.json", text);
  static char law_copy[1024];
  snprintf(law_copy, sizeof law_copy, "%s", law_path);
  free(text);
  const char *ref =
      scratch("ref.csv", "t,r_1,r_2,r_3\n0,0.01,0,0\n1,0.01,0,0\n");
  snprintf(args, sizeof args, "loop --controller %s --reference %s", law_copy,
           ref);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_true(strncmp(r.out, "t,phi_1,", 8) == 0);
  assert_message_has(r.out, ",omega,u_1,u_2,u_3\n");
  /* the last row: v_xi near 0.01 m/s */
  const char *last = r.out + strlen(r.out) - 2;
  while (last > r.out && *last != '\n') {
    --last;
  }
  double row[16];
  const char *at = last + 1;
  for (int k = 0; k < 16; ++k) {
    char *end = NULL;
    row[k] = strtod(at, &end);
    at = end + 1;
  }
  assert_close(row[0], 1.0, 1e-12);
  assert_true(fabs(row[1 + KIWI_MODEL_OUTPUT_V_XI] - 0.01) < 1e-4);
  /* issue 23: a quantum finer than a double's digits rounds nothing away
   * (y / 1e-308 overflowed and CVODE was blamed) */
  char *plain = r.out;
  r.out = NULL;
  run_free(&r);
  snprintf(args, sizeof args,
           "loop --controller %s --reference %s --quantum 1e-308", law_copy,
           ref);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_string_equal(r.out, plain);
  free(plain);
  run_free(&r);
  snprintf(args, sizeof args,
           "loop --controller %s --reference %s --extended --friction "
           "--delay 1",
           law_copy, ref);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  assert_message_has(r.out, ",x,y,phi_z,u_1,");
  run_free(&r);
  /* quantised wheel speeds; --quantised without --quantum is refused */
  snprintf(args, sizeof args,
           "loop --controller %s --reference %s --quantum 0.01 --quantised "
           "dphi_1,dphi_2,6",
           law_copy, ref);
  r = kiwi(args);
  assert_int_equal(r.status, 0);
  run_free(&r);
  snprintf(args, sizeof args,
           "loop --controller %s --reference %s --quantised dphi_1", law_copy,
           ref);
  r = kiwi(args);
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "--quantised dphi_1: give the step with --quantum");
  run_free(&r);
  snprintf(args, sizeof args,
           "loop --controller %s --reference %s --quantum 1 --quantised "
           "dphi_9",
           law_copy, ref);
  r = kiwi(args);
  assert_int_equal(r.status, 2);
  assert_message_has(r.err, "--quantised 'dphi_9': no output");
  run_free(&r);
  /* kiwi body-law writes the library's law */
  r = kiwi("body-law --format json");
  assert_int_equal(r.status, 0);
  assert_json(r.out);
  kiwi_lti *read = NULL;
  assert_int_equal(
      kiwi_lti_parse_json(&read, r.out, strlen(r.out), "stdout", NULL),
      KIWI_OK);
  assert_int_equal(kiwi_lti_input_count(read), 15);
  assert_string_equal(kiwi_lti_name(read, KIWI_LTI_INPUT, 0), "r_v_xi");
  assert_true(kiwi_lti_ts(read) == 0.001);
  const double *Dr = kiwi_lti_data(read, KIWI_LTI_D),
               *Dl = kiwi_lti_data(law, KIWI_LTI_D);
  for (size_t k = 0; k < 45; ++k) {
    assert_close(Dr[k], Dl[k], 1e-15);
  }
  kiwi_lti_free(read);
  run_free(&r);
  kiwi_lti_free(law);
  kiwi_params_free(p);
}

static void usage_errors(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static char twice[1200];
  snprintf(twice, sizeof twice, "lqr --weights %s",
           scratch("twice.json", "{\"Q\": [[1]], \"R\": [[1, 0, 0], [0, 1, "
                                 "0], [0, 0, 1]],\n \"R\": [[2]]}"));
  const cli_case cases[] = {
      {twice, "twice.json:2: member \"R\" given twice (first on line 1)"},
      {"lqr --q-diag 1,2", "--q-diag: 2 values for a 9 x 9 matrix"},
      {"lqr --q-diag 1,x,3", "--q-diag: entry 2 is not a finite number"},
      {"lqr --r-diag -1,1,1", "R is not positive definite"},
      {"lqr --weights /nonexistent.json", "/nonexistent.json"},
      {"kalman --form smoother", "--form is filter or predictor"},
      {"kalman --form filter", "--form filter: the system is continuous"},
      {"place", "--poles RE[:IM],.. is required"},
      {"place --poles -1:2,-3,-4,-5,-6,-7,-8,-9,-10",
       "its conjugate must follow it"},
      {"place --poles -1,-2", "2 poles for 9 states"},
      {"margin", "--input J and --output I are required"},
      {"margin --input u_9 --output dphi_1", "--input 'u_9': no input"},
      {"margin --input 4 --output 1", "--input 4: an index from 1 to 3"},
      {"norm --kind h3", "--kind is h2 or hinf"},
      {"feedback", "--controller C.json is required"},
      {"loop", "--controller C.json is required"},
      {"loop --delay 1.5 --controller x", "x"},
      {"body-law --design pid", "--design is pi, lqi or lqg, not 'pid'"},
      {"body-law --ts 0", "--ts needs a sampling time > 0 in s"},
      {"body-law --design lqg --speed-noise -1", "--speed-noise needs"},
      {"body-law --design lqg --voltage-noise 1e300",
       "voltage_noise = 1e+300 V, speed_noise = 0.05 rad/s: the LQG's noise "
       "levels must lie in [1e-150, 1e150]"},
      {"body-law --system x.json", "unknown option '--system'"},
      {"lqr --poles -1", "unknown option '--poles'"},
  };
  assert_cases_exit_2(cases, sizeof cases / sizeof cases[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lqr_command),
      cmocka_unit_test(kalman_place_margin_norm),
      cmocka_unit_test(feedback_and_loop),
      cmocka_unit_test(usage_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
