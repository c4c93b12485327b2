/*
 * One line of a text input for the program's readers (tables, live
 * commands): grown as needed up to a limit, always read to its end, so that
 * line numbers count what an editor shows.
 */
#include <stdlib.h>

#include "cli.h"

long cli_read_line(FILE *file, char **line, size_t *capacity, size_t limit,
                   int *has_nul) {
  size_t length = 0;
  int too_long = 0;
  *has_nul = 0;
  int c = getc(file);
  if (c == EOF) {
    return -1;
  }
  for (; c != EOF && c != '\n'; c = getc(file)) {
    *has_nul |= c == '\0';
    if (length >= limit) {
      too_long = 1; /* read on to the line's end, keeping nothing */
      continue;
    }
    if (length + 1 >= *capacity) {
      size_t grown = *capacity == 0 ? 256 : 2 * *capacity;
      char *bigger = realloc(*line, grown);
      if (bigger == NULL) {
        return -2;
      }
      *line = bigger;
      *capacity = grown;
    }
    (*line)[length++] = (char)c;
  }
  if (*line == NULL) { /* an empty last line before any allocation */
    *line = malloc(1);
    if (*line == NULL) {
      return -2;
    }
    *capacity = 1;
  }
  if (length > 0 && (*line)[length - 1] == '\r') {
    --length;
  }
  (*line)[length] = '\0';
  return too_long ? -4 : (long)length;
}
