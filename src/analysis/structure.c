/*
 * Controllability, observability, stabilizability and detectability.
 *
 * The decisions come from the orthogonal staircase form of (A, B)
 * (staircase.h: backward stable, ranks decided relative to the norms of B
 * and A), after the states no input reaches have been split off by
 * structure and the rest scaled with TB01ID; the dual pair (A^T, C^T) gives
 * observability. The uncontrollable block that the staircase leaves in the
 * lower right corner of Q^T A Q, with the split-off block, carries the
 * uncontrollable modes; their stability decides stabilizability.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/channel.h"
#include "analysis/analysis_common.h"
#include "numeric/dense.h"
#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/analysis.h"
#include "numeric/balance.h"
#include "numeric/slicot.h"
#include "numeric/staircase.h"

/* Powers of A applied from the right (ctrb: A^k B) or the left (obsv:
 * C A^k); shared by both matrix builders. */
static int kiwi__krylov(const kiwi_lti *sys, int observe, double *dst,
                        size_t capacity, const char *who, kiwi_error *err) {
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  size_t n = kiwi_lti_state_count(sys);
  size_t k = observe ? kiwi_lti_output_count(sys) : kiwi_lti_input_count(sys);
  if (KIWI__IS_SIZE_QUERY(dst, capacity)) {
    return kiwi__size_answer(n * n * k, 0, who, err);
  }
  int checked =
      kiwi__check_buffer(dst, capacity, n * n * k, "dst", "doubles", who, err);
  if (checked != KIWI_OK) {
    return checked;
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
        } else if (observe) { /* (C A^b)(r, c) = sum_l (C A^(b-1))(r, l) A(l, c)
                               */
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

int kiwi_lti_ctrb_matrix(const kiwi_lti *sys, double *dst, size_t capacity,
                         kiwi_error *err) {
  return kiwi__krylov(sys, 0, dst, capacity, "kiwi_lti_ctrb_matrix", err);
}

int kiwi_lti_obsv_matrix(const kiwi_lti *sys, double *dst, size_t capacity,
                         kiwi_error *err) {
  return kiwi__krylov(sys, 1, dst, capacity, "kiwi_lti_obsv_matrix", err);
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

/* Stability of the eigenvalues of the leading `order` block of the
 * column-major matrix a (leading dimension ld; destroyed). */
static int kiwi__block_stable(double *a, size_t order, size_t ld, int discrete,
                              double margin, int *stable, const char *who,
                              kiwi_error *err) {
  *stable = 1;
  if (order == 0) {
    return KIWI_OK;
  }
  double *pairs = malloc(2 * order * sizeof(double));
  if (pairs == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  int status = kiwi__eigenvalues(a, order, ld, pairs, who, err);
  if (status == KIWI_OK) {
    *stable = kiwi__all_stable(pairs, order, discrete, margin);
  }
  free(pairs);
  return status;
}

/*
 * The controllable subspace of (A, B), or for `dual` the observable one of
 * (A, C) as the controllable one of (A^T, C^T). States no input reaches
 * (no output sees) are split off by structure first: they form an exactly
 * decoupled block. The rest, its inputs scaled to unit columns (which
 * changes no subspace) and balanced with TB01ID, goes through the
 * staircase. *stable: every mode outside the subspace is stable.
 */
static int kiwi__subspace(const kiwi_lti *sys, const kiwi__paths *paths,
                          int dual, const kiwi_analysis_options *opt,
                          double margin, size_t *rank, int *stable,
                          const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys), k_in = dual ? p : m;
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  const size_t *dist = dual ? paths->to_output : paths->from_input;
  size_t *order = malloc(n * sizeof(size_t) + 1);
  double *a = malloc((n * n + n * k_in + n + 1) * sizeof(double));
  if (order == NULL || a == NULL) {
    free(order);
    free(a);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *b = a + n * n, *scale = b + n * k_in;
  size_t nr = 0, nu = 0; /* reached states first, then the others */
  for (size_t k = 0; k < n; ++k) {
    int reached = 0;
    for (size_t j = 0; j < k_in && !reached; ++j) {
      reached = dist[j * n + k] != KIWI__NO_PATH;
    }
    if (reached) {
      order[nr++] = k;
    } else {
      order[n - 1 - nu++] = k; /* from the end: reversed, which is harmless */
    }
  }
  for (size_t r = 0; r < n; ++r) { /* permuted (and transposed when dual) */
    for (size_t q = 0; q < n; ++q) {
      a[q * n + r] =
          dual ? A[order[q] * n + order[r]] : A[order[r] * n + order[q]];
    }
    for (size_t j = 0; j < k_in; ++j) {
      b[j * n + r] = dual ? C[j * n + order[r]] : B[order[r] * m + j];
    }
  }
  int status = KIWI_OK;
  int stable_rest = 1, stable_split = 1;
  size_t nc = 0;
  if (nr > 0) {
    /* the reached block in a compact copy: leading dimension nr */
    double *ar = malloc((nr * nr + nr * k_in) * sizeof(double));
    if (ar == NULL) {
      status =
          kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
    } else {
      double *br = ar + nr * nr;
      for (size_t q = 0; q < nr; ++q) {
        memcpy(ar + q * nr, a + q * n, nr * sizeof(double));
      }
      for (size_t j = 0; j < k_in; ++j) {
        memcpy(br + j * nr, b + j * n, nr * sizeof(double));
        double norm = kiwi__frobenius(br + j * nr, nr, 1, nr);
        for (size_t r = 0; norm > 0.0 && r < nr; ++r) {
          br[j * nr + r] /= norm;
        }
      }
      if (opt->balance) {
        double dummy = 0.0;
        kiwi__fint info =
            kiwi__balance('B', nr, k_in, 0, ar, nr, br, nr, &dummy, 1, scale);
        if (info != 0) {
          status = kiwi__fail(err, KIWI_ENUMERIC,
                              "%s: balancing failed (info = %d)", who, info);
        }
      }
      kiwi__rank_scale rs = {opt->rank_tol, kiwi__frobenius(br, nr, k_in, nr),
                             kiwi__frobenius(ar, nr, nr, nr)};
      if (status == KIWI_OK) {
        status = kiwi__staircase(nr, k_in, 0, ar, nr, br, nr, NULL, 1, &rs, &nc,
                                 who, err);
      }
      if (status == KIWI_OK) {
        status = kiwi__block_stable(ar + nc * nr + nc, nr - nc, nr,
                                    kiwi_lti_ts(sys) > 0.0, margin,
                                    &stable_rest, who, err);
      }
      free(ar);
    }
  }
  if (status == KIWI_OK) {
    status = kiwi__block_stable(a + nr * n + nr, nu, n, kiwi_lti_ts(sys) > 0.0,
                                margin, &stable_split, who, err);
  }
  free(order);
  free(a);
  *rank = nc;
  *stable = stable_rest && stable_split;
  return status;
}

int kiwi_lti_structure(const kiwi_lti *sys,
                       const kiwi_analysis_options *options,
                       kiwi_structure *out, kiwi_error *err) {
  const char *who = "kiwi_lti_structure";
  kiwi_analysis_options opt;
  int status = kiwi__analysis_begin(sys, out, "out", options, &opt, who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_version(out->version, KIWI_STRUCTURE_VERSION,
                                 "kiwi_structure", who, err);
  }
  double margin = 0.0;
  if (status == KIWI_OK) {
    status = kiwi__boundary_margin(sys, &opt, NULL, &margin, NULL, who, err);
  }
  kiwi__paths paths = {0, 0, 0, NULL, NULL};
  if (status == KIWI_OK) {
    status = kiwi__paths_create(&paths, sys, who, err);
  }
  kiwi_structure result = KIWI_STRUCTURE_INIT;
  if (status == KIWI_OK) {
    result.version = out->version;
    status = kiwi__subspace(sys, &paths, 0, &opt, margin, &result.ctrb_rank,
                            &result.stabilizable, who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__subspace(sys, &paths, 1, &opt, margin, &result.obsv_rank,
                            &result.detectable, who, err);
  }
  kiwi__paths_free(&paths);
  if (status == KIWI_OK) {
    size_t n = kiwi_lti_state_count(sys);
    result.controllable = result.ctrb_rank == n;
    result.observable = result.obsv_rank == n;
    *out = result;
  }
  return status;
}
