/*
 * Decimal numbers for the parameter-file and other readers. strtod alone
 * would accept "nan", "inf", hex floats and leading spaces, and would read
 * "0.294" as 0 under a locale whose decimal point is ','; so the grammar is
 * checked here and the conversion runs under the "C" numeric locale of this
 * thread only (uselocale), which keeps the library reentrant.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/decimal.h"

/* Numbers up to this length are copied on the stack; longer ones (a 1
 * followed by 200 zeros is a valid number) on the heap. */
#define KIWI__DECIMAL_STACK 128

static size_t kiwi__digits(const char *text, size_t length, size_t at) {
  size_t start = at;
  while (at < length && text[at] >= '0' && text[at] <= '9') {
    ++at;
  }
  return at - start;
}

static int kiwi__decimal_grammar(const char *text, size_t length) {
  size_t at = 0;
  if (at < length && (text[at] == '+' || text[at] == '-')) {
    ++at;
  }
  size_t whole = kiwi__digits(text, length, at);
  at += whole;
  size_t fraction = 0;
  if (at < length && text[at] == '.') {
    ++at;
    fraction = kiwi__digits(text, length, at);
    at += fraction;
  }
  if (whole + fraction == 0) {
    return 0;
  }
  if (at < length && (text[at] == 'e' || text[at] == 'E')) {
    ++at;
    if (at < length && (text[at] == '+' || text[at] == '-')) {
      ++at;
    }
    size_t exponent = kiwi__digits(text, length, at);
    if (exponent == 0) {
      return 0;
    }
    at += exponent;
  }
  return at == length;
}

int kiwi__parse_decimal(const char *text, size_t length, double *value) {
  if (length == 0 || length == (size_t)-1 ||
      !kiwi__decimal_grammar(text, length)) {
    return -1;
  }
  char small[KIWI__DECIMAL_STACK];
  char *copy = length < sizeof small ? small : malloc(length + 1);
  if (copy == NULL) {
    return -1;
  }
  memcpy(copy, text, length);
  copy[length] = '\0';

  /* If no C locale object can be made (out of memory), the thread's own
   * locale is used: still "C" unless the program called setlocale. */
  locale_t c_numeric = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t previous = (locale_t)0;
  if (c_numeric != (locale_t)0) {
    previous = uselocale(c_numeric);
  }
  errno = 0;
  char *end = NULL;
  double parsed = strtod(copy, &end);
  int overflow = errno == ERANGE && isinf(parsed);
  if (c_numeric != (locale_t)0) {
    (void)uselocale(previous);
    freelocale(c_numeric);
  }
  int whole = end == copy + length;
  if (copy != small) {
    free(copy);
  }
  if (!whole || overflow || !isfinite(parsed)) {
    return -1;
  }
  *value = parsed;
  return 0;
}
