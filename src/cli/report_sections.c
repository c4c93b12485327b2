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

void cli_report_robot_heading(const cli_report_page *r, size_t k) {
  if (r->robots < 2) {
    return;
  }
  fprintf(r->out, "<h3>Robot %c: ", k == 0 ? 'A' : 'B');
  cli_html_text(r->out, cli_source(&r->robot[k].options));
  fputs("</h3>\n", r->out);
}

void cli_report_summary(const cli_report_page *r) {
  for (size_t k = 0; k < r->robots; ++k) {
    const kiwi_lti *sys = r->robot[k].sys;
    double ts = kiwi_lti_ts(sys);
    if (r->robots > 1) {
      fprintf(r->out, "<p>Robot %c: ", k == 0 ? 'A' : 'B');
    } else {
      fputs("<p>", r->out);
    }
    if (ts > 0.0) {
      fprintf(r->out, "A discrete system (ts = %g s)", ts);
    } else {
      fputs("A continuous system", r->out);
    }
    fprintf(r->out, " of %zu states, %zu inputs and %zu outputs, from <code>",
            kiwi_lti_state_count(sys), kiwi_lti_input_count(sys),
            kiwi_lti_output_count(sys));
    cli_html_text(r->out, cli_source(&r->robot[k].options));
    fputs("</code>.</p>\n", r->out);
  }
  fprintf(r->out,
          "<p>Written by <code>kiwi report</code> of libkiwidrive %s. Every "
          "number is the library's; the figures are gnuplot's, inline. Units "
          "are SI throughout (rad, rad/s, A, V, m, s).</p>\n",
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

/* Row k of the parameters table: each robot's value (blank where its
 * file does not use the name), the unit and the first description. */
static void cli_report_parameter_row(const cli_report_page *r, size_t k) {
  FILE *out = r->out;
  const char *name = kiwi_params_name(k);
  double values[2] = {0.0, 0.0};
  int has[2] = {0, 0}, any = 0;
  char described[1024] = "";
  for (size_t j = 0; j < r->robots; ++j) {
    const kiwi_params *p = r->robot[j].params;
    has[j] = p != NULL && kiwi_params_applies(p, k) &&
             kiwi_params_get(p, name, &values[j], NULL) == KIWI_OK;
    any |= has[j];
    if (has[j] && described[0] == '\0') {
      cli_file_description(r->robot[j].options.params_path, name, described,
                           sizeof described);
    }
  }
  if (!any) {
    return;
  }
  int differs = r->robots > 1 && (has[0] != has[1] || values[0] != values[1]);
  fprintf(out, "<tr%s><th scope=\"row\">", differs ? " class=\"differs\"" : "");
  cli_html_text(out, name);
  fputs("</th>", out);
  for (size_t j = 0; j < r->robots; ++j) {
    if (has[j]) {
      fprintf(out, "<td>%.10g</td>", values[j]);
    } else {
      fputs("<td></td>", out);
    }
  }
  fputs("<td>", out);
  cli_html_text(out, kiwi_params_unit(k));
  fputs("</td><td style=\"text-align:left\">", out);
  cli_html_text(out,
                described[0] != '\0' ? described : kiwi_params_description(k));
  fputs("</td></tr>\n", out);
}

void cli_report_parameters(const cli_report_page *r) {
  FILE *out = r->out;
  cli_html_section(out, "parameters", "Parameters");
  fputs("<div class=\"scroll\"><table>\n<caption>The parameters (SI units; "
        "the description is the file's own where it gives one, else the "
        "library's",
        out);
  fputs(r->robots > 1 ? "; rows that differ are marked)" : ")", out);
  fputs("</caption>\n<thead><tr><th scope=\"col\">name</th>", out);
  for (size_t j = 0; j < r->robots; ++j) {
    fprintf(out, "<th scope=\"col\">value%s</th>",
            r->robots > 1 ? (j == 0 ? ", A" : ", B") : "");
  }
  fputs("<th scope=\"col\">unit</th><th scope=\"col\">description and "
        "source</th></tr></thead>\n<tbody>\n",
        out);
  for (size_t k = 0; k < kiwi_params_name_count(); ++k) {
    cli_report_parameter_row(r, k);
  }
  fputs("</tbody></table></div>\n", out);
  for (size_t j = 0; j < r->robots; ++j) {
    if (r->robot[j].params != NULL && r->robot[j].options.params_path == NULL) {
      fputs("<p>The built-in MOGI Ethon: Raj and Czmerk, Table A1.</p>\n", out);
    }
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

static void cli_report_model_of(FILE *out, const kiwi_lti *sys) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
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
}

void cli_report_model(const cli_report_page *r) {
  cli_html_section(r->out, "model", "The model");
  fputs("<p>x' = A x + B u, y = C x + D u (x[k+1] and y[k] for a discrete "
        "system).</p>\n",
        r->out);
  for (size_t k = 0; k < r->robots; ++k) {
    cli_report_robot_heading(r, k);
    cli_report_model_of(r->out, r->robot[k].sys);
  }
  cli_html_section_end(r->out);
}
