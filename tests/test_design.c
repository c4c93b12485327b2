/*
 * Controller and estimator design: LQR, LQE, pole placement, LQI and LQG
 * against closed forms, the peers' own test vectors (python-control's
 * statefbk_test.py, Octave's care/dare/place/kalman BIST blocks) and
 * SciPy's Riccati solvers on the Ethon (tests/reference/design_reference.py
 * made golden_design.h); every bad input with its message.
 */
#include <stdlib.h>

#include "kiwi.h"
#include "test_util.h"
#include "needs_slicot.h"
/* after test_util.h, which brings math.h (INFINITY, NAN) */
#include "golden_design.h"

/* ||actual - expected||_F <= tol ||expected||_F: matrices, norm-wise. */
static void assert_normwise(const double *actual, const double *expected,
                            size_t count, double tol, const char *what) {
  double diff = 0.0, size = 0.0;
  for (size_t k = 0; k < count; ++k) {
    diff += (actual[k] - expected[k]) * (actual[k] - expected[k]);
    size += expected[k] * expected[k];
  }
  if (!(sqrt(diff) <= tol * sqrt(size))) {
    print_error("%s: relative error %.3g > %.3g\n", what,
                sqrt(diff) / sqrt(size), tol);
    fail();
  }
}

static kiwi_lti *system_of(size_t n, size_t m, size_t p, double ts,
                           const double *A, const double *B, const double *C) {
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  if (kiwi_lti_create(&sys, n, m, p, ts, A, B, C, NULL, &err) != KIWI_OK) {
    print_error("%s\n", err.message);
    fail();
  }
  return sys;
}

/* python-control's test_LQR_integrator and test_DLQR_3args, and the double
 * integrator's closed form K = [1, sqrt 3], S = [[sqrt 3, 1], [1, sqrt 3]]. */
static void lqr_closed_forms(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double zero = 0.0, one = 1.0, q = 10.0, r = 2.0;
  kiwi_lti *integrator = system_of(1, 1, 1, 0.0, &zero, &one, &one);
  double K = 0, S = 0, pole[2];
  kiwi_riccati_report report = KIWI_RICCATI_REPORT_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_lqr(integrator, &q, &r, NULL, &K, 1, &S, 1, pole, 1,
                                &report, &err),
                   KIWI_OK);
  assert_close(S, sqrt(20.0), 1e-14);
  assert_close(K, sqrt(20.0) / 2.0, 1e-14);
  assert_close(pole[0], -sqrt(5.0), 1e-14);
  assert_true(report.residual < 1e-14);
  kiwi_lti *dintegrator = system_of(1, 1, 1, 0.1, &zero, &one, &one);
  assert_int_equal(kiwi_lti_lqr(dintegrator, &q, &r, NULL, &K, 1, &S, 1, pole,
                                1, &report, &err),
                   KIWI_OK);
  assert_close(S, 10.0, 1e-14); /* dlqr of A = 0: S = Q, K = 0 */
  assert_close(K, 0.0, 1e-14);
  assert_close(pole[0], 0.0, 1e-14);
  const double A[4] = {0, 1, 0, 0}, B[2] = {0, 1}, C[2] = {1, 0};
  const double I2[4] = {1, 0, 0, 1};
  kiwi_lti *double_integrator = system_of(2, 1, 1, 0.0, A, B, C);
  double K2[2], S2[4];
  assert_int_equal(kiwi_lti_lqr(double_integrator, I2, &one, NULL, K2, 2, S2, 4,
                                NULL, 0, NULL, &err),
                   KIWI_OK);
  const double K2e[2] = {1.0, sqrt(3.0)};
  const double S2e[4] = {sqrt(3.0), 1.0, 1.0, sqrt(3.0)};
  assert_normwise(K2, K2e, 2, 1e-14, "double integrator K");
  assert_normwise(S2, S2e, 4, 1e-14, "double integrator S");
  /* the size query */
  assert_int_equal(kiwi_lti_lqr(double_integrator, I2, &one, NULL, NULL, 0,
                                NULL, 0, NULL, 0, NULL, &err),
                   2);
  kiwi_lti_free(double_integrator);
  kiwi_lti_free(dintegrator);
  kiwi_lti_free(integrator);
}

/* Octave's care and dare BIST systems (its 1e-4 asserts, here to 1e-10
 * against SciPy), and a cross term N: the LQR of (A, B, Q, R, N) equals
 * that of (A - B R^-1 N', B, Q - N R^-1 N', R) with K + R^-1 N'. */
