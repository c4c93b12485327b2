/*
 * The real-time stepper (see kiwi/stepper.h). The step plan is made at
 * creation; a step only reads it.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/clones.h"
#include "base/error.h"
#include "discrete/step_kernel.h"
#include "discrete/step_plan.h"
#include "kiwi/stepper.h"

struct kiwi_stepper {
  kiwi__plan plan;
  double *x; /* ld: the state in the first n, then room for the computed
                outputs, so that a step writes R w straight into it */
  double *w; /* dense_count: the entries of w = [x; u] a step reads,
                saved before the step rewrites x */
};

int kiwi_stepper_create(kiwi_stepper **out, const kiwi_lti *sys,
                        kiwi_error *err) {
  const char *who = "kiwi_stepper_create";
  KIWI__BEGIN_CREATE(out, who, err);
  kiwi_stepper *st = calloc(1, sizeof *st);
  if (st == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate a stepper", who);
  }
  int status = kiwi__plan_create(&st->plan, sys, who, err);
  if (status == KIWI_OK) {
    /* x (ld), w (dense_count), then the two buffers of kiwi_stepper_run's
     * Kiwi loop (16 each) */
    st->x = calloc(st->plan.ld + st->plan.dense_count + 32 + 1, sizeof(double));
    if (st->x == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate a state", who);
    }
  }
  if (status != KIWI_OK) {
    kiwi_stepper_free(st);
    return status;
  }
  st->w = st->x + st->plan.ld;
  *out = st;
  return KIWI_OK;
}

void kiwi_stepper_free(kiwi_stepper *st) {
  if (st != NULL) {
    kiwi__plan_free(&st->plan);
    free(st->x);
    free(st);
  }
}

void kiwi_stepper_reset(kiwi_stepper *st, const double *x0) {
  for (size_t i = 0; st != NULL && i < st->plan.n; ++i) {
    st->x[i] = x0 != NULL ? x0[i] : 0.0;
  }
}

/* One step: the body of kiwi_stepper_step, inlined into it and into
 * kiwi_stepper_run's loop (which then keeps the plan in registers). The
 * sizes come as arguments: kiwi__step passes the plan's, or for the Kiwi
 * model's plan its sizes as constants, so that its copies and columns
 * unroll. */
KIWI__KERNEL void kiwi__step_sized(kiwi_stepper *st, const double *u, double *y,
                                   size_t n, size_t m, size_t count, size_t ld,
                                   size_t copies, size_t rows) {
  const kiwi__plan *pl = &st->plan;
  double *restrict x = st->x;
  double *restrict gathered = st->w;
  const size_t *restrict col = pl->dense_col;
  /* everything the step reads of the old state, first */
  if (pl->columns_all) { /* w = [x; u] as it stands (the Kiwi model) */
    kiwi__copy(gathered, x, n);
    kiwi__copy(gathered + n, u, m);
  } else {
    for (size_t c = 0; c < pl->dense_states; ++c) { /* columns are sorted */
      gathered[c] = x[col[c]];
    }
    for (size_t c = pl->dense_states; c < count; ++c) {
      gathered[c] = u[col[c] - n];
    }
  }
  if (y != NULL) {
    if (pl->copies_leading) { /* the Kiwi model: y starts with x */
      kiwi__copy(y, x, copies);
    } else {
      for (size_t k = 0; k < copies; ++k) {
        y[pl->copy_out[k]] = x[pl->copy_state[k]];
      }
    }
  }
  /* then R w, straight into the state (and the outputs after it) */
  kiwi__columns_all(pl->dense, ld, gathered, count, x);
  if (y != NULL) {
    if (pl->rows_contiguous && rows > n) {
      kiwi__copy(y + pl->row_out[0], x + n, rows - n);
    } else {
      for (size_t k = n; k < rows; ++k) {
        y[pl->row_out[k - n]] = x[k];
      }
    }
  }
}

/* Whether the plan is the Kiwi model's: 9 states, 3 inputs, every column
 * dense, the 9 copied outputs first, 3 computed ones after. */
