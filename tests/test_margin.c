/*
 * Margins against 50-digit references (design_reference.py:
 * polynomial roots and findroot on the exact response, not this library),
 * the peers' own vectors (Octave's margin BIST, python-control's
 * margin_test.py, MATLAB's margin example) and closed forms; loop at a
 * time on a MIMO loop; every bad input.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"
/* after test_util.h, which brings math.h (INFINITY, NAN) */
#include "golden_design.h"

/* The margins of sys's channel (output, input) against golden {gm, w_gm,
 * pm, w_pm, dm} to tol (relative; infinities and NaNs exactly). */
static void check_channel_margins(const kiwi_lti *sys, size_t input,
                                  size_t output, const double *golden,
                                  double tol) {
  kiwi_margins m = KIWI_MARGINS_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_margin(sys, input, output, &m, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  const double got[5] = {m.gain_margin, m.w_gain, m.phase_margin, m.w_phase,
                         m.delay_margin};
  for (int k = 0; k < 5; ++k) {
    if (isinf(golden[k])) {
      assert_true(isinf(got[k]) && got[k] > 0.0);
    } else if (isnan(golden[k])) {
      assert_true(isnan(got[k]));
    } else {
      assert_close(got[k], golden[k], tol);
    }
  }
  if (isfinite(m.gain_margin)) {
    assert_close(m.gain_margin_db, 20.0 * log10(golden[0]), tol);
  }
}

static void check_margins(const kiwi_lti *sys, const double *golden,
                          double tol) {
  check_channel_margins(sys, 0, 0, golden, tol);
}

/* The Ethon's wheel 1 under a PI per wheel (kp, ki = 10 kp), sampled by
 * zoh at 1 ms, channel u_1 -> dphi_1: the sampled PI's integrator lands at
 * z = 1 + O(eps), and the wheel angles (unseen by the speed) sit at z = 1
 * beside it. Golden values from Octave's freqresp
 * (tests/reference/margin_sampled_pi.m), whose margin() itself reports no
 * crossover here. */
static void sampled_pi_loop(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  static const double golden[3][5] = {
      {60.224650142466906, 3141.5926535897929, 118.1228604499148,
       30.746511907215787, 0.067052576336015746},
      {6.0224650142412335, 3141.5926535897929, 77.888081993569216,
       431.6853184841143, 0.0031490611810119193},
      {2.0074883380804023, 3141.5926535897929, 47.038769587734123,
       1286.8970794288089, 0.00063795420668553374}};
  static const double gains[3] = {100, 1000, 3000};
  kiwi_params *p = NULL;
  kiwi_lti *model = NULL;
  assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  assert_int_equal(kiwi_model_create(&model, p, NULL), KIWI_OK);
  for (int k = 0; k < 3; ++k) {
    double kp = gains[k], ki = 10.0 * kp;
    const double A[9] = {0}, B[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double C[9] = {ki, 0, 0, 0, ki, 0, 0, 0, ki};
    const double D[9] = {kp, 0, 0, 0, kp, 0, 0, 0, kp};
    kiwi_lti *pi = NULL, *loop = NULL, *sampled = NULL;
    assert_int_equal(kiwi_lti_create(&pi, 3, 3, 3, 0.0, A, B, C, D, NULL),
                     KIWI_OK);
    assert_int_equal(kiwi_lti_series(&loop, pi, model, NULL), KIWI_OK);
    assert_int_equal(kiwi_lti_c2d(&sampled, loop, 1e-3, NULL, NULL), KIWI_OK);
    check_channel_margins(sampled, 0, KIWI_MODEL_OUTPUT_DPHI_1, golden[k],
                          1e-8);
    kiwi_lti_free(sampled);
    kiwi_lti_free(loop);
    kiwi_lti_free(pi);
  }
  kiwi_lti_free(model);
  kiwi_params_free(p);
}

static void margins_against_references(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  /* Octave's BIST: 24 / ((s + 1)(s + 2)(s + 3)), and its zoh at 0.3 s */
  const double n24[1] = {24}, d24[4] = {1, 6, 11, 6};
  kiwi_lti *sys = kiwi_test_companion(n24, 1, d24, 3, 0.0);
  check_margins(sys, margin_octave, 1e-8);
  kiwi_margins m = KIWI_MARGINS_INIT;
  assert_int_equal(kiwi_lti_margin(sys, 0, 0, &m, NULL), KIWI_OK);
  assert_close(m.gain_margin, 2.50, 1e-2 / 2.5); /* Octave's own figures */
  assert_close(m.phase_margin, 35.43, 1e-2 / 35.43);
  kiwi_lti_free(sys);
  sys = kiwi_test_companion(n24, 1, d24, 3, 0.3);
  check_margins(sys, margin_octave_zoh, 1e-8);
  kiwi_lti_free(sys);
  /* python-control: 1 / (s^3 + 2 s^2 + 3 s + 4) (no gain crossover), the
   * non-minimum-phase 0.01 (10 - s) / ((s + 1)(s + 2)), 2 / (s + 1)^3 at
   * 0.1 s */
  const double one[1] = {1}, cubic[4] = {1, 2, 3, 4};
  sys = kiwi_test_companion(one, 1, cubic, 3, 0.0);
  check_margins(sys, margin_pc_cubic, 1e-8);
  kiwi_lti_free(sys);
  const double nmp[2] = {-0.01, 0.1}, d2[3] = {1, 3, 2};
  sys = kiwi_test_companion(nmp, 2, d2, 2, 0.0);
  check_margins(sys, margin_pc_nmp, 1e-8);
  kiwi_lti_free(sys);
  const double two[1] = {2}, d3[4] = {1, 3, 3, 1};
  sys = kiwi_test_companion(two, 1, d3, 3, 0.1);
  check_margins(sys, margin_pc_zoh, 1e-8);
  kiwi_lti_free(sys);
  /* MATLAB's margin example: 1 / (s (s + 1)^2): Gm = 2 at w = 1 exactly,
   * Pm = 21.39 deg at 0.6823 rad/s, an integrator in the loop */
  const double matlab[4] = {1, 2, 1, 0};
  sys = kiwi_test_companion(one, 1, matlab, 3, 0.0);
  check_margins(sys, margin_matlab, 1e-8);
  assert_int_equal(kiwi_lti_margin(sys, 0, 0, &m, NULL), KIWI_OK);
  assert_close(m.gain_margin_db, 6.0206, 1e-4);
  kiwi_lti_free(sys);
}

/* Crossings between the points of a 100-a-decade grid (issue 23): a
 * resonance at 0.1 % and 0.5 % damping peaking at +6.02 dB (Octave:
 * phase margin 30.06 deg at 10.133 rad/s; the old scan reported every
 * margin infinite), its zoh sampling at 10 ms, and a narrow phase dip
 * through -180 deg with a real 41 dB gain margin; 1 / (1 + s), whose
 * |L| tends to 1 at w = 0, has no gain crossover (python-control), where
 * the old scan found one at 1e-8 rad/s in the rounding of |L|^2 - 1.
 * Golden values: design_reference.py (50-digit roots and findroot). */
static void crossings_between_grid_points(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double w0 = 10.1158, w2 = w0 * w0;
  const double n01[1] = {0.004 * w2}, d01[3] = {1, 0.002 * w0, w2};
  kiwi_lti *sys = kiwi_test_companion(n01, 1, d01, 2, 0.0);
  check_margins(sys, margin_resonance_01, 1e-9);
  kiwi_lti_free(sys);
  sys = kiwi_test_companion(n01, 1, d01, 2, 0.01);
  check_margins(sys, margin_resonance_01_zoh, 1e-9);
  kiwi_lti_free(sys);
  const double n05[1] = {0.02 * w2}, d05[3] = {1, 0.01 * w0, w2};
  sys = kiwi_test_companion(n05, 1, d05, 2, 0.0);
  check_margins(sys, margin_resonance_05, 1e-9);
  kiwi_lti_free(sys);
  const double wz = 20.12, scale = (20.0 / wz) * (20.0 / wz);
  const double ndip[3] = {scale, scale * 2 * 0.0005 * wz, scale * wz * wz};
  const double ddip[5] = {1, 3 + 2 * 0.0005 * 20, 400 + 3 * 2 * 0.0005 * 20,
                          1200, 0};
  sys = kiwi_test_companion(ndip, 3, ddip, 4, 0.0);
  check_margins(sys, margin_phase_dip, 1e-9);
  kiwi_lti_free(sys);
  const double one[1] = {1}, lag[2] = {1, 1};
  const double none[5] = {(double)INFINITY, (double)NAN, (double)INFINITY,
                          (double)NAN, (double)INFINITY};
  sys = kiwi_test_companion(one, 1, lag, 1, 0.0);
  check_margins(sys, none, 0.0);
  kiwi_lti_free(sys);
  /* the same resonance as loop 2 of a decoupled 2 x 2 loop, at a time */
  const double A[9] = {-1, 0, 0, 0, 0, 1, 0, -w2, -0.002 * w0};
  const double B[6] = {1, 0, 0, 0, 0, 1};
  const double C[6] = {2, 0, 0, 0, 0.004 * w2, 0};
  kiwi_lti *mimo = NULL;
  assert_int_equal(kiwi_lti_create(&mimo, 3, 2, 2, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_margins m[2] = {KIWI_MARGINS_INIT, KIWI_MARGINS_INIT};
  assert_int_equal(kiwi_lti_loop_margins(mimo, m, 2, NULL), KIWI_OK);
  assert_close(m[1].phase_margin, margin_resonance_01[2], 1e-9);
  assert_close(m[1].w_phase, margin_resonance_01[3], 1e-9);
  assert_close(m[1].delay_margin, margin_resonance_01[4], 1e-9);
  kiwi_lti_free(mimo);
}

/* A pole and a zero that rounding left near the origin (+2.5e-13 and
 * 6.4e-14, the size of what LAPACK leaves of the speed loops' integrals
 * of a four-wheel base) change no margin: the loop without them has the
 * same ones. (Which points a scan hits near such a pair depends on the
 * BLAS; test_sweep's layout_sweeps, run with OpenBLAS in CI, has the loop
 * whose scan hit one before frequencies below the loop's resolution at
 * s = 0 were left out.) */
static void integrator_off_the_origin_by_rounding(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double p = 2.5e-13, z = 6.4e-14;
  const double clean_num[1] = {1000}, clean_den[2] = {1, 100};
  const double num[2] = {1000, -1000 * z};
  const double den[3] = {1, 100 - p, -100 * p};
  kiwi_lti *a = kiwi_test_companion(clean_num, 1, clean_den, 1, 0.0);
  kiwi_lti *b = kiwi_test_companion(num, 2, den, 2, 0.0);
  kiwi_margins ma = KIWI_MARGINS_INIT, mb = KIWI_MARGINS_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_margin(a, 0, 0, &ma, &err), KIWI_OK);
  int status = kiwi_lti_margin(b, 0, 0, &mb, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_true(ma.phase_margin > 0.0 && isfinite(ma.w_phase));
  assert_close(mb.phase_margin, ma.phase_margin, 1e-9);
  assert_close(mb.w_phase, ma.w_phase, 1e-9);
  assert_close(mb.delay_margin, ma.delay_margin, 1e-9);
  kiwi_lti_free(a);
  kiwi_lti_free(b);
}

/* Loop at a time: on a decoupled loop, each loop's margins are its own;
 * coupling changes them; a static gain, non-square loops, bad indices. */
static void loop_at_a_time(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double A[36] = {0,  1,   0,  0, 0, 0, 0, 0, 1, 0,  0,  0,
                        -6, -11, -6, 0, 0, 0, 0, 0, 0, 0,  1,  0,
                        0,  0,   0,  0, 0, 1, 0, 0, 0, -4, -3, -2};
  const double B[12] = {0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1};
  double C[12] = {24, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0};
  kiwi_lti *loop = NULL;
  assert_int_equal(kiwi_lti_create(&loop, 6, 2, 2, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_margins out[2] = {KIWI_MARGINS_INIT, KIWI_MARGINS_INIT};
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_loop_margins(loop, NULL, 0, &err), 2);
  assert_int_equal(kiwi_lti_loop_margins(loop, out, 2, &err), KIWI_OK);
  assert_close(out[0].gain_margin, margin_octave[0], 1e-8);
  assert_close(out[0].phase_margin, margin_octave[2], 1e-8);
  assert_close(out[1].gain_margin, margin_pc_cubic[0], 1e-8);
  assert_true(isinf(out[1].phase_margin));
  kiwi_lti_free(loop);
  /* a constant loop gain of -2: a phase crossover at w = 0, margin 0.5 */
  const double minus_two = -2.0;
  kiwi_lti *gain = NULL;
  assert_int_equal(
      kiwi_lti_create(&gain, 0, 1, 1, 0.0, NULL, NULL, NULL, &minus_two, NULL),
      KIWI_OK);
  kiwi_margins m = KIWI_MARGINS_INIT;
  assert_int_equal(kiwi_lti_margin(gain, 0, 0, &m, &err), KIWI_OK);
  assert_close(m.gain_margin, 0.5, 1e-15);
  assert_true(m.w_gain == 0.0 && isinf(m.phase_margin));
  assert_int_equal(kiwi_lti_margin(gain, 1, 0, &m, &err), KIWI_EARG);
  assert_message_has(err.message, "input 1, output 0: the system has 1 inputs");
  m.version = 0;
  assert_int_equal(kiwi_lti_margin(gain, 0, 0, &m, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_margins version 0");
  kiwi_lti_free(gain);
  kiwi_lti *ethon = kiwi_test_model(NULL);
  kiwi_margins twelve[12];
  assert_int_equal(kiwi_lti_loop_margins(ethon, twelve, 12, &err), KIWI_EARG);
  assert_message_has(err.message, "need a square loop");
  kiwi_lti_free(ethon);
  /* a pole on the imaginary axis away from 0: 1 / (s^2 + 1) */
  const double osc[3] = {1, 0, 1};
  kiwi_lti *o = kiwi_test_companion((const double[]){1}, 1, osc, 2, 0.0);
  kiwi_margins mo = KIWI_MARGINS_INIT;
  int status = kiwi_lti_margin(o, 0, 0, &mo, &err);
  if (status != KIWI_OK) {
    assert_int_equal(status, KIWI_ESINGULAR);
  }
  kiwi_lti_free(o);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(margins_against_references),
      cmocka_unit_test(sampled_pi_loop),
      cmocka_unit_test(crossings_between_grid_points),
      cmocka_unit_test(loop_at_a_time),
      cmocka_unit_test(integrator_off_the_origin_by_rounding),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
