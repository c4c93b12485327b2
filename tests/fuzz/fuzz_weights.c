/*
 * libFuzzer harness: the weights files of kiwi lqr, kalman and body-law
 * (--weights W.json), read by kiwi_matrix_load_json: "Q" 2 x 2, "R" 1 x 1
 * and "N" 2 x 1, each optional, and "Qn" required. The input goes through
 * a file (the reader's own path: size limit, regular-file check), one per
 * process, rewritten for each input. Every read must give a finite matrix
 * of its shape, a missing member said as such, or a status with a message.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "kiwi.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The harness's file: made once, removed at exit. */
static char kiwi_fuzz_path[64];

static void kiwi_fuzz_remove(void) { unlink(kiwi_fuzz_path); }

static int kiwi_fuzz_write(const uint8_t *data, size_t size) {
  if (kiwi_fuzz_path[0] == '\0') {
    snprintf(kiwi_fuzz_path, sizeof kiwi_fuzz_path,
             "/tmp/kiwi-fuzz-weights-XXXXXX");
    int fd = mkstemp(kiwi_fuzz_path);
    if (fd < 0) {
      abort();
    }
    close(fd);
    atexit(kiwi_fuzz_remove);
  }
  FILE *file = fopen(kiwi_fuzz_path, "wb");
  if (file == NULL || fwrite(data, 1, size, file) != size ||
      fclose(file) != 0) {
    abort();
  }
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  kiwi_fuzz_write(data, size);
  static const char *const keys[4] = {"Q", "R", "N", "Qn"};
  static const size_t rows[4] = {2, 1, 2, 1}, cols[4] = {2, 1, 1, 1};
  for (int k = 0; k < 4; ++k) {
    double out[4] = {(double)NAN, (double)NAN, (double)NAN, (double)NAN};
    int found = -1;
    kiwi_error err = KIWI_ERROR_INIT;
    int status =
        kiwi_matrix_load_json(kiwi_fuzz_path, keys[k], rows[k], cols[k], out, 4,
                              k < 3 ? &found : NULL, &err);
    if (status != KIWI_OK) {
      if (err.status != status || err.message[0] == '\0') {
        abort();
      }
      continue;
    }
    if (k < 3 && found != 0 && found != 1) {
      abort();
    }
    for (size_t i = 0; (k == 3 || found == 1) && i < rows[k] * cols[k]; ++i) {
      if (!isfinite(out[i])) {
        abort();
      }
    }
  }
  return 0;
}
