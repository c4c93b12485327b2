/*
 * `kiwi plot`: pictures with gnuplot. It computes what it draws with the
 * same code as the other commands (so a plot and `kiwi step` agree) and
 * pipes the data to gnuplot inline: step and impulse responses, Bode and
 * Nyquist diagrams (a line per input-output pair) and the pole-zero map.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/control_laws.h"

/* Marks in chosen[0..count) the signals of `kind` named in the comma list
 * (NULL: all). Returns KIWI_OK or a usage error naming the bad entry. */
static int cli_choose(const kiwi_lti *sys, kiwi_lti_signal kind,
                      const char *list, const char *option, int *chosen,
                      size_t count, kiwi_error *err) {
  for (size_t i = 0; i < count; ++i) {
    chosen[i] = list == NULL;
  }
  for (const char *at = list; at != NULL && *at != '\0';) {
    const char *comma = strchr(at, ',');
    size_t length = comma != NULL ? (size_t)(comma - at) : strlen(at);
    size_t i = 0;
    while (i < count &&
           !(strlen(kiwi_lti_name(sys, kind, i)) == length &&
             strncmp(kiwi_lti_name(sys, kind, i), at, length) == 0)) {
      ++i;
    }
    if (i == count) {
      return cli_error(err, KIWI_EARG,
                       "%s: no signal named '%.*s' (the names are "
                       "those of kiwi model)",
                       option, (int)length, at);
    }
    chosen[i] = 1;
    at = comma != NULL ? comma + 1 : at + length;
  }
  return KIWI_OK;
}

/* The distinct units of the chosen outputs, "m/s, rad/s", into dst. */
static const char *cli_units(const kiwi_lti *sys, const int *chosen, size_t p,
                             char *dst, size_t capacity) {
  size_t length = 0;
  dst[0] = '\0';
  for (size_t i = 0; i < p; ++i) {
    const char *u = kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, i);
    if (!chosen[i] || u == NULL || u[0] == '\0') {
      continue;
    }
    int seen = 0;
    for (size_t k = 0; k < i && !seen; ++k) {
      const char *v = kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, k);
      seen = chosen[k] && v != NULL && strcmp(u, v) == 0;
    }
    if (!seen && length + strlen(u) + 3 < capacity) {
      length += (size_t)snprintf(dst + length, capacity - length, "%s%s",
                                 length == 0 ? "" : ", ", u);
    }
  }
  return length > 0 ? dst : "SI units";
}

/* The chosen inputs (chosen[0..m)) and outputs (chosen[m..m+p)), malloc'd,
 * and how many input-output pairs they make (at least one). */
static int cli_plot_pairs(const cli_options *options, const kiwi_lti *sys,
                          int **out, kiwi_error *err) {
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys),
         pairs = 0;
  int *chosen = calloc(m + p + 1, sizeof(int));
  if (chosen == NULL) {
    return cli_error(err, KIWI_ENOMEM, "cannot allocate");
  }
  int status = cli_choose(sys, KIWI_LTI_INPUT, options->inputs, "--inputs",
                          chosen, m, err);
  if (status == KIWI_OK) {
    status = cli_choose(sys, KIWI_LTI_OUTPUT, options->outputs, "--outputs",
                        chosen + m, p, err);
  }
  for (size_t j = 0; status == KIWI_OK && j < m; ++j) {
    for (size_t i = 0; i < p; ++i) {
      pairs += (size_t)(chosen[j] && chosen[m + i]);
    }
  }
  if (status == KIWI_OK && pairs == 0) {
    status = cli_error(err, KIWI_EARG, "no input-output pair to draw");
  }
  if (status != KIWI_OK) {
    free(chosen);
    return status;
  }
  *out = chosen;
  return KIWI_OK;
}

/* "plot $data index 0 using U title 'u_1 -> y_1', ..." over the chosen
 * pairs, in the order their data blocks were written (input, then
 * output). */
static void cli_plot_lines(FILE *gp, const kiwi_lti *sys, const int *chosen,
                           const char *columns) {
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys),
         block = 0;
  fputs("plot ", gp);
  for (size_t j = 0; j < m; ++j) {
    for (size_t i = 0; i < p; ++i) {
      if (chosen[j] && chosen[m + i]) {
        /* colour by output, dashes by input: each pair its own look */
        fprintf(gp,
                "%s$data index %zu using %s with lines lw 2 lc %zu dt %zu "
                "title '%s -> %s'",
                block == 0 ? "" : ", ", block, columns, i % 8 + 1, j % 5 + 1,
                kiwi_lti_name(sys, KIWI_LTI_INPUT, j),
                kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i));
        ++block;
      }
    }
  }
  fputc('\n', gp);
}

