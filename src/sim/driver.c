/*
 * The CVODE driver behind kiwi_lti_simulate and kiwi_extended_simulate: any
 * plant x' = f(x, u(t)), y = g(x, u(t)) with a Jacobian. The time axis is
 * cut at every input discontinuity; each piece is integrated from a fresh
 * start (CVodeReInit) with a stop time at its end, and within a piece the
 * input is the one that holds on it, so CVODE never sees a jump.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/cvode_session.h"
#include "base/buffer.h"
#include "base/error.h"
#include "sim/plant.h"

typedef struct kiwi__sim {
  const kiwi__plant *plant;
  const kiwi_input *input;
  size_t n, m;
  double piece_start, piece_end; /* the piece being integrated */
  size_t row;                    /* table row that holds on the piece */
  double *u;                     /* m */
  int callback_status;           /* the last callback failure, or 0 */
  double callback_time;
  kiwi__cvode cvode;
  kiwi__plant_binding binding; /* CVODE's user data */
} kiwi__sim;

/* The table row k with times[k] <= t < times[k + 1] (0 before the first
 * time, count - 1 after the last). */
static size_t kiwi__row_at(const kiwi_input *in, double t) {
  size_t lo = 0, hi = in->count; /* times[lo] <= t < times[hi] */
  if (t < in->times[0]) {
    return 0;
  }
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (in->times[mid] <= t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

/* u(t) on the current piece (piece = 1) or anywhere, right-continuous
 * (piece = 0). Returns the callback's status, 0 otherwise. */
static int kiwi__input(kiwi__sim *s, double t, int piece, double *u) {
  const kiwi_input *in = s->input;
  size_t m = s->m;
  switch (in->kind) {
  case KIWI_INPUT_CONSTANT:
    memcpy(u, in->values, m * sizeof(double));
    return 0;
  case KIWI_INPUT_HOLD:
  case KIWI_INPUT_LINEAR: {
    size_t k = piece ? s->row : kiwi__row_at(in, t);
    const double *a = in->values + k * m;
    if (in->kind == KIWI_INPUT_HOLD || k + 1 >= in->count ||
        t <= in->times[0]) {
      memcpy(u, a, m * sizeof(double));
      return 0;
    }
    double t0 = in->times[k], t1 = in->times[k + 1];
    double f = (fmin(fmax(t, t0), t1) - t0) / (t1 - t0);
    for (size_t j = 0; j < m; ++j) {
      u[j] = a[j] + f * (a[m + j] - a[j]);
    }
    return 0;
  }
  case KIWI_INPUT_CALLBACK: {
    /* on a piece that ends at a jump, stay on its left side */
    double at = (piece && t >= s->piece_end && s->piece_end > s->piece_start)
                    ? nextafter(s->piece_end, s->piece_start)
                    : t;
    int status = in->callback(at, u, in->user_data);
    for (size_t j = 0; status == 0 && j < m; ++j) {
      if (!isfinite(u[j])) {
        status = -2; /* not a number: nothing to retry */
      }
    }
    if (status != 0) {
      s->callback_status = status;
      s->callback_time = at;
    }
    return status;
  }
  }
  return -1;
}

/* The binding's input: u on the current piece, a callback's failure as
 * CVODE's recoverable (> 0) or fatal (< 0) rhs status. */
static int kiwi__piece_input(void *context, double t, double *u) {
  int status = kiwi__input(context, t, 1, u);
  return status == 0 ? 0 : (status > 0 ? 1 : -1);
}

int kiwi__check_sim_options(const kiwi_sim_options *opt, const char *who,
                            kiwi_error *err) {
  int status = kiwi__check_version(opt->version, KIWI_SIM_OPTIONS_VERSION,
                                   "kiwi_sim_options", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  if (!(opt->rtol > 0.0) || !(opt->atol > 0.0) || !isfinite(opt->rtol) ||
      !isfinite(opt->atol) || opt->max_steps < 1) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: options: need finite rtol > 0 and atol > 0, "
                      "max_steps >= 1 (got rtol %g, atol %g, max_steps %ld)",
                      who, opt->rtol, opt->atol, opt->max_steps);
  }
  return KIWI_OK;
}

int kiwi__check_input(size_t m, const kiwi_input *in, const char *who,
                      kiwi_error *err) {
  if (in == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: input is NULL", who);
  }
  int status = kiwi__check_version(in->version, KIWI_INPUT_VERSION,
                                   "kiwi_input", who, err);
  if (status != KIWI_OK) {
    return status;
  }
  switch (in->kind) {
  case KIWI_INPUT_CONSTANT:
    if (in->values == NULL) {
      return kiwi__fail(err, KIWI_EARG, "%s: input->values is NULL", who);
    }
    for (size_t j = 0; j < m; ++j) {
      if (!isfinite(in->values[j])) {
        return kiwi__fail(err, KIWI_EARG, "%s: input value %zu is not finite",
                          who, j);
      }
    }
    return KIWI_OK;
  case KIWI_INPUT_HOLD:
  case KIWI_INPUT_LINEAR:
    if (in->values == NULL || in->times == NULL || in->count == 0) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: an input table needs times, "
                        "values and count >= 1",
                        who);
    }
    for (size_t k = 0; k < in->count; ++k) {
      if (!isfinite(in->times[k]) ||
          (k > 0 && !(in->times[k] > in->times[k - 1]))) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: input row %zu: time %g: table times must be "
                          "finite and strictly increasing",
                          who, k, in->times[k]);
      }
      for (size_t j = 0; j < m; ++j) {
        if (!isfinite(in->values[k * m + j])) {
          return kiwi__fail(err, KIWI_EARG,
                            "%s: input row %zu: u_%zu is not finite", who, k,
                            j + 1);
        }
      }
    }
    return KIWI_OK;
  case KIWI_INPUT_CALLBACK:
    if (in->callback == NULL) {
      return kiwi__fail(err, KIWI_EARG, "%s: input->callback is NULL", who);
    }
    for (size_t k = 0; k < in->break_count; ++k) {
      if (in->breaks == NULL || !isfinite(in->breaks[k]) ||
          (k > 0 && !(in->breaks[k] > in->breaks[k - 1]))) {
        return kiwi__fail(err, KIWI_EARG,
                          "%s: input->breaks must be finite and strictly "
                          "increasing",
                          who);
      }
    }
    return KIWI_OK;
  }
  return kiwi__fail(err, KIWI_EARG, "%s: input->kind = %d is not a kind", who,
                    (int)in->kind);
}

