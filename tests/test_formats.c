/* test_formats.c - isocast_volume_load: NIfTI-1 and MetaImage round trips for
 * every sample type, both byte orders, plain and compressed data, their
 * geometry (flips, dropped rotations, scaling), every error path of their
 * headers, format sniffing and the load descriptor.
 *
 * The files are written here, byte by byte from the format documents (nifti1.h's
 * field offsets, MetaIO's "Key = Value" header), not with the library, and
 * compressed with iotest.c's stored-block writers.  Files go to the working
 * directory with the prefix "fmt_". */
#include "iotest.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

static const uint32_t dims9[3] = {9, 5, 6};   /* crosses 4^3 brick edges on every axis */

/* The volume type a file type is held as, without scaling. */
static isocast_scalar_type held_type(int ft)
{
    switch (ft) {
    case FT_U8:  return ISOCAST_SCALAR_U8;
    case FT_I8:  return ISOCAST_SCALAR_I16;
    case FT_U16: return ISOCAST_SCALAR_U16;
    case FT_I16: return ISOCAST_SCALAR_I16;
    case FT_F32: return ISOCAST_SCALAR_F32;
    default:     return ISOCAST_SCALAR_F64;   /* i32, u32, f64 */
    }
}

/* Checks every sample: volume (x,y,z) = slope * file sample (fx,fy,fz) + inter,
 * rounded to float when the volume is f32. */
static void check_samples(isocast_volume *v, int ft, const uint32_t d[3], const int flip[3], double slope,
                          double inter)
{
    isocast_volume_info info = info_of(v);
    uint32_t x, y, z;
    assert_int_equal(info.dims[0], d[0]);
    assert_int_equal(info.dims[1], d[1]);
    assert_int_equal(info.dims[2], d[2]);
    assert_int_equal(info.nonfinite_count, 0);
    for (z = 0; z < d[2]; z++)
        for (y = 0; y < d[1]; y++)
            for (x = 0; x < d[0]; x++) {
                uint32_t fx = flip[0] ? d[0] - 1 - x : x, fy = flip[1] ? d[1] - 1 - y : y,
                         fz = flip[2] ? d[2] - 1 - z : z;
                double got, want = ft_value(ft, fx + d[0] * (fy + d[1] * fz)) * slope + inter;
                if (info.type == ISOCAST_SCALAR_F32) want = (double)(float)want;
                assert_ok(isocast_volume_get_value(v, x, y, z, &got));
                if (got != want)
                    fail_msg("file type %d (%u,%u,%u): got %.17g, want %.17g", ft, x, y, z, got, want);
            }
}

static const int no_flip[3] = {0, 0, 0};

static void check_geometry(isocast_volume *v, const double sp[3], const double org[3], uint32_t flags,
                           isocast_file_format fmt)
{
    isocast_volume_info info = info_of(v);
    assert_float_equal(info.spacing.x, sp[0], 1e-5);
    assert_float_equal(info.spacing.y, sp[1], 1e-5);
    assert_float_equal(info.spacing.z, sp[2], 1e-5);
    assert_float_equal(info.origin.x, org[0], 1e-4);
    assert_float_equal(info.origin.y, org[1], 1e-4);
    assert_float_equal(info.origin.z, org[2], 1e-4);
    if (info.flags != flags) fail_msg("flags 0x%x, want 0x%x", (unsigned)info.flags, (unsigned)flags);
    assert_int_equal(info.format, fmt);
}

static isocast_volume *load(const char *path)
{
    isocast_volume *v = NULL;
    assert_ok(isocast_volume_load(&v, path, NULL));
    return v;
}

static void load_expect(const char *path, const isocast_load_desc *d, isocast_status want, const char *substr)
{
    isocast_volume *v = poison();
    isocast_status st;
    reset_message();
    st = isocast_volume_load(&v, path, d);
    check_failure(st, want, v, substr);
}

/* ==== NIfTI-1 ========================================================================= */

/* A header with every field the loader reads; defaults: a .nii of dims9 u8,
 * pixdim 1, vox_offset 352, no scaling, no qform/sform. */
typedef struct nii {
    int      big, gz, pair;
    int      sizeof_hdr;
    int16_t  dim[8];
    int16_t  datatype;
    float    pixdim[8];
    float    vox_offset, slope, inter;
    int16_t  qform_code, sform_code;
    float    quatern[6];               /* b, c, d, qoffset x, y, z */
    float    srow[12];
    char     magic[4];
    int      ft;                       /* the samples written */
    long     data_bytes;               /* -1: all of them */
} nii;

static int16_t nifti_code(int ft)
{
    static const int16_t codes[FT_COUNT] = {2, 256, 512, 4, 8, 768, 16, 64};
    return codes[ft];
}

static nii nii_default(int ft)
{
    nii h;
    int a;
    memset(&h, 0, sizeof h);
    h.sizeof_hdr = 348;
    h.dim[0] = 3;
    for (a = 0; a < 3; a++) h.dim[a + 1] = (int16_t)dims9[a];
    for (a = 4; a < 8; a++) h.dim[a] = 1;
    h.datatype = nifti_code(ft);
    for (a = 0; a < 8; a++) h.pixdim[a] = 1.0f;
    h.vox_offset = 352.0f;
    memcpy(h.magic, "n+1", 4);
    h.ft = ft;
    h.data_bytes = -1;
    return h;
}

static void put(unsigned char *b, size_t off, const void *v, size_t n, int big)
{
    size_t i;
    for (i = 0; i < n; i++) {
        unsigned char c = ((const unsigned char *)v)[i];
        b[off + (big != host_big_endian() ? n - 1 - i : i)] = c;
    }
}

static void put16(unsigned char *b, size_t off, int16_t v, int big) { put(b, off, &v, 2, big); }
static void put32(unsigned char *b, size_t off, int32_t v, int big) { put(b, off, &v, 4, big); }
static void putf(unsigned char *b, size_t off, float v, int big) { put(b, off, &v, 4, big); }

