/* io_read.c - the one "stream of file-order samples -> volume" reader that
 * every loader uses, with its two sources: a stdio file and a zlib/gzip stream.
 *
 * Samples are read in large chunks of whole rows and scattered row by row into
 * the bricks, so the file never sits in memory next to the volume.  A row that
 * needs more than a byte swap (a converted type, scaled values, a reversed x
 * axis) goes through one row-sized buffer; y and z flips only change where a
 * row is written. */
#include "io_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* Samples are read in chunks of whole rows of about this many bytes.  Not a
 * z-slice: one slice can be 65535^2 doubles (32 GiB), a row is <= 512 KiB.  */
#define ISOCAST__READ_CHUNK (1u << 20)
/* Compressed bytes read from the file at a time. */
#define ISOCAST__Z_IN (1u << 17)

void *(*isocast__zalloc_hook)(void *opaque, unsigned items, unsigned size) = NULL;

int isocast__host_big_endian(void)
{
    union { uint16_t u; unsigned char c[2]; } probe;
    probe.u = 1;
    return probe.c[0] == 0;
}

size_t isocast__file_type_size(int file_type)
{
    switch (file_type) {
    case ISOCAST__FILE_I8:  return 1;
    case ISOCAST__FILE_I32: return 4;
    case ISOCAST__FILE_U32: return 4;
    default:                return isocast_scalar_size((isocast_scalar_type)file_type);
    }
}

void isocast__layout_types(isocast__sample_layout *lay, int file_type, int scaled, double slope,
                           double inter)
{
    int wide = file_type == ISOCAST__FILE_I32 || file_type == ISOCAST__FILE_U32 ||
               file_type == ISOCAST_SCALAR_F64;
    lay->file_type = file_type;
    lay->scaled = scaled;
    lay->slope = scaled ? slope : 1.0;
    lay->inter = scaled ? inter : 0.0;
    if (scaled) lay->type = wide ? ISOCAST_SCALAR_F64 : ISOCAST_SCALAR_F32;
    else if (file_type == ISOCAST__FILE_I8) lay->type = ISOCAST_SCALAR_I16;
    else if (wide) lay->type = ISOCAST_SCALAR_F64;
    else lay->type = (isocast_scalar_type)file_type;
    if (scaled) lay->flags |= ISOCAST_VOLUME_VALUES_SCALED;
    if ((int)lay->type != file_type) lay->flags |= ISOCAST_VOLUME_TYPE_CONVERTED;
}

void isocast__layout_orient(isocast__sample_layout *lay, double m[3][3], const double org[3])
{
    double len[3];
    int a, r, aligned = 1;
    for (a = 0; a < 3; a++) {
        len[a] = sqrt(m[0][a] * m[0][a] + m[1][a] * m[1][a] + m[2][a] * m[2][a]);
        for (r = 0; r < 3; r++)
            if (r != a && fabs(m[r][a]) > 1e-4 * len[a]) aligned = 0;
    }
    for (a = 0; a < 3; a++) {
        lay->origin[a] = org[a];
        lay->flip[a] = 0;
        lay->spacing[a] = aligned ? fabs(m[a][a]) : len[a];
        if (aligned && m[a][a] < 0.0) {
            /* Sample n-1 becomes sample 0: it sits at org + (n-1) * step. */
            lay->flip[a] = 1;
            lay->origin[a] = org[a] + m[a][a] * (double)(lay->dims[a] - 1);
            lay->flags |= ISOCAST_VOLUME_AXES_FLIPPED;
        }
    }
    if (!aligned) lay->flags |= ISOCAST_VOLUME_ORIENTATION_DROPPED;
}

/* ---- rows --------------------------------------------------------------------- */

static void swap_bytes(unsigned char *p, size_t count, size_t elem)
{
    size_t i, j;
    for (i = 0; i < count; i++, p += elem)
        for (j = 0; j < elem / 2; j++) {
            unsigned char t = p[j];
            p[j] = p[elem - 1 - j];
            p[elem - 1 - j] = t;
        }
}

static void reverse_row(unsigned char *p, size_t count, size_t elem)
{
    unsigned char t[8];
    size_t i;
    for (i = 0; i < count / 2; i++) {
        unsigned char *a = p + i * elem, *b = p + (count - 1 - i) * elem;
        memcpy(t, a, elem);
        memcpy(a, b, elem);
        memcpy(b, t, elem);
    }
}

/* File samples (native byte order now) -> doubles.  memcpy: rows of a file
 * chunk need not be aligned for the wider types. */
