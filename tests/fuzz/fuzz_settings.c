/* fuzz_settings.c - the renderer's settings API driven by a byte stream.
 *
 * The input is a sequence of operations: set_int / set_float / set_double /
 * set_vec3 on any parameter (known or not) with NaN, infinities, huge and
 * negative values; set_lights / set_isosurfaces / set_clip_planes with
 * fuzzed counts, element sizes and contents; set_orbit; getters; get_plan;
 * read_channel with fuzzed sizes; and frames (synchronous, or started and
 * cancelled from the callback at the k-th event).  The renderer is new for
 * each input, on one of three small volumes made once.  The input ends with
 * the same frame rendered in STANDARD mode (2 threads) and in HYBRID mode
 * (2 threads, then 1), which must agree bit for bit in every channel.
 *
 * Checks: every status is OK or a negative known status with a message; a
 * setter that says OK is read back by its getter unchanged; the callback's
 * events are well formed; a frame that says OK can be read.  To keep a run
 * short, each frame is made at most 16x16 pixels, 2 threads and 8 AO rays
 * (the harness resets larger values after the setter has judged them).     */
#include "fuzz_common.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_W 16
#define MAX_H 16

static isocast_index *indices[3];

static const int32_t known_params[] = {
    1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 16, 17, 18, 19, 20, 21,
    40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62,
};
#define NUM_KNOWN (int)(sizeof known_params / sizeof known_params[0])

static isocast_param pick_param(fz *f)
{
    uint8_t b = fz_u8(f);
    if (b < 4 * NUM_KNOWN) return (isocast_param)known_params[b % NUM_KNOWN];
    return (isocast_param)fz_int(f);          /* unknown ones: 0, 13, 63, -1, INT32_MAX, ... */
}

static isocast_volume *make_volume(int which)
{
    isocast_volume *v = NULL;
    isocast_status st;
    if (which < 2) {
        isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
        g.generator = which == 0 ? ISOCAST_GEN_MARSCHNER_LOBB : ISOCAST_GEN_SPHERE;
        g.type = which == 0 ? ISOCAST_SCALAR_F32 : ISOCAST_SCALAR_U8;
        g.dims[0] = g.dims[1] = g.dims[2] = 8;
        g.num_threads = 1;
        st = isocast_volume_generate(&v, &g);
    } else {
        /* anisotropic, offset, with non-finite samples */
        static float a[9 * 5 * 7];
        isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
        int i;
        for (i = 0; i < 9 * 5 * 7; i++) a[i] = (float)((i * 37) % 11) - 5.0f;
        a[17] = NAN;
        a[100] = INFINITY;
        d.dims[0] = 9; d.dims[1] = 5; d.dims[2] = 7;
        d.type = ISOCAST_SCALAR_F32;
        d.spacing.x = 0.5f; d.spacing.y = 2.0f; d.spacing.z = 1.25f;
        d.origin.x = -3.0f; d.origin.y = 100.0f; d.origin.z = 0.25f;
        d.data = a;
        d.data_size = sizeof a;
        st = isocast_volume_create(&v, &d);
    }
    if (st != ISOCAST_OK) fz_fail("fixture volume %d: %s", which, isocast_last_error_message());
    return v;
}

int LLVMFuzzerInitialize(int *argc, char ***argv);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    int i;
    (void)argc; (void)argv;
    for (i = 0; i < 3; i++) {
        isocast_volume *v = make_volume(i);
        if (isocast_index_build(&indices[i], v, NULL) != ISOCAST_OK) fz_fail("fixture index %d", i);
        isocast_volume_release(v);
    }
    return 0;
}

/* ---- setters with read-back ------------------------------------------------------ */

static void op_set_int(isocast_renderer *r, fz *f)
{
    isocast_param p = pick_param(f);
    int32_t v = fz_int(f), back;
    isocast_status st = isocast_renderer_set_int(r, p, v);
    fz_log("set_int(%d, %d)\n", (int)p, v);
    fz_check_status(st, "set_int");
    if (st != ISOCAST_OK) return;
    st = isocast_renderer_get_int(r, p, &back);
    if (st != ISOCAST_OK) fz_fail("set_int(%d, %d) OK but get_int: %s", (int)p, v, isocast_status_name(st));
    if (back != v) fz_fail("set_int(%d, %d) then get_int gives %d", (int)p, v, back);
}

