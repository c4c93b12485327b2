/*
 * Opening a regular file without blocking on a FIFO (see open_regular.h).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/open_regular.h"

FILE *kiwi__open_regular(const char *path, int *not_regular) {
  *not_regular = 0;
  int fd = open(path, O_RDONLY | O_NONBLOCK);
  if (fd < 0) {
    return NULL;
  }
  struct stat info;
  if (fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    int saved = errno;
    close(fd);
    *not_regular = 1;
    errno = saved;
    return NULL;
  }
  int flags = fcntl(fd, F_GETFL);
  if (flags != -1) { /* reads of a regular file never block anyway */
    (void)fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  }
  FILE *file = fdopen(fd, "rb");
  if (file == NULL) {
    int saved = errno;
    close(fd);
    errno = saved;
  }
  return file;
}
