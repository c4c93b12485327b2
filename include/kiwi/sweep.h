/**
 * @file
 * libkiwidrive: parameter sweeps and Monte Carlo studies. A sweep (from a
 * JSON specification, docs/sweeps.md) is a set of samples: parameter sets
 * drawn around a robot's parameter file (uniform, normal, relative normal
 * draws and full-factorial grids) and the metrics of each (poles, DC gain,
 * step response, and the caller's own). Every sample's random numbers are
 * a pure function of (seed, sample index), from a counter-based generator
 * (Philox4x32-10): a sample gives the same row whichever thread or process
 * computes it, so a sweep split any way is the same sweep.
 *
 * Thread safety: a kiwi_sweep is read-only after it is built (parse, then
 * kiwi_sweep_add_metric): kiwi_sweep_sample and kiwi_sweep_run may be
 * called on it from many threads at once. kiwi_sweep_run calls a caller's
 * metric from its worker threads at the same time for different samples.
 */
#ifndef KIWI_SWEEP_H
#define KIWI_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "kiwi/export.h"
#include "kiwi/lti.h"
#include "kiwi/params.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** A parameter sweep or Monte Carlo study (opaque; kiwi_sweep_load /
 * kiwi_sweep_free). */
typedef struct kiwi_sweep kiwi_sweep;

/** Limits of a specification: parameters varied, grid points in all, and
 * samples in all (grid points x random draws). */
#define KIWI_SWEEP_MAX_VARY 64u
/** Most points a grid parameter of a sweep may have. */
#define KIWI_SWEEP_MAX_GRID 1000000u
/** Most samples a sweep may have. */
#define KIWI_SWEEP_MAX_SAMPLES 1000000000u
/** Most threads a sweep runs on; more asked are this many. */
#define KIWI_SWEEP_MAX_THREADS 1024

/**
 * A sweep from the JSON text of a specification (length bytes; origin
 * names it in messages, e.g. the file name):
 *   {"params": "params/robotino.csv", "samples": 10000, "seed": 1,
 *    "vary": {"R_1": {"normal_rel": 0.05}, "kt_1": {"uniform": [a, b]},
 *             "n_2": {"grid": [0.0625, 0.03125]}},
 *    "metrics": ["poles", "dc_gain", "step"]}
 * "params" is read relative to the current directory (absent: the built-in
 * Ethon); values are SI, as kiwi_params_get gives them; "normal" takes
 * [mean, deviation], "normal_rel" a deviation relative to the file's value.
 * Every problem is KIWI_EPARSE or KIWI_EPARAM with "ORIGIN:LINE: KEY:
 * what". Free with kiwi_sweep_free.
 * @param[out] out receives the new handle, or NULL on failure
 * @param text the text (need not be NUL-terminated)
 * @param length bytes of text
 * @param origin the name shown in messages (a file name; NULL: "<text>")
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_sweep_parse(kiwi_sweep **out, const char *text,
                                 size_t length, const char *origin,
                                 kiwi_error *err);

/**
 * The same from a file (at most 1 MiB).
 * @param[out] out receives the new handle, or NULL on failure
 * @param path the file to read
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_sweep_load(kiwi_sweep **out, const char *path,
                                kiwi_error *err);

/**
 * Releases a sweep. NULL is a no-op.
 * @param sweep the sweep (NULL: nothing)
 */
KIWI_EXPORT void kiwi_sweep_free(kiwi_sweep *sweep);

/**
 * A metric of the caller's: `count` values per sample into values, from
 * the sample's parameters and its model (kiwi_model_create of them);
 * returns KIWI_OK or a status, which becomes the sample's status. Called
 * from several threads at once for different samples.
 */
typedef int (*kiwi_sweep_metric_fn)(const kiwi_params *params,
                                    const kiwi_lti *model, uint64_t sample,
                                    double *values, size_t count, void *user);

/** Adds a metric with `count` (1 to 64) columns named names[k] (each 1 to
 * 63 characters of [A-Za-z0-9_.]) after the specification's metrics.
 * @param sweep the sweep
 * @param names the metric's column names
 * @param count how many columns it gives
 * @param metric computes the columns for one sample
 * @param user passed to metric unchanged
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_sweep_add_metric(kiwi_sweep *sweep,
                                      const char *const *names, size_t count,
                                      kiwi_sweep_metric_fn metric, void *user,
                                      kiwi_error *err);

/**
 * Samples in all: the grid points times "samples".
 * @param sweep the sweep
 * @return the number of samples; 0 for NULL
 */
KIWI_EXPORT uint64_t kiwi_sweep_sample_count(const kiwi_sweep *sweep);

