/*
 * The algebraic Riccati equations of LQR and Kalman designs, by SLICOT
 * SB02OD (deflating subspaces of the extended pencil, no explicit
 * inverse of R), then the gain by a Cholesky solve, the residual of the
 * equation and the stability of the closed loop as checks.
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "design/design_internal.h"
#include "numeric/dense.h"
#include "numeric/slicot.h"

/* Frobenius norm of a row-major rows x cols matrix. */
static double kiwi__norm(const double *M, size_t rows, size_t cols) {
  double sum = 0.0;
  for (size_t k = 0; k < rows * cols; ++k) {
    sum += M[k] * M[k];
  }
  return sqrt(sum);
}

/* |Res| against the rounding noise of computing it: the largest
 * |Res_ij| / (eps T_ij), T the same sum as Res with every term and factor
 * in absolute value (|A'||X| + |X||A| + |Q| + |F'||K|, or |A'||X||A| +
 * |X| + |Q| + |F'||K|). Near 1 the residual is rounding and says nothing
 * about X's error; infinity where T_ij is 0 and Res_ij is not, or when
 * the workspace cannot be allocated (then the caller refines as if the
 * residual were real). F is m x n (row-major), K m x n. */
static double kiwi__residual_noise(int discrete, size_t n, size_t m,
                                   const double *A, const double *Q,
                                   const double *X, const double *F,
                                   const double *K, const double *Res) {
  double *absA = malloc((3 * n * n + 1) * sizeof(double));
  if (absA == NULL) {
    return (double)INFINITY;
  }
  double *absX = absA + n * n, *T = absX + n * n;
  for (size_t k = 0; k < n * n; ++k) {
    absA[k] = fabs(A[k]);
    absX[k] = fabs(X[k]);
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double t = fabs(Q[i * n + j]);
      for (size_t l = 0; l < m; ++l) { /* |F'| |K| */
        t += fabs(F[l * n + i]) * fabs(K[l * n + j]);
      }
      if (discrete) { /* |A'| |X| |A| */
        for (size_t l = 0; l < n; ++l) {
          double xa = 0.0;
          for (size_t r = 0; r < n; ++r) {
            xa += absX[l * n + r] * absA[r * n + j];
          }
          t += absA[l * n + i] * xa;
        }
        t += absX[i * n + j];
      } else { /* |A'| |X| + |X| |A| */
        for (size_t l = 0; l < n; ++l) {
          t += absA[l * n + i] * absX[l * n + j] +
               absX[i * n + l] * absA[l * n + j];
        }
      }
      T[i * n + j] = t;
    }
  }
  double worst = 0.0;
  for (size_t k = 0; k < n * n; ++k) {
    double r = fabs(Res[k]);
    if (r > 0.0) {
      double ratio = T[k] > 0.0 ? r / (DBL_EPSILON * T[k]) : (double)INFINITY;
      worst = ratio > worst ? ratio : worst;
    }
  }
  free(absA);
  return worst;
}

/* K from X: solves H K = F with H = R (+ B'XB) and F = B'X (A) + N',
 * H symmetric positive definite (LAPACK dposv), and the relative residual
 * of the equation into *residual. work holds 4 n n + 3 n m + 2 m m. */
