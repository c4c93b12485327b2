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

char *kiwi__quote(char *dst, size_t cap, const char *text, size_t length) {
  if (cap == 0) {
    return dst;
  }
  size_t room = cap - 1;
  int cut = length > room;
  size_t keep = (cut && room >= 3) ? room - 3 : (cut ? room : length);
  for (size_t i = 0; i < keep; ++i) {
    unsigned char c = (unsigned char)text[i];
    dst[i] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
  }
  if (cut && room >= 3) {
    memcpy(dst + keep, "...", 3);
    keep += 3;
  }
  dst[keep] = '\0';
  return dst;
}

char *kiwi__display_name(char *dst, size_t cap, const char *name) {
  size_t length = strlen(name), room = cap - 1;
  size_t head = length <= room ? length : (room - 3) / 2;
  size_t tail = length <= room ? 0 : room - 3 - head;
  size_t at = 0;
  for (size_t k = 0; k < head; ++k) {
    unsigned char c = (unsigned char)name[k];
    dst[at++] = (c < 0x20 || c == 0x7f) ? '?' : (char)c;
  }
  if (length > room) {
    memcpy(dst + at, "...", 3);
    at += 3;
    for (size_t k = length - tail; k < length; ++k) {
      unsigned char c = (unsigned char)name[k];
      dst[at++] = (c < 0x20 || c == 0x7f) ? '?' : (char)c;
    }
  }
  dst[at] = '\0';
  return dst;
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
