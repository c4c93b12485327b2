/**
 * @file
 * libkiwidrive: interconnections of LTI systems (kiwi/lti.h), each a new
 * system that every analysis, sampling and simulation takes. The parts
 * must share a sampling time, or be static gains (no states, ts = 0),
 * which go with any. States are the first system's, then the second's;
 * names are carried over.
 *
 * Thread safety: pure functions of const arguments.
 */
#ifndef KIWI_CONNECT_H
#define KIWI_CONNECT_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** first then second: u -> first -> second -> y (first's outputs are the
 * second's inputs: p1 = m2). MATLAB's series(first, second) = second *
 * first.
 * @param[out] out receives second after first (first's outputs into second's
 * inputs)
 * @param first the first system (not modified)
 * @param second the second system (not modified)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_series(kiwi_lti **out, const kiwi_lti *first,
                                const kiwi_lti *second, kiwi_error *err);

/**
 * y = first(u) + second(u): the same inputs and outputs.
 * @param[out] out receives the sum of both (same inputs, outputs added)
 * @param first the first system (not modified)
 * @param second the second system (not modified)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_parallel(kiwi_lti **out, const kiwi_lti *first,
                                  const kiwi_lti *second, kiwi_error *err);

/**
 * Side by side: inputs [u1; u2], outputs [y1; y2] (block diagonal).
 * @param[out] out receives both side by side (block-diagonal)
 * @param first the first system (not modified)
 * @param second the second system (not modified)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_append(kiwi_lti **out, const kiwi_lti *first,
                                const kiwi_lti *second, kiwi_error *err);

/**
 * The plant with `feedback` around it: the plant's outputs `outputs` (q
 * indices, 0-based; NULL with q 0: all) are the feedback system's inputs,
 * and its outputs enter the plant's inputs `inputs` (r indices; NULL with r
 * 0: all) as u = v + sign z, sign -1 (negative feedback, MATLAB's default)
 * or +1. The closed loop has the plant's inputs v and outputs y. A
 * feedback system with q inputs and r outputs is needed; KIWI_ESINGULAR
 * when the algebraic loop I - sign D_plant D_feedback has no solution.
 * @param[out] out receives the closed loop
 * @param plant the forward system
 * @param feedback the system in the feedback path
 * @param sign -1 for negative feedback, +1 for positive
 * @param inputs the plant inputs the feedback enters (r of them; NULL: all)
 * @param r number of those inputs
 * @param outputs the plant outputs fed back (q of them; NULL: all)
 * @param q number of those outputs
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_feedback(kiwi_lti **out, const kiwi_lti *plant,
                                  const kiwi_lti *feedback, int sign,
                                  const size_t *inputs, size_t r,
                                  const size_t *outputs, size_t q,
                                  kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_CONNECT_H */
