/*
 * Frequency response against Octave's freqresp and closed forms; Bode
 * magnitude, unwrapped phase, and frequencies at poles.
 */
#include <complex.h>
#include <lapacke.h>
#include <stdlib.h>

#include "golden_analysis.h"
#include "kiwi.h"
#include "test_util.h"

#ifndef KIWI_SOURCE_DIR
#error "KIWI_SOURCE_DIR must name the source tree"
#endif

/* |H - H_octave| <= tol * (largest |H_octave| of that output at that w):
 * outputs have their own units (see test_transfer.c). */
static void compare(const double *re, const double *im, const double *gre,
                    const double *gim, size_t p, size_t m, size_t count,
                    double tol, const char *what) {
  for (size_t i = 0; i < p; ++i) {
    for (size_t k = 0; k < count; ++k) {
      double row = 0.0;
      for (size_t j = 0; j < m; ++j) {
        size_t at = (i * m + j) * count + k;
        row = fmax(row, hypot(gre[at], gim[at]));
      }
      for (size_t j = 0; j < m; ++j) {
        size_t at = (i * m + j) * count + k;
        if (!(hypot(re[at] - gre[at], im[at] - gim[at]) <= tol * row)) {
          print_error("%s: H(%zu,%zu) at w[%zu] = %.17g%+.17gi, Octave "
                      "%.17g%+.17gi\n",
                      what, i, j, k, re[at], im[at], gre[at], gim[at]);
          fail();
        }
      }
    }
  }
}

static void kiwi_matches_octave(void **state) {
  (void)state;
  size_t count = sizeof kiwi_w / sizeof kiwi_w[0];
  double re[216], im[216];
  for (size_t f = 0; f < sizeof golden_kiwi / sizeof golden_kiwi[0]; ++f) {
    kiwi_lti *sys = kiwi_test_model(golden_kiwi[f].file);
    kiwi_error err = KIWI_ERROR_INIT;
    assert_int_equal(kiwi_lti_freqresp(sys, kiwi_w, count, re, im, 216, &err),
                     KIWI_OK);
    compare(re, im, golden_kiwi[f].re, golden_kiwi[f].im, 12, 3, count, 1e-10,
            golden_kiwi[f].file);
    /* M2 has no effect on xi' when the robot is symmetric (the first two
     * files): that response is rounding noise */
    for (size_t k = 0; f < 2 && k < count; ++k) {
      size_t at = (9 * 3 + 1) * count + k;
      assert_true(hypot(re[at], im[at]) <
                  1e-12 * hypot(re[at - count], im[at - count]));
    }
    kiwi_lti_free(sys);
  }
}

/* The three Kiwi models from 0.1 to 1e6 rad/s against a direct complex
 * solve of (jw I - A) X = B (LAPACK zgesv), to 1e-11 of each output's
 * largest channel at each w: the modal sum below the poles and the Schur
 * form above them, where the modal terms of the angle outputs (relative
 * degree 3) would cancel to 1e-9. */
static void kiwi_matches_direct_solve(void **state) {
  (void)state;
  const char *files[3] = {"params/ethon.csv", "params/robotino.csv",
                          "tests/data/asymmetric.csv"};
  enum { N = 121 };
  double w[N];
  static double re[36 * N], im[36 * N], dre[36 * N], dim[36 * N];
  assert_int_equal(kiwi_grid_logspace(w, N, 0.1, 1e6, NULL), KIWI_OK);
  for (int f = 0; f < 3; ++f) {
    kiwi_lti *sys = kiwi_test_model(files[f]);
    assert_int_equal(kiwi_lti_freqresp(sys, w, N, re, im, 36 * N, NULL),
                     KIWI_OK);
    const double *A = kiwi_lti_data(sys, KIWI_LTI_A),
                 *B = kiwi_lti_data(sys, KIWI_LTI_B),
                 *C = kiwi_lti_data(sys, KIWI_LTI_C);
    for (int k = 0; k < N; ++k) {
      double complex M[81], X[27];
      lapack_int piv[9];
      for (int i = 0; i < 9; ++i) {
        for (int j = 0; j < 9; ++j) {
          M[i * 9 + j] =
              (i == j ? w[k] * (double complex)I : 0.0) - A[i * 9 + j];
        }
        for (int j = 0; j < 3; ++j) {
          X[i * 3 + j] = B[i * 3 + j];
        }
      }
      assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, 9, 3, M, 9, piv, X, 3),
                       0);
      for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 3; ++j) {
          double complex g = 0.0;
          for (int l = 0; l < 9; ++l) {
            g += C[i * 9 + l] * X[l * 3 + j];
          }
          dre[(i * 3 + j) * N + k] = creal(g);
          dim[(i * 3 + j) * N + k] = cimag(g);
        }
      }
    }
    compare(re, im, dre, dim, 12, 3, N, 1e-11, files[f]);
    kiwi_lti_free(sys);
  }
}

