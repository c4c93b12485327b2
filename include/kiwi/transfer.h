/**
 * @file
 * libkiwidrive: transfer functions and zero-pole-gain forms of every
 * input-output pair of an LTI system.
 *
 * Each channel G_ij (output i, input j) is computed on its own minimal
 * realisation (docs/analysis.md): the states on a path from u_j to y_i in
 * the nonzero pattern of (A, B, C) (a channel with none is D(i,j)
 * exactly), balanced (SLICOT TB01ID) and reduced by orthogonal
 * controllability and observability staircases whose rank decisions are
 * relative to the channel's own b, c and A (options->rank_tol). Its poles
 * are the eigenvalues of that minimal A, its zeros the invariant zeros of
 * the minimal realisation (SLICOT AB08ND after time and input/output
 * scaling), its gain matched to G at a point where every factor is well
 * conditioned. Poles and zeros at s = 0 (z = 1) are counted as
 * multiplicities and set exactly there. No pole-zero cancellation is done
 * in polynomial form: what the exact model cancels is not in the minimal
 * realisation. The polynomial form is expanded from the roots:
 *
 *   G_ij(s) = k prod(s - z) / prod(s - p) = num(s) / den(s),
 *
 * with den monic and both polynomials highest power first. The
 * characteristic polynomial of A is never formed: that route is
 * ill-conditioned for all but small, well-scaled systems. A gain or a
 * coefficient beyond double precision gives KIWI_ENUMERIC.
 *
 * Ownership: kiwi_transfer_create gives a handle to free with
 * kiwi_transfer_free; the arrays a channel view points to belong to it.
 * Thread safety: a handle is read-only after creation and may be shared.
 */
#ifndef KIWI_TRANSFER_H
#define KIWI_TRANSFER_H

#include <stddef.h>

#include "kiwi/analysis.h"
#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** The transfer functions of every channel of a system (opaque;
 * kiwi_transfer_create / kiwi_transfer_free). */
typedef struct kiwi_transfer kiwi_transfer;

/** Zero-pole-gain form of one channel; the arrays hold (re, im) pairs. */
typedef struct kiwi_zpk_view {
  size_t zero_count;   /**< finite zeros */
  size_t pole_count;   /**< poles */
  const double *zeros; /**< 2 * zero_count doubles, sorted */
  const double *poles; /**< 2 * pole_count doubles, sorted */
  double gain;         /**< k; 0 for a channel that is identically zero */
} kiwi_zpk_view;

/** Polynomial form of one channel, highest power first. */
typedef struct kiwi_tf_view {
  size_t num_degree; /**< num has num_degree + 1 coefficients */
  size_t den_degree; /**< den has den_degree + 1 coefficients, den[0] = 1 */
  const double *num; /**< numerator coefficients */
  const double *den; /**< denominator coefficients */
} kiwi_tf_view;

/**
 * The transfer matrix of `sys`: p x m channels.
 * @param[out] out receives the new handle, or NULL on failure
 * @param sys the system (not modified)
 * @param options tolerances (NULL: the defaults)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_transfer_create(kiwi_transfer **out, const kiwi_lti *sys,
                                     const kiwi_analysis_options *options,
                                     kiwi_error *err);

/**
 * Releases a transfer matrix. NULL is a no-op.
 * @param transfer the transfer functions (NULL: nothing)
 */
KIWI_EXPORT void kiwi_transfer_free(kiwi_transfer *transfer);

/**
 * Outputs and inputs of the system it came from; 0 for NULL.
 * @param transfer the transfer functions
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_transfer_output_count(const kiwi_transfer *transfer);
/**
 * Number of inputs of the transfer.
 * @param transfer the transfer functions
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_transfer_input_count(const kiwi_transfer *transfer);

/**
 * Sampling time of the system it came from, s (0 = continuous).
 * @param transfer the transfer functions
 * @return the sampling time, s (0: continuous); 0 for NULL
 */
KIWI_EXPORT double kiwi_transfer_ts(const kiwi_transfer *transfer);

/**
 * The zero-pole-gain form of channel (output, input).
 * @param transfer the transfer functions
 * @param output the output (0-based)
 * @param input the input (0-based)
 * @param[out] view receives the zeros, poles and gain
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_transfer_zpk(const kiwi_transfer *transfer, size_t output,
                                  size_t input, kiwi_zpk_view *view,
                                  kiwi_error *err);

/**
 * The polynomial form of channel (output, input).
 * @param transfer the transfer functions
 * @param output the output (0-based)
 * @param input the input (0-based)
 * @param[out] view receives the numerator and denominator
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_transfer_tf(const kiwi_transfer *transfer, size_t output,
                                 size_t input, kiwi_tf_view *view,
                                 kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_TRANSFER_H */