/* Writes path (and the .img of a pair); returns nothing, asserts on trouble. */
static void write_nifti(const char *path, const nii *h)
{
    unsigned char hdr[352];
    size_t n, total, zn;
    unsigned char *data, *file, *z;
    uint32_t d[3];
    int a;
    memset(hdr, 0, sizeof hdr);
    put32(hdr, 0, h->sizeof_hdr, h->big);
    for (a = 0; a < 8; a++) put16(hdr, 40 + 2 * (size_t)a, h->dim[a], h->big);
    put16(hdr, 70, h->datatype, h->big);
    put16(hdr, 72, (int16_t)(8 * ft_size(h->ft)), h->big);
    for (a = 0; a < 8; a++) putf(hdr, 76 + 4 * (size_t)a, h->pixdim[a], h->big);
    putf(hdr, 108, h->vox_offset, h->big);
    putf(hdr, 112, h->slope, h->big);
    putf(hdr, 116, h->inter, h->big);
    put16(hdr, 252, h->qform_code, h->big);
    put16(hdr, 254, h->sform_code, h->big);
    for (a = 0; a < 6; a++) putf(hdr, 256 + 4 * (size_t)a, h->quatern[a], h->big);
    for (a = 0; a < 12; a++) putf(hdr, 280 + 4 * (size_t)a, h->srow[a], h->big);
    memcpy(hdr + 344, h->magic, 4);
    for (a = 0; a < 3; a++) d[a] = h->dim[a + 1] > 0 ? (uint32_t)h->dim[a + 1] : 1;
    if ((uint64_t)d[0] * d[1] * d[2] > 100000) d[0] = d[1] = d[2] = 1;   /* absurd dims: no data */
    data = ft_samples(h->ft, h->big, d, &n);
    if (h->data_bytes >= 0 && (size_t)h->data_bytes < n) n = (size_t)h->data_bytes;
    if (h->pair) {
        char img[256];
        snprintf(img, sizeof img, "%s", path);
        memcpy(img + strlen(img) - 3, "img", 3);
        tu_write_file(path, hdr, 348);
        if (h->gz) {
            z = gzip_stored(data, n, &zn);
            tu_write_file(img, z, zn);
            free(z);
        } else
            tu_write_file(img, data, n);
        free(data);
        return;
    }
    /* header, 4 bytes of extension flag, padding up to vox_offset, samples */
    total = (h->vox_offset >= 352 && h->vox_offset < 4096 ? (size_t)h->vox_offset : 352) + n;
    file = calloc(1, total);
    assert_non_null(file);
    memcpy(file, hdr, 352);
    memcpy(file + total - n, data, n);
    if (h->gz) {
        z = gzip_stored(file, total, &zn);
        tu_write_file(path, z, zn);
        free(z);
    } else
        tu_write_file(path, file, total);
    free(file);
    free(data);
}

static void nii_expect(const nii *h, isocast_status want, const char *substr)
{
    write_nifti("fmt_err.nii", h);
    load_expect("fmt_err.nii", NULL, want, substr);
}

/* Every datatype, both byte orders, plain and gzip: exact values, the type
 * it is held as, the conversion flag. */
static void test_nifti_types(void **state)
{
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    int ft, big, gz;
    (void)state;
    for (ft = 0; ft < FT_COUNT; ft++)
        for (big = 0; big < 2; big++)
            for (gz = 0; gz < 2; gz++) {
                nii h = nii_default(ft);
                const char *path = gz ? "fmt_t.nii.gz" : "fmt_t.nii";
                isocast_volume *v;
                int converted = ft == FT_I8 || ft == FT_I32 || ft == FT_U32;
                h.big = big;
                h.gz = gz;
                write_nifti(path, &h);
                v = load(path);
                assert_int_equal(info_of(v).type, held_type(ft));
                check_samples(v, ft, dims9, no_flip, 1.0, 0.0);
                check_geometry(v, one, zero, converted ? ISOCAST_VOLUME_TYPE_CONVERTED : 0,
                               ISOCAST_FORMAT_NIFTI);
                isocast_volume_release(v);
            }
}

/* scl_slope / scl_inter: applied unless 0, non-finite or the identity. */
static void test_nifti_scaling(void **state)
{
    static const struct { int ft; float slope, inter; int scaled; isocast_scalar_type type; } cases[] = {
        {FT_U8, 2.0f, -10.0f, 1, ISOCAST_SCALAR_F32},
        {FT_I16, 0.5f, 1024.0f, 1, ISOCAST_SCALAR_F32},
        {FT_U16, 1.0f, -1024.0f, 1, ISOCAST_SCALAR_F32},
        {FT_I8, 3.0f, 0.0f, 1, ISOCAST_SCALAR_F32},
        {FT_F32, 0.25f, 1.0f, 1, ISOCAST_SCALAR_F32},
        {FT_I32, 0.001f, 5.0f, 1, ISOCAST_SCALAR_F64},
        {FT_U32, 2.0f, 0.0f, 1, ISOCAST_SCALAR_F64},
        {FT_F64, -1.5f, 2.0f, 1, ISOCAST_SCALAR_F64},
        {FT_U8, 0.0f, 5.0f, 0, ISOCAST_SCALAR_U8},       /* slope 0: no scaling */
        {FT_I16, 1.0f, 0.0f, 0, ISOCAST_SCALAR_I16},     /* the identity */
        {FT_U16, NAN, 3.0f, 0, ISOCAST_SCALAR_U16},      /* non-finite slope */
        {FT_U8, 2.0f, NAN, 1, ISOCAST_SCALAR_F32},       /* non-finite inter: 0 */
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        nii h = nii_default(cases[i].ft);
        isocast_volume *v;
        isocast_volume_info info;
        double inter = isnan(cases[i].inter) ? 0.0 : cases[i].inter;
        h.slope = cases[i].slope;
        h.inter = cases[i].inter;
        h.big = (int)(i & 1);
        write_nifti("fmt_scl.nii", &h);
        v = load("fmt_scl.nii");
        info = info_of(v);
        assert_int_equal(info.type, cases[i].type);
        if (cases[i].scaled) {
            /* f32 and f64 files keep their type when scaled */
            uint32_t conv = cases[i].ft == FT_F32 || cases[i].ft == FT_F64 ? 0 : ISOCAST_VOLUME_TYPE_CONVERTED;
            assert_int_equal(info.flags, ISOCAST_VOLUME_VALUES_SCALED | conv);
            check_samples(v, cases[i].ft, dims9, no_flip, (double)cases[i].slope, inter);
        } else {
            assert_int_equal(info.flags & ISOCAST_VOLUME_VALUES_SCALED, 0);
            check_samples(v, cases[i].ft, dims9, no_flip, 1.0, 0.0);
        }
        isocast_volume_release(v);
    }
}

