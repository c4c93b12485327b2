/*
 * Running the kiwi program from a test, and a small strict JSON checker
 * that is independent of the program's own writer.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <sys/wait.h>

#include "cli_run.h"
#include "test_util.h"

#if !defined(KIWI_SOURCE_DIR) || !defined(KIWI_CLI) || !defined(KIWI_TEST_TMP)
#error "KIWI_SOURCE_DIR, KIWI_CLI and KIWI_TEST_TMP must be defined"
#endif
#ifndef CLI_LAUNCHER
#define CLI_LAUNCHER "" /* e.g. "valgrind --error-exitcode=1" */
#endif

char *slurp(const char *path) {
  FILE *file = fopen(path, "rb");
  assert_non_null(file);
  size_t capacity = 1 << 16, length = 0;
  char *text = malloc(capacity);
  assert_non_null(text);
  size_t got;
  while ((got = fread(text + length, 1, capacity - length - 1, file)) > 0) {
    length += got;
    if (capacity - length - 1 == 0) {
      capacity *= 2;
      text = realloc(text, capacity);
      assert_non_null(text);
    }
  }
  fclose(file);
  text[length] = '\0';
  return text;
}

/* Runs `kiwi ARGS` (ARGS are shell words) from the source directory. */
run kiwi(const char *args) { return kiwi_fed("true", args); }

run kiwi_fed(const char *producer, const char *args) {
  char command[8192];
  snprintf(command, sizeof command,
           "cd '%s' && (%s) | %s '%s' %s >'%s/out' 2>'%s/err'", KIWI_SOURCE_DIR,
           producer, CLI_LAUNCHER, KIWI_CLI, args, KIWI_TEST_TMP,
           KIWI_TEST_TMP);
  int raw = system(command);
  assert_true(raw != -1 && WIFEXITED(raw));
  run r;
  r.status = WEXITSTATUS(raw);
  r.out = slurp(KIWI_TEST_TMP "/out");
  r.err = slurp(KIWI_TEST_TMP "/err");
  return r;
}

double kiwi_slowdown(void) { return CLI_LAUNCHER[0] == '\0' ? 1.0 : 10.0; }

void run_free(run *r) {
  free(r->out);
  free(r->err);
}

void assert_exit_2(const char *args, const char *needle) {
  run r = kiwi(args);
  if (r.status != 2 || strstr(r.err, needle) == NULL || r.out[0] != '\0') {
    print_error("kiwi %s: status %d, want 2 and '%s'\nstderr: %s\nstdout: "
                "%.200s\n",
                args, r.status, needle, r.err, r.out);
    fail();
  }
  run_free(&r);
}

void assert_cases_exit_2(const cli_case *cases, size_t count) {
  for (size_t k = 0; k < count; ++k) {
    assert_exit_2(cases[k].args, cases[k].needle);
  }
}

/* ---- a small strict JSON checker, independent of the program ---------- */

static const char *json_value(const char *s);

static const char *json_space(const char *s) {
  while (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r') {
    ++s;
  }
  return s;
}

static const char *json_string(const char *s) {
  if (*s != '"') {
    return NULL;
  }
  for (++s; *s != '"'; ++s) {
    if (*s == '\0' || (unsigned char)*s < 0x20) {
      return NULL;
    }
    if (*s == '\\') {
      ++s;
      if (*s == '\0') {
        return NULL;
      }
    }
  }
  return s + 1;
}

static const char *json_number(const char *s) {
  const char *start = s;
  if (*s == '-') {
    ++s;
  }
  if (*s == '0') {
    ++s;
  } else if (*s >= '1' && *s <= '9') {
    while (*s >= '0' && *s <= '9')
      ++s;
  } else {
    return NULL;
  }
  if (*s == '.') {
    ++s;
    if (!(*s >= '0' && *s <= '9'))
      return NULL;
    while (*s >= '0' && *s <= '9')
      ++s;
  }
  if (*s == 'e' || *s == 'E') {
    ++s;
    if (*s == '+' || *s == '-')
      ++s;
    if (!(*s >= '0' && *s <= '9'))
      return NULL;
    while (*s >= '0' && *s <= '9')
      ++s;
  }
  return s > start ? s : NULL;
}

static const char *json_sequence(const char *s, char close, int keyed) {
  s = json_space(s + 1);
  if (*s == close) {
    return s + 1;
  }
  for (;;) {
    if (keyed) {
      s = json_string(s);
      if (s == NULL)
        return NULL;
      s = json_space(s);
      if (*s != ':')
        return NULL;
      s = json_space(s + 1);
    }
    s = json_value(s);
    if (s == NULL)
      return NULL;
    s = json_space(s);
    if (*s == close)
      return s + 1;
    if (*s != ',')
      return NULL;
    s = json_space(s + 1);
  }
}

static const char *json_value(const char *s) {
  s = json_space(s);
  switch (*s) {
  case '{':
    return json_sequence(s, '}', 1);
  case '[':
    return json_sequence(s, ']', 0);
  case '"':
    return json_string(s);
  case 't':
    return strncmp(s, "true", 4) == 0 ? s + 4 : NULL;
  case 'f':
    return strncmp(s, "false", 5) == 0 ? s + 5 : NULL;
  case 'n':
    return strncmp(s, "null", 4) == 0 ? s + 4 : NULL;
  default:
    return json_number(s);
  }
}

void assert_json(const char *text) {
  const char *end = json_value(text);
  if (end == NULL || *json_space(end) != '\0') {
    print_error("not one JSON value:\n%s\n", text);
    fail();
  }
}

/* The numbers of the array under "key", in order. Returns their count. */
size_t json_numbers(const char *text, const char *key, double *out,
                    size_t capacity) {
  char quoted[64];
  snprintf(quoted, sizeof quoted, "\"%s\":", key);
  const char *s = strstr(text, quoted);
  assert_non_null(s);
  s = json_space(s + strlen(quoted));
  assert_true(*s == '[');
  size_t count = 0;
  int depth = 0;
  do {
    if (*s == '[') {
      ++depth;
      ++s;
    } else if (*s == ']') {
      --depth;
      ++s;
    } else if (*s == ',' || *s == ' ' || *s == '\n') {
      ++s;
    } else {
      char *end = NULL;
      double v = strtod(s, &end);
      assert_true(end > s);
      assert_true(count < capacity);
      out[count++] = v;
      s = end;
    }
  } while (depth > 0);
  return count;
}

/* Writes text to a file in the scratch folder; returns its path. */
const char *scratch(const char *name, const char *text) {
  static char path[1024];
  snprintf(path, sizeof path, "%s/%s", KIWI_TEST_TMP, name);
  FILE *file = fopen(path, "wb");
  assert_non_null(file);
  fputs(text, file);
  fclose(file);
  return path;
}
