/*
 * Transfer functions, zero-pole-gain forms and DC gains: SLICOT's TB04CD
 * example (known in closed form), and the Kiwi model by its frequency
 * response against Octave's.
 */
#include <stdlib.h>

#include "golden_analysis.h"
#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"

static kiwi_lti *small(const golden_small *g) {
  kiwi_lti *sys = NULL;
  assert_int_equal(
      kiwi_lti_create(&sys, 3, 2, 2, g->ts, g->A, g->B, g->C, g->D, NULL),
      KIWI_OK);
  return sys;
}

/* num(s) / den(s) at the complex point (sr, si). */
static void evaluate(const kiwi_tf_view *v, double sr, double si, double *re,
                     double *im) {
  double nr = 0, ni = 0, dr = 0, di = 0;
  for (size_t k = 0; k <= v->num_degree; ++k) { /* Horner */
    double r = nr * sr - ni * si + v->num[k];
    ni = nr * si + ni * sr;
    nr = r;
  }
  for (size_t k = 0; k <= v->den_degree; ++k) {
    double r = dr * sr - di * si + v->den[k];
    di = dr * si + di * sr;
    dr = r;
  }
  double d = dr * dr + di * di;
  *re = (nr * dr + ni * di) / d;
  *im = (ni * dr - nr * di) / d;
}

/* SLICOT TB04CD.html example: A = diag(-1, -2, -3), D = I. By hand,
 *   G11 = (s^2 + 5s + 7) / ((s + 2)(s + 3))   zeros -2.5 +- 0.866i
 *   G12 = 1 / (s + 2)
 *   G21 = 1 / ((s + 2)(s + 3))
 *   G22 = (s^2 + 5s + 5) / ((s + 1)(s + 2))   zeros -3.618, -1.382
 * matching the routine's published results (TB04CD.res). */
static void slicot_tb04cd_example(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = small(&golden_tb04cd_continuous);
  kiwi_transfer *t = kiwi_test_transfer(sys);
  struct {
    size_t i, j;
    size_t nz, np;
    double num[3], den[3];
  } expected[4] = {{0, 0, 2, 2, {1, 5, 7}, {1, 5, 6}},
                   {0, 1, 0, 1, {1}, {1, 2}},
                   {1, 0, 0, 2, {1}, {1, 5, 6}},
                   {1, 1, 2, 2, {1, 5, 5}, {1, 3, 2}}};
  for (int c = 0; c < 4; ++c) {
    kiwi_tf_view tf;
    assert_int_equal(
        kiwi_transfer_tf(t, expected[c].i, expected[c].j, &tf, NULL), KIWI_OK);
    assert_int_equal(tf.num_degree, expected[c].nz);
    assert_int_equal(tf.den_degree, expected[c].np);
    for (size_t k = 0; k <= tf.num_degree; ++k) {
      assert_close(tf.num[k], expected[c].num[k], 1e-12);
    }
    for (size_t k = 0; k <= tf.den_degree; ++k) {
      assert_close(tf.den[k], expected[c].den[k], 1e-12);
    }
  }
  kiwi_zpk_view z;
  assert_int_equal(kiwi_transfer_zpk(t, 0, 0, &z, NULL), KIWI_OK);
  assert_close(z.gain, 1.0, 1e-12);
  assert_close(z.zeros[0], -2.5, 1e-12);
  assert_close(z.zeros[1], -sqrt(3.0) / 2.0, 1e-12);
  assert_close(z.zeros[3], sqrt(3.0) / 2.0, 1e-12);
  assert_close(z.poles[0], -3.0, 1e-12);
  assert_close(z.poles[2], -2.0, 1e-12);
  assert_int_equal(kiwi_transfer_zpk(t, 1, 1, &z, NULL), KIWI_OK);
  assert_close(z.zeros[0], (-5.0 - sqrt(5.0)) / 2.0, 1e-12);
  assert_close(z.zeros[2], (-5.0 + sqrt(5.0)) / 2.0, 1e-12);
  assert_int_equal(kiwi_transfer_output_count(t), 2);
  assert_int_equal(kiwi_transfer_input_count(t), 2);
  /* DC gain, by hand: G(0) = [7/6 1/2; 1/6 5/2] */
  double g[4];
  size_t infinite = 9;
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, g, 4, &infinite, NULL), KIWI_OK);
  assert_close(g[0], 7.0 / 6.0, 1e-12);
  assert_close(g[1], 0.5, 1e-12);
  assert_close(g[2], 1.0 / 6.0, 1e-12);
  assert_close(g[3], 2.5, 1e-12);
  assert_int_equal(infinite, 0);
  kiwi_transfer_free(t);
  kiwi_lti_free(sys);
}

