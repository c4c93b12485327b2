/*
 * The step plan (see step_plan.h). Exact zeros and ones are structural
 * here: they come from the model's construction (nine outputs are states,
 * the wheel angles never feed back), so comparing with == is the point.
 */
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "discrete/step_plan.h"

/* entry (row r, column j) of R: rows < n from [A B], the others from [C D] */
static double kiwi__r_entry(const kiwi_lti *sys, const size_t *row_out,
                            size_t r, size_t j) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  if (r < n) {
    return j < n ? kiwi_lti_data(sys, KIWI_LTI_A)[r * n + j]
                 : kiwi_lti_data(sys, KIWI_LTI_B)[r * m + j - n];
  }
  size_t o = row_out[r - n];
  return j < n ? kiwi_lti_data(sys, KIWI_LTI_C)[o * n + j]
               : kiwi_lti_data(sys, KIWI_LTI_D)[o * m + j - n];
}

/* the state an output row copies, or n when it does more */
static size_t kiwi__copied_state(const kiwi_lti *sys, size_t o) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys);
  const double *C = kiwi_lti_data(sys, KIWI_LTI_C) + o * n;
  const double *D = kiwi_lti_data(sys, KIWI_LTI_D) + o * m;
  size_t found = n, nonzero = 0;
  for (size_t j = 0; j < n; ++j) {
    if (C[j] != 0.0) {
      ++nonzero;
      found = C[j] == 1.0 ? j : n;
    }
  }
  for (size_t j = 0; j < m; ++j) {
    nonzero += D[j] != 0.0;
  }
  return nonzero == 1 ? found : n;
}

/* What the step needs of [A B; C D]: which outputs merely copy a state,
 * which columns are not all zero, and the layout flags the kernels test. */
static void kiwi__plan_shape(kiwi__plan *plan, const kiwi_lti *sys) {
  size_t n = plan->n, p = plan->p, w = plan->n + plan->m;
  size_t kept = 0;
  for (size_t o = 0; o < p; ++o) {
    size_t state = kiwi__copied_state(sys, o);
    if (state < n) {
      plan->copy_out[plan->copy_count] = o;
      plan->copy_state[plan->copy_count++] = state;
    } else {
      plan->row_out[kept++] = o;
    }
  }
  plan->rows = n + kept;
  plan->ld = (plan->rows + 3) / 4 * 4;
  for (size_t j = 0; j < w; ++j) {
    int nonzero = 0;
    for (size_t r = 0; r < plan->rows && !nonzero; ++r) {
      nonzero = kiwi__r_entry(sys, plan->row_out, r, j) != 0.0;
    }
    if (!nonzero) {
      continue;
    }
    plan->dense_col[plan->dense_count++] = j;
    plan->dense_states += j < n;
  }
  plan->columns_all = plan->dense_count == w;
  plan->rows_contiguous = 1;
  for (size_t k = 0; k + n < plan->rows; ++k) {
    plan->rows_contiguous &= plan->row_out[k] == plan->row_out[0] + k;
  }
  plan->copies_leading = 1;
  for (size_t k = 0; k < plan->copy_count; ++k) {
    plan->copies_leading &= plan->copy_out[k] == k && plan->copy_state[k] == k;
  }
}

/* The kept rows' entries, as a dense column-major block (ld rows, the
 * padding zero) and as CSR. */
static void kiwi__plan_fill(kiwi__plan *plan, const kiwi_lti *sys) {
  size_t w = plan->n + plan->m;
  for (size_t c = 0; c < plan->dense_count; ++c) {
    for (size_t r = 0; r < plan->ld; ++r) {
      plan->dense[c * plan->ld + r] =
          r < plan->rows
              ? kiwi__r_entry(sys, plan->row_out, r, plan->dense_col[c])
              : 0.0;
    }
  }
  size_t at = 0;
  for (size_t r = 0; r < plan->rows; ++r) {
    plan->csr_start[r] = at;
    for (size_t j = 0; j < w; ++j) {
      double v = kiwi__r_entry(sys, plan->row_out, r, j);
      if (v != 0.0) {
        plan->csr_col[at] = j;
        plan->csr_value[at++] = v;
      }
    }
  }
  plan->csr_start[plan->rows] = at;
}

int kiwi__plan_create(kiwi__plan *plan, const kiwi_lti *sys, const char *who,
                      kiwi_error *err) {
  memset(plan, 0, sizeof *plan);
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  if (kiwi_lti_ts(sys) <= 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is continuous (ts = 0): discretise it "
                      "first (kiwi_lti_c2d)",
                      who);
  }
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys), w = n + m;
  size_t ld = (n + p + 3) / 4 * 4;
  /* one block: size_t arrays first, then doubles */
  size_t indices = w + 2 * p + p + (n + p + 1) + (n + p) * w;
  size_t doubles = ld * w + (n + p) * w + w; /* + the gathered w of a step */
  plan->block = malloc(indices * sizeof(size_t) + doubles * sizeof(double));
  if (plan->block == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate the step plan",
                      who);
  }
  size_t *s = plan->block;
  plan->dense_col = s;
  plan->copy_out = s + w;
  plan->copy_state = plan->copy_out + p;
  plan->row_out = plan->copy_state + p;
  plan->csr_start = plan->row_out + p;
  plan->csr_col = plan->csr_start + n + p + 1;
  plan->dense = (double *)(plan->csr_col + (n + p) * w);
  plan->csr_value = plan->dense + ld * w;
  plan->n = n;
  plan->m = m;
  plan->p = p;
  kiwi__plan_shape(plan, sys);
  kiwi__plan_fill(plan, sys);
  return KIWI_OK;
}

void kiwi__plan_free(kiwi__plan *plan) {
  free(plan->block);
  plan->block = NULL;
}
