/*
 * `kiwi report`'s analysis sections (report.h): structure, poles, zeros
 * and DC gain; the transfer functions of every channel; the sampled
 * models of every method.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report.h"
#include "report_html.h"

static const char *cli_yes(int value) { return value ? "yes" : "no"; }

static void cli_report_poles(FILE *out, const double *poles, const double *wn,
                             const double *zeta, size_t n) {
  fputs("<table>\n<caption>Poles</caption>\n<thead><tr><th scope=\"col\">"
        "pole</th><th scope=\"col\">natural frequency (rad/s)</th>"
        "<th scope=\"col\">damping</th></tr></thead>\n<tbody>\n",
        out);
  for (size_t k = 0; k < n; ++k) {
    char text[64];
    fprintf(out, "<tr><td>%s</td><td>%.6g</td><td>%.4g</td></tr>\n",
            cli_text_complex(text, sizeof text, poles[2 * k], poles[2 * k + 1]),
            wn[k], zeta[k]);
  }
  fputs("</tbody></table>\n", out);
}

static void cli_report_properties(FILE *out, const kiwi_structure *s, size_t n,
                                  kiwi_stability stability, size_t zeros,
                                  const double *z) {
  fputs("<table>\n<caption>Structure</caption>\n<thead><tr>"
        "<th scope=\"col\">property</th><th scope=\"col\">value</th></tr>"
        "</thead>\n<tbody>\n",
        out);
  fprintf(out,
          "<tr><th scope=\"row\">controllable</th><td>%s (rank %zu of "
          "%zu)</td></tr>\n<tr><th scope=\"row\">observable</th><td>%s "
          "(rank %zu of %zu)</td></tr>\n<tr><th scope=\"row\">stabilizable"
          "</th><td>%s</td></tr>\n<tr><th scope=\"row\">detectable</th>"
          "<td>%s</td></tr>\n<tr><th scope=\"row\">stability</th><td>%s"
          "</td></tr>\n<tr><th scope=\"row\">invariant zeros</th><td>",
          cli_yes(s->controllable), s->ctrb_rank, n, cli_yes(s->observable),
          s->obsv_rank, n, cli_yes(s->stabilizable), cli_yes(s->detectable),
          kiwi_stability_name(stability));
  cli_text_roots(out, z, zeros);
  fputs("</td></tr>\n</tbody></table>\n", out);
}

static int cli_report_structure_of(FILE *out, const kiwi_lti *sys,
                                   kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), m = kiwi_lti_input_count(sys),
         p = kiwi_lti_output_count(sys);
  double *work = malloc((6 * n + p * m + 1) * sizeof(double));
  if (work == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  double *poles = work, *zeros = poles + 2 * n, *wn = zeros + 2 * n,
         *zeta = wn + n, *gain = zeta + n;
  kiwi_structure s = KIWI_STRUCTURE_INIT;
  kiwi_stability stability = KIWI_STABLE;
  size_t zero_count = 0, rank = 0, boundary = 0, infinite = 0;
  int status = kiwi_lti_structure(sys, NULL, &s, err);
  if (status == KIWI_OK) {
    status = kiwi_lti_poles(sys, poles, n, err);
  }
  if (status == KIWI_OK) { /* without SLICOT: noted, no zeros listed */
    status = cli_html_unavailable(
        out, kiwi_lti_zeros(sys, NULL, zeros, n, &zero_count, &rank, err), err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_stability(sys, NULL, &stability, &boundary, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_damping(sys, wn, zeta, n, err);
  }
  int dc = status == KIWI_OK
               ? kiwi_lti_dc_gain(sys, NULL, gain, p * m, &infinite, err)
               : status;
  if (status == KIWI_OK && (dc == KIWI_OK || dc == KIWI_EUNAVAILABLE)) {
    cli_report_properties(out, &s, n, stability, zero_count, zeros);
    cli_report_poles(out, poles, wn, zeta, n);
  }
  if (status == KIWI_OK && dc == KIWI_OK) {
    cli_html_matrix(out,
                    infinite ? "DC gain (inf: a channel with an integrator)"
                             : "DC gain",
                    gain, p, m, sys, KIWI_LTI_OUTPUT, KIWI_LTI_INPUT);
  } else if (status == KIWI_OK) {
    status = cli_html_unavailable(out, dc, err);
  }
  free(work);
  return status;
}

