/* pool.c - a persistent pthread pool (one job at a time, caller takes part)
 * and a one-shot parallel loop for the builders. */
#include "isocast_internal.h"

#include <pthread.h>
#include <stdlib.h>

struct isocast__pool {
    uint32_t        size;          /* threads including the caller */
    pthread_t      *threads;       /* size - 1 workers */
    pthread_mutex_t lock;
    pthread_cond_t  start, done;
    uint64_t        generation;    /* bumped for each job */
    uint32_t        pending;       /* workers still running the current job */
    int             quit;
    isocast__job_fn fn;
    void           *ctx;
};

typedef struct { isocast__pool *pool; uint32_t index; } worker_arg;

static void *worker_main(void *p)
{
    worker_arg *arg = (worker_arg *)p;
    isocast__pool *pool = arg->pool;
    uint32_t index = arg->index;
    uint64_t seen = 0;
    free(arg);
    pthread_mutex_lock(&pool->lock);
    for (;;) {
        while (!pool->quit && pool->generation == seen)
            pthread_cond_wait(&pool->start, &pool->lock);
        if (pool->quit) break;
        seen = pool->generation;
        pthread_mutex_unlock(&pool->lock);
        pool->fn(pool->ctx, index);
        pthread_mutex_lock(&pool->lock);
        if (--pool->pending == 0) pthread_cond_signal(&pool->done);
    }
    pthread_mutex_unlock(&pool->lock);
    return NULL;
}

isocast_status isocast__pool_create(isocast__pool **out, uint32_t num_threads)
{
    isocast__pool *p;
    uint32_t i;
    *out = NULL;
    if (num_threads < 1) num_threads = 1;
    p = (isocast__pool *)calloc(1, sizeof *p);
    if (!p) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "thread pool");
    p->threads = (pthread_t *)calloc(num_threads, sizeof *p->threads);
    if (!p->threads) { free(p); return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "thread pool"); }
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->start, NULL);
    pthread_cond_init(&p->done, NULL);
    p->size = 1;
    for (i = 1; i < num_threads; i++) {
        worker_arg *arg = (worker_arg *)malloc(sizeof *arg);
        if (!arg) break;
        arg->pool = p;
        arg->index = i;
        if (pthread_create(&p->threads[i - 1], NULL, worker_main, arg) != 0) { free(arg); break; }
        p->size++;
    }
    if (p->size != num_threads) {
        isocast__pool_destroy(p);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "could not start %u threads", num_threads);
    }
    *out = p;
    return ISOCAST_OK;
}

uint32_t isocast__pool_size(const isocast__pool *p) { return p->size; }

void isocast__pool_run(isocast__pool *p, isocast__job_fn fn, void *ctx)
{
    pthread_mutex_lock(&p->lock);
    p->fn = fn;
    p->ctx = ctx;
    p->pending = p->size - 1;
    p->generation++;
    pthread_cond_broadcast(&p->start);
    pthread_mutex_unlock(&p->lock);
    fn(ctx, 0);
    pthread_mutex_lock(&p->lock);
    while (p->pending) pthread_cond_wait(&p->done, &p->lock);
    pthread_mutex_unlock(&p->lock);
}

void isocast__pool_destroy(isocast__pool *p)
{
    uint32_t i;
    if (!p) return;
    pthread_mutex_lock(&p->lock);
    p->quit = 1;
    pthread_cond_broadcast(&p->start);
    pthread_mutex_unlock(&p->lock);
    for (i = 1; i < p->size; i++) pthread_join(p->threads[i - 1], NULL);
    pthread_cond_destroy(&p->done);
    pthread_cond_destroy(&p->start);
    pthread_mutex_destroy(&p->lock);
    free(p->threads);
    free(p);
}

/* ---- one-shot parallel loop: chunks handed out through an atomic counter ---- */
typedef struct {
    isocast__range_fn fn;
    void    *ctx;
    uint64_t n, chunk, next;
} loop_ctx;

static void loop_job(void *p, uint32_t index)
{
    loop_ctx *c = (loop_ctx *)p;
    ISOCAST_UNUSED(index);
    for (;;) {
        uint64_t b = __atomic_fetch_add(&c->next, c->chunk, __ATOMIC_RELAXED);
        if (b >= c->n) break;
        c->fn(c->ctx, b, b + c->chunk < c->n ? b + c->chunk : c->n);
    }
}

isocast_status isocast__parallel_for(uint64_t n, uint32_t num_threads, isocast__range_fn fn, void *ctx)
{
    isocast__pool *pool;
    isocast_status st;
    loop_ctx c;
    if (num_threads == 0) num_threads = isocast__online_cpus();
    if ((uint64_t)num_threads > n) num_threads = n ? (uint32_t)n : 1;
    c.fn = fn; c.ctx = ctx; c.n = n; c.next = 0;
    c.chunk = n / ((uint64_t)num_threads * 16u);
    if (c.chunk < 1) c.chunk = 1;
    if (num_threads == 1) { if (n) fn(ctx, 0, n); return ISOCAST_OK; }
    st = isocast__pool_create(&pool, num_threads);
    if (st != ISOCAST_OK) return st;
    isocast__pool_run(pool, loop_job, &c);
    isocast__pool_destroy(pool);
    return ISOCAST_OK;
}
