/* test_api.c - black-box tests of the index and renderer API: misuse (NULL
 * handles, bad parameters, reads at the wrong time), handle lifetimes in every
 * release order, and the frame lifecycle (callback contract, render while in
 * flight, wait, cancel, statistics, staged parameters, thread counts).
 *
 * Races are made deterministic with a gate: the frame callback blocks on a
 * condition variable (in its first PROGRESS or in its DONE event) until the
 * test thread has done what it wants to do while the frame is in flight.
 * Nothing here sleeps to synchronise.  Borrowed volumes whose release_fn
 * signals a condition variable tell the test when a renderer (and with it its
 * index and volume) has really been freed.
 *
 * The lifecycle tests that depend on the render method also run in hybrid
 * mode (MODE_TEST: "<test>_hybrid_<schedule>").
 *
 * The scenes are tiny (a 32^3 generated sphere, images of at most 256^2 that
 * are cancelled early) so the file runs in well under a second without
 * sanitizers. */
#include "testutil.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BIT(c) ISOCAST_CHANNEL_BIT(c)
#define ALL_CHANNELS (BIT(ISOCAST_CHANNEL_COLOR) | BIT(ISOCAST_CHANNEL_DEPTH) | \
                      BIT(ISOCAST_CHANNEL_NORMAL) | BIT(ISOCAST_CHANNEL_CELL))

/* ---- messages ------------------------------------------------------------------ */

static char g_primed[256];

/* Sets this thread's message to a known text that no check below produces:
 * the failure of get_value at (4242,4343,4444) on a 1x1x1 volume. */
static void prime_message(void)
{
    static const float one = 1.0f;
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    double got = 0.0;
    d.dims[0] = d.dims[1] = d.dims[2] = 1;
    d.type = ISOCAST_SCALAR_F32;
    d.data = &one;
    d.data_size = sizeof one;
    assert_int_equal(isocast_volume_create(&v, &d), ISOCAST_OK);
    assert_int_equal(isocast_volume_get_value(v, 4242, 4343, 4444, &got), ISOCAST_ERR_INVALID_ARGUMENT);
    isocast_volume_release(v);
    snprintf(g_primed, sizeof g_primed, "%s", isocast_last_error_message());
    assert_true(strstr(g_primed, "4242") != NULL);
}

static void assert_fresh_message_at(const char *expr, int line)
{
    const char *m = isocast_last_error_message();
    if (!m || m[0] == '\0' || strcmp(m, g_primed) == 0)
        fail_msg("line %d: %s failed without a message of its own (\"%s\")", line, expr, m ? m : "(null)");
}

/* expr must return `want` and leave a message of its own. */
#define EXPECT_FAIL(want, expr) do {                                                            \
        isocast_status st__;                                                                    \
        prime_message();                                                                        \
        st__ = (expr);                                                                          \
        if (st__ != (want))                                                                     \
            fail_msg("line %d: %s -> %s, expected %s (%s)", __LINE__, #expr,                    \
                     isocast_status_name(st__), isocast_status_name(want),                      \
                     isocast_last_error_message());                                             \
        assert_fresh_message_at(#expr, __LINE__);                                               \
    } while (0)

/* ---- scenes ---------------------------------------------------------------------- */

static isocast_volume *sphere_volume(uint32_t n)
{
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    g.generator = ISOCAST_GEN_SPHERE;
    g.dims[0] = g.dims[1] = g.dims[2] = n;
    g.num_threads = 1;
    assert_ok(isocast_volume_generate(&v, &g));
    return v;
}

/* Release tracking of a borrowed volume: the release_fn frees the samples and
 * signals, so a test can wait (without sleeping) until the last reference is gone. */
typedef struct tracker {
    pthread_mutex_t m;
    pthread_cond_t  c;
    int             calls;
} tracker;

static void tracker_init(tracker *t)
{
    pthread_mutex_init(&t->m, NULL);
    pthread_cond_init(&t->c, NULL);
    t->calls = 0;
}

static void tracker_destroy(tracker *t)
{
    pthread_cond_destroy(&t->c);
    pthread_mutex_destroy(&t->m);
}

static void tracker_release(void *user_data, const void *data)
{
    tracker *t = (tracker *)user_data;
    free((void *)(uintptr_t)data);
    pthread_mutex_lock(&t->m);
    t->calls++;
    pthread_cond_broadcast(&t->c);
    pthread_mutex_unlock(&t->m);
}

static int tracker_calls(tracker *t)
{
    int n;
    pthread_mutex_lock(&t->m);
    n = t->calls;
    pthread_mutex_unlock(&t->m);
    return n;
}

static void tracker_wait(tracker *t, int n)
{
    pthread_mutex_lock(&t->m);
    while (t->calls < n) pthread_cond_wait(&t->c, &t->m);
    pthread_mutex_unlock(&t->m);
}

/* A borrowed n^3 sphere distance field (radius 0.35 n, isovalue 0). */
static isocast_volume *borrowed_sphere(uint32_t n, tracker *t)
{
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    size_t count = (size_t)n * n * n, i = 0;
    float *f = (float *)malloc(count * sizeof *f);
    double c = 0.5 * (n - 1.0), rad = 0.35 * n;
    uint32_t x, y, z;
    assert_non_null(f);
    for (z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++)
                f[i] = (float)(rad - sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c)));
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    d.type = ISOCAST_SCALAR_F32;
    d.data = f;
    d.data_size = count * sizeof *f;
    d.release_fn = tracker_release;
    d.release_user_data = t;
    assert_ok(isocast_volume_create(&v, &d));
    return v;
}

static void configure(isocast_renderer *r, int w, int h, int threads, int tile)
{
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, w));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, h));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, threads));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_TILE_SIZE, tile));
}

typedef struct scene {
    isocast_volume   *v;
    isocast_index    *x;
    isocast_renderer *r;
} scene;

/* A 32^3 sphere, its index and a renderer of w x h pixels, 1 thread, 8^2 tiles. */
static void scene_open(scene *s, int w, int h)
{
    s->v = sphere_volume(32);
    assert_ok(isocast_index_build(&s->x, s->v, NULL));
    assert_ok(isocast_renderer_create(&s->r, s->x));
    configure(s->r, w, h, 1, 8);
}

static void scene_close(scene *s)
{
    isocast_renderer_release(s->r);
    isocast_index_release(s->x);
    isocast_volume_release(s->v);
    memset(s, 0, sizeof *s);
}

/* Render modes some tests run in (their cmocka initial state; NULL = standard). */
typedef struct mode_cfg {
    int32_t mode, schedule;
} mode_cfg;

static mode_cfg standard_mode = {ISOCAST_MODE_STANDARD, ISOCAST_SCHEDULE_GROUPS};
static mode_cfg hybrid_groups = {ISOCAST_MODE_HYBRID, ISOCAST_SCHEDULE_GROUPS};
static mode_cfg hybrid_static = {ISOCAST_MODE_HYBRID, ISOCAST_SCHEDULE_STATIC};
static mode_cfg hybrid_dynamic = {ISOCAST_MODE_HYBRID, ISOCAST_SCHEDULE_DYNAMIC};

static const mode_cfg *mode_of(void **state)
{
    return *state ? (const mode_cfg *)*state : &standard_mode;
}

static void apply_mode(isocast_renderer *r, const mode_cfg *m)
{
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, m->mode));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_SCHEDULE, m->schedule));
}

/* The last frame's COLOR and DEPTH channels (malloc'ed). */
typedef struct image {
    int      w, h;
    uint8_t *color;
    float   *depth;
} image;

static image read_image(isocast_renderer *r, int w, int h)
{
    image im;
    im.w = w; im.h = h;
    im.color = (uint8_t *)malloc((size_t)w * h * 4);
    im.depth = (float *)malloc((size_t)w * h * sizeof(float));
    assert_non_null(im.color);
    assert_non_null(im.depth);
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, im.color, (size_t)w * h * 4));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, im.depth, (size_t)w * h * sizeof(float)));
    return im;
}

static void image_free(image *im)
{
    free(im->color);
    free(im->depth);
    im->color = NULL;
    im->depth = NULL;
}

static void assert_images_equal(const image *a, const image *b, const char *what)
{
    size_t n = (size_t)a->w * a->h;
    assert_int_equal(a->w, b->w);
    assert_int_equal(a->h, b->h);
    if (memcmp(a->color, b->color, n * 4) != 0) fail_msg("%s: COLOR differs", what);
    if (memcmp(a->depth, b->depth, n * sizeof(float)) != 0) fail_msg("%s: DEPTH differs", what);
}

/* Counts hit pixels (finite depth): a sanity check that a frame shows the sphere. */
static size_t count_hits(const image *im)
{
    size_t i, n = 0;
    for (i = 0; i < (size_t)im->w * im->h; i++) n += isfinite(im->depth[i]) ? 1u : 0u;
    return n;
}

/* ---- the recording callback ---------------------------------------------------------- */

#define MAX_EVENTS 2048

typedef struct event {
    int            event;
    uint64_t       frame_id;
    isocast_status status;
    float          progress;
    uint32_t       tiles_done, tiles_total, width, height;
    size_t         size;
    int            has_rgba, has_depth, has_stats;
    uint64_t       stats_frame_id;
} event;

typedef struct recorder {
    pthread_mutex_t   m;
    pthread_cond_t    c;
    isocast_renderer *r;            /* for the calls made from inside the callback */
    /* behaviour */
    int block_progress;             /* block in each frame's first PROGRESS until opened */
    int block_done;                 /* block in DONE until opened */
    int cancel_first_progress;      /* return non-zero from each frame's first PROGRESS */
    int probe_inside;               /* call wait/getters/readers from inside */
    int copy_done;                  /* copy the DONE framebuffer and stats */
    int release_in_done;            /* release r in DONE, then use it */
    /* gate */
    int entered, opened;
    /* record */
    int   n, overflow, frame_progress, in_callback, callbacks_returned, concurrent;
    event ev[MAX_EVENTS];
    /* probes */
    isocast_status wait_progress, wait_progress0, wait_done, wait_done0;
    isocast_status get_in_progress, get_in_done, read_in_progress, read_in_done, cancel_in_progress;
    isocast_status stats_in_done;
    isocast_status after_release_get, after_release_read;
    /* DONE copies */
    uint8_t            *rgba;
    float              *depth;
    size_t              rgba_bytes, depth_bytes;
    isocast_frame_stats stats;
} recorder;

