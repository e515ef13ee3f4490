/* test_fault.c - failure injection: every allocation and thread start the
 * library makes in a scenario is made to fail in turn, and the scenario must
 * then end in ISOCAST_ERR_OUT_OF_MEMORY (or succeed with the very same output,
 * where the library degrades), never crash, and leave nothing allocated.
 *
 * The library is a copy of its sources built with -include fault_alloc.h
 * (see meson.build), so malloc, calloc, realloc, strdup, free and
 * pthread_create in src/ go through counting hooks.  A scenario is run once
 * to count its hooked calls, then once for each N = 1..count with the N-th
 * call failing.  With 2 threads the order of the calls made by concurrent
 * threads varies, so the N-th call is not always the same site; each run is
 * still held to the same rules.  Allocations inside libpng and zlib are not
 * hooked (they are not the library's code); LeakSanitizer covers their
 * cleanup when the test runs under ASan.
 *
 * Scenarios: raw load (u16 big-endian with a header offset), NRRD load
 * (detached header, gzip data), the turbulence generator; each followed by an
 * index build and a renderer with shadows, AO, specular, two isosurfaces (one
 * translucent), a capped clip plane, fog and a gradient, rendering in
 * STANDARD mode and then HYBRID mode at another image size, reading every
 * channel after each frame and writing both PNGs.  Each for 1 and 2 threads. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <isocast/isocast.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "fault_control.h"

#define NX 13
#define NY 11
#define NZ 9

static char tmpdir[64];
static char raw_path[128], nhdr_path[128], png_path[128], depth_path[128];

/* ---- what a run returns ----------------------------------------------------- */

typedef struct run_result {
    isocast_status st;      /* OK, or the first failing call's status       */
    char     msg[256];      /* its message                                   */
    char     call[64];      /* which call failed                             */
    uint64_t sum;           /* FNV-1a of every output, when st is OK         */
    uint64_t common;        /* ... of the outputs made with any thread count */
    int      created;       /* the volume was created                        */
    int      releases;      /* calls of the borrowed volume's release_fn     */
} run_result;

typedef struct scenario {
    const char *name;
    isocast_status (*load)(isocast_volume **v, uint32_t threads);
    double iso[2];
    uint32_t block_size;
} scenario;

static void fnv(uint64_t *h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++) { *h ^= b[i]; *h *= 1099511628211ull; }
}

static int fnv_file(uint64_t *h, const char *path)
{
    unsigned char buf[4096];
    size_t n;
    FILE *fp = fopen(path, "rb");
    if (!fp) return 0;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0) fnv(h, buf, n);
    fclose(fp);
    return 1;
}

/* ---- the inputs ----------------------------------------------------------------- */

/* A sphere of radius 4.5 voxels around the centre: f = 1000 (4.5 - r). */
static double field(uint32_t x, uint32_t y, uint32_t z)
{
    double dx = x - 0.5 * (NX - 1), dy = y - 0.5 * (NY - 1), dz = z - 0.5 * (NZ - 1);
    return 1000.0 * (4.5 - sqrt(dx * dx + dy * dy + dz * dz));
}

