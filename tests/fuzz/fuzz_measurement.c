/*
 * libFuzzer harness: the measured-data reader (kiwi_measurement_parse),
 * in both layouts (the first byte chooses: the Robotino 2 logs' or a plain
 * CSV). Every input must give either a measurement whose times increase
 * strictly and whose values are finite, or a status with a message.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0) {
    return 0;
  }
  kiwi_measurement_format robotino = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
  const kiwi_measurement_format *format = (data[0] & 1u) ? &robotino : NULL;
  kiwi_measurement *m = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_measurement_parse(&m, (const char *)data + 1, size - 1,
                                      "fuzz", format, &err);
  if (status != KIWI_OK) {
    if (m != NULL || err.status != status || err.message[0] == '\0') {
      abort();
    }
    return 0;
  }
  size_t rows = kiwi_measurement_rows(m), columns = kiwi_measurement_columns(m);
  const double *t = kiwi_measurement_time(m);
  if (rows == 0 || columns == 0) {
    abort();
  }
  for (size_t i = 0; i < rows; ++i) {
    if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) {
      abort();
    }
  }
  for (size_t k = 0; k < columns; ++k) {
    const double *v = kiwi_measurement_values(m, k);
    for (size_t i = 0; i < rows; ++i) {
      if (!isfinite(v[i])) {
        abort();
      }
    }
    size_t index = columns;
    if (kiwi_measurement_find(m, kiwi_measurement_name(m, k), &index, NULL) !=
            KIWI_OK ||
        index > k) {
      abort();
    }
  }
  kiwi_measurement_free(m);
  return 0;
}
