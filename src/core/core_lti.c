/*
 * The core's discrete state-space step (kiwi/core.h): plain loops in the
 * order of the code kiwi codegen writes (each sum from column 0 up, C x
 * before D u, A x before B u), so that the two give the same bits.
 */
#include "core/core_internal.h"
#include "kiwi/core.h"

size_t kiwi_core_lti_memory(size_t n) { return n > 0 ? 2 * n : 1; }

/* The checks kiwi_core_lti_init and kiwi_core_law_init share. */
int kiwi__core_lti_check(size_t n, size_t m, size_t p, const kiwi_core_real *a,
                         const kiwi_core_real *b, const kiwi_core_real *c,
                         const kiwi_core_real *d, const char **why) {
  if (m < 1 || p < 1) {
    return kiwi__core_refuse(why, "kiwi_core_lti_init: m and p must be >= 1");
  }
  if (n > 0 && (a == NULL || b == NULL || c == NULL)) {
    return kiwi__core_refuse(why, "kiwi_core_lti_init: a, b or c is NULL");
  }
  for (size_t i = 0; i < n * n; ++i) {
    if (!kiwi__core_finite(a[i])) {
      return kiwi__core_refuse(why, "kiwi_core_lti_init: a is not finite");
    }
  }
  for (size_t i = 0; i < n * (m > p ? m : p); ++i) {
    if ((i < n * m && !kiwi__core_finite(b[i])) ||
        (i < p * n && !kiwi__core_finite(c[i]))) {
      return kiwi__core_refuse(why, "kiwi_core_lti_init: b or c is not finite");
    }
  }
  for (size_t i = 0; d != NULL && i < p * m; ++i) {
    if (!kiwi__core_finite(d[i])) {
      return kiwi__core_refuse(why, "kiwi_core_lti_init: d is not finite");
    }
  }
  return KIWI_CORE_OK;
}

int kiwi_core_lti_init(kiwi_core_lti *s, size_t n, size_t m, size_t p,
                       const kiwi_core_real *a, const kiwi_core_real *b,
                       const kiwi_core_real *c, const kiwi_core_real *d,
                       kiwi_core_real *memory, size_t memory_size,
                       const char **why) {
  if (s == NULL || memory == NULL) {
    return kiwi__core_refuse(why, "kiwi_core_lti_init: s or memory is NULL");
  }
  if (memory_size < kiwi_core_lti_memory(n)) {
    return kiwi__core_refuse(why, "kiwi_core_lti_init: memory_size is below "
                                  "kiwi_core_lti_memory(n)");
  }
  int status = kiwi__core_lti_check(n, m, p, a, b, c, d, why);
  if (status != KIWI_CORE_OK) {
    return status;
  }
  s->n = n;
  s->m = m;
  s->p = p;
  s->a = a;
  s->b = b;
  s->c = c;
  s->d = d;
  s->x = memory;
  s->next = memory + n;
  kiwi_core_lti_reset(s);
  return KIWI_CORE_OK;
}

void kiwi_core_lti_reset(kiwi_core_lti *s) {
  for (size_t i = 0; i < s->n; ++i) {
    s->x[i] = 0;
  }
}

void kiwi_core_lti_step(kiwi_core_lti *s, const kiwi_core_real *u,
                        kiwi_core_real *y) {
  size_t n = s->n, m = s->m;
  for (size_t i = 0; i < s->p; ++i) {
    kiwi_core_real sum = 0;
    for (size_t j = 0; j < n; ++j) {
      sum += s->c[i * n + j] * s->x[j];
    }
    for (size_t j = 0; s->d != NULL && j < m; ++j) {
      sum += s->d[i * m + j] * u[j];
    }
    y[i] = sum;
  }
  for (size_t i = 0; i < n; ++i) {
    kiwi_core_real sum = 0;
    for (size_t j = 0; j < n; ++j) {
      sum += s->a[i * n + j] * s->x[j];
    }
    for (size_t j = 0; j < m; ++j) {
      sum += s->b[i * m + j] * u[j];
    }
    s->next[i] = sum;
  }
  for (size_t i = 0; i < n; ++i) {
    s->x[i] = s->next[i];
  }
}
