/*
 * Talking to gnuplot for `kiwi plot`: a pipe to its standard input with the
 * terminal chosen by the output file's extension (.png: pngcairo, .svg:
 * svg). The target is checked before gnuplot starts (its folder must exist
 * and be writable; a folder is not a file); gnuplot writes a temporary file
 * beside it, its standard output goes nowhere (it falls back to stdout when
 * it cannot open a file) and its messages to a log. Only a file that is
 * whole (a PNG that ends with its IEND chunk, an SVG that ends with
 * </svg>) after gnuplot exited 0 with no error in its log is renamed onto
 * the target: gnuplot exits 0 after a write error on a full disk.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"

static int cli_ends_with(const char *text, const char *end) {
  size_t a = strlen(text), b = strlen(end);
  return a > b && strcmp(text + a - b, end) == 0;
}

/* "DIR/.BASE.kiwi-TAG-XXXXXX" beside `path`, created empty (mkstemp);
 * malloc'd, NULL when it cannot be made. */
static char *cli_beside(const char *path, const char *tag) {
  const char *slash = strrchr(path, '/');
  size_t dir = slash != NULL ? (size_t)(slash - path) + 1 : 0;
  size_t size = strlen(path) + strlen(tag) + 16;
  char *name = malloc(size);
  if (name == NULL) {
    return NULL;
  }
  snprintf(name, size, "%.*s.%s.kiwi-%s-XXXXXX", (int)dir, path, path + dir,
           tag);
  int fd = mkstemp(name);
  if (fd < 0) {
    free(name);
    return NULL;
  }
  close(fd);
  return name;
}

/* The folder of `path` exists and takes a new file; `path` is not a
 * folder. */
