/*
 * A sweep's samples (kiwi/sweep.h): each one's parameters drawn from the
 * counter-based generator by (seed, sample), its model and its metrics;
 * and a run of many on threads that claim samples one at a time, the rows
 * handed on in sample order a chunk at a time.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/error.h"
#include "kiwi/blas.h"
#include "kiwi/model.h"
#include "sweep/counter_rng.h"
#include "sweep/metrics.h"
#include "sweep/sweep_internal.h"

#define KIWI__SWEEP_CHUNK_PER_THREAD 256u

int kiwi_sweep_options_init(kiwi_sweep_options *options, unsigned version) {
  static const kiwi_sweep_options defaults = KIWI_SWEEP_OPTIONS_INIT;
  return kiwi__init_versioned(options, &defaults, sizeof defaults, version,
                              KIWI_SWEEP_OPTIONS_VERSION, "kiwi_sweep_options",
                              "kiwi_sweep_options_init");
}

/* Parameter k's value in sample i (SI). */
static double kiwi__draw_value(const kiwi_sweep *s, size_t k, uint64_t i) {
  const kiwi__vary *d = &s->vary[k];
  switch (d->draw) {
  case KIWI__DRAW_GRID:
    return d->values[(i / s->draws / d->stride) % d->count];
  case KIWI__DRAW_UNIFORM: {
    double u[2];
    kiwi__uniform2(s->seed, i, (uint32_t)k, u);
    /* b - a overflows for [-1e308, 1e308]: then a (1 - u) + b u (not
     * always, so that the draws of every other range stay what they
     * were, bit for bit) */
    double width = d->b - d->a;
    return isfinite(width) ? d->a + width * u[0]
                           : d->a * (1.0 - u[0]) + d->b * u[0];
  }
  case KIWI__DRAW_NORMAL:
    return d->a + d->b * kiwi__normal(s->seed, i, (uint32_t)k);
  default:
    return d->base * (1.0 + d->a * kiwi__normal(s->seed, i, (uint32_t)k));
  }
}

/* The metrics of the parameters p into out (column_count - vary_count). */
static int kiwi__sample_metrics(const kiwi_sweep *s, const kiwi_params *p,
                                uint64_t sample, double *out, kiwi_error *err) {
  kiwi_lti *model = NULL;
  int status = kiwi_model_create(&model, p, err);
  if (status == KIWI_OK && s->metrics != 0) {
    status = kiwi__metrics_compute(s->metrics, model, out, err);
  }
  /* the metrics of the parameters, after the model's own (bit order) */
  size_t at = 0;
  for (unsigned bit = 1; bit <= KIWI__METRIC_STEP; bit <<= 1) {
    const char *const *names = NULL;
    at += (s->metrics & bit) ? kiwi__metric_columns(bit, &names) : 0;
  }
  if (status == KIWI_OK && (s->metrics & KIWI__METRIC_VALIDATE)) {
    status = kiwi__validate_metric(p, s->data, out + at, err);
    at += 2;
  }
  if (status == KIWI_OK && (s->metrics & KIWI__METRIC_MARGIN)) {
    status = kiwi__margin_metric(p, model, out + at, err);
  }
  at = s->builtin_columns; /* the caller's metrics after them */
  for (size_t u = 0; status == KIWI_OK && u < s->user_count; ++u) {
    status = s->user[u].fn(p, model, sample, out + at, s->user[u].count,
                           s->user[u].user);
    at += s->user[u].count;
  }
  kiwi_lti_free(model);
  return status;
}

int kiwi_sweep_draw(const kiwi_sweep *sweep, uint64_t sample, double *values,
                    size_t capacity, kiwi_error *err) {
  const char *who = "kiwi_sweep_draw";
  KIWI__REQUIRE(sweep, who, err);
  KIWI__REQUIRE(values, who, err);
  if (sample >= sweep->total) {
    return kiwi__fail(err, KIWI_EARG, "%s: sample %llu: the sweep has %llu",
                      who, (unsigned long long)sample,
                      (unsigned long long)sweep->total);
  }
  if (capacity < sweep->vary_count) {
    return kiwi__fail(err, KIWI_ESIZE,
                      "%s: capacity %zu: the sweep varies %zu parameters", who,
                      capacity, sweep->vary_count);
  }
  for (size_t k = 0; k < sweep->vary_count; ++k) {
    values[k] = kiwi__draw_value(sweep, k, sample);
  }
  return KIWI_OK;
}

int kiwi_sweep_sample(const kiwi_sweep *sweep, uint64_t sample, double *values,
                      size_t capacity, int *sample_status, kiwi_error *err) {
  const char *who = "kiwi_sweep_sample";
  KIWI__REQUIRE(sweep, who, err);
  KIWI__REQUIRE(values, who, err);
  KIWI__REQUIRE(sample_status, who, err);
  if (sample >= sweep->total) {
    return kiwi__fail(err, KIWI_EARG, "%s: sample %llu: the sweep has %llu",
                      who, (unsigned long long)sample,
                      (unsigned long long)sweep->total);
  }
  if (capacity < sweep->column_count) {
    return kiwi__fail(err, KIWI_ESIZE, "%s: capacity %zu: a row has %zu values",
                      who, capacity, sweep->column_count);
  }
  kiwi_params *p = NULL;
  int status = kiwi_params_copy(&p, sweep->base, err);
  if (status != KIWI_OK) {
    return status;
  }
  int own = KIWI_OK;
  for (size_t k = 0; k < sweep->vary_count; ++k) {
    values[k] = kiwi__draw_value(sweep, k, sample);
    if (own == KIWI_OK) {
      own = kiwi_params_set(p, sweep->vary[k].name, values[k], NULL);
    }
  }
  double *metrics = values + sweep->vary_count;
  if (own == KIWI_OK) {
    own = kiwi__sample_metrics(sweep, p, sample, metrics, NULL);
  }
  if (own != KIWI_OK) { /* the sample failed, not the call */
    for (size_t k = sweep->vary_count; k < sweep->column_count; ++k) {
      values[k] = (double)NAN;
    }
  }
  *sample_status = own;
  kiwi_params_free(p);
  return KIWI_OK;
}

