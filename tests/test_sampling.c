/*
 * Sampled models: the matrix exponential, every c2d method against Octave
 * or closed forms, prewarp exactness, DC gains, d2c(c2d(sys)) = sys.
 */
#include <stdlib.h>

#include "golden_analysis.h"
#include "golden_sampling.h"
#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

static kiwi_lti *sample(const kiwi_lti *sys, double ts, kiwi_c2d_method method,
                        double w0) {
  kiwi_c2d_options o = KIWI_C2D_OPTIONS_INIT;
  o.method = method;
  o.prewarp = w0;
  kiwi_lti *d = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_c2d(&d, sys, ts, &o, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return d;
}

/* expm against Octave, closed forms and the identities it must keep */
static void matrix_exponential(void **state) {
  (void)state;
  double E[9];
  assert_int_equal(kiwi_matrix_expm(expm_m1, 2, 1.0, E, NULL), KIWI_OK);
  assert_array_close(E, octave_expm_m1, 4, 1e-12);
  assert_int_equal(kiwi_matrix_expm(expm_m2, 3, 1.0, E, NULL), KIWI_OK);
  assert_array_close(E, octave_expm_m2, 9, 1e-12);
  /* rotation: exp([0 w; -w 0] t) */
  const double R[4] = {0.0, 2.0, -2.0, 0.0};
  for (double t = 0.1; t < 100.0; t *= 7.0) {
    assert_int_equal(kiwi_matrix_expm(R, 2, t, E, NULL), KIWI_OK);
    assert_close(E[0], cos(2.0 * t), 1e-13);
    assert_close(E[1], sin(2.0 * t), 1e-13);
    assert_close(E[2], -sin(2.0 * t), 1e-13);
  }
  /* nilpotent: exp([0 1; 0 0] t) = [1 t; 0 1], exactly */
  const double J[4] = {0.0, 1.0, 0.0, 0.0};
  assert_int_equal(kiwi_matrix_expm(J, 2, 3.5, E, NULL), KIWI_OK);
  assert_true(E[0] == 1.0 && E[1] == 3.5 && E[2] == 0.0 && E[3] == 1.0);
  /* in place, and errors */
  double A[1] = {-2.0};
  assert_int_equal(kiwi_matrix_expm(A, 1, 0.5, A, NULL), KIWI_OK);
  assert_close(A[0], exp(-1.0), 1e-15);
  kiwi_error err = KIWI_ERROR_INIT;
  const double huge[1] = {1e300};
  assert_int_equal(kiwi_matrix_expm(huge, 1, 1e10, E, &err), KIWI_ENUMERIC);
  assert_message_has(err.message, "kiwi_matrix_expm:");
  const double big[1] = {800.0};
  assert_int_equal(kiwi_matrix_expm(big, 1, 1.0, E, &err), KIWI_ENUMERIC);
  assert_message_has(err.message, "overflows");
  const double bad[1] = {(double)NAN};
  assert_int_equal(kiwi_matrix_expm(bad, 1, 1.0, E, &err), KIWI_EARG);
  assert_int_equal(kiwi_matrix_expm(A, 0, 1.0, E, &err), KIWI_EARG);
}

/* zoh of the Ethon at 0.1 ms to 1 s, foh, tustin and prewarp at 1 ms:
 * the matrices Octave's c2d gives (same state coordinates) to 1e-12. */
static void matches_octave(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  for (size_t k = 0; k < sizeof golden_ethon_c2d / sizeof golden_ethon_c2d[0];
       ++k) {
    const golden_c2d *g = &golden_ethon_c2d[k];
    kiwi_c2d_method method;
    assert_int_equal(kiwi_c2d_method_parse(g->method, &method, NULL), KIWI_OK);
    kiwi_lti *d = sample(sys, g->ts, method, g->prewarp);
    assert_true(kiwi_lti_ts(d) == g->ts);
    assert_array_close(kiwi_lti_data(d, KIWI_LTI_A), g->A, 81, 1e-12);
    assert_array_close(kiwi_lti_data(d, KIWI_LTI_B), g->B, 27, 1e-12);
    assert_array_close(kiwi_lti_data(d, KIWI_LTI_C), g->C, 108, 1e-12);
    assert_array_close(kiwi_lti_data(d, KIWI_LTI_D), g->D, 36, 1e-12);
    if (method == KIWI_C2D_ZOH) {
      assert_string_equal(kiwi_lti_name(d, KIWI_LTI_STATE, 4), "dphi_2");
    }
    kiwi_lti_free(d);
  }
  kiwi_lti_free(sys);
}

/* SLICOT's TB04CD example system (D = I) at T = 0.1 s: Octave's zoh
 * (tests/reference/analysis_reference.m). */
static void slicot_example_zoh(void **state) {
  (void)state;
  const golden_small *c = &golden_tb04cd_continuous, *g = &golden_tb04cd_zoh;
  kiwi_lti *sys = NULL;
  assert_int_equal(
      kiwi_lti_create(&sys, 3, 2, 2, 0.0, c->A, c->B, c->C, c->D, NULL),
      KIWI_OK);
  kiwi_lti *d = sample(sys, 0.1, KIWI_C2D_ZOH, 0);
  assert_array_close(kiwi_lti_data(d, KIWI_LTI_A), g->A, 9, 1e-12);
  assert_array_close(kiwi_lti_data(d, KIWI_LTI_B), g->B, 6, 1e-12);
  assert_array_close(kiwi_lti_data(d, KIWI_LTI_C), g->C, 6, 1e-12);
  assert_array_close(kiwi_lti_data(d, KIWI_LTI_D), g->D, 4, 1e-12);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
}

/* The double integrator: zoh is Ad = [1 T; 0 1], Bd = [T^2/2; T]. */
static void double_integrator(void **state) {
  (void)state;
  const double A[4] = {0, 1, 0, 0}, B[2] = {0, 1}, C[2] = {1, 0};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  const double ts[3] = {1e-3, 0.25, 10.0};
  for (int k = 0; k < 3; ++k) {
    double T = ts[k];
    kiwi_lti *d = sample(sys, T, KIWI_C2D_ZOH, 0);
    const double *Ad = kiwi_lti_data(d, KIWI_LTI_A);
    const double *Bd = kiwi_lti_data(d, KIWI_LTI_B);
    /* column 0 of A is zero: that column of exp is exactly e_0 */
    assert_true(Ad[0] == 1.0 && Ad[2] == 0.0);
    /* the rest to 32 eps: the squarings of the exponential round
     * differently with each BLAS (reference BLAS: 17 eps at T = 10) */
    assert_close(Ad[3], 1.0, 32 * DBL_EPSILON);
    assert_close(Ad[1], T, 32 * DBL_EPSILON);
    assert_close(Bd[0], T * T / 2.0, 32 * DBL_EPSILON);
    assert_close(Bd[1], T, 32 * DBL_EPSILON);
    kiwi_lti_free(d);
    d = sample(sys, T, KIWI_C2D_EULER, 0); /* Ad = I + A T, Bd = B T */
    assert_close(kiwi_lti_data(d, KIWI_LTI_A)[1], T, 0);
    assert_close(kiwi_lti_data(d, KIWI_LTI_B)[1], T, 0);
    assert_close(kiwi_lti_data(d, KIWI_LTI_B)[0], 0.0, 0);
    kiwi_lti_free(d);
  }
  kiwi_lti_free(sys);
}

/* H_d(e^(j w T)) of a sampled system, from its frequency response */
static void response_at(const kiwi_lti *sys, double w, double *re, double *im,
                        size_t count) {
  assert_int_equal(kiwi_lti_freqresp(sys, &w, 1, re, im, count, NULL), KIWI_OK);
}

/* Prewarp: exact at w0. Tustin: exact at 0 (the DC gain), and the
 * bilinear map's frequency warping elsewhere. Backward Euler and foh keep
 * the DC gain too; on the Kiwi the speeds' DC gain is finite. */
static void frequency_properties(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  double re_c[36], im_c[36], re_d[36], im_d[36];
  const double w0s[3] = {3.0, 40.0, 1000.0};
  for (int k = 0; k < 3; ++k) {
    kiwi_lti *d = sample(sys, 1e-3, KIWI_C2D_PREWARP, w0s[k]);
    response_at(sys, w0s[k], re_c, im_c, 36);
    response_at(d, w0s[k], re_d, im_d, 36);
    for (int c = 0; c < 36; ++c) { /* relative to the output's largest */
      double row = 0.0;
      for (int j = 0; j < 3; ++j) {
        row = fmax(row, hypot(re_c[c / 3 * 3 + j], im_c[c / 3 * 3 + j]));
      }
      assert_close(hypot(re_d[c] - re_c[c], im_d[c] - im_c[c]) / row, 0.0,
                   1e-10);
    }
    kiwi_lti_free(d);
  }
  /* The DC gain (0.013029 rad/s/V from each motor to its wheel, the body
   * velocities, the currents) is kept by zoh, foh, tustin, matched and both
   * Eulers: at w = 1e-7 rad/s the sampled response equals the continuous
   * one to 1e-6 of the output's largest entry. (Not at 1e-4: where a
   * channel's DC gain is 0, as for i_2 / u_1, the slope there differs by
   * method; matched sets its gain at s = 100 for such a channel.) */
  const kiwi_c2d_method keep[6] = {KIWI_C2D_ZOH,      KIWI_C2D_FOH,
                                   KIWI_C2D_TUSTIN,   KIWI_C2D_MATCHED,
                                   KIWI_C2D_BACKWARD, KIWI_C2D_EULER};
  double slow = 1e-7;
  response_at(sys, slow, re_c, im_c, 36);
  for (int k = 0; k < 6; ++k) {
    kiwi_lti *d = sample(sys, 1e-3, keep[k], 0);
    response_at(d, slow, re_d, im_d, 36);
    for (int c = 9; c < 36; ++c) { /* outputs 3.. : finite DC gains */
      double row = 0.0;
      for (int j = 0; j < 3; ++j) {
        row = fmax(row, hypot(re_c[c / 3 * 3 + j], im_c[c / 3 * 3 + j]));
      }
      if (!(hypot(re_d[c] - re_c[c], im_d[c] - im_c[c]) <= 1e-6 * row)) {
        print_error("%s: pair %d at w = 1e-7: %g%+gi, continuous %g%+gi\n",
                    kiwi_c2d_method_name(keep[k]), c, re_d[c], im_d[c], re_c[c],
                    im_c[c]);
        fail();
      }
    }
    assert_close(re_d[3 * 3 + 0], 0.0130293, 1e-6); /* dphi_1 / u_1 */
    kiwi_lti_free(d);
  }
  /* and kiwi_lti_dc_gain of the zoh model: the same finite gains, the three
   * wheel angles infinite, v_xi / u_2 exactly 0 */
  kiwi_lti *zoh = sample(sys, 1e-3, KIWI_C2D_ZOH, 0);
  double dc_c[36], dc_d[36];
  size_t infinite = 0;
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, dc_c, 36, NULL, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_dc_gain(zoh, NULL, dc_d, 36, &infinite, NULL),
                   KIWI_OK);
  assert_int_equal(infinite, 3);
  for (int c = 9; c < 36; ++c) {
    assert_close(dc_d[c], dc_c[c], 1e-8);
  }
  assert_true(dc_d[28] == 0.0);
  kiwi_lti_free(zoh);
  kiwi_lti_free(sys);
}

