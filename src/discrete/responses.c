/*
 * Step, impulse and sequence responses of discrete systems: the sequence
 * on the real-time stepper, the unit responses on the step plan's kernels
 * with all inputs side by side (also the exact path of the continuous
 * responses, sim/responses.c).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/discrete_response.h"
#include "kiwi/stepper.h"
#include "discrete/step_plan.h"
#include "discrete/unit_responses.h"

/* Steps per block: each block's outputs are kept in a buffer, checked,
 * and then copied into the caller's [input][output][time] rows. */
enum { KIWI__UNIT_BLOCK = 64 };

/* Whether any of the `count` values is not finite: an integer OR of
 * comparisons, which vectorises (a floating-point sum would not). */
static int kiwi__any_overflow(const double *v, size_t count) {
  int bad = 0;
  for (size_t q = 0; q < count; ++q) {
    bad |= !(fabs(v[q]) <= DBL_MAX);
  }
  return bad;
}

/* The first step of the block (buf: m p rows of KIWI__UNIT_BLOCK) whose
 * output is not finite, or count. */
static size_t kiwi__first_overflow(const double *buf, size_t rows,
                                   size_t count) {
  for (size_t k = 0; k < count; ++k) {
    for (size_t r = 0; r < rows; ++r) {
      if (!isfinite(buf[r * KIWI__UNIT_BLOCK + k])) {
        return k;
      }
    }
  }
  return count;
}

#if defined(__GNUC__)
#define KIWI__ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define KIWI__ALWAYS_INLINE static inline
#endif

/* One block of `len` steps of the responses in the Kiwi layout (every
 * column dense, the copied outputs leading, the computed ones
 * contiguous): inlined with the sizes as constants where they are the
 * Kiwi model's. */
KIWI__ALWAYS_INLINE void
kiwi__unit_block(const kiwi__plan *pl, double *work, double *buf, size_t each,
                 size_t width, size_t k0, size_t len, kiwi__unit_kind kind,
                 size_t flip, size_t first, size_t n, size_t m, size_t p,
                 size_t extra, size_t copies) {
  for (size_t k = 0; k < len; ++k, flip ^= 1) {
    int on =
        kind == KIWI__UNIT_STEP || (kind == KIWI__UNIT_PULSE && k0 + k == 0);
    for (size_t j0 = 0; j0 < m; j0 += 3) {
      double *w[3], *z[3];
      for (size_t g = 0; g < 3; ++g) {
        size_t j = j0 + g;
        w[g] = work + j * each + flip * width;
        z[g] = work + j * each + (flip ^ 1) * width;
        double *out = buf + j * p * KIWI__UNIT_BLOCK + k;
        for (size_t q = 0; q < m; ++q) { /* z took this place */
          w[g][n + q] = on && q == j ? 1.0 : 0.0;
        }
        for (size_t q = 0; q < copies; ++q) {
          out[q * KIWI__UNIT_BLOCK] = w[g][q];
        }
      }
      kiwi__plan_apply_multi(pl, (const double *const *)w, z, 3);
      for (size_t g = 0; g < 3; ++g) {
        double *out = buf + ((j0 + g) * p + first) * KIWI__UNIT_BLOCK + k;
        for (size_t r = 0; r < extra; ++r) {
          out[r * KIWI__UNIT_BLOCK] = z[g][n + r];
        }
      }
    }
  }
}

/*
 * The m responses run side by side, input by input within each step: the
 * m recursions are independent, so the processor overlaps them. Each
 * response keeps w = [x; u] (the dense columns of the step plan) and steps
 * it with kiwi__plan_apply_multi, three inputs per load of a column: its
 * sums run in another order than kiwi_stepper_step's, so the responses
 * agree with kiwi_lti_dlsim to rounding (1e-14), not bit for bit.
 */
/* One block of len steps from step k0 in the general layout: three inputs
 * at a time through kiwi__plan_apply_multi, w = [x; u] gathered per input
 * and the outputs scattered into buf; *flip says which of each input's two
 * buffers holds the current w. */
