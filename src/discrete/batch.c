/*
 * The batched stepper (kiwi_batch of kiwi/stepper.h): many copies of one
 * discrete system, structure of arrays, stepped in register tiles.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/clones.h"
#include "base/error.h"
#include "discrete/step_kernel.h"
#include "discrete/step_plan.h"
#include "kiwi/batch.h"
#include "kiwi/stepper.h"

/*
 * The batch steps its copies in tiles of 16 (then of 8 and 4, then one
 * by one): a tile's inputs w = [x; u] are copied once into `tile`, so the
 * new state can be written over the old one in place, and every row of R
 * is summed in registers over its nonzero entries, in compressed-row
 * order. Each copy's sums run in that same order whatever the tile, so a
 * copy's result does not depend on where it sits in the batch.
 */
enum { KIWI__TILE = 16 }; /* copies in the widest tile */

struct kiwi_batch {
  kiwi__plan plan;
  size_t copies;
  double *x;    /* n x copies: the state, at a fixed place */
  double *tile; /* (n + m) x KIWI__TILE: the tile's w, copy by copy */
};

int kiwi_batch_create(kiwi_batch **out, const kiwi_lti *sys, size_t copies,
                      kiwi_error *err) {
  const char *who = "kiwi_batch_create";
  KIWI__BEGIN_CREATE(out, who, err);
  if (copies == 0 || copies > ((size_t)1 << 30)) {
    return kiwi__fail(err, KIWI_EARG, "%s: copies = %zu: need 1 to 2^30", who,
                      copies);
  }
  kiwi_batch *b = calloc(1, sizeof *b);
  if (b == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate a batch", who);
  }
  int status = kiwi__plan_create(&b->plan, sys, who, err);
  if (status == KIWI_OK) {
    size_t n = b->plan.n, m = b->plan.m;
    b->x = calloc(n * copies + KIWI__TILE * (n + m) + 1, sizeof(double));
    if (b->x == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM,
                          "%s: cannot allocate the states of %zu copies", who,
                          copies);
    } else {
      b->tile = b->x + n * copies;
      b->copies = copies;
    }
  }
  if (status != KIWI_OK) {
    kiwi_batch_free(b);
    return status;
  }
  *out = b;
  return KIWI_OK;
}

void kiwi_batch_free(kiwi_batch *b) {
  if (b != NULL) {
    kiwi__plan_free(&b->plan);
    free(b->x);
    free(b);
  }
}

void kiwi_batch_reset(kiwi_batch *b) {
  if (b != NULL) {
    memset(b->x, 0, b->plan.n * b->copies * sizeof(double));
  }
}

/* The output row of R's row r (r >= n), or NULL when y is NULL. */
static inline double *kiwi__batch_row(const kiwi__plan *pl, double *y,
                                      size_t copies, size_t r) {
  return y != NULL ? y + pl->row_out[r - pl->n] * copies : NULL;
}

#if KIWI__VECTOR
/* Copies c0 .. c0 + lanes, lanes = 16, 8 or 4: a constant of each inlined
 * copy, so the lanes / 4 sums of a row live in registers. */
KIWI__KERNEL void kiwi__batch_tile(kiwi_batch *b, const double *u, double *y,
                                   size_t c0, size_t lanes) {
  const kiwi__plan *pl = &b->plan;
  size_t n = pl->n, copies = b->copies, w = n + pl->m;
  double *restrict tile = b->tile;
  for (size_t j = 0; j < w; ++j) {
    const double *from = j < n ? b->x + j * copies : u + (j - n) * copies;
    memcpy(tile + KIWI__TILE * j, from + c0, lanes * sizeof(double));
  }
  if (y != NULL) {
    for (size_t k = 0; k < pl->copy_count; ++k) {
      memcpy(y + pl->copy_out[k] * copies + c0,
             tile + KIWI__TILE * pl->copy_state[k], lanes * sizeof(double));
    }
  }
  const size_t *restrict start = pl->csr_start, *restrict col = pl->csr_col;
  const double *restrict value = pl->csr_value;
  for (size_t r = 0; r < pl->rows; ++r) {
    double *to = r < n ? b->x + r * copies : kiwi__batch_row(pl, y, copies, r);
    if (to == NULL) {
      break; /* the rows after the states are outputs */
    }
    /* four named sums, not an array: an array indexed in a loop is kept
     * on the stack, and every store of it would be a store forward */
    kiwi__v4 s0 = {0.0, 0.0, 0.0, 0.0}, s1 = s0, s2 = s0, s3 = s0;
    for (size_t e = start[r]; e < start[r + 1]; ++e) {
      const double *in = tile + KIWI__TILE * col[e];
      double v = value[e];
      kiwi__v4 a;
      memcpy(&a, in, sizeof a);
      s0 += v * a;
      if (lanes >= 8) {
        memcpy(&a, in + 4, sizeof a);
        s1 += v * a;
      }
      if (lanes == 16) {
        memcpy(&a, in + 8, sizeof a);
        s2 += v * a;
        memcpy(&a, in + 12, sizeof a);
        s3 += v * a;
      }
    }
    memcpy(to + c0, &s0, sizeof s0);
    if (lanes >= 8) {
      memcpy(to + c0 + 4, &s1, sizeof s1);
    }
    if (lanes == 16) {
      memcpy(to + c0 + 8, &s2, sizeof s2);
      memcpy(to + c0 + 12, &s3, sizeof s3);
    }
  }
}
#endif

