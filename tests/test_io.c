/* test_io.c - the raw and NRRD loaders: round trips for every scalar type and
 * byte order, the NRRD header features, and every error path.
 *
 * Files are written to the working directory (the build's tests dir) with the
 * prefix "io_".  gzip data comes from iotest.c's stored-block writer.
 *
 * Error codes pinned here: a NRRD type that the spec defines but a volume cannot
 * hold ("int") is UNSUPPORTED; a word that is no NRRD type ("banana") is FORMAT. */
#include "iotest.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

static const char *nrrd_type_name(isocast_scalar_type t)
{
    switch (t) {
    case ISOCAST_SCALAR_U8:  return "uchar";
    case ISOCAST_SCALAR_U16: return "ushort";
    case ISOCAST_SCALAR_I16: return "short";
    case ISOCAST_SCALAR_F32: return "float";
    default:                 return "double";
    }
}

static void nrrd_expect(const char *path, isocast_status want, const char *substr)
{
    isocast_volume *v = poison();
    isocast_status st;
    reset_message();
    st = isocast_volume_load_nrrd(&v, path);
    check_failure(st, want, v, substr);
}

/* Writes header + data to io_err.nrrd and expects the load to fail. */
static void nrrd_fail(const char *header, const void *data, size_t n, isocast_status want,
                      const char *substr)
{
    write_parts("io_err.nrrd", header, strlen(header), data, n);
    nrrd_expect("io_err.nrrd", want, substr);
}

static void raw_expect(const isocast_raw_desc *d, isocast_status want, const char *substr)
{
    isocast_volume *v = poison();
    isocast_status st;
    reset_message();
    st = isocast_volume_load_raw(&v, d);
    check_failure(st, want, v, substr);
}

/* ---- raw -------------------------------------------------------------------------- */

static void test_raw_round_trip(void **state)
{
    static const isocast_endian endians[] = {ISOCAST_ENDIAN_LITTLE, ISOCAST_ENDIAN_BIG, ISOCAST_ENDIAN_NATIVE};
    const uint32_t dims[3] = {9, 5, 6};                /* crosses 4^3 brick edges on every axis */
    const double spacing[3] = {0.5, 2.0, 1.0}, origin[3] = {1.0, -2.0, 3.5};
    static const char junk[13] = "0123456789ab";
    int t, e;
    (void)state;
    for (t = 0; t < NUM_TYPES; t++)
        for (e = 0; e < 3; e++) {
            isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
            isocast_volume *v = NULL;
            int big = endians[e] == ISOCAST_ENDIAN_NATIVE ? host_big_endian()
                                                         : endians[e] == ISOCAST_ENDIAN_BIG;
            size_t n;
            unsigned char *data = make_samples(all_types[t], big, dims, &n);
            data[n] = 0x5a;                             /* trailing bytes are allowed */
            write_parts("io_rt.raw", junk, sizeof junk, data, n + 1);
            d.path = "io_rt.raw";
            memcpy(d.dims, dims, sizeof d.dims);
            d.type = all_types[t];
            d.endian = endians[e];
            d.header_offset = sizeof junk;
            d.spacing.x = 0.5f; d.spacing.y = 2.0f; d.spacing.z = 0.0f;   /* 0 => 1 */
            d.origin.x = 1.0f; d.origin.y = -2.0f; d.origin.z = 3.5f;
            assert_ok(isocast_volume_load_raw(&v, &d));
            check_volume(v, all_types[t], dims, spacing, origin);
            isocast_volume_release(v);
            free(data);
        }
}

/* More than one 1 MiB read chunk, with a partial last chunk. */
static void test_raw_large(void **state)
{
    const uint32_t dims[3] = {300, 301, 7};
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
    isocast_volume *v = NULL;
    size_t n;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U16, 1, dims, &n);
    (void)state;
    tu_write_file("io_large.raw", data, n);
    d.path = "io_large.raw";
    memcpy(d.dims, dims, sizeof d.dims);
    d.type = ISOCAST_SCALAR_U16;
    d.endian = ISOCAST_ENDIAN_BIG;
    assert_ok(isocast_volume_load_raw(&v, &d));
    check_volume(v, ISOCAST_SCALAR_U16, dims, one, zero);
    isocast_volume_release(v);
    free(data);
}

/* A caller built against a newer header: extra zero bytes are accepted. */
static void test_raw_newer_desc(void **state)
{
    struct { isocast_raw_desc d; uint64_t extra; } big;
    const uint32_t dims[3] = {2, 3, 4};
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    isocast_volume *v = NULL;
    size_t n;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U8, 0, dims, &n);
    (void)state;
    tu_write_file("io_newer.raw", data, n);
    memset(&big, 0, sizeof big);
    big.d.size = sizeof big;
    big.d.path = "io_newer.raw";
    memcpy(big.d.dims, dims, sizeof big.d.dims);
    big.d.type = ISOCAST_SCALAR_U8;
    assert_ok(isocast_volume_load_raw(&v, &big.d));
    check_volume(v, ISOCAST_SCALAR_U8, dims, one, zero);
    isocast_volume_release(v);
    big.extra = 1;                                 /* a field this library does not know */
    raw_expect(&big.d, ISOCAST_ERR_ABI_MISMATCH, NULL);
    free(data);
}

