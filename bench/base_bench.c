/* base_bench.c - isocast-bench-base: times the base frame (one isovalue,
 * diffuse headlight, colour + depth) in standard and hybrid mode on the two
 * datasets of the effects benchmark, with nothing but the API that existed
 * before the scene API: the generators, raw loading, the index, the
 * parameters ISOVALUE, IMAGE_*, NUM_THREADS, RENDER_MODE, CHANNELS,
 * set_orbit, render_sync, read_channel and get_stats.  So one binary runs
 * against the library before the effects and against the current one
 * (LD_LIBRARY_PATH), and bench/compare_base.sh alternates between them.
 *
 *   isocast-bench-base --prepare DIR   writes DIR/ct.raw and DIR/turbulence.raw
 *                                      (the head phantom and the turbulence,
 *                                      so every run reads the same samples)
 *   isocast-bench-base [--data DIR]    times the frames (without --data: makes
 *                                      the volumes in the process)
 *
 * Output, one record per line, tab-separated (for the script):
 *   library  PATH-of-the-loaded-libisocast  VERSION
 *   sample   LABEL DATASET MODE I MS CPU_MS (time_total_ms, and the process's CPU
 *                                           time over render_sync; after one warm-up)
 *   frame    LABEL DATASET MODE HITS HASH   (FNV-1a of the colour and depth)
 * Exit status: 0 success, 1 a library call failed, 2 bad usage.            */
#include <isocast/isocast.h>


#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PROG "isocast-bench-base"

typedef struct options {
    const char *prepare, *data, *label, *only, *mode;
    int size, image, threads, frames;
    unsigned long long seed;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: " PROG " [--prepare DIR | --data DIR] [options]\n"
        "The base frame with the pre-effects API only (see bench/compare_base.sh).\n\n"
        "  --prepare DIR   write DIR/ct.raw (u16) and DIR/turbulence.raw (u8), then exit\n"
        "  --data DIR      read the volumes written by --prepare (default: make them)\n"
        "  --size N        samples per axis (default 256; must match --prepare)\n"
        "  --seed S        phantom and turbulence seed (default 0)\n"
        "  --image N       square image edge (default 1024)\n"
        "  --threads N     render threads (default 2)\n"
        "  --frames N      timed frames per dataset and mode after one warm-up (default 3)\n"
        "  --label L       label of the sample lines (default: run)\n"
        "  --only DATASET  ct or turbulence (default both)\n"
        "  --mode MODE     standard or hybrid (default both)\n");
}

static void check(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return;
    fprintf(stderr, PROG ": %s failed: %s: %s\n", what, isocast_status_name(st), isocast_last_error_message());
    exit(1);
}

static int parse_options(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->size = 256;
    o->image = 1024;
    o->threads = 2;
    o->frames = 3;
    o->label = "run";
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) return 1;
        if (!v) { fprintf(stderr, PROG ": %s needs a value (see --help)\n", a); return -1; }
        i++;
        if (!strcmp(a, "--prepare")) o->prepare = v;
        else if (!strcmp(a, "--data")) o->data = v;
        else if (!strcmp(a, "--label")) o->label = v;
        else if (!strcmp(a, "--only")) o->only = v;
        else if (!strcmp(a, "--mode")) o->mode = v;
        else if (!strcmp(a, "--seed")) o->seed = strtoull(v, &end, 10);
        else if (!strcmp(a, "--size")) o->size = (int)strtol(v, &end, 10);
        else if (!strcmp(a, "--image")) o->image = (int)strtol(v, &end, 10);
        else if (!strcmp(a, "--threads")) o->threads = (int)strtol(v, &end, 10);
        else if (!strcmp(a, "--frames")) o->frames = (int)strtol(v, &end, 10);
        else { fprintf(stderr, PROG ": unknown option '%s' (see --help)\n", a); return -1; }
        if (end && (*end || end == v)) { fprintf(stderr, PROG ": %s: bad number '%s'\n", a, v); return -1; }
    }
    if (o->size < 8 || o->size > 1024 || o->image < 8 || o->image > 16384 || o->threads < 0 || o->threads > 256 ||
        o->frames < 1 || o->frames > 100 || (o->only && strcmp(o->only, "ct") && strcmp(o->only, "turbulence")) ||
        (o->mode && strcmp(o->mode, "standard") && strcmp(o->mode, "hybrid"))) {
        fprintf(stderr, PROG ": value out of range (see --help)\n");
        return -1;
    }
    return 0;
}

/* The path of the libisocast this process runs, from /proc/self/maps. */
static void library_path(char *buf, size_t n)
{
    FILE *f = fopen("/proc/self/maps", "r");
    char line[1024];
    snprintf(buf, n, "unknown");
    if (!f) return;
    while (fgets(line, sizeof line, f)) {
        char *p = strchr(line, '/');
        if (p && strstr(p, "libisocast.so")) {
            p[strcspn(p, "\n")] = '\0';
            snprintf(buf, n, "%s", p);
            break;
        }
    }
    fclose(f);
}

/* The library's generators: TURBULENCE, or HEAD_PHANTOM (the CT-like head,
 * u16, skin at 500; libraries before 0.2 lack it, hence --prepare). */
static isocast_volume *make_volume(const options *o, isocast_generator g)
{
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    gd.generator = g;
    gd.dims[0] = gd.dims[1] = gd.dims[2] = (uint32_t)o->size;
    gd.seed = o->seed;
    check(isocast_volume_generate(&v, &gd), "isocast_volume_generate");
    return v;
}

static int write_file(const char *dir, const char *name, const void *data, size_t bytes)
{
    char path[4096];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (!f || fwrite(data, 1, bytes, f) != bytes || fclose(f) != 0) {
        fprintf(stderr, PROG ": cannot write %s\n", path);
        return 1;
    }
    return 0;
}