int cli_report_structure(const cli_report_page *r, kiwi_error *err) {
  cli_html_section(r->out, "structure", "Structure, poles and zeros");
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < r->robots; ++k) {
    cli_report_robot_heading(r, k);
    status = cli_report_structure_of(r->out, r->robot[k].sys, err);
  }
  return status;
}

/* One channel's row: its tf and zpk, or "structurally zero". */
static void cli_report_channel(FILE *out, const kiwi_lti *sys,
                               const kiwi_transfer *t, size_t i, size_t j) {
  char var = kiwi_lti_ts(sys) > 0.0 ? 'z' : 's';
  kiwi_tf_view tf;
  kiwi_zpk_view zpk;
  (void)kiwi_transfer_tf(t, i, j, &tf, NULL);
  (void)kiwi_transfer_zpk(t, i, j, &zpk, NULL);
  fputs("<tr><th scope=\"row\">", out);
  cli_html_text(out, kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i));
  fputs(" / ", out);
  cli_html_text(out, kiwi_lti_name(sys, KIWI_LTI_INPUT, j));
  fputs("</th>", out);
  if (zpk.gain == 0.0) {
    fputs("<td colspan=\"5\" class=\"zero\">0: structurally zero (no path "
          "from the input to the output)</td></tr>\n",
          out);
    return;
  }
  fputs("<td style=\"text-align:left\">", out);
  cli_text_polynomial(out, tf.num, tf.num_degree, var);
  fputs("</td><td style=\"text-align:left\">", out);
  cli_text_polynomial(out, tf.den, tf.den_degree, var);
  fprintf(out, "</td><td>%.6g</td><td style=\"text-align:left\">", zpk.gain);
  cli_text_roots(out, zpk.zeros, zpk.zero_count);
  fputs("</td><td style=\"text-align:left\">", out);
  cli_text_roots(out, zpk.poles, zpk.pole_count);
  fputs("</td></tr>\n", out);
}

static int cli_report_transfer_of(FILE *out, const kiwi_lti *sys,
                                  kiwi_error *err) {
  kiwi_transfer *t = NULL;
  int status = kiwi_transfer_create(&t, sys, NULL, err);
  if (status != KIWI_OK) {
    return cli_html_unavailable(out, status, err);
  }
  fputs("<div class=\"scroll\"><table>\n<caption>Channels</caption>\n"
        "<thead><tr><th scope=\"col\">output / input</th><th scope=\"col\">"
        "numerator</th><th scope=\"col\">denominator</th><th scope=\"col\">"
        "gain</th><th scope=\"col\">zeros</th><th scope=\"col\">poles</th>"
        "</tr></thead>\n<tbody>\n",
        out);
  for (size_t i = 0; i < kiwi_transfer_output_count(t); ++i) {
    for (size_t j = 0; j < kiwi_transfer_input_count(t); ++j) {
      cli_report_channel(out, sys, t, i, j);
    }
  }
  fputs("</tbody></table></div>\n", out);
  kiwi_transfer_free(t);
  return KIWI_OK;
}

int cli_report_transfer(const cli_report_page *r, kiwi_error *err) {
  cli_html_section(r->out, "transfer", "Transfer functions");
  fputs("<p>Every channel from its own minimal realisation: numerator and "
        "denominator (highest power first) and the zero-pole-gain form.</p>"
        "\n",
        r->out);
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < r->robots; ++k) {
    cli_report_robot_heading(r, k);
    status = cli_report_transfer_of(r->out, r->robot[k].sys, err);
  }
  cli_html_section_end(r->out);
  return status;
}