static void recorder_init(recorder *k, isocast_renderer *r)
{
    memset(k, 0, sizeof *k);
    pthread_mutex_init(&k->m, NULL);
    pthread_cond_init(&k->c, NULL);
    k->r = r;
}

static void recorder_destroy(recorder *k)
{
    free(k->rgba);
    free(k->depth);
    pthread_cond_destroy(&k->c);
    pthread_mutex_destroy(&k->m);
}

/* Test thread: waits until the callback has reached the gate `n` times. */
static void gate_wait_entered(recorder *k, int n)
{
    pthread_mutex_lock(&k->m);
    while (k->entered < n) pthread_cond_wait(&k->c, &k->m);
    pthread_mutex_unlock(&k->m);
}

static void gate_open(recorder *k)
{
    pthread_mutex_lock(&k->m);
    k->opened = 1;
    pthread_cond_broadcast(&k->c);
    pthread_mutex_unlock(&k->m);
}

/* Callback side. */
static void gate_block(recorder *k)
{
    pthread_mutex_lock(&k->m);
    k->entered++;
    pthread_cond_broadcast(&k->c);
    while (!k->opened) pthread_cond_wait(&k->c, &k->m);
    pthread_mutex_unlock(&k->m);
}

static void probe(recorder *k, const isocast_frame_info *info)
{
    int32_t w = 0;
    uint8_t px[4];
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    size_t big = (size_t)info->width * info->height * 4;
    uint8_t *buf = (uint8_t *)malloc(big);
    isocast_status a = isocast_renderer_wait(k->r, info->frame_id, -1);
    isocast_status b = isocast_renderer_wait(k->r, info->frame_id, 0);
    isocast_status g = isocast_renderer_get_int(k->r, ISOCAST_PARAM_IMAGE_WIDTH, &w);
    isocast_status rd = isocast_renderer_read_channel(k->r, ISOCAST_CHANNEL_COLOR, buf ? buf : px, buf ? big : 0);
    pthread_mutex_lock(&k->m);
    if (info->event == ISOCAST_FRAME_PROGRESS) {
        k->wait_progress = a; k->wait_progress0 = b; k->get_in_progress = g; k->read_in_progress = rd;
        k->cancel_in_progress = isocast_renderer_cancel(k->r, info->frame_id + 1000);
    } else {
        k->wait_done = a; k->wait_done0 = b; k->get_in_done = g; k->read_in_done = rd;
        k->stats_in_done = isocast_renderer_get_stats(k->r, &fs);
    }
    pthread_mutex_unlock(&k->m);
    free(buf);
}

static int rec_fn(const isocast_frame_info *info, void *user_data)
{
    recorder *k = (recorder *)user_data;
    int first_progress, ret = 0;
    event e;
    memset(&e, 0, sizeof e);
    e.event = info->event;
    e.frame_id = info->frame_id;
    e.status = info->status;
    e.progress = info->progress;
    e.tiles_done = info->tiles_done;
    e.tiles_total = info->tiles_total;
    e.width = info->width;
    e.height = info->height;
    e.size = info->size;
    e.has_rgba = info->rgba8 != NULL;
    e.has_depth = info->depth != NULL;
    e.has_stats = info->stats != NULL;
    e.stats_frame_id = info->stats ? info->stats->frame_id : 0;

    pthread_mutex_lock(&k->m);
    if (k->in_callback) k->concurrent = 1;
    k->in_callback = 1;
    if (k->n < MAX_EVENTS) k->ev[k->n++] = e;
    else k->overflow = 1;
    first_progress = info->event == ISOCAST_FRAME_PROGRESS && k->frame_progress == 0;
    if (info->event == ISOCAST_FRAME_PROGRESS) k->frame_progress++;
    else k->frame_progress = 0;
    if (info->event == ISOCAST_FRAME_DONE && k->copy_done && info->status == ISOCAST_OK) {
        size_t n = (size_t)info->width * info->height;
        free(k->rgba); free(k->depth);
        k->rgba = NULL; k->depth = NULL; k->rgba_bytes = k->depth_bytes = 0;
        if (info->rgba8) {
            k->rgba = (uint8_t *)malloc(n * 4);
            if (k->rgba) { memcpy(k->rgba, info->rgba8, n * 4); k->rgba_bytes = n * 4; }
        }
        if (info->depth) {
            k->depth = (float *)malloc(n * sizeof(float));
            if (k->depth) { memcpy(k->depth, info->depth, n * sizeof(float)); k->depth_bytes = n * sizeof(float); }
        }
        if (info->stats) k->stats = *info->stats;
    }
    pthread_mutex_unlock(&k->m);

    if (k->probe_inside && (first_progress || info->event == ISOCAST_FRAME_DONE)) probe(k, info);
    if ((first_progress && k->block_progress) || (info->event == ISOCAST_FRAME_DONE && k->block_done))
        gate_block(k);
    if (first_progress && k->cancel_first_progress) ret = 1;
    if (info->event == ISOCAST_FRAME_DONE && k->release_in_done) {
        isocast_renderer *r = k->r;
        int32_t w = 0;
        uint8_t *buf = (uint8_t *)malloc((size_t)info->width * info->height * 4);
        isocast_status g, rd;
        isocast_renderer_release(r);            /* the caller's last reference */
        /* The frame's own reference keeps r alive until this call returns. */
        g = isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_WIDTH, &w);
        rd = buf ? isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, buf,
                                                 (size_t)info->width * info->height * 4)
                 : ISOCAST_ERR_OUT_OF_MEMORY;
        free(buf);
        pthread_mutex_lock(&k->m);
        k->after_release_get = g;
        k->after_release_read = rd;
        pthread_mutex_unlock(&k->m);
    }

    pthread_mutex_lock(&k->m);
    k->in_callback = 0;
    if (info->event == ISOCAST_FRAME_DONE) k->callbacks_returned++;
    pthread_cond_broadcast(&k->c);
    pthread_mutex_unlock(&k->m);
    return ret;
}

/* Checks the events of frame `id` in k: PROGRESS* DONE, non-decreasing
 * progress, matching ids and sizes; returns the DONE event. */
static event check_frame_events(recorder *k, uint64_t id, uint32_t w, uint32_t h)
{
    event done;
    float last = 0.0f;
    int i, dones = 0;
    memset(&done, 0, sizeof done);
    pthread_mutex_lock(&k->m);
    assert_false(k->overflow);
    assert_false(k->concurrent);
    for (i = 0; i < k->n; i++) {
        const event *e = &k->ev[i];
        if (e->frame_id != id) continue;
        if (dones) fail_msg("frame %llu: event %d after its DONE", (unsigned long long)id, e->event);
        if (e->size < offsetof(isocast_frame_info, stats) + sizeof(void *))
            fail_msg("info->size %zu lacks the documented fields", e->size);
        assert_int_equal(e->width, w);
        assert_int_equal(e->height, h);
        assert_true(e->tiles_done <= e->tiles_total);
        if (e->event == ISOCAST_FRAME_PROGRESS) {
            if (!(e->progress >= last && e->progress <= 1.0f))
                fail_msg("frame %llu: progress %g after %g", (unsigned long long)id, e->progress, last);
            last = e->progress;
            assert_false(e->has_rgba);
            assert_false(e->has_depth);
            assert_false(e->has_stats);
        } else if (e->event == ISOCAST_FRAME_DONE) {
            dones++;
            done = *e;
        } else {
            fail_msg("unknown event %d", e->event);
        }
    }
    pthread_mutex_unlock(&k->m);
    if (dones != 1) fail_msg("frame %llu: %d DONE events", (unsigned long long)id, dones);
    return done;
}

static int count_events(recorder *k, uint64_t id, int event_kind)
{
    int i, n = 0;
    pthread_mutex_lock(&k->m);
    for (i = 0; i < k->n; i++)
        if (k->ev[i].frame_id == id && k->ev[i].event == event_kind) n++;
    pthread_mutex_unlock(&k->m);
    return n;
}

/* A callback that must never run. */
static int never_fn(const isocast_frame_info *info, void *user_data)
{
    (void)info;
    __atomic_add_fetch((int *)user_data, 1, __ATOMIC_SEQ_CST);
    return 0;
}

/* ==== NULL handles and index misuse ====================================================== */

static void null_handles(void **state)
{
    scene s;
    isocast_index *x = (isocast_index *)(uintptr_t)0x1;
    isocast_renderer *r = (isocast_renderer *)(uintptr_t)0x1;
    isocast_index_info ii = ISOCAST_INDEX_INFO_INIT;
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
    isocast_vec3f vec = {1.0f, 2.0f, 3.0f};
    int32_t iv = 7;
    float fv = 7.0f;
    double dv = 7.0;
    uint64_t id = 99;
    uint8_t buf[16];
    int never = 0;
    (void)state;
    scene_open(&s, 8, 8);

    /* index */
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_index_build(NULL, s.v, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_index_build(&x, NULL, NULL));
    assert_null(x);
    assert_null(isocast_index_retain(NULL));
    isocast_index_release(NULL);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_index_get_info(NULL, &ii));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_index_get_info(s.x, NULL));

    /* renderer handle */
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_create(NULL, s.x));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_create(&r, NULL));
    assert_null(r);
    assert_null(isocast_renderer_retain(NULL));
    isocast_renderer_release(NULL);

    /* parameters */
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(NULL, ISOCAST_PARAM_IMAGE_WIDTH, 8));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_float(NULL, ISOCAST_PARAM_ISOVALUE, 0.5f));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_double(NULL, ISOCAST_PARAM_ISOVALUE, 0.5));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_vec3(NULL, ISOCAST_PARAM_CAMERA_EYE, vec));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_int(NULL, ISOCAST_PARAM_IMAGE_WIDTH, &iv));
    assert_int_equal(iv, 0);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_float(NULL, ISOCAST_PARAM_ISOVALUE, &fv));
    assert_true(fv == 0.0f);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_double(NULL, ISOCAST_PARAM_ISOVALUE, &dv));
    assert_true(dv == 0.0);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_vec3(NULL, ISOCAST_PARAM_CAMERA_EYE, &vec));
    assert_true(vec.x == 0.0f && vec.y == 0.0f && vec.z == 0.0f);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_int(s.r, ISOCAST_PARAM_IMAGE_WIDTH, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_float(s.r, ISOCAST_PARAM_ISOVALUE, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_double(s.r, ISOCAST_PARAM_ISOVALUE, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_vec3(s.r, ISOCAST_PARAM_CAMERA_EYE, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_orbit(NULL, 60.0f, 30.0f, 1.0f));

    /* frames */
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_render(NULL, never_fn, &never, &id));
    assert_int_equal(id, 0);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(NULL, 1, 0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(NULL, 1, -1));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_cancel(NULL, 1));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_render_sync(NULL, never_fn, &never));

    /* output */
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_read_channel(NULL, ISOCAST_CHANNEL_COLOR, buf, sizeof buf));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_write_png(NULL, "api_null.png"));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_write_depth_png(NULL, "api_null.png"));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_stats(NULL, &fs));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_thread_stats(NULL, 0, &ts));

    /* NULL out-pointers on a renderer with a finished frame */
    assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_COLOR, NULL, 1024));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_write_png(s.r, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_write_depth_png(s.r, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_stats(s.r, NULL));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_thread_stats(s.r, 0, NULL));

    assert_int_equal(never, 0);
    scene_close(&s);
}

