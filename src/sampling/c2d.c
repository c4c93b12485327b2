/*
 * Continuous to discrete: the methods of kiwi/sampling.h but the matched
 * one (c2d_matched.c). Every method is a few products and at most one
 * exponential or one solve on n x n blocks; none inverts A.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "numeric/dense.h"
#include "sampling/sampling_internal.h"
#include "base/constants.h"
#include "base/error.h"
#include "numeric/expm.h"
#include "kiwi/sampling.h"
#include "lti/lti_internal.h"


static const char *const kiwi__method_names[8] = {
    "zoh", "foh", "tustin", "prewarp", "matched", "impulse", "euler",
    "backward"};

const char *kiwi_c2d_method_name(kiwi_c2d_method method) {
  return (unsigned)method < 8 ? kiwi__method_names[method] : "unknown";
}

int kiwi_c2d_method_parse(const char *name, kiwi_c2d_method *method,
                          kiwi_error *err) {
  KIWI__REQUIRE(method, "kiwi_c2d_method_parse", err);
  for (int k = 0; name != NULL && k < 8; ++k) {
    if (strcmp(name, kiwi__method_names[k]) == 0) {
      *method = (kiwi_c2d_method)k;
      return KIWI_OK;
    }
  }
  return kiwi__fail(err, KIWI_EARG,
                    "unknown discretisation method '%s' (use zoh, foh, "
                    "tustin, prewarp, matched, impulse, euler or backward)",
                    name != NULL ? name : "(null)");
}

int kiwi_c2d_options_init(kiwi_c2d_options *options, unsigned version) {
  const char *who = "kiwi_c2d_options_init";
  if (options == NULL) {
    return kiwi__fail(NULL, KIWI_EARG, "%s: options is NULL", who);
  }
  int status = kiwi__check_version(version, KIWI_C2D_OPTIONS_VERSION,
                                   "kiwi_c2d_options", who, NULL);
  if (status == KIWI_OK) { /* the fields of version 1 */
    kiwi_c2d_options defaults = KIWI_C2D_OPTIONS_INIT;
    *options = defaults;
    options->version = version;
  }
  return status;
}

int kiwi_matrix_expm(const double *A, size_t n, double t, double *E,
              kiwi_error *err) {
  if (A == NULL || E == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_matrix_expm: %s is NULL",
                      A == NULL ? "A" : "E");
  }
  if (n < 1 || n > KIWI_LTI_MAX_DIM || !isfinite(t)) {
    return kiwi__fail(err, KIWI_EARG,
                      "kiwi_matrix_expm: need 1 <= n <= %u and a finite t (got n = "
                      "%zu, t = %g)",
                      KIWI_LTI_MAX_DIM, n, t);
  }
  for (size_t k = 0; k < n * n; ++k) {
    if (!isfinite(A[k])) {
      return kiwi__fail(err, KIWI_EARG, "kiwi_matrix_expm: A(%zu,%zu) is not finite",
                        k / n + 1, k % n + 1);
    }
  }
  return kiwi__expm_block(A, NULL, NULL, n, 0, t, E, NULL, NULL, "kiwi_matrix_expm",
                          err);
}

/*
 * D <- D + s X Z for row-major D (r x c), X (r x k), Z (k x c). An entry
 * whose result is below the rounding bound of its own sum, 2 (k + 2) eps
 * (|D| + |s| sum |X| |Z|), is zero to working precision and is set to an
 * exact 0: the Tustin D of the Ethon's v_xi / u_2, zero by symmetry, would
 * otherwise be a constant 1e-22 of cancellation noise.
 */
void kiwi__add_product(double *D, double s, const double *X, const double *Z,
                       size_t r, size_t k, size_t c) {
  for (size_t i = 0; i < r; ++i) {
    for (size_t j = 0; j < c; ++j) {
      double sum = 0.0, bound = 0.0;
      for (size_t l = 0; l < k; ++l) {
        sum += X[i * k + l] * Z[l * c + j];
        bound += fabs(X[i * k + l] * Z[l * c + j]);
      }
      double value = D[i * c + j] + s * sum;
      bound = fabs(D[i * c + j]) + fabs(s) * bound;
      D[i * c + j] =
          fabs(value) <= 2.0 * ((double)k + 2.0) * DBL_EPSILON * bound ? 0.0
                                                                       : value;
    }
  }
}

/* The discrete system (Ad, Bd, Cd, Dd) at ts, names copied from `from`
 * (states only when keep_states). */
int kiwi__c2d_finish(kiwi_lti **out, const kiwi_lti *from, size_t n,
                     double ts, const double *Ad, const double *Bd,
                     const double *Cd, const double *Dd, int keep_states,
                     const char *who, kiwi_error *err) {
  kiwi_error inner = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = kiwi_lti_create(&sys, n, kiwi_lti_input_count(from),
                               kiwi_lti_output_count(from), ts, Ad, Bd, Cd, Dd,
                               &inner);
  if (status != KIWI_OK) { /* only non-finite results can get here */
    return kiwi__fail(err, status == KIWI_EARG ? KIWI_ENUMERIC : status,
                      "%s: %s", who, inner.message);
  }
  for (int kind = keep_states ? 0 : 1; kind < 3; ++kind) {
    kiwi__lti_copy_names(sys, from, (kiwi_lti_signal)kind);
  }
  *out = sys;
  return KIWI_OK;
}