/* Every Kiwi channel's polynomial form, evaluated at jw, equals Octave's
 * freqresp (tests/reference/analysis_reference.m) to 1e-10, relative to the
 * output's largest response at that frequency: each output has its own
 * unit, and a cross-coupling entry a million times smaller than its row
 * carries rounding errors of the row's size in either tool. */
static void kiwi_tf_by_frequency_response(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  for (size_t f = 0; f < sizeof golden_kiwi / sizeof golden_kiwi[0]; ++f) {
    kiwi_lti *sys = kiwi_test_model(golden_kiwi[f].file);
    kiwi_transfer *t = kiwi_test_transfer(sys);
    size_t count = sizeof kiwi_w / sizeof kiwi_w[0];
    for (size_t i = 0; i < 12; ++i) {
      for (size_t j = 0; j < 3; ++j) {
        kiwi_tf_view tf;
        assert_int_equal(kiwi_transfer_tf(t, i, j, &tf, NULL), KIWI_OK);
        for (size_t k = 0; k < count; ++k) {
          size_t at = (i * 3 + j) * count + k;
          double row = 0.0;
          for (size_t l = 0; l < 3; ++l) {
            size_t other = (i * 3 + l) * count + k;
            row = fmax(
                row, hypot(golden_kiwi[f].re[other], golden_kiwi[f].im[other]));
          }
          double re, im;
          evaluate(&tf, 0.0, kiwi_w[k], &re, &im);
          double error =
              hypot(re - golden_kiwi[f].re[at], im - golden_kiwi[f].im[at]);
          if (!(error <= 1e-10 * row)) {
            print_error("%s: channel (%zu,%zu) at w = %g: %.17g%+.17gi, "
                        "Octave %.17g%+.17gi\n",
                        golden_kiwi[f].file, i, j, kiwi_w[k], re, im,
                        golden_kiwi[f].re[at], golden_kiwi[f].im[at]);
            fail();
          }
        }
      }
    }
    kiwi_transfer_free(t);
    kiwi_lti_free(sys);
  }
}

/* The paper's checks in transfer-function form: u_2 has no path to xi'
 * (a zero channel: gain 0, no poles), and omega answers every motor the
 * same way. */
