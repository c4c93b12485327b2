/*
 * The one quoting policy for untrusted text shown in messages, used by
 * the library and the kiwi program alike: printable ASCII as itself; any
 * other byte (control bytes, escape sequences, CR, NUL, bytes above 0x7e)
 * and the backslash and both quotes as \xNN; a cut marked with "...".
 */
#ifndef KIWI_BASE_QUOTE_H
#define KIWI_BASE_QUOTE_H

#include <stddef.h>

/* The smallest buffer the quoting functions write into (bytes): one
 * escaped byte, "..." and the NUL. Smaller ones get "" (or nothing). */
#define KIWI__QUOTE_MIN 8

/* The escaped bytes of text (length of them) into dst from offset `at`,
 * as many as fit in capacity with "..." after them and `reserve` bytes
 * (a closing quote, the NUL) still free; returns the offset after them.
 * No NUL is written. */
size_t kiwi__escape_into(char *dst, size_t capacity, size_t at,
                         const char *text, size_t length, size_t reserve);

/* text (length bytes) escaped into dst (capacity cap), cut with "..." to
 * fit. Returns dst. */
char *kiwi__quote(char *dst, size_t cap, const char *text, size_t length);

/* Room for a file name in messages, bytes: a message (1023 bytes) keeps
 * "NAME:LINE: PARAMETER: reason" whatever the name. */
#define KIWI__NAME_ROOM 257

/* A file name for messages into dst (cap >= KIWI__QUOTE_MIN bytes,
 * KIWI__NAME_ROOM usually): escaped, and when longer than cap - 1
 * shortened in the middle with "...", so that its ends, the folder and
 * the file, stay. Returns dst. */
char *kiwi__display_name(char *dst, size_t cap, const char *name);

#endif /* KIWI_BASE_QUOTE_H */
