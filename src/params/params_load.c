/*
 * Loading a parameter file from disk: the whole file (at most
 * KIWI_PARAMS_MAX_FILE_SIZE bytes) is read and handed to the parser.
 */
#include <stdlib.h>

#include "base/error.h"
#include "base/file_read.h"
#include "kiwi/params.h"

int kiwi_params_load(kiwi_params **out, const char *path, kiwi_error *err) {
  if (out == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_params_load: out is NULL");
  }
  *out = NULL;
  if (path == NULL) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_params_load: path is NULL");
  }
  char *text = NULL;
  size_t length = 0;
  int status = kiwi__read_file(path, KIWI_PARAMS_MAX_FILE_SIZE,
                               "parameter file", &text, &length, err);
  if (status == KIWI_OK) {
    status = kiwi_params_parse(out, text, length, path, err);
  }
  free(text);
  return status;
}
