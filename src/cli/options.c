/*
 * Options shared by the kiwi commands, read from one table, and the mapping
 * from library status to exit status.
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* Largest --points and --w count accepted. */
#define CLI_MAX_POINTS 1000000u

static int cli_usage_error(const cli_command *command, const char *what,
                           const char *arg) {
  fprintf(stderr, "kiwi %s: %s '%s'\nTry 'kiwi %s --help'.\n", command->name,
          what, arg, command->name);
  return KIWI_EXIT_USAGE;
}

/* How an option's value is read and where it goes. */
typedef enum cli_value {
  KIWI_VALUE_TEXT,   /* a non-empty string (a file name, a list) */
  KIWI_VALUE_NUMBER, /* a finite decimal in [lo, hi] (lo excluded: open) */
  KIWI_VALUE_COUNT,  /* a whole number in [lo, hi], into a size_t */
  KIWI_VALUE_FLAG,   /* no value: the int is set to 1 */
  KIWI_VALUE_WORD,   /* one of the entry's `words`, into a const char * */
  KIWI_VALUE_CHOICE  /* checked by the entry's `choose` */
} cli_value;

#define KIWI_NO_FLAG ((size_t)-1)
#define KIWI_AT(field) offsetof(cli_options, field)

typedef struct cli_entry {
  const char *name;
  unsigned group; /* KIWI_OPT_*; 0: every command */
  cli_value value;
  size_t field;     /* where the value goes */
  size_t has;       /* its has_ flag, or KIWI_NO_FLAG */
  double lo, hi;    /* NUMBER and COUNT bounds */
  int open;         /* NUMBER: lo itself is refused */
  const char *need; /* the usage error, before the value */
  /* CHOICE: 0 with options set, or -1 for the usage error */
  int (*choose)(const cli_command *command, const char *value,
                cli_options *options);
  const char *const *words; /* WORD: the values allowed, NULL-terminated */
} cli_entry;

static int cli_choose_format(const cli_command *command, const char *value,
                             cli_options *options) {
  static const struct {
    const char *name;
    cli_format format;
  } formats[] = {{"text", KIWI_FORMAT_TEXT},
                 {"json", KIWI_FORMAT_JSON},
                 {"csv", KIWI_FORMAT_CSV}};
  for (size_t k = 0; k < 3; ++k) {
    if (strcmp(value, formats[k].name) == 0 &&
        (command->formats & (unsigned)formats[k].format) != 0) {
      options->format = formats[k].format;
      return 0;
    }
  }
  return -1;
}

static int cli_choose_hold(const cli_command *command, const char *value,
                           cli_options *options) {
  (void)command;
  if (strcmp(value, "zoh") != 0 && strcmp(value, "linear") != 0) {
    return -1;
  }
  options->linear = strcmp(value, "linear") == 0;
  return 0;
}

static int cli_choose_method(const cli_command *command, const char *value,
                             cli_options *options) {
  (void)command;
  kiwi_c2d_method method;
  if (kiwi_c2d_method_parse(value, &method, NULL) != KIWI_OK) {
    return -1;
  }
  options->method = value;
  return 0;
}

#define KIWI_TEXT(name, group, field, need)                                    \
  {                                                                            \
    name, group, KIWI_VALUE_TEXT, KIWI_AT(field), KIWI_NO_FLAG, 0, 0, 0, need, \
        NULL, NULL                                                             \
  }