static void row_to_double(double *d, const unsigned char *src, size_t n, int file_type)
{
    size_t i;
#define ISOCAST__TO_D(T) for (i = 0; i < n; i++) { T v; memcpy(&v, src + i * sizeof v, sizeof v); d[i] = (double)v; } break;
    switch (file_type) {
    case ISOCAST_SCALAR_U8:  ISOCAST__TO_D(uint8_t)
    case ISOCAST__FILE_I8:   ISOCAST__TO_D(int8_t)
    case ISOCAST_SCALAR_U16: ISOCAST__TO_D(uint16_t)
    case ISOCAST_SCALAR_I16: ISOCAST__TO_D(int16_t)
    case ISOCAST__FILE_I32:  ISOCAST__TO_D(int32_t)
    case ISOCAST__FILE_U32:  ISOCAST__TO_D(uint32_t)
    case ISOCAST_SCALAR_F32: ISOCAST__TO_D(float)
    default:                 ISOCAST__TO_D(double)
    }
#undef ISOCAST__TO_D
}

/* Doubles -> the volume type.  Only I16 (from i8: exact), F32 and F64 occur. */
static void double_to_row(unsigned char *dst, const double *d, size_t n, isocast_scalar_type type)
{
    size_t i;
#define ISOCAST__FROM_D(T) for (i = 0; i < n; i++) { T v = (T)d[i]; memcpy(dst + i * sizeof v, &v, sizeof v); } break;
    switch (type) {
    case ISOCAST_SCALAR_I16: ISOCAST__FROM_D(int16_t)
    case ISOCAST_SCALAR_F32: ISOCAST__FROM_D(float)
    default:                 ISOCAST__FROM_D(double)
    }
#undef ISOCAST__FROM_D
}

/* Buffers of one row for the slow path. */
typedef struct row_bufs {
    double        *d;
    unsigned char *out;
} row_bufs;

/* One file row (swapped already) -> the row to store; returns where it is. */
static unsigned char *prepare_row(const isocast__sample_layout *lay, unsigned char *src,
                                  const row_bufs *rb, int convert)
{
    size_t n = lay->dims[0], i;
    unsigned char *row = src;
    if (convert) {
        row_to_double(rb->d, src, n, lay->file_type);
        if (lay->scaled)
            for (i = 0; i < n; i++) rb->d[i] = rb->d[i] * lay->slope + lay->inter;
        double_to_row(rb->out, rb->d, n, lay->type);
        row = rb->out;
    }
    if (lay->flip[0]) reverse_row(row, n, isocast_scalar_size(lay->type));
    return row;
}

static isocast_status read_rows(isocast_volume *v, const isocast__sample_layout *lay,
                                isocast__read_fn rd, void *ctx, unsigned char *buf,
                                uint64_t chunk_rows, const row_bufs *rb, int convert)
{
    size_t felem = isocast__file_type_size(lay->file_type);
    size_t row_bytes = (size_t)lay->dims[0] * felem;
    int swap = felem > 1 && lay->big_endian != isocast__host_big_endian();
    uint64_t rows = (uint64_t)lay->dims[1] * lay->dims[2], r, i, n;
    for (r = 0; r < rows; r += n) {
        isocast_status st;
        n = rows - r < chunk_rows ? rows - r : chunk_rows;
        if ((st = rd(ctx, buf, (size_t)n * row_bytes)) != ISOCAST_OK) return st;
        if (swap) swap_bytes(buf, (size_t)n * lay->dims[0], felem);
        for (i = 0; i < n; i++) {
            uint32_t y = (uint32_t)((r + i) % lay->dims[1]), z = (uint32_t)((r + i) / lay->dims[1]);
            unsigned char *row = prepare_row(lay, buf + (size_t)i * row_bytes, rb, convert);
            if (lay->flip[1]) y = lay->dims[1] - 1 - y;
            if (lay->flip[2]) z = lay->dims[2] - 1 - z;
            isocast__volume_write_row(v, y, z, row);
        }
    }
    return ISOCAST_OK;
}

