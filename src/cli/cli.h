/*
 * Private to the kiwi program: options common to its commands, output
 * helpers and the exit-status contract
 *   0 success, 1 numerical failure, 2 bad input or usage.
 */
#ifndef CLI_H
#define CLI_H

#include <stdio.h>

#include "kiwi.h"
#include "option.h"

enum { KIWI_EXIT_OK = 0, KIWI_EXIT_NUMERIC = 1, KIWI_EXIT_USAGE = 2 };

/* A status of the program, not the library: an output file could not be
 * written (exit 1, like a failed write to stdout). */
#define CLI_EWRITE (-100)

/* A library limit (a plain integer macro) as text, for the option table's
 * messages: CLI_STR(KIWI_FIT_MAX_STARTS) is "9". */
#define CLI_STR_(x) #x
#define CLI_STR(x) CLI_STR_(x)

typedef enum cli_format {
  KIWI_FORMAT_TEXT = 1,
  KIWI_FORMAT_JSON = 2,
  KIWI_FORMAT_CSV = 4
} cli_format;

typedef struct cli_options {
  const char *params_path;  /* NULL: the built-in Ethon */
  const char *system_path;  /* NULL: the Kiwi model of params_path */
  const char *compare_path; /* kiwi report --compare: a second robot */
  int plot_quiet;           /* kiwi report's figures: no "wrote" line */
  cli_format format;
  const char *w_list;  /* --w W1,W2,... */
  double w_min, w_max; /* rad/s; valid when has_range */
  size_t points;
  int has_range, has_points, has_w_min, has_w_max;
  double ts, prewarp; /* s, rad/s; valid when has_ts, has_prewarp */
  const char *method; /* NULL: zoh */
  int has_ts, has_prewarp;
  double t_end, dt, rtol, atol; /* s, s, -, -; valid when has_* */
  int has_t_end, has_dt, has_rtol, has_atol;
  const char *input_path;             /* --input */
  int linear;                         /* --hold linear */
  int extended, saturation, friction; /* --extended, --saturation, ... */
  double speed, rate;             /* -, Hz; valid when has_speed, has_rate */
  const char *kind, *output_path; /* --kind, --output */
  const char *inputs, *outputs;   /* --inputs, --outputs: name lists */
  int has_speed, has_rate;
  /* control design and loops */
  const char *q_diag, *r_diag, *weights, *form, *poles; /* lists, a file */
  const char *signal_input, *signal_output; /* kiwi margin: name or index */
  const char *norm_kind;                    /* h2, hinf */
  const char *controller, *reference;       /* files */
  const char *fb_inputs, *fb_outputs;       /* kiwi feedback: lists */
  const char *quantised;                    /* kiwi loop: outputs list */
  const char *design;                       /* kiwi body-law: pi, lqi, lqg */
  const char *law, *prefix; /* kiwi codegen: plant, pi, lqi, lqg; NAME */
  int single;               /* kiwi codegen --float */
  double limit;             /* kiwi codegen --limit, V */
  int has_limit;
  double bandwidth, speed_noise, voltage_noise; /* rad/s, rad/s, V */
  int has_bandwidth, has_speed_noise, has_voltage_noise;
  /* measured runs: kiwi fit, kiwi validate */
  const char *data, *free_list, *out_path, *output_csv;
  const char *setpoints, *speeds, *currents, *time_column, *time_unit;
  const char *voltages; /* a voltage-driven run's columns */
  double voltage_scale; /* V per logged unit (0: V_supply / 100) */
  int has_voltage_scale;
  double despike; /* the Hampel identifier's k on the speeds (0: off) */
  int has_despike;
  const char *pose_path;          /* kiwi validate --pose: a video's log */
  double pose_offset, max_offset; /* s: the video's clock at t = 0, the
                                     search range */
  int has_pose_offset, has_max_offset;
  const char *delimiter;
  size_t starts, header_rows, unit_row;
  int has_starts, has_header_rows, has_unit_row;
  double current_weight, pose_weight, speed_weight, angle_weight;
  int has_current_weight, has_pose_weight, has_speed_weight, has_angle_weight;
  double pixel; /* m per camera pixel (kiwi slip) */
  int has_pixel;
  size_t order, block_rows; /* kiwi ident; valid when has_* */
  int has_order, has_block_rows;
  const char *subspace_method; /* kiwi ident: n4sid, moesp */
  const char *spec_path;       /* kiwi sweep SPEC.json */
  size_t threads;              /* kiwi sweep --threads; valid when has_ */
  int has_threads, resume;
  size_t folds, black_box; /* kiwi crossval; valid when has_* */
  int has_folds, has_black_box;
  double sign, delay, quantum; /* valid when has_* */
  int has_sign, has_delay, has_quantum;
  int help;
  /* the model's and the input table's names as shown (cli_escape) */
  char source_text[600], input_text[600];
  size_t max_states; /* the command's (cli_command.max_states) */
} cli_options;

