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

static void cli_report_nav(FILE *out, int has_params) {
  static const char *const ids[7] = {"parameters", "model", "structure",
                                     "transfer",   "time",  "frequency",
                                     "sampled"};
  static const char *const names[7] = {
      "Parameters",         "The model",      "Structure, poles and zeros",
      "Transfer functions", "Time responses", "Frequency responses",
      "Sampled models"};
  fputs("<nav aria-label=\"Contents\"><h2>Contents</h2><ol>\n", out);
  for (int k = has_params ? 0 : 1; k < 7; ++k) {
    fprintf(out, "<li><a href=\"#%s\">%s</a></li>\n", ids[k], names[k]);
  }
  fputs("</ol></nav>\n", out);
}

/* The figures of one section, drawn into dir and inlined. */
static int cli_report_figures_of(const cli_report_page *r, const char *section,
                                 kiwi_error *err) {
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < CLI_REPORT_FIGURES; ++k) {
    if (strcmp(cli_report_figures[k].section, section) != 0) {
      continue;
    }
    char path[4096], id[64];
    snprintf(path, sizeof path, "%s/%s.svg", r->dir,
             cli_report_figures[k].kind);
    snprintf(id, sizeof id, "figure-%s", cli_report_figures[k].kind);
    status = cli_plot_system_to(r->options, r->sys, cli_report_figures[k].kind,
                                path, err);
    if (status == KIWI_OK) {
      status = cli_html_figure(r->out, path, id, cli_report_figures[k].title,
                               cli_report_figures[k].alt, err);
    }
    (void)unlink(path);
  }
  return status;
}

static int cli_report_write(cli_report_page *r, kiwi_error *err) {
  FILE *out = r->out;
  char title[512];
  snprintf(title, sizeof title, "libkiwidrive report: %s",
           cli_source(r->options));
  cli_html_begin(out, title);
  fputs("<h1>", out);
  cli_html_text(out, title);
  fputs("</h1>\n", out);
  cli_report_summary(r);
  cli_report_nav(out, r->params != NULL);
  if (r->params != NULL) {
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
  cli_html_end(out);
  return status;
}

/* The page into a temporary file beside --out, renamed onto it when whole:
 * a failed report leaves no half page. */
static int cli_report_run(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  cli_report_page r = {0};
  r.options = options;
  char dir[] = "/tmp/kiwi-report-XXXXXX";
  int status = cli_load_system(options, &r.sys, &err);
  if (status == KIWI_OK && options->system_path == NULL) {
    status = cli_load_params(options, &r.params, &err);
  }
  if (status == KIWI_OK && mkdtemp(dir) == NULL) {
    status = cli_error(&err, KIWI_EIO, "kiwi report: cannot make %s", dir);
  }
  r.dir = dir;
  size_t length = strlen(options->out_path);
  char *temp = malloc(length + 16);
  if (status == KIWI_OK && temp == NULL) {
    status = cli_error(&err, KIWI_ENOMEM, "out of memory");
  }
  if (status == KIWI_OK) {
    snprintf(temp, length + 16, "%s.kiwi-partial", options->out_path);
    r.out = fopen(temp, "w");
    if (r.out == NULL) {
      status = cli_error(&err, KIWI_EIO, "--out %s: cannot write it",
                         options->out_path);
    }
  }
  if (status == KIWI_OK) {
    status = cli_report_write(&r, &err);
  }
  if (r.out != NULL && (fclose(r.out) != 0 || status != KIWI_OK)) {
    status = status != KIWI_OK
                 ? status
                 : cli_error(&err, KIWI_EIO, "--out %s: the write failed",
                             options->out_path);
    (void)unlink(temp);
  }
  if (status == KIWI_OK && rename(temp, options->out_path) != 0) {
    status = cli_error(&err, KIWI_EIO, "--out %s: cannot write it",
                       options->out_path);
    (void)unlink(temp);
  }
  if (strcmp(dir, "/tmp/kiwi-report-XXXXXX") != 0) {
    (void)rmdir(dir);
  }
  free(temp);
  kiwi_params_free(r.params);
  kiwi_lti_free(r.sys);
  if (status == KIWI_OK) {
    fprintf(stderr, "kiwi report: wrote %s\n", options->out_path);
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

static const cli_option cli_report_options[] = {
    CLI_OPT_MODEL,
    CLI_TEXT("--out", "REPORT.html", out_path, "empty file name for",
             CLI_REQUIRED, "the page to write (one self-contained HTML file)"),
    CLI_OPT_TS(0, "the sampling time of the sampled models in s (default: "
                  "a tenth of the fastest pole's time constant, rounded "
                  "down to 1, 2 or 5 times a power of ten)"),
    CLI_OPT_RESPONSE_GRID,
    CLI_OPT_FREQUENCIES,
};

const cli_command cli_report = {
    .name = "report",
    .summary = "one self-contained HTML page of the model, its analyses and "
               "figures",
    .intro = "Writes REPORT.html: the robot's parameters with units and "
             "descriptions (the file's own, which carry the sources), the "
             "model's signals and matrices, controllability, observability, "
             "stability, poles with their damping, zeros and DC gain, every "
             "channel's transfer function and zero-pole-gain form (a "
             "structurally zero channel shown as such), step and impulse "
             "responses, Bode, Nyquist, singular-value and pole-zero "
             "figures, and the model sampled at T by every method. The "
             "figures are inline SVG (gnuplot's), so the page opens with "
             "no network, no server and no script, and prints cleanly.",
    .options = cli_report_options,
    .option_count = CLI_LENGTH(cli_report_options),
    .formats = KIWI_FORMAT_TEXT,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_report_run,
};