/* Copy c alone, with the sums in the order of the tiles. */
static void kiwi__batch_one(kiwi_batch *b, const double *u, double *y,
                            size_t c) {
  const kiwi__plan *pl = &b->plan;
  size_t n = pl->n, copies = b->copies, w = n + pl->m;
  double *tile = b->tile;
  for (size_t j = 0; j < w; ++j) {
    tile[j] = j < n ? b->x[j * copies + c] : u[(j - n) * copies + c];
  }
  for (size_t k = 0; y != NULL && k < pl->copy_count; ++k) {
    y[pl->copy_out[k] * copies + c] = tile[pl->copy_state[k]];
  }
  for (size_t r = 0; r < pl->rows; ++r) {
    double *to = r < n ? b->x + r * copies : kiwi__batch_row(pl, y, copies, r);
    if (to == NULL) {
      break;
    }
    double sum = 0.0;
    for (size_t e = pl->csr_start[r]; e < pl->csr_start[r + 1]; ++e) {
      sum += pl->csr_value[e] * tile[pl->csr_col[e]];
    }
    to[c] = sum;
  }
}

KIWI__CLONES_WIDE
static void kiwi_batch_step_cloned(kiwi_batch *b, const double *u, double *y) {
  size_t copies = b->copies, c = 0;
#if KIWI__VECTOR
  for (; c + 16 <= copies; c += 16) {
    kiwi__batch_tile(b, u, y, c, 16);
  }
  if (c + 8 <= copies) {
    kiwi__batch_tile(b, u, y, c, 8);
    c += 8;
  }
  if (c + 4 <= copies) {
    kiwi__batch_tile(b, u, y, c, 4);
    c += 4;
  }
#endif
  for (; c < copies; ++c) {
    kiwi__batch_one(b, u, y, c);
  }
}

/* The clones' dispatcher stays local: GCC exports the resolver of a
 * non-static cloned function whatever its visibility. */
void kiwi_batch_step(kiwi_batch *b, const double *u, double *y) {
  kiwi_batch_step_cloned(b, u, y);
}

double *kiwi_batch_states(kiwi_batch *b) { return b != NULL ? b->x : NULL; }
size_t kiwi_batch_copy_count(const kiwi_batch *b) {
  return b != NULL ? b->copies : 0;
}

/* The copy index and the state buffer's capacity, checked. */
static int kiwi__batch_copy(const kiwi_batch *b, size_t copy, const void *x,
                            size_t capacity, const char *who, kiwi_error *err) {
  if (b == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: batch is NULL", who);
  }
  if (copy >= b->copies) {
    return kiwi__fail(err, KIWI_EARG, "%s: copy %zu of %zu", who, copy,
                      b->copies);
  }
  return kiwi__check_buffer(x, capacity, b->plan.n, "x", "doubles", who, err);
}

int kiwi_batch_get_state(const kiwi_batch *b, size_t copy, double *x,
                         size_t capacity, kiwi_error *err) {
  if (b != NULL && copy < b->copies && KIWI__IS_SIZE_QUERY(x, capacity)) {
    return kiwi__size_answer(b->plan.n, 0, "kiwi_batch_get_state", err);
  }
  int status =
      kiwi__batch_copy(b, copy, x, capacity, "kiwi_batch_get_state", err);
  for (size_t i = 0; status == KIWI_OK && i < b->plan.n; ++i) {
    x[i] = b->x[i * b->copies + copy];
  }
  return status;
}

int kiwi_batch_set_state(kiwi_batch *b, size_t copy, const double *x,
                         size_t count, kiwi_error *err) {
  int status = kiwi__batch_copy(b, copy, x, count, "kiwi_batch_set_state", err);
  for (size_t i = 0; status == KIWI_OK && i < b->plan.n; ++i) {
    if (!isfinite(x[i])) {
      return kiwi__fail(err, KIWI_EARG,
                        "kiwi_batch_set_state: x[%zu] is not finite", i);
    }
  }
  for (size_t i = 0; status == KIWI_OK && i < b->plan.n; ++i) {
    b->x[i * b->copies + copy] = x[i];
  }
  return status;
}
