/* test_png_wb.c - the internal PNG writers, read back with libpng. */
#include "testutil.h"
#include "isocast_internal.h"

#include <dirent.h>
#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct png_read {
    uint32_t w, h;
    int depth, color_type;
    size_t row_bytes;
    unsigned char *pixels;        /* rows top to bottom, 16-bit samples big-endian as stored */
} png_read;

/* Reads a whole PNG without transformations; returns 0 on any failure. */
static int read_png(const char *path, png_read *out)
{
    FILE *fp = fopen(path, "rb");
    png_structp png;
    png_infop info;
    unsigned char *volatile pixels = NULL;
    png_bytep *volatile rows = NULL;
    png_uint_32 w, h, y;
    int depth, ctype;
    memset(out, 0, sizeof *out);
    if (!fp) return 0;
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) { fclose(fp); return 0; }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        free(pixels);
        free(rows);
        fclose(fp);
        return 0;
    }
    png_init_io(png, fp);
    png_read_info(png, info);
    png_get_IHDR(png, info, &w, &h, &depth, &ctype, NULL, NULL, NULL);
    out->w = w; out->h = h; out->depth = depth; out->color_type = ctype;
    out->row_bytes = png_get_rowbytes(png, info);
    pixels = (unsigned char *)malloc(out->row_bytes * h);
    rows = (png_bytep *)malloc(sizeof(png_bytep) * h);
    if (!pixels || !rows) png_error(png, "out of memory");
    for (y = 0; y < h; y++) rows[y] = pixels + (size_t)y * out->row_bytes;
    png_read_image(png, rows);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    free(rows);
    fclose(fp);
    out->pixels = pixels;
    return 1;
}

static void check_rgba_round_trip(const char *path, uint32_t w, uint32_t h, const uint8_t *rgba)
{
    png_read r;
    assert_ok(isocast__png_write_rgba8(path, w, h, rgba));
    assert_true(read_png(path, &r));
    assert_int_equal(r.w, w);
    assert_int_equal(r.h, h);
    assert_int_equal(r.depth, 8);
    assert_int_equal(r.color_type, PNG_COLOR_TYPE_RGBA);
    assert_int_equal(r.row_bytes, (size_t)w * 4u);
    assert_memory_equal(r.pixels, rgba, (size_t)w * h * 4u);
    free(r.pixels);
    assert_int_equal(remove(path), 0);
}

static void test_rgba8_small(void **state)
{
    enum { W = 7, H = 5 };
    uint8_t px[W * H * 4];
    uint32_t x, y;
    (void)state;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            uint8_t *p = px + 4 * (x + W * y);
            p[0] = (uint8_t)(x * 30); p[1] = (uint8_t)(y * 50);
            p[2] = (uint8_t)((x ^ y) * 17); p[3] = (uint8_t)(255 - x * y);
        }
    check_rgba_round_trip("png_wb_small.png", W, H, px);
    /* row 0 is the top: the first stored row is the first row given */
    {
        png_read r;
        assert_ok(isocast__png_write_rgba8("png_wb_top.png", W, H, px));
        assert_true(read_png("png_wb_top.png", &r));
        assert_int_equal(r.pixels[1], 0);                       /* y = 0 */
        assert_int_equal(r.pixels[(H - 1) * W * 4 + 1], 200);   /* y = 4 */
        free(r.pixels);
        remove("png_wb_top.png");
    }
    {
        uint8_t one[4] = {1, 2, 3, 4};
        check_rgba_round_trip("png_wb_one.png", 1, 1, one);
    }
}

static void test_rgba8_large_random(void **state)
{
    enum { W = 301, H = 203 };
    uint8_t *px = (uint8_t *)malloc(W * H * 4);
    uint64_t rs = 42;
    size_t i;
    (void)state;
    assert_non_null(px);
    for (i = 0; i < (size_t)W * H * 4; i++) px[i] = (uint8_t)(tu_rand(&rs) >> 56);
    check_rgba_round_trip("png_wb_large.png", W, H, px);
    /* overwriting an existing file */
    tu_write_file("png_wb_large.png", "junk", 4);
    check_rgba_round_trip("png_wb_large.png", W, H, px);
    free(px);
}

