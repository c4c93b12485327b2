/*
 * `kiwi sweep SPEC.json`: a parameter sweep or Monte Carlo study
 * (kiwi/sweep.h) on all cores, one CSV row per sample in sample order,
 * checkpointed so that --resume finishes a killed run with the same file.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

typedef struct cli_sweep_out {
  FILE *file;
  int fd; /* for fsync; -1 for standard output */
  uint64_t total, first, chunk;
  double started; /* s, monotonic */
  int progress;   /* stderr is a terminal */
  int write_failed;
} cli_sweep_out;

static int cli_sweep_row(uint64_t sample, int status, const double *values,
                         size_t count, void *user) {
  cli_sweep_out *o = user;
  cli_sweep_format(o->file, sample, status, values, count);
  uint64_t done = sample + 1;
  if ((done - o->first) % o->chunk == 0 || done == o->total) {
    /* a checkpoint: what is written survives a kill from here on */
    if (fflush(o->file) != 0 || (o->fd >= 0 && fsync(o->fd) != 0)) {
      o->write_failed = 1;
      return 1;
    }
    if (o->progress) {
      cli_sweep_progress(done, o->first, o->total, o->started);
    }
  }
  return ferror(o->file) ? (o->write_failed = 1) : 0;
}

#ifndef KIWI_MPI /* one process: rank 0 of 1 */
void cli_sweep_mpi_begin(int *rank, int *ranks) {
  *rank = 0;
  *ranks = 1;
}

void cli_sweep_mpi_end(void) {}
#endif

/* The writer's part (the only process, or MPI rank 0): the file opened,
 * locked and, with --resume, checked (sweep_file.c), the header written;
 * *first the first sample to compute. Standard output without --out. */
static int cli_sweep_open(const cli_options *options, const kiwi_sweep *s,
                          cli_sweep_out *o, uint64_t *first, kiwi_error *err) {
  if (options->out_path == NULL) {
    *first = 0;
    cli_sweep_header(o->file, s);
    return KIWI_OK;
  }
  return cli_sweep_open_out(options->out_path, options->resume, s, &o->file,
                            &o->fd, first, err);
}

static int cli_sweep_run(const cli_options *options) {
  if (options->resume && options->out_path == NULL) {
    fputs("kiwi sweep: --resume needs --out FILE.csv\n", stderr);
    return KIWI_EXIT_USAGE;
  }
  int rank = 0, ranks = 1;
  cli_sweep_mpi_begin(&rank, &ranks);
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_sweep *s = NULL;
  int status = kiwi_sweep_load(&s, options->spec_path, &err);
  cli_sweep_out o = {stdout, -1, 0, 0, 0, cli_now(), 0, 0};
  uint64_t first = 0;
  if (status == KIWI_OK && rank == 0) {
    status = cli_sweep_open(options, s, &o, &first, &err);
  }
  kiwi_sweep_options so = KIWI_SWEEP_OPTIONS_INIT;
  /* under MPI a rank is a worker of one thread unless --threads */
  so.threads = options->has_threads ? options->threads : ranks > 1 ? 1 : 0;
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  size_t threads = so.threads > 0 ? so.threads : cores > 0 ? (size_t)cores : 1;
  if (threads > 1 && !kiwi_blas_thread_safe()) {
    if (rank == 0) {
      fprintf(stderr,
              "kiwi sweep: the BLAS loaded (%s) is not safe to call from "
              "several threads: computing on one (a threaded OpenBLAS or the "
              "reference BLAS run on all cores; MPI ranks are processes)\n",
              kiwi_blas_name());
    }
    threads = 1;
  }
  so.chunk = 256 * threads;
  o.total = s != NULL ? kiwi_sweep_sample_count(s) : 0;
  o.chunk = so.chunk;
  o.progress = rank == 0 && isatty(STDERR_FILENO);
#ifdef KIWI_MPI
  if (ranks > 1) {
    status =
        cli_sweep_mpi(s, &so, status, &first, o.file, o.fd, o.progress, &err);
  } else
#endif
      if (status == KIWI_OK && first < o.total) {
    so.first = first;
    o.first = first;
    status = kiwi_sweep_run(s, &so, cli_sweep_row, &o, &err);
  } else if (status == KIWI_OK && fflush(o.file) != 0) {
    o.write_failed = 1;
  }
  if (o.progress) {
    fputc('\n', stderr);
  }
  if (rank == 0 && (o.write_failed || (status == KIWI_OK && ferror(o.file)))) {
    status =
        cli_error(&err, CLI_EWRITE, "%s: write failed",
                  options->out_path ? options->out_path : "standard output");
  }
  if (o.file != NULL && o.file != stdout && fclose(o.file) != 0 &&
      status == KIWI_OK) {
    status = cli_error(&err, CLI_EWRITE, "%s: write failed", options->out_path);
  }
  kiwi_sweep_free(s);
  cli_sweep_mpi_end();
  if (rank != 0) { /* rank 0 says what went wrong */
    return status == KIWI_OK ? KIWI_EXIT_OK : KIWI_EXIT_NUMERIC;
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}

/* `kiwi sweep`: the options. */
static const cli_option cli_sweep_options[] = {
    CLI_TEXT("--out", "FILE.csv", out_path, "empty file name for", 0,
             "the CSV written (default: standard output)"),
    CLI_OPT_THREADS("threads (default: every core; the file is the same "
                    "for any number)"),
    CLI_FLAG("--resume", resume, 0,
             "keep the complete rows of FILE.csv and compute the rest"),
    CLI_OPT_FORMAT("text, the only one (the CSV file)"),
};

const cli_command cli_sweep = {
    .name = "sweep",
    .summary =
        "parameter sweeps and Monte Carlo studies on all cores (SPEC.json)",
    .positional = "SPEC.json",
    .intro =
        "Runs the sweep of SPEC.json (docs/sweeps.md): its samples' "
        "parameters drawn around a parameter file (uniform, normal, "
        "normal_rel, grid) and their metrics (poles, dc_gain, step). "
        "Writes one CSV row per sample, in sample order: sample,status, "
        "the varied parameters (SI), then the metric columns; status is ok "
        "or the name of what failed (KIWI_EPARAM: a draw outside a "
        "parameter's bounds), and an empty field has no value. Every "
        "sample's random numbers come from (seed, sample) alone.\n\nThe "
        "file is flushed to disk after every chunk of samples; --resume "
        "keeps the complete rows of FILE.csv and computes the rest, so "
        "that a run killed at any moment ends with the file an "
        "uninterrupted run writes. It resumes only this sweep's file: "
        "every kept row must have its shape and the parameters this sweep "
        "draws for that sample, and the last complete one is computed "
        "again. A run holds a lock on FILE.csv: a second run on it is "
        "refused. A pipe or /dev/null is written but not synced or "
        "resumed. A progress line goes to standard error when it is a "
        "terminal.",
    .exit_note = "(1 also for a write failure)",
    .options = cli_sweep_options,
    .option_count = CLI_LENGTH(cli_sweep_options),
    .formats = KIWI_FORMAT_TEXT,
    .default_format = KIWI_FORMAT_TEXT,
    .run = cli_sweep_run,
};