static void write_inputs(void)
{
    const unsigned offset = 7;
    FILE *fp;
    gzFile gz;
    uint32_t x, y, z;
    snprintf(tmpdir, sizeof tmpdir, "fault-XXXXXX");
    assert_non_null(mkdtemp(tmpdir));
    snprintf(raw_path, sizeof raw_path, "%s/v.raw", tmpdir);
    snprintf(nhdr_path, sizeof nhdr_path, "%s/v.nhdr", tmpdir);
    snprintf(png_path, sizeof png_path, "%s/c.png", tmpdir);
    snprintf(depth_path, sizeof depth_path, "%s/d.png", tmpdir);

    /* raw: u16 big-endian, 30000 + f, after 7 bytes of header */
    fp = fopen(raw_path, "wb");
    assert_non_null(fp);
    for (x = 0; x < offset; x++) fputc('h', fp);
    for (z = 0; z < NZ; z++)
        for (y = 0; y < NY; y++)
            for (x = 0; x < NX; x++) {
                unsigned v = (unsigned)lround(30000.0 + field(x, y, z));
                fputc((int)(v >> 8), fp);
                fputc((int)(v & 255u), fp);
            }
    assert_int_equal(fclose(fp), 0);

    /* NRRD: detached header, i16 little-endian samples f, gzip */
    fp = fopen(nhdr_path, "wb");
    assert_non_null(fp);
    fprintf(fp, "NRRD0004\ntype: short\ndimension: 3\nsizes: %d %d %d\nspacings: 1 1.25 0.75\n"
                "encoding: gzip\nendian: little\ndata file: v.raw.gz\n", NX, NY, NZ);
    assert_int_equal(fclose(fp), 0);
    {
        char gz_path[160];
        snprintf(gz_path, sizeof gz_path, "%s/v.raw.gz", tmpdir);
        gz = gzopen(gz_path, "wb6");
        assert_non_null(gz);
        for (z = 0; z < NZ; z++)
            for (y = 0; y < NY; y++)
                for (x = 0; x < NX; x++) {
                    int v = (int)lround(field(x, y, z));
                    unsigned char le[2] = {(unsigned char)(v & 255), (unsigned char)((unsigned)v >> 8 & 255u)};
                    assert_int_equal(gzwrite(gz, le, 2), 2);
                }
        assert_int_equal(gzclose(gz), Z_OK);
    }
}

static void remove_inputs(void)
{
    char p[160];
    remove(raw_path);
    remove(nhdr_path);
    snprintf(p, sizeof p, "%s/v.raw.gz", tmpdir);
    remove(p);
    remove(png_path);
    remove(depth_path);
    rmdir(tmpdir);
}

static isocast_status load_raw(isocast_volume **v, uint32_t threads)
{
    isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
    (void)threads;
    d.path = raw_path;
    d.dims[0] = NX; d.dims[1] = NY; d.dims[2] = NZ;
    d.type = ISOCAST_SCALAR_U16;
    d.endian = ISOCAST_ENDIAN_BIG;
    d.header_offset = 7;
    d.spacing.x = 1.0f; d.spacing.y = 0.8f; d.spacing.z = 1.2f;
    return isocast_volume_load_raw(v, &d);
}

static isocast_status load_nrrd(isocast_volume **v, uint32_t threads)
{
    (void)threads;
    return isocast_volume_load_nrrd(v, nhdr_path);
}

static isocast_status generate(isocast_volume **v, uint32_t threads)
{
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    g.generator = ISOCAST_GEN_TURBULENCE;
    g.dims[0] = 17; g.dims[1] = 15; g.dims[2] = 12;
    g.seed = 7;
    g.num_threads = threads;
    return isocast_volume_generate(v, &g);
}

/* Borrowed samples: release_fn runs exactly once after the last reference,
 * and never when create fails. */
static float borrowed[NX * NY * NZ];
static int borrowed_releases;

static void release_borrowed(void *ud, const void *data)
{
    (void)ud;
    if (data == borrowed) borrowed_releases++;
}

static isocast_status create_borrowed(isocast_volume **v, uint32_t threads)
{
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    uint32_t x, y, z, i = 0;
    (void)threads;
    for (z = 0; z < NZ; z++)
        for (y = 0; y < NY; y++)
            for (x = 0; x < NX; x++) borrowed[i++] = (float)field(x, y, z);
    d.dims[0] = NX; d.dims[1] = NY; d.dims[2] = NZ;
    d.type = ISOCAST_SCALAR_F32;
    d.data = borrowed;
    d.data_size = sizeof borrowed;
    d.spacing.x = 0.5f; d.spacing.y = 0.5f; d.spacing.z = 0.5f;
    d.release_fn = release_borrowed;
    return isocast_volume_create(v, &d);
}

