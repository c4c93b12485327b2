/*
 * libFuzzer harness: the measured-data reader (kiwi_measurement_parse) in
 * any layout the format can describe: the first two bytes choose the
 * Robotino 2 logs' layout, a plain CSV, or one of their own (delimiter
 * sniffed or ',' ';' '\t'; 1 to 4 header rows; the name and unit rows
 * among them; the time column's name; a time scale from the unit row,
 * microseconds, or 1e300, whose products overflow). Every input must give
 * either a measurement whose times increase strictly and whose values are
 * finite, or a status with a message.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 2) {
    return 0;
  }
  kiwi_measurement_format robotino = KIWI_MEASUREMENT_FORMAT_ROBOTINO2;
  kiwi_measurement_format own = KIWI_MEASUREMENT_FORMAT_INIT;
  static const char delimiters[4] = {0, ',', ';', '\t'};
  static const char *const times[4] = {"t", "time", "Time", "t_ms"};
  static const double scales[4] = {0.0, 1.0, 1e-6, 1e300};
  unsigned a = data[0], b = data[1];
  own.delimiter = delimiters[a & 3u];
  own.header_rows = 1 + ((a >> 2) & 3u);
  own.name_row = (b & 3u) % (own.header_rows + 1); /* 0: the last */
  own.unit_row = ((b >> 2) & 3u) % (own.header_rows + 1);
  own.time_column = times[(b >> 4) & 3u];
  own.time_scale = scales[(b >> 6) & 3u];
  const kiwi_measurement_format *format = (a >> 4) == 0   ? NULL
                                          : (a >> 4) == 1 ? &robotino
                                                          : &own;
  kiwi_measurement *m = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_measurement_parse(&m, (const char *)data + 2, size - 2,
                                      "fuzz", format, &err);
  if (status != KIWI_OK) {
    if (m != NULL || err.status != status || err.message[0] == '\0') {
      abort();
    }
    return 0;
  }
  size_t rows = kiwi_measurement_row_count(m),
         columns = kiwi_measurement_column_count(m);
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