static void index_desc_errors(void **state)
{
    isocast_volume *v = sphere_volume(16);
    isocast_index *x = (isocast_index *)(uintptr_t)0x1;
    isocast_index_desc d = ISOCAST_INDEX_DESC_INIT;
    isocast_index_info ii;
    (void)state;
    d.size = 0;
    EXPECT_FAIL(ISOCAST_ERR_ABI_MISMATCH, isocast_index_build(&x, v, &d));
    assert_null(x);
    d = (isocast_index_desc)ISOCAST_INDEX_DESC_INIT;
    d.reserved[2] = 1;
    x = (isocast_index *)(uintptr_t)0x1;
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_index_build(&x, v, &d));
    assert_null(x);
    d = (isocast_index_desc)ISOCAST_INDEX_DESC_INIT;
    d.block_size = 5;
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_index_build(&x, v, &d));
    d.block_size = 8;
    assert_ok(isocast_index_build(&x, v, &d));
    memset(&ii, 0, sizeof ii);
    EXPECT_FAIL(ISOCAST_ERR_ABI_MISMATCH, isocast_index_get_info(x, &ii));
    ii.size = sizeof ii;
    assert_ok(isocast_index_get_info(x, &ii));
    assert_int_equal(ii.block_size, 8);
    assert_ptr_equal(isocast_index_retain(x), x);
    isocast_index_release(x);
    isocast_index_release(x);
    isocast_volume_release(v);
}

/* ==== release orders =========================================================================== */

static void release_orders(void **state)
{
    static const int perms[6][3] = {
        {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0},
    };
    int p, k;
    (void)state;
    for (p = 0; p < 6; p++) {
        tracker t;
        scene s;
        image im;
        tracker_init(&t);
        s.v = borrowed_sphere(16, &t);
        assert_ok(isocast_index_build(&s.x, s.v, NULL));
        assert_ok(isocast_renderer_create(&s.r, s.x));
        configure(s.r, 16, 16, 2, 8);
        assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
        im = read_image(s.r, 16, 16);
        assert_true(count_hits(&im) > 0);
        image_free(&im);
        for (k = 0; k < 3; k++) {
            assert_int_equal(tracker_calls(&t), 0);     /* something still holds the volume */
            switch (perms[p][k]) {
            case 0: isocast_volume_release(s.v); break;
            case 1: isocast_index_release(s.x); break;
            default: isocast_renderer_release(s.r); break;
            }
        }
        tracker_wait(&t, 1);      /* returns once the last holder is gone (possibly on a library thread) */
        assert_int_equal(tracker_calls(&t), 1);
        tracker_destroy(&t);
    }
}

static void renderer_outlives_volume_and_index(void **state)
{
    tracker t;
    scene s;
    image a, b;
    (void)state;
    tracker_init(&t);
    s.v = borrowed_sphere(24, &t);
    assert_ok(isocast_index_build(&s.x, s.v, NULL));
    assert_ok(isocast_renderer_create(&s.r, s.x));
    configure(s.r, 32, 24, 2, 8);
    assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
    a = read_image(s.r, 32, 24);
    isocast_volume_release(s.v);
    isocast_index_release(s.x);
    assert_int_equal(tracker_calls(&t), 0);
    assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
    b = read_image(s.r, 32, 24);
    assert_true(count_hits(&b) > 0);
    assert_images_equal(&a, &b, "after releasing volume and index");
    /* Parameters that touch the volume (orbit, isovalue defaults) still work. */
    assert_ok(isocast_renderer_set_orbit(s.r, 90.0f, 0.0f, 2.0f));
    assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
    image_free(&a); image_free(&b);
    isocast_renderer_release(s.r);
    tracker_wait(&t, 1);
    assert_int_equal(tracker_calls(&t), 1);
    tracker_destroy(&t);
}

/* ==== parameters ================================================================================= */

static void image_sizes(void **state)
{
    static const int32_t bad[] = {0, -1, -512, 16385, 100000, INT32_MAX, INT32_MIN};
    scene s;
    size_t k;
    int32_t w = 0, h = 0;
    (void)state;
    scene_open(&s, 40, 30);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_WIDTH, bad[k]));
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_HEIGHT, bad[k]));
    }
    /* A failed set leaves the value as it was. */
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_IMAGE_WIDTH, &w));
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_IMAGE_HEIGHT, &h));
    assert_int_equal(w, 40);
    assert_int_equal(h, 30);
    /* The documented limits themselves are accepted. */
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_WIDTH, 16384));
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_HEIGHT, 1));
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_WIDTH, 1));
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_HEIGHT, 16384));
    /* A 1x1 frame renders. */
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_HEIGHT, 1));
    assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
    scene_close(&s);
}

static void unknown_and_wrong_type_params(void **state)
{
    /* Gaps in the numbering as of today (13-15, 22-39, and far past the last
     * one): a parameter added at one of these numbers must be taken off the list. */
    static const int unknown[] = {0, 13, 15, 22, 39, 999, 12345, -1};
    scene s;
    isocast_vec3f vec = {1.0f, 1.0f, 1.0f};
    int32_t iv;
    float fv;
    double dv;
    size_t k;
    (void)state;
    scene_open(&s, 8, 8);
    for (k = 0; k < sizeof unknown / sizeof unknown[0]; k++) {
        isocast_param p = (isocast_param)unknown[k];
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_int(s.r, p, 1));
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_float(s.r, p, 1.0f));
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_double(s.r, p, 1.0));
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_vec3(s.r, p, vec));
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_int(s.r, p, &iv));
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_float(s.r, p, &fv));
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_double(s.r, p, &dv));
        EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_vec3(s.r, p, &vec));
    }
    /* Known parameters, wrong type. */
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_int(s.r, ISOCAST_PARAM_ISOVALUE, 1));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_int(s.r, ISOCAST_PARAM_CAMERA_FOVY, 30));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_int(s.r, ISOCAST_PARAM_CAMERA_EYE, 1));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_float(s.r, ISOCAST_PARAM_IMAGE_WIDTH, 8.0f));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_double(s.r, ISOCAST_PARAM_CHANNELS, 1.0));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_UP, 1.0));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_vec3(s.r, ISOCAST_PARAM_ISOVALUE, vec));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_set_vec3(s.r, ISOCAST_PARAM_IMAGE_WIDTH, vec));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_int(s.r, ISOCAST_PARAM_ISOVALUE, &iv));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_int(s.r, ISOCAST_PARAM_SURFACE_COLOR, &iv));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_float(s.r, ISOCAST_PARAM_IMAGE_WIDTH, &fv));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_double(s.r, ISOCAST_PARAM_CAMERA_EYE, &dv));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_vec3(s.r, ISOCAST_PARAM_ISOVALUE, &vec));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_get_vec3(s.r, ISOCAST_PARAM_TILE_SIZE, &vec));
    scene_close(&s);
}

