/*
 * Options shared by the kiwi commands, read from one table, and the mapping
 * from library status to exit status.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* Largest --points and --w count accepted. */
#define KIWI_CLI_MAX_POINTS 1000000u

typedef enum kiwi_cli_kind {
  KIWI_KIND_PARAMS,
  KIWI_KIND_SYSTEM,
  KIWI_KIND_FORMAT,
  KIWI_KIND_W,
  KIWI_KIND_W_MIN,
  KIWI_KIND_W_MAX,
  KIWI_KIND_POINTS,
  KIWI_KIND_TS,
  KIWI_KIND_METHOD,
  KIWI_KIND_PREWARP,
  KIWI_KIND_T_END,
  KIWI_KIND_DT,
  KIWI_KIND_RTOL,
  KIWI_KIND_ATOL,
  KIWI_KIND_INPUT,
  KIWI_KIND_HOLD,
  KIWI_KIND_SPEED,
  KIWI_KIND_RATE,
  KIWI_KIND_KIND,
  KIWI_KIND_OUTPUT,
  KIWI_KIND_INPUTS,
  KIWI_KIND_OUTPUTS,
  /* flags, without a value, from here on */
  KIWI_KIND_EXTENDED,
  KIWI_KIND_SATURATION,
  KIWI_KIND_FRICTION
} kiwi_cli_kind;

static const struct {
  const char *name;
  unsigned group; /* 0: every command */
  kiwi_cli_kind kind;
} kiwi_cli_table[] = {
    {"--params", KIWI_OPT_PARAMS, KIWI_KIND_PARAMS},
    {"--system", KIWI_OPT_SYSTEM, KIWI_KIND_SYSTEM},
    {"--format", 0, KIWI_KIND_FORMAT},
    {"--w", KIWI_OPT_FREQ, KIWI_KIND_W},
    {"--w-min", KIWI_OPT_FREQ, KIWI_KIND_W_MIN},
    {"--w-max", KIWI_OPT_FREQ, KIWI_KIND_W_MAX},
    {"--points", KIWI_OPT_FREQ, KIWI_KIND_POINTS},
    {"--ts", KIWI_OPT_C2D, KIWI_KIND_TS},
    {"--method", KIWI_OPT_C2D | KIWI_OPT_D2C, KIWI_KIND_METHOD},
    {"--prewarp", KIWI_OPT_C2D | KIWI_OPT_D2C, KIWI_KIND_PREWARP},
    {"--t-end", KIWI_OPT_SIM, KIWI_KIND_T_END},
    {"--dt", KIWI_OPT_SIM, KIWI_KIND_DT},
    {"--rtol", KIWI_OPT_SIM, KIWI_KIND_RTOL},
    {"--atol", KIWI_OPT_SIM, KIWI_KIND_ATOL},
    {"--input", KIWI_OPT_TABLE, KIWI_KIND_INPUT},
    {"--hold", KIWI_OPT_TABLE, KIWI_KIND_HOLD},
    {"--speed", KIWI_OPT_LIVE, KIWI_KIND_SPEED},
    {"--rate", KIWI_OPT_LIVE, KIWI_KIND_RATE},
    {"--kind", KIWI_OPT_PLOT, KIWI_KIND_KIND},
    {"--output", KIWI_OPT_PLOT, KIWI_KIND_OUTPUT},
    {"--inputs", KIWI_OPT_PLOT, KIWI_KIND_INPUTS},
    {"--outputs", KIWI_OPT_PLOT, KIWI_KIND_OUTPUTS},
    {"--extended", KIWI_OPT_EXTENDED, KIWI_KIND_EXTENDED},
    {"--saturation", KIWI_OPT_EXTENDED, KIWI_KIND_SATURATION},
    {"--friction", KIWI_OPT_EXTENDED, KIWI_KIND_FRICTION},
};
#define KIWI_CLI_TABLE_SIZE (sizeof kiwi_cli_table / sizeof kiwi_cli_table[0])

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

