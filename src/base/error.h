/*
 * Private: filling a caller's kiwi_error.
 */
#ifndef KIWI_SRC_ERROR_H
#define KIWI_SRC_ERROR_H

#include <stddef.h>

#include "base/quote.h" /* kiwi__quote, kiwi__display_name */
#include "kiwi/status.h"

#if defined(__GNUC__)
#define KIWI__PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define KIWI__PRINTF(fmt, args)
#endif

/*
 * Records `status` and the formatted message in *err (when err is not NULL)
 * and returns `status`, so that a failing path reads
 * `return kiwi__fail(err, KIWI_EARG, "...", ...);`.
 */
int kiwi__fail(kiwi_error *err, int status, const char *format, ...)
    KIWI__PRINTF(3, 4);

/*
 * The one version check of every struct a caller fills (options, inputs,
 * output records): `given` must be a version this library knows, 1 to
 * `current`, so that a struct written against an older header keeps
 * working. KIWI_EARG otherwise, naming the struct ("kiwi_c2d_options").
 */
int kiwi__check_version(unsigned given, unsigned current, const char *what,
                        const char *who, kiwi_error *err);

/*
 * The opening of every creator: KIWI_EARG naming `who` when out is NULL,
 * and *out NULL from here on, so that every failure after it leaves the
 * caller's handle NULL. Returns from the enclosing function.
 */
#define KIWI__BEGIN_CREATE(out, who, err)                                      \
  do {                                                                         \
    if ((out) == NULL) {                                                       \
      return kiwi__fail((err), KIWI_EARG, "%s: out is NULL", (who));           \
    }                                                                          \
    *(out) = NULL;                                                             \
  } while (0)

/* KIWI_EARG "WHO: ARG is NULL" when the pointer argument `arg` is NULL.
 * Returns from the enclosing function. */
#define KIWI__REQUIRE(arg, who, err)                                           \
  do {                                                                         \
    if ((arg) == NULL) {                                                       \
      return kiwi__fail((err), KIWI_EARG, "%s: %s is NULL", (who), #arg);      \
    }                                                                          \
  } while (0)

/*
 * The body of every _init(struct, version): KIWI_EARG for a NULL struct
 * or a version outside 1..current (kiwi__check_version), else the
 * `size` bytes of `defaults` copied in and the version field, which every
 * such struct has first, set to `version`.
 */
int kiwi__init_versioned(void *out, const void *defaults, size_t size,
                         unsigned version, unsigned current, const char *what,
                         const char *who);

#endif /* KIWI_SRC_ERROR_H */
