/*
 * The model's path from a run's set-points against the overhead camera's
 * (kiwi validate, kiwi crossval), or from a voltage-driven run's voltages
 * against a video's pose log on its own clock (kiwi validate --pose):
 * where the robot ends up and how far it strays along the way, in mm.
 */
#include <math.h>
#include <stdlib.h>

#include "cli.h"

int cli_run_params(const kiwi_params *p, const cli_runs *runs, size_t r,
                   kiwi_params **own, kiwi_error *err) {
  int status = kiwi_params_copy(own, p, err);
  const kiwi_fit_run *run = &runs->runs[r];
  for (size_t k = 0; status == KIWI_OK && k < run->fixed_count; ++k) {
    status =
        kiwi_params_set(*own, run->fixed_names[k], run->fixed_values[k], err);
  }
  return status;
}

int cli_pose_errors(const kiwi_params *p, const cli_runs *runs, size_t r,
                    double pixel, double *final_mm, double *rms_mm,
                    kiwi_error *err) {
  *final_mm = *rms_mm = (double)NAN;
  const kiwi_measurement *m = runs->data[r];
  size_t index = 0, rows = kiwi_measurement_row_count(m);
  if (kiwi_measurement_find(m, "xpos", &index, NULL) != KIWI_OK) {
    return KIWI_OK; /* no camera: no pose errors */
  }
  double *camera = malloc((6 * rows + 1) * sizeof(double));
  if (camera == NULL) {
    return cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  double *path = camera + 3 * rows;
  int status = kiwi_run_camera(m, NULL, pixel, camera, 3 * rows, err);
  kiwi_params *own = NULL; /* the run's own @NAME=VALUE applied */
  if (status == KIWI_OK) {
    status = cli_run_params(p, runs, r, &own, err);
  }
  if (status == KIWI_OK) { /* from where and how the camera saw it start */
    kiwi_run_columns c = cli_columns_for(runs, kiwi_layout_wheel_count(p));
    status = kiwi_run_path(own, m, &c, camera, path, 3 * rows, err);
  }
  if (status == KIWI_OK) {
    double s2 = 0.0;
    for (size_t i = 0; i < rows; ++i) {
      double dx = path[3 * i] - camera[3 * i];
      double dy = path[3 * i + 1] - camera[3 * i + 1];
      s2 += dx * dx + dy * dy;
    }
    size_t last = 3 * (rows - 1);
    *final_mm = 1e3 * hypot(path[last] - camera[last],
                            path[last + 1] - camera[last + 1]);
    *rms_mm = 1e3 * sqrt(s2 / (double)rows);
  }
  kiwi_params_free(own);
  free(camera);
  return status;
}

/* The distances between the model's path and the video's over the rows
 * the video holds, into *final_mm (the last such row) and *rms_mm. */
static void cli_path_distances(const double *path, const double *video,
                               size_t rows, double *final_mm, double *rms_mm) {
  double s2 = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < rows; ++i) {
    if (isnan(video[2 * i])) {
      continue;
    }
    double d =
        hypot(path[3 * i] - video[2 * i], path[3 * i + 1] - video[2 * i + 1]);
    s2 += d * d;
    ++n;
    *final_mm = 1e3 * d;
  }
  *rms_mm = n > 0 ? 1e3 * sqrt(s2 / (double)n) : (double)NAN;
}

int cli_video_errors(const kiwi_params *p, const cli_runs *runs, size_t r,
                     const cli_options *o, const char *video_path,
                     cli_video_result *result, kiwi_error *err) {
  result->final_mm = result->rms_mm = result->offset = (double)NAN;
  result->odometry_rms_mm = (double)NAN;
  const kiwi_measurement *m = runs->data[r];
  size_t rows = kiwi_measurement_row_count(m);
  kiwi_measurement_format f = KIWI_MEASUREMENT_FORMAT_INIT;
  f.time_column = "time_s";
  kiwi_measurement *video = NULL;
  int status = kiwi_measurement_load(&video, video_path, &f, err);
  kiwi_run_columns c = cli_columns_for(runs, kiwi_layout_wheel_count(p));
  kiwi_params *own = NULL;
  if (status == KIWI_OK) {
    status = cli_run_params(p, runs, r, &own, err);
  }
  double odometry_rms = (double)NAN, heading = 0.0;
  if (status == KIWI_OK) { /* the offset (unless given) and the heading,
                              from the run's own odometry */
    double range = o->has_pose_offset  ? 0.005
                   : o->has_max_offset ? o->max_offset
                                       : 10.0;
    status = kiwi_run_clock_offset(
        own, m, &c, video, NULL, o->has_pose_offset ? o->pose_offset : 0.0,
        range, &result->offset, &heading, &odometry_rms, err);
  }
  result->heading = heading;
  result->odometry_rms_mm = 1e3 * odometry_rms;
  double *at = malloc((5 * rows + 1) * sizeof(double));
  if (status == KIWI_OK && at == NULL) {
    status = cli_error(err, KIWI_ENOMEM, "out of memory");
  }
  double *path = at != NULL ? at + 2 * rows : NULL;
  if (status == KIWI_OK) {
    status = kiwi_run_track_resample(video, NULL, result->offset,
                                     kiwi_measurement_time(m), rows, at,
                                     2 * rows, NULL, err);
  }
  if (status == KIWI_OK && isnan(at[0])) {
    status = cli_error(err, KIWI_EARG,
                       "--pose %s: the video does not hold the run's start "
                       "(its t = %g s is the video's %g s)",
                       video_path, kiwi_measurement_time(m)[0],
                       kiwi_measurement_time(m)[0] + result->offset);
  }
  if (status == KIWI_OK) { /* from where the video saw it start, as the
                              odometry found it turned */
    const double pose0[3] = {at[0], at[1], heading};
    status = kiwi_run_path(own, m, &c, pose0, path, 3 * rows, err);
  }
  if (status == KIWI_OK) {
    cli_path_distances(path, at, rows, &result->final_mm, &result->rms_mm);
  }
  free(at);
  kiwi_params_free(own);
  kiwi_measurement_free(video);
  return status;
}