static void test_raw_errors(void **state)
{
    const uint32_t dims[3] = {4, 4, 4};
    isocast_raw_desc d = ISOCAST_RAW_DESC_INIT, bad;
    isocast_volume *v = poison();
    isocast_status st;
    size_t n;
    unsigned char *data = make_samples(ISOCAST_SCALAR_F32, 0, dims, &n);
    (void)state;
    tu_write_file("io_err.raw", data, n);
    d.path = "io_err.raw";
    memcpy(d.dims, dims, sizeof d.dims);
    d.type = ISOCAST_SCALAR_F32;

    reset_message();
    check_failure(isocast_volume_load_raw(NULL, &d), ISOCAST_ERR_INVALID_ARGUMENT, NULL, NULL);
    reset_message();
    st = isocast_volume_load_raw(&v, NULL);
    check_failure(st, ISOCAST_ERR_INVALID_ARGUMENT, v, NULL);
    bad = d; bad.path = NULL;             raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "path");
    bad = d; bad.size = 0;                raw_expect(&bad, ISOCAST_ERR_ABI_MISMATCH, "size");
    bad = d; bad.size = offsetof(isocast_raw_desc, reserved) - 8; raw_expect(&bad, ISOCAST_ERR_ABI_MISMATCH, "size");
    bad = d; bad.dims[1] = 0;             raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "dims[1]");
    bad = d; bad.dims[0] = 70000;         raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "dims[0]");
    bad = d; bad.dims[0] = bad.dims[1] = bad.dims[2] = 65535;   /* 2^48: over the 2^40 limit */
    raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "2^40");
    bad = d; bad.type = (isocast_scalar_type)0;  raw_expect(&bad, ISOCAST_ERR_UNSUPPORTED, "type");
    bad = d; bad.type = (isocast_scalar_type)99; raw_expect(&bad, ISOCAST_ERR_UNSUPPORTED, "type");
    bad = d; bad.endian = (isocast_endian)3;     raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "endian");
    bad = d; bad.reserved[2] = 1;         raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "reserved");
    bad = d; bad.spacing.y = -1.0f;       raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "spacing");
    bad = d; bad.spacing.z = NAN;         raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "spacing");
    /* dims are checked before the file is opened */
    bad = d; bad.path = "io_missing.raw"; bad.dims[2] = 0;
    raw_expect(&bad, ISOCAST_ERR_INVALID_ARGUMENT, "dims[2]");
    bad = d; bad.path = "io_missing.raw"; raw_expect(&bad, ISOCAST_ERR_IO, "io_missing.raw");
    bad = d; bad.dims[2] = 5;             raw_expect(&bad, ISOCAST_ERR_FORMAT, "256");  /* 256 < 320 bytes */
    bad = d; bad.header_offset = 1;       raw_expect(&bad, ISOCAST_ERR_FORMAT, "257");
    bad = d; bad.header_offset = UINT64_MAX - 10;   /* offset + size overflows */
    raw_expect(&bad, ISOCAST_ERR_FORMAT, NULL);
    tu_write_file("io_empty.raw", "", 0);
    bad = d; bad.path = "io_empty.raw";   raw_expect(&bad, ISOCAST_ERR_FORMAT, NULL);
    free(data);
}

/* ---- NRRD: successful loads -------------------------------------------------------- */

/* Writes an attached NRRD of make_samples() data (gzip-encoded if gz) and checks
 * the load.  extra_fields: more header lines, without the final newline. */
static void nrrd_round_trip(isocast_scalar_type t, int big, int gz, const char *extra_fields,
                            const double spacing[3], const double origin[3])
{
    const uint32_t dims[3] = {9, 5, 6};
    char header[1024];
    isocast_volume *v = NULL;
    size_t n, zn;
    unsigned char *data = make_samples(t, big, dims, &n), *z = NULL;
    snprintf(header, sizeof header,
             "NRRD0004\n# written by test_io.c\ntype: %s\ndimension: 3\nsizes: 9 5 6\n"
             "encoding: %s\nendian: %s\n%s\n\n",
             nrrd_type_name(t), gz ? "gzip" : "raw", big ? "big" : "little", extra_fields);
    if (gz) z = gzip_stored(data, n, &zn);
    write_parts("io_rt.nrrd", header, strlen(header), gz ? z : data, gz ? zn : n);
    assert_ok(isocast_volume_load_nrrd(&v, "io_rt.nrrd"));
    check_volume(v, t, dims, spacing, origin);
    isocast_volume_release(v);
    free(z);
    free(data);
}

static void test_nrrd_attached_raw(void **state)
{
    const double spacing[3] = {0.5, 2.0, 1.0}, zero[3] = {0, 0, 0};
    int t, big;
    (void)state;
    for (t = 0; t < NUM_TYPES; t++)
        for (big = 0; big < 2; big++)
            nrrd_round_trip(all_types[t], big, 0, "spacings: 0.5 -2 nan\n# a comment\ncontent: x", spacing,
                            zero);
}

static void test_nrrd_attached_gzip(void **state)
{
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    int t, big;
    (void)state;
    for (t = 0; t < NUM_TYPES; t++)
        for (big = 0; big < 2; big++)
            nrrd_round_trip(all_types[t], big, 1, "# nothing else", one, zero);
}

