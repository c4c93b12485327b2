/**
 * @file
 * libkiwidrive: a discrete controller run against the continuous
 * drivetrain, as the robot runs it: the plant (any continuous LTI system,
 * or a robot's extended model with supply saturation and friction) is
 * integrated by CVODE; every T seconds its outputs are sampled (and, if
 * asked, quantised like an encoder's counts), the controller
 * (kiwi/controller.h) computes the voltages from them and the references,
 * and those are applied, after a computation delay of d samples, and held
 * until the next sample (a zero-order hold).
 *
 * Thread safety: every call creates and frees its own CVODE context and
 * controller.
 */
#ifndef KIWI_LOOP_H
#define KIWI_LOOP_H

#include <stddef.h>

#include "kiwi/export.h"
#include "kiwi/extended.h"
#include "kiwi/lti.h"
#include "kiwi/params.h"
#include "kiwi/simulate.h"
#include "kiwi/status.h"

KIWI_BEGIN_DECLS

/** The sampled-data loop's delay, quantisation and tolerances
 * (KIWI_LOOP_OPTIONS_INIT). */
typedef struct kiwi_loop_options {
  unsigned version;        /**< KIWI_LOOP_OPTIONS_VERSION */
  size_t delay;            /**< samples between a measurement and the voltage
                              computed from it taking effect (0: at once);
                              until then the voltages are 0; at most 1000 */
  double quantum;          /**< measurement step: each quantised output is
                              rounded to a multiple of it (its own units:
                              2 pi / counts rad for an encoder); 0: none */
  const size_t *quantised; /**< those outputs (0-based; NULL: all) */
  size_t quantised_count;  /**< entries of quantised */
  kiwi_sim_options sim;    /**< CVODE's tolerances and step limit */
} kiwi_loop_options;

/** The current version of kiwi_loop_options (its `version` field). */
#define KIWI_LOOP_OPTIONS_VERSION 1u
/** Initialiser of kiwi_loop_options: the current version and its defaults. */
#define KIWI_LOOP_OPTIONS_INIT                                                 \
  { KIWI_LOOP_OPTIONS_VERSION, 0, 0.0, NULL, 0, KIWI_SIM_OPTIONS_INIT }

/** Fills *options with the defaults of that version (1 to
 * KIWI_LOOP_OPTIONS_VERSION). KIWI_EARG for NULL or an unknown version.
 * @param[out] options filled with the defaults
 * @param version the struct version wanted, 1 to the header's current one
 * @return KIWI_OK, or KIWI_EARG for NULL or an unknown version
 */
KIWI_EXPORT int kiwi_loop_options_init(kiwi_loop_options *options,
                                       unsigned version);

/**
 * The sampled-data closed loop over `samples` sample instants t_k = k T
 * (T the law's sampling time), from rest. The plant is `plant` (a
 * continuous system; robot NULL) or the extended model of `robot` with ext
 * (plant NULL; ext NULL: every effect off). The law (discrete, T > 0) has
 * `references` reference inputs first, then q <= p measurement inputs, the
 * plant's first q outputs (a body law's 12 on the extended model's 15;
 * kiwi/controller.h), and one output per plant input. reference (may be
 * NULL: zero) gives the references' values (`references` of them) at each
 * t_k (kiwi/simulate.h; a table is read at the sample times).
 *
 * y receives the plant's outputs at each t_k (samples x p, true values,
 * before quantisation), u the voltages applied on [t_k, t_k+1) (samples x
 * m); capacities in doubles, y NULL with capacity 0 returns samples x p.
 * options NULL: no delay, no quantisation, the default tolerances. CVODE
 * failures: KIWI_ENUMERIC naming the sample.
 * @param plant the continuous plant (NULL: the extended model of robot)
 * @param robot the robot of the extended model (NULL: plant is used)
 * @param ext the extended model's effects (NULL: every one off)
 * @param law the discrete law (T > 0): references, then measurements in; plant
 * inputs out
 * @param references how many of the law's inputs are references (the first
 * ones)
 * @param reference the references' values (NULL: zero)
 * @param samples number of control samples
 * @param options delay, quantisation, tolerances (NULL: none and the defaults)
 * @param[out] y receives the plant's outputs at each sample, samples x p
 * @param y_capacity doubles y holds (y NULL with 0: a size query)
 * @param[out] u receives the inputs applied on each interval, samples x m (may
 * be NULL)
 * @param u_capacity doubles u holds
 * @param err receives the status and a message on failure (may be NULL)
 * @return KIWI_OK; for a size query (the buffer NULL, its capacity 0) the
 * capacity needed; or a negative KIWI_E* status (err says what and where)
 */
KIWI_EXPORT int kiwi_loop_simulate(const kiwi_lti *plant,
                                   const kiwi_params *robot,
                                   const kiwi_extended_options *ext,
                                   const kiwi_lti *law, size_t references,
                                   const kiwi_input *reference, size_t samples,
                                   const kiwi_loop_options *options, double *y,
                                   size_t y_capacity, double *u,
                                   size_t u_capacity, kiwi_error *err);

KIWI_END_DECLS

#endif /* KIWI_LOOP_H */
