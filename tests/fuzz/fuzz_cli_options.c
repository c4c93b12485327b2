/*
 * libFuzzer harness: the kiwi program's option parser (cli_parse) and
 * its generated help, for a command whose table is every kind of entry
 * (text, number, count, flag, word, choice, format, required, an
 * alternative pair, a positional argument); the first two bytes choose
 * the command's formats and how many of the entries it has, the rest is
 * the argument vector, NUL-separated. Every input must give -1 (parsed:
 * run the command), 0 (help) or the usage status 2, never a crash or a
 * read past argv; a parsed --format must be one the command accepts.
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

static const cli_option fuzz_options[] = {
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("the format"),
    CLI_OPT_FREQUENCIES,
    CLI_OPT_TS(0, "sampling"),
    CLI_OPT_METHOD("M", "method"),
    CLI_OPT_PREWARP("prewarp"),
    CLI_OPT_RESPONSE_GRID,
    CLI_OPT_INPUT_TABLE(0, "table"),
    CLI_OPT_HOLD,
    CLI_OPT_EXTENDED,
    CLI_WORD("--form", "F", form, cli_forms, "--form is, not", 0, "form"),
    CLI_OPT_STARTS("starts"),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_FREE("required last, so that most inputs reach the checks"),
};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 2) {
    return 0;
  }
  size_t all = sizeof fuzz_options / sizeof fuzz_options[0];
  cli_command command = {
      .name = "fuzz",
      .summary = "a command for the fuzzer",
      .positional = (data[1] & 0x80) ? "SPEC.json" : NULL,
      .intro = "A paragraph.\n\n  as written\n\nAnother.",
      .options = fuzz_options,
      .option_count = (size_t)(data[1] & 0x7f) % (all + 1),
      .formats = (unsigned)(data[0] & 7) | KIWI_FORMAT_TEXT,
      .default_format = KIWI_FORMAT_TEXT,
      .flags = (data[0] & 8) ? CLI_STDIN_COMMANDS : 0u,
      .run = no_run,
  };
  const uint8_t *args = data + 2;
  size_t length = size - 2;
  /* a private, NUL-terminated copy, cut into arguments at each NUL */
  char *text = malloc(length + 1);
  if (text == NULL) {
    return 0;
  }
  memcpy(text, args, length);
  text[length] = '\0';
  char *argv[MAX_ARGS + 2];
  int argc = 0;
  argv[argc++] = (char *)"fuzz";
  for (size_t at = 0; at < length && argc < MAX_ARGS;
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
  if (data[0] & 16) { /* the generated help of the same table */
    FILE *sink = fopen("/dev/null", "w");
    if (sink != NULL) {
      cli_usage(&command, sink);
      fclose(sink);
    }
  }
  free(text);
  return 0;
}