/** Values of a row: the varied parameters in the specification's order,
 * then the metrics' columns.
 * @param sweep the sweep
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_sweep_column_count(const kiwi_sweep *sweep);

/** Column k's name (the parameter's, or the metric column's, e.g.
 * "step_rise"); NULL when k is out of range.
 * @param sweep the sweep
 * @param k the column (0-based)
 * @return the name, owned by the sweep; NULL for NULL or k out of range
 */
KIWI_EXPORT const char *kiwi_sweep_column_name(const kiwi_sweep *sweep,
                                               size_t k);

/** The unit of a column of a sweep's table by its name: a parameter's
 * (kiwi_params_unit, "m", "1", ...) or a built-in metric column's
 * ("1/s" for pole_slowest, "rad/s/V" for dc_gain, "%" for
 * step_overshoot, ...; docs/sweeps.md); NULL for a name it does not know
 * (a caller's own metric).
 * @param column the column's name, as in a sweep's CSV header
 * @return a static string, or NULL
 */
KIWI_EXPORT const char *kiwi_sweep_column_unit(const char *column);

/**
 * How many leading columns are varied parameters.
 * @param sweep the sweep
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_sweep_varied_count(const kiwi_sweep *sweep);

/**
 * The varied parameters alone of sample `sample` (< kiwi_sweep_sample_count)
 * into values (capacity doubles, >= kiwi_sweep_varied_count), SI: the
 * first columns of its row, drawn from (seed, sample) with no model and no
 * metric computed (for checking a file against its sweep).
 * @param sweep the sweep
 * @param sample the sample's number (< kiwi_sweep_sample_count)
 * @param[out] values receives the varied parameters' values, SI
 * @param capacity doubles values holds (>= kiwi_sweep_varied_count)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_sweep_draw(const kiwi_sweep *sweep, uint64_t sample,
                                double *values, size_t capacity,
                                kiwi_error *err);

/**
 * Sample `sample` (< kiwi_sweep_sample_count) computed alone: its row
 * into values (capacity doubles, >= kiwi_sweep_column_count), and the
 * sample's own status into *sample_status: KIWI_OK, KIWI_EPARAM when a
 * draw leaves a parameter's bounds, or the status of a failed metric
 * (the metrics are then NaN; the varied values are always there).
 * Returns KIWI_OK unless the call itself is wrong.
 * @param sweep the sweep
 * @param sample the sample's number (< kiwi_sweep_sample_count)
 * @param[out] values receives the sample's row, SI
 * @param capacity doubles values holds (>= kiwi_sweep_column_count)
 * @param[out] sample_status receives the status of the sample's own evaluation
 * (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_sweep_sample(const kiwi_sweep *sweep, uint64_t sample,
                                  double *values, size_t capacity,
                                  int *sample_status, kiwi_error *err);

/** Where a run sends its rows, in sample order: nonzero stops the run
 * (KIWI_ESTOPPED). */
typedef int (*kiwi_sweep_row_fn)(uint64_t sample, int sample_status,
                                 const double *values, size_t count,
                                 void *user);

/** How kiwi_sweep_run runs (KIWI_SWEEP_OPTIONS_INIT). */
typedef struct kiwi_sweep_options {
  unsigned version; /**< KIWI_SWEEP_OPTIONS_VERSION */
  size_t threads;   /**< 0 (default): every core; always 1 when the loaded
                       BLAS is not thread-safe (kiwi/blas.h) */
  uint64_t first;   /**< the first sample (resuming); default 0 */
  uint64_t count;   /**< samples from first; 0 (default): all the rest */
  size_t chunk;     /**< samples between row deliveries; 0: 256 x threads */
} kiwi_sweep_options;

/** The current version of kiwi_sweep_options (its `version` field). */
#define KIWI_SWEEP_OPTIONS_VERSION 1u
/** Initialiser of kiwi_sweep_options: the current version and its defaults. */
#define KIWI_SWEEP_OPTIONS_INIT                                                \
  { KIWI_SWEEP_OPTIONS_VERSION, 0, 0, 0, 0 }

/**
 * Fills *options with the defaults of that version (1 to
 * KIWI_SWEEP_OPTIONS_VERSION).
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_sweep_options_init(kiwi_sweep_options *options,
                                        unsigned version);

/**
 * Computes the samples on the threads (each claims the next sample when
 * it is free, so slow samples do not hold the others back) and hands
 * every row to on_row in sample order, a chunk at a time; the rows are
 * those of kiwi_sweep_sample, whatever the threads.
 * @param sweep the sweep
 * @param options threads, chunking, resume (NULL: the defaults)
 * @param on_row called with each finished row, in sample order
 * @param user passed to on_row unchanged
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_sweep_run(const kiwi_sweep *sweep,
                               const kiwi_sweep_options *options,
                               kiwi_sweep_row_fn on_row, void *user,
                               kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_SWEEP_H */
