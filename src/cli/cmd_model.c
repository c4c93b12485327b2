/*
 * `kiwi model`: the state-space matrices of the Kiwi model.
 */
#include <stdio.h>

#include "cli.h"

static const char kiwi_cli_model_usage[] =
    "Usage: kiwi model [--params FILE] [--format text|json|csv]\n"
    "\n"
    "Prints the continuous state-space model x' = A x + B u, y = C x + D u\n"
    "of the robot in FILE (default: the built-in MOGI Ethon): 9 states\n"
    "(wheel angles rad, wheel speeds rad/s, motor currents A), 3 inputs\n"
    "(motor voltages V) and 12 outputs (the states, then xi' and eta' in m/s\n"
    "and omega in rad/s, in the robot frame).\n"
    "\n"
    "  --params FILE   parameter file (CSV: name,value,unit,description)\n"
    "  --format F      text (default): labelled matrices;\n"
    "                  json: {\"A\", \"B\", \"C\", \"D\" (arrays of rows), \"ts\",\n"
    "                  \"states\", \"inputs\", \"outputs\" (names) and their units};\n"
    "                  csv: one row per entry: matrix,row,col,row_name,col_name,value\n"
    "\n"
    "Exit status: 0 success, 1 numerical failure, 2 bad input or usage.\n";

static void kiwi_cli_names_json(FILE *out, const char *key, const kiwi_lti *sys,
                                kiwi_lti_signal kind, size_t count, int units) {
  fprintf(out, "  \"%s\": [", key);
  for (size_t i = 0; i < count; ++i) {
    fputs(i == 0 ? "" : ", ", out);
    kiwi_cli_json_string(out, units ? kiwi_lti_unit(sys, kind, i)
                                    : kiwi_lti_name(sys, kind, i));
  }
  fputs("]", out);
}

static void kiwi_cli_model_print(const kiwi_lti *sys, kiwi_cli_format format,
                                 const char *source) {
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
    fprintf(out,
            "Kiwi drive model of %s: continuous, %zu states, %zu inputs, %zu "
            "outputs\n\n",
            source, counts[0], counts[1], counts[2]);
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
        fputs(",\n", out);
        kiwi_cli_names_json(out, keys[units][kind], sys, (kiwi_lti_signal)kind,
                            counts[kind], units);
      }
    }
    fputs("\n}\n", out);
  } else if (format == KIWI_FORMAT_TEXT) {
    fputs("Units: states", out);
    for (size_t i = 0; i < counts[0]; ++i) {
      fprintf(out, " %s [%s]", kiwi_lti_name(sys, KIWI_LTI_STATE, i),
              kiwi_lti_unit(sys, KIWI_LTI_STATE, i));
    }
    fputs("; inputs", out);
    for (size_t i = 0; i < counts[1]; ++i) {
      fprintf(out, " %s [%s]", kiwi_lti_name(sys, KIWI_LTI_INPUT, i),
              kiwi_lti_unit(sys, KIWI_LTI_INPUT, i));
    }
    fputs("; extra outputs", out);
    for (size_t i = counts[0]; i < counts[2]; ++i) {
      fprintf(out, " %s [%s]", kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i),
              kiwi_lti_unit(sys, KIWI_LTI_OUTPUT, i));
    }
    fputc('\n', out);
  }
}

static int kiwi_cli_model_run(const kiwi_cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_params *params = NULL;
  kiwi_lti *sys = NULL;
  int status = kiwi_cli_load_params(options, &params, &err);
  if (status == KIWI_OK) {
    status = kiwi_model_create(&sys, params, &err);
  }
  kiwi_params_free(params);
  if (status != KIWI_OK) {
    return kiwi_cli_fail(&err, status);
  }
  kiwi_cli_model_print(sys, options->format,
                       options->params_path != NULL ? options->params_path
                                                    : "the built-in MOGI Ethon");
  kiwi_lti_free(sys);
  return kiwi_cli_finish();
}

const kiwi_cli_command kiwi_cli_model = {
    "model", "print the state-space matrices A, B, C, D",
    kiwi_cli_model_usage,
    KIWI_FORMAT_TEXT | KIWI_FORMAT_JSON | KIWI_FORMAT_CSV, kiwi_cli_model_run};
