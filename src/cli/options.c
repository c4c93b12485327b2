/*
 * Options shared by the kiwi commands, and the mapping from library status
 * to exit status.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const struct {
  const char *name;
  kiwi_cli_format format;
} kiwi_cli_formats[] = {{"text", KIWI_FORMAT_TEXT},
                        {"json", KIWI_FORMAT_JSON},
                        {"csv", KIWI_FORMAT_CSV}};

static int kiwi_cli_usage_error(const kiwi_cli_command *command,
                                const char *what, const char *arg) {
  fprintf(stderr, "kiwi %s: %s '%s'\nTry 'kiwi %s --help'.\n", command->name,
          what, arg, command->name);
  return KIWI_EXIT_USAGE;
}

static int kiwi_cli_set_format(const kiwi_cli_command *command,
                               const char *value, kiwi_cli_options *options) {
  for (size_t k = 0; k < sizeof kiwi_cli_formats / sizeof kiwi_cli_formats[0];
       ++k) {
    if (strcmp(value, kiwi_cli_formats[k].name) == 0 &&
        (command->formats & (unsigned)kiwi_cli_formats[k].format) != 0) {
      options->format = kiwi_cli_formats[k].format;
      return -1;
    }
  }
  return kiwi_cli_usage_error(command, "unsupported --format", value);
}

int kiwi_cli_parse(const kiwi_cli_command *command, int argc, char **argv,
                   kiwi_cli_options *options) {
  options->params_path = NULL;
  options->format = KIWI_FORMAT_TEXT;
  options->help = 0;
  int format_seen = 0;
  for (int i = 1; i < argc; ++i) {
    const char *arg = argv[i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      fputs(command->usage, stdout);
      options->help = 1;
      return KIWI_EXIT_OK;
    }
    if (strncmp(arg, "--", 2) != 0) {
      return kiwi_cli_usage_error(command, "unexpected argument", arg);
    }
    /* --name=value or --name value */
    const char *equals = strchr(arg, '=');
    size_t length = equals != NULL ? (size_t)(equals - arg) : strlen(arg);
    const char *value = equals != NULL ? equals + 1 : NULL;
    int is_params = length == 8 && strncmp(arg, "--params", 8) == 0;
    int is_format = length == 8 && strncmp(arg, "--format", 8) == 0;
    if (!is_params && !is_format) {
      return kiwi_cli_usage_error(command, "unknown option", arg);
    }
    if (value == NULL) {
      if (i + 1 >= argc) {
        return kiwi_cli_usage_error(command, "missing value after", arg);
      }
      value = argv[++i];
    }
    if (is_params) {
      if (options->params_path != NULL) {
        return kiwi_cli_usage_error(command, "option given twice:", "--params");
      }
      if (value[0] == '\0') {
        return kiwi_cli_usage_error(command, "empty file name for", "--params");
      }
      options->params_path = value;
    } else {
      if (format_seen) {
        return kiwi_cli_usage_error(command, "option given twice:", "--format");
      }
      format_seen = 1;
      int status = kiwi_cli_set_format(command, value, options);
      if (status >= 0) {
        return status;
      }
    }
  }
  return -1;
}

int kiwi_cli_fail(const kiwi_error *err, int status) {
  fprintf(stderr, "kiwi: %s\n",
          err->message[0] != '\0' ? err->message : kiwi_strerror(status));
  return status == KIWI_ENUMERIC || status == KIWI_ENOMEM ? KIWI_EXIT_NUMERIC
                                                          : KIWI_EXIT_USAGE;
}

int kiwi_cli_load_params(const kiwi_cli_options *options, kiwi_params **out,
                         kiwi_error *err) {
  if (options->params_path == NULL) {
    return kiwi_params_create_ethon(out, err);
  }
  return kiwi_params_load(out, options->params_path, err);
}

int kiwi_cli_finish(void) {
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fputs("kiwi: cannot write the output\n", stderr);
    return KIWI_EXIT_NUMERIC;
  }
  return KIWI_EXIT_OK;
}