static void lqr_against_peers(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double a[4] = {-3, 2, 1, 1}, b[2] = {0, 1}, c[2] = {1, -1};
  const double Q[4] = {1, -1, -1, 1}, R = 3;
  kiwi_lti *sys = system_of(2, 1, 1, 0.0, a, b, c);
  double K[2], S[4];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_lqr(sys, Q, &R, NULL, K, 2, S, 4, NULL, 0, NULL, &err), KIWI_OK);
  assert_normwise(S, octave_care_x, 4, 1e-10, "care x");
  assert_normwise(K, octave_care_g, 2, 1e-10, "care g");
  const double xe[4] = {0.5895, 1.8216, 1.8216, 8.8188};
  assert_array_close(S, xe, 4, 1e-4); /* Octave's own figures */
  kiwi_lti_free(sys);
  const double ad[4] = {0.4, 1.7, 0.9, 3.8}, bd[2] = {0.8, 2.1};
  sys = system_of(2, 1, 1, 1.0, ad, bd, c);
  assert_int_equal(
      kiwi_lti_lqr(sys, Q, &R, NULL, K, 2, S, 4, NULL, 0, NULL, &err), KIWI_OK);
  assert_normwise(S, octave_dare_x, 4, 1e-10, "dare x");
  assert_normwise(K, octave_dare_g, 2, 1e-10, "dare g");
  const double ge[2] = {0.4092, 1.7283};
  assert_array_close(K, ge, 2, 2e-4);
  kiwi_lti_free(sys);
  /* the cross term */
  const double A[4] = {0, 1, -2, -3}, B[2] = {0, 1}, Qn[4] = {4, 1, 1, 2};
  const double N[2] = {0.5, 0.25}, Rn = 1.0;
  sys = system_of(2, 1, 1, 0.0, A, B, c);
  double Kn[2];
  assert_int_equal(
      kiwi_lti_lqr(sys, Qn, &Rn, N, Kn, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_OK);
  const double At[4] = {0, 1, -2 - 0.5, -3 - 0.25};
  const double Qt[4] = {4 - 0.25, 1 - 0.125, 1 - 0.125, 2 - 0.0625};
  kiwi_lti *shifted = system_of(2, 1, 1, 0.0, At, B, c);
  double Kt[2];
  assert_int_equal(
      kiwi_lti_lqr(shifted, Qt, &Rn, NULL, Kt, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_OK);
  const double expect[2] = {Kt[0] + 0.5, Kt[1] + 0.25};
  assert_normwise(Kn, expect, 2, 1e-12, "cross term");
  kiwi_lti_free(shifted);
  kiwi_lti_free(sys);
}

/* Hard benchmarks with closed forms (issue 23, items 2 and 4): CAREX 2.4
 * at eps = 1e-7, where a Newton step on a residual of rounding noise had
 * moved S11 2.4e-9 off (SciPy and Octave: 6e-11); a weight of 1e-14 on
 * an unstable mode, which was dropped as zero before the detectability
 * test; CAREX 2.6 at eps = 1e7, whose unstable mode is weighted by 1e-7
 * of ||Q||. Exact solutions from Benner, Laub and Mehrmann's carex.m. */
static void riccati_benchmarks(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_error err = KIWI_ERROR_INIT;
  const double e = 1e-7, I2[4] = {1, 0, 0, 1};
  const double A24[4] = {1 + e, 1, 1, 1 + e}, Q24[4] = {e * e, 0, 0, e * e};
  kiwi_lti *sys = system_of(2, 2, 2, 0.0, A24, I2, I2);
  double K[9], S[9], poles[6];
  assert_int_equal(
      kiwi_lti_lqr(sys, Q24, I2, NULL, K, 4, S, 4, poles, 2, NULL, &err),
      KIWI_OK);
  double d1 = e + 1.0;
  double x1 = (2.0 * d1 + sqrt(2.0 * d1 * d1 + 2.0) + sqrt(2.0) * e) / 2.0;
  double x2 = x1 / (x1 - d1);
  assert_close(S[0], x1, 2e-10); /* 2.4e-9 before */
  assert_close(S[1], x2, 2e-10);
  assert_close(S[3], x1, 2e-10);
  /* the slow closed-loop pole, -sqrt(2) e to first order: 7 % off before */
  double slow = fabs(poles[0]) < fabs(poles[2]) ? poles[0] : poles[2];
  assert_true(fabs(slow + sqrt(2.0) * e) < 0.01 * sqrt(2.0) * e);
  kiwi_lti_free(sys);
  const double A4[4] = {1, 0, 0, -1}, Q4[4] = {1e-14, 0, 0, 1};
  sys = system_of(2, 2, 2, 0.0, A4, I2, I2);
  assert_int_equal(
      kiwi_lti_lqr(sys, Q4, I2, NULL, K, 4, S, 4, NULL, 0, NULL, &err),
      KIWI_OK);
  assert_close(S[0], 1.0 + sqrt(1.0 + 1e-14), 1e-15);
  assert_close(S[3], sqrt(2.0) - 1.0, 1e-15);
  assert_close(S[1], 0.0, 1e-15);
  kiwi_lti_free(sys);
  /* CAREX 2.6: C = I - 2/3 ones (orthogonal), A = d C diag(1, 2, 3) C,
   * B = I, R = d I, Q = C diag(1/d, 1, d) C */
  const double d = 1e7, I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double Cm[9], A26[9], Q26[9], R26[9], X26[9];
  const double x[3] = {d * d + sqrt(1.0 + d * d * d * d),
                       2.0 * d * d + sqrt(d + 4.0 * d * d * d * d),
                       3.0 * d * d + d * sqrt(1.0 + 9.0 * d * d)};
  const double a[3] = {1.0, 2.0, 3.0}, q[3] = {1.0 / d, 1.0, d};
  for (int k = 0; k < 9; ++k) {
    Cm[k] = I3[k] - 2.0 / 3.0;
    R26[k] = d * I3[k];
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sa = 0.0, sq = 0.0, sx = 0.0;
      for (int k = 0; k < 3; ++k) {
        sa += Cm[i * 3 + k] * a[k] * Cm[k * 3 + j];
        sq += Cm[i * 3 + k] * q[k] * Cm[k * 3 + j];
        sx += Cm[i * 3 + k] * x[k] * Cm[k * 3 + j];
      }
      A26[i * 3 + j] = d * sa;
      Q26[i * 3 + j] = sq;
      X26[i * 3 + j] = sx;
    }
  }
  for (int i = 0; i < 3; ++i) { /* exactly symmetric */
    for (int j = 0; j < i; ++j) {
      Q26[i * 3 + j] = Q26[j * 3 + i];
    }
  }
  sys = system_of(3, 3, 3, 0.0, A26, I3, I3);
  assert_int_equal(
      kiwi_lti_lqr(sys, Q26, R26, NULL, K, 9, S, 9, NULL, 0, NULL, &err),
      KIWI_OK);
  assert_normwise(S, X26, 9, 1e-12, "CAREX 2.6 X");
  kiwi_lti_free(sys);
}