static int cli_plot_responses(const cli_options *options, const kiwi_lti *sys,
                              int impulse, kiwi_error *err) {
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys),
         steps = 0;
  int *chosen = NULL;
  double *y = NULL;
  const double *t = NULL;
  int status = cli_plot_pairs(options, sys, &chosen, err);
  if (status == KIWI_OK) {
    status = cli_responses(options, sys, impulse, &y, &steps, &t, err);
  }
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, err);
  if (status == KIWI_OK) {
    char units[256];
    fprintf(gp,
            "set title '%s responses of %s'\nset xlabel 't (s)'\n"
            "set ylabel 'output (%s)'\n$data << EOD\n",
            impulse ? "Impulse" : "Step", cli_source(options),
            cli_units(sys, chosen + m, p, units, sizeof units));
    for (size_t j = 0; j < m; ++j) {
      for (size_t i = 0; i < p; ++i) {
        if (!chosen[j] || !chosen[m + i]) {
          continue;
        }
        for (size_t k = 0; k < steps; ++k) {
          fprintf(gp, "%.10g %.10g\n", t[k], y[(j * p + i) * steps + k]);
        }
        fputs("\n\n", gp); /* a gnuplot data block per pair */
      }
    }
    fputs("EOD\n", gp);
    cli_plot_lines(gp, sys, chosen, "1:2");
    status = cli_gnuplot_close(&plot, err);
  }
  free(y);
  free(chosen);
  return status;
}

/* Bode (magnitude and phase over log w) or Nyquist (Im against Re). */
static int cli_plot_frequency(const cli_options *options, const kiwi_lti *sys,
                              int nyquist, kiwi_error *err) {
  size_t m = kiwi_lti_input_count(sys), p = kiwi_lti_output_count(sys);
  int *chosen = NULL;
  cli_response r;
  memset(&r, 0, sizeof r);
  int status = cli_plot_pairs(options, sys, &chosen, err);
  if (status == KIWI_OK) {
    status = cli_respond(sys, options, &r, err);
    if (status == KIWI_EARG && err->message[0] == '\0') {
      status = cli_error(err, KIWI_EARG, "bad --w list");
    }
  }
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, err);
  if (status == KIWI_OK) {
    fputs("$data << EOD\n", gp);
    for (size_t j = 0; j < m; ++j) {
      for (size_t i = 0; i < p; ++i) {
        if (!chosen[j] || !chosen[m + i]) {
          continue;
        }
        size_t at = (i * m + j) * r.count;
        for (size_t k = 0; k < r.count; ++k) {
          fprintf(gp, "%.10g %.10g %.10g %.10g %.10g\n", r.w[k], r.mag[at + k],
                  r.phase[at + k], r.re[at + k], r.im[at + k]);
        }
        fputs("\n\n", gp);
      }
    }
    fputs("EOD\n", gp);
    if (nyquist) {
      fprintf(gp,
              "set title 'Nyquist diagram of %s'\nset xlabel 'Re H (output "
              "unit per input "
              "unit)'\nset ylabel 'Im H (output unit per input unit)'\n",
              cli_source(options));
      cli_plot_lines(gp, sys, chosen, "4:5");
    } else {
      fprintf(gp,
              "set multiplot layout 2,1 title 'Bode diagram of %s'\n"
              "set logscale x\nset format x '%%g'\n"
              "set ylabel 'magnitude (dB)'\n",
              cli_source(options));
      cli_plot_lines(gp, sys, chosen, "1:2");
      fputs("set ylabel 'phase (deg)'\nset xlabel 'w (rad/s)'\n", gp);
      cli_plot_lines(gp, sys, chosen, "1:3");
      fputs("unset multiplot\n", gp);
    }
    status = cli_gnuplot_close(&plot, err);
  }
  free(r.w);
  free(r.re);
  free(chosen);
  return status;
}