static void test_gray16(void **state)
{
    enum { W = 9, H = 4 };
    uint16_t g[W * H];
    png_read r;
    uint32_t i;
    (void)state;
    for (i = 0; i < W * H; i++) g[i] = (uint16_t)(i * 1871u + 3u);
    g[0] = 0; g[1] = 1; g[2] = 0x0102; g[3] = 0x8000; g[4] = 65535; g[W * H - 1] = 0xfe01;
    assert_ok(isocast__png_write_gray16("png_wb_gray.png", W, H, g));
    assert_true(read_png("png_wb_gray.png", &r));
    assert_int_equal(r.w, W);
    assert_int_equal(r.h, H);
    assert_int_equal(r.depth, 16);
    assert_int_equal(r.color_type, PNG_COLOR_TYPE_GRAY);
    assert_int_equal(r.row_bytes, W * 2);
    /* PNG stores 16-bit samples big-endian, whatever the host */
    for (i = 0; i < W * H; i++) {
        unsigned v = ((unsigned)r.pixels[2 * i] << 8) | r.pixels[2 * i + 1];
        if (v != g[i]) fail_msg("grey sample %u: read %u, wrote %u", i, v, (unsigned)g[i]);
    }
    assert_int_equal(r.pixels[4], 0x01);   /* 0x0102: high byte first */
    assert_int_equal(r.pixels[5], 0x02);
    free(r.pixels);
    assert_int_equal(remove("png_wb_gray.png"), 0);
}

static void test_errors(void **state)
{
    uint8_t px[16] = {0};
    uint16_t g[4] = {0};
    isocast_status st;
    (void)state;
    assert_int_equal(isocast__png_write_rgba8(NULL, 1, 1, px), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast__png_write_rgba8("png_wb_x.png", 1, 1, NULL), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast__png_write_rgba8("png_wb_x.png", 0, 1, px), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast__png_write_rgba8("png_wb_x.png", 1, 0, px), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast__png_write_gray16(NULL, 1, 1, g), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast__png_write_gray16("png_wb_x.png", 2, 2, NULL), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast__png_write_gray16("png_wb_x.png", 0, 0, g), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_null(fopen("png_wb_x.png", "rb"));       /* nothing was created */

    st = isocast__png_write_rgba8("no-such-dir-isocast/out.png", 2, 2, px);
    assert_int_equal(st, ISOCAST_ERR_IO);
    assert_non_null(strstr(isocast_last_error_message(), "no-such-dir-isocast/out.png"));
    assert_non_null(strstr(isocast_last_error_message(), strerror(ENOENT)));
    st = isocast__png_write_gray16("no-such-dir-isocast/out.png", 2, 2, g);
    assert_int_equal(st, ISOCAST_ERR_IO);
    assert_non_null(strstr(isocast_last_error_message(), strerror(ENOENT)));

    /* a device that accepts the open but no bytes */
    {
        FILE *fp = fopen("/dev/full", "wb");
        if (fp) {
            fclose(fp);
            assert_int_equal(isocast__png_write_rgba8("/dev/full", 2, 2, px), ISOCAST_ERR_IO);
            assert_int_equal(isocast__png_write_gray16("/dev/full", 2, 2, g), ISOCAST_ERR_IO);
        }
    }
}

/* ---- failures: never a partial file, the right status and message ------------------ */

static isocast__png_image random_image(uint32_t w, uint32_t h, int gray16, uint64_t seed)
{
    isocast__png_image img;
    size_t n = (size_t)w * h * (gray16 ? 2u : 4u), i;
    unsigned char *p = (unsigned char *)malloc(n);
    assert_non_null(p);
    for (i = 0; i < n; i++) p[i] = (unsigned char)(tu_rand(&seed) >> 56);
    img.w = w; img.h = h; img.gray16 = gray16; img.pixels = p;
    return img;
}

/* Files in the working directory whose name starts with prefix. */
static int count_files(const char *prefix)
{
    DIR *d = opendir(".");
    struct dirent *e;
    int n = 0;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL)
        if (!strncmp(e->d_name, prefix, strlen(prefix))) n++;
    closedir(d);
    return n;
}