/* Matched pole-zero, channel by channel, against Octave's SISO c2d. */
static void matched_matches_octave(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_lti *d = sample(sys, 1e-3, KIWI_C2D_MATCHED, 0);
  double re[36 * 4], im[36 * 4];
  assert_int_equal(kiwi_lti_freqresp(d, matched_w, 4, re, im, 36 * 4, NULL),
                   KIWI_OK);
  for (size_t k = 0;
       k < sizeof golden_ethon_matched / sizeof golden_ethon_matched[0]; ++k) {
    const golden_matched *g = &golden_ethon_matched[k];
    for (int f = 0; f < 4; ++f) {
      size_t at = ((size_t)g->output * 3 + (size_t)g->input) * 4 + (size_t)f;
      double size = hypot(g->re[f], g->im[f]);
      if (!(hypot(re[at] - g->re[f], im[at] - g->im[f]) <= 1e-8 * size)) {
        print_error("channel (%d,%d) at w = %g: %.17g%+.17gi, Octave "
                    "%.17g%+.17gi\n",
                    g->output, g->input, matched_w[f], re[at], im[at], g->re[f],
                    g->im[f]);
        fail();
      }
    }
  }
  /* minimal: no more states than the 36 channels need, fewer than their sum */
  assert_true(kiwi_lti_state_count(d) < 36 * 5);
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
}

