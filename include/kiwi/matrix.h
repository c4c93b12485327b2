/**
 * @file
 * libkiwidrive: dense matrix helpers that the rest of the API uses and
 * that stand on their own: the matrix exponential, and one matrix read
 * from a JSON file (the weights files of the design commands). Matrices
 * are row-major doubles, sized by the caller.
 */
#ifndef KIWI_MATRIX_H
#define KIWI_MATRIX_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/**
 * exp(A t) for a row-major n x n matrix A (1 <= n <= KIWI_LTI_MAX_DIM),
 * into E (n x n, may be A itself). Scaling and squaring with Pade
 * approximants of degree 3 to 13 (Higham 2005).
 * @param A the n x n matrix, row-major
 * @param n size, 1 to KIWI_LTI_MAX_DIM
 * @param t the time the exponential is taken at, s
 * @param[out] E receives exp(A t), n x n (may be A itself)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_matrix_expm(const double *A, size_t n, double t, double *E,
                                 kiwi_error *err);

/**
 * One matrix from a JSON file: the member `key` of the file's object, an
 * array of `rows` rows of `cols` numbers (a weights file's "Q", say), into
 * out (capacity doubles, row-major). *found (may be NULL) says whether the
 * member is there; without `found` a missing member is KIWI_EPARSE. A
 * wrong shape is KIWI_EPARSE naming the file, line and sizes.
 * @param path the file to read
 * @param key the member of the file's object
 * @param rows rows expected
 * @param cols columns expected
 * @param[out] out receives the matrix, row-major
 * @param capacity doubles out holds (rows cols)
 * @param[out] found receives whether the member is there (NULL: a missing one
 * is an error)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_matrix_load_json(const char *path, const char *key,
                                      size_t rows, size_t cols, double *out,
                                      size_t capacity, int *found,
                                      kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_MATRIX_H */
