/* fuzz_common.c - see fuzz_common.h. */
#include "fuzz_common.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- decoding ------------------------------------------------------------------ */

void fz_init(fz *f, const uint8_t *data, size_t size)
{
    f->p = data;
    f->n = size;
}

static uint64_t fz_bytes(fz *f, int k)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < k; i++) {
        uint8_t b = 0;
        if (f->n) { b = *f->p++; f->n--; }
        v |= (uint64_t)b << (8 * i);
    }
    return v;
}

uint8_t  fz_u8(fz *f)  { return (uint8_t)fz_bytes(f, 1); }
uint16_t fz_u16(fz *f) { return (uint16_t)fz_bytes(f, 2); }
uint32_t fz_u32(fz *f) { return (uint32_t)fz_bytes(f, 4); }
uint64_t fz_u64(fz *f) { return fz_bytes(f, 8); }

static const double special[] = {
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 0.25, 10.0,
    4.4e-310, -4.4e-310, 5e-324, DBL_MIN, DBL_MAX, -DBL_MAX, 1e300, -1e300,
    1e-300, 1e30, -1e30, FLT_MAX, -FLT_MAX, FLT_MIN, 1e-45, 1e-40,
    65535.0, 65536.0, 2147483648.0, -2147483649.0, 4294967296.0, 9007199254740993.0, 1e10, 1e20,
    127.5, 255.0, 255.5, 1000.0, 1000.5, 10.000001, 16.0, 4096.0,
    180.0, 179.999, 360.0, -90.0, 1e-7, 0.999, 16384.0, 16385.0,
};
#define NUM_SPECIAL (sizeof special / sizeof special[0])

double fz_double(fz *f)
{
    uint8_t b = fz_u8(f);
    if (b < NUM_SPECIAL) return special[b];
    if (b < 0xf0) return ((double)b - 150.0) / 8.0;     /* small values, both signs */
    if (b < 0xf4) return NAN;
    if (b < 0xf8) return b & 1 ? INFINITY : -INFINITY;
    {
        uint64_t bits = fz_u64(f);
        double d;
        memcpy(&d, &bits, sizeof d);
        return d;                                       /* any double, NaN payloads included */
    }
}

float fz_float(fz *f)
{
    uint8_t b = fz_u8(f);
    if (b < NUM_SPECIAL) return (float)special[b];
    if (b < 0xf0) return ((float)b - 150.0f) / 8.0f;
    if (b < 0xf4) return NAN;
    if (b < 0xf8) return b & 1 ? INFINITY : -INFINITY;
    {
        uint32_t bits = fz_u32(f);
        float x;
        memcpy(&x, &bits, sizeof x);
        return x;
    }
}

static const int32_t special_int[] = {
    0, 1, -1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 63, 64, 65, 127, 128, 255, 256, 257,
    1023, 1024, 1025, 16383, 16384, 16385, 65535, 65536, INT32_MAX, INT32_MIN, 0xfe, 0xff, 0x80, -2,
};
#define NUM_SPECIAL_INT (sizeof special_int / sizeof special_int[0])

int32_t fz_int(fz *f)
{
    uint8_t b = fz_u8(f);
    if (b < NUM_SPECIAL_INT) return special_int[b];
    if (b < 0xf0) return (int32_t)b - 100;
    return (int32_t)fz_u32(f);
}

uint32_t fz_dim(fz *f)
{
    uint8_t b = fz_u8(f);
    if (b < 0xe0) return b % 33u;
    if (b < 0xf0) return 65535u + (b & 3u) - 1u;        /* the per-axis limit and around it */
    return fz_u32(f);
}

void *fz_versioned(const void *s, size_t real, size_t claimed, int dirty)
{
    static union { long double ld; void *p; uint64_t u; unsigned char b[65536 + 256]; } buf;
    if (claimed > sizeof buf.b) claimed = sizeof buf.b;
    memset(buf.b, 0, sizeof buf.b);
    memcpy(buf.b, s, real);
    memcpy(buf.b, &claimed, sizeof claimed);
    if (dirty && claimed > real) buf.b[real + (claimed - real) / 2] = 0x5a;
    return buf.b;
}