/* The Ethon: LQR and discrete LQR with Q = I, R = I against SciPy, to
 * 1e-10, with a small residual and a stable closed loop. */
static void ethon_lqr(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *sys = kiwi_test_model(NULL), *d = NULL;
  assert_int_equal(kiwi_lti_c2d(&d, sys, 0.001, NULL, NULL), KIWI_OK);
  double Q[81] = {0}, R[9] = {0}, K[27], S[81], poles[18];
  for (int k = 0; k < 9; ++k) {
    Q[k * 10] = 1.0;
  }
  for (int k = 0; k < 3; ++k) {
    R[k * 4] = 1.0;
  }
  kiwi_riccati_report report = KIWI_RICCATI_REPORT_INIT;
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_lqr(sys, Q, R, NULL, K, 27, S, 81, poles, 9, &report, &err),
      KIWI_OK);
  assert_normwise(K, ethon_lqr_k, 27, 1e-10, "Ethon K");
  assert_normwise(S, ethon_lqr_s, 81, 1e-10, "Ethon S");
  assert_true(report.residual < 1e-13); /* 3e-11 before the refinement */
  for (int k = 0; k < 9; ++k) {
    assert_true(poles[2 * k] < 0.0);
  }
  assert_int_equal(
      kiwi_lti_lqr(d, Q, R, NULL, K, 27, S, 81, poles, 9, &report, &err),
      KIWI_OK);
  assert_normwise(K, ethon_dlqr_k, 27, 1e-10, "Ethon discrete K");
  assert_normwise(S, ethon_dlqr_s, 81, 1e-10, "Ethon discrete S");
  for (int k = 0; k < 9; ++k) {
    assert_true(hypot(poles[2 * k], poles[2 * k + 1]) < 1.0);
  }
  kiwi_lti_free(d);
  kiwi_lti_free(sys);
}

/* python-control's test_LQE (A = 0, G = 0.1, C = 1, Qn = 10, Rn = 2: P =
 * sqrt(G Qn G Rn), L = P / Rn), Octave's kalman BIST (L = 0.25 for -2, 1,
 * 1, 3 with unit noise: D enters nothing), and the Ethon against SciPy:
 * continuous, discrete predictor and filter. */
