/*
 * Tests of the kiwi program: running it, reading what it printed.
 */
#ifndef KIWI_TESTS_CLI_RUN_H
#define KIWI_TESTS_CLI_RUN_H

#include <stddef.h>

typedef struct run {
  int status; /* exit status */
  char *out;  /* stdout, NUL-terminated */
  char *err;  /* stderr */
} run;

/* The whole of a file, NUL-terminated; the caller frees it. */
char *slurp(const char *path);

/* Runs `kiwi ARGS` (ARGS are shell words) from the source directory, with
 * an empty stdin. */
run kiwi(const char *args);

/* The same with stdin from the shell command `producer` (a pipe). */
run kiwi_fed(const char *producer, const char *args);

void run_free(run *r);

/* How much slower than plain kiwi runs here: 1, or 10 when a launcher
 * (valgrind) runs it. Wall-clock waits in tests are multiplied by it. */
double kiwi_slowdown(void);

/* A command line that must fail with exit status 2, and a piece of the
 * message it must print on stderr. */
typedef struct cli_case {
  const char *args, *needle;
} cli_case;

/* Runs `kiwi ARGS`: exit status 2, the needle on stderr, nothing on
 * stdout; otherwise fails the test, saying what came instead. */
void assert_exit_2(const char *args, const char *needle);

/* assert_exit_2 for each of `count` cases. */
void assert_cases_exit_2(const cli_case *cases, size_t count);

/* Fails the test unless text is exactly one JSON value. */
void assert_json(const char *text);

/* The numbers of the (nested) array under "key", in order; their count. */
size_t json_numbers(const char *text, const char *key, double *out,
                    size_t capacity);

/* Writes text to a file in the scratch folder; returns its path (valid
 * until the next call). */
const char *scratch(const char *name, const char *text);

#endif /* KIWI_TESTS_CLI_RUN_H */
