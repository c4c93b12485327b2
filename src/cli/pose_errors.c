/*
 * The model's path from a run's set-points against the overhead camera's
 * (kiwi validate, kiwi crossval): where the robot ends up and how far it
 * strays along the way, in mm.
 */
#include <math.h>
#include <stdlib.h>

#include "cli.h"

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
    status = kiwi_params_copy(&own, p, err);
  }
  const kiwi_fit_run *run = &runs->runs[r];
  for (size_t k = 0; status == KIWI_OK && k < run->fixed_count; ++k) {
    status =
        kiwi_params_set(own, run->fixed_names[k], run->fixed_values[k], err);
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