static int prepare(const options *o)
{
    size_t n = (size_t)o->size, count = n * n * n, i;
    uint16_t *ct = (uint16_t *)malloc(count * sizeof *ct);
    uint8_t *tb = (uint8_t *)malloc(count);
    isocast_volume *v, *h;
    uint32_t x, y, z;
    int rc;
    if (!ct || !tb) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
    v = make_volume(o, ISOCAST_GEN_TURBULENCE);
    h = make_volume(o, ISOCAST_GEN_HEAD_PHANTOM);
    for (z = 0, i = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++) {
                double s, c;
                check(isocast_volume_get_value(v, x, y, z, &s), "isocast_volume_get_value");
                check(isocast_volume_get_value(h, x, y, z, &c), "isocast_volume_get_value");
                tb[i] = (uint8_t)(s + 0.5);
                ct[i] = (uint16_t)(c + 0.5);
            }
    isocast_volume_release(v);
    isocast_volume_release(h);
    rc = write_file(o->prepare, "ct.raw", ct, count * sizeof *ct) ||
         write_file(o->prepare, "turbulence.raw", tb, count);
    free(ct);
    free(tb);
    return rc;
}

static isocast_volume *load(const options *o, const char *name, isocast_scalar_type type)
{
    isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
    isocast_volume *v = NULL;
    char path[4096];
    snprintf(path, sizeof path, "%s/%s.raw", o->data, name);
    d.path = path;
    d.dims[0] = d.dims[1] = d.dims[2] = (uint32_t)o->size;
    d.type = type;
    check(isocast_volume_load_raw(&v, &d), path);
    return v;
}

/* CPU time of the whole process (every thread), ms: unlike the wall time it
 * leaves out the time the frame waits for a CPU on a shared machine. */
static double cpu_ms(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return NAN;
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++) { h ^= b[i]; h *= 0x100000001B3ull; }
    return h;
}

int main(int argc, char **argv)
{
    options o;
    char lib[1024];
    int rc = parse_options(argc, argv, &o), ds, m, i;
    size_t px;
    uint8_t *rgba;
    float *depth;
    if (rc == 1) { usage(stdout); return 0; }
    if (rc < 0) return 2;
    if (o.prepare) return prepare(&o);

    library_path(lib, sizeof lib);
    printf("library\t%s\t%s\n", lib, isocast_version_string());
    px = (size_t)o.image * (size_t)o.image;
    rgba = (uint8_t *)malloc(px * 4);
    depth = (float *)malloc(px * sizeof *depth);
    if (!rgba || !depth) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
    for (ds = 0; ds < 2; ds++) {
        /* the views and isovalues of isocast-bench-effects */
        const char *name = ds == 0 ? "ct" : "turbulence";
        double iso = ds == 0 ? 500.0 : 127.5;
        float phi = ds == 0 ? 72.0f : 60.0f, theta = ds == 0 ? -110.0f : 30.0f, zoom = ds == 0 ? 1.3f : 1.0f;
        isocast_volume *v;
        isocast_index *x = NULL;
        isocast_renderer *r = NULL;
        if (o.only && strcmp(o.only, name) != 0) continue;
        if (o.data) v = load(&o, name, ds == 0 ? ISOCAST_SCALAR_U16 : ISOCAST_SCALAR_U8);
        else v = make_volume(&o, ds == 0 ? ISOCAST_GEN_HEAD_PHANTOM : ISOCAST_GEN_TURBULENCE);
        check(isocast_index_build(&x, v, NULL), "isocast_index_build");
        check(isocast_renderer_create(&r, x), "isocast_renderer_create");
        check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, o.image), "set IMAGE_WIDTH");
        check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, o.image), "set IMAGE_HEIGHT");
        check(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, o.threads), "set NUM_THREADS");
        check(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS,
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH)),
              "set CHANNELS");
        check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso), "set ISOVALUE");
        check(isocast_renderer_set_orbit(r, phi, theta, zoom), "isocast_renderer_set_orbit");
        for (m = 0; m < 2; m++) {
            const char *mode = m == 0 ? "standard" : "hybrid";
            isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
            uint64_t h = 0xCBF29CE484222325ull;
            if (o.mode && strcmp(o.mode, mode) != 0) continue;
            check(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE,
                                           m == 0 ? ISOCAST_MODE_STANDARD : ISOCAST_MODE_HYBRID), "set RENDER_MODE");
            for (i = 0; i <= o.frames; i++) {                 /* frame 0: the warm-up */
                double c0 = cpu_ms(), c1;
                check(isocast_renderer_render_sync(r, NULL, NULL), "isocast_renderer_render_sync");
                c1 = cpu_ms();
                st.size = sizeof st;
                check(isocast_renderer_get_stats(r, &st), "isocast_renderer_get_stats");
                if (i)
                    printf("sample\t%s\t%s\t%s\t%d\t%.4f\t%.4f\n", o.label, name, mode, i, st.time_total_ms,
                           c1 - c0);
            }
            check(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, rgba, px * 4), "read COLOR");
            check(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, depth, px * sizeof *depth), "read DEPTH");
            h = fnv1a(fnv1a(h, rgba, px * 4), depth, px * sizeof *depth);
            printf("frame\t%s\t%s\t%s\t%llu\t%016llx\n", o.label, name, mode, (unsigned long long)st.hits,
                   (unsigned long long)h);
            fflush(stdout);
        }
        isocast_renderer_release(r);
        isocast_index_release(x);
        isocast_volume_release(v);
    }
    free(rgba);
    free(depth);
    return 0;
}
