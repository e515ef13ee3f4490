/* soak_bench.c - isocast-bench-soak: a long run that must not grow.
 *
 * Phase 1 renders many small frames with one renderer, changing the
 * isovalue and the view every frame (and every 7th frame a second isosurface,
 * every 11th the render mode), reading the colour back each time.  Phase 2
 * creates, renders and releases a whole volume / index / renderer many times.
 * The resident set size (/proc/self/statm) is sampled every --sample-every
 * frames and every --sample-every/10 cycles, and printed as a curve.
 *
 * Pass, for each phase: after the warm-up (its first --warmup percent) the RSS
 * never exceeds its value at the end of the warm-up by more than
 * --threshold-kb, and the least-squares slope of the samples after the
 * warm-up stays below --max-slope-kb per 1000 frames (per 100 cycles): the
 * first catches a jump, the second a slow leak that a short run would not
 * yet have turned into a large one.
 *
 * Exit status: 0 flat, 1 a library call failed, 2 bad usage, 3 RSS grew.   */
#include <isocast/isocast.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PROG "isocast-bench-soak"
#define MAX_SAMPLES 4096

typedef struct options {
    int frames, cycles, size, image, threads, sample_every, warmup_pct;
    long threshold_kb, max_slope_kb;
} options;

typedef struct sample {
    int  step;
    long rss_kb;
} sample;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: " PROG " [options]\n"
        "Renders many frames and many whole create/render/release cycles; fails if the\n"
        "resident set size grows after the warm-up.\n\n"
        "  --frames N        frames of phase 1 (default 3000)\n"
        "  --cycles N        volume/index/renderer cycles of phase 2 (default 200)\n"
        "  --size N          volume samples per axis (default 48)\n"
        "  --image N         square image edge (default 64)\n"
        "  --threads N       render threads (default 2)\n"
        "  --sample-every N  RSS sample every N frames, every N/10 cycles (default 100)\n"
        "  --warmup P        percent of each phase before the baseline (default 10)\n"
        "  --threshold-kb K  allowed growth after the warm-up (default 2048)\n"
        "  --max-slope-kb K  allowed slope after the warm-up, KiB per 1000 frames and\n"
        "                    per 100 cycles (default 128)\n");
}

static void check(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return;
    fprintf(stderr, PROG ": %s failed: %s: %s\n", what, isocast_status_name(st), isocast_last_error_message());
    exit(1);
}

static long rss_kb(void)
{
    long pages_total = 0, pages_resident = 0;
    FILE *fp = fopen("/proc/self/statm", "r");
    if (!fp || fscanf(fp, "%ld %ld", &pages_total, &pages_resident) != 2) {
        fprintf(stderr, PROG ": cannot read /proc/self/statm\n");
        exit(1);
    }
    fclose(fp);
    return pages_resident * (sysconf(_SC_PAGESIZE) / 1024);
}

static int parse_int(const char *s, int lo, int hi, const char *name)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || v < lo || v > hi) {
        fprintf(stderr, PROG ": %s %s: use %d..%d\n", name, s, lo, hi);
        exit(2);
    }
    return (int)v;
}

static void parse(int argc, char **argv, options *o)
{
    int i;
    o->frames = 3000; o->cycles = 200; o->size = 48; o->image = 64; o->threads = 2;
    o->sample_every = 100; o->warmup_pct = 10; o->threshold_kb = 2048; o->max_slope_kb = 128;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); exit(0); }
        if (!v) { usage(stderr); exit(2); }
        if (!strcmp(a, "--frames")) o->frames = parse_int(v, 0, 10000000, a);
        else if (!strcmp(a, "--cycles")) o->cycles = parse_int(v, 0, 1000000, a);
        else if (!strcmp(a, "--size")) o->size = parse_int(v, 2, 1024, a);
        else if (!strcmp(a, "--image")) o->image = parse_int(v, 1, 4096, a);
        else if (!strcmp(a, "--threads")) o->threads = parse_int(v, 0, 256, a);
        else if (!strcmp(a, "--sample-every")) o->sample_every = parse_int(v, 10, 1000000, a);
        else if (!strcmp(a, "--warmup")) o->warmup_pct = parse_int(v, 0, 90, a);
        else if (!strcmp(a, "--threshold-kb")) o->threshold_kb = parse_int(v, 0, 1 << 30, a);
        else if (!strcmp(a, "--max-slope-kb")) o->max_slope_kb = parse_int(v, 0, 1 << 30, a);
        else { usage(stderr); exit(2); }
        i++;
    }
}

static isocast_volume *make_volume(int size, uint64_t seed)
{
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    g.generator = ISOCAST_GEN_TURBULENCE;
    g.dims[0] = g.dims[1] = g.dims[2] = (uint32_t)size;
    g.seed = seed;
    g.num_threads = 1;
    check(isocast_volume_generate(&v, &g), "volume_generate");
    return v;
}

static isocast_renderer *make_renderer(isocast_index *x, const options *o)
{
    isocast_renderer *r = NULL;
    check(isocast_renderer_create(&r, x), "renderer_create");
    check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, o->image), "set IMAGE_WIDTH");
    check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, o->image), "set IMAGE_HEIGHT");
    check(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, o->threads), "set NUM_THREADS");
    return r;
}

/* Peak after the warm-up over the value at its end, and the least-squares
 * slope after it (per `per` steps); 1 if either is over its limit. */