/* sform, qform and pixdim alone; flips keep world coordinates; rotations are dropped. */
static void test_nifti_geometry(void **state)
{
    isocast_volume *v;
    (void)state;
    {   /* sform: anisotropic, y and z along -world */
        const double sp[3] = {2, 3, 0.5}, org[3] = {10, 20 - 3.0 * 4, 30 - 0.5 * 5};
        const int flip[3] = {0, 1, 1};
        nii h = nii_default(FT_I16);
        float srow[12] = {2, 0, 0, 10, 0, -3, 0, 20, 0, 0, -0.5f, 30};
        memcpy(h.srow, srow, sizeof srow);
        h.sform_code = 4;
        h.qform_code = 1;                      /* the sform wins */
        h.quatern[3] = 99;
        write_nifti("fmt_geo.nii", &h);
        v = load("fmt_geo.nii");
        check_geometry(v, sp, org, ISOCAST_VOLUME_AXES_FLIPPED, ISOCAST_FORMAT_NIFTI);
        check_samples(v, FT_I16, dims9, flip, 1.0, 0.0);
        isocast_volume_release(v);
    }
    {   /* sform with a rotation: file order, column lengths, flagged */
        const double sp[3] = {5, 1, 1}, org[3] = {1, 2, 3};
        nii h = nii_default(FT_U8);
        float srow[12] = {3, 0, 0, 1, 4, 1, 0, 2, 0, 0, 1, 3};
        memcpy(h.srow, srow, sizeof srow);
        h.sform_code = 2;
        write_nifti("fmt_geo.nii", &h);
        v = load("fmt_geo.nii");
        check_geometry(v, sp, org, ISOCAST_VOLUME_ORIENTATION_DROPPED, ISOCAST_FORMAT_NIFTI);
        check_samples(v, FT_U8, dims9, no_flip, 1.0, 0.0);
        isocast_volume_release(v);
    }
    {   /* qform: identity rotation, qfac -1 flips z; pixdim signs dropped */
        const double sp[3] = {0.5, 2, 3}, org[3] = {-5, 6, 7 - 3.0 * 5};
        const int flip[3] = {0, 0, 1};
        nii h = nii_default(FT_F32);
        h.qform_code = 1;
        h.pixdim[0] = -1;
        h.pixdim[1] = 0.5f; h.pixdim[2] = -2; h.pixdim[3] = 3;
        h.quatern[3] = -5; h.quatern[4] = 6; h.quatern[5] = 7;
        h.big = 1;
        write_nifti("fmt_geo.nii", &h);
        v = load("fmt_geo.nii");
        check_geometry(v, sp, org, ISOCAST_VOLUME_AXES_FLIPPED, ISOCAST_FORMAT_NIFTI);
        check_samples(v, FT_F32, dims9, flip, 1.0, 0.0);
        isocast_volume_release(v);
    }
    {   /* qform: 180 degrees about x (b = 1, a = 0) flips y and z */
        const double sp[3] = {1, 1, 1}, org[3] = {0, -4, -5};
        const int flip[3] = {0, 1, 1};
        nii h = nii_default(FT_U16);
        h.qform_code = 1;
        h.quatern[0] = 1;
        write_nifti("fmt_geo.nii", &h);
        v = load("fmt_geo.nii");
        check_geometry(v, sp, org, ISOCAST_VOLUME_AXES_FLIPPED, ISOCAST_FORMAT_NIFTI);
        check_samples(v, FT_U16, dims9, flip, 1.0, 0.0);
        isocast_volume_release(v);
    }
    {   /* qform: 90 degrees about z: dropped, spacing from pixdim, origin from qoffset */
        const double sp[3] = {2, 3, 4}, org[3] = {1, 2, 3};
        nii h = nii_default(FT_U8);
        h.qform_code = 1;
        h.quatern[2] = (float)sqrt(0.5);
        h.quatern[3] = 1; h.quatern[4] = 2; h.quatern[5] = 3;
        h.pixdim[1] = 2; h.pixdim[2] = 3; h.pixdim[3] = 4;
        write_nifti("fmt_geo.nii", &h);
        v = load("fmt_geo.nii");
        check_geometry(v, sp, org, ISOCAST_VOLUME_ORIENTATION_DROPPED, ISOCAST_FORMAT_NIFTI);
        check_samples(v, FT_U8, dims9, no_flip, 1.0, 0.0);
        isocast_volume_release(v);
    }
    {   /* no codes: |pixdim| (0 => 1), origin 0, nothing flagged */
        const double sp[3] = {1.5, 1, 2}, zero[3] = {0, 0, 0};
        nii h = nii_default(FT_U8);
        h.pixdim[1] = -1.5f; h.pixdim[2] = 0; h.pixdim[3] = 2;
        h.srow[3] = 50;                        /* ignored: sform_code 0 */
        write_nifti("fmt_geo.nii", &h);
        v = load("fmt_geo.nii");
        check_geometry(v, sp, zero, 0, ISOCAST_FORMAT_NIFTI);
        isocast_volume_release(v);
    }
}