static void test_nrrd_space_directions(void **state)
{
    const double spacing[3] = {0.5, 5.0, 2.0}, origin[3] = {10.0, -20.0, 30.25};
    (void)state;
    /* Anisotropic, rotated directions: their lengths are the spacings; they win over spacings. */
    nrrd_round_trip(ISOCAST_SCALAR_F32, 0, 0,
                    "space: right-anterior-superior\n"
                    "space directions: (0.5,0,0) ( 0 , 3 , 4 ) (0,0,-2)\n"
                    "space origin: (10,-20,30.25)\nkinds: domain domain domain\n"
                    "spacings: 7 7 7\nmy key:=some: value",
                    spacing, origin);
    /* "none" falls back to spacings for that axis. */
    {
        const double sp2[3] = {1.5, 3.0, 2.0}, zero[3] = {0, 0, 0};
        nrrd_round_trip(ISOCAST_SCALAR_U8, 0, 1, "spacings: 1.5 7 7\nspace directions: none (0,3,0) (2,0,0)",
                        sp2, zero);
    }
}

/* Every type spelling of the spec, and a missing endian (little assumed). */
static void test_nrrd_type_aliases(void **state)
{
    static const struct { const char *name; isocast_scalar_type t; } names[] = {
        {"uchar", ISOCAST_SCALAR_U8}, {"unsigned char", ISOCAST_SCALAR_U8}, {"uint8", ISOCAST_SCALAR_U8},
        {"uint8_t", ISOCAST_SCALAR_U8}, {"ushort", ISOCAST_SCALAR_U16},
        {"unsigned short", ISOCAST_SCALAR_U16}, {"uint16", ISOCAST_SCALAR_U16},
        {"uint16_t", ISOCAST_SCALAR_U16}, {"unsigned short int", ISOCAST_SCALAR_U16},
        {"short", ISOCAST_SCALAR_I16}, {"int16", ISOCAST_SCALAR_I16}, {"int16_t", ISOCAST_SCALAR_I16},
        {"signed short", ISOCAST_SCALAR_I16}, {"short int", ISOCAST_SCALAR_I16},
        {"signed short int", ISOCAST_SCALAR_I16}, {"float", ISOCAST_SCALAR_F32},
        {"double", ISOCAST_SCALAR_F64},
    };
    const uint32_t dims[3] = {3, 2, 2};
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        char header[256];
        isocast_volume *v = NULL;
        size_t n;
        unsigned char *data = make_samples(names[i].t, 0, dims, &n);
        snprintf(header, sizeof header, "NRRD0005\ntype: %s\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n\n",
                 names[i].name);
        write_parts("io_alias.nrrd", header, strlen(header), data, n);
        assert_ok(isocast_volume_load_nrrd(&v, "io_alias.nrrd"));
        check_volume(v, names[i].t, dims, one, zero);
        isocast_volume_release(v);
        free(data);
    }
}

/* Detached headers: data file next to the header (in a subdirectory, so the
 * path must be resolved against the header's directory), raw and gzip. */
static void test_nrrd_detached(void **state)
{
    const uint32_t dims[3] = {9, 5, 6};
    const double spacing[3] = {1.0, 1.0, 0.25}, origin[3] = {1, 2, 3};
    isocast_volume *v = NULL;
    size_t n, zn;
    unsigned char *data = make_samples(ISOCAST_SCALAR_I16, 1, dims, &n), *z;
    const char *hdr_raw = "NRRD0004\ntype: short\ndimension: 3\nsizes: 9 5 6\nencoding: raw\n"
                          "endian: big\nspacings: 1 1 0.25\nspace origin: (1,2,3)\n"
                          "data file: io_det.raw\n";   /* no blank line: allowed when detached */
    const char *hdr_gz = "NRRD0004\r\ntype: int16\r\ndimension: 3\r\nsizes: 9 5 6\r\nencoding: gz\r\n"
                         "endian: big\r\nspacings: 1 1 0.25\r\nspace origin: (1,2,3)\r\n"
                         "datafile: io_det.raw.gz\r\n\r\n";
    (void)state;
    mkdir("io_dir", 0777);
    tu_write_file("io_dir/io_det.raw", data, n);
    tu_write_file("io_dir/io_det.nhdr", hdr_raw, strlen(hdr_raw));
    assert_ok(isocast_volume_load_nrrd(&v, "io_dir/io_det.nhdr"));
    check_volume(v, ISOCAST_SCALAR_I16, dims, spacing, origin);
    isocast_volume_release(v);

    z = gzip_stored(data, n, &zn);
    tu_write_file("io_dir/io_det.raw.gz", z, zn);
    tu_write_file("io_dir/io_det_gz.nhdr", hdr_gz, strlen(hdr_gz));
    assert_ok(isocast_volume_load_nrrd(&v, "io_dir/io_det_gz.nhdr"));
    check_volume(v, ISOCAST_SCALAR_I16, dims, spacing, origin);
    isocast_volume_release(v);

    /* the same header in the working directory does not find the data */
    tu_write_file("io_det.nhdr", hdr_raw, strlen(hdr_raw));
    nrrd_expect("io_det.nhdr", ISOCAST_ERR_IO, "io_det.raw");
    free(z);
    free(data);
}

