/*
 * Private: what the designs of kiwi/design.h share: the Riccati solver,
 * the checks of weights and covariances, the closed-loop poles.
 * Matrices are row-major unless a name says otherwise.
 */
#ifndef KIWI_SRC_DESIGN_INTERNAL_H
#define KIWI_SRC_DESIGN_INTERNAL_H

#include <stddef.h>

#include "kiwi/design.h"

/*
 * The stabilising solution X (n x n) of the algebraic Riccati equation of
 * the LQR problem for (A, B, Q, R, N) (N may be NULL: zero), continuous
 *   A'X + XA - (XB + N) R^-1 (XB + N)' + Q = 0,   K = R^-1 (B'X + N')
 * or discrete
 *   A'XA - X - (A'XB + N)(R + B'XB)^-1 (A'XB + N)' + Q = 0,
 *   K = (R + B'XB)^-1 (B'XA + N'),
 * by SLICOT SB02OD, and K (m x n). report (may be NULL) receives the
 * relative residual and SB02OD's condition estimate. KIWI_ENUMERIC when
 * SB02OD fails or A - B K is not stable (no stabilising solution).
 */
int kiwi__riccati(int discrete, size_t n, size_t m, const double *A,
                  const double *B, const double *Q, const double *R,
                  const double *N, double *X, double *K,
                  kiwi_riccati_report *report, const char *who,
                  kiwi_error *err);

/*
 * The weights' checks, before any solve: Q (n x n) symmetric positive
 * semidefinite, R (m x m) symmetric positive definite, and with N (n x m,
 * may be NULL) the whole [Q N; N' R] positive semidefinite. `names` are the
 * three arguments' names in messages ("Q", "R", "N" or "Qn", "Rn", "Nn").
 * KIWI_EARG naming the matrix and the entry or eigenvalue at fault.
 */
int kiwi__check_weights(size_t n, size_t m, const double *Q, const double *R,
                        const double *N, const char *const names[3],
                        const char *who, kiwi_error *err);

/*
 * Whether (A, B) is stabilisable and (A - B R^-1 N', Q - N R^-1 N') is
 * detectable (the conditions for a stabilising Riccati solution), by the
 * library's staircase forms on a system of sampling time ts: KIWI_EARG
 * naming the condition that fails, so that the caller's message says why
 * there is no solution instead of how SB02OD failed.
 */
int kiwi__check_stabilisable(size_t n, size_t m, double ts, const double *A,
                             const double *B, const double *Q, const double *R,
                             const double *N, const char *names[2],
                             const char *who, kiwi_error *err);

/* The eigenvalues of A - B K (sorted (re, im) pairs) into poles (n). */
int kiwi__closed_loop_poles(size_t n, size_t m, const double *A,
                            const double *B, const double *K, double *poles,
                            const char *who, kiwi_error *err);

/* KIWI_EARG "WHO: NAME[i][j] is not finite" for the first non-finite
 * entry of a rows x cols matrix (NULL is fine: not given). */
int kiwi__check_finite_matrix(const double *M, size_t rows, size_t cols,
                              const char *name, const char *who,
                              kiwi_error *err);

/* The capacities of a design's outputs: the gain (rows x cols doubles,
 * required), the n x n Riccati solution and the n poles (optional). */
int kiwi__check_design_outputs(size_t rows, size_t cols, size_t n,
                               const double *K, size_t k_capacity,
                               const char *k_name, const double *S,
                               size_t s_capacity, const char *s_name,
                               const double *poles, size_t poles_capacity,
                               const char *who, kiwi_error *err);

/* kiwi_lti_lqr on matrices: the checks, the solve, the poles (poles and S
 * may be NULL). ts > 0: the discrete equation. `conditions` word the two
 * reasons there may be no stabilising solution (kiwi__check_stabilisable). */
int kiwi__lqr_matrices(size_t n, size_t m, double ts, const double *A,
                       const double *B, const double *Q, const double *R,
                       const double *N, const char *conditions[2], double *K,
                       double *S, double *poles, kiwi_riccati_report *report,
                       const char *who, kiwi_error *err);

#endif /* KIWI_SRC_DESIGN_INTERNAL_H */
