/* renderer.c - the renderer handle: the lock, the coordinator thread, the
 * staged settings, frame ids and statuses, the frame callback.  The only
 * file that locks: every public call checks its arguments, locks, and
 * delegates to a stage that takes a plain struct (settings.c, plan.c,
 * frame.c, framebuffer.c).
 *
 * Each renderer owns a coordinator thread and a persistent worker pool.
 * render() snapshots the staged settings into a frame plan and wakes the
 * coordinator, which runs the frame on the pool (it is worker 0 itself),
 * delivers the callbacks (so they are never concurrent and never under a
 * lock) and finally drops the reference the frame holds on the renderer.  */
#include "render_internal.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { STATE_IDLE = 0, STATE_RUNNING = 1, STATE_DELIVERING = 2 };

/* statuses of the last frames, so wait() on an older frame tells the truth */
#define ISOCAST__STATUS_RING 64

struct isocast_renderer {
    isocast__refcount rc;
    isocast_index    *index;
    pthread_mutex_t   lock;
    pthread_cond_t    wake;         /* coordinator: a frame was requested or shutdown */
    pthread_cond_t    done;         /* waiters: a frame finished */
    pthread_t         coordinator;
    int               shutdown, self_destroy, request;
    isocast__settings staged;
    int               state;
    uint64_t          next_id, current_id, last_done_id;
    uint64_t          ring_id[ISOCAST__STATUS_RING];
    isocast_status    ring_status[ISOCAST__STATUS_RING];
    char              ring_message[ISOCAST__STATUS_RING][128];   /* a failed frame's detail */
    int               fb_valid;
    int               cancel;       /* atomic */
    isocast_frame_fn  fn;
    void             *user_data;
    double            t_render;
    isocast__frame    frame;        /* the one frame: plan, pool, framebuffer, lists */
};

/* ------------------------------------------------------------------ frames --- */

static void emit(isocast_renderer *r, isocast_frame_event ev, isocast_status st)
{
    isocast_frame_info info;
    const isocast__frame *f = &r->frame;
    if (!r->fn) return;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    info.frame_id = r->current_id;
    info.event = ev;
    info.status = st;
    info.tiles_done = isocast__frame_tiles_done(f);
    info.tiles_total = f->plan.tiles_total;
    info.progress = info.tiles_total ? (float)info.tiles_done / (float)info.tiles_total : 1.0f;
    info.width = f->plan.width;
    info.height = f->plan.height;
    if (ev == ISOCAST_FRAME_DONE && st == ISOCAST_OK) {
        info.rgba8 = f->fb.rgba;
        info.depth = f->fb.depth;
        info.stats = &f->stats;
    }
    if (r->fn(&info, r->user_data) != 0) __atomic_store_n(&r->cancel, 1, __ATOMIC_RELAXED);
}

static void emit_progress(void *p) { emit((isocast_renderer *)p, ISOCAST_FRAME_PROGRESS, ISOCAST_OK); }

/* Runs frame id on the coordinator (no lock held) and delivers DONE. */
static isocast_status run_frame(isocast_renderer *r, uint64_t id, char *message, size_t message_size)
{
    isocast__frame *f = &r->frame;
    isocast_status st;
    f->index = r->index;
    f->cancel = &r->cancel;
    f->progress = r->fn ? emit_progress : NULL;
    f->progress_ctx = r;
    st = isocast__frame_run(f);
    f->stats.frame_id = id;
    f->stats.time_total_ms = isocast__now_ms() - r->t_render;
    if (st == ISOCAST_ERR_CANCELLED) isocast__fail(st, "frame %llu was cancelled", (unsigned long long)id);
    snprintf(message, message_size, "%s", st == ISOCAST_OK ? "" : isocast_last_error_message());
    pthread_mutex_lock(&r->lock);
    r->state = STATE_DELIVERING;
    r->fb_valid = st == ISOCAST_OK;
    pthread_mutex_unlock(&r->lock);
    emit(r, ISOCAST_FRAME_DONE, st);
    pthread_mutex_lock(&r->lock);
    r->state = STATE_IDLE;
    pthread_mutex_unlock(&r->lock);
    return st;
}

/* Ends frame `id`: drops the frame's reference, then publishes the status and
 * wakes the waiters.  In this order a caller that releases its last reference
 * after wait() tears the renderer down on its own thread, not on ours. */
static void finish_frame(isocast_renderer *r, uint64_t id, isocast_status st, const char *message)
{
    size_t slot = id % ISOCAST__STATUS_RING;
    isocast_renderer_release(r);
    pthread_mutex_lock(&r->lock);
    r->last_done_id = id;
    r->ring_id[slot] = id;
    r->ring_status[slot] = st;
    snprintf(r->ring_message[slot], sizeof r->ring_message[slot], "%s", message);
    pthread_cond_broadcast(&r->done);
    pthread_mutex_unlock(&r->lock);
}

