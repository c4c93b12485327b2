/*
 * Assembling a sampled (or unsampled) system, shared by every sampling
 * method and by d2c: the D update that rounds to an exact zero, and the
 * new kiwi_lti with the names carried over.
 */
#include <float.h>
#include <math.h>

#include "base/error.h"
#include "lti/lti_internal.h"
#include "sampling/sampling_internal.h"

/*
 * D <- D + s X Z for row-major D (r x c), X (r x k), Z (k x c). An entry
 * whose result is below the rounding bound of its own sum, 2 (k + 2) eps
 * (|D| + |s| sum |X| |Z|), is zero to working precision and is set to an
 * exact 0: the Tustin D of the Ethon's v_xi / u_2, zero by symmetry, would
 * otherwise be a constant 1e-22 of cancellation noise.
 */
void kiwi__add_product(double *D, double s, const double *X, const double *Z,
                       size_t r, size_t k, size_t c) {
  for (size_t i = 0; i < r; ++i) {
    for (size_t j = 0; j < c; ++j) {
      double sum = 0.0, bound = 0.0;
      for (size_t l = 0; l < k; ++l) {
        double x = X[i * k + l];
        if (x == 0.0) { /* the identity rows of the Kiwi C, for one */
          continue;
        }
        sum += x * Z[l * c + j];
        bound += fabs(x * Z[l * c + j]);
      }
      double value = D[i * c + j] + s * sum;
      bound = fabs(D[i * c + j]) + fabs(s) * bound;
      D[i * c + j] =
          fabs(value) <= 2.0 * ((double)k + 2.0) * DBL_EPSILON * bound ? 0.0
                                                                       : value;
    }
  }
}

/* The discrete system (Ad, Bd, Cd, Dd) at ts, names copied from `from`
 * (states only when keep_states). */
int kiwi__c2d_finish(kiwi_lti **out, const kiwi_lti *from, size_t n, double ts,
                     const double *Ad, const double *Bd, const double *Cd,
                     const double *Dd, int keep_states, const char *who,
                     kiwi_error *err) {
  kiwi_error inner = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = kiwi__lti_create_like(&sys, from, n, ts, Ad, Bd, Cd, Dd,
                                     keep_states, "kiwi_lti_create", &inner);
  if (status != KIWI_OK) { /* only non-finite results can get here */
    return kiwi__fail(err, status == KIWI_EARG ? KIWI_ENUMERIC : status,
                      "%s: %s", who, inner.message);
  }
  *out = sys;
  return KIWI_OK;
}
