/*
 * Numbers that do not depend on the BLAS: structural facts decided by
 * structure, channels on their minimal realisations, DC gains from the
 * system, the controllability tolerance, the matched gain rule, static
 * gains and badly scaled systems. References: exact minimal orders by
 * Maxima (tests/reference/minimal_orders.mac), closed forms, MATLAB's
 * documented c2d example, python-control's test systems.
 */
#include <stdlib.h>

#include "golden_orders.h"
#include "kiwi.h"
#include "test_util.h"
#include "../needs_slicot.h"

static kiwi_lti *system_of(size_t n, size_t m, size_t p, double ts,
                           const double *A, const double *B, const double *C,
                           const double *D) {
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_create(&sys, n, m, p, ts, A, B, C, D, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return sys;
}

static kiwi_lti *sampled(const kiwi_lti *sys, double ts,
                         kiwi_c2d_method method) {
  kiwi_c2d_options opt = KIWI_C2D_OPTIONS_INIT;
  opt.method = method;
  kiwi_lti *d = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_c2d(&d, sys, ts, &opt, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return d;
}

/* k prod(s - z) / prod(s - p) at the complex point s */
static void zpk_at(const kiwi_zpk_view *v, double sr, double si, double *re,
                   double *im) {
  double r = v->gain, i = 0.0;
  for (size_t k = 0; k < v->zero_count || k < v->pole_count; ++k) {
    if (k < v->zero_count) { /* times (s - z) */
      double fr = sr - v->zeros[2 * k], fi = si - v->zeros[2 * k + 1];
      double t = r * fr - i * fi;
      i = r * fi + i * fr;
      r = t;
    }
    if (k < v->pole_count) { /* over (s - p) */
      double fr = sr - v->poles[2 * k], fi = si - v->poles[2 * k + 1];
      double d = fr * fr + fi * fi, t = (r * fr + i * fi) / d;
      i = (i * fr - r * fi) / d;
      r = t;
    }
  }
  *re = r;
  *im = i;
}

/* The Kiwi models continuous, sampled by zoh at 1 ms and 0.1 ms and by
 * Tustin at 1 ms: sampling keeps every channel's minimal order (the poles
 * are real, so no two alias), and the exact orders are Maxima's. (Not at
 * 10 ms: there the two electrical poles of the Ethon, -8457.64 and
 * -8457.62 1/s, map to z = 1.8e-37 and 1.8e-37 (1 - 2e-4), which double
 * precision cannot tell apart in one channel.) */
static kiwi_lti *variant(const char *file, int k) {
  kiwi_lti *sys = kiwi_test_model(file);
  if (k == 0) {
    return sys;
  }
  const double ts[4] = {0.0, 1e-3, 1e-4, 1e-3};
  kiwi_lti *d = sampled(sys, ts[k], k == 3 ? KIWI_C2D_TUSTIN : KIWI_C2D_ZOH);
  kiwi_lti_free(sys);
  return d;
}

static void channel_orders_are_exact(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const char *files[2] = {NULL, "params/robotino.csv"};
  const int *golden[2] = {golden_orders_ethon, golden_orders_robotino};
  for (int f = 0; f < 2; ++f) {
    for (int k = 0; k < 4; ++k) {
      kiwi_lti *sys = variant(files[f], k);
      kiwi_transfer *t = kiwi_test_transfer(sys);
      for (size_t c = 0; c < 36; ++c) {
        kiwi_zpk_view v;
        assert_int_equal(kiwi_transfer_zpk(t, c / 3, c % 3, &v, NULL), KIWI_OK);
        if ((int)v.pole_count != golden[f][c]) {
          print_error("%s, variant %d: channel (%zu,%zu) has order %zu, "
                      "exactly %d\n",
                      files[f] ? files[f] : "ethon", k, c / 3 + 1, c % 3 + 1,
                      v.pole_count, golden[f][c]);
          fail();
        }
        if (golden[f][c] == 0) { /* v_xi / u_2: zero by symmetry */
          assert_true(v.gain == 0.0 && v.zero_count == 0);
        }
        /* the continuous models have no zero in the right half plane */
        for (size_t z = 0; k == 0 && z < v.zero_count; ++z) {
          assert_true(v.zeros[2 * z] <= 0.0);
        }
      }
      kiwi_transfer_free(t);
      kiwi_lti_free(sys);
    }
  }
}

/* Every channel's zero-pole-gain form reproduces the frequency response
 * (kiwi_lti_freqresp, an independent Schur-form computation of the whole
 * system) to 1e-10 of the channel's own response, plus 1e-12 of its
 * output row: the Schur form is backward stable for the whole system, so
 * its own error is rounding of the row's size, which is what a channel
 * that is zero (v_xi / u_2: up to 2e-13 of its row) or 5e-8 of its row
 * (i_2 / u_3 at 30000 rad/s) shows. */
static void zpk_reproduces_the_response(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double w[6] = {0.5, 3, 30, 300, 3000, 30000};
  const char *files[2] = {NULL, "params/robotino.csv"};
  double re[36 * 6], im[36 * 6];
  for (int f = 0; f < 2; ++f) {
    for (int k = 0; k < 4; ++k) {
      kiwi_lti *sys = variant(files[f], k);
      double ts = kiwi_lti_ts(sys);
      size_t count = ts > 0.0 ? 4 : 6; /* below the Nyquist frequency */
      kiwi_transfer *t = kiwi_test_transfer(sys);
      assert_int_equal(kiwi_lti_freqresp(sys, w, count, re, im, 36 * 6, NULL),
                       KIWI_OK);
      for (size_t c = 0; c < 36; ++c) {
        kiwi_zpk_view v;
        assert_int_equal(kiwi_transfer_zpk(t, c / 3, c % 3, &v, NULL), KIWI_OK);
        for (size_t q = 0; q < count; ++q) {
          double row = 0.0;
          for (size_t j = 0; j < 3; ++j) {
            size_t at = (c / 3 * 3 + j) * count + q;
            row = fmax(row, hypot(re[at], im[at]));
          }
          double sr = ts > 0.0 ? cos(w[q] * ts) : 0.0;
          double si = ts > 0.0 ? sin(w[q] * ts) : w[q];
          double zr, zi;
          zpk_at(&v, sr, si, &zr, &zi);
          size_t at = c * count + q;
          double size = hypot(re[at], im[at]);
          double error = hypot(zr - re[at], zi - im[at]);
          double allowed = 1e-10 * size + 1e-12 * row;
          if (!(error <= allowed)) {
            print_error("variant %d: channel (%zu,%zu) at w = %g: zpk "
                        "%.17g%+.17gi, response %.17g%+.17gi\n",
                        k, c / 3 + 1, c % 3 + 1, w[q], zr, zi, re[at], im[at]);
            fail();
          }
        }
      }
      kiwi_transfer_free(t);
      kiwi_lti_free(sys);
    }
  }
}

/* A channel with no structural path is exactly zero in every view, however
 * large and however rounded the rest: x1' = -x1 + u1, x2' = -1e8 x2 + 1e8
 * x1 + u2 ... y1 = x1 sees nothing of u2. */
static void structural_zeros_are_exact(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double A[9] = {-1, 0, 0, 1e8, -1e8, 0, 0.3, 0.7, -3};
  const double B[6] = {1, 0, 0, 1, 0, 1};
  const double C[6] = {1, 0, 0, 0.5, 1e-9, 1};
  kiwi_lti *sys = system_of(3, 2, 2, 0.0, A, B, C, NULL);
  const double w[3] = {0.1, 1, 1e9};
  double re[12], im[12], dc[4];
  assert_int_equal(kiwi_lti_freqresp(sys, w, 3, re, im, 12, NULL), KIWI_OK);
  for (int q = 0; q < 3; ++q) { /* y1 / u2 is entry (0, 1) */
    assert_true(re[3 + q] == 0.0 && im[3 + q] == 0.0);
  }
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, dc, 4, NULL, NULL), KIWI_OK);
  assert_true(dc[1] == 0.0);
  assert_close(dc[0], 1.0, 1e-12);
  kiwi_transfer *t = kiwi_test_transfer(sys);
  kiwi_zpk_view v;
  assert_int_equal(kiwi_transfer_zpk(t, 0, 1, &v, NULL), KIWI_OK);
  assert_true(v.gain == 0.0 && v.pole_count == 0 && v.zero_count == 0);
  assert_int_equal(kiwi_transfer_zpk(t, 0, 0, &v, NULL), KIWI_OK);
  assert_int_equal(v.pole_count, 1); /* 1 / (s + 1): the rest unseen */
  assert_close(v.poles[0], -1.0, 1e-14);
  kiwi_transfer_free(t);
  kiwi_lti_free(sys);
}

