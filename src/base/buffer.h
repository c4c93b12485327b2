/*
 * Private: the one check of a caller's output buffer. Every public function
 * that writes into a caller's buffer takes its capacity, in doubles for
 * real data and in complex values (two doubles each) for complex data, and
 * answers a size query: the buffer NULL with capacity 0 makes the function
 * check its other arguments, write nothing and return the capacity it
 * needs, as snprintf returns the length it would write.
 */
#ifndef KIWI_SRC_BASE_BUFFER_H
#define KIWI_SRC_BASE_BUFFER_H

#include <stddef.h>

#include "kiwi/status.h"

/* 1 when (buf, capacity) is a size query. */
#define KIWI__IS_SIZE_QUERY(buf, capacity) ((buf) == NULL && (capacity) == 0)

/* The answer to a size query: `needed` as a non-negative int, or
 * KIWI_ESIZE when it is more than INT_MAX or `overflow` is set (the size
 * itself overflows size_t). */
int kiwi__size_answer(size_t needed, int overflow, const char *who,
                      kiwi_error *err);

/* KIWI_OK when buf is not NULL and holds `needed` elements; KIWI_EARG for
 * a NULL buf with a capacity, KIWI_ESIZE naming the buffer, its capacity
 * and the need otherwise. `unit` is "doubles" or "complex values". */
int kiwi__check_buffer(const void *buf, size_t capacity, size_t needed,
                       const char *name, const char *unit, const char *who,
                       kiwi_error *err);

/* a * b, or 1 in *overflow (left alone otherwise) when it exceeds SIZE_MAX. */
size_t kiwi__size_mul(size_t a, size_t b, int *overflow);

#endif /* KIWI_SRC_BASE_BUFFER_H */
