/*
 * Private: the kernels of the discrete steps (stepper.c, plan_apply.c,
 * batch.c), inlined into each one's clones: the vector type, z = R w
 * column by column, and fixed-size copies.
 */
#ifndef KIWI_SRC_STEP_KERNEL_H
#define KIWI_SRC_STEP_KERNEL_H

#include <stddef.h>
#include <string.h>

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
KIWI__KERNEL void kiwi__copy(double *restrict dst, const double *restrict src,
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

/* z = R w for a plan's dense part (ld rows, count columns): up to 16
 * rows in one inlined kernel, more in blocks of 16. z must not overlap
 * w. */
KIWI__KERNEL void kiwi__columns_all(const double *restrict dense, size_t ld,
                                    const double *restrict w, size_t count,
                                    double *restrict z) {
  switch (ld / 4) {
  case 1:
    kiwi__columns(dense, ld, w, count, z, 1);
    break;
  case 2:
    kiwi__columns(dense, ld, w, count, z, 2);
    break;
  case 3:
    kiwi__columns(dense, ld, w, count, z, 3);
    break;
  case 4:
    kiwi__columns(dense, ld, w, count, z, 4);
    break;
  default: /* larger systems: four blocks of rows at a time */
    for (size_t r = 0; r < ld; r += 16) {
      size_t blocks = (ld - r) / 4 < 4 ? (ld - r) / 4 : 4;
      kiwi__columns(dense + r, ld, w, count, z + r, blocks);
    }
    break;
  }
}

#endif /* KIWI_SRC_STEP_KERNEL_H */
