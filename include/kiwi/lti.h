/*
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

typedef struct kiwi_lti kiwi_lti;

/* Largest n, m or p accepted; keeps every size product far from overflow. */
#define KIWI_LTI_MAX_DIM 4096u

/* Longest state, input or output name or unit, bytes, NUL excluded. */
#define KIWI_LTI_MAX_NAME 63u

/* Which matrix of a system. */
typedef enum kiwi_lti_matrix {
  KIWI_LTI_A = 0, /* n x n */
  KIWI_LTI_B = 1, /* n x m */
  KIWI_LTI_C = 2, /* p x n */
  KIWI_LTI_D = 3  /* p x m */
} kiwi_lti_matrix;

/* Which signal vector a name belongs to. */
typedef enum kiwi_lti_signal {
  KIWI_LTI_STATE = 0,
  KIWI_LTI_INPUT = 1,
  KIWI_LTI_OUTPUT = 2
} kiwi_lti_signal;

/* Smallest sampling time accepted, s: below it ln(z) / ts, the damping of
 * a discrete pole, could overflow a double. */
#define KIWI_LTI_MIN_TS 1e-300

/*
 * New system with 0 <= n <= KIWI_LTI_MAX_DIM states, 1 <= m, p <=
 * KIWI_LTI_MAX_DIM and sampling time ts (s; 0 = continuous, or
 * KIWI_LTI_MIN_TS <= ts = discrete). n = 0 is a static gain y = D u: A, B
 * and C are then empty and may be NULL. Otherwise A, B and C must not be
 * NULL; D may be NULL for the zero matrix. The matrices are copied.
 * Non-finite entries are refused with KIWI_EARG and a message naming the
 * entry, e.g. "A(2,3)" (1-based).
 */
KIWI_EXPORT int kiwi_lti_create(kiwi_lti **out, size_t n, size_t m, size_t p,
                                double ts, const double *A, const double *B,
                                const double *C, const double *D,
                                kiwi_error *err);

/* New system equal to `src`, names included. */
KIWI_EXPORT int kiwi_lti_copy(kiwi_lti **out, const kiwi_lti *src,
                              kiwi_error *err);

/* Releases a system. NULL is a no-op. */
KIWI_EXPORT void kiwi_lti_free(kiwi_lti *sys);

/* Number of states, inputs and outputs; 0 for a NULL handle. */
KIWI_EXPORT size_t kiwi_lti_state_count(const kiwi_lti *sys);
KIWI_EXPORT size_t kiwi_lti_input_count(const kiwi_lti *sys);
KIWI_EXPORT size_t kiwi_lti_output_count(const kiwi_lti *sys);

/* Sampling time in s: 0 for a continuous system (and a NULL handle). */
KIWI_EXPORT double kiwi_lti_ts(const kiwi_lti *sys);

/* Rows and columns of matrix `which`; 0 for a NULL handle. */
KIWI_EXPORT size_t kiwi_lti_rows(const kiwi_lti *sys, kiwi_lti_matrix which);
KIWI_EXPORT size_t kiwi_lti_cols(const kiwi_lti *sys, kiwi_lti_matrix which);

/*
 * Read-only view of matrix `which`, row-major, owned by the handle; NULL for
 * a NULL handle or an invalid `which`.
 */
KIWI_EXPORT const double *kiwi_lti_data(const kiwi_lti *sys,
                                        kiwi_lti_matrix which);

/*
 * Copies matrix `which` into dst, row-major. `capacity` is the number of
 * doubles dst holds; less than rows * cols gives KIWI_ESIZE; dst NULL with
 * capacity 0 returns rows * cols (a size query).
 */
KIWI_EXPORT int kiwi_lti_get(const kiwi_lti *sys, kiwi_lti_matrix which,
                             double *dst, size_t capacity, kiwi_error *err);

/* Name and unit of signal `index` of kind `kind`; NULL when out of range.
 * Unnamed signals are "x1", "u1", "y1", ... (1-based) with unit "". */
KIWI_EXPORT const char *kiwi_lti_name(const kiwi_lti *sys, kiwi_lti_signal kind,
                                      size_t index);
KIWI_EXPORT const char *kiwi_lti_unit(const kiwi_lti *sys, kiwi_lti_signal kind,
                                      size_t index);

/*
 * The index of the signal of kind `kind` named `name` (exactly, as
 * kiwi_lti_name gives it) into *index: kiwi_lti_index(sys, KIWI_LTI_OUTPUT,
 * "v_xi", &k, err) gives 9 on the Kiwi model. KIWI_EARG naming the kind
 * and the name when there is none.
 */
KIWI_EXPORT int kiwi_lti_index(const kiwi_lti *sys, kiwi_lti_signal kind,
                               const char *name, size_t *index,
                               kiwi_error *err);

/*
 * Sets the name and unit of signal `index`. The name must be 1 to
 * KIWI_LTI_MAX_NAME printable ASCII characters without spaces, commas or
 * quotes (it becomes a CSV column header and a JSON string); the unit may be
 * empty or NULL (no unit) and may contain '*', '/', '^' and spaces.
 */
KIWI_EXPORT int kiwi_lti_set_name(kiwi_lti *sys, kiwi_lti_signal kind,
                                  size_t index, const char *name,
                                  const char *unit, kiwi_error *err);

/* ---- reading a system from JSON ---------------------------------------- */

/* Largest system file accepted, bytes. */
#define KIWI_LTI_MAX_JSON_SIZE (64u * 1024u * 1024u)

/*
 * New system from JSON text: an object with "A", "B", "C" (arrays of rows
 * of numbers), optionally "D" (absent: zero) and "ts" (s; absent or 0:
 * continuous), and optionally "states", "inputs", "outputs" and
 * "state_units", "input_units", "output_units" (arrays of strings). Other
 * members are ignored, so the output of `kiwi model --format json` reads
 * back. `source` names the text in messages ("sys.json:3: \"B\": row 2 has 4
 * entries, row 1 has 3"); NULL gives "<memory>". Malformed JSON, ragged
 * rows, mismatched sizes, non-numbers and duplicate members give
 * KIWI_EPARSE.
 */
KIWI_EXPORT int kiwi_lti_parse_json(kiwi_lti **out, const char *text,
                                    size_t length, const char *source,
                                    kiwi_error *err);

/* The same from the file at `path` (at most KIWI_LTI_MAX_JSON_SIZE bytes). */
KIWI_EXPORT int kiwi_lti_load_json(kiwi_lti **out, const char *path,
                                   kiwi_error *err);

/*
 * The system as JSON text, the document kiwi_lti_parse_json reads back (the
 * same as `kiwi model --format json` prints): "A", "B", "C", "D" as arrays
 * of rows, "ts", the names and the units; numbers as %.17g, which read back
 * to the same doubles. text receives the document and a terminating NUL;
 * capacity counts bytes; *length (may be NULL) the bytes written without
 * the NUL. text NULL with capacity 0 returns the capacity needed, NUL
 * included (a size query); a smaller buffer gives KIWI_ESIZE with the
 * need, and what fits, terminated.
 */
KIWI_EXPORT int kiwi_lti_write_json(const kiwi_lti *sys, char *text,
                                    size_t capacity, size_t *length,
                                    kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_LTI_H */