static int cli_plot_pzmap(const cli_options *options, const kiwi_lti *sys,
                          kiwi_error *err) {
  size_t n = kiwi_lti_state_count(sys), count = 0;
  double *poles = malloc((4 * n + 2) * sizeof(double)), *zeros = poles + 2 * n;
  if (poles == NULL) {
    return cli_error(err, KIWI_ENOMEM, "cannot allocate");
  }
  int status = kiwi_lti_poles(sys, poles, 2 * n, err);
  if (status == KIWI_OK) {
    status = kiwi_lti_zeros(sys, NULL, zeros, n, &count, NULL, err);
  }
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, err);
  if (status == KIWI_OK) {
    int discrete = kiwi_lti_ts(sys) > 0.0;
    /* a square-ish frame even when every root is real: gnuplot cannot
     * scale a zero-height range */
    double reach = discrete ? 1.2 : 1.0;
    for (size_t k = 0; k < n + count; ++k) {
      const double *root = k < n ? poles + 2 * k : zeros + 2 * (k - n);
      reach = fmax(reach, fmax(0.1 * fabs(root[0]), 1.2 * fabs(root[1])));
    }
    fprintf(gp, "set yrange [%.6g:%.6g]\n", -reach, reach);
    if (n + count == 0) { /* a static gain: nothing to scale the x axis by */
      fprintf(gp, "set xrange [%.6g:%.6g]\n", -reach, reach);
    }
    fprintf(gp,
            "set title 'Poles and zeros of %s'\n"
            "set xlabel 'Re %s'\nset ylabel 'Im %s'\n$poles << EOD\n",
            cli_source(options), discrete ? "z (1)" : "s (1/s)",
            discrete ? "z (1)" : "s (1/s)");
    for (size_t k = 0; k < n; ++k) {
      fprintf(gp, "%.10g %.10g\n", poles[2 * k], poles[2 * k + 1]);
    }
    fputs(n == 0 ? "NaN NaN\nEOD\n$zeros << EOD\n" : "EOD\n$zeros << EOD\n",
          gp);
    for (size_t k = 0; k < count; ++k) {
      fprintf(gp, "%.10g %.10g\n", zeros[2 * k], zeros[2 * k + 1]);
    }
    fprintf(gp,
            "%sEOD\nplot $poles with points pt 2 ps 2 lw 2 title "
            "'poles (%zu)'",
            count == 0 ? "NaN NaN\n" : "", n);
    fprintf(gp, ", $zeros with points pt 6 ps 2 lw 2 title 'zeros (%zu)'",
            count);
    if (discrete) {
      fputs(", [0:2*pi] '+' using (cos($1)):(sin($1)) with lines dt 2 "
            "title 'unit circle'",
            gp);
    }
    fputc('\n', gp);
    status = cli_gnuplot_close(&plot, err);
  }
  free(poles);
  return status;
}

/* The robot's path in the plane: the extended model driven by --input. */
static int cli_plot_path(const cli_options *given) {
  if (given->system_path != NULL) {
    fputs("kiwi plot: --kind path draws the Kiwi robot's extended model: "
          "give --params, not --system\n",
          stderr);
    return KIWI_EXIT_USAGE;
  }
  cli_options options = *given;
  options.extended = 1;
  cli_run run;
  int exit_status = cli_simulate_table(&options, &run);
  if (exit_status != KIWI_EXIT_OK) {
    cli_run_free(&run);
    return exit_status;
  }
  kiwi_error *err = &run.err;
  cli_gnuplot plot;
  int status = cli_gnuplot_open(&plot, options.output_path, err);
  FILE *gp = plot.pipe;
  if (status == KIWI_OK) {
    fprintf(gp,
            "set title 'Path of %s, driven by %s'\nset size ratio -1\n"
            "set xlabel 'x (m)'\nset ylabel 'y (m)'\n$data << EOD\n",
            cli_source(&options), options.input_text);
    for (size_t k = 0; k < run.count; ++k) {
      const double *pose = run.y + k * run.p + run.p - 3;
      fprintf(gp, "%.10g %.10g %.10g\n", pose[0], pose[1], run.t[k]);
    }
    fputs("EOD\nplot $data using 1:2 with lines lw 2 title 'path', "
          "$data every ::0::0 using 1:2 with points pt 7 ps 1.5 "
          "title 'start', $data using 1:2 every ::(|$data|-1) with points "
          "pt 5 ps 1.5 title 'end'\n",
          gp);
    status = cli_gnuplot_close(&plot, err);
  }
  exit_status = status == KIWI_OK ? KIWI_EXIT_OK : cli_fail(err, status);
  if (status == KIWI_OK) {
    cli_plot_wrote(&options);
  }
  cli_run_free(&run);
  return exit_status == KIWI_EXIT_OK ? cli_finish() : exit_status;
}

