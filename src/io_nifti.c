/* io_nifti.c - NIfTI-1 images: .nii (header and data in one file), .nii.gz
 * (the same through gzip), and .hdr + .img pairs; either byte order.
 *
 * Choices worth knowing when reading a file that does not load:
 *  - The byte order is the one in which sizeof_hdr reads 348; 540 is NIfTI-2
 *    (UNSUPPORTED), anything else is not NIfTI (FORMAT).  Without the magic
 *    "n+1" / "ni1" at byte 344 the header is Analyze 7.5: UNSUPPORTED.
 *  - dim[0] must be 3, or 4..7 with dim[4..dim[0]] all 1 (a time series of one
 *    volume); 1 and 2 are UNSUPPORTED.  dim[1..3] < 1 is FORMAT.
 *  - datatype decides the sample type (bitpix is not checked): u8, i16, u16,
 *    f32, f64 are held as they are; i8 becomes i16 and i32/u32 become f64, all
 *    exact.  64-bit integers, complex, RGB and long double are UNSUPPORTED.
 *  - scl_slope is applied when it is finite, non-zero and not the identity
 *    (slope 1 with inter 0): the volume holds slope * v + inter (a non-finite
 *    inter counts as 0) as f64 for i32/u32/f64 data, f32 otherwise.
 *  - Geometry: the sform when sform_code > 0, else the qform when qform_code >
 *    0 (quatern_b/c/d, qfac = pixdim[0] < 0 ? -1 : 1), else pixdim alone with
 *    origin 0.  |pixdim| is used, 0 counts as 1.  The affine goes through
 *    isocast__layout_orient: exact for axis-aligned grids (flips included),
 *    rotation dropped and flagged otherwise.  Units (xyzt_units) are kept.
 *  - vox_offset must be a whole number, >= 348 in a .nii; extensions between
 *    the header and the data are skipped.  A .hdr's data is the .img beside it
 *    (.hdr.gz -> .img.gz), gzip-compressed or not.
 */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

#define NIFTI_HDR 348

enum {
    DT_UINT8 = 2, DT_INT16 = 4, DT_INT32 = 8, DT_FLOAT32 = 16, DT_COMPLEX64 = 32, DT_FLOAT64 = 64,
    DT_RGB24 = 128, DT_INT8 = 256, DT_UINT16 = 512, DT_UINT32 = 768, DT_INT64 = 1024,
    DT_UINT64 = 1280, DT_FLOAT128 = 1536, DT_COMPLEX128 = 1792, DT_COMPLEX256 = 2048,
    DT_RGBA32 = 2304, DT_BINARY = 1
};

typedef struct nifti_hdr {
    const unsigned char *b;    /* the 348 header bytes */
    int big;
    int single;                /* "n+1": data in the same file */
} nifti_hdr;

static uint32_t get32(const nifti_hdr *h, size_t off)
{
    const unsigned char *p = h->b + off;
    return h->big ? (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]
                  : (uint32_t)p[3] << 24 | (uint32_t)p[2] << 16 | (uint32_t)p[1] << 8 | p[0];
}

static int get16(const nifti_hdr *h, size_t off)
{
    const unsigned char *p = h->b + off;
    return (int16_t)(h->big ? (uint16_t)(p[0] << 8 | p[1]) : (uint16_t)(p[1] << 8 | p[0]));
}

static double getf(const nifti_hdr *h, size_t off)
{
    uint32_t u = get32(h, off);
    float f;
    memcpy(&f, &u, sizeof f);
    return (double)f;
}

static uint32_t bswap32(uint32_t v)
{
    return v >> 24 | (v >> 8 & 0xff00u) | (v << 8 & 0xff0000u) | v << 24;
}

/* sizeof_hdr and the magic: byte order and single-file or pair. */
static isocast_status check_magic(nifti_hdr *h, const char *path)
{
    char esc[ISOCAST__ESC_FIELD];
    uint32_t n;
    h->big = 0;
    n = get32(h, 0);
    if (n != NIFTI_HDR && bswap32(n) == NIFTI_HDR) h->big = 1;
    else if (n == 540 || bswap32(n) == 540)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "%s: a NIfTI-2 header (sizeof_hdr 540) is not supported",
                             path);
    else if (n != NIFTI_HDR)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: not a NIfTI-1 file (sizeof_hdr is %u, not 348)", path,
                             (unsigned)n);
    if (!memcmp(h->b + 344, "n+1", 4)) h->single = 1;
    else if (!memcmp(h->b + 344, "ni1", 4)) h->single = 0;
    else
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s: no NIfTI-1 magic at byte 344 ('%s'): an Analyze 7.5 header is not supported",
                             path, isocast__esc(esc, sizeof esc, (const char *)h->b + 344, 4));
    return ISOCAST_OK;
}

