/*
 * Runs a fuzz harness over files and directories of saved inputs (the
 * seed corpus and every crash the fuzzer ever found), without libFuzzer:
 * the regression test of each harness in ordinary builds.
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int replay_file(const char *path) {
  FILE *file = fopen(path, "rb");
  if (file == NULL) {
    fprintf(stderr, "replay: %s: cannot open\n", path);
    return 1;
  }
  size_t capacity = 4096, size = 0, got;
  uint8_t *data = malloc(capacity);
  while (data != NULL &&
         (got = fread(data + size, 1, capacity - size, file)) > 0) {
    size += got;
    if (size == capacity) {
      uint8_t *bigger = realloc(data, 2 * capacity);
      if (bigger == NULL) {
        free(data);
        data = NULL;
        break;
      }
      data = bigger;
      capacity *= 2;
    }
  }
  fclose(file);
  if (data == NULL) {
    fprintf(stderr, "replay: %s: out of memory\n", path);
    return 1;
  }
  LLVMFuzzerTestOneInput(data, size);
  free(data);
  return 0;
}

int main(int argc, char **argv) {
  size_t count = 0;
  int failed = 0;
  for (int a = 1; a < argc; ++a) {
    struct stat info;
    if (stat(argv[a], &info) != 0) {
      fprintf(stderr, "replay: %s: no such file or directory\n", argv[a]);
      return 1;
    }
    if (!S_ISDIR(info.st_mode)) {
      failed |= replay_file(argv[a]);
      ++count;
      continue;
    }
    DIR *dir = opendir(argv[a]);
    if (dir == NULL) {
      fprintf(stderr, "replay: %s: cannot open\n", argv[a]);
      return 1;
    }
    for (struct dirent *entry; (entry = readdir(dir)) != NULL;) {
      if (entry->d_name[0] == '.') {
        continue;
      }
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", argv[a], entry->d_name);
      failed |= replay_file(path);
      ++count;
    }
    closedir(dir);
  }
  printf("replayed %zu inputs\n", count);
  return failed;
}