static int kiwi_cli_set(const kiwi_cli_command *command, kiwi_cli_kind kind,
                        const char *name, const char *value,
                        kiwi_cli_options *options) {
  double number = 0.0;
  switch (kind) {
  case KIWI_KIND_PARAMS:
  case KIWI_KIND_SYSTEM:
    if (value[0] == '\0') {
      return kiwi_cli_usage_error(command, "empty file name for", name);
    }
    *(kind == KIWI_KIND_PARAMS ? &options->params_path
                               : &options->system_path) = value;
    return -1;
  case KIWI_KIND_FORMAT:
    for (size_t k = 0; k < 3; ++k) {
      if (strcmp(value, kiwi_cli_formats[k].name) == 0 &&
          (command->formats & (unsigned)kiwi_cli_formats[k].format) != 0) {
        options->format = kiwi_cli_formats[k].format;
        return -1;
      }
    }
    return kiwi_cli_usage_error(command, "unsupported --format", value);
  case KIWI_KIND_W:
    options->w_list = value;
    return -1;
  case KIWI_KIND_W_MIN:
  case KIWI_KIND_W_MAX:
    if (kiwi_cli_number(value, &number) != 0 || number <= 0.0) {
      return kiwi_cli_usage_error(
          command, kind == KIWI_KIND_W_MIN
                       ? "--w-min needs a frequency > 0 in rad/s, not"
                       : "--w-max needs a frequency > 0 in rad/s, not",
          value);
    }
    *(kind == KIWI_KIND_W_MIN ? &options->w_min : &options->w_max) = number;
    return -1;
  case KIWI_KIND_POINTS:
    if (kiwi_cli_number(value, &number) != 0 || number < 1.0 ||
        number > KIWI_CLI_MAX_POINTS || number != floor(number)) {
      return kiwi_cli_usage_error(command,
                                  "--points needs a whole number from 1 to "
                                  "1000000, not",
                                  value);
    }
    options->points = (size_t)number;
    options->has_points = 1;
    return -1;
  case KIWI_KIND_TS:
  case KIWI_KIND_PREWARP:
    if (kiwi_cli_number(value, &number) != 0 || number <= 0.0) {
      return kiwi_cli_usage_error(command,
                                  kind == KIWI_KIND_TS
                                      ? "--ts needs a sampling time > 0 in s, "
                                        "not"
                                      : "--prewarp needs a frequency > 0 in "
                                        "rad/s, not",
                                  value);
    }
    if (kind == KIWI_KIND_TS) {
      options->ts = number;
      options->has_ts = 1;
    } else {
      options->prewarp = number;
      options->has_prewarp = 1;
    }
    return -1;
  case KIWI_KIND_T_END:
  case KIWI_KIND_DT:
  case KIWI_KIND_RTOL:
  case KIWI_KIND_ATOL: {
    static const char *const what[4] = {
        "--t-end needs a time > 0 in s, not", "--dt needs a time > 0 in s, not",
        "--rtol needs a tolerance > 0, not", "--atol needs a tolerance > 0, not"};
    int index = (int)kind - (int)KIWI_KIND_T_END;
    if (kiwi_cli_number(value, &number) != 0 || number <= 0.0) {
      return kiwi_cli_usage_error(command, what[index], value);
    }
    double *target[4] = {&options->t_end, &options->dt, &options->rtol,
                         &options->atol};
    int *flag[4] = {&options->has_t_end, &options->has_dt, &options->has_rtol,
                    &options->has_atol};
    *target[index] = number;
    *flag[index] = 1;
    return -1;
  }
  case KIWI_KIND_INPUT:
    if (value[0] == '\0') {
      return kiwi_cli_usage_error(command, "empty file name for", name);
    }
    options->input_path = value;
    return -1;
  case KIWI_KIND_SPEED:
    /* beyond these the simulated step per output line is below the clock's
     * resolution or far above any sampling of the model */
    if (kiwi_cli_number(value, &number) != 0 || number < 1e-6 ||
        number > 1e6) {
      return kiwi_cli_usage_error(command,
                                  "--speed needs a factor from 1e-6 to 1e6, "
                                  "not",
                                  value);
    }
    options->speed = number;
    options->has_speed = 1;
    return -1;
  case KIWI_KIND_RATE:
    if (kiwi_cli_number(value, &number) != 0 || number <= 0.0 ||
        number > 1000.0) {
      return kiwi_cli_usage_error(
          command, "--rate needs a rate in Hz, > 0 and <= 1000, not", value);
    }
    options->rate = number;
    options->has_rate = 1;
    return -1;
  case KIWI_KIND_KIND:
  case KIWI_KIND_OUTPUT:
  case KIWI_KIND_INPUTS:
  case KIWI_KIND_OUTPUTS: {
    if (value[0] == '\0') {
      return kiwi_cli_usage_error(command, "empty value for", name);
    }
    const char **target[4] = {&options->kind, &options->output_path,
                              &options->inputs, &options->outputs};
    *target[(int)kind - (int)KIWI_KIND_KIND] = value;
    return -1;
  }
  case KIWI_KIND_EXTENDED:
  case KIWI_KIND_SATURATION:
  case KIWI_KIND_FRICTION:
    options->extended = 1;
    options->saturation |= kind == KIWI_KIND_SATURATION;
    options->friction |= kind == KIWI_KIND_FRICTION;
    return -1;
  case KIWI_KIND_HOLD:
    if (strcmp(value, "zoh") != 0 && strcmp(value, "linear") != 0) {
      return kiwi_cli_usage_error(command, "--hold is zoh or linear, not",
                                  value);
    }
    options->linear = strcmp(value, "linear") == 0;
    return -1;
  case KIWI_KIND_METHOD: {
    kiwi_c2d_method method;
    if (kiwi_c2d_method_parse(value, &method, NULL) != KIWI_OK) {
      return kiwi_cli_usage_error(command,
                                  "--method is one of zoh, foh, tustin, "
                                  "prewarp, matched, impulse, euler, "
                                  "backward, not",
                                  value);
    }
    options->method = value;
    return -1;
  }
  }
  return -1;
}

