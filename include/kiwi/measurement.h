/**
 * @file
 * libkiwidrive: measured data. A measurement is a table of samples: the
 * time of each row (s, strictly increasing) and named columns, each with
 * its unit as the file states it (values are kept in those units; only
 * the time is converted to seconds). It is read from a delimited text
 * file whose layout a kiwi_measurement_format describes: the measured
 * Robotino 2 logs (semicolons, three header rows: long name, unit, short
 * name; times in ms) with KIWI_MEASUREMENT_FORMAT_ROBOTINO2, a plain CSV
 * (one header row of names, times in s) with the defaults, or a user's own
 * log; or made in memory (kiwi_measurement_create), as a simulated run.
 *
 * Thread safety: a measurement is immutable after it is made; any number
 * of threads may read one.
 */
#ifndef KIWI_MEASUREMENT_H
#define KIWI_MEASUREMENT_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** A measured run: a table of samples (opaque; kiwi_measurement_load /
 * kiwi_measurement_free). */
typedef struct kiwi_measurement kiwi_measurement;

/** The largest measurement file read, bytes (256 MiB). */
#define KIWI_MEASUREMENT_MAX_BYTES (256u << 20)
/** Most value columns a measurement may have. */
#define KIWI_MEASUREMENT_MAX_COLUMNS 4096u

/** The layout of a measured table (KIWI_MEASUREMENT_FORMAT_INIT). */
typedef struct kiwi_measurement_format {
  unsigned version;        /**< KIWI_MEASUREMENT_FORMAT_VERSION */
  char delimiter;          /**< ',' or ';' (or a tab); 0: the first of ';',
                              tab, ',' that the name row holds */
  size_t header_rows;      /**< rows before the data (>= 1) */
  size_t name_row;         /**< 1-based row of the column names; 0: the last
                              header row */
  size_t unit_row;         /**< 1-based row of the units; 0: none */
  const char *time_column; /**< the time's column name (default "t") */
  double time_scale;       /**< seconds per unit of the time column; 0: from
                              the unit row ("s", "ms", "us"), else 1 */
  /* version 2 */
  int drop_repeated_times; /**< 1: a row whose time equals the previous
                              row's is dropped (the first kept; the
                              udea-kiwi logs repeat a stamp now and then);
                              0 (default): refused, as every time that does
                              not increase */
} kiwi_measurement_format;

/** The current version of kiwi_measurement_format (its `version` field). */
#define KIWI_MEASUREMENT_FORMAT_VERSION 2u
/** Initialiser of kiwi_measurement_format: the current version and its
 * defaults. */
#define KIWI_MEASUREMENT_FORMAT_INIT                                           \
  { KIWI_MEASUREMENT_FORMAT_VERSION, 0, 1, 0, 0, "t", 0.0, 0 }
/** the Robotino 2 logs of data/robotino2/ (its README.md) */
#define KIWI_MEASUREMENT_FORMAT_ROBOTINO2                                      \
  { KIWI_MEASUREMENT_FORMAT_VERSION, ';', 3, 3, 2, "t", 0.0, 0 }
/** the udea-kiwi logs of data/udea-kiwi/ (its README.md): comma and
 * space, one header row, t in s, repeated stamps dropped */
#define KIWI_MEASUREMENT_FORMAT_UDEA                                           \
  { KIWI_MEASUREMENT_FORMAT_VERSION, ',', 1, 0, 0, "t", 1.0, 1 }

/**
 * Fills *format with the defaults of that version.
 * @param[out] format filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_measurement_format_init(kiwi_measurement_format *format,
                                             unsigned version);

/**
 * Reads `length` bytes of `text` laid out as `format` says (NULL: the
 * defaults). `source` names the text in messages ("FILE:LINE: what is
 * wrong"). Every data row must have a number (a strict decimal; an empty
 * field is refused) in every named column; a delimiter at the end of
 * every row is allowed. Times must increase strictly. KIWI_EPARSE for a
 * malformed text, naming the line and column.
 * @param[out] out receives the new handle, or NULL on failure
 * @param text the text (need not be NUL-terminated)
 * @param length bytes of text
 * @param source the name shown in messages (a file name; NULL: "<text>")
 * @param format the table's layout (NULL: the Robotino 2 logs')
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_measurement_parse(kiwi_measurement **out, const char *text,
                                       size_t length, const char *source,
                                       const kiwi_measurement_format *format,
                                       kiwi_error *err);

/** The same from the regular file at `path` (at most
 * KIWI_MEASUREMENT_MAX_BYTES).
 * @param[out] out receives the new handle, or NULL on failure
 * @param path the file to read
 * @param format the table's layout (NULL: the Robotino 2 logs')
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_measurement_load(kiwi_measurement **out, const char *path,
                                      const kiwi_measurement_format *format,
                                      kiwi_error *err);

/**
 * A measurement of `rows` rows from memory: times t (s, strictly
 * increasing), `columns` columns of values (column-major: values[k * rows
 * + i] is column k at row i), their names and units (units may be NULL:
 * none). Names must be distinct and non-empty.
 * @param[out] out receives the new handle, or NULL on failure
 * @param rows number of samples
 * @param columns number of value columns
 * @param t the times, s, rows of them, increasing
 * @param values the values, column-major (values[k * rows + i]), finite
 * @param names one name a column
 * @param units one unit a column (NULL: none)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_measurement_create(kiwi_measurement **out, size_t rows,
                                        size_t columns, const double *t,
                                        const double *values,
                                        const char *const *names,
                                        const char *const *units,
                                        kiwi_error *err);

/** The version of kiwi_hampel_options this header describes. */
#define KIWI_HAMPEL_OPTIONS_VERSION 1u