static int file_equals(const char *path, const char *text)
{
    char buf[256];
    FILE *fp = fopen(path, "rb");
    size_t n;
    if (!fp) return 0;
    n = fread(buf, 1, sizeof buf, fp);
    fclose(fp);
    return n == strlen(text) && !memcmp(buf, text, n);
}

/* A full device: libpng's own "Write Error" would hide the cause; the
 * message carries errno's text, both when a write fails inside libpng (a
 * large image) and when only the final flush does (a small one). */
static void full_disk_reports_errno(void **state)
{
    const isocast__png_image imgs[] = {random_image(301, 203, 0, 1), random_image(2, 2, 0, 2),
                                       random_image(300, 100, 1, 3), random_image(1, 1, 1, 4)};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof imgs / sizeof imgs[0]; i++) {
        FILE *fp = fopen("/dev/full", "wb");
        isocast_status st;
        if (!fp) { print_message("# no /dev/full here\n"); break; }
        st = isocast__png_write_stream(fp, "/dev/full", &imgs[i], NULL);
        fclose(fp);
        assert_int_equal(st, ISOCAST_ERR_IO);
        assert_non_null(strstr(isocast_last_error_message(), strerror(ENOSPC)));
        assert_null(strstr(isocast_last_error_message(), "Write Error"));
        /* the path-level writer writes a device directly, with the same report */
        st = isocast__png_write_file("/dev/full", &imgs[i], NULL);
        assert_int_equal(st, ISOCAST_ERR_IO);
        assert_non_null(strstr(isocast_last_error_message(), strerror(ENOSPC)));
    }
    for (i = 0; i < sizeof imgs / sizeof imgs[0]; i++) free((void *)imgs[i].pixels);
}

/* A write that fails after some bytes (as on a full disk): IO with errno's
 * text, no file left (neither the target nor a temporary), and an existing
 * target keeps its bytes. */
static void failed_write_leaves_nothing(void **state)
{
    const isocast__png_image img = random_image(301, 203, 0, 5), g = random_image(64, 64, 1, 6);
    const long cuts[] = {0, 1, 8, 33, 100, 5000, 60000};
    size_t i;
    int existing;
    (void)state;
    remove("png_wb_cut.png");
    for (existing = 0; existing <= 1; existing++)
        for (i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
            isocast__png_faults f = {-1, cuts[i]};
            isocast_status st;
            if (existing) tu_write_file("png_wb_cut.png", "the old bytes", 13);
            st = isocast__png_write_file("png_wb_cut.png", i % 2 ? &g : &img, &f);
            assert_int_equal(st, ISOCAST_ERR_IO);
            assert_non_null(strstr(isocast_last_error_message(), strerror(ENOSPC)));
            assert_non_null(strstr(isocast_last_error_message(), "png_wb_cut.png"));
            if (existing) assert_true(file_equals("png_wb_cut.png", "the old bytes"));
            else assert_null(fopen("png_wb_cut.png", "rb"));
            assert_int_equal(count_files("png_wb_cut.png"), existing);   /* no temporary file */
        }
    remove("png_wb_cut.png");
    free((void *)img.pixels);
    free((void *)g.pixels);
}

/* Every allocation libpng makes, failed in turn: OUT_OF_MEMORY (not IO), no
 * file left, the old target untouched; with enough allocations it works. */
