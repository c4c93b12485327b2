/*
 * kiwi_matrix_expm (kiwi/matrix.h): the public face of the scaling and
 * squaring exponential of numeric/expm.c, with its argument checks.
 */
#include <math.h>
#include <stddef.h>

#include "base/error.h"
#include "kiwi/lti.h"
#include "kiwi/matrix.h"
#include "numeric/expm.h"

int kiwi_matrix_expm(const double *A, size_t n, double t, double *E,
                     kiwi_error *err) {
  if (A == NULL || E == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_matrix_expm: %s is NULL",
                      A == NULL ? "A" : "E");
  }
  if (n < 1 || n > KIWI_LTI_MAX_DIM || !isfinite(t)) {
    return kiwi__fail(
        err, KIWI_EARG,
        "kiwi_matrix_expm: need 1 <= n <= %u and a finite t (got n = "
        "%zu, t = %g)",
        KIWI_LTI_MAX_DIM, n, t);
  }
  for (size_t k = 0; k < n * n; ++k) {
    if (!isfinite(A[k])) {
      return kiwi__fail(err, KIWI_EARG,
                        "kiwi_matrix_expm: A(%zu,%zu) is not finite", k / n + 1,
                        k % n + 1);
    }
  }
  return kiwi__expm_block(A, NULL, NULL, n, 0, t, E, NULL, NULL,
                          "kiwi_matrix_expm", err);
}
