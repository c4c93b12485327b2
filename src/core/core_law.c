/*
 * The core's controller step with output limits and anti-windup
 * (kiwi/core.h): the observer form of Astrom and Rundqwist, "Integrator
 * windup and how to avoid it", ACC 1989. v = C x + D e is the law's own
 * output; u = clamp(v) is what the motors get; the state moves by
 * A x + B e + W (u - v), which is the plain law while nothing is limited.
 */
#include "core/core_internal.h"
#include "kiwi/core.h"

size_t kiwi_core_law_memory(size_t n, size_t p) {
  return kiwi_core_lti_memory(n) + p;
}

int kiwi_core_law_init(kiwi_core_law *law, size_t n, size_t m, size_t p,
                       const kiwi_core_real *a, const kiwi_core_real *b,
                       const kiwi_core_real *c, const kiwi_core_real *d,
                       const kiwi_core_real *lower, const kiwi_core_real *upper,
                       const kiwi_core_real *w, kiwi_core_real *memory,
                       size_t memory_size, const char **why) {
  if (law == NULL || memory == NULL) {
    return kiwi__core_refuse(why, "kiwi_core_law_init: law or memory is NULL");
  }
  if (p < 1 || memory_size < kiwi_core_law_memory(n, p)) {
    return kiwi__core_refuse(why, "kiwi_core_law_init: p is 0 or memory_size "
                                  "is below kiwi_core_law_memory(n, p)");
  }
  for (size_t i = 0; i < p; ++i) {
    /* NaN fails <=; an infinite limit is none */
    if ((lower != NULL && lower[i] != lower[i]) ||
        (upper != NULL && upper[i] != upper[i]) ||
        (lower != NULL && upper != NULL && !(lower[i] <= upper[i]))) {
      return kiwi__core_refuse(why, "kiwi_core_law_init: a limit is NaN or "
                                    "a lower limit is above its upper one");
    }
  }
  for (size_t i = 0; w != NULL && i < n * p; ++i) {
    if (!kiwi__core_finite(w[i])) {
      return kiwi__core_refuse(why, "kiwi_core_law_init: w is not finite");
    }
  }
  size_t own = kiwi_core_lti_memory(n);
  int status =
      kiwi_core_lti_init(&law->lti, n, m, p, a, b, c, d, memory, own, why);
  if (status != KIWI_CORE_OK) {
    return status;
  }
  law->lower = lower;
  law->upper = upper;
  law->w = w;
  law->raw = memory + own;
  law->saturated = 0;
  return KIWI_CORE_OK;
}

int kiwi__core_limit(const kiwi_core_real *lower, const kiwi_core_real *upper,
                     const kiwi_core_real *w, size_t n, size_t p,
                     const kiwi_core_real *raw, kiwi_core_real *u,
                     kiwi_core_real *x) {
  int limited = 0;
  for (size_t i = 0; i < p; ++i) {
    kiwi_core_real v = raw[i];
    if (lower != NULL && v < lower[i]) {
      v = lower[i];
      limited = 1;
    }
    if (upper != NULL && v > upper[i]) {
      v = upper[i];
      limited = 1;
    }
    u[i] = v;
  }
  /* x += W (u - v); nothing while no output is limited, so that the law
   * is then the plain one bit for bit */
  for (size_t r = 0; limited && w != NULL && r < n; ++r) {
    kiwi_core_real sum = 0;
    for (size_t i = 0; i < p; ++i) {
      sum += w[r * p + i] * (u[i] - raw[i]);
    }
    x[r] += sum;
  }
  return limited;
}

void kiwi_core_law_step(kiwi_core_law *law, const kiwi_core_real *e,
                        kiwi_core_real *u) {
  kiwi_core_lti *s = &law->lti;
  /* v = C x + D e and x+ = A x + B e, as the plain step */
  kiwi_core_lti_step(s, e, law->raw);
  if (kiwi__core_limit(law->lower, law->upper, law->w, s->n, s->p, law->raw, u,
                       s->x)) {
    law->saturated += 1;
  }
}
