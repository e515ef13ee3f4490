/* test_concurrency.c - the threading contract under real concurrency, black
 * box through the public API, for ThreadSanitizer (.ci/run runs it in the
 * TSan build) as much as for its own assertions.
 *
 * Unlike test_api.c, which makes each race deterministic with gates, these
 * tests let the threads run free and repeat, so that TSan sees the library's
 * own synchronisation and nothing of the test's in between:
 *  - two renderers sharing one index render at the same time (and match
 *    what each renders alone);
 *  - the volume, the index and the renderer released in each of the 6
 *    orders while a frame is in flight: the frame completes, its DONE comes
 *    once, and the whole chain is freed afterwards (a borrowed volume's
 *    release_fn tells when);
 *  - frame k of a series cancels at its k-th PROGRESS event, for every k,
 *    with 1 and 2 threads; after each, a frame gives the reference image;
 *  - render (and render_sync, and wait) from inside the callback fail with
 *    ISOCAST_ERR_INVALID_OPERATION and a message, while another renderer can
 *    be started from there;
 *  - wait from one thread while a third thread cancels, with a second waiter
 *    polling with timeouts;
 *  - one renderer called from several threads at once: renders that start a
 *    frame or find one in flight, and reads of the output meanwhile. */
#include "testutil.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define WAIT_MS 60000             /* no test may hang: every wait is bounded */

/* ---- the scene -------------------------------------------------------------------- */

static isocast_volume *ml_volume(uint32_t n)
{
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    g.generator = ISOCAST_GEN_MARSCHNER_LOBB;
    g.dims[0] = g.dims[1] = g.dims[2] = n;
    g.num_threads = 2;
    assert_ok(isocast_volume_generate(&v, &g));
    return v;
}

static isocast_index *ml_index(uint32_t n)
{
    isocast_volume *v = ml_volume(n);
    isocast_index *x = NULL;
    assert_ok(isocast_index_build(&x, v, NULL));
    isocast_volume_release(v);
    return x;
}

static isocast_renderer *new_renderer(isocast_index *x, int mode, int size, int threads, double iso)
{
    isocast_renderer *r = NULL;
    int32_t back = 0;
    assert_ok(isocast_renderer_create(&r, x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, size));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, size));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, threads));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode));
    assert_ok(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso));
    assert_ok(isocast_renderer_set_orbit(r, 60.0f, 30.0f, 1.0f));
    assert_ok(isocast_renderer_get_int(r, ISOCAST_PARAM_NUM_THREADS, &back));
    assert_int_equal(back, threads);
    assert_ok(isocast_renderer_get_int(r, ISOCAST_PARAM_RENDER_MODE, &back));
    assert_int_equal(back, mode);
    return r;
}

static uint8_t *read_color(isocast_renderer *r, int size)
{
    size_t n = (size_t)size * size * 4;
    uint8_t *px = (uint8_t *)malloc(n);
    assert_non_null(px);
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, px, n));
    return px;
}

static int count_nonzero_alpha(const uint8_t *px, int size)
{
    int i, n = 0;
    for (i = 0; i < size * size; i++) n += px[4 * i + 3] != 0;
    return n;
}

/* ==== two renderers on one index ========================================================== */

typedef struct job {
    isocast_renderer *r;
    isocast_status st;
    int frames;
} job;

static void *render_frames(void *p)
{
    job *j = (job *)p;
    int f;
    j->st = ISOCAST_OK;
    for (f = 0; f < j->frames && j->st == ISOCAST_OK; f++) j->st = isocast_renderer_render_sync(j->r, NULL, NULL);
    return NULL;
}

