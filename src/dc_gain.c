/*
 * DC gain from each channel's minimal zero-pole-gain form:
 *   G(s0) = k prod(s0 - z) / prod(s0 - p),   s0 = 0 (continuous), 1 (discrete).
 * An uncancelled pole at s0 (an integrator) makes the gain infinite; its
 * sign is that of G(s0 + e) for small e > 0, i.e. of the finite part. A
 * zero within sqrt(eps) rho(A) of s0 (sqrt(eps) for a discrete system)
 * cancels a pole at s0: rounding cannot tell them apart.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "dense.h"
#include "error.h"
#include "kiwi/analysis.h"
#include "kiwi/transfer.h"

/* (re, im) *= (s0 - r) for each root r; roots within `tol` of s0 are
 * counted in *at_s0 instead, and so are up to `extra` more within the wider
 * `pairing` radius (zeros that cancel poles at s0). */
static void kiwi__product(const double *roots, size_t count, double s0,
                          double tol, double pairing, size_t extra, double *re,
                          double *im, size_t *at_s0) {
  for (size_t k = 0; k < count; ++k) {
    double fr = s0 - roots[2 * k], fi = -roots[2 * k + 1];
    double distance = hypot(fr, fi);
    if (distance <= tol || (extra > 0 && distance <= pairing)) {
      if (distance > tol) {
        --extra;
      }
      ++*at_s0;
      continue;
    }
    double r = *re * fr - *im * fi;
    *im = *re * fi + *im * fr;
    *re = r;
  }
}

int kiwi_lti_dc_gain(const kiwi_lti *sys, const kiwi_analysis_options *options,
                     double *gain, size_t capacity, size_t *infinite,
                     kiwi_error *err) {
  const char *who = "kiwi_lti_dc_gain";
  kiwi_analysis_options opt;
  int status = kiwi__analysis_begin(sys, gain, "gain", options, &opt, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t p = kiwi_lti_outputs(sys), m = kiwi_lti_inputs(sys);
  if (capacity < p * m) {
    return kiwi__fail(err, KIWI_ESIZE, "%s: capacity %zu < p m = %zu", who,
                      capacity, p * m);
  }
  /* the same margin that puts a pole on the stability boundary */
  double tol = 0.0, radius = 0.0;
  if (status == KIWI_OK) {
    status = kiwi__boundary_margin(sys, &opt, NULL, &tol, &radius, who, err);
  }
  double pairing = sqrt(DBL_EPSILON) *
                   (kiwi_lti_ts(sys) > 0.0 ? 1.0 : fmax(1.0, radius));
  kiwi_transfer *t = NULL;
  if (status == KIWI_OK) {
    status = kiwi_transfer_create(&t, sys, options, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  int discrete = kiwi_lti_ts(sys) > 0.0;
  double s0 = discrete ? 1.0 : 0.0;
  size_t unbounded = 0;
  for (size_t i = 0; i < p; ++i) {
    for (size_t j = 0; j < m; ++j) {
      kiwi_zpk_view v;
      (void)kiwi_transfer_zpk(t, i, j, &v, NULL);
      double nr = v.gain, ni = 0.0, dr = 1.0, di = 0.0;
      size_t zeros_at = 0, poles_at = 0;
      kiwi__product(v.poles, v.pole_count, s0, tol, tol, 0, &dr, &di,
                    &poles_at);
      /* a zero within sqrt(eps) rho of s0 is, to rounding, the one that
       * cancels a pole there (the Euler-sampled phi_2 / u_1 has both at
       * z = 1, the zero 1e-9 off) */
      kiwi__product(v.zeros, v.zero_count, s0, tol, pairing, poles_at, &nr,
                    &ni, &zeros_at);
      /* the imaginary parts vanish: roots come in conjugate pairs */
      double finite = nr / dr;
      double value;
      if (zeros_at > poles_at || v.gain == 0.0) {
        value = 0.0;
      } else if (poles_at > zeros_at) {
        value = finite >= 0.0 ? (double)INFINITY : -(double)INFINITY;
        ++unbounded;
      } else {
        value = finite;
      }
      gain[i * m + j] = value;
    }
  }
  kiwi_transfer_free(t);
  if (infinite != NULL) {
    *infinite = unbounded;
  }
  return KIWI_OK;
}