isocast_status isocast__read_volume(isocast_volume **out, const isocast__sample_layout *lay,
                                    isocast__read_fn rd, void *ctx)
{
    isocast__sample_layout l = *lay;
    size_t felem, row_bytes;
    uint64_t chunk_rows, rows;
    unsigned char *buf;
    row_bufs rb = {NULL, NULL};
    int convert;
    isocast_volume *v;
    isocast_status st;

    *out = NULL;
    if (!l.file_type) l.file_type = (int)l.type;
    if (!isocast__checked_count(l.dims, l.type, &st)) return st;
    felem = isocast__file_type_size(l.file_type);
    if (!felem) return isocast__fail(ISOCAST_ERR_INTERNAL, "file sample type %d", l.file_type);
    convert = l.file_type != (int)l.type || l.scaled;
    row_bytes = (size_t)l.dims[0] * felem;
    rows = (uint64_t)l.dims[1] * l.dims[2];
    chunk_rows = ISOCAST__READ_CHUNK / row_bytes;   /* >= 2: a row is <= 512 KiB */
    if (chunk_rows > rows) chunk_rows = rows;
    st = isocast__volume_alloc(&v, l.dims, l.type, l.spacing, l.origin);
    if (st != ISOCAST_OK) return st;
    buf = (unsigned char *)malloc((size_t)chunk_rows * row_bytes);
    if (convert) {
        rb.d = (double *)malloc((size_t)l.dims[0] * sizeof(double));
        rb.out = (unsigned char *)malloc((size_t)l.dims[0] * isocast_scalar_size(l.type));
    }
    if (!buf || (convert && (!rb.d || !rb.out)))
        st = isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%zu-byte read buffer",
                           (size_t)chunk_rows * row_bytes);
    else
        st = read_rows(v, &l, rd, ctx, buf, chunk_rows, &rb, convert);
    free(buf);
    free(rb.d);
    free(rb.out);
    if (st != ISOCAST_OK) {
        isocast_volume_release(v);
        return st;
    }
    v->file_flags = l.flags;
    v->file_format = l.format;
    isocast__volume_finish(v);
    *out = v;
    return ISOCAST_OK;
}

/* Bytes of samples a layout needs in the file (dims already validated). */
static uint64_t layout_bytes(const isocast__sample_layout *lay)
{
    int ft = lay->file_type ? lay->file_type : (int)lay->type;
    return (uint64_t)lay->dims[0] * lay->dims[1] * lay->dims[2] * isocast__file_type_size(ft);
}

/* ---- stdio source ----------------------------------------------------------- */

typedef struct stdio_src {
    FILE       *fp;
    const char *name;
    uint64_t    done, total;   /* sample bytes read so far / expected */
} stdio_src;

static isocast_status stdio_read(void *ctx, void *buf, size_t n)
{
    stdio_src *s = (stdio_src *)ctx;
    size_t got = fread(buf, 1, n, s->fp);
    s->done += got;
    if (got == n) return ISOCAST_OK;
    if (ferror(s->fp))
        return isocast__fail(ISOCAST_ERR_IO, "%s: read error after %llu bytes of samples: %s", s->name,
                             (unsigned long long)s->done, strerror(errno));
    /* Sizes were checked up front, so this means the file shrank meanwhile. */
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the samples end after %llu of %llu bytes", s->name,
                         (unsigned long long)s->done, (unsigned long long)s->total);
}

isocast_status isocast__read_samples(isocast_volume **out, FILE *fp, const char *name,
                                     const isocast__sample_layout *lay)
{
    stdio_src s;
    isocast_status st;
    *out = NULL;
    if (!isocast__checked_count(lay->dims, lay->type, &st)) return st;
    s.fp = fp;
    s.name = name;
    s.done = 0;
    s.total = layout_bytes(lay);
    return isocast__read_volume(out, lay, stdio_read, &s);
}

/* ---- zlib / gzip source --------------------------------------------------------- */

struct isocast__zsrc {
    FILE          *fp;
    const char    *name;
    z_stream       zs;
    unsigned char *in;
    int            eof;          /* fread found the end of the file */
    int            member_end;   /* inflate reached the end of a member */
    uint64_t       done, total;  /* decompressed bytes delivered / expected */
};

static void *zalloc_fn(void *opaque, unsigned items, unsigned size)
{
    if (isocast__zalloc_hook) return isocast__zalloc_hook(opaque, items, size);
    if (size && items > (size_t)-1 / size) return NULL;
    return malloc((size_t)items * size);
}

static void zfree_fn(void *opaque, void *p)
{
    (void)opaque;
    free(p);
}