/* The plots of one system: each kind's drawing, with its variant. */
static int cli_plot_step(const cli_options *o, const kiwi_lti *sys,
                         kiwi_error *err) {
  return cli_plot_responses(o, sys, 0, err);
}
static int cli_plot_impulse(const cli_options *o, const kiwi_lti *sys,
                            kiwi_error *err) {
  return cli_plot_responses(o, sys, 1, err);
}
static int cli_plot_bode(const cli_options *o, const kiwi_lti *sys,
                         kiwi_error *err) {
  return cli_plot_frequency(o, sys, 0, err);
}
static int cli_plot_nyquist(const cli_options *o, const kiwi_lti *sys,
                            kiwi_error *err) {
  return cli_plot_frequency(o, sys, 1, err);
}

/* Every --kind: a plot of the system of --params or --system (`of_system`),
 * or a plot that reads its own inputs (`whole`: a run, a loop, a file). */
typedef struct cli_plot_kind {
  const char *name;
  int (*of_system)(const cli_options *, const kiwi_lti *, kiwi_error *);
  int (*whole)(const cli_options *);
  const char *help; /* for --help */
} cli_plot_kind;

static const cli_plot_kind cli_plot_kinds[] = {
    {"step", cli_plot_step, NULL,
     "step responses (kiwi step), a line per input-output pair"},
    {"impulse", cli_plot_impulse, NULL,
     "impulse responses (kiwi impulse), the same way"},
    {"pzmap", cli_plot_pzmap, NULL,
     "poles (x) and invariant zeros (o) in the complex plane"},
    {"bode", cli_plot_bode, NULL,
     "magnitude (dB) and phase (deg) over log w (kiwi bode)"},
    {"nyquist", cli_plot_nyquist, NULL, "Im H against Re H (kiwi nyquist)"},
    {"sigma", cli_plot_sigma, NULL,
     "the singular values of the frequency response (dB) over log w: of a "
     "loop's sensitivity or complementary sensitivity given as --system, or "
     "of any system"},
    {"path", NULL, cli_plot_path,
     "the robot's path in the plane: the extended model driven by --input "
     "FILE.csv (as kiwi sim --extended; --hold, --saturation and --friction "
     "too)"},
    {"loop", NULL, cli_plot_loop,
     "a closed-loop run (kiwi loop: --controller, --ts, --reference, "
     "--delay, --quantum, --quantised, --t-end and the --extended effects): "
     "the plant's outputs that have a reference (a controller input named "
     "r_NAME, as kiwi_body_law's; or --outputs) against it, and the "
     "controller's outputs"},
    {"validate", NULL, cli_plot_validate,
     "a measured run (--data FILE, as kiwi validate) against the model of "
     "--params (or the black box of --system, kiwi ident): speeds and "
     "currents"},
    {"slip", NULL, cli_plot_slip,
     "the slip of driving runs (--data FILE,..; --pixel, as kiwi slip) "
     "against their direction of travel, a series per speed"},
    {"layout", NULL, cli_plot_layout,
     "the robot seen from above (--params, a Kiwi or any layout): each "
     "wheel's tread, the direction it drives and its rollers' free "
     "direction, the body's outline (R_r) and axes"},
    {"sweep", NULL, cli_plot_sweep,
     "a heat map of a kiwi sweep file (--input SWEEP.csv): --outputs X,Y,Z, "
     "the mean of column Z over the grid of columns X and Y (the rows that "
     "are ok)"}};

#define CLI_PLOT_KINDS (sizeof cli_plot_kinds / sizeof cli_plot_kinds[0])

int cli_plot_system_to(const cli_options *o, const kiwi_lti *sys,
                       const char *kind, const char *path, kiwi_error *err) {
  cli_options copy = *o;
  copy.kind = kind;
  copy.output_path = path;
  for (size_t k = 0; k < CLI_PLOT_KINDS; ++k) {
    if (strcmp(kind, cli_plot_kinds[k].name) == 0 &&
        cli_plot_kinds[k].of_system != NULL) {
      return cli_plot_kinds[k].of_system(&copy, sys, err);
    }
  }
  return cli_error(err, KIWI_EARG, "no plot of a system named %s", kind);
}

/* The kinds, after the options in --help. */
static void cli_plot_kinds_help(FILE *out) {
  fputs("Kinds:\n", out);
  for (size_t k = 0; k < CLI_PLOT_KINDS; ++k) {
    cli_usage_item(out, cli_plot_kinds[k].name, cli_plot_kinds[k].help, 12);
  }
}