static void two_renderers_share_an_index(void **state)
{
    const int size = 48;
    isocast_index *x = ml_index(24);
    int mode;
    (void)state;
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
        isocast_renderer *a = new_renderer(x, mode, size, 2, 0.5);
        isocast_renderer *b = new_renderer(x, mode, size, 2, 0.3);
        uint8_t *ref_a, *ref_b, *got_a, *got_b;
        pthread_t ta, tb;
        job ja = {a, ISOCAST_OK, 4}, jb = {b, ISOCAST_OK, 4};
        /* references, one renderer at a time */
        assert_ok(isocast_renderer_render_sync(a, NULL, NULL));
        ref_a = read_color(a, size);
        assert_ok(isocast_renderer_render_sync(b, NULL, NULL));
        ref_b = read_color(b, size);
        assert_true(count_nonzero_alpha(ref_a, size) > size * size / 8);
        assert_true(memcmp(ref_a, ref_b, (size_t)size * size * 4) != 0);   /* two different surfaces */
        /* both at once, from two threads, several frames each */
        assert_int_equal(pthread_create(&ta, NULL, render_frames, &ja), 0);
        assert_int_equal(pthread_create(&tb, NULL, render_frames, &jb), 0);
        pthread_join(ta, NULL);
        pthread_join(tb, NULL);
        assert_ok(ja.st);
        assert_ok(jb.st);
        got_a = read_color(a, size);
        got_b = read_color(b, size);
        assert_memory_equal(got_a, ref_a, (size_t)size * size * 4);
        assert_memory_equal(got_b, ref_b, (size_t)size * size * 4);
        free(ref_a); free(ref_b); free(got_a); free(got_b);
        isocast_renderer_release(a);
        isocast_renderer_release(b);
    }
    isocast_index_release(x);
}

/* ==== release in every order while a frame is in flight ======================================= */

typedef struct chain {
    pthread_mutex_t m;
    pthread_cond_t  c;
    int done_events, released;
    isocast_status done_status;
    float samples[20 * 20 * 20];
} chain;

static void chain_released(void *ud, const void *data)
{
    chain *k = (chain *)ud;
    pthread_mutex_lock(&k->m);
    if (data == k->samples) k->released++;
    pthread_cond_broadcast(&k->c);
    pthread_mutex_unlock(&k->m);
}

static int chain_frame(const isocast_frame_info *info, void *ud)
{
    chain *k = (chain *)ud;
    if (info->event == ISOCAST_FRAME_DONE) {
        pthread_mutex_lock(&k->m);
        k->done_events++;
        k->done_status = info->status;
        pthread_cond_broadcast(&k->c);
        pthread_mutex_unlock(&k->m);
    }
    return 0;
}

/* Waits (bounded) until *flag reaches want. */
static void chain_wait(chain *k, const int *flag, int want)
{
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += WAIT_MS / 1000;
    pthread_mutex_lock(&k->m);
    while (*flag < want)
        if (pthread_cond_timedwait(&k->c, &k->m, &until) != 0) break;
    pthread_mutex_unlock(&k->m);
    assert_int_equal(*flag, want);
}

static void release_orders_in_flight(void **state)
{
    static const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    int o, mode;
    (void)state;
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++)
        for (o = 0; o < 6; o++) {
            chain *k = (chain *)calloc(1, sizeof *k);
            isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
            isocast_volume *v = NULL;
            isocast_index *x = NULL;
            isocast_renderer *r;
            uint64_t id = 0;
            int i, x0, y0, z0;
            assert_non_null(k);
            pthread_mutex_init(&k->m, NULL);
            pthread_cond_init(&k->c, NULL);
            for (z0 = 0, i = 0; z0 < 20; z0++)
                for (y0 = 0; y0 < 20; y0++)
                    for (x0 = 0; x0 < 20; x0++, i++)
                        k->samples[i] = (float)((x0 - 9.5) * (x0 - 9.5) + (y0 - 9.5) * (y0 - 9.5) + (z0 - 9.5) * (z0 - 9.5));
            d.dims[0] = d.dims[1] = d.dims[2] = 20;
            d.type = ISOCAST_SCALAR_F32;
            d.data = k->samples;
            d.data_size = sizeof k->samples;
            d.release_fn = chain_released;
            d.release_user_data = k;
            assert_ok(isocast_volume_create(&v, &d));
            assert_ok(isocast_index_build(&x, v, NULL));
            r = new_renderer(x, mode, 64, 2, 50.0);
            assert_ok(isocast_renderer_render(r, chain_frame, k, &id));
            assert_true(id != 0);
            for (i = 0; i < 3; i++) {          /* while the frame runs */
                if (orders[o][i] == 0) isocast_volume_release(v);
                else if (orders[o][i] == 1) isocast_index_release(x);
                else isocast_renderer_release(r);
            }
            chain_wait(k, &k->done_events, 1);
            chain_wait(k, &k->released, 1);    /* renderer, index and volume all freed */
            pthread_mutex_lock(&k->m);
            assert_int_equal(k->done_status, ISOCAST_OK);
            assert_int_equal(k->done_events, 1);
            pthread_mutex_unlock(&k->m);
            pthread_cond_destroy(&k->c);
            pthread_mutex_destroy(&k->m);
            free(k);
        }
}

