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

/* LU factorisation with partial pivoting, unblocked (for the small
 * matrices of the matrix exponential, where dgetrf's recursion costs more
 * than the arithmetic), and the solve with its factors. */
void dgetf2_(const kiwi__fint *m, const kiwi__fint *n, double *a,
             const kiwi__fint *lda, kiwi__fint *ipiv, kiwi__fint *info);
void dgetrs_(const char *trans, const kiwi__fint *n, const kiwi__fint *nrhs,
             const double *a, const kiwi__fint *lda, const kiwi__fint *ipiv,
             double *b, const kiwi__fint *ldb, kiwi__fint *info,
             size_t trans_len);

/* Balancing of (A, B, C) by diagonal similarity: A <- S^-1 A S, B <- S^-1 B,
 * C <- C S. */
void tb01id_(const char *job, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *p, double *maxred, double *a,
             const kiwi__fint *lda, double *b, const kiwi__fint *ldb, double *c,
             const kiwi__fint *ldc, double *scale, kiwi__fint *info,
             size_t job_len);

/* Balancing of A alone by a diagonal similarity (JOB = 'S': scaling only),
 * the fallback of kiwi__balance in a build without SLICOT. */
void dgebal_(const char *job, const kiwi__fint *n, double *a,
             const kiwi__fint *lda, kiwi__fint *ilo, kiwi__fint *ihi,
             double *scale, kiwi__fint *info, size_t job_len);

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

/* The stabilising solution X of the continuous or discrete algebraic
 * Riccati equation of (A, B, Q, R, L), by the deflating subspaces of the
 * extended pencil. */
void sb02od_(const char *dico, const char *jobb, const char *fact,
             const char *uplo, const char *jobl, const char *sort,
             const kiwi__fint *n, const kiwi__fint *m, const kiwi__fint *p,
             const double *a, const kiwi__fint *lda, const double *b,
             const kiwi__fint *ldb, const double *q, const kiwi__fint *ldq,
             const double *r, const kiwi__fint *ldr, const double *l,
             const kiwi__fint *ldl, double *rcond, double *x,
             const kiwi__fint *ldx, double *alfar, double *alfai, double *beta,
             double *s, const kiwi__fint *lds, double *t, const kiwi__fint *ldt,
             double *u, const kiwi__fint *ldu, const double *tol,
             kiwi__fint *iwork, double *dwork, const kiwi__fint *ldwork,
             kiwi__fint *bwork, kiwi__fint *info, size_t dico_len,
             size_t jobb_len, size_t fact_len, size_t uplo_len, size_t jobl_len,
             size_t sort_len);

/* The continuous op(A)'X + X op(A) = scale C or discrete op(A)'X op(A) - X
 * = scale C Lyapunov equation by Bartels-Stewart / Barraud on the real
 * Schur form; C is overwritten by X, A by its Schur form. */
void sb03md_(const char *dico, const char *job, const char *fact,
             const char *trana, const kiwi__fint *n, double *a,
             const kiwi__fint *lda, double *u, const kiwi__fint *ldu, double *c,
             const kiwi__fint *ldc, double *scale, double *sep, double *ferr,
             double *wr, double *wi, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *info, size_t dico_len,
             size_t job_len, size_t fact_len, size_t trana_len);

/* State feedback F with the eigenvalues of A + B F assigned (Varga's Schur
 * method); A is overwritten. */
void sb01bd_(const char *dico, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *np, const double *alpha, double *a,
             const kiwi__fint *lda, const double *b, const kiwi__fint *ldb,
             double *wr, double *wi, kiwi__fint *nfp, kiwi__fint *nap,
             kiwi__fint *nup, double *f, const kiwi__fint *ldf, double *z,
             const kiwi__fint *ldz, const double *tol, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *iwarn, kiwi__fint *info,
             size_t dico_len);

/* The H2 (JOBN = 'H') or L2 norm of a state-space system (a FUNCTION);
 * A, B, C, D are overwritten. */
double ab13bd_(const char *dico, const char *jobn, const kiwi__fint *n,
               const kiwi__fint *m, const kiwi__fint *p, double *a,
               const kiwi__fint *lda, double *b, const kiwi__fint *ldb,
               double *c, const kiwi__fint *ldc, double *d,
               const kiwi__fint *ldd, kiwi__fint *nq, const double *tol,
               double *dwork, const kiwi__fint *ldwork, kiwi__fint *iwarn,
               kiwi__fint *info, size_t dico_len, size_t jobn_len);

/* The L-infinity norm and its peak frequency (Bruinsma-Steinbuch). */
void ab13dd_(const char *dico, const char *jobe, const char *equil,
             const char *jobd, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *p, double *fpeak, const double *a,
             const kiwi__fint *lda, const double *e, const kiwi__fint *lde,
             const double *b, const kiwi__fint *ldb, const double *c,
             const kiwi__fint *ldc, const double *d, const kiwi__fint *ldd,
             double *gpeak, const double *tol, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, double *cwork, const kiwi__fint *lcwork,
             kiwi__fint *info, size_t dico_len, size_t jobe_len,
             size_t equil_len, size_t jobd_len);

/* Subspace identification, step 1: the data compressed into the
 * triangular factor R of the block Hankel matrices and the singular values
 * that reveal the order (MOESP or N4SID). Keeps counters between calls
 * (SAVE): callers serialise it. */
void ib01ad_(const char *meth, const char *alg, const char *jobd,
             const char *batch, const char *conct, const char *ctrl,
             const kiwi__fint *nobr, const kiwi__fint *m, const kiwi__fint *l,
             const kiwi__fint *nsmp, const double *u, const kiwi__fint *ldu,
             const double *y, const kiwi__fint *ldy, kiwi__fint *n, double *r,
             const kiwi__fint *ldr, double *sv, const double *rcond,
             const double *tol, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *iwarn, kiwi__fint *info,
             size_t meth_len, size_t alg_len, size_t jobd_len, size_t batch_len,
             size_t conct_len, size_t ctrl_len);

/* Subspace identification, step 2: A, C, B, D of order n from R. */
void ib01bd_(const char *meth, const char *job, const char *jobck,
             const kiwi__fint *nobr, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *l, const kiwi__fint *nsmpl, double *r,
             const kiwi__fint *ldr, double *a, const kiwi__fint *lda, double *c,
             const kiwi__fint *ldc, double *b, const kiwi__fint *ldb, double *d,
             const kiwi__fint *ldd, double *q, const kiwi__fint *ldq,
             double *ry, const kiwi__fint *ldry, double *s,
             const kiwi__fint *lds, double *k, const kiwi__fint *ldk,
             const double *tol, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *bwork, kiwi__fint *iwarn,
             kiwi__fint *info, size_t meth_len, size_t job_len,
             size_t jobck_len);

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

/*
 * The guard of every SLICOT call: KIWI_OK where the build has SLICOT;
 * otherwise KIWI_EUNAVAILABLE with "who: not available in this build (it
 * needs SLICOT's ROUTINE; libkiwidrive was built with -DKIWI_SLICOT=OFF)".
 * Without SLICOT, slicot_absent.c defines the routines above as stubs that
 * only satisfy the linker: no path reaches them past this guard.
 */
struct kiwi_error;
int kiwi__slicot_required(const char *routine, const char *who,
                          struct kiwi_error *err);

#endif /* KIWI_SRC_SLICOT_H */
