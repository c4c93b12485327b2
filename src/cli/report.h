/*
 * `kiwi report`: the page being written and its sections (one function a
 * section; cmd_report.c puts them in order with the figures).
 */
#ifndef KIWI_CLI_REPORT_H
#define KIWI_CLI_REPORT_H

#include <stdio.h>

#include "cli.h"

/* The sampling time of the sampled models and the law without --ts, s. */
#define CLI_REPORT_TS 0.01

/* The sampling time the page uses: --ts, or CLI_REPORT_TS. */
static inline double cli_report_ts(const cli_options *options) {
  return options->has_ts ? options->ts : CLI_REPORT_TS;
}

/* One robot (or system) of the page: the options that name it. */
typedef struct cli_report_robot {
  cli_options options; /* --params or --system: this robot's */
  kiwi_lti *sys;       /* its system */
  kiwi_params *params; /* its parameters (NULL for a --system) */
} cli_report_robot;

typedef struct cli_report_page {
  const cli_options *options;
  cli_report_robot robot[2]; /* the robot, and the one of --compare */
  size_t robots;             /* 1, or 2 with --compare */
  FILE *out;                 /* the page */
  const char *dir;           /* a private folder for the figures' files */
} cli_report_page;

/* With two robots, an <h3> naming robot k (A or B) and its source. */
void cli_report_robot_heading(const cli_report_page *r, size_t k);

/* The kind of system, its size and its source, and how to read the page. */
void cli_report_summary(const cli_report_page *r);
/* Every parameter the robots' files use: values, unit, description. */
void cli_report_parameters(const cli_report_page *r);
/* The signals with their units, and A, B, C, D. */
void cli_report_model(const cli_report_page *r);
/* Opens the structure section: its properties, poles, zeros, DC gain (the
 * caller adds the pole-zero figure and closes it). */
int cli_report_structure(const cli_report_page *r, kiwi_error *err);
/* Every channel's transfer function and zero-pole-gain form. */
int cli_report_transfer(const cli_report_page *r, kiwi_error *err);
/* The model sampled at --ts by every method (a continuous system only). */
int cli_report_sampled(const cli_report_page *r, kiwi_error *err);

/* The model of each robot against the measured runs of --data. */
int cli_report_validation(const cli_report_page *r, kiwi_error *err);

/* The body-velocity law of --law for each robot, its margins and its
 * closed-loop step. */
int cli_report_law(const cli_report_page *r, kiwi_error *err);

#endif /* KIWI_CLI_REPORT_H */
