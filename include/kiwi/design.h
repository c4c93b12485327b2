/**
 * @file
 * libkiwidrive: controllers and estimators designed on any LTI system
 * (kiwi/lti.h), continuous or discrete (its sampling time decides which
 * equation is solved): linear-quadratic regulators (LQR, LQI), the Kalman
 * estimator gain, pole placement, and the LQG controller assembled as a
 * system. docs/control.md states the conventions and tolerances.
 *
 * Conventions: u = -K x (state feedback, K m x n); the estimator is
 * x_hat' = A x_hat + B u + L (y - C x_hat - D u) (L n x p). Matrices are
 * row-major; weights and covariances are symmetric, given in full.
 * Riccati equations are solved by SLICOT SB02OD (deflating subspaces of
 * the extended pencil, or of the Hamiltonian one where that fails), then
 * refined by Newton steps in correction form (each a Lyapunov solve, SLICOT
 * SB03MD) while the residual falls; pole placement by SLICOT SB01BD
 * (Varga's Schur method). A design that has no stabilising solution ((A, B) not
 * stabilisable, the weighted states not detectable) is refused, naming
 * the condition.
 *
 * Buffers: K, L, S, P count doubles, poles complex values ((re, im)
 * pairs); a required output NULL with capacity 0 returns the capacity it
 * needs (kiwi/status.h).
 *
 * Thread safety: pure functions of const arguments.
 */
#ifndef KIWI_DESIGN_H
#define KIWI_DESIGN_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** What a Riccati-based design reports about its solution. */
typedef struct kiwi_riccati_report {
  unsigned version; /**< KIWI_RICCATI_REPORT_VERSION, set by the caller */
  double residual;  /**< ||Res||_F over the sum of the Frobenius norms of the
                       equation's terms: a relative residual (5e-15 for
                       the Ethon's LQR, 2e-18 sampled at 1 ms) */
  double rcond;     /**< SB02OD's estimate of the reciprocal condition number
                       of the equations X is taken from */
} kiwi_riccati_report;

/** The current version of kiwi_riccati_report (its `version` field). */
#define KIWI_RICCATI_REPORT_VERSION 1u
/** Initialiser of kiwi_riccati_report: the current version and its defaults. */
#define KIWI_RICCATI_REPORT_INIT                                               \
  { KIWI_RICCATI_REPORT_VERSION, 0.0, 0.0 }

/**
 * Linear-quadratic regulator: the K of u = -K x minimising
 *   integral (x'Qx + u'Ru + 2x'Nu) dt     (continuous sys), or
 *   sum (x'Qx + u'Ru + 2x'Nu)             (discrete sys: the dlqr of MATLAB),
 * with Q n x n, R m x m, N n x m (NULL: zero). K (m x n, k_capacity
 * doubles) is required; S (n x n, the Riccati solution), poles (n complex
 * values: the eigenvalues of A - B K) and report may be NULL.
 * KIWI_EARG for weights that are not symmetric, Q or [Q N; N' R] not
 * positive semidefinite, R not positive definite, or no stabilising
 * solution: (A, B) not stabilisable, or (Q - N R^-1 N', A - B R^-1 N')
 * with an undetectable mode.
 * @param sys the system (not modified)
 * @param Q state weight, n x n symmetric positive semidefinite
 * @param R input weight, m x m symmetric positive definite
 * @param N cross weight, n x m (NULL: zero)
 * @param[out] K receives the gain (u = -K x), m x n
 * @param k_capacity doubles K holds (m n; K NULL with 0: a size query)
 * @param[out] S receives the Riccati solution, n x n (may be NULL)
 * @param s_capacity doubles S holds (n n)
 * @param[out] poles receives the closed-loop poles as (re, im) pairs (may be
 * NULL)
 * @param poles_capacity doubles poles holds (2 n)
 * @param[out] report receives what the solver found (may be NULL; version set)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_lqr(const kiwi_lti *sys, const double *Q,
                             const double *R, const double *N, double *K,
                             size_t k_capacity, double *S, size_t s_capacity,
                             double *poles, size_t poles_capacity,
                             kiwi_riccati_report *report, kiwi_error *err);

/** Which gain a discrete Kalman design gives. */
typedef enum kiwi_kalman_form {
  /** x_hat[k+1] = A x_hat[k] + B u[k] + L (y[k] - C x_hat[k] - D u[k]):
   * L = (A P C' + G Nn)(C P C' + Rn)^-1 (python-control's dlqe) */
  KIWI_KALMAN_PREDICTOR = 0,
  /** the measurement update x_hat[k|k] = x_hat[k|k-1] + L (y[k] - C
   * x_hat[k|k-1] - D u[k]): L = P C' (C P C' + Rn)^-1 (the M of MATLAB's
   * kalman and dlqe) */
  KIWI_KALMAN_FILTER = 1
} kiwi_kalman_form;

