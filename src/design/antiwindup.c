/*
 * The anti-windup gain of a discrete law with limited outputs
 * (kiwi/control_laws.h): W = C^+ by LAPACK's minimum-norm least squares
 * (DGELSD on C W = I), checked by the spectral radius of A - W C, which is
 * what the state follows while an output is limited.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/analysis.h"
#include "kiwi/control_laws.h"

/* The spectral radius of the n x n row-major M, by kiwi_lti_poles on a
 * system that has M as its A. */
static int kiwi__spectral_radius(const double *M, size_t n, double *radius,
                                 const char *who, kiwi_error *err) {
  double *b = calloc(2 * n + 2 * n, sizeof(double));
  kiwi_lti *sys = NULL;
  if (b == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *poles = b + 2 * n; /* b: n x 1 zeros, c: 1 x n zeros */
  int status = kiwi_lti_create(&sys, n, 1, 1, 1.0, M, b, b + n, NULL, err);
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(sys, poles, 2 * n, err);
  }
  *radius = 0.0;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    double r = hypot(poles[2 * k], poles[2 * k + 1]);
    *radius = r > *radius ? r : *radius;
  }
  kiwi_lti_free(sys);
  free(b);
  return status;
}

/* W (n x p) = C^+ of the p x n row-major C; work holds max(n, p) x p. */
static int kiwi__pseudo_inverse(const double *C, size_t n, size_t p, double *W,
                                double *work, const char *who,
                                kiwi_error *err) {
  size_t rows = n > p ? n : p;
  double *a = malloc((p * n + p) * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  memcpy(a, C, p * n * sizeof(double));
  memset(work, 0, rows * p * sizeof(double));
  for (size_t i = 0; i < p; ++i) {
    work[i * p + i] = 1.0; /* the right-hand sides: I (p x p) */
  }
  lapack_int rank = 0;
  lapack_int info = LAPACKE_dgelsd(
      LAPACK_ROW_MAJOR, (lapack_int)p, (lapack_int)n, (lapack_int)p, a,
      (lapack_int)n, work, (lapack_int)p, a + p * n, -1.0, &rank);
  free(a);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: the least squares of C failed (LAPACK DGELSD info "
                      "= %d)",
                      who, (int)info);
  }
  memcpy(W, work, n * p * sizeof(double)); /* the first n rows */
  return KIWI_OK;
}

int kiwi_lti_antiwindup(const kiwi_lti *law, double *W, size_t capacity,
                        double *radius, kiwi_error *err) {
  const char *who = "kiwi_lti_antiwindup";
  KIWI__REQUIRE(law, who, err);
  size_t n = kiwi_lti_state_count(law), p = kiwi_lti_output_count(law);
  if (KIWI__IS_SIZE_QUERY(W, capacity)) {
    return kiwi__size_answer(n * p, 0, who, err);
  }
  int status = kiwi__check_buffer(W, capacity, n * p, "W", "doubles", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (!(kiwi_lti_ts(law) > 0.0) || n == 0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the law must be discrete (ts > 0) and have states "
                      "(it has %zu, ts = %g s)",
                      who, n, kiwi_lti_ts(law));
  }
  size_t rows = n > p ? n : p;
  double *work = malloc((rows * p + n * n) * sizeof(double));
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  const double *A = kiwi_lti_data(law, KIWI_LTI_A),
               *C = kiwi_lti_data(law, KIWI_LTI_C);
  status = kiwi__pseudo_inverse(C, n, p, W, work, who, err);
  double *closed = work + rows * p, rho = 0.0;
  for (size_t i = 0; status == KIWI_OK && i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double sum = A[i * n + j];
      for (size_t k = 0; k < p; ++k) {
        sum -= W[i * p + k] * C[k * n + j];
      }
      closed[i * n + j] = sum;
    }
  }
  if (status == KIWI_OK) {
    status = kiwi__spectral_radius(closed, n, &rho, who, err);
  }
  free(work);
  if (radius != NULL) {
    *radius = rho;
  }
  if (status == KIWI_OK && !(rho < 1.0)) {
    status = kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: with W = C^+ the state would follow A - W C, of "
                        "spectral radius %.6g >= 1, while an output is "
                        "limited: give a W of your own",
                        who, rho);
  }
  return status;
}