static void kalman_gains(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double zero = 0.0, one = 1.0, G = 0.1, Qn = 10.0, Rn = 2.0;
  kiwi_lti *sys = system_of(1, 1, 1, 0.0, &zero, &one, &one);
  double L = 0, P = 0, pole[2];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_kalman(sys, &Qn, &Rn, NULL,
                      &(kiwi_kalman_options){KIWI_KALMAN_OPTIONS_VERSION, &G, 1,
                                             KIWI_KALMAN_PREDICTOR},
                      &L, 1, &P, 1, pole, 1, NULL, &err),
      KIWI_OK);
  assert_close(P, sqrt(0.1 * 10.0 * 0.1 * 2.0), 1e-14);
  assert_close(L, sqrt(0.2) / 2.0, 1e-14);
  assert_close(pole[0], -sqrt(0.2) / 2.0, 1e-14);
  kiwi_lti_free(sys);
  const double a = -2.0, d = 3.0;
  kiwi_lti *octave = NULL;
  assert_int_equal(
      kiwi_lti_create(&octave, 1, 1, 1, 0.0, &a, &one, &one, &d, NULL),
      KIWI_OK);
  assert_int_equal(kiwi_lti_kalman(octave, &one, &one, NULL, NULL, &L, 1, NULL,
                                   0, NULL, 0, NULL, &err),
                   KIWI_OK);
  assert_close(L, sqrt(5.0) - 2.0, 1e-14); /* Octave says 0.25 to 1e-2 */
  kiwi_lti_free(octave);
  kiwi_lti *ethon = kiwi_test_model(NULL), *dz = NULL;
  assert_int_equal(kiwi_lti_c2d(&dz, ethon, 0.001, NULL, NULL), KIWI_OK);
  double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, R12[144] = {0};
  for (int k = 0; k < 12; ++k) {
    R12[k * 13] = 1e-4;
  }
  double Lk[108], Pk[81];
  assert_int_equal(kiwi_lti_kalman(ethon, I3, R12, NULL, NULL, Lk, 108, Pk, 81,
                                   NULL, 0, NULL, &err),
                   KIWI_OK);
  assert_normwise(Lk, ethon_lqe_l, 108, 1e-10, "Ethon L");
  assert_normwise(Pk, ethon_lqe_p, 81, 1e-10, "Ethon P");
  assert_int_equal(kiwi_lti_kalman(dz, I3, R12, NULL, NULL, Lk, 108, Pk, 81,
                                   NULL, 0, NULL, &err),
                   KIWI_OK);
  assert_normwise(Lk, ethon_dlqe_predictor, 108, 1e-10, "Ethon predictor");
  assert_normwise(Pk, ethon_dlqe_p, 81, 1e-10, "Ethon discrete P");
  assert_int_equal(
      kiwi_lti_kalman(dz, I3, R12, NULL,
                      &(kiwi_kalman_options){KIWI_KALMAN_OPTIONS_VERSION, NULL,
                                             0, KIWI_KALMAN_FILTER},
                      Lk, 108, NULL, 0, NULL, 0, NULL, &err),
      KIWI_OK);
  assert_normwise(Lk, ethon_dlqe_filter, 108, 1e-10, "Ethon filter");
  assert_string_equal(kiwi_kalman_form_name(KIWI_KALMAN_FILTER), "filter");
  assert_string_equal(kiwi_kalman_form_name((kiwi_kalman_form)7), "unknown");
  kiwi_lti_free(dz);
  kiwi_lti_free(ethon);
}

/* Each request met by its own eigenvalue of A - B K (the nearest not yet
 * taken) to tol, relative to max(1, |request|); sorting both and pairing
 * by position would mismatch poles that share a real part. */
