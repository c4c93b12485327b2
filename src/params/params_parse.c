/*
 * Reading parameter files (docs/model.md section 6). The reader works on bytes
 * in memory, one line at a time, and stops at the first problem with a message
 * "SOURCE:LINE: NAME: what is wrong". It never trusts the input: lines are
 * bounded, NUL bytes are refused, and quoted input is made printable.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/decimal.h"
#include "base/error.h"
#include "params/params_internal.h"

typedef struct kiwi__span {
  const char *at;
  size_t length;
} kiwi__span;

typedef struct kiwi__reader {
  const char *source;
  size_t line;                    /* 1-based number of the current line */
  size_t given_on[KIWI__P_COUNT]; /* line of each parameter, 0 = absent */
  int header_seen;
  kiwi_params *params;
  kiwi_error *err;
} kiwi__reader;

static int kiwi__space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

static kiwi__span kiwi__trim(kiwi__span s) {
  while (s.length > 0 && kiwi__space(s.at[0])) {
    ++s.at;
    --s.length;
  }
  while (s.length > 0 && kiwi__space(s.at[s.length - 1])) {
    --s.length;
  }
  return s;
}

/* Cuts the first comma-separated field off *rest (trimmed). Returns 1 when a
 * comma ended the field, 0 when it ran to the end of the line. */
static int kiwi__field(kiwi__span *rest, kiwi__span *field) {
  const char *comma = memchr(rest->at, ',', rest->length);
  size_t length = comma != NULL ? (size_t)(comma - rest->at) : rest->length;
  field->at = rest->at;
  field->length = length;
  *field = kiwi__trim(*field);
  if (comma == NULL) {
    rest->at += rest->length;
    rest->length = 0;
    return 0;
  }
  rest->at = comma + 1;
  rest->length -= length + 1;
  return 1;
}

static int kiwi__is(kiwi__span s, const char *word) {
  size_t n = strlen(word);
  if (s.length != n) {
    return 0;
  }
  for (size_t i = 0; i < n; ++i) {
    char c = s.at[i];
    if (c >= 'A' && c <= 'Z') {
      c = (char)(c - 'A' + 'a');
    }
    if (c != word[i]) {
      return 0;
    }
  }
  return 1;
}

static int kiwi__read_header(kiwi__reader *r, kiwi__span line) {
  static const char *const expected[4] = {"name", "value", "unit",
                                          "description"};
  kiwi__span rest = line;
  kiwi__span field;
  int ok = 1;
  for (int i = 0; i < 4 && ok; ++i) {
    int more = kiwi__field(&rest, &field);
    ok = kiwi__is(field, expected[i]) && (more == (i < 3));
  }
  if (!ok) {
    char quoted[80];
    return kiwi__fail(r->err, KIWI_EPARSE,
                      "%s:%zu: expected the header row "
                      "'name,value,unit,description' (got '%s')",
                      r->source, r->line,
                      kiwi__quote(quoted, sizeof quoted, line.at, line.length));
  }
  r->header_seen = 1;
  return KIWI_OK;
}

static int kiwi__read_row(kiwi__reader *r, kiwi__span line) {
  kiwi__span rest = line;
  kiwi__span name, value, unit;
  char quoted[80];
  int fields = 1 + kiwi__field(&rest, &name);
  if (fields == 2) {
    fields += kiwi__field(&rest, &value);
  }
  if (fields < 3) {
    return kiwi__fail(r->err, KIWI_EPARSE,
                      "%s:%zu: expected 'name,value,unit,description' "
                      "(found %d field%s)",
                      r->source, r->line, fields, fields == 1 ? "" : "s");
  }
  (void)kiwi__field(&rest, &unit); /* the rest is the description */

  if (name.length == 0) {
    return kiwi__fail(r->err, KIWI_EPARSE, "%s:%zu: empty parameter name",
                      r->source, r->line);
  }
  int index = kiwi__param_find(name.at, name.length);
  if (index < 0) {
    return kiwi__fail(r->err, KIWI_EPARAM, "%s:%zu: %s: unknown parameter",
                      r->source, r->line,
                      kiwi__quote(quoted, sizeof quoted, name.at, name.length));
  }
  const char *pname = kiwi__param_table[index].name;
  if (r->given_on[index] != 0) {
    return kiwi__fail(r->err, KIWI_EPARAM,
                      "%s:%zu: %s: given twice (first on line %zu)", r->source,
                      r->line, pname, r->given_on[index]);
  }
  if (value.length == 0) {
    return kiwi__fail(r->err, KIWI_EPARSE, "%s:%zu: %s: empty value", r->source,
                      r->line, pname);
  }
  double number = 0.0;
  if (kiwi__parse_decimal(value.at, value.length, &number) != 0) {
    return kiwi__fail(
        r->err, KIWI_EPARSE,
        "%s:%zu: %s: value '%s' is not a finite decimal number", r->source,
        r->line, pname,
        kiwi__quote(quoted, sizeof quoted, value.at, value.length));
  }
  int u = kiwi__param_unit_find((size_t)index, unit.at, unit.length);
  if (u < 0) {
    char accepted[64];
    kiwi__param_unit_list((size_t)index, accepted, sizeof accepted);
    return kiwi__fail(
        r->err, KIWI_EPARAM, "%s:%zu: %s: unit '%s' not accepted (use %s)",
        r->source, r->line, pname,
        kiwi__quote(quoted, sizeof quoted, unit.at, unit.length), accepted);
  }
  char why[200];
  double si = 0.0;
  if (kiwi__param_convert((size_t)index, u, number, &si, why, sizeof why) !=
      0) {
    return kiwi__fail(r->err, KIWI_EPARAM, "%s:%zu: %s: %s", r->source, r->line,
                      pname, why);
  }
  r->params->value[index] = si;
  r->given_on[index] = r->line;
  return KIWI_OK;
}