/* ==== cancel at the k-th progress event ======================================================= */

typedef struct counter {
    int progress, done, cancel_at, after_cancel, cancelled;
    uint32_t cancel_tiles_done, cancel_tiles_total;
    isocast_status done_status;
} counter;

static int count_events(const isocast_frame_info *info, void *ud)
{
    counter *c = (counter *)ud;
    if (info->event == ISOCAST_FRAME_DONE) {
        c->done++;
        c->done_status = info->status;
        return 0;
    }
    if (c->cancelled) c->after_cancel++;
    c->progress++;
    if (c->progress == c->cancel_at) {
        c->cancelled = 1;
        c->cancel_tiles_done = info->tiles_done;
        c->cancel_tiles_total = info->tiles_total;
        return 1;
    }
    return 0;
}

/* With 1 thread the events of a frame are the same each time; with 2 their
 * number varies a little (thread 0 reports after each of its own tiles), so
 * frame k may end before its k-th event and must then simply succeed. */
static void cancel_at_every_progress_event(void **state)
{
    const int size = 96;
    isocast_index *x = ml_index(32);
    int mode, threads;
    (void)state;
    for (threads = 1; threads <= 2; threads++)
        for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
            isocast_renderer *r = new_renderer(x, mode, size, threads, 0.5);
            counter c;
            uint8_t *ref;
            int k, total, cancelled = 0;
            memset(&c, 0, sizeof c);
            assert_ok(isocast_renderer_render_sync(r, count_events, &c));
            total = c.progress;
            print_message("# %d thread%s, mode %d: %d progress events\n", threads, threads > 1 ? "s" : "", mode,
                          total);
            assert_true(total >= (threads == 1 ? 4 : 1));   /* 2 threads: thread 0 may get few tiles */
            assert_int_equal(c.done, 1);
            ref = read_color(r, size);
            for (k = 1; k <= total; k++) {
                uint64_t id = 0;
                isocast_status st;
                uint8_t *px;
                memset(&c, 0, sizeof c);
                c.cancel_at = k;
                assert_ok(isocast_renderer_render(r, count_events, &c, &id));
                st = isocast_renderer_wait(r, id, WAIT_MS);
                assert_int_equal(c.done, 1);
                assert_int_equal(c.done_status, st);
                assert_int_equal(c.after_cancel, 0);   /* nothing but DONE after the cancelling event */
                if (!c.cancelled) {
                    assert_true(threads > 1);          /* fewer events this time */
                    assert_int_equal(st, ISOCAST_OK);
                } else if (st == ISOCAST_OK) {
                    /* only the last report, made after the last tile, comes too
                     * late to stop the frame */
                    assert_int_equal(c.cancel_tiles_done, c.cancel_tiles_total);
                } else {
                    assert_int_equal(st, ISOCAST_ERR_CANCELLED);
                    assert_true(isocast_last_error_message()[0] != '\0');
                    assert_int_equal(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, ref, 0),
                                     ISOCAST_ERR_INVALID_OPERATION);   /* a cancelled frame has no image */
                    cancelled++;
                }
                /* a cancelled frame leaves nothing behind for the next one */
                assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
                px = read_color(r, size);
                assert_memory_equal(px, ref, (size_t)size * size * 4);
                free(px);
            }
            if (threads == 1) assert_true(cancelled >= total - 1);
            free(ref);
            isocast_renderer_release(r);
        }
    isocast_index_release(x);
}

/* ==== render from inside the callback ========================================================= */

typedef struct reentry {
    isocast_renderer *self, *other;
    isocast_status render_progress, render_done, sync_progress, wait_done, other_render;
    uint64_t id_progress, id_done, other_id;
    char msg[256];
    int progress;
} reentry;

static int reenter(const isocast_frame_info *info, void *ud)
{
    reentry *e = (reentry *)ud;
    if (info->event == ISOCAST_FRAME_PROGRESS) {
        if (e->progress++ == 0) {
            e->id_progress = 77;
            e->render_progress = isocast_renderer_render(e->self, NULL, NULL, &e->id_progress);
            snprintf(e->msg, sizeof e->msg, "%s", isocast_last_error_message());
            e->sync_progress = isocast_renderer_render_sync(e->self, NULL, NULL);
        }
        return 0;
    }
    e->id_done = 77;
    e->render_done = isocast_renderer_render(e->self, NULL, NULL, &e->id_done);
    e->wait_done = isocast_renderer_wait(e->self, info->frame_id, 0);
    /* another renderer is free to start a frame from here */
    e->other_render = isocast_renderer_render(e->other, NULL, NULL, &e->other_id);
    return 0;
}

