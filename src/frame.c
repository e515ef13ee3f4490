/* frame.c - one frame on the renderer's pool: the thread slots, the
 * framebuffer, the packet lists and the tile schedule (kept from frame to
 * frame), the phases and the statistics.
 *
 * Standard mode: tiles through one atomic counter.  Hybrid mode: Phase I
 * (each thread builds the lists of its own band of packet rows), the tile
 * weights and groups, then Phase II under the chosen schedule.  Every job
 * checks the cancel flag before each tile, and Phase I every 1024 BONO
 * nodes, so a cancel takes effect within one tile's work.                   */
#include "render_internal.h"

#include <stdlib.h>
#include <string.h>

static int cancelled(const isocast__frame *f) { return __atomic_load_n(f->cancel, __ATOMIC_RELAXED); }

uint32_t isocast__frame_tiles_done(const isocast__frame *f)
{
    return __atomic_load_n(&f->tiles_done, __ATOMIC_RELAXED);
}

void isocast__frame_progress(isocast__frame *f, int force)
{
    uint32_t done = isocast__frame_tiles_done(f), total = f->plan.tiles_total;
    if (!f->progress) return;
    if (force ? f->last_progress >= total : done - f->last_progress < (total + 31u) / 32u) return;
    f->last_progress = force ? total : done;
    f->progress(f->progress_ctx);
}

/* A thread's trace context: the plan's template with the thread's counters. */
static void thread_ctx(const isocast__frame *f, isocast__slot *slot, isocast__trace_ctx *ctx)
{
    *ctx = f->plan.trace;
    ctx->count = &slot->count;
}

/* One tile, and its progress (worker 0 reports). */
static void do_tile(isocast__frame *f, isocast__trace_ctx *ctx, isocast__slot *slot, uint32_t thread, uint32_t tile)
{
    isocast__cast_tile(f, ctx, slot, f->plan.mode == ISOCAST_MODE_HYBRID ? f->listed + (size_t)thread * f->plan.k : NULL,
                       tile);
    __atomic_fetch_add(&f->tiles_done, 1u, __ATOMIC_RELEASE);
    if (thread == 0) isocast__frame_progress(f, 0);
}

/* One tile at a time through an atomic counter (standard mode, and the
 * hybrid DYNAMIC schedule). */
static void tiles_job(void *p, uint32_t thread)
{
    isocast__frame *f = (isocast__frame *)p;
    isocast__slot *slot = &f->slots[thread];
    isocast__trace_ctx ctx;
    double t0 = isocast__now_ms();
    thread_ctx(f, slot, &ctx);
    while (!cancelled(f)) {
        uint32_t tile = __atomic_fetch_add(&f->next_tile, 1u, __ATOMIC_RELAXED);
        if (tile >= f->plan.tiles_total) break;
        do_tile(f, &ctx, slot, thread, tile);
        slot->tasks++;
    }
    slot->phase2_ms = isocast__now_ms() - t0;
}

/* Hybrid Phase I: thread i builds the lists of its own band of packet rows. */
static void phase1_job(void *p, uint32_t thread)
{
    isocast__frame *f = (isocast__frame *)p;
    isocast__slot *slot = &f->slots[thread];
    uint32_t threads = isocast__pool_size(f->pool), ph = f->lists.ph;
    uint32_t row0 = (uint32_t)((uint64_t)ph * thread / threads), row1 = (uint32_t)((uint64_t)ph * (thread + 1) / threads);
    isocast__phase1 p1;
    double t0 = isocast__now_ms();
    isocast__phase1_setup(&p1, f->index, &f->plan.cam, &f->plan.trace, &f->lists, f->plan.half_blocks,
                          f->plan.small_nodes);
    p1.cancel = f->cancel;
    isocast__phase1_run(&p1, row0, row1);
    slot->nodes_visited = p1.nodes_visited;
    slot->blocks_projected = p1.blocks_projected;
    slot->nodes_listed = p1.nodes_listed;
    slot->phase1_ms = isocast__now_ms() - t0;
}

