/*
 * One number from the command line, a table field or a live command: all
 * of the text must be a finite decimal number, read by the library's
 * strict, locale-independent parser (no hexadecimal, no "inf", no spaces),
 * as every other reader reads numbers.
 */
#include <string.h>

#include "cli.h"
#include "base/decimal.h"

int cli_number(const char *text, double *value) {
  return kiwi__parse_decimal(text, strlen(text), value);
}

int cli_decimal(const char *text, size_t length, double *value) {
  return kiwi__parse_decimal(text, length, value);
}
