/*
 * Private: opening an input file that is a regular file, for the library's
 * readers and the kiwi program's (compiled into both; no other part of the
 * library is needed).
 */
#ifndef KIWI_SRC_OPEN_REGULAR_H
#define KIWI_SRC_OPEN_REGULAR_H

#include <stdio.h>

/* What to say of a path that is not a regular file. */
#define KIWI__NOT_REGULAR                                                      \
  "not a regular file (a folder, a FIFO or a device): give a file"

/*
 * `path` opened for reading ("rb") if it is a regular file. The open does
 * not block, so a FIFO without a writer cannot hang it; a folder, a FIFO or
 * a device gives NULL with *not_regular = 1; any other failure NULL with
 * errno set.
 */
FILE *kiwi__open_regular(const char *path, int *not_regular);

#endif /* KIWI_SRC_OPEN_REGULAR_H */
