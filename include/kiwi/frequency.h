/**
 * @file
 * libkiwidrive: frequency response of every input-output pair of an LTI
 * system: H(jw) = C (jw I - A)^-1 B + D, or H(e^(jwT)) for a discrete
 * system with sampling time T. A is scaled (SLICOT TB01ID) and reduced once
 * per call to complex Schur form A = Z T Z^H (LAPACK zgees); each frequency
 * then costs one triangular solve (BLAS ztrsm), O(n^2 m). A pair with no
 * path from its input to its output in the nonzero pattern of (A, B, C)
 * is D exactly, whatever the rounding.
 *
 * Layout of every result array: indexed [output][input][frequency], i.e.
 * entry (i, j) at frequency k is at (i * m + j) * count + k, so each pair's
 * response is contiguous. Frequencies w are in rad/s, magnitudes in dB
 * (20 log10 |H|), phases in degrees.
 *
 * Thread safety: pure functions of const arguments.
 */
#ifndef KIWI_FREQUENCY_H
#define KIWI_FREQUENCY_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/**
 * The frequency range Bode and Nyquist plots use when none is given
 * (rad/s): from the decade below the slowest pole or zero to the decade
 * above the fastest (natural frequencies |s|, or |ln z| / ts for a
 * discrete system), 0.1 to 10 rad/s when there are none; for a discrete
 * system at most the Nyquist frequency pi / ts, and at least three decades.
 * @param sys the system (not modified)
 * @param[out] w_min receives the lowest frequency, rad/s
 * @param[out] w_max receives the highest frequency, rad/s
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_frequency_range(const kiwi_lti *sys, double *w_min,
                                         double *w_max, kiwi_error *err);

/**
 * The complex response at `count` frequencies w (finite, >= 0, rad/s): real
 * parts into re, imaginary parts into im, each of capacity >= p m count
 * doubles (re and im NULL with capacity 0: returns p m count, a size
 * query). A frequency at a pole of the system (jw or e^(jwT) an eigenvalue
 * of A, so the response is unbounded there) gives KIWI_ESINGULAR naming it.
 * @param sys the system (not modified)
 * @param w frequencies, rad/s, count of them
 * @param count number of frequencies
 * @param[out] re receives the real parts, p x m x count
 * @param[out] im receives the imaginary parts, laid out as re
 * @param capacity doubles re and im each hold (p m count)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_freqresp(const kiwi_lti *sys, const double *w,
                                  size_t count, double *re, double *im,
                                  size_t capacity, kiwi_error *err);

/**
 * Bode form of the same response: magnitude in dB and phase in degrees,
 * unwrapped along the frequency grid of each pair (a jump of more than 180
 * degrees between neighbours is taken as a wrap); the first point's phase
 * is in (-180, 180]. A pair with H = 0 exactly has -INFINITY dB there and
 * phase 0.
 * @param sys the system (not modified)
 * @param w frequencies, rad/s, count of them
 * @param count number of frequencies
 * @param[out] mag_db receives the magnitudes, dB, p x m x count
 * @param[out] phase_deg receives the unwrapped phases, degrees, laid out as
 * mag_db
 * @param capacity doubles mag_db and phase_deg each hold (p m count)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_bode(const kiwi_lti *sys, const double *w,
                              size_t count, double *mag_db, double *phase_deg,
                              size_t capacity, kiwi_error *err);

/** Bode form of a response already computed by kiwi_lti_freqresp (same
 * layout; `pairs` = p m): mag_db and phase_deg hold capacity >= pairs
 * count doubles each and may be re and im themselves (in place).
 * @param re real parts, pairs x count
 * @param im imaginary parts, pairs x count
 * @param pairs number of input-output pairs
 * @param count frequencies per pair
 * @param[out] mag_db receives the magnitudes, dB
 * @param[out] phase_deg receives the unwrapped phases, degrees
 * @param capacity doubles mag_db and phase_deg each hold (pairs count)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_freqresp_bode(const double *re, const double *im,
                                   size_t pairs, size_t count, double *mag_db,
                                   double *phase_deg, size_t capacity,
                                   kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_FREQUENCY_H */