static void assert_placed(const kiwi_lti *sys, const double *want, size_t n,
                          double tol) {
  double K[32], got[18];
  int taken[9] = {0};
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_place(sys, want, n, K, 32, got, 9, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  for (size_t k = 0; k < n; ++k) {
    size_t best = 0;
    double distance = (double)INFINITY;
    for (size_t l = 0; l < n; ++l) {
      double d =
          hypot(got[2 * l] - want[2 * k], got[2 * l + 1] - want[2 * k + 1]);
      if (!taken[l] && d < distance) {
        distance = d;
        best = l;
      }
    }
    taken[best] = 1;
    double scale = fmax(1.0, hypot(want[2 * k], want[2 * k + 1]));
    if (!(distance <= tol * scale)) {
      print_error("pole %zu (%g%+gi): nearest %g%+gi, off by %g > %g\n", k,
                  want[2 * k], want[2 * k + 1], got[2 * best],
                  got[2 * best + 1], distance, tol * scale);
      fail();
    }
  }
}

/* Octave's place BIST (K = [3.5, 3.5] exactly), python-control's
 * testPlace (SciPy's example, 2 inputs) and its place_varga cases,
 * continuous and discrete; a pole repeated beyond rank B is refused. */
static void pole_placement(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double A[4] = {0, 1, 3, 2}, B[2] = {0, 1}, C[2] = {2, 1};
  kiwi_lti *sys = system_of(2, 1, 1, 0.0, A, B, C);
  const double want[4] = {-1, 0, -0.5, 0};
  double K[2];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_lti_place(sys, want, 2, K, 2, NULL, 0, &err), KIWI_OK);
  assert_close(K[0], 3.5, 1e-14);
  assert_close(K[1], 3.5, 1e-14);
  kiwi_lti_free(sys);
  const double As[16] = {1.380,  -0.2077, 6.715, -5.676, -0.5814, -4.290,
                         0,      0.6750,  1.067, 4.273,  -6.654,  5.893,
                         0.0480, 4.273,   1.343, -2.104};
  const double Bs[8] = {0, 5.679, 1.136, 1.136, 0, 0, -3.146, 0};
  const double Cs[4] = {1, 0, 0, 0};
  sys = system_of(4, 2, 1, 0.0, As, Bs, Cs);
  const double scipy[8] = {-0.5, 1, -0.5, -1, -5.0566, 0, -8.6659, 0};
  assert_placed(sys, scipy, 4, 1e-10);
  const double repeated[8] = {-0.5, 0, -0.5, 0, -0.5, 0, -8.6659, 0};
  double K4[8];
  assert_int_equal(kiwi_lti_place(sys, repeated, 4, K4, 8, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "requested 3 times, more than rank B = 2");
  kiwi_lti_free(sys);
  const double Av[4] = {1, -2, 3, -4}, Bv[2] = {5, 7};
  sys = system_of(2, 1, 1, 0.0, Av, Bv, C);
  const double double_pole[4] = {-2, 0, -2, 0};
  assert_placed(sys, double_pole, 2, 1e-7); /* a Jordan block: sqrt(eps) */
  kiwi_lti_free(sys);
  const double Ar[4] = {0, 1, 100, 0}, Br[2] = {0, 1};
  sys = system_of(2, 1, 1, 0.0, Ar, Br, C);
  const double pair[4] = {-20, 10, -20, -10};
  assert_placed(sys, pair, 2, 1e-12);
  kiwi_lti_free(sys);
  const double Ad[4] = {1, 0, 0, 0.5}, Bd[2] = {5, 7};
  sys = system_of(2, 1, 1, 1.0, Ad, Bd, C);
  const double inside[4] = {0.5, 0, 0.2, 0};
  assert_placed(sys, inside, 2, 1e-12);
  const double lonely[4] = {0.5, 0.1, 0.2, 0};
  assert_int_equal(kiwi_lti_place(sys, lonely, 2, K, 2, NULL, 0, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "its conjugate must follow it");
  assert_int_equal(kiwi_lti_place(sys, inside, 1, K, 2, NULL, 0, &err),
                   KIWI_ECOUNT);
  kiwi_lti_free(sys);
  /* the Ethon: nine poles near the open loop's are placed; nine far from
   * them need a gain of 1e19 (Octave's place, also SB01BD, returns it
   * silently): refused as ill-conditioned */
  kiwi_lti *ethon = kiwi_test_model(NULL);
  const double nine[18] = {-5, 0,   -6, 0,     -7, 0,     -40, 0,     -45,
                           0,  -50, 0,  -8000, 0,  -8500, 0,   -9000, 0};
  double Ke[27];
  assert_int_equal(kiwi_lti_place(ethon, nine, 9, Ke, 27, NULL, 0, &err),
                   KIWI_OK);
  const double wild[18] = {-5, 0,   -6, 0,    -7, 0,     -20, 5,     -20,
                           -5, -25, 0,  -900, 0,  -1000, 0,   -1100, 0};
  /* whether SB01BD lands it depends on the BLAS's rounding; what must not
   * depend on it: an answer is right, or refused as ill-conditioned */
  double got[18];
  int status = kiwi_lti_place(ethon, wild, 9, Ke, 27, got, 9, &err);
  if (status == KIWI_OK) {
    assert_placed(ethon, wild, 9, 1e-6);
  } else {
    assert_int_equal(status, KIWI_ENUMERIC);
    assert_message_has(err.message, "the placement is ill-conditioned");
  }
  /* issue 23: poles that share a real part (the triple integrator with
   * -1+-1i and -1: K = [2, 4, 3], the coefficients of (s + 1)(s^2 + 2 s +
   * 2)), SciPy's test_tricky_B (B square, then one column of it), a
   * deadbeat design (Octave's acker: K = [100, 15]), and poles so far out
   * of range that SB01BD loses them, said as such */
  const double A3[9] = {0, 1, 0, 0, 0, 1, 0, 0, 0}, B3[3] = {0, 0, 1};
  kiwi_lti *triple = system_of(3, 1, 1, 0.0, A3, B3, B3);
  const double shared[6] = {-1, 1, -1, -1, -1, 0};
  double K3[3];
  assert_int_equal(kiwi_lti_place(triple, shared, 3, K3, 3, NULL, 0, &err),
                   KIWI_OK);
  const double K3e[3] = {2, 4, 3};
  assert_array_close(K3, K3e, 3, 1e-14);
  assert_placed(triple, shared, 3, 1e-14);
  kiwi_lti_free(triple);
  const double Bsq[16] = {0, 5.679, 1, 2, 1.136,  1.136, 3, 4,
                          0, 0,     5, 6, -3.146, 0,     7, 8};
  kiwi_lti *square = system_of(4, 4, 1, 0.0, As, Bsq, Cs);
  const double real4[8] = {-0.2, 0, -0.5, 0, -5.0566, 0, -8.6659, 0};
  assert_placed(square, real4, 4, 1e-12);
  const double mixed[8] = {-2, 1, -2, -1, -3, 0, -2, 0};
  assert_placed(square, mixed, 4, 1e-12);
  kiwi_lti_free(square);
  const double Bcol[4] = {0, 1.136, 0, -3.146};
  kiwi_lti *column = system_of(4, 1, 1, 0.0, As, Bcol, Cs);
  assert_placed(column, mixed, 4, 1e-10);
  kiwi_lti_free(column);
  const double Adb[4] = {1, 0.1, 0, 1}, Bdb[2] = {0.005, 0.1};
  kiwi_lti *deadbeat = system_of(2, 1, 1, 0.1, Adb, Bdb, C);
  const double origin[4] = {0, 0, 0, 0};
  double Kdb[2];
  assert_int_equal(kiwi_lti_place(deadbeat, origin, 2, Kdb, 2, NULL, 0, &err),
                   KIWI_OK);
  assert_close(Kdb[0], 100.0, 1e-12);
  assert_close(Kdb[1], 15.0, 1e-12);
  kiwi_lti_free(deadbeat);
  const double Ai[4] = {0, 1, 0, 0}, Bi[2] = {0, 1};
  kiwi_lti *integrators = system_of(2, 1, 1, 0.0, Ai, Bi, C);
  const double far[4] = {-1e20, 0, -2e20, 0};
  assert_int_equal(kiwi_lti_place(integrators, far, 2, K, 2, NULL, 0, &err),
                   KIWI_ENUMERIC);
  assert_message_has(err.message, "the requested poles are out of range");
  kiwi_lti_free(integrators);
  /* an uncontrollable mode is reported, whatever the rounding */
  const double Au[4] = {-1, 0, 0, 2}, Bu[2] = {1, 0};
  kiwi_lti *stuck = system_of(2, 1, 1, 0.0, Au, Bu, C);
  const double two[4] = {-3, 0, -4, 0};
  assert_int_equal(kiwi_lti_place(stuck, two, 2, K, 2, NULL, 0, &err),
                   KIWI_ENUMERIC);
  assert_message_has(err.message, "uncontrollable");
  kiwi_lti_free(stuck);
  kiwi_lti_free(ethon);
}

/* The Ethon without its wheel angles: states 3..8 (speeds, currents),
 * outputs 9..11 (the body velocities), which nothing else feeds back. */
static kiwi_lti *ethon_speeds(void) {
  kiwi_lti *full = kiwi_test_model(NULL);
  const double *A = kiwi_lti_data(full, KIWI_LTI_A);
  const double *B = kiwi_lti_data(full, KIWI_LTI_B);
  const double *C = kiwi_lti_data(full, KIWI_LTI_C);
  double a[36], b[18], c[18];
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      a[i * 6 + j] = A[(i + 3) * 9 + j + 3];
    }
    for (int j = 0; j < 3; ++j) {
      b[i * 3 + j] = B[(i + 3) * 3 + j];
      c[j * 6 + i] = C[(j + 9) * 9 + i + 3];
    }
  }
  kiwi_lti *speeds = system_of(6, 3, 3, 0.0, a, b, c);
  kiwi_lti_free(full);
  return speeds;
}