static void allocation_failure_is_out_of_memory(void **state)
{
    const isocast__png_image img = random_image(97, 61, 0, 7), g = random_image(40, 30, 1, 8);
    int k, existing, which, ok;
    (void)state;
    for (which = 0; which < 2; which++)
        for (existing = 0; existing <= 1; existing++) {
            ok = 0;
            for (k = 0; k < 200 && !ok; k++) {
                isocast__png_faults f = {k, -1};
                isocast_status st;
                if (existing) tu_write_file("png_wb_oom.png", "old", 3);
                else remove("png_wb_oom.png");
                st = isocast__png_write_file("png_wb_oom.png", which ? &g : &img, &f);
                if (st == ISOCAST_OK) { ok = 1; break; }
                if (st != ISOCAST_ERR_OUT_OF_MEMORY)
                    fail_msg("allocation %d failed: %s (%s), want OUT_OF_MEMORY", k, isocast_status_name(st),
                             isocast_last_error_message());
                if (existing) assert_true(file_equals("png_wb_oom.png", "old"));
                else assert_null(fopen("png_wb_oom.png", "rb"));
                assert_int_equal(count_files("png_wb_oom.png"), existing);
            }
            assert_true(ok);
            print_message("# %s, %s target: works from %d allocations on\n", which ? "grey" : "rgba",
                          existing ? "an existing" : "no", k);
            assert_true(k >= 2);                     /* some allocations were failed first */
            {
                png_read r;
                assert_true(read_png("png_wb_oom.png", &r));
                assert_int_equal(r.w, which ? g.w : img.w);
                free(r.pixels);
            }
            assert_int_equal(count_files("png_wb_oom.png"), 1);
            remove("png_wb_oom.png");
        }
    free((void *)img.pixels);
    free((void *)g.pixels);
}

/* A replaced file keeps its permissions; a new one gets the umask's; a
 * symbolic link stays a link to the rewritten file. */
static void permissions_and_links(void **state)
{
    const isocast__png_image img = random_image(5, 3, 0, 9);
    struct stat st;
    mode_t mask = umask(022);
    png_read r;
    (void)state;
    umask(mask);
    remove("png_wb_mode.png");
    assert_ok(isocast__png_write_file("png_wb_mode.png", &img, NULL));
    assert_int_equal(stat("png_wb_mode.png", &st), 0);
    assert_int_equal(st.st_mode & 0777, 0666 & ~mask);
    assert_int_equal(chmod("png_wb_mode.png", 0640), 0);
    assert_ok(isocast__png_write_file("png_wb_mode.png", &img, NULL));
    assert_int_equal(stat("png_wb_mode.png", &st), 0);
    assert_int_equal(st.st_mode & 0777, 0640);
    remove("png_wb_link.png");
    if (symlink("png_wb_mode.png", "png_wb_link.png") == 0) {
        assert_ok(isocast__png_write_file("png_wb_link.png", &img, NULL));
        assert_int_equal(lstat("png_wb_link.png", &st), 0);
        assert_true(S_ISLNK(st.st_mode));
        assert_true(read_png("png_wb_mode.png", &r));
        assert_int_equal(r.w, 5);
        free(r.pixels);
        assert_int_equal(count_files("png_wb_mode.png"), 1);
        remove("png_wb_link.png");
    }
    remove("png_wb_mode.png");
    free((void *)img.pixels);
}

/* Through the public API: a rendered frame to a full device reports the
 * cause, for colour and depth. */
static void renderer_png_full_disk(void **state)
{
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    FILE *fp = fopen("/dev/full", "wb");
    (void)state;
    if (!fp) { print_message("# no /dev/full here\n"); return; }
    fclose(fp);
    gd.generator = ISOCAST_GEN_SPHERE;
    gd.dims[0] = gd.dims[1] = gd.dims[2] = 16;
    assert_ok(isocast_volume_generate(&v, &gd));
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, 64));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, 64));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_int_equal(isocast_renderer_write_png(r, "/dev/full"), ISOCAST_ERR_IO);
    assert_non_null(strstr(isocast_last_error_message(), strerror(ENOSPC)));
    assert_int_equal(isocast_renderer_write_depth_png(r, "/dev/full"), ISOCAST_ERR_IO);
    assert_non_null(strstr(isocast_last_error_message(), strerror(ENOSPC)));
    assert_ok(isocast_renderer_write_png(r, "png_wb_frame.png"));
    assert_int_equal(count_files("png_wb_frame.png"), 1);
    remove("png_wb_frame.png");
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rgba8_small),
        cmocka_unit_test(test_rgba8_large_random),
        cmocka_unit_test(test_gray16),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(full_disk_reports_errno),
        cmocka_unit_test(failed_write_leaves_nothing),
        cmocka_unit_test(allocation_failure_is_out_of_memory),
        cmocka_unit_test(permissions_and_links),
        cmocka_unit_test(renderer_png_full_disk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
