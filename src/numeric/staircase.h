/*
 * Private: the orthogonal staircase reduction that decides controllability,
 * observability and minimal realisations, with rank decisions relative to
 * the matrix each block comes from.
 *
 * Why not SLICOT AB01ND / TB01PD with their default tolerance: they judge
 * every block against n^2 eps times the norm of the block's own source at
 * that step, and the first observability block against the norm of C after
 * the controllable projection. A channel that is zero by symmetry (the Kiwi
 * v_xi / u_2) has a projected C of pure rounding noise, which is then
 * "full rank" relative to itself; and two identical copies driven by one
 * input leave a residual up to 1e-12 ||A|| (the rounding in the Krylov
 * basis amplified by its conditioning), far above n^2 eps ||A||.
 *
 * Here a singular value of a block counts when it exceeds tol times the
 * Frobenius norm of the matrix the block was taken from, as given on
 * entry: ||B|| for the first controllability block, ||C|| for the first
 * observability block (before any projection), ||A|| for every later
 * block. Each rank decision is an SVD (LAPACK dgesvd) of the block; the
 * transformations are Householder reflections (dgeqrf, dormqr), so the
 * reduction is backward stable and costs O(n^3).
 */
#ifndef KIWI_SRC_STAIRCASE_H
#define KIWI_SRC_STAIRCASE_H

#include <stddef.h>

#include "kiwi/status.h"

/* The scales of the rank decisions: a block singular value s counts when
 * s > tol * first (the first block) or s > tol * later (every later one). */
typedef struct kiwi__rank_scale {
  double tol;
  double first; /* ||B||_F (controllability) or ||C||_F (observability) */
  double later; /* ||A||_F */
} kiwi__rank_scale;

/*
 * Reduces the column-major triple (a: n x n, b: n x m, c: p x n; leading
 * dimensions lda, ldb, ldc) in place by an orthogonal similarity Q:
 *
 *   Q^T A Q = [Ac  *; 0 Au],   Q^T B = [Bc; 0],   C Q = [Cc  Cu]
 *
 * with (Ac, Bc) controllable of order *ncont; the blocks below the
 * staircase are set to exact zeros. c may be NULL when p = 0. KIWI_ENOMEM
 * or KIWI_ENUMERIC (an SVD that did not converge) on failure.
 */
int kiwi__staircase(size_t n, size_t m, size_t p, double *a, size_t lda,
                    double *b, size_t ldb, double *c, size_t ldc,
                    const kiwi__rank_scale *scale, size_t *ncont,
                    const char *who, kiwi_error *err);

/*
 * The controllable and observable part of the column-major triple (a: n x
 * n, b: n x m, c: p x n, leading dimensions n, n and p): a controllability
 * staircase, then one of the dual of what it keeps. On return the leading
 * *order x *order block of a (leading dimension n), the leading *order rows
 * of b (leading dimension n) and the leading *order columns of c (leading
 * dimension p) hold the minimal realisation. tol as in kiwi__rank_scale; the
 * scales are the norms of a, b and c on entry.
 */
int kiwi__minimal_realisation(size_t n, size_t m, size_t p, double *a,
                              double *b, double *c, double tol, size_t *order,
                              const char *who, kiwi_error *err);

/* Frobenius norm of a rows x cols column-major block (leading dimension ld),
 * without overflow (LAPACK dlange). */
double kiwi__frobenius(const double *a, size_t rows, size_t cols, size_t ld);

/*
 * The algebraic multiplicity of the eigenvalue `shift` (real) of the
 * column-major n x n matrix a (leading dimension n; destroyed): Kublanovskaya's
 * deflation, which peels off the null space of a - shift I by SVDs while its
 * singular values are at most `threshold` (absolute). Robust where the
 * computed eigenvalues of a Jordan block split by eps^(1/k).
 */
int kiwi__eigen_multiplicity(double *a, size_t n, double shift,
                             double threshold, size_t *multiplicity,
                             const char *who, kiwi_error *err);

#endif /* KIWI_SRC_STAIRCASE_H */