/* LQI: integral action on the body velocities of the speed model gives a
 * stable loop; on the full model it is refused, and rightly: the
 * integrals of the body velocities are fixed combinations of the wheel
 * angles (an uncontrollable mode at 0). LQG assembled from LQR and Kalman
 * gains: the closed loop's poles are the regulator's and the estimator's
 * (the separation principle). */
static void lqi_and_lqg(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  kiwi_lti *speeds = ethon_speeds(), *ethon = kiwi_test_model(NULL);
  size_t out[3] = {0, 1, 2};
  double Q[81] = {0}, R[9] = {0};
  for (int k = 0; k < 9; ++k) {
    Q[k * 10] = k < 6 ? 1e-3 : 1e4;
  }
  for (int k = 0; k < 3; ++k) {
    R[k * 4] = 1.0;
  }
  double K[27], poles[18];
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(
      kiwi_lti_lqi(speeds, out, 3, Q, R, NULL, K, 27, poles, 9, NULL, &err),
      KIWI_OK);
  for (int k = 0; k < 9; ++k) {
    assert_true(poles[2 * k] < 0.0);
  }
  assert_int_equal(
      kiwi_lti_lqi(speeds, out, 3, Q, R, NULL, NULL, 0, NULL, 0, NULL, &err),
      27);
  size_t body[3] = {9, 10, 11};
  double Qf[144] = {0}, Kf[36];
  for (int k = 0; k < 12; ++k) {
    Qf[k * 13] = 1.0;
  }
  assert_int_equal(
      kiwi_lti_lqi(ethon, body, 3, Qf, R, NULL, Kf, 36, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "the system extended by the integrators is "
                                  "not stabilisable");
  size_t bad[1] = {12};
  assert_int_equal(
      kiwi_lti_lqi(ethon, bad, 1, Qf, R, NULL, Kf, 36, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "outputs[0] = 12: the system has 12 outputs");
  kiwi_lti_free(speeds);
  /* LQG on a small plant: separation */
  const double A[4] = {0, 1, -2, -1}, B[2] = {0, 1}, C[2] = {1, 0};
  kiwi_lti *plant = system_of(2, 1, 1, 0.0, A, B, C);
  const double I2[4] = {1, 0, 0, 1}, one = 1.0, rn = 0.1;
  double Kp[2], Lp[2], regulator[4], estimator[4];
  assert_int_equal(kiwi_lti_lqr(plant, I2, &one, NULL, Kp, 2, NULL, 0,
                                regulator, 2, NULL, &err),
                   KIWI_OK);
  assert_int_equal(kiwi_lti_kalman(plant, &one, &rn, NULL, NULL, Lp, 2, NULL, 0,
                                   estimator, 2, NULL, &err),
                   KIWI_OK);
  kiwi_lti *controller = NULL, *loop = NULL;
  assert_int_equal(
      kiwi_lti_lqg(&controller, plant, Kp, Lp, KIWI_KALMAN_PREDICTOR, &err),
      KIWI_OK);
  assert_string_equal(kiwi_lti_name(controller, KIWI_LTI_STATE, 0), "x1_hat");
  assert_int_equal(
      kiwi_lti_feedback(&loop, plant, controller, +1, NULL, 0, NULL, 0, &err),
      KIWI_OK);
  double all[8], both[8];
  assert_int_equal(kiwi_lti_poles(loop, all, 4, &err), KIWI_OK);
  memcpy(both, regulator, 4 * sizeof(double));
  memcpy(both + 4, estimator, 4 * sizeof(double));
  /* sort both: real part, then imaginary */
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      if (both[2 * j] < both[2 * i] ||
          (both[2 * j] == both[2 * i] && both[2 * j + 1] < both[2 * i + 1])) {
        double re = both[2 * i], im = both[2 * i + 1];
        both[2 * i] = both[2 * j];
        both[2 * i + 1] = both[2 * j + 1];
        both[2 * j] = re;
        both[2 * j + 1] = im;
      }
    }
  }
  assert_array_close(all, both, 8, 1e-10);
  kiwi_lti_free(loop);
  kiwi_lti_free(controller);
  kiwi_lti_free(plant);
  kiwi_lti_free(ethon);
}

