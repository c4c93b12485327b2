/*
 * `kiwi report`: one self-contained HTML page of a robot's model (or any
 * state-space system): its parameters, matrices, structure, poles and
 * zeros, transfer functions, time and frequency responses (inline SVG
 * drawn by kiwi plot's gnuplot code) and its sampled models.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report.h"
#include "report_html.h"

/* The figures, each a kiwi plot kind: its section, title and alt text. */
static const struct {
  const char *kind, *section, *title, *alt;
} cli_report_figures[] = {
    {"step", "time", "Step responses",
     "Every output's response to a unit step on each input, against time "
     "in s; one line per input-output pair."},
    {"impulse", "time", "Impulse responses",
     "Every output's response to a unit impulse on each input, against "
     "time in s."},
    {"bode", "frequency", "Bode diagram",
     "Magnitude in dB and phase in degrees of every input-output pair "
     "against the frequency in rad/s on a log scale."},
    {"nyquist", "frequency", "Nyquist diagram",
     "Imaginary against real part of every input-output pair's frequency "
     "response."},
    {"sigma", "frequency", "Singular values",
     "The singular values of the frequency response in dB against the "
     "frequency in rad/s."},
    {"pzmap", "structure", "Poles and zeros",
     "Poles (x) and invariant zeros (o) in the complex plane, real part "
     "against imaginary part in 1/s."}};

#define CLI_REPORT_FIGURES                                                     \
  (sizeof cli_report_figures / sizeof cli_report_figures[0])

static void cli_report_nav(FILE *out, int has_params, int has_law,
                           int has_data) {
  static const char *const ids[9] = {"parameters", "model", "structure",
                                     "transfer",   "time",  "frequency",
                                     "sampled",    "law",   "validation"};
  static const char *const names[9] = {"Parameters",
                                       "The model",
                                       "Structure, poles and zeros",
                                       "Transfer functions",
                                       "Time responses",
                                       "Frequency responses",
                                       "Sampled models",
                                       "The body-velocity law",
                                       "Validation against measured runs"};
  fputs("<nav aria-label=\"Contents\"><h2>Contents</h2><ol>\n", out);
  for (int k = has_params ? 0 : 1; k < 9; ++k) {
    if ((k == 7 && !has_law) || (k == 8 && !has_data)) {
      continue;
    }
    fprintf(out, "<li><a href=\"#%s\">%s</a></li>\n", ids[k], names[k]);
  }
  fputs("</ol></nav>\n", out);
}

/* Figure k of robot j, drawn into dir and inlined. */
static int cli_report_figure(const cli_report_page *r, size_t k, size_t j,
                             kiwi_error *err) {
  char path[4096], id[64], title[512];
  snprintf(path, sizeof path, "%s/%s-%zu.svg", r->dir,
           cli_report_figures[k].kind, j);
  snprintf(id, sizeof id, "figure-%s%s", cli_report_figures[k].kind,
           j > 0 ? "-b" : "");
  if (r->robots > 1) {
    snprintf(title, sizeof title, "%s of robot %c", cli_report_figures[k].title,
             j == 0 ? 'A' : 'B');
  } else {
    snprintf(title, sizeof title, "%s", cli_report_figures[k].title);
  }
  int status = cli_plot_system_to(&r->robot[j].options, r->robot[j].sys,
                                  cli_report_figures[k].kind, path, err);
  if (status == KIWI_OK) {
    status = cli_html_figure(r->out, path, id, title, cli_report_figures[k].alt,
                             err);
  }
  (void)unlink(path);
  return cli_html_unavailable(r->out, status, err);
}

/* The figures of one section; with two robots each kind side by side. */
static int cli_report_figures_of(const cli_report_page *r, const char *section,
                                 kiwi_error *err) {
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < CLI_REPORT_FIGURES; ++k) {
    if (strcmp(cli_report_figures[k].section, section) != 0) {
      continue;
    }
    fputs(r->robots > 1 ? "<div class=\"pair\">\n" : "", r->out);
    for (size_t j = 0; status == KIWI_OK && j < r->robots; ++j) {
      status = cli_report_figure(r, k, j, err);
    }
    fputs(r->robots > 1 ? "</div>\n" : "", r->out);
  }
  return status;
}

static int cli_report_write(cli_report_page *r, kiwi_error *err) {
  FILE *out = r->out;
  char title[512];
  snprintf(title, sizeof title, "libkiwidrive report: %s%s%s",
           cli_source(r->options), r->robots > 1 ? " beside " : "",
           r->robots > 1 ? cli_source(&r->robot[1].options) : "");
  cli_html_begin(out, title);
  fputs("<h1>", out);
  cli_html_text(out, title);
  fputs("</h1>\n", out);
  cli_report_summary(r);
  int has_params = r->robot[0].params != NULL ||
                   (r->robots > 1 && r->robot[1].params != NULL);
  cli_report_nav(out, has_params, r->options->law != NULL,
                 r->options->data != NULL);
  if (has_params) {
    cli_report_parameters(r);
  }
  cli_report_model(r);
  int status = cli_report_structure(r, err);
  if (status == KIWI_OK) {
    status = cli_report_figures_of(r, "structure", err);
    cli_html_section_end(out);
  }
  if (status == KIWI_OK) {
    status = cli_report_transfer(r, err);
  }
  static const char *const ids[2] = {"time", "frequency"};
  static const char *const headings[2] = {"Time responses",
                                          "Frequency responses"};
  for (int k = 0; status == KIWI_OK && k < 2; ++k) {
    cli_html_section(out, ids[k], headings[k]);
    status = cli_report_figures_of(r, ids[k], err);
    cli_html_section_end(out);
  }
  if (status == KIWI_OK) {
    status = cli_report_sampled(r, err);
  }
  if (status == KIWI_OK && r->options->law != NULL) {
    status = cli_report_law(r, err);
  }
  if (status == KIWI_OK && r->options->data != NULL) {
    status = cli_report_validation(r, err);
  }
  cli_html_end(out);
  return status;
}

