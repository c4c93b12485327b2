/*
 * Private: the matrix exponential of block upper triangular matrices
 *     M = [A E; 0 N]      (A: n x n, E: n x r, N: r x r)
 * which is how every sampled model is built: [A B; 0 0] for the
 * zero-order hold, [A B 0; 0 0 I/T; 0 0 0] for the first-order hold.
 */
#ifndef KIWI_SRC_EXPM_H
#define KIWI_SRC_EXPM_H

#include <stddef.h>

#include "kiwi/status.h"

/*
 * exp(M t), row-major: on return F (n x n) holds its top-left block, G
 * (n x r) its top-right block and H (r x r, may be NULL when N is NULL,
 * i.e. zero) its bottom-right block. E and N may be NULL (zero); r may be
 * 0. Scaling and squaring with diagonal Pade approximants of degree 3, 5,
 * 7, 9 or 13 chosen from the 1-norm (Higham, SIAM J. Matrix Anal. Appl. 26,
 * 2005); the block structure is kept through every product, so a product
 * costs n^2 (n + r) + n r^2 + r^3 instead of (n + r)^3. KIWI_ENUMERIC when
 * the result overflows or a Pade denominator is singular.
 */
int kiwi__expm_block(const double *A, const double *E, const double *N,
                     size_t n, size_t r, double t, double *F, double *G,
                     double *H, const char *who, kiwi_error *err);

#endif /* KIWI_SRC_EXPM_H */
