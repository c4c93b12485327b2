"""The cffi (API mode) build of kiwidrive._kiwi: the declarations of the C
library that the package calls, compiled against the real headers, so the
compiler checks every declaration and lays out every struct.

Where the library is: the environment's KIWIDRIVE_INCLUDE_DIRS and
KIWIDRIVE_LIBRARY_DIRS (os.pathsep-separated; a just-built tree), else
pkg-config's `kiwi` (an installed library). Run as a script, it builds the
extension into the folder given (CMake's in-tree build for ctest).
"""
import os
import shlex
import subprocess
import sys

from cffi import FFI

CDEF = r"""
#define KIWI_ERROR_MESSAGE_SIZE ...
typedef struct kiwi_error { int status; char message[...]; ...; } kiwi_error;
const char *kiwi_status_name(int status);
const char *kiwi_status_text(int status);
const char *kiwi_version_string(void);
typedef enum { KIWI_FEATURE_SLICOT = 1 } kiwi_feature;
int kiwi_build_has(int feature);

typedef struct kiwi_params kiwi_params;
typedef struct kiwi_lti kiwi_lti;
typedef struct kiwi_transfer kiwi_transfer;
typedef struct kiwi_stepper kiwi_stepper;
typedef struct kiwi_controller kiwi_controller;
typedef struct kiwi_live kiwi_live;
typedef struct kiwi_measurement kiwi_measurement;
typedef struct kiwi_sweep kiwi_sweep;

int kiwi_params_create_ethon(kiwi_params **out, kiwi_error *err);
int kiwi_params_load(kiwi_params **out, const char *path, kiwi_error *err);
int kiwi_params_parse(kiwi_params **out, const char *text, size_t length,
                      const char *source, kiwi_error *err);
int kiwi_params_copy(kiwi_params **out, const kiwi_params *src,
                     kiwi_error *err);
void kiwi_params_free(kiwi_params *params);
int kiwi_params_get(const kiwi_params *params, const char *name,
                    double *value, kiwi_error *err);
int kiwi_params_set(kiwi_params *params, const char *name, double value,
                    kiwi_error *err);
size_t kiwi_params_name_count(void);
const char *kiwi_params_name(size_t index);
const char *kiwi_params_unit(size_t index);
const char *kiwi_params_description(size_t index);
int kiwi_params_applies(const kiwi_params *params, size_t index);
size_t kiwi_layout_wheel_count(const kiwi_params *params);

typedef enum { KIWI_LTI_A, KIWI_LTI_B, KIWI_LTI_C, KIWI_LTI_D }
    kiwi_lti_matrix;
typedef enum { KIWI_LTI_STATE, KIWI_LTI_INPUT, KIWI_LTI_OUTPUT }
    kiwi_lti_signal;
int kiwi_model_create(kiwi_lti **out, const kiwi_params *params,
                      kiwi_error *err);
int kiwi_lti_create(kiwi_lti **out, size_t n, size_t m, size_t p, double ts,
                    const double *A, const double *B, const double *C,
                    const double *D, kiwi_error *err);
int kiwi_lti_copy(kiwi_lti **out, const kiwi_lti *src, kiwi_error *err);
void kiwi_lti_free(kiwi_lti *sys);
size_t kiwi_lti_state_count(const kiwi_lti *sys);
size_t kiwi_lti_input_count(const kiwi_lti *sys);
size_t kiwi_lti_output_count(const kiwi_lti *sys);
double kiwi_lti_ts(const kiwi_lti *sys);
const double *kiwi_lti_data(const kiwi_lti *sys, kiwi_lti_matrix which);
const char *kiwi_lti_name(const kiwi_lti *sys, kiwi_lti_signal kind,
                          size_t index);
const char *kiwi_lti_unit(const kiwi_lti *sys, kiwi_lti_signal kind,
                          size_t index);
int kiwi_lti_set_name(kiwi_lti *sys, kiwi_lti_signal kind, size_t index,
                      const char *name, const char *unit, kiwi_error *err);
int kiwi_lti_parse_json(kiwi_lti **out, const char *text, size_t length,
                        const char *source, kiwi_error *err);
int kiwi_lti_write_json(const kiwi_lti *sys, char *text, size_t capacity,
                        size_t *length, kiwi_error *err);

typedef struct { unsigned version; ...; } kiwi_analysis_options;
#define KIWI_ANALYSIS_OPTIONS_VERSION ...
int kiwi_analysis_options_init(kiwi_analysis_options *options,
                               unsigned version);
typedef struct {
  unsigned version; size_t ctrb_rank; size_t obsv_rank; int controllable;
  int observable; int stabilizable; int detectable; ...;
} kiwi_structure;
#define KIWI_STRUCTURE_VERSION ...
int kiwi_lti_structure(const kiwi_lti *sys,
                       const kiwi_analysis_options *options,
                       kiwi_structure *out, kiwi_error *err);
int kiwi_lti_poles(const kiwi_lti *sys, double *poles, size_t capacity,
                   kiwi_error *err);
int kiwi_lti_zeros(const kiwi_lti *sys, const kiwi_analysis_options *options,
                   double *zeros, size_t capacity, size_t *count,
                   size_t *normal_rank, kiwi_error *err);
typedef enum { KIWI_STABLE, KIWI_MARGINAL, KIWI_UNSTABLE } kiwi_stability;
const char *kiwi_stability_name(kiwi_stability stability);
int kiwi_lti_stability(const kiwi_lti *sys,
                       const kiwi_analysis_options *options,
                       kiwi_stability *out, size_t *on_boundary,
                       kiwi_error *err);
int kiwi_lti_dc_gain(const kiwi_lti *sys,
                     const kiwi_analysis_options *options, double *gain,
                     size_t capacity, size_t *infinite, kiwi_error *err);

typedef struct {
  size_t zero_count; size_t pole_count; const double *zeros;
  const double *poles; double gain; ...;
} kiwi_zpk_view;
typedef struct {
  size_t num_degree; size_t den_degree; const double *num; const double *den;
  ...;
} kiwi_tf_view;
int kiwi_transfer_create(kiwi_transfer **out, const kiwi_lti *sys,
                         const kiwi_analysis_options *options,
                         kiwi_error *err);
void kiwi_transfer_free(kiwi_transfer *transfer);
int kiwi_transfer_zpk(const kiwi_transfer *transfer, size_t output,
                      size_t input, kiwi_zpk_view *view, kiwi_error *err);
int kiwi_transfer_tf(const kiwi_transfer *transfer, size_t output,
                     size_t input, kiwi_tf_view *view, kiwi_error *err);

int kiwi_lti_freqresp(const kiwi_lti *sys, const double *w, size_t count,
                      double *re, double *im, size_t capacity,
                      kiwi_error *err);
int kiwi_lti_bode(const kiwi_lti *sys, const double *w, size_t count,
                  double *mag_db, double *phase_deg, size_t capacity,
                  kiwi_error *err);

typedef enum {
  KIWI_C2D_ZOH, KIWI_C2D_FOH, KIWI_C2D_TUSTIN, KIWI_C2D_PREWARP,
  KIWI_C2D_MATCHED, KIWI_C2D_IMPULSE, KIWI_C2D_EULER, KIWI_C2D_BACKWARD
} kiwi_c2d_method;
typedef struct {
  unsigned version; kiwi_c2d_method method; double prewarp; ...;
} kiwi_c2d_options;
#define KIWI_C2D_OPTIONS_VERSION ...
int kiwi_c2d_options_init(kiwi_c2d_options *options, unsigned version);
int kiwi_c2d_method_parse(const char *name, kiwi_c2d_method *method,
                          kiwi_error *err);
int kiwi_lti_c2d(kiwi_lti **out, const kiwi_lti *sys, double ts,
                 const kiwi_c2d_options *options, kiwi_error *err);
int kiwi_lti_d2c(kiwi_lti **out, const kiwi_lti *sys,
                 const kiwi_c2d_options *options, kiwi_error *err);

typedef enum {
  KIWI_INPUT_CONSTANT, KIWI_INPUT_HOLD, KIWI_INPUT_LINEAR, KIWI_INPUT_CALLBACK
} kiwi_input_kind;
typedef struct {
  unsigned version; kiwi_input_kind kind; const double *values;
  const double *times; size_t count; ...;
} kiwi_input;
#define KIWI_INPUT_VERSION ...
int kiwi_input_init(kiwi_input *input, unsigned version);
typedef struct {
  unsigned version; double rtol; double atol; long max_steps; ...;
} kiwi_sim_options;
#define KIWI_SIM_OPTIONS_VERSION ...
int kiwi_sim_options_init(kiwi_sim_options *options, unsigned version);
int kiwi_lti_simulate(const kiwi_lti *sys, const double *x0,
                      const kiwi_input *input, const double *t, size_t count,
                      const kiwi_sim_options *options, double *y,
                      size_t y_capacity, double *x, size_t x_capacity,
                      kiwi_error *err);
int kiwi_lti_step_response(const kiwi_lti *sys, double t_end, double dt,
                           const kiwi_sim_options *options, double *y,
                           size_t capacity, size_t *steps, kiwi_error *err);
int kiwi_lti_impulse_response(const kiwi_lti *sys, double t_end, double dt,
                              const kiwi_sim_options *options, double *y,
                              size_t capacity, size_t *steps,
                              kiwi_error *err);
size_t kiwi_grid_count(double t0, double t_end, double dt);

typedef struct {
  unsigned version; int saturation; int friction; ...;
} kiwi_extended_options;
#define KIWI_EXTENDED_OPTIONS_VERSION ...
int kiwi_extended_options_init(kiwi_extended_options *options,
                               unsigned version);
int kiwi_extended_simulate(const kiwi_params *params,
                           const kiwi_extended_options *ext, const double *x0,
                           const kiwi_input *input, const double *t,
                           size_t count, const kiwi_sim_options *sim,
                           double *y, size_t y_capacity, double *x,
                           size_t x_capacity, kiwi_error *err);

typedef struct { unsigned version; double residual; double rcond; ...; }
    kiwi_riccati_report;
#define KIWI_RICCATI_REPORT_VERSION ...
typedef enum { KIWI_KALMAN_PREDICTOR, KIWI_KALMAN_FILTER } kiwi_kalman_form;
typedef struct {
  unsigned version; const double *G; size_t g; kiwi_kalman_form form; ...;
} kiwi_kalman_options;
#define KIWI_KALMAN_OPTIONS_VERSION ...
int kiwi_lti_lqr(const kiwi_lti *sys, const double *Q, const double *R,
                 const double *N, double *K, size_t k_capacity, double *S,
                 size_t s_capacity, double *poles, size_t poles_capacity,
                 kiwi_riccati_report *report, kiwi_error *err);
int kiwi_lti_kalman(const kiwi_lti *sys, const double *Qn, const double *Rn,
                    const double *Nn, const kiwi_kalman_options *options,
                    double *L, size_t l_capacity, double *P,
                    size_t p_capacity, double *poles, size_t poles_capacity,
                    kiwi_riccati_report *report, kiwi_error *err);
int kiwi_lti_place(const kiwi_lti *sys, const double *poles, size_t count,
                   double *K, size_t k_capacity, double *placed,
                   size_t placed_capacity, kiwi_error *err);
typedef struct {
  unsigned version; double gain_margin; double gain_margin_db; double w_gain;
  double phase_margin; double w_phase; double delay_margin; ...;
} kiwi_margins;
#define KIWI_MARGINS_VERSION ...
int kiwi_lti_margin(const kiwi_lti *sys, size_t input, size_t output,
                    kiwi_margins *out, kiwi_error *err);
int kiwi_lti_norm_h2(const kiwi_lti *sys, double *value, kiwi_error *err);
int kiwi_lti_norm_hinf(const kiwi_lti *sys, double *value, double *w_peak,
                       kiwi_error *err);
int kiwi_lti_series(kiwi_lti **out, const kiwi_lti *first,
                    const kiwi_lti *second, kiwi_error *err);
int kiwi_lti_parallel(kiwi_lti **out, const kiwi_lti *first,
                      const kiwi_lti *second, kiwi_error *err);
int kiwi_lti_append(kiwi_lti **out, const kiwi_lti *first,
                    const kiwi_lti *second, kiwi_error *err);
int kiwi_lti_feedback(kiwi_lti **out, const kiwi_lti *plant,
                      const kiwi_lti *feedback, int sign,
                      const size_t *inputs, size_t r, const size_t *outputs,
                      size_t q, kiwi_error *err);

int kiwi_stepper_create(kiwi_stepper **out, const kiwi_lti *sys,
                        kiwi_error *err);
void kiwi_stepper_free(kiwi_stepper *stepper);
void kiwi_stepper_reset(kiwi_stepper *stepper, const double *x0);
void kiwi_stepper_step(kiwi_stepper *stepper, const double *u, double *y);
void kiwi_stepper_run(kiwi_stepper *stepper, const double *u, double *y,
                      size_t steps);
const double *kiwi_stepper_state(const kiwi_stepper *stepper);
size_t kiwi_stepper_state_count(const kiwi_stepper *stepper);
size_t kiwi_stepper_input_count(const kiwi_stepper *stepper);
size_t kiwi_stepper_output_count(const kiwi_stepper *stepper);

int kiwi_controller_create(kiwi_controller **out, const kiwi_lti *law,
                           size_t references, kiwi_error *err);
void kiwi_controller_free(kiwi_controller *controller);
size_t kiwi_controller_reference_count(const kiwi_controller *c);
size_t kiwi_controller_measurement_count(const kiwi_controller *c);
size_t kiwi_controller_output_count(const kiwi_controller *c);
size_t kiwi_controller_state_count(const kiwi_controller *c);
double kiwi_controller_ts(const kiwi_controller *c);
void kiwi_controller_reset(kiwi_controller *controller, const double *x0);
void kiwi_controller_step(kiwi_controller *controller, const double *r,
                          const double *y, double *u);
int kiwi_controller_set_limits(kiwi_controller *controller,
                               const double *lower, const double *upper,
                               const double *W, kiwi_error *err);
unsigned long kiwi_controller_saturated_count(const kiwi_controller *c);
int kiwi_lti_antiwindup(const kiwi_lti *law, double *W, size_t capacity,
                        double *radius, kiwi_error *err);

int kiwi_live_create(kiwi_live **out, const kiwi_lti *sys,
                     const kiwi_sim_options *sim, kiwi_error *err);
int kiwi_live_create_extended(kiwi_live **out, const kiwi_params *params,
                              const kiwi_extended_options *ext,
                              const kiwi_sim_options *sim, kiwi_error *err);
void kiwi_live_free(kiwi_live *live);
size_t kiwi_live_state_count(const kiwi_live *live);
size_t kiwi_live_input_count(const kiwi_live *live);
size_t kiwi_live_output_count(const kiwi_live *live);
int kiwi_live_set_input(kiwi_live *live, const double *u, size_t m,
                        kiwi_error *err);
int kiwi_live_advance(kiwi_live *live, double dt, kiwi_error *err);
int kiwi_live_read(kiwi_live *live, double *t, double *x, size_t x_capacity,
                   double *y, size_t y_capacity, kiwi_error *err);
void kiwi_live_reset(kiwi_live *live);
typedef struct {
  unsigned version; char delimiter; size_t header_rows; size_t name_row;
  size_t unit_row; const char *time_column; double time_scale;
  int drop_repeated_times; ...;
} kiwi_measurement_format;
#define KIWI_MEASUREMENT_FORMAT_VERSION ...
int kiwi_measurement_format_init(kiwi_measurement_format *format,
                                 unsigned version);
int kiwi_measurement_load(kiwi_measurement **out, const char *path,
                          const kiwi_measurement_format *format,
                          kiwi_error *err);
int kiwi_measurement_create(kiwi_measurement **out, size_t rows,
                            size_t columns, const double *t,
                            const double *values, const char *const *names,
                            const char *const *units, kiwi_error *err);
void kiwi_measurement_free(kiwi_measurement *m);
size_t kiwi_measurement_row_count(const kiwi_measurement *m);
size_t kiwi_measurement_column_count(const kiwi_measurement *m);
const double *kiwi_measurement_time(const kiwi_measurement *m);
const double *kiwi_measurement_values(const kiwi_measurement *m, size_t k);
const char *kiwi_measurement_name(const kiwi_measurement *m, size_t k);
const char *kiwi_measurement_unit(const kiwi_measurement *m, size_t k);
typedef struct {
  unsigned version; size_t half_width; double k; double min_deviation; ...;
} kiwi_hampel_options;
#define KIWI_HAMPEL_OPTIONS_VERSION ...
int kiwi_hampel_options_init(kiwi_hampel_options *options, unsigned version);
int kiwi_measurement_hampel(kiwi_measurement **out, const kiwi_measurement *m,
                            const char *const *columns, size_t count,
                            const kiwi_hampel_options *options,
                            size_t *replaced, kiwi_error *err);

#define KIWI_RUN_MAX_MOTORS ...
typedef struct {
  unsigned version; double speed_quantum; double current_quantum;
  double speed_sign; size_t motors; ...;
} kiwi_run_columns;
#define KIWI_RUN_COLUMNS_VERSION ...
int kiwi_run_columns_init(kiwi_run_columns *columns, unsigned version);
typedef struct {
  unsigned version; double pooled[2]; size_t motors; double motor_rms[16];
  double motor_relative[16]; double motor_floor_removed[16];
  double motor_fit[16]; ...;
} kiwi_run_fit;
#define KIWI_RUN_FIT_VERSION ...
int kiwi_run_simulate(const kiwi_params *params, const kiwi_measurement *run,
                      const kiwi_run_columns *columns, double *speed,
                      size_t speed_capacity, double *current,
                      size_t current_capacity, kiwi_error *err);
int kiwi_run_compare(const kiwi_measurement *run,
                     const kiwi_run_columns *columns, const double *speed,
                     const double *current, kiwi_run_fit *fit,
                     kiwi_error *err);

typedef struct {
  const kiwi_measurement *data; size_t fixed_count;
  const char *const *fixed_names; const double *fixed_values;
  const char *group; ...;
} kiwi_fit_run;
typedef struct {
  unsigned version; size_t starts; size_t max_evaluations; double tolerance;
  double current_weight; const kiwi_run_columns *columns; size_t threads;
  double pose_weight; double pixel; ...;
} kiwi_fit_options;
#define KIWI_FIT_OPTIONS_VERSION ...
int kiwi_fit_options_init(kiwi_fit_options *options, unsigned version);
#define KIWI_FIT_MAX_FREE ...
typedef struct {
  unsigned version; double cost; double start_cost; size_t iterations;
  size_t evaluations; size_t best_start; int info; double value[16];
  double stderr_[16]; double correlation[256]; int identifiable[16];
  size_t rank; ...;
} kiwi_fit_report;
#define KIWI_FIT_REPORT_VERSION ...
int kiwi_fit(kiwi_params **fitted, const kiwi_params *start,
             const kiwi_fit_run *runs, size_t run_count,
             const char *const *free_names, size_t free_count,
             const kiwi_fit_options *options, kiwi_fit_report *report,
             kiwi_error *err);

typedef struct {
  unsigned version; int method; size_t block_rows; size_t order; ...;
} kiwi_subspace_options;
#define KIWI_SUBSPACE_OPTIONS_VERSION ...
int kiwi_subspace_options_init(kiwi_subspace_options *options,
                               unsigned version);
typedef struct {
  unsigned version; size_t order; size_t suggested_order; size_t block_rows;
  size_t samples; ...;
} kiwi_subspace_report;
#define KIWI_SUBSPACE_REPORT_VERSION ...
int kiwi_run_identify(kiwi_lti **model, const kiwi_measurement *const *runs,
                      size_t count, const kiwi_run_columns *columns,
                      double ts, const kiwi_subspace_options *options,
                      kiwi_subspace_report *reports, kiwi_error *err);
int kiwi_run_simulate_system(const kiwi_lti *sys, const kiwi_measurement *run,
                             const kiwi_run_columns *columns, double *speed,
                             size_t capacity, kiwi_error *err);

int kiwi_sweep_parse(kiwi_sweep **out, const char *text, size_t length,
                     const char *origin, kiwi_error *err);
int kiwi_sweep_load(kiwi_sweep **out, const char *path, kiwi_error *err);
void kiwi_sweep_free(kiwi_sweep *sweep);
uint64_t kiwi_sweep_sample_count(const kiwi_sweep *sweep);
size_t kiwi_sweep_column_count(const kiwi_sweep *sweep);
const char *kiwi_sweep_column_name(const kiwi_sweep *sweep, size_t k);
size_t kiwi_sweep_varied_count(const kiwi_sweep *sweep);
int kiwi_sweep_sample(const kiwi_sweep *sweep, uint64_t sample,
                      double *values, size_t capacity, int *sample_status,
                      kiwi_error *err);
typedef struct {
  unsigned version; size_t threads; uint64_t first; uint64_t count;
  size_t chunk; ...;
} kiwi_sweep_options;
#define KIWI_SWEEP_OPTIONS_VERSION ...
int kiwi_sweep_options_init(kiwi_sweep_options *options, unsigned version);
typedef int (*kiwi_sweep_row_fn)(uint64_t sample, int sample_status,
                                 const double *values, size_t count,
                                 void *user);
int kiwi_sweep_run(const kiwi_sweep *sweep, const kiwi_sweep_options *options,
                   kiwi_sweep_row_fn on_row, void *user, kiwi_error *err);
extern "Python" int kiwidrive_sweep_row(uint64_t, int, const double *, size_t,
                                        void *);
"""


