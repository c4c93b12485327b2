/*
 * Quoting untrusted bytes for messages (see cli.h): what a table, a live
 * command or a file name brought in is shown, never replayed to the
 * terminal (escape sequences) or left to break a line (CR, NUL).
 */
#include <stddef.h>
#include <string.h>

#include "cli.h"

/* The escaped bytes into dst from `at`, leaving room for "..." and two
 * more bytes; returns where it ended. */
static size_t cli_escape_into(char *dst, size_t capacity, size_t at,
                              const char *text, size_t length) {
  static const char hex[] = "0123456789abcdef";
  size_t k = 0;
  for (; k < length && at + 8 < capacity; ++k) { /* room for \xNN, ..', NUL */
    unsigned char c = (unsigned char)text[k];
    if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'' && c != '"') {
      dst[at++] = (char)c;
    } else {
      dst[at++] = '\\';
      dst[at++] = 'x';
      dst[at++] = hex[c >> 4];
      dst[at++] = hex[c & 15];
    }
  }
  if (k < length) {
    memcpy(dst + at, "...", 3);
    at += 3;
  }
  return at;
}

char *cli_quote(char *dst, size_t capacity, const char *text, size_t length) {
  if (capacity < 8) {
    if (capacity > 0) {
      dst[0] = '\0';
    }
    return dst;
  }
  dst[0] = '\'';
  size_t at = cli_escape_into(dst, capacity, 1, text, length);
  dst[at++] = '\'';
  dst[at] = '\0';
  return dst;
}

char *cli_escape(char *dst, size_t capacity, const char *text) {
  if (capacity < 8) {
    if (capacity > 0) {
      dst[0] = '\0';
    }
    return dst;
  }
  size_t at = cli_escape_into(dst, capacity, 0, text, strlen(text));
  dst[at] = '\0';
  return dst;
}
