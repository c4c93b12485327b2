/*
 * `kiwi report`'s sections (report.h): each one a table or a few, from
 * the library's own analyses, in the page's HTML (report_html.h).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report.h"
#include "report_html.h"

void cli_report_summary(const cli_report_page *r) {
  const kiwi_lti *sys = r->sys;
  double ts = kiwi_lti_ts(sys);
  fputs("<p>", r->out);
  if (ts > 0.0) {
    fprintf(r->out, "A discrete system (ts = %g s)", ts);
  } else {
    fputs("A continuous system", r->out);
  }
  fprintf(r->out, " of %zu states, %zu inputs and %zu outputs, from <code>",
          kiwi_lti_state_count(sys), kiwi_lti_input_count(sys),
          kiwi_lti_output_count(sys));
  cli_html_text(r->out, cli_source(r->options));
  fprintf(r->out,
          "</code>; written by <code>kiwi report</code> of libkiwidrive "
          "%s. Every number is the library's; the figures are gnuplot's, "
          "inline. Units are SI throughout (rad, rad/s, A, V, m, s).</p>\n",
          kiwi_version_string());
}

/* The description the robot's file gives `name` (its fourth field, which
 * carries the value's source), into text; "" when it gives none. */
static void cli_file_description(const char *path, const char *name, char *text,
                                 size_t capacity) {
  text[0] = '\0';
  FILE *in = path != NULL && strcmp(path, "-") != 0 ? fopen(path, "r") : NULL;
  char *line = NULL;
  size_t size = 0, length = strlen(name);
  int nul = 0;
  while (in != NULL &&
         cli_read_line(in, &line, &size, CLI_TABLE_MAX_LINE, &nul) >= 0) {
    if (strncmp(line, name, length) != 0 || line[length] != ',') {
      continue;
    }
    const char *field = line;
    for (int k = 0; k < 3 && field != NULL; ++k) {
      field = strchr(field + (k > 0), ',');
    }
    if (field != NULL) {
      snprintf(text, capacity, "%s", field + 1);
    }
    break;
  }
  free(line);
  if (in != NULL) {
    fclose(in);
  }
}

void cli_report_parameters(const cli_report_page *r) {
  FILE *out = r->out;
  const char *path = r->options->params_path;
  cli_html_section(out, "parameters", "Parameters");
  fputs("<div class=\"scroll\"><table>\n<caption>The robot's parameters (SI "
        "units; the description is the file's own where it gives one, else "
        "the library's)</caption>\n<thead><tr><th scope=\"col\">name</th>"
        "<th scope=\"col\">value</th><th scope=\"col\">unit</th>"
        "<th scope=\"col\">description and source</th></tr></thead>\n"
        "<tbody>\n",
        out);
  for (size_t k = 0; k < kiwi_params_name_count(); ++k) {
    const char *name = kiwi_params_name(k);
    double value = 0.0;
    if (!kiwi_params_applies(r->params, k) ||
        kiwi_params_get(r->params, name, &value, NULL) != KIWI_OK) {
      continue;
    }
    char described[1024];
    cli_file_description(path, name, described, sizeof described);
    fputs("<tr><th scope=\"row\">", out);
    cli_html_text(out, name);
    fprintf(out, "</th><td>%.10g</td><td>", value);
    cli_html_text(out, kiwi_params_unit(k));
    fputs("</td><td style=\"text-align:left\">", out);
    cli_html_text(out, described[0] != '\0' ? described
                                            : kiwi_params_description(k));
    fputs("</td></tr>\n", out);
  }
  fputs("</tbody></table></div>\n", out);
  if (path == NULL) {
    fputs("<p>The built-in MOGI Ethon: Raj and Czmerk, Table A1.</p>\n", out);
  }
  cli_html_section_end(out);
}

static void cli_report_signals(FILE *out, const kiwi_lti *sys,
                               kiwi_lti_signal kind, const char *caption,
                               size_t count) {
  fputs("<table>\n<caption>", out);
  cli_html_text(out, caption);
  fputs("</caption>\n<thead><tr><th scope=\"col\">#</th><th scope=\"col\">"
        "name</th><th scope=\"col\">unit</th></tr></thead>\n<tbody>\n",
        out);
  for (size_t k = 0; k < count; ++k) {
    fprintf(out, "<tr><td>%zu</td><th scope=\"row\">", k + 1);
    cli_html_text(out, kiwi_lti_name(sys, kind, k));
    fputs("</th><td>", out);
    cli_html_text(out, kiwi_lti_unit(sys, kind, k));
    fputs("</td></tr>\n", out);
  }
  fputs("</tbody></table>\n", out);
}

void cli_report_model(const cli_report_page *r) {
  FILE *out = r->out;
  const kiwi_lti *sys = r->sys;
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  cli_html_section(out, "model", "The model");
  fputs("<p>x' = A x + B u, y = C x + D u (x[k+1] and y[k] for a discrete "
        "system).</p>\n",
        out);
  if (n > 0) {
    cli_report_signals(out, sys, KIWI_LTI_STATE, "States", n);
  }
  cli_report_signals(out, sys, KIWI_LTI_INPUT, "Inputs", m);
  cli_report_signals(out, sys, KIWI_LTI_OUTPUT, "Outputs", p);
  if (n > 0) {
    cli_html_matrix(out, "A", kiwi_lti_data(sys, KIWI_LTI_A), n, n, sys,
                    KIWI_LTI_STATE, KIWI_LTI_STATE);
    cli_html_matrix(out, "B", kiwi_lti_data(sys, KIWI_LTI_B), n, m, sys,
                    KIWI_LTI_STATE, KIWI_LTI_INPUT);
    cli_html_matrix(out, "C", kiwi_lti_data(sys, KIWI_LTI_C), p, n, sys,
                    KIWI_LTI_OUTPUT, KIWI_LTI_STATE);
  }
  cli_html_matrix(out, "D", kiwi_lti_data(sys, KIWI_LTI_D), p, m, sys,
                  KIWI_LTI_OUTPUT, KIWI_LTI_INPUT);
  cli_html_section_end(out);
}
