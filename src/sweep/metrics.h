/*
 * Private: the sweep's built-in metrics of a sample's model (docs/sweeps.md
 * names their columns and units).
 */
#ifndef KIWI_SRC_METRICS_H
#define KIWI_SRC_METRICS_H

#include <stddef.h>

#include "kiwi/lti.h"
#include "kiwi/measurement.h"
#include "kiwi/params.h"
#include "kiwi/status.h"

enum {
  KIWI__METRIC_POLES = 1,    /* pole_slowest, pole_fastest, damping_min */
  KIWI__METRIC_DC_GAIN = 2,  /* dc_gain */
  KIWI__METRIC_STEP = 4,     /* step_rise .. step_omega */
  KIWI__METRIC_VALIDATE = 8, /* validate_speed, validate_current */
  KIWI__METRIC_MARGIN = 16,  /* margin_gain_db .. margin_delay */
  KIWI__METRIC_COUNT = 5
};

/* The bit of metric `name` (length bytes), or 0 for none. */
unsigned kiwi__metric_bit(const char *name, size_t length);

/* The names of bit's columns into *names; their number. */
size_t kiwi__metric_columns(unsigned bit, const char *const **names);

/* The columns of the model's metrics in mask (poles, dc_gain, step; the
 * others are left out), in bit order, of the Kiwi model sys into out;
 * KIWI_OK or the status of what failed. */
int kiwi__metrics_compute(unsigned mask, const kiwi_lti *sys, double *out,
                          kiwi_error *err);

/* validate: the measured run `run` simulated with params (its speed loop
 * included, kiwi/run.h) and measured: the pooled speed and current errors
 * beyond quantisation (fractions of the RMS) into out[0..1]. */
int kiwi__validate_metric(const kiwi_params *params,
                          const kiwi_measurement *run, double out[2],
                          kiwi_error *err);

/* margin: the robot's speed loop (a PI per motor, kp_speed + ki_speed / s
 * on the motor-shaft speed, kiwi/run.h) around the model sys of params,
 * motor 1's margins with the other two loops closed (kiwi_lti_loop_margins):
 * gain margin (dB), phase margin (deg), its crossover (rad/s), delay
 * margin (s) into out[0..3]; KIWI_EARG when kp_speed is 0. */
int kiwi__margin_metric(const kiwi_params *params, const kiwi_lti *sys,
                        double out[4], kiwi_error *err);

#endif /* KIWI_SRC_METRICS_H */