/* F = (I - k A)^-1 applied to the right-hand sides [I | B] (LAPACK dgesv):
 * returns F (n x n) and F B (n x m). KIWI_ESINGULAR when I - k A is. */
static int kiwi__resolvent(const double *A, const double *B, size_t n,
                           size_t m, double k, double *F, double *FB,
                           const char *who, kiwi_error *err) {
  double *lhs = malloc((n * n + n * (n + m)) * sizeof(double));
  lapack_int *piv = malloc(n * sizeof(lapack_int));
  if (lhs == NULL || piv == NULL) {
    free(lhs);
    free(piv);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *rhs = lhs + n * n;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      lhs[i * n + j] = (i == j ? 1.0 : 0.0) - k * A[i * n + j];
      rhs[i * (n + m) + j] = i == j ? 1.0 : 0.0;
    }
    for (size_t j = 0; j < m; ++j) {
      rhs[i * (n + m) + n + j] = B[i * m + j];
    }
  }
  lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n,
                                  (lapack_int)(n + m), lhs, (lapack_int)n, piv,
                                  rhs, (lapack_int)(n + m));
  for (size_t i = 0; info == 0 && i < n; ++i) {
    memcpy(F + i * n, rhs + i * (n + m), n * sizeof(double));
    memcpy(FB + i * m, rhs + i * (n + m) + n, m * sizeof(double));
  }
  free(lhs);
  free(piv);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ESINGULAR,
                      "%s: I - %g A is singular: A has an eigenvalue at %g "
                      "(LAPACK dgesv info = %d)",
                      who, k, 1.0 / k, (int)info);
  }
  return KIWI_OK;
}

int kiwi__check_c2d_options(const kiwi_c2d_options *opt, double ts,
                            const char *who, kiwi_error *err) {
  int status = kiwi__check_version(opt->version, KIWI_C2D_OPTIONS_VERSION,
                                   "kiwi_c2d_options", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if ((unsigned)opt->method >= 8) {
    return kiwi__fail(err, KIWI_EARG, "%s: options->method = %d is not a "
                                      "method", who, (int)opt->method);
  }
  if (opt->method == KIWI_C2D_PREWARP &&
      !(isfinite(opt->prewarp) && opt->prewarp > 0.0 &&
        opt->prewarp * ts < KIWI__PI)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: prewarp frequency w0 = %g rad/s: need 0 < w0 < "
                      "pi/ts = %g rad/s",
                      who, opt->prewarp, KIWI__PI / ts);
  }
  return KIWI_OK;
}

static int kiwi__check_c2d(const kiwi_lti *sys, double ts,
                           const kiwi_c2d_options *opt, const char *who,
                           kiwi_error *err) {
  KIWI__REQUIRE(sys, who, err);
  if (kiwi_lti_ts(sys) != 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is already discrete (ts = %g s)", who,
                      kiwi_lti_ts(sys));
  }
  if (!isfinite(ts) || ts < KIWI_LTI_MIN_TS) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: ts = %g: the sampling time must be a finite "
                      "number of seconds >= %g",
                      who, ts, KIWI_LTI_MIN_TS);
  }
  return kiwi__check_c2d_options(opt, ts, who, err);
}

