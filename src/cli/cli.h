/*
 * Private to the kiwi program: options common to its commands, output
 * helpers and the exit-status contract
 *   0 success, 1 numerical failure, 2 bad input or usage.
 */
#ifndef KIWI_CLI_H
#define KIWI_CLI_H

#include <stdio.h>

#include "kiwi.h"

enum { KIWI_EXIT_OK = 0, KIWI_EXIT_NUMERIC = 1, KIWI_EXIT_USAGE = 2 };

typedef enum kiwi_cli_format {
  KIWI_FORMAT_TEXT = 1,
  KIWI_FORMAT_JSON = 2,
  KIWI_FORMAT_CSV = 4
} kiwi_cli_format;

typedef struct kiwi_cli_options {
  const char *params_path; /* NULL: the built-in Ethon */
  kiwi_cli_format format;
  int help;
} kiwi_cli_options;

/* One command: its name, a line of summary, its help text and its body. */
typedef struct kiwi_cli_command {
  const char *name;
  const char *summary;
  const char *usage;  /* printed by `kiwi NAME --help` */
  unsigned formats;   /* the kiwi_cli_format values it accepts */
  int (*run)(const kiwi_cli_options *options);
} kiwi_cli_command;

extern const kiwi_cli_command kiwi_cli_model;
extern const kiwi_cli_command kiwi_cli_params;

/*
 * Reads argv[1..argc-1] of a command into *options. Returns -1 to go on, or
 * the exit status (after printing help or a usage error to the right
 * stream).
 */
int kiwi_cli_parse(const kiwi_cli_command *command, int argc, char **argv,
                   kiwi_cli_options *options);

/* Prints "kiwi: MESSAGE" on stderr and returns the exit status for `status`. */
int kiwi_cli_fail(const kiwi_error *err, int status);

/* The parameters named by the options: the file, or the built-in Ethon. */
int kiwi_cli_load_params(const kiwi_cli_options *options, kiwi_params **out,
                         kiwi_error *err);

/* Ends a command's output: flushes stdout, reporting a write failure. */
int kiwi_cli_finish(void);

/* JSON string (with quotes) for plain text; escapes what JSON needs. */
void kiwi_cli_json_string(FILE *out, const char *text);

/* A row-major matrix in each format; rows/cols label it in text and CSV. */
void kiwi_cli_print_matrix(FILE *out, kiwi_cli_format format, char label,
                           const double *data, size_t rows, size_t cols,
                           const kiwi_lti *sys, kiwi_lti_signal row_kind,
                           kiwi_lti_signal col_kind);

#endif /* KIWI_CLI_H */
