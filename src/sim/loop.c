/*
 * The sampled-data closed loop (kiwi/loop.h): CVODE across each sample
 * interval with the held voltages, the controller stepped at each sample
 * on the (quantised) measurements, the voltages queued by the delay.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/buffer.h"
#include "base/error.h"
#include "kiwi/controller.h"
#include "kiwi/loop.h"
#include "sim/cvode_session.h"
#include "sim/extended_plant.h"
#include "sim/plant.h"

int kiwi_loop_options_init(kiwi_loop_options *options, unsigned version) {
  static const kiwi_loop_options defaults = KIWI_LOOP_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_LOOP_OPTIONS_VERSION, "kiwi_loop_options",
                              "kiwi_loop_options_init");
}

/* The options, the law and the sizes checked; the plant built. */
static int kiwi__loop_check(const kiwi_loop_options *o, const kiwi__plant *pl,
                            const kiwi_lti *law, size_t references,
                            const kiwi_input *reference, const char *who,
                            kiwi_error *err) {
  int status = kiwi__check_version(o->version, KIWI_LOOP_OPTIONS_VERSION,
                                   "kiwi_loop_options", who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_sim_options(&o->sim, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  if (o->delay > 1000) {
    return kiwi__fail(err, KIWI_EARG, "%s: delay = %zu samples: at most 1000",
                      who, o->delay);
  }
  if (!(o->quantum >= 0.0) || !isfinite(o->quantum)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: quantum = %g: a finite step >= 0 (0: none)", who,
                      o->quantum);
  }
  for (size_t k = 0; o->quantised != NULL && k < o->quantised_count; ++k) {
    if (o->quantised[k] >= pl->p) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: quantised[%zu] = %zu: the plant has %zu outputs",
                        who, k, o->quantised[k], pl->p);
    }
  }
  if (!(kiwi_lti_ts(law) > 0.0)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the law is continuous: sample it first", who);
  }
  size_t inputs = kiwi_lti_input_count(law);
  if (inputs < references || inputs - references > pl->p ||
      kiwi_lti_output_count(law) != pl->m) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the law has %zu inputs and %zu outputs; %zu "
                      "references and a plant of %zu outputs and %zu inputs "
                      "need %zu to %zu inputs and %zu outputs",
                      who, inputs, kiwi_lti_output_count(law), references,
                      pl->p, pl->m, references, references + pl->p, pl->m);
  }
  return reference != NULL ? kiwi__check_input(references, reference, who, err)
                           : KIWI_OK;
}

/* The measurement: y, with the quantised outputs rounded. */
static void kiwi__measure(const kiwi_loop_options *o, size_t p, const double *y,
                          double *measured) {
  memcpy(measured, y, p * sizeof(double));
  if (o->quantum > 0.0) {
    size_t count = o->quantised != NULL ? o->quantised_count : p;
    for (size_t k = 0; k < count; ++k) {
      size_t i = o->quantised != NULL ? o->quantised[k] : k;
      /* beyond 2^52 steps of the quantum a double has no finer digit to
       * round away: y is its own multiple (and y / 1e-308 overflowed) */
      double steps = y[i] / o->quantum;
      measured[i] = fabs(steps) < 0x1p52 ? o->quantum * round(steps) : y[i];
    }
  }
}

/* The plant of kiwi_loop_simulate: the continuous `plant`, or the
 * extended model of `robot` (its storage into *storage, freed by the
 * caller); exactly one of them. */
static int kiwi__loop_plant(kiwi__plant *pl, void **storage,
                            const kiwi_lti *plant, const kiwi_params *robot,
                            const kiwi_extended_options *ext, const char *who,
                            kiwi_error *err) {
  if ((plant == NULL) == (robot == NULL)) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: give the plant or the robot, one of them", who);
  }
  if (plant != NULL && kiwi_lti_ts(plant) != 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the plant is discrete: the loop runs a continuous "
                      "one",
                      who);
  }
  if (plant != NULL) {
    kiwi__lti_plant(pl, plant);
    return KIWI_OK;
  }
  return kiwi__extended_plant(pl, storage, robot, ext, who, err);
}

/* The loop's working arrays, one block: the voltages applied (m), the
 * queue of computed ones (delay + 1 rows of m), the measurement (p) and
 * the references. */
typedef struct kiwi__loop_work {
  double *applied, *queue, *measured, *r;
  size_t rows; /* of the queue */
} kiwi__loop_work;

/* The samples of the loop: at each t_k the outputs under the voltages held
 * from before, the measurement, the law's step, the delayed voltage, and
 * CVODE to t_k+1. */
