/* test_mni152.c - one real NIfTI file: the MNI152 2009a T1 template that
 * nilearn's wheel ships (nilearn/datasets/data/
 * mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz, 1.6 MB, gzip, u8,
 * 197x233x189 at 1 mm, sform origin (-98, -134, -72)).  Not committed: the
 * test looks for it in $ISOCAST_MNI152, then in the cache that
 * tests/fetch_mni152.py fills ($XDG_CACHE_HOME/isocast, else ~/.cache/isocast),
 * and exits 77 (skipped) when it is in neither.
 *
 * The reference values (the sum and a few samples) were read from the same
 * file with Python's gzip module and numpy, independently of isocast; the
 * render (written as mni152.png in the working directory) must hit the head
 * in most of the pixels where it stands. */
#include <isocast/isocast.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NAME "mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz"
#define SKIP 77

static int failures;
#define CHECK(cond, ...) do { if (!(cond)) { fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
    fprintf(stderr, __VA_ARGS__); fprintf(stderr, "\n"); failures++; } } while (0)

static int exists(const char *p)
{
    FILE *f = fopen(p, "rb");
    if (f) fclose(f);
    return f != NULL;
}

static int find_file(char *path, size_t size)
{
    const char *env = getenv("ISOCAST_MNI152"), *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    if (env && *env) {
        snprintf(path, size, "%s", env);
        return exists(path);
    }
    if (xdg && *xdg) {
        snprintf(path, size, "%s/isocast/%s", xdg, NAME);
        if (exists(path)) return 1;
    }
    if (home && *home) {
        snprintf(path, size, "%s/.cache/isocast/%s", home, NAME);
        if (exists(path)) return 1;
    }
    return 0;
}

static int check_ok(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return 1;
    fprintf(stderr, "FAIL %s: %s: %s\n", what, isocast_status_name(st), isocast_last_error_message());
    failures++;
    return 0;
}

static void check_samples(isocast_volume *v)
{
    static const struct { uint32_t x, y, z; double want; } pts[] = {
        {98, 134, 72, 71}, {0, 0, 0, 0}, {196, 232, 188, 0}, {120, 60, 30, 206},
    };
    double sum = 0, got;
    uint32_t x, y, z;
    size_t i;
    for (i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        if (!check_ok(isocast_volume_get_value(v, pts[i].x, pts[i].y, pts[i].z, &got), "get_value")) return;
        CHECK(got == pts[i].want, "sample (%u,%u,%u) = %g, want %g", pts[i].x, pts[i].y, pts[i].z, got,
              pts[i].want);
    }
    for (z = 0; z < 189; z++)
        for (y = 0; y < 233; y++)
            for (x = 0; x < 197; x++) {
                isocast_volume_get_value(v, x, y, z, &got);
                sum += got;
            }
    CHECK(sum == 333468829.0, "sum of the samples %.0f, want 333468829", sum);
}

static void render(isocast_volume *v)
{
    isocast_index *index = NULL;
    isocast_renderer *r = NULL;
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    if (!check_ok(isocast_index_build(&index, v, NULL), "index")) return;
    if (check_ok(isocast_renderer_create(&r, index), "renderer")) {
        isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, 256);
        isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, 256);
        isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, 40.0);   /* head against air */
        isocast_renderer_set_orbit(r, 70.0f, 20.0f, 1.6f);
        if (check_ok(isocast_renderer_render_sync(r, NULL, NULL), "render") &&
            check_ok(isocast_renderer_get_stats(r, &fs), "stats")) {
            double frac = (double)fs.hits / (256.0 * 256.0);
            printf("rendered 256x256 at isovalue 40: %llu hits (%.1f%% of the pixels)\n",
                   (unsigned long long)fs.hits, 100.0 * frac);
            /* the brain fills about 40% of this view; far less means a broken volume */
            CHECK(frac > 0.25 && frac < 0.9, "hit fraction %.3f", frac);
            check_ok(isocast_renderer_write_png(r, "mni152.png"), "write_png");
        }
        isocast_renderer_release(r);
    }
    isocast_index_release(index);
}

int main(void)
{
    char path[4096];
    isocast_volume *v = NULL;
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    if (!find_file(path, sizeof path)) {
        printf("SKIP: %s not found (set ISOCAST_MNI152 or run tests/fetch_mni152.py)\n", NAME);
        return SKIP;
    }
    printf("loading %s\n", path);
    if (!check_ok(isocast_volume_load(&v, path, NULL), "load")) return 1;
    if (check_ok(isocast_volume_get_info(v, &info), "info")) {
        printf("dims %ux%ux%u, spacing %g %g %g, origin %g %g %g, type %d, range %g..%g, flags 0x%x\n",
               info.dims[0], info.dims[1], info.dims[2], info.spacing.x, info.spacing.y, info.spacing.z,
               info.origin.x, info.origin.y, info.origin.z, (int)info.type, info.value_min, info.value_max,
               (unsigned)info.flags);
        CHECK(info.format == ISOCAST_FORMAT_NIFTI, "format %d", (int)info.format);
        CHECK(info.dims[0] == 197 && info.dims[1] == 233 && info.dims[2] == 189, "dims");
        CHECK(info.spacing.x == 1 && info.spacing.y == 1 && info.spacing.z == 1, "spacing");
        CHECK(info.origin.x == -98 && info.origin.y == -134 && info.origin.z == -72, "origin");
        CHECK(info.type == ISOCAST_SCALAR_U8, "type %d", (int)info.type);
        CHECK(info.flags == 0, "flags 0x%x", (unsigned)info.flags);
        CHECK(info.value_min == 0 && info.value_max == 255, "range");
    }
    check_samples(v);
    render(v);
    isocast_volume_release(v);
    printf("%s\n", failures ? "FAILED" : "OK");
    return failures ? 1 : 0;
}
