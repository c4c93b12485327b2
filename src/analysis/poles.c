/*
 * Poles, stability and damping.
 *
 * Stability on the boundary needs more than the eigenvalues: three poles at
 * s = 0 are marginally stable when they come from three integrators and
 * unstable when they form a Jordan block (t^2 growth). Boundary poles are
 * therefore grouped, and each group's size compared with the nullity of
 * A - lambda I from a singular value decomposition. For complex lambda = a +
 * ib the nullity is half that of the real 2n x 2n matrix
 * [A - aI, bI; -bI, A - aI], so only real arithmetic is needed.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "analysis/analysis_common.h"
#include "numeric/dense.h"
#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/analysis.h"

int kiwi_lti_poles(const kiwi_lti *sys, double *poles, size_t capacity,
                   kiwi_error *err) {
  const char *who = "kiwi_lti_poles";
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  size_t n = kiwi_lti_state_count(sys);
  if (KIWI__IS_SIZE_QUERY(poles, capacity)) {
    return kiwi__size_answer(n, 0, who, err);
  }
  int checked = kiwi__check_buffer(poles, capacity, n, "poles",
                                   "complex values", who, err);
  if (checked != KIWI_OK) {
    return checked;
  }
  double *a = malloc((n * n + 1) * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  kiwi__to_colmajor(kiwi_lti_data(sys, KIWI_LTI_A), n, n, a, n);
  int status = kiwi__eigenvalues(a, n, n, poles, who, err);
  free(a);
  return status;
}

int kiwi__boundary_margin(const kiwi_lti *sys, const kiwi_analysis_options *opt,
                          double *poles, double *margin, double *radius,
                          const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys);
  double *pairs = poles != NULL ? poles : malloc((2 * n + 1) * sizeof(double));
  if (pairs == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  int status = kiwi_lti_poles(sys, pairs, n, err);
  double rho = 0.0;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    rho = fmax(rho, hypot(pairs[2 * k], pairs[2 * k + 1]));
  }
  if (pairs != poles) {
    free(pairs);
  }
  if (status == KIWI_OK) {
    *margin = kiwi_lti_ts(sys) > 0.0 ? opt->boundary_tol
                                     : opt->boundary_tol * fmax(1.0, rho);
    if (radius != NULL) {
      *radius = rho;
    }
  }
  return status;
}

const char *kiwi_stability_name(kiwi_stability stability) {
  switch (stability) {
  case KIWI_STABLE:
    return "stable";
  case KIWI_MARGINAL:
    return "marginal";
  case KIWI_UNSTABLE:
    return "unstable";
  }
  return "unknown";
}

/* Nullity of A - lambda I (row-major A, n x n) by SVD: the number of
 * singular values at most sqrt(eps) * max(1, sigma_max). */
static int kiwi__nullity(const double *A, size_t n, double re, double im,
                         size_t *nullity, kiwi_error *err) {
  size_t size = im != 0.0 ? 2 * n : n;
  double *work = malloc((size * size + 2 * size) * sizeof(double));
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "kiwi_lti_stability: no memory");
  }
  double *M = work, *sigma = work + size * size, *superb = sigma + size;
  for (size_t k = 0; k < size * size; ++k) {
    M[k] = 0.0;
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double v = A[i * n + j] - (i == j ? re : 0.0);
      M[i * size + j] = v;
      if (size > n) {
        M[(n + i) * size + n + j] = v;
      }
    }
    if (size > n) {
      M[i * size + n + i] = im;
      M[(n + i) * size + i] = -im;
    }
  }
  lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)size,
                                   (lapack_int)size, M, (lapack_int)size, sigma,
                                   NULL, 1, NULL, 1, superb);
  if (info != 0) {
    free(work);
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "kiwi_lti_stability: the SVD (LAPACK dgesvd) did not "
                      "converge (info = %d)",
                      (int)info);
  }
  double threshold = sqrt(DBL_EPSILON) * fmax(1.0, sigma[0]);
  size_t zero = 0;
  for (size_t k = 0; k < size; ++k) {
    zero += sigma[k] <= threshold;
  }
  free(work);
  *nullity = size > n ? zero / 2 : zero;
  return KIWI_OK;
}