/* xorshift: a fixed sequence on every machine */
static unsigned long long next_random(unsigned long long *s) {
  *s ^= *s << 13;
  *s ^= *s >> 7;
  *s ^= *s << 17;
  return *s;
}

static int random_integer(unsigned long long *s, int lo, int hi) {
  return lo + (int)(next_random(s) % (unsigned long long)(hi - lo + 1));
}

static kiwi_structure structure_of(const kiwi_lti *sys) {
  kiwi_structure s = KIWI_STRUCTURE_INIT;
  assert_int_equal(kiwi_lti_structure(sys, NULL, &s, NULL), KIWI_OK);
  return s;
}

/* Two identical copies driven by one input, blkdiag(A1, A1) and [b; b],
 * have controllability rank 5 of 10 (the difference of the copies is
 * unreachable), whatever the rounding; the dual, [c c], observability
 * rank 5. The same (A1, b) with states scaled by powers of ten up to
 * 1e+-5 stays controllable. 1000 random integer systems, entries -5..5. */
static void duplicated_systems(void **state) {
  (void)state;
  unsigned long long seed = 88172645463325252ULL;
  size_t tried = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    double A1[25], b1[5], A[100] = {0}, B[10], C[10], Bt[10];
    for (int k = 0; k < 25; ++k) {
      A1[k] = random_integer(&seed, -5, 5);
    }
    for (int k = 0; k < 5; ++k) {
      b1[k] = random_integer(&seed, -5, 5);
    }
    kiwi_lti *one = system_of(5, 1, 1, 0.0, A1, b1, b1, NULL);
    kiwi_analysis_options strict = KIWI_ANALYSIS_OPTIONS_INIT;
    strict.rank_tol = 1e-14;
    kiwi_structure s1 = KIWI_STRUCTURE_INIT;
    assert_int_equal(kiwi_lti_structure(one, &strict, &s1, NULL), KIWI_OK);
    kiwi_lti_free(one);
    if (s1.ctrb_rank < 5) {
      continue; /* (A1, b1) itself uncontrollable: nothing to duplicate */
    }
    ++tried;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        A[i * 10 + j] = A[(i + 5) * 10 + j + 5] = A1[i * 5 + j];
      }
      B[i] = B[i + 5] = b1[i];
      Bt[i] = Bt[i + 5] = b1[i];
      C[i] = random_integer(&seed, -5, 5);
      C[i + 5] = random_integer(&seed, -5, 5);
    }
    kiwi_lti *twin = system_of(10, 1, 1, 0.0, A, B, C, NULL);
    kiwi_structure s = structure_of(twin);
    if (s.ctrb_rank != 5) {
      print_error("trial %d: controllability rank %zu of 10, exactly 5\n",
                  trial, s.ctrb_rank);
      fail();
    }
    kiwi_lti_free(twin);
    /* the dual: A^T copies, seen through [c c] */
    double At[100];
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 10; ++j) {
        At[i * 10 + j] = A[j * 10 + i];
      }
    }
    kiwi_lti *dual = system_of(10, 1, 1, 0.0, At, C, Bt, NULL);
    s = structure_of(dual);
    assert_int_equal(s.obsv_rank, 5);
    kiwi_lti_free(dual);
    /* badly scaled but controllable */
    double As[25], bs[5], cs[5], scale[5];
    for (int k = 0; k < 5; ++k) {
      scale[k] = pow(10.0, random_integer(&seed, -5, 5));
    }
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        As[i * 5 + j] = A1[i * 5 + j] * scale[i] / scale[j];
      }
      bs[i] = b1[i] * scale[i];
      cs[i] = 1.0 / scale[i];
    }
    kiwi_lti *scaled = system_of(5, 1, 1, 0.0, As, bs, cs, NULL);
    assert_int_equal(structure_of(scaled).ctrb_rank, 5);
    kiwi_lti_free(scaled);
  }
  assert_true(tried > 900);
  /* python-control's matlab_test.py "mimo" system (two copies of siso_ss1)
   * driven by one input: rank 2 each way */
  const double A[16] = {1, -2, 0, 0, 3, -4, 0, 0, 0, 0, 1, -2, 0, 0, 3, -4};
  const double B[4] = {5, 7, 5, 7}, C[4] = {6, 8, 6, 8}, D[1] = {9};
  kiwi_lti *mimo = system_of(4, 1, 1, 0.0, A, B, C, D);
  kiwi_structure s = structure_of(mimo);
  assert_int_equal(s.ctrb_rank, 2);
  assert_int_equal(s.obsv_rank, 2);
  kiwi_lti_free(mimo);
}

