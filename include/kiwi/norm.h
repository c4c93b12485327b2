/**
 * @file
 * libkiwidrive: the size of an LTI system (kiwi/lti.h): its H2 and
 * H-infinity norms, and the singular values of its frequency response
 * (the sigma plot of sensitivity and complementary sensitivity).
 *
 * Thread safety: pure functions of const arguments.
 */
#ifndef KIWI_NORM_H
#define KIWI_NORM_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/**
 * The H2 norm: sqrt(trace(integral G(jw)^H G(jw) dw / 2 pi)), by SLICOT
 * AB13BD (a Lyapunov equation on the stable system). INFINITY for an
 * unstable system (a pole on or beyond the stability boundary) and for a
 * continuous one with D != 0, as MATLAB's norm(sys, 2) gives.
 * @param sys the system (not modified)
 * @param[out] value receives the H2 norm (infinite for a continuous system with
 * D != 0 or an unstable one)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_norm_h2(const kiwi_lti *sys, double *value,
                                 kiwi_error *err);

/**
 * The H-infinity norm: the peak over frequency of the largest singular
 * value of G(jw) (G(e^jwT)), by SLICOT AB13DD (Bruinsma-Steinbuch, to a
 * relative accuracy of 1e-12), and w_peak (rad/s, may be NULL) where it
 * is reached. INFINITY (w_peak NAN) for an unstable system.
 * @param sys the system (not modified)
 * @param[out] value receives the H-infinity norm, the peak gain
 * @param[out] w_peak receives the frequency of the peak, rad/s (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_norm_hinf(const kiwi_lti *sys, double *value,
                                   double *w_peak, kiwi_error *err);

/**
 * The singular values of the frequency response at `count` frequencies w
 * (rad/s, finite, >= 0), largest first (LAPACK zgesvd): sv[k * count +
 * f] is singular value k at w[f], k < min(p, m); capacity in doubles, sv
 * NULL with capacity 0 returns min(p, m) x count (the doubles needed).
 * KIWI_ESINGULAR at a pole.
 * @param sys the system (not modified)
 * @param w frequencies, rad/s, count of them
 * @param count number of frequencies
 * @param[out] sv receives min(m, p) singular values a frequency, largest first
 * @param capacity doubles sv holds (min(m, p) count)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_sigma(const kiwi_lti *sys, const double *w,
                               size_t count, double *sv, size_t capacity,
                               kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_NORM_H */
