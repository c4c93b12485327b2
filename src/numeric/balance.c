/*
 * Balancing of a state-space system by a diagonal similarity, the one entry
 * the analyses use: SLICOT's TB01ID where the build has SLICOT, which
 * balances [A B; C 0] as a whole; LAPACK's DGEBAL (scaling only) on A alone
 * in a build without it (-DKIWI_SLICOT=OFF), its scaling then applied to B
 * and C. Either is a similarity: the system's poles, zeros and responses are
 * the same, only the rounding of what is computed from it differs.
 */
#include "numeric/balance.h"

#include "numeric/slicot.h"

kiwi__fint kiwi__balance(char job, size_t n, size_t m, size_t p, double *a,
                         size_t lda, double *b, size_t ldb, double *c,
                         size_t ldc, double *scale) {
  kiwi__fint fn = (kiwi__fint)n, fm = (kiwi__fint)m, fp = (kiwi__fint)p;
  kiwi__fint flda = (kiwi__fint)lda, fldb = (kiwi__fint)ldb,
             fldc = (kiwi__fint)ldc, info = 0;
  if (n == 0) {
    return 0;
  }
#ifdef KIWI_HAVE_SLICOT
  double maxred = 0.0; /* TB01ID's default bound on the norm reduction */
  char sjob[2] = {job, '\0'};
  tb01id_(sjob, &fn, &fm, &fp, &maxred, a, &flda, b, &fldb, c, &fldc, scale,
          &info, 1);
#else
  kiwi__fint ilo = 0, ihi = 0;
  (void)fm;
  (void)fp;
  (void)fldb;
  (void)fldc;
  dgebal_("S", &fn, a, &flda, &ilo, &ihi, scale, &info, 1);
  /* A <- D^-1 A D done; B <- D^-1 B, C <- C D to match */
  for (size_t i = 0; info == 0 && i < n; ++i) {
    for (size_t j = 0; (job == 'A' || job == 'B') && j < m; ++j) {
      b[j * ldb + i] /= scale[i];
    }
    for (size_t r = 0; (job == 'A' || job == 'C') && r < p; ++r) {
      c[i * ldc + r] *= scale[i];
    }
  }
#endif
  return info;
}
