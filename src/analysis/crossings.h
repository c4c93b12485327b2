/*
 * Private: where a SISO loop's margins can lie, for the margin scan
 * (margin.c). A fixed logarithmic grid misses the crossings of a lightly
 * damped resonance between two of its points (|L| above 1 over 0.3 % of
 * a decade at 0.1 % damping); these are the frequencies the scan must
 * look at closely.
 */
#ifndef KIWI_SRC_ANALYSIS_CROSSINGS_H
#define KIWI_SRC_ANALYSIS_CROSSINGS_H

#include <stddef.h>

#include "kiwi/lti.h"
#include "kiwi/status.h"

/* A frequency to look at closely: w in rad/s (> 0) and the relative width
 * of what happens there (0 for a crossing computed as a zero, where a
 * root is expected at w itself; the damping ratio of a resonance). */
typedef struct kiwi__hint {
  double w;
  double width;
} kiwi__hint;

/*
 * The hints of the SISO loop L (n >= 1 states, one input, one output):
 *  * the crossings |L(jw)| = 1, the imaginary-axis zeros of L(s)L(-s) - 1;
 *  * the phase crossings Im L(jw) = 0, those of L(s) - L(-s);
 *  * the natural frequencies of L's lightly damped poles and zeros
 *    (damping below 0.1).
 * A discrete loop is taken through its Tustin equivalent, which maps
 * z = e^(jwT) to s = j (2/T) tan(wT/2) exactly; a loop with a pole at
 * z = -1 keeps the resonance hints only. *out is malloc'd (NULL for none);
 * the caller frees it. KIWI_ENOMEM; numerical failures of the zero
 * computations only drop those hints.
 */
int kiwi__crossing_hints(const kiwi_lti *loop, kiwi__hint **out, size_t *count,
                         const char *who, kiwi_error *err);

#endif /* KIWI_SRC_ANALYSIS_CROSSINGS_H */