int kiwi__input_at(const kiwi_input *in, size_t m, double t, double *u) {
  kiwi__sim s;
  memset(&s, 0, sizeof s);
  s.input = in;
  s.m = m;
  return kiwi__input(&s, t, 0, u);
}

static int kiwi__check(size_t m, const kiwi_input *in, const double *t,
                       size_t count, const kiwi_sim_options *opt,
                       const char *who, kiwi_error *err) {
  if (in == NULL || t == NULL) {
    return kiwi__fail(err, KIWI_EARG, "%s: %s is NULL", who,
                      in == NULL ? "input" : "t");
  }
  int status = kiwi__check_input(m, in, who, err);
  if (status == KIWI_OK) {
    status = kiwi__check_sim_options(opt, who, err);
  }
  if (status != KIWI_OK) {
    return status;
  }
  if (count == 0) {
    return kiwi__fail(err, KIWI_EARG, "%s: no output times", who);
  }
  for (size_t k = 0; k < count; ++k) {
    if (!isfinite(t[k]) || (k > 0 && !(t[k] > t[k - 1]))) {
      return kiwi__fail(err, KIWI_EARG,
                        "%s: t[%zu] = %g: output times must be finite and "
                        "strictly increasing",
                        who, k, t[k]);
    }
  }
  return KIWI_OK;
}

/*
 * Two times this close are one event. CVODE refuses a target within
 * 2 uround max(|t|, |tout|) of its time (CV_TOO_CLOSE), and a decimal grid
 * puts output times one ulp beside table times (9 x 0.001 is one ulp above
 * 0.009): such a pair is integrated as the single instant it means.
 */
static double kiwi__resolution(double a, double b) {
  return 8.0 * DBL_EPSILON * fmax(fabs(a), fabs(b));
}

/* The next discontinuity after t, as one event with anything within
 * rounding of t (which is then taken to be at t), or INFINITY. Binary
 * search: tables of millions of rows cost log time a piece. */
static double kiwi__next_break(const kiwi_input *in, double t) {
  const double *list = in->kind == KIWI_INPUT_CALLBACK ? in->breaks : in->times;
  size_t count = in->kind == KIWI_INPUT_CALLBACK
                     ? in->break_count
                     : (in->kind == KIWI_INPUT_CONSTANT ? 0 : in->count);
  size_t lo = 0, hi = count; /* the first k with list[k] > t + resolution */
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (list[mid] - t <= kiwi__resolution(t, list[mid])) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo < count ? list[lo] : (double)INFINITY;
}

