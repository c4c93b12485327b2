/*
 * Private: strict, locale-independent reading of decimal numbers.
 */
#ifndef KIWI_SRC_DECIMAL_H
#define KIWI_SRC_DECIMAL_H

#include <stddef.h>

/*
 * Reads the `length` bytes at `text` as a decimal number
 * [+-]digits[.digits][(e|E)[+-]digits] (digits may be empty on one side of
 * the point, not both). Nothing else is accepted: no spaces, no hex, no
 * "nan" or "inf". Any length is read (the text is copied on the heap past
 * 127 bytes). The result does not depend on the process locale.
 * Returns 0 and stores the value, or -1 if the text is not such a number or
 * its value overflows a double.
 */
int kiwi__parse_decimal(const char *text, size_t length, double *value);

#endif /* KIWI_SRC_DECIMAL_H */
