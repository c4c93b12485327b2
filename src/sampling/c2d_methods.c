/*
 * The state-space sampling methods of kiwi_lti_c2d, one function each, in
 * the table kiwi__c2d_method_table (the matched method works on zeros and
 * poles instead: c2d_matched.c). Each fills Ad, Bd and adjusts Cd, Dd (which
 * start as C and D); none inverts A. Every method is a few products and at
 * most one exponential (numeric/expm.c) or one factorisation (LAPACK
 * dgetf2).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "numeric/dense.h"
#include "numeric/expm.h"
#include "numeric/slicot.h"
#include "sampling/sampling_internal.h"

/* Zero-order hold: [Ad Bd] from exp([A B; 0 0] T). */
static int kiwi__zoh(kiwi__c2d_job *j) {
  j->keep_states = 1;
  return kiwi__expm_block(j->A, j->B, NULL, j->n, j->m, j->ts, j->Ad, j->Bd,
                          NULL, j->who, j->err);
}

/* Impulse invariance: Ad = e^(AT), Bd = T Ad B, Dd = D + T C B (MATLAB's
 * scaling: the samples of T times the impulse response). */
static int kiwi__impulse(kiwi__c2d_job *j) {
  size_t n = j->n, m = j->m;
  double *G = malloc((n * m + 1) * sizeof(double));
  if (G == NULL) {
    return kiwi__fail(j->err, KIWI_ENOMEM, "%s: no memory", j->who);
  }
  int status = kiwi__expm_block(j->A, j->B, NULL, n, m, j->ts, j->Ad, G, NULL,
                                j->who, j->err);
  if (status == KIWI_OK) {
    kiwi__matmul(j->Ad, j->B, j->Bd, n, n, m);
    for (size_t k = 0; k < n * m; ++k) {
      j->Bd[k] *= j->ts;
    }
    kiwi__add_product(j->Dd, j->ts, j->C, j->B, j->p, n, m);
  }
  free(G);
  j->keep_states = 1;
  return status;
}

/* First-order hold (triangle): exp([A B 0; 0 0 I/T; 0 0 0] T) gives G1 and
 * G2; Bd = G1 - G2 + Ad G2, Dd = D + C G2 (states change: x - G2 u). */
static int kiwi__foh(kiwi__c2d_job *j) {
  size_t n = j->n, m = j->m, p = j->p;
  double *E = calloc(3 * n * 2 * m + 4 * m * m, sizeof(double));
  if (E == NULL) {
    return kiwi__fail(j->err, KIWI_ENOMEM, "%s: no memory", j->who);
  }
  double *E2 = E + n * 2 * m, *G = E2 + n * 2 * m, *G2 = G + n * m;
  double *N = E2 + 2 * n * 2 * m;
  for (size_t i = 0; i < n; ++i) { /* E = [B 0] */
    for (size_t c = 0; c < 2 * m; ++c) {
      E[i * 2 * m + c] = c < m ? j->B[i * m + c] : 0.0;
    }
  }
  for (size_t i = 0; i < 2 * m; ++i) { /* N = [0 I/T; 0 0] */
    for (size_t c = 0; c < 2 * m; ++c) {
      N[i * 2 * m + c] = (i < m && c == i + m) ? 1.0 / j->ts : 0.0;
    }
  }
  int status = kiwi__expm_block(j->A, E, N, n, 2 * m, j->ts, j->Ad, E2, NULL,
                                j->who, j->err);
  if (status == KIWI_OK) { /* G1 = E2(:, 0:m), G2 = E2(:, m:2m) */
    for (size_t i = 0; i < n; ++i) {
      for (size_t c = 0; c < m; ++c) {
        G[i * m + c] = E2[i * 2 * m + c] - E2[i * 2 * m + m + c]; /* G1 - G2 */
        G2[i * m + c] = E2[i * 2 * m + m + c];
      }
    }
    kiwi__matmul(j->Ad, G2, j->Bd, n, n, m);
    for (size_t k = 0; k < n * m; ++k) {
      j->Bd[k] += G[k];
    }
    kiwi__add_product(j->Dd, 1.0, j->C, G2, p, n, m);
  }
  free(E);
  return status;
}

/* F = (I - k A)^-1 (n x n) and F B (n x m), LAPACK dgetf2 and dgetrs.
 * The row-major I - k A is the column-major (I - k A)^T, whose inverse,
 * column-major, is F row-major: one factorisation, the identity as the
 * right-hand side, and no transposed copies. KIWI_ESINGULAR when I - k A
 * is singular. */
