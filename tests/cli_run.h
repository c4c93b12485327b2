/*
 * Tests of the kiwi program: running it, reading what it printed.
 */
#ifndef KIWI_TESTS_CLI_RUN_H
#define KIWI_TESTS_CLI_RUN_H

#include <stddef.h>

typedef struct run {
  int status;   /* exit status */
  char *out;    /* stdout, NUL-terminated */
  char *err;    /* stderr */
} run;

/* The whole of a file, NUL-terminated; the caller frees it. */
char *slurp(const char *path);

/* Runs `kiwi ARGS` (ARGS are shell words) from the source directory, with
 * an empty stdin. */
run kiwi(const char *args);

/* The same with stdin from the shell command `producer` (a pipe). */
run kiwi_fed(const char *producer, const char *args);

void run_free(run *r);

/* Fails the test unless text is exactly one JSON value. */
void assert_json(const char *text);

/* The numbers of the (nested) array under "key", in order; their count. */
size_t json_numbers(const char *text, const char *key, double *out,
                    size_t capacity);

/* Writes text to a file in the scratch folder; returns its path (valid
 * until the next call). */
const char *scratch(const char *name, const char *text);

#endif /* KIWI_TESTS_CLI_RUN_H */
