/**
 * @file
 * libkiwidrive: black-box identification by subspace methods (SLICOT
 * IB01AD / IB01BD: N4SID or MOESP) of a discrete state-space model from
 * uniformly sampled input and output data, the order chosen from the
 * singular values. Any system, not only the Kiwi drive.
 *
 * Thread safety: SLICOT's IB01AD keeps counters between calls (Fortran
 * SAVE), so the library serialises its own calls of it under one lock;
 * kiwi_subspace_identify may be called from any thread.
 */
#ifndef KIWI_SUBSPACE_H
#define KIWI_SUBSPACE_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** The subspace method (SLICOT IB01AD's METH). */
typedef enum kiwi_subspace_method {
  KIWI_SUBSPACE_N4SID = 0, /**< Van Overschee and De Moor */
  KIWI_SUBSPACE_MOESP = 1  /**< Verhaegen, with past inputs and outputs */
} kiwi_subspace_method;

/** One experiment: `samples` samples at the common sampling time. Several
 * experiments (not connected in time) identify one model together. */
typedef struct kiwi_subspace_experiment {
  size_t samples;  /**< samples in u and y */
  const double *u; /**< samples x m, row-major (u[k * m + j]), input units */
  const double *y; /**< samples x p, row-major, output units */
} kiwi_subspace_experiment;

/** How kiwi_subspace_identify and kiwi_run_identify work
 * (KIWI_SUBSPACE_OPTIONS_INIT). */
typedef struct kiwi_subspace_options {
  unsigned version;  /**< KIWI_SUBSPACE_OPTIONS_VERSION */
  int method;        /**< kiwi_subspace_method; default N4SID */
  size_t block_rows; /**< s, the block rows of the Hankel matrices, > order;
                        0 (default): 15, or order + 1 when larger, and at
                        most what the samples allow */
  size_t order;      /**< 0 (default): from the singular values, where their
                        logarithm drops most from one to the next (SLICOT's
                        rule); else this order (< block_rows) */
} kiwi_subspace_options;

/** The current version of kiwi_subspace_options (its `version` field). */
#define KIWI_SUBSPACE_OPTIONS_VERSION 1u
/** Initialiser of kiwi_subspace_options: the current version and its defaults.
 */
#define KIWI_SUBSPACE_OPTIONS_INIT                                             \
  { KIWI_SUBSPACE_OPTIONS_VERSION, KIWI_SUBSPACE_N4SID, 0, 0 }

/**
 * Fills *options with the defaults of that version (1 to
 * KIWI_SUBSPACE_OPTIONS_VERSION).
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_subspace_options_init(kiwi_subspace_options *options,
                                           unsigned version);

/** What an identification found. */
typedef struct kiwi_subspace_report {
  unsigned version;            /**< KIWI_SUBSPACE_REPORT_VERSION */
  size_t order;                /**< of the model */
  size_t suggested_order;      /**< by the singular values' largest gap */
  size_t block_rows;           /**< s used */
  size_t samples;              /**< over all experiments */
  size_t singular_value_count; /**< p s */
  int qr_fallback;             /**< 1: the Cholesky compression failed and the
                                  QR algorithm was used */
  /** the largest min(singular_value_count, KIWI_SUBSPACE_REPORT_SV) of the
   * singular values, largest first (all of them: the buffer of
   * kiwi_subspace_identify) */
  double leading_singular_values[16];
} kiwi_subspace_report;

/** Singular values kept in a kiwi_subspace_report. */
#define KIWI_SUBSPACE_REPORT_SV 16u
/** The current version of kiwi_subspace_report (its `version` field). */
#define KIWI_SUBSPACE_REPORT_VERSION 1u
/** Initialiser of kiwi_subspace_report: the current version and its defaults.
 */
#define KIWI_SUBSPACE_REPORT_INIT                                              \
  {                                                                            \
    KIWI_SUBSPACE_REPORT_VERSION, 0, 0, 0, 0, 0, 0, { 0 }                      \
  }

/**
 * A discrete model x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] with
 * sampling time ts (s, > 0) of the m-input, p-output data of the
 * experiments (count >= 1, each of at least 2 s samples and together of
 * at least 2 (m + p + 1) s - 1) into *model (free with kiwi_lti_free).
 * The inputs must be linearly independent over the data: one that is
 * zero, a copy or a combination of others is refused (KIWI_EARG). The state
 * basis is SLICOT's (not a canonical form); the initial state of the data
 * is not estimated. singular_values (capacity doubles, may be NULL with
 * capacity 0) receives the p s singular values that decided the order,
 * largest first; report is required. KIWI_EARG names the bad argument
 * (non-finite data by experiment, sample and column); KIWI_ESIZE when
 * there are too few samples for s; KIWI_ENUMERIC when SLICOT fails.
 * @param[out] model receives the identified discrete system (NULL on failure;
 * free with kiwi_lti_free)
 * @param experiments the input-output records
 * @param count number of experiments
 * @param m number of inputs
 * @param p number of outputs
 * @param ts their sampling time, s
 * @param options order, method, horizon (NULL: the defaults)
 * @param[out] singular_values receives the singular values the order was chosen
 * from (may be NULL)
 * @param capacity doubles singular_values holds
 * @param[out] report receives what was found (may be NULL; version set)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_subspace_identify(
    kiwi_lti **model, const kiwi_subspace_experiment *experiments, size_t count,
    size_t m, size_t p, double ts, const kiwi_subspace_options *options,
    double *singular_values, size_t capacity, kiwi_subspace_report *report,
    kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_SUBSPACE_H */