static int cli_plot_run(const cli_options *options) {
  const cli_plot_kind *kind = NULL;
  for (size_t k = 0; k < CLI_PLOT_KINDS && kind == NULL; ++k) {
    if (strcmp(options->kind, cli_plot_kinds[k].name) == 0) {
      kind = &cli_plot_kinds[k];
    }
  }
  if (kind != NULL && kind->whole != NULL) {
    return kind->whole(options);
  }
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = KIWI_OK;
  if (kind == NULL) {
    char names[256] = "";
    for (size_t k = 0; k < CLI_PLOT_KINDS; ++k) {
      strcat(names, k == 0 ? "" : k + 1 == CLI_PLOT_KINDS ? " and " : ", ");
      strcat(names, cli_plot_kinds[k].name);
    }
    char shown[64];
    status = cli_error(
        &err, KIWI_EARG, "--kind %s: the kinds are %s",
        cli_quote(shown, sizeof shown, options->kind, strlen(options->kind)),
        names);
  }
  if (status == KIWI_OK) {
    status = cli_load_system(options, &sys, &err);
  }
  if (status == KIWI_OK) {
    status = kind->of_system(options, sys, &err);
  }
  kiwi_lti_free(sys);
  if (status == KIWI_OK) {
    cli_plot_wrote(options);
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi plot`: the options. */
static const cli_option cli_plot_options[] = {
    CLI_TEXT("--kind", "K", kind, "empty value for", CLI_REQUIRED,
             "what to draw: one of the kinds below"),
    CLI_TEXT("--output", "FILE.png|FILE.svg", output_path, "empty value for",
             CLI_REQUIRED, "the picture: PNG or SVG by the name's ending"),
    CLI_TEXT("--inputs", "u_1,..", inputs, "empty value for", 0,
             "the inputs to draw, by name (default: all)"),
    CLI_TEXT("--outputs", "NAME,..", outputs, "empty value for", 0,
             "the outputs to draw, by name (default: all); sweep: the "
             "columns X,Y,Z"),
    CLI_OPT_T_END("T", "the last time in s, as for kiwi step, kiwi sim and "
                       "kiwi loop"),
    CLI_OPT_DT("the output grid in s, as for kiwi step and kiwi sim"),
    CLI_OPT_RTOL,
    CLI_OPT_ATOL,
    CLI_OPT_W("bode, nyquist, sigma: the frequencies in rad/s, as for kiwi "
              "bode"),
    CLI_OPT_W_MIN("the lower end of a log-spaced range in rad/s"),
    CLI_OPT_W_MAX("the upper end of the range in rad/s"),
    CLI_OPT_POINTS("points of the range (default 400)"),
    CLI_OPT_INPUT_TABLE(0, "path: the input table, as for kiwi sim; sweep: "
                           "the sweep's CSV"),
    CLI_OPT_HOLD,
    CLI_OPT_EXTENDED,
    CLI_OPT_CONTROLLER(0, "loop: the controller, as for kiwi loop"),
    CLI_OPT_TS(0, "loop: the sampling time of a continuous controller"),
    CLI_OPT_DELAY("loop: samples of delay, as for kiwi loop"),
    CLI_OPT_QUANTUM("loop: the measurements' quantum"),
    CLI_OPT_QUANTISED("loop: the outputs --quantum rounds"),
    CLI_OPT_REFERENCE("loop: the references, as for kiwi loop"),
    CLI_OPT_DATA(0),
    CLI_OPT_RUN_LAYOUT,
    CLI_OPT_PIXEL("slip, validate: the camera's m per pixel (default "
                  "0.00184)"),
    CLI_OPT_MODEL,
    CLI_OPT_FORMAT("text, the only one (the picture is the output)"),
};

const cli_command cli_plot = {
    .name = "plot",
    .summary =
        "pictures with gnuplot: step, impulse, bode, nyquist, poles, sigma, "
        "path, loop, validate, slip, layout, sweep",
    .intro = "Draws, with gnuplot (Debian: gnuplot-nox), for the model (a Kiwi "
             "or any layout) of "
             "FILE (default: the built-in MOGI Ethon) or any system given as "
             "JSON, the picture of one kind (below).",
    .exit_note = "(or gnuplot missing or failing)",
    .options = cli_plot_options,
    .option_count = CLI_LENGTH(cli_plot_options),
    .more_help = cli_plot_kinds_help,
    .formats = KIWI_FORMAT_TEXT,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_plot_run,
    .max_states = CLI_MAX_STATES,
};
