/*
 * `kiwi live`: a live simulation in step with the wall clock. A reader
 * thread takes commands from standard input and feeds the kiwi_live
 * object; the main thread advances it by --speed times the wall time that
 * passed and prints the outputs --rate times a second. Bad command lines
 * and a closed stdin leave the run going.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <pthread.h>
#include <time.h>

#include "cli.h"

/* Longest command line read, bytes (a u line of 4096 inputs fits). */
#define CLI_LIVE_MAX_LINE (1u << 20)

typedef struct cli_live_run {
  kiwi_live *live;
  size_t m, n;
  double *u;              /* m values: the reader's */
  double *x;              /* n values: the reader's */
  atomic_int quit;        /* set by the reader: end the run */
  atomic_int reader_done; /* the reader has returned */
  atomic_long input_line; /* the line of the last input set */
} cli_live_run;

/* Reports a bad line, its bytes quoted. */
static void cli_live_bad(long number, const char *what, const char *text,
                         size_t length) {
  char quoted[80];
  fprintf(stderr, "kiwi live: stdin line %ld: %s%s%s\n", number, what,
          text != NULL ? " " : "",
          text != NULL ? cli_quote(quoted, sizeof quoted, text, length) : "");
}

/* One command line (NUL-terminated, no NUL inside); messages name it. */
static void cli_live_command(cli_live_run *run, char *line, long number) {
  char *save = NULL;
  char *word = strtok_r(line, " \t\r\n", &save);
  if (word == NULL || word[0] == '#') {
    return;
  }
  int is_input = strcmp(word, "u") == 0;
  if (is_input || strcmp(word, "x") == 0) {
    double *values = is_input ? run->u : run->x;
    size_t want = is_input ? run->m : run->n, count = 0;
    char *value;
    while ((value = strtok_r(NULL, " \t\r\n", &save)) != NULL) {
      if (count == want) {
        fprintf(stderr,
                "kiwi live: stdin line %ld: too many values: want %s and %zu "
                "numbers\n",
                number, word, want);
        return;
      }
      if (cli_number(value, &values[count]) != 0) {
        cli_live_bad(number, "not a finite number:", value, strlen(value));
        return;
      }
      ++count;
    }
    kiwi_error err = KIWI_ERROR_INIT;
    int status = is_input ? kiwi_live_set_input(run->live, values, count, &err)
                          : kiwi_live_set_state(run->live, values, count, &err);
    if (status != KIWI_OK) {
      fprintf(stderr, "kiwi live: stdin line %ld: %s\n", number, err.message);
    } else if (is_input) {
      atomic_store(&run->input_line, number);
    }
    return;
  }
  static const char *const names[4] = {"pause", "resume", "reset", "quit"};
  for (int k = 0; k < 4; ++k) {
    if (strcmp(word, names[k]) == 0) {
      if (strtok_r(NULL, " \t\r\n", &save) != NULL) {
        fprintf(stderr, "kiwi live: stdin line %ld: %s takes no value\n",
                number, word);
      } else if (k == 0) {
        kiwi_live_pause(run->live);
      } else if (k == 1) {
        kiwi_live_resume(run->live);
      } else if (k == 2) {
        kiwi_live_reset(run->live);
      } else {
        atomic_store(&run->quit, 1);
      }
      return;
    }
  }
  char quoted[80];
  fprintf(stderr,
          "kiwi live: stdin line %ld: unknown command %s (want u U1 .. U%zu, "
          "pause, resume, reset or quit)\n",
          number, cli_quote(quoted, sizeof quoted, word, strlen(word)), run->m);
}