static const scenario scenarios[] = {
    {"raw u16 big-endian", load_raw, {30000.0, 31000.0}, 4},
    {"nrrd gzip detached", load_nrrd, {0.0, 1000.0}, 4},
    {"generate turbulence", generate, {127.5, 90.0}, 8},
    {"create borrowed f32", create_borrowed, {0.0, 1000.0}, 8},
};
#define NUM_SCENARIOS 4

/* ---- one run ------------------------------------------------------------------------ */

#define STEP(expr) do { st = (expr); if (st != ISOCAST_OK) { note(res, st, #expr); goto out; } } while (0)

static void note(run_result *res, isocast_status st, const char *call)
{
    res->st = st;
    snprintf(res->msg, sizeof res->msg, "%s", isocast_last_error_message());
    snprintf(res->call, sizeof res->call, "%.63s", call);
}

/* Every channel of the last frame, into the checksum. */
static isocast_status read_all(isocast_renderer *r, uint64_t *sum, uint32_t w, uint32_t h)
{
    static unsigned char buf[64 * 64 * 12];
    isocast_channel c;
    for (c = ISOCAST_CHANNEL_COLOR; c <= ISOCAST_CHANNEL_HIT_MASK; c = (isocast_channel)(c + 1)) {
        size_t n = (size_t)w * h * isocast_channel_pixel_size(c);
        isocast_status st = isocast_renderer_read_channel(r, c, buf, sizeof buf);
        if (st != ISOCAST_OK) return st;
        fnv(sum, buf, n);
    }
    return ISOCAST_OK;
}

static isocast_status frame(isocast_renderer *r, int mode, int32_t w, int32_t h, uint64_t *sum)
{
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    isocast_status st;
    if ((st = isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode)) != ISOCAST_OK) return st;
    if ((st = isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, w)) != ISOCAST_OK) return st;
    if ((st = isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, h)) != ISOCAST_OK) return st;
    if ((st = isocast_renderer_render_sync(r, NULL, NULL)) != ISOCAST_OK) return st;
    if ((st = isocast_renderer_get_stats(r, &fs)) != ISOCAST_OK) return st;
    fnv(sum, &fs.hits, sizeof fs.hits);
    return read_all(r, sum, (uint32_t)w, (uint32_t)h);
}

