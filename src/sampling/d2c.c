/*
 * Discrete to continuous: the inverses of the zoh, Tustin and prewarped
 * Tustin samplings.
 *   zoh:     [A B; 0 0] = log([Ad Bd; 0 I]) / T, C = Cd, D = Dd;
 *   tustin:  with beta = 1/k and G = (I + Ad)^-1,
 *            A = beta G (Ad - I), B = sqrt(2 beta) G Bd,
 *            C = sqrt(2 beta) Cd G, D = Dd - Cd G Bd,
 *            the exact inverse of the balanced form kiwi_lti_c2d produces, for
 *            k = T/2 (tustin) or k = tan(w0 T/2)/w0 (prewarp).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sampling/sampling_internal.h"
#include "base/error.h"
#include "kiwi/sampling.h"
#include "numeric/dense.h"
#include "numeric/logm.h"

static int kiwi__d2c_zoh(kiwi_lti **out, const kiwi_lti *sys, const char *who,
                         kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         full = n + m;
  double ts = kiwi_lti_ts(sys);
  const double *Ad = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *Bd = kiwi_lti_data(sys, KIWI_LTI_B);
  double *M = malloc((2 * full * full + n * n + n * m) * sizeof(double));
  if (M == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *L = M + full * full, *A = L + full * full, *B = A + n * n;
  for (size_t i = 0; i < full; ++i) {
    for (size_t j = 0; j < full; ++j) {
      double v = 0.0;
      if (i < n) {
        v = j < n ? Ad[i * n + j] : Bd[i * m + j - n];
      } else {
        v = i == j ? 1.0 : 0.0;
      }
      M[i * full + j] = v;
    }
  }
  int status = kiwi__logm(M, full, L, who, err);
  if (status == KIWI_OK) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        A[i * n + j] = L[i * full + j] / ts;
      }
      for (size_t j = 0; j < m; ++j) {
        B[i * m + j] = L[i * full + n + j] / ts;
      }
    }
    status =
        kiwi__c2d_finish(out, sys, n, 0.0, A, B, kiwi_lti_data(sys, KIWI_LTI_C),
                         kiwi_lti_data(sys, KIWI_LTI_D), 1, who, err);
  }
  free(M);
  return status;
}

static int kiwi__d2c_tustin(kiwi_lti **out, const kiwi_lti *sys, double half,
                            const char *who, kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  double beta = 1.0 / half, root = sqrt(2.0 * beta);
  const double *Ad = kiwi_lti_data(sys, KIWI_LTI_A);
  const double *Bd = kiwi_lti_data(sys, KIWI_LTI_B);
  const double *Cd = kiwi_lti_data(sys, KIWI_LTI_C);
  const double *Dd = kiwi_lti_data(sys, KIWI_LTI_D);
  /* G [Ad - I | Bd | I] by one solve with (I + Ad) */
  size_t cols = 2 * n + m;
  double *work =
      malloc((n * n + n * cols + n * n + n * m + p * n + p * m + p * m) *
             sizeof(double));
  lapack_int *piv = malloc(n * sizeof(lapack_int));
  if (work == NULL || piv == NULL) {
    free(work);
    free(piv);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  double *lhs = work, *rhs = lhs + n * n, *A = rhs + n * cols, *B = A + n * n,
         *C = B + n * m, *D = C + p * n, *CGB = D + p * m;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double eye = i == j ? 1.0 : 0.0;
      lhs[i * n + j] = Ad[i * n + j] + eye;
      rhs[i * cols + j] = Ad[i * n + j] - eye;
      rhs[i * cols + n + m + j] = eye;
    }
    for (size_t j = 0; j < m; ++j) {
      rhs[i * cols + n + j] = Bd[i * m + j];
    }
  }
  lapack_int info =
      LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)cols, lhs,
                    (lapack_int)n, piv, rhs, (lapack_int)cols);
  int status = KIWI_OK;
  if (info != 0) {
    status = kiwi__fail(err, KIWI_ESINGULAR,
                        "%s: I + Ad is singular: Ad has an eigenvalue at -1, "
                        "which no continuous system maps to (LAPACK dgesv "
                        "info = %d)",
                        who, (int)info);
  } else {
    double *G = malloc(n * n * sizeof(double)),
           *GB = malloc(n * m * sizeof(double));
    if (G == NULL || GB == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
    } else {
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) {
          A[i * n + j] = beta * rhs[i * cols + j];
          G[i * n + j] = rhs[i * cols + n + m + j];
        }
        for (size_t j = 0; j < m; ++j) {
          GB[i * m + j] = rhs[i * cols + n + j];
          B[i * m + j] = root * GB[i * m + j];
        }
      }
      kiwi__matmul(Cd, G, C, p, n, n);
      kiwi__matmul(Cd, GB, CGB, p, n, m);
      for (size_t k = 0; k < p * n; ++k) {
        C[k] *= root;
      }
      for (size_t k = 0; k < p * m; ++k) {
        D[k] = Dd[k] - CGB[k];
      }
      status = kiwi__c2d_finish(out, sys, n, 0.0, A, B, C, D, 0, who, err);
    }
    free(G);
    free(GB);
  }
  free(work);
  free(piv);
  return status;
}

int kiwi_lti_d2c(kiwi_lti **out, const kiwi_lti *sys,
                 const kiwi_c2d_options *options, kiwi_error *err) {
  const char *who = "kiwi_lti_d2c";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(sys, who, err);
  double ts = kiwi_lti_ts(sys);
  if (ts <= 0.0) {
    return kiwi__fail(err, KIWI_EARG, "%s: the system is continuous already",
                      who);
  }
  kiwi_c2d_options defaults = KIWI_C2D_OPTIONS_INIT;
  const kiwi_c2d_options *opt = options != NULL ? options : &defaults;
  int status = kiwi__check_c2d_options(opt, ts, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi_c2d_method method = opt->method;
  if (method != KIWI_C2D_ZOH && method != KIWI_C2D_TUSTIN &&
      method != KIWI_C2D_PREWARP) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: method '%s': only zoh, tustin and prewarp have an "
                      "inverse",
                      who, kiwi_c2d_method_name(method));
  }
  if (kiwi_lti_state_count(sys) == 0) { /* a static gain: D for every method */
    return kiwi__c2d_finish(out, sys, 0, 0.0, NULL, NULL, NULL,
                            kiwi_lti_data(sys, KIWI_LTI_D), 0, who, err);
  }
  if (method == KIWI_C2D_ZOH) {
    return kiwi__d2c_zoh(out, sys, who, err);
  }
  double k = method == KIWI_C2D_TUSTIN
                 ? ts / 2.0
                 : tan(opt->prewarp * ts / 2.0) / opt->prewarp;
  return kiwi__d2c_tustin(out, sys, k, who, err);
}
