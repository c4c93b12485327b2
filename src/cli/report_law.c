/*
 * `kiwi report --law pi|lqi|lqg`: the robot's body-velocity law as kiwi
 * body-law designs it at --ts, its margins loop at a time at the plant's
 * inputs, and kiwi plot --kind loop's closed-loop response to a step in
 * the first reference.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report.h"
#include "report_html.h"

/* L = -(the law's measurement part) (the plant sampled at ts): the loop
 * broken at the plant's inputs, in the negative-feedback convention. */
static int cli_report_open_loop(kiwi_lti **L, const kiwi_lti *plant,
                                const kiwi_lti *law, double ts,
                                kiwi_error *err) {
  size_t n = kiwi_lti_state_count(law), m = kiwi_lti_output_count(law);
  size_t in = kiwi_lti_input_count(law), p = kiwi_lti_output_count(plant);
  size_t q = in - p; /* the references */
  double *b = malloc((n * p + 2 * m * (n + p) + 1) * sizeof(double));
  if (b == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  double *c = b + n * p, *d = c + m * n;
  const double *B = kiwi_lti_data(law, KIWI_LTI_B);
  const double *C = kiwi_lti_data(law, KIWI_LTI_C);
  const double *D = kiwi_lti_data(law, KIWI_LTI_D);
  for (size_t i = 0; i < n; ++i) {
    memcpy(b + i * p, B + i * in + q, p * sizeof(double));
  }
  for (size_t i = 0; i < m; ++i) {
    for (size_t j = 0; j < n; ++j) {
      c[i * n + j] = -C[i * n + j];
    }
    for (size_t j = 0; j < p; ++j) {
      d[i * p + j] = -D[i * in + q + j];
    }
  }
  kiwi_lti *measured = NULL, *sampled = NULL;
  int status = kiwi_lti_create(&measured, n, p, m, ts,
                               kiwi_lti_data(law, KIWI_LTI_A), b, c, d, err);
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(&sampled, plant, ts, NULL, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_series(L, sampled, measured, err);
  }
  kiwi_lti_free(sampled);
  kiwi_lti_free(measured);
  free(b);
  return status;
}

static void cli_report_margin_table(FILE *out, const kiwi_lti *plant,
                                    const kiwi_margins *margins, size_t m) {
  fputs("<table>\n<caption>Margins, loop at a time at the plant's inputs "
        "(the other loops closed)</caption>\n<thead><tr><th scope=\"col\">"
        "loop</th><th scope=\"col\">gain margin (dB)</th><th scope=\"col\">"
        "at (rad/s)</th><th scope=\"col\">phase margin (deg)</th>"
        "<th scope=\"col\">at (rad/s)</th><th scope=\"col\">delay margin "
        "(s)</th></tr></thead>\n<tbody>\n",
        out);
  for (size_t k = 0; k < m; ++k) {
    const kiwi_margins *g = &margins[k];
    fputs("<tr><th scope=\"row\">", out);
    cli_html_text(out, kiwi_lti_name(plant, KIWI_LTI_INPUT, k));
    fprintf(out,
            "</th><td>%.4g</td><td>%.4g</td><td>%.4g</td><td>%.4g</td>"
            "<td>%.4g</td></tr>\n",
            g->gain_margin_db, g->w_gain, g->phase_margin, g->w_phase,
            g->delay_margin);
  }
  fputs("</tbody></table>\n", out);
}

/* The law as JSON at path. */
static int cli_report_write_law(const kiwi_lti *law, const char *path,
                                kiwi_error *err) {
  size_t length = 0;
  int need = kiwi_lti_write_json(law, NULL, 0, NULL, err); /* a size query */
  int status = need < 0 ? need : KIWI_OK;
  char *text = status == KIWI_OK ? malloc((size_t)need) : NULL;
  if (status == KIWI_OK && text == NULL) {
    status = cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_write_json(law, text, (size_t)need, &length, err);
  }
  FILE *file = status == KIWI_OK ? fopen(path, "w") : NULL;
  if (status == KIWI_OK) {
    int written = file != NULL && fputs(text, file) >= 0;
    if ((file != NULL && fclose(file) != 0) || !written) {
      status = cli_error(err, KIWI_EIO, "kiwi report: cannot write %s", path);
    }
  }
  free(text);
  return status;
}

/* The references of q inputs at rest, then 0.2 (of the first one's unit)
 * in the first from 0.1 s on, as kiwi loop reads them. */
static int cli_report_write_step(const kiwi_lti *law, size_t q,
                                 const char *path, kiwi_error *err) {
  FILE *file = fopen(path, "w");
  if (file == NULL) {
    return cli_error(err, KIWI_EIO, "kiwi report: cannot write %s", path);
  }
  fputs("t", file);
  for (size_t i = 0; i < q; ++i) {
    fprintf(file, ",%s", kiwi_lti_name(law, KIWI_LTI_INPUT, i));
  }
  for (int row = 0; row < 2; ++row) {
    fprintf(file, "\n%s", row == 0 ? "0" : "0.1");
    for (size_t i = 0; i < q; ++i) {
      fputs(row == 1 && i == 0 ? ",0.2" : ",0", file);
    }
  }
  fputc('\n', file);
  return fclose(file) == 0
             ? KIWI_OK
             : cli_error(err, KIWI_EIO, "kiwi report: cannot write %s", path);
}

/* The closed loop's figure: kiwi plot --kind loop of the law (JSON in
 * dir) against the robot's model, the step of cli_report_write_step. */
static int cli_report_loop_figure(const cli_report_page *r, size_t k,
                                  const kiwi_lti *law, kiwi_error *err) {
  char json[4096], refs[4096], svg[4096], id[64];
  snprintf(json, sizeof json, "%s/law-%zu.json", r->dir, k);
  snprintf(refs, sizeof refs, "%s/reference-%zu.csv", r->dir, k);
  snprintf(svg, sizeof svg, "%s/loop-%zu.svg", r->dir, k);
  snprintf(id, sizeof id, "figure-loop%s", k > 0 ? "-b" : "");
  size_t q = kiwi_lti_input_count(law) - kiwi_lti_output_count(r->robot[k].sys);
  int status = cli_report_write_law(law, json, err);
  if (status == KIWI_OK) {
    status = cli_report_write_step(law, q, refs, err);
  }
  cli_options o = r->robot[k].options;
  o.controller = json;
  o.reference = refs;
  o.t_end = 1.5;
  o.has_t_end = 1;
  o.kind = "loop";
  o.plot_quiet = 1;
  o.output_path = svg;
  if (status == KIWI_OK && cli_plot_loop(&o) != KIWI_EXIT_OK) {
    status = cli_error(err, KIWI_EIO,
                       "kiwi report: no closed-loop figure "
                       "(above)");
  }
  if (status == KIWI_OK) {
    status = cli_html_figure(
        r->out, svg, id, "Closed-loop step",
        "The plant's outputs that have a reference against them (a step of "
        "0.2 in the first at 0.1 s), and the law's voltages below, against "
        "time in s.",
        err);
  }
  (void)unlink(json);
  (void)unlink(refs);
  (void)unlink(svg);
  return status;
}

/* Robot k's law: its signals, matrices, margins and closed loop. */
static int cli_report_law_of(const cli_report_page *r, size_t k, double ts,
                             kiwi_error *err) {
  const cli_report_robot *robot = &r->robot[k];
  if (robot->params == NULL) {
    fputs("<p>A --system has no robot to design a body-velocity law for.</p>"
          "\n",
          r->out);
    return KIWI_OK;
  }
  kiwi_body_options bo = cli_body_options(&robot->options, r->options->law);
  kiwi_lti *law = NULL, *L = NULL;
  int status = kiwi_body_law(&law, robot->params, ts, &bo, err);
  if (status == KIWI_OK) {
    status = cli_report_open_loop(&L, robot->sys, law, ts, err);
  }
  size_t m = status == KIWI_OK ? kiwi_lti_input_count(L) : 0;
  kiwi_margins *margins = m > 0 ? calloc(m, sizeof *margins) : NULL;
  if (status == KIWI_OK && margins == NULL) {
    status = cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  for (size_t j = 0; j < m && margins != NULL; ++j) {
    margins[j] = (kiwi_margins)KIWI_MARGINS_INIT;
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_loop_margins(L, margins, m, err);
  }
  if (status == KIWI_OK) {
    fprintf(r->out,
            "<p>The %s law at ts = %g s: %zu states, %zu inputs (the "
            "references, then the measurements), %zu outputs (the "
            "voltages).</p>\n",
            r->options->law, ts, kiwi_lti_state_count(law),
            kiwi_lti_input_count(law), kiwi_lti_output_count(law));
    cli_report_margin_table(r->out, robot->sys, margins, m);
    status = cli_report_loop_figure(r, k, law, err);
  }
  free(margins);
  kiwi_lti_free(L);
  kiwi_lti_free(law);
  return status;
}

int cli_report_law(const cli_report_page *r, kiwi_error *err) {
  double ts = cli_report_ts(r->options);
  cli_html_section(r->out, "law", "The body-velocity law");
  fprintf(r->out,
          "<p>As <code>kiwi body-law --design %s --ts %g</code> designs it "
          "(docs/control.md).</p>\n",
          r->options->law, ts);
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < r->robots; ++k) {
    cli_report_robot_heading(r, k);
    status =
        cli_html_unavailable(r->out, cli_report_law_of(r, k, ts, err), err);
  }
  cli_html_section_end(r->out);
  return status;
}
