/*
 * `kiwi report`'s HTML: one self-contained page (no script, font, style
 * sheet or picture fetched: the figures are inline SVG), with headings in
 * order, tables with headers, figures with a caption and a text
 * alternative, and a print style sheet.
 */
#ifndef KIWI_CLI_REPORT_HTML_H
#define KIWI_CLI_REPORT_HTML_H

#include <stdio.h>

#include "cli.h"

/* text with &, <, >, " and ' escaped */
void cli_html_text(FILE *out, const char *text);

/* The document's head (title, the style sheets) and body's opening. */
void cli_html_begin(FILE *out, const char *title);
void cli_html_end(FILE *out);

/* <section id=ID><h2>HEADING</h2>, and its end. */
void cli_html_section(FILE *out, const char *id, const char *heading);
void cli_html_section_end(FILE *out);

/* A matrix (rows x cols, row-major) as a table whose row and column
 * headers are the names of sys's row_kind and col_kind (KIWI_LTI_STATE,
 * _INPUT, _OUTPUT), with a caption. */
void cli_html_matrix(FILE *out, const char *caption, const double *data,
                     size_t rows, size_t cols, const kiwi_lti *sys,
                     kiwi_lti_signal row_kind, kiwi_lti_signal col_kind);

/* The SVG file at path inline, in a <figure> with its caption: the
 * prolog before <svg dropped, gnuplot's <title> replaced by `title`, and
 * role="img" with aria-label `alt` (the text alternative). */
int cli_html_figure(FILE *out, const char *path, const char *id,
                    const char *title, const char *alt, kiwi_error *err);

/* A part of the page this build cannot make (KIWI_EUNAVAILABLE: built
 * without SLICOT) as a note with the library's message, and KIWI_OK;
 * any other status returned as it is. */
int cli_html_unavailable(FILE *out, int status, const kiwi_error *err);

#endif /* KIWI_CLI_REPORT_HTML_H */
