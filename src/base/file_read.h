/*
 * Private: reading a whole, bounded input file into memory.
 */
#ifndef KIWI_SRC_FILE_READ_H
#define KIWI_SRC_FILE_READ_H

#include <stddef.h>

#include "kiwi/status.h"

/*
 * Reads the regular file at `path` into a new buffer (*text, *length; the
 * caller frees *text). A file longer than `limit` bytes is refused with
 * KIWI_EPARSE ("PATH: larger than LIMIT bytes: not a WHAT"); one that cannot
 * be opened or read, or is not a regular file, gives KIWI_EIO with the
 * reason.
 */
int kiwi__read_file(const char *path, size_t limit, const char *what,
                    char **text, size_t *length, kiwi_error *err);

/* A parser of a whole text into a new object at *out (out points to the
 * caller's handle: a kiwi_params ** or kiwi_lti **). */
typedef int (*kiwi__parse_fn)(void *out, const char *text, size_t length,
                              const char *source, kiwi_error *err);

/*
 * The one file loader: checks out and path (KIWI_EARG naming `who`), reads
 * the file with kiwi__read_file and hands it to `parse` with the path as
 * the source. The caller has set its handle to NULL.
 */
int kiwi__load_file(void *out, const char *path, size_t limit, const char *what,
                    kiwi__parse_fn parse, const char *who, kiwi_error *err);

#endif /* KIWI_SRC_FILE_READ_H */