static void renderer_free(isocast_renderer *r)
{
    isocast__frame_free(&r->frame);
    pthread_cond_destroy(&r->done);
    pthread_cond_destroy(&r->wake);
    pthread_mutex_destroy(&r->lock);
    isocast_index_release(r->index);
    free(r);
}

static void *coordinator_main(void *p)
{
    isocast_renderer *r = (isocast_renderer *)p;
    int self;
    pthread_mutex_lock(&r->lock);
    for (;;) {
        char message[128];
        uint64_t id;
        isocast_status st;
        while (!r->shutdown && !r->request) pthread_cond_wait(&r->wake, &r->lock);
        if (r->shutdown) break;
        r->request = 0;
        id = r->current_id;
        pthread_mutex_unlock(&r->lock);
        st = run_frame(r, id, message, sizeof message);
        finish_frame(r, id, st, message);       /* may end the renderer (self_destroy) */
        pthread_mutex_lock(&r->lock);
    }
    self = r->self_destroy;
    pthread_mutex_unlock(&r->lock);
    if (self) {
        pthread_detach(pthread_self());
        renderer_free(r);
    }
    return NULL;
}

/* ------------------------------------------------------------------ handle --- */

isocast_status isocast_renderer_create(isocast_renderer **out, isocast_index *index)
{
    isocast_renderer *r;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!index) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "index is NULL");
    r = (isocast_renderer *)calloc(1, sizeof *r);
    if (!r) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "renderer");
    isocast__ref_init(&r->rc);
    r->index = isocast_index_retain(index);
    pthread_mutex_init(&r->lock, NULL);
    pthread_cond_init(&r->wake, NULL);
    pthread_cond_init(&r->done, NULL);
    isocast__settings_init(&r->staged, index);
    if (pthread_create(&r->coordinator, NULL, coordinator_main, r) != 0) {
        pthread_cond_destroy(&r->done);
        pthread_cond_destroy(&r->wake);
        pthread_mutex_destroy(&r->lock);
        isocast_index_release(r->index);
        free(r);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "cannot start the renderer's thread");
    }
    *out = r;
    return ISOCAST_OK;
}

isocast_renderer *isocast_renderer_retain(isocast_renderer *r)
{
    if (r) isocast__ref_inc(&r->rc);
    return r;
}

void isocast_renderer_release(isocast_renderer *r)
{
    int self;
    if (!r || !isocast__ref_dec(&r->rc)) return;
    pthread_mutex_lock(&r->lock);
    r->shutdown = 1;
    self = pthread_equal(pthread_self(), r->coordinator);
    r->self_destroy = self;
    pthread_cond_broadcast(&r->wake);
    pthread_mutex_unlock(&r->lock);
    if (self) return;                         /* the coordinator frees it on its way out */
    pthread_join(r->coordinator, NULL);
    renderer_free(r);
}

/* -------------------------------------------------------------- settings --- */
/* Each setter and getter: check the handle, lock, delegate to settings.c. */

#define LOCKED(r, call)                                                                  \
    do {                                                                                 \
        isocast_status st_;                                                              \
        if (!(r)) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL"); \
        pthread_mutex_lock(&(r)->lock);                                                  \
        st_ = (call);                                                                    \
        pthread_mutex_unlock(&(r)->lock);                                                \
        return st_;                                                                      \
    } while (0)

isocast_status isocast_renderer_set_int(isocast_renderer *r, isocast_param p, int32_t value)
{
    LOCKED(r, isocast__settings_set_int(&r->staged, p, value));
}

isocast_status isocast_renderer_set_double(isocast_renderer *r, isocast_param p, double value)
{
    LOCKED(r, isocast__settings_set_double(&r->staged, p, value));
}

isocast_status isocast_renderer_set_float(isocast_renderer *r, isocast_param p, float value)
{
    return isocast_renderer_set_double(r, p, (double)value);
}

isocast_status isocast_renderer_set_vec3(isocast_renderer *r, isocast_param p, isocast_vec3f value)
{
    double v[3];
    v[0] = value.x; v[1] = value.y; v[2] = value.z;
    LOCKED(r, isocast__settings_set_vec3(&r->staged, p, v));
}

isocast_status isocast_renderer_set_vec3d(isocast_renderer *r, isocast_param p, const double *value)
{
    if (!value) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "value is NULL");
    LOCKED(r, isocast__settings_set_vec3(&r->staged, p, value));
}