static void op_set_double(isocast_renderer *r, fz *f, int as_float)
{
    isocast_param p = pick_param(f);
    double v = as_float ? (double)fz_float(f) : fz_double(f), back;
    isocast_status st;
    st = as_float ? isocast_renderer_set_float(r, p, (float)v) : isocast_renderer_set_double(r, p, v);
    fz_log("set_%s(%d, %.17g)\n", as_float ? "float" : "double", (int)p, v);
    fz_check_status(st, as_float ? "set_float" : "set_double");
    if (st != ISOCAST_OK) return;
    if (!isfinite(v)) fz_fail("set_%s(%d, %g) accepted a non-finite value", as_float ? "float" : "double", (int)p, v);
    st = isocast_renderer_get_double(r, p, &back);
    if (st != ISOCAST_OK) fz_fail("set_double(%d) OK but get_double: %s", (int)p, isocast_status_name(st));
    if (back != v) fz_fail("set_double(%d, %.17g) then get_double gives %.17g", (int)p, v, back);
}

static isocast_vec3f fz_vec3(fz *f)
{
    isocast_vec3f v;
    v.x = fz_float(f); v.y = fz_float(f); v.z = fz_float(f);
    return v;
}

static void op_set_vec3(isocast_renderer *r, fz *f)
{
    isocast_param p = pick_param(f);
    isocast_vec3f v = fz_vec3(f), back;
    isocast_status st = isocast_renderer_set_vec3(r, p, v);
    fz_log("set_vec3(%d, %.9g %.9g %.9g)\n", (int)p, v.x, v.y, v.z);
    fz_check_status(st, "set_vec3");
    if (st != ISOCAST_OK) return;
    st = isocast_renderer_get_vec3(r, p, &back);
    if (st != ISOCAST_OK) fz_fail("set_vec3(%d) OK but get_vec3: %s", (int)p, isocast_status_name(st));
    if (memcmp(&back, &v, sizeof v) != 0)
        fz_fail("set_vec3(%d, %g %g %g) then get_vec3 gives %g %g %g", (int)p, v.x, v.y, v.z, back.x, back.y, back.z);
}

/* An element size: the caller's struct as it is, a newer (larger) one, or a
 * too small one.  A real caller's struct size is a multiple of its alignment. */
static size_t pick_element_size(fz *f, size_t base, size_t align)
{
    uint8_t b = fz_u8(f);
    if (b < 0xc0) return base;
    if (b < 0xe0) return base + align * (b & 3u);
    return b & 1 ? base - 1 - (b & 7u) : 0;
}

static void op_set_lights(isocast_renderer *r, fz *f)
{
    union { double align; unsigned char b[10 * (sizeof(isocast_light) + 16)]; } u;
    unsigned char *buf = u.b;
    uint32_t count = fz_u8(f) % 11u, i;
    size_t es = pick_element_size(f, sizeof(isocast_light), 4);
    size_t stride = es >= sizeof(isocast_light) ? es : sizeof(isocast_light);
    int null = count && (fz_u8(f) & 0x80) && !(count & 1);
    memset(u.b, 0, sizeof u.b);
    for (i = 0; i < count; i++) {
        isocast_light l;
        uint8_t t = fz_u8(f);
        l.type = t < 0xf0 ? (isocast_light_type)(t % 5u) : (isocast_light_type)fz_int(f);
        l.vector = fz_vec3(f);
        l.color = fz_vec3(f);
        l.cast_shadows = fz_u8(f) & 1 ? fz_u32(f) | 1u : 0u;
        fz_log("light %u: type %d vector %.9g %.9g %.9g colour %.9g %.9g %.9g shadows %u\n", i, (int)l.type,
               l.vector.x, l.vector.y, l.vector.z, l.color.x, l.color.y, l.color.z, l.cast_shadows);
        memcpy(buf + i * stride, &l, sizeof l);
    }
    fz_check_status(isocast_renderer_set_lights(r, null ? NULL : (const isocast_light *)(void *)buf, count, es),
                    "set_lights");
}

