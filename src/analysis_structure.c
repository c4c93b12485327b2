/*
 * Controllability, observability, stabilizability and detectability.
 *
 * The decisions come from the orthogonal staircase form of (A, B) (SLICOT
 * AB01ND), computed after TB01ID scaling, which is backward stable; the
 * dual pair (A^T, C^T) gives observability. The uncontrollable block that
 * the staircase leaves in the lower right corner of Z^T A Z carries the
 * uncontrollable modes; their stability decides stabilizability.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dense.h"
#include "error.h"
#include "kiwi/analysis.h"
#include "slicot.h"

/* Powers of A applied from the right (ctrb: A^k B) or the left (obsv:
 * C A^k); shared by both matrix builders. */
static int kiwi__krylov(const kiwi_lti *sys, int observe, double *dst,
                        size_t capacity, const char *who, kiwi_error *err) {
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  if (dst == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: dst is NULL", who);
  }
  size_t n = kiwi_lti_states(sys);
  size_t k = observe ? kiwi_lti_outputs(sys) : kiwi_lti_inputs(sys);
  if (capacity < n * n * k) {
    return kiwi__fail(err, KIWI_ESIZE, "%s: capacity %zu < %zu", who, capacity,
                      n * n * k);
  }
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *first = kiwi_lti_data(sys, observe ? KIWI_LTI_C : KIWI_LTI_B);
  size_t cols = observe ? n : n * k; /* row length of dst */
  for (size_t block = 0; block < n; ++block) {
    for (size_t r = 0; r < (observe ? k : n); ++r) {
      for (size_t c = 0; c < (observe ? n : k); ++c) {
        double value;
        if (block == 0) {
          value = observe ? first[r * n + c] : first[r * k + c];
        } else if (observe) { /* (C A^b)(r, c) = sum_l (C A^(b-1))(r, l) A(l, c) */
          value = 0.0;
          for (size_t l = 0; l < n; ++l) {
            value += dst[((block - 1) * k + r) * cols + l] * A[l * n + c];
          }
        } else { /* (A^b B)(r, c) = sum_l A(r, l) (A^(b-1) B)(l, c) */
          value = 0.0;
          for (size_t l = 0; l < n; ++l) {
            value += A[r * n + l] * dst[l * cols + (block - 1) * k + c];
          }
        }
        if (!isfinite(value)) {
          return kiwi__fail(err, KIWI_ENUMERIC,
                            "%s: the power A^%zu overflows a double", who,
                            block);
        }
        if (observe) {
          dst[(block * k + r) * cols + c] = value;
        } else {
          dst[r * cols + block * k + c] = value;
        }
      }
    }
  }
  return KIWI_OK;
}

int kiwi_ctrb_matrix(const kiwi_lti *sys, double *dst, size_t capacity,
                     kiwi_error *err) {
  return kiwi__krylov(sys, 0, dst, capacity, "kiwi_ctrb_matrix", err);
}

int kiwi_obsv_matrix(const kiwi_lti *sys, double *dst, size_t capacity,
                     kiwi_error *err) {
  return kiwi__krylov(sys, 1, dst, capacity, "kiwi_obsv_matrix", err);
}

/* 1 if every eigenvalue is strictly inside the stability region, with the
 * boundary widened by `margin` (see kiwi_analysis_options.boundary_tol). */
static int kiwi__all_stable(const double *pairs, size_t count, int discrete,
                            double margin) {
  for (size_t k = 0; k < count; ++k) {
    double re = pairs[2 * k], im = pairs[2 * k + 1];
    if (discrete ? hypot(re, im) >= 1.0 - margin : re >= -margin) {
      return 0;
    }
  }
  return 1;
}

/*
 * Staircase reduction of the column-major pair (a: n x n, b: n x k, both
 * leading dimension n; destroyed). *rank receives the dimension of the
 * controllable subspace, *stable whether the rest is stable.
 */
static int kiwi__staircase(double *a, double *b, size_t n, size_t k,
                           double tol, int discrete, double margin,
                           size_t *rank, int *stable, const char *who,
                           kiwi_error *err) {
  kiwi__fint fn = (kiwi__fint)n, fk = (kiwi__fint)k, one = 1;
  kiwi__fint ncont = 0, indcon = 0, info = 0;
  kiwi__fint ldwork = (kiwi__fint)(n > 3 * k ? n : 3 * k) + 64 * fn;
  double zdummy = 0.0;
  kiwi__fint *ints = malloc((n + k) * sizeof(kiwi__fint));
  double *work = malloc(((size_t)ldwork + n) * sizeof(double));
  double *uncontrollable = malloc(n * n * sizeof(double) + 2 * n * sizeof(double));
  int status = KIWI_OK;
  if (ints == NULL || work == NULL || uncontrollable == NULL) {
    status = kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  } else {
    ab01nd_("N", &fn, &fk, a, &fn, b, &fn, &ncont, &indcon, ints, &zdummy,
            &one, work + ldwork, &tol, ints + n, work, &ldwork, &info, 1);
    if (info != 0) {
      status = kiwi__fail(err, KIWI_ENUMERIC, "%s: SLICOT AB01ND info = %d",
                          who, info);
    }
  }
  if (status == KIWI_OK) {
    size_t nc = (size_t)ncont, nu = n - nc;
    double *block = uncontrollable, *pairs = uncontrollable + n * n;
    for (size_t j = 0; j < nu; ++j) {
      for (size_t i = 0; i < nu; ++i) {
        block[j * nu + i] = a[(nc + j) * n + nc + i];
      }
    }
    status = kiwi__eigenvalues(block, nu, nu > 0 ? nu : 1, pairs, who, err);
    *rank = nc;
    *stable = kiwi__all_stable(pairs, nu, discrete, margin);
  }
  free(ints);
  free(work);
  free(uncontrollable);
  return status;
}

int kiwi_lti_structure(const kiwi_lti *sys,
                       const kiwi_analysis_options *options,
                       kiwi_structure *out, kiwi_error *err) {
  const char *who = "kiwi_lti_structure";
  kiwi_analysis_options opt;
  int status = kiwi__analysis_begin(sys, out, "out", options, &opt, who, err);
  double margin = 0.0;
  if (status == KIWI_OK) {
    status = kiwi__boundary_margin(sys, &opt, NULL, &margin, NULL, who, err);
  }
  kiwi__colsys cs;
  if (status == KIWI_OK) {
    status = kiwi__system_colmajor(sys, opt.balance, &cs, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = cs.n, m = cs.m, p = cs.p;
  int discrete = kiwi_lti_ts(sys) > 0.0;
  double *dual = malloc((n * n + n * p) * sizeof(double));
  if (dual == NULL) {
    kiwi__system_free(&cs);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  /* (A^T, C^T) in column-major: A^T(i, j) = A(j, i) */
  double *at = dual, *ct = dual + n * n;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      at[j * n + i] = cs.a[i * n + j];
    }
    for (size_t r = 0; r < p; ++r) {
      ct[r * n + i] = cs.c[i * p + r];
    }
  }
  kiwi_structure result;
  status = kiwi__staircase(cs.a, cs.b, n, m, opt.rank_tol, discrete, margin,
                           &result.ctrb_rank, &result.stabilizable, who, err);
  if (status == KIWI_OK) {
    status = kiwi__staircase(at, ct, n, p, opt.rank_tol, discrete, margin,
                             &result.obsv_rank, &result.detectable, who, err);
  }
  free(dual);
  kiwi__system_free(&cs);
  if (status == KIWI_OK) {
    result.controllable = result.ctrb_rank == n;
    result.observable = result.obsv_rank == n;
    *out = result;
  }
  return status;
}
