/*
 * Status codes: their texts, and the one way errors are reported.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "base/error.h"
#include "kiwi/status.h"

const char *kiwi_status_text(int status) {
  switch (status) {
#define KIWI_STATUS_TEXT_(name, value, text)                                   \
  case value:                                                                  \
    return text;
    KIWI_STATUS_LIST(KIWI_STATUS_TEXT_)
#undef KIWI_STATUS_TEXT_
  default:
    return "unknown status";
  }
}

const char *kiwi_status_name(int status) {
  switch (status) {
#define KIWI_STATUS_NAME_(name, value, text)                                   \
  case value:                                                                  \
    return #name;
    KIWI_STATUS_LIST(KIWI_STATUS_NAME_)
#undef KIWI_STATUS_NAME_
  default:
    return "KIWI_UNKNOWN";
  }
}

int kiwi__fail(kiwi_error *err, int status, const char *format, ...) {
  if (err != NULL) {
    va_list args;
    va_start(args, format);
    err->status = status;
    (void)vsnprintf(err->message, sizeof err->message, format, args);
    va_end(args);
  }
  return status;
}

int kiwi__check_version(unsigned given, unsigned current, const char *what,
                        const char *who, kiwi_error *err) {
  if (given >= 1 && given <= current) {
    return KIWI_OK;
  }
  return kiwi__fail(err, KIWI_EARG,
                    "%s: %s version %u: this library knows versions 1 to %u "
                    "(start from the _INIT macro or the _init function)",
                    who, what, given, current);
}

int kiwi__init_versioned(void *out, const void *defaults, size_t size,
                         unsigned version, unsigned current, const char *what,
                         const char *who) {
  if (out == NULL) {
    return kiwi__fail(NULL, KIWI_EARG, "%s: the %s is NULL", who, what);
  }
  int status = kiwi__check_version(version, current, what, who, NULL);
  if (status == KIWI_OK) { /* the fields of every version so far */
    memcpy(out, defaults, size);
    memcpy(out, &version, sizeof version); /* the first member */
  }
  return status;
}