static void op_set_isosurfaces(isocast_renderer *r, fz *f)
{
    union { double align; unsigned char b[10 * (sizeof(isocast_isosurface) + 32)]; } u;
    unsigned char *buf = u.b;
    uint32_t count = fz_u8(f) % 11u, i;
    size_t es = pick_element_size(f, sizeof(isocast_isosurface), 8);
    size_t stride = es >= sizeof(isocast_isosurface) ? es : sizeof(isocast_isosurface);
    isocast_status st;
    memset(u.b, 0, sizeof u.b);
    for (i = 0; i < count; i++) {
        isocast_isosurface s;
        s.value = fz_double(f);
        s.color = fz_vec3(f);
        s.opacity = fz_float(f);
        fz_log("surface %u: value %.17g colour %.9g %.9g %.9g opacity %.9g\n", i, s.value, s.color.x, s.color.y,
               s.color.z, s.opacity);
        memcpy(buf + i * stride, &s, sizeof s);
    }
    st = isocast_renderer_set_isosurfaces(r, (const isocast_isosurface *)(void *)buf, count, es);
    fz_check_status(st, "set_isosurfaces");
    if (st == ISOCAST_OK && count) {
        double iso, first;
        memcpy(&first, buf, sizeof first);
        fz_check_status(isocast_renderer_get_double(r, ISOCAST_PARAM_ISOVALUE, &iso), "get ISOVALUE");
        if (iso != first) fz_fail("set_isosurfaces: ISOVALUE %g is not the first surface's %g", iso, first);
    }
}

static void op_set_clip_planes(isocast_renderer *r, fz *f)
{
    float planes[4 * 8];
    uint32_t count = fz_u8(f) % 9u, i;
    for (i = 0; i < 4 * count; i++) planes[i] = fz_float(f);
    for (i = 0; i < count; i++)
        fz_log("plane %u: %.9g %.9g %.9g %.9g\n", i, planes[4 * i], planes[4 * i + 1], planes[4 * i + 2], planes[4 * i + 3]);
    fz_check_status(isocast_renderer_set_clip_planes(r, count && (fz_u8(f) & 0x80) ? NULL : planes, count),
                    "set_clip_planes");
}

static void op_set_orbit(isocast_renderer *r, fz *f)
{
    float phi = fz_float(f), theta = fz_float(f), zoom = fz_float(f);
    isocast_status st = isocast_renderer_set_orbit(r, phi, theta, zoom);
    fz_log("set_orbit(%.9g, %.9g, %.9g)\n", phi, theta, zoom);
    fz_check_status(st, "set_orbit");
    if (st == ISOCAST_OK) {
        isocast_vec3f eye, target, up;
        fz_check_status(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_EYE, &eye), "get EYE");
        fz_check_status(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, &target), "get TARGET");
        fz_check_status(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_UP, &up), "get UP");
        if (!isfinite(eye.x + eye.y + eye.z + target.x + target.y + target.z + up.x + up.y + up.z))
            fz_fail("set_orbit(%g, %g, %g) OK but the camera is not finite", phi, theta, zoom);
    }
}

static void op_get(isocast_renderer *r, fz *f)
{
    isocast_param p = pick_param(f);
    int32_t i;
    float x;
    double d;
    isocast_vec3f v;
    isocast_frame_plan plan = ISOCAST_FRAME_PLAN_INIT;
    fz_check_status(isocast_renderer_get_int(r, p, &i), "get_int");
    fz_check_status(isocast_renderer_get_float(r, p, &x), "get_float");
    fz_check_status(isocast_renderer_get_double(r, p, &d), "get_double");
    fz_check_status(isocast_renderer_get_vec3(r, p, &v), "get_vec3");
    if (fz_u8(f) & 1) plan.size = fz_u16(f);
    fz_check_status(isocast_renderer_get_plan(r, (isocast_frame_plan *)fz_versioned(&plan, sizeof plan, plan.size, 0)),
                    "get_plan");
}