static void param_defaults_and_round_trips(void **state)
{
    static const struct { isocast_param p; int32_t v; } ints[] = {
        {ISOCAST_PARAM_IMAGE_WIDTH, 123}, {ISOCAST_PARAM_IMAGE_HEIGHT, 45},
        {ISOCAST_PARAM_NUM_THREADS, 3}, {ISOCAST_PARAM_NUM_THREADS, 0},
        {ISOCAST_PARAM_RENDER_MODE, ISOCAST_MODE_STANDARD},
        {ISOCAST_PARAM_CHANNELS, ALL_CHANNELS}, {ISOCAST_PARAM_CHANNELS, BIT(ISOCAST_CHANNEL_CELL)},
        {ISOCAST_PARAM_RENDER_MODE, ISOCAST_MODE_HYBRID},
        {ISOCAST_PARAM_TILE_SIZE, 8}, {ISOCAST_PARAM_TILE_SIZE, 16}, {ISOCAST_PARAM_TILE_SIZE, 0},
        {ISOCAST_PARAM_HYBRID_K, 1}, {ISOCAST_PARAM_HYBRID_K, 1024},
        {ISOCAST_PARAM_HYBRID_PACKET, 1}, {ISOCAST_PARAM_HYBRID_PACKET, 4},
        {ISOCAST_PARAM_HYBRID_ADAPTIVE, 0}, {ISOCAST_PARAM_HYBRID_ADAPTIVE, 1},
        {ISOCAST_PARAM_TILE_CURVE, ISOCAST_CURVE_HILBERT}, {ISOCAST_PARAM_TILE_CURVE, ISOCAST_CURVE_MORTON},
        {ISOCAST_PARAM_SCHEDULE, ISOCAST_SCHEDULE_DYNAMIC}, {ISOCAST_PARAM_SCHEDULE, ISOCAST_SCHEDULE_STATIC},
        {ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC},
        {ISOCAST_PARAM_NORMAL_METHOD, ISOCAST_NORMAL_ANALYTIC},
        {ISOCAST_PARAM_NORMAL_METHOD, ISOCAST_NORMAL_FORWARD},
    };
    static const struct { isocast_param p; double v; } dbls[] = {
        {ISOCAST_PARAM_ISOVALUE, 0.1}, {ISOCAST_PARAM_ISOVALUE, -3.25},
        {ISOCAST_PARAM_CAMERA_FOVY, 45.0}, {ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 12.5},
        {ISOCAST_PARAM_AMBIENT, 0.3}, {ISOCAST_PARAM_AMBIENT, 0.0},
    };
    static const struct { isocast_param p; isocast_vec3f v; } vecs[] = {
        {ISOCAST_PARAM_CAMERA_EYE, {1.0f, -2.0f, 300.0f}}, {ISOCAST_PARAM_CAMERA_TARGET, {0.5f, 0.25f, 0.125f}},
        {ISOCAST_PARAM_CAMERA_UP, {0.0f, 1.0f, 0.0f}}, {ISOCAST_PARAM_SURFACE_COLOR, {0.5f, 0.25f, 1.0f}},
        {ISOCAST_PARAM_BACKGROUND_COLOR, {0.0f, 1.0f, 0.75f}},
    };
    scene s;
    int32_t iv;
    float fv;
    double dv;
    isocast_vec3f vec;
    size_t k;
    (void)state;
    s.v = sphere_volume(32);
    assert_ok(isocast_index_build(&s.x, s.v, NULL));
    assert_ok(isocast_renderer_create(&s.r, s.x));

    /* Documented defaults. */
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_IMAGE_WIDTH, &iv));   assert_int_equal(iv, 512);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_IMAGE_HEIGHT, &iv));  assert_int_equal(iv, 512);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_NUM_THREADS, &iv));   assert_int_equal(iv, 0);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_CHANNELS, &iv));
    assert_int_equal(iv, BIT(ISOCAST_CHANNEL_COLOR) | BIT(ISOCAST_CHANNEL_DEPTH));
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_TILE_SIZE, &iv));     assert_true(iv == 0 || iv == 16);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_HYBRID_K, &iv));      assert_int_equal(iv, 16);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_HYBRID_PACKET, &iv)); assert_int_equal(iv, 2);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_HYBRID_ADAPTIVE, &iv)); assert_int_equal(iv, 1);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_TILE_CURVE, &iv));    assert_int_equal(iv, ISOCAST_CURVE_MORTON);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_SCHEDULE, &iv));      assert_int_equal(iv, ISOCAST_SCHEDULE_GROUPS);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_RENDER_MODE, &iv));   assert_int_equal(iv, ISOCAST_MODE_HYBRID);
    assert_ok(isocast_renderer_get_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, &dv)); assert_true(fabs(dv - 30.0) < 1e-9);
    assert_ok(isocast_renderer_get_float(s.r, ISOCAST_PARAM_AMBIENT, &fv));     assert_true(fv == 0.1f);
    assert_ok(isocast_renderer_get_double(s.r, ISOCAST_PARAM_ISOVALUE, &dv));   assert_true(dv == 0.0); /* sphere's suggestion */
    assert_ok(isocast_renderer_get_vec3(s.r, ISOCAST_PARAM_SURFACE_COLOR, &vec));
    assert_true(vec.x == 0.9f && vec.y == 0.85f && vec.z == 0.75f);
    assert_ok(isocast_renderer_get_vec3(s.r, ISOCAST_PARAM_BACKGROUND_COLOR, &vec));
    assert_true(vec.x == 0.0f && vec.y == 0.0f && vec.z == 0.0f);

    for (k = 0; k < sizeof ints / sizeof ints[0]; k++) {
        assert_ok(isocast_renderer_set_int(s.r, ints[k].p, ints[k].v));
        assert_ok(isocast_renderer_get_int(s.r, ints[k].p, &iv));
        if (iv != ints[k].v) fail_msg("param %d: set %d, got %d", (int)ints[k].p, ints[k].v, iv);
    }
    for (k = 0; k < sizeof dbls / sizeof dbls[0]; k++) {
        assert_ok(isocast_renderer_set_double(s.r, dbls[k].p, dbls[k].v));
        assert_ok(isocast_renderer_get_double(s.r, dbls[k].p, &dv));
        if (dv != dbls[k].v) fail_msg("param %d: set %.17g, got %.17g", (int)dbls[k].p, dbls[k].v, dv);
        assert_ok(isocast_renderer_get_float(s.r, dbls[k].p, &fv));
        assert_true(fv == (float)dbls[k].v);
        assert_ok(isocast_renderer_set_float(s.r, dbls[k].p, (float)dbls[k].v));
        assert_ok(isocast_renderer_get_float(s.r, dbls[k].p, &fv));
        assert_true(fv == (float)dbls[k].v);
    }
    for (k = 0; k < sizeof vecs / sizeof vecs[0]; k++) {
        assert_ok(isocast_renderer_set_vec3(s.r, vecs[k].p, vecs[k].v));
        assert_ok(isocast_renderer_get_vec3(s.r, vecs[k].p, &vec));
        assert_true(vec.x == vecs[k].v.x && vec.y == vecs[k].v.y && vec.z == vecs[k].v.z);
    }

    /* Out of range: INVALID_ARGUMENT, value unchanged. */
    assert_ok(isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, 40.0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, 0.0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, 180.0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_float(s.r, ISOCAST_PARAM_CAMERA_FOVY, NAN));
    assert_ok(isocast_renderer_get_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, &dv));
    assert_true(dv == 40.0);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_double(s.r, ISOCAST_PARAM_ISOVALUE, NAN));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_double(s.r, ISOCAST_PARAM_ISOVALUE, INFINITY));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_double(s.r, ISOCAST_PARAM_AMBIENT, 1.5));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 0.0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_NUM_THREADS, -1));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_NUM_THREADS, 257));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_TILE_SIZE, 12));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_CHANNELS, 1 << 10));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_RENDER_MODE, 99));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_RENDER_MODE, 0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_HYBRID_K, 0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_HYBRID_K, 1025));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_HYBRID_PACKET, 3));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_HYBRID_ADAPTIVE, 2));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_TILE_CURVE, 2));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_SCHEDULE, 3));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_SCHEDULE, -1));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_int(s.r, ISOCAST_PARAM_CAMERA_PROJECTION, 3));
    {
        isocast_vec3f bright = {1.5f, 0.0f, 0.0f}, inf = {INFINITY, 0.0f, 0.0f};
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_vec3(s.r, ISOCAST_PARAM_SURFACE_COLOR, bright));
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_vec3(s.r, ISOCAST_PARAM_CAMERA_EYE, inf));
    }
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_orbit(s.r, 60.0f, 30.0f, 0.0f));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_set_orbit(s.r, NAN, 30.0f, 1.0f));

    /* set_orbit sets the camera: target at the centre, perspective, 30 degrees at zoom 1. */
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC));
    assert_ok(isocast_renderer_set_orbit(s.r, 60.0f, 30.0f, 1.0f));
    assert_ok(isocast_renderer_get_vec3(s.r, ISOCAST_PARAM_CAMERA_TARGET, &vec));
    assert_true(fabs(vec.x - 15.5) < 1e-4 && fabs(vec.y - 15.5) < 1e-4 && fabs(vec.z - 15.5) < 1e-4);
    assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_CAMERA_PROJECTION, &iv));
    assert_int_equal(iv, ISOCAST_PROJECTION_PERSPECTIVE);
    assert_ok(isocast_renderer_get_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, &dv));
    assert_true(fabs(dv - 30.0) < 1e-9);
    scene_close(&s);
}

/* ==== output ====================================================================================== */

static void read_channel_errors(void **state)
{
    scene s;
    uint8_t *buf;
    size_t need = 24 * 16 * 4;
    int never = 0;
    recorder k;
    event done;
    uint64_t id = 0;
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    (void)state;
    scene_open(&s, 24, 16);
    buf = (uint8_t *)malloc(need + 64);
    assert_non_null(buf);
    assert_int_equal(isocast_channel_pixel_size(ISOCAST_CHANNEL_COLOR), 4);
    assert_int_equal(isocast_channel_pixel_size(ISOCAST_CHANNEL_DEPTH), 4);
    assert_int_equal(isocast_channel_pixel_size(ISOCAST_CHANNEL_NORMAL), 12);
    assert_int_equal(isocast_channel_pixel_size(ISOCAST_CHANNEL_CELL), 4);
    assert_int_equal(isocast_channel_pixel_size((isocast_channel)0), 0);
    assert_int_equal(isocast_channel_pixel_size(ISOCAST_CHANNEL_POSITION), 12);
    assert_int_equal(isocast_channel_pixel_size(ISOCAST_CHANNEL_SURFACE_ID), 4);
    assert_int_equal(isocast_channel_pixel_size(ISOCAST_CHANNEL_HIT_MASK), 1);
    assert_int_equal(isocast_channel_pixel_size((isocast_channel)8), 0);

    /* Before any frame. */
    EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_COLOR, buf, need));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_get_stats(s.r, &fs));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_write_png(s.r, "api_never.png"));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(s.r, 1, 0));   /* never started */

    /* Only COLOR is rendered. */
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_CHANNELS, BIT(ISOCAST_CHANNEL_COLOR)));
    recorder_init(&k, s.r);
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id));
    assert_ok(isocast_renderer_wait(s.r, id, -1));
    done = check_frame_events(&k, id, 24, 16);
    assert_int_equal(done.status, ISOCAST_OK);
    assert_true(done.has_rgba);
    assert_false(done.has_depth);          /* not asked for */
    assert_true(done.has_stats);
    recorder_destroy(&k);

    EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_DEPTH, buf, need));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_NORMAL, buf, need * 3));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_CELL, buf, need));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_write_depth_png(s.r, "api_nodepth.png"));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_COLOR, buf, need - 1));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_COLOR, buf, 0));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_read_channel(s.r, (isocast_channel)0, buf, need));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_read_channel(s.r, (isocast_channel)8, buf, need));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_read_channel(s.r, (isocast_channel)99, buf, need));
    EXPECT_FAIL(ISOCAST_ERR_UNSUPPORTED, isocast_renderer_read_channel(s.r, (isocast_channel)-1, buf, need));
    /* Exact and larger sizes are fine; the bytes past the image are untouched. */
    memset(buf, 0xEE, need + 64);
    assert_ok(isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_COLOR, buf, need));
    assert_ok(isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_COLOR, buf, need + 64));
    assert_int_equal(buf[need], 0xEE);
    assert_int_equal(buf[need + 63], 0xEE);

    /* A frame that fails to start never calls its callback. */
    {
        isocast_vec3f p = {1.0f, 2.0f, 3.0f};
        assert_ok(isocast_renderer_set_vec3(s.r, ISOCAST_PARAM_CAMERA_EYE, p));
        assert_ok(isocast_renderer_set_vec3(s.r, ISOCAST_PARAM_CAMERA_TARGET, p));   /* eye == target */
        id = 77;
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_render(s.r, never_fn, &never, &id));
        assert_int_equal(id, 0);
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_render_sync(s.r, never_fn, &never));
    }
    assert_int_equal(never, 0);
    free(buf);
    scene_close(&s);
}

