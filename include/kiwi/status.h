/**
 * @file
 * libkiwidrive: status codes and the caller-supplied error record.
 *
 * Every fallible function returns an int status: KIWI_OK (0) on success, a
 * negative KIWI_E* value on failure. The values are pinned: once released,
 * a code keeps its number forever and new codes are only appended.
 *
 * Output buffers belong to the caller and come with their capacity: in
 * doubles for real data, in complex values (an (re, im) pair of doubles)
 * for complex data, as each function states. A required output buffer
 * passed as NULL with capacity 0 is a size query, as with snprintf: the
 * call checks its other arguments, writes nothing and returns the capacity
 * it needs (>= 0; KIWI_ESIZE if that exceeds INT_MAX). Optional outputs
 * (documented "may be NULL") are skipped when NULL. The real-time calls of
 * kiwi/stepper.h (step, run, batch step) take fixed-size arrays and check
 * nothing, by design.
 *
 * Functions that can fail also take a `kiwi_error *err` as their last
 * argument. It may be NULL. When it is not NULL and the call fails, the
 * library fills it with the status and a message that says what was wrong
 * and where (the file and line of a parameter file, the parameter or
 * argument name). On success *err is left untouched.
 *
 * Thread safety: there is no global state. A kiwi_error belongs to its
 * caller; use one per thread.
 */
#ifndef KIWI_STATUS_H
#define KIWI_STATUS_H

#include "kiwi/export.h"

KIWI_BEGIN_DECLS

/**
 * The status list, once: X(name, value, description). It yields the enum
 * below and the text of kiwi_status_text().
 */
#define KIWI_STATUS_LIST(X)                                                    \
  X(KIWI_OK, 0, "success")                                                     \
  X(KIWI_EARG, -1, "invalid argument")                                         \
  X(KIWI_ENOMEM, -2, "out of memory")                                          \
  X(KIWI_EIO, -3, "input/output error")                                        \
  X(KIWI_EPARSE, -4, "malformed input")                                        \
  X(KIWI_EPARAM, -5, "invalid parameter")                                      \
  X(KIWI_ESINGULAR, -6, "singular configuration")                              \
  X(KIWI_ENUMERIC, -7, "numerical failure")                                    \
  X(KIWI_ESIZE, -8, "output buffer too small")                                 \
  X(KIWI_ECOUNT, -9, "wrong number of values")                                 \
  X(KIWI_ESTOPPED, -10, "stopped by a callback")                               \
  X(KIWI_EUNAVAILABLE, -11, "not available in this build")

/** The status codes (KIWI_STATUS_LIST): KIWI_OK = 0, errors negative; the
 * values are pinned. */
typedef enum kiwi_status {
/** @cond KIWI_INTERNAL */
#define KIWI_STATUS_ENUM_(name, value, text) name = value,
  /** @endcond */
  KIWI_STATUS_LIST(KIWI_STATUS_ENUM_)
#undef KIWI_STATUS_ENUM_
      KIWI_STATUS_LAST_ = -11 /**< the most negative code in use */
} kiwi_status;

/** Capacity of kiwi_error.message in bytes, terminating NUL included. */
#define KIWI_ERROR_MESSAGE_SIZE 1024

/** Details of a failed call. Owned by the caller; usually on the stack. */
typedef struct kiwi_error {
  int status;                            /**< a kiwi_status value */
  char message[KIWI_ERROR_MESSAGE_SIZE]; /**< NUL-terminated, UTF-8 */
} kiwi_error;

/** A zero-initialised error: status KIWI_OK, empty message. */
#define KIWI_ERROR_INIT                                                        \
  {                                                                            \
    0, { 0 }                                                                   \
  }

/**
 * Short English text for a status code ("invalid parameter"). Never NULL:
 * an unknown code gives "unknown status". The string is static.
 * @param status a status code (KIWI_OK or a KIWI_E* value)
 * @return a static string
 */
KIWI_EXPORT const char *kiwi_status_text(int status);

/**
 * Symbolic name of a status code ("KIWI_EPARAM"), or "KIWI_UNKNOWN".
 * The string is static.
 * @param status a status code (KIWI_OK or a KIWI_E* value)
 * @return a static string ("KIWI_UNKNOWN" for other values)
 */
KIWI_EXPORT const char *kiwi_status_name(int status);

KIWI_END_DECLS

#endif /* KIWI_STATUS_H */