/**
 * "predictor", "filter" or "unknown" (static strings).
 * @param form predictor or filter form
 * @return a static string
 */
KIWI_EXPORT const char *kiwi_kalman_form_name(kiwi_kalman_form form);

/** The optional arguments of kiwi_lti_kalman (NULL: these defaults). */
typedef struct kiwi_kalman_options {
  unsigned version;      /**< KIWI_KALMAN_OPTIONS_VERSION */
  const double *G;       /**< n x g process-noise input, row-major (NULL: B,
                            with g = m) */
  size_t g;              /**< columns of G (ignored when G is NULL) */
  kiwi_kalman_form form; /**< discrete systems: which gain (continuous ones
                            have one: the predictor's) */
} kiwi_kalman_options;

/** The current version of kiwi_kalman_options (its `version` field). */
#define KIWI_KALMAN_OPTIONS_VERSION 1u
/** Initialiser of kiwi_kalman_options: the current version and its defaults. */
#define KIWI_KALMAN_OPTIONS_INIT                                               \
  { KIWI_KALMAN_OPTIONS_VERSION, NULL, 0, KIWI_KALMAN_PREDICTOR }

/**
 * Kalman estimator gain L (n x p) for x' = A x + B u + G w, y = C x + D u
 * + v (or the discrete x[k+1] = ...), with E{ww'} = Qn (g x g), E{vv'} =
 * Rn (p x p), E{wv'} = Nn (g x p, NULL: zero); G and g come from options
 * (G NULL: B, g = m). Continuous: L = (P C' + G Nn) Rn^-1 in either
 * form. Discrete: as options->form says. P (n x n, may be NULL) is the
 * Riccati solution: the steady error covariance of x_hat[k|k-1]
 * (discrete), of x_hat (continuous); poles (n, may be NULL) the
 * eigenvalues of the error dynamics A - L C (predictor gain). The
 * conditions mirror the LQR's: (C, A) detectable, (A, G Qn^1/2) without
 * an unreachable mode on the boundary.
 * @param sys the system (not modified)
 * @param Qn process noise covariance, g x g
 * @param Rn measurement noise covariance, p x p, positive definite
 * @param Nn cross covariance, g x p (NULL: zero)
 * @param options G, g and the form (NULL: G = B, the predictor form)
 * @param[out] L receives the estimator gain, n x p
 * @param l_capacity doubles L holds (n p; L NULL with 0: a size query)
 * @param[out] P receives the error covariance, n x n (may be NULL)
 * @param p_capacity doubles P holds (n n)
 * @param[out] poles receives the eigenvalues of A - L C as (re, im) pairs (may
 * be NULL)
 * @param poles_capacity doubles poles holds (2 n)
 * @param[out] report receives what the solver found (may be NULL; version set)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_kalman(const kiwi_lti *sys, const double *Qn,
                                const double *Rn, const double *Nn,
                                const kiwi_kalman_options *options, double *L,
                                size_t l_capacity, double *P, size_t p_capacity,
                                double *poles, size_t poles_capacity,
                                kiwi_riccati_report *report, kiwi_error *err);

/**
 * Pole placement: K (m x n) such that A - B K has the n eigenvalues
 * `poles` ((re, im) pairs, complex ones in conjugate pairs, each pair
 * consecutive), by SLICOT SB01BD, which chooses among the feedbacks of a
 * multi-input system one of small norm. On a system of two or more
 * inputs, a value repeated more often than rank(B) cannot be placed
 * (KIWI_EARG). KIWI_ENUMERIC when SB01BD leaves poles unassigned (an
 * uncontrollable mode, or a request out of range) or the closed loop
 * misses a requested pole, matched to its nearest computed one, by more
 * than max(1e-6, 4 eps^(1/r)) of the poles' and A's size, r the pole's
 * multiplicity (an ill-conditioned placement; docs/control.md). placed
 * (n complex values, may be NULL) receives the eigenvalues of A - B K.
 * @param sys the system (not modified)
 * @param poles the wanted closed-loop poles, (re, im) pairs, conjugates
 * consecutive
 * @param count number of poles (n)
 * @param[out] K receives the gain (u = -K x), m x n
 * @param k_capacity doubles K holds (m n)
 * @param[out] placed receives the poles achieved, (re, im) pairs (may be NULL)
 * @param placed_capacity doubles placed holds (2 n)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_place(const kiwi_lti *sys, const double *poles,
                               size_t count, double *K, size_t k_capacity,
                               double *placed, size_t placed_capacity,
                               kiwi_error *err);

/**
 * LQR with integral action on the outputs `outputs` (q indices, 0-based):
 * the states are extended by x_i' = r - y_sel (continuous) or x_i[k+1] =
 * x_i[k] + T (r[k] - y_sel[k]) (discrete, MATLAB's lqi), and K = [Kx Ki]
 * (m x (n + q)) minimises the cost of kiwi_lti_lqr with Q (n + q square),
 * R (m x m), N ((n + q) x m, NULL: zero) on the extended system. u = -Kx x
 * - Ki x_i tracks a constant r on the chosen outputs without error.
 * @param sys the system (not modified)
 * @param outputs the outputs whose errors are integrated (q of them)
 * @param q number of integrated outputs
 * @param Q weight of the augmented state (n + q) x (n + q)
 * @param R input weight, m x m, positive definite
 * @param N cross weight, (n + q) x m (NULL: zero)
 * @param[out] K receives the gain on [x; integral], m x (n + q)
 * @param k_capacity doubles K holds (m (n + q))
 * @param[out] poles receives the closed-loop poles as (re, im) pairs (may be
 * NULL)
 * @param poles_capacity doubles poles holds (2 n)
 * @param[out] report receives what the solver found (may be NULL; version set)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_lqi(const kiwi_lti *sys, const size_t *outputs,
                             size_t q, const double *Q, const double *R,
                             const double *N, double *K, size_t k_capacity,
                             double *poles, size_t poles_capacity,
                             kiwi_riccati_report *report, kiwi_error *err);

/**
 * The LQG controller of state feedback K (m x n) and estimator gain L
 * (n x p, of kiwi_lti_kalman in `form`) as a new system from the plant's
 * outputs y (p inputs) to its inputs u (m outputs), with the plant's
 * sampling time: closing u = controller(y) (kiwi_lti_feedback with sign
 * +1) gives the LQG loop. Continuous or predictor form:
 *   x_hat' = (A - B K - L C + L D K) x_hat + L y,  u = -K x_hat;
 * filter form (discrete only; u[k] uses y[k]): the current estimator,
 * whose D is nonzero. The names: states x_hat of the plant's states
 * ("phi_1_hat"), inputs the plant's outputs, outputs its inputs.
 * @param[out] out receives the controller as a system (measurements in, inputs
 * out)
 * @param sys the system (not modified)
 * @param K the regulator gain, m x n (u = -K x_hat)
 * @param L the estimator gain, n x p
 * @param form the form L was designed in
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_lqg(kiwi_lti **out, const kiwi_lti *sys,
                             const double *K, const double *L,
                             kiwi_kalman_form form, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_DESIGN_H */