static int kiwi__gain(int discrete, size_t n, size_t m, const double *A,
                      const double *B, const double *Q, const double *R,
                      const double *N, const double *X, double *K,
                      double *residual, double *res_out, double *noise,
                      double *work, const char *who, kiwi_error *err) {
  double *Bt = work, *BtX = Bt + m * n, *H = BtX + m * n, *F = H + m * m;
  double *XA = F + m * n, *AtXA = XA + n * n, *At = AtXA + n * n;
  double *Res = At + n * n, *T = Res + n * n; /* T: m x m, then n x n */
  kiwi__transpose(B, n, m, Bt);
  kiwi__matmul(Bt, X, BtX, m, n, n); /* B'X */
  memcpy(H, R, m * m * sizeof(double));
  if (discrete) {
    kiwi__matmul(BtX, B, T, m, n, m); /* B'XB */
    for (size_t k = 0; k < m * m; ++k) {
      H[k] += T[k];
    }
    kiwi__matmul(BtX, A, F, m, n, n); /* B'XA */
  } else {
    memcpy(F, BtX, m * n * sizeof(double));
  }
  for (size_t i = 0; N != NULL && i < m; ++i) { /* + N' */
    for (size_t j = 0; j < n; ++j) {
      F[i * n + j] += N[j * m + i];
    }
  }
  /* the cross term of the equation, (F' as in (XB + N) or (A'XB + N)),
   * before F is overwritten by K */
  memcpy(K, F, m * n * sizeof(double));
  lapack_int info =
      LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', (lapack_int)m, (lapack_int)n, H,
                    (lapack_int)m, K, (lapack_int)n);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: R%s is not positive definite at the solution "
                      "(LAPACK dposv info = %d)",
                      who, discrete ? " + B'XB" : "", (int)info);
  }
  /* the residual: every term of the equation, and their norms */
  kiwi__transpose(A, n, n, At);
  kiwi__matmul(X, A, XA, n, n, n);
  double terms = kiwi__norm(Q, n, n);
  if (discrete) {
    kiwi__matmul(At, XA, AtXA, n, n, n);
    terms += kiwi__norm(AtXA, n, n) + kiwi__norm(X, n, n);
    for (size_t k = 0; k < n * n; ++k) {
      Res[k] = AtXA[k] - X[k] + Q[k];
    }
  } else {
    kiwi__transpose(XA, n, n, AtXA); /* A'X = (XA)' */
    terms += 2.0 * kiwi__norm(XA, n, n);
    for (size_t k = 0; k < n * n; ++k) {
      Res[k] = AtXA[k] + XA[k] + Q[k];
    }
  }
  /* minus F' K, F' (n x m) = (XB + N) or (A'XB + N) */
  double *FtK = T;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double sum = 0.0;
      for (size_t l = 0; l < m; ++l) {
        sum += F[l * n + i] * K[l * n + j];
      }
      FtK[i * n + j] = sum;
      Res[i * n + j] -= sum;
    }
  }
  terms += kiwi__norm(FtK, n, n);
  *residual = terms > 0.0 ? kiwi__norm(Res, n, n) / terms : 0.0;
  if (res_out != NULL) {
    memcpy(res_out, Res, n * n * sizeof(double));
  }
  if (noise != NULL) {
    *noise = kiwi__residual_noise(discrete, n, m, A, Q, X, F, K, Res);
  }
  return KIWI_OK;
}

/*
 * Newton's method in correction form: with the closed loop Acl = A - B K
 * of the current X, the correction dX of the Riccati residual Res solves
 *   Acl' dX + dX Acl = -Res  or  Acl' dX Acl - dX = -Res  (SLICOT SB03MD),
 * and X + dX is kept when its residual is smaller (below). SB02OD's X can carry
 * a residual of 1e-12 that an ill-conditioned equation turns into an
 * error of 1e-7 (the Ethon sampled at 1 ms); one or two corrections bring
 * it to rounding. At most three steps; X, K and *residual are updated.
 *
 * A step is taken only while some entry of the residual is above its
 * own rounding noise (kiwi__residual_noise), and kept only when it halves
 * that ratio: a residual of rounding says nothing about X's error, and
 * the Lyapunov solve would amplify it by 1/sep (CAREX 2.4 with eps =
 * 1e-7: SB02OD's X11 is 6e-11 off; a step on its residual of 4e-16, noise
 * in every entry, moved it 2.4e-9 off). Entrywise, not normwise: the
 * Ethon's Kalman P spans seven decades, and its small entries' residual
 * is real when the norm's is 4e-16.
 */
