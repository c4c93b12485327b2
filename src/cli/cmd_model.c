/*
 * `kiwi model`: the state-space matrices of the Kiwi model.
 */
#include <stdio.h>

#include "cli.h"

static const char kiwi_cli_model_usage[] =
    "Usage: kiwi model [--params FILE | --system FILE.json]\n"
    "                  [--format text|json|csv]\n"
    "\n"
    "Prints the continuous state-space model x' = A x + B u, y = C x + D u\n"
    "of the robot in FILE (default: the built-in MOGI Ethon): 9 states\n"
    "(wheel angles rad, wheel speeds rad/s, motor currents A), 3 inputs\n"
    "(motor voltages V) and 12 outputs (the states, then xi' and eta' in m/s\n"
    "and omega in rad/s, in the robot frame).\n"
    "\n"
    "  --params FILE   parameter file (CSV: name,value,unit,description)\n"
    "  --system FILE   any state-space system as JSON (the json format below):\n"
    "                  printed as read, e.g. to check or normalise it\n"
    "  --format F      text (default): labelled matrices;\n"
    "                  json: {\"A\", \"B\", \"C\", \"D\" (arrays of rows), \"ts\",\n"
    "                  \"states\", \"inputs\", \"outputs\" (names) and their units};\n"
    "                  csv: one row per entry: matrix,row,col,row_name,col_name,value\n"
    "\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

static void kiwi_cli_model_print(const kiwi_lti *sys, kiwi_cli_format format,
                                 const char *source) {
  double ts = kiwi_lti_ts(sys);
  static const kiwi_lti_signal rows[4] = {KIWI_LTI_STATE, KIWI_LTI_STATE,
                                          KIWI_LTI_OUTPUT, KIWI_LTI_OUTPUT};
  static const kiwi_lti_signal cols[4] = {KIWI_LTI_STATE, KIWI_LTI_INPUT,
                                          KIWI_LTI_STATE, KIWI_LTI_INPUT};
  size_t counts[3] = {kiwi_lti_states(sys), kiwi_lti_inputs(sys),
                      kiwi_lti_outputs(sys)};
  FILE *out = stdout;
  if (format == KIWI_FORMAT_JSON) {
    fputs("{\n", out);
  } else if (format == KIWI_FORMAT_CSV) {
    fputs("matrix,row,col,row_name,col_name,value\n", out);
  } else {
    fprintf(out, "State-space model of %s: ", source);
    if (ts > 0.0) {
      fprintf(out, "discrete (ts = %g s)", ts);
    } else {
      fputs("continuous", out);
    }
    fprintf(out, ", %zu states, %zu inputs, %zu outputs\n\n", counts[0],
            counts[1], counts[2]);
  }
  for (int k = 0; k < 4; ++k) {
    kiwi_lti_matrix which = (kiwi_lti_matrix)k;
    if (format == KIWI_FORMAT_JSON) {
      fprintf(out, "  \"%c\": ", "ABCD"[k]);
    }
    kiwi_cli_print_matrix(out, format, "ABCD"[k], kiwi_lti_data(sys, which),
                          kiwi_lti_rows(sys, which), kiwi_lti_cols(sys, which),
                          sys, rows[k], cols[k]);
    if (format == KIWI_FORMAT_JSON) {
      fputs(",\n", out);
    }
  }
  if (format == KIWI_FORMAT_JSON) {
    static const char *const keys[2][3] = {
        {"states", "inputs", "outputs"},
        {"state_units", "input_units", "output_units"}};
    fprintf(out, "  \"ts\": %.17g", kiwi_lti_ts(sys));
    for (int units = 0; units < 2; ++units) {
      for (int kind = 0; kind < 3; ++kind) {
        fprintf(out, ",\n  \"%s\": ", keys[units][kind]);
        kiwi_cli_json_names(out, sys, (kiwi_lti_signal)kind, units);
      }
    }
    fputs("\n}\n", out);
  } else if (format == KIWI_FORMAT_TEXT) {
    static const char *const kinds[3] = {"States", "Inputs", "Outputs"};
    for (int kind = 0; kind < 3; ++kind) {
      fprintf(out, "%-8s", kinds[kind]);
      for (size_t i = 0; i < counts[kind]; ++i) {
        const char *unit = kiwi_lti_unit(sys, (kiwi_lti_signal)kind, i);
        fprintf(out, " %s%s%s%s", kiwi_lti_name(sys, (kiwi_lti_signal)kind, i),
                unit[0] ? " [" : "", unit, unit[0] ? "]" : "");
      }
      fputc('\n', out);
    }
  }
}

static int kiwi_cli_model_run(const kiwi_cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  int status = kiwi_cli_load_system(options, &sys, &err);
  if (status != KIWI_OK) {
    return kiwi_cli_fail(&err, status);
  }
  kiwi_cli_model_print(sys, options->format, kiwi_cli_source(options));
  kiwi_lti_free(sys);
  return kiwi_cli_finish();
}

const kiwi_cli_command kiwi_cli_model = {
    "model", "print the state-space matrices A, B, C, D",
    kiwi_cli_model_usage,
    KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV, KIWI_FORMAT_TEXT,
    KIWI_OPT_PARAMS | KIWI_OPT_SYSTEM, kiwi_cli_model_run};
