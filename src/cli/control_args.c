/*
 * Arguments of the control commands: lists of numbers (--q-diag 1,2,3),
 * lists of poles (--poles -1,-2:3), signals by name or 1-based index
 * (--input u_1), and the weight matrices of a design (diagonals on the
 * command line, or a JSON file).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kiwi/matrix.h"

int cli_number_list(const char *list, const char *option, double **out,
                    size_t *count, kiwi_error *err) {
  size_t n = 1;
  for (const char *c = list; *c != '\0'; ++c) {
    n += *c == ',';
  }
  double *v = malloc(n * sizeof(double));
  if (v == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  const char *at = list;
  for (size_t k = 0; k < n; ++k) {
    size_t length = strcspn(at, ",");
    if (cli_decimal(at, length, &v[k]) != 0) {
      free(v);
      return cli_error(err, KIWI_EARG,
                       "%s: entry %zu is not a finite number: '%.*s'", option,
                       k + 1, (int)length, at);
    }
    at += length + (at[length] == ',');
  }
  *out = v;
  *count = n;
  return KIWI_OK;
}

int cli_pole_list(const char *list, double **out, size_t *count,
                  kiwi_error *err) {
  size_t n = 1;
  for (const char *c = list; *c != '\0'; ++c) {
    n += *c == ',';
  }
  double *v = malloc(2 * n * sizeof(double));
  if (v == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  const char *at = list;
  for (size_t k = 0; k < n; ++k) {
    size_t length = strcspn(at, ","), re_length = strcspn(at, ":,");
    int bad = cli_decimal(at, re_length, &v[2 * k]) != 0;
    v[2 * k + 1] = 0.0;
    if (!bad && re_length < length) {
      bad = cli_decimal(at + re_length + 1, length - re_length - 1,
                        &v[2 * k + 1]) != 0;
    }
    if (bad) {
      free(v);
      return cli_error(err, KIWI_EARG,
                       "--poles: entry %zu is not RE or RE:IM: '%.*s'", k + 1,
                       (int)length, at);
    }
    at += length + (at[length] == ',');
  }
  *out = v;
  *count = n;
  return KIWI_OK;
}

int cli_signal(const kiwi_lti *sys, kiwi_lti_signal kind, const char *text,
               const char *option, size_t *index, kiwi_error *err) {
  size_t count = kind == KIWI_LTI_INPUT ? kiwi_lti_input_count(sys)
                                        : kiwi_lti_output_count(sys);
  double number = 0.0;
  if (cli_number(text, &number) == 0) {
    if (number >= 1.0 && number <= (double)count && number == floor(number)) {
      *index = (size_t)number - 1;
      return KIWI_OK;
    }
    return cli_error(err, KIWI_EARG, "%s %s: an index from 1 to %zu", option,
                     text, count);
  }
  if (kiwi_lti_index(sys, kind, text, index, NULL) == KIWI_OK) {
    return KIWI_OK;
  }
  char quoted[96];
  return cli_error(err, KIWI_EARG,
                   "%s %s: no %s of the system has that name (or give "
                   "its 1-based index)",
                   option, cli_quote(quoted, sizeof quoted, text, strlen(text)),
                   kind == KIWI_LTI_INPUT ? "input" : "output");
}

int cli_signal_list(const kiwi_lti *sys, kiwi_lti_signal kind, const char *list,
                    const char *option, size_t **out, size_t *count,
                    kiwi_error *err) {
  size_t n = 1;
  for (const char *c = list; *c != '\0'; ++c) {
    n += *c == ',';
  }
  size_t *index = malloc(n * sizeof(size_t));
  char *copy = malloc(strlen(list) + 1);
  if (index == NULL || copy == NULL) {
    free(index);
    free(copy);
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  strcpy(copy, list);
  int status = KIWI_OK;
  char *at = copy;
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    size_t length = strcspn(at, ",");
    char *next = at + length + (at[length] == ',');
    at[length] = '\0';
    status = cli_signal(sys, kind, at, option, &index[k], err);
    at = next;
  }
  free(copy);
  if (status != KIWI_OK) {
    free(index);
    return status;
  }
  *out = index;
  *count = n;
  return KIWI_OK;
}

/* dst (n x n) the identity, or diag(list) from the option's text. */
static int cli_diagonal(const char *list, const char *option, size_t n,
                        double *dst, kiwi_error *err) {
  memset(dst, 0, n * n * sizeof(double));
  if (list == NULL) {
    for (size_t k = 0; k < n; ++k) {
      dst[k * n + k] = 1.0;
    }
    return KIWI_OK;
  }
  double *values = NULL;
  size_t count = 0;
  int status = cli_number_list(list, option, &values, &count, err);
  if (status == KIWI_OK && count != n) {
    status = cli_error(err, KIWI_EARG,
                       "%s: %zu values for a %zu x %zu "
                       "matrix",
                       option, count, n, n);
  }
  for (size_t k = 0; status == KIWI_OK && k < n; ++k) {
    dst[k * n + k] = values[k];
  }
  free(values);
  return status;
}

int cli_weights(const cli_options *options, const char *keys[3],
                const char *options_named[2], size_t n, size_t m, double *Q,
                double *R, double *N, int *has_n, kiwi_error *err) {
  *has_n = 0;
  if (options->weights != NULL) {
    if (options->q_diag != NULL || options->r_diag != NULL) {
      return cli_error(err, KIWI_EARG,
                       "give the weights as %s/%s or as --weights, not "
                       "both",
                       options_named[0], options_named[1]);
    }
    int status = kiwi_matrix_load_json(options->weights, keys[0], n, n, Q,
                                       n * n, NULL, err);
    if (status == KIWI_OK) {
      status = kiwi_matrix_load_json(options->weights, keys[1], m, m, R, m * m,
                                     NULL, err);
    }
    if (status == KIWI_OK) {
      status = kiwi_matrix_load_json(options->weights, keys[2], n, m, N, n * m,
                                     has_n, err);
    }
    return status;
  }
  int status = cli_diagonal(options->q_diag, options_named[0], n, Q, err);
  if (status == KIWI_OK) {
    status = cli_diagonal(options->r_diag, options_named[1], m, R, err);
  }
  return status;
}