static void op_read(isocast_renderer *r, fz *f)
{
    static uint8_t buf[MAX_W * MAX_H * 12 + 16];
    uint8_t b = fz_u8(f);
    isocast_channel c = b < 0xf0 ? (isocast_channel)(b % 9u) : (isocast_channel)fz_int(f);
    size_t n = fz_u8(f) & 1 ? sizeof buf : fz_u16(f) % sizeof buf;
    isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
    fz_check_status(isocast_renderer_read_channel(r, c, buf, n), "read_channel");
    fz_check_status(isocast_renderer_get_thread_stats(r, fz_u8(f) % 4u, &ts), "get_thread_stats");
}

/* ---- frames ------------------------------------------------------------------------ */

typedef struct cb_state {
    int events, cancel_at, done;
    isocast_status done_status;
} cb_state;

static int on_frame(const isocast_frame_info *info, void *ud)
{
    cb_state *s = (cb_state *)ud;
    s->events++;
    if (info->event != ISOCAST_FRAME_PROGRESS && info->event != ISOCAST_FRAME_DONE)
        fz_fail("callback event %d", (int)info->event);
    if (s->done) fz_fail("an event after DONE");
    if (!(info->progress >= 0.0f && info->progress <= 1.0f) || info->tiles_done > info->tiles_total)
        fz_fail("progress %g, tiles %u of %u", info->progress, info->tiles_done, info->tiles_total);
    if (info->event == ISOCAST_FRAME_DONE) {
        s->done = 1;
        s->done_status = info->status;
        fz_check_status(info->status, "DONE event status");
        if (info->status == ISOCAST_OK && !info->stats) fz_fail("DONE OK without stats");
    }
    return s->events == s->cancel_at;
}

/* Keeps a frame small whatever the fuzzer set (after the setters judged it). */
static void bound_frame(isocast_renderer *r)
{
    int32_t v;
    isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_WIDTH, &v);
    if (v > MAX_W) isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, MAX_W);
    isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, &v);
    if (v > MAX_H) isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, MAX_H);
    isocast_renderer_get_int(r, ISOCAST_PARAM_NUM_THREADS, &v);
    if (v == 0 || v > 2) isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 2);
    isocast_renderer_get_int(r, ISOCAST_PARAM_AO_SAMPLES, &v);
    if (v > 8) isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 8);
}

static void op_frame(isocast_renderer *r, fz *f, int mode)
{
    static uint8_t rgba[MAX_W * MAX_H * 4];
    cb_state s;
    uint64_t id = 0;
    isocast_status st, w;
    uint8_t b = fz_u8(f);
    int32_t width, height;
    memset(&s, 0, sizeof s);
    bound_frame(r);
    if (mode) fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode), "set RENDER_MODE");
    s.cancel_at = b & 0x80 ? 1 + (b & 7) : 0;
    st = isocast_renderer_render(r, (b & 0x40) ? NULL : on_frame, &s, &id);
    fz_log("frame: mode %d, cancel at %d, callback %d\n", mode, s.cancel_at, !(b & 0x40));
    fz_check_status(st, "render");
    if (st != ISOCAST_OK) {
        if (id != 0) fz_fail("render failed but gave frame id %llu", (unsigned long long)id);
        return;
    }
    w = isocast_renderer_wait(r, id, -1);
    fz_check_status(w, "wait");
    if ((b & 0x40) == 0) {
        if (!s.done) fz_fail("wait returned before the DONE event");
        if (s.done_status != w) fz_fail("DONE said %s, wait says %s", isocast_status_name(s.done_status),
                                        isocast_status_name(w));
    }
    if (w != ISOCAST_OK) {
        if (w != ISOCAST_ERR_CANCELLED && s.cancel_at == 0 && !(b & 0x40))
            fz_fail("an uncancelled frame failed: %s: %s", isocast_status_name(w), isocast_last_error_message());
        return;
    }
    isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_WIDTH, &width);
    isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, &height);
    st = isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, rgba, sizeof rgba);
    if (st != ISOCAST_OK && st != ISOCAST_ERR_INVALID_OPERATION)   /* colour may be off */
        fz_fail("read_channel(COLOR) after an OK frame: %s", isocast_status_name(st));
    (void)width; (void)height;
}