def _pkg_config(*args):
    try:
        out = subprocess.run(["pkg-config", *args, "kiwi"], check=True,
                             capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as why:
        raise RuntimeError(
            "kiwidrive: libkiwidrive not found: install it (cmake --install) "
            "so that pkg-config finds 'kiwi', or set KIWIDRIVE_INCLUDE_DIRS "
            "and KIWIDRIVE_LIBRARY_DIRS") from why
    return shlex.split(out)


def _where():
    include = os.environ.get("KIWIDRIVE_INCLUDE_DIRS")
    library = os.environ.get("KIWIDRIVE_LIBRARY_DIRS")
    if include and library:
        return include.split(os.pathsep), library.split(os.pathsep)
    includes = [f[2:] for f in _pkg_config("--cflags-only-I") if
                f.startswith("-I")]
    libraries = [f[2:] for f in _pkg_config("--libs-only-L") if
                 f.startswith("-L")]
    return includes, libraries


def builder():
    """The FFI builder of kiwidrive._kiwi."""
    include_dirs, library_dirs = _where()
    ffi = FFI()
    ffi.cdef(CDEF)
    ffi.set_source("kiwidrive._kiwi", "#include <kiwi.h>\n",
                   libraries=["kiwidrive"], include_dirs=include_dirs,
                   library_dirs=library_dirs,
                   runtime_library_dirs=library_dirs)
    return ffi


ffibuilder = builder() if __name__ != "__main__" else None

if __name__ == "__main__":
    builder().compile(tmpdir=sys.argv[1] if len(sys.argv) > 1 else ".",
                      verbose=False)
