/* test_io_wb.c - loader internals: zlib running out of memory is reported as
 * OUT_OF_MEMORY (not as "not gzip" or as a bad file), the message escaper,
 * and the orientation helper on its own. */
#include "iotest.h"
#include "io_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Fails every zlib allocation after the first `budget`. */
static int budget;
static void *failing_alloc(void *opaque, unsigned items, unsigned size)
{
    (void)opaque;
    if (budget-- <= 0) return NULL;
    return malloc((size_t)items * size);
}

/* Large enough to take several reads, so that zlib needs its window too. */
static const uint32_t big_dims[3] = {300, 301, 7};

static void write_gzip_nrrd(const char *path)
{
    const uint32_t *dims = big_dims;
    const char *hdr = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 300 301 7\nencoding: gzip\nendian: big\n\n";
    size_t n, zn;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U16, 1, dims, &n), *z = gzip_stored(data, n, &zn);
    write_parts(path, hdr, strlen(hdr), z, zn);
    free(z);
    free(data);
}

static void expect_oom(const char *path, int allowed)
{
    isocast_volume *v = poison();
    isocast_status st;
    budget = allowed;
    isocast__zalloc_hook = failing_alloc;
    reset_message();
    st = isocast_volume_load(&v, path, NULL);
    isocast__zalloc_hook = NULL;
    check_failure(st, ISOCAST_ERR_OUT_OF_MEMORY, v, "zlib");
}

static void test_zlib_out_of_memory(void **state)
{
    const uint32_t *dims = big_dims;
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    isocast_volume *v = NULL;
    (void)state;
    write_gzip_nrrd("wb_gz.nrrd");
    expect_oom("wb_gz.nrrd", 0);   /* inflateInit2's state */
    expect_oom("wb_gz.nrrd", 1);   /* the window, on the first inflate */
    {   /* sniffing looks inside gzip files: out of memory there is not "unsupported" */
        size_t zn;
        unsigned char *z = gzip_stored((const unsigned char *)"some text", 9, &zn);
        tu_write_file("wb_sniff.gz", z, zn);
        expect_oom("wb_sniff.gz", 0);
        free(z);
    }
    /* the same file loads once memory is there */
    assert_ok(isocast_volume_load(&v, "wb_gz.nrrd", NULL));
    check_volume(v, ISOCAST_SCALAR_U16, dims, one, zero);
    isocast_volume_release(v);
}

/* Z_DATA_ERROR is FORMAT with zlib's reason. */
static void test_zlib_data_error(void **state)
{
    const uint32_t dims[3] = {9, 5, 6};
    const char *hdr = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 9 5 6\nencoding: gzip\nendian: big\n\n";
    size_t n, zn;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U16, 1, dims, &n), *z = gzip_stored(data, n, &zn);
    isocast_volume *v = poison();
    isocast_status st;
    (void)state;
    z[10] = 0x07;                        /* BTYPE 11: a reserved block type */
    write_parts("wb_bad.nrrd", hdr, strlen(hdr), z, zn);
    reset_message();
    st = isocast_volume_load_nrrd(&v, "wb_bad.nrrd");
    check_failure(st, ISOCAST_ERR_FORMAT, v, "invalid block type");
    free(z);
    free(data);
}

static void test_escape(void **state)
{
    char buf[ISOCAST__ESC_FIELD], small[12];
    const char raw[] = "a\x01\\b\x7f\xff\n";
    (void)state;
    assert_string_equal(isocast__esc(buf, sizeof buf, raw, sizeof raw - 1), "a\\x01\\\\b\\x7f\\xff\\x0a");
    assert_string_equal(isocast__esc(buf, sizeof buf, "n\0x", 3), "n\\x00x");
    assert_string_equal(isocast__esc(buf, sizeof buf, "", 0), "");
    /* cut to the buffer, never past it, and marked */
    assert_string_equal(isocast__esc(small, sizeof small, "abcdefghijklmnop", 16), "abcdefgh...");
    assert_string_equal(isocast__esc(small, sizeof small, "abcdefghijk", 11), "abcdefghijk");   /* just fits */
    assert_string_equal(isocast__esc(small, sizeof small, "\x01\x02\x03", 3), "\\x01\\x02...");
    assert_true(strlen(isocast__esc(small, sizeof small, "\x01\x02\x03\x04", 4)) < sizeof small);
}

static void test_orient(void **state)
{
    isocast__sample_layout lay;
    double m[3][3] = {{-2, 0, 0}, {0, 3, 0}, {0, 0, -0.5}}, org[3] = {1, 2, 3};
    (void)state;
    memset(&lay, 0, sizeof lay);
    lay.dims[0] = 11; lay.dims[1] = 4; lay.dims[2] = 1;
    isocast__layout_orient(&lay, m, org);
    assert_int_equal(lay.flags, ISOCAST_VOLUME_AXES_FLIPPED);
    assert_true(lay.flip[0] && !lay.flip[1] && lay.flip[2]);
    assert_true(lay.spacing[0] == 2 && lay.spacing[1] == 3 && lay.spacing[2] == 0.5);
    assert_true(lay.origin[0] == 1 - 2 * 10 && lay.origin[1] == 2 && lay.origin[2] == 3);  /* dims 1: no move */
    /* off-diagonal noise below 1e-4 of the axis is still axis-aligned; above it is not */
    memset(&lay, 0, sizeof lay);
    lay.dims[0] = lay.dims[1] = lay.dims[2] = 2;
    m[0][0] = 1; m[1][0] = 0.5e-4; m[2][2] = 1;
    isocast__layout_orient(&lay, m, org);
    assert_int_equal(lay.flags, 0);
    m[1][0] = 2e-4;
    lay.flags = 0;
    isocast__layout_orient(&lay, m, org);
    assert_int_equal(lay.flags, ISOCAST_VOLUME_ORIENTATION_DROPPED);
    assert_true(!lay.flip[0] && !lay.flip[1] && !lay.flip[2]);
    assert_float_equal(lay.spacing[0], sqrt(1 + 4e-8), 1e-12);
    assert_true(lay.origin[0] == 1 && lay.origin[2] == 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zlib_out_of_memory),
        cmocka_unit_test(test_zlib_data_error),
        cmocka_unit_test(test_escape),
        cmocka_unit_test(test_orient),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
