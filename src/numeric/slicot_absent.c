/*
 * A build without SLICOT (-DKIWI_SLICOT=OFF): the SLICOT routines that the
 * library names, defined only so that it links. No path reaches them:
 * every caller first asks kiwi__slicot_required, which refuses with
 * KIWI_EUNAVAILABLE. Should one be reached all the same, it reports an
 * illegal first argument (INFO = -1), which every caller turns into an
 * error, never a result.
 */
#include "numeric/slicot.h"

/* the stubs look at no argument but INFO */
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif

void tb01id_(const char *job, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *p, double *maxred, double *a,
             const kiwi__fint *lda, double *b, const kiwi__fint *ldb, double *c,
             const kiwi__fint *ldc, double *scale, kiwi__fint *info,
             size_t job_len) {
  *info = -1;
}

void ab08nd_(const char *equil, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *p, const double *a, const kiwi__fint *lda,
             const double *b, const kiwi__fint *ldb, const double *c,
             const kiwi__fint *ldc, const double *d, const kiwi__fint *ldd,
             kiwi__fint *nu, kiwi__fint *rank, kiwi__fint *dinfz,
             kiwi__fint *nkror, kiwi__fint *nkrol, kiwi__fint *infz,
             kiwi__fint *kronr, kiwi__fint *kronl, double *af,
             const kiwi__fint *ldaf, double *bf, const kiwi__fint *ldbf,
             const double *tol, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *info, size_t equil_len) {
  *info = -1;
}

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
             size_t sort_len) {
  *info = -1;
}

void sb03md_(const char *dico, const char *job, const char *fact,
             const char *trana, const kiwi__fint *n, double *a,
             const kiwi__fint *lda, double *u, const kiwi__fint *ldu, double *c,
             const kiwi__fint *ldc, double *scale, double *sep, double *ferr,
             double *wr, double *wi, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *info, size_t dico_len,
             size_t job_len, size_t fact_len, size_t trana_len) {
  *info = -1;
}

void sb01bd_(const char *dico, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *np, const double *alpha, double *a,
             const kiwi__fint *lda, const double *b, const kiwi__fint *ldb,
             double *wr, double *wi, kiwi__fint *nfp, kiwi__fint *nap,
             kiwi__fint *nup, double *f, const kiwi__fint *ldf, double *z,
             const kiwi__fint *ldz, const double *tol, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *iwarn, kiwi__fint *info,
             size_t dico_len) {
  *info = -1;
}

double ab13bd_(const char *dico, const char *jobn, const kiwi__fint *n,
               const kiwi__fint *m, const kiwi__fint *p, double *a,
               const kiwi__fint *lda, double *b, const kiwi__fint *ldb,
               double *c, const kiwi__fint *ldc, double *d,
               const kiwi__fint *ldd, kiwi__fint *nq, const double *tol,
               double *dwork, const kiwi__fint *ldwork, kiwi__fint *iwarn,
               kiwi__fint *info, size_t dico_len, size_t jobn_len) {
  *info = -1;
  return 0.0;
}

void ab13dd_(const char *dico, const char *jobe, const char *equil,
             const char *jobd, const kiwi__fint *n, const kiwi__fint *m,
             const kiwi__fint *p, double *fpeak, const double *a,
             const kiwi__fint *lda, const double *e, const kiwi__fint *lde,
             const double *b, const kiwi__fint *ldb, const double *c,
             const kiwi__fint *ldc, const double *d, const kiwi__fint *ldd,
             double *gpeak, const double *tol, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, double *cwork, const kiwi__fint *lcwork,
             kiwi__fint *info, size_t dico_len, size_t jobe_len,
             size_t equil_len, size_t jobd_len) {
  *info = -1;
}

void ib01ad_(const char *meth, const char *alg, const char *jobd,
             const char *batch, const char *conct, const char *ctrl,
             const kiwi__fint *nobr, const kiwi__fint *m, const kiwi__fint *l,
             const kiwi__fint *nsmp, const double *u, const kiwi__fint *ldu,
             const double *y, const kiwi__fint *ldy, kiwi__fint *n, double *r,
             const kiwi__fint *ldr, double *sv, const double *rcond,
             const double *tol, kiwi__fint *iwork, double *dwork,
             const kiwi__fint *ldwork, kiwi__fint *iwarn, kiwi__fint *info,
             size_t meth_len, size_t alg_len, size_t jobd_len, size_t batch_len,
             size_t conct_len, size_t ctrl_len) {
  *info = -1;
}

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
             size_t jobck_len) {
  *info = -1;
}