static isocast_status header_dims(const nifti_hdr *h, const char *path, uint64_t sizes[3])
{
    int nd = get16(h, 40), a;
    if (nd < 1 || nd > 7)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: dim[0] = %d is not 1..7", path, nd);
    if (nd < 3)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s: dim[0] = %d: only 3-dimensional images are supported", path, nd);
    for (a = 4; a <= nd; a++)
        if (get16(h, 40 + 2 * (size_t)a) != 1)
            return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                                 "%s: dim[%d] = %d: only one 3-dimensional volume is supported "
                                 "(dim[4..%d] must be 1)", path, a, get16(h, 40 + 2 * (size_t)a), nd);
    for (a = 0; a < 3; a++) {
        int d = get16(h, 42 + 2 * (size_t)a);
        if (d < 1) return isocast__fail(ISOCAST_ERR_FORMAT, "%s: dim[%d] = %d must be >= 1", path, a + 1, d);
        sizes[a] = (uint64_t)d;
    }
    return ISOCAST_OK;
}

/* datatype -> the file's sample type (an isocast_scalar_type or ISOCAST__FILE_*). */
static isocast_status header_type(const nifti_hdr *h, const char *path, int *file_type)
{
    int dt = get16(h, 70);
    switch (dt) {
    case DT_UINT8:   *file_type = ISOCAST_SCALAR_U8; return ISOCAST_OK;
    case DT_INT16:   *file_type = ISOCAST_SCALAR_I16; return ISOCAST_OK;
    case DT_UINT16:  *file_type = ISOCAST_SCALAR_U16; return ISOCAST_OK;
    case DT_FLOAT32: *file_type = ISOCAST_SCALAR_F32; return ISOCAST_OK;
    case DT_FLOAT64: *file_type = ISOCAST_SCALAR_F64; return ISOCAST_OK;
    case DT_INT8:    *file_type = ISOCAST__FILE_I8; return ISOCAST_OK;
    case DT_INT32:   *file_type = ISOCAST__FILE_I32; return ISOCAST_OK;
    case DT_UINT32:  *file_type = ISOCAST__FILE_U32; return ISOCAST_OK;
    case DT_BINARY: case DT_COMPLEX64: case DT_RGB24: case DT_INT64: case DT_UINT64:
    case DT_FLOAT128: case DT_COMPLEX128: case DT_COMPLEX256: case DT_RGBA32:
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s: datatype %d is not supported (u8, i8, i16, u16, i32, u32, f32, f64 are)",
                             path, dt);
    default:
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: datatype %d is not a NIfTI-1 datatype", path, dt);
    }
}

/* |pixdim[a]|, 0 => 1. */
static isocast_status header_pixdim(const nifti_hdr *h, const char *path, double pix[3])
{
    int a;
    for (a = 0; a < 3; a++) {
        double p = getf(h, 80 + 4 * (size_t)a);
        if (!isfinite(p))
            return isocast__fail(ISOCAST_ERR_FORMAT, "%s: pixdim[%d] = %g is not finite", path, a + 1, p);
        pix[a] = p == 0.0 ? 1.0 : fabs(p);
    }
    return ISOCAST_OK;
}

/* The qform's axes: rotation from the quaternion (b, c, d), columns scaled by
 * pixdim, the third by qfac (NIfTI-1's nifti1.h, "METHOD 2"). */
static void qform_axes(const nifti_hdr *h, const double pix[3], double m[3][3])
{
    double b = getf(h, 256), c = getf(h, 260), d = getf(h, 264), a = 1.0 - (b * b + c * c + d * d);
    double qfac = getf(h, 76) < 0.0 ? -1.0 : 1.0, s[3];
    int r;
    if (a < 1e-7) {                 /* 180 degrees: (b, c, d) is the axis */
        double n = sqrt(b * b + c * c + d * d);
        b /= n; c /= n; d /= n;
        a = 0.0;
    } else
        a = sqrt(a);
    m[0][0] = a * a + b * b - c * c - d * d; m[0][1] = 2 * (b * c - a * d); m[0][2] = 2 * (b * d + a * c);
    m[1][0] = 2 * (b * c + a * d); m[1][1] = a * a + c * c - b * b - d * d; m[1][2] = 2 * (c * d - a * b);
    m[2][0] = 2 * (b * d - a * c); m[2][1] = 2 * (c * d + a * b); m[2][2] = a * a + d * d - c * c - b * b;
    s[0] = pix[0]; s[1] = pix[1]; s[2] = pix[2] * qfac;
    for (r = 0; r < 3; r++) { m[r][0] *= s[0]; m[r][1] *= s[1]; m[r][2] *= s[2]; }
}