static void *cli_live_reader(void *arg) {
  cli_live_run *run = arg;
  char *line = NULL;
  size_t capacity = 0;
  long number = 0, length = 0;
  int has_nul = 0;
  while (!atomic_load(&run->quit) &&
         (length = cli_read_line(stdin, &line, &capacity, CLI_LIVE_MAX_LINE,
                                 &has_nul)) != -1) {
    ++number;
    if (length == -4) {
      fprintf(stderr, "kiwi live: stdin line %ld: longer than %u bytes\n",
              number, CLI_LIVE_MAX_LINE);
    } else if (has_nul) {
      fprintf(stderr, "kiwi live: stdin line %ld: a NUL byte (ignored)\n",
              number);
    } else if (length == -2) {
      fprintf(stderr, "kiwi live: stdin line %ld: out of memory\n", number);
    } else {
      cli_live_command(run, line, number);
    }
  }
  free(line);
  if (!atomic_load(&run->quit)) {
    fputs("kiwi live: standard input closed; running on (--t-end or a "
          "signal ends it)\n",
          stderr);
  }
  atomic_store(&run->reader_done, 1);
  return NULL;
}

static void cli_sleep_until(double when) {
  struct timespec at;
  at.tv_sec = (time_t)floor(when);
  at.tv_nsec = (long)((when - floor(when)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, NULL) != 0) {
  }
}

/* Advances with the wall clock and prints until quit or --t-end. */
static int cli_live_loop(const cli_options *options, cli_live_run *run,
                         double *y, size_t p, kiwi_error *err) {
  double speed = options->has_speed ? options->speed : 1.0;
  double period = 1.0 / (options->has_rate ? options->rate : 10.0);
  double t = 0.0, last = cli_now(), tick = last;
  int status = kiwi_live_read(run->live, &t, NULL, 0, y, p, err);
  if (status == KIWI_OK) {
    cli_signal_row(stdout, t, y, p);
    fflush(stdout);
  }
  while (status == KIWI_OK && !atomic_load(&run->quit) &&
         !(options->has_t_end && t >= options->t_end)) {
    tick += period;
    cli_sleep_until(tick);
    double now = cli_now(), dt = speed * (now - last);
    last = now;
    if (options->has_t_end && !kiwi_live_paused(run->live)) {
      dt = fmin(dt, options->t_end - t); /* land on --t-end exactly */
    }
    status = kiwi_live_advance(run->live, fmax(dt, 0.0), err);
    if (status == KIWI_ENUMERIC) {
      /* the library went back to the last good state and input: say which
       * line it was and go on */
      fprintf(stderr,
              "kiwi live: stdin line %ld: the model cannot integrate this "
              "input (%s); back to the input before it\n",
              atomic_load(&run->input_line), err->message);
      status = KIWI_OK;
    }
    if (status == KIWI_OK) {
      status = kiwi_live_read(run->live, &t, NULL, 0, y, p, err);
    }
    if (status == KIWI_OK) {
      cli_signal_row(stdout, t, y, p);
      if (fflush(stdout) != 0) {
        break; /* the reader of our output has gone */
      }
    }
  }
  return status;
}

static int cli_live_create(const cli_options *options, const kiwi_lti *sys,
                           const kiwi_params *params, kiwi_live **live,
                           kiwi_error *err) {
  kiwi_sim_options sim = KIWI_SIM_OPTIONS_INIT;
  sim.rtol = options->has_rtol ? options->rtol : sim.rtol;
  sim.atol = options->has_atol ? options->atol : sim.atol;
  if (!options->extended) {
    return kiwi_live_create(live, sys, &sim, err);
  }
  kiwi_extended_options ext = KIWI_EXTENDED_OPTIONS_INIT;
  ext.saturation = options->saturation;
  ext.friction = options->friction;
  return kiwi_live_create_extended(live, params, &ext, &sim, err);
}