/* ---- files ---------------------------------------------------------------------- */

static char dir[256];
static char paths[4][320];

static void remove_dir(void)
{
    int i;
    for (i = 0; i < 4; i++)
        if (paths[i][0]) remove(paths[i]);
    if (dir[0]) rmdir(dir);
}

const char *fz_dir(void)
{
    if (!dir[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(dir, sizeof dir, "%s/isocast-fuzz-XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(dir)) { perror("mkdtemp"); abort(); }
        atexit(remove_dir);
    }
    return dir;
}

const char *fz_write(int slot, const char *name, const void *data, size_t n)
{
    FILE *fp;
    snprintf(paths[slot], sizeof paths[slot], "%s/%s", fz_dir(), name);
    fp = fopen(paths[slot], "wb");
    if (!fp || (n && fwrite(data, 1, n, fp) != n) || fclose(fp) != 0) {
        perror(paths[slot]);
        abort();
    }
    return paths[slot];
}

/* ---- checks ------------------------------------------------------------------------ */

void fz_fail(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "\n==== isocast fuzz check failed: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    abort();
}

static int verbose(void)
{
    static int v = -1;
    if (v < 0) v = getenv("ISOCAST_FUZZ_VERBOSE") != NULL;
    return v;
}

void fz_log(const char *fmt, ...)
{
    va_list ap;
    if (!verbose()) return;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
}

void fz_check_status(isocast_status st, const char *what)
{
    const char *msg;
    if (verbose()) fprintf(stderr, "  %s: %s%s%s\n", what, isocast_status_name(st), st ? ": " : "",
                         st ? isocast_last_error_message() : "");
    if (st == ISOCAST_OK) return;
    if (st > 0) fz_fail("%s returned the positive status %d", what, (int)st);
    if (!strcmp(isocast_status_name(st), "ISOCAST_ERR_UNKNOWN"))
        fz_fail("%s returned the unknown status %d", what, (int)st);
    msg = isocast_last_error_message();
    if (!msg || !msg[0]) fz_fail("%s returned %s with an empty message", what, isocast_status_name(st));
}

void fz_check_out(isocast_status st, const void *out, const char *what)
{
    fz_check_status(st, what);
    if (st == ISOCAST_OK && !out) fz_fail("%s returned OK and a NULL handle", what);
    if (st != ISOCAST_OK && out) fz_fail("%s failed (%s) but set a handle", what, isocast_status_name(st));
}

void fz_check_volume(const isocast_volume *v, isocast_volume_info *info)
{
    isocast_status st;
    info->size = sizeof *info;
    st = isocast_volume_get_info(v, info);
    if (st != ISOCAST_OK) fz_fail("volume_get_info: %s", isocast_status_name(st));
    if (!(info->spacing.x > 0.0f && info->spacing.y > 0.0f && info->spacing.z > 0.0f) ||
        !isfinite(info->spacing.x) || !isfinite(info->spacing.y) || !isfinite(info->spacing.z))
        fz_fail("volume accepted with spacing (%g, %g, %g)", info->spacing.x, info->spacing.y, info->spacing.z);
    if (!isfinite(info->origin.x) || !isfinite(info->origin.y) || !isfinite(info->origin.z))
        fz_fail("volume accepted with origin (%g, %g, %g)", info->origin.x, info->origin.y, info->origin.z);
    if (isnan(info->value_min) != isnan(info->value_max) ||
        (!isnan(info->value_min) && !(info->value_min <= info->value_max)))
        fz_fail("value range %g..%g", info->value_min, info->value_max);
    if (info->dims[0] < 1 || info->dims[1] < 1 || info->dims[2] < 1)
        fz_fail("volume dims %ux%ux%u", info->dims[0], info->dims[1], info->dims[2]);
}

/* One synchronous frame; after OK the colour must be readable. */
static void frame(isocast_renderer *r, int mode, uint32_t w, uint32_t h)
{
    static uint8_t rgba[16 * 16 * 4];
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    isocast_status st;
    fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode), "set RENDER_MODE");
    st = isocast_renderer_render_sync(r, NULL, NULL);
    fz_check_status(st, "render_sync");
    if (st != ISOCAST_OK) return;
    st = isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, rgba, sizeof rgba);
    if (st != ISOCAST_OK) fz_fail("read_channel after an OK frame: %s", isocast_status_name(st));
    st = isocast_renderer_get_stats(r, &fs);
    if (st != ISOCAST_OK) fz_fail("get_stats after an OK frame: %s", isocast_status_name(st));
    if (fs.width != w || fs.height != h) fz_fail("stats say %ux%u, frame was %ux%u", fs.width, fs.height, w, h);
}