/* The table row that holds on a piece starting at t: a time within
 * rounding after t counts as t. */
static size_t kiwi__piece_row(const kiwi_input *in, double t) {
  size_t k = kiwi__row_at(in, t);
  while (k + 1 < in->count &&
         in->times[k + 1] - t <= kiwi__resolution(t, in->times[k + 1])) {
    ++k;
  }
  return k;
}

/* KIWI_ESTOPPED for a callback that asked to stop (< 0), KIWI_EARG for one
 * that gave a value that is not finite (-2 here). */
static int kiwi__callback_failure(int callback_status, double t,
                                  const char *who, kiwi_error *err) {
  if (callback_status == -2) {
    return kiwi__fail(err, KIWI_EARG,
                      "%s: the input callback failed at t = %.17g s (a value "
                      "is not finite)",
                      who, t);
  }
  return kiwi__fail(err, KIWI_ESTOPPED,
                    "%s: the input callback asked to stop at t = %.17g s (it "
                    "returned %d)",
                    who, t, callback_status);
}

static int kiwi__cvode_fail(kiwi__sim *s, long flag, double t, const char *who,
                            kiwi_error *err) {
  if (s->callback_status != 0) {
    return kiwi__callback_failure(s->callback_status, s->callback_time, who,
                                  err);
  }
  return kiwi__cvode_error(&s->cvode, flag, t, who, err);
}

/* y(t_k) = g(u(t_k)) for a plant without states. */
static int kiwi__static_outputs(const kiwi__plant *plant,
                                const kiwi_input *input, const double *t,
                                size_t count, double *y, const char *who,
                                kiwi_error *err) {
  kiwi__sim s;
  memset(&s, 0, sizeof s);
  s.plant = plant;
  s.input = input;
  s.m = plant->m;
  s.u = malloc((plant->m + 1) * sizeof(double));
  if (s.u == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu inputs", who,
                      plant->m);
  }
  int status = KIWI_OK;
  for (size_t k = 0; k < count; ++k) {
    if (kiwi__input(&s, t[k], 0, s.u) != 0) {
      status = kiwi__callback_failure(s.callback_status, t[k], who, err);
      break;
    }
    plant->output(plant->model, NULL, s.u, y + k * plant->p);
  }
  free(s.u);
  return status;
}

/* The arguments of kiwi__simulate_plant and its buffers' sizes (a size
 * query answered through *answered, its answer the return value). */
static int kiwi__simulate_check(const kiwi__plant *plant,
                                const kiwi_input *input, const double *t,
                                size_t count, const kiwi_sim_options *opt,
                                const double *y, size_t y_capacity,
                                const double *x, size_t x_capacity,
                                int *answered, const char *who,
                                kiwi_error *err) {
  *answered = 0;
  int status = kiwi__check(plant->m, input, t, count, opt, who, err);
  if (status != KIWI_OK) {
    return status;
  }
  int overflow = 0;
  size_t y_needed = kiwi__size_mul(count, plant->p, &overflow);
  size_t x_needed = kiwi__size_mul(count, plant->n, &overflow);
  if (KIWI__IS_SIZE_QUERY(y, y_capacity)) {
    *answered = 1;
    return kiwi__size_answer(y_needed, overflow, who, err);
  }
  status =
      kiwi__check_buffer(y, y_capacity, y_needed, "y", "doubles", who, err);
  if (status == KIWI_OK && x != NULL) {
    status =
        kiwi__check_buffer(x, x_capacity, x_needed, "x", "doubles", who, err);
  }
  return status;
}

/* The outputs of one piece of the input, up to its end: every t[*next]
 * not after end (one within rounding of the end is that instant), the
 * state advanced to each; *now follows the integration. */