static void kiwi__unit_block_general(const kiwi__plan *pl, double *work,
                                     double *buf, size_t each, size_t width,
                                     size_t k0, size_t len,
                                     kiwi__unit_kind kind, size_t *flip) {
  size_t n = pl->n, m = pl->m, p = pl->p, count = pl->dense_count;
  for (size_t k = 0; k < len; ++k, *flip ^= 1) {
    int on =
        kind == KIWI__UNIT_STEP || (kind == KIWI__UNIT_PULSE && k0 + k == 0);
    for (size_t j0 = 0; j0 < m; j0 += 3) { /* three inputs at a time */
      size_t ins = m - j0 < 3 ? m - j0 : 3;
      double *w[3], *z[3];
      for (size_t g = 0; g < ins; ++g) {
        size_t j = j0 + g;
        w[g] = work + j * each + *flip * width;
        z[g] = work + j * each + (*flip ^ 1) * width;
        double *x = work + j * each + 2 * width;
        double *out = buf + j * p * KIWI__UNIT_BLOCK + k;
        if (pl->columns_all) { /* w = [x; u] in place (the Kiwi model) */
          for (size_t q = 0; q < m; ++q) {
            w[g][n + q] = on && q == j ? 1.0 : 0.0;
          }
          x = w[g];
        } else {
          for (size_t c = 0; c < count; ++c) {
            size_t at = pl->dense_col[c];
            w[g][c] = at < n ? x[at] : (on && at - n == j ? 1.0 : 0.0);
          }
        }
        for (size_t q = 0; q < pl->copy_count; ++q) {
          out[pl->copy_out[q] * KIWI__UNIT_BLOCK] = x[pl->copy_state[q]];
        }
      }
      kiwi__plan_apply_multi(pl, (const double *const *)w, z, ins);
      for (size_t g = 0; g < ins; ++g) {
        size_t j = j0 + g;
        double *out = buf + j * p * KIWI__UNIT_BLOCK + k;
        for (size_t r = n; r < pl->rows; ++r) {
          out[pl->row_out[r - n] * KIWI__UNIT_BLOCK] = z[g][r];
        }
        if (!pl->columns_all) {
          memcpy(work + j * each + 2 * width, z[g], n * sizeof(double));
        }
      }
    }
  }
}

/* Whether a block left double precision: the first bad step (an output,
 * or a state that overflowed) into *good (len when none); 1 if any. */
static int kiwi__unit_overflow(const double *work, const double *buf,
                               size_t each, size_t width, size_t flip, size_t n,
                               size_t m, size_t p, size_t len, size_t *good) {
  int bad = 0;
  for (size_t j = 0; j < m; ++j) {
    bad |= kiwi__any_overflow(work + j * each + flip * width, n);
    bad |= kiwi__any_overflow(work + j * each + 2 * width, n);
    for (size_t i = 0; i < p; ++i) {
      bad |= kiwi__any_overflow(buf + (j * p + i) * KIWI__UNIT_BLOCK, len);
    }
  }
  *good = len;
  if (bad) {
    *good = kiwi__first_overflow(buf, m * p, len);
    *good = *good < len ? *good : len - 1;
  }
  return bad;
}