void fz_exercise_volume(isocast_volume *v, fz *f)
{
    static const uint32_t blocks[4] = {0, 4, 8, 5};
    isocast_index_desc xd = ISOCAST_INDEX_DESC_INIT;
    isocast_index_info xi = ISOCAST_INDEX_INFO_INIT;
    isocast_volume_info info;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    isocast_status st;
    uint32_t w, h;
    uint8_t b = fz_u8(f);
    fz_check_volume(v, &info);
    xd.block_size = blocks[b & 3];
    xd.num_threads = 1;
    st = isocast_index_build(&x, v, &xd);
    fz_check_out(st, x, "index_build");
    if (st != ISOCAST_OK) {
        st = isocast_index_build(&x, v, NULL);
        fz_check_out(st, x, "index_build (defaults)");
        if (st != ISOCAST_OK) return;
    }
    fz_check_status(isocast_index_get_info(x, &xi), "index_get_info");
    st = isocast_renderer_create(&r, x);
    isocast_index_release(x);            /* the renderer keeps it */
    fz_check_out(st, r, "renderer_create");
    if (st != ISOCAST_OK) return;
    w = 1u + (b >> 2 & 15u);
    h = 1u + (fz_u8(f) & 15u);
    fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, (int32_t)w), "set IMAGE_WIDTH");
    fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, (int32_t)h), "set IMAGE_HEIGHT");
    fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 1), "set NUM_THREADS");
    /* the default orbit view */
    frame(r, ISOCAST_MODE_STANDARD, w, h);
    frame(r, ISOCAST_MODE_HYBRID, w, h);
    {   /* a fixed camera off a corner, looking at the centre */
        isocast_vec3f c, eye, up = {0.0f, 0.0f, 1.0f};
        c.x = info.origin.x + 0.5f * (float)(info.dims[0] - 1) * info.spacing.x;
        c.y = info.origin.y + 0.5f * (float)(info.dims[1] - 1) * info.spacing.y;
        c.z = info.origin.z + 0.5f * (float)(info.dims[2] - 1) * info.spacing.z;
        eye.x = c.x + 2.0f * (float)info.dims[0] * info.spacing.x + 1.0f;
        eye.y = c.y + 1.5f * (float)info.dims[1] * info.spacing.y + 1.0f;
        eye.z = c.z + 1.0f * (float)info.dims[2] * info.spacing.z + 1.0f;
        fz_check_status(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, eye), "set CAMERA_EYE");
        fz_check_status(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, c), "set CAMERA_TARGET");
        fz_check_status(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, up), "set CAMERA_UP");
        if (b & 64)
            fz_check_status(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION,
                                                     ISOCAST_PROJECTION_ORTHOGRAPHIC), "set PROJECTION");
        if (!isnan(info.value_min) && (b & 128))
            fz_check_status(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE,
                                                        0.75 * info.value_min + 0.25 * info.value_max),
                            "set ISOVALUE");
    }
    frame(r, ISOCAST_MODE_STANDARD, w, h);
    frame(r, ISOCAST_MODE_HYBRID, w, h);
    isocast_renderer_release(r);
}