static int kiwi__simulate_piece(kiwi__sim *s, const double *t, size_t count,
                                double end, size_t *next, double *now,
                                double *xv, double *y, double *x,
                                const char *who, kiwi_error *err) {
  const kiwi__plant *plant = s->plant;
  size_t n = plant->n, m = plant->m, p = plant->p;
  while (*next < count && t[*next] <= end + kiwi__resolution(end, t[*next])) {
    int at_end = fabs(t[*next] - end) <= kiwi__resolution(end, t[*next]);
    double target = at_end ? end : t[*next];
    if (target - *now > kiwi__resolution(*now, target)) {
      double reached = *now;
      int flag = kiwi__cvode_advance(&s->cvode, target, &reached);
      if (flag < 0) {
        return kiwi__cvode_fail(s, flag, reached, who, err);
      }
      *now = target;
    }
    double *u_out = s->u + m;
    /* u is right-continuous: an output at a jump sees the new value */
    if (kiwi__input(s, at_end ? fmax(end, t[*next]) : t[*next], 0, u_out) !=
        0) {
      return kiwi__cvode_fail(s, CV_RHSFUNC_FAIL, t[*next], who, err);
    }
    plant->output(plant->model, xv, u_out, y + *next * p);
    if (x != NULL) {
      memcpy(x + *next * n, xv, n * sizeof(double));
    }
    ++*next;
  }
  return KIWI_OK;
}

int kiwi__simulate_plant(const kiwi__plant *plant, const double *x0,
                         const kiwi_input *input, const double *t, size_t count,
                         const kiwi_sim_options *options, double *y,
                         size_t y_capacity, double *x, size_t x_capacity,
                         const char *who, kiwi_error *err) {
  kiwi_sim_options defaults = KIWI_SIM_OPTIONS_INIT;
  const kiwi_sim_options *opt = options != NULL ? options : &defaults;
  int answered = 0;
  int status = kiwi__simulate_check(plant, input, t, count, opt, y, y_capacity,
                                    x, x_capacity, &answered, who, err);
  if (status != KIWI_OK || answered) {
    return status;
  }
  size_t n = plant->n, m = plant->m;
  if (n == 0) { /* a static gain: nothing to integrate */
    return kiwi__static_outputs(plant, input, t, count, y, who, err);
  }
  kiwi__sim s;
  memset(&s, 0, sizeof s);
  s.plant = plant;
  s.input = input;
  s.n = n;
  s.m = m;
  /* the rhs's inputs, then the outputs' (at least one, for m = 0) */
  s.u = malloc((2 * m + 1) * sizeof(double));
  if (s.u == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "%s: cannot allocate %zu inputs", who,
                      m);
  }
  kiwi__plant_binding binding = {plant, s.u, kiwi__piece_input, &s};
  s.binding = binding;
  status = kiwi__cvode_open(&s.cvode, n, plant->nnz, kiwi__plant_rhs,
                            kiwi__plant_jacobian, &s.binding, opt, t[0], x0,
                            who, err);
  void *cvode = s.cvode.mem;
  N_Vector state = s.cvode.state;
  double *xv = state != NULL ? N_VGetArrayPointer(state) : NULL;
  /* the first output: the initial state */
  if (status == KIWI_OK) {
    if (kiwi__input(&s, t[0], 0, s.u) != 0) {
      status = kiwi__cvode_fail(&s, CV_RHSFUNC_FAIL, t[0], who, err);
    } else {
      plant->output(plant->model, xv, s.u, y);
      if (x != NULL) {
        memcpy(x, xv, n * sizeof(double));
      }
    }
  }
  size_t next = 1;
  double now = t[0];
  while (status == KIWI_OK && next < count) {
    /* the piece [now, end]: up to the next discontinuity or the last time */
    double end = fmin(kiwi__next_break(input, now), t[count - 1]);
    s.piece_start = now;
    s.piece_end = end;
    if (input->kind == KIWI_INPUT_HOLD || input->kind == KIWI_INPUT_LINEAR) {
      s.row = kiwi__piece_row(input, now);
    }
    if (now > t[0] && CVodeReInit(cvode, now, state) != CV_SUCCESS) {
      status = kiwi__fail(err, KIWI_ENUMERIC, "%s: CVodeReInit failed", who);
      break;
    }
    (void)CVodeSetStopTime(cvode, end);
    status = kiwi__simulate_piece(&s, t, count, end, &next, &now, xv, y, x, who,
                                  err);
    if (status == KIWI_OK && end - now > kiwi__resolution(now, end)) {
      /* on to the discontinuity */
      double reached = now;
      int flag = kiwi__cvode_advance(&s.cvode, end, &reached);
      if (flag < 0) {
        status = kiwi__cvode_fail(&s, flag, reached, who, err);
      }
    }
    now = end; /* the state is there, to rounding */
  }
  kiwi__cvode_close(&s.cvode);
  free(s.u);
  return status;
}