#define KIWI_NUMBER(name, group, field, lo, hi, open, need)                    \
  {                                                                            \
    name, group, KIWI_VALUE_NUMBER, KIWI_AT(field), KIWI_AT(has_##field), lo,  \
        hi, open, need, NULL, NULL                                             \
  }
#define KIWI_FLAG(name, field)                                                 \
  {                                                                            \
    name, KIWI_OPT_EXTENDED, KIWI_VALUE_FLAG, KIWI_AT(field), KIWI_NO_FLAG, 0, \
        0, 0, NULL, NULL, NULL                                                 \
  }
#define KIWI_CHOICE(name, group, choose, need)                                 \
  {                                                                            \
    name, group, KIWI_VALUE_CHOICE, 0, KIWI_NO_FLAG, 0, 0, 0, need, choose,    \
        NULL                                                                   \
  }
#define KIWI_WORD(name, group, field, words, need)                             \
  {                                                                            \
    name, group, KIWI_VALUE_WORD, KIWI_AT(field), KIWI_NO_FLAG, 0, 0, 0, need, \
        NULL, words                                                            \
  }

static const char *const cli_forms[] = {"filter", "predictor", NULL};
static const char *const cli_norms[] = {"h2", "hinf", NULL};
static const char *const cli_designs[] = {"pi", "lqi", "lqg", NULL};
static const char *const cli_time_units[] = {"s", "ms", "us", NULL};
static const char *const cli_subspace_methods[] = {"n4sid", "moesp", NULL};
static const char *const cli_delimiters[] = {"comma", "semicolon", "tab", NULL};

static const cli_entry cli_table[] = {
    KIWI_TEXT("--params", KIWI_OPT_PARAMS, params_path, "empty file name for"),
    KIWI_TEXT("--system", KIWI_OPT_SYSTEM, system_path, "empty file name for"),
    KIWI_CHOICE("--format", 0, cli_choose_format, "unsupported --format"),
    KIWI_TEXT("--w", KIWI_OPT_FREQ, w_list, "empty value for"),
    KIWI_NUMBER("--w-min", KIWI_OPT_FREQ, w_min, 0.0, DBL_MAX, 1,
                "--w-min needs a frequency > 0 in rad/s, not"),
    KIWI_NUMBER("--w-max", KIWI_OPT_FREQ, w_max, 0.0, DBL_MAX, 1,
                "--w-max needs a frequency > 0 in rad/s, not"),
    {"--points", KIWI_OPT_FREQ, KIWI_VALUE_COUNT, KIWI_AT(points),
     KIWI_AT(has_points), 1.0, CLI_MAX_POINTS, 0,
     "--points needs a whole number from 1 to 1000000, not", NULL, NULL},
    KIWI_NUMBER("--ts", KIWI_OPT_C2D, ts, 0.0, DBL_MAX, 1,
                "--ts needs a sampling time > 0 in s, not"),
    KIWI_CHOICE("--method", KIWI_OPT_C2D | KIWI_OPT_D2C, cli_choose_method,
                "--method is one of " KIWI_C2D_METHOD_LIST ", not"),
    KIWI_NUMBER("--prewarp", KIWI_OPT_C2D | KIWI_OPT_D2C, prewarp, 0.0, DBL_MAX,
                1, "--prewarp needs a frequency > 0 in rad/s, not"),
    KIWI_NUMBER("--t-end", KIWI_OPT_SIM, t_end, 0.0, DBL_MAX, 1,
                "--t-end needs a time > 0 in s, not"),
    KIWI_NUMBER("--dt", KIWI_OPT_SIM, dt, 0.0, DBL_MAX, 1,
                "--dt needs a time > 0 in s, not"),
    KIWI_NUMBER("--rtol", KIWI_OPT_SIM, rtol, 0.0, DBL_MAX, 1,
                "--rtol needs a tolerance > 0, not"),
    KIWI_NUMBER("--atol", KIWI_OPT_SIM, atol, 0.0, DBL_MAX, 1,
                "--atol needs a tolerance > 0, not"),
    KIWI_TEXT("--input", KIWI_OPT_TABLE, input_path, "empty file name for"),
    KIWI_CHOICE("--hold", KIWI_OPT_TABLE, cli_choose_hold,
                "--hold is zoh or linear, not"),
    /* beyond these the simulated step per output line is below the clock's
     * resolution or far above any sampling of the model */
    KIWI_NUMBER("--speed", KIWI_OPT_LIVE, speed, 1e-6, 1e6, 0,
                "--speed needs a factor from 1e-6 to 1e6, not"),
    KIWI_NUMBER("--rate", KIWI_OPT_LIVE, rate, 0.0, 1000.0, 1,
                "--rate needs a rate in Hz, > 0 and <= 1000, not"),
    KIWI_TEXT("--kind", KIWI_OPT_PLOT, kind, "empty value for"),
    KIWI_TEXT("--output", KIWI_OPT_PLOT, output_path, "empty value for"),
    KIWI_TEXT("--inputs", KIWI_OPT_PLOT, inputs, "empty value for"),
    KIWI_TEXT("--outputs", KIWI_OPT_PLOT, outputs, "empty value for"),
    KIWI_TEXT("--q-diag", KIWI_OPT_LQR, q_diag, "empty value for"),
    KIWI_TEXT("--r-diag", KIWI_OPT_LQR, r_diag, "empty value for"),
    KIWI_TEXT("--weights", KIWI_OPT_LQR | KIWI_OPT_KALMAN, weights,
              "empty file name for"),
    KIWI_TEXT("--qn-diag", KIWI_OPT_KALMAN, q_diag, "empty value for"),
    KIWI_TEXT("--rn-diag", KIWI_OPT_KALMAN, r_diag, "empty value for"),
    KIWI_WORD("--form", KIWI_OPT_KALMAN, form, cli_forms,
              "--form is filter or predictor, not"),
    KIWI_TEXT("--poles", KIWI_OPT_PLACE, poles, "empty value for"),
    KIWI_TEXT("--input", KIWI_OPT_MARGIN, signal_input, "empty value for"),
    KIWI_TEXT("--output", KIWI_OPT_MARGIN, signal_output, "empty value for"),
    KIWI_WORD("--kind", KIWI_OPT_NORM, norm_kind, cli_norms,
              "--kind is h2 or hinf, not"),
    KIWI_TEXT("--controller", KIWI_OPT_FEEDBACK | KIWI_OPT_LOOP, controller,
              "empty file name for"),
    KIWI_NUMBER("--sign", KIWI_OPT_FEEDBACK, sign, -1.0, 1.0, 0,
                "--sign is -1 or +1, not"),
    KIWI_TEXT("--inputs", KIWI_OPT_FEEDBACK, fb_inputs, "empty value for"),
    KIWI_TEXT("--outputs", KIWI_OPT_FEEDBACK, fb_outputs, "empty value for"),
    KIWI_NUMBER("--ts", KIWI_OPT_LOOP, ts, 0.0, DBL_MAX, 1,
                "--ts needs a sampling time > 0 in s, not"),
    KIWI_NUMBER("--delay", KIWI_OPT_LOOP, delay, 0.0, 1000.0, 0,
                "--delay needs a whole number of samples from 0 to 1000, "
                "not"),
    KIWI_NUMBER("--quantum", KIWI_OPT_LOOP, quantum, 0.0, DBL_MAX, 0,
                "--quantum needs a step >= 0, not"),
    KIWI_TEXT("--quantised", KIWI_OPT_LOOP, quantised, "empty value for"),
    KIWI_TEXT("--reference", KIWI_OPT_LOOP, reference, "empty file name for"),
    KIWI_NUMBER("--t-end", KIWI_OPT_LOOP, t_end, 0.0, DBL_MAX, 1,
                "--t-end needs a time > 0 in s, not"),
    KIWI_NUMBER("--rtol", KIWI_OPT_LOOP, rtol, 0.0, DBL_MAX, 1,
                "--rtol needs a tolerance > 0, not"),
    KIWI_NUMBER("--atol", KIWI_OPT_LOOP, atol, 0.0, DBL_MAX, 1,
                "--atol needs a tolerance > 0, not"),
    KIWI_WORD("--design", KIWI_OPT_BODY, design, cli_designs,
              "--design is pi, lqi or lqg, not"),
    KIWI_NUMBER("--ts", KIWI_OPT_BODY, ts, 0.0, DBL_MAX, 1,
                "--ts needs a sampling time > 0 in s, not"),
    KIWI_NUMBER("--bandwidth", KIWI_OPT_BODY, bandwidth, 0.0, DBL_MAX, 1,
                "--bandwidth needs a frequency > 0 in rad/s, not"),
    KIWI_NUMBER("--speed-noise", KIWI_OPT_BODY, speed_noise, 0.0, DBL_MAX, 1,
                "--speed-noise needs a deviation > 0 in rad/s, not"),
    KIWI_NUMBER("--voltage-noise", KIWI_OPT_BODY, voltage_noise, 0.0, DBL_MAX,
                1, "--voltage-noise needs a deviation > 0 in V, not"),
    KIWI_TEXT("--data", KIWI_OPT_RUN, data, "empty value for"),
    KIWI_TEXT("--setpoints", KIWI_OPT_RUN, setpoints, "empty value for"),
    KIWI_TEXT("--speeds", KIWI_OPT_RUN, speeds, "empty value for"),
    KIWI_TEXT("--currents", KIWI_OPT_RUN, currents, "empty value for"),
    KIWI_TEXT("--time-column", KIWI_OPT_RUN, time_column, "empty value for"),
    KIWI_WORD("--time-unit", KIWI_OPT_RUN, time_unit, cli_time_units,
              "--time-unit is s, ms or us, not"),
    KIWI_WORD("--delimiter", KIWI_OPT_RUN, delimiter, cli_delimiters,
              "--delimiter is comma, semicolon or tab, not"),
    {"--header-rows", KIWI_OPT_RUN, KIWI_VALUE_COUNT, KIWI_AT(header_rows),
     KIWI_AT(has_header_rows), 1.0, 64.0, 0,
     "--header-rows needs a whole number from 1 to 64, not", NULL, NULL},
    {"--unit-row", KIWI_OPT_RUN, KIWI_VALUE_COUNT, KIWI_AT(unit_row),
     KIWI_AT(has_unit_row), 0.0, 64.0, 0,
     "--unit-row needs a row number from 0 (none) to 64, not", NULL, NULL},
    KIWI_TEXT("--free", KIWI_OPT_FIT, free_list, "empty value for"),
    KIWI_TEXT("--out", KIWI_OPT_FIT, out_path, "empty file name for"),
    {"--starts", KIWI_OPT_FIT, KIWI_VALUE_COUNT, KIWI_AT(starts),
     KIWI_AT(has_starts), 1.0, KIWI_FIT_MAX_STARTS, 0,
     "--starts needs a whole number from 1 to " CLI_STR(
         KIWI_FIT_MAX_STARTS) ", not",
     NULL, NULL},
    KIWI_NUMBER("--current-weight", KIWI_OPT_FIT, current_weight, 0.0, 1e6, 0,
                "--current-weight needs a weight >= 0, not"),
    KIWI_NUMBER("--pose-weight", KIWI_OPT_FIT, pose_weight, 0.0, 1e6, 0,
                "--pose-weight needs a weight >= 0, not"),
    KIWI_TEXT("--output-csv", KIWI_OPT_VALIDATE, output_csv,
              "empty file name for"),
    KIWI_NUMBER("--pixel", KIWI_OPT_SLIP | KIWI_OPT_FIT | KIWI_OPT_VALIDATE,
                pixel, 0.0, 1e3, 1,
                "--pixel needs a length > 0 in m per pixel, not"),
    KIWI_NUMBER("--ts", KIWI_OPT_IDENT, ts, 0.0, 60.0, 1,
                "--ts needs a sampling time > 0 and <= 60 in s, not"),
    {"--order", KIWI_OPT_IDENT, KIWI_VALUE_COUNT, KIWI_AT(order),
     KIWI_AT(has_order), 1.0, 199.0, 0,
     "--order needs a whole number from 1 to 199, not", NULL, NULL},
    {"--block-rows", KIWI_OPT_IDENT, KIWI_VALUE_COUNT, KIWI_AT(block_rows),
     KIWI_AT(has_block_rows), 2.0, 200.0, 0,
     "--block-rows needs a whole number from 2 to 200, not", NULL, NULL},
    KIWI_WORD("--method", KIWI_OPT_IDENT, subspace_method, cli_subspace_methods,
              "--method is n4sid or moesp, not"),
    KIWI_TEXT("--out", KIWI_OPT_IDENT, out_path, "empty file name for"),
    KIWI_TEXT("--out", KIWI_OPT_SWEEP, out_path, "empty file name for"),
    {"--threads", KIWI_OPT_SWEEP | KIWI_OPT_FIT, KIWI_VALUE_COUNT,
     KIWI_AT(threads), KIWI_AT(has_threads), 1.0, KIWI_SWEEP_MAX_THREADS, 0,
     "--threads needs a whole number from 1 to " CLI_STR(
         KIWI_SWEEP_MAX_THREADS) ", not",
     NULL, NULL},
    {"--folds", KIWI_OPT_CROSSVAL, KIWI_VALUE_COUNT, KIWI_AT(folds),
     KIWI_AT(has_folds), 2.0, 50.0, 0,
     "--folds needs a whole number from 2 to 50, not", NULL, NULL},
    {"--black-box", KIWI_OPT_CROSSVAL, KIWI_VALUE_COUNT, KIWI_AT(black_box),
     KIWI_AT(has_black_box), 1.0, 20.0, 0,
     "--black-box needs an order from 1 to 20, not", NULL, NULL},
    {"--resume", KIWI_OPT_SWEEP, KIWI_VALUE_FLAG, KIWI_AT(resume), KIWI_NO_FLAG,
     0, 0, 0, NULL, NULL, NULL},
    KIWI_FLAG("--extended", extended),
    KIWI_FLAG("--saturation", saturation),
    KIWI_FLAG("--friction", friction),
};
#define CLI_TABLE_SIZE (sizeof cli_table / sizeof cli_table[0])

/* Reads the value of option `e` into *options: -1 to go on, or the exit
 * status of a usage error. */
static int cli_set(const cli_command *command, const cli_entry *e,
                   const char *value, cli_options *options) {
  char *base = (char *)options;
  double number = 0.0;
  switch (e->value) {
  case KIWI_VALUE_TEXT:
    if (value[0] == '\0') {
      return cli_usage_error(command, e->need, e->name);
    }
    memcpy(base + e->field, &value, sizeof value);
    break;
  case KIWI_VALUE_NUMBER:
  case KIWI_VALUE_COUNT:
    if (cli_number(value, &number) != 0 || number < e->lo ||
        (e->open && number == e->lo) || number > e->hi ||
        (e->value == KIWI_VALUE_COUNT && number != floor(number))) {
      return cli_usage_error(command, e->need, value);
    }
    if (e->value == KIWI_VALUE_COUNT) {
      size_t count = (size_t)number;
      memcpy(base + e->field, &count, sizeof count);
    } else {
      memcpy(base + e->field, &number, sizeof number);
    }
    break;
  case KIWI_VALUE_FLAG: {
    const int one = 1;
    memcpy(base + e->field, &one, sizeof one);
    if (e->group == KIWI_OPT_EXTENDED) { /* an effect of the extended model */
      options->extended = 1;
    }
    break;
  }
  case KIWI_VALUE_WORD: {
    size_t k = 0;
    while (e->words[k] != NULL && strcmp(e->words[k], value) != 0) {
      ++k;
    }
    if (e->words[k] == NULL) {
      return cli_usage_error(command, e->need, value);
    }
    memcpy(base + e->field, &value, sizeof value);
    break;
  }
  case KIWI_VALUE_CHOICE:
    if (e->choose(command, value, options) != 0) {
      return cli_usage_error(command, e->need, value);
    }
    break;
  }
  if (e->has != KIWI_NO_FLAG) {
    const int one = 1;
    memcpy(base + e->has, &one, sizeof one);
  }
  return -1;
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
  if (model_stdin && (command->options & KIWI_OPT_LIVE)) {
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
  if ((command->options & KIWI_OPT_PLOT) &&
      (options->kind == NULL || options->output_path == NULL)) {
    fprintf(stderr,
            "kiwi %s: --kind and --output FILE.png|FILE.svg are "
            "required\nTry 'kiwi %s --help'.\n",
            command->name, command->name);
    return KIWI_EXIT_USAGE;
  }
  if ((command->options & KIWI_OPT_C2D) && !options->has_ts) {
    fprintf(stderr, "kiwi %s: --ts is required\nTry 'kiwi %s --help'.\n",
            command->name, command->name);
    return KIWI_EXIT_USAGE;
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
static void cli_name_sources(cli_options *options) {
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

int cli_parse(const cli_command *command, int argc, char **argv,
              cli_options *options) {
  memset(options, 0, sizeof *options);
  options->format = command->default_format;
  int seen[CLI_TABLE_SIZE] = {0};
  for (int i = 1; i < argc; ++i) {
    const char *arg = argv[i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      fputs(command->usage, stdout);
      options->help = 1;
      return KIWI_EXIT_OK;
    }
    if (strncmp(arg, "--", 2) != 0) {
      if ((command->options & KIWI_OPT_SWEEP) && options->spec_path == NULL &&
          arg[0] != '\0') {
        options->spec_path = arg; /* kiwi sweep SPEC.json */
        continue;
      }
      return cli_usage_error(command, "unexpected argument", arg);
    }
    /* --name=value or --name value */
    const char *equals = strchr(arg, '=');
    size_t length = equals != NULL ? (size_t)(equals - arg) : strlen(arg);
    size_t k = 0;
    while (k < CLI_TABLE_SIZE &&
           !(strlen(cli_table[k].name) == length &&
             strncmp(arg, cli_table[k].name, length) == 0 &&
             (cli_table[k].group == 0 ||
              (command->options & cli_table[k].group) != 0))) {
      ++k;
    }
    if (k == CLI_TABLE_SIZE) {
      return cli_usage_error(command, "unknown option", arg);
    }
    const char *name = cli_table[k].name;
    const char *value = equals != NULL ? equals + 1 : NULL;
    int flag = cli_table[k].value == KIWI_VALUE_FLAG;
    if (flag && value != NULL) {
      return cli_usage_error(command, "takes no value:", arg);
    }
    if (flag) {
      value = "";
    } else if (value == NULL) {
      if (i + 1 >= argc) {
        return cli_usage_error(command, "missing value after", arg);
      }
      value = argv[++i];
    }
    if (seen[k]++) {
      return cli_usage_error(command, "option given twice:", name);
    }
    int status = cli_set(command, &cli_table[k], value, options);
    if (status >= 0) {
      return status;
    }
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
