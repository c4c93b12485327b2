/*
 * libkiwidrive: transfer functions and zero-pole-gain forms of every
 * input-output pair of an LTI system.
 *
 * Each channel G_ij (output i, input j) is computed on its own minimal
 * realisation (SLICOT TB04CD: controllable, then observable staircase
 * forms of (A, b_j, c_i), poles and zeros of what remains, and the gain),
 * so that states a channel cannot see never enter it. A zero more than 1e8
 * times the channel's largest pole is a zero at infinity in all but name
 * (rounding noise in the leading Markov parameter puts one at 5e13 in the
 * Ethon's i_1 / u_2): it is dropped and its factor, constant over every
 * band of interest, folded into the gain. Then pole-zero pairs
 * that are equal to rounding cancel: a simple pair when |p - z| <=
 * cancel_tol max(1, |p|) (default 1e-10); and a multiple root that rounding
 * split (a double zero at 0 that comes out as +-3e-6i next to two poles
 * near 1e-14, say): three or more roots of both kinds within sqrt(eps)
 * times the channel's largest pole magnitude cancel as far as they pair up,
 * the surplus staying at the mean of its kind. The polynomial form is expanded from the roots
 * that remain:
 *
 *   G_ij(s) = k prod(s - z) / prod(s - p) = num(s) / den(s),
 *
 * with den monic and both polynomials highest power first. The
 * characteristic polynomial of A is never formed: that route is
 * ill-conditioned for all but small, well-scaled systems.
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

#ifdef __cplusplus
extern "C" {
#endif

typedef struct kiwi_transfer kiwi_transfer;

/* Zero-pole-gain form of one channel; the arrays hold (re, im) pairs. */
typedef struct kiwi_zpk_view {
  size_t zero_count;
  size_t pole_count;
  const double *zeros; /* 2 * zero_count doubles, sorted */
  const double *poles; /* 2 * pole_count doubles, sorted */
  double gain;         /* k; 0 for a channel that is identically zero */
} kiwi_zpk_view;

/* Polynomial form of one channel, highest power first. */
typedef struct kiwi_tf_view {
  size_t num_degree;  /* num has num_degree + 1 coefficients */
  size_t den_degree;  /* den has den_degree + 1 coefficients, den[0] = 1 */
  const double *num;
  const double *den;
} kiwi_tf_view;

/* The transfer matrix of `sys`: p x m channels. */
KIWI_EXPORT int kiwi_transfer_create(kiwi_transfer **out, const kiwi_lti *sys,
                                     const kiwi_analysis_options *options,
                                     kiwi_error *err);

/* Releases a transfer matrix. NULL is a no-op. */
KIWI_EXPORT void kiwi_transfer_free(kiwi_transfer *transfer);

/* Outputs and inputs of the system it came from; 0 for NULL. */
KIWI_EXPORT size_t kiwi_transfer_outputs(const kiwi_transfer *transfer);
KIWI_EXPORT size_t kiwi_transfer_inputs(const kiwi_transfer *transfer);

/* Sampling time of the system it came from, s (0 = continuous). */
KIWI_EXPORT double kiwi_transfer_ts(const kiwi_transfer *transfer);

/* The zero-pole-gain form of channel (output, input). */
KIWI_EXPORT int kiwi_transfer_zpk(const kiwi_transfer *transfer,
                                  size_t output, size_t input,
                                  kiwi_zpk_view *view, kiwi_error *err);

/* The polynomial form of channel (output, input). */
KIWI_EXPORT int kiwi_transfer_tf(const kiwi_transfer *transfer, size_t output,
                                 size_t input, kiwi_tf_view *view,
                                 kiwi_error *err);

#ifdef __cplusplus
}
#endif

#endif /* KIWI_TRANSFER_H */
