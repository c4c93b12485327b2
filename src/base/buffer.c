/*
 * The output-buffer check and the size query (base/buffer.h).
 */
#include "base/buffer.h"

#include <limits.h>
#include <stdint.h>

#include "base/error.h"

int kiwi__size_answer(size_t needed, int overflow, const char *who,
                      kiwi_error *err) {
  if (overflow || needed > (size_t)INT_MAX) {
    return kiwi__fail(err, KIWI_ESIZE,
                      "%s: the output needs more than INT_MAX elements; a "
                      "size query cannot report it",
                      who);
  }
  return (int)needed;
}

int kiwi__check_buffer(const void *buf, size_t capacity, size_t needed,
                       const char *name, const char *unit, const char *who,
                       kiwi_error *err) {
  if (buf == NULL) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: %s is NULL with capacity %zu (NULL with capacity "
                      "0 asks for the size)",
                      who, name, capacity);
  }
  if (capacity < needed) {
    return kiwi__fail(err, KIWI_ESIZE, "%s: %s holds %zu %s, %zu needed", who,
                      name, capacity, unit, needed);
  }
  return KIWI_OK;
}

size_t kiwi__size_mul(size_t a, size_t b, int *overflow) {
  if (a != 0 && b > SIZE_MAX / a) {
    *overflow = 1;
    return SIZE_MAX;
  }
  return a * b;
}
