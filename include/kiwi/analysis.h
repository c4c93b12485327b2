/**
 * @file
 * libkiwidrive: structural and modal analysis of any LTI system
 * (kiwi/lti.h), continuous or discrete: controllability and observability,
 * poles, invariant zeros, stability, damping, DC gain.
 *
 * Rank decisions are made on orthogonal staircase forms (SVDs of their
 * blocks, after scaling with SLICOT TB01ID; docs/analysis.md), relative to
 * the matrix each block comes from, never on the rank of [B AB ...
 * A^(n-1)B], which is numerically meaningless for badly scaled systems: the
 * Kiwi model is controllable, yet that matrix has numerical rank 3 in
 * double precision. A system without states (a static gain) is accepted.
 *
 * Complex numbers are returned as pairs of doubles (re, im) in arrays of
 * 2 * count doubles. Poles and zeros are sorted by real part, then
 * imaginary part, ascending; a conjugate pair therefore appears as
 * (a, -b), (a, +b).
 *
 * Thread safety: pure functions of const arguments; every call allocates
 * its own workspace.
 */
#ifndef KIWI_ANALYSIS_H
#define KIWI_ANALYSIS_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** The default rank tolerance (see kiwi_analysis_options.rank_tol). */
#define KIWI_RANK_TOL_DEFAULT 1e-10

/** Tolerances of the analyses. Start from KIWI_ANALYSIS_OPTIONS_INIT or
 * kiwi_analysis_options_init(); a NULL options pointer means the defaults. */
typedef struct kiwi_analysis_options {
  unsigned version; /**< KIWI_ANALYSIS_OPTIONS_VERSION */
  /** Rank tolerance of the staircase forms (controllability, observability,
   * the per-channel minimal realisations, the multiplicity of a pole or
   * zero at s = 0 or z = 1) and of the zero computations: a singular value
   * counts as zero when it is at most rank_tol times the Frobenius norm of
   * the matrix it was taken from (B or C for the first block, A for the
   * others; see docs/analysis.md). <= 0: KIWI_RANK_TOL_DEFAULT. Dimensionless.
   */
  double rank_tol;
  /** 1: scale (A, B, C) with SLICOT TB01ID before rank decisions and zero
   * computations (default); 0: use the matrices as given. */
  int balance;
  /** Relative distance to the stability boundary within which a pole counts
   * as on it: |Re p| <= boundary_tol * max(1, rho(A)) (continuous) or
   * ||p| - 1| <= boundary_tol (discrete). <= 0: 1e-9. */
  double boundary_tol;
} kiwi_analysis_options;

/** The current version of kiwi_analysis_options (its `version` field). */
#define KIWI_ANALYSIS_OPTIONS_VERSION 1u
/** Initialiser of kiwi_analysis_options: the current version and its defaults.
 */
#define KIWI_ANALYSIS_OPTIONS_INIT                                             \
  { KIWI_ANALYSIS_OPTIONS_VERSION, 0.0, 1, 0.0 }

/** Fills *options with the defaults of that version of the struct (1 to
 * KIWI_ANALYSIS_OPTIONS_VERSION; pass KIWI_ANALYSIS_OPTIONS_VERSION).
 * KIWI_EARG for NULL or an unknown version. Every function taking the
 * options accepts any version from 1 to the library's.
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_analysis_options_init(kiwi_analysis_options *options,
                                           unsigned version);

/* ---- controllability and observability --------------------------------- */

/** Controllability matrix [B AB ... A^(n-1)B], n x (n m), row-major; for
 * display and teaching: do not decide rank on it. capacity in doubles;
 * dst NULL with capacity 0 returns n n m (a size query).
 * @param sys the system (not modified)
 * @param[out] dst receives [B, A B, ..., A^(n-1) B], n x n m row-major
 * @param capacity doubles dst holds (n n m; dst NULL with 0: a size query)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_ctrb_matrix(const kiwi_lti *sys, double *dst,
                                     size_t capacity, kiwi_error *err);

/** Observability matrix [C; CA; ...; CA^(n-1)], (n p) x n, row-major;
 * capacity in doubles, the size query returns n p n.
 * @param sys the system (not modified)
 * @param[out] dst receives [C; C A; ...; C A^(n-1)], n p x n row-major
 * @param capacity doubles dst holds (n p n; dst NULL with 0: a size query)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_obsv_matrix(const kiwi_lti *sys, double *dst,
                                     size_t capacity, kiwi_error *err);

/** Structural properties of a system (KIWI_STRUCTURE_INIT). */
typedef struct kiwi_structure {
  unsigned version; /**< KIWI_STRUCTURE_VERSION: set by the caller (the
                       _INIT macro), so a newer library fills only the
                       fields this struct has */
  size_t ctrb_rank; /**< dimension of the controllable subspace */
  size_t obsv_rank; /**< dimension of the observable subspace (n minus the
                       unobservable) */
  int controllable; /**< 1 if ctrb_rank == n */
  int observable;   /**< 1 if obsv_rank == n */
  int stabilizable; /**< 1 if every uncontrollable mode is stable */
  int detectable;   /**< 1 if every unobservable mode is stable */
} kiwi_structure;

/** The current version of kiwi_structure (its `version` field). */
#define KIWI_STRUCTURE_VERSION 1u
/** Initialiser of kiwi_structure: the current version and its defaults. */
#define KIWI_STRUCTURE_INIT                                                    \
  { KIWI_STRUCTURE_VERSION, 0, 0, 0, 0, 0, 0 }