/* ==== the callback contract ========================================================================= */

static void callback_contract(void **state)
{
    scene s;
    recorder k;
    uint64_t ids[3];
    int f;
    scene_open(&s, 64, 48);                /* 8x6 tiles of 8: several PROGRESS events */
    apply_mode(s.r, mode_of(state));
    recorder_init(&k, s.r);
    k.copy_done = 1;
    for (f = 0; f < 3; f++) {
        event done;
        image im;
        isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
        if (f == 2) assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_NUM_THREADS, 3));
        ids[f] = 0;
        assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &ids[f]));
        assert_true(ids[f] != 0);
        if (f > 0) assert_true(ids[f] > ids[f - 1]);
        assert_ok(isocast_renderer_wait(s.r, ids[f], -1));
        /* wait returned: the DONE callback has returned too. */
        pthread_mutex_lock(&k.m);
        assert_int_equal(k.callbacks_returned, f + 1);
        pthread_mutex_unlock(&k.m);
        done = check_frame_events(&k, ids[f], 64, 48);
        assert_int_equal(done.status, ISOCAST_OK);
        assert_true(done.has_rgba);
        assert_true(done.has_depth);
        assert_true(done.has_stats);
        assert_int_equal(done.stats_frame_id, ids[f]);
        assert_int_equal(done.tiles_done, done.tiles_total);
        assert_true(done.tiles_total >= 48);
        assert_true(done.progress == 1.0f);
        if (f == 0) assert_true(count_events(&k, ids[f], ISOCAST_FRAME_PROGRESS) > 0);
        /* The DONE framebuffer is the one read_channel returns afterwards. */
        im = read_image(s.r, 64, 48);
        assert_true(count_hits(&im) > 0);
        pthread_mutex_lock(&k.m);
        assert_int_equal(k.rgba_bytes, 64 * 48 * 4);
        assert_int_equal(k.depth_bytes, 64 * 48 * sizeof(float));
        assert_memory_equal(k.rgba, im.color, 64 * 48 * 4);
        assert_memory_equal(k.depth, im.depth, 64 * 48 * sizeof(float));
        assert_int_equal(k.stats.frame_id, ids[f]);
        pthread_mutex_unlock(&k.m);
        assert_ok(isocast_renderer_get_stats(s.r, &fs));
        assert_int_equal(fs.frame_id, ids[f]);
        assert_int_equal(fs.rays_cast, k.stats.rays_cast);
        assert_int_equal(fs.hits, k.stats.hits);
        image_free(&im);
    }
    /* No late events for earlier frames. */
    assert_int_equal(count_events(&k, ids[0], ISOCAST_FRAME_DONE), 1);
    assert_int_equal(count_events(&k, ids[1], ISOCAST_FRAME_DONE), 1);
    recorder_destroy(&k);

    /* fn may be NULL. */
    {
        uint64_t id = 0;
        assert_ok(isocast_renderer_render(s.r, NULL, NULL, &id));
        assert_int_equal(id, ids[2] + 1);
        assert_ok(isocast_renderer_wait(s.r, id, -1));
    }
    scene_close(&s);
}

/* render while a frame is in flight: the first frame blocks in DONE (and, in the
 * second round, in its first PROGRESS) until the test has tried again. */
static void render_while_in_flight(void **state)
{
    scene s;
    recorder k;
    uint64_t id = 0, id2;
    int never = 0, round;
    (void)state;
    scene_open(&s, 64, 64);
    for (round = 0; round < 2; round++) {
        uint8_t px[64 * 64 * 4];
        recorder_init(&k, s.r);
        if (round == 0) k.block_done = 1;
        else k.block_progress = 1;
        assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id));
        gate_wait_entered(&k, 1);
        id2 = 1234;
        EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_render(s.r, never_fn, &never, &id2));
        assert_int_equal(id2, 0);
        EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION, isocast_renderer_render_sync(s.r, never_fn, &never));
        if (round == 1) {   /* in PROGRESS the frame is unfinished: nothing to read */
            EXPECT_FAIL(ISOCAST_ERR_INVALID_OPERATION,
                        isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_COLOR, px, sizeof px));
        }
        /* Parameters may still be staged. */
        assert_ok(isocast_renderer_set_double(s.r, ISOCAST_PARAM_AMBIENT, 0.2));
        gate_open(&k);
        assert_ok(isocast_renderer_wait(s.r, id, -1));
        (void)check_frame_events(&k, id, 64, 64);
        recorder_destroy(&k);
    }
    assert_int_equal(never, 0);
    /* And afterwards a new frame starts normally. */
    assert_ok(isocast_renderer_render(s.r, NULL, NULL, &id2));
    assert_int_equal(id2, id + 1);
    assert_ok(isocast_renderer_wait(s.r, id2, -1));
    scene_close(&s);
}

static void calls_from_inside_the_callback(void **state)
{
    scene s;
    recorder k;
    uint64_t id = 0;
    (void)state;
    scene_open(&s, 64, 64);
    recorder_init(&k, s.r);
    k.probe_inside = 1;
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id));
    assert_ok(isocast_renderer_wait(s.r, id, -1));
    assert_true(count_events(&k, id, ISOCAST_FRAME_PROGRESS) > 0);
    pthread_mutex_lock(&k.m);
    /* wait from fn would deadlock: INVALID_OPERATION, in both events, with any timeout. */
    assert_int_equal(k.wait_progress, ISOCAST_ERR_INVALID_OPERATION);
    assert_int_equal(k.wait_progress0, ISOCAST_ERR_INVALID_OPERATION);
    assert_int_equal(k.wait_done, ISOCAST_ERR_INVALID_OPERATION);
    assert_int_equal(k.wait_done0, ISOCAST_ERR_INVALID_OPERATION);
    /* getters, cancel and (in DONE) the readers work */
    assert_int_equal(k.get_in_progress, ISOCAST_OK);
    assert_int_equal(k.get_in_done, ISOCAST_OK);
    assert_int_equal(k.cancel_in_progress, ISOCAST_OK);
    assert_int_equal(k.read_in_progress, ISOCAST_ERR_INVALID_OPERATION);   /* frame in flight */
    assert_int_equal(k.read_in_done, ISOCAST_OK);
    assert_int_equal(k.stats_in_done, ISOCAST_OK);
    pthread_mutex_unlock(&k.m);
    recorder_destroy(&k);
    scene_close(&s);
}

/* ==== cancel ========================================================================================== */

static void cancel_from_callback(void **state)
{
    scene s, fresh;
    recorder k;
    event done;
    uint64_t id = 0, id2 = 0;
    image a, b;
    scene_open(&s, 256, 256);              /* 1024 tiles of 8^2, one thread */
    apply_mode(s.r, mode_of(state));
    recorder_init(&k, s.r);
    k.cancel_first_progress = 1;
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id));
    prime_message();
    assert_int_equal(isocast_renderer_wait(s.r, id, -1), ISOCAST_ERR_CANCELLED);
    assert_fresh_message_at("wait on a cancelled frame", __LINE__);
    done = check_frame_events(&k, id, 256, 256);
    assert_int_equal(done.status, ISOCAST_ERR_CANCELLED);
    assert_true(count_events(&k, id, ISOCAST_FRAME_PROGRESS) >= 1);
    /* One thread checks the flag between tiles: the frame stopped early. */
    assert_true(done.tiles_done < done.tiles_total);
    /* Waiting again gives the same answer. */
    assert_int_equal(isocast_renderer_wait(s.r, id, 0), ISOCAST_ERR_CANCELLED);

    /* The next frame renders completely and equals a fresh renderer's frame. */
    k.cancel_first_progress = 0;
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id2));
    assert_true(id2 > id);
    assert_ok(isocast_renderer_wait(s.r, id2, -1));
    done = check_frame_events(&k, id2, 256, 256);
    assert_int_equal(done.status, ISOCAST_OK);
    assert_int_equal(done.tiles_done, done.tiles_total);
    a = read_image(s.r, 256, 256);
    fresh.v = isocast_volume_retain(s.v);
    fresh.x = isocast_index_retain(s.x);
    assert_ok(isocast_renderer_create(&fresh.r, fresh.x));
    configure(fresh.r, 256, 256, 1, 8);
    apply_mode(fresh.r, mode_of(state));
    assert_ok(isocast_renderer_render_sync(fresh.r, NULL, NULL));
    b = read_image(fresh.r, 256, 256);
    assert_true(count_hits(&b) > 0);
    assert_images_equal(&a, &b, "frame after a cancelled one vs a fresh renderer");
    image_free(&a); image_free(&b);
    scene_close(&fresh);
    recorder_destroy(&k);
    scene_close(&s);
}

static void cancel_from_another_thread(void **state)
{
    scene s;
    recorder k;
    event done;
    uint64_t id = 0, id2 = 0;
    (void)state;
    scene_open(&s, 128, 128);
    recorder_init(&k, s.r);
    k.block_progress = 1;
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id));
    gate_wait_entered(&k, 1);               /* the frame sits in its first PROGRESS */
    assert_ok(isocast_renderer_cancel(s.r, id + 5));     /* not this frame: OK, no effect */
    assert_ok(isocast_renderer_cancel(s.r, id));
    assert_ok(isocast_renderer_cancel(s.r, id));         /* twice is fine */
    gate_open(&k);
    assert_int_equal(isocast_renderer_wait(s.r, id, -1), ISOCAST_ERR_CANCELLED);
    done = check_frame_events(&k, id, 128, 128);
    assert_int_equal(done.status, ISOCAST_ERR_CANCELLED);
    assert_ok(isocast_renderer_cancel(s.r, id));         /* finished: OK, nothing to do */
    recorder_destroy(&k);

    /* Cancelling an old id must not touch the frame in flight. */
    recorder_init(&k, s.r);
    k.block_progress = 1;
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id2));
    gate_wait_entered(&k, 1);
    assert_ok(isocast_renderer_cancel(s.r, id));
    assert_ok(isocast_renderer_cancel(s.r, 0));
    gate_open(&k);
    assert_ok(isocast_renderer_wait(s.r, id2, -1));
    done = check_frame_events(&k, id2, 128, 128);
    assert_int_equal(done.status, ISOCAST_OK);
    recorder_destroy(&k);
    scene_close(&s);
}

