/*
 * kiwi: the command-line face of libkiwidrive. `kiwi COMMAND [OPTIONS]`.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "kiwi.h"

const cli_command *const cli_commands[] = {
    &cli_model,   &cli_params,   &cli_analyze, &cli_tf,       &cli_zpk,
    &cli_bode,    &cli_nyquist,  &cli_c2d,     &cli_d2c,      &cli_step,
    &cli_impulse, &cli_sim,      &cli_live,    &cli_plot,     &cli_lqr,
    &cli_kalman,  &cli_place,    &cli_margin,  &cli_norm,     &cli_feedback,
    &cli_loop,    &cli_body_law, &cli_fit,     &cli_validate, &cli_crossval,
    &cli_timing,  &cli_slip,     &cli_ident,   &cli_sweep,    &cli_export,
    &cli_codegen, &cli_report};
const size_t cli_command_count = sizeof cli_commands / sizeof cli_commands[0];

static void cli_help(FILE *out) {
  fprintf(out,
          "Usage: kiwi COMMAND [OPTIONS]\n"
          "\n"
          "Models the drivetrain of omnidirectional robots: the three-omni-"
          "wheel\nKiwi drive of Raj & Czmerk, and any layout of 3 to 8 omni "
          "or mecanum\nwheels (libkiwidrive %s).\n"
          "\n"
          "Commands:\n",
          kiwi_version_string());
  for (size_t k = 0; k < cli_command_count; ++k) {
    fprintf(out, "  %-8s %s\n", cli_commands[k]->name,
            cli_commands[k]->summary);
  }
  fputs(
      "\n"
      "Every command takes --params FILE (default: the built-in MOGI Ethon);\n"
      "all but params and body-law take --system FILE.json (any state-space\n"
      "system) in its place; '-' reads either from standard input.\n"
      "'kiwi COMMAND --help' explains a command; 'kiwi --version' prints\n"
      "the version.\n"
      "\n"
      "Limits: systems of up to 4096 states, inputs and outputs; the commands\n"
      "that reduce A densely (all but model and params) up to 1000 states\n"
      "(about 10 s); parameter files up to 1 MiB, --system JSON up to 64 MiB\n"
      "(4096 entries an array), --input tables up to 1e7 rows of 1 MiB.\n"
      "Inputs must be regular files or '-'.\n"
      "Exit status: 0 success, 1 numerical failure or an output that could\n"
      "not be written, 2 bad input or usage.\n",
      out);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    cli_help(stderr);
    return KIWI_EXIT_USAGE;
  }
  const char *name = argv[1];
  if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 ||
      strcmp(name, "help") == 0) {
    cli_help(stdout);
    return cli_finish();
  }
  if (strcmp(name, "--version") == 0) {
    printf("kiwi (libkiwidrive) %s\n", kiwi_version_string());
    if (kiwi_build_has(KIWI_FEATURE_SLICOT)) {
      puts("with SLICOT (GPL-2+: this build is covered by the GPL)");
    } else {
      puts("without SLICOT (-DKIWI_SLICOT=OFF): zeros, tf, zpk, matched c2d,\n"
           "LQR, Kalman, LQI, LQG, place, norms, margins and black-box\n"
           "identification say they are not available");
    }
    return cli_finish();
  }
  for (size_t k = 0; k < cli_command_count; ++k) {
    const cli_command *command = cli_commands[k];
    if (strcmp(name, command->name) == 0) {
      cli_options options;
      int status = cli_parse(command, argc - 1, argv + 1, &options);
      if (status >= 0) {
        return options.help ? cli_finish() : status;
      }
      return command->run(&options);
    }
  }
  fprintf(stderr, "kiwi: unknown command '%s'\nTry 'kiwi --help'.\n", name);
  return KIWI_EXIT_USAGE;
}