static inline int kiwi__plan_is_kiwi(const kiwi__plan *pl) {
  return pl->n == 9 && pl->m == 3 && pl->dense_count == 12 && pl->ld == 12 &&
         pl->copy_count == 9 && pl->rows == 12 && pl->columns_all &&
         pl->copies_leading && pl->rows_contiguous;
}

KIWI__KERNEL void kiwi__step(kiwi_stepper *st, const double *u, double *y) {
  const kiwi__plan *pl = &st->plan;
  if (kiwi__plan_is_kiwi(pl)) {
    kiwi__step_sized(st, u, y, 9, 3, 12, 12, 9, 12);
  } else {
    kiwi__step_sized(st, u, y, pl->n, pl->m, pl->dense_count, pl->ld,
                     pl->copy_count, pl->rows);
  }
}

void kiwi_stepper_output(const kiwi_stepper *st, const double *u, double *y) {
  const kiwi__plan *pl = &st->plan;
  const double *x = st->x;
  for (size_t k = 0; k < pl->copy_count; ++k) {
    y[pl->copy_out[k]] = x[pl->copy_state[k]];
  }
  /* the output rows of R against w = [x; u], row by row: a read, so the
   * scratch w of the step is not touched */
  for (size_t r = pl->n; r < pl->rows; ++r) {
    double sum = 0.0;
    for (size_t c = 0; c < pl->dense_count; ++c) {
      size_t at = pl->dense_col[c];
      double w = at < pl->n ? x[at] : (u != NULL ? u[at - pl->n] : 0.0);
      sum += pl->dense[c * pl->ld + r] * w;
    }
    y[pl->row_out[r - pl->n]] = sum;
  }
}

KIWI__CLONES
void kiwi_stepper_step(kiwi_stepper *st, const double *u, double *y) {
  kiwi__step(st, u, y);
}

KIWI__CLONES
static void kiwi_stepper_run_cloned(kiwi_stepper *st, const double *u,
                                    double *y, size_t steps) {
  const kiwi__plan *pl = &st->plan;
  size_t m = pl->m, p = pl->p;
  if (kiwi__plan_is_kiwi(pl) && steps > 0) { /* the test once, not per step */
    /* Two buffers take turns as w = [x; u] and z = [x'; the 3 computed
     * outputs]: the kernel reads the state where the last step wrote it,
     * with no copy between (a store and a load fewer on the chain that
     * bounds the step), and u goes where z's outputs were. The same sums
     * as kiwi_stepper_step, so the same bits; the state is copied to its
     * fixed place at the end. */
    double *a = st->w + pl->dense_count, *b = a + 16;
    kiwi__copy(a, st->x, 9);
    for (size_t k = 0; k < steps; ++k) {
      const double *uk = u + k * 3;
      a[9] = uk[0];
      a[10] = uk[1];
      a[11] = uk[2];
      kiwi__columns(pl->dense, 12, a, 12, b, 3);
      if (y != NULL) {
        double *yk = y + k * 12;
        kiwi__copy(yk, a, 9);
        yk[9] = b[9];
        yk[10] = b[10];
        yk[11] = b[11];
      }
      double *t = a;
      a = b;
      b = t;
    }
    kiwi__copy(st->x, a, 12); /* the state, then the last computed outputs */
    return;
  }
  for (size_t k = 0; k < steps; ++k) {
    kiwi__step(st, u + k * m, y != NULL ? y + k * p : NULL);
  }
}

/* The clones' dispatcher stays local: GCC exports the resolver of a
 * non-static cloned function whatever its visibility. */
void kiwi_stepper_run(kiwi_stepper *st, const double *u, double *y,
                      size_t steps) {
  kiwi_stepper_run_cloned(st, u, y, steps);
}

const double *kiwi_stepper_state(const kiwi_stepper *st) {
  return st != NULL ? st->x : NULL;
}
size_t kiwi_stepper_state_count(const kiwi_stepper *st) {
  return st != NULL ? st->plan.n : 0;
}
size_t kiwi_stepper_input_count(const kiwi_stepper *st) {
  return st != NULL ? st->plan.m : 0;
}
size_t kiwi_stepper_output_count(const kiwi_stepper *st) {
  return st != NULL ? st->plan.p : 0;
}