isocast_status isocast_renderer_get_vec3d(isocast_renderer *r, isocast_param p, double *out)
{
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    out[0] = out[1] = out[2] = 0.0;
    LOCKED(r, isocast__settings_get_vec3(&r->staged, p, out));
}

isocast_status isocast_renderer_get_int(isocast_renderer *r, isocast_param p, int32_t *out)
{
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = 0;
    LOCKED(r, isocast__settings_get_int(&r->staged, p, out));
}

isocast_status isocast_renderer_get_double(isocast_renderer *r, isocast_param p, double *out)
{
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = 0.0;
    LOCKED(r, isocast__settings_get_double(&r->staged, p, out));
}

isocast_status isocast_renderer_get_float(isocast_renderer *r, isocast_param p, float *out)
{
    double d;
    isocast_status st;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    st = isocast_renderer_get_double(r, p, &d);
    *out = (float)d;
    return st;
}

isocast_status isocast_renderer_get_vec3(isocast_renderer *r, isocast_param p, isocast_vec3f *out)
{
    double v[3];
    isocast_status st;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    st = isocast_renderer_get_vec3d(r, p, v);
    out->x = (float)v[0]; out->y = (float)v[1]; out->z = (float)v[2];
    return st;
}

isocast_status isocast_renderer_set_orbit(isocast_renderer *r, float phi_deg, float theta_deg, float zoom)
{
    LOCKED(r, isocast__settings_set_orbit(&r->staged, r->index->volume, phi_deg, theta_deg, zoom));
}

isocast_status isocast_renderer_set_lights(isocast_renderer *r, const isocast_light *lights, uint32_t count,
                                           size_t element_size)
{
    LOCKED(r, isocast__settings_set_lights(&r->staged, lights, count, element_size));
}

isocast_status isocast_renderer_set_isosurfaces(isocast_renderer *r, const isocast_isosurface *surfaces,
                                                uint32_t count, size_t element_size)
{
    LOCKED(r, isocast__settings_set_isosurfaces(&r->staged, surfaces, count, element_size));
}

isocast_status isocast_renderer_set_clip_planes(isocast_renderer *r, const float *planes, uint32_t count)
{
    LOCKED(r, isocast__settings_set_clip_planes(&r->staged, planes, count));
}

isocast_status isocast_renderer_get_plan(isocast_renderer *r, isocast_frame_plan *out)
{
    isocast_frame_plan fp;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    isocast__plan_describe(&r->staged, &fp);
    pthread_mutex_unlock(&r->lock);
    return isocast__write_versioned(out, &fp, sizeof fp, offsetof(isocast_frame_plan, stages) + sizeof(uint32_t),
                                    "frame plan");
}

/* ------------------------------------------------------------------ frames --- */

isocast_status isocast_renderer_render(isocast_renderer *r, isocast_frame_fn fn, void *user_data,
                                       uint64_t *frame_id_out)
{
    isocast__plan plan;
    isocast_status st;
    if (frame_id_out) *frame_id_out = 0;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    if (r->state != STATE_IDLE) {
        uint64_t busy = r->current_id;
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION, "frame %llu is still in flight", (unsigned long long)busy);
    }
    st = isocast__plan_frame(&plan, &r->staged, r->index);
    if (st != ISOCAST_OK) { pthread_mutex_unlock(&r->lock); return st; }
    r->frame.plan = plan;
    r->state = STATE_RUNNING;
    r->fb_valid = 0;
    r->current_id = ++r->next_id;
    r->fn = fn;
    r->user_data = user_data;
    r->t_render = isocast__now_ms();
    __atomic_store_n(&r->cancel, 0, __ATOMIC_RELAXED);
    isocast__ref_inc(&r->rc);                  /* the frame holds the renderer */
    r->request = 1;
    pthread_cond_signal(&r->wake);
    if (frame_id_out) *frame_id_out = r->current_id;
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

/* The status of finished frame id (r locked), with its detail message. */
static isocast_status frame_status(isocast_renderer *r, uint64_t id)
{
    size_t slot = id % ISOCAST__STATUS_RING;
    isocast_status st;
    char message[128];
    if (r->ring_id[slot] != id)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                             "frame %llu is too old: the statuses of the last %d frames are kept",
                             (unsigned long long)id, ISOCAST__STATUS_RING);
    st = r->ring_status[slot];
    if (st == ISOCAST_OK) return ISOCAST_OK;
    snprintf(message, sizeof message, "%s", r->ring_message[slot]);
    if (st == ISOCAST_ERR_CANCELLED) return isocast__fail(st, "frame %llu was cancelled", (unsigned long long)id);
    return isocast__fail(st, "frame %llu failed: %s", (unsigned long long)id,
                         message[0] ? message : isocast_status_name(st));
}

