/*
 * Strict JSON reading (see json.h). Recursive descent over the bytes, one
 * value at a time; errors stop the parse with the line they occur on.
 */
#include <stdlib.h>
#include <string.h>

#include "base/decimal.h"
#include "base/error.h"
#include "base/json.h"

typedef struct kiwi__cursor {
  const char *at, *end;
  const char *source;
  size_t line;
  int depth;
  size_t max_items; /* entries of one array or object */
  size_t budget;    /* bytes the tree may still take */
  kiwi_error *err;
} kiwi__cursor;

static int kiwi__json_value(kiwi__cursor *c, kiwi__json *out);

static int kiwi__json_error(kiwi__cursor *c, const char *what) {
  char near[24];
  size_t left = (size_t)(c->end - c->at);
  if (left == 0) {
    return kiwi__fail(c->err, KIWI_EPARSE,
                      "%s:%zu: invalid JSON: %s (at the "
                      "end of the text)",
                      c->source, c->line, what);
  }
  return kiwi__fail(
      c->err, KIWI_EPARSE, "%s:%zu: invalid JSON: %s (near '%s')", c->source,
      c->line, what,
      kiwi__quote(near, sizeof near, c->at, left < 16 ? left : 16));
}

static void kiwi__json_space(kiwi__cursor *c) {
  while (c->at < c->end && (*c->at == ' ' || *c->at == '\t' || *c->at == '\r' ||
                            *c->at == '\n')) {
    c->line += *c->at == '\n';
    ++c->at;
  }
}

static int kiwi__json_literal(kiwi__cursor *c, const char *word,
                              kiwi__json_type type, kiwi__json *out) {
  size_t n = strlen(word);
  if ((size_t)(c->end - c->at) < n || memcmp(c->at, word, n) != 0) {
    return kiwi__json_error(c, "unexpected value");
  }
  c->at += n;
  out->type = type;
  return KIWI_OK;
}

/* The four hex digits at p (checked) as a number. */
static unsigned kiwi__hex4(const char *p) {
  unsigned value = 0;
  for (int k = 0; k < 4; ++k) {
    char h = p[k];
    value = 16 * value + (unsigned)(h <= '9'   ? h - '0'
                                    : h <= 'F' ? h - 'A' + 10
                                               : h - 'a' + 10);
  }
  return value;
}

