/*
 * The kiwi program's options: one entry per option a command accepts, with
 * how its value is read (the parser, options.c) and its help text (the
 * generated --help, usage.c). Each command lists its own entries, built
 * from the rules below, so that an option's parsing rule is written once
 * and its help where the command is.
 */
#ifndef CLI_OPTION_H
#define CLI_OPTION_H

#include <float.h>
#include <stddef.h>

/* How an option's value is read and where it goes. */
typedef enum cli_value {
  CLI_VALUE_TEXT,   /* a non-empty string (a file name, a list) */
  CLI_VALUE_NUMBER, /* a finite decimal in [lo, hi] (lo excluded: open) */
  CLI_VALUE_COUNT,  /* a whole number in [lo, hi], into a size_t */
  CLI_VALUE_FLAG,   /* no value: the int is set to 1 */
  CLI_VALUE_WORD,   /* one of the entry's `words`, into a const char * */
  CLI_VALUE_CHOICE, /* checked by the entry's `choose` */
  CLI_VALUE_FORMAT  /* one of the command's formats (cli_command.formats) */
} cli_value;

/* cli_option.flags */
enum {
  CLI_REQUIRED = 1, /* refused when missing: "--ts T is required" */
  CLI_OR_NEXT = 2,  /* the next entry is its alternative: [A | B] */
  CLI_EXTENDED = 4, /* a flag that implies --extended */
  CLI_DETAIL = 8    /* listed in the help, not in the usage line */
};

struct cli_command;
struct cli_options;

typedef struct cli_option {
  const char *name; /* "--ts" */
  const char *arg;  /* the value as the help names it ("T"); NULL: a flag */
  cli_value value;
  size_t field;     /* offset of the value in cli_options */
  size_t has;       /* offset of its has_ flag, or CLI_NO_FLAG */
  double lo, hi;    /* NUMBER and COUNT bounds */
  int open;         /* NUMBER: lo itself is refused */
  const char *need; /* the usage error, before the value */
  /* CHOICE: 0 with *options set, or -1 for the usage error */
  int (*choose)(const char *value, struct cli_options *options);
  const char *const *words; /* WORD: the values allowed, NULL-terminated */
  unsigned flags;           /* CLI_REQUIRED, ... */
  const char *help;         /* one paragraph; '\n' breaks a line */
} cli_option;

#define CLI_NO_FLAG ((size_t)-1)
#define CLI_AT(field) offsetof(cli_options, field)

/* The entry kinds. `flags` and `help` come last in each. */
#define CLI_TEXT(name, arg, field, need, flags, help)                          \
  {                                                                            \
    name, arg, CLI_VALUE_TEXT, CLI_AT(field), CLI_NO_FLAG, 0, 0, 0, need,      \
        NULL, NULL, flags, help                                                \
  }