static int cli_live_run_command(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  kiwi_lti *sys = NULL;
  kiwi_params *params = NULL;
  cli_live_run run;
  memset(&run, 0, sizeof run);
  atomic_init(&run.quit, 0);
  atomic_init(&run.reader_done, 0);
  atomic_init(&run.input_line, 0);
  int status = cli_load_simulated(options, &sys, &params, &err);
  if (status == KIWI_OK) {
    status = cli_live_create(options, sys, params, &run.live, &err);
  }
  double *y = NULL;
  size_t p = 0;
  if (status == KIWI_OK) {
    run.m = kiwi_live_input_count(run.live);
    run.n = kiwi_live_state_count(run.live);
    p = kiwi_live_output_count(run.live);
    y = malloc((p + run.m + run.n + 1) * sizeof(double));
    run.u = y + p;
    run.x = run.u + run.m;
    if (y == NULL) {
      status = cli_error(&err, KIWI_ENOMEM, "cannot allocate outputs");
    }
  }
  pthread_t reader;
  int reading = 0;
  if (status == KIWI_OK) {
    (void)cli_signal_header(stdout, sys, options->extended);
    if (pthread_create(&reader, NULL, cli_live_reader, &run) != 0) {
      status =
          cli_error(&err, KIWI_ENOMEM, "cannot start the stdin reader thread");
    } else {
      reading = 1;
    }
  }
  if (status == KIWI_OK) {
    status = cli_live_loop(options, &run, y, p, &err);
  }
  int exit_status = status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
  if (reading && atomic_load(&run.reader_done)) {
    pthread_join(reader, NULL);
    reading = 0;
  }
  if (reading) {
    /* the reader is blocked on stdin: leave it, and the object it uses, to
     * the process exit */
    pthread_detach(reader);
  } else {
    kiwi_live_free(run.live);
  }
  free(y);
  kiwi_lti_free(sys);
  kiwi_params_free(params);
  return exit_status;
}

/* `kiwi live`: the options. */
static const cli_option cli_live_options[] = {
    CLI_NUMBER("--speed", "S", speed, 1e-6, 1e6, 0,
               "--speed needs a factor from 1e-6 to 1e6, not", 0,
               "simulated seconds per wall-clock second, 1e-6 to 1e6 "
               "(default 1)"),
    /* beyond these the simulated step per output line is below the
     * clock's resolution or far above any sampling of the model */
    CLI_NUMBER("--rate", "HZ", rate, 0.0, 1000.0, 1,
               "--rate needs a rate in Hz, > 0 and <= 1000, not", 0,
               "output lines per wall-clock second (default 10, <= 1000)"),
    CLI_OPT_T_END("T", "end when the simulated time reaches T s (default: "
                       "at quit)"),
    CLI_OPT_RTOL,
    CLI_OPT_ATOL,
    CLI_OPT_EXTENDED,
    CLI_OPT_PARAMS(CLI_OR_NEXT, "the robot's parameter file (default: the "
                                "built-in MOGI Ethon; not '-': standard "
                                "input carries the commands)"),
    CLI_OPT_SYSTEM(0, "any continuous state-space system as JSON"),
    CLI_OPT_FORMAT("csv, the only one"),
};

const cli_command cli_live = {
    .name = "live",
    .summary = "live simulation driven from stdin, in step with the wall clock",
    .intro =
        "Runs the model of FILE (a Kiwi or any layout) (default: the built-in "
        "MOGI Ethon), "
        "or any continuous system given as JSON, from rest with zero "
        "inputs, in step with the wall clock, and prints the outputs as "
        "CSV (a header row t, then the output names) HZ times a second. "
        "Commands on standard input, one a line:\n\n  u U1 U2 U3   the "
        "inputs from now on (one number per input, V)\n  x X1 ... Xn  the "
        "state from now on, at the current time (one number\n              "
        " per state; with --extended the last three are the pose\n         "
        "      x, y in m and phi_z in rad)\n  pause        stop the "
        "simulated clock\n  resume       start it again\n  reset        "
        "back to rest at t = 0 with zero inputs\n  quit         end the "
        "run\n\nA bad line (not a command, a wrong count or a number that "
        "is not finite, a NUL byte, more than 1 MiB) gets a message on "
        "stderr naming its line and the run goes on; so does an input the "
        "model cannot integrate (the run goes back to the state and input "
        "before it), and a closed standard input.",
    .options = cli_live_options,
    .option_count = CLI_LENGTH(cli_live_options),
    .formats = KIWI_FORMAT_CSV,
    .default_format = KIWI_FORMAT_CSV,
    .flags = CLI_STDIN_COMMANDS,
    .run = cli_live_run_command,
    .max_states = CLI_MAX_STATES,
};
