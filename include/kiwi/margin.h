/**
 * @file
 * libkiwidrive: stability margins of a loop L (an LTI system, kiwi/lti.h,
 * closed with unity negative feedback): gain, phase and delay margins with
 * their frequencies, for one input-output pair taken as a SISO loop, or
 * loop at a time for a square MIMO loop.
 *
 * Method: L(jw) (or L(e^jwT)) on a logarithmic grid wide enough that no
 * crossing lies outside it (extended by decades until the response is on
 * its asymptote), every sign change of |L| - 1 and of Im L refined by
 * bisection to rounding on the exact response (analysis/response.c), and
 * w = 0 and the Nyquist frequency pi / T checked as phase crossovers of
 * their own. docs/control.md states the conventions.
 *
 * Thread safety: pure functions of const arguments.
 */
#ifndef KIWI_MARGIN_H
#define KIWI_MARGIN_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** Stability margins of one loop (KIWI_MARGINS_INIT). */
typedef struct kiwi_margins {
  unsigned version;      /**< KIWI_MARGINS_VERSION, set by the caller */
  double gain_margin;    /**< 1 / |L| where the phase crosses -180 deg (of all
                            such crossings the one closest to 0 dB); INFINITY
                            when there is none */
  double gain_margin_db; /**< 20 log10 of it, dB */
  double w_gain;         /**< rad/s: where the gain margin is; NAN if none */
  double phase_margin;   /**< deg, 180 + the phase of L where |L| = 1, in
                            (-180, 180] (the crossing of smallest |margin|);
                            INFINITY when |L| never crosses 1 */
  double w_phase;        /**< rad/s: where the phase margin is; NAN if none */
  double delay_margin;   /**< s: the least pure delay that makes the loop
                            unstable, min over the gain crossovers of the
                            phase margin (rad, taken in [0, 2 pi)) / w;
                            INFINITY when |L| never crosses 1 */
} kiwi_margins;

/** The current version of kiwi_margins (its `version` field). */
#define KIWI_MARGINS_VERSION 1u
/** Initialiser of kiwi_margins: the current version and its defaults. */
#define KIWI_MARGINS_INIT                                                      \
  { KIWI_MARGINS_VERSION, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 }

/** The margins of the SISO loop from input `input` to output `output`
 * (0-based) of sys. KIWI_EARG for an index out of range; KIWI_ESINGULAR
 * when the loop has a pole on the imaginary axis (unit circle) other than
 * at s = 0 (z = 1), where its response is unbounded.
 * @param sys the open loop L
 * @param input the loop's input (0-based)
 * @param output the loop's output (0-based)
 * @param[out] out receives the margins
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_margin(const kiwi_lti *sys, size_t input,
                                size_t output, kiwi_margins *out,
                                kiwi_error *err);

/** Loop at a time for a square loop (m = p): margin k is that of loop k
 * with every other loop closed by unity negative feedback. out holds
 * capacity >= m records, each with its version set; out NULL with capacity
 * 0 returns m.
 * @param sys the open loop L, square
 * @param[out] out receives one loop-at-a-time margin set a channel
 * @param capacity entries out holds (m)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_loop_margins(const kiwi_lti *sys, kiwi_margins *out,
                                      size_t capacity, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_MARGIN_H */
