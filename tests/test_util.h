/*
 * Helpers shared by the cmocka tests: numerical comparisons that print both
 * numbers when they fail, and message checks.
 */
#ifndef KIWI_TEST_UTIL_H
#define KIWI_TEST_UTIL_H

#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "kiwi.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* |actual - expected| <= tol * max(1, |expected|) (relative, absolute at 0). */
#define assert_close(actual, expected, tol)                                    \
  kiwi_test_close((actual), (expected), (tol), #actual, __FILE__, __LINE__)

static inline void kiwi_test_close(double actual, double expected, double tol,
                                   const char *what, const char *file,
                                   int line) {
  double scale = fabs(expected) > 1.0 ? fabs(expected) : 1.0;
  if (!(fabs(actual - expected) <= tol * scale)) {
    print_error("%s = %.17g, expected %.17g (tolerance %g relative)\n", what,
                actual, expected, tol);
    _fail(file, line);
  }
}

/* Entry-wise relative comparison of two arrays of `count` doubles:
 * |a_k - e_k| <= tol |e_k| + 8 eps max|e|. The second term admits rounding
 * noise where one side computes an exact zero and the other a numerical one
 * (an inverse computed by LU, say); it is 1.8e-15 of the largest entry. */
#define assert_array_close(actual, expected, count, tol)                       \
  kiwi_test_array_close((actual), (expected), (count), (tol), #actual,         \
                        __FILE__, __LINE__)

static inline void kiwi_test_array_close(const double *actual,
                                         const double *expected, size_t count,
                                         double tol, const char *what,
                                         const char *file, int line) {
  double largest = 0.0;
  for (size_t k = 0; k < count; ++k) {
    largest = fmax(largest, fabs(expected[k]));
  }
  for (size_t k = 0; k < count; ++k) {
    double error = fabs(actual[k] - expected[k]);
    if (!(error <= tol * fabs(expected[k]) + 8.0 * DBL_EPSILON * largest)) {
      print_error("%s[%zu] = %.17g, expected %.17g (relative tolerance %g)\n",
                  what, k, actual[k], expected[k], tol);
      _fail(file, line);
    }
  }
}

/* The message contains `needle`. */
#define assert_message_has(message, needle)                                    \
  kiwi_test_has((message), (needle), __FILE__, __LINE__)

static inline void kiwi_test_has(const char *message, const char *needle,
                                 const char *file, int line) {
  if (message == NULL || strstr(message, needle) == NULL) {
    print_error("message \"%s\" does not contain \"%s\"\n",
                message ? message : "(null)", needle);
    _fail(file, line);
  }
}

/* The parameter file at `relative` to the source tree. */
static inline kiwi_params *kiwi_test_load(const char *relative) {
  char path[1024];
#ifdef KIWI_SOURCE_DIR
  snprintf(path, sizeof path, "%s/%s", KIWI_SOURCE_DIR, relative);
#else
  snprintf(path, sizeof path, "%s", relative);
#endif
  kiwi_params *p = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_params_load(&p, path, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  assert_non_null(p);
  return p;
}

/* The Kiwi model of the parameter file at `relative` (a path under the
 * source tree), or of the built-in Ethon for NULL. Fails the test on any
 * error. */
static inline kiwi_lti *kiwi_test_model(const char *relative) {
  kiwi_params *p = NULL;
  if (relative == NULL) {
    assert_int_equal(kiwi_params_create_ethon(&p, NULL), KIWI_OK);
  } else {
    p = kiwi_test_load(relative);
  }
  kiwi_lti *sys = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_model_create(&sys, p, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  kiwi_params_free(p);
  return sys;
}

/* The transfer matrix of sys with the default options; fails the test,
 * printing the message, on any error. */
static inline kiwi_transfer *kiwi_test_transfer(const kiwi_lti *sys) {
  kiwi_transfer *t = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_transfer_create(&t, sys, NULL, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return t;
}

/* The largest |a - b| over the largest |b| of the same output, for
 * responses laid out [input][output][time] (m inputs, p outputs, count
 * times; m = 1 for [output][time]). */
static inline double kiwi_test_response_error(const double *a, const double *b,
                                              size_t m, size_t p,
                                              size_t count) {
  double worst = 0.0;
  for (size_t i = 0; i < p; ++i) {
    double scale = 0.0, error = 0.0;
    for (size_t j = 0; j < m; ++j) {
      for (size_t k = 0; k < count; ++k) {
        size_t at = (j * p + i) * count + k;
        scale = fmax(scale, fabs(b[at]));
        error = fmax(error, fabs(a[at] - b[at]));
      }
    }
    if (scale > 0.0) {
      worst = fmax(worst, error / scale);
    }
  }
  return worst;
}

/* The controllable canonical form of num/den (den monic, highest power
 * first, deg num < deg den = n <= 4), continuous, or zoh-sampled at ts. */
static inline kiwi_lti *kiwi_test_companion(const double *num, size_t nn,
                                            const double *den, size_t n,
                                            double ts) {
  double A[16] = {0}, B[4] = {0}, C[4] = {0};
  for (size_t i = 0; i + 1 < n; ++i) {
    A[i * n + i + 1] = 1.0;
  }
  for (size_t j = 0; j < n; ++j) {
    A[(n - 1) * n + j] = -den[n - j];
  }
  for (size_t j = 0; j < nn; ++j) { /* num[nn - 1 - j] is that of s^j */
    C[j] = num[nn - 1 - j];
  }
  B[n - 1] = 1.0;
  kiwi_lti *sys = NULL, *d = NULL;
  assert_int_equal(kiwi_lti_create(&sys, n, 1, 1, 0.0, A, B, C, NULL, NULL),
                   KIWI_OK);
  if (ts > 0.0) {
    assert_int_equal(kiwi_lti_c2d(&d, sys, ts, NULL, NULL), KIWI_OK);
    kiwi_lti_free(sys);
    return d;
  }
  return sys;
}

/* A parameter's value; fails the test, printing why, when it has none. */
static inline double kiwi_test_get(const kiwi_params *p, const char *name) {
  double value = -1.0;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_params_get(p, name, &value, &err);
  if (status != KIWI_OK) {
    print_error("%s: %s\n", name, err.message);
  }
  assert_int_equal(status, KIWI_OK);
  return value;
}

/* Sets a parameter; fails the test, printing why, when it is refused. */
static inline void kiwi_test_set(kiwi_params *p, const char *name,
                                 double value) {
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_params_set(p, name, value, &err);
  if (status != KIWI_OK) {
    print_error("%s\n", err.message);
  }
  assert_int_equal(status, KIWI_OK);
}

/* Sets wheel i's (0-based) parameter PREFIX<i + 1>, e.g. "x_". */
static inline void kiwi_test_set_wheel(kiwi_params *p, const char *prefix,
                                       size_t i, double value) {
  char name[32];
  snprintf(name, sizeof name, "%s%zu", prefix, i + 1);
  kiwi_test_set(p, name, value);
}

/* The Kiwi of `kiwi` written as a three-wheel layout (kiwi/layout.h). */
static inline kiwi_params *kiwi_test_as_layout(const kiwi_params *kiwi) {
  kiwi_params *p = NULL;
  assert_int_equal(kiwi_params_copy(&p, kiwi, NULL), KIWI_OK);
  kiwi_wheel w[3];
  for (size_t i = 0; i < 3; ++i) {
    assert_int_equal(kiwi_layout_wheel(kiwi, i, &w[i], NULL), KIWI_OK);
  }
  kiwi_test_set(p, "wheels", 3);
  for (size_t i = 0; i < 3; ++i) {
    kiwi_test_set_wheel(p, "x_", i, w[i].x);
    kiwi_test_set_wheel(p, "y_", i, w[i].y);
    kiwi_test_set_wheel(p, "drive_", i, w[i].drive);
    kiwi_test_set_wheel(p, "r_", i, w[i].r);
  }
  return p;
}

#endif /* KIWI_TEST_UTIL_H */