static void kiwi__refine(int discrete, size_t n, size_t m, const double *A,
                         const double *B, const double *Q, const double *R,
                         const double *N, double *X, double *K,
                         double *residual, double *work) {
  size_t ldwork = 3 * n * n + 6 * n + 64;
  double *res =
      malloc((6 * n * n + 2 * n * m + 3 * n + ldwork + 1) * sizeof(double));
  if (res == NULL) {
    return; /* the solution stands as SB02OD gave it */
  }
  double *acl = res + n * n, *u = acl + n * n, *x2 = u + n * n;
  double *k2 = x2 + n * n, *res2 = k2 + m * n, *wr = res2 + n * n;
  double *wi = wr + n, *dwork = wi + n;
  kiwi_error ignore = KIWI_ERROR_INIT;
  double noise = 0.0;
  if (kiwi__gain(discrete, n, m, A, B, Q, R, N, X, K, residual, res, &noise,
                 work, "", &ignore) != KIWI_OK) {
    free(res);
    return;
  }
  /* a sum of about n + m + 2 products per entry rounds to within that
   * many eps of its absolute terms */
  double floor = 2.0 * (double)(n + m + 2);
  for (int step = 0; step < 3 && noise > floor; ++step) {
    for (size_t i = 0; i < n; ++i) { /* column-major Acl and -Res */
      for (size_t j = 0; j < n; ++j) {
        double sum = A[i * n + j];
        for (size_t l = 0; l < m; ++l) {
          sum -= B[i * m + l] * K[l * n + j];
        }
        acl[j * n + i] = sum;
        x2[j * n + i] = -res[i * n + j];
      }
    }
    kiwi__fint fn = (kiwi__fint)n, ld = fn > 1 ? fn : 1, info = 0;
    kiwi__fint ldw = (kiwi__fint)ldwork;
    double scale = 1.0, sep = 0.0, ferr = 0.0;
    sb03md_(discrete ? "D" : "C", "X", "N", "N", &fn, acl, &ld, u, &ld, x2, &ld,
            &scale, &sep, &ferr, wr, wi, NULL, dwork, &ldw, &info, 1, 1, 1, 1);
    if (info != 0 || !(scale > 0.0)) {
      break;
    }
    for (size_t i = 0; i < n; ++i) { /* X + dX, symmetric, row-major */
      for (size_t j = 0; j < n; ++j) {
        acl[i * n + j] =
            X[i * n + j] + 0.5 * (x2[j * n + i] + x2[i * n + j]) / scale;
      }
    }
    double candidate = 0.0, candidate_noise = 0.0;
    if (kiwi__gain(discrete, n, m, A, B, Q, R, N, acl, k2, &candidate, res2,
                   &candidate_noise, work, "", &ignore) != KIWI_OK ||
        !(candidate_noise < 0.5 * noise)) {
      break;
    }
    noise = candidate_noise;
    memcpy(X, acl, n * n * sizeof(double));
    memcpy(K, k2, m * n * sizeof(double));
    memcpy(res, res2, n * n * sizeof(double));
    *residual = candidate;
  }
  free(res);
}

/* The failures of SB02OD, in words. */
static const char *kiwi__sb02od_reason(kiwi__fint info) {
  switch (info) {
  case 1:
    return "the extended pencil is singular";
  case 2:
    return "the QZ algorithm did not converge";
  case 3:
    return "the eigenvalues could not be reordered";
  case 4:
    return "rounding moved eigenvalues across the stability boundary "
           "(eigenvalues on or near it)";
  case 5:
    return "the stable subspace does not have dimension n (eigenvalues on "
           "the stability boundary)";
  default:
    return "the solution's system of equations is singular";
  }
}

/* One call of SB02OD on column-major data: the B and R form (g == NULL) or
 * the G = B R^-1 B' form (g given, b and r unused, l zero); x receives the
 * column-major solution. Returns SB02OD's info (-1000 for no memory). */