#define CLI_NUMBER(name, arg, field, lo, hi, open, need, flags, help)          \
  {                                                                            \
    name, arg, CLI_VALUE_NUMBER, CLI_AT(field), CLI_AT(has_##field), lo, hi,   \
        open, need, NULL, NULL, flags, help                                    \
  }
#define CLI_COUNT(name, arg, field, lo, hi, need, flags, help)                 \
  {                                                                            \
    name, arg, CLI_VALUE_COUNT, CLI_AT(field), CLI_AT(has_##field), lo, hi, 0, \
        need, NULL, NULL, flags, help                                          \
  }
#define CLI_FLAG(name, field, flags, help)                                     \
  {                                                                            \
    name, NULL, CLI_VALUE_FLAG, CLI_AT(field), CLI_NO_FLAG, 0, 0, 0, NULL,     \
        NULL, NULL, flags, help                                                \
  }
#define CLI_WORD(name, arg, field, words, need, flags, help)                   \
  {                                                                            \
    name, arg, CLI_VALUE_WORD, CLI_AT(field), CLI_NO_FLAG, 0, 0, 0, need,      \
        NULL, words, flags, help                                               \
  }
#define CLI_CHOICE(name, arg, choose, need, flags, help)                       \
  {                                                                            \
    name, arg, CLI_VALUE_CHOICE, 0, CLI_NO_FLAG, 0, 0, 0, need, choose, NULL,  \
        flags, help                                                            \
  }

/* The checks of the CHOICE options (options.c). */
int cli_choose_hold(const char *value, struct cli_options *options);
int cli_choose_method(const char *value, struct cli_options *options);

/* The values of the WORD options. */
extern const char *const cli_forms[],
    *const cli_norms[], *const cli_designs[], *const cli_time_units[],
                                                  *const cli_subspace_methods[],
                                                      *const cli_delimiters[],
                                                          *const cli_laws[];

/*
 * The rules shared by several commands: each option's name, value and
 * bounds once; the help is the command's.
 */
#define CLI_OPT_FORMAT(help)                                                   \
  {                                                                            \
    "--format", "F", CLI_VALUE_FORMAT, 0, CLI_NO_FLAG, 0, 0, 0,                \
        "unsupported --format", NULL, NULL, 0, help                            \
  }
#define CLI_OPT_PARAMS(flags, help)                                            \
  CLI_TEXT("--params", "FILE", params_path, "empty file name for", flags, help)
#define CLI_OPT_SYSTEM(flags, help)                                            \
  CLI_TEXT("--system", "FILE.json", system_path, "empty file name for", flags, \
           help)
/* --params FILE | --system FILE.json, as most commands take the model */
#define CLI_OPT_MODEL                                                          \
  CLI_OPT_PARAMS(CLI_OR_NEXT, "the robot's parameter file (CSV: "              \
                              "name,value,unit,description; default: the "     \
                              "built-in MOGI Ethon; '-' reads standard "       \
                              "input)"),                                       \
      CLI_OPT_SYSTEM(0, "any state-space system as JSON (as kiwi model "       \
                        "--format json writes it) in place of the robot")
#define CLI_OPT_W(help)                                                        \
  CLI_TEXT("--w", "W1,W2,..", w_list, "empty value for", 0, help)
#define CLI_OPT_W_MIN(help)                                                    \
  CLI_NUMBER("--w-min", "A", w_min, 0.0, DBL_MAX, 1,                           \
             "--w-min needs a frequency > 0 in rad/s, not", 0, help)
#define CLI_OPT_W_MAX(help)                                                    \
  CLI_NUMBER("--w-max", "B", w_max, 0.0, DBL_MAX, 1,                           \
             "--w-max needs a frequency > 0 in rad/s, not", 0, help)
#define CLI_OPT_POINTS(help)                                                   \
  CLI_COUNT("--points", "N", points, 1.0, 1000000.0,                           \
            "--points needs a whole number from 1 to 1000000, not", 0, help)
/* the frequency grid of bode, nyquist and plot */
#define CLI_OPT_FREQUENCIES                                                    \
  CLI_OPT_W("the frequencies in rad/s, separated by commas"),                  \
      CLI_OPT_W_MIN("the lower end of a log-spaced range in rad/s (with "      \
                    "--w-max; default: two decades around the poles' and "     \
                    "zeros' magnitudes, and up to the Nyquist frequency "      \
                    "pi/T for a discrete system)"),                            \
      CLI_OPT_W_MAX("the upper end of the range in rad/s"),                    \
      CLI_OPT_POINTS("points of the range (default 400)")
#define CLI_OPT_TS(flags, help)                                                \
  CLI_NUMBER("--ts", "T", ts, 0.0, DBL_MAX, 1,                                 \
             "--ts needs a sampling time > 0 in s, not", flags, help)
#define CLI_OPT_METHOD(arg, help)                                              \
  CLI_CHOICE("--method", arg, cli_choose_method,                               \
             "--method is one of " KIWI_C2D_METHOD_LIST ", not", 0, help)
#define CLI_OPT_PREWARP(help)                                                  \
  CLI_NUMBER("--prewarp", "W0", prewarp, 0.0, DBL_MAX, 1,                      \
             "--prewarp needs a frequency > 0 in rad/s, not", 0, help)
#define CLI_OPT_T_END(arg, help)                                               \
  CLI_NUMBER("--t-end", arg, t_end, 0.0, DBL_MAX, 1,                           \
             "--t-end needs a time > 0 in s, not", 0, help)
#define CLI_OPT_DT(help)                                                       \
  CLI_NUMBER("--dt", "DT", dt, 0.0, DBL_MAX, 1,                                \
             "--dt needs a time > 0 in s, not", 0, help)
#define CLI_OPT_RTOL                                                           \
  CLI_NUMBER("--rtol", "R", rtol, 0.0, DBL_MAX, 1,                             \
             "--rtol needs a tolerance > 0, not", 0,                           \
             "CVODE's relative tolerance (default 1e-9)")
#define CLI_OPT_ATOL                                                           \
  CLI_NUMBER("--atol", "A", atol, 0.0, DBL_MAX, 1,                             \
             "--atol needs a tolerance > 0, not", 0,                           \
             "CVODE's absolute tolerance on every state (default 1e-12)")
/* the step and impulse grid */
#define CLI_OPT_RESPONSE_GRID                                                  \
  CLI_OPT_T_END("T", "the last time in s (default: 5 time constants of "       \
                     "the slowest decaying pole, or 10 s when every pole is "  \
                     "at 0)"),                                                 \
      CLI_OPT_DT("the output grid in s (default T/1000); for a sampled "       \
                 "system the grid is its own sampling time"),                  \
      CLI_OPT_RTOL, CLI_OPT_ATOL
#define CLI_OPT_INPUT_TABLE(flags, help)                                       \
  CLI_TEXT("--input", "FILE.csv", input_path, "empty file name for", flags,    \
           help)
#define CLI_OPT_HOLD                                                           \
  CLI_CHOICE("--hold", "zoh|linear", cli_choose_hold,                          \
             "--hold is zoh or linear, not", 0,                                \
             "zoh (default): each row holds until the next time; linear: "     \
             "straight lines between the rows")
/* --extended and its effects, as kiwi sim takes them */
#define CLI_OPT_EXTENDED                                                       \
  CLI_FLAG("--extended", extended, CLI_EXTENDED,                               \
           "the extended model of the robot (not of a --system): adds the "    \
           "global pose x, y (m) and phi_z (rad) to the outputs"),             \
      CLI_FLAG("--saturation", saturation, CLI_EXTENDED,                       \
               "(implies --extended) clip every motor voltage to "             \
               "+-V_supply of the parameter file"),                            \
      CLI_FLAG("--friction", friction, CLI_EXTENDED,                           \
               "(implies --extended) Coulomb friction Tc_i, with a Stribeck "  \
               "peak where Ts_i > 0 (docs/simulation.md)")
#define CLI_OPT_CONTROLLER(flags, help)                                        \
  CLI_TEXT("--controller", "C.json", controller, "empty file name for", flags, \
           help)
/* the sampled loop of kiwi loop and kiwi plot --kind loop */
#define CLI_OPT_DELAY(help)                                                    \
  CLI_NUMBER("--delay", "D", delay, 0.0, 1000.0, 0,                            \
             "--delay needs a whole number of samples from 0 to 1000, not", 0, \
             help)
#define CLI_OPT_QUANTUM(help)                                                  \
  CLI_NUMBER("--quantum", "Q", quantum, 0.0, DBL_MAX, 0,                       \
             "--quantum needs a step >= 0, not", 0, help)
#define CLI_OPT_QUANTISED(help)                                                \
  CLI_TEXT("--quantised", "NAME,..", quantised, "empty value for", 0, help)
#define CLI_OPT_REFERENCE(help)                                                \
  CLI_TEXT("--reference", "R.csv", reference, "empty file name for", 0, help)
#define CLI_OPT_WEIGHTS(help)                                                  \
  CLI_TEXT("--weights", "W.json", weights, "empty file name for", 0, help)
#define CLI_OPT_PIXEL(help)                                                    \
  CLI_NUMBER("--pixel", "M", pixel, 0.0, 1e3, 1,                               \
             "--pixel needs a length > 0 in m per pixel, not", 0, help)
#define CLI_OPT_THREADS(help)                                                  \
  CLI_COUNT("--threads", "N", threads, 1.0, KIWI_SWEEP_MAX_THREADS,            \
            "--threads needs a whole number from 1 to " CLI_STR(               \
                KIWI_SWEEP_MAX_THREADS) ", not",                               \
            0, help)
#define CLI_OPT_DATA(flags)                                                    \
  CLI_TEXT("--data", "FILE[,FILE..]", data, "empty value for", flags,          \
           "the measured runs: FILE[@NAME=VALUE..], separated by commas, or "  \
           "a glob pattern; the Robotino 2 logs (data/robotino2: ';', three "  \
           "header rows, t in ms; detected by a ';' in the first line) or a "  \
           "CSV with one header row of names and t in s; @NAME=VALUE sets a "  \
           "parameter for that run alone (SI units), e.g. @ki_speed=0 for a "  \
           "run without the integral action")
/* the columns and layout of runs that are not the Robotino 2 logs */
#define CLI_OPT_RUN_LAYOUT                                                     \
  CLI_TEXT("--setpoints", "A,B,C[,..]", setpoints, "empty value for",          \
           CLI_DETAIL,                                                         \
           "the set-point columns, one per motor (3 to 8; default "            \
           "m1setvel,m2setvel,.. for as many motors as the robot has "         \
           "wheels; motor-shaft rad/s)"),                                      \
      CLI_TEXT("--speeds", "A,B,C[,..]", speeds, "empty value for",            \
               CLI_DETAIL,                                                     \
               "the speed columns (default m1vel,m2vel,..; rad/s)"),           \
      CLI_TEXT("--currents", "A,B,C[,..]", currents, "empty value for",        \
               CLI_DETAIL, "the current columns (default m1cur,m2cur,..; A)"), \
      CLI_TEXT("--voltages", "A,B,C[,..]", voltages, "empty value for",        \
               CLI_DETAIL,                                                     \
               "drive the model by these logged voltage columns, one per "     \
               "motor, instead of its speed loop from the set-points (the "    \
               "udea-kiwi logs of data/udea-kiwi, recognised by their u1,u2,"  \
               "u3 and w1,w2,w3 columns, are driven by u1,u2,u3: PWM duty in " \
               "% of V_supply, speeds w1,w2,w3 in the model's sense, no "      \
               "currents)"),                                                   \
      CLI_NUMBER(                                                              \
          "--voltage-scale", "V", voltage_scale, 0.0, 1e6, 0,                  \
          "--voltage-scale needs volts per logged unit >= 0, not", CLI_DETAIL, \
          "V per logged unit of --voltages (default 0: V_supply / 100, "       \
          "a duty cycle in %)"),                                               \
      CLI_NUMBER("--despike", "K", despike, 0.0, 1e6, 0,                       \
                 "--despike needs a threshold >= 0, not", 0,                   \
                 "replace the measured speeds' single-row spikes before "      \
                 "anything uses them: a speed more than K robust standard "    \
                 "deviations (1.4826 MAD) from the median of its 7-row "       \
                 "window becomes that median (the Hampel identifier; the "     \
                 "model's output is never filtered); 0: off (default 3 for "   \
                 "the udea-kiwi logs, 0 for others)"),                         \
      CLI_TEXT("--time-column", "NAME", time_column, "empty value for",        \
               CLI_DETAIL, "the time column (default t)"),                     \
      CLI_WORD("--time-unit", "s|ms|us", time_unit, cli_time_units,            \
               "--time-unit is s, ms or us, not", CLI_DETAIL,                  \
               "the time column's unit"),                                      \
      CLI_WORD("--delimiter", "comma|semicolon|tab", delimiter,                \
               cli_delimiters, "--delimiter is comma, semicolon or tab, not",  \
               CLI_DETAIL, "the field separator"),                             \
      CLI_COUNT("--header-rows", "N", header_rows, 1.0, 64.0,                  \
                "--header-rows needs a whole number from 1 to 64, not",        \
                CLI_DETAIL, "rows before the data (the names are the first)"), \
      CLI_COUNT("--unit-row", "N", unit_row, 0.0, 64.0,                        \
                "--unit-row needs a row number from 0 (none) to 64, not",      \
                CLI_DETAIL, "the header row that holds the units (0: none)")
#define CLI_OPT_FREE(help)                                                     \
  CLI_TEXT("--free", "NAME,..", free_list, "empty value for", CLI_REQUIRED,    \
           help)
#define CLI_OPT_STARTS(help)                                                   \
  CLI_COUNT("--starts", "N", starts, 1.0, KIWI_FIT_MAX_STARTS,                 \
            "--starts needs a whole number from 1 to " CLI_STR(                \
                KIWI_FIT_MAX_STARTS) ", not",                                  \
            0, help)
#define CLI_OPT_CURRENT_WEIGHT                                                 \
  CLI_NUMBER("--current-weight", "W", current_weight, 0.0, 1e6, 0,             \
             "--current-weight needs a weight >= 0, not", 0,                   \
             "the currents' weight in the cost against the speeds' "           \
             "(default 1)")
#define CLI_OPT_ANGLE_WEIGHTS                                                  \
  CLI_NUMBER("--speed-weight", "W", speed_weight, 0.0, 1e6, 0,                 \
             "--speed-weight needs a weight >= 0, not", 0,                     \
             "the speeds' weight in the cost (default 1)"),                    \
      CLI_NUMBER("--angle-weight", "W", angle_weight, 0.0, 1e6, 0,             \
                 "--angle-weight needs a weight >= 0, not", 0,                 \
                 "the wheel angles' weight in the cost (the speeds "           \
                 "integrated over the run's times; default 0: none), for "     \
                 "logs whose speeds are too noisy to fit")
#define CLI_OPT_POSE_WEIGHT                                                    \
  CLI_NUMBER("--pose-weight", "W", pose_weight, 0.0, 1e6, 0,                   \
             "--pose-weight needs a weight >= 0, not", 0,                      \
             "the camera path's weight in the cost (default 0: the path is "   \
             "not fitted)")

#endif