static int kiwi__loop_samples(kiwi__plant *pl, kiwi_controller *c,
                              const kiwi_loop_options *o,
                              const kiwi_input *reference, size_t references,
                              size_t samples, double ts, kiwi__loop_work *w,
                              kiwi__cvode *cvode, double *y, double *u,
                              const char *who, kiwi_error *err) {
  size_t n = pl->n, m = pl->m, p = pl->p;
  double *x = n > 0 ? N_VGetArrayPointer(cvode->state) : NULL;
  for (size_t k = 0; k < samples; ++k) {
    double t = (double)k * ts;
    /* the outputs at t_k under the voltages held from before (a sample
     * before the new voltages take effect, as on the robot) */
    pl->output(pl->model, x, w->applied, y + k * p);
    kiwi__measure(o, p, y + k * p, w->measured);
    if (reference != NULL &&
        kiwi__input_at(reference, references, t, w->r) != 0) {
      return kiwi__fail(err, KIWI_ESTOPPED,
                        "%s: the reference callback failed at t = %g s", who,
                        t);
    }
    double *fresh = w->queue + (k % w->rows) * m;
    kiwi_controller_step(c, references > 0 ? w->r : NULL, w->measured, fresh);
    /* the voltage computed `delay` samples ago takes effect now */
    if (k >= o->delay) {
      memcpy(w->applied, w->queue + ((k - o->delay) % w->rows) * m,
             m * sizeof(double));
    }
    if (u != NULL) {
      memcpy(u + k * m, w->applied, m * sizeof(double));
    }
    if (n == 0 || k + 1 == samples) {
      continue;
    }
    double end = (double)(k + 1) * ts, reached = t;
    if (CVodeReInit(cvode->mem, t, cvode->state) != CV_SUCCESS) {
      return kiwi__fail(err, KIWI_ENUMERIC,
                        "%s: CVodeReInit failed at sample %zu", who, k);
    }
    (void)CVodeSetStopTime(cvode->mem, end);
    int flag = kiwi__cvode_advance(cvode, end, &reached);
    if (flag < 0) {
      return kiwi__cvode_error(cvode, flag, reached, who, err);
    }
  }
  return KIWI_OK;
}

int kiwi_loop_simulate(const kiwi_lti *plant, const kiwi_params *robot,
                       const kiwi_extended_options *ext, const kiwi_lti *law,
                       size_t references, const kiwi_input *reference,
                       size_t samples, const kiwi_loop_options *options,
                       double *y, size_t y_capacity, double *u,
                       size_t u_capacity, kiwi_error *err) {
  const char *who = "kiwi_loop_simulate";
  KIWI__REQUIRE(law, who, err);
  kiwi__plant pl;
  void *storage = NULL;
  int status = kiwi__loop_plant(&pl, &storage, plant, robot, ext, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  kiwi_loop_options defaults = KIWI_LOOP_OPTIONS_INIT;
  const kiwi_loop_options *o = options != NULL ? options : &defaults;
  size_t n = pl.n, m = pl.m, p = pl.p;
  int overflow = 0;
  size_t y_needed = kiwi__size_mul(samples, p, &overflow);
  size_t u_needed = kiwi__size_mul(samples, m, &overflow);
  if (KIWI__IS_SIZE_QUERY(y, y_capacity)) {
    free(storage);
    return kiwi__size_answer(y_needed, overflow, who, err);
  }
  status = kiwi__loop_check(o, &pl, law, references, reference, who, err);
  if (status == KIWI_OK && samples == 0) {
    status = kiwi__fail(err, KIWI_EARG, "%s: no samples", who);
  }
  if (status == KIWI_OK) {
    status =
        kiwi__check_buffer(y, y_capacity, y_needed, "y", "doubles", who, err);
  }
  if (status == KIWI_OK && u != NULL) {
    status =
        kiwi__check_buffer(u, u_capacity, u_needed, "u", "doubles", who, err);
  }
  kiwi_controller *c = NULL;
  if (status == KIWI_OK) {
    status = kiwi_controller_create(&c, law, references, err);
  }
  kiwi__loop_work w = {NULL, NULL, NULL, NULL, o->delay + 1};
  if (status == KIWI_OK) {
    w.applied = calloc(m + w.rows * m + p + references + 1, sizeof(double));
    if (w.applied == NULL) {
      status = kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate", who);
    } else {
      w.queue = w.applied + m;
      w.measured = w.queue + w.rows * m;
      w.r = w.measured + p;
    }
  }
  kiwi__cvode cvode;
  memset(&cvode, 0, sizeof cvode);
  kiwi__plant_binding binding = {&pl, w.applied, NULL, NULL};
  if (status == KIWI_OK && n > 0) {
    status =
        kiwi__cvode_open(&cvode, n, 0, kiwi__plant_rhs, kiwi__plant_jacobian,
                         &binding, &o->sim, 0.0, NULL, who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__loop_samples(&pl, c, o, reference, references, samples,
                                kiwi_lti_ts(law), &w, &cvode, y, u, who, err);
  }
  kiwi__cvode_close(&cvode);
  kiwi_controller_free(c);
  free(w.applied);
  free(storage);
  return status;
}
