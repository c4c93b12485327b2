/*
 * Printing a whole state-space system (kiwi model, kiwi c2d) in the three
 * output formats.
 */
#include <stdio.h>

#include "cli.h"

void kiwi_cli_print_system(const kiwi_lti *sys, kiwi_cli_format format,
                           const char *source, const char *method) {
  double ts = kiwi_lti_ts(sys);
  static const kiwi_lti_signal rows[4] = {KIWI_LTI_STATE, KIWI_LTI_STATE,
                                          KIWI_LTI_OUTPUT, KIWI_LTI_OUTPUT};
  static const kiwi_lti_signal cols[4] = {KIWI_LTI_STATE, KIWI_LTI_INPUT,
                                          KIWI_LTI_STATE, KIWI_LTI_INPUT};
  size_t counts[3] = {kiwi_lti_state_count(sys), kiwi_lti_input_count(sys),
                      kiwi_lti_output_count(sys)};
  FILE *out = stdout;
  if (format == KIWI_FORMAT_JSON) {
    fputs("{\n", out);
  } else if (format == KIWI_FORMAT_CSV) {
    fputs("matrix,row,col,row_name,col_name,value\n", out);
  } else {
    fprintf(out, "State-space model of %s: ", source);
    if (ts > 0.0) {
      fprintf(out, "discrete (ts = %g s%s%s)", ts, method ? ", " : "",
              method ? method : "");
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
    if (method != NULL) {
      fprintf(out, ",\n  \"method\": \"%s\"", method);
    }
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

