/* test_png_wb.c - the internal PNG writers, read back with libpng. */
#include "testutil.h"
#include "isocast_internal.h"

#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rgba8_small),
        cmocka_unit_test(test_rgba8_large_random),
        cmocka_unit_test(test_gray16),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
