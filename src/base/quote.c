/*
 * The one quoting policy for untrusted text in messages (base/quote.h):
 * whatever a file, a name or a command line brought in is shown, never
 * replayed to the terminal (escape sequences) or left to break a line (CR,
 * NUL) or a quoted string.
 */
#include <stddef.h>
#include <string.h>

#include "base/quote.h"

/* 1 if byte c is shown as itself: printable ASCII but the backslash and
 * the quotes, which would make the escaping ambiguous. */
static int kiwi__plain(unsigned char c) {
  return c >= 0x20 && c < 0x7f && c != '\\' && c != '\'' && c != '"';
}

static size_t kiwi__shown_width(unsigned char c) {
  return kiwi__plain(c) ? 1 : 4;
}

static size_t kiwi__put(char *dst, size_t at, unsigned char c) {
  static const char hex[] = "0123456789abcdef";
  if (kiwi__plain(c)) {
    dst[at++] = (char)c;
  } else {
    dst[at++] = '\\';
    dst[at++] = 'x';
    dst[at++] = hex[c >> 4];
    dst[at++] = hex[c & 15];
  }
  return at;
}

size_t kiwi__escape_into(char *dst, size_t capacity, size_t at,
                         const char *text, size_t length, size_t reserve) {
  size_t k = 0;
  /* a byte goes in while it, a "..." after it and `reserve` bytes fit */
  for (; k < length; ++k) {
    unsigned char c = (unsigned char)text[k];
    if (at + kiwi__shown_width(c) + 3 + reserve >= capacity) {
      break;
    }
    at = kiwi__put(dst, at, c);
  }
  if (k < length) {
    memcpy(dst + at, "...", 3);
    at += 3;
  }
  return at;
}

char *kiwi__quote(char *dst, size_t cap, const char *text, size_t length) {
  if (cap < KIWI__QUOTE_MIN) {
    if (cap > 0) {
      dst[0] = '\0';
    }
    return dst;
  }
  size_t at = kiwi__escape_into(dst, cap, 0, text, length, 0);
  dst[at] = '\0';
  return dst;
}

char *kiwi__display_name(char *dst, size_t cap, const char *name) {
  if (cap < KIWI__QUOTE_MIN) {
    if (cap > 0) {
      dst[0] = '\0';
    }
    return dst;
  }
  size_t length = strlen(name), room = cap - 1, shown = 0;
  for (size_t k = 0; k < length; ++k) {
    shown += kiwi__shown_width((unsigned char)name[k]);
  }
  size_t at = 0;
  if (shown <= room) {
    for (size_t k = 0; k < length; ++k) {
      at = kiwi__put(dst, at, (unsigned char)name[k]);
    }
    dst[at] = '\0';
    return dst;
  }
  /* too long: both ends (the folder and the file) around "..." */
  size_t head = 0, head_width = 0, half = (room - 3) / 2;
  while (head < length &&
         head_width + kiwi__shown_width((unsigned char)name[head]) <= half) {
    head_width += kiwi__shown_width((unsigned char)name[head++]);
  }
  size_t tail = length, tail_width = 0;
  while (tail > head &&
         head_width + tail_width +
                 kiwi__shown_width((unsigned char)name[tail - 1]) <=
             room - 3) {
    tail_width += kiwi__shown_width((unsigned char)name[--tail]);
  }
  for (size_t k = 0; k < head; ++k) {
    at = kiwi__put(dst, at, (unsigned char)name[k]);
  }
  memcpy(dst + at, "...", 3);
  at += 3;
  for (size_t k = tail; k < length; ++k) {
    at = kiwi__put(dst, at, (unsigned char)name[k]);
  }
  dst[at] = '\0';
  return dst;
}