/**
 * How kiwi_measurement_hampel finds spikes: the Hampel identifier
 * (Pearson, "Outliers in process modeling and identification", IEEE TCST
 * 10(1), 2002). A value is a spike when it departs from the median of the
 * window of half_width values on each side by more than
 * max(k * 1.4826 * MAD, min_deviation), MAD being the window's median
 * absolute deviation (1.4826 MAD estimates a normal scatter's standard
 * deviation); a spike is replaced by that median.
 */
typedef struct kiwi_hampel_options {
  unsigned version;     /**< KIWI_HAMPEL_OPTIONS_VERSION */
  size_t half_width;    /**< values on each side, >= 1 (default 3: a window
                             of 7) */
  double k;             /**< threshold in robust standard deviations, > 0
                             (default 3) */
  double min_deviation; /**< never a spike below this departure, in the
                             column's unit, >= 0 (default 0) */
} kiwi_hampel_options;

/** The defaults: a window of 7, k = 3, no least departure. */
#define KIWI_HAMPEL_OPTIONS_INIT                                               \
  { KIWI_HAMPEL_OPTIONS_VERSION, 3, 3.0, 0.0 }

/**
 * Fills options with the defaults of that version.
 * @param[out] options receives the defaults
 * @param version KIWI_HAMPEL_OPTIONS_VERSION (or an earlier one)
 * @return KIWI_OK, or KIWI_EARG (NULL, unknown version)
 */
KIWI_EXPORT int kiwi_hampel_options_init(kiwi_hampel_options *options,
                                         unsigned version);

/**
 * A copy of m with the spikes of the named columns replaced (the Hampel
 * identifier of kiwi_hampel_options, each column on its own, the window
 * shortened at the ends). Other columns, the times, names and units are
 * copied as they are. Meant for measured signals whose single rows jump
 * (an encoder's glitches); the model's own outputs are never filtered.
 * @param[out] out receives the new handle, or NULL on failure
 * @param m the measurement
 * @param columns the names of the columns to clean, count of them
 * @param count how many names, >= 1
 * @param options NULL for the defaults
 * @param[out] replaced receives how many values were replaced, over all
 * the columns (may be NULL)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; KIWI_EARG (NULL, no such column, a bad option,
 * unknown version); KIWI_ENOMEM
 */
KIWI_EXPORT int kiwi_measurement_hampel(kiwi_measurement **out,
                                        const kiwi_measurement *m,
                                        const char *const *columns,
                                        size_t count,
                                        const kiwi_hampel_options *options,
                                        size_t *replaced, kiwi_error *err);

/**
 * Releases a measurement. NULL is a no-op.
 * @param m the measurement (NULL: nothing)
 */
KIWI_EXPORT void kiwi_measurement_free(kiwi_measurement *m);

/**
 * Rows and columns (the time not counted); 0 for NULL.
 * @param m the measurement
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_measurement_row_count(const kiwi_measurement *m);
/**
 * Number of columns of the measurement.
 * @param m the measurement
 * @return the count; 0 for NULL
 */
KIWI_EXPORT size_t kiwi_measurement_column_count(const kiwi_measurement *m);

/**
 * The times (s), rows of them; NULL for NULL.
 * @param m the measurement
 * @return the times, s, owned by the measurement; NULL for NULL
 */
KIWI_EXPORT const double *kiwi_measurement_time(const kiwi_measurement *m);

/** Column k's values (rows of them), name and unit ("" when none); NULL
 * for NULL or k out of range.
 * @param m the measurement
 * @param k the column (0-based)
 * @return column k's values, owned by the measurement; NULL for NULL or k out
 * of range
 */
KIWI_EXPORT const double *kiwi_measurement_values(const kiwi_measurement *m,
                                                  size_t k);
/**
 * Column k's name.
 * @param m the measurement
 * @param k the column (0-based)
 * @return the name, owned by the measurement; NULL for NULL or k out of range
 */
KIWI_EXPORT const char *kiwi_measurement_name(const kiwi_measurement *m,
                                              size_t k);
/**
 * Column k's unit.
 * @param m the measurement
 * @param k the column (0-based)
 * @return the unit ("" when none); NULL for NULL or k out of range
 */
KIWI_EXPORT const char *kiwi_measurement_unit(const kiwi_measurement *m,
                                              size_t k);

/** The column named `name` into *index; KIWI_EARG naming the columns there
 * are when there is none.
 * @param m the measurement
 * @param name the column's name
 * @param[out] index receives its index (0-based)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_measurement_find(const kiwi_measurement *m,
                                      const char *name, size_t *index,
                                      kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_MEASUREMENT_H */