/* Code point cp as UTF-8 at out; the bytes written. */
static size_t kiwi__utf8(unsigned long cp, char *out) {
  if (cp < 0x80) {
    out[0] = (char)cp;
    return 1;
  }
  if (cp < 0x800) {
    out[0] = (char)(0xC0 | (cp >> 6));
    out[1] = (char)(0x80 | (cp & 0x3F));
    return 2;
  }
  if (cp < 0x10000) {
    out[0] = (char)(0xE0 | (cp >> 12));
    out[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
    out[2] = (char)(0x80 | (cp & 0x3F));
    return 3;
  }
  out[0] = (char)(0xF0 | (cp >> 18));
  out[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
  out[2] = (char)(0x80 | ((cp >> 6) & 0x3F));
  out[3] = (char)(0x80 | (cp & 0x3F));
  return 4;
}

/* The escapes of a checked string (raw, length bytes) decoded into
 * out->owned (UTF-8; no longer than the raw text), which out->text then
 * points to: "R\u005f1" is the key R_1. A NUL (\u0000) or a lone
 * surrogate is refused, so that every string is a C string of text. */
static int kiwi__json_unescape(kiwi__cursor *c, const char *raw, size_t length,
                               kiwi__json *out) {
  if (length + 1 > c->budget) {
    return kiwi__json_error(c, "the strings take more than the text allows");
  }
  char *text = malloc(length + 1);
  if (text == NULL) {
    return kiwi__fail(c->err, KIWI_ENOMEM, "%s: out of memory", c->source);
  }
  c->budget -= length + 1;
  size_t n = 0;
  for (size_t k = 0; k < length; ++k) {
    if (raw[k] != '\\') {
      text[n++] = raw[k];
      continue;
    }
    char e = raw[++k];
    if (e != 'u') { /* one of " \ / b f n r t (checked) */
      text[n++] = e == 'b'   ? '\b'
                  : e == 'f' ? '\f'
                  : e == 'n' ? '\n'
                  : e == 'r' ? '\r'
                  : e == 't' ? '\t'
                             : e;
      continue;
    }
    unsigned long cp = kiwi__hex4(raw + k + 1);
    k += 4;
    if (cp >= 0xD800 && cp <= 0xDBFF && k + 6 < length && raw[k + 1] == '\\' &&
        raw[k + 2] == 'u') {
      unsigned low = kiwi__hex4(raw + k + 3);
      if (low >= 0xDC00 && low <= 0xDFFF) {
        cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
        k += 6;
      }
    }
    if (cp == 0 || (cp >= 0xD800 && cp <= 0xDFFF)) {
      free(text);
      return kiwi__json_error(c, cp == 0 ? "\\u0000 (a NUL) in a string"
                                         : "a lone surrogate in a string");
    }
    n += kiwi__utf8(cp, text + n);
  }
  text[n] = '\0';
  out->owned = text;
  out->text = text;
  out->length = n;
  return KIWI_OK;
}

static int kiwi__json_string(kiwi__cursor *c, kiwi__json *out) {
  ++c->at; /* the opening quote */
  out->type = KIWI__JSON_STRING;
  out->text = c->at;
  while (c->at < c->end && *c->at != '"') {
    unsigned char ch = (unsigned char)*c->at;
    if (ch < 0x20) {
      return kiwi__json_error(c, "control character in a string");
    }
    if (ch == '\\') {
      out->escaped = 1;
      ++c->at;
      if (c->at >= c->end || strchr("\"\\/bfnrtu", *c->at) == NULL ||
          *c->at == '\0') {
        return kiwi__json_error(c, "bad escape in a string");
      }
      if (*c->at == 'u') {
        for (int k = 1; k <= 4; ++k) {
          if (c->at + k >= c->end ||
              strchr("0123456789abcdefABCDEF", c->at[k]) == NULL ||
              c->at[k] == '\0') {
            return kiwi__json_error(c, "bad \\u escape in a string");
          }
        }
        c->at += 4;
      }
    }
    ++c->at;
  }
  if (c->at >= c->end) {
    return kiwi__json_error(c, "unterminated string");
  }
  out->length = (size_t)(c->at - out->text);
  ++c->at;
  return out->escaped ? kiwi__json_unescape(c, out->text, out->length, out)
                      : KIWI_OK;
}

static int kiwi__json_number(kiwi__cursor *c, kiwi__json *out) {
  const char *start = c->at, *p = c->at;
  if (p < c->end && *p == '-') {
    ++p;
  }
  if (p < c->end && *p == '0') {
    ++p;
  } else if (p < c->end && *p >= '1' && *p <= '9') {
    while (p < c->end && *p >= '0' && *p <= '9')
      ++p;
  } else {
    return kiwi__json_error(c, "unexpected value");
  }
  if (p < c->end && *p == '.') {
    ++p;
    if (!(p < c->end && *p >= '0' && *p <= '9')) {
      return kiwi__json_error(c, "digits expected after '.'");
    }
    while (p < c->end && *p >= '0' && *p <= '9')
      ++p;
  }
  if (p < c->end && (*p == 'e' || *p == 'E')) {
    ++p;
    if (p < c->end && (*p == '+' || *p == '-'))
      ++p;
    if (!(p < c->end && *p >= '0' && *p <= '9')) {
      return kiwi__json_error(c, "digits expected in the exponent");
    }
    while (p < c->end && *p >= '0' && *p <= '9')
      ++p;
  }
  if (kiwi__parse_decimal(start, (size_t)(p - start), &out->number) != 0) {
    return kiwi__json_error(c, "number out of the range of double");
  }
  out->type = KIWI__JSON_NUMBER;
  c->at = p;
  return KIWI_OK;
}

/* Grows *data (count used, *capacity slots of `size` bytes) for one more,
 * within the cursor's budget. */
static int kiwi__json_grow(kiwi__cursor *c, void **data, size_t count,
                           size_t *capacity, size_t size) {
  if (count < *capacity) {
    return KIWI_OK;
  }
  size_t grown = *capacity ? *capacity + *capacity / 2 + 1 : 4;
  if ((grown - *capacity) * size > c->budget) {
    return kiwi__fail(c->err, KIWI_EPARSE,
                      "%s:%zu: the JSON tree would take more than %d times "
                      "the text's size (plus 64 KiB): too complex a text",
                      c->source, c->line, KIWI__JSON_BYTES_PER_BYTE);
  }
  void *bigger = realloc(*data, grown * size);
  if (bigger == NULL) {
    return kiwi__fail(c->err, KIWI_ENOMEM, "%s: out of memory", c->source);
  }
  c->budget -= (grown - *capacity) * size;
  *data = bigger;
  *capacity = grown;
  return KIWI_OK;
}

/* Appends a zeroed slot to a growing array of values, into *slot. */
static int kiwi__json_push(kiwi__cursor *c, kiwi__json **items, size_t *count,
                           size_t *capacity, kiwi__json **slot) {
  int status =
      kiwi__json_grow(c, (void **)items, *count, capacity, sizeof **items);
  if (status != KIWI_OK) {
    return status;
  }
  *slot = &(*items)[(*count)++];
  memset(*slot, 0, sizeof **slot);
  return KIWI_OK;
}

/* An array that held numbers only meets another kind of value: its numbers
 * become nodes. */
static int kiwi__json_unpack(kiwi__cursor *c, kiwi__json *array,
                             size_t *capacity) {
  size_t count = array->count, slots = 0;
  double *numbers = array->numbers;
  array->items = NULL;
  array->numbers = NULL;
  array->count = 0;
  int status = kiwi__json_grow(c, (void **)&array->items, 0, &slots,
                               sizeof *array->items);
  for (size_t k = 0; status == KIWI_OK && k < count; ++k) {
    kiwi__json *item = NULL;
    status = kiwi__json_push(c, &array->items, &array->count, &slots, &item);
    if (status != KIWI_OK) {
      break;
    }
    item->type = KIWI__JSON_NUMBER;
    item->number = numbers[k];
    item->line = array->line;
  }
  free(numbers);
  *capacity = slots;
  return status;
}

static int kiwi__json_key_order(const void *a, const void *b) {
  const kiwi__json *x = *(const kiwi__json *const *)a;
  const kiwi__json *y = *(const kiwi__json *const *)b;
  if (x->length != y->length) {
    return x->length < y->length ? -1 : 1;
  }
  int order = memcmp(x->text, y->text, x->length);
  return order != 0 ? order : (x->line > y->line) - (x->line < y->line);
}

/* No key twice in one object (compared decoded): a second "samples" or
 * "R" would otherwise win or lose silently, depending on the reader. By
 * pairs for small objects, sorted for large ones. */
static int kiwi__json_unique_keys(kiwi__cursor *c, const kiwi__json *object) {
  size_t n = object->count;
  const kiwi__json *first = NULL, *again = NULL;
  if (n <= 32) {
    for (size_t k = 0; again == NULL && k < n; ++k) {
      for (size_t l = 0; l < k; ++l) {
        if (object->keys[k].length == object->keys[l].length &&
            memcmp(object->keys[k].text, object->keys[l].text,
                   object->keys[k].length) == 0) {
          first = &object->keys[l];
          again = &object->keys[k];
          break;
        }
      }
    }
  } else {
    const kiwi__json **sorted = malloc(n * sizeof *sorted);
    if (sorted == NULL) {
      return kiwi__fail(c->err, KIWI_ENOMEM, "%s: out of memory", c->source);
    }
    for (size_t k = 0; k < n; ++k) {
      sorted[k] = &object->keys[k];
    }
    qsort(sorted, n, sizeof *sorted, kiwi__json_key_order);
    for (size_t k = 1; again == NULL && k < n; ++k) {
      if (sorted[k]->length == sorted[k - 1]->length &&
          memcmp(sorted[k]->text, sorted[k - 1]->text, sorted[k]->length) ==
              0) {
        first = sorted[k - 1];
        again = sorted[k];
      }
    }
    free(sorted);
  }
  if (again == NULL) {
    return KIWI_OK;
  }
  char quoted[40];
  return kiwi__fail(
      c->err, KIWI_EPARSE,
      "%s:%zu: member \"%s\" given twice (first on line %zu)", c->source,
      again->line,
      kiwi__quote(quoted, sizeof quoted, again->text, again->length),
      first->line);
}

/* One member name of an object and the ':' after it, the name pushed to
 * out->keys (key_count and key_capacity its bookkeeping). */
static int kiwi__json_member_name(kiwi__cursor *c, kiwi__json *out,
                                  size_t *key_count, size_t *key_capacity) {
  if (c->at >= c->end || *c->at != '"') {
    return kiwi__json_error(c, "a member name (a string) expected");
  }
  kiwi__json *key = NULL;
  int status = kiwi__json_push(c, &out->keys, key_count, key_capacity, &key);
  if (status != KIWI_OK) {
    return status;
  }
  out->keys_made = *key_count; /* freed by kiwi__json_clear whatever
                                 follows */
  key->line = c->line;
  status = kiwi__json_string(c, key);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi__json_space(c);
  if (c->at >= c->end || *c->at != ':') {
    return kiwi__json_error(c, "':' expected after a member name");
  }
  ++c->at;
  kiwi__json_space(c);
  return KIWI_OK;
}

static int kiwi__json_container(kiwi__cursor *c, kiwi__json *out, int object) {
  char close = object ? '}' : ']';
  out->type = object ? KIWI__JSON_OBJECT : KIWI__JSON_ARRAY;
  if (++c->depth > KIWI__JSON_MAX_DEPTH) {
    return kiwi__json_error(c, "nested too deeply");
  }
  ++c->at;
  kiwi__json_space(c);
  size_t capacity = 0, key_capacity = 0, key_count = 0;
  int numeric = !object; /* an array of numbers so far */
  if (c->at < c->end && *c->at == close) {
    ++c->at;
    --c->depth;
    return KIWI_OK;
  }
  for (;;) {
    kiwi__json_space(c);
    if (out->count == c->max_items) {
      return kiwi__fail(c->err, KIWI_EPARSE,
                        "%s:%zu: an %s of more than %zu entries", c->source,
                        c->line, object ? "object" : "array", c->max_items);
    }
    if (object) {
      int named = kiwi__json_member_name(c, out, &key_count, &key_capacity);
      if (named != KIWI_OK) {
        return named;
      }
    }
    int status = KIWI_OK;
    if (numeric && c->at < c->end &&
        (*c->at == '-' || (*c->at >= '0' && *c->at <= '9'))) {
      kiwi__json number;
      memset(&number, 0, sizeof number);
      status = kiwi__json_number(c, &number);
      if (status == KIWI_OK) {
        status = kiwi__json_grow(c, (void **)&out->numbers, out->count,
                                 &capacity, sizeof *out->numbers);
      }
      if (status == KIWI_OK) {
        out->numbers[out->count++] = number.number;
      }
    } else {
      if (numeric && out->count > 0) {
        status = kiwi__json_unpack(c, out, &capacity);
      }
      numeric = 0;
      kiwi__json *item = NULL;
      if (status == KIWI_OK) {
        status = kiwi__json_push(c, &out->items, &out->count, &capacity, &item);
      }
      if (status == KIWI_OK) {
        status = kiwi__json_value(c, item);
      }
    }
    if (status != KIWI_OK) {
      return status;
    }
    kiwi__json_space(c);
    if (c->at < c->end && *c->at == ',') {
      ++c->at;
      continue;
    }
    if (c->at < c->end && *c->at == close) {
      ++c->at;
      --c->depth;
      return object ? kiwi__json_unique_keys(c, out) : KIWI_OK;
    }
    return kiwi__json_error(c, object ? "',' or '}' expected"
                                      : "',' or ']' expected");
  }
}

static int kiwi__json_value(kiwi__cursor *c, kiwi__json *out) {
  kiwi__json_space(c);
  out->line = c->line;
  if (c->at >= c->end) {
    return kiwi__json_error(c, "a value expected");
  }
  switch (*c->at) {
  case '{':
    return kiwi__json_container(c, out, 1);
  case '[':
    return kiwi__json_container(c, out, 0);
  case '"':
    return kiwi__json_string(c, out);
  case 't':
    return kiwi__json_literal(c, "true", KIWI__JSON_TRUE, out);
  case 'f':
    return kiwi__json_literal(c, "false", KIWI__JSON_FALSE, out);
  case 'n':
    return kiwi__json_literal(c, "null", KIWI__JSON_NULL, out);
  default:
    return kiwi__json_number(c, out);
  }
}

/* Frees what a value owns (not the value itself). */
static void kiwi__json_clear(kiwi__json *value) {
  for (size_t k = 0; value->items != NULL && k < value->count; ++k) {
    kiwi__json_clear(&value->items[k]);
  }
  for (size_t k = 0; value->keys != NULL && k < value->keys_made; ++k) {
    free(value->keys[k].owned);
  }
  free(value->items);
  free(value->numbers);
  free(value->keys);
  free(value->owned);
}

int kiwi__json_element(const kiwi__json *array, size_t k, double *number,
                       const kiwi__json **item) {
  if (array->numbers != NULL) {
    *number = array->numbers[k];
    *item = NULL;
    return 1;
  }
  *item = &array->items[k];
  if ((*item)->type == KIWI__JSON_NUMBER) {
    *number = (*item)->number;
    return 1;
  }
  return 0;
}

void kiwi__json_free(kiwi__json *value) {
  if (value != NULL) {
    kiwi__json_clear(value);
    free(value);
  }
}

int kiwi__json_parse(const char *text, size_t length, const char *source,
                     size_t max_items, kiwi__json **out, kiwi_error *err) {
  *out = NULL;
  /* NULL text (length 0) is an empty text; NULL + 0 is undefined in C */
  size_t budget = length < ((size_t)-1 - 65536) / KIWI__JSON_BYTES_PER_BYTE
                      ? KIWI__JSON_BYTES_PER_BYTE * length + 65536
                      : (size_t)-1;
  kiwi__cursor c = {text,
                    text != NULL ? text + length : NULL,
                    source ? source : "<memory>",
                    1,
                    0,
                    max_items,
                    budget,
                    err};
  if (text != NULL && memchr(text, '\0', length) != NULL) {
    const char *nul = memchr(text, '\0', length);
    size_t line = 1;
    for (const char *p = text; p < nul; ++p) {
      line += *p == '\n';
    }
    return kiwi__fail(err, KIWI_EPARSE, "%s:%zu: NUL byte (not a JSON text?)",
                      c.source, line);
  }
  kiwi__json *root = calloc(1, sizeof *root);
  if (root == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory", c.source);
  }
  int status = text == NULL ? kiwi__json_error(&c, "empty text")
                            : kiwi__json_value(&c, root);
  if (status == KIWI_OK) {
    kiwi__json_space(&c);
    if (c.at != c.end) {
      status = kiwi__json_error(&c, "text after the value");
    }
  }
  if (status != KIWI_OK) {
    kiwi__json_free(root);
    return status;
  }
  *out = root;
  return KIWI_OK;
}

const kiwi__json *kiwi__json_member(const kiwi__json *object, const char *key) {
  size_t n = strlen(key);
  for (size_t k = 0; object->type == KIWI__JSON_OBJECT && k < object->count;
       ++k) {
    if (object->keys[k].length == n &&
        memcmp(object->keys[k].text, key, n) == 0) {
      return &object->items[k];
    }
  }
  return NULL;
}

const char *kiwi__json_type_name(kiwi__json_type type) {
  static const char *const names[] = {
      "null", "false", "true", "a number", "a string", "an array", "an object"};
  return names[type];
}
