/*
 * The JSON writer (base/json_write.h): one place for escaping and for the
 * spelling of numbers, used by kiwi_lti_write_json and every command that
 * prints JSON.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "base/json_write.h"

kiwi__sink kiwi__sink_file(FILE *file) {
  kiwi__sink s = {file, NULL, 0, 0};
  return s;
}

kiwi__sink kiwi__sink_buffer(char *buffer, size_t capacity) {
  kiwi__sink s = {NULL, buffer, capacity, 0};
  return s;
}

static void kiwi__sink_write(kiwi__sink *s, const char *bytes, size_t count) {
  if (s->file != NULL) {
    (void)fwrite(bytes, 1, count, s->file); /* errors: ferror at the end */
    s->length += count;
    return;
  }
  for (size_t k = 0; k < count; ++k, ++s->length) {
    if (s->length + 1 < s->capacity) { /* room kept for the caller's NUL */
      s->at[s->length] = bytes[k];
    }
  }
}

void kiwi__sink_printf(kiwi__sink *s, const char *format, ...) {
  char piece[256];
  va_list args;
  va_start(args, format);
  int written = vsnprintf(piece, sizeof piece, format, args);
  va_end(args);
  size_t count = written > 0 ? (size_t)written : 0;
  if (count >= sizeof piece) {
    count = sizeof piece - 1; /* never: the pieces are short */
  }
  kiwi__sink_write(s, piece, count);
}

void kiwi__sink_puts(kiwi__sink *s, const char *text) {
  kiwi__sink_write(s, text, strlen(text));
}

void kiwi__json_write_string(kiwi__sink *s, const char *text) {
  kiwi__sink_write(s, "\"", 1);
  for (const unsigned char *c = (const unsigned char *)text; *c != '\0'; ++c) {
    if (*c == '"' || *c == '\\') {
      kiwi__sink_printf(s, "\\%c", *c);
    } else if (*c < 0x20) {
      kiwi__sink_printf(s, "\\u%04x", *c);
    } else {
      kiwi__sink_write(s, (const char *)c, 1);
    }
  }
  kiwi__sink_write(s, "\"", 1);
}

void kiwi__json_write_number(kiwi__sink *s, double value) {
  if (isfinite(value)) {
    kiwi__sink_printf(s, "%.17g", value);
  } else if (isinf(value)) { /* JSON has no infinity: a string keeps the sign */
    kiwi__sink_puts(s, value > 0.0 ? "\"inf\"" : "\"-inf\"");
  } else {
    kiwi__sink_puts(s, "null");
  }
}