/* ==== wait ============================================================================================= */

static void wait_timeouts(void **state)
{
    scene s;
    recorder k;
    uint64_t id = 0;
    int round;
    (void)state;
    scene_open(&s, 64, 64);
    for (round = 0; round < 2; round++) {
        recorder_init(&k, s.r);
        if (round == 0) k.block_progress = 1;
        else k.block_done = 1;                    /* the frame is not done before DONE returns */
        assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id));
        gate_wait_entered(&k, 1);
        EXPECT_FAIL(ISOCAST_ERR_TIMEOUT, isocast_renderer_wait(s.r, id, 0));
        EXPECT_FAIL(ISOCAST_ERR_TIMEOUT, isocast_renderer_wait(s.r, id, 1));
        gate_open(&k);
        assert_ok(isocast_renderer_wait(s.r, id, -1));
        assert_ok(isocast_renderer_wait(s.r, id, 0));           /* finished: at once */
        recorder_destroy(&k);
    }
    scene_close(&s);
}

static void wait_ids(void **state)
{
    scene s;
    uint64_t ids[3];
    int f;
    (void)state;
    scene_open(&s, 16, 16);
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(s.r, 0, -1));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(s.r, 1, -1));   /* nothing started */
    for (f = 0; f < 3; f++) {
        assert_ok(isocast_renderer_render(s.r, NULL, NULL, &ids[f]));
        assert_ok(isocast_renderer_wait(s.r, ids[f], -1));
    }
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(s.r, 0, 0));
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(s.r, ids[2] + 1, -1));   /* future */
    EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_wait(s.r, UINT64_MAX, 0));
    /* Old finished frames: OK at once, with any timeout. */
    assert_ok(isocast_renderer_wait(s.r, ids[0], -1));
    assert_ok(isocast_renderer_wait(s.r, ids[0], 0));
    assert_ok(isocast_renderer_wait(s.r, ids[1], 0));
    assert_ok(isocast_renderer_wait(s.r, ids[2], 0));
    scene_close(&s);
}

/* "returns its status": an old frame that was cancelled stays cancelled after
 * later frames finished. */
static void wait_old_cancelled_frame(void **state)
{
    scene s;
    recorder k;
    uint64_t id1 = 0, id2 = 0;
    isocast_status st;
    (void)state;
    scene_open(&s, 128, 128);
    recorder_init(&k, s.r);
    k.cancel_first_progress = 1;
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id1));
    assert_int_equal(isocast_renderer_wait(s.r, id1, -1), ISOCAST_ERR_CANCELLED);
    assert_ok(isocast_renderer_render(s.r, NULL, NULL, &id2));
    assert_ok(isocast_renderer_wait(s.r, id2, -1));
    st = isocast_renderer_wait(s.r, id1, 0);
    if (st != ISOCAST_ERR_CANCELLED)
        fail_msg("wait(frame %llu) after a later frame finished -> %s; frame %llu was cancelled "
                 "(library bug: renderer.c isocast_renderer_wait reports OK for every frame "
                 "older than the last one)", (unsigned long long)id1, isocast_status_name(st),
                 (unsigned long long)id1);
    recorder_destroy(&k);
    scene_close(&s);
}

/* ==== lifetime of a frame in flight ====================================================================== */

/* The caller drops every handle while the DONE callback is blocked; the
 * frame's own reference finishes the frame, then everything is freed. */
static void release_while_in_flight(void **state)
{
    tracker t;
    recorder k;
    isocast_volume *v;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    uint64_t id = 0;
    (void)state;
    tracker_init(&t);
    v = borrowed_sphere(32, &t);
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    configure(r, 64, 64, 2, 8);
    recorder_init(&k, NULL);
    k.block_done = 1;
    k.copy_done = 1;
    assert_ok(isocast_renderer_render(r, rec_fn, &k, &id));
    gate_wait_entered(&k, 1);
    isocast_renderer_release(r);        /* must not wait for the frame (it is blocked) */
    isocast_index_release(x);
    isocast_volume_release(v);
    assert_int_equal(tracker_calls(&t), 0);     /* the frame still holds them */
    gate_open(&k);
    tracker_wait(&t, 1);                        /* renderer, index, volume freed */
    assert_int_equal(tracker_calls(&t), 1);
    pthread_mutex_lock(&k.m);
    assert_int_equal(k.callbacks_returned, 1);
    assert_int_equal(k.stats.frame_id, id);
    assert_true(k.stats.hits > 0);
    pthread_mutex_unlock(&k.m);
    {
        event done = check_frame_events(&k, id, 64, 64);
        assert_int_equal(done.status, ISOCAST_OK);
    }
    recorder_destroy(&k);
    tracker_destroy(&t);
}

/* The callback itself drops the caller's last reference (the renderer is its
 * user data) and keeps using the renderer until it returns. */
static void release_inside_done(void **state)
{
    tracker t;
    recorder k;
    isocast_volume *v;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    uint64_t id = 0;
    (void)state;
    tracker_init(&t);
    v = borrowed_sphere(32, &t);
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    isocast_index_release(x);
    isocast_volume_release(v);
    configure(r, 64, 64, 2, 8);
    recorder_init(&k, r);
    k.release_in_done = 1;
    assert_ok(isocast_renderer_render(r, rec_fn, &k, &id));
    /* From here on r belongs to the callback. */
    tracker_wait(&t, 1);
    assert_int_equal(tracker_calls(&t), 1);
    pthread_mutex_lock(&k.m);
    assert_int_equal(k.callbacks_returned, 1);
    assert_int_equal(k.after_release_get, ISOCAST_OK);
    assert_int_equal(k.after_release_read, ISOCAST_OK);
    pthread_mutex_unlock(&k.m);
    {
        event done = check_frame_events(&k, id, 64, 64);
        assert_int_equal(done.status, ISOCAST_OK);
    }
    recorder_destroy(&k);
    tracker_destroy(&t);
}

/* ==== statistics ============================================================================================ */

static void statistics(void **state)
{
    static const int thread_counts[] = {1, 2, 3, 0};
    const mode_cfg *m = mode_of(state);
    scene s;
    size_t k;
    scene_open(&s, 48, 40);
    apply_mode(s.r, m);
    for (k = 0; k < sizeof thread_counts / sizeof thread_counts[0]; k++) {
        isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
        isocast_thread_stats ts;
        recorder rec;
        event done;
        uint64_t id = 0, rays = 0, hits = 0, tasks = 0;
        uint32_t i;
        assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_NUM_THREADS, thread_counts[k]));
        recorder_init(&rec, s.r);
        assert_ok(isocast_renderer_render(s.r, rec_fn, &rec, &id));
        assert_ok(isocast_renderer_wait(s.r, id, -1));
        done = check_frame_events(&rec, id, 48, 40);
        recorder_destroy(&rec);
        assert_ok(isocast_renderer_get_stats(s.r, &fs));
        assert_int_equal(fs.size, sizeof fs);
        assert_int_equal(fs.frame_id, id);
        assert_int_equal(fs.width, 48);
        assert_int_equal(fs.height, 40);
        if (thread_counts[k]) assert_int_equal(fs.num_threads, (uint32_t)thread_counts[k]);
        else assert_true(fs.num_threads >= 1 && fs.num_threads <= 256);
        assert_int_equal(fs.render_mode, (uint32_t)m->mode);
        assert_int_equal(fs.hits + fs.misses, fs.rays_cast);
        assert_true(fs.rays_cast <= 48u * 40u);
        assert_true(fs.hits > 0);
        if (m->mode == ISOCAST_MODE_STANDARD) assert_true(fs.misses > 0);   /* box corners */
        assert_true(fs.time_total_ms >= 0.0);
        for (i = 0; i < fs.num_threads; i++) {
            ts = (isocast_thread_stats)ISOCAST_THREAD_STATS_INIT;
            assert_ok(isocast_renderer_get_thread_stats(s.r, i, &ts));
            assert_int_equal(ts.size, sizeof ts);
            assert_true(ts.hits <= ts.rays_cast);
            rays += ts.rays_cast;
            hits += ts.hits;
            tasks += ts.tasks;
        }
        assert_int_equal(rays, fs.rays_cast);
        assert_int_equal(hits, fs.hits);
        if (m->mode == ISOCAST_MODE_STANDARD || m->schedule == ISOCAST_SCHEDULE_DYNAMIC)
            assert_int_equal(tasks, done.tiles_total);  /* every tile taken exactly once */
        else
            assert_true(tasks >= 1 && tasks <= done.tiles_total);   /* groups or bands of tiles */
        ts = (isocast_thread_stats)ISOCAST_THREAD_STATS_INIT;
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_thread_stats(s.r, fs.num_threads, &ts));
        EXPECT_FAIL(ISOCAST_ERR_INVALID_ARGUMENT, isocast_renderer_get_thread_stats(s.r, UINT32_MAX, &ts));
        ts.size = 0;
        EXPECT_FAIL(ISOCAST_ERR_ABI_MISMATCH, isocast_renderer_get_thread_stats(s.r, 0, &ts));
        fs.size = 0;
        EXPECT_FAIL(ISOCAST_ERR_ABI_MISMATCH, isocast_renderer_get_stats(s.r, &fs));
    }
    scene_close(&s);
}

/* ==== determinism and staging ================================================================================ */

