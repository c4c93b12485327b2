/*
 * Printing a whole state-space system (kiwi model, kiwi c2d) in the three
 * output formats.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* The library's JSON document, with the sampling method added as one more
 * member when there is one. KIWI_ENOMEM when no buffer could be had. */
static int cli_print_json(FILE *out, const kiwi_lti *sys, const char *method,
                          kiwi_error *err) {
  int needed = kiwi_lti_write_json(sys, NULL, 0, NULL, err);
  if (needed < 0) {
    return needed;
  }
  char *text = malloc((size_t)needed);
  if (text == NULL) {
    return cli_error(err, KIWI_ENOMEM, "cannot allocate %d bytes of JSON",
                     needed);
  }
  size_t length = 0;
  int status = kiwi_lti_write_json(sys, text, (size_t)needed, &length, err);
  if (status != KIWI_OK) {
    free(text);
    return status;
  }
  /* the document ends "\n}\n": the method goes before the brace */
  size_t body = length >= 3 ? length - 3 : length;
  fwrite(text, 1, body, out);
  if (method != NULL) {
    fputs(",\n  \"method\": ", out);
    cli_json_string(out, method);
  }
  fputs(text + body, out);
  free(text);
  return KIWI_OK;
}

int cli_print_system(const kiwi_lti *sys, cli_format format, const char *source,
                     const char *method, kiwi_error *err) {
  if (format == KIWI_FORMAT_JSON) {
    return cli_print_json(stdout, sys, method, err);
  }
  double ts = kiwi_lti_ts(sys);
  static const kiwi_lti_signal rows[4] = {KIWI_LTI_STATE, KIWI_LTI_STATE,
                                          KIWI_LTI_OUTPUT, KIWI_LTI_OUTPUT};
  static const kiwi_lti_signal cols[4] = {KIWI_LTI_STATE, KIWI_LTI_INPUT,
                                          KIWI_LTI_STATE, KIWI_LTI_INPUT};
  size_t counts[3] = {kiwi_lti_state_count(sys), kiwi_lti_input_count(sys),
                      kiwi_lti_output_count(sys)};
  FILE *out = stdout;
  if (format == KIWI_FORMAT_CSV) {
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
    cli_print_matrix(out, format, "ABCD"[k], kiwi_lti_data(sys, which),
                     kiwi_lti_rows(sys, which), kiwi_lti_cols(sys, which), sys,
                     rows[k], cols[k]);
  }
  if (format == KIWI_FORMAT_TEXT) {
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
  return KIWI_OK;
}
