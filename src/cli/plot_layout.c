/*
 * `kiwi plot --kind layout`: the robot seen from above: the body's outline
 * (radius R_r), its axes, and each wheel as the segment of its tread (2 r
 * long, along its driving direction), an arrow for the direction it pushes
 * the body when its motor turns forward, and its rollers' free direction
 * (across the tread for an omni wheel, at gamma for mecanum).
 */
#include <math.h>
#include <stdio.h>

#include "cli.h"

/* One wheel's tread, drive arrow, rollers and number. */
static void cli_layout_wheel(FILE *gp, const kiwi_wheel *w, size_t i,
                             double scale) {
  double c = cos(w->drive), s = sin(w->drive);
  /* the direction the wheel slides freely: no wheel speed for a contact
   * velocity along it, so perpendicular to d + tan(gamma) d_perp, i.e.
   * cos(gamma) d_perp - sin(gamma) d (d_perp = (-s, c)) */
  double fx = -s * cos(w->gamma) - c * sin(w->gamma);
  double fy = c * cos(w->gamma) - s * sin(w->gamma);
  fprintf(gp,
          "set arrow from %.10g,%.10g to %.10g,%.10g nohead lw 6 lc rgb "
          "'#404040'\n",
          w->x - w->r * c, w->y - w->r * s, w->x + w->r * c, w->y + w->r * s);
  fprintf(gp,
          "set arrow from %.10g,%.10g to %.10g,%.10g head filled lw 2 lc "
          "rgb '#0072B2'\n",
          w->x, w->y, w->x + 2.5 * w->r * c, w->y + 2.5 * w->r * s);
  fprintf(gp,
          "set arrow from %.10g,%.10g to %.10g,%.10g nohead lw 1.5 dt 2 lc "
          "rgb '#D55E00'\n",
          w->x - 0.8 * w->r * fx, w->y - 0.8 * w->r * fy,
          w->x + 0.8 * w->r * fx, w->y + 0.8 * w->r * fy);
  double rx = w->x, ry = w->y, d = hypot(rx, ry);
  double lx = d > 0.0 ? rx / d : 1.0, ly = d > 0.0 ? ry / d : 0.0;
  fprintf(gp, "set label '%zu' at %.10g,%.10g center font ',13'\n", i + 1,
          w->x + 0.12 * scale * lx, w->y + 0.12 * scale * ly);
}

int cli_plot_layout(const cli_options *options) {
  kiwi_error err = KIWI_ERROR_INIT;
  if (options->system_path != NULL) {
    return cli_fail(&err, cli_error(&err, KIWI_EARG,
                                    "--kind layout draws a robot: give "
                                    "--params, not --system"));
  }
  kiwi_params *params = NULL;
  int status = cli_load_params(options, &params, &err);
  double H[3 * KIWI_LAYOUT_MAX_WHEELS];
  if (status == KIWI_OK) {
    status = kiwi_layout_jacobian(params, H, sizeof H / sizeof H[0], &err);
  }
  size_t n = kiwi_layout_wheel_count(params);
  kiwi_wheel wheels[KIWI_LAYOUT_MAX_WHEELS];
  double scale = 0.0, body = 0.0;
  for (size_t i = 0; status == KIWI_OK && i < n; ++i) {
    status = kiwi_layout_wheel(params, i, &wheels[i], &err);
    scale = fmax(scale, hypot(wheels[i].x, wheels[i].y) + 3.0 * wheels[i].r);
  }
  if (status == KIWI_OK) {
    (void)kiwi_params_get(params, "R_r", &body, NULL);
    scale = fmax(scale, body) * 1.25;
  }
  kiwi_params_free(params);
  cli_gnuplot plot;
  FILE *gp = cli_plot_open(options, &status, &plot, &err);
  if (status == KIWI_OK) {
    fprintf(gp,
            "set title 'Layout of %s: %zu wheels (blue: drive direction, "
            "orange dashes: rollers)'\nset xlabel 'x in the body frame (m)'\n"
            "set ylabel 'y in the body frame (m)'\nset size ratio -1\n"
            "set xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\nset grid\n"
            "set object 1 circle at 0,0 size %.10g fc rgb '#F0F0F0' "
            "fs solid border lc rgb '#A0A0A0' behind\n"
            "set arrow from 0,0 to %.10g,0 head lw 1 lc rgb '#000000'\n"
            "set arrow from 0,0 to 0,%.10g head lw 1 lc rgb '#000000'\n",
            cli_source(options), n, -scale, scale, -scale, scale, body,
            0.3 * scale, 0.3 * scale);
    for (size_t i = 0; i < n; ++i) {
      cli_layout_wheel(gp, &wheels[i], i, scale);
    }
    fputs("plot 1/0 notitle\n", gp);
    status = cli_gnuplot_close(&plot, &err);
  }
  if (status == KIWI_OK) {
    cli_plot_wrote(options);
  }
  return status == KIWI_OK ? cli_finish() : cli_fail(&err, status);
}
