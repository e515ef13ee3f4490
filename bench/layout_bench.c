/* layout_bench.c - isocast-bench-layout: the same samples read in the caller's
 * linear layout (a borrowed array) or copied into the library's 4^3 bricks.
 * Decides what isocast_volume_create does with borrowed data.
 *
 *   isocast-bench-layout [--size N] [--image N] [--threads N] [--repeat N] [--gen ml|turbulence]
 */
#include <isocast/isocast.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void die(const char *what, isocast_status st)
{
    fprintf(stderr, "%s: %s (%s)\n", what, isocast_last_error_message(), isocast_status_name(st));
    exit(1);
}

static void no_release(void *ud, const void *data) { (void)ud; (void)data; }

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double frame_ms(isocast_renderer *r)
{
    isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
    isocast_status s = isocast_renderer_render_sync(r, NULL, NULL);
    if (s) die("render", s);
    if ((s = isocast_renderer_get_stats(r, &st))) die("stats", s);
    return st.time_total_ms;
}

int main(int argc, char **argv)
{
    uint32_t n = 256, image = 1024, threads = 2, repeat = 5, i, x, y, z;
    isocast_generator gen = ISOCAST_GEN_MARSCHNER_LOBB;
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    isocast_volume *src, *vol[2];
    isocast_index *idx[2];
    isocast_renderer *r[2];
    size_t elem, count;
    unsigned char *linear;
    int a, mode;
    isocast_status st;
    for (a = 1; a + 1 < argc; a += 2) {
        if (!strcmp(argv[a], "--size")) n = (uint32_t)atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--image")) image = (uint32_t)atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--threads")) threads = (uint32_t)atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--repeat")) repeat = (uint32_t)atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--gen")) gen = strcmp(argv[a + 1], "turbulence") ? ISOCAST_GEN_MARSCHNER_LOBB : ISOCAST_GEN_TURBULENCE;
        else { fprintf(stderr, "unknown option %s\n", argv[a]); return 2; }
    }
    if (repeat < 1 || repeat > 100 || n < 2 || image < 1) { fprintf(stderr, "bad sizes\n"); return 2; }
    gd.generator = gen;
    gd.dims[0] = gd.dims[1] = gd.dims[2] = n;
    if ((st = isocast_volume_generate(&src, &gd))) die("generate", st);
    if ((st = isocast_volume_get_info(src, &info))) die("info", st);
    elem = isocast_scalar_size(info.type);
    count = (size_t)n * n * n;
    linear = (unsigned char *)malloc(count * elem);
    if (!linear) { fprintf(stderr, "out of memory\n"); return 1; }
    /* the caller's x-fastest array, sample by sample */
    for (i = 0, z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++) {
                double v;
                isocast_volume_get_value(src, x, y, z, &v);
                if (elem == 1) linear[i] = (unsigned char)v;
                else ((float *)linear)[i] = (float)v;
            }
    for (a = 0; a < 2; a++) {
        isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
        d.dims[0] = d.dims[1] = d.dims[2] = n;
        d.type = info.type;
        d.data = linear;
        d.data_size = count * elem;
        if (a == 1) d.release_fn = no_release;       /* borrowed: read in place */
        if ((st = isocast_volume_create(&vol[a], &d))) die("volume", st);
        if ((st = isocast_index_build(&idx[a], vol[a], NULL))) die("index", st);
        if ((st = isocast_renderer_create(&r[a], idx[a]))) die("renderer", st);
        isocast_renderer_set_int(r[a], ISOCAST_PARAM_IMAGE_WIDTH, (int32_t)image);
        isocast_renderer_set_int(r[a], ISOCAST_PARAM_IMAGE_HEIGHT, (int32_t)image);
        isocast_renderer_set_int(r[a], ISOCAST_PARAM_NUM_THREADS, (int32_t)threads);
        isocast_renderer_set_orbit(r[a], 45.0f, 22.5f, 1.0f);
    }
    printf("# layout: %s %u^3, %ux%u, %u threads, median of %u (interleaved)\n\n",
           gen == ISOCAST_GEN_TURBULENCE ? "turbulence" : "ml", n, image, image, threads, repeat);
    printf("| mode | view | bricked ms | linear (borrowed) ms | linear / bricked |\n|---|---|---|---|---|\n");
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
        int zoom;
        for (zoom = 1; zoom <= 4; zoom *= 4) {
            double t[2][100];
            for (a = 0; a < 2; a++) {
                isocast_renderer_set_int(r[a], ISOCAST_PARAM_RENDER_MODE, mode);
                isocast_renderer_set_orbit(r[a], 45.0f, 22.5f, (float)zoom);
                frame_ms(r[a]);                           /* warm-up */
            }
            for (i = 0; i < repeat; i++)
                for (a = 0; a < 2; a++) t[a][i] = frame_ms(r[a]);
            for (a = 0; a < 2; a++) qsort(t[a], repeat, sizeof t[a][0], cmp_double);
            printf("| %s | %s | %.1f | %.1f | %.3f |\n", mode == ISOCAST_MODE_HYBRID ? "hybrid" : "standard",
                   zoom == 1 ? "far 45-22.5" : "close 45-22.5", t[0][repeat / 2], t[1][repeat / 2],
                   t[1][repeat / 2] / t[0][repeat / 2]);
        }
    }
    for (a = 0; a < 2; a++) {
        isocast_renderer_release(r[a]);
        isocast_index_release(idx[a]);
        isocast_volume_release(vol[a]);
    }
    isocast_volume_release(src);
    free(linear);
    return 0;
}
