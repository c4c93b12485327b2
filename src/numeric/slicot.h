/*
 * Private: the SLICOT, LAPACK and BLAS routines the library calls directly, as
 * gfortran exports them. Fortran 77 conventions: every argument by pointer,
 * arrays column-major, and after the last argument one hidden length (size_t)
 * per CHARACTER argument, in order. Debian's libslicot uses 32-bit INTEGERs.
 */
#ifndef KIWI_SRC_SLICOT_H
#define KIWI_SRC_SLICOT_H

#include <stddef.h>

typedef int kiwi__fint; /* Fortran INTEGER */

/* Balancing of (A, B, C) by diagonal similarity: A <- S^-1 A S, B <- S^-1 B,
 * C <- C S. */
void tb01id_(const char *job, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *p, double *maxred, double *a,
             const kiwi__fint *lda, double *b, const kiwi__fint *ldb, double *c,
             const kiwi__fint *ldc, double *scale, kiwi__fint *info,
             size_t job_len);

/* Controllability staircase form of (A, B). */
void ab01nd_(const char *jobz, const kiwi__fint *n, const kiwi__fint *m,
             double *a, const kiwi__fint *lda, double *b, const kiwi__fint *ldb,
             kiwi__fint *ncont, kiwi__fint *indcon, kiwi__fint *nblk, double *z,
             const kiwi__fint *ldz, double *tau, const double *tol,
             kiwi__fint *iwork, double *dwork, const kiwi__fint *ldwork,
             kiwi__fint *info, size_t jobz_len);

/* Regular pencil whose generalized eigenvalues are the invariant zeros. */
void ab08nd_(const char *equil, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *p, const double *a, const kiwi__fint *lda,
             const double *b, const kiwi__fint *ldb, const double *c,
             const kiwi__fint *ldc, const double *d, const kiwi__fint *ldd,
             kiwi__fint *nu, kiwi__fint *rank, kiwi__fint *dinfz,
             kiwi__fint *nkror, kiwi__fint *nkrol, kiwi__fint *infz,
             kiwi__fint *kronr, kiwi__fint *kronl, double *af,
             const kiwi__fint *ldaf, double *bf, const kiwi__fint *ldbf,
             const double *tol, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *info, size_t equil_len);

/* Minimal zero-pole-gain form of every channel. */
void tb04cd_(const char *jobd, const char *equil, const kiwi__fint *n,
             const kiwi__fint *m, const kiwi__fint *p, const kiwi__fint *npz,
             double *a, const kiwi__fint *lda, double *b, const kiwi__fint *ldb,
             double *c, const kiwi__fint *ldc, const double *d,
             const kiwi__fint *ldd, kiwi__fint *nz, const kiwi__fint *ldnz,
             kiwi__fint *np, const kiwi__fint *ldnp, double *zerosr,
             double *zerosi, double *polesr, double *polesi, double *gains,
             const kiwi__fint *ldgain, const double *tol, kiwi__fint *iwork,
             double *dwork, const kiwi__fint *ldwork, kiwi__fint *info,
             size_t jobd_len, size_t equil_len);

/* BLAS routines (not in LAPACKE); complex arguments as (re, im) pairs. */

/* C <- alpha op(A) op(B) + beta C. */
void dgemm_(const char *transa, const char *transb, const kiwi__fint *m,
            const kiwi__fint *n, const kiwi__fint *k, const double *alpha,
            const double *a, const kiwi__fint *lda, const double *b,
            const kiwi__fint *ldb, const double *beta, double *c,
            const kiwi__fint *ldc, size_t transa_len, size_t transb_len);

/* B <- alpha op(A)^-1 B, A triangular. */
void ztrsm_(const char *side, const char *uplo, const char *transa,
            const char *diag, const kiwi__fint *m, const kiwi__fint *n,
            const double *alpha, const double *a, const kiwi__fint *lda,
            double *b, const kiwi__fint *ldb, size_t side_len, size_t uplo_len,
            size_t transa_len, size_t diag_len);

#endif /* KIWI_SRC_SLICOT_H */
