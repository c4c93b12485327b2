/*
 * `kiwi NAME --help`, generated from the command's option table: the usage
 * line, the text around the options, the options with their help, filled
 * to CLI_WIDTH columns.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* The last column text reaches (a terminal of 80, less one). */
#define CLI_WIDTH 79u
/* Where option help starts at most; longer names put it on the next line. */
#define CLI_HELP_COLUMN_MAX 24u

/* Prints the `length` bytes at text filled from column `at` (where the
 * cursor is) to the width, continuing at column `indent`; a '\n' in it
 * starts a new line. Ends with the cursor after the last word. */
static void cli_fill_n(FILE *out, const char *text, size_t length, size_t at,
                       size_t indent) {
  const char *end = text + length;
  while (text < end) {
    if (*text == '\n') {
      fprintf(out, "\n%*s", (int)indent, "");
      at = indent;
      ++text;
      continue;
    }
    if (*text == ' ') {
      ++text;
      continue;
    }
    size_t word = 0;
    while (text + word < end && text[word] != ' ' && text[word] != '\n') {
      ++word;
    }
    if (at > indent && at + 1 + word > CLI_WIDTH) {
      fprintf(out, "\n%*s", (int)indent, "");
      at = indent;
    } else if (at > indent) {
      fputc(' ', out);
      ++at;
    }
    fwrite(text, 1, word, out);
    at += word;
    text += word;
  }
}

static void cli_fill(FILE *out, const char *text, size_t at, size_t indent) {
  cli_fill_n(out, text, strlen(text), at, indent);
}

/* Paragraphs separated by blank lines: filled, or as written when they
 * start with a space. */
static void cli_paragraphs(FILE *out, const char *text) {
  while (*text != '\0') {
    const char *end = strstr(text, "\n\n");
    size_t length = end != NULL ? (size_t)(end - text) : strlen(text);
    if (text[0] == ' ') {
      fwrite(text, 1, length, out);
    } else {
      cli_fill_n(out, text, length, 0, 0);
    }
    fputc('\n', out);
    text += length;
    if (*text != '\0') {
      fputc('\n', out);
      text += 2;
    }
  }
}

/* The value's name as the usage shows it: the command's formats for
 * --format, default first. */
static void cli_arg(const cli_command *command, const cli_option *e, char *dst,
                    size_t capacity) {
  dst[0] = '\0';
  if (e->value != CLI_VALUE_FORMAT) {
    snprintf(dst, capacity, "%s", e->arg != NULL ? e->arg : "");
    return;
  }
  size_t at = (size_t)snprintf(dst, capacity, "%s",
                               cli_format_name(command->default_format));
  for (unsigned bit = 1; bit <= KIWI_FORMAT_CSV; bit <<= 1) {
    if ((command->formats & bit) != 0 && bit != command->default_format &&
        at < capacity) {
      at += (size_t)snprintf(dst + at, capacity - at, "|%s",
                             cli_format_name((cli_format)bit));
    }
  }
}

/* "--name ARG" (or "--name" for a flag). */
static void cli_spelling(const cli_command *command, const cli_option *e,
                         char *dst, size_t capacity) {
  char arg[64];
  cli_arg(command, e, arg, sizeof arg);
  snprintf(dst, capacity, "%s%s%s", e->name, arg[0] != '\0' ? " " : "", arg);
}

/* Appends a usage token, wrapping at the width to column `indent`. */
static void cli_token(FILE *out, const char *token, size_t *at, size_t indent) {
  size_t length = strlen(token);
  if (*at > indent && *at + 1 + length > CLI_WIDTH) {
    fprintf(out, "\n%*s", (int)indent, "");
    *at = indent;
  } else {
    fputc(' ', out);
    ++*at;
  }
  fputs(token, out);
  *at += length;
}

/* Usage: kiwi NAME [POSITIONAL] --required X [--optional Y] [A | B] .. */
static void cli_usage_line(const cli_command *command, FILE *out) {
  size_t at = (size_t)fprintf(out, "Usage: kiwi %s", command->name);
  size_t indent = at + 1;
  if (command->positional != NULL) {
    cli_token(out, command->positional, &at, indent);
  }
  int details = 0;
  for (size_t k = 0; k < command->option_count; ++k) {
    const cli_option *e = &command->options[k];
    if (e->flags & CLI_DETAIL) {
      details = 1;
      continue;
    }
    char token[256], one[128];
    size_t length = 0;
    int required = (e->flags & CLI_REQUIRED) != 0;
    length += (size_t)snprintf(token, sizeof token, "%s", required ? "" : "[");
    for (;;) {
      cli_spelling(command, e, one, sizeof one);
      length +=
          (size_t)snprintf(token + length, sizeof token - length, "%s", one);
      if (!(e->flags & CLI_OR_NEXT) || k + 1 >= command->option_count) {
        break;
      }
      e = &command->options[++k];
      length += (size_t)snprintf(token + length, sizeof token - length, " | ");
    }
    snprintf(token + length, sizeof token - length, "%s", required ? "" : "]");
    cli_token(out, token, &at, indent);
  }
  if (details) {
    cli_token(out, "[OPTION..]", &at, indent);
  }
  fputc('\n', out);
}

void cli_usage_item(FILE *out, const char *left, const char *help,
                    size_t column) {
  size_t at = (size_t)fprintf(out, "  %s", left);
  if (at + 2 > column) {
    fprintf(out, "\n%*s", (int)column, "");
  } else {
    fprintf(out, "%*s", (int)(column - at), "");
  }
  cli_fill(out, help, column, column);
  fputc('\n', out);
}

/* The column the options' help starts at: past the longest spelling that
 * fits, at most CLI_HELP_COLUMN_MAX. */
static size_t cli_help_column(const cli_command *command) {
  size_t column = 12;
  for (size_t k = 0; k < command->option_count; ++k) {
    char spelling[128];
    cli_spelling(command, &command->options[k], spelling, sizeof spelling);
    size_t needed = 2 + strlen(spelling) + 2;
    if (needed > column && needed <= CLI_HELP_COLUMN_MAX) {
      column = needed;
    }
  }
  return column;
}

void cli_usage(const cli_command *command, FILE *out) {
  cli_usage_line(command, out);
  if (command->intro != NULL) {
    fputc('\n', out);
    cli_paragraphs(out, command->intro);
  }
  if (command->option_count > 0) {
    fputc('\n', out);
  }
  size_t column = cli_help_column(command);
  for (size_t k = 0; k < command->option_count; ++k) {
    char spelling[128];
    cli_spelling(command, &command->options[k], spelling, sizeof spelling);
    const char *help = command->options[k].help;
    cli_usage_item(out, spelling, help != NULL ? help : "", column);
  }
  if (command->more_help != NULL) {
    fputc('\n', out);
    command->more_help(out);
  }
  fputc('\n', out);
  if (command->outro != NULL) {
    cli_paragraphs(out, command->outro);
  }
  char exit_line[512];
  snprintf(exit_line, sizeof exit_line,
           "Exit status: 0 success, 1 numerical failure, 2 bad input or "
           "usage%s%s.",
           command->exit_note != NULL ? " " : "",
           command->exit_note != NULL ? command->exit_note : "");
  cli_fill(out, exit_line, 0, 0);
  fputc('\n', out);
}
