/**
 * @file
 * libkiwidrive: linear time-invariant systems in state-space form.
 *
 *   continuous (ts = 0):   x'(t)     = A x(t) + B u(t),  y(t) = C x(t) + D u(t)
 *   discrete   (ts > 0):   x[k + 1]  = A x[k] + B u[k],  y[k] = C x[k] + D u[k]
 *
 * with n states, m inputs and p outputs; ts is the sampling time in s.
 * Matrices are row-major: A is n x n (entry (i, j) at A[i * n + j]), B is
 * n x m, C is p x n and D is p x m. Every state, input and output has a name
 * and a unit (defaults "x1", "u1", "y1" and ""), used in printed output.
 *
 * The Kiwi model (kiwi/model.h) is one such system; a user can build any
 * other from their own matrices, and every analysis in the library takes a
 * kiwi_lti.
 *
 * Ownership: kiwi_lti_create and kiwi_lti_copy give the caller a handle to
 * release with kiwi_lti_free(). Strings and arrays returned by accessors
 * belong to the handle and live until it is freed or the name is set again.
 *
 * Thread safety: const functions may run on one handle from several threads
 * at once; kiwi_lti_set_name needs exclusive access.
 */
#ifndef KIWI_LTI_H
#define KIWI_LTI_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** A linear time-invariant system in state-space form (opaque; kiwi_lti_create
 * / kiwi_lti_free). */
typedef struct kiwi_lti kiwi_lti;

/** Largest n, m or p accepted; keeps every size product far from overflow. */
#define KIWI_LTI_MAX_DIM 4096u

/** Longest state, input or output name or unit, bytes, NUL excluded. */
#define KIWI_LTI_MAX_NAME 63u

/** Which matrix of a system. */
typedef enum kiwi_lti_matrix {
  KIWI_LTI_A = 0, /**< n x n */
  KIWI_LTI_B = 1, /**< n x m */
  KIWI_LTI_C = 2, /**< p x n */
  KIWI_LTI_D = 3  /**< p x m */
} kiwi_lti_matrix;

/** Which signal vector a name belongs to. */
typedef enum kiwi_lti_signal {
  KIWI_LTI_STATE = 0,
  KIWI_LTI_INPUT = 1,
  KIWI_LTI_OUTPUT = 2
} kiwi_lti_signal;

/** Smallest sampling time accepted, s: below it ln(z) / ts, the damping of
 * a discrete pole, could overflow a double. */
#define KIWI_LTI_MIN_TS 1e-300

/**
 * New system with 0 <= n <= KIWI_LTI_MAX_DIM states, 1 <= m, p <=
 * KIWI_LTI_MAX_DIM and sampling time ts (s; 0 = continuous, or
 * KIWI_LTI_MIN_TS <= ts = discrete). n = 0 is a static gain y = D u: A, B
 * and C are then empty and may be NULL. Otherwise A, B and C must not be
 * NULL; D may be NULL for the zero matrix. The matrices are copied.
 * Non-finite entries are refused with KIWI_EARG and a message naming the
 * entry, e.g. "A(2,3)" (1-based).
 * @param[out] out receives the new handle, or NULL on failure
 * @param n number of states, 0 to KIWI_LTI_MAX_DIM
 * @param m number of inputs, 1 to KIWI_LTI_MAX_DIM
 * @param p number of outputs, 1 to KIWI_LTI_MAX_DIM
 * @param ts sampling time, s (0: continuous)
 * @param A n x n, row-major (copied)
 * @param B n x m, row-major (copied)
 * @param C p x n, row-major (copied)
 * @param D p x m, row-major (NULL: zero)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_create(kiwi_lti **out, size_t n, size_t m, size_t p,
                                double ts, const double *A, const double *B,
                                const double *C, const double *D,
                                kiwi_error *err);

/**
 * New system equal to `src`, names included.
 * @param[out] out receives the new handle, or NULL on failure
 * @param src the system to copy
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_copy(kiwi_lti **out, const kiwi_lti *src,
                              kiwi_error *err);

/**
 * Releases a system. NULL is a no-op.
 * @param sys the system (NULL: nothing)
 */
KIWI_EXPORT void kiwi_lti_free(kiwi_lti *sys);

/**
 * Number of states, inputs and outputs; 0 for a NULL handle.
 * @param sys the system (not modified)
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_lti_state_count(const kiwi_lti *sys);
/**
 * Number of inputs of the lti.
 * @param sys the system (not modified)
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_lti_input_count(const kiwi_lti *sys);
/**
 * Number of outputs of the lti.
 * @param sys the system (not modified)
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_lti_output_count(const kiwi_lti *sys);

/**
 * Sampling time in s: 0 for a continuous system (and a NULL handle).
 * @param sys the system (not modified)
 * @return the sampling time, s (0: continuous); 0 for NULL
 */
KIWI_EXPORT double kiwi_lti_ts(const kiwi_lti *sys);

/**
 * Rows and columns of matrix `which`; 0 for a NULL handle.
 * @param sys the system (not modified)
 * @param which which matrix: KIWI_LTI_A, _B, _C or _D
 * @return the number of rows of that matrix; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_lti_rows(const kiwi_lti *sys, kiwi_lti_matrix which);
/**
 * Columns of one of the system's matrices.
 * @param sys the system (not modified)
 * @param which which matrix: KIWI_LTI_A, _B, _C or _D
 * @return the number of columns of that matrix; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_lti_cols(const kiwi_lti *sys, kiwi_lti_matrix which);

/**
 * Read-only view of matrix `which`, row-major, owned by the handle; NULL for
 * a NULL handle or an invalid `which`.
 * @param sys the system (not modified)
 * @param which which matrix: KIWI_LTI_A, _B, _C or _D
 * @return the matrix, row-major, owned by the system; NULL for NULL or an empty
 * matrix
 */