static int cli_check_target(const char *path, kiwi_error *err) {
  struct stat info;
  if (path[strlen(path) - 1] == '/' ||
      (stat(path, &info) == 0 && S_ISDIR(info.st_mode))) {
    return cli_error(err, KIWI_EARG,
                     "--output %s: is a folder, not a "
                     "file",
                     path);
  }
  const char *slash = strrchr(path, '/');
  char *dir = slash == NULL ? NULL : malloc((size_t)(slash - path) + 2);
  if (slash != NULL && dir == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  if (dir != NULL) {
    size_t length = slash == path ? 1 : (size_t)(slash - path);
    memcpy(dir, path, length);
    dir[length] = '\0';
  }
  const char *folder = dir != NULL ? dir : ".";
  int status = KIWI_OK;
  if (stat(folder, &info) != 0 || !S_ISDIR(info.st_mode)) {
    status = cli_error(err, KIWI_EARG,
                       "--output %s: the folder %s does not exist (or is "
                       "not a folder)",
                       path, folder);
  } else if (access(folder, W_OK) != 0) {
    status = cli_error(err, KIWI_EARG,
                       "--output %s: cannot write in the folder %s (%s)", path,
                       folder, strerror(errno));
  }
  free(dir);
  return status;
}

/* The mode a new file gets (0666 less the umask), for the finished plot:
 * mkstemp made its temporary 0600, and CSV and JSON outputs get 0644 where
 * a plot got 0600 (a colleague or a web server could not read it). The
 * program is single-threaded here, so reading the umask by setting it back
 * at once races with nothing. */
static int cli_plot_mode(const char *path) {
  mode_t mask = umask(0);
  umask(mask);
  return chmod(path, (mode_t)0666 & ~mask);
}

static void cli_gnuplot_discard(cli_gnuplot *gp) {
  if (gp->temp != NULL) {
    remove(gp->temp);
  }
  if (gp->log != NULL) {
    remove(gp->log);
  }
  free(gp->temp);
  free(gp->log);
  gp->temp = gp->log = NULL;
}

int cli_gnuplot_open(cli_gnuplot *gp, const char *path, kiwi_error *err) {
  memset(gp, 0, sizeof *gp);
  gp->target = path;
  gp->png = cli_ends_with(path, ".png");
  if (!gp->png && !cli_ends_with(path, ".svg")) {
    return cli_error(err, KIWI_EARG,
                     "--output %s: the name must end in .png or .svg", path);
  }
  if (strpbrk(path, "'\"\\\n\r") != NULL) {
    return cli_error(err, KIWI_EARG,
                     "--output: quotes, backslashes and line breaks are "
                     "not allowed in the file name");
  }
  int status = cli_check_target(path, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
    return cli_error(err, KIWI_EIO,
                     "gnuplot is not installed (or not on PATH): kiwi "
                     "plot needs it; on Debian: apt-get install "
                     "gnuplot-nox");
  }
  gp->temp = cli_beside(path, "part");
  gp->log = gp->temp != NULL ? cli_beside(path, "log") : NULL;
  char *command = gp->log != NULL ? malloc(strlen(gp->log) + 64) : NULL;
  if (command == NULL) {
    cli_gnuplot_discard(gp);
    return cli_error(err, KIWI_EIO,
                     "--output %s: cannot create a file "
                     "beside it",
                     path);
  }
  sprintf(command, "gnuplot >/dev/null 2>'%s'", gp->log);
  gp->pipe = popen(command, "w");
  free(command);
  if (gp->pipe == NULL) {
    cli_gnuplot_discard(gp);
    return cli_error(err, KIWI_EIO, "cannot start gnuplot");
  }
  fprintf(gp->pipe,
          "set terminal %s size 960,640 noenhanced font 'DejaVu Sans,11'\n"
          "set output '%s'\nset grid\nset key outside right top\n",
          gp->png ? "pngcairo" : "svg", gp->temp);
  return KIWI_OK;
}

/* The first line of gnuplot's log that reports an error (not a warning),
 * into line (capacity bytes); 0 when there is none. */
static int cli_log_error(const char *log, char *line, size_t capacity) {
  FILE *file = fopen(log, "r");
  int found = 0;
  while (file != NULL && !found && fgets(line, (int)capacity, file) != NULL) {
    found = strstr(line, "rror") != NULL || strstr(line, "annot ") != NULL;
  }
  if (file != NULL) {
    fclose(file);
  }
  line[found ? strcspn(line, "\n") : 0] = '\0';
  return found;
}

/* 1 when the file is a whole PNG (ends with its IEND chunk) or SVG (ends
 * with </svg> and white space). */
static int cli_whole(const char *path, int png) {
  static const unsigned char iend[12] = {0,   0,   0,    0,    'I',  'E',
                                         'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  FILE *file = fopen(path, "rb");
  unsigned char tail[64];
  size_t got = 0;
  if (file != NULL && fseek(file, -(long)sizeof tail, SEEK_END) != 0) {
    rewind(file);
  }
  if (file != NULL) {
    got = fread(tail, 1, sizeof tail, file);
    fclose(file);
  }
  if (png) {
    return got >= 12 && memcmp(tail + got - 12, iend, 12) == 0;
  }
  while (got > 0 && (tail[got - 1] == '\n' || tail[got - 1] == ' ' ||
                     tail[got - 1] == '\r' || tail[got - 1] == '\t')) {
    --got;
  }
  return got >= 6 && memcmp(tail + got - 6, "</svg>", 6) == 0;
}

int cli_gnuplot_close(cli_gnuplot *gp, kiwi_error *err) {
  if (gp->pipe == NULL) {
    return KIWI_OK;
  }
  fputs("unset output\n", gp->pipe);
  int raw = pclose(gp->pipe);
  gp->pipe = NULL;
  char line[256];
  int status = KIWI_OK;
  if (raw == -1 || !WIFEXITED(raw) || WEXITSTATUS(raw) != 0) {
    int logged = cli_log_error(gp->log, line, sizeof line);
    status = cli_error(err, CLI_EWRITE,
                       "gnuplot failed on %s (exit status %d)%s%s", gp->target,
                       raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1,
                       logged ? ": " : "", logged ? line : "");
  } else if (cli_log_error(gp->log, line, sizeof line)) {
    status = cli_error(err, CLI_EWRITE, "gnuplot on %s: %s", gp->target, line);
  } else if (!cli_whole(gp->temp, gp->png)) {
    status = cli_error(err, CLI_EWRITE,
                       "gnuplot could not write %s whole (is the disk "
                       "full?); nothing written",
                       gp->target);
  } else if (cli_plot_mode(gp->temp) != 0 ||
             rename(gp->temp, gp->target) != 0) {
    status = cli_error(err, CLI_EWRITE, "cannot write %s: %s", gp->target,
                       strerror(errno));
  } else {
    free(gp->temp);
    gp->temp = NULL; /* it is the target now */
  }
  cli_gnuplot_discard(gp);
  return status;
}

FILE *cli_plot_open(const cli_options *options, int *status, cli_gnuplot *plot,
                    kiwi_error *err) {
  memset(plot, 0, sizeof *plot);
  if (*status != KIWI_OK) {
    return NULL;
  }
  *status = cli_gnuplot_open(plot, options->output_path, err);
  return plot->pipe;
}

void cli_gnuplot_abandon(cli_gnuplot *gp) {
  if (gp->pipe != NULL) {
    pclose(gp->pipe);
    gp->pipe = NULL;
  }
  cli_gnuplot_discard(gp);
}

void cli_plot_wrote(const cli_options *options) {
  if (!options->plot_quiet) {
    fprintf(stderr, "kiwi plot: wrote %s\n", options->output_path);
  }
}
