/*
 * Private: the principal logarithm of a real square matrix.
 */
#ifndef KIWI_SRC_LOGM_H
#define KIWI_SRC_LOGM_H

#include <stddef.h>

#include "kiwi/status.h"

/*
 * L = log(M) for a row-major n x n M with no eigenvalue on the closed
 * negative real axis (KIWI_ESINGULAR otherwise). Inverse scaling and
 * squaring: square roots (product-form Denman-Beavers iteration) until
 * |M^(1/2^k) - I|_1 <= 0.25, then log(I + X) as a Gauss-Legendre sum of
 * solves, which is the diagonal Pade approximant, and L = 2^k log(I + X)
 * (Higham, Functions of Matrices, SIAM 2008, ch. 11).
 */
int kiwi__logm(const double *M, size_t n, double *L, const char *who,
               kiwi_error *err);

#endif /* KIWI_SRC_LOGM_H */