/* dim[0] 4..7 with the extra dims 1, vox_offset past extensions, .hdr/.img pairs. */
static void test_nifti_layouts(void **state)
{
    const double one[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
    isocast_volume *v;
    int gz;
    (void)state;
    {
        nii h = nii_default(FT_I16);
        h.dim[0] = 5;
        h.vox_offset = 1024;
        write_nifti("fmt_4d.nii", &h);
        v = load("fmt_4d.nii");
        check_samples(v, FT_I16, dims9, no_flip, 1.0, 0.0);
        isocast_volume_release(v);
    }
    for (gz = 0; gz < 2; gz++) {
        nii h = nii_default(FT_F64);
        h.pair = 1;
        h.gz = gz;                 /* the .img gzip-compressed */
        memcpy(h.magic, "ni1", 4);
        h.vox_offset = 0;
        h.big = 1;
        write_nifti("fmt_pair.hdr", &h);
        v = load("fmt_pair.hdr");
        check_samples(v, FT_F64, dims9, no_flip, 1.0, 0.0);
        check_geometry(v, one, zero, 0, ISOCAST_FORMAT_NIFTI);
        isocast_volume_release(v);
    }
    {   /* a pair header under another name has no image to find */
        nii h = nii_default(FT_U8);
        memcpy(h.magic, "ni1", 4);
        h.vox_offset = 0;
        nii_expect(&h, ISOCAST_ERR_FORMAT, ".hdr");
        h.pair = 1;
        write_nifti("fmt_nopair.hdr", &h);
        unlink("fmt_nopair.img");
        load_expect("fmt_nopair.hdr", NULL, ISOCAST_ERR_IO, "fmt_nopair.img");
    }
}

static void test_nifti_errors(void **state)
{
    nii h;
    (void)state;
    h = nii_default(FT_U8); h.dim[0] = 2;   nii_expect(&h, ISOCAST_ERR_UNSUPPORTED, "dim[0] = 2");
    h = nii_default(FT_U8); h.dim[0] = 0;   nii_expect(&h, ISOCAST_ERR_FORMAT, "dim[0] = 0");
    h = nii_default(FT_U8); h.dim[0] = 8;   nii_expect(&h, ISOCAST_ERR_FORMAT, "dim[0] = 8");
    h = nii_default(FT_U8); h.dim[0] = 4; h.dim[4] = 3;
    nii_expect(&h, ISOCAST_ERR_UNSUPPORTED, "dim[4] = 3");
    h = nii_default(FT_U8); h.dim[2] = 0;   nii_expect(&h, ISOCAST_ERR_FORMAT, "dim[2] = 0");
    h = nii_default(FT_U8); h.dim[3] = -4;  nii_expect(&h, ISOCAST_ERR_FORMAT, "dim[3] = -4");
    h = nii_default(FT_U8); h.dim[1] = h.dim[2] = h.dim[3] = 32767;
    nii_expect(&h, ISOCAST_ERR_FORMAT, "2^40");
    h = nii_default(FT_U8); h.datatype = 1024; nii_expect(&h, ISOCAST_ERR_UNSUPPORTED, "datatype 1024");
    h = nii_default(FT_U8); h.datatype = 128;  nii_expect(&h, ISOCAST_ERR_UNSUPPORTED, "datatype 128");
    h = nii_default(FT_U8); h.datatype = 3;    nii_expect(&h, ISOCAST_ERR_FORMAT, "datatype 3");
    h = nii_default(FT_U8); h.vox_offset = 100; nii_expect(&h, ISOCAST_ERR_FORMAT, "vox_offset");
    h = nii_default(FT_U8); h.vox_offset = 352.5f; nii_expect(&h, ISOCAST_ERR_FORMAT, "vox_offset");
    h = nii_default(FT_U8); h.vox_offset = NAN; nii_expect(&h, ISOCAST_ERR_FORMAT, "vox_offset");
    h = nii_default(FT_U8); h.pixdim[2] = INFINITY; nii_expect(&h, ISOCAST_ERR_FORMAT, "pixdim[2]");
    h = nii_default(FT_U8); h.sform_code = 1;   /* an all-zero sform */
    nii_expect(&h, ISOCAST_ERR_FORMAT, "sform");
    h = nii_default(FT_U8); h.qform_code = 1; h.quatern[1] = NAN;
    nii_expect(&h, ISOCAST_ERR_FORMAT, "quaternion");
    h = nii_default(FT_U8); memcpy(h.magic, "abc", 4);
    nii_expect(&h, ISOCAST_ERR_UNSUPPORTED, "Analyze");
    h = nii_default(FT_U8); memcpy(h.magic, "n+1\x1b", 4);   /* escaped in the message */
    nii_expect(&h, ISOCAST_ERR_UNSUPPORTED, "n+1\\x1b");
    h = nii_default(FT_U8); h.sizeof_hdr = 540;
    nii_expect(&h, ISOCAST_ERR_UNSUPPORTED, "NIfTI-2");
    h = nii_default(FT_U8); h.sizeof_hdr = 1234;
    write_nifti("fmt_err.nii", &h);
    {
        isocast_load_desc d = ISOCAST_LOAD_DESC_INIT;
        d.format = ISOCAST_FORMAT_NIFTI;         /* sniffing would not call it NIfTI */
        load_expect("fmt_err.nii", &d, ISOCAST_ERR_FORMAT, "sizeof_hdr");
    }
    /* samples cut short: plain and gzip */
    h = nii_default(FT_F32); h.data_bytes = 100; nii_expect(&h, ISOCAST_ERR_FORMAT, "vox_offset 352");
    h = nii_default(FT_F32); h.data_bytes = 100; h.gz = 1;
    nii_expect(&h, ISOCAST_ERR_FORMAT, "ends after");
    /* a header cut short, plain and gzip */
    {
        unsigned char b[200];
        size_t zn;
        unsigned char *z;
        memset(b, 0, sizeof b);
        b[0] = 0x5c; b[1] = 0x01;               /* 348 little-endian */
        tu_write_file("fmt_short.nii", b, sizeof b);
        load_expect("fmt_short.nii", NULL, ISOCAST_ERR_FORMAT, "200 of 348");
        z = gzip_stored(b, sizeof b, &zn);
        tu_write_file("fmt_short.nii.gz", z, zn);
        load_expect("fmt_short.nii.gz", NULL, ISOCAST_ERR_FORMAT, "200 of 348");
        tu_write_file("fmt_short.nii.gz", z, zn / 2);   /* the gzip stream itself cut */
        load_expect("fmt_short.nii.gz", NULL, ISOCAST_ERR_FORMAT, NULL);
        tu_write_file("fmt_empty.nii", "", 0);
        load_expect("fmt_empty.nii", NULL, ISOCAST_ERR_FORMAT, "0 of 348");
        free(z);
    }
    {   /* a gzip trailer with a bad CRC */
        nii g = nii_default(FT_U8);
        FILE *f;
        long size;
        g.gz = 1;
        write_nifti("fmt_crc.nii.gz", &g);
        f = fopen("fmt_crc.nii.gz", "r+b");
        assert_non_null(f);
        fseek(f, 0, SEEK_END);
        size = ftell(f);
        fseek(f, size - 8, SEEK_SET);
        fputc(0x55, f);
        fclose(f);
        load_expect("fmt_crc.nii.gz", NULL, ISOCAST_ERR_FORMAT, "corrupt");
    }
}

/* ==== MetaImage =========================================================================== */

static const char *met_name(int ft)
{
    static const char *names[FT_COUNT] = {"MET_UCHAR", "MET_CHAR", "MET_USHORT", "MET_SHORT",
                                          "MET_INT", "MET_UINT", "MET_FLOAT", "MET_DOUBLE"};
    return names[ft];
}

/* header + "\n" + data; compressed: 1 zlib, 2 gzip. */
static void write_mha(const char *path, const char *header, int ft, int big, int compressed, size_t cut)
{
    size_t n, zn;
    unsigned char *data = ft_samples(ft, big, dims9, &n), *z = NULL;
    if (compressed) {
        z = compressed == 1 ? zlib_stored(data, n, &zn) : gzip_stored(data, n, &zn);
        write_parts(path, header, strlen(header), z, zn - (cut < zn ? cut : 0));
    } else
        write_parts(path, header, strlen(header), data, n - (cut < n ? cut : 0));
    free(z);
    free(data);
}

static void test_metaimage_types(void **state)
{
    const double sp[3] = {0.5, 2, 1}, org[3] = {1, -2, 3.5};
    int ft, big, comp;
    (void)state;
    for (ft = 0; ft < FT_COUNT; ft++)
        for (big = 0; big < 2; big++)
            for (comp = 0; comp < 3; comp++) {
                char header[512];
                isocast_volume *v;
                int converted = ft == FT_I8 || ft == FT_I32 || ft == FT_U32;
                snprintf(header, sizeof header,
                         "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = %s\n"
                         "CompressedData = %s\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 1 -2 3.5\n"
                         "CenterOfRotation = 0 0 0\nAnatomicalOrientation = RAI\n"
                         "ElementSpacing = 0.5 2 1\nDimSize = 9 5 6\nElementType = %s\n"
                         "ElementDataFile = LOCAL\n",
                         big ? "True" : "False", comp ? "True" : "False", met_name(ft));
                write_mha("fmt_t.mha", header, ft, big, comp, 0);
                v = load("fmt_t.mha");
                assert_int_equal(info_of(v).type, held_type(ft));
                check_samples(v, ft, dims9, no_flip, 1.0, 0.0);
                check_geometry(v, sp, org, converted ? ISOCAST_VOLUME_TYPE_CONVERTED : 0,
                               ISOCAST_FORMAT_METAIMAGE);
                isocast_volume_release(v);
            }
}

/* .mhd + data file (raw and compressed, HeaderSize), CRLF lines, ElementSize,
 * Position, a flipped axis and a rotation. */
static void test_metaimage_detached_geometry(void **state)
{
    size_t n, zn;
    unsigned char *data = ft_samples(FT_I16, 1, dims9, &n), *z = zlib_stored(data, n, &zn), *buf;
    isocast_volume *v;
    (void)state;
    mkdir("fmt_dir", 0777);
    buf = malloc(n + 64);
    assert_non_null(buf);
    memset(buf, 'h', 64);
    memcpy(buf + 64, data, n);
    tu_write_file("fmt_dir/skip.raw", buf, n + 64);
    {
        const char *hdr = "NDims = 3\r\nDimSize = 9 5 6\r\nElementType = MET_SHORT\r\n"
                          "ElementByteOrderMSB = True\r\nElementSize = 1 1 0.25\r\nPosition = 1 2 3\r\n"
                          "HeaderSize = 64\r\nElementDataFile = skip.raw\r\n";
        const double sp[3] = {1, 1, 0.25}, org[3] = {1, 2, 3};
        tu_write_file("fmt_dir/a.mhd", hdr, strlen(hdr));
        v = load("fmt_dir/a.mhd");
        check_samples(v, FT_I16, dims9, no_flip, 1.0, 0.0);
        check_geometry(v, sp, org, 0, ISOCAST_FORMAT_METAIMAGE);
        isocast_volume_release(v);
    }
    {   /* HeaderSize -1: the samples end the file */
        const char *hdr = "NDims = 3\nDimSize = 9 5 6\nElementType = MET_SHORT\nElementByteOrderMSB = True\n"
                          "HeaderSize = -1\nElementDataFile = skip.raw\n";
        tu_write_file("fmt_dir/end.mhd", hdr, strlen(hdr));
        v = load("fmt_dir/end.mhd");
        check_samples(v, FT_I16, dims9, no_flip, 1.0, 0.0);
        isocast_volume_release(v);
    }
    {   /* compressed data file, CompressedDataSize given; y along -world */
        char hdr[512];
        const double sp[3] = {1, 2, 1}, org[3] = {0, 10 - 2.0 * 4, 0};
        const int flip[3] = {0, 1, 0};
        tu_write_file("fmt_dir/c.zraw", z, zn);
        snprintf(hdr, sizeof hdr, "ObjectType = Image\nNDims = 3\nDimSize = 9 5 6\nElementType = MET_SHORT\n"
                 "BinaryDataByteOrderMSB = True\nCompressedData = True\nCompressedDataSize = %zu\n"
                 "ElementSpacing = 1 2 1\nOffset = 0 10 0\nTransformMatrix = 1 0 0 0 -1 0 0 0 1\n"
                 "ElementDataFile = c.zraw\n", zn);
        tu_write_file("fmt_dir/c.mhd", hdr, strlen(hdr));
        v = load("fmt_dir/c.mhd");
        check_samples(v, FT_I16, dims9, flip, 1.0, 0.0);
        check_geometry(v, sp, org, ISOCAST_VOLUME_AXES_FLIPPED, ISOCAST_FORMAT_METAIMAGE);
        isocast_volume_release(v);
        snprintf(hdr, sizeof hdr, "NDims = 3\nDimSize = 9 5 6\nElementType = MET_SHORT\nCompressedData = True\n"
                 "CompressedDataSize = %zu\nElementDataFile = c.zraw\n", zn + 1);
        tu_write_file("fmt_dir/c2.mhd", hdr, strlen(hdr));
        load_expect("fmt_dir/c2.mhd", NULL, ISOCAST_ERR_FORMAT, "CompressedDataSize");
    }
    {   /* a rotation: file order, spacing as given, flagged */
        const char *hdr = "NDims = 3\nDimSize = 9 5 6\nElementType = MET_SHORT\nElementByteOrderMSB = True\n"
                          "HeaderSize = 64\nElementSpacing = 2 3 4\nOffset = 5 6 7\n"
                          "TransformMatrix = 0.6 0.8 0 -0.8 0.6 0 0 0 1\nElementDataFile = skip.raw\n";
        const double sp[3] = {2, 3, 4}, org[3] = {5, 6, 7};
        tu_write_file("fmt_dir/rot.mhd", hdr, strlen(hdr));
        v = load("fmt_dir/rot.mhd");
        check_samples(v, FT_I16, dims9, no_flip, 1.0, 0.0);
        check_geometry(v, sp, org, ISOCAST_VOLUME_ORIENTATION_DROPPED, ISOCAST_FORMAT_METAIMAGE);
        isocast_volume_release(v);
    }
    free(buf);
    free(z);
    free(data);
}

#define MHA_HEAD "ObjectType = Image\nNDims = 3\nDimSize = 9 5 6\n"

static void mha_fail(const char *header, int ft, int compressed, size_t cut, isocast_status want,
                     const char *substr)
{
    write_mha("fmt_err.mha", header, ft, 0, compressed, cut);
    load_expect("fmt_err.mha", NULL, want, substr);
}

static void test_metaimage_errors(void **state)
{
    (void)state;
    mha_fail("ObjectType = Image\nNDims = 2\nDimSize = 9 5\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
             FT_U8, 0, 0, ISOCAST_ERR_UNSUPPORTED, "NDims 2");
    mha_fail("ObjectType = Image\nNDims = three\nElementDataFile = LOCAL\n", FT_U8, 0, 0, ISOCAST_ERR_FORMAT,
             "NDims");
    mha_fail("ObjectType = Mesh\nNDims = 3\nElementDataFile = LOCAL\n", FT_U8, 0, 0, ISOCAST_ERR_UNSUPPORTED,
             "Mesh");
    mha_fail("ObjectType = Image\nNDims = 3\nDimSize = 9 5\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
             FT_U8, 0, 0, ISOCAST_ERR_FORMAT, "DimSize");
    mha_fail("ObjectType = Image\nNDims = 3\nDimSize = 9 5 6 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
             FT_U8, 0, 0, ISOCAST_ERR_FORMAT, "DimSize");
    mha_fail(MHA_HEAD "ElementType = MET_LONG_LONG\nElementDataFile = LOCAL\n", FT_U8, 0, 0,
             ISOCAST_ERR_UNSUPPORTED, "MET_LONG_LONG");
    mha_fail(MHA_HEAD "ElementType = BANANA\nElementDataFile = LOCAL\n", FT_U8, 0, 0, ISOCAST_ERR_FORMAT,
             "BANANA");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nElementNumberOfChannels = 3\nElementDataFile = LOCAL\n", FT_U8,
             0, 0, ISOCAST_ERR_UNSUPPORTED, "channel");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nBinaryData = False\nElementDataFile = LOCAL\n", FT_U8, 0, 0,
             ISOCAST_ERR_UNSUPPORTED, "ASCII");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nCompressedData = Maybe\nElementDataFile = LOCAL\n", FT_U8, 0, 0,
             ISOCAST_ERR_FORMAT, "Maybe");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nElementSpacing = 1 0 1\nElementDataFile = LOCAL\n", FT_U8, 0, 0,
             ISOCAST_ERR_FORMAT, "ElementSpacing");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nOffset = 1 2\nElementDataFile = LOCAL\n", FT_U8, 0, 0,
             ISOCAST_ERR_FORMAT, "Offset");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nTransformMatrix = 1 0 0 0 0 0 0 0 1\nElementDataFile = LOCAL\n",
             FT_U8, 0, 0, ISOCAST_ERR_FORMAT, "zero axis");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nthis line has no equals sign\nElementDataFile = LOCAL\n", FT_U8,
             0, 0, ISOCAST_ERR_FORMAT, "Key = Value");
    tu_write_file("fmt_err.mha", MHA_HEAD "ElementType = MET_UCHAR\n", strlen(MHA_HEAD "ElementType = MET_UCHAR\n"));
    load_expect("fmt_err.mha", NULL, ISOCAST_ERR_FORMAT, "no ElementDataFile");
    mha_fail("ObjectType = Image\nNDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", FT_U8, 0, 0,
             ISOCAST_ERR_FORMAT, "DimSize");
    mha_fail(MHA_HEAD "ElementDataFile = LOCAL\n", FT_U8, 0, 0, ISOCAST_ERR_FORMAT, "ElementType");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = LIST\n", FT_U8, 0, 0, ISOCAST_ERR_UNSUPPORTED,
             "LIST");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = s%03d.raw 1 6 1\n", FT_U8, 0, 0,
             ISOCAST_ERR_UNSUPPORTED, "pattern");
    mha_fail(MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = fmt_missing.raw\n", FT_U8, 0, 0,
             ISOCAST_ERR_IO, "fmt_missing.raw");
    mha_fail("ObjectType = Image\nNDims = 3\nDimSize = 65536 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
             FT_U8, 0, 0, ISOCAST_ERR_FORMAT, "65535");
    mha_fail(MHA_HEAD "ElementType = MET_FLOAT\nHeaderSize = -1\nCompressedData = True\nElementDataFile = LOCAL\n",
             FT_F32, 1, 0, ISOCAST_ERR_FORMAT, "HeaderSize");
    /* data cut short: raw, zlib stream, not zlib at all, corrupt */
    mha_fail(MHA_HEAD "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n", FT_F32, 0, 1, ISOCAST_ERR_FORMAT,
             "1080");
    mha_fail(MHA_HEAD "ElementType = MET_FLOAT\nCompressedData = True\nElementDataFile = LOCAL\n", FT_F32, 1, 100,
             ISOCAST_ERR_FORMAT, NULL);
    mha_fail(MHA_HEAD "ElementType = MET_FLOAT\nCompressedData = True\nElementDataFile = LOCAL\n", FT_F32, 0, 0,
             ISOCAST_ERR_FORMAT, "zlib");
    {
        size_t n, zn;
        unsigned char *data = ft_samples(FT_U8, 0, dims9, &n), *z = zlib_stored(data, n, &zn);
        const char *hdr = MHA_HEAD "ElementType = MET_UCHAR\nCompressedData = True\nElementDataFile = LOCAL\n";
        z[zn - 1] ^= 0x40;                                  /* the Adler-32 */
        write_parts("fmt_err.mha", hdr, strlen(hdr), z, zn);
        load_expect("fmt_err.mha", NULL, ISOCAST_ERR_FORMAT, "corrupt");
        free(z);
        free(data);
    }
    /* control bytes from the header are escaped */
    mha_fail(MHA_HEAD "ElementType = \x1b[2J\nElementDataFile = LOCAL\n", FT_U8, 0, 0, ISOCAST_ERR_FORMAT,
             "\\x1b[2J");
}