/* Impulse invariant: g[k] = T h(kT); Octave's (unscaled, one sample
 * ahead) gives h((k+1) T). h(t) = (e^-t - e^-3t) / 2 for 1/((s+1)(s+3)). */
static void impulse_invariant(void **state) {
  (void)state;
  const double A[4] = {0, 1, -3, -4}, B[2] = {0, 1}, C[2] = {1, 0};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_lti *d = sample(sys, 0.1, KIWI_C2D_IMPULSE, 0);
  double g[11];
  assert_int_equal(kiwi_lti_dimpulse(d, 11, g, 11, NULL), KIWI_OK);
  assert_close(g[0], 0.0, 1e-15); /* h(0) = C B = 0 */
  for (int k = 1; k <= 10; ++k) {
    double t = 0.1 * k;
    assert_close(g[k], 0.1 * (exp(-t) - exp(-3.0 * t)) / 2.0, 1e-13);
    assert_close(g[k], 0.1 * octave_impulse_invariant[k - 1], 1e-12);
  }
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
}

/* Backward and forward Euler and foh by their frequency response against
 * the substitutions that define them: s = (z - 1)/(Tz), s = (z - 1)/T. */
static void euler_substitutions(void **state) {
  (void)state;
  const double A[4] = {0, 1, -3, -4}, B[2] = {0, 1}, C[2] = {1, 0};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 2, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  double T = 0.05;
  for (int backward = 0; backward < 2; ++backward) {
    kiwi_lti *d =
        sample(sys, T, backward ? KIWI_C2D_BACKWARD : KIWI_C2D_EULER, 0);
    for (double w = 0.5; w < 50.0; w *= 3.0) {
      double re, im;
      response_at(d, w, &re, &im, 1);
      double zr = cos(w * T), zi = sin(w * T);
      double sr, si; /* s = (z - 1)/T or (z - 1)/(T z) */
      if (backward) {
        double num_r = zr - 1.0, num_i = zi; /* (z-1) conj(z) / (T |z|^2) */
        sr = (num_r * zr + num_i * zi) / T;
        si = (num_i * zr - num_r * zi) / T;
      } else {
        sr = (zr - 1.0) / T;
        si = zi / T;
      }
      /* G(s) = 1 / (s^2 + 4 s + 3) */
      double dr = sr * sr - si * si + 4.0 * sr + 3.0,
             di = 2.0 * sr * si + 4.0 * si;
      double mag = dr * dr + di * di;
      assert_close(re, dr / mag, 1e-12);
      assert_close(im, -di / mag, 1e-12);
    }
    kiwi_lti_free(d);
  }
  kiwi_lti_free(sys);
}

