/*
 * libFuzzer harness: the `kiwi sim --input` table reader, on a stream
 * from memory. The first byte picks the number of columns (t and 1 to 4
 * inputs). Accepted tables must have strictly increasing, finite times
 * and finite values.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 2) {
    return 0;
  }
  size_t columns = 2 + data[0] % 4;
  FILE *stream = fmemopen((void *)(uintptr_t)(data + 1), size - 1, "r");
  if (stream == NULL) {
    return 0;
  }
  double *times = NULL, *values = NULL;
  size_t count = 0;
  int status = cli_read_table_stream(stream, "fuzz.csv", columns, &times,
                                     &values, &count);
  fclose(stream);
  if (status == KIWI_EXIT_OK) {
    if (count == 0 || times == NULL || values == NULL) {
      abort();
    }
    for (size_t k = 0; k < count; ++k) {
      if (!(times[k] - times[k] == 0.0) ||
          (k > 0 && !(times[k] > times[k - 1]))) {
        abort();
      }
      for (size_t j = 0; j + 1 < columns; ++j) {
        double v = values[k * (columns - 1) + j];
        if (!(v - v == 0.0)) {
          abort();
        }
      }
    }
  } else if (times != NULL || values != NULL) {
    abort();
  }
  free(times);
  free(values);
  return 0;
}
