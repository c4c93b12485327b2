/*
 * Private: balancing of (A, B, C) by a diagonal similarity D, column-major:
 * A <- D^-1 A D, B <- D^-1 B (job 'A' or 'B'), C <- C D (job 'A' or 'C').
 * scale receives D's diagonal (n values). Returns the routine's INFO (0 on
 * success). TB01ID where the build has SLICOT, DGEBAL otherwise
 * (balance.c says how they differ).
 */
#ifndef KIWI_SRC_BALANCE_H
#define KIWI_SRC_BALANCE_H

#include <stddef.h>

#include "numeric/slicot.h"

kiwi__fint kiwi__balance(char job, size_t n, size_t m, size_t p, double *a,
                         size_t lda, double *b, size_t ldb, double *c,
                         size_t ldc, double *scale);

#endif /* KIWI_SRC_BALANCE_H */