/* Hybrid Phase II: groups of Z-ordered tiles taken through one atomic counter. */
static void groups_job(void *p, uint32_t thread)
{
    isocast__frame *f = (isocast__frame *)p;
    isocast__slot *slot = &f->slots[thread];
    const isocast__schedule *s = &f->sched;
    isocast__trace_ctx ctx;
    double t0 = isocast__now_ms();
    thread_ctx(f, slot, &ctx);
    while (!cancelled(f)) {
        uint32_t g = __atomic_fetch_add(&f->next_group, 1u, __ATOMIC_RELAXED), i;
        if (g >= s->ngroups) break;
        for (i = g ? s->group_end[g - 1] : 0; i < s->group_end[g] && !cancelled(f); i++)
            do_tile(f, &ctx, slot, thread, s->order[i]);
        slot->tasks++;
    }
    slot->phase2_ms = isocast__now_ms() - t0;
}

/* Baseline: thread i renders its own contiguous band of tile rows, no sharing. */
static void static_job(void *p, uint32_t thread)
{
    isocast__frame *f = (isocast__frame *)p;
    isocast__slot *slot = &f->slots[thread];
    const isocast__plan *pl = &f->plan;
    uint32_t threads = isocast__pool_size(f->pool), ty;
    uint32_t y0 = (uint32_t)((uint64_t)pl->tiles_y * thread / threads);
    uint32_t y1 = (uint32_t)((uint64_t)pl->tiles_y * (thread + 1) / threads);
    isocast__trace_ctx ctx;
    double t0 = isocast__now_ms();
    thread_ctx(f, slot, &ctx);
    for (ty = y0; ty < y1 && !cancelled(f); ty++) {
        uint32_t tx;
        for (tx = 0; tx < pl->tiles_x && !cancelled(f); tx++) do_tile(f, &ctx, slot, thread, ty * pl->tiles_x + tx);
        slot->tasks++;
    }
    slot->phase2_ms = isocast__now_ms() - t0;
}

/* The pool, the slots, the framebuffer, and in hybrid mode the lists and tiles. */
static isocast_status prepare(isocast__frame *f)
{
    const isocast__plan *p = &f->plan;
    isocast_status st;
    if (!f->pool || isocast__pool_size(f->pool) != p->threads) {
        isocast__pool_destroy(f->pool);
        f->pool = NULL;
        if ((st = isocast__pool_create(&f->pool, p->threads)) != ISOCAST_OK) return st;
    }
    if (f->num_slots < p->threads) {
        isocast__slot *ns = (isocast__slot *)realloc(f->slots, p->threads * sizeof *ns);
        if (!ns) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "thread statistics");
        f->slots = ns;
        f->num_slots = p->threads;
    }
    memset(f->slots, 0, f->num_slots * sizeof *f->slots);
    st = isocast__fb_resize(&f->fb, p->width, p->height, p->channels);
    if (st != ISOCAST_OK) return st;
    f->next_tile = f->tiles_done = f->last_progress = f->next_group = 0;
    if (p->mode != ISOCAST_MODE_HYBRID) return ISOCAST_OK;
    st = isocast__lists_reserve(&f->lists, p->width, p->height, p->packet, p->k);
    if (st == ISOCAST_OK) st = isocast__schedule_tiles(&f->sched, p->tiles_x, p->tiles_y, p->curve);
    if (st == ISOCAST_OK && f->listed_capacity < (size_t)p->threads * p->k) {
        isocast__listed *l = (isocast__listed *)realloc(f->listed, (size_t)p->threads * p->k * sizeof *l);
        if (!l) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "decoded packet lists");
        f->listed = l;
        f->listed_capacity = (size_t)p->threads * p->k;
    }
    return st;
}

