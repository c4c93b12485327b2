/*
 * Private: a small strict JSON reader (RFC 8259) for --system files. It
 * builds a tree whose strings point into the caller's text (escapes left as
 * written), records the line of every value for messages, and bounds the
 * nesting depth so that hostile input cannot exhaust the stack.
 */
#ifndef KIWI_SRC_JSON_H
#define KIWI_SRC_JSON_H

#include <stddef.h>

#include "kiwi/status.h"

#define KIWI__JSON_MAX_DEPTH 64

typedef enum kiwi__json_type {
  KIWI__JSON_NULL,
  KIWI__JSON_FALSE,
  KIWI__JSON_TRUE,
  KIWI__JSON_NUMBER,
  KIWI__JSON_STRING,
  KIWI__JSON_ARRAY,
  KIWI__JSON_OBJECT
} kiwi__json_type;

typedef struct kiwi__json kiwi__json;
struct kiwi__json {
  kiwi__json_type type;
  size_t line;          /* 1-based line where the value starts */
  double number;        /* KIWI__JSON_NUMBER, finite */
  const char *text;     /* KIWI__JSON_STRING: between the quotes, raw */
  size_t length;        /* its length in bytes */
  int escaped;          /* the string contains a backslash escape */
  size_t count;         /* elements of an array, members of an object */
  kiwi__json *items;    /* the elements, or the members' values */
  kiwi__json *keys;     /* the members' keys (strings), objects only */
};

/* Parses `length` bytes as one JSON value; messages start "SOURCE:LINE:". */
int kiwi__json_parse(const char *text, size_t length, const char *source,
                     kiwi__json **out, kiwi_error *err);

/* Releases a tree. NULL is a no-op. */
void kiwi__json_free(kiwi__json *value);

/* The member `key` of an object, or NULL. */
const kiwi__json *kiwi__json_member(const kiwi__json *object, const char *key);

/* A name for the type, for messages ("an array"). */
const char *kiwi__json_type_name(kiwi__json_type type);

#endif /* KIWI_SRC_JSON_H */
