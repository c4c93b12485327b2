/*
 * Printing matrices and strings in the three output formats. Numbers in JSON
 * and CSV use %.17g, which reads back to the same double.
 */
#include <math.h>
#include <stdio.h>

#include "base/json_write.h"
#include "cli.h"

void cli_json_string(FILE *out, const char *text) {
  kiwi__sink sink = kiwi__sink_file(out);
  kiwi__json_write_string(&sink, text);
}

static void cli_matrix_json(FILE *out, const double *data, size_t rows,
                            size_t cols) {
  fputc('[', out);
  for (size_t i = 0; i < rows; ++i) {
    fputs(i == 0 ? "\n    [" : ",\n    [", out);
    for (size_t j = 0; j < cols; ++j) {
      fputs(j == 0 ? "" : ", ", out);
      cli_json_number(out, data[i * cols + j]);
    }
    fputc(']', out);
  }
  fputs("\n  ]", out);
}

static void cli_matrix_csv(FILE *out, char label, const double *data,
                           size_t rows, size_t cols, const kiwi_lti *sys,
                           kiwi_lti_signal row_kind, kiwi_lti_signal col_kind) {
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < cols; ++j) {
      fprintf(out, "%c,%zu,%zu,%s,%s,%.17g\n", label, i + 1, j + 1,
              kiwi_lti_name(sys, row_kind, i), kiwi_lti_name(sys, col_kind, j),
              data[i * cols + j]);
    }
  }
}

void cli_matrix_table(FILE *out, const double *data, size_t rows, size_t cols,
                      const kiwi_lti *sys, kiwi_lti_signal row_kind,
                      kiwi_lti_signal col_kind) {
  fprintf(out, "%-9s", "");
  for (size_t j = 0; j < cols; ++j) {
    fprintf(out, " %12.12s", kiwi_lti_name(sys, col_kind, j));
  }
  fputc('\n', out);
  for (size_t i = 0; i < rows; ++i) {
    fprintf(out, "%-9.9s", kiwi_lti_name(sys, row_kind, i));
    for (size_t j = 0; j < cols; ++j) {
      double v = data[i * cols + j];
      if (v == 0.0) {
        fprintf(out, " %12s", "0");
      } else {
        fprintf(out, " %12.5g", v);
      }
    }
    fputc('\n', out);
  }
}

static void cli_matrix_text(FILE *out, char label, const double *data,
                            size_t rows, size_t cols, const kiwi_lti *sys,
                            kiwi_lti_signal row_kind,
                            kiwi_lti_signal col_kind) {
  fprintf(out, "%c (%zu x %zu):\n", label, rows, cols);
  cli_matrix_table(out, data, rows, cols, sys, row_kind, col_kind);
  fputc('\n', out);
}

void cli_print_matrix(FILE *out, cli_format format, char label,
                      const double *data, size_t rows, size_t cols,
                      const kiwi_lti *sys, kiwi_lti_signal row_kind,
                      kiwi_lti_signal col_kind) {
  switch (format) {
  case KIWI_FORMAT_JSON:
    cli_matrix_json(out, data, rows, cols);
    break;
  case KIWI_FORMAT_CSV:
    cli_matrix_csv(out, label, data, rows, cols, sys, row_kind, col_kind);
    break;
  case KIWI_FORMAT_TEXT:
    cli_matrix_text(out, label, data, rows, cols, sys, row_kind, col_kind);
    break;
  }
}

void cli_json_number(FILE *out, double value) {
  kiwi__sink sink = kiwi__sink_file(out);
  kiwi__json_write_number(&sink, value);
}

void cli_json_complex(FILE *out, const double *pairs, size_t count) {
  fputc('[', out);
  for (size_t k = 0; k < count; ++k) {
    fputs(k == 0 ? "[" : ", [", out);
    cli_json_number(out, pairs[2 * k]);
    fputs(", ", out);
    cli_json_number(out, pairs[2 * k + 1]);
    fputc(']', out);
  }
  fputc(']', out);
}

void cli_json_names(FILE *out, const kiwi_lti *sys, kiwi_lti_signal kind,
                    int units) {
  size_t count = kind == KIWI_LTI_STATE
                     ? kiwi_lti_state_count(sys)
                     : (kind == KIWI_LTI_INPUT ? kiwi_lti_input_count(sys)
                                               : kiwi_lti_output_count(sys));
  fputc('[', out);
  for (size_t i = 0; i < count; ++i) {
    fputs(i == 0 ? "" : ", ", out);
    cli_json_string(out, units ? kiwi_lti_unit(sys, kind, i)
                               : kiwi_lti_name(sys, kind, i));
  }
  fputc(']', out);
}

char *cli_text_complex(char *dst, size_t capacity, double re, double im) {
  if (im == 0.0) {
    snprintf(dst, capacity, "%.6g", re);
  } else {
    snprintf(dst, capacity, "%.6g %c %.6gi", re, im < 0.0 ? '-' : '+',
             fabs(im));
  }
  return dst;
}

size_t cli_signal_header(FILE *out, const kiwi_lti *sys, int extended) {
  static const char *const pose[3] = {"x", "y", "phi_z"};
  size_t linear = kiwi_lti_output_count(sys), p = linear + (extended ? 3 : 0);
  fputc('t', out);
  for (size_t i = 0; i < p; ++i) {
    fprintf(out, ",%s",
            i < linear ? kiwi_lti_name(sys, KIWI_LTI_OUTPUT, i)
                       : pose[i - linear]);
  }
  fputc('\n', out);
  return p;
}

void cli_signal_row(FILE *out, double t, const double *y, size_t p) {
  fprintf(out, "%.17g", t);
  for (size_t i = 0; i < p; ++i) {
    fprintf(out, ",%.17g", y[i]);
  }
  fputc('\n', out);
}