/* byte skip n, byte skip -1, line skip, and gzip's decompressed byte skip. */
static void test_nrrd_skips(void **state)
{
    const uint32_t dims[3] = {9, 5, 6};
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    static const char junk[100] = "junk before the samples";
    const char *text = "first line\nsecond line\n";
    char header[512];
    isocast_volume *v = NULL;
    size_t n, zn, tn = strlen(text);
    unsigned char *data = make_samples(ISOCAST_SCALAR_F64, 0, dims, &n), *buf, *z;
    (void)state;
    buf = malloc(tn + sizeof junk + n);
    assert_non_null(buf);

    /* detached: 2 text lines, then 100 bytes, then the samples */
    memcpy(buf, text, tn);
    memcpy(buf + tn, junk, sizeof junk);
    memcpy(buf + tn + sizeof junk, data, n);
    tu_write_file("io_skip.raw", buf, tn + sizeof junk + n);
    snprintf(header, sizeof header, "NRRD0004\ntype: double\ndimension: 3\nsizes: 9 5 6\n"
             "encoding: raw\nendian: little\nline skip: 2\nbyte skip: 100\ndata file: io_skip.raw\n\n");
    tu_write_file("io_skip.nhdr", header, strlen(header));
    assert_ok(isocast_volume_load_nrrd(&v, "io_skip.nhdr"));
    check_volume(v, ISOCAST_SCALAR_F64, dims, one, zero);
    isocast_volume_release(v);

    /* attached with byte skip -1: whatever precedes the samples is skipped */
    snprintf(header, sizeof header, "NRRD0004\ntype: double\ndimension: 3\nsizes: 9 5 6\n"
             "encoding: raw\nendian: little\nbyteskip: -1\n\n");
    memcpy(buf, junk, sizeof junk);
    memcpy(buf + sizeof junk, data, n);
    write_parts("io_skip.nrrd", header, strlen(header), buf, sizeof junk + n);
    assert_ok(isocast_volume_load_nrrd(&v, "io_skip.nrrd"));
    check_volume(v, ISOCAST_SCALAR_F64, dims, one, zero);
    isocast_volume_release(v);

    /* gzip: byte skip counts decompressed bytes; extra data after the samples is fine */
    memcpy(buf + sizeof junk + n, "tail", 4);
    z = gzip_stored(buf, sizeof junk + n + 4, &zn);
    snprintf(header, sizeof header, "NRRD0004\ntype: double\ndimension: 3\nsizes: 9 5 6\n"
             "encoding: gzip\nendian: little\nbyte skip: 100\n\n");
    write_parts("io_skip_gz.nrrd", header, strlen(header), z, zn);
    assert_ok(isocast_volume_load_nrrd(&v, "io_skip_gz.nrrd"));
    check_volume(v, ISOCAST_SCALAR_F64, dims, one, zero);
    isocast_volume_release(v);
    free(z);
    free(buf);
    free(data);
}

/* gzip data longer than one read chunk and one stored block. */
static void test_nrrd_gzip_large(void **state)
{
    const uint32_t dims[3] = {300, 301, 7};
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    const char *header = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 300 301 7\nencoding: gzip\n"
                         "endian: little\n\n";
    isocast_volume *v = NULL;
    size_t n, zn;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U16, 0, dims, &n), *z = gzip_stored(data, n, &zn);
    (void)state;
    write_parts("io_large.nrrd", header, strlen(header), z, zn);
    assert_ok(isocast_volume_load_nrrd(&v, "io_large.nrrd"));
    check_volume(v, ISOCAST_SCALAR_U16, dims, one, zero);
    isocast_volume_release(v);
    free(z);
    free(data);
}

/* ---- NRRD: errors ---------------------------------------------------------------- */

#define HDR_TAIL "encoding: raw\nendian: little\n\n"
static const unsigned char eight[8] = {1, 2, 3, 4, 5, 6, 7, 8};

static void test_nrrd_errors_args_io(void **state)
{
    isocast_volume *v = poison();
    isocast_status st;
    (void)state;
    reset_message();
    check_failure(isocast_volume_load_nrrd(NULL, "io_rt.nrrd"), ISOCAST_ERR_INVALID_ARGUMENT, NULL, NULL);
    reset_message();
    st = isocast_volume_load_nrrd(&v, NULL);
    check_failure(st, ISOCAST_ERR_INVALID_ARGUMENT, v, "path");
    nrrd_expect("io_missing.nrrd", ISOCAST_ERR_IO, "io_missing.nrrd");
    tu_write_file("io_nodata.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\ndata file: io_missing.raw\n",
                  strlen("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\ndata file: io_missing.raw\n"));
    nrrd_expect("io_nodata.nhdr", ISOCAST_ERR_IO, "io_missing.raw");
}

static void test_nrrd_errors_header(void **state)
{
    char *longline;
    size_t n;
    (void)state;
    nrrd_fail("", NULL, 0, ISOCAST_ERR_FORMAT, "magic");
    nrrd_fail("NRRD0006\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "magic");
    nrrd_fail("NRRX0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "magic");
    nrrd_fail("P5 2 2 255\n", eight, 8, ISOCAST_ERR_FORMAT, "magic");
    /* missing fields, named in the message */
    nrrd_fail("NRRD0004\ndimension: 3\nsizes: 2 2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "'type'");
    nrrd_fail("NRRD0004\ntype: uchar\nsizes: 2 2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "'dimension'");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "'sizes'");
    /* bad numbers and vectors */
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 x 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "sizes");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 -2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "sizes");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 0 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "sizes");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "sizes");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "sizes");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: three\nsizes: 2 2 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "dimension");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspacings: 1 abc 1\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "spacings");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspacings: 1 0 1\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "spacings");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0) (0,1,0) (0,0,1)\n"
              HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "space directions");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace directions: (0,0,0) (0,1,0) (0,0,1)\n"
              HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT, "space directions");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace origin: 1 2 3\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "space origin");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nendian: middle\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "endian");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nbyte skip: -2\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "byte skip");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\nbyte skip: -1\n\n", eight, 8,
              ISOCAST_ERR_FORMAT, "byte skip");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nthis is not a field\nsizes: 2 2 2\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "field: value");
    /* attached data needs the blank line */
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw", NULL, 0, ISOCAST_ERR_FORMAT,
              "blank line");
    /* a header line over 64 KiB */
    longline = malloc(70000 + 64);
    assert_non_null(longline);
    strcpy(longline, "NRRD0004\ncontent: ");
    n = strlen(longline);
    memset(longline + n, 'x', 70000);
    strcpy(longline + n + 70000, "\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n\n");
    nrrd_fail(longline, eight, 8, ISOCAST_ERR_FORMAT, "64 KiB");
    free(longline);
}