/* kiwi_freqresp_bode's own logarithm and arctangent (four points at a
 * time, no libm) against libm's log10 and atan2 on 40000 points spread
 * over 300 decades and every octant, with zeros, infinities and tiny or
 * huge powers among them (which take libm itself). */
static void bode_points_match_libm(void **state) {
  (void)state;
  enum { N = 40000 };
  static double re[N], im[N], mag[N], raw[N];
  unsigned seed = 12345u;
  for (int k = 0; k < N; ++k) {
    seed = seed * 1103515245u + 12345u;
    double u = (double)(seed >> 8) / 16777216.0;
    seed = seed * 1103515245u + 12345u;
    double v = (double)(seed >> 8) / 16777216.0;
    double size = pow(10.0, -150.0 + 300.0 * u);
    double angle = 2.0 * M_PI * v - M_PI;
    re[k] = size * cos(angle);
    im[k] = size * sin(angle);
  }
  const double special[][2] = {
      {0.0, 0.0},   {0.0, 1.0},      {-1.0, 0.0},
      {1e-200, 0},  {1e200, 1},      {(double)INFINITY, 1.0},
      {-1.0, -0.0}, {1.0, 1.0},      {-1.0, 1.0},
      {3.0, -4.0},  {1e-160, 1e-160}};
  for (size_t q = 0; q < sizeof special / sizeof special[0]; ++q) {
    re[100 + 7 * q] = special[q][0];
    im[100 + 7 * q] = special[q][1];
  }
  assert_int_equal(kiwi_freqresp_bode(re, im, N, 1, mag, raw, N, NULL),
                   KIWI_OK);
  for (int k = 0; k < N; ++k) { /* one "pair": phases unwrapped, so wrap */
    double power = re[k] * re[k] + im[k] * im[k];
    double want =
        power > 1e-300 && power < 1e300
            ? 10.0 * log10(power)
            : (hypot(re[k], im[k]) > 0.0 ? 20.0 * log10(hypot(re[k], im[k]))
                                         : -(double)INFINITY);
    if (isinf(want)) {
      assert_true(mag[k] == want);
    } else {
      assert_true(fabs(mag[k] - want) <= 1e-14 * fmax(1.0, fabs(want)));
    }
    double phase = atan2(im[k], re[k]) * 180.0 / M_PI;
    double wrapped = raw[k] - 360.0 * round((raw[k] - phase) / 360.0);
    assert_true(fabs(wrapped - phase) <= 1e-12 * fmax(1.0, fabs(phase)));
  }
}

static void small_systems_match_octave(void **state) {
  (void)state;
  const golden_small *cases[2] = {&golden_tb04cd_continuous,
                                  &golden_tb04cd_zoh};
  size_t count = sizeof tb04cd_w / sizeof tb04cd_w[0];
  double re[20], im[20];
  for (int c = 0; c < 2; ++c) {
    kiwi_lti *sys = NULL;
    assert_int_equal(kiwi_lti_create(&sys, 3, 2, 2, cases[c]->ts, cases[c]->A,
                                     cases[c]->B, cases[c]->C, cases[c]->D,
                                     NULL),
                     KIWI_OK);
    assert_int_equal(kiwi_lti_freqresp(sys, tb04cd_w, count, re, im, 20, NULL),
                     KIWI_OK);
    compare(re, im, cases[c]->re, cases[c]->im, 2, 2, count, 1e-10,
            c ? "TB04CD example, ZOH" : "TB04CD example");
    kiwi_lti_free(sys);
  }
}