static void kiwi_paper_checks(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL);
  kiwi_transfer *t = kiwi_test_transfer(sys);
  kiwi_zpk_view z;
  assert_int_equal(kiwi_transfer_zpk(t, 9, 1, &z, NULL), KIWI_OK);
  assert_true(z.gain == 0.0);
  assert_int_equal(z.pole_count, 0);
  assert_int_equal(z.zero_count, 0);
  kiwi_tf_view first, other;
  assert_int_equal(kiwi_transfer_tf(t, 11, 0, &first, NULL), KIWI_OK);
  for (size_t j = 1; j < 3; ++j) {
    assert_int_equal(kiwi_transfer_tf(t, 11, j, &other, NULL), KIWI_OK);
    assert_int_equal(other.den_degree, first.den_degree);
    assert_int_equal(other.num_degree, first.num_degree);
    for (size_t k = 0; k <= first.num_degree; ++k) {
      assert_close(other.num[k] / first.num[0], first.num[k] / first.num[0],
                   1e-9);
    }
  }
  /* DC gains: 0.013029 rad/s per V on the own wheel, none on the others,
   * and an integrator from each voltage to its wheel angle */
  double g[36];
  size_t infinite = 0;
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, g, 36, &infinite, NULL),
                   KIWI_OK);
  double ke = 0.0023 * 60.0 / (2.0 * M_PI);
  double speed = 0.0222 / (1.7 + 0.0222 * ke / 0.127);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i == j) {
        assert_true(isinf(g[i * 3 + j]) && g[i * 3 + j] > 0);
        assert_close(g[(3 + i) * 3 + j], speed, 1e-9);
      } else {
        assert_true(isfinite(g[i * 3 + j]));
        assert_close(g[(3 + i) * 3 + j] / speed, 0.0, 1e-9);
      }
    }
  }
  assert_int_equal(infinite, 3);
  assert_true(g[9 * 3 + 1] == 0.0); /* xi' from u_2, exactly */
  kiwi_transfer_free(t);
  kiwi_lti_free(sys);
}

/* A discrete system (Octave's ZOH of the TB04CD example at 0.1 s): its
 * polynomials in z, at e^(jwT), equal Octave's freqresp. */
static void discrete_transfer(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const golden_small *g = &golden_tb04cd_zoh;
  kiwi_lti *sys = small(g);
  kiwi_transfer *t = kiwi_test_transfer(sys);
  assert_close(kiwi_transfer_ts(t), 0.1, 0);
  size_t count = sizeof tb04cd_w / sizeof tb04cd_w[0];
  for (size_t i = 0; i < 2; ++i) {
    for (size_t j = 0; j < 2; ++j) {
      kiwi_tf_view tf;
      assert_int_equal(kiwi_transfer_tf(t, i, j, &tf, NULL), KIWI_OK);
      for (size_t k = 0; k < count; ++k) {
        size_t at = (i * 2 + j) * count + k;
        double re, im;
        evaluate(&tf, cos(tb04cd_w[k] * 0.1), sin(tb04cd_w[k] * 0.1), &re, &im);
        assert_close(re, g->re[at], 1e-10);
        assert_close(im, g->im[at], 1e-10);
      }
    }
  }
  /* DC gain of a ZOH discretisation equals the continuous one */
  double dc[4];
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, dc, 4, NULL, NULL), KIWI_OK);
  assert_close(dc[0], 7.0 / 6.0, 1e-10);
  assert_close(dc[3], 2.5, 1e-10);
  kiwi_transfer_free(t);
  kiwi_lti_free(sys);
}

static void bad_arguments(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = small(&golden_tb04cd_continuous);
  kiwi_transfer *t = kiwi_test_transfer(sys);
  kiwi_zpk_view z;
  kiwi_tf_view tf;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_transfer_zpk(t, 2, 0, &z, &err), KIWI_EARG);
  assert_message_has(err.message, "channel (output 2, input 0) outside 2 x 2");
  assert_int_equal(kiwi_transfer_tf(t, 0, 5, &tf, &err), KIWI_EARG);
  assert_int_equal(kiwi_transfer_tf(t, 0, 0, NULL, &err), KIWI_EARG);
  assert_int_equal(kiwi_transfer_zpk(NULL, 0, 0, &z, &err), KIWI_EARG);
  kiwi_transfer *none = (kiwi_transfer *)&none;
  assert_int_equal(kiwi_transfer_create(&none, NULL, NULL, &err), KIWI_EARG);
  assert_null(none);
  double g[3];
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, g, 3, NULL, &err), KIWI_ESIZE);
  kiwi_transfer_free(t);
  kiwi_transfer_free(NULL);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(slicot_tb04cd_example),
      cmocka_unit_test(kiwi_tf_by_frequency_response),
      cmocka_unit_test(kiwi_paper_checks),
      cmocka_unit_test(discrete_transfer),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