/* The same settings in STANDARD mode with 2 threads, HYBRID with 2 and
 * HYBRID with 1: every channel must come out bit for bit the same (the
 * hybrid method returns the standard method's hits, for any thread count). */
static void final_compare(isocast_renderer *r)
{
    static const int32_t modes[3] = {ISOCAST_MODE_STANDARD, ISOCAST_MODE_HYBRID, ISOCAST_MODE_HYBRID};
    static const int32_t threads[3] = {2, 2, 1};
    static uint8_t out[3][8][MAX_W * MAX_H * 12];
    isocast_status st[3], ch[3][8];
    int32_t w = 0, h = 0;
    int m, c;
    bound_frame(r);
    for (m = 0; m < 3; m++) {
        fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, modes[m]), "set RENDER_MODE");
        fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, threads[m]), "set NUM_THREADS");
        st[m] = isocast_renderer_render_sync(r, NULL, NULL);
        fz_check_status(st[m], "render_sync (final)");
        if (st[m] != st[0])
            fz_fail("mode %d with %d threads: %s, mode %d with %d: %s", modes[0], threads[0],
                    isocast_status_name(st[0]), modes[m], threads[m], isocast_status_name(st[m]));
        if (st[m] != ISOCAST_OK) return;
        for (c = ISOCAST_CHANNEL_COLOR; c <= ISOCAST_CHANNEL_HIT_MASK; c++) {
            ch[m][c] = isocast_renderer_read_channel(r, (isocast_channel)c, out[m][c], sizeof out[m][c]);
            fz_check_status(ch[m][c], "read_channel (final)");
        }
    }
    isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_WIDTH, &w);
    isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, &h);
    for (m = 1; m < 3; m++)
        for (c = ISOCAST_CHANNEL_COLOR; c <= ISOCAST_CHANNEL_HIT_MASK; c++) {
            size_t px = isocast_channel_pixel_size((isocast_channel)c), n = (size_t)w * h * px, i;
            if (ch[m][c] != ch[0][c]) fz_fail("channel %d: read %s and %s", c, isocast_status_name(ch[0][c]),
                                              isocast_status_name(ch[m][c]));
            if (ch[m][c] != ISOCAST_OK) continue;
            for (i = 0; i < n; i++)
                if (out[m][c][i] != out[0][c][i])
                    fz_fail("channel %d pixel (%zu,%zu): mode %d with %d threads differs from mode %d with %d",
                            c, i / px % (size_t)w, i / px / (size_t)w, modes[m], threads[m], modes[0], threads[0]);
        }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    isocast_renderer *r = NULL;
    isocast_status st;
    int ops = 0;
    fz f;
    fz_init(&f, data, size);
    {
        uint8_t which = fz_u8(&f) % 3u;
        fz_log("volume %d\n", which);
        st = isocast_renderer_create(&r, indices[which]);
    }
    fz_check_out(st, r, "renderer_create");
    if (st != ISOCAST_OK) return 0;
    isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, 12);
    isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, 10);
    isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 1);
    while (f.n && ops++ < 64) {
        switch (fz_u8(&f) % 12u) {
        case 0:  op_set_int(r, &f); break;
        case 1:  op_set_double(r, &f, 0); break;
        case 2:  op_set_double(r, &f, 1); break;
        case 3:  op_set_vec3(r, &f); break;
        case 4:  op_set_lights(r, &f); break;
        case 5:  op_set_isosurfaces(r, &f); break;
        case 6:  op_set_clip_planes(r, &f); break;
        case 7:  op_set_orbit(r, &f); break;
        case 8:  op_get(r, &f); break;
        case 9:  op_read(r, &f); break;
        case 10: op_frame(r, &f, 0); break;
        default: op_set_int(r, &f); break;
        }
    }
    final_compare(r);
    isocast_renderer_release(r);
    return 0;
}
