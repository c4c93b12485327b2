/*
 * The kiwi program's option parser, over each command's own table
 * (option.h), and the loading and exit-status helpers every command uses.
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static int cli_usage_error(const cli_command *command, const char *what,
                           const char *arg) {
  fprintf(stderr, "kiwi %s: %s '%s'\nTry 'kiwi %s --help'.\n", command->name,
          what, arg, command->name);
  return KIWI_EXIT_USAGE;
}

const char *const cli_forms[] = {"filter", "predictor", NULL};
const char *const cli_norms[] = {"h2", "hinf", NULL};
const char *const cli_designs[] = {"pi", "lqi", "lqg", NULL};
const char *const cli_laws[] = {"plant", "pi", "lqi", "lqg", NULL};
const char *const cli_time_units[] = {"s", "ms", "us", NULL};
const char *const cli_subspace_methods[] = {"n4sid", "moesp", NULL};
const char *const cli_delimiters[] = {"comma", "semicolon", "tab", NULL};

/* One of the command's formats into options->format: 0, or -1. */
static int cli_choose_format(const cli_command *command, const char *value,
                             cli_options *options) {
  for (unsigned bit = 1; bit <= KIWI_FORMAT_CSV; bit <<= 1) {
    if ((command->formats & bit) != 0 &&
        strcmp(value, cli_format_name((cli_format)bit)) == 0) {
      options->format = (cli_format)bit;
      return 0;
    }
  }
  return -1;
}

const char *cli_format_name(cli_format format) {
  return format == KIWI_FORMAT_JSON  ? "json"
         : format == KIWI_FORMAT_CSV ? "csv"
                                     : "text";
}

int cli_choose_hold(const char *value, cli_options *options) {
  if (strcmp(value, "zoh") != 0 && strcmp(value, "linear") != 0) {
    return -1;
  }
  options->linear = strcmp(value, "linear") == 0;
  return 0;
}

int cli_choose_method(const char *value, cli_options *options) {
  kiwi_c2d_method method;
  if (kiwi_c2d_method_parse(value, &method, NULL) != KIWI_OK) {
    return -1;
  }
  options->method = value;
  return 0;
}

/* Reads the value of option `e` into *options: -1 to go on, or the exit
 * status of a usage error. */
static int cli_set(const cli_command *command, const cli_option *e,
                   const char *value, cli_options *options) {
  char *base = (char *)options;
  double number = 0.0;
  int bad = 0;
  switch (e->value) {
  case CLI_VALUE_TEXT:
    if (value[0] == '\0') {
      return cli_usage_error(command, e->need, e->name);
    }
    memcpy(base + e->field, &value, sizeof value);
    break;
  case CLI_VALUE_NUMBER:
  case CLI_VALUE_COUNT:
    bad = cli_number(value, &number) != 0 || number < e->lo ||
          (e->open && number == e->lo) || number > e->hi ||
          (e->value == CLI_VALUE_COUNT && number != floor(number));
    if (!bad && e->value == CLI_VALUE_COUNT) {
      size_t count = (size_t)number;
      memcpy(base + e->field, &count, sizeof count);
    } else if (!bad) {
      memcpy(base + e->field, &number, sizeof number);
    }
    break;
  case CLI_VALUE_FLAG: {
    const int one = 1;
    memcpy(base + e->field, &one, sizeof one);
    if (e->flags & CLI_EXTENDED) { /* an effect of the extended model */
      options->extended = 1;
    }
    break;
  }
  case CLI_VALUE_WORD: {
    size_t k = 0;
    while (e->words[k] != NULL && strcmp(e->words[k], value) != 0) {
      ++k;
    }
    bad = e->words[k] == NULL;
    if (!bad) {
      memcpy(base + e->field, &value, sizeof value);
    }
    break;
  }
  case CLI_VALUE_CHOICE:
    bad = e->choose(value, options) != 0;
    break;
  case CLI_VALUE_FORMAT:
    bad = cli_choose_format(command, value, options) != 0;
    break;
  }
  if (bad) {
    return cli_usage_error(command, e->need, value);
  }
  if (e->has != CLI_NO_FLAG) {
    const int one = 1;
    memcpy(base + e->has, &one, sizeof one);
  }
  return -1;
}

/* "kiwi NAME: --opt ARG is required", for a required option not given. */
static int cli_missing(const cli_command *command, const char *name,
                       const char *arg) {
  fprintf(stderr, "kiwi %s: %s%s%s is required\nTry 'kiwi %s --help'.\n",
          command->name, name, arg != NULL ? " " : "", arg != NULL ? arg : "",
          command->name);
  return KIWI_EXIT_USAGE;
}