/* Combinations the table cannot express. */
static int kiwi_cli_check(const kiwi_cli_command *command,
                          const kiwi_cli_options *options, const int *seen) {
  if (options->params_path != NULL && options->system_path != NULL) {
    return kiwi_cli_usage_error(command, "give one of --params and --system, "
                                         "not both:",
                                "--system");
  }
  const char *model = options->system_path != NULL ? options->system_path
                                                   : options->params_path;
  int model_stdin = model != NULL && strcmp(model, "-") == 0;
  if (model_stdin && options->input_path != NULL &&
      strcmp(options->input_path, "-") == 0) {
    return kiwi_cli_usage_error(command,
                                "standard input can be one file only, not "
                                "both the model and",
                                "--input -");
  }
  if (model_stdin && (command->options & KIWI_OPT_LIVE)) {
    return kiwi_cli_usage_error(command,
                                "kiwi live reads its commands from standard "
                                "input; give the model as a file, not",
                                "-");
  }
  int range = seen[KIWI_KIND_W_MIN] || seen[KIWI_KIND_W_MAX];
  if (options->w_list != NULL && (range || options->has_points)) {
    return kiwi_cli_usage_error(command,
                                "--w lists the frequencies; it does not go "
                                "with",
                                range ? "--w-min/--w-max" : "--points");
  }
  if (seen[KIWI_KIND_W_MIN] != seen[KIWI_KIND_W_MAX]) {
    return kiwi_cli_usage_error(command, "give both ends of the range:",
                                seen[KIWI_KIND_W_MIN] ? "--w-max" : "--w-min");
  }
  if (options->extended && options->system_path != NULL) {
    return kiwi_cli_usage_error(command,
                                "the extended model is the Kiwi robot's: "
                                "give --params, not",
                                "--system");
  }
  if ((command->options & KIWI_OPT_PLOT) &&
      (options->kind == NULL || options->output_path == NULL)) {
    fprintf(stderr, "kiwi %s: --kind and --output FILE.png|FILE.svg are "
                    "required\nTry 'kiwi %s --help'.\n",
            command->name, command->name);
    return KIWI_EXIT_USAGE;
  }
  if ((command->options & KIWI_OPT_C2D) && !options->has_ts) {
    fprintf(stderr, "kiwi %s: --ts is required\nTry 'kiwi %s --help'.\n",
            command->name, command->name);
    return KIWI_EXIT_USAGE;
  }
  int prewarp = options->method != NULL && strcmp(options->method, "prewarp") == 0;
  if (prewarp != options->has_prewarp) {
    return kiwi_cli_usage_error(command,
                                prewarp ? "--method prewarp needs" : "--prewarp "
                                "goes with --method prewarp only:",
                                prewarp ? "--prewarp W0" : "--prewarp");
  }
  if (range && options->w_min > options->w_max) {
    return kiwi_cli_usage_error(command, "--w-min is above --w-max:",
                                "--w-min");
  }
  return -1;
}