/* ElementDataFile under ISOCAST_LOAD_CONFINE_DATA_FILES, and FIFOs. */
static void test_metaimage_confine_and_fifo(void **state)
{
    isocast_load_desc conf = ISOCAST_LOAD_DESC_INIT;
    char cwd[4096], hdr[4500];
    size_t n;
    unsigned char *data = ft_samples(FT_U8, 0, dims9, &n);
    isocast_volume *v;
    (void)state;
    conf.flags = ISOCAST_LOAD_CONFINE_DATA_FILES;
    assert_non_null(getcwd(cwd, sizeof cwd));
    mkdir("fmt_conf", 0777);
    tu_write_file("fmt_outside.raw", data, n);
    snprintf(hdr, sizeof hdr, MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = %s/fmt_outside.raw\n", cwd);
    tu_write_file("fmt_conf/abs.mhd", hdr, strlen(hdr));
    v = load("fmt_conf/abs.mhd");
    check_samples(v, FT_U8, dims9, no_flip, 1.0, 0.0);
    isocast_volume_release(v);
    load_expect("fmt_conf/abs.mhd", &conf, ISOCAST_ERR_IO, "absolute");
    snprintf(hdr, sizeof hdr, MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = ../fmt_outside.raw\n");
    tu_write_file("fmt_conf/up.mhd", hdr, strlen(hdr));
    load_expect("fmt_conf/up.mhd", &conf, ISOCAST_ERR_IO, "'..'");
    unlink("fmt_conf/link.raw");
    snprintf(hdr, sizeof hdr, "%s/fmt_outside.raw", cwd);
    if (symlink(hdr, "fmt_conf/link.raw") != 0) fail_msg("symlink: %s", strerror(errno));
    snprintf(hdr, sizeof hdr, MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = link.raw\n");
    tu_write_file("fmt_conf/link.mhd", hdr, strlen(hdr));
    load_expect("fmt_conf/link.mhd", &conf, ISOCAST_ERR_IO, "symbolic link");
    tu_write_file("fmt_conf/in.raw", data, n);
    snprintf(hdr, sizeof hdr, MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = in.raw\n");
    tu_write_file("fmt_conf/in.mhd", hdr, strlen(hdr));
    assert_ok(isocast_volume_load(&v, "fmt_conf/in.mhd", &conf));
    isocast_volume_release(v);

    /* FIFOs: as the header and as the data file (an alarm turns a hang into a failure) */
    unlink("fmt_conf/fifo");
    if (mkfifo("fmt_conf/fifo", 0600) != 0) fail_msg("mkfifo: %s", strerror(errno));
    alarm(60);
    load_expect("fmt_conf/fifo", NULL, ISOCAST_ERR_IO, "FIFO");
    snprintf(hdr, sizeof hdr, MHA_HEAD "ElementType = MET_UCHAR\nElementDataFile = fifo\n");
    tu_write_file("fmt_conf/fifo.mhd", hdr, strlen(hdr));
    load_expect("fmt_conf/fifo.mhd", NULL, ISOCAST_ERR_IO, "FIFO");
    load_expect("fmt_conf/fifo.mhd", &conf, ISOCAST_ERR_IO, "FIFO");
    {
        nii h = nii_default(FT_U8);
        h.pair = 1;
        memcpy(h.magic, "ni1", 4);
        h.vox_offset = 0;
        unlink("fmt_conf/p.img");                   /* a FIFO left by an earlier run */
        write_nifti("fmt_conf/p.hdr", &h);
        unlink("fmt_conf/p.img");
        if (mkfifo("fmt_conf/p.img", 0600) != 0) fail_msg("mkfifo: %s", strerror(errno));
        load_expect("fmt_conf/p.hdr", NULL, ISOCAST_ERR_IO, "FIFO");
    }
    alarm(0);
    free(data);
}

/* ==== sniffing and the descriptor ========================================================== */

static void test_sniffing(void **state)
{
    isocast_load_desc d = ISOCAST_LOAD_DESC_INIT;
    isocast_volume *v;
    (void)state;
    {   /* content decides whatever the name */
        nii h = nii_default(FT_U8);
        write_nifti("fmt_sniff.bin", &h);
        v = load("fmt_sniff.bin");
        assert_int_equal(info_of(v).format, ISOCAST_FORMAT_NIFTI);
        isocast_volume_release(v);
        write_nifti("fmt_sniff_nifti.mha", &h);
        v = load("fmt_sniff_nifti.mha");
        assert_int_equal(info_of(v).format, ISOCAST_FORMAT_NIFTI);
        isocast_volume_release(v);
        h.gz = 1;
        write_nifti("fmt_sniff.gz", &h);
        v = load("fmt_sniff.gz");
        assert_int_equal(info_of(v).format, ISOCAST_FORMAT_NIFTI);
        isocast_volume_release(v);
        h.gz = 0;
        h.big = 1;
        write_nifti("fmt_sniff_be", &h);
        v = load("fmt_sniff_be");
        assert_int_equal(info_of(v).format, ISOCAST_FORMAT_NIFTI);
        isocast_volume_release(v);
    }
    {
        const char *hdr = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 9 5 6\nencoding: raw\n\n";
        write_mha("fmt_sniff.dat", hdr, FT_U8, 0, 0, 0);
        v = load("fmt_sniff.dat");
        assert_int_equal(info_of(v).format, ISOCAST_FORMAT_NRRD);
        isocast_volume_release(v);
        write_mha("fmt_sniff.txt", "  NDims = 3\nDimSize = 9 5 6\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
                  FT_U8, 0, 0, 0);
        v = load("fmt_sniff.txt");
        assert_int_equal(info_of(v).format, ISOCAST_FORMAT_METAIMAGE);
        isocast_volume_release(v);
    }
    /* nothing recognisable: the extension breaks the tie, else UNSUPPORTED */
    tu_write_file("fmt_junk.nii", "hello world, not an image at all", 32);
    load_expect("fmt_junk.nii", NULL, ISOCAST_ERR_FORMAT, "32 of 348");
    tu_write_file("fmt_junk.mhd", "hello world, not an image at all", 32);
    load_expect("fmt_junk.mhd", NULL, ISOCAST_ERR_FORMAT, "Key = Value");
    tu_write_file("fmt_junk.nrrd", "hello world, not an image at all", 32);
    load_expect("fmt_junk.nrrd", NULL, ISOCAST_ERR_FORMAT, "magic");
    tu_write_file("fmt_junk.xyz", "hello world, not an image at all", 32);
    load_expect("fmt_junk.xyz", NULL, ISOCAST_ERR_UNSUPPORTED, "NIfTI");
    tu_write_file("fmt_empty.xyz", "", 0);
    load_expect("fmt_empty.xyz", NULL, ISOCAST_ERR_UNSUPPORTED, "NIfTI");
    {   /* gzip of something else: by extension, else unsupported */
        size_t zn;
        unsigned char *z = gzip_stored((const unsigned char *)"plain text", 10, &zn);
        tu_write_file("fmt_text.gz", z, zn);
        load_expect("fmt_text.gz", NULL, ISOCAST_ERR_UNSUPPORTED, NULL);
        tu_write_file("fmt_text.nii.gz", z, zn);
        load_expect("fmt_text.nii.gz", NULL, ISOCAST_ERR_FORMAT, "10 of 348");
        free(z);
    }
    /* an explicit format is not second-guessed */
    d.format = ISOCAST_FORMAT_METAIMAGE;
    load_expect("fmt_sniff.dat", &d, ISOCAST_ERR_FORMAT, "Key = Value");
    d.format = ISOCAST_FORMAT_NRRD;
    assert_ok(isocast_volume_load(&v, "fmt_sniff.dat", &d));
    isocast_volume_release(v);
    load_expect("fmt_sniff.bin", &d, ISOCAST_ERR_FORMAT, "magic");
}

static void test_load_desc(void **state)
{
    struct { isocast_load_desc d; uint64_t extra; } big;
    isocast_load_desc d = ISOCAST_LOAD_DESC_INIT, old;
    isocast_volume *v = poison();
    nii h = nii_default(FT_U8);
    (void)state;
    write_nifti("fmt_desc.nii", &h);
    reset_message();
    check_failure(isocast_volume_load(NULL, "fmt_desc.nii", NULL), ISOCAST_ERR_INVALID_ARGUMENT, NULL, "out");
    reset_message();
    {
        isocast_status st = isocast_volume_load(&v, NULL, NULL);
        check_failure(st, ISOCAST_ERR_INVALID_ARGUMENT, v, "path");
    }
    load_expect("fmt_missing.nii", NULL, ISOCAST_ERR_IO, "fmt_missing.nii");
    d.flags = 2;
    load_expect("fmt_desc.nii", &d, ISOCAST_ERR_INVALID_ARGUMENT, "flags");
    d = (isocast_load_desc)ISOCAST_LOAD_DESC_INIT;
    d.reserved[1] = 1;
    load_expect("fmt_desc.nii", &d, ISOCAST_ERR_INVALID_ARGUMENT, "reserved");
    d = (isocast_load_desc)ISOCAST_LOAD_DESC_INIT;
    d.format = ISOCAST_FORMAT_RAW;
    load_expect("fmt_desc.nii", &d, ISOCAST_ERR_INVALID_ARGUMENT, "isocast_volume_load_raw");
    d.format = (isocast_file_format)99;
    load_expect("fmt_desc.nii", &d, ISOCAST_ERR_INVALID_ARGUMENT, "99");
    d = (isocast_load_desc)ISOCAST_LOAD_DESC_INIT;
    d.size = 4;
    load_expect("fmt_desc.nii", &d, ISOCAST_ERR_ABI_MISMATCH, "size");
    /* the first layout without the reserved words, and a newer caller's zeros */
    old = (isocast_load_desc)ISOCAST_LOAD_DESC_INIT;
    old.size = offsetof(isocast_load_desc, reserved);
    old.format = ISOCAST_FORMAT_NIFTI;
    assert_ok(isocast_volume_load(&v, "fmt_desc.nii", &old));
    isocast_volume_release(v);
    memset(&big, 0, sizeof big);
    big.d.size = sizeof big;
    assert_ok(isocast_volume_load(&v, "fmt_desc.nii", &big.d));
    isocast_volume_release(v);
    big.extra = 1;
    load_expect("fmt_desc.nii", &big.d, ISOCAST_ERR_ABI_MISMATCH, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nifti_types),
        cmocka_unit_test(test_nifti_scaling),
        cmocka_unit_test(test_nifti_geometry),
        cmocka_unit_test(test_nifti_layouts),
        cmocka_unit_test(test_nifti_errors),
        cmocka_unit_test(test_metaimage_types),
        cmocka_unit_test(test_metaimage_detached_geometry),
        cmocka_unit_test(test_metaimage_errors),
        cmocka_unit_test(test_metaimage_confine_and_fifo),
        cmocka_unit_test(test_sniffing),
        cmocka_unit_test(test_load_desc),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