/* One chunk of a run: samples [begin, end), claimed one at a time. */
typedef struct kiwi__chunk {
  const kiwi_sweep *sweep;
  uint64_t begin, end;
  atomic_uint_fast64_t next;
  double *rows;
  int *status;
  atomic_int failed; /* a call went wrong (memory): the first status */
} kiwi__chunk;

static void *kiwi__chunk_work(void *arg) {
  kiwi__chunk *c = arg;
  size_t cols = c->sweep->column_count;
  for (;;) {
    uint64_t i = atomic_fetch_add(&c->next, 1);
    if (i >= c->end) {
      break;
    }
    uint64_t k = i - c->begin;
    int status = kiwi_sweep_sample(c->sweep, i, c->rows + k * cols, cols,
                                   &c->status[k], NULL);
    if (status != KIWI_OK) {
      int none = KIWI_OK;
      atomic_compare_exchange_strong(&c->failed, &none, status);
    }
  }
  return NULL;
}

static size_t kiwi__threads(size_t asked) {
  if (!kiwi_blas_thread_safe()) {
    return 1; /* a single-threaded OpenBLAS: one call at a time */
  }
  if (asked > 0) {
    return asked < KIWI_SWEEP_MAX_THREADS ? asked : KIWI_SWEEP_MAX_THREADS;
  }
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  return cores > 0 ? (size_t)cores : 1;
}

/* The chunk on `threads` threads (this one among them). */
static int kiwi__chunk_run(kiwi__chunk *c, size_t threads, kiwi_error *err) {
  pthread_t *tid = malloc(threads * sizeof *tid);
  if (tid == NULL) {
    return kiwi__fail(err, KIWI_ENOMEM, "kiwi_sweep_run: out of memory");
  }
  size_t started = 0;
  while (started + 1 < threads &&
         pthread_create(&tid[started], NULL, kiwi__chunk_work, c) == 0) {
    ++started; /* fewer threads than asked when the system refuses more */
  }
  kiwi__chunk_work(c);
  for (size_t t = 0; t < started; ++t) {
    pthread_join(tid[t], NULL);
  }
  free(tid);
  int failed = atomic_load(&c->failed);
  return failed == KIWI_OK ? KIWI_OK
                           : kiwi__fail(err, failed,
                                        "kiwi_sweep_run: a sample's "
                                        "computation failed: %s",
                                        kiwi_status_text(failed));
}

int kiwi_sweep_run(const kiwi_sweep *sweep, const kiwi_sweep_options *options,
                   kiwi_sweep_row_fn on_row, void *user, kiwi_error *err) {
  const char *who = "kiwi_sweep_run";
  KIWI__REQUIRE(sweep, who, err);
  KIWI__REQUIRE(on_row, who, err);
  kiwi_sweep_options o = KIWI_SWEEP_OPTIONS_INIT;
  if (options != NULL) {
    int status =
        kiwi__check_version(options->version, KIWI_SWEEP_OPTIONS_VERSION,
                            "kiwi_sweep_options", who, err);
    if (status != KIWI_OK) {
      return status;
    }
    o = *options;
  }
  if (o.first > sweep->total) {
    return kiwi__fail(err, KIWI_EARG, "%s: first %llu: the sweep has %llu", who,
                      (unsigned long long)o.first,
                      (unsigned long long)sweep->total);
  }
  uint64_t end = o.count == 0 || o.count > sweep->total - o.first
                     ? sweep->total
                     : o.first + o.count;
  size_t threads = kiwi__threads(o.threads);
  size_t chunk = o.chunk > 0 ? o.chunk : KIWI__SWEEP_CHUNK_PER_THREAD * threads;
  size_t cols = sweep->column_count;
  if (chunk > end - o.first) { /* no larger than the run */
    chunk = end - o.first > 0 ? (size_t)(end - o.first) : 1;
  }
  if (chunk > (SIZE_MAX / sizeof(double) - 1) / (cols > 0 ? cols : 1)) {
    return kiwi__fail(err, KIWI_ENOMEM,
                      "%s: chunk %zu of %zu columns: more than memory can "
                      "address",
                      who, chunk, cols);
  }
  double *rows = malloc((chunk * cols + 1) * sizeof(double));
  int *statuses = malloc(chunk * sizeof(int));
  int status =
      rows != NULL && statuses != NULL
          ? KIWI_OK
          : kiwi__fail(err, KIWI_ENOMEM, "%s: out of memory for a chunk of %zu",
                       who, chunk);
  for (uint64_t begin = o.first; status == KIWI_OK && begin < end;
       begin += chunk) {
    kiwi__chunk c;
    c.sweep = sweep;
    c.begin = begin;
    c.end = end - begin > chunk ? begin + chunk : end;
    atomic_init(&c.next, begin);
    c.rows = rows;
    c.status = statuses;
    atomic_init(&c.failed, KIWI_OK);
    status = kiwi__chunk_run(&c, threads, err);
    for (uint64_t i = begin; status == KIWI_OK && i < c.end; ++i) {
      if (on_row(i, statuses[i - begin], rows + (i - begin) * cols, cols,
                 user) != 0) {
        status = kiwi__fail(err, KIWI_ESTOPPED,
                            "%s: stopped by on_row at sample %llu", who,
                            (unsigned long long)i);
      }
    }
  }
  free(rows);
  free(statuses);
  return status;
}