static void test_nrrd_errors_unsupported(void **state)
{
    (void)state;
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 4\n" HDR_TAIL, eight, 8, ISOCAST_ERR_UNSUPPORTED,
              "dimension");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 1 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_UNSUPPORTED,
              "dimension");
    nrrd_fail("NRRD0004\ntype: int\ndimension: 3\nsizes: 1 1 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_UNSUPPORTED,
              "int");
    nrrd_fail("NRRD0004\ntype: block\ndimension: 3\nsizes: 1 1 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_UNSUPPORTED,
              "block");
    nrrd_fail("NRRD0004\ntype: banana\ndimension: 3\nsizes: 1 1 2\n" HDR_TAIL, eight, 8, ISOCAST_ERR_FORMAT,
              "banana");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n", "1 2 3 4 5 6 7 8", 15,
              ISOCAST_ERR_UNSUPPORTED, "ascii");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n", eight, 8,
              ISOCAST_ERR_UNSUPPORTED, "bzip2");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\ndata file: LIST\nio_a.raw\n", NULL, 0,
              ISOCAST_ERR_UNSUPPORTED, "LIST");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\ndata file: io_%03d.raw 1 2 1\n", NULL, 0,
              ISOCAST_ERR_UNSUPPORTED, "data file");
}

/* Absurd sizes are rejected before anything is allocated for them, as a bad
 * file (FORMAT), naming the sizes. */
static void test_nrrd_errors_sizes(void **state)
{
    (void)state;
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2147483648 1 1\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "2147483648");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 65536 1 1\n" HDR_TAIL, eight, 8,
              ISOCAST_ERR_FORMAT, "1..65535");
    nrrd_fail("NRRD0004\ntype: float\ndimension: 3\nsizes: 2147483648 2147483648 2147483648\n" HDR_TAIL,
              eight, 8, ISOCAST_ERR_FORMAT, "io_err.nrrd");
    /* the product of these overflows 64 bits */
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\n" HDR_TAIL,
              eight, 8, ISOCAST_ERR_FORMAT, "4294967296");
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3000000000 3000000000 3000000000\n" HDR_TAIL,
              eight, 8, ISOCAST_ERR_FORMAT, NULL);
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 99999999999999999999999 1 1\n" HDR_TAIL,
              eight, 8, ISOCAST_ERR_FORMAT, NULL);
    nrrd_fail("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 65535 65535 65535\n" HDR_TAIL,
              eight, 8, ISOCAST_ERR_FORMAT, "2^40");
}

static void test_nrrd_errors_data(void **state)
{
    const uint32_t dims[3] = {9, 5, 6};
    const char *raw_hdr = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 9 5 6\nencoding: raw\nendian: big\n\n";
    const char *gz_hdr = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 9 5 6\nencoding: gzip\nendian: big\n\n";
    const char *big_hdr = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 9 5 7\nencoding: gzip\nendian: big\n\n";
    size_t n, zn;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U16, 1, dims, &n), *z = gzip_stored(data, n, &zn);
    (void)state;
    /* raw one byte short: the sizes disagree with the data */
    nrrd_fail(raw_hdr, data, n - 1, ISOCAST_ERR_FORMAT, "539");
    nrrd_fail(raw_hdr, NULL, 0, ISOCAST_ERR_FORMAT, NULL);
    nrrd_fail("NRRD0004\ntype: ushort\ndimension: 3\nsizes: 9 5 6\nencoding: raw\nbyte skip: 1\n\n", data, n,
              ISOCAST_ERR_FORMAT, "540");
    /* gzip cut inside the samples, cut in the trailer, bad CRC, not gzip at all */
    nrrd_fail(gz_hdr, z, zn / 2, ISOCAST_ERR_FORMAT, NULL);
    nrrd_fail(gz_hdr, z, zn - 4, ISOCAST_ERR_FORMAT, NULL);
    z[zn - 8] ^= 0x55;
    nrrd_fail(gz_hdr, z, zn, ISOCAST_ERR_FORMAT, NULL);
    z[zn - 8] ^= 0x55;
    nrrd_fail(gz_hdr, data, n, ISOCAST_ERR_FORMAT, "gzip");
    nrrd_fail(gz_hdr, NULL, 0, ISOCAST_ERR_FORMAT, NULL);
    /* a complete gzip stream that holds fewer samples than the header says */
    nrrd_fail(big_hdr, z, zn, ISOCAST_ERR_FORMAT, "540");
    /* line skip past the end of a detached file */
    tu_write_file("io_short.raw", "one line\n", 9);
    tu_write_file("io_lines.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nline skip: 3\n"
                  "data file: io_short.raw\n", strlen("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\n"
                  "line skip: 3\ndata file: io_short.raw\n"));
    nrrd_expect("io_lines.nhdr", ISOCAST_ERR_FORMAT, "line skip");
    free(z);
    free(data);
}