/* Robot k named by options (--compare's for k = 1: a .json file is a
 * system, any other a parameter file). */
static int cli_report_load(cli_report_page *r, size_t k,
                           const cli_options *options, kiwi_error *err) {
  cli_report_robot *robot = &r->robot[k];
  robot->options = *options;
  if (k == 1) {
    size_t length = strlen(options->compare_path);
    int json =
        length > 5 && strcmp(options->compare_path + length - 5, ".json") == 0;
    robot->options.params_path = json ? NULL : options->compare_path;
    robot->options.system_path = json ? options->compare_path : NULL;
    cli_name_sources(&robot->options);
  }
  int status = cli_load_system(&robot->options, &robot->sys, err);
  if (status == KIWI_OK && robot->options.system_path == NULL) {
    status = cli_load_params(&robot->options, &robot->params, err);
  }
  r->robots = k + 1;
  return status;
}

/* The page into a temporary file beside --out, renamed onto it when whole:
 * a failed report leaves no half page. */
static int cli_report_output(cli_report_page *r, kiwi_error *err) {
  const char *target = r->options->out_path;
  size_t length = strlen(target);
  char *temp = malloc(length + 16);
  if (temp == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  snprintf(temp, length + 16, "%s.kiwi-partial", target);
  r->out = fopen(temp, "w");
  int status = r->out == NULL ? cli_error(err, KIWI_EIO,
                                          "--out %s: cannot write it", target)
                              : cli_report_write(r, err);
  if (r->out != NULL && (fclose(r->out) != 0 || status != KIWI_OK)) {
    status =
        status != KIWI_OK
            ? status
            : cli_error(err, KIWI_EIO, "--out %s: the write failed", target);
    (void)unlink(temp);
  }
  if (status == KIWI_OK && rename(temp, target) != 0) {
    status = cli_error(err, KIWI_EIO, "--out %s: cannot write it", target);
    (void)unlink(temp);
  }
  free(temp);
  return status;
}

static int cli_report_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  cli_report_page r = {0};
  r.options = options;
  char dir[] = "/tmp/kiwi-report-XXXXXX";
  int status = cli_report_load(&r, 0, options, &err);
  if (status == KIWI_OK && options->compare_path != NULL) {
    status = cli_report_load(&r, 1, options, &err);
  }
  int made = status == KIWI_OK && mkdtemp(dir) != NULL;
  if (status == KIWI_OK && !made) {
    status = cli_error(&err, KIWI_EIO, "kiwi report: cannot make %s", dir);
  }
  r.dir = dir;
  if (status == KIWI_OK) {
    status = cli_report_output(&r, &err);
  }
  if (made) {
    (void)rmdir(dir);
  }
  for (size_t k = 0; k < 2; ++k) {
    kiwi_params_free(r.robot[k].params);
    kiwi_lti_free(r.robot[k].sys);
  }
  if (status == KIWI_OK) {
    fprintf(stderr, "kiwi report: wrote %s\n", options->out_path);
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

static const cli_option cli_report_options[] = {
    CLI_OPT_MODEL,
    CLI_TEXT("--compare", "B.csv|B.json", compare_path, "empty file name for",
             0,
             "a second robot's parameter file (or a system, by its .json "
             "ending) beside the first in every table and figure: the "
             "parameters in one table with the rows that differ marked, "
             "each section's analyses and each figure for both"),
    CLI_TEXT("--out", "REPORT.html", out_path, "empty file name for",
             CLI_REQUIRED, "the page to write (one self-contained HTML file)"),
    CLI_OPT_TS(0, "the sampling time of the sampled models and of --law's "
                  "law in s (default 0.01)"),
    CLI_WORD("--law", "pi|lqi|lqg", law, cli_designs,
             "--law is pi, lqi or lqg, not", 0,
             "the robot's body-velocity law as kiwi body-law --design "
             "designs it at --ts: its size, its margins loop at a time at "
             "the plant's inputs, and its closed-loop step"),
    CLI_TEXT("--data", "RUN[,RUN..]", data, "empty value for", 0,
             "measured runs (as kiwi validate reads them, separated by "
             "commas) to validate each robot against: errors per channel, "
             "pooled and of the wheel angles, and a figure of each run"),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_RESPONSE_GRID,
    CLI_OPT_FREQUENCIES,
};

const cli_command cli_report = {
    .name = "report",
    .summary = "one self-contained HTML page of the model, its analyses and "
               "figures",
    .intro =
        "Writes REPORT.html: the robot's parameters with units and "
        "descriptions (the file's own, which carry the sources), the "
        "model's signals and matrices, controllability, observability, "
        "stability, poles with their damping, zeros and DC gain, every "
        "channel's transfer function and zero-pole-gain form (a "
        "structurally zero channel shown as such), step and impulse "
        "responses, Bode, Nyquist, singular-value and pole-zero "
        "figures, the model sampled at T by every method, and with --data the "
        "validation against measured runs. The "
        "figures are inline SVG (gnuplot's), so the page opens with "
        "no network, no server and no script, and prints cleanly.",
    .options = cli_report_options,
    .option_count = CLI_LENGTH(cli_report_options),
    .formats = KIWI_FORMAT_TEXT,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_report_run,
};