static int kiwi__read_line(kiwi__reader *r, kiwi__span line) {
  if (line.length > KIWI_PARAMS_MAX_LINE) {
    return kiwi__fail(r->err, KIWI_EPARSE, "%s:%zu: line longer than %u bytes",
                      r->source, r->line, KIWI_PARAMS_MAX_LINE);
  }
  if (memchr(line.at, '\0', line.length) != NULL) {
    return kiwi__fail(r->err, KIWI_EPARSE,
                      "%s:%zu: NUL byte in the line (not a text file?)",
                      r->source, r->line);
  }
  if (r->line == 1 && line.length >= 3 &&
      memcmp(line.at, "\xEF\xBB\xBF", 3) == 0) {
    line.at += 3; /* UTF-8 byte-order mark, as spreadsheets write it */
    line.length -= 3;
  }
  line = kiwi__trim(line);
  if (line.length == 0 || line.at[0] == '#') {
    return KIWI_OK;
  }
  return r->header_seen ? kiwi__read_row(r, line) : kiwi__read_header(r, line);
}

static int kiwi__check_complete(const kiwi__reader *r) {
  if (!r->header_seen) {
    if (r->line == 0) {
      return kiwi__fail(r->err, KIWI_EPARSE,
                        "%s: empty file: expected the header row "
                        "'name,value,unit,description'",
                        r->source);
    }
    return kiwi__fail(r->err, KIWI_EPARSE,
                      "%s:%zu: end of file before the header row "
                      "'name,value,unit,description'",
                      r->source, r->line);
  }
  if (kiwi__params_wheels(r->params) != 0) { /* a general layout */
    return KIWI_OK; /* kiwi__params_layout_finish checks it */
  }
  char missing[KIWI_ERROR_MESSAGE_SIZE / 2];
  size_t used = 0;
  int count = 0;
  missing[0] = '\0';
  for (int i = 0; i < KIWI__P_COUNT; ++i) {
    if (kiwi__param_table[i].required && r->given_on[i] == 0) {
      int n = snprintf(missing + used, sizeof missing - used, "%s%s",
                       count > 0 ? ", " : "", kiwi__param_table[i].name);
      if (n > 0 && (size_t)n < sizeof missing - used) {
        used += (size_t)n;
      }
      ++count;
    }
  }
  if (count > 0) {
    return kiwi__fail(r->err, KIWI_EPARAM,
                      "%s:%zu: %s: required parameter%s missing (end of file)",
                      r->source, r->line, missing,
                      count == 1 ? " is" : "s are");
  }
  return KIWI_OK;
}

int kiwi_params_parse(kiwi_params **out, const char *text, size_t length,
                      const char *source, kiwi_error *err) {
  KIWI__BEGIN_CREATE(out, "kiwi_params_parse", err);
  if (text == NULL && length > 0) {
    return kiwi__fail(err, KIWI_EARG, "kiwi_params_parse: text is NULL");
  }
  kiwi__reader r;
  memset(&r, 0, sizeof r);
  char name[KIWI__NAME_ROOM];
  r.source = kiwi__display_name(name, sizeof name,
                                source != NULL ? source : "<memory>");
  r.err = err;
  r.params = malloc(sizeof *r.params);
  if (r.params == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate a parameter set",
                      r.source);
  }
  kiwi__params_set_fallbacks(r.params);

  int status = KIWI_OK;
  size_t at = 0;
  while (status == KIWI_OK && at < length) {
    const char *newline = memchr(text + at, '\n', length - at);
    size_t end = newline != NULL ? (size_t)(newline - text) : length;
    kiwi__span line = {text + at, end - at};
    ++r.line;
    status = kiwi__read_line(&r, line);
    at = end + 1;
  }
  if (status == KIWI_OK && r.header_seen) { /* a layout's rules first */
    status =
        kiwi__params_layout_finish(r.params, r.given_on, r.source, r.line, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__check_complete(&r);
  }
  if (status != KIWI_OK) {
    free(r.params);
    return status;
  }
  *out = r.params;
  return KIWI_OK;
}
