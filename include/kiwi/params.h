/**
 * @file
 * libkiwidrive: robot parameters (docs/model.md section 6).
 *
 * A kiwi_params handle holds one robot's parameters in SI units (lengths in
 * m, angles in rad, masses in kg, inductance in H, resistance in ohm,
 * torque constant in N*m/A, speed constant in V*s/rad, inertia in kg*m^2,
 * viscous loss in N*m*s/rad, gear ratios dimensionless). A handle is valid
 * at all times: every load and every set is checked against the physical
 * bounds, and a refused value leaves the handle unchanged.
 *
 * Per-wheel parameters (L_i, R_i, kt_i, ke_i, Theta_i, B_i, i = 1..3) are
 * independent: an asymmetric robot is a normal case.
 *
 * Parameter file: CSV, one parameter a row, `name,value,unit,description`
 * with that header row first; lines starting with `#` and blank lines are
 * ignored; the description is free text (it may contain commas, and may be
 * empty or absent). Values are decimal numbers; units are converted to SI
 * on load (deg -> rad, V/rpm -> V*s/rad). See docs/model.md for the table.
 *
 * Ownership: kiwi_params_create_ethon, _load, _parse and _copy give the
 * caller a handle to release with kiwi_params_free().
 *
 * Thread safety: a handle may be read (get, model building) from several
 * threads at once; kiwi_params_set needs exclusive access. The name table
 * functions (kiwi_param_*) are pure and safe from any thread.
 */
#ifndef KIWI_PARAMS_H
#define KIWI_PARAMS_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** A robot's parameters (opaque; kiwi_params_load / kiwi_params_free). */
typedef struct kiwi_params kiwi_params;

/** Largest parameter file accepted, bytes; a longer file is refused. */
#define KIWI_PARAMS_MAX_FILE_SIZE (1024u * 1024u)
/** Longest line accepted in a parameter file, bytes, newline excluded. */
#define KIWI_PARAMS_MAX_LINE (64u * 1024u)

/**
 * New handle with the built-in MOGI Ethon values of the paper's Table A1
 * (the same numbers as params/ethon.csv).
 * @param[out] out receives the new handle, or NULL on failure
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_params_create_ethon(kiwi_params **out, kiwi_error *err);

/**
 * New handle from the parameter file at `path`. On failure *out is set to
 * NULL and err names the file, the line and the parameter, for example
 * "params/x.csv:7: R_2: must be > 0 (got -1.7 ohm)".
 * @param[out] out receives the new handle, or NULL on failure
 * @param path the file to read
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_params_load(kiwi_params **out, const char *path,
                                 kiwi_error *err);

/**
 * New handle from parameter-file text in memory: `length` bytes at `text`
 * (need not be NUL-terminated; a NUL byte inside is an error). `source`
 * names the text in messages (NULL gives "<memory>").
 * @param[out] out receives the new handle, or NULL on failure
 * @param text the text (need not be NUL-terminated)
 * @param length bytes of text
 * @param source the name shown in messages (a file name; NULL: "<text>")
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_params_parse(kiwi_params **out, const char *text,
                                  size_t length, const char *source,
                                  kiwi_error *err);

/**
 * New handle with the same values as `src`.
 * @param[out] out receives the new handle, or NULL on failure
 * @param src the parameters to copy
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_params_copy(kiwi_params **out, const kiwi_params *src,
                                 kiwi_error *err);

/**
 * Releases a handle. NULL is a no-op.
 * @param params the parameters (NULL: nothing)
 */
KIWI_EXPORT void kiwi_params_free(kiwi_params *params);

/**
 * Value of parameter `name` (e.g. "beta", "R_2") in SI units.
 * @param params the robot's parameters (not modified)
 * @param name the parameter's name
 * @param[out] value receives its value, SI
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_params_get(const kiwi_params *params, const char *name,
                                double *value, kiwi_error *err);

/**
 * Sets parameter `name` to `value` given in SI units (beta in rad, ke_i in
 * V*s/rad). A value outside the physical bounds is refused with KIWI_EPARAM
 * and the handle is left as it was.
 * @param params the parameters
 * @param name the parameter's name
 * @param value the new value, SI, within the parameter's bounds
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_params_set(kiwi_params *params, const char *name,
                                double value, kiwi_error *err);

/**
 * Sets parameter `name` to `value` given in `unit`, one of the units a
 * parameter file accepts for it ("deg", "V/rpm", ...).
 * @param params the parameters
 * @param name the parameter's name
 * @param value the new value, in unit
 * @param unit the value's unit (one the parameter accepts)
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK, or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_params_set_with_unit(kiwi_params *params, const char *name,
                                          double value, const char *unit,
                                          kiwi_error *err);

/**
 * Number of parameters a handle holds (the rows of the table).
 * @return the number of parameters a file may hold
 */
KIWI_EXPORT size_t kiwi_params_name_count(void);

/** Name of parameter `index` (0 <= index < kiwi_params_name_count()), or NULL.
 * @param index the parameter (0-based, < kiwi_params_name_count())
 * @return a static string; NULL for an index out of range
 */
KIWI_EXPORT const char *kiwi_params_name(size_t index);

/**
 * SI unit of parameter `index`, as written in files ("ohm"), or NULL.
 * @param index the parameter (0-based, < kiwi_params_name_count())
 * @return a static string; NULL for an index out of range
 */
KIWI_EXPORT const char *kiwi_params_unit(size_t index);

/**
 * One-line meaning of parameter `index`, or NULL.
 * @param index the parameter (0-based, < kiwi_params_name_count())
 * @return a static string; NULL for an index out of range
 */
KIWI_EXPORT const char *kiwi_params_description(size_t index);

/**
 * 1 if parameter `index` must appear in every file, 0 if optional.
 * @param index the parameter (0-based, < kiwi_params_name_count())
 * @return 1 if every file must give it, 0 if optional (or index out of range)
 */
KIWI_EXPORT int kiwi_params_required(size_t index);

/**
 * Whether parameter `index` is one that this set uses: for the paper's
 * Kiwi (no `wheels`) every parameter but those of the general layouts;
 * for a layout of N wheels, the wheels' own up to N (x_i, y_i, drive_i,
 * gamma_i, r_i, gear_i and the motors') and the robot's, not l, beta, r or
 * the unindexed motor values (docs/model.md section 9). `kiwi params`
 * prints these.
 * @param params the parameter set
 * @param index the parameter (0-based, < kiwi_params_name_count())
 * @return 1 when it applies, 0 when not (or params is NULL, index too large)
 */
KIWI_EXPORT int kiwi_params_applies(const kiwi_params *params, size_t index);

KIWI_END_DECLS

#endif /* KIWI_PARAMS_H */
