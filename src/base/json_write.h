/*
 * The one JSON writer of the library and the kiwi program: text into a
 * sink (a FILE, or a caller's buffer that counts every byte so that a
 * buffer too small, or none, still yields the length needed, as snprintf
 * does), strings escaped as JSON needs, numbers as %.17g (which reads back
 * to the same double) and non-finite values in the documented spellings:
 * an infinity as the string "inf" or "-inf", a NaN as null.
 */
#ifndef KIWI_BASE_JSON_WRITE_H
#define KIWI_BASE_JSON_WRITE_H

#include <stddef.h>
#include <stdio.h>

#include "base/error.h"

typedef struct kiwi__sink {
  FILE *file; /* not NULL: the text goes there */
  char *at;   /* else into at[0..capacity), NUL not written */
  size_t capacity;
  size_t length; /* bytes put so far, written or not */
} kiwi__sink;

/* A sink writing to `file`. */
kiwi__sink kiwi__sink_file(FILE *file);

/* A sink writing into buffer (capacity bytes; NULL with 0: count only). */
kiwi__sink kiwi__sink_buffer(char *buffer, size_t capacity);

/* Appends formatted text (short pieces: a number, a key, punctuation;
 * at most 255 bytes). */
void kiwi__sink_printf(kiwi__sink *s, const char *format, ...)
    KIWI__PRINTF(2, 3);

/* Appends text as it is. */
void kiwi__sink_puts(kiwi__sink *s, const char *text);

/* A JSON string: quotes, '"' and '\' escaped, control bytes as \u00XX. */
void kiwi__json_write_string(kiwi__sink *s, const char *text);

/* A JSON number: %.17g; "inf" / "-inf" for infinities, null for NaN. */
void kiwi__json_write_number(kiwi__sink *s, double value);

#endif /* KIWI_BASE_JSON_WRITE_H */