KIWI_EXPORT const double *kiwi_lti_data(const kiwi_lti *sys,
                                        kiwi_lti_matrix which);

/**
 * Copies matrix `which` into dst, row-major. `capacity` is the number of
 * doubles dst holds; less than rows * cols gives KIWI_ESIZE; dst NULL with
 * capacity 0 returns rows * cols (a size query).
 * @param sys the system (not modified)
 * @param which which matrix: KIWI_LTI_A, _B, _C or _D
 * @param[out] dst receives the matrix, row-major
 * @param capacity doubles dst holds (rows x cols)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_get(const kiwi_lti *sys, kiwi_lti_matrix which,
                             double *dst, size_t capacity, kiwi_error *err);

/** Name and unit of signal `index` of kind `kind`; NULL when out of range.
 * Unnamed signals are "x1", "u1", "y1", ... (1-based) with unit "".
 * @param sys the system (not modified)
 * @param kind states, inputs or outputs
 * @param index which one (0-based)
 * @return the name, owned by the system; NULL for NULL or an index out of range
 */
KIWI_EXPORT const char *kiwi_lti_name(const kiwi_lti *sys, kiwi_lti_signal kind,
                                      size_t index);
/**
 * The unit of state, input or output `index` of `kind`.
 * @param sys the system (not modified)
 * @param kind states, inputs or outputs
 * @param index which one (0-based)
 * @return the unit ("" when none), owned by the system; NULL for NULL or an
 * index out of range
 */
KIWI_EXPORT const char *kiwi_lti_unit(const kiwi_lti *sys, kiwi_lti_signal kind,
                                      size_t index);

/**
 * The index of the signal of kind `kind` named `name` (exactly, as
 * kiwi_lti_name gives it) into *index: kiwi_lti_index(sys, KIWI_LTI_OUTPUT,
 * "v_xi", &k, err) gives 9 on the Kiwi model. KIWI_EARG naming the kind
 * and the name when there is none.
 * @param sys the system (not modified)
 * @param kind states, inputs or outputs
 * @param name the name looked for
 * @param[out] index receives its index (0-based)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_index(const kiwi_lti *sys, kiwi_lti_signal kind,
                               const char *name, size_t *index,
                               kiwi_error *err);

/**
 * Sets the name and unit of signal `index`. The name must be 1 to
 * KIWI_LTI_MAX_NAME printable ASCII characters without spaces, commas or
 * quotes (it becomes a CSV column header and a JSON string); the unit may be
 * empty or NULL (no unit) and may contain '*', '/', '^' and spaces.
 * @param sys the system
 * @param kind states, inputs or outputs
 * @param index which one (0-based)
 * @param name the new name (1 to KIWI_LTI_MAX_NAME bytes)
 * @param unit its unit, as written in files (NULL or "": none)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_set_name(kiwi_lti *sys, kiwi_lti_signal kind,
                                  size_t index, const char *name,
                                  const char *unit, kiwi_error *err);

/* ---- reading a system from JSON ---------------------------------------- */

/** Largest system file accepted, bytes. */
#define KIWI_LTI_MAX_JSON_SIZE (64u * 1024u * 1024u)

/**
 * New system from JSON text: an object with "A", "B", "C" (arrays of rows
 * of numbers), optionally "D" (absent: zero) and "ts" (s; absent or 0:
 * continuous), and optionally "states", "inputs", "outputs" and
 * "state_units", "input_units", "output_units" (arrays of strings). Other
 * members are ignored, so the output of `kiwi model --format json` reads
 * back. `source` names the text in messages ("sys.json:3: \"B\": row 2 has 4
 * entries, row 1 has 3"); NULL gives "<memory>". Malformed JSON, ragged
 * rows, mismatched sizes, non-numbers and duplicate members give
 * KIWI_EPARSE.
 * @param[out] out receives the new handle, or NULL on failure
 * @param text the text (need not be NUL-terminated)
 * @param length bytes of text
 * @param source the name shown in messages (a file name; NULL: "<text>")
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_parse_json(kiwi_lti **out, const char *text,
                                    size_t length, const char *source,
                                    kiwi_error *err);

/**
 * The same from the file at `path` (at most KIWI_LTI_MAX_JSON_SIZE bytes).
 * @param[out] out receives the new handle, or NULL on failure
 * @param path the file to read
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_load_json(kiwi_lti **out, const char *path,
                                   kiwi_error *err);

/**
 * The system as JSON text, the document kiwi_lti_parse_json reads back (the
 * same as `kiwi model --format json` prints): "A", "B", "C", "D" as arrays
 * of rows, "ts", the names and the units; numbers as %.17g, which read back
 * to the same doubles. text receives the document and a terminating NUL;
 * capacity counts bytes; *length (may be NULL) the bytes written without
 * the NUL. text NULL with capacity 0 returns the capacity needed, NUL
 * included (a size query); a smaller buffer gives KIWI_ESIZE with the
 * need, and what fits, terminated.
 * @param sys the system (not modified)
 * @param[out] text receives the document and a NUL (NULL with 0: a size query)
 * @param capacity bytes text holds
 * @param[out] length receives the bytes written without the NUL (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_lti_write_json(const kiwi_lti *sys, char *text,
                                    size_t capacity, size_t *length,
                                    kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_LTI_H */
