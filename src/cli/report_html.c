/*
 * `kiwi report`'s HTML writer (report_html.h): escaping, the page's frame
 * and style sheets, matrix tables and inline SVG figures.
 */
#include <stdlib.h>
#include <string.h>

#include "base/file_read.h"
#include "report_html.h"

void cli_html_text(FILE *out, const char *text) {
  for (const char *c = text; c != NULL && *c != '\0'; ++c) {
    switch (*c) {
    case '&':
      fputs("&amp;", out);
      break;
    case '<':
      fputs("&lt;", out);
      break;
    case '>':
      fputs("&gt;", out);
      break;
    case '"':
      fputs("&quot;", out);
      break;
    case '\'':
      fputs("&#39;", out);
      break;
    default:
      fputc(*c, out);
    }
  }
}

/* Screen: a readable column, tables that scroll sideways when wide.
 * Print: no navigation, every section on a new page, figures and tables
 * kept whole, links shown as text. */
static const char cli_html_style[] =
    "body{font-family:'DejaVu Sans',Arial,sans-serif;max-width:72rem;"
    "margin:1rem auto;padding:0 1rem;color:#1a1a1a;line-height:1.45}\n"
    "h1{font-size:1.7rem}h2{border-bottom:1px solid #ccc;margin-top:2rem}\n"
    "nav ol{columns:2}\n"
    ".scroll{overflow-x:auto}\n"
    "table{border-collapse:collapse;margin:.5rem 0;font-size:.85rem}\n"
    "th,td{border:1px solid #ccc;padding:.15rem .4rem;text-align:right}\n"
    "th{background:#eef;text-align:left}\n"
    "caption{text-align:left;font-weight:bold;padding:.3rem 0}\n"
    "td.zero{color:#888}tr.differs td{background:#fff4d6}\n"
    ".pair{display:grid;grid-template-columns:1fr 1fr;gap:1rem}\n"
    "pre{background:#f6f6f6;padding:.5rem;overflow-x:auto;font-size:.8rem}\n"
    "figure{margin:1rem 0}figure svg{width:100%;height:auto;max-width:60rem}"
    "\nfigcaption{font-size:.9rem;color:#333}\n"
    "@media print{nav{display:none}body{max-width:none;margin:0}"
    "section{break-before:page}figure,table{break-inside:avoid}"
    ".scroll{overflow:visible}pre{white-space:pre-wrap}"
    ".pair{display:block}}\n";

void cli_html_begin(FILE *out, const char *title) {
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
        "\n<meta name=\"viewport\" content=\"width=device-width, "
        "initial-scale=1\">\n<meta name=\"generator\" content=\"libkiwidrive "
        "kiwi report\">\n<title>",
        out);
  cli_html_text(out, title);
  fprintf(out, "</title>\n<style>\n%s</style>\n</head>\n<body>\n<main>\n",
          cli_html_style);
}

void cli_html_end(FILE *out) { fputs("</main>\n</body>\n</html>\n", out); }

void cli_html_section(FILE *out, const char *id, const char *heading) {
  fprintf(out, "<section id=\"%s\">\n<h2>", id);
  cli_html_text(out, heading);
  fputs("</h2>\n", out);
}

void cli_html_section_end(FILE *out) { fputs("</section>\n", out); }

void cli_html_matrix(FILE *out, const char *caption, const double *data,
                     size_t rows, size_t cols, const kiwi_lti *sys,
                     kiwi_lti_signal row_kind, kiwi_lti_signal col_kind) {
  fputs("<div class=\"scroll\"><table>\n<caption>", out);
  cli_html_text(out, caption);
  fputs("</caption>\n<thead><tr><th scope=\"col\"></th>", out);
  for (size_t j = 0; j < cols; ++j) {
    fputs("<th scope=\"col\">", out);
    cli_html_text(out, kiwi_lti_name(sys, col_kind, j));
    fputs("</th>", out);
  }
  fputs("</tr></thead>\n<tbody>\n", out);
  for (size_t i = 0; i < rows; ++i) {
    fputs("<tr><th scope=\"row\">", out);
    cli_html_text(out, kiwi_lti_name(sys, row_kind, i));
    fputs("</th>", out);
    for (size_t j = 0; j < cols; ++j) {
      double v = data[i * cols + j];
      if (v == 0.0) {
        fputs("<td class=\"zero\">0</td>", out);
      } else {
        fprintf(out, "<td>%.6g</td>", v);
      }
    }
    fputs("</tr>\n", out);
  }
  fputs("</tbody></table></div>\n", out);
}

/* The largest figure inlined, bytes (a Bode diagram of 36 channels is
 * about 0.5 MB). */
#define CLI_HTML_MAX_FIGURE (64u << 20)

int cli_html_figure(FILE *out, const char *path, const char *id,
                    const char *title, const char *alt, kiwi_error *err) {
  char *svg = NULL;
  size_t length = 0;
  int status =
      kiwi__read_file(path, CLI_HTML_MAX_FIGURE, "figure", &svg, &length, err);
  char *ended = status == KIWI_OK ? realloc(svg, length + 1) : NULL;
  if (status == KIWI_OK && ended == NULL) {
    free(svg);
    status = cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  if (status != KIWI_OK) {
    return status;
  }
  svg = ended;
  svg[length] = '\0'; /* the reader's text has no terminator */
  const char *start = strstr(svg, "<svg");
  const char *open_end = start != NULL ? strchr(start, '>') : NULL;
  if (open_end == NULL) {
    free(svg);
    return cli_error(err, KIWI_EIO, "kiwi report: %s: no SVG picture", path);
  }
  /* <svg ...> with the role and label, then the title gnuplot wrote
   * ("Gnuplot") replaced by the figure's own */
  fprintf(out, "<figure id=\"%s\">\n", id);
  fwrite(start, 1, (size_t)(open_end - start), out);
  fputs(" role=\"img\" aria-label=\"", out);
  cli_html_text(out, alt);
  fputs("\">\n<title>", out);
  cli_html_text(out, title);
  fputs("</title>", out);
  const char *rest = open_end + 1;
  const char *old = strstr(rest, "<title>");
  const char *old_end = old != NULL ? strstr(old, "</title>") : NULL;
  if (old_end != NULL) {
    fwrite(rest, 1, (size_t)(old - rest), out);
    rest = old_end + strlen("</title>");
  }
  fputs(rest, out);
  fputs("\n<figcaption>", out);
  cli_html_text(out, title);
  fputs(". ", out);
  cli_html_text(out, alt);
  fputs("</figcaption>\n</figure>\n", out);
  free(svg);
  return KIWI_OK;
}

int cli_html_unavailable(FILE *out, int status, const kiwi_error *err) {
  if (status != KIWI_EUNAVAILABLE) {
    return status;
  }
  fputs("<p class=\"unavailable\">Not in this build: ", out);
  cli_html_text(out, err->message);
  fputs(".</p>\n", out);
  return KIWI_OK;
}
