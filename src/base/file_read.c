/*
 * Whole-file reading for the parameter and system readers. Input files are
 * small by nature; the limit keeps a wrong path (a disk image, /dev/zero)
 * from exhausting memory.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/error.h"
#include "base/file_read.h"
#include "base/open_regular.h"

int kiwi__read_file(const char *path, size_t limit, const char *what,
                    char **text, size_t *length, kiwi_error *err) {
  *text = NULL;
  *length = 0;
  char name[KIWI__NAME_ROOM];
  const char *shown = kiwi__display_name(name, sizeof name, path);
  int not_regular = 0;
  FILE *file = kiwi__open_regular(path, &not_regular);
  if (file == NULL) {
    return not_regular
               ? kiwi__fail(err, KIWI_EIO, "%s: %s", shown, KIWI__NOT_REGULAR)
               : kiwi__fail(err, KIWI_EIO, "%s: cannot open: %s", shown,
                            strerror(errno));
  }
  /* Room for what the file says it holds, grown as reading finds more, up
   * to one byte more than the limit (which tells an over-long file from a
   * full one): not the limit itself, 64 MiB for every small JSON file. */
  struct stat info;
  size_t hint = fstat(fileno(file), &info) == 0 && info.st_size > 0
                    ? (size_t)info.st_size
                    : 0;
  size_t capacity = hint < limit ? hint + 1 : limit + 1;
  capacity = capacity < 4096 ? (limit + 1 < 4096 ? limit + 1 : 4096) : capacity;
  char *buffer = malloc(capacity);
  size_t got = 0;
  int failed = buffer == NULL;
  while (!failed) {
    got += fread(buffer + got, 1, capacity - got, file);
    if (ferror(file) || got < capacity || capacity == limit + 1) {
      failed = ferror(file);
      break;
    }
    size_t grown = capacity > (limit + 1) / 2 ? limit + 1 : 2 * capacity;
    char *bigger = realloc(buffer, grown);
    if (bigger == NULL) {
      break; /* what fits is read; an allocation failure is said below */
    }
    buffer = bigger;
    capacity = grown;
  }
  int saved = errno;
  fclose(file);
  if (buffer == NULL || (got == capacity && capacity < limit + 1)) {
    free(buffer);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu bytes", shown,
                      2 * capacity);
  }
  if (failed) {
    free(buffer);
    return kiwi__fail(err, KIWI_EIO, "%s: cannot read: %s", shown,
                      strerror(saved));
  }
  if (got > limit) {
    free(buffer);
    return kiwi__fail(err, KIWI_EPARSE, "%s: larger than %zu bytes: not a %s",
                      shown, limit, what);
  }
  *text = buffer;
  *length = got;
  return KIWI_OK;
}

int kiwi__load_file(void *out, const char *path, size_t limit, const char *what,
                    kiwi__parse_fn parse, const char *who, kiwi_error *err) {
  if (out == NULL || path == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      out == NULL ? "out" : "path");
  }
  char *text = NULL;
  size_t length = 0;
  int status = kiwi__read_file(path, limit, what, &text, &length, err);
  if (status == KIWI_OK) {
    status = parse(out, text, length, path, err);
  }
  free(text);
  return status;
}