/* Combinations the table cannot express. */
static int cli_check(const cli_command *command, const cli_options *options) {
  if (options->params_path != NULL && options->system_path != NULL) {
    return cli_usage_error(command,
                           "give one of --params and --system, "
                           "not both:",
                           "--system");
  }
  const char *model = options->system_path != NULL ? options->system_path
                                                   : options->params_path;
  int model_stdin = model != NULL && strcmp(model, "-") == 0;
  if (model_stdin && options->input_path != NULL &&
      strcmp(options->input_path, "-") == 0) {
    return cli_usage_error(command,
                           "standard input can be one file only, not "
                           "both the model and",
                           "--input -");
  }
  if (model_stdin && (command->flags & CLI_STDIN_COMMANDS)) {
    return cli_usage_error(command,
                           "kiwi live reads its commands from standard "
                           "input; give the model as a file, not",
                           "-");
  }
  int range = options->has_w_min || options->has_w_max;
  if (options->w_list != NULL && (range || options->has_points)) {
    return cli_usage_error(command,
                           "--w lists the frequencies; it does not go "
                           "with",
                           range ? "--w-min/--w-max" : "--points");
  }
  if (options->has_w_min != options->has_w_max) {
    return cli_usage_error(command, "give both ends of the range:",
                           options->has_w_min ? "--w-max" : "--w-min");
  }
  if (options->extended && options->system_path != NULL) {
    return cli_usage_error(command,
                           "the extended model is the Kiwi robot's: "
                           "give --params, not",
                           "--system");
  }
  int prewarp =
      options->method != NULL && strcmp(options->method, "prewarp") == 0;
  if (prewarp != options->has_prewarp) {
    return cli_usage_error(command,
                           prewarp ? "--method prewarp needs"
                                   : "--prewarp "
                                     "goes with --method prewarp only:",
                           prewarp ? "--prewarp W0" : "--prewarp");
  }
  if (range && options->w_min > options->w_max) {
    return cli_usage_error(command, "--w-min is above --w-max:", "--w-min");
  }
  return -1;
}

/* The names the options show, escaped once (see cli_escape). */
void cli_name_sources(cli_options *options) {
  const char *path = options->system_path != NULL ? options->system_path
                                                  : options->params_path;
  const char *shown = path == NULL             ? "the built-in MOGI Ethon"
                      : strcmp(path, "-") == 0 ? "standard input"
                                               : path;
  cli_escape(options->source_text, sizeof options->source_text, shown);
  const char *input = options->input_path;
  cli_escape(options->input_text, sizeof options->input_text,
             input == NULL             ? ""
             : strcmp(input, "-") == 0 ? "standard input"
                                       : input);
}

/* The command's entry named by the `length` bytes at arg, or NULL. */
static const cli_option *cli_find(const cli_command *command, const char *arg,
                                  size_t length) {
  for (size_t k = 0; k < command->option_count; ++k) {
    const char *name = command->options[k].name;
    if (strlen(name) == length && strncmp(arg, name, length) == 0) {
      return &command->options[k];
    }
  }
  return NULL;
}

/* The positional argument (kiwi sweep SPEC.json): -1, or a usage error. */
static int cli_positional(const cli_command *command, const char *arg,
                          cli_options *options) {
  if (command->positional == NULL || options->spec_path != NULL ||
      arg[0] == '\0') {
    return cli_usage_error(command, "unexpected argument", arg);
  }
  options->spec_path = arg;
  return -1;
}

/* Reads argv[*i] (and its value): -1 to go on, or the exit status. */
static int cli_parse_one(const cli_command *command, int argc, char **argv,
                         int *i, unsigned char *seen, cli_options *options) {
  const char *arg = argv[*i];
  if (strncmp(arg, "--", 2) != 0) {
    return cli_positional(command, arg, options);
  }
  /* --name=value or --name value */
  const char *equals = strchr(arg, '=');
  size_t length = equals != NULL ? (size_t)(equals - arg) : strlen(arg);
  const cli_option *e = cli_find(command, arg, length);
  if (e == NULL) {
    return cli_usage_error(command, "unknown option", arg);
  }
  const char *value = equals != NULL ? equals + 1 : NULL;
  int flag = e->value == CLI_VALUE_FLAG;
  if (flag && value != NULL) {
    return cli_usage_error(command, "takes no value:", arg);
  }
  if (flag) {
    value = "";
  } else if (value == NULL) {
    if (*i + 1 >= argc) {
      return cli_usage_error(command, "missing value after", arg);
    }
    value = argv[++*i];
  }
  if (seen[e - command->options]++) {
    return cli_usage_error(command, "option given twice:", e->name);
  }
  return cli_set(command, e, value, options);
}

int cli_parse(const cli_command *command, int argc, char **argv,
              cli_options *options) {
  memset(options, 0, sizeof *options);
  options->format = command->default_format;
  unsigned char seen[CLI_MAX_OPTIONS] = {0};
  if (command->option_count > CLI_MAX_OPTIONS) {
    fprintf(stderr, "kiwi %s: %zu options, more than the parser's %d\n",
            command->name, command->option_count, CLI_MAX_OPTIONS);
    return KIWI_EXIT_USAGE;
  }
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      cli_usage(command, stdout);
      options->help = 1;
      return KIWI_EXIT_OK;
    }
  }
  for (int i = 1; i < argc; ++i) {
    int status = cli_parse_one(command, argc, argv, &i, seen, options);
    if (status >= 0) {
      return status;
    }
  }
  for (size_t k = 0; k < command->option_count; ++k) {
    const cli_option *e = &command->options[k];
    if ((e->flags & CLI_REQUIRED) && !seen[k]) {
      return cli_missing(command, e->name, e->arg);
    }
  }
  if (command->positional != NULL && options->spec_path == NULL) {
    return cli_missing(command, command->positional, NULL);
  }
  options->has_range = options->has_w_min;
  options->max_states = command->max_states;
  cli_name_sources(options);
  return cli_check(command, options);
}

