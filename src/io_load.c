/* io_load.c - isocast_volume_load: one entry point for every file format,
 * which tells the format from the file's first bytes (the extension only
 * breaks a tie) and hands the opened file to that format's loader.
 *
 * Signatures: NRRD "NRRD000" at byte 0; NIfTI-1 sizeof_hdr 348 (either byte
 * order) with "n+1\0" or "ni1\0" at byte 344, looked for inside the gzip
 * stream of a .nii.gz (NIfTI-2's 540 + "n+2" is recognised so that its loader
 * can say it is unsupported); MetaImage an "ObjectType =" or "NDims =" line in
 * the first KiB. */
#include "io_internal.h"

#include <ctype.h>
#include <string.h>

#define ISOCAST__LOAD_DESC_V1_SIZE offsetof(isocast_load_desc, reserved)  /* reserved words optional; frozen */
#define ISOCAST__LOAD_FLAGS ((uint32_t)ISOCAST_LOAD_CONFINE_DATA_FILES)
#define SNIFF_BYTES 1024

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[3] << 24 | (uint32_t)p[2] << 16 | (uint32_t)p[1] << 8 | p[0];
}

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int is_nifti(const unsigned char *b, size_t n)
{
    if (n >= 348 && (le32(b) == 348 || be32(b) == 348) &&
        (!memcmp(b + 344, "n+1", 4) || !memcmp(b + 344, "ni1", 4)))
        return 1;
    return n >= 8 && (le32(b) == 540 || be32(b) == 540) && !memcmp(b + 4, "n+2", 4);
}

/* A line "ObjectType = ..." or "NDims = ..." among the first bytes. */
static int is_metaimage(const unsigned char *b, size_t n)
{
    size_t i = 0;
    while (i < n) {
        size_t k = i, e;
        while (k < n && (b[k] == ' ' || b[k] == '\t')) k++;
        for (e = k; e < n && (isalnum(b[e]) || b[e] == '_'); e++) {}
        if ((e - k == 10 && !memcmp(b + k, "ObjectType", 10)) || (e - k == 5 && !memcmp(b + k, "NDims", 5))) {
            while (e < n && (b[e] == ' ' || b[e] == '\t')) e++;
            if (e < n && b[e] == '=') return 1;
        }
        while (i < n && b[i] != '\n') i++;
        i++;
    }
    return 0;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix), i;
    if (n < m) return 0;
    for (i = 0; i < m; i++)
        if (tolower((unsigned char)s[n - m + i]) != suffix[i]) return 0;
    return 1;
}

static isocast_file_format by_extension(const char *path)
{
    if (ends_with(path, ".nrrd") || ends_with(path, ".nhdr")) return ISOCAST_FORMAT_NRRD;
    if (ends_with(path, ".nii") || ends_with(path, ".nii.gz") || ends_with(path, ".hdr") ||
        ends_with(path, ".hdr.gz"))
        return ISOCAST_FORMAT_NIFTI;
    if (ends_with(path, ".mha") || ends_with(path, ".mhd")) return ISOCAST_FORMAT_METAIMAGE;
    return ISOCAST_FORMAT_AUTO;
}

/* The first bytes of a gzip stream: *n 0 when it cannot be read (the
 * extension decides then, and the loader reports what is wrong). */
static isocast_status gzip_head(FILE *fp, const char *path, unsigned char *b, size_t *n)
{
    isocast__zsrc *z;
    isocast_status st = isocast__zsrc_open(&z, fp, path, ISOCAST__Z_GZIP);
    *n = 0;
    if (st == ISOCAST_OK) {
        st = isocast__zsrc_peek(z, b, 348, n);
        isocast__zsrc_close(z);
    }
    return st == ISOCAST_ERR_OUT_OF_MEMORY || st == ISOCAST_ERR_IO ? st : ISOCAST_OK;
}

static isocast_status sniff(FILE *fp, const char *path, isocast_file_format *fmt)
{
    unsigned char b[SNIFF_BYTES];
    size_t n = fread(b, 1, sizeof b, fp);
    isocast_status st = ISOCAST_OK;
    if (n < sizeof b && ferror(fp))
        return isocast__fail(ISOCAST_ERR_IO, "%s: read error", path);
    rewind(fp);
    *fmt = ISOCAST_FORMAT_AUTO;
    if (n >= 7 && !memcmp(b, "NRRD000", 7)) *fmt = ISOCAST_FORMAT_NRRD;
    else if (n >= 2 && b[0] == 0x1f && b[1] == 0x8b) {
        unsigned char head[348];
        size_t hn;
        st = gzip_head(fp, path, head, &hn);
        rewind(fp);
        if (st != ISOCAST_OK) return st;
        if (is_nifti(head, hn)) *fmt = ISOCAST_FORMAT_NIFTI;
    } else if (is_nifti(b, n)) *fmt = ISOCAST_FORMAT_NIFTI;
    else if (is_metaimage(b, n)) *fmt = ISOCAST_FORMAT_METAIMAGE;
    if (*fmt == ISOCAST_FORMAT_AUTO) *fmt = by_extension(path);
    if (*fmt == ISOCAST_FORMAT_AUTO)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s: not a NRRD, NIfTI-1 or MetaImage file, by its content or its name "
                             "(raw samples: isocast_volume_load_raw)", path);
    return ISOCAST_OK;
}

static isocast_status read_desc(const isocast_load_desc *desc, isocast_load_desc *d)
{
    isocast_status st;
    int a;
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    if (!desc) return ISOCAST_OK;
    st = isocast__read_versioned(d, sizeof *d, desc, ISOCAST__LOAD_DESC_V1_SIZE, "load desc");
    if (st != ISOCAST_OK) return st;
    for (a = 0; a < 4; a++)
        if (d->reserved[a])
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->reserved[%d] must be zero", a);
    if (d->flags & ~ISOCAST__LOAD_FLAGS)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->flags 0x%x has unknown bits 0x%x",
                             (unsigned)d->flags, (unsigned)(d->flags & ~ISOCAST__LOAD_FLAGS));
    if ((int)d->format == ISOCAST_FORMAT_RAW)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                             "desc->format RAW: raw samples need their layout, use isocast_volume_load_raw");
    if ((int)d->format < 0 || (int)d->format > ISOCAST_FORMAT_METAIMAGE)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->format = %d is not an isocast_file_format",
                             (int)d->format);
    return ISOCAST_OK;
}

isocast_status isocast_volume_load(isocast_volume **out, const char *path, const isocast_load_desc *desc)
{
    isocast_load_desc d;
    isocast__load_opts opts;
    isocast_file_format fmt;
    isocast_status st;
    FILE *fp;

    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if ((st = read_desc(desc, &d)) != ISOCAST_OK) return st;
    opts.flags = d.flags;
    if ((st = isocast__open_regular(path, "", &fp)) != ISOCAST_OK) return st;
    fmt = d.format;
    if (fmt == ISOCAST_FORMAT_AUTO) st = sniff(fp, path, &fmt);
    if (st == ISOCAST_OK) {
        switch ((int)fmt) {
        case ISOCAST_FORMAT_NRRD:  st = isocast__load_nrrd(out, fp, path, &opts); break;
        case ISOCAST_FORMAT_NIFTI: st = isocast__load_nifti(out, fp, path, &opts); break;
        default:                   st = isocast__load_metaimage(out, fp, path, &opts); break;
        }
    }
    fclose(fp);
    return st;
}