static kiwi__fint kiwi__sb02od(int discrete, size_t n, size_t m,
                               const double *a, const double *b,
                               const double *g, const double *q,
                               const double *r, const double *l, double *x,
                               double *rcond) {
  int gform = g != NULL;
  size_t n2 = 2 * n, ls = gform ? n2 : 2 * n + m;
  size_t ldwork = 7 * (2 * n + 1) + 16;
  ldwork = ldwork > 16 * n ? ldwork : 16 * n;
  ldwork = ldwork > 3 * m ? ldwork : 3 * m;
  ldwork = 2 * (ldwork > ls ? ldwork : ls) + 64 * n;
  size_t doubles = 3 * n2 + ls * ls + ls * n2 + n2 * n2 + ldwork;
  double *alfar = malloc(doubles * sizeof(double));
  kiwi__fint *iwork = malloc((n2 + m + 1) * sizeof(kiwi__fint));
  kiwi__fint *bwork = malloc((n2 + 1) * sizeof(kiwi__fint));
  kiwi__fint info = -1000;
  if (alfar != NULL && iwork != NULL && bwork != NULL) {
    double *alfai = alfar + n2, *beta = alfai + n2, *s = beta + n2;
    double *t = s + ls * ls, *u = t + ls * n2, *dwork = u + n2 * n2;
    kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = 0, one = 1;
    kiwi__fint lda = fn > 1 ? fn : 1, ldr = fm > 1 ? fm : 1;
    kiwi__fint lds = (kiwi__fint)ls, ldu = (kiwi__fint)(n2 > 1 ? n2 : 1);
    kiwi__fint ldw = (kiwi__fint)ldwork;
    double tol = 0.0;
    sb02od_(discrete ? "D" : "C", gform ? "G" : "B", "N", "U",
            l != NULL ? "N" : "Z", "S", &fn, &fm, &fp, a, &lda, gform ? g : b,
            &lda, q, &lda, r, &ldr, l, l != NULL ? &lda : &one, rcond, x, &lda,
            alfar, alfai, beta, s, &lds, t, &lds, u, &ldu, &tol, iwork, dwork,
            &ldw, bwork, &info, 1, 1, 1, 1, 1, 1);
  }
  free(alfar);
  free(iwork);
  free(bwork);
  return info;
}

/* The G form's data: a <- A - B R^-1 N', q <- Q - N R^-1 N' (when N is
 * given), g = B R^-1 B', all column-major n x n. KIWI_ENUMERIC if R's
 * Cholesky factor fails. */
static int kiwi__g_form(size_t n, size_t m, const double *A, const double *B,
                        const double *Q, const double *R, const double *N,
                        double *a, double *q, double *g, const char *who,
                        kiwi_error *err) {
  size_t cols = 2 * n; /* R^-1 [B' | N'] */
  double *rhs = malloc((m * cols + m * m + 1) * sizeof(double));
  if (rhs == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  double *r = rhs + m * cols;
  memcpy(r, R, m * m * sizeof(double));
  for (size_t i = 0; i < m; ++i) {
    for (size_t j = 0; j < n; ++j) {
      rhs[i * cols + j] = B[j * m + i];
      rhs[i * cols + n + j] = N != NULL ? N[j * m + i] : 0.0;
    }
  }
  lapack_int info =
      LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', (lapack_int)m, (lapack_int)cols, r,
                    (lapack_int)m, rhs, (lapack_int)cols);
  for (size_t i = 0; info == 0 && i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double bg = 0.0, bn = 0.0, nn = 0.0;
      for (size_t k = 0; k < m; ++k) {
        bg += B[i * m + k] * rhs[k * cols + j];
        bn += B[i * m + k] * rhs[k * cols + n + j];
        nn += (N != NULL ? N[i * m + k] : 0.0) * rhs[k * cols + n + j];
      }
      g[j * n + i] = bg;
      a[j * n + i] = A[i * n + j] - bn;
      q[j * n + i] = Q[i * n + j] - nn;
    }
  }
  free(rhs);
  if (info != 0) {
    return kiwi__fail(err, KIWI_ENUMERIC,
                      "%s: R is not positive definite (LAPACK dposv info = "
                      "%d)",
                      who, (int)info);
  }
  return KIWI_OK;
}