/** Controllability, observability, stabilizability and detectability from
 * staircase forms of (A, B) and (A^T, C^T), after splitting off the states
 * no input reaches (no output sees) by structure. out->version must be 1
 * to KIWI_STRUCTURE_VERSION (KIWI_STRUCTURE_INIT sets it); it is kept.
 * @param sys the system (not modified)
 * @param options tolerances (NULL: the defaults)
 * @param[out] out receives the structural properties
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_structure(const kiwi_lti *sys,
                                   const kiwi_analysis_options *options,
                                   kiwi_structure *out, kiwi_error *err);

/* ---- poles, zeros, stability ------------------------------------------ */

/** The n poles (eigenvalues of A, LAPACK dgeev), sorted, as (re, im)
 * pairs; capacity counts complex values (poles holds 2 capacity doubles)
 * and must be >= n; poles NULL with capacity 0 returns n. 1/s
 * (continuous) or dimensionless (discrete).
 * @param sys the system (not modified)
 * @param[out] poles receives the eigenvalues of A as (re, im) pairs, 1/s (z for
 * a discrete system)
 * @param capacity doubles poles holds (2 n; NULL with 0: a size query)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_poles(const kiwi_lti *sys, double *poles,
                               size_t capacity, kiwi_error *err);

/**
 * The finite invariant zeros: the values s where the system matrix
 * [A - sI, B; C, D] loses normal rank (SLICOT AB08ND, then LAPACK dggev on
 * the reduced pencil). Square and non-square systems alike, as (re, im)
 * pairs. *count (may be NULL) receives their number (<= n); capacity counts
 * complex values (zeros holds 2 capacity doubles), n is always enough;
 * zeros NULL with capacity 0 computes them and returns their number (a
 * size query). `normal_rank` (may be NULL) receives the normal rank of the
 * transfer matrix.
 * @param sys the system (not modified)
 * @param options tolerances (NULL: the defaults)
 * @param[out] zeros receives the invariant zeros as (re, im) pairs
 * @param capacity complex values zeros holds (2 capacity doubles; n suffices;
 * NULL with 0: a size query)
 * @param[out] count receives the number of finite zeros (may be NULL)
 * @param[out] normal_rank receives the normal rank of the transfer matrix (may
 * be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_zeros(const kiwi_lti *sys,
                               const kiwi_analysis_options *options,
                               double *zeros, size_t capacity, size_t *count,
                               size_t *normal_rank, kiwi_error *err);

/** The stability class of a system. */
typedef enum kiwi_stability {
  KIWI_STABLE = 0,   /**< every pole strictly inside the stability region */
  KIWI_MARGINAL = 1, /**< none outside; those on the boundary semisimple */
  KIWI_UNSTABLE = 2  /**< a pole outside, or a repeated one on the boundary
                        with a Jordan block (polynomial growth) */
} kiwi_stability;

/**
 * Short name: "stable", "marginal", "unstable" (static string).
 * @param stability a stability class
 * @return a static string
 */
KIWI_EXPORT const char *kiwi_stability_name(kiwi_stability stability);

/**
 * Stability of the system: the continuous region is Re s < 0, the discrete
 * one |z| < 1. Poles on the boundary (within options->boundary_tol) are
 * grouped and each group tested for semisimplicity: its geometric
 * multiplicity (the nullity of A - lambda I, from an SVD) must equal its
 * size. *on_boundary (may be NULL) receives the number of boundary poles.
 * @param sys the system (not modified)
 * @param options tolerances (NULL: the defaults)
 * @param[out] out receives the stability class
 * @param[out] on_boundary receives the number of poles on the stability
 * boundary (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_stability(const kiwi_lti *sys,
                                   const kiwi_analysis_options *options,
                                   kiwi_stability *out, size_t *on_boundary,
                                   kiwi_error *err);

/**
 * Natural frequency wn (rad/s) and damping ratio zeta of each pole, in the
 * order of kiwi_lti_poles. Discrete poles are mapped by s = ln(z) / ts
 * first. A pole at s = 0 has wn = 0 and zeta = -1 (the convention of MATLAB
 * and Octave's damp). capacity counts doubles of each array, >= n; both
 * NULL with capacity 0 returns n.
 * @param sys the system (not modified)
 * @param[out] wn receives each pole's natural frequency, rad/s
 * @param[out] zeta receives each pole's damping ratio
 * @param capacity doubles each of wn and zeta holds (>= n; both NULL with 0: a
 * size query)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_damping(const kiwi_lti *sys, double *wn, double *zeta,
                                 size_t capacity, kiwi_error *err);

/**
 * DC gain G(0) (continuous) or G(1) (discrete), p x m row-major, channel by
 * channel from each channel's minimal realisation (kiwi/transfer.h): D(i,j)
 * exactly where no path joins the input to the output; +INFINITY or
 * -INFINITY, the sign of G approaching from s -> 0+ (z -> 1+), where the
 * minimal A has an eigenvalue at s = 0 (z = 1) within the rank tolerance;
 * otherwise D - C A^-1 B (D + C (I - A)^-1 B). capacity in doubles, >= p m
 * (gain NULL with capacity 0 returns p m). `infinite` (may be NULL)
 * receives how many entries are infinite. KIWI_ENUMERIC when a finite gain
 * overflows a double.
 * @param sys the system (not modified)
 * @param options tolerances (NULL: the defaults)
 * @param[out] gain receives the steady-state gain, p x m row-major (output
 * units per input unit)
 * @param capacity doubles gain holds (p m)
 * @param[out] infinite receives the number of entries that are infinite (a pole
 * at s = 0 or z = 1; may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_dc_gain(const kiwi_lti *sys,
                                 const kiwi_analysis_options *options,
                                 double *gain, size_t capacity,
                                 size_t *infinite, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_ANALYSIS_H */