static void same_result_for_any_thread_count(void **state)
{
    enum { W = 72, H = 56 };
    static const int counts[] = {1, 2, 3};
    scene s;
    image ref, im;
    float *nref, *n;
    uint32_t *cref, *c;
    size_t k, np = (size_t)W * H;
    scene_open(&s, W, H);
    apply_mode(s.r, mode_of(state));
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_CHANNELS, ALL_CHANNELS));
    nref = (float *)malloc(np * 12); n = (float *)malloc(np * 12);
    cref = (uint32_t *)malloc(np * 4); c = (uint32_t *)malloc(np * 4);
    assert_true(nref && n && cref && c);
    memset(&ref, 0, sizeof ref);
    for (k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_NUM_THREADS, counts[k]));
        assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
        im = read_image(s.r, W, H);
        assert_ok(isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_NORMAL, k ? n : nref, np * 12));
        assert_ok(isocast_renderer_read_channel(s.r, ISOCAST_CHANNEL_CELL, k ? c : cref, np * 4));
        if (k == 0) {
            ref = im;
            assert_true(count_hits(&ref) > 0);
            continue;
        }
        assert_images_equal(&ref, &im, "threads 1 vs 2/3");
        if (memcmp(nref, n, np * 12) != 0) fail_msg("%d threads: NORMAL differs", counts[k]);
        if (memcmp(cref, c, np * 4) != 0) fail_msg("%d threads: CELL differs", counts[k]);
        image_free(&im);
    }
    image_free(&ref);
    free(nref); free(n); free(cref); free(c);
    scene_close(&s);
}

/* Parameters changed while a frame is in flight affect only the next frame. */
static void parameters_are_staged(void **state)
{
    const isocast_vec3f bg = {0.2f, 0.4f, 0.6f};
    scene s, ref_old, ref_new;
    recorder k;
    event done;
    uint64_t id = 0;
    image got, want;
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    scene_open(&s, 64, 64);
    apply_mode(s.r, mode_of(state));
    recorder_init(&k, s.r);
    k.block_progress = 1;
    assert_ok(isocast_renderer_render(s.r, rec_fn, &k, &id));
    gate_wait_entered(&k, 1);
    /* Change size, isovalue, background and camera mid-frame. */
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_IMAGE_WIDTH, 40));
    assert_ok(isocast_renderer_set_double(s.r, ISOCAST_PARAM_ISOVALUE, 4.0));
    assert_ok(isocast_renderer_set_vec3(s.r, ISOCAST_PARAM_BACKGROUND_COLOR, bg));
    assert_ok(isocast_renderer_set_orbit(s.r, 90.0f, 10.0f, 1.5f));
    gate_open(&k);
    assert_ok(isocast_renderer_wait(s.r, id, -1));
    done = check_frame_events(&k, id, 64, 64);      /* the old size throughout */
    assert_int_equal(done.status, ISOCAST_OK);
    recorder_destroy(&k);
    assert_ok(isocast_renderer_get_stats(s.r, &fs));
    assert_int_equal(fs.width, 64);

    /* That frame equals a fresh renderer with the old settings ... */
    got = read_image(s.r, 64, 64);
    ref_old.v = isocast_volume_retain(s.v);
    ref_old.x = isocast_index_retain(s.x);
    assert_ok(isocast_renderer_create(&ref_old.r, ref_old.x));
    configure(ref_old.r, 64, 64, 1, 8);
    apply_mode(ref_old.r, mode_of(state));
    assert_ok(isocast_renderer_render_sync(ref_old.r, NULL, NULL));
    want = read_image(ref_old.r, 64, 64);
    assert_images_equal(&got, &want, "frame with parameters changed mid-frame vs old settings");
    image_free(&got); image_free(&want);

    /* ... and the next frame uses the new ones. */
    assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
    got = read_image(s.r, 40, 64);
    ref_new.v = isocast_volume_retain(s.v);
    ref_new.x = isocast_index_retain(s.x);
    assert_ok(isocast_renderer_create(&ref_new.r, ref_new.x));
    configure(ref_new.r, 40, 64, 1, 8);
    apply_mode(ref_new.r, mode_of(state));
    assert_ok(isocast_renderer_set_double(ref_new.r, ISOCAST_PARAM_ISOVALUE, 4.0));
    assert_ok(isocast_renderer_set_vec3(ref_new.r, ISOCAST_PARAM_BACKGROUND_COLOR, bg));
    assert_ok(isocast_renderer_set_orbit(ref_new.r, 90.0f, 10.0f, 1.5f));
    assert_ok(isocast_renderer_render_sync(ref_new.r, NULL, NULL));
    want = read_image(ref_new.r, 40, 64);
    assert_images_equal(&got, &want, "next frame vs new settings");
    /* Where no ray hit, every pixel shows the new (non-black) background, alpha 0. */
    {
        size_t i, bgpix = 0, first = 0;
        for (i = 0; i < 40u * 64u; i++)
            if (!isfinite(got.depth[i])) {
                if (!bgpix) first = i;
                assert_memory_equal(got.color + 4 * i, got.color + 4 * first, 4);
                assert_int_equal(got.color[4 * i + 3], 0);
                bgpix++;
            }
        assert_true(bgpix > 0);
        assert_true(got.color[4 * first] + got.color[4 * first + 1] + got.color[4 * first + 2] > 0);
        assert_true(got.color[4 * first] < got.color[4 * first + 1] &&
                    got.color[4 * first + 1] < got.color[4 * first + 2]);
    }
    image_free(&got); image_free(&want);
    scene_close(&ref_new);
    scene_close(&ref_old);
    scene_close(&s);
}

/* A cancel takes effect within one tile per thread, in every mode and
 * schedule: the frame cancels at its first progress event, and the DONE
 * event's count of finished tiles may exceed the count at that moment by at
 * most the tiles the other threads had started (today's groups of the
 * hybrid schedule are hundreds of tiles). */
typedef struct latency { uint32_t at_cancel, at_done; int cancelled; } latency;

static int latency_fn(const isocast_frame_info *info, void *user_data)
{
    latency *l = (latency *)user_data;
    if (info->event == ISOCAST_FRAME_DONE) {
        l->at_done = info->tiles_done;
        return 0;
    }
    if (!l->cancelled) {
        l->cancelled = 1;
        l->at_cancel = info->tiles_done;
    }
    return 1;
}

static void cancel_latency(void **state)
{
    static const mode_cfg *modes[4] = {&standard_mode, &hybrid_groups, &hybrid_static, &hybrid_dynamic};
    scene s;
    int m, threads;
    (void)state;
    scene_open(&s, 512, 512);              /* 4096 tiles of 8^2 */
    for (m = 0; m < 4; m++)
        for (threads = 1; threads <= 2; threads++) {
            /* With one thread the bound is exact.  With more, the others go on
             * while the callback runs, so a preemption of the reporting thread
             * inside it (a busy machine) can let them finish more tiles before
             * the flag is raised: the best of 5 frames must meet the bound (an
             * unresponsive schedule misses it in every frame by hundreds). */
            uint32_t best = UINT32_MAX;
            int attempt;
            for (attempt = 0; attempt < (threads == 1 ? 1 : 5) && best > (uint32_t)threads; attempt++) {
                latency l = {0, 0, 0};
                uint64_t id = 0;
                int32_t got;
                apply_mode(s.r, modes[m]);
                assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_NUM_THREADS, threads));
                assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_SCHEDULE, &got));
                assert_int_equal(got, modes[m]->schedule);
                assert_ok(isocast_renderer_get_int(s.r, ISOCAST_PARAM_NUM_THREADS, &got));
                assert_int_equal(got, threads);
                assert_ok(isocast_renderer_render(s.r, latency_fn, &l, &id));
                assert_int_equal(isocast_renderer_wait(s.r, id, -1), ISOCAST_ERR_CANCELLED);
                assert_true(l.cancelled);
                if (l.at_done - l.at_cancel < best) best = l.at_done - l.at_cancel;
            }
            print_message("# cancel latency: mode %d schedule %d, %d threads: %u tiles finished after the cancel\n",
                          modes[m]->mode, modes[m]->schedule, threads, best);
            if (best > (uint32_t)threads)
                fail_msg("mode %d schedule %d, %d threads: %u tiles finished after the cancel (best of 5)",
                         modes[m]->mode, modes[m]->schedule, threads, best);
        }
    scene_close(&s);
}

/* isocast_param_info agrees with the setters: every known parameter takes
 * its own type and refuses the others, accepts its bounds where they are
 * inclusive and refuses the integers just outside them. */
static void param_info_matches_the_setters(void **state)
{
    scene s;
    int32_t p;
    int known = 0;
    (void)state;
    scene_open(&s, 16, 16);
    assert_int_equal(isocast_param_info(ISOCAST_PARAM_ISOVALUE, NULL, NULL, NULL), ISOCAST_ERR_INVALID_ARGUMENT);
    for (p = -2; p < 100; p++) {
        isocast_param_type type;
        double lo, hi;
        isocast_vec3f zero = {0.0f, 0.0f, 0.0f};
        isocast_status st = isocast_param_info((isocast_param)p, &type, &lo, &hi);
        int32_t iv;
        double dv;
        if (st != ISOCAST_OK) {
            assert_int_equal(st, ISOCAST_ERR_UNSUPPORTED);
            assert_int_equal(isocast_renderer_get_int(s.r, (isocast_param)p, &iv), ISOCAST_ERR_UNSUPPORTED);
            assert_int_equal(isocast_renderer_get_double(s.r, (isocast_param)p, &dv), ISOCAST_ERR_UNSUPPORTED);
            continue;
        }
        known++;
        assert_true(lo <= hi);
        if (type == ISOCAST_PARAM_TYPE_INT) {
            assert_ok(isocast_renderer_get_int(s.r, (isocast_param)p, &iv));
            assert_ok(isocast_renderer_set_int(s.r, (isocast_param)p, iv));          /* the default is valid */
            assert_int_equal(isocast_renderer_set_double(s.r, (isocast_param)p, 1.0), ISOCAST_ERR_UNSUPPORTED);
            if (p != ISOCAST_PARAM_CHANNELS) {
                if (lo > INT32_MIN)
                    assert_int_equal(isocast_renderer_set_int(s.r, (isocast_param)p, (int32_t)lo - 1),
                                     ISOCAST_ERR_INVALID_ARGUMENT);
                if (hi < INT32_MAX)
                    assert_int_equal(isocast_renderer_set_int(s.r, (isocast_param)p, (int32_t)hi + 1),
                                     ISOCAST_ERR_INVALID_ARGUMENT);
                assert_ok(isocast_renderer_set_int(s.r, (isocast_param)p, (int32_t)lo));
                assert_ok(isocast_renderer_set_int(s.r, (isocast_param)p, (int32_t)hi));
            } else {
                assert_ok(isocast_renderer_set_int(s.r, (isocast_param)p, (int32_t)hi));
                assert_int_equal(isocast_renderer_set_int(s.r, (isocast_param)p, (int32_t)hi + 1),
                                 ISOCAST_ERR_INVALID_ARGUMENT);
            }
            assert_ok(isocast_renderer_set_int(s.r, (isocast_param)p, iv));
        } else if (type == ISOCAST_PARAM_TYPE_FLOAT) {
            assert_ok(isocast_renderer_get_double(s.r, (isocast_param)p, &dv));
            assert_ok(isocast_renderer_set_double(s.r, (isocast_param)p, dv));
            assert_int_equal(isocast_renderer_set_int(s.r, (isocast_param)p, 1), ISOCAST_ERR_UNSUPPORTED);
            assert_int_equal(isocast_renderer_set_double(s.r, (isocast_param)p, NAN), ISOCAST_ERR_INVALID_ARGUMENT);
            if (isfinite(hi))
                assert_int_equal(isocast_renderer_set_double(s.r, (isocast_param)p, hi + 1.0),
                                 ISOCAST_ERR_INVALID_ARGUMENT);
            if (isfinite(lo))
                assert_int_equal(isocast_renderer_set_double(s.r, (isocast_param)p, lo - 1.0),
                                 ISOCAST_ERR_INVALID_ARGUMENT);
        } else {
            isocast_vec3f v3;
            assert_int_equal(type, ISOCAST_PARAM_TYPE_VEC3);
            assert_ok(isocast_renderer_get_vec3(s.r, (isocast_param)p, &v3));
            assert_ok(isocast_renderer_set_vec3(s.r, (isocast_param)p, v3));
            assert_int_equal(isocast_renderer_set_int(s.r, (isocast_param)p, 1), ISOCAST_ERR_UNSUPPORTED);
            (void)zero;
            if (isfinite(hi)) {          /* a colour */
                isocast_vec3f big = {(float)hi + 1.0f, 0.0f, 0.0f};
                assert_int_equal(isocast_renderer_set_vec3(s.r, (isocast_param)p, big), ISOCAST_ERR_INVALID_ARGUMENT);
            }
        }
    }
    assert_int_equal(known, 41);           /* every ISOCAST_PARAM_* of the header */
    scene_close(&s);
}