/* cli_command.flags */
enum {
  CLI_STDIN_COMMANDS = 1 /* standard input carries commands (kiwi live) */
};

/* The most options one command takes (the parser's bound). */
#define CLI_MAX_OPTIONS 64

/*
 * One command: its name, its option table (option.h) and the text around
 * it, and its body. `kiwi NAME --help` is generated from these (usage.c):
 * the usage line from the table, `intro`, the options with their help,
 * `outro`, and the exit status with `exit_note`. In intro and outro a
 * blank line separates paragraphs, which are filled to the width; a
 * paragraph that starts with a space is printed as written.
 */
typedef struct cli_command {
  const char *name;
  const char *summary;    /* one line for `kiwi --help` */
  const char *positional; /* "SPEC.json" (into spec_path), or NULL */
  const char *intro, *outro, *exit_note; /* may be NULL */
  const struct cli_option *options;
  size_t option_count;
  /* more help after the options (plot's kinds), or NULL */
  void (*more_help)(FILE *out);
  unsigned formats; /* the cli_format values it accepts */
  cli_format default_format;
  unsigned flags; /* CLI_STDIN_COMMANDS */
  int (*run)(const cli_options *options);
  /* 0, or CLI_MAX_STATES for a command whose work is a dense O(n^3)
   * reduction (Schur, Hessenberg, staircases, a dense Jacobian) */
  size_t max_states;
} cli_command;

/* The entries of an option table (for cli_command.option_count). */
#define CLI_LENGTH(table) (sizeof table / sizeof table[0])

/* The --help of a command, generated from its table. */
void cli_usage(const cli_command *command, FILE *out);

/* One item of a help list: `left` in column 2, then `help` filled from
 * column `column` to the width (on the next line when left is longer). */
void cli_usage_item(FILE *out, const char *left, const char *help,
                    size_t column);

/* "text", "json" or "csv". */
const char *cli_format_name(cli_format format);

/* Every command, in the order `kiwi --help` lists them. */
extern const cli_command *const cli_commands[];
extern const size_t cli_command_count;

/* The most states the O(n^3) commands take: 1000 states cost about 10 s
 * on one core of a 2024 server with the reference BLAS (analyze, bode),
 * 3000 about five minutes. Larger systems are refused up front (exit 2);
 * the library itself takes up to KIWI_LTI_MAX_DIM. */
#define CLI_MAX_STATES 1000u

extern const cli_command cli_model;
extern const cli_command cli_codegen;
extern const cli_command cli_report;
extern const cli_command cli_params;
extern const cli_command cli_analyze;
extern const cli_command cli_tf;
extern const cli_command cli_zpk;
extern const cli_command cli_bode;
extern const cli_command cli_nyquist;
extern const cli_command cli_c2d;
extern const cli_command cli_d2c;
extern const cli_command cli_step;
extern const cli_command cli_impulse;
extern const cli_command cli_sim;
extern const cli_command cli_live;
extern const cli_command cli_plot;
extern const cli_command cli_body_law;
extern const cli_command cli_fit;
extern const cli_command cli_validate;
extern const cli_command cli_crossval;
extern const cli_command cli_timing;
extern const cli_command cli_slip;
extern const cli_command cli_ident;
extern const cli_command cli_sweep;
extern const cli_command cli_export;
extern const cli_command cli_lqr;
extern const cli_command cli_kalman;
extern const cli_command cli_place;
extern const cli_command cli_margin;
extern const cli_command cli_norm;
extern const cli_command cli_feedback;
extern const cli_command cli_loop;