int kiwi_lti_stability(const kiwi_lti *sys,
                       const kiwi_analysis_options *options,
                       kiwi_stability *out, size_t *on_boundary,
                       kiwi_error *err) {
  const char *who = "kiwi_lti_stability";
  kiwi_analysis_options opt;
  int status = kiwi__analysis_begin(sys, out, "out", options, &opt, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = kiwi_lti_state_count(sys);
  int discrete = kiwi_lti_ts(sys) > 0.0;
  double *poles = malloc((2 * n + 1) * sizeof(double) + n * sizeof(int));
  if (poles == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  int *grouped = (int *)(poles + 2 * n);
  double tol = 0.0, radius = 0.0;
  status = kiwi__boundary_margin(sys, &opt, poles, &tol, &radius, who, err);
  /* eigenvalues of a defective group split by about eps^(1/k): group them
   * generously, the SVD then decides */
  double group_tol = fmax(tol, sqrt(DBL_EPSILON) * fmax(1.0, radius));
  kiwi_stability verdict = KIWI_STABLE;
  size_t boundary = 0;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    double distance =
        discrete ? hypot(poles[2 * k], poles[2 * k + 1]) - 1.0 : poles[2 * k];
    grouped[k] = fabs(distance) <= tol ? 0 : -1; /* 0: boundary, ungrouped */
    if (distance > tol) {
      verdict = KIWI_UNSTABLE;
    }
    boundary += grouped[k] == 0;
  }
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    if (grouped[k] != 0) {
      continue;
    }
    size_t size = 0;
    double sum_re = 0.0, sum_im = 0.0;
    for (size_t l = k; l < n; ++l) {
      if (grouped[l] == 0 &&
          hypot(poles[2 * l] - poles[2 * k],
                poles[2 * l + 1] - poles[2 * k + 1]) <= group_tol) {
        grouped[l] = 1;
        ++size;
        sum_re += poles[2 * l];
        sum_im += poles[2 * l + 1];
      }
    }
    size_t nullity = 0;
    status =
        kiwi__nullity(kiwi_lti_data(sys, KIWI_LTI_A), n, sum_re / (double)size,
                      sum_im / (double)size, &nullity, err);
    if (status == KIWI_OK) {
      if (nullity < size) {
        verdict = KIWI_UNSTABLE;
      } else if (verdict == KIWI_STABLE) {
        verdict = KIWI_MARGINAL;
      }
    }
  }
  free(poles);
  if (status == KIWI_OK) {
    *out = verdict;
    if (on_boundary != NULL) {
      *on_boundary = boundary;
    }
  }
  return status;
}

int kiwi_lti_damping(const kiwi_lti *sys, double *wn, double *zeta,
                     size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_damping";
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  size_t n = kiwi_lti_state_count(sys);
  if (wn == NULL && KIWI__IS_SIZE_QUERY(zeta, capacity)) {
    return kiwi__size_answer(n, 0, who, err);
  }
  int checked = kiwi__check_buffer(wn, capacity, n, "wn", "doubles", who, err);
  if (checked == KIWI_OK) {
    checked =
        kiwi__check_buffer(zeta, capacity, n, "zeta", "doubles", who, err);
  }
  if (checked != KIWI_OK) {
    return checked;
  }
  double *poles = malloc((2 * n + 1) * sizeof(double));
  if (poles == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  int status = kiwi_lti_poles(sys, poles, n, err);
  double ts = kiwi_lti_ts(sys);
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    double re = poles[2 * k], im = poles[2 * k + 1];
    if (ts > 0.0) {
      double magnitude = hypot(re, im);
      if (magnitude == 0.0) { /* z = 0: s = -infinity */
        wn[k] = (double)INFINITY;
        zeta[k] = 1.0;
        continue;
      }
      double angle = atan2(im, re);
      re = log(magnitude) / ts;
      im = angle / ts;
    }
    wn[k] = hypot(re, im);
    zeta[k] = wn[k] > 0.0 ? -re / wn[k] : -1.0;
  }
  free(poles);
  return status;
}
