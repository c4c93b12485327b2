/*
 * Talking to gnuplot for `kiwi plot`: a pipe to its standard input with the
 * terminal chosen by the output file's extension (.png: pngcairo, .svg:
 * svg), and a check afterwards that the file was written.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "cli.h"

static int kiwi_cli_ends_with(const char *text, const char *end) {
  size_t a = strlen(text), b = strlen(end);
  return a > b && strcmp(text + a - b, end) == 0;
}

FILE *kiwi_cli_gnuplot_open(const char *path, kiwi_error *err) {
  int png = kiwi_cli_ends_with(path, ".png"),
      svg = kiwi_cli_ends_with(path, ".svg");
  if (!png && !svg) {
    kiwi_cli_error(err, KIWI_EARG, "--output %s: the name must end in .png "
                                   "or .svg",
                   path);
    return NULL;
  }
  if (strpbrk(path, "'\"\\\n\r") != NULL) {
    kiwi_cli_error(err, KIWI_EARG,
                   "--output: quotes, backslashes and line breaks are not "
                   "allowed in the file name");
    return NULL;
  }
  if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
    kiwi_cli_error(err, KIWI_EIO,
                   "gnuplot is not installed (or not on PATH): kiwi plot "
                   "needs it; on Debian: apt-get install gnuplot-nox");
    return NULL;
  }
  FILE *gp = popen("gnuplot", "w");
  if (gp == NULL) {
    kiwi_cli_error(err, KIWI_EIO, "cannot start gnuplot");
    return NULL;
  }
  fprintf(gp, "set terminal %s size 960,640 noenhanced font 'DejaVu Sans,11'\n"
              "set output '%s'\nset grid\nset key outside right top\n",
          png ? "pngcairo" : "svg", path);
  return gp;
}

int kiwi_cli_gnuplot_close(FILE *gp, const char *path, kiwi_error *err) {
  fputs("unset output\n", gp);
  int raw = pclose(gp);
  struct stat info;
  if (raw == -1 || !WIFEXITED(raw) || WEXITSTATUS(raw) != 0) {
    return kiwi_cli_error(err, KIWI_EIO,
                          "gnuplot failed on %s (exit status %d)", path,
                          raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1);
  }
  if (stat(path, &info) != 0 || info.st_size == 0) {
    return kiwi_cli_error(err, KIWI_EIO, "gnuplot wrote nothing to %s", path);
  }
  return KIWI_OK;
}