static isocast_status header_geometry(const nifti_hdr *h, const char *path, isocast__sample_layout *lay)
{
    double pix[3], m[3][3], org[3];
    int qcode = get16(h, 252), scode = get16(h, 254), a, r;
    const char *which;
    isocast_status st = header_pixdim(h, path, pix);
    if (st != ISOCAST_OK) return st;
    if (scode > 0) {
        which = "sform";
        for (r = 0; r < 3; r++) {
            for (a = 0; a < 3; a++) m[r][a] = getf(h, 280 + 16 * (size_t)r + 4 * (size_t)a);
            org[r] = getf(h, 280 + 16 * (size_t)r + 12);
        }
    } else if (qcode > 0) {
        which = "qform";
        for (r = 0; r < 3; r++) org[r] = getf(h, 268 + 4 * (size_t)r);
        for (a = 256; a < 268; a += 4)
            if (!isfinite(getf(h, (size_t)a)))
                return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the qform quaternion is not finite", path);
        qform_axes(h, pix, m);
    } else {
        for (a = 0; a < 3; a++) { lay->spacing[a] = pix[a]; lay->origin[a] = 0.0; }
        return ISOCAST_OK;
    }
    for (a = 0; a < 3; a++) {
        double len = sqrt(m[0][a] * m[0][a] + m[1][a] * m[1][a] + m[2][a] * m[2][a]);
        if (!(len > 0.0) || !isfinite(len) || !isfinite(org[a]))
            return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the %s has a zero or non-finite axis %d or origin",
                                 path, which, a);
    }
    isocast__layout_orient(lay, m, org);
    return ISOCAST_OK;
}

static isocast_status header_layout(const nifti_hdr *h, const char *path, isocast__sample_layout *lay,
                                    uint64_t *offset)
{
    uint64_t sizes[3];
    double slope = getf(h, 112), inter = getf(h, 116), vox = getf(h, 108);
    int file_type = 0, scaled;
    isocast_status st;
    memset(lay, 0, sizeof *lay);
    if ((st = header_dims(h, path, sizes)) != ISOCAST_OK) return st;
    if ((st = header_type(h, path, &file_type)) != ISOCAST_OK) return st;
    if (!isfinite(inter)) inter = 0.0;
    scaled = isfinite(slope) && slope != 0.0 && !(slope == 1.0 && inter == 0.0);
    isocast__layout_types(lay, file_type, scaled, slope, inter);
    if ((st = isocast__file_dims(path, sizes, lay->type, lay->dims)) != ISOCAST_OK) return st;
    lay->big_endian = h->big;
    lay->format = ISOCAST_FORMAT_NIFTI;
    if (!isfinite(vox) || vox < (h->single ? (double)NIFTI_HDR : 0.0) || vox != floor(vox) || vox > 0x1p53)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: vox_offset %g is not a whole number >= %d", path, vox,
                             h->single ? NIFTI_HDR : 0);
    *offset = (uint64_t)vox;
    return header_geometry(h, path, lay);
}

static uint64_t sample_bytes(const isocast__sample_layout *lay)
{
    return (uint64_t)lay->dims[0] * lay->dims[1] * lay->dims[2] * isocast__file_type_size(lay->file_type);
}

static int starts_gzip(FILE *fp)
{
    unsigned char m[2];
    size_t got = fread(m, 1, 2, fp);
    rewind(fp);
    return got == 2 && m[0] == 0x1f && m[1] == 0x8b;
}

/* The samples of a plain or gzip file, from offset on. */
static isocast_status read_at(isocast_volume **out, FILE *fp, const char *name, uint64_t offset,
                              const isocast__sample_layout *lay)
{
    isocast_status st;
    if (starts_gzip(fp)) return isocast__read_samples_z(out, fp, name, ISOCAST__Z_GZIP, offset, lay);
    if ((st = isocast__seek_data(fp, name, offset, sample_bytes(lay), "vox_offset")) != ISOCAST_OK)
        return st;
    return isocast__read_samples(out, fp, name, lay);
}

