/*
 * `kiwi report --data RUN,..`: the model against measured runs, as kiwi
 * validate measures it (each channel's error, pooled, the wheel angles),
 * with kiwi plot --kind validate's figure of each run.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report.h"
#include "report_html.h"

static void cli_report_fit_row(FILE *out, const char *name, double rms,
                               double relative, double beyond, double fit,
                               const char *unit) {
  fprintf(out,
          "<tr><th scope=\"row\">%s</th><td>%.4g %s</td><td>%.2f %%</td>"
          "<td>%.2f %%</td><td>%.2f</td></tr>\n",
          name, rms, unit, 100.0 * relative, 100.0 * beyond, fit);
}

static void cli_report_fit_table(FILE *out, const kiwi_run_fit *fit,
                                 const char *file) {
  fputs("<table>\n<caption>", out);
  cli_html_text(out, file);
  fputs(" against the model</caption>\n<thead><tr><th scope=\"col\">channel"
        "</th><th scope=\"col\">RMS error</th><th scope=\"col\">of the RMS"
        "</th><th scope=\"col\">beyond quantisation</th><th scope=\"col\">"
        "fit (%)</th></tr></thead>\n<tbody>\n",
        out);
  for (size_t j = 0; j < fit->motors; ++j) {
    char name[64];
    snprintf(name, sizeof name, "motor %zu speed", j + 1);
    cli_report_fit_row(out, name, fit->motor_rms[j], fit->motor_relative[j],
                       fit->motor_floor_removed[j], fit->motor_fit[j], "rad/s");
  }
  for (size_t j = 0; j < fit->motors; ++j) {
    size_t at = KIWI_RUN_MAX_MOTORS + j;
    if (isfinite(fit->motor_rms[at])) { /* a run that logged currents */
      char name[64];
      snprintf(name, sizeof name, "motor %zu current", j + 1);
      cli_report_fit_row(out, name, fit->motor_rms[at], fit->motor_relative[at],
                         fit->motor_floor_removed[at], fit->motor_fit[at], "A");
    }
  }
  fprintf(out,
          "</tbody></table>\n<p>Pooled over the motors, beyond quantisation: "
          "speeds %.2f %%, ",
          100.0 * fit->pooled[0]);
  if (isfinite(fit->pooled[1])) {
    fprintf(out, "currents %.2f %%", 100.0 * fit->pooled[1]);
  } else {
    fputs("no currents logged", out);
  }
  fprintf(out,
          "; the wheel angles (the speeds integrated) %.2f %% of their "
          "RMS.</p>\n",
          100.0 * fit->angle_pooled);
}

/* One run (o names it alone): its table and its figure. */
static int cli_report_run(const cli_report_page *r, cli_options *o,
                          size_t index, size_t robot, kiwi_error *err) {
  cli_runs runs;
  if (cli_load_one_run(o, "kiwi report", &runs) != KIWI_EXIT_OK) {
    return cli_error(err, KIWI_EARG, "--data %s: not read (above)", o->data);
  }
  kiwi_run_fit fit = KIWI_RUN_FIT_INIT;
  double *series = NULL;
  int status = cli_validate_model(o, &runs, &fit, &series, err);
  free(series);
  cli_runs_free(&runs);
  if (status != KIWI_OK) {
    return status;
  }
  cli_report_fit_table(r->out, &fit, o->data);
  char path[4096], id[64];
  snprintf(path, sizeof path, "%s/validate-%zu-%zu.svg", r->dir, robot, index);
  snprintf(id, sizeof id, "figure-validate-%zu%s", index + 1,
           robot > 0 ? "-b" : "");
  o->kind = "validate";
  o->plot_quiet = 1;
  o->output_path = path;
  if (cli_plot_validate(o) != KIWI_EXIT_OK) {
    status = cli_error(err, KIWI_EIO, "--data %s: no figure (above)", o->data);
  } else {
    status = cli_html_figure(
        r->out, path, id, "Measured against the model",
        "Each motor's measured speed (points) and the model's (line) against "
        "time in s, the currents below where the run logged them.",
        err);
  }
  (void)unlink(path);
  return status;
}

int cli_report_validation(const cli_report_page *r, kiwi_error *err) {
  const char *list = r->options->data;
  cli_html_section(r->out, "validation", "Validation against measured runs");
  fputs("<p>Each run simulated by the model from its logged inputs, as "
        "<code>kiwi validate</code> does it (docs/validation.md).</p>\n",
        r->out);
  int status = KIWI_OK;
  for (size_t k = 0; status == KIWI_OK && k < r->robots; ++k) {
    cli_report_robot_heading(r, k);
    size_t index = 0;
    for (const char *at = list; status == KIWI_OK && *at != '\0'; ++index) {
      size_t length = strcspn(at, ",");
      char *one = strndup(at, length);
      if (one == NULL) {
        return cli_error(err, KIWI_ENOMEM, "out of memory");
      }
      cli_options o = r->robot[k].options;
      o.data = one;
      status = cli_report_run(r, &o, index, k, err);
      free(one);
      at += length + (at[length] == ',');
    }
  }
  cli_html_section_end(r->out);
  return status;
}