/* The names the options show, escaped once (see kiwi_cli_escape). */
static void kiwi_cli_name_sources(kiwi_cli_options *options) {
  const char *path = options->system_path != NULL ? options->system_path
                                                  : options->params_path;
  const char *shown = path == NULL ? "the built-in MOGI Ethon"
                      : strcmp(path, "-") == 0 ? "standard input"
                                               : path;
  kiwi_cli_escape(options->source_text, sizeof options->source_text, shown);
  const char *input = options->input_path;
  kiwi_cli_escape(options->input_text, sizeof options->input_text,
                  input == NULL ? "" : strcmp(input, "-") == 0
                                           ? "standard input"
                                           : input);
}

int kiwi_cli_parse(const kiwi_cli_command *command, int argc, char **argv,
                   kiwi_cli_options *options) {
  memset(options, 0, sizeof *options);
  options->format = command->default_format;
  int seen[KIWI_KIND_FRICTION + 1] = {0};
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
    size_t k = 0;
    while (k < KIWI_CLI_TABLE_SIZE &&
           !(strlen(kiwi_cli_table[k].name) == length &&
             strncmp(arg, kiwi_cli_table[k].name, length) == 0 &&
             (kiwi_cli_table[k].group == 0 ||
              (command->options & kiwi_cli_table[k].group) != 0))) {
      ++k;
    }
    if (k == KIWI_CLI_TABLE_SIZE) {
      return kiwi_cli_usage_error(command, "unknown option", arg);
    }
    const char *name = kiwi_cli_table[k].name;
    const char *value = equals != NULL ? equals + 1 : NULL;
    int flag = kiwi_cli_table[k].kind >= KIWI_KIND_EXTENDED;
    if (flag && value != NULL) {
      return kiwi_cli_usage_error(command, "takes no value:", arg);
    }
    if (flag) {
      value = "";
    } else if (value == NULL) {
      if (i + 1 >= argc) {
        return kiwi_cli_usage_error(command, "missing value after", arg);
      }
      value = argv[++i];
    }
    if (seen[kiwi_cli_table[k].kind]++) {
      return kiwi_cli_usage_error(command, "option given twice:", name);
    }
    int status = kiwi_cli_set(command, kiwi_cli_table[k].kind, name, value,
                              options);
    if (status >= 0) {
      return status;
    }
  }
  options->has_range = seen[KIWI_KIND_W_MIN];
  options->max_states = command->max_states;
  kiwi_cli_name_sources(options);
  return kiwi_cli_check(command, options, seen);
}

int kiwi_cli_error(kiwi_error *err, int status, const char *format, ...) {
  va_list args;
  va_start(args, format);
  vsnprintf(err->message, sizeof err->message, format, args);
  va_end(args);
  err->status = status;
  return status;
}

int kiwi_cli_fail(const kiwi_error *err, int status) {
  fprintf(stderr, "kiwi: %s\n",
          err->message[0] != '\0' ? err->message : kiwi_status_text(status));
  return status == KIWI_ENUMERIC || status == KIWI_ENOMEM ||
                 status == KIWI_CLI_EWRITE
             ? KIWI_EXIT_NUMERIC
             : KIWI_EXIT_USAGE;
}