static double dc_of(const kiwi_lti *sys) {
  double g = 0.0;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_lti_dc_gain(sys, NULL, &g, 1, NULL, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return g;
}

/* Several integrators: infinite, with the sign of G(s) as s -> 0+, as
 * python-control, Octave and MATLAB give it (Inf). */
static void dc_gain_of_integrators(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  /* (0.5 s + 1) / s^2 and its negative: A = [0 1; 0 0], b = e2 */
  const double A2[4] = {0, 1, 0, 0}, b2[2] = {0, 1}, c2[2] = {1, 0.5},
               c2n[2] = {-1, -0.5};
  kiwi_lti *g = system_of(2, 1, 1, 0.0, A2, b2, c2, NULL);
  assert_true(isinf(dc_of(g)) && dc_of(g) > 0.0);
  kiwi_lti *h = system_of(2, 1, 1, 0.0, A2, b2, c2n, NULL);
  assert_true(isinf(dc_of(h)) && dc_of(h) < 0.0);
  kiwi_lti_free(h);
  /* the zoh double integrator at h = 0.5 */
  const double e1[2] = {1, 0};
  kiwi_lti *di = system_of(2, 1, 1, 0.0, A2, b2, e1, NULL);
  kiwi_lti *dz = sampled(di, 0.5, KIWI_C2D_ZOH);
  assert_true(isinf(dc_of(dz)) && dc_of(dz) > 0.0);
  kiwi_lti_free(dz);
  kiwi_lti_free(di);
  /* zoh of 1/s^3 at T = 1 */
  const double A3[9] = {0, 1, 0, 0, 0, 1, 0, 0, 0}, b3[3] = {0, 0, 1},
               c3[3] = {1, 0, 0};
  kiwi_lti *triple = system_of(3, 1, 1, 0.0, A3, b3, c3, NULL);
  kiwi_lti *tz = sampled(triple, 1.0, KIWI_C2D_ZOH);
  assert_true(isinf(dc_of(triple)) && dc_of(triple) > 0.0);
  assert_true(isinf(dc_of(tz)) && dc_of(tz) > 0.0);
  size_t infinite = 0;
  double value = 0.0;
  assert_int_equal(kiwi_lti_dc_gain(tz, NULL, &value, 1, &infinite, NULL),
                   KIWI_OK);
  assert_int_equal(infinite, 1);
  kiwi_lti_free(tz);
  kiwi_lti_free(triple);
  kiwi_lti_free(g);
}

/* One discrete SISO channel's zero-pole-gain form. */
static kiwi_zpk_view zpk_of(kiwi_transfer **t, const kiwi_lti *sys) {
  *t = kiwi_test_transfer(sys);
  kiwi_zpk_view v;
  assert_int_equal(kiwi_transfer_zpk(*t, 0, 0, &v, NULL), KIWI_OK);
  return v;
}

/* Matched pole-zero gain by MATLAB's rule. MATLAB documents
 * c2d(tf(11, [1 1 0]), 0.1, 'matched') = 0.052339 (z + 1) / ((z - 1)(z -
 * 0.9048)); by the rule, 11 T (1 - e^-T) / 2. And s / ((s + 1)(s + 2)) at
 * T = 0.1 has the gain (1 - e^-0.1)(1 - e^-0.2) / (2 T). */
static void matched_gain_rule(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double T = 0.1;
  const double A1[4] = {0, 1, 0, -1}, b[2] = {0, 1}, c1[2] = {11, 0};
  kiwi_lti *g = system_of(2, 1, 1, 0.0, A1, b, c1, NULL);
  kiwi_lti *gd = sampled(g, T, KIWI_C2D_MATCHED);
  kiwi_transfer *t = NULL;
  kiwi_zpk_view v = zpk_of(&t, gd);
  assert_int_equal(v.zero_count, 1);
  assert_int_equal(v.pole_count, 2);
  assert_close(v.zeros[0], -1.0, 1e-12);
  assert_close(v.poles[0], exp(-T), 1e-12);
  assert_close(v.poles[2], 1.0, 1e-12);
  assert_true(fabs(v.gain - 0.052339) <= 5e-7); /* MATLAB's printed digits */
  assert_close(v.gain, 11.0 * T * (1.0 - exp(-T)) / 2.0, 1e-12);
  kiwi_transfer_free(t);
  kiwi_lti_free(gd);
  kiwi_lti_free(g);
  const double A2[4] = {0, 1, -2, -3}, c2[2] = {0, 1};
  g = system_of(2, 1, 1, 0.0, A2, b, c2, NULL);
  gd = sampled(g, T, KIWI_C2D_MATCHED);
  v = zpk_of(&t, gd);
  assert_int_equal(v.zero_count, 1);
  assert_close(v.zeros[0], 1.0, 1e-12);
  assert_close(v.gain, (1.0 - exp(-0.1)) * (1.0 - exp(-0.2)) / (2.0 * T),
               1e-12);
  kiwi_transfer_free(t);
  kiwi_lti_free(gd);
  kiwi_lti_free(g);
  /* a huge T ends (the Ethon's integrators, T = 1e20 s, used to loop) */
  kiwi_lti *ethon = kiwi_test_model(NULL);
  const double huge[3] = {1e20, 1e100, 1e200};
  for (int k = 0; k < 3; ++k) {
    kiwi_lti *d = sampled(ethon, huge[k], KIWI_C2D_MATCHED);
    kiwi_lti_free(d);
  }
  kiwi_lti_free(ethon);
}

/* A static gain (no states) through every analysis and simulation. */
static void static_gains(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  const double D[4] = {1, 2, 3, 6}; /* rank 1 */
  kiwi_lti *sys = system_of(0, 2, 2, 0.0, NULL, NULL, NULL, D);
  double dummy[2] = {0, 0};
  size_t count = 9, rank = 9;
  assert_int_equal(kiwi_lti_poles(sys, dummy, 0, NULL), KIWI_OK);
  assert_int_equal(kiwi_lti_zeros(sys, NULL, dummy, 0, &count, &rank, NULL),
                   KIWI_OK);
  assert_int_equal(count, 0);
  assert_int_equal(rank, 1);
  kiwi_structure s = structure_of(sys);
  assert_true(s.controllable && s.observable && s.ctrb_rank == 0);
  kiwi_stability stability = KIWI_UNSTABLE;
  assert_int_equal(kiwi_lti_stability(sys, NULL, &stability, NULL, NULL),
                   KIWI_OK);
  assert_int_equal(stability, KIWI_STABLE);
  double dc[4];
  assert_int_equal(kiwi_lti_dc_gain(sys, NULL, dc, 4, NULL, NULL), KIWI_OK);
  assert_array_close(dc, D, 4, 0.0);
  kiwi_transfer *t = kiwi_test_transfer(sys);
  kiwi_tf_view tf;
  assert_int_equal(kiwi_transfer_tf(t, 1, 1, &tf, NULL), KIWI_OK);
  assert_true(tf.num_degree == 0 && tf.den_degree == 0 && tf.num[0] == 6.0);
  kiwi_transfer_free(t);
  const double w[2] = {0.0, 100.0};
  double re[8], im[8];
  assert_int_equal(kiwi_lti_freqresp(sys, w, 2, re, im, 8, NULL), KIWI_OK);
  assert_true(re[2] == 2.0 && re[3] == 2.0 && im[3] == 0.0);
  for (int method = 0; method < 8; ++method) {
    kiwi_c2d_options opt = KIWI_C2D_OPTIONS_INIT;
    opt.method = (kiwi_c2d_method)method;
    opt.prewarp = 1.0;
    kiwi_lti *d = NULL;
    assert_int_equal(kiwi_lti_c2d(&d, sys, 0.1, &opt, NULL), KIWI_OK);
    assert_int_equal(kiwi_lti_state_count(d), 0);
    assert_array_close(kiwi_lti_data(d, KIWI_LTI_D), D, 4, 0.0);
    kiwi_lti *back = NULL;
    if (method == KIWI_C2D_ZOH || method == KIWI_C2D_TUSTIN ||
        method == KIWI_C2D_PREWARP) {
      assert_int_equal(kiwi_lti_d2c(&back, d, &opt, NULL), KIWI_OK);
      assert_array_close(kiwi_lti_data(back, KIWI_LTI_D), D, 4, 0.0);
    }
    double y[2 * 2 * 5];
    size_t steps = 0;
    assert_int_equal(kiwi_lti_dstep(d, 5, y, sizeof y / sizeof y[0], NULL),
                     KIWI_OK);
    assert_true(y[0] == 1.0 && y[4] == 1.0 && y[5] == 3.0); /* [in][out][k] */
    (void)steps;
    kiwi_lti_free(back);
    kiwi_lti_free(d);
  }
  double y[2 * 2 * 3];
  size_t steps = 0;
  assert_int_equal(
      kiwi_lti_step_response(sys, 1.0, 0.5, NULL, y, 12, &steps, NULL),
      KIWI_OK);
  assert_int_equal(steps, 3);
  assert_true(y[0] == 1.0 && y[2] == 1.0 && y[3] == 3.0 && y[6] == 2.0);
  const double u[2] = {1.0, -1.0};
  kiwi_input in = kiwi_input_constant(u);
  const double times[2] = {0.0, 1.0};
  double out[4];
  assert_int_equal(kiwi_lti_simulate(sys, NULL, &in, times, 2, NULL, out,
                                     sizeof out / sizeof *out, NULL, 0, NULL),
                   KIWI_OK);
  assert_true(out[0] == -1.0 && out[1] == -3.0 && out[3] == -3.0);
  kiwi_lti_free(sys);
}

/* Badly scaled systems: each answer computed at the scale of its own
 * channel, or refused; never a NaN, never answers that contradict. */
static void badly_scaled_systems(void **state) {
  KIWI_TEST_NEEDS_SLICOT();
  (void)state;
  size_t count = 9, rank = 9;
  double zeros[4];
  /* G = 1 / (s + 1e16): no zero, normal rank 1, DC gain 1e-16 */
  const double a1[1] = {-1e16}, one[1] = {1};
  kiwi_lti *g = system_of(1, 1, 1, 0.0, a1, one, one, NULL);
  assert_int_equal(kiwi_lti_zeros(g, NULL, zeros, 1, &count, &rank, NULL),
                   KIWI_OK);
  assert_int_equal(count, 0);
  assert_int_equal(rank, 1);
  assert_close(dc_of(g) * 1e16, 1.0, 1e-12);
  kiwi_transfer *t = NULL;
  kiwi_zpk_view v = zpk_of(&t, g);
  assert_int_equal(v.pole_count, 1);
  assert_close(v.gain, 1.0, 1e-12);
  kiwi_transfer_free(t);
  kiwi_lti_free(g);
  /* A = [0 1; -1e16 -1e8], b = e2, c = e1: 1 / (s^2 + 1e8 s + 1e16) */
  const double a2[4] = {0, 1, -1e16, -1e8}, b2[2] = {0, 1}, c2[2] = {1, 0};
  g = system_of(2, 1, 1, 0.0, a2, b2, c2, NULL);
  assert_int_equal(kiwi_lti_zeros(g, NULL, zeros, 2, &count, &rank, NULL),
                   KIWI_OK);
  assert_int_equal(count, 0);
  assert_int_equal(rank, 1);
  assert_close(dc_of(g) * 1e16, 1.0, 1e-10);
  v = zpk_of(&t, g);
  assert_int_equal(v.pole_count, 2);
  assert_close(v.gain, 1.0, 1e-10);
  kiwi_transfer_free(t);
  kiwi_lti_free(g);
  /* A = -1, B = C = 1e-20: 1e-40 / (s + 1) */
  const double minus[1] = {-1}, tiny[1] = {1e-20};
  g = system_of(1, 1, 1, 0.0, minus, tiny, tiny, NULL);
  assert_int_equal(kiwi_lti_zeros(g, NULL, zeros, 1, &count, &rank, NULL),
                   KIWI_OK);
  assert_int_equal(count, 0);
  assert_int_equal(rank, 1);
  v = zpk_of(&t, g);
  assert_int_equal(v.pole_count, 1);
  assert_close(v.gain * 1e40, 1.0, 1e-12);
  assert_close(dc_of(g) * 1e40, 1.0, 1e-12);
  kiwi_transfer_free(t);
  kiwi_lti_free(g);
  /* A = -1e300, B = 1e300, C = 1: DC gain 1 */
  const double big_a[1] = {-1e300}, big_b[1] = {1e300};
  g = system_of(1, 1, 1, 0.0, big_a, big_b, one, NULL);
  assert_close(dc_of(g), 1.0, 1e-12);
  kiwi_lti_free(g);
  /* A = B = C = 1e308: the DC gain -1e308 is a double, the numerator
   * 1e616 is not: refused, not a NaN */
  const double huge[1] = {1e308};
  g = system_of(1, 1, 1, 0.0, huge, huge, huge, NULL);
  assert_close(dc_of(g) / 1e308, -1.0, 1e-12);
  kiwi_error err = KIWI_ERROR_INIT;
  assert_int_equal(kiwi_transfer_create(&t, g, NULL, &err), KIWI_ENUMERIC);
  assert_null(t);
  assert_message_has(err.message, "double precision");
  kiwi_lti_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(channel_orders_are_exact),
      cmocka_unit_test(zpk_reproduces_the_response),
      cmocka_unit_test(structural_zeros_are_exact),
      cmocka_unit_test(duplicated_systems),
      cmocka_unit_test(dc_gain_of_integrators),
      cmocka_unit_test(matched_gain_rule),
      cmocka_unit_test(static_gains),
      cmocka_unit_test(badly_scaled_systems),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