/* A zlib status as an isocast status: memory is OUT_OF_MEMORY, bad data FORMAT. */
static isocast_status z_failure(const isocast__zsrc *s, int zerr)
{
    unsigned long long done = (unsigned long long)s->done;
    const char *msg = s->zs.msg ? s->zs.msg : "no detail";
    switch (zerr) {
    case Z_MEM_ERROR:
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%s: zlib ran out of memory after %llu bytes",
                             s->name, done);
    case Z_DATA_ERROR:
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: corrupt compressed data after %llu bytes: %s",
                             s->name, done, msg);
    case Z_NEED_DICT:
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the compressed data needs a preset dictionary",
                             s->name);
    default:
        return isocast__fail(ISOCAST_ERR_INTERNAL, "%s: zlib error %d: %s", s->name, zerr, msg);
    }
}

static isocast_status z_truncated(const isocast__zsrc *s)
{
    if (s->total)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the compressed data ends after %llu of %llu bytes",
                             s->name, (unsigned long long)s->done, (unsigned long long)s->total);
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the compressed data ends after %llu bytes", s->name,
                         (unsigned long long)s->done);
}

/* Refills the input buffer when it is empty.  *none: nothing more to read. */
static isocast_status z_fill(isocast__zsrc *s, int *none)
{
    size_t got;
    *none = 0;
    if (s->zs.avail_in) return ISOCAST_OK;
    if (s->eof) { *none = 1; return ISOCAST_OK; }
    got = fread(s->in, 1, ISOCAST__Z_IN, s->fp);
    if (got < ISOCAST__Z_IN) {
        if (ferror(s->fp))
            return isocast__fail(ISOCAST_ERR_IO, "%s: read error in the compressed data: %s", s->name,
                                 strerror(errno));
        s->eof = 1;
    }
    s->zs.next_in = s->in;
    s->zs.avail_in = (uInt)got;
    *none = got == 0;
    return ISOCAST_OK;
}

/* After a member's end: another gzip member may follow; anything else ends
 * the data.  Returns 1 when a new member was started. */
static int z_next_member(isocast__zsrc *s)
{
    int none;
    if (z_fill(s, &none) != ISOCAST_OK || none) return 0;
    if (s->zs.avail_in < 2 && !s->eof) {
        /* Keep the one byte and read on, so that the magic is seen whole. */
        unsigned char first = s->zs.next_in[0];
        size_t got;
        s->in[0] = first;
        got = fread(s->in + 1, 1, ISOCAST__Z_IN - 1, s->fp);
        if (got < ISOCAST__Z_IN - 1) s->eof = 1;
        s->zs.next_in = s->in;
        s->zs.avail_in = (uInt)(got + 1);
    }
    if (s->zs.avail_in < 2 || s->zs.next_in[0] != 0x1f || s->zs.next_in[1] != 0x8b) return 0;
    if (inflateReset(&s->zs) != Z_OK) return 0;
    s->member_end = 0;
    return 1;
}

/* Decompresses up to n bytes into buf; *got is what came out (< n only at the
 * end of the data). */
static isocast_status z_pull(isocast__zsrc *s, unsigned char *buf, size_t n, size_t *got)
{
    *got = 0;
    while (*got < n) {
        size_t want = n - *got;
        int none, zerr;
        isocast_status st;
        if (s->member_end && !z_next_member(s)) return ISOCAST_OK;
        if ((st = z_fill(s, &none)) != ISOCAST_OK) return st;
        s->zs.next_out = buf + *got;
        s->zs.avail_out = want > (1u << 30) ? (1u << 30) : (uInt)want;
        want = s->zs.avail_out;
        zerr = inflate(&s->zs, Z_NO_FLUSH);
        want -= s->zs.avail_out;                /* what came out */
        *got += want;
        s->done += want;
        if (zerr == Z_STREAM_END) s->member_end = 1;
        else if (zerr == Z_OK || zerr == Z_BUF_ERROR) {
            if (none && want == 0) return ISOCAST_OK;   /* the file ended inside the stream */
        } else
            return z_failure(s, zerr);
    }
    return ISOCAST_OK;
}