/* The hit positions of a sphere volume placed at `origin` with `spacing`,
 * seen from a camera given in index units (through the double setters). */
static double *placed_sphere_positions(double origin, double spacing, int w, int h)
{
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume_desc vd = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *g = NULL, *v = NULL;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    const int n = 33;
    float *f = (float *)malloc(sizeof(float) * n * n * n);
    double *pos = (double *)malloc(sizeof(double) * 3 * w * h), eye[3], back[3], target[3];
    int i, a;
    gd.generator = ISOCAST_GEN_SPHERE;
    gd.dims[0] = gd.dims[1] = gd.dims[2] = (uint32_t)n;
    assert_ok(isocast_volume_generate(&g, &gd));
    for (i = 0; i < n * n * n; i++) {
        double s;
        assert_ok(isocast_volume_get_value(g, (uint32_t)(i % n), (uint32_t)(i / n % n), (uint32_t)(i / n / n), &s));
        f[i] = (float)s;
    }
    vd.dims[0] = vd.dims[1] = vd.dims[2] = (uint32_t)n;
    vd.type = ISOCAST_SCALAR_F32;
    vd.spacing.x = vd.spacing.y = vd.spacing.z = (float)spacing;
    vd.origin.x = vd.origin.y = vd.origin.z = (float)origin;
    vd.data = f;
    vd.data_size = sizeof(float) * n * n * n;
    assert_ok(isocast_volume_create(&v, &vd));
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    configure(r, w, h, 2, 8);
    assert_ok(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, 0.0));   /* the sphere's own isovalue */
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION64)));
    for (a = 0; a < 3; a++) {
        double o = (double)(float)origin, sp = (double)(float)spacing;
        eye[a] = o + (16.0 + (a == 0 ? 123.4567 : a == 1 ? -50.0 : 75.0)) * sp;
        target[a] = o + 16.0 * sp;
    }
    assert_ok(isocast_renderer_set_vec3d(r, ISOCAST_PARAM_CAMERA_EYE, eye));
    assert_ok(isocast_renderer_get_vec3d(r, ISOCAST_PARAM_CAMERA_EYE, back));
    assert_memory_equal(eye, back, sizeof eye);                   /* no float on the way */
    assert_ok(isocast_renderer_set_vec3d(r, ISOCAST_PARAM_CAMERA_TARGET, target));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_POSITION64, pos, sizeof(double) * 3 * w * h));
    free(f);
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
    isocast_volume_release(g);
    return pos;
}

/* A volume far from the world origin (origin 1e6, spacing 1e-6): with the
 * double camera setters and POSITION64 every hit is where the same volume at
 * the origin with unit spacing puts it, to a thousandth of a voxel (the
 * float camera would move the eye in steps of 62500 voxels there, and the
 * float POSITION channel reads 1e6 everywhere). */
static void far_from_the_origin(void **state)
{
    const int w = 48, h = 48;
    double *near = placed_sphere_positions(0.0, 1.0, w, h), *far = placed_sphere_positions(1e6, 1e-6, w, h);
    double o = (double)1e6f, sp = (double)1e-6f;
    int i, a, hits = 0;
    (void)state;
    for (i = 0; i < w * h; i++) {
        double d = 0.0;
        if ((near[3 * i] == 0.0) != (far[3 * i] == 0.0)) fail_msg("pixel %d hit in one placement only", i);
        if (near[3 * i] == 0.0) continue;
        for (a = 0; a < 3; a++) {
            double q = (far[3 * i + a] - o) / sp;
            if (fabs(q - near[3 * i + a]) > 1e-3)
                fail_msg("pixel %d axis %d: %.9g voxels far from the origin, %.9g near it", i, a, q, near[3 * i + a]);
            d += (near[3 * i + a] - 16.0) * (near[3 * i + a] - 16.0);
        }
        assert_true(fabs(sqrt(d) - 11.2) < 0.05);          /* on the sphere R = 0.7 * 16 */
        hits++;
    }
    assert_true(hits > 100);
    free(near);
    free(far);
}

/* Found by fuzzing: a denormal field of view or ortho height (> 0, finite)
 * makes the image plane's extent 0, which Phase I divided by; render now
 * refuses it.  Scene arrays of any element size and alignment are read. */
static void fuzzer_findings(void **state)
{
    scene s;
    unsigned char buf[3 * sizeof(isocast_light) + 3];
    isocast_light l;
    isocast_frame_plan plan = ISOCAST_FRAME_PLAN_INIT;
    uint64_t id;
    int i;
    (void)state;
    scene_open(&s, 32, 32);
    assert_ok(isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, 5e-324));
    assert_int_equal(isocast_renderer_render(s.r, NULL, NULL, &id), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_true(strstr(isocast_last_error_message(), "too small") != NULL);
    assert_ok(isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_FOVY, 30.0));
    assert_ok(isocast_renderer_set_int(s.r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC));
    assert_ok(isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 5e-324));
    assert_int_equal(isocast_renderer_render(s.r, NULL, NULL, &id), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_ok(isocast_renderer_set_double(s.r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 40.0));
    assert_ok(isocast_renderer_render_sync(s.r, NULL, NULL));
    /* two lights at an odd stride and an odd address: the second casts shadows */
    memset(&l, 0, sizeof l);
    l.type = ISOCAST_LIGHT_DIRECTIONAL;
    l.vector.z = -1.0f;
    l.color.x = l.color.y = l.color.z = 1.0f;
    for (i = 0; i < 2; i++) {
        l.cast_shadows = (uint32_t)i;
        memcpy(buf + 1 + (size_t)i * (sizeof l + 1), &l, sizeof l);
    }
    assert_ok(isocast_renderer_set_lights(s.r, (const isocast_light *)(const void *)(buf + 1), 2, sizeof l + 1));
    assert_ok(isocast_renderer_get_plan(s.r, &plan));
    assert_int_equal(plan.num_lights, 2);
    assert_int_equal(plan.num_shadow_lights, 1);
    scene_close(&s);
}

/* A test run with a mode_cfg as its initial state, under its own name. */
#define MODE_TEST(f, cfg) { #f "_" #cfg, f, NULL, NULL, &cfg }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(null_handles),
        cmocka_unit_test(index_desc_errors),
        cmocka_unit_test(release_orders),
        cmocka_unit_test(renderer_outlives_volume_and_index),
        cmocka_unit_test(image_sizes),
        cmocka_unit_test(unknown_and_wrong_type_params),
        cmocka_unit_test(param_defaults_and_round_trips),
        cmocka_unit_test(read_channel_errors),
        cmocka_unit_test(callback_contract),
        MODE_TEST(callback_contract, hybrid_groups),
        MODE_TEST(callback_contract, hybrid_static),
        cmocka_unit_test(render_while_in_flight),
        cmocka_unit_test(calls_from_inside_the_callback),
        cmocka_unit_test(cancel_from_callback),
        MODE_TEST(cancel_from_callback, hybrid_dynamic),
        cmocka_unit_test(cancel_from_another_thread),
        cmocka_unit_test(cancel_latency),
        cmocka_unit_test(param_info_matches_the_setters),
        cmocka_unit_test(far_from_the_origin),
        cmocka_unit_test(fuzzer_findings),
        cmocka_unit_test(wait_timeouts),
        cmocka_unit_test(wait_ids),
        cmocka_unit_test(wait_old_cancelled_frame),
        cmocka_unit_test(release_while_in_flight),
        cmocka_unit_test(release_inside_done),
        cmocka_unit_test(statistics),
        MODE_TEST(statistics, hybrid_groups),
        MODE_TEST(statistics, hybrid_static),
        MODE_TEST(statistics, hybrid_dynamic),
        cmocka_unit_test(same_result_for_any_thread_count),
        MODE_TEST(same_result_for_any_thread_count, hybrid_groups),
        MODE_TEST(same_result_for_any_thread_count, hybrid_static),
        MODE_TEST(same_result_for_any_thread_count, hybrid_dynamic),
        cmocka_unit_test(parameters_are_staged),
        MODE_TEST(parameters_are_staged, hybrid_groups),
    };
    return cmocka_run_group_tests_name("api", tests, NULL, NULL);
}
