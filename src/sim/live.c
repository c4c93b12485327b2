/*
 * The live simulation (kiwi/live.h). Two locks:
 *   `shared` guards what other threads write or read: the pending input,
 *     the pause and reset requests and the published time, state and
 *     outputs; it is held only for copies, never while integrating;
 *   `advancing` serializes the integrator (CVODE memory, the active input),
 *     which only kiwi_live_advance touches.
 * Lock order: advancing, then shared.
 */
#define _POSIX_C_SOURCE 200809L

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <pthread.h>

#include "sim/cvode_session.h"
#include "base/error.h"
#include "kiwi/live.h"
#include "sim/extended_plant.h"

struct kiwi_live {
  pthread_mutex_t shared, advancing;
  kiwi__plant plant;
  kiwi_lti *sys; /* the copy an LTI plant points to, or NULL */
  void *storage; /* an extended plant's model, or NULL */
  kiwi__cvode cvode;
  kiwi__plant_binding binding; /* CVODE's user data: u_active as it stands */
  size_t n, m, p;
  /* guarded by `advancing` */
  double *u_active; /* m, V */
  double *u_good;   /* m: the input of the last advance that succeeded */
  double t_now;     /* s */
  /* guarded by `shared` */
  double *u_pending; /* m */
  double *x_pending; /* n: a state set by kiwi_live_set_state */
  int input_changed, reset_requested, state_requested, paused;
  double t_published;
  double *x_published, *y_published; /* n, p */
};

void kiwi_live_free(kiwi_live *live) {
  if (live == NULL) {
    return;
  }
  kiwi__cvode_close(&live->cvode);
  pthread_mutex_destroy(&live->shared);
  pthread_mutex_destroy(&live->advancing);
  kiwi_lti_free(live->sys);
  free(live->storage);
  free(live->u_active);
  free(live);
}

/* Everything but the plant, which the caller has set. */
static int kiwi__live_open(kiwi_live *live, const kiwi_sim_options *sim,
                           const char *who, kiwi_error *err) {
  kiwi_sim_options defaults = KIWI_SIM_OPTIONS_INIT;
  const kiwi_sim_options *opt = sim != NULL ? sim : &defaults;
  int status = kiwi__check_sim_options(opt, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  live->n = live->plant.n;
  live->m = live->plant.m;
  live->p = live->plant.p;
  /* one block: u_active, u_good, u_pending, x_published, y_published,
   * x_pending */
  live->u_active =
      calloc(3 * live->m + 2 * live->n + live->p + 1, sizeof(double));
  if (live->u_active == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate the state", who);
  }
  live->u_good = live->u_active + live->m;
  live->u_pending = live->u_good + live->m;
  live->x_published = live->u_pending + live->m;
  live->y_published = live->x_published + live->n;
  live->x_pending = live->y_published + live->p;
  if (live->n == 0) { /* a static gain: time passes, nothing integrates */
    return KIWI_OK;
  }
  kiwi__plant_binding binding = {&live->plant, live->u_active, NULL, NULL};
  live->binding = binding;
  return kiwi__cvode_open(&live->cvode, live->n, 0, kiwi__plant_rhs,
                          kiwi__plant_jacobian, &live->binding, opt, 0.0, NULL,
                          who, err);
}

/* A zeroed object with its locks; *out is the caller's, already checked. */
static int kiwi__live_new(kiwi_live **out, const char *who, kiwi_error *err) {
  kiwi_live *live = calloc(1, sizeof *live);
  if (live == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate", who);
  }
  if (pthread_mutex_init(&live->shared, NULL) != 0) {
    free(live);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot create a mutex", who);
  }
  if (pthread_mutex_init(&live->advancing, NULL) != 0) {
    pthread_mutex_destroy(&live->shared);
    free(live);
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot create a mutex", who);
  }
  *out = live;
  return KIWI_OK;
}

int kiwi_live_create(kiwi_live **out, const kiwi_lti *sys,
                     const kiwi_sim_options *sim, kiwi_error *err) {
  const char *who = "kiwi_live_create";
  KIWI__BEGIN_CREATE(out, who, err);
  KIWI__REQUIRE(sys, who, err);
  if (kiwi_lti_ts(sys) != 0.0) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the system is discrete: use kiwi_stepper", who);
  }
  kiwi_live *live = NULL;
  int status = kiwi__live_new(&live, who, err);
  if (status == KIWI_OK) {
    status = kiwi_lti_copy(&live->sys, sys, err);
  }
  if (status == KIWI_OK) {
    kiwi__lti_plant(&live->plant, live->sys);
    status = kiwi__live_open(live, sim, who, err);
  }
  if (status != KIWI_OK) {
    kiwi_live_free(live);
    return status;
  }
  *out = live;
  return KIWI_OK;
}