/* foo.hdr -> foo.img, foo.hdr.gz -> foo.img.gz, keeping the case. */
static isocast_status image_name(const char *path, char **img)
{
    size_t n = strlen(path), at;
    if (n >= 7 && (!strcmp(path + n - 7, ".hdr.gz") || !strcmp(path + n - 7, ".HDR.GZ"))) at = n - 7;
    else if (n >= 4 && (!strcmp(path + n - 4, ".hdr") || !strcmp(path + n - 4, ".HDR"))) at = n - 4;
    else
        return isocast__fail(ISOCAST_ERR_FORMAT,
                             "%s: a NIfTI pair header (magic ni1) needs a name ending in .hdr", path);
    *img = (char *)malloc(n + 1);
    if (!*img) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "image file name");
    memcpy(*img, path, n + 1);
    memcpy(*img + at + 1, path[at + 1] == 'h' ? "img" : "IMG", 3);
    return ISOCAST_OK;
}

static isocast_status load_pair(isocast_volume **out, const char *path, uint64_t offset,
                                const isocast__sample_layout *lay)
{
    char *img = NULL;
    FILE *fp;
    isocast_status st = image_name(path, &img);
    if (st != ISOCAST_OK) return st;
    if ((st = isocast__open_regular(img, "the image file ", &fp)) == ISOCAST_OK) {
        st = read_at(out, fp, img, offset, lay);
        fclose(fp);
    }
    free(img);
    return st;
}

static isocast_status header_from(const unsigned char *b, size_t got, const char *path, nifti_hdr *h)
{
    if (got < NIFTI_HDR)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the NIfTI header ends after %zu of 348 bytes", path, got);
    h->b = b;
    return check_magic(h, path);
}

/* .nii.gz: the header and the samples come from one gzip stream. */
static isocast_status load_gzip(isocast_volume **out, FILE *fp, const char *path)
{
    unsigned char b[NIFTI_HDR];
    isocast__sample_layout lay;
    isocast__zsrc *z;
    nifti_hdr h;
    uint64_t offset = 0;
    size_t got;
    isocast_status st = isocast__zsrc_open(&z, fp, path, ISOCAST__Z_GZIP);
    if (st != ISOCAST_OK) return st;
    st = isocast__zsrc_peek(z, b, sizeof b, &got);
    if (st == ISOCAST_OK) st = header_from(b, got, path, &h);
    if (st == ISOCAST_OK) st = header_layout(&h, path, &lay, &offset);
    if (st == ISOCAST_OK && !h.single) {
        isocast__zsrc_close(z);
        return load_pair(out, path, offset, &lay);
    }
    if (st == ISOCAST_OK) {
        isocast__zsrc_expect(z, offset + sample_bytes(&lay));
        st = isocast__zsrc_skip(z, offset - NIFTI_HDR);
    }
    if (st == ISOCAST_OK) st = isocast__read_volume(out, &lay, isocast__zsrc_read, z);
    if (st == ISOCAST_OK && (st = isocast__zsrc_finish(z)) != ISOCAST_OK) {
        isocast_volume_release(*out);
        *out = NULL;
    }
    isocast__zsrc_close(z);
    return st;
}

isocast_status isocast__load_nifti(isocast_volume **out, FILE *fp, const char *path,
                                   const isocast__load_opts *opts)
{
    unsigned char b[NIFTI_HDR];
    isocast__sample_layout lay;
    nifti_hdr h;
    uint64_t offset = 0;
    size_t got;
    isocast_status st;
    (void)opts;   /* the .img of a pair is not named by the header: nothing to confine */
    *out = NULL;
    if (starts_gzip(fp)) return load_gzip(out, fp, path);
    got = fread(b, 1, sizeof b, fp);
    if (got < sizeof b && ferror(fp))
        return isocast__fail(ISOCAST_ERR_IO, "%s: read error in the header", path);
    if ((st = header_from(b, got, path, &h)) != ISOCAST_OK) return st;
    if ((st = header_layout(&h, path, &lay, &offset)) != ISOCAST_OK) return st;
    if (!h.single) return load_pair(out, path, offset, &lay);
    if ((st = isocast__seek_data(fp, path, offset, sample_bytes(&lay), "vox_offset")) != ISOCAST_OK)
        return st;
    return isocast__read_samples(out, fp, path, &lay);
}
