/*
 * The real-time stepper and the batched one (see kiwi/stepper.h). The step
 * plan is made at creation; a step only reads it.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/stepper.h"
#include "discrete/step_plan.h"
#include "base/clones.h"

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
    st->x = calloc(st->plan.ld + st->plan.dense_count + 1, sizeof(double));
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

/* Four doubles, one row block: GCC and Clang lower the arithmetic to two
 * SSE2 or one AVX instruction. */
#if defined(__GNUC__)
typedef double kiwi__v4 __attribute__((vector_size(32)));
#define KIWI__VECTOR 1
#endif

/* the step gets an AVX2 clone (clones.h) */

/*
 * z = R w, column by column: each w entry is broadcast once and its column
 * added into the row blocks. With at most four blocks (16 rows: every Kiwi
 * model) the block count is a constant of the inlined kernel, so all the
 * sums stay in vector registers.
 */
static inline void kiwi__columns(const double *restrict dense, size_t ld,
                                 const double *restrict w, size_t count,
                                 double *restrict z, size_t blocks) {
#if KIWI__VECTOR
  /* even and odd columns into separate sums: two dependency chains of
   * half the length, which is what bounds a step this small */
  kiwi__v4 even[4], odd[4];
  for (size_t b = 0; b < 4; ++b) {
    even[b] = (kiwi__v4){0.0, 0.0, 0.0, 0.0};
    odd[b] = even[b];
  }
  size_t c = 0;
  for (; c + 1 < count; c += 2) {
    const double *first = dense + c * ld, *second = first + ld;
    for (size_t b = 0; b < blocks; ++b) {
      kiwi__v4 p0, p1;
      memcpy(&p0, first + 4 * b, sizeof p0);
      memcpy(&p1, second + 4 * b, sizeof p1);
      even[b] += p0 * w[c];
      odd[b] += p1 * w[c + 1];
    }
  }
  if (c < count) {
    const double *last = dense + c * ld;
    for (size_t b = 0; b < blocks; ++b) {
      kiwi__v4 p0;
      memcpy(&p0, last + 4 * b, sizeof p0);
      even[b] += p0 * w[c];
    }
  }
  for (size_t b = 0; b < blocks; ++b) {
    kiwi__v4 total = even[b] + odd[b];
    memcpy(z + 4 * b, &total, sizeof total);
  }
#else
  for (size_t r = 0; r < 4 * blocks; ++r) {
    double total = 0.0;
    for (size_t c = 0; c < count; ++c) {
      total += dense[c * ld + r] * w[c];
    }
    z[r] = total;
  }
#endif
}

/* dst[0..count) = src[0..count): fixed 32-byte moves the compiler inlines,
 * where a variable-length memcpy would be a call */
static inline void kiwi__copy(double *restrict dst, const double *restrict src,
                              size_t count) {
  size_t k = 0;
  for (; k + 4 <= count; k += 4) {
    double chunk[4];
    memcpy(chunk, src + k, sizeof chunk);
    memcpy(dst + k, chunk, sizeof chunk);
  }
  /* at most three left: written out, since a loop here becomes a memcpy
   * call */
  if (k < count) {
    dst[k] = src[k];
  }
  if (k + 1 < count) {
    dst[k + 1] = src[k + 1];
  }
  if (k + 2 < count) {
    dst[k + 2] = src[k + 2];
  }
}

KIWI__CLONES
void kiwi_stepper_step(kiwi_stepper *st, const double *u, double *y) {
  const kiwi__plan *pl = &st->plan;
  size_t n = pl->n, count = pl->dense_count, ld = pl->ld;
  double *restrict x = st->x;
  double *restrict gathered = st->w;
  const size_t *restrict col = pl->dense_col;
  /* everything the step reads of the old state, first */
  if (pl->columns_all) { /* w = [x; u] as it stands (the Kiwi model) */
    kiwi__copy(gathered, x, n);
    kiwi__copy(gathered + n, u, pl->m);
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
      kiwi__copy(y, x, pl->copy_count);
    } else {
      for (size_t k = 0; k < pl->copy_count; ++k) {
        y[pl->copy_out[k]] = x[pl->copy_state[k]];
      }
    }
  }
  /* then R w, straight into the state (and the outputs after it) */
  switch (ld / 4) {
  case 1:
    kiwi__columns(pl->dense, ld, gathered, count, x, 1);
    break;
  case 2:
    kiwi__columns(pl->dense, ld, gathered, count, x, 2);
    break;
  case 3:
    kiwi__columns(pl->dense, ld, gathered, count, x, 3);
    break;
  case 4:
    kiwi__columns(pl->dense, ld, gathered, count, x, 4);
    break;
  default: /* larger systems: four blocks of rows at a time */
    for (size_t r = 0; r < ld; r += 16) {
      size_t blocks = (ld - r) / 4 < 4 ? (ld - r) / 4 : 4;
      kiwi__columns(pl->dense + r, ld, gathered, count, x + r, blocks);
    }
    break;
  }
  if (y != NULL) {
    if (pl->rows_contiguous && pl->rows > n) {
      kiwi__copy(y + pl->row_out[0], x + n, pl->rows - n);
    } else {
      for (size_t k = n; k < pl->rows; ++k) {
        y[pl->row_out[k - n]] = x[k];
      }
    }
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

void kiwi_stepper_run(kiwi_stepper *st, const double *u, double *y,
                      size_t steps) {
  for (size_t k = 0; k < steps; ++k) {
    kiwi_stepper_step(st, u + k * st->plan.m,
                      y != NULL ? y + k * st->plan.p : NULL);
  }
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

struct kiwi_batch {
  kiwi__plan plan;
  size_t copies;
  double *x;    /* n x copies: the state, at a fixed place */
  double *next; /* n x copies: the new state, copied into x */
  double *z;    /* (rows - n) x copies: the computed outputs */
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
    size_t n = b->plan.n, rows = b->plan.rows;
    b->x = calloc((2 * n + rows - n) * copies, sizeof(double));
    if (b->x == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM,
                          "%s: cannot allocate the states of %zu copies", who,
                          copies);
    } else {
      b->next = b->x + n * copies;
      b->z = b->next + n * copies;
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

void kiwi_batch_step(kiwi_batch *b, const double *u, double *y) {
  const kiwi__plan *pl = &b->plan;
  size_t n = pl->n, copies = b->copies;
  for (size_t r = 0; r < pl->rows; ++r) {
    double *restrict out =
        r < n ? b->next + r * copies : b->z + (r - n) * copies;
    for (size_t c = 0; c < copies; ++c) {
      out[c] = 0.0;
    }
    for (size_t e = pl->csr_start[r]; e < pl->csr_start[r + 1]; ++e) {
      size_t j = pl->csr_col[e];
      double v = pl->csr_value[e];
      const double *restrict w =
          j < n ? b->x + j * copies : u + (j - n) * copies;
      for (size_t c = 0; c < copies; ++c) {
        out[c] += v * w[c];
      }
    }
  }
  if (y != NULL) {
    for (size_t k = 0; k < pl->copy_count; ++k) {
      memcpy(y + pl->copy_out[k] * copies, b->x + pl->copy_state[k] * copies,
             copies * sizeof(double));
    }
    for (size_t r = n; r < pl->rows; ++r) {
      memcpy(y + pl->row_out[r - n] * copies, b->z + (r - n) * copies,
             copies * sizeof(double));
    }
  }
  /* the state stays where kiwi_batch_state said it is */
  memcpy(b->x, b->next, n * copies * sizeof(double));
}

double *kiwi_batch_state(kiwi_batch *b) { return b != NULL ? b->x : NULL; }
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