static int kiwi__resolvent(const kiwi__c2d_job *j, double k, double *F,
                           double *FB) {
  size_t n = j->n, m = j->m;
  double *lhs = malloc(n * n * sizeof(double));
  kiwi__fint *piv = malloc(n * sizeof(kiwi__fint));
  if (lhs == NULL || piv == NULL) {
    free(lhs);
    free(piv);
    return kiwi__fail(j->err, KIWI_ENOMEM, "%s: cannot allocate workspace",
                      j->who);
  }
  for (size_t r = 0; r < n; ++r) {
    for (size_t c = 0; c < n; ++c) {
      lhs[r * n + c] = (r == c ? 1.0 : 0.0) - k * j->A[r * n + c];
      F[r * n + c] = r == c ? 1.0 : 0.0;
    }
  }
  kiwi__fint fn = (kiwi__fint)n, info = 0;
  dgetf2_(&fn, &fn, lhs, &fn, piv, &info);
  if (info == 0) {
    dgetrs_("N", &fn, &fn, lhs, &fn, piv, F, &fn, &info, 1);
  }
  free(lhs);
  free(piv);
  if (info != 0) {
    return kiwi__fail(j->err, KIWI_ESINGULAR,
                      "%s: I - %g A is singular: A has an eigenvalue at %g "
                      "(LAPACK dgetf2 info = %d)",
                      j->who, k, 1.0 / k, (int)info);
  }
  kiwi__matmul(F, j->B, FB, n, n, m);
  return KIWI_OK;
}

/* s = (z - 1) / (k (z + 1)): Tustin (k = T/2) and Tustin prewarped at w0
 * (k = tan(w0 T / 2) / w0), in the balanced form Ad = 2F - I, Bd = sqrt(2k)
 * F B, Cd = sqrt(2k) C F, Dd = D + k C F B, F = (I - k A)^-1. */
static int kiwi__bilinear(kiwi__c2d_job *j) {
  size_t n = j->n, m = j->m, p = j->p;
  double k = j->method == KIWI_C2D_PREWARP
                 ? tan(j->prewarp * j->ts / 2.0) / j->prewarp
                 : j->ts / 2.0;
  double *F = malloc((n * n + n * m) * sizeof(double));
  if (F == NULL) {
    return kiwi__fail(j->err, KIWI_ENOMEM, "%s: no memory", j->who);
  }
  double *FB = F + n * n;
  int status = kiwi__resolvent(j, k, F, FB);
  if (status == KIWI_OK) {
    double root = sqrt(2.0 * k);
    for (size_t r = 0; r < n; ++r) {
      for (size_t c = 0; c < n; ++c) {
        j->Ad[r * n + c] = 2.0 * F[r * n + c] - (r == c ? 1.0 : 0.0);
      }
    }
    for (size_t q = 0; q < n * m; ++q) {
      j->Bd[q] = root * FB[q];
    }
    kiwi__matmul(j->C, F, j->Cd, p, n, n);
    for (size_t q = 0; q < p * n; ++q) {
      j->Cd[q] *= root;
    }
    kiwi__add_product(j->Dd, k, j->C, FB, p, n, m);
  }
  free(F);
  return status;
}

/* Backward Euler, s = (z - 1) / (T z): Ad = F, Bd = T F B, Cd = C F, Dd =
 * D + T C F B with F = (I - T A)^-1. */
static int kiwi__backward(kiwi__c2d_job *j) {
  size_t n = j->n, m = j->m, p = j->p;
  double *F = malloc((n * n + n * m) * sizeof(double));
  if (F == NULL) {
    return kiwi__fail(j->err, KIWI_ENOMEM, "%s: no memory", j->who);
  }
  double *FB = F + n * n;
  int status = kiwi__resolvent(j, j->ts, F, FB);
  if (status == KIWI_OK) {
    memcpy(j->Ad, F, n * n * sizeof(double));
    for (size_t q = 0; q < n * m; ++q) {
      j->Bd[q] = j->ts * FB[q];
    }
    kiwi__matmul(j->C, F, j->Cd, p, n, n);
    kiwi__add_product(j->Dd, j->ts, j->C, FB, p, n, m);
  }
  free(F);
  return status;
}

/* Forward Euler, s = (z - 1) / T: Ad = I + T A, Bd = T B. */
static int kiwi__euler(kiwi__c2d_job *j) {
  size_t n = j->n;
  for (size_t r = 0; r < n; ++r) {
    for (size_t c = 0; c < n; ++c) {
      j->Ad[r * n + c] = (r == c ? 1.0 : 0.0) + j->ts * j->A[r * n + c];
    }
  }
  for (size_t q = 0; q < n * j->m; ++q) {
    j->Bd[q] = j->ts * j->B[q];
  }
  j->keep_states = 1;
  return KIWI_OK;
}

/* Indexed by kiwi_c2d_method; NULL for the matched method. */
kiwi__c2d_method_fn *const kiwi__c2d_method_table[8] = {
    [KIWI_C2D_ZOH] = kiwi__zoh,         [KIWI_C2D_FOH] = kiwi__foh,
    [KIWI_C2D_TUSTIN] = kiwi__bilinear, [KIWI_C2D_PREWARP] = kiwi__bilinear,
    [KIWI_C2D_MATCHED] = NULL,          [KIWI_C2D_IMPULSE] = kiwi__impulse,
    [KIWI_C2D_EULER] = kiwi__euler,     [KIWI_C2D_BACKWARD] = kiwi__backward};
