/*
 * Private: what a discrete step needs of [A B; C D], worked out once.
 */
#ifndef KIWI_SRC_STEP_PLAN_H
#define KIWI_SRC_STEP_PLAN_H

#include <stddef.h>

#include "kiwi/lti.h"
#include "kiwi/status.h"

/*
 * The step z = R w with w = [x; u]: R stacks the n state rows [A B] and
 * the output rows [C D] that do more than copy one state. Output rows that
 * copy a state are `copies`; the columns of R that are exactly zero are
 * skipped, the others stored column by column with the rows padded to a
 * multiple of 4 for SIMD. (Unit columns, such as the Kiwi wheel angles',
 * are not special-cased: saving and adding one costs more instructions
 * than a dense column.) The same rows are also kept as compressed rows
 * (CSR) for the batched step.
 */
typedef struct kiwi__plan {
  size_t n, m, p;
  size_t rows; /* n + outputs that are not copies */
  size_t ld;   /* rows rounded up to a multiple of 4 */
  size_t dense_count, copy_count;
  size_t dense_states; /* the first dense columns that read x (the rest u) */
  int copies_leading;  /* copies are y[k] = x[k], k < copy_count */
  int rows_contiguous; /* row_out[k] = row_out[0] + k: one block of y */
  int columns_all;     /* no column skipped: dense_col[c] = c */
  size_t *dense_col;   /* column of w of each dense column */
  double *dense;       /* ld x dense_count, column-major, zero padded:
                          entry (r, c) at c * ld + r */
  size_t *copy_out, *copy_state; /* y[copy_out] = x[copy_state] */
  size_t *row_out;               /* output index of row n + k of R */
  size_t *csr_start; /* rows + 1 offsets into csr_col and csr_value */
  size_t *csr_col;
  double *csr_value;
  void *block;
} kiwi__plan;

int kiwi__plan_create(kiwi__plan *plan, const kiwi_lti *sys, const char *who,
                      kiwi_error *err);
void kiwi__plan_free(kiwi__plan *plan);

/* z[g] = R w[g] for g < ins (z[g] not overlapping w[g]; ld values each:
 * the new states, then the computed outputs): three at once, side by side,
 * when ld is 12 (the Kiwi model), else one by one with the real-time
 * step's kernel. The sums of the three at once run in another order than
 * the step's: the results agree with it to rounding. */
void kiwi__plan_apply_multi(const kiwi__plan *pl, const double *const *w,
                            double *const *z, size_t ins);

#endif /* KIWI_SRC_STEP_PLAN_H */