/* 1 / (s + 1)^3 as a chain of three lags: |H| = (1 + w^2)^(-3/2),
 * phase = -3 atan(w), which passes -180 degrees near w = 1.73: the
 * unwrapped phase must go on to -270, not jump to +90. */
static void bode_closed_form(void **state) {
  (void)state;
  const double A[9] = {-1, 0, 0, 1, -1, 0, 0, 1, -1};
  const double B[3] = {1, 0, 0}, C[3] = {0, 0, 1};
  kiwi_lti *sys = NULL;
  assert_int_equal(kiwi_lti_create(&sys, 3, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  double w[50], mag[50], phase[50];
  assert_int_equal(kiwi_grid_logspace(w, 50, 0.01, 100.0, NULL), KIWI_OK);
  assert_close(w[0], 0.01, 0);
  assert_close(w[49], 100.0, 0);
  assert_close(w[1] / w[0], w[49] / w[48], 1e-12);
  assert_int_equal(kiwi_lti_bode(sys, w, 50, mag, phase, 50, NULL), KIWI_OK);
  for (int k = 0; k < 50; ++k) {
    assert_close(mag[k], -30.0 * log10(1.0 + w[k] * w[k]), 1e-12);
    assert_close(phase[k], -3.0 * atan(w[k]) * 180.0 / M_PI, 1e-12);
  }
  assert_true(phase[49] < -260.0);
  kiwi_lti_free(sys);
}

/* A frequency at a pole, and bad grids. */
static void poles_and_bad_grids(void **state) {
  (void)state;
  kiwi_lti *sys = kiwi_test_model("params/ethon.csv");
  double re[36 * 2], im[36 * 2];
  kiwi_error err = KIWI_ERROR_INIT;
  const double at_zero[2] = {1.0, 0.0};
  assert_int_equal(kiwi_lti_freqresp(sys, at_zero, 2, re, im, 72, &err),
                   KIWI_ESINGULAR);
  assert_message_has(err.message, "kiwi_lti_freqresp: w = 0 rad/s is "
                                  "(numerically) a pole of the system");
  const double negative[1] = {-1.0};
  assert_int_equal(kiwi_lti_freqresp(sys, negative, 1, re, im, 36, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "w[0] = -1: frequencies must be finite and "
                                  ">= 0 rad/s");
  const double nan[1] = {(double)NAN};
  assert_int_equal(kiwi_lti_freqresp(sys, nan, 1, re, im, 36, &err), KIWI_EARG);
  const double one[1] = {1.0};
  assert_int_equal(kiwi_lti_freqresp(sys, one, 1, re, im, 35, &err),
                   KIWI_ESIZE);
  assert_message_has(err.message,
                     "kiwi_lti_freqresp: re holds 35 doubles, 36 needed");
  assert_int_equal(kiwi_lti_freqresp(sys, one, 1, NULL, NULL, 0, &err), 36);
  assert_int_equal(kiwi_lti_bode(sys, one, 1, NULL, NULL, 0, &err), 36);
  assert_int_equal(kiwi_lti_bode(sys, one, 1, re, NULL, 36, &err), KIWI_EARG);
  assert_message_has(err.message,
                     "kiwi_lti_bode: phase_deg is NULL with capacity 36");
  assert_int_equal(kiwi_lti_freqresp(sys, one, 0, re, im, 36, &err), KIWI_EARG);
  assert_int_equal(kiwi_lti_freqresp(sys, one, 1, NULL, im, 36, &err),
                   KIWI_EARG);
  assert_int_equal(kiwi_lti_bode(sys, one, 1, NULL, im, 36, &err), KIWI_EARG);
  double w[3];
  assert_int_equal(kiwi_grid_logspace(w, 3, 0.0, 1.0, &err), KIWI_EARG);
  assert_message_has(err.message, "need 0 < w_min <= w_max");
  assert_int_equal(kiwi_grid_logspace(w, 3, 10.0, 1.0, &err), KIWI_EARG);
  assert_int_equal(kiwi_grid_logspace(w, 0, 1.0, 10.0, &err), KIWI_EARG);
  assert_int_equal(kiwi_grid_logspace(w, 1, 2.0, 10.0, &err), KIWI_OK);
  assert_close(w[0], 2.0, 0);
  kiwi_lti_free(sys);
  /* a discrete integrator: z = 1 is reached at w = 0 and w = 2 pi / T */
  const double A[1] = {1.0}, B[1] = {1.0}, C[1] = {1.0};
  assert_int_equal(kiwi_lti_create(&sys, 1, 1, 1, 0.5, A, B, C, NULL, NULL),
                   KIWI_OK);
  const double around[1] = {4.0 * M_PI};
  assert_int_equal(kiwi_lti_freqresp(sys, around, 1, re, im, 1, &err),
                   KIWI_ESINGULAR);
  const double half[1] = {M_PI / 0.5}; /* z = -1: H = 1 / (z - 1) = -0.5 */
  assert_int_equal(kiwi_lti_freqresp(sys, half, 1, re, im, 1, &err), KIWI_OK);
  assert_close(re[0], -0.5, 1e-12);
  assert_close(im[0], 0.0, 1e-12);
  kiwi_lti_free(sys);
}

static void bode_of_zero_response(void **state) {
  (void)state;
  const double re[3] = {0.0, -1.0, -1.0}, im[3] = {0.0, 0.1, -0.1};
  double mag[3], phase[3];
  assert_int_equal(kiwi_freqresp_bode(re, im, 1, 3, mag, phase, 3, NULL),
                   KIWI_OK);
  assert_true(isinf(mag[0]) && mag[0] < 0);
  assert_close(phase[0], 0.0, 0);
  double angle = atan2(0.1, -1.0) * 180.0 / M_PI; /* 174.3 degrees */
  assert_close(mag[1], 10.0 * log10(1.01), 1e-14);
  assert_close(phase[1], angle, 1e-12);
  assert_close(phase[2], 360.0 - angle, 1e-12); /* past 180, not -174.3 */
  const double first[1] = {-1.0}, zero[1] = {0.0};
  assert_int_equal(kiwi_freqresp_bode(first, zero, 1, 1, mag, phase, 3, NULL),
                   KIWI_OK);
  assert_close(phase[0], 180.0, 0); /* the first point is in (-180, 180] */
}

/* The automatic range: a decade either side of the roots' natural
 * frequencies, capped at pi / T for a discrete system. */
static void automatic_range(void **state) {
  (void)state;
  const double a[1] = {-5.0}, b[1] = {5.0}, c[1] = {1.0}, d[1] = {2.0};
  kiwi_lti *lag = NULL, *gain = NULL, *sampled = NULL;
  assert_int_equal(kiwi_lti_create(&lag, 1, 1, 1, 0.0, a, b, c, NULL, NULL),
                   KIWI_OK);
  double lo = 0, hi = 0;
  assert_int_equal(kiwi_lti_frequency_range(lag, &lo, &hi, NULL), KIWI_OK);
  assert_close(lo, 0.1, 1e-15);
  assert_close(hi, 100.0, 1e-13);
  assert_int_equal(kiwi_lti_c2d(&sampled, lag, 0.1, NULL, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_frequency_range(sampled, &lo, &hi, NULL), KIWI_OK);
  assert_close(hi, M_PI / 0.1, 1e-13); /* the Nyquist frequency */
  assert_close(lo, M_PI / 100.0, 1e-13);
  assert_int_equal(
      kiwi_lti_create(&gain, 0, 1, 1, 0.0, NULL, NULL, NULL, d, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_frequency_range(gain, &lo, &hi, NULL), KIWI_OK);
  assert_close(lo, 0.1, 1e-15);
  assert_close(hi, 10.0, 1e-14);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_frequency_range(gain, NULL, &hi, &err), KIWI_EARG);
  assert_message_has(err.message, "kiwi_lti_frequency_range: w_min is NULL");
  kiwi_lti_free(gain);
  kiwi_lti_free(sampled);
  kiwi_lti_free(lag);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(automatic_range),
      cmocka_unit_test(kiwi_matches_octave),
      cmocka_unit_test(kiwi_matches_direct_solve),
      cmocka_unit_test(bode_points_match_libm),
      cmocka_unit_test(small_systems_match_octave),
      cmocka_unit_test(bode_closed_form),
      cmocka_unit_test(poles_and_bad_grids),
      cmocka_unit_test(bode_of_zero_response),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