/* Every bad input, with the message that names it. */
static void bad_inputs(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double A[4] = {1, 0, 0, -1}, B[2] = {1, 0}, C[2] = {1, 1};
  kiwi_lti *sys = system_of(2, 1, 1, 0.0, A, B, C);
  const double I2[4] = {1, 0, 0, 1}, one = 1.0;
  double K[2];
  kiwi_error err = KIWI_ERROR_INIT;
  /* the mode at +1 is reached; the one at -1 is not but is stable: fine */
  assert_int_equal(
      kiwi_lti_lqr(sys, I2, &one, NULL, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_OK);
  const double Au[4] = {-1, 0, 0, 1}; /* now the unreached mode is unstable */
  kiwi_lti *unstab = system_of(2, 1, 1, 0.0, Au, B, C);
  assert_int_equal(
      kiwi_lti_lqr(unstab, I2, &one, NULL, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "(A, B) is not stabilisable");
  const double Qz[4] = {0, 0, 0, 0};
  const double Ai[4] = {0, 0, 0, -1}, Bi[2] = {1, 1};
  kiwi_lti *marginal = system_of(2, 1, 1, 0.0, Ai, Bi, C);
  assert_int_equal(kiwi_lti_lqr(marginal, Qz, &one, NULL, K, 2, NULL, 0, NULL,
                                0, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "a mode the weights leave out");
  const double asym[4] = {1, 2, 0, 1}, indef[4] = {1, 0, 0, -1};
  const double neg = -1.0;
  assert_int_equal(
      kiwi_lti_lqr(sys, asym, &one, NULL, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "kiwi_lti_lqr: Q is not symmetric");
  assert_int_equal(
      kiwi_lti_lqr(sys, indef, &one, NULL, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "Q is not positive semidefinite");
  assert_int_equal(
      kiwi_lti_lqr(sys, I2, &neg, NULL, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "R is not positive definite");
  const double bigN[2] = {2, 0};
  assert_int_equal(
      kiwi_lti_lqr(sys, I2, &one, bigN, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "[Q N; N' R] is not positive semidefinite");
  const double nan[4] = {1, 0, 0, (double)NAN};
  assert_int_equal(
      kiwi_lti_lqr(sys, nan, &one, NULL, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "Q[1][1] = nan is not finite");
  assert_int_equal(
      kiwi_lti_lqr(sys, I2, &one, NULL, K, 1, NULL, 0, NULL, 0, NULL, &err),
      KIWI_ESIZE);
  assert_message_has(err.message, "K holds 1 doubles, 2 needed");
  assert_int_equal(
      kiwi_lti_lqr(sys, NULL, &one, NULL, K, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "Q is NULL");
  kiwi_riccati_report old = {9, 0, 0};
  assert_int_equal(
      kiwi_lti_lqr(sys, I2, &one, NULL, K, 2, NULL, 0, NULL, 0, &old, &err),
      KIWI_EARG);
  assert_message_has(err.message, "kiwi_riccati_report version 9");
  double L[2];
  const double zero_out[2] = {0, 0};
  kiwi_lti *blind = system_of(2, 1, 1, 0.0, Au, Bi, zero_out);
  assert_int_equal(kiwi_lti_kalman(blind, &one, &one, NULL, NULL, L, 2, NULL, 0,
                                   NULL, 0, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "(C, A) is not detectable");
  assert_int_equal(
      kiwi_lti_kalman(sys, &one, &one, NULL,
                      &(kiwi_kalman_options){KIWI_KALMAN_OPTIONS_VERSION, NULL,
                                             0, (kiwi_kalman_form)3},
                      L, 2, NULL, 0, NULL, 0, NULL, &err),
      KIWI_EARG);
  assert_message_has(err.message, "form = 3");
  /* an options struct from a newer or uninitialised caller */
  kiwi_kalman_options future = KIWI_KALMAN_OPTIONS_INIT;
  future.version = 99;
  assert_int_equal(kiwi_lti_kalman(sys, &one, &one, NULL, &future, L, 2, NULL,
                                   0, NULL, 0, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "kiwi_kalman_options version 99");
  kiwi_kalman_options no_noise = KIWI_KALMAN_OPTIONS_INIT;
  no_noise.G = &one;
  assert_int_equal(kiwi_lti_kalman(sys, &one, &one, NULL, &no_noise, L, 2, NULL,
                                   0, NULL, 0, NULL, &err),
                   KIWI_EARG);
  assert_message_has(err.message, "options->g = 0: no process noise");
  kiwi_lti *lqg = NULL;
  assert_int_equal(
      kiwi_lti_lqg(&lqg, sys, NULL, L, KIWI_KALMAN_PREDICTOR, &err), KIWI_EARG);
  assert_null(lqg);
  kiwi_lti_free(blind);
  kiwi_lti_free(marginal);
  kiwi_lti_free(unstab);
  kiwi_lti_free(sys);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lqr_closed_forms),   cmocka_unit_test(lqr_against_peers),
      cmocka_unit_test(riccati_benchmarks), cmocka_unit_test(ethon_lqr),
      cmocka_unit_test(kalman_gains),       cmocka_unit_test(pole_placement),
      cmocka_unit_test(lqi_and_lqg),        cmocka_unit_test(bad_inputs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