/* ---- geometry and info ----------------------------------------------------------- */

/* Sample (x,y,z) of v is file sample (fx,fy,fz) of make_samples(t) with the
 * flipped axes reversed. */
static void check_flipped(isocast_volume *v, isocast_scalar_type t, const uint32_t d[3], const int flip[3])
{
    uint32_t x, y, z;
    for (z = 0; z < d[2]; z++)
        for (y = 0; y < d[1]; y++)
            for (x = 0; x < d[0]; x++) {
                uint32_t fx = flip[0] ? d[0] - 1 - x : x, fy = flip[1] ? d[1] - 1 - y : y,
                         fz = flip[2] ? d[2] - 1 - z : z;
                double got, want = sample_value(t, fx + d[0] * (fy + d[1] * fz));
                assert_ok(isocast_volume_get_value(v, x, y, z, &got));
                if (got != want) fail_msg("(%u,%u,%u): got %.17g, want %.17g", x, y, z, got, want);
            }
}

static isocast_volume *load_attached(const char *fields, isocast_scalar_type t, const uint32_t dims[3])
{
    char header[1024];
    isocast_volume *v = NULL;
    size_t n;
    unsigned char *data = make_samples(t, 0, dims, &n);
    snprintf(header, sizeof header, "NRRD0004\ntype: %s\ndimension: 3\nsizes: %u %u %u\nencoding: raw\n"
             "endian: little\n%s\n\n", nrrd_type_name(t), dims[0], dims[1], dims[2], fields);
    write_parts("io_geo.nrrd", header, strlen(header), data, n);
    assert_ok(isocast_volume_load_nrrd(&v, "io_geo.nrrd"));
    free(data);
    return v;
}

/* Axis-aligned space directions keep the world coordinates: a negative axis is
 * reversed and the origin moves to its other end; a rotation is dropped and
 * flagged, the samples staying in file order. */
static void test_nrrd_orientation(void **state)
{
    const uint32_t dims[3] = {9, 5, 6};
    const int none[3] = {0, 0, 0}, xz[3] = {1, 0, 1};
    isocast_volume_info info;
    isocast_volume *v;
    (void)state;
    v = load_attached("space directions: (-0.5,0,0) (0,2,0) (0,0,-1)\nspace origin: (10,20,30)",
                      ISOCAST_SCALAR_I16, dims);
    info = info_of(v);
    assert_int_equal(info.flags, ISOCAST_VOLUME_AXES_FLIPPED);
    assert_int_equal(info.format, ISOCAST_FORMAT_NRRD);
    assert_float_equal(info.spacing.x, 0.5, 1e-6);
    assert_float_equal(info.spacing.y, 2.0, 1e-6);
    assert_float_equal(info.spacing.z, 1.0, 1e-6);
    assert_float_equal(info.origin.x, 10.0 - 0.5 * 8, 1e-6);   /* file sample 8 at x = 6 */
    assert_float_equal(info.origin.y, 20.0, 1e-6);
    assert_float_equal(info.origin.z, 30.0 - 5, 1e-6);
    check_flipped(v, ISOCAST_SCALAR_I16, dims, xz);
    isocast_volume_release(v);

    /* a rotation about z: file order, lengths as spacing, flagged */
    v = load_attached("space directions: (0.6,0.8,0) (-0.8,0.6,0) (0,0,-3)\nspace origin: (1,2,3)",
                      ISOCAST_SCALAR_U8, dims);
    info = info_of(v);
    assert_int_equal(info.flags, ISOCAST_VOLUME_ORIENTATION_DROPPED);
    assert_float_equal(info.spacing.x, 1.0, 1e-6);
    assert_float_equal(info.spacing.z, 3.0, 1e-6);
    assert_float_equal(info.origin.z, 3.0, 1e-6);
    check_flipped(v, ISOCAST_SCALAR_U8, dims, none);
    isocast_volume_release(v);

    /* "none" for an axis: lengths per axis, an off-axis vector still flagged */
    v = load_attached("space directions: none (0,3,0) (2,0,0)", ISOCAST_SCALAR_U8, dims);
    assert_int_equal(info_of(v).flags, ISOCAST_VOLUME_ORIENTATION_DROPPED);
    isocast_volume_release(v);
    v = load_attached("space directions: (1,0,0) none (0,0,2)\nspacings: 1 4 1", ISOCAST_SCALAR_U8, dims);
    info = info_of(v);
    assert_int_equal(info.flags, 0);
    assert_float_equal(info.spacing.y, 4.0, 1e-6);
    isocast_volume_release(v);
    /* plain spacings: nothing to flag */
    v = load_attached("spacings: -2 1 1", ISOCAST_SCALAR_U8, dims);
    info = info_of(v);
    assert_int_equal(info.flags, 0);
    assert_float_equal(info.spacing.x, 2.0, 1e-6);
    check_flipped(v, ISOCAST_SCALAR_U8, dims, none);
    isocast_volume_release(v);
}