/* All of standard input, at most `limit` bytes, malloc'd into *text. */
static int kiwi_cli_read_stdin(size_t limit, const char *what, char **text,
                               size_t *length, kiwi_error *err) {
  *text = malloc(limit + 1);
  if (*text == NULL) {
    return kiwi_cli_error(err, KIWI_ENOMEM, "cannot allocate %zu bytes",
                          limit + 1);
  }
  *length = fread(*text, 1, limit + 1, stdin);
  if (ferror(stdin)) {
    free(*text);
    return kiwi_cli_error(err, KIWI_EIO, "standard input: cannot read");
  }
  if (*length > limit) {
    free(*text);
    return kiwi_cli_error(err, KIWI_EPARSE,
                          "standard input: larger than %zu bytes: not a %s",
                          limit, what);
  }
  return KIWI_OK;
}

int kiwi_cli_load_params(const kiwi_cli_options *options, kiwi_params **out,
                         kiwi_error *err) {
  if (options->params_path == NULL) {
    return kiwi_params_create_ethon(out, err);
  }
  if (strcmp(options->params_path, "-") == 0) {
    char *text = NULL;
    size_t length = 0;
    int status = kiwi_cli_read_stdin(KIWI_PARAMS_MAX_FILE_SIZE,
                                     "parameter file", &text, &length, err);
    if (status == KIWI_OK) {
      status = kiwi_params_parse(out, text, length, "standard input", err);
      free(text);
    }
    return status;
  }
  return kiwi_params_load(out, options->params_path, err);
}

static int kiwi_cli_load_unchecked(const kiwi_cli_options *options,
                                   kiwi_lti **out, kiwi_error *err);

/* Refuses, for a command with a size limit, a system above it. */
static int kiwi_cli_check_size(const kiwi_cli_options *options, kiwi_lti **sys,
                               kiwi_error *err) {
  size_t n = kiwi_lti_state_count(*sys);
  if (options->max_states == 0 || n <= options->max_states) {
    return KIWI_OK;
  }
  kiwi_lti_free(*sys);
  *sys = NULL;
  return kiwi_cli_error(err, KIWI_EARG,
                        "%s: %zu states: this command does a dense O(n^3) "
                        "reduction and takes up to %zu states (1000 take "
                        "about 10 s); use the library for larger systems",
                        options->source_text, n, options->max_states);
}

int kiwi_cli_load_system(const kiwi_cli_options *options, kiwi_lti **out,
                         kiwi_error *err) {
  int status = kiwi_cli_load_unchecked(options, out, err);
  return status == KIWI_OK ? kiwi_cli_check_size(options, out, err) : status;
}

static int kiwi_cli_load_unchecked(const kiwi_cli_options *options,
                                   kiwi_lti **out, kiwi_error *err) {
  if (options->system_path != NULL &&
      strcmp(options->system_path, "-") == 0) {
    char *text = NULL;
    size_t length = 0;
    int status = kiwi_cli_read_stdin(KIWI_LTI_MAX_JSON_SIZE, "system file",
                                     &text, &length, err);
    if (status == KIWI_OK) {
      status = kiwi_lti_read_json(out, text, length, "standard input", err);
      free(text);
    }
    return status;
  }
  if (options->system_path != NULL) {
    return kiwi_lti_load_json(out, options->system_path, err);
  }
  kiwi_params *params = NULL;
  int status = kiwi_cli_load_params(options, &params, err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(out, params, err);
  }
  kiwi_params_free(params);
  return status;
}

const char *kiwi_cli_source(const kiwi_cli_options *options) {
  return options->source_text;
}


int kiwi_cli_finish(void) {
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fputs("kiwi: cannot write the output\n", stderr);
    return KIWI_EXIT_NUMERIC;
  }
  return KIWI_EXIT_OK;
}

/* The system (for its sizes and names) and, for --extended, the robot. */
int kiwi_cli_load_simulated(const kiwi_cli_options *options, kiwi_lti **sys,
                            kiwi_params **params, kiwi_error *err) {
  if (!options->extended) {
    return kiwi_cli_load_system(options, sys, err);
  }
  int status = kiwi_cli_load_params(options, params, err);
  return status == KIWI_OK ? kiwi_model_create(sys, *params, err) : status;
}
