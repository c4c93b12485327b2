/*
 * Loading a parameter file from disk: the whole file (at most
 * KIWI_PARAMS_MAX_FILE_SIZE bytes) is read and handed to the parser.
 */
#include <stddef.h>

#include "base/file_read.h"
#include "kiwi/params.h"

static int kiwi__params_parse_into(void *out, const char *text, size_t length,
                                   const char *source, kiwi_error *err) {
  return kiwi_params_parse((kiwi_params **)out, text, length, source, err);
}

int kiwi_params_load(kiwi_params **out, const char *path, kiwi_error *err) {
  if (out != NULL) {
    *out = NULL;
  }
  return kiwi__load_file(out, path, KIWI_PARAMS_MAX_FILE_SIZE, "parameter file",
                         kiwi__params_parse_into, "kiwi_params_load", err);
}