int kiwi_lti_c2d(kiwi_lti **out, const kiwi_lti *sys, double ts,
             const kiwi_c2d_options *options, kiwi_error *err) {
  const char *who = "kiwi_lti_c2d";
  KIWI__BEGIN_CREATE(out, who, err);
  kiwi_c2d_options defaults = KIWI_C2D_OPTIONS_INIT;
  const kiwi_c2d_options *opt = options != NULL ? options : &defaults;
  int status = kiwi__check_c2d(sys, ts, opt, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  if (n == 0) { /* a static gain: the same D for every method */
    return kiwi__c2d_finish(out, sys, 0, ts, NULL, NULL, NULL,
                            kiwi_lti_data(sys, KIWI_LTI_D), 0, who, err);
  }
  if (opt->method == KIWI_C2D_MATCHED) {
    return kiwi__c2d_matched(out, sys, ts, who, err);
  }
  const double *A = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *B = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C);
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D);
  /* Ad, Bd, Cd, Dd, then scratch: G (n x m), S (n x n, n x 2m or p x m),
   * N (2m x 2m), T2 (n x m or p x m) */
  size_t s_size = n * n > 2 * n * m ? n * n : 2 * n * m;
  s_size = s_size > p * m ? s_size : p * m;
  size_t t_size = (n > p ? n : p) * m;
  double *work = malloc((n * n + n * m + p * n + p * m + n * m + s_size +
                         4 * m * m + t_size) * sizeof(double));
  if (work == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *Ad = work, *Bd = Ad + n * n, *Cd = Bd + n * m, *Dd = Cd + p * n;
  double *G = Dd + p * m, *S = G + n * m, *N = S + s_size, *T2 = N + 4 * m * m;
  memcpy(Cd, C, p * n * sizeof(double));
  memcpy(Dd, D, p * m * sizeof(double));
  int keep_states = 0;
  switch (opt->method) {
  case KIWI_C2D_ZOH:
  case KIWI_C2D_IMPULSE:
    status = kiwi__expm_block(A, B, NULL, n, m, ts, Ad, G, NULL, who, err);
    if (status == KIWI_OK && opt->method == KIWI_C2D_ZOH) {
      memcpy(Bd, G, n * m * sizeof(double));
    } else if (status == KIWI_OK) { /* Bd = T Ad B, Dd = D + T C B */
      kiwi__matmul(Ad, B, Bd, n, n, m);
      for (size_t k = 0; k < n * m; ++k) {
        Bd[k] *= ts;
      }
      kiwi__add_product(Dd, ts, C, B, p, n, m);
    }
    keep_states = 1;
    break;
  case KIWI_C2D_FOH: {
    /* exp([A B 0; 0 0 I/T; 0 0 0] T): E = [B 0], N = [0 I/T; 0 0] */
    double *E = S; /* n x 2m */
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < 2 * m; ++j) {
        E[i * 2 * m + j] = j < m ? B[i * m + j] : 0.0;
      }
    }
    for (size_t i = 0; i < 2 * m; ++i) {
      for (size_t j = 0; j < 2 * m; ++j) {
        N[i * 2 * m + j] = (i < m && j == i + m) ? 1.0 / ts : 0.0;
      }
    }
    double *E2 = malloc(n * 2 * m * sizeof(double));
    status = E2 == NULL ? kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who)
                        : kiwi__expm_block(A, E, N, n, 2 * m, ts, Ad, E2, NULL,
                                           who, err);
    if (status == KIWI_OK) { /* G1 = E2(:, 0:m), G2 = E2(:, m:2m) */
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < m; ++j) {
          G[i * m + j] = E2[i * 2 * m + j] - E2[i * 2 * m + m + j]; /* G1 - G2 */
          T2[i * m + j] = E2[i * 2 * m + m + j];                    /* G2 */
        }
      }
      kiwi__matmul(Ad, T2, Bd, n, n, m);
      for (size_t k = 0; k < n * m; ++k) {
        Bd[k] += G[k];
      }
      kiwi__add_product(Dd, 1.0, C, T2, p, n, m);
    }
    free(E2);
    break;
  }
  case KIWI_C2D_TUSTIN:
  case KIWI_C2D_PREWARP:
  case KIWI_C2D_BACKWARD: {
    double w0 = opt->prewarp;
    double k = opt->method == KIWI_C2D_TUSTIN
                   ? ts / 2.0
                   : (opt->method == KIWI_C2D_PREWARP ? tan(w0 * ts / 2.0) / w0
                                                      : ts);
    status = kiwi__resolvent(A, B, n, m, k, S, G, who, err); /* S = F, G = F B */
    if (status != KIWI_OK) {
      break;
    }
    if (opt->method == KIWI_C2D_BACKWARD) { /* Ad = F, Bd = T F B, Cd = C F */
      memcpy(Ad, S, n * n * sizeof(double));
      for (size_t q = 0; q < n * m; ++q) {
        Bd[q] = ts * G[q];
      }
      kiwi__matmul(C, S, Cd, p, n, n);
      kiwi__add_product(Dd, ts, C, G, p, n, m);
      break;
    }
    /* Ad = F (I + k A) = 2F - I, Bd = sqrt(2k) F B, Cd = sqrt(2k) C F,
     * Dd = D + k C F B */
    double root = sqrt(2.0 * k);
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        Ad[i * n + j] = 2.0 * S[i * n + j] - (i == j ? 1.0 : 0.0);
      }
    }
    for (size_t q = 0; q < n * m; ++q) {
      Bd[q] = root * G[q];
    }
    kiwi__matmul(C, S, Cd, p, n, n);
    for (size_t q = 0; q < p * n; ++q) {
      Cd[q] *= root;
    }
    kiwi__add_product(Dd, k, C, G, p, n, m);
    break;
  }
  case KIWI_C2D_EULER:
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        Ad[i * n + j] = (i == j ? 1.0 : 0.0) + ts * A[i * n + j];
      }
    }
    for (size_t q = 0; q < n * m; ++q) {
      Bd[q] = ts * B[q];
    }
    keep_states = 1;
    break;
  case KIWI_C2D_MATCHED:
    break; /* handled above */
  }
  if (status == KIWI_OK) {
    status = kiwi__c2d_finish(out, sys, n, ts, Ad, Bd, Cd, Dd, keep_states,
                              who, err);
  }
  free(work);
  return status;
}