/* The options of one method (prewarp at w0 = 100 rad/s). */
static kiwi_c2d_options options_of(kiwi_c2d_method method) {
  kiwi_c2d_options opt = KIWI_C2D_OPTIONS_INIT;
  opt.method = method;
  opt.prewarp = method == KIWI_C2D_PREWARP ? 100.0 : 0.0;
  return opt;
}

/* d2c inverts zoh, Tustin and prewarped Tustin: d2c(c2d(sys)) = sys. */
static void d2c_round_trip(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  const double ts[2] = {1e-4, 1e-3};
  const kiwi_c2d_method methods[3] = {KIWI_C2D_ZOH, KIWI_C2D_TUSTIN,
                                      KIWI_C2D_PREWARP};
  for (int t = 0; t < 2; ++t) {
    for (int k = 0; k < 3; ++k) {
      kiwi_c2d_options opt = options_of(methods[k]);
      kiwi_lti *d = NULL, *back = NULL;
      kiwi_error err = KIWI_ERROR_INIT;
      assert_int_equal(kiwi_lti_c2d(&d, sys, ts[t], &opt, &err), KIWI_OK);
      assert_int_equal(kiwi_lti_d2c(&back, d, &opt, &err), KIWI_OK);
      assert_true(kiwi_lti_ts(back) == 0.0);
      const kiwi_lti_matrix which[4] = {KIWI_LTI_A, KIWI_LTI_B, KIWI_LTI_C,
                                        KIWI_LTI_D};
      const size_t sizes[4] = {81, 27, 108, 36};
      for (int q = 0; q < 4; ++q) {
        const double *got = kiwi_lti_data(back, which[q]);
        const double *want = kiwi_lti_data(sys, which[q]);
        double scale = 0.0;
        for (size_t e = 0; e < sizes[q]; ++e) {
          scale = fmax(scale, fabs(want[e]));
        }
        for (size_t e = 0; e < sizes[q]; ++e) {
          assert_close(got[e] / fmax(scale, 1.0), want[e] / fmax(scale, 1.0),
                       1e-11);
        }
      }
      kiwi_lti_free(back);
      kiwi_lti_free(d);
    }
  }
  /* no continuous system samples to an eigenvalue at -1 (tustin) or on
   * the negative real axis (zoh) */
  const double A[1] = {-1.0}, B[1] = {1.0}, C[1] = {1.0};
  kiwi_lti *odd = NULL, *back = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_create(&odd, 1, 1, 1, 0.1, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_c2d_options tustin = options_of(KIWI_C2D_TUSTIN),
                   zoh = options_of(KIWI_C2D_ZOH),
                   foh = options_of(KIWI_C2D_FOH),
                   prewarp = options_of(KIWI_C2D_PREWARP);
  assert_int_equal(kiwi_lti_d2c(&back, odd, &tustin, &err), KIWI_ESINGULAR);
  assert_message_has(err.message, "Ad has an eigenvalue at -1");
  assert_int_equal(kiwi_lti_d2c(&back, odd, &zoh, &err), KIWI_ESINGULAR);
  assert_message_has(err.message, "no real logarithm");
  assert_int_equal(kiwi_lti_d2c(&back, odd, NULL, &err), KIWI_ESINGULAR);
  assert_int_equal(kiwi_lti_d2c(&back, odd, &foh, &err), KIWI_EARG);
  assert_message_has(err.message, "only zoh, tustin and prewarp");
  prewarp.prewarp = 40.0; /* above pi / 0.1 s */
  assert_int_equal(kiwi_lti_d2c(&back, odd, &prewarp, &err), KIWI_EARG);
  assert_message_has(err.message, "need 0 < w0 < pi/ts");
  assert_int_equal(kiwi_lti_d2c(&back, sys, &zoh, &err), KIWI_EARG);
  assert_message_has(err.message, "continuous already");
  kiwi_lti_free(odd);
  kiwi_lti_free(sys);
}

static void bad_arguments(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL), *d = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_c2d_options o;
  kiwi_c2d_options_init(&o, KIWI_C2D_OPTIONS_VERSION);
  assert_int_equal(kiwi_lti_c2d(&d, sys, 0.0, &o, &err), KIWI_EARG);
  assert_message_has(err.message, "ts = 0: the sampling time");
  assert_int_equal(kiwi_lti_c2d(&d, sys, (double)NAN, &o, &err), KIWI_EARG);
  o.method = KIWI_C2D_PREWARP;
  o.prewarp = 4000.0; /* beyond pi / T */
  assert_int_equal(kiwi_lti_c2d(&d, sys, 1e-3, &o, &err), KIWI_EARG);
  assert_message_has(err.message, "need 0 < w0 < pi/ts");
  o.method = (kiwi_c2d_method)42;
  assert_int_equal(kiwi_lti_c2d(&d, sys, 1e-3, &o, &err), KIWI_EARG);
  o.version = 7;
  assert_int_equal(kiwi_lti_c2d(&d, sys, 1e-3, &o, &err), KIWI_EARG);
  kiwi_lti *disc = sample(sys, 1e-3, KIWI_C2D_ZOH, 0);
  assert_int_equal(kiwi_lti_c2d(&d, disc, 1e-3, NULL, &err), KIWI_EARG);
  assert_message_has(err.message, "already discrete");
  /* Tustin of a system with an eigenvalue at 2/T */
  const double A[1] = {2000.0}, B[1] = {1.0}, C[1] = {1.0};
  kiwi_lti *bad = NULL;
  assert_int_equal(kiwi_lti_create(&bad, 1, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  kiwi_c2d_options t = KIWI_C2D_OPTIONS_INIT;
  t.method = KIWI_C2D_TUSTIN;
  assert_int_equal(kiwi_lti_c2d(&d, bad, 1e-3, &t, &err), KIWI_ESINGULAR);
  assert_message_has(err.message, "A has an eigenvalue at 2000");
  kiwi_c2d_method m;
  assert_int_equal(kiwi_c2d_method_parse("zero-order", &m, &err), KIWI_EARG);
  assert_message_has(err.message, "unknown discretisation method 'zero-order'");
  assert_string_equal(kiwi_c2d_method_name((kiwi_c2d_method)9), "unknown");
  assert_string_equal(kiwi_c2d_method_name(KIWI_C2D_BACKWARD), "backward");
  /* the list messages and help texts print is the names, in order */
  char joined[128] = "";
  for (int k = 0; k <= (int)KIWI_C2D_BACKWARD; ++k) {
    strcat(joined, k > 0 ? ", " : "");
    strcat(joined, kiwi_c2d_method_name((kiwi_c2d_method)k));
  }
  assert_string_equal(joined, KIWI_C2D_METHOD_LIST);
  kiwi_lti_free(bad);
  kiwi_lti_free(disc);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(matrix_exponential),
      cmocka_unit_test(matches_octave),
      cmocka_unit_test(slicot_example_zoh),
      cmocka_unit_test(double_integrator),
      cmocka_unit_test(frequency_properties),
      cmocka_unit_test(matched_matches_octave),
      cmocka_unit_test(impulse_invariant),
      cmocka_unit_test(euler_substitutions),
      cmocka_unit_test(d2c_round_trip),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
