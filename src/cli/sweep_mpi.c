/*
 * `kiwi sweep` across MPI ranks (built with -DKIWI_MPI=ON): rank 0 hands
 * out blocks of samples as the workers ask (dynamic, so a slow block holds
 * up no rank), receives their rows as text and writes them in sample
 * order, flushing the file to disk after each block; a worker computes a
 * block with kiwi_sweep_run on its threads. A sample's row depends on
 * (seed, sample) alone, so the file is the same for any number of ranks.
 * A rank that dies ends the job (MPI's default error handler); the file
 * holds every block written before, and --resume goes on from there.
 */
#define _POSIX_C_SOURCE 200809L

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

enum { CLI_TAG_RESULT = 1, CLI_TAG_TEXT = 2, CLI_TAG_BLOCK = 3 };

void cli_sweep_mpi_begin(int *rank, int *ranks) {
  MPI_Init(NULL, NULL);
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, ranks);
}

void cli_sweep_mpi_end(void) { MPI_Finalize(); }

static int cli_sweep_text_row(uint64_t sample, int status, const double *values,
                              size_t count, void *user) {
  cli_sweep_format(user, sample, status, values, count);
  return 0;
}

/* A worker: ask, compute, send, until told to stop. */
static int cli_sweep_worker(const kiwi_sweep *s, const kiwi_sweep_options *so) {
  uint64_t header[4] = {0, 0, 0, KIWI_OK}; /* begin, count, bytes, status */
  char *text = NULL;
  for (;;) {
    MPI_Send(header, 4, MPI_UINT64_T, 0, CLI_TAG_RESULT, MPI_COMM_WORLD);
    if (header[2] > 0) {
      MPI_Send(text, (int)header[2], MPI_CHAR, 0, CLI_TAG_TEXT, MPI_COMM_WORLD);
    }
    free(text);
    text = NULL;
    uint64_t block[2];
    MPI_Recv(block, 2, MPI_UINT64_T, 0, CLI_TAG_BLOCK, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (block[1] == 0) {
      return KIWI_OK;
    }
    size_t length = 0;
    FILE *mem = open_memstream(&text, &length);
    kiwi_sweep_options o = *so;
    o.first = block[0];
    o.count = block[1];
    int status = mem != NULL
                     ? kiwi_sweep_run(s, &o, cli_sweep_text_row, mem, NULL)
                     : KIWI_ENOMEM;
    if (mem != NULL && fclose(mem) != 0 && status == KIWI_OK) {
      status = KIWI_ENOMEM;
    }
    if (length > (size_t)0x7fffffff) {
      status = KIWI_ENOMEM; /* one message holds at most 2 GiB */
    }
    header[0] = block[0];
    header[1] = block[1];
    header[2] = status == KIWI_OK ? length : 0;
    header[3] = (uint64_t)(int64_t)status;
  }
}

/* A block received out of order, waiting for its turn. */
typedef struct cli_pending {
  uint64_t begin, count;
  char *text;
  size_t length;
} cli_pending;

/* Rank 0: hand out the blocks and write the rows in order. */
/* Writes every held block whose turn has come (it begins at *written),
 * in order, checkpointing each (fsync of fd when given); a written block
 * leaves pending, the last one taking its place. */
static int cli_sweep_write_ready(cli_pending *pending, size_t *held,
                                 uint64_t *written, uint64_t first,
                                 uint64_t total, double started, FILE *out,
                                 int fd, int progress, int status,
                                 kiwi_error *err) {
  for (int found = 1; found && status == KIWI_OK;) {
    found = 0;
    for (size_t r = 0; r < *held; ++r) {
      cli_pending *p = &pending[r];
      if (p->begin == *written) {
        if (fwrite(p->text, 1, p->length, out) != p->length ||
            fflush(out) != 0 || (fd >= 0 && fsync(fd) != 0)) {
          status = cli_error(err, CLI_EWRITE, "the sweep's file: write failed");
        }
        *written += p->count;
        free(p->text);
        *p = pending[--*held]; /* the last one takes its place */
        found = 1;
        if (progress) {
          cli_sweep_progress(*written, first, total, started);
        }
      }
    }
  }
  return status;
}

static int cli_sweep_coordinator(uint64_t first, uint64_t total, int ranks,
                                 size_t chunk, FILE *out, int fd, int progress,
                                 kiwi_error *err) {
  uint64_t workers = (uint64_t)ranks - 1, remaining = total - first;
  uint64_t block = remaining / (16 * workers);
  block = block < 1 ? 1 : block > chunk ? chunk : block;
  /* blocks that came before their turn; a worker may have several
   * waiting while another computes the block before them */
  size_t held = 0, room = (size_t)ranks;
  cli_pending *pending = calloc(room, sizeof *pending);
  if (pending == NULL) {
    MPI_Abort(MPI_COMM_WORLD, KIWI_EXIT_NUMERIC);
  }
  uint64_t next = first, written = first;
  int active = ranks - 1, status = KIWI_OK;
  double started = cli_now();
  while (active > 0) {
    uint64_t header[4];
    MPI_Status st;
    MPI_Recv(header, 4, MPI_UINT64_T, MPI_ANY_SOURCE, CLI_TAG_RESULT,
             MPI_COMM_WORLD, &st);
    int source = st.MPI_SOURCE, own = (int)(int64_t)header[3];
    char *text = NULL;
    if (header[2] > 0) {
      text = malloc(header[2]);
      if (text == NULL) {
        MPI_Abort(MPI_COMM_WORLD, KIWI_EXIT_NUMERIC);
      }
      MPI_Recv(text, (int)header[2], MPI_CHAR, source, CLI_TAG_TEXT,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    if (own != KIWI_OK && status == KIWI_OK) {
      status = cli_error(err, own, "rank %d: samples %llu to %llu: %s", source,
                         (unsigned long long)header[0],
                         (unsigned long long)(header[0] + header[1]),
                         kiwi_status_text(own));
      next = total; /* hand out no more */
    }
    if (header[1] > 0 && own == KIWI_OK) {
      if (held == room) {
        room *= 2;
        cli_pending *grown = realloc(pending, room * sizeof *pending);
        if (grown == NULL) {
          MPI_Abort(MPI_COMM_WORLD, KIWI_EXIT_NUMERIC);
        }
        pending = grown;
      }
      pending[held++] =
          (cli_pending){header[0], header[1], text, (size_t)header[2]};
      text = NULL;
    }
    free(text);
    /* write every block whose turn has come, then checkpoint */
    status = cli_sweep_write_ready(pending, &held, &written, first, total,
                                   started, out, fd, progress, status, err);
    uint64_t give[2] = {next, 0};
    if (next < total && status == KIWI_OK) {
      give[1] = total - next < block ? total - next : block;
      next += give[1];
    } else {
      --active;
    }
    MPI_Send(give, 2, MPI_UINT64_T, source, CLI_TAG_BLOCK, MPI_COMM_WORLD);
  }
  for (size_t r = 0; r < held; ++r) {
    free(pending[r].text);
  }
  free(pending);
  if (status == KIWI_OK && written != total) {
    status = cli_error(err, KIWI_ENUMERIC,
                       "the ranks returned samples up to %llu of %llu",
                       (unsigned long long)written, (unsigned long long)total);
  }
  return status;
}

int cli_sweep_mpi(const kiwi_sweep *s, const kiwi_sweep_options *so, int status,
                  uint64_t *first, FILE *out, int fd, int progress,
                  kiwi_error *err) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  /* rank 0's setup (its resume point, or its failure) to every rank */
  int64_t setup[2] = {status, (int64_t)*first};
  MPI_Bcast(setup, 2, MPI_INT64_T, 0, MPI_COMM_WORLD);
  if (setup[0] != KIWI_OK) {
    return (int)setup[0];
  }
  *first = (uint64_t)setup[1];
  if (rank != 0) {
    if (s == NULL) { /* this rank could not read the specification */
      MPI_Abort(MPI_COMM_WORLD, KIWI_EXIT_USAGE);
    }
    return cli_sweep_worker(s, so);
  }
  return cli_sweep_coordinator(*first, kiwi_sweep_sample_count(s), ranks,
                               so->chunk, out, fd, progress, err);
}