static void collect_stats(isocast__frame *f, uint32_t threads)
{
    isocast_frame_stats *fs = &f->stats;
    uint32_t i;
    fs->size = sizeof *fs;
    fs->width = f->plan.width;
    fs->height = f->plan.height;
    fs->num_threads = threads;
    fs->render_mode = (uint32_t)f->plan.mode;
    fs->hybrid_k = f->plan.mode == ISOCAST_MODE_HYBRID ? f->plan.k : 0;
    for (i = 0; i < threads; i++) {
        const isocast__slot *t = &f->slots[i];
        fs->rays_cast += t->count.rays;
        fs->traversal_steps += t->count.steps;
        fs->cells_tested += t->count.cells;
        fs->hits += t->count.hits;
        fs->misses += t->count.misses;
        fs->bono_nodes_visited += t->nodes_visited;
        fs->blocks_projected += t->blocks_projected;
        fs->nodes_listed += t->nodes_listed;
        fs->miss_after_partial += t->hybrid.miss_after_partial;
        fs->miss_after_full += t->hybrid.miss_after_full;
        fs->resumed += t->hybrid.resumed;
        fs->evaluations += t->count.evals;
    }
}

static void run_hybrid(isocast__frame *f, uint32_t threads)
{
    double t0 = isocast__now_ms(), t1, t2;
    uint64_t counts[3] = {0, 0, 0};
    isocast__pool_run(f->pool, phase1_job, f);
    t1 = isocast__now_ms();
    if (!cancelled(f)) {
        isocast__schedule_weigh(&f->sched, &f->lists, f->plan.tile, counts);
        isocast__schedule_groups(&f->sched, threads);
    }
    t2 = isocast__now_ms();
    if (!cancelled(f))
        isocast__pool_run(f->pool, f->plan.schedule == ISOCAST_SCHEDULE_STATIC ? static_job
                                   : f->plan.schedule == ISOCAST_SCHEDULE_DYNAMIC ? tiles_job : groups_job, f);
    f->stats.lists_empty = counts[0];
    f->stats.lists_partial = counts[1];
    f->stats.lists_full = counts[2];
    f->stats.time_phase1_ms = t1 - t0;
    f->stats.time_schedule_ms = t2 - t1;
    f->stats.time_phase2_ms = isocast__now_ms() - t2;
}

isocast_status isocast__frame_run(isocast__frame *f)
{
    isocast_status st = prepare(f);
    uint32_t threads = f->pool ? isocast__pool_size(f->pool) : 0;
    memset(&f->stats, 0, sizeof f->stats);
    if (st != ISOCAST_OK) return st;
    if (f->plan.mode == ISOCAST_MODE_HYBRID) {
        run_hybrid(f, threads);
    } else {
        double t0 = isocast__now_ms();
        isocast__pool_run(f->pool, tiles_job, f);
        f->stats.time_phase2_ms = isocast__now_ms() - t0;
    }
    collect_stats(f, threads);
    if (cancelled(f)) return isocast__fail(ISOCAST_ERR_CANCELLED, "the frame was cancelled");
    /* the throttled events may have missed the end (thread 0 may even have
     * had no tile): a finished frame always reports 100% once */
    isocast__frame_progress(f, 1);
    return ISOCAST_OK;
}

void isocast__frame_thread_stats(const isocast__frame *f, uint32_t thread, isocast_thread_stats *ts)
{
    const isocast__slot *t = &f->slots[thread];
    memset(ts, 0, sizeof *ts);
    ts->size = sizeof *ts;
    ts->rays_cast = t->count.rays;
    ts->traversal_steps = t->count.steps;
    ts->cells_tested = t->count.cells;
    ts->hits = t->count.hits;
    ts->tasks = t->tasks;
    ts->blocks_projected = t->blocks_projected;
    ts->time_phase1_ms = t->phase1_ms;
    ts->time_phase2_ms = t->phase2_ms;
}

void isocast__frame_free(isocast__frame *f)
{
    isocast__pool_destroy(f->pool);
    isocast__lists_free(&f->lists);
    isocast__schedule_free(&f->sched);
    isocast__fb_free(&f->fb);
    free(f->slots);
    free(f->listed);
    memset(f, 0, sizeof *f);
}