static void run(const scenario *sc, uint32_t threads, run_result *res)
{
    isocast_volume *v = NULL;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    isocast_index_desc xd = ISOCAST_INDEX_DESC_INIT;
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
    isocast_isosurface surf[2] = {{0.0, {0.9f, 0.6f, 0.5f}, 0.5f}, {0.0, {0.9f, 0.9f, 0.8f}, 1.0f}};
    isocast_light lights[2] = {{ISOCAST_LIGHT_DIRECTIONAL, {0.4f, 0.6f, -0.7f}, {1, 1, 1}, 1},
                               {ISOCAST_LIGHT_HEADLIGHT, {0, 0, 0}, {0.3f, 0.3f, 0.3f}, 0}};
    float plane[4] = {1.0f, 0.2f, 0.0f, 0.0f};
    isocast_vec3f bottom = {0.1f, 0.1f, 0.3f};
    isocast_status st;
    memset(res, 0, sizeof *res);
    borrowed_releases = 0;
    res->sum = 14695981039346656037ull;
    surf[0].value = sc->iso[0];
    surf[1].value = sc->iso[1];

    STEP(sc->load(&v, threads));
    STEP(isocast_volume_get_info(v, &info));
    fnv(&res->sum, info.dims, sizeof info.dims);
    fnv(&res->sum, &info.value_min, sizeof info.value_min);
    fnv(&res->sum, &info.value_max, sizeof info.value_max);
    plane[3] = -(info.origin.x + 0.5f * (float)(info.dims[0] - 1) * info.spacing.x);
    xd.num_threads = threads;
    xd.block_size = sc->block_size;
    STEP(isocast_index_build(&x, v, &xd));
    STEP(isocast_renderer_create(&r, x));
    STEP(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, (int32_t)threads));
    STEP(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, 0xfe));   /* channels 1..7 */
    STEP(isocast_renderer_set_orbit(r, 60.0f, 30.0f, 1.2f));
    STEP(isocast_renderer_set_isosurfaces(r, surf, 2, sizeof surf[0]));
    STEP(isocast_renderer_set_lights(r, lights, 2, sizeof lights[0]));
    STEP(isocast_renderer_set_clip_planes(r, plane, 1));
    STEP(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 4));
    STEP(isocast_renderer_set_double(r, ISOCAST_PARAM_SPECULAR, 0.5));
    STEP(isocast_renderer_set_double(r, ISOCAST_PARAM_FOG_START, 10.0));
    STEP(isocast_renderer_set_double(r, ISOCAST_PARAM_FOG_END, 60.0));
    STEP(isocast_renderer_set_int(r, ISOCAST_PARAM_BACKGROUND_GRADIENT, 1));
    STEP(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_BOTTOM, bottom));
    STEP(frame(r, ISOCAST_MODE_STANDARD, 20, 18, &res->sum));
    STEP(frame(r, ISOCAST_MODE_HYBRID, 24, 21, &res->sum));
    STEP(isocast_renderer_write_png(r, png_path));
    STEP(isocast_renderer_write_depth_png(r, depth_path));
    STEP(isocast_renderer_get_thread_stats(r, threads - 1, &ts));
    if (!fnv_file(&res->sum, png_path) || !fnv_file(&res->sum, depth_path)) {
        note(res, ISOCAST_ERR_IO, "reading back the PNGs");
        goto out;
    }
    res->common = res->sum;
    if (threads > 1) {      /* a smaller pool: the renderer replaces its threads */
        STEP(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 1));
        STEP(frame(r, ISOCAST_MODE_HYBRID, 24, 21, &res->sum));
    }
    res->st = ISOCAST_OK;
out:
    /* children retain parents: any release order is allowed */
    isocast_volume_release(v);
    isocast_renderer_release(r);
    isocast_index_release(x);
    remove(png_path);
    remove(depth_path);
    res->created = v != NULL;
    res->releases = borrowed_releases;
}

/* ---- the driver ------------------------------------------------------------------------ */

/* Per site: did its failure end in an error, in a success, or both? */
#define MAX_SITES 512
static unsigned site_errors[MAX_SITES], site_survived[MAX_SITES];
static uint64_t reference[NUM_SCENARIOS][2], reference_common[NUM_SCENARIOS][2];

static void check_run(const scenario *sc, uint32_t threads, uint64_t n, const run_result *res, uint64_t ref)
{
    int site = fault_injected_site();
    const char *where = site >= 0 ? fault_site_name(site) : "(no call failed)";
    if (fault_live() != 0)
        fail_msg("%s, %u threads, call %llu failing at %s: %lld blocks still allocated after release",
                 sc->name, threads, (unsigned long long)n, where, (long long)fault_live());
    if (sc->load == create_borrowed && res->releases != res->created)
        fail_msg("%s, %u threads, call %llu failing at %s: release_fn called %d times, volume %s", sc->name,
                 threads, (unsigned long long)n, where, res->releases, res->created ? "created" : "not created");
    if (res->st == ISOCAST_OK) {
        if (res->sum != ref)
            fail_msg("%s, %u threads, call %llu failing at %s: success with different output", sc->name,
                     threads, (unsigned long long)n, where);
        if (site >= 0) site_survived[site]++;
        return;
    }
    if (site < 0)
        fail_msg("%s, %u threads: %s failed with no injected failure: %s: %s", sc->name, threads, res->call,
                 isocast_status_name(res->st), res->msg);
    /* libpng reports its own out-of-memory through its error handler, which
     * the library turns into ISOCAST_ERR_IO with libpng's message ("Out of
     * memory", or zlib's "insufficient memory"). */
    if (res->st == ISOCAST_ERR_IO && !strncmp(where, "libpng:", 7) && strstr(res->msg, "memory")) {
        site_errors[site]++;
        return;
    }
    if (res->st != ISOCAST_ERR_OUT_OF_MEMORY || res->msg[0] == '\0')
        fail_msg("%s, %u threads, call %llu failing at %s: %s returned %s (%d) with message '%s'; "
                 "expected ISOCAST_ERR_OUT_OF_MEMORY with a message", sc->name, threads,
                 (unsigned long long)n, where, res->call, isocast_status_name(res->st), (int)res->st, res->msg);
    site_errors[site]++;
}