int kiwi__riccati(int discrete, size_t n, size_t m, const double *A,
                  const double *B, const double *Q, const double *R,
                  const double *N, double *X, double *K,
                  kiwi_riccati_report *report, const char *who,
                  kiwi_error *err) {
  int slicot = kiwi__slicot_required("SB02OD", who, err);
  if (slicot != KIWI_OK) {
    return slicot;
  }
  size_t gain_work = 5 * n * n + 3 * n * m + 2 * m * m;
  size_t doubles = 4 * n * n + 2 * n * m + m * m + gain_work + 2 * n + 1;
  double *a = malloc(doubles * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM,
                      "%s: cannot allocate the Riccati workspace (n = %zu)",
                      who, n);
  }
  double *b = a + n * n, *q = b + n * m, *r = q + n * n, *l = r + m * m;
  double *x = l + n * m, *g = x + n * n, *gain = g + n * n;
  double *poles = gain + gain_work;
  kiwi__to_colmajor(A, n, n, a, n);
  kiwi__to_colmajor(B, n, m, b, n);
  kiwi__to_colmajor(Q, n, n, q, n);
  kiwi__to_colmajor(R, m, m, r, m);
  if (N != NULL) {
    kiwi__to_colmajor(N, n, m, l, n);
  }
  /* the extended pencil of B and R first (no inverse of R is formed),
   * then, if that fails or gives no stabilising X, the Hamiltonian
   * (symplectic) pencil of G = B R^-1 B', which does not compress: on badly
   * scaled systems each succeeds where the other may not (the Ethon's
   * Kalman equation, 12 outputs on 9 states, needs the second with the
   * reference BLAS, and the first returns a destabilising X with OpenBLAS) */
  /* failures go to a record of their own: a call that succeeds on the
   * second form leaves the caller's *err untouched */
  kiwi_error attempt = KIWI_ERROR_INIT;
  int status = KIWI_OK;
  kiwi__fint info = 0;
  double residual = 0.0, rcond = 0.0;
  for (int form = 0; form < 2; ++form) {
    if (form == 1) {
      int made = kiwi__g_form(n, m, A, B, Q, R, N, a, q, g, who, &attempt);
      if (made != KIWI_OK) {
        status = made;
        break;
      }
    }
    kiwi__fint got = form == 0 ? kiwi__sb02od(discrete, n, m, a, b, NULL, q, r,
                                              N != NULL ? l : NULL, x, &rcond)
                               : kiwi__sb02od(discrete, n, m, a, NULL, g, q, r,
                                              NULL, x, &rcond);
    if (got == -1000) {
      status = kiwi__fail(&attempt, KIWI_ENOMEM,
                          "%s: cannot allocate the Riccati workspace", who);
      break;
    }
    if (got != 0) {
      info = info != 0 ? info : got; /* the first failure explains best */
      status = kiwi__fail(&attempt, KIWI_ENUMERIC,
                          "%s: no stabilising Riccati solution: %s (SLICOT "
                          "SB02OD info = %d)",
                          who, kiwi__sb02od_reason(info), (int)info);
      continue;
    }
    for (size_t i = 0; i < n; ++i) { /* row-major and exactly symmetric */
      for (size_t j = 0; j < n; ++j) {
        X[i * n + j] = 0.5 * (x[j * n + i] + x[i * n + j]);
      }
    }
    status = kiwi__gain(discrete, n, m, A, B, Q, R, N, X, K, &residual, NULL,
                        NULL, gain, who, &attempt);
    if (status == KIWI_OK) {
      kiwi__refine(discrete, n, m, A, B, Q, R, N, X, K, &residual, gain);
      status = kiwi__closed_loop_poles(n, m, A, B, K, poles, who, &attempt);
    }
    for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
      double re = poles[2 * k], im = poles[2 * k + 1];
      if (discrete ? !(hypot(re, im) < 1.0) : !(re < 0.0)) {
        status = kiwi__fail(&attempt, KIWI_ENUMERIC,
                            "%s: no stabilising Riccati solution: the closed "
                            "loop keeps the pole %.6g%+.6gi",
                            who, re, im);
      }
    }
    if (status == KIWI_OK || status == KIWI_ENOMEM) {
      break;
    }
  }
  if (status != KIWI_OK && err != NULL) {
    *err = attempt;
  }
  if (status == KIWI_OK && report != NULL) {
    report->residual = residual;
    report->rcond = rcond;
  }
  free(a);
  return status;
}

int kiwi__closed_loop_poles(size_t n, size_t m, const double *A,
                            const double *B, const double *K, double *poles,
                            const char *who, kiwi_error *err) {
  double *a = malloc((n * n + 1) * sizeof(double));
  if (a == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate workspace", who);
  }
  for (size_t i = 0; i < n; ++i) { /* column-major A - B K */
    for (size_t j = 0; j < n; ++j) {
      double sum = A[i * n + j];
      for (size_t l = 0; l < m; ++l) {
        sum -= B[i * m + l] * K[l * n + j];
      }
      a[j * n + i] = sum;
    }
  }
  int status = kiwi__eigenvalues(a, n, n, poles, who, err);
  free(a);
  return status;
}