int kiwi__unit_responses(const kiwi_lti *sys, size_t steps, double *y,
                         kiwi__unit_kind kind, const double *x0,
                         const char *who, kiwi_error *err) {
  kiwi__plan pl;
  int status = kiwi__plan_create(&pl, sys, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  size_t n = pl.n, m = pl.m, p = pl.p, count = pl.dense_count;
  /* per input two buffers, the step's w = [x; u] and the next one, which
   * receives z (its outputs land where u goes, and u is put back after);
   * then x when the plan skips columns; then the block buffer */
  size_t width = pl.ld > count ? pl.ld : count, each = 2 * width + n;
  double *work =
      calloc(m * each + m * p * KIWI__UNIT_BLOCK + 1, sizeof(double));
  if (work == NULL) {
    kiwi__plan_free(&pl);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: no memory", who);
  }
  double *buf = work + m * each;
  size_t flip = 0; /* which of the two buffers holds the current w */
  for (size_t j = 0; j < m; ++j) {
    double *x = work + j * each + 2 * width;
    for (size_t i = 0; kind == KIWI__UNIT_FREE && i < n; ++i) {
      x[i] = x0[i * m + j];
    }
    memcpy(work + j * each, x, pl.columns_all ? n * sizeof(double) : 0);
  }
  for (size_t k0 = 0; status == KIWI_OK && k0 < steps; k0 += KIWI__UNIT_BLOCK) {
    size_t len = steps - k0 < KIWI__UNIT_BLOCK ? steps - k0 : KIWI__UNIT_BLOCK;
    if (pl.columns_all && pl.copies_leading && pl.rows_contiguous &&
        m % 3 == 0) {
      /* the Kiwi layout: w = [x; u] in place, y = [x; computed rows]; the
       * Kiwi model's own sizes as constants, so the copies unroll */
      size_t first = pl.rows > n ? pl.row_out[0] : 0, extra = pl.rows - n;
      if (n == 9 && m == 3 && extra == 3 && pl.copy_count == 9) {
        kiwi__unit_block(&pl, work, buf, each, width, k0, len, kind, flip,
                         first, 9, 3, 12, 3, 9);
      } else {
        kiwi__unit_block(&pl, work, buf, each, width, k0, len, kind, flip,
                         first, n, m, p, extra, pl.copy_count);
      }
      flip ^= len & 1;
    } else {
      kiwi__unit_block_general(&pl, work, buf, each, width, k0, len, kind,
                               &flip);
    }
    size_t good = len;
    int bad =
        kiwi__unit_overflow(work, buf, each, width, flip, n, m, p, len, &good);
    for (size_t r = 0; r < m * p; ++r) {
      memcpy(y + r * steps + k0, buf + r * KIWI__UNIT_BLOCK,
             good * sizeof(double));
    }
    if (bad) {
      status = kiwi__fail(err, KIWI_ENUMERIC,
                          "%s: the response overflows at step %zu (the "
                          "system is unstable)",
                          who, k0 + good);
    }
  }
  kiwi__plan_free(&pl);
  free(work);
  return status;
}

/* unit step or pulse on each input in turn, with the arguments checked */
static int kiwi__discrete_responses(const kiwi_lti *sys, size_t steps,
                                    double *y, size_t capacity,
                                    kiwi__unit_kind kind, const char *who,
                                    kiwi_error *err) {
  if (sys == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: sys is NULL", who);
  }
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  if (steps == 0 || (m * p > 0 && steps > ((size_t)1 << 40) / (m * p))) {
    return kiwi__fail(err, KIWI_EARG, "%s: steps = %zu: need 1 to 2^40/(m p)",
                      who, steps);
  }
  if (KIWI__IS_SIZE_QUERY(y, capacity)) {
    return kiwi__size_answer(m * p * steps, 0, who, err);
  }
  int checked =
      kiwi__check_buffer(y, capacity, m * p * steps, "y", "doubles", who, err);
  if (checked != KIWI_OK) {
    return checked;
  }
  return kiwi__unit_responses(sys, steps, y, kind, NULL, who, err);
}

int kiwi_lti_dstep(const kiwi_lti *sys, size_t steps, double *y,
                   size_t capacity, kiwi_error *err) {
  return kiwi__discrete_responses(sys, steps, y, capacity, KIWI__UNIT_STEP,
                                  "kiwi_lti_dstep", err);
}

int kiwi_lti_dimpulse(const kiwi_lti *sys, size_t steps, double *y,
                      size_t capacity, kiwi_error *err) {
  return kiwi__discrete_responses(sys, steps, y, capacity, KIWI__UNIT_PULSE,
                                  "kiwi_lti_dimpulse", err);
}

/* KIWI_ENUMERIC when an output or the state of step k is not finite: an
 * unstable system's response has left double precision. */
static int kiwi__check_finite(const double *y, size_t p, const double *x,
                              size_t n, size_t k, const char *who,
                              kiwi_error *err) {
  for (size_t i = 0; i < p + n; ++i) {
    if (!isfinite(i < p ? y[i] : x[i - p])) {
      return kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: the response overflows at step %zu (the system "
                        "is unstable)",
                        who, k);
    }
  }
  return KIWI_OK;
}

int kiwi_lti_dlsim(const kiwi_lti *sys, const double *x0, const double *u,
                   size_t steps, double *y, size_t y_capacity, double *x_final,
                   size_t x_capacity, kiwi_error *err) {
  const char *who = "kiwi_lti_dlsim";
  if (sys == NULL || u == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      sys == NULL ? "sys" : "u");
  }
  if (kiwi_lti_ts(sys) == 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is continuous: use kiwi_lti_simulate",
                      who);
  }
  size_t m = kiwi_lti_input_count(sys), n = kiwi_lti_state_count(sys);
  int overflow = 0;
  size_t y_needed =
      kiwi__size_mul(steps, kiwi_lti_output_count(sys), &overflow);
  kiwi__size_mul(steps, m, &overflow);
  if (KIWI__IS_SIZE_QUERY(y, y_capacity)) {
    return kiwi__size_answer(y_needed, overflow, who, err);
  }
  if (overflow) {
    return kiwi__fail(err, KIWI_ESIZE, "%s: %zu steps overflow a size", who,
                      steps);
  }
  int checked =
      kiwi__check_buffer(y, y_capacity, y_needed, "y", "doubles", who, err);
  if (checked == KIWI_OK && x_final != NULL) {
    checked = kiwi__check_buffer(x_final, x_capacity, n, "x_final", "doubles",
                                 who, err);
  }
  if (checked != KIWI_OK) {
    return checked;
  }
  for (size_t k = 0; k < steps * m; ++k) {
    if (!isfinite(u[k])) {
      return kiwi__fail(err, KIWI_EARG, "%s: u[%zu][%zu] is not finite", who,
                        k / m, k % m);
    }
  }
  for (size_t i = 0; x0 != NULL && i < n; ++i) {
    if (!isfinite(x0[i])) {
      return kiwi__fail(err, KIWI_EARG, "%s: x0[%zu] is not finite", who, i);
    }
  }
  kiwi_stepper *st = NULL;
  int status = kiwi_stepper_create(&st, sys, err);
  size_t p = kiwi_lti_output_count(sys);
  if (status == KIWI_OK) {
    kiwi_stepper_reset(st, x0);
    for (size_t k = 0; status == KIWI_OK && k < steps; ++k) {
      kiwi_stepper_step(st, u + k * m, y + k * p);
      status = kiwi__check_finite(y + k * p, p, kiwi_stepper_state(st), n, k,
                                  who, err);
    }
    for (size_t i = 0; status == KIWI_OK && x_final != NULL && i < n; ++i) {
      x_final[i] = kiwi_stepper_state(st)[i];
    }
  }
  kiwi_stepper_free(st);
  return status;
}