static void render_from_the_callback(void **state)
{
    isocast_index *x = ml_index(24);
    int mode;
    (void)state;
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
        reentry e;
        memset(&e, 0, sizeof e);
        e.self = new_renderer(x, mode, 64, 2, 0.5);
        e.other = new_renderer(x, mode, 32, 2, 0.5);
        assert_ok(isocast_renderer_render_sync(e.self, reenter, &e));
        assert_true(e.progress >= 1);
        assert_int_equal(e.render_progress, ISOCAST_ERR_INVALID_OPERATION);
        assert_true(e.msg[0] != '\0');
        assert_true(e.id_progress == 0);          /* set to 0 on failure */
        assert_int_equal(e.sync_progress, ISOCAST_ERR_INVALID_OPERATION);
        assert_int_equal(e.render_done, ISOCAST_ERR_INVALID_OPERATION);
        assert_true(e.id_done == 0);
        assert_int_equal(e.wait_done, ISOCAST_ERR_INVALID_OPERATION);
        assert_ok(e.other_render);
        assert_ok(isocast_renderer_wait(e.other, e.other_id, WAIT_MS));
        /* the renderer is usable again once the frame is over */
        assert_ok(isocast_renderer_render_sync(e.self, NULL, NULL));
        isocast_renderer_release(e.self);
        isocast_renderer_release(e.other);
    }
    isocast_index_release(x);
}

/* ==== wait on one thread, cancel on another ===================================================== */

typedef struct race {
    isocast_renderer *r;
    uint64_t id;
    int delay_us;
    isocast_status waited, polled;
    int polls;
} race;

static void *waiter(void *p)
{
    race *q = (race *)p;
    q->waited = isocast_renderer_wait(q->r, q->id, WAIT_MS);
    return NULL;
}

static void *poller(void *p)
{
    race *q = (race *)p;
    do {
        q->polled = isocast_renderer_wait(q->r, q->id, 1);
        q->polls++;
    } while (q->polled == ISOCAST_ERR_TIMEOUT && q->polls < WAIT_MS);
    return NULL;
}

static void *canceller(void *p)
{
    race *q = (race *)p;
    struct timespec ts = {0, 0};
    ts.tv_nsec = (long)q->delay_us * 1000L;
    if (q->delay_us) nanosleep(&ts, NULL);
    (void)isocast_renderer_cancel(q->r, q->id);
    return NULL;
}

static void wait_while_another_thread_cancels(void **state)
{
    isocast_index *x = ml_index(32);
    int mode, round, cancelled = 0, completed = 0;
    (void)state;
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
        isocast_renderer *r = new_renderer(x, mode, 128, 2, 0.5);
        isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
        double frame_us;
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 4));
        assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
        assert_ok(isocast_renderer_get_stats(r, &fs));
        frame_us = fs.time_total_ms * 1000.0;
        for (round = 0; round < 12; round++) {
            race q;
            pthread_t tw, tp, tc;
            isocast_status mine;
            memset(&q, 0, sizeof q);
            q.r = r;
            /* 0 to 1.5 frame times: before, during and after the frame */
            q.delay_us = (int)(frame_us * (double)(round % 4) * 0.5);
            assert_ok(isocast_renderer_render(r, NULL, NULL, &q.id));
            assert_int_equal(pthread_create(&tw, NULL, waiter, &q), 0);
            assert_int_equal(pthread_create(&tp, NULL, poller, &q), 0);
            assert_int_equal(pthread_create(&tc, NULL, canceller, &q), 0);
            mine = isocast_renderer_wait(r, q.id, WAIT_MS);
            pthread_join(tw, NULL);
            pthread_join(tp, NULL);
            pthread_join(tc, NULL);
            assert_true(mine == ISOCAST_OK || mine == ISOCAST_ERR_CANCELLED);
            assert_int_equal(q.waited, mine);  /* every waiter sees the one status */
            assert_int_equal(q.polled, mine);
            if (mine == ISOCAST_OK) completed++;
            else cancelled++;
        }
        isocast_renderer_release(r);
    }
    print_message("# wait/cancel race: %d frames cancelled, %d completed first\n", cancelled, completed);
    isocast_index_release(x);
}