static void inject_all(int which, uint32_t threads)
{
    const scenario *sc = &scenarios[which];
    run_result res;
    uint64_t total, n, errors = 0, survived = 0;
    fault_arm(0);
    run(sc, threads, &res);
    if (res.st != ISOCAST_OK)
        fail_msg("%s, %u threads, no failure injected: %s -> %s: %s", sc->name, threads, res.call,
                 isocast_status_name(res.st), res.msg);
    assert_int_equal(fault_live(), 0);
    total = fault_calls();
    assert_true(total > 10);
    reference[which][threads - 1] = res.sum;
    reference_common[which][threads - 1] = res.common;
    /* The output does not depend on the thread count (the 1-thread run comes first). */
    if (threads == 2) assert_true(reference_common[which][1] == reference_common[which][0]);
    /* 2 threads: the count varies a little from run to run; go a bit past it */
    for (n = 1; n <= total + (threads > 1 ? 8 : 1); n++) {
        fault_arm(n);
        run(sc, threads, &res);
        check_run(sc, threads, n, &res, reference[which][threads - 1]);
        if (fault_injected_site() >= 0) { if (res.st == ISOCAST_OK) survived++; else errors++; }
    }
    print_message("# %s, %u thread%s: %llu hooked calls; %llu injected failures ended in an error, "
                  "%llu succeeded with identical output\n", sc->name, threads, threads > 1 ? "s" : "",
                  (unsigned long long)total, (unsigned long long)errors, (unsigned long long)survived);
}

static void test_raw_1(void **s)      { (void)s; inject_all(0, 1); }
static void test_raw_2(void **s)      { (void)s; inject_all(0, 2); }
static void test_nrrd_1(void **s)     { (void)s; inject_all(1, 1); }
static void test_nrrd_2(void **s)     { (void)s; inject_all(1, 2); }
static void test_generate_1(void **s) { (void)s; inject_all(2, 1); }
static void test_generate_2(void **s) { (void)s; inject_all(2, 2); }
static void test_borrowed_1(void **s) { (void)s; inject_all(3, 1); }
static void test_borrowed_2(void **s) { (void)s; inject_all(3, 2); }

/* The sites reached, and what their failure led to. */
static void test_report_sites(void **s)
{
    int i, n = fault_num_sites(), both = 0;
    (void)s;
    assert_true(n > 0 && n <= MAX_SITES);
    print_message("# %d distinct call sites reached:\n", n);
    for (i = 0; i < n; i++) {
        const char *what = site_errors[i] && site_survived[i] ? "error or success"
                         : site_survived[i] ? "success (degrades)" : site_errors[i] ? "error" : "never failed";
        print_message("#   %-58s %8llu calls (all runs)  failure -> %s\n", fault_site_name(i),
                      (unsigned long long)fault_site_calls(i), what);
        both += site_errors[i] || site_survived[i];
    }
    /* every site reached was made to fail at least once */
    assert_int_equal(both, n);
}

static int setup(void **s) { (void)s; write_inputs(); return 0; }
static int teardown(void **s) { (void)s; remove_inputs(); return 0; }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_raw_1),      cmocka_unit_test(test_raw_2),
        cmocka_unit_test(test_nrrd_1),     cmocka_unit_test(test_nrrd_2),
        cmocka_unit_test(test_generate_1), cmocka_unit_test(test_generate_2),
        cmocka_unit_test(test_borrowed_1), cmocka_unit_test(test_borrowed_2),
        cmocka_unit_test(test_report_sites),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
