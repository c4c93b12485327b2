/**
 * @file
 * libkiwidrive: sampled models. Continuous LTI systems to discrete ones
 * (c2d) by the usual methods, and back (d2c) for the zero-order hold and
 * Tustin, at any sampling time T > 0 (s). Also the matrix exponential.
 *
 * Methods, for x' = A x + B u, y = C x + D u sampled every T seconds:
 *   zoh       zero-order hold: exp([A B; 0 0] T) = [Ad Bd; 0 I], Cd = C,
 *             Dd = D. Exact for inputs held between samples. The state is
 *             the sampled continuous state, so state names are kept.
 *   foh       first-order (triangle) hold, for inputs linear between
 *             samples: from exp([A B 0; 0 0 I/T; 0 0 0] T) = [Ad G1 G2; ..],
 *             Bd = G1 - G2 + Ad G2, Cd = C, Dd = D + C G2 (state x - G2 u).
 *   tustin    bilinear s = (2/T)(z - 1)/(z + 1): with F = (I - A T/2)^-1,
 *             Ad = F (I + A T/2), Bd = sqrt(T) F B, Cd = sqrt(T) C F,
 *             Dd = D + (T/2) C F B (the balanced form MATLAB uses).
 *   prewarp   Tustin with T/2 replaced by k = tan(w0 T/2)/w0, so that
 *             H_d(e^(j w0 T)) = H(j w0) exactly; needs 0 < w0 < pi/T.
 *   matched   matched pole-zero, per input-output pair (see below).
 *   impulse   impulse invariant: the discrete impulse response is T times
 *             the continuous one sampled, g[k] = T h(kT) for k >= 1 and
 *             g[0] = D + T C B: Ad = exp(AT), Bd = T Ad B, Cd = C,
 *             Dd = D + T C B.
 *   euler     forward Euler s = (z - 1)/T: Ad = I + A T, Bd = B T.
 *   backward  backward Euler s = (z - 1)/(T z): with F = (I - A T)^-1,
 *             Ad = F, Bd = T F B, Cd = C F, Dd = D + T C F B.
 * Nothing uses A^-1: the Kiwi A is singular (three integrators).
 *
 * Matched pole-zero works per channel on the minimal zero-pole-gain forms of
 * kiwi/transfer.h, with the rules of GNU Octave's control package: each
 * pole p and zero z maps to e^(pT), e^(zT); all but one of the zeros at
 * infinity map to z = -1 (a strictly proper channel stays strictly proper);
 * the gain is matched at DC (G_d(1) = G(0)) or, when a pole or zero lies
 * within sqrt(eps) of s = 0, at the first real s = 0.1 k / T (k = 1, 2, ...)
 * clear of them. The channels are realised one by one (controllable
 * canonical form) and stacked: the order is the sum of the channel orders,
 * not minimal, and the state has no physical names.
 *
 * Thread safety: pure functions of const arguments.
 */
#ifndef KIWI_SAMPLING_H
#define KIWI_SAMPLING_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** A discretisation method. */
typedef enum kiwi_c2d_method {
  KIWI_C2D_ZOH = 0,
  KIWI_C2D_FOH = 1,
  KIWI_C2D_TUSTIN = 2,
  KIWI_C2D_PREWARP = 3,
  KIWI_C2D_MATCHED = 4,
  KIWI_C2D_IMPULSE = 5,
  KIWI_C2D_EULER = 6,
  KIWI_C2D_BACKWARD = 7
} kiwi_c2d_method;

/** Every method's name, in the order of kiwi_c2d_method, for messages
 * and help texts (the names kiwi_c2d_method_name gives). */
#define KIWI_C2D_METHOD_LIST                                                   \
  "zoh, foh, tustin, prewarp, matched, impulse, euler, backward"

/** Name of a method ("zoh", "foh", "tustin", "prewarp", "matched",
 * "impulse", "euler", "backward"), or "unknown" (as kiwi_stability_name
 * and kiwi_status_name). Static string, never NULL.
 * @param method the discretisation method
 * @return a static string ("unknown" for a value out of range)
 */
KIWI_EXPORT const char *kiwi_c2d_method_name(kiwi_c2d_method method);

/**
 * The method of that name; KIWI_EARG for an unknown name.
 * @param name the method's name ("zoh", "tustin", ...)
 * @param[out] method receives the method
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_c2d_method_parse(const char *name, kiwi_c2d_method *method,
                                      kiwi_error *err);

/** How kiwi_lti_c2d and kiwi_lti_d2c discretise (KIWI_C2D_OPTIONS_INIT). */
typedef struct kiwi_c2d_options {
  unsigned version;       /**< KIWI_C2D_OPTIONS_VERSION */
  kiwi_c2d_method method; /**< default zoh */
  double prewarp;         /**< w0 in rad/s, for KIWI_C2D_PREWARP only */
} kiwi_c2d_options;

/** The current version of kiwi_c2d_options (its `version` field). */
#define KIWI_C2D_OPTIONS_VERSION 1u
/** Initialiser of kiwi_c2d_options: the current version and its defaults. */
#define KIWI_C2D_OPTIONS_INIT                                                  \
  { KIWI_C2D_OPTIONS_VERSION, KIWI_C2D_ZOH, 0.0 }

/** Fills *options with the defaults (zoh) of that version of the struct (1
 * to KIWI_C2D_OPTIONS_VERSION). KIWI_EARG for NULL or an unknown version.
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_c2d_options_init(kiwi_c2d_options *options,
                                      unsigned version);

/**
 * The discrete system sampling the continuous `sys` every `ts` seconds
 * (finite, > 0) by options->method (NULL: zoh). Inputs and outputs keep
 * their names; states keep theirs for zoh, impulse and euler, where the
 * discrete state is the continuous one. The caller frees *out.
 * KIWI_EARG for a discrete `sys`, a bad ts or w0; KIWI_ESINGULAR when
 * I - A T/2 (tustin, prewarp) or I - A T (backward) is singular, i.e. A
 * has an eigenvalue at 2/T (1/T); KIWI_ENUMERIC when exp(A T) overflows.
 * @param[out] out receives the discrete system (NULL on failure)
 * @param sys the continuous system
 * @param ts sampling time, s (>= KIWI_LTI_MIN_TS)
 * @param options method and its settings (NULL: zoh)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_c2d(kiwi_lti **out, const kiwi_lti *sys, double ts,
                             const kiwi_c2d_options *options, kiwi_error *err);

/**
 * The continuous system whose sampling by options->method (NULL: zoh) is
 * the discrete `sys`, at its sampling time: the inverse of kiwi_lti_c2d for
 * zoh, tustin and prewarp (with the same options->prewarp, so that a
 * prewarped Tustin is undone exactly). zoh takes the principal matrix
 * logarithm of [Ad Bd; 0 I] (inverse scaling and squaring); it fails with
 * KIWI_ESINGULAR when Ad has an eigenvalue on the closed negative real
 * axis (no real logarithm), and Tustin when Ad has one at z = -1. Other
 * methods give KIWI_EARG.
 * @param[out] out receives the continuous system (NULL on failure)
 * @param sys the discrete system
 * @param options method and its settings (NULL: zoh)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_d2c(kiwi_lti **out, const kiwi_lti *sys,
                             const kiwi_c2d_options *options, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_SAMPLING_H */