/*
 * Reads argv[1..argc-1] of a command into *options. Returns -1 to go on, or
 * the exit status (after printing help or a usage error to the right
 * stream).
 */
int cli_parse(const cli_command *command, int argc, char **argv,
              cli_options *options);

/* A finite number that fills the whole of text into *value: 0, or -1. */
int cli_number(const char *text, double *value);
/* The same for the `length` bytes at text (a field of a list). */
int cli_decimal(const char *text, size_t length, double *value);

#if defined(__GNUC__)
#define CLI_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define CLI_PRINTF(fmt, args)
#endif

/* Records status and the formatted message in *err; returns status. */
int cli_error(kiwi_error *err, int status, const char *format, ...)
    CLI_PRINTF(3, 4);

/* Prints "kiwi: MESSAGE" on stderr and returns the exit status for `status`. */
int cli_fail(const kiwi_error *err, int status);

/* The parameters named by the options: the file, or the built-in Ethon. */
int cli_load_params(const cli_options *options, kiwi_params **out,
                    kiwi_error *err);

/* The system named by the options: --system FILE.json, or the Kiwi model
 * of --params FILE (or of the built-in Ethon). */
int cli_load_system(const cli_options *options, kiwi_lti **out,
                    kiwi_error *err);

/* For the simulating commands: the system (for sizes and names), and with
 * --extended the robot's parameters too (*params stays NULL otherwise). */
int cli_load_simulated(const cli_options *options, kiwi_lti **sys,
                       kiwi_params **params, kiwi_error *err);

/* The CSV header "t,<output names>" (and ",x,y,phi_z" when extended);
 * returns the number of output columns. */
size_t cli_signal_header(FILE *out, const kiwi_lti *sys, int extended);

/* One CSV row: t, then p values, %.17g. */
void cli_signal_row(FILE *out, double t, const double *y, size_t p);

/* Step (impulse = 0) or impulse responses of sys on the grid of the
 * options (--t-end, --dt; sampled systems on their own): *y is malloc'd,
 * m x p x *steps values indexed [input][output][time], followed by the
 * *steps times, at which *times points (the one grid rule of kiwi/simulate.h).
 */
/* Which solver a continuous response runs: "exact" (the zoh recursion,
 * the default) or "cvode" (when --rtol or --atol is given). */
const char *cli_response_solver(const cli_options *options);
int cli_responses(const cli_options *options, const kiwi_lti *sys, int impulse,
                  double **y, size_t *steps, const double **times,
                  kiwi_error *err);

/* gnuplot writing one picture: a pipe to it, the target, and the
 * temporary file and log beside the target. */
typedef struct cli_gnuplot {
  FILE *pipe;
  const char *target;
  char *temp, *log;
  int png;
} cli_gnuplot;

/* Starts gnuplot for `path` (.png or .svg) after checking that the target
 * can be written (its folder exists and is writable, it is not a folder);
 * *err set otherwise (bad name, gnuplot missing). */
int cli_gnuplot_open(cli_gnuplot *gp, const char *path, kiwi_error *err);

/* Ends gnuplot; renames its file onto the target only when gnuplot
 * succeeded, logged no error and the file is whole; CLI_EWRITE
 * otherwise, with nothing left behind. */
int cli_gnuplot_close(cli_gnuplot *gp, kiwi_error *err);

/* gnuplot for --output once everything before went well (*status OK);
 * NULL with *status set when it cannot start, or when *status was not OK
 * (plot is then zeroed, so cli_gnuplot_close is a no-op). */
FILE *cli_plot_open(const cli_options *options, int *status, cli_gnuplot *plot,
                    kiwi_error *err);

/* Ends gnuplot after a failure of the caller's: nothing is written. */
void cli_gnuplot_abandon(cli_gnuplot *gp);

/* A frequency response on the grid of the options (--w, or --w-min,
 * --w-max, --points, or a range around the poles): each array holds
 * pairs x count values, [output][input][frequency]; w and re are malloc'd
 * (im, mag and phase live in re's block). */
