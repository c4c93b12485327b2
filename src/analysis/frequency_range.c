/*
 * The automatic frequency range of Bode and Nyquist plots
 * (kiwi_lti_frequency_range): the decade below the slowest pole or zero to
 * the decade above the fastest, as MATLAB's and Octave's bode choose it.
 */
#include <math.h>
#include <stdlib.h>

#include "analysis/analysis_common.h"
#include "base/constants.h"
#include "base/error.h"
#include "kiwi/frequency.h"
#include "kiwi/version.h"

int kiwi_lti_frequency_range(const kiwi_lti *sys, double *w_min, double *w_max,
                             kiwi_error *err) {
  const char *who = "kiwi_lti_frequency_range";
  if (kiwi__need_system(sys, who, err) != KIWI_OK) {
    return KIWI_EARG;
  }
  KIWI__REQUIRE(w_min, who, err);
  KIWI__REQUIRE(w_max, who, err);
  size_t n = kiwi_lti_state_count(sys);
  double *roots = malloc((4 * n + 1) * sizeof(double));
  if (roots == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu roots", who,
                      2 * n);
  }
  size_t zero_count = 0;
  int status = n > 0 ? kiwi_lti_poles(sys, roots, n, err) : KIWI_OK;
  /* the zeros' corners too where the build can find zeros (SLICOT): a
   * build without centres the range on the poles alone */
  if (status == KIWI_OK && n > 0 && kiwi_build_has(KIWI_FEATURE_SLICOT)) {
    status =
        kiwi_lti_zeros(sys, NULL, roots + 2 * n, n, &zero_count, NULL, err);
  }
  /* the natural frequency of each root, rad/s: |s|, or |ln z| / T. A
   * root within rounding of s = 0 (z = 1) is an integrator or a
   * differentiator, not a corner to centre on: for a discrete system
   * |ln z| <= 1e-9 (a sampled integrator lands at 1 + O(eps), whose
   * |ln z| / T would put the range at 1e-12 / T), for a continuous one
   * |s| <= 1e-12 rad/s. */
  double ts = kiwi_lti_ts(sys), low = (double)INFINITY, high = 0.0;
  for (size_t k = 0; status == KIWI_OK && k < n + zero_count; ++k) {
    double re = roots[2 * k], im = roots[2 * k + 1];
    double turn = hypot(log(hypot(re, im)), atan2(im, re)); /* |ln z| */
    double magnitude = ts > 0.0 ? turn / ts : hypot(re, im);
    if (isfinite(magnitude) && (ts > 0.0 ? turn > 1e-9 : magnitude > 1e-12)) {
      low = fmin(low, magnitude);
      high = fmax(high, magnitude);
    }
  }
  free(roots);
  if (status != KIWI_OK) {
    return status;
  }
  if (!(high > 0.0)) { /* no dynamics to centre on: around 1 rad/s */
    low = high = 1.0;
  }
  double lo = pow(10.0, floor(log10(low)) - 1.0);
  double hi = pow(10.0, ceil(log10(high)) + 1.0);
  if (ts > 0.0) { /* up to the Nyquist frequency, three decades at least */
    hi = fmin(hi, KIWI__PI / ts);
    lo = fmin(lo, hi / 1000.0);
  }
  *w_min = lo;
  *w_max = hi;
  return KIWI_OK;
}