isocast_status isocast__zsrc_open(isocast__zsrc **out, FILE *fp, const char *name, int kind)
{
    isocast__zsrc *s;
    unsigned char magic[2];
    size_t got;
    int zerr;
    *out = NULL;
    s = (isocast__zsrc *)calloc(1, sizeof *s);
    if (!s) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%s: decompressor", name);
    s->in = (unsigned char *)malloc(ISOCAST__Z_IN);
    if (!s->in) {
        free(s);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%s: decompressor input buffer", name);
    }
    s->fp = fp;
    s->name = name;
    /* Look at the first bytes ourselves: zlib would take anything for gzip's
     * "transparent" mode, and the header bytes tell the two wrappers apart. */
    got = fread(s->in, 1, ISOCAST__Z_IN, fp);
    if (got < ISOCAST__Z_IN) {
        if (ferror(fp)) {
            isocast__zsrc_close(s);
            return isocast__fail(ISOCAST_ERR_IO, "%s: read error: %s", name, strerror(errno));
        }
        s->eof = 1;
    }
    s->zs.next_in = s->in;
    s->zs.avail_in = (uInt)got;
    memcpy(magic, s->in, got < 2 ? got : 2);
    if (got < 2 || !((magic[0] == 0x1f && magic[1] == 0x8b) ||
                     (kind == ISOCAST__Z_ZLIB_OR_GZIP && (magic[0] & 0x0f) == 8 &&
                      ((unsigned)magic[0] << 8 | magic[1]) % 31 == 0))) {
        isocast__zsrc_close(s);
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the data is not %s-compressed", name,
                             kind == ISOCAST__Z_GZIP ? "gzip" : "zlib");
    }
    s->zs.zalloc = zalloc_fn;
    s->zs.zfree = zfree_fn;
    zerr = inflateInit2(&s->zs, 15 + 32);   /* +32: a zlib or a gzip header */
    if (zerr != Z_OK) {
        isocast_status st = z_failure(s, zerr);
        free(s->in);
        free(s);
        return st;
    }
    *out = s;
    return ISOCAST_OK;
}

isocast_status isocast__zsrc_read(void *zsrc, void *buf, size_t n)
{
    isocast__zsrc *s = (isocast__zsrc *)zsrc;
    size_t got;
    isocast_status st = z_pull(s, (unsigned char *)buf, n, &got);
    if (st != ISOCAST_OK) return st;
    return got == n ? ISOCAST_OK : z_truncated(s);
}

isocast_status isocast__zsrc_peek(isocast__zsrc *s, void *buf, size_t n, size_t *got)
{
    return z_pull(s, (unsigned char *)buf, n, got);
}

isocast_status isocast__zsrc_skip(isocast__zsrc *s, uint64_t n)
{
    unsigned char scratch[4096];
    isocast_status st = ISOCAST_OK;
    while (n && st == ISOCAST_OK) {
        size_t part = n < sizeof scratch ? (size_t)n : sizeof scratch;
        st = isocast__zsrc_read(s, scratch, part);
        n -= part;
    }
    return st;
}

isocast_status isocast__zsrc_finish(isocast__zsrc *s)
{
    unsigned char scratch[4096];
    while (!s->member_end) {
        int none, zerr;
        isocast_status st = z_fill(s, &none);
        if (st != ISOCAST_OK) return st;
        s->zs.next_out = scratch;
        s->zs.avail_out = sizeof scratch;
        zerr = inflate(&s->zs, Z_NO_FLUSH);
        if (zerr == Z_STREAM_END) s->member_end = 1;
        else if (zerr == Z_OK || zerr == Z_BUF_ERROR) {
            if (none && s->zs.avail_out == sizeof scratch)
                return isocast__fail(ISOCAST_ERR_FORMAT,
                                     "%s: the compressed data is cut short (no end of stream)", s->name);
        } else
            return z_failure(s, zerr);
    }
    return ISOCAST_OK;
}

void isocast__zsrc_expect(isocast__zsrc *s, uint64_t total) { s->total = total; }

void isocast__zsrc_close(isocast__zsrc *s)
{
    if (!s) return;
    if (s->zs.zalloc) inflateEnd(&s->zs);
    free(s->in);
    free(s);
}

isocast_status isocast__read_samples_z(isocast_volume **out, FILE *fp, const char *name, int kind,
                                       uint64_t skip_bytes, const isocast__sample_layout *lay)
{
    isocast__zsrc *s;
    isocast_status st;
    *out = NULL;
    if (!isocast__checked_count(lay->dims, lay->type, &st)) return st;
    if ((st = isocast__zsrc_open(&s, fp, name, kind)) != ISOCAST_OK) return st;
    isocast__zsrc_expect(s, skip_bytes + layout_bytes(lay));
    st = isocast__zsrc_skip(s, skip_bytes);
    if (st == ISOCAST_OK) st = isocast__read_volume(out, lay, isocast__zsrc_read, s);
    if (st == ISOCAST_OK && (st = isocast__zsrc_finish(s)) != ISOCAST_OK) {
        isocast_volume_release(*out);
        *out = NULL;
    }
    isocast__zsrc_close(s);
    return st;
}