int cli_error(kiwi_error *err, int status, const char *format, ...) {
  va_list args;
  va_start(args, format);
  vsnprintf(err->message, sizeof err->message, format, args);
  va_end(args);
  err->status = status;
  return status;
}

int cli_fail(const kiwi_error *err, int status) {
  fprintf(stderr, "kiwi: %s\n",
          err->message[0] != '\0' ? err->message : kiwi_status_text(status));
  return status == KIWI_ENUMERIC || status == KIWI_ENOMEM ||
                 status == CLI_EWRITE
             ? KIWI_EXIT_NUMERIC
             : KIWI_EXIT_USAGE;
}

/* All of standard input, at most `limit` bytes, malloc'd into *text. */
static int cli_read_stdin(size_t limit, const char *what, char **text,
                          size_t *length, kiwi_error *err) {
  *text = malloc(limit + 1);
  if (*text == NULL) {
    return cli_error(err, KIWI_ENOMEM, "cannot allocate %zu bytes", limit + 1);
  }
  *length = fread(*text, 1, limit + 1, stdin);
  if (ferror(stdin)) {
    free(*text);
    return cli_error(err, KIWI_EIO, "standard input: cannot read");
  }
  if (*length > limit) {
    free(*text);
    return cli_error(err, KIWI_EPARSE,
                     "standard input: larger than %zu bytes: not a %s", limit,
                     what);
  }
  return KIWI_OK;
}

int cli_load_params(const cli_options *options, kiwi_params **out,
                    kiwi_error *err) {
  if (options->params_path == NULL) {
    return kiwi_params_create_ethon(out, err);
  }
  if (strcmp(options->params_path, "-") == 0) {
    char *text = NULL;
    size_t length = 0;
    int status = cli_read_stdin(KIWI_PARAMS_MAX_FILE_SIZE, "parameter file",
                                &text, &length, err);
    if (status == KIWI_OK) {
      status = kiwi_params_parse(out, text, length, "standard input", err);
      free(text);
    }
    return status;
  }
  return kiwi_params_load(out, options->params_path, err);
}

static int cli_load_unchecked(const cli_options *options, kiwi_lti **out,
                              kiwi_error *err);

/* Refuses, for a command with a size limit, a system above it. */
static int cli_check_size(const cli_options *options, kiwi_lti **sys,
                          kiwi_error *err) {
  size_t n = kiwi_lti_state_count(*sys);
  if (options->max_states == 0 || n <= options->max_states) {
    return KIWI_OK;
  }
  kiwi_lti_free(*sys);
  *sys = NULL;
  return cli_error(err, KIWI_EARG,
                   "%s: %zu states: this command does a dense O(n^3) "
                   "reduction and takes up to %zu states (1000 take "
                   "about 10 s); use the library for larger systems",
                   options->source_text, n, options->max_states);
}

int cli_load_system(const cli_options *options, kiwi_lti **out,
                    kiwi_error *err) {
  int status = cli_load_unchecked(options, out, err);
  return status == KIWI_OK ? cli_check_size(options, out, err) : status;
}

static int cli_load_unchecked(const cli_options *options, kiwi_lti **out,
                              kiwi_error *err) {
  if (options->system_path != NULL && strcmp(options->system_path, "-") == 0) {
    char *text = NULL;
    size_t length = 0;
    int status = cli_read_stdin(KIWI_LTI_MAX_JSON_SIZE, "system file", &text,
                                &length, err);
    if (status == KIWI_OK) {
      status = kiwi_lti_parse_json(out, text, length, "standard input", err);
      free(text);
    }
    return status;
  }
  if (options->system_path != NULL) {
    return kiwi_lti_load_json(out, options->system_path, err);
  }
  kiwi_params *params = NULL;
  int status = cli_load_params(options, &params, err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(out, params, err);
  }
  kiwi_params_free(params);
  return status;
}

const char *cli_source(const cli_options *options) {
  return options->source_text;
}

int cli_finish(void) {
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fputs("kiwi: cannot write the output\n", stderr);
    return KIWI_EXIT_NUMERIC;
  }
  return KIWI_EXIT_OK;
}

/* The system (for its sizes and names) and, for --extended, the robot. */
int cli_load_simulated(const cli_options *options, kiwi_lti **sys,
                       kiwi_params **params, kiwi_error *err) {
  if (!options->extended) {
    return cli_load_system(options, sys, err);
  }
  int status = cli_load_params(options, params, err);
  return status == KIWI_OK ? kiwi_model_create(sys, *params, err) : status;
}