typedef struct cli_response {
  size_t count, pairs;
  double *w, *re, *im, *mag, *phase; /* rad/s, -, -, dB, deg */
} cli_response;
int cli_respond(const kiwi_lti *sys, const cli_options *options,
                cli_response *r, kiwi_error *err);

/* The frequencies of --w, or of --w-min, --w-max, --points (default: the
 * system's range, kiwi_lti_frequency_range), malloc'd into *w (rad/s).
 * KIWI_EARG with err untouched when a --w entry was bad (reported). */
int cli_w_grid(const kiwi_lti *sys, const cli_options *options, double **w,
               size_t *count, kiwi_error *err);

/* A simulation driven by the --input table, as kiwi sim runs it (with
 * --extended the pose is in the last 3 of the p outputs). */
typedef struct cli_run {
  kiwi_lti *sys;       /* for sizes and names */
  kiwi_params *params; /* with --extended, else NULL */
  double *t, *y;       /* count times (s); count x p outputs */
  size_t count, p;
  kiwi_error err;
} cli_run;

/* Runs it; returns the exit status (messages printed already). Free *run
 * with cli_run_free whatever the status. */
int cli_simulate_table(const cli_options *options, cli_run *run);
void cli_run_free(cli_run *run);

/* What the options name, for headings: the file, or the built-in Ethon. */
const char *cli_source(const cli_options *options);
/* Sets the names cli_source and the input's messages show from the
 * options' paths (the parser does it; kiwi report again for --compare). */
void cli_name_sources(cli_options *options);

/* The body-velocity law's options (kiwi/control_laws.h) of --bandwidth,
 * --speed-noise, --voltage-noise and the design named (pi, lqi, lqg;
 * NULL: the default), as kiwi body-law and kiwi codegen take them
 * (cmd_body_law.c). */
kiwi_body_options cli_body_options(const cli_options *options,
                                   const char *design);

/* What kiwi codegen writes (codegen_write.c): the discrete sys as
 * DIR/PREFIX.h and DIR/PREFIX.c, in float when `single`; `what` says in
 * their comments what made them. With limit > 0 each output is clipped
 * to +-limit and w (states x outputs) is the anti-windup gain of
 * kiwi_core_law_step. */
typedef struct cli_codegen_spec {
  const kiwi_lti *sys;
  const char *prefix;
  int single;
  const char *what;
  double limit;    /* V; 0: none */
  const double *w; /* with a limit: states x outputs, row-major */
} cli_codegen_spec;

/* The files of spec into dir (made if missing); CLI_EWRITE naming a file
 * that cannot be written. */
int cli_codegen_write(const cli_codegen_spec *spec, const char *dir,
                      kiwi_error *err);

/* Ends a command's output: flushes stdout, reporting a write failure. */
int cli_finish(void);

/* JSON string (with quotes) for plain text; escapes what JSON needs. */
void cli_json_string(FILE *out, const char *text);

/* Untrusted bytes for a message, in single quotes: printable ASCII as it
 * is, anything else (control bytes, escape sequences, a CR, a quote or a
 * backslash) as \xNN, cut with "..." to fit capacity bytes (>= 8). */
char *cli_quote(char *dst, size_t capacity, const char *text, size_t length);

/* The same without the quotes, for a file name shown in a header, a plot
 * title or a comment line: nothing in it can end the line, the quoted
 * gnuplot string or the terminal's state. */
char *cli_escape(char *dst, size_t capacity, const char *text);

/* A number in JSON: %.17g; an infinity as the string "inf" or "-inf"
 * (JSON has none), a NaN as null. */
void cli_json_number(FILE *out, double value);

/* A JSON array of `count` complex values given as (re, im) pairs:
 * [[re, im], ...]. */
void cli_json_complex(FILE *out, const double *pairs, size_t count);

/* A JSON array of names of one signal kind. */
void cli_json_names(FILE *out, const kiwi_lti *sys, kiwi_lti_signal kind,
                    int units);

/* A complex number for people, "-30.5488" or "-1.5 + 2.25i", written into
 * dst (capacity bytes); returns dst. */