/* One method's row: the largest |z| and the stability of its model. */
static int cli_report_method(FILE *out, const kiwi_lti *sys,
                             kiwi_c2d_method method, double ts,
                             kiwi_error *err) {
  kiwi_c2d_options o = KIWI_C2D_OPTIONS_INIT;
  o.method = method;
  o.prewarp = 0.5 * 3.14159265358979323846 / ts; /* half Nyquist */
  kiwi_lti *d = NULL;
  size_t n = 0, boundary = 0;
  double *poles = NULL, radius = 0.0;
  kiwi_stability stability = KIWI_STABLE;
  int status = kiwi_lti_c2d(&d, sys, ts, &o, err);
  if (status == KIWI_OK) { /* matched: a state per channel's pole */
    n = kiwi_lti_state_count(d);
    poles = malloc((2 * n + 1) * sizeof(double));
    status = poles == NULL ? cli_error(err, KIWI_ENOMEM, "out of memory")
                           : kiwi_lti_poles(d, poles, n, err);
  }
  if (status == KIWI_OK) {
    status = kiwi_lti_stability(d, NULL, &stability, &boundary, err);
  }
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    radius = fmax(radius, hypot(poles[2 * k], poles[2 * k + 1]));
  }
  if (status == KIWI_OK) {
    fprintf(out,
            "<tr><th scope=\"row\">%s</th><td>%zu</td><td>%.10g</td>"
            "<td>%s</td><td>%zu</td></tr>\n",
            kiwi_c2d_method_name(method), n, radius,
            kiwi_stability_name(stability), boundary);
  } else if (status != KIWI_ENOMEM) { /* the method's own refusal, shown */
    fprintf(out,
            "<tr><th scope=\"row\">%s</th><td colspan=\"4\" "
            "style=\"text-align:left\">not applicable: ",
            kiwi_c2d_method_name(method));
    cli_html_text(out, err->message);
    fputs("</td></tr>\n", out);
    status = KIWI_OK;
  }
  free(poles);
  kiwi_lti_free(d);
  return status;
}

static int cli_report_sampled_of(FILE *out, const kiwi_lti *sys, double ts,
                                 kiwi_error *err) {
  if (kiwi_lti_ts(sys) > 0.0 || kiwi_lti_state_count(sys) == 0) {
    fputs("<p>The system is already discrete, or a static gain: nothing to "
          "sample.</p>\n",
          out);
    return KIWI_OK;
  }
  fprintf(out,
          "<table>\n<caption>Sampled at %g s</caption>\n<thead><tr>"
          "<th scope=\"col\">method</th><th scope=\"col\">states</th>"
          "<th scope=\"col\">largest |z|</th><th scope=\"col\">stability"
          "</th><th scope=\"col\">poles on the unit circle</th></tr></thead>"
          "\n<tbody>\n",
          ts);
  int status = KIWI_OK;
  for (int k = KIWI_C2D_ZOH; status == KIWI_OK && k <= KIWI_C2D_BACKWARD; ++k) {
    status = cli_report_method(out, sys, (kiwi_c2d_method)k, ts, err);
  }
  fputs("</tbody></table>\n", out);
  kiwi_lti *d = NULL;
  if (status == KIWI_OK) {
    status = kiwi_lti_c2d(&d, sys, ts, NULL, err);
  }
  if (status == KIWI_OK) {
    size_t n = kiwi_lti_state_count(d), m = kiwi_lti_input_count(d);
    cli_html_matrix(out, "Ad (zoh)", kiwi_lti_data(d, KIWI_LTI_A), n, n, d,
                    KIWI_LTI_STATE, KIWI_LTI_STATE);
    cli_html_matrix(out, "Bd (zoh)", kiwi_lti_data(d, KIWI_LTI_B), n, m, d,
                    KIWI_LTI_STATE, KIWI_LTI_INPUT);
  }
  kiwi_lti_free(d);
  return status;
}

int cli_report_sampled(const cli_report_page *r, kiwi_error *err) {
  double ts = cli_report_ts(r->options);
  cli_html_section(r->out, "sampled", "Sampled models");
  fprintf(r->out,
          "<p>The model sampled at ts = %g s by every method (prewarp keeps "
          "%.6g rad/s, half the Nyquist frequency, exact).</p>\n",
          ts, 0.5 * 3.14159265358979323846 / ts);
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < r->robots; ++k) {
    cli_report_robot_heading(r, k);
    status = cli_report_sampled_of(r->out, r->robot[k].sys, ts, err);
  }
  cli_html_section_end(r->out);
  return status;
}