static int judge(const char *phase, const sample *s, int n, int warm, const options *o, const char *unit,
                 double per)
{
    long base, peak;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, slope = 0.0;
    int i, m = 0, bad;
    if (n == 0) return 0;
    if (warm >= n) warm = n - 1;
    base = s[warm].rss_kb;
    peak = base;
    for (i = warm; i < n; i++) {
        double x = s[i].step, y = (double)s[i].rss_kb;
        if (s[i].rss_kb > peak) peak = s[i].rss_kb;
        sx += x; sy += y; sxx += x * x; sxy += x * y; m++;
    }
    if (m > 1 && m * sxx - sx * sx > 0) slope = (m * sxy - sx * sy) / (m * sxx - sx * sx) * per;
    bad = peak - base > o->threshold_kb || slope > (double)o->max_slope_kb;
    printf("%s: RSS after warm-up (%s %d) %ld KiB, peak after it %ld KiB (+%ld KiB, limit +%ld); "
           "slope %.1f KiB per %.0f %s (limit %ld): %s\n", phase, unit, s[warm].step, base, peak, peak - base,
           o->threshold_kb, slope, per, unit, o->max_slope_kb, bad ? "GREW" : "flat");
    return bad;
}

int main(int argc, char **argv)
{
    static sample frames[MAX_SAMPLES], cycles[MAX_SAMPLES];
    options o;
    isocast_volume *v;
    isocast_index *x = NULL;
    isocast_renderer *r;
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    uint8_t *px;
    int f, c, nf = 0, nc = 0, grew = 0, cycle_every;
    parse(argc, argv, &o);
    cycle_every = o.sample_every / 10 > 0 ? o.sample_every / 10 : 1;
    if (o.frames / o.sample_every >= MAX_SAMPLES || o.cycles / cycle_every >= MAX_SAMPLES) {
        fprintf(stderr, PROG ": too many samples: raise --sample-every\n");
        return 2;
    }
    px = (uint8_t *)malloc((size_t)o.image * o.image * 4);
    if (!px) return 1;
    printf("# " PROG ": %d frames of %dx%d on a %d^3 turbulence, then %d create/render/release cycles; "
           "%d threads\n", o.frames, o.image, o.image, o.size, o.cycles, o.threads);

    /* ---- phase 1: one renderer, a new isovalue and view every frame */
    v = make_volume(o.size, 1);
    check(isocast_volume_get_info(v, &info), "volume_get_info");
    check(isocast_index_build(&x, v, NULL), "index_build");
    r = make_renderer(x, &o);
    frames[nf].step = 0; frames[nf++].rss_kb = rss_kb();
    for (f = 1; f <= o.frames; f++) {
        double t = (double)f / (o.frames > 0 ? o.frames : 1);
        double iso = info.value_min + (0.3 + 0.4 * (0.5 + 0.5 * sin(f * 0.37))) * (info.value_max - info.value_min);
        check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso), "set ISOVALUE");
        check(isocast_renderer_set_orbit(r, (float)(30.0 + 60.0 * t), (float)(f * 7 % 360), 1.0f + (float)(f % 3)),
              "set_orbit");
        if (f % 7 == 0) {
            isocast_isosurface s[2] = {{0, {1.0f, 0.8f, 0.6f}, 0.5f}, {0, {0.6f, 0.8f, 1.0f}, 1.0f}};
            s[0].value = iso;
            s[1].value = iso + 0.1 * (info.value_max - info.value_min);
            check(isocast_renderer_set_isosurfaces(r, s, 2, sizeof s[0]), "set_isosurfaces");
        } else if (f % 7 == 1) {
            check(isocast_renderer_set_isosurfaces(r, NULL, 0, sizeof(isocast_isosurface)), "set_isosurfaces");
        }
        if (f % 11 == 0)
            check(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE,
                                           (f / 11) % 2 ? ISOCAST_MODE_STANDARD : ISOCAST_MODE_HYBRID), "set RENDER_MODE");
        check(isocast_renderer_render_sync(r, NULL, NULL), "render_sync");
        check(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, px, (size_t)o.image * o.image * 4),
              "read_channel");
        if (f % o.sample_every == 0) { frames[nf].step = f; frames[nf++].rss_kb = rss_kb(); }
    }
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);

    /* ---- phase 2: whole handles, created and released */
    cycles[nc].step = 0; cycles[nc++].rss_kb = rss_kb();
    for (c = 1; c <= o.cycles; c++) {
        x = NULL;
        v = make_volume(o.size, (uint64_t)c);
        check(isocast_index_build(&x, v, NULL), "index_build");
        r = make_renderer(x, &o);
        check(isocast_renderer_set_orbit(r, 60.0f, (float)(c * 13 % 360), 1.0f), "set_orbit");
        check(isocast_renderer_render_sync(r, NULL, NULL), "render_sync");
        check(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, px, (size_t)o.image * o.image * 4),
              "read_channel");
        /* release orders vary: children keep their parents alive */
        if (c % 2) { isocast_volume_release(v); isocast_index_release(x); isocast_renderer_release(r); }
        else { isocast_renderer_release(r); isocast_index_release(x); isocast_volume_release(v); }
        if (c % cycle_every == 0) { cycles[nc].step = c; cycles[nc++].rss_kb = rss_kb(); }
    }
    free(px);

    printf("\n| phase | step | RSS KiB |\n| --- | ---: | ---: |\n");
    for (f = 0; f < nf; f++) printf("| frames | %d | %ld |\n", frames[f].step, frames[f].rss_kb);
    for (c = 0; c < nc; c++) printf("| cycles | %d | %ld |\n", cycles[c].step, cycles[c].rss_kb);
    printf("\n");
    grew |= judge("frames", frames, nf, (int)((long)(nf - 1) * o.warmup_pct / 100), &o, "frames", 1000.0);
    grew |= judge("cycles", cycles, nc, (int)((long)(nc - 1) * o.warmup_pct / 100), &o, "cycles", 100.0);
    return grew ? 3 : 0;
}
