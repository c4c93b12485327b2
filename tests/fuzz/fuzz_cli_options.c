/*
 * libFuzzer harness: the kiwi program's option parser (cli_parse),
 * for a command whose option groups and formats the first three bytes
 * choose; the rest is the argument vector, NUL-separated. Every input
 * must give -1 (parsed: run the command), 0 (help) or the usage status 2,
 * never a crash or a read past argv; a parsed --format must be one the
 * command accepts.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_ARGS = 64 };

static int no_run(const cli_options *options) {
  (void)options;
  return KIWI_EXIT_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 3) {
    return 0;
  }
  cli_command command = {"fuzz",
                         "a command for the fuzzer",
                         "usage: kiwi fuzz [options]\n",
                         (unsigned)(data[2] & 7) | KIWI_FORMAT_TEXT,
                         KIWI_FORMAT_TEXT,
                         (unsigned)data[0] | ((unsigned)(data[1] & 3) << 8),
                         no_run,
                         0};
  /* a private, NUL-terminated copy, cut into arguments at each NUL */
  char *text = malloc(size - 3 + 1);
  if (text == NULL) {
    return 0;
  }
  memcpy(text, data + 3, size - 3);
  text[size - 3] = '\0';
  char *argv[MAX_ARGS + 2];
  int argc = 0;
  argv[argc++] = (char *)"fuzz";
  for (size_t at = 0; at < size - 3 && argc < MAX_ARGS;
       at += strlen(text + at) + 1) {
    argv[argc++] = text + at;
  }
  argv[argc] = NULL;
  cli_options options;
  int status = cli_parse(&command, argc, argv, &options);
  if (status != -1 && status != KIWI_EXIT_OK && status != KIWI_EXIT_USAGE) {
    abort();
  }
  if (status == -1 && (options.format & command.formats) == 0) {
    abort();
  }
  free(text);
  return 0;
}