char *cli_text_complex(char *dst, size_t capacity, double re, double im);

/* A whole system: A, B, C, D and the names, in each format; `method`
 * (may be NULL) names how a discrete system was sampled. */
int cli_print_system(const kiwi_lti *sys, cli_format format, const char *source,
                     const char *method, kiwi_error *err);

/* The text table of a row-major matrix: a header of the column signals'
 * names, then a row per row signal (%12.5g; 0 as "0", infinities "inf"). */
void cli_matrix_table(FILE *out, const double *data, size_t rows, size_t cols,
                      const kiwi_lti *sys, kiwi_lti_signal row_kind,
                      kiwi_lti_signal col_kind);

/* A polynomial (degree + 1 coefficients, highest power first) in var,
 * "3668.09 s^2 + 3.1e+07 s + 1.1e+09"; roots (count re, im pairs) as
 * "-1, -2 + 3i" or "none" (kiwi tf, kiwi zpk, kiwi report). */
void cli_text_polynomial(FILE *out, const double *c, size_t degree, char var);
void cli_text_roots(FILE *out, const double *pairs, size_t count);

/* gnuplot's palette for every colour map of kiwi plot: viridis
 * (perceptually uniform, readable in grey and by the colour-blind), as
 * matplotlib's 0, 0.25, .. 1 stops. */
#define CLI_GNUPLOT_VIRIDIS                                                    \
  "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', "          \
  "0.75 '#5ec962', 1 '#fde725')"

/* kiwi plot's "wrote FILE" line on stderr (not for kiwi report's own
 * figures, options->plot_quiet). */
void cli_plot_wrote(const cli_options *options);

/* Draws `kind` (step, impulse, pzmap, bode, nyquist, sigma) of sys into
 * path (.svg or .png) with the plot options of o (kiwi plot; kiwi report
 * draws its figures so). */
int cli_plot_system_to(const cli_options *o, const kiwi_lti *sys,
                       const char *kind, const char *path, kiwi_error *err);

/* A row-major matrix in each format; rows/cols label it in text and CSV. */
void cli_print_matrix(FILE *out, cli_format format, char label,
                      const double *data, size_t rows, size_t cols,
                      const kiwi_lti *sys, kiwi_lti_signal row_kind,
                      kiwi_lti_signal col_kind);

/*
 * The next line of `file` into *line (grown as needed, *capacity bytes; the
 * caller frees it), without its '\n' and a '\r' before it. The line is
 * always read to its end. Returns its length, -1 at the end of the input,
 * -2 when out of memory, -4 when it is longer than `limit` bytes; *has_nul
 * says whether it held a NUL byte (which would cut it short in C).
 */
long cli_read_line(FILE *file, char **line, size_t *capacity, size_t limit,
                   int *has_nul);

/* Limits of an input table: rows, and bytes a line. */
#define CLI_TABLE_MAX_ROWS 10000000u
#define CLI_TABLE_MAX_LINE (1u << 20)

/*
 * An input table: a CSV file with a header row (t and one name per input)
 * and rows of `columns` numbers, times strictly increasing; `path` a
 * regular file, or "-" for standard input. On success
 * *times (count values, s) and *values (count x (columns - 1), row-major)
 * are malloc'd for the caller to free. On failure prints
 * "kiwi: FILE:LINE: what was wrong" and returns the exit status.
 */
int cli_read_table(const char *path, size_t columns, double **times,
                   double **values, size_t *count);

/* The same from an open stream (not closed here); `path` names it in
 * messages. The fuzzer reads tables this way from memory. */
int cli_read_table_stream(FILE *file, const char *path, size_t columns,
                          double **times, double **values, size_t *count);

/* ---- arguments of the control commands (control_args.c) ---- */

/* The comma-separated numbers of an option, malloc'd into *out. */
int cli_number_list(const char *list, const char *option, double **out,
                    size_t *count, kiwi_error *err);

/* Poles RE or RE:IM, comma-separated, as (re, im) pairs into *out. */
int cli_pole_list(const char *list, double **out, size_t *count,
                  kiwi_error *err);

