/*
 * Quoting untrusted bytes for messages (see cli.h), by the library's one
 * policy (base/quote.h): what a table, a live command or a file name
 * brought in is shown, never replayed to the terminal (escape sequences)
 * or left to break a line (CR, NUL).
 */
#include <stddef.h>
#include <string.h>

#include "base/quote.h"
#include "cli.h"

char *cli_quote(char *dst, size_t capacity, const char *text, size_t length) {
  if (capacity < KIWI__QUOTE_MIN) {
    if (capacity > 0) {
      dst[0] = '\0';
    }
    return dst;
  }
  dst[0] = '\'';
  size_t at = kiwi__escape_into(dst, capacity, 1, text, length, 2);
  dst[at++] = '\'';
  dst[at] = '\0';
  return dst;
}

char *cli_escape(char *dst, size_t capacity, const char *text) {
  return kiwi__quote(dst, capacity, text, strlen(text));
}