static void test_info_format(void **state)
{
    const uint32_t dims[3] = {2, 3, 4};
    isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume_info info, old;
    isocast_volume *v = NULL;
    size_t n;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U8, 0, dims, &n);
    (void)state;
    tu_write_file("io_info.raw", data, n);
    d.path = "io_info.raw";
    memcpy(d.dims, dims, sizeof d.dims);
    d.type = ISOCAST_SCALAR_U8;
    assert_ok(isocast_volume_load_raw(&v, &d));
    info = info_of(v);
    assert_int_equal(info.format, ISOCAST_FORMAT_RAW);
    assert_int_equal(info.flags, 0);
    /* a caller of 0.1 gets its 88 bytes and nothing past them */
    memset(&old, 0xab, sizeof old);
    old.size = 88;
    assert_ok(isocast_volume_get_info(v, &old));
    assert_int_equal(old.nonfinite_count, 0);
    assert_int_equal(old.flags, 0xabababab);
    isocast_volume_release(v);
    g.generator = ISOCAST_GEN_SPHERE;
    g.dims[0] = g.dims[1] = g.dims[2] = 8;
    assert_ok(isocast_volume_generate(&v, &g));
    info = info_of(v);
    assert_int_equal(info.format, ISOCAST_FORMAT_AUTO);
    assert_int_equal(info.flags, 0);
    isocast_volume_release(v);
    free(data);
}

/* ---- defects: non-regular files, data file confinement, messages ---------------------- */

/* A FIFO as a raw file, a NRRD header or a detached NRRD's data file is
 * refused at once (an alarm turns a hang into a failure). */
static void test_fifo_refused(void **state)
{
    const uint32_t dims[3] = {2, 2, 2};
    isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
    const char *hdr = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: io_fifo\n";
    (void)state;
    unlink("io_fifo");
    if (mkfifo("io_fifo", 0600) != 0) fail_msg("mkfifo: %s", strerror(errno));
    alarm(60);
    d.path = "io_fifo";
    memcpy(d.dims, dims, sizeof d.dims);
    d.type = ISOCAST_SCALAR_U8;
    raw_expect(&d, ISOCAST_ERR_IO, "FIFO");
    nrrd_expect("io_fifo", ISOCAST_ERR_IO, "FIFO");
    tu_write_file("io_fifo.nhdr", hdr, strlen(hdr));
    nrrd_expect("io_fifo.nhdr", ISOCAST_ERR_IO, "the data file io_fifo is a FIFO");
    /* and a directory */
    mkdir("io_dir", 0777);
    nrrd_expect("io_dir", ISOCAST_ERR_IO, "directory");
    d.path = "io_dir";
    raw_expect(&d, ISOCAST_ERR_IO, "directory");
    alarm(0);
    unlink("io_fifo");
}

static void load_expect(const char *path, uint32_t flags, isocast_status want, const char *substr)
{
    isocast_load_desc d = ISOCAST_LOAD_DESC_INIT;
    isocast_volume *v = poison();
    isocast_status st;
    d.flags = flags;
    reset_message();
    st = isocast_volume_load(&v, path, &d);
    check_failure(st, want, v, substr);
}

static void load_ok(const char *path, uint32_t flags)
{
    isocast_load_desc d = ISOCAST_LOAD_DESC_INIT;
    const uint32_t dims[3] = {2, 2, 2};
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    isocast_volume *v = NULL;
    d.flags = flags;
    assert_ok(isocast_volume_load(&v, path, &d));
    check_volume(v, ISOCAST_SCALAR_U8, dims, one, zero);
    isocast_volume_release(v);
}

static void detached(const char *hdr_path, const char *data_file)
{
    char hdr[4400];
    snprintf(hdr, sizeof hdr, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
             "data file: %s\n", data_file);
    tu_write_file(hdr_path, hdr, strlen(hdr));
}

/* NRRD's semantics (any path) by default; ISOCAST_LOAD_CONFINE_DATA_FILES
 * keeps data files inside the header's directory, symbolic links resolved. */
static void test_nrrd_confine(void **state)
{
    const uint32_t dims[3] = {2, 2, 2};
    const uint32_t C = ISOCAST_LOAD_CONFINE_DATA_FILES;
    char cwd[4096], abs_name[4200];
    size_t n;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U8, 0, dims, &n);
    isocast_volume *v = NULL;
    (void)state;
    assert_non_null(getcwd(cwd, sizeof cwd));
    mkdir("io_conf", 0777);
    mkdir("io_conf/sub", 0777);
    tu_write_file("io_conf_outside.raw", data, n);
    tu_write_file("io_conf/sub/in.raw", data, n);
    snprintf(abs_name, sizeof abs_name, "%s/io_conf_outside.raw", cwd);

    detached("io_conf/abs.nhdr", abs_name);
    load_ok("io_conf/abs.nhdr", 0);                       /* NRRD allows it */
    assert_ok(isocast_volume_load_nrrd(&v, "io_conf/abs.nhdr"));
    isocast_volume_release(v);
    load_expect("io_conf/abs.nhdr", C, ISOCAST_ERR_IO, "absolute");

    detached("io_conf/up.nhdr", "../io_conf_outside.raw");
    load_ok("io_conf/up.nhdr", 0);
    load_expect("io_conf/up.nhdr", C, ISOCAST_ERR_IO, "'..'");
    detached("io_conf/up2.nhdr", "sub/../../io_conf_outside.raw");
    load_expect("io_conf/up2.nhdr", C, ISOCAST_ERR_IO, "'..'");

    unlink("io_conf/link.raw");
    if (symlink(abs_name, "io_conf/link.raw") != 0) fail_msg("symlink: %s", strerror(errno));
    detached("io_conf/link.nhdr", "link.raw");
    load_ok("io_conf/link.nhdr", 0);
    load_expect("io_conf/link.nhdr", C, ISOCAST_ERR_IO, "symbolic link");

    /* inside: a subdirectory, and a link that stays inside */
    detached("io_conf/in.nhdr", "sub/in.raw");
    load_ok("io_conf/in.nhdr", C);
    unlink("io_conf/inlink.raw");
    if (symlink("sub/in.raw", "io_conf/inlink.raw") != 0) fail_msg("symlink: %s", strerror(errno));
    detached("io_conf/inlink.nhdr", "inlink.raw");
    load_ok("io_conf/inlink.nhdr", C);
    /* a header in the working directory (no directory part) */
    detached("io_conf_here.nhdr", "io_conf/sub/in.raw");
    load_ok("io_conf_here.nhdr", C);
    detached("io_conf_missing.nhdr", "io_conf/nothing.raw");
    load_expect("io_conf_missing.nhdr", C, ISOCAST_ERR_IO, "nothing.raw");
    free(data);
}