/* A signal of sys by name or 1-based index into *index (0-based). */
int cli_signal(const kiwi_lti *sys, kiwi_lti_signal kind, const char *text,
               const char *option, size_t *index, kiwi_error *err);

/* The indices (0-based, malloc'd into *out) of a comma list of signals of
 * sys, by name or 1-based index. */
int cli_signal_list(const kiwi_lti *sys, kiwi_lti_signal kind, const char *list,
                    const char *option, size_t **out, size_t *count,
                    kiwi_error *err);

/* A design's weights (Q n x n, R m x m, N n x m with *has_n): from the
 * JSON file of --weights under keys[0..2] ("Q", "R", "N"), or the
 * diagonals of the options named (identity when not given). */
int cli_weights(const cli_options *options, const char *keys[3],
                const char *options_named[2], size_t n, size_t m, double *Q,
                double *R, double *N, int *has_n, kiwi_error *err);

/* A parameter set as kiwi params prints it (text, JSON, or the CSV that
 * --params reads back), notes[i] (may be NULL, as notes) added to
 * parameter i's description in the CSV. */
void cli_params_write(FILE *out, const kiwi_params *params, cli_format format,
                      const char *source, const char *const *notes);

/* ---- measured runs (run_args.c) ---- */

/* The runs of --data FILE[@NAME=VALUE..][,FILE..] (a FILE may be a glob
 * pattern such as 'driving/gray_*.csv', its matches in order): each file
 * read with the layout of the options (default: the Robotino 2 logs when
 * the first line holds a ';', else a CSV with a header row of names and t
 * in s), each run's own parameter values, and the columns to use. */
#define CLI_MAX_RUNS 4096
#define CLI_MAX_FIXED 8
typedef struct cli_fixed {
  char *names[CLI_MAX_FIXED];
  double values[CLI_MAX_FIXED];
  char *group; /* @group=NAME, or NULL */
} cli_fixed;
typedef struct cli_runs {
  size_t count, capacity;
  kiwi_measurement **data;
  char **files;
  kiwi_fit_run *runs;
  cli_fixed *fixed;
  kiwi_run_columns columns;
  char *column_text; /* the names' storage */
  int motors_given;  /* --setpoints, --speeds or --currents named them */
  int udea;          /* the udea-kiwi logs, recognised (cli_load_runs) */
  double despike;    /* the k the speeds were cleaned with (0: not) */
  size_t spikes;     /* speed values replaced, over all the runs */
} cli_runs;

/* The default --despike: 3 for the udea-kiwi logs (their encoders'
 * single-row glitches, data/udea-kiwi/README.md), 0 (off) for others. */
#define CLI_DESPIKE_UDEA 3.0

/* Replaces each run by a copy whose speed columns (every motor's that the
 * run has) went through the Hampel identifier with this k, a window of 7
 * and one speed quantum as the least departure (kiwi_measurement_hampel);
 * counts the replaced values in runs->spikes. */
int cli_despike_runs(cli_runs *runs, double k, kiwi_error *err);

/* Motor j's column name of kind k (0 set-point, 1 speed, 2 current). */
const char *cli_run_column(const cli_runs *runs, int kind, size_t motor);

/* The runs' columns for a robot of `motors` wheels (a black box of that
 * many inputs; 0: as the options give them): that many motors of the
 * default names, unless the column lists named them (the library then
 * checks that they agree). */
kiwi_run_columns cli_columns_for(const cli_runs *runs, size_t motors);

/* Exit status; on success the runs to free with cli_runs_free, on
 * failure already freed (freeing them again is harmless). */
int cli_load_runs(const cli_options *options, cli_runs *runs);
void cli_runs_free(cli_runs *runs);

/* Run r of runs simulated with p (its own @NAME=VALUE applied) and
 * measured (cmd_fit.c); with series not NULL the simulation (rows x 3
 * speeds, then rows x 3 currents) is handed over, malloc'd. */
int cli_compare_run(const kiwi_params *p, const cli_runs *runs, size_t r,
                    kiwi_run_fit *fit, double **series, kiwi_error *err);

