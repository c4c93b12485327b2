/*
 * Private: a small strict JSON reader (RFC 8259) for --system files. It
 * builds a tree whose strings point into the caller's text (or, where a
 * string has escapes, to its decoded copy), refuses a key given twice in
 * one object, records the line of every value for messages, and bounds what
 * hostile input can take: the nesting depth (the stack), the length of
 * every array or object (checked while parsing, so that 2 million rows
 * stop at the first one too many), and the memory of the whole tree, at
 * most KIWI__JSON_BYTES_PER_BYTE times the text (plus 64 KiB). An array
 * of numbers keeps them as doubles, 8 bytes a number, not as nodes.
 */
#ifndef KIWI_SRC_JSON_H
#define KIWI_SRC_JSON_H

#include <stddef.h>

#include "kiwi/status.h"

#define KIWI__JSON_MAX_DEPTH 64

/* The tree may take this many bytes per byte of text, plus 64 KiB. */
#define KIWI__JSON_BYTES_PER_BYTE 16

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
  size_t line;       /* 1-based line where the value starts */
  double number;     /* KIWI__JSON_NUMBER, finite */
  const char *text;  /* KIWI__JSON_STRING: between the quotes, with its
                        escapes decoded (UTF-8, no NUL in it) */
  size_t length;     /* its length in bytes */
  int escaped;       /* the string was written with a backslash escape */
  char *owned;       /* the decoded text when escaped (text points here) */
  size_t count;      /* elements of an array, members of an object */
  kiwi__json *items; /* the elements, or the members' values; NULL for
                        an array of numbers only */
  double *numbers;   /* an array of numbers only: its count values */
  kiwi__json *keys;  /* the members' keys (strings), objects only */
  size_t keys_made;  /* keys parsed (count, or count + 1 when the parse
                        stopped at a member's value) */
};

/* Parses `length` bytes as one JSON value; messages start "SOURCE:LINE:".
 * An array or object of more than max_items entries is refused. */
int kiwi__json_parse(const char *text, size_t length, const char *source,
                     size_t max_items, kiwi__json **out, kiwi_error *err);

/* Element k of an array: *number for a number (returns 1), *item for any
 * other value (returns 0). k < array->count. */
int kiwi__json_element(const kiwi__json *array, size_t k, double *number,
                       const kiwi__json **item);

/* Releases a tree. NULL is a no-op. */
void kiwi__json_free(kiwi__json *value);

/* The member `key` of an object, or NULL. */
const kiwi__json *kiwi__json_member(const kiwi__json *object, const char *key);

/* A name for the type, for messages ("an array"). */
const char *kiwi__json_type_name(kiwi__json_type type);

#endif /* KIWI_SRC_JSON_H */
