/*
 * One number from the command line or a table field: all of the text must
 * be a finite decimal (or C hexadecimal) floating-point number.
 */
#include <math.h>
#include <stdlib.h>

#include "cli.h"

int kiwi_cli_number(const char *text, double *value) {
  char *end = NULL;
  *value = strtod(text, &end);
  return (end != text && *end == '\0' && isfinite(*value)) ? 0 : -1;
}