/* Run r's path from its set-points (kiwi_run_path, p with the run's own
 * values) against its camera's (kiwi_run_camera, pixel m per pixel): the
 * distance between their end points and their RMS distance over the rows,
 * mm; NAN for a run without the camera's columns (pose_errors.c). */
int cli_pose_errors(const kiwi_params *p, const cli_runs *runs, size_t r,
                    double pixel, double *final_mm, double *rms_mm,
                    kiwi_error *err);

/* p with run r's own @NAME=VALUE applied, into *own (to free). */
int cli_run_params(const kiwi_params *p, const cli_runs *runs, size_t r,
                   kiwi_params **own, kiwi_error *err);

/* Run r's path from its voltages (kiwi_run_path) against a video's pose
 * log on its own clock (video_path: time_s, x_m, y_m, phi_rad), the
 * video's clock at the run's t = 0 given (--pose-offset) or found from
 * the run's odometry (kiwi_run_clock_offset, within --max-offset, default
 * 10 s); both started where and as the video saw the robot start. */
typedef struct cli_video_result {
  double offset;          /* s */
  double heading;         /* rad: the body's x axis at the start */
  double odometry_rms_mm; /* the odometry's distance at that offset */
  double final_mm, rms_mm;
} cli_video_result;
int cli_video_errors(const kiwi_params *p, const cli_runs *runs, size_t r,
                     const cli_options *o, const char *video_path,
                     cli_video_result *result, kiwi_error *err);

/* ---- the values of a fit's groups (fit_groups.c) ---- */

/* --free's comma-separated names into names (pointers into *copy, which
 * the caller frees), at most KIWI_FIT_MAX_FREE. */
int cli_free_list(const char *list, const char **names, size_t *count,
                  char **copy, kiwi_error *err);

/* Whether a free name has "@GROUP". */
int cli_fit_has_groups(const char *const *names, size_t n);

/* fitted (the shared values) with the values of free names NAME@group
 * from report into a new *out; group NULL: fitted alone. */
int cli_fitted_for(const kiwi_params *fitted, const kiwi_fit_report *report,
                   const char *const *names, size_t n, const char *group,
                   kiwi_params **out, kiwi_error *err);

/* --out: the fitted parameter file, each fitted value's standard error in
 * its description; with groups, one file per group, "{group}" in the
 * path replaced by its name. */
int cli_write_fitted(const cli_options *options, const kiwi_params *fitted,
                     const kiwi_fit_report *report, const char *const *names,
                     size_t n, kiwi_error *err);

/* Run r simulated with the discrete black box sys (kiwi ident;
 * cmd_ident.c): speeds measured, currents NaN; series as above. */
int cli_compare_system(const kiwi_lti *sys, const cli_runs *runs, size_t r,
                       kiwi_run_fit *fit, double **series, kiwi_error *err);

/* ---- kiwi sweep (cmd_sweep.c; sweep_mpi.c with KIWI_MPI) ---- */

/* Monotonic seconds. */
double cli_now(void);

/* One CSV row: sample,status then the values (empty for NaN), %.17g. */
void cli_sweep_format(FILE *out, uint64_t sample, int status,
                      const double *values, size_t count);

/* The header row: sample,status then the sweep's columns (sweep_file.c). */
void cli_sweep_header(FILE *out, const kiwi_sweep *s);

/* --out path opened for the run (sweep_file.c): a regular file locked for
 * as long as *file is open (a second run refused), with `resume` its
 * rows checked against the sweep and the complete ones kept (their count
 * into *first), else emptied; the header written when no row is kept.
 * *sync_fd is the descriptor to fsync, -1 for a pipe or device. */
int cli_sweep_open_out(const char *path, int resume, const kiwi_sweep *s,
                       FILE **file, int *sync_fd, uint64_t *first,
                       kiwi_error *err);

/* The progress line on stderr. */
void cli_sweep_progress(uint64_t done, uint64_t first, uint64_t total,
                        double started);

/* MPI_Init and this process's rank and the number of ranks (0 and 1
 * without KIWI_MPI); the end MPI_Finalize (nothing without). */
void cli_sweep_mpi_begin(int *rank, int *ranks);
void cli_sweep_mpi_end(void);