/* ==== one renderer, many callers ============================================================= */

typedef struct crowd {
    isocast_renderer *r;
    int rounds, started, busy, bad;
    int reads_ok, reads_busy;
    int stop;                      /* atomic */
    isocast_status bad_status;
} crowd;

/* Starts frames on a shared renderer: each render either starts one (and its
 * frame then succeeds) or finds one in flight. */
static void *crowd_render(void *p)
{
    crowd *c = (crowd *)p;
    int i;
    for (i = 0; i < c->rounds; i++) {
        uint64_t id = 0;
        isocast_status st = isocast_renderer_render(c->r, NULL, NULL, &id);
        if (st == ISOCAST_OK) {
            st = isocast_renderer_wait(c->r, id, WAIT_MS);
            __atomic_fetch_add(&c->started, 1, __ATOMIC_RELAXED);
            if (st != ISOCAST_OK) { c->bad_status = st; __atomic_fetch_add(&c->bad, 1, __ATOMIC_RELAXED); }
        } else if (st == ISOCAST_ERR_INVALID_OPERATION && id == 0 && isocast_last_error_message()[0]) {
            __atomic_fetch_add(&c->busy, 1, __ATOMIC_RELAXED);
        } else {
            c->bad_status = st;
            __atomic_fetch_add(&c->bad, 1, __ATOMIC_RELAXED);
        }
    }
    return NULL;
}

/* Reads the outputs while frames come and go: a finished frame, or "in flight". */
static void *crowd_read(void *p)
{
    crowd *c = (crowd *)p;
    static uint8_t px[32 * 32 * 4];
    while (!__atomic_load_n(&c->stop, __ATOMIC_ACQUIRE)) {
        isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
        isocast_status a = isocast_renderer_read_channel(c->r, ISOCAST_CHANNEL_COLOR, px, sizeof px);
        isocast_status b = isocast_renderer_get_stats(c->r, &fs);
        if ((a != ISOCAST_OK && a != ISOCAST_ERR_INVALID_OPERATION) ||
            (b != ISOCAST_OK && b != ISOCAST_ERR_INVALID_OPERATION)) {
            c->bad_status = a != ISOCAST_OK ? a : b;
            __atomic_fetch_add(&c->bad, 1, __ATOMIC_RELAXED);
        }
        if (a == ISOCAST_OK) c->reads_ok++;
        else c->reads_busy++;
    }
    return NULL;
}

static void one_renderer_many_callers(void **state)
{
    isocast_index *x = ml_index(16);
    crowd c;
    pthread_t t[3], rd;
    int i, mode;
    (void)state;
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
        memset(&c, 0, sizeof c);
        c.r = new_renderer(x, mode, 32, 2, 0.5);
        c.rounds = 40;
        assert_ok(isocast_renderer_render_sync(c.r, NULL, NULL));   /* a finished frame to read */
        assert_int_equal(pthread_create(&rd, NULL, crowd_read, &c), 0);
        for (i = 0; i < 3; i++) assert_int_equal(pthread_create(&t[i], NULL, crowd_render, &c), 0);
        for (i = 0; i < 3; i++) pthread_join(t[i], NULL);
        __atomic_store_n(&c.stop, 1, __ATOMIC_RELEASE);
        pthread_join(rd, NULL);
        if (c.bad) fail_msg("%d unexpected statuses, e.g. %s", c.bad, isocast_status_name(c.bad_status));
        assert_int_equal(c.started + c.busy, 3 * c.rounds);
        assert_true(c.started >= 1);
        print_message("# mode %d: %d frames started, %d renders found one in flight; reads: %d OK, %d in flight\n",
                      mode, c.started, c.busy, c.reads_ok, c.reads_busy);
        isocast_renderer_release(c.r);
    }
    isocast_index_release(x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(two_renderers_share_an_index),
        cmocka_unit_test(release_orders_in_flight),
        cmocka_unit_test(cancel_at_every_progress_event),
        cmocka_unit_test(render_from_the_callback),
        cmocka_unit_test(wait_while_another_thread_cancels),
        cmocka_unit_test(one_renderer_many_callers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