int kiwi_live_create_extended(kiwi_live **out, const kiwi_params *params,
                              const kiwi_extended_options *ext,
                              const kiwi_sim_options *sim, kiwi_error *err) {
  const char *who = "kiwi_live_create_extended";
  KIWI__BEGIN_CREATE(out, who, err);
  kiwi_live *live = NULL;
  int status = kiwi__live_new(&live, who, err);
  if (status == KIWI_OK) {
    status = kiwi__extended_plant(&live->plant, &live->storage, params, ext,
                                  who, err);
  }
  if (status == KIWI_OK) {
    status = kiwi__live_open(live, sim, who, err);
  }
  if (status != KIWI_OK) {
    kiwi_live_free(live);
    return status;
  }
  *out = live;
  return KIWI_OK;
}

size_t kiwi_live_state_count(const kiwi_live *live) {
  return live != NULL ? live->n : 0;
}
size_t kiwi_live_input_count(const kiwi_live *live) {
  return live != NULL ? live->m : 0;
}
size_t kiwi_live_output_count(const kiwi_live *live) {
  return live != NULL ? live->p : 0;
}

int kiwi_live_set_input(kiwi_live *live, const double *u, size_t m,
                        kiwi_error *err) {
  const char *who = "kiwi_live_set_input";
  if (live == NULL || u == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      live == NULL ? "live" : "u");
  }
  if (m != live->m) {
    return kiwi__fail(err, KIWI_ECOUNT,
                      "%s: %zu inputs given, the system has "
                      "%zu",
                      who, m, live->m);
  }
  for (size_t j = 0; j < m; ++j) {
    if (!isfinite(u[j])) {
      return kiwi__fail(err, KIWI_EARG, "%s: u[%zu] is not finite", who, j);
    }
  }
  pthread_mutex_lock(&live->shared);
  memcpy(live->u_pending, u, m * sizeof(double));
  live->input_changed = 1;
  pthread_mutex_unlock(&live->shared);
  return KIWI_OK;
}

/* Publishes the integrator's state; `advancing` held. A reset or a state
 * set meanwhile has published its state already: keep it. */
static void kiwi__live_publish(kiwi_live *live) {
  const double *x =
      live->n > 0 ? N_VGetArrayPointer(live->cvode.state) : live->x_published;
  pthread_mutex_lock(&live->shared);
  if (live->reset_requested || live->state_requested) {
    pthread_mutex_unlock(&live->shared);
    return;
  }
  live->t_published = live->t_now;
  if (live->n > 0) {
    memcpy(live->x_published, x, live->n * sizeof(double));
  }
  live->plant.output(live->plant.model, x, live->u_active, live->y_published);
  pthread_mutex_unlock(&live->shared);
}

/* Takes what other threads asked for since the last advance (a reset, a
 * state, a new input) into the integration state x; *paused says whether
 * time stands still; returns 1 when CVODE must restart. Under `shared`. */
static int kiwi__live_take_requests(kiwi_live *live, double *x, int *paused) {
  pthread_mutex_lock(&live->shared);
  *paused = live->paused;
  int restart = live->input_changed;
  if (live->reset_requested) {
    live->t_now = 0.0;
    memset(x, 0, live->n * sizeof(double));
    live->reset_requested = 0;
    restart = 1;
  }
  if (live->state_requested) {
    memcpy(x, live->x_pending, live->n * sizeof(double));
    live->state_requested = 0;
    restart = 1;
  }
  if (live->input_changed) {
    memcpy(live->u_active, live->u_pending, live->m * sizeof(double));
    live->input_changed = 0;
  }
  pthread_mutex_unlock(&live->shared);
  return restart;
}

