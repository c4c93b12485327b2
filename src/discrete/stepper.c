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

/* Four doubles, one row block: GCC and Clang lower the arithmetic to two
 * SSE2 or one AVX instruction. */
#if defined(__GNUC__)
typedef double kiwi__v4 __attribute__((vector_size(32)));
#define KIWI__VECTOR 1
/* the kernels below must be inlined into the cloned steps, or they run
 * without their AVX2 target and behind a call */
#define KIWI__KERNEL static inline __attribute__((always_inline))
#else
#define KIWI__KERNEL static inline
#endif

/* the step gets an AVX2 clone (clones.h) */

/*
 * z = R w, column by column: each w entry is broadcast once and its column
 * added into the row blocks. With at most four blocks (16 rows: every Kiwi
 * model) the block count is a constant of the inlined kernel, so all the
 * sums stay in vector registers.
 */
KIWI__KERNEL void kiwi__columns(const double *restrict dense, size_t ld,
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

/* One step: the body of kiwi_stepper_step, inlined into it and into
 * kiwi_stepper_run's loop (which then keeps the plan in registers). The
 * sizes come as arguments: kiwi__step passes the plan's, kiwi__step_kiwi
 * the Kiwi model's as constants, so that its copies and columns unroll. */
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

KIWI__CLONES
static void kiwi__plan_apply_cloned(const kiwi__plan *pl, const double *w,
                                    double *z) {
  size_t ld = pl->ld, count = pl->dense_count;
  switch (ld / 4) {
  case 1:
    kiwi__columns(pl->dense, ld, w, count, z, 1);
    break;
  case 2:
    kiwi__columns(pl->dense, ld, w, count, z, 2);
    break;
  case 3:
    kiwi__columns(pl->dense, ld, w, count, z, 3);
    break;
  case 4:
    kiwi__columns(pl->dense, ld, w, count, z, 4);
    break;
  default:
    for (size_t r = 0; r < ld; r += 16) {
      size_t blocks = (ld - r) / 4 < 4 ? (ld - r) / 4 : 4;
      kiwi__columns(pl->dense + r, ld, w, count, z + r, blocks);
    }
    break;
  }
}

/* The clones' dispatcher stays local: GCC exports the resolver of a
 * non-static cloned function whatever its visibility. */
void kiwi__plan_apply(const kiwi__plan *pl, const double *w, double *z) {
  kiwi__plan_apply_cloned(pl, w, z);
}

/*
 * z_g = R w_g for three vectors w_g at once, with twelve rows (three row
 * blocks: the Kiwi model's nine states and three body velocities): each
 * column of R is loaded once for all three, and the nine sums stay in
 * registers, named one by one (an array of them, indexed in loops, is
 * kept on the stack). One sum per row block, column after column: not the
 * step's even and odd sums, so results agree with it to rounding.
 */
#if KIWI__VECTOR
KIWI__KERNEL void kiwi__columns_three(const double *restrict dense,
                                      size_t count, const double *w0,
                                      const double *w1, const double *w2,
                                      double *z0, double *z1, double *z2) {
  kiwi__v4 a0 = {0.0, 0.0, 0.0, 0.0}, a1 = a0, a2 = a0;
  kiwi__v4 b0 = a0, b1 = a0, b2 = a0, c0 = a0, c1 = a0, c2 = a0;
  for (size_t c = 0; c < count; ++c) {
    kiwi__v4 p0, p1, p2;
    memcpy(&p0, dense + 12 * c, sizeof p0);
    memcpy(&p1, dense + 12 * c + 4, sizeof p1);
    memcpy(&p2, dense + 12 * c + 8, sizeof p2);
    double x0 = w0[c], x1 = w1[c], x2 = w2[c];
    a0 += p0 * x0;
    a1 += p1 * x0;
    a2 += p2 * x0;
    b0 += p0 * x1;
    b1 += p1 * x1;
    b2 += p2 * x1;
    c0 += p0 * x2;
    c1 += p1 * x2;
    c2 += p2 * x2;
  }
  memcpy(z0, &a0, sizeof a0);
  memcpy(z0 + 4, &a1, sizeof a1);
  memcpy(z0 + 8, &a2, sizeof a2);
  memcpy(z1, &b0, sizeof b0);
  memcpy(z1 + 4, &b1, sizeof b1);
  memcpy(z1 + 8, &b2, sizeof b2);
  memcpy(z2, &c0, sizeof c0);
  memcpy(z2 + 4, &c1, sizeof c1);
  memcpy(z2 + 8, &c2, sizeof c2);
}
#endif

KIWI__CLONES
static void kiwi__plan_apply_multi_cloned(const kiwi__plan *pl,
                                          const double *const *w,
                                          double *const *z, size_t ins) {
#if KIWI__VECTOR
  if (pl->ld == 12 && ins == 3) {
    kiwi__columns_three(pl->dense, pl->dense_count, w[0], w[1], w[2], z[0],
                        z[1], z[2]);
    return;
  }
#endif
  for (size_t g = 0; g < ins; ++g) {
    kiwi__plan_apply(pl, w[g], z[g]);
  }
}

/* The clones' dispatcher stays local: GCC exports the resolver of a
 * non-static cloned function whatever its visibility. */
void kiwi__plan_apply_multi(const kiwi__plan *pl, const double *const *w,
                            double *const *z, size_t ins) {
  kiwi__plan_apply_multi_cloned(pl, w, z, ins);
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
