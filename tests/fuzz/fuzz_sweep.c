/*
 * libFuzzer harness: the sweep specification reader (kiwi_sweep_parse) on
 * the built-in Ethon (an input with a "params" or "data" key is passed
 * over: the harness reads no files), then its first sample. Every input must
 * give either a sweep whose columns are named and whose first row computes with
 * a sample status, or a status with a message.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "kiwi.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  for (size_t k = 0; k + 6 <= size; ++k) {
    if (memcmp(data + k, "\"data\"", 6) == 0 ||
        (k + 8 <= size && memcmp(data + k, "\"params\"", 8) == 0)) {
      return 0; /* no file reading from fuzzed names */
    }
  }
  kiwi_sweep *s = NULL;
  kiwi_error err = KIWI_ERROR_INIT;
  int status = kiwi_sweep_parse(&s, (const char *)data, size, "fuzz", &err);
  if (status != KIWI_OK) {
    if (s != NULL || err.status != status || err.message[0] == '\0') {
      abort();
    }
    return 0;
  }
  size_t columns = kiwi_sweep_column_count(s);
  if (kiwi_sweep_sample_count(s) == 0 || kiwi_sweep_varied_count(s) > columns ||
      kiwi_sweep_column_name(s, columns) != NULL) {
    abort();
  }
  for (size_t k = 0; k < columns; ++k) {
    const char *name = kiwi_sweep_column_name(s, k);
    if (name == NULL || name[0] == '\0') {
      abort();
    }
  }
  double *row = malloc((columns + 1) * sizeof(double));
  int own = 1;
  if (row == NULL ||
      kiwi_sweep_sample(s, 0, row, columns + 1, &own, &err) != KIWI_OK ||
      own > 0) {
    abort();
  }
  for (size_t k = 0; k < kiwi_sweep_varied_count(s); ++k) {
    if (isnan(row[k]) && own == KIWI_OK) {
      abort(); /* a varied value is always there */
    }
  }
  free(row);
  kiwi_sweep_free(s);
  return 0;
}