/* The sweep over the ranks: rank 0 (status its setup's, *first from its
 * resume, out and fd its file) hands out blocks of samples and writes the
 * rows in order, checkpointing each block; the others compute them. */
int cli_sweep_mpi(const kiwi_sweep *s, const kiwi_sweep_options *so, int status,
                  uint64_t *first, FILE *out, int fd, int progress,
                  kiwi_error *err);

/* The one --data run of kiwi validate and kiwi plot --kind validate (what:
 * the command, for the usage message): an exit status; on failure the
 * runs are freed. */
int cli_load_one_run(const cli_options *options, const char *what,
                     cli_runs *runs);

/* The model of the options: the parameters of --params (*p), or the black
 * box of --system (*sys); the other NULL. */
int cli_validate_load(const cli_options *options, kiwi_params **p,
                      kiwi_lti **sys, kiwi_error *err);

/* Run r of runs against the model (the grey box p or the black box sys):
 * its fit, and its model series when `series` is given (one run). */
int cli_validate_one(const kiwi_params *p, const kiwi_lti *sys,
                     const cli_runs *runs, size_t r, kiwi_run_fit *fit,
                     double **series, kiwi_error *err);

/* That run simulated by the black box of --system or the robot of
 * --params, and measured; series as cli_compare_run hands it over. */
int cli_validate_model(const cli_options *options, const cli_runs *runs,
                       kiwi_run_fit *fit, double **series, kiwi_error *err);

/* A driving run's wheel odometry against its camera (cmd_slip.c): the
 * direction (deg, robot frame) and speed (m/s) of its set-point, the
 * distances by the wheels and by the camera (m), the headings (deg). */
typedef struct cli_slip_row {
  double direction, speed, wheels, camera, heading_wheels, heading_camera;
} cli_slip_row;

#define CLI_PIXEL 0.00184 /* m per camera pixel: the source's value */

/* Every run of runs measured so, with the robot of --params and --pixel
 * (m per camera pixel, default CLI_PIXEL); rows holds runs->count. */
int cli_slip_rows(const cli_options *options, const cli_runs *runs,
                  cli_slip_row *rows, kiwi_error *err);

/* 1 - camera / wheels, NaN when the wheels did not move. */
double cli_slip_ratio(const cli_slip_row *row);

/* kiwi plot --kind sweep (plot_sweep.c). */
int cli_plot_sweep(const cli_options *options);

/* kiwi plot --kind slip (plot_slip.c). */
int cli_plot_slip(const cli_options *options);
/* The layout seen from above (plot_layout.c). */
int cli_plot_layout(const cli_options *options);

/* kiwi plot --kind validate (plot_validate.c). */
int cli_plot_validate(const cli_options *options);

/* ---- the sampled-data loop of kiwi loop and kiwi plot --kind loop ---- */

/* A run: the plant (sys; with --extended its robot too), the law at ts,
 * nr references read from --reference (rows at times), and the samples:
 * y (samples x p: the plant's outputs, and the pose with --extended), u
 * (samples x m: the law's outputs). */
typedef struct cli_closed_loop {
  kiwi_lti *sys, *law;
  kiwi_params *params;
  double ts, t_end; /* s */
  size_t nr, q, p, m, samples, rows;
  double *times, *values, *y, *u;
  kiwi_error err;
} cli_closed_loop;

/* Runs the loop the options describe into *run (which the caller frees
 * with cli_loop_free, whatever the outcome). Returns an exit status,
 * every error already printed (usage errors under `who`, "kiwi loop"). */
int cli_loop_simulate(const cli_options *options, const char *who,
                      cli_closed_loop *run);
void cli_loop_free(cli_closed_loop *run);

/* kiwi plot --kind sigma on sys, and --kind loop (plot_control.c). */
int cli_plot_sigma(const cli_options *options, const kiwi_lti *sys,
                   kiwi_error *err);
int cli_plot_loop(const cli_options *options);

/* The references at t (s) as the loop reads them: the table held between
 * its times, its first row before its first time. */
void cli_loop_reference(const cli_closed_loop *run, double t, double *r);

#endif /* CLI_H */