int kiwi_live_advance(kiwi_live *live, double dt, kiwi_error *err) {
  const char *who = "kiwi_live_advance";
  KIWI__REQUIRE(live, who, err);
  if (!(dt >= 0.0) || !isfinite(dt)) {
    return kiwi__fail(err, KIWI_EARG, "%s: dt = %g s: need a finite dt >= 0",
                      who, dt);
  }
  pthread_mutex_lock(&live->advancing);
  double *x =
      live->n > 0 ? N_VGetArrayPointer(live->cvode.state) : live->x_published;
  int paused = 0;
  int restart = kiwi__live_take_requests(live, x, &paused);
  int status = KIWI_OK;
  if (live->n == 0) { /* a static gain */
    if (!paused) {
      live->t_now += dt;
    }
    memcpy(live->u_good, live->u_active, live->m * sizeof(double));
    kiwi__live_publish(live);
    pthread_mutex_unlock(&live->advancing);
    return KIWI_OK;
  }
  if (restart && CVodeReInit(live->cvode.mem, live->t_now, live->cvode.state) !=
                     CV_SUCCESS) {
    status = kiwi__fail(err, KIWI_ENUMERIC, "%s: CVodeReInit failed: %s", who,
                        live->cvode.message);
  }
  double target = live->t_now + dt;
  /* an advance below the resolution of the clock (CVODE cannot step over
   * less than a few ulps of t) or below the shortest time the library
   * takes (KIWI_LTI_MIN_TS) moves the time, not the state: the change of
   * the state over it is below rounding */
  int tiny = dt < KIWI_LTI_MIN_TS ||
             target - live->t_now <=
                 8.0 * DBL_EPSILON * fmax(fabs(live->t_now), fabs(target));
  if (status == KIWI_OK && !paused && dt > 0.0 && tiny) {
    live->t_now = target;
  } else if (status == KIWI_OK && !paused && dt > 0.0) {
    double reached = live->t_now;
    (void)CVodeSetStopTime(live->cvode.mem, target);
    int flag = kiwi__cvode_advance(&live->cvode, target, &reached);
    if (flag < 0) {
      status = kiwi__cvode_error(&live->cvode, flag, reached, who, err);
      /* back to the last good state (what is published) and the last
       * input that integrated, unless a newer one is waiting */
      pthread_mutex_lock(&live->shared);
      memcpy(x, live->x_published, live->n * sizeof(double));
      live->t_now = live->t_published;
      if (!live->input_changed) {
        memcpy(live->u_pending, live->u_good, live->m * sizeof(double));
        live->input_changed = 1;
      }
      pthread_mutex_unlock(&live->shared);
    } else {
      live->t_now = target;
    }
  }
  if (status == KIWI_OK) {
    memcpy(live->u_good, live->u_active, live->m * sizeof(double));
  }
  if (status == KIWI_OK) {
    kiwi__live_publish(live);
  }
  pthread_mutex_unlock(&live->advancing);
  return status;
}

int kiwi_live_read(kiwi_live *live, double *t, double *x, size_t x_capacity,
                   double *y, size_t y_capacity, kiwi_error *err) {
  const char *who = "kiwi_live_read";
  KIWI__REQUIRE(live, who, err);
  if ((x != NULL && x_capacity < live->n) ||
      (y != NULL && y_capacity < live->p)) {
    return kiwi__fail(err, KIWI_ESIZE,
                      "%s: need x_capacity >= %zu and y_capacity >= %zu "
                      "(got %zu and %zu)",
                      who, live->n, live->p, x_capacity, y_capacity);
  }
  pthread_mutex_lock(&live->shared);
  if (t != NULL) {
    *t = live->t_published;
  }
  if (x != NULL) {
    memcpy(x, live->x_published, live->n * sizeof(double));
  }
  if (y != NULL) {
    memcpy(y, live->y_published, live->p * sizeof(double));
  }
  pthread_mutex_unlock(&live->shared);
  return KIWI_OK;
}

static void kiwi__live_set_paused(kiwi_live *live, int paused) {
  if (live != NULL) {
    pthread_mutex_lock(&live->shared);
    live->paused = paused;
    pthread_mutex_unlock(&live->shared);
  }
}

void kiwi_live_pause(kiwi_live *live) { kiwi__live_set_paused(live, 1); }

void kiwi_live_resume(kiwi_live *live) { kiwi__live_set_paused(live, 0); }

int kiwi_live_paused(kiwi_live *live) {
  if (live == NULL) {
    return 0;
  }
  pthread_mutex_lock(&live->shared);
  int paused = live->paused;
  pthread_mutex_unlock(&live->shared);
  return paused;
}

int kiwi_live_set_state(kiwi_live *live, const double *x, size_t n,
                        kiwi_error *err) {
  const char *who = "kiwi_live_set_state";
  if (live == NULL || (x == NULL && n > 0)) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      live == NULL ? "live" : "x");
  }
  if (n != live->n) {
    return kiwi__fail(err, KIWI_ECOUNT, "%s: %zu values for %zu states", who, n,
                      live->n);
  }
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(x[i])) {
      return kiwi__fail(err, KIWI_EARG, "%s: x[%zu] is not finite", who, i);
    }
  }
  pthread_mutex_lock(&live->shared);
  if (n > 0) {
    memcpy(live->x_pending, x, n * sizeof(double));
    live->state_requested = 1;
    /* readers see the new state at once, with the outputs it gives under
     * the input that will be integrated from it */
    memcpy(live->x_published, x, n * sizeof(double));
    live->plant.output(live->plant.model, x, live->u_pending,
                       live->y_published);
  }
  pthread_mutex_unlock(&live->shared);
  return KIWI_OK;
}

void kiwi_live_reset(kiwi_live *live) {
  if (live == NULL) {
    return;
  }
  pthread_mutex_lock(&live->shared);
  live->reset_requested = 1;
  live->state_requested = 0;
  memset(live->u_pending, 0, live->m * sizeof(double));
  live->input_changed = 1;
  /* at rest at once for readers: x = 0, u = 0 give y = 0 */
  live->t_published = 0.0;
  memset(live->x_published, 0, live->n * sizeof(double));
  memset(live->y_published, 0, live->p * sizeof(double));
  pthread_mutex_unlock(&live->shared);
}
