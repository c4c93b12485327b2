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

#endif /* KIWI_SRC_FILE_READ_H */