/* Control bytes of a header never reach a message raw. */
static void expect_escaped(const char *header, isocast_status want, const char *substr)
{
    const char *msg;
    size_t i;
    nrrd_fail(header, eight, 8, want, substr);
    msg = isocast_last_error_message();
    for (i = 0; msg[i]; i++)
        if ((unsigned char)msg[i] < 0x20 || (unsigned char)msg[i] >= 0x7f)
            fail_msg("raw byte 0x%02x at %zu in '%s'", (unsigned char)msg[i], i, msg);
}

static void test_nrrd_messages_escaped(void **state)
{
    char longv[400];
    (void)state;
    expect_escaped("NRRD0004\ntype: \x1b[31mred\x07\ndimension: 3\nsizes: 2 2 2\n" HDR_TAIL,
                   ISOCAST_ERR_FORMAT, "'\\x1b[31mred\\x07'");
    expect_escaped("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: \x9b" "2J\n\n",
                   ISOCAST_ERR_UNSUPPORTED, "'\\x9b2J'");
    expect_escaped("NRRD0004\ntype: uchar\ndimension: 3\nbad\rline\x01\nsizes: 2 2 2\n" HDR_TAIL,
                   ISOCAST_ERR_FORMAT, "bad\\x0dline\\x01");
    expect_escaped("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                   "data file: io_\x1b]0;x\x07.raw\n\n", ISOCAST_ERR_IO, "io_\\x1b]0;x\\x07.raw");
    /* long values are cut, and say so */
    memset(longv, 'q', sizeof longv - 1);
    longv[sizeof longv - 1] = '\0';
    {
        char header[600];
        snprintf(header, sizeof header, "NRRD0004\ntype: %s\ndimension: 3\nsizes: 2 2 2\n" HDR_TAIL, longv);
        expect_escaped(header, ISOCAST_ERR_FORMAT, "qqq...'");
    }
}

/* gzip data: corrupt blocks are FORMAT and say so; concatenated members are one stream. */
static void test_nrrd_gzip_members_and_corruption(void **state)
{
    const uint32_t dims[3] = {9, 5, 6};
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    const char *hdr = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 9 5 6\nencoding: gzip\nendian: big\n\n";
    size_t n, za, zb;
    unsigned char *data = make_samples(ISOCAST_SCALAR_U16, 1, dims, &n);
    unsigned char *a = gzip_stored(data, 100, &za), *b = gzip_stored(data + 100, n - 100, &zb), *both;
    isocast_volume *v = NULL;
    (void)state;
    both = malloc(za + zb);
    assert_non_null(both);
    memcpy(both, a, za);
    memcpy(both + za, b, zb);
    write_parts("io_members.nrrd", hdr, strlen(hdr), both, za + zb);
    assert_ok(isocast_volume_load_nrrd(&v, "io_members.nrrd"));
    check_volume(v, ISOCAST_SCALAR_U16, dims, one, zero);
    isocast_volume_release(v);
    /* the first member alone is short */
    nrrd_fail(hdr, a, za, ISOCAST_ERR_FORMAT, "100 of 540");
    /* a stored block whose NLEN does not match LEN: zlib's Z_DATA_ERROR */
    both[10 + 3] ^= 0xff;
    nrrd_fail(hdr, both, za + zb, ISOCAST_ERR_FORMAT, "corrupt");
    free(both);
    free(a);
    free(b);
    free(data);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_raw_round_trip),
        cmocka_unit_test(test_raw_large),
        cmocka_unit_test(test_raw_newer_desc),
        cmocka_unit_test(test_raw_errors),
        cmocka_unit_test(test_nrrd_attached_raw),
        cmocka_unit_test(test_nrrd_attached_gzip),
        cmocka_unit_test(test_nrrd_space_directions),
        cmocka_unit_test(test_nrrd_type_aliases),
        cmocka_unit_test(test_nrrd_detached),
        cmocka_unit_test(test_nrrd_skips),
        cmocka_unit_test(test_nrrd_gzip_large),
        cmocka_unit_test(test_nrrd_errors_args_io),
        cmocka_unit_test(test_nrrd_errors_header),
        cmocka_unit_test(test_nrrd_errors_unsupported),
        cmocka_unit_test(test_nrrd_errors_sizes),
        cmocka_unit_test(test_nrrd_errors_data),
        cmocka_unit_test(test_nrrd_orientation),
        cmocka_unit_test(test_info_format),
        cmocka_unit_test(test_fifo_refused),
        cmocka_unit_test(test_nrrd_confine),
        cmocka_unit_test(test_nrrd_messages_escaped),
        cmocka_unit_test(test_nrrd_gzip_members_and_corruption),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