isocast_status isocast_renderer_wait(isocast_renderer *r, uint64_t frame_id, int32_t timeout_ms)
{
    isocast_status st;
    struct timespec until;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    if (pthread_equal(pthread_self(), r->coordinator))
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION, "wait from a frame callback would deadlock");
    if (timeout_ms >= 0) {
        clock_gettime(CLOCK_REALTIME, &until);
        until.tv_sec += timeout_ms / 1000;
        until.tv_nsec += (long)(timeout_ms % 1000) * 1000000L;
        if (until.tv_nsec >= 1000000000L) { until.tv_sec++; until.tv_nsec -= 1000000000L; }
    }
    pthread_mutex_lock(&r->lock);
    if (frame_id == 0 || frame_id > r->next_id) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "frame %llu was never started", (unsigned long long)frame_id);
    }
    while (r->last_done_id < frame_id) {
        int e = timeout_ms < 0 ? pthread_cond_wait(&r->done, &r->lock)
                               : pthread_cond_timedwait(&r->done, &r->lock, &until);
        if (e == ETIMEDOUT && r->last_done_id < frame_id) {
            pthread_mutex_unlock(&r->lock);
            return isocast__fail(ISOCAST_ERR_TIMEOUT, "frame %llu is still running", (unsigned long long)frame_id);
        }
    }
    st = frame_status(r, frame_id);
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_cancel(isocast_renderer *r, uint64_t frame_id)
{
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    if (r->state == STATE_RUNNING && r->current_id == frame_id)
        __atomic_store_n(&r->cancel, 1, __ATOMIC_RELAXED);
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_render_sync(isocast_renderer *r, isocast_frame_fn fn, void *user_data)
{
    uint64_t id;
    isocast_status st = isocast_renderer_render(r, fn, user_data, &id);
    if (st != ISOCAST_OK) return st;
    return isocast_renderer_wait(r, id, -1);
}

/* ------------------------------------------------------------------ output --- */

/* Locks r and checks that a finished frame holds the channel. */
static isocast_status lock_output(isocast_renderer *r, int channel_bit)
{
    int running;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    running = r->state == STATE_RUNNING;
    if (running || !r->fb_valid) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION, running ? "a frame is in flight" : "no finished frame to read");
    }
    if (channel_bit && !(r->frame.fb.channels & channel_bit)) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION,
                             "the channel was not rendered: add it to ISOCAST_PARAM_CHANNELS");
    }
    return ISOCAST_OK;
}

isocast_status isocast_renderer_read_channel(isocast_renderer *r, isocast_channel channel, void *dst,
                                             size_t dst_size)
{
    size_t px = isocast_channel_pixel_size(channel), need;
    isocast_status st;
    if (!px) return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "channel %d is unknown", (int)channel);
    if (!dst) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "dst is NULL");
    if ((st = lock_output(r, ISOCAST_CHANNEL_BIT(channel))) != ISOCAST_OK) return st;
    need = (size_t)r->frame.fb.width * r->frame.fb.height * px;
    if (dst_size < need) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "dst_size %zu < %zu bytes", dst_size, need);
    }
    memcpy(dst, isocast__fb_channel(&r->frame.fb, channel), need);
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_write_png(isocast_renderer *r, const char *path)
{
    isocast_status st;
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if ((st = lock_output(r, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR))) != ISOCAST_OK) return st;
    st = isocast__png_write_rgba8(path, r->frame.fb.width, r->frame.fb.height, r->frame.fb.rgba);
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_write_depth_png(isocast_renderer *r, const char *path)
{
    isocast_status st;
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if ((st = lock_output(r, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH))) != ISOCAST_OK) return st;
    st = isocast__fb_write_depth_png(&r->frame.fb, path);
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_get_stats(isocast_renderer *r, isocast_frame_stats *out)
{
    isocast_status st = lock_output(r, 0);
    if (st != ISOCAST_OK) return st;
    st = isocast__write_versioned(out, &r->frame.stats, sizeof r->frame.stats, offsetof(isocast_frame_stats, rays_cast),
                                  "frame stats");
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_get_thread_stats(isocast_renderer *r, uint32_t thread, isocast_thread_stats *out)
{
    isocast_thread_stats ts;
    isocast_status st = lock_output(r, 0);
    if (st != ISOCAST_OK) return st;
    if (thread >= r->frame.stats.num_threads) {
        uint32_t n = r->frame.stats.num_threads;
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "thread %u of %u", thread, n);
    }
    isocast__frame_thread_stats(&r->frame, thread, &ts);
    st = isocast__write_versioned(out, &ts, sizeof ts, offsetof(isocast_thread_stats, rays_cast), "thread stats");
    pthread_mutex_unlock(&r->lock);
    return st;
}
