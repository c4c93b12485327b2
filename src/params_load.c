/*
 * Loading a parameter file from disk: the whole file is read into memory
 * (it is bounded by KIWI_PARAMS_MAX_FILE_SIZE) and handed to the parser.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "params_internal.h"

int kiwi_params_load(kiwi_params **out, const char *path, kiwi_error *err) {
  if (out == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_params_load: out is NULL");
  }
  *out = NULL;
  if (path == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_params_load: path is NULL");
  }
  FILE *file = fopen(path, "rb");
  if (file == NULL) {
    return kiwi__fail(err, KIWI_EIO, "%s: cannot open: %s", path,
                      strerror(errno));
  }
  /* One byte more than the limit tells an over-long file from a full one. */
  size_t capacity = KIWI_PARAMS_MAX_FILE_SIZE + 1;
  char *text = malloc(capacity);
  if (text == NULL) {
    fclose(file);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu bytes", path,
                      capacity);
  }
  size_t length = fread(text, 1, capacity, file);
  int failed = ferror(file);
  int saved = errno;
  fclose(file);
  int status;
  if (failed) {
    status = kiwi__fail(err, KIWI_EIO, "%s: cannot read: %s", path,
                        strerror(saved));
  } else if (length > KIWI_PARAMS_MAX_FILE_SIZE) {
    status = kiwi__fail(err, KIWI_EPARSE,
                        "%s: larger than %u bytes: not a parameter file", path,
                        KIWI_PARAMS_MAX_FILE_SIZE);
  } else {
    status = kiwi_params_parse(out, text, length, path, err);
  }
  free(text);
  return status;
}
